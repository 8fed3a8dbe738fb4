//! The core library's numeric entries with arbitrary floats (NaN, infinities, extremes, and
//! values of ordinary size): forward kinematics and Jacobians, inverse kinematics, dynamics.
//! Errors are expected for non-finite input; a panic is a bug.

use std::sync::OnceLock;

use armkit::dynamics::{
    aba, aba_with_forces, center_of_mass, coriolis_matrix, crba, gravity, kinetic_energy,
    mass_matrix_inverse, nonlinear_effects, potential_energy, rnea, rnea_with_forces,
};
use armkit::ik::{IkQuery, IkSolver};
use armkit::kinematics::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
    frame_acceleration, frame_classical_acceleration, frame_jacobian,
    frame_jacobian_time_variation, frame_velocity, ReferenceFrame,
};
use armkit::spatial::{so3, Force, Se3};
use armkit::{Data, Model};
use nalgebra::{Matrix3, Vector3};

use super::{fixtures, mbm_ur5};
use crate::input::Bytes;

/// The models the numeric targets pick from: the presets (UR, Panda and RM65 DH tables: the
/// axis-chain recursions and analytic IK) and URDFs (the UR5 of MotionBenchMaker, and Solo, a
/// quadruped tree: the general recursions and numeric IK).
fn models() -> &'static [Model] {
    static MODELS: OnceLock<Vec<Model>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let mut m: Vec<Model> = ["ur5e", "panda", "rm65"]
            .iter()
            .map(|n| armkit::model::presets::preset(n).expect("a preset"))
            .collect();
        m.push(mbm_ur5().0.clone());
        let solo = fixtures().join("robots/solo/solo.urdf");
        m.push(
            armkit_urdf::load_urdf(&solo, &Default::default())
                .expect("the Solo fixture loads")
                .model,
        );
        m
    })
}

/// A model, its workspace and the rest of the input.
fn setup<'a>(data: &'a [u8]) -> (&'static Model, Data, Bytes<'a>) {
    let mut b = Bytes::new(data);
    let model = &models()[b.choose(models().len())];
    (model, Data::new(model), b)
}

/// A joint vector: `nv` floats, or (rarely) one too few or too many.
fn vector(b: &mut Bytes, nv: usize) -> Vec<f64> {
    let n = match b.u8() {
        0 => nv.saturating_sub(1),
        1 => nv + 1,
        _ => nv,
    };
    b.f64s(n)
}

/// A frame index, now and then one past the last.
fn frame(b: &mut Bytes, model: &Model) -> usize {
    b.u16() as usize % (model.frames.len() + 1)
}

fn reference(b: &mut Bytes) -> ReferenceFrame {
    [
        ReferenceFrame::World,
        ReferenceFrame::Local,
        ReferenceFrame::LocalWorldAligned,
    ][b.choose(3)]
}

/// Forward kinematics (positions, velocities, accelerations), frame motions and Jacobians.
pub fn kinematics(data: &[u8]) {
    let (model, mut d, mut b) = setup(data);
    let n = model.nv();
    let (q, v, a) = (vector(&mut b, n), vector(&mut b, n), vector(&mut b, n));
    let (f, r) = (frame(&mut b, model), reference(&mut b));
    let _ = forward_kinematics(model, &mut d, &q);
    let _ = frame_jacobian(model, &mut d, &q, f, r);
    let _ = frame_jacobian_time_variation(model, &mut d, &q, &v, f, r);
    if forward_kinematics_velocity(model, &mut d, &q, &v).is_ok() {
        let _ = frame_velocity(model, &d, f, r);
    }
    if forward_kinematics_acceleration(model, &mut d, &q, &v, &a).is_ok() {
        let _ = frame_acceleration(model, &d, f, r);
        let _ = frame_classical_acceleration(model, &d, f, r);
    }
}

/// A target pose: a quaternion (normalised; a zero one is refused) or, now and then, a raw
/// rotation matrix, and a translation.
fn pose(b: &mut Bytes) -> Option<Se3> {
    let raw = b.u8() & 7 == 0;
    let t = Vector3::new(b.f64(), b.f64(), b.f64());
    let rotation = if raw {
        Matrix3::from_iterator(b.f64s(9))
    } else {
        let q = [b.f64(), b.f64(), b.f64(), b.f64()];
        so3::quaternion_from_wxyz(q)
            .ok()?
            .to_rotation_matrix()
            .into_inner()
    };
    Some(Se3::new(rotation, t))
}

/// `IkSolver::solve` for a frame of a model (analytic families and the numeric solver), with
/// or without a seed, every 2π-equivalent or not, up to three numeric starts.
pub fn ik(data: &[u8]) {
    let (model, _, mut b) = setup(data);
    let f = frame(&mut b, model);
    let Ok(mut solver) = IkSolver::new(model, f) else {
        return;
    };
    let flags = b.u8();
    let seed = (flags & 1 != 0).then(|| vector(&mut b, model.nv()));
    let Some(target) = pose(&mut b) else { return };
    let query = IkQuery {
        seed: seed.as_deref(),
        all_equivalents: flags & 2 != 0,
        numeric_starts: usize::from(flags >> 2) % 4,
    };
    let _ = solver.solve(model, &target, &query);
}

/// The dynamics: RNEA and ABA (with and without external forces), CRBA and its inverse,
/// gravity, nonlinear effects, the Coriolis matrix, energies and the centre of mass.
pub fn dynamics(data: &[u8]) {
    let (model, mut d, mut b) = setup(data);
    let n = model.nv();
    let (q, v, a) = (vector(&mut b, n), vector(&mut b, n), vector(&mut b, n));
    let forces: Vec<Force> = (0..n + usize::from(b.u8() == 0))
        .map(|_| {
            Force::new(
                Vector3::new(b.f64(), b.f64(), b.f64()),
                Vector3::new(b.f64(), b.f64(), b.f64()),
            )
        })
        .collect();
    let _ = rnea(model, &mut d, &q, &v, &a);
    let _ = rnea_with_forces(model, &mut d, &q, &v, &a, &forces);
    let _ = aba(model, &mut d, &q, &v, &a);
    let _ = aba_with_forces(model, &mut d, &q, &v, &a, &forces);
    let _ = crba(model, &mut d, &q);
    let _ = mass_matrix_inverse(model, &mut d, &q);
    let _ = gravity(model, &mut d, &q);
    let _ = nonlinear_effects(model, &mut d, &q, &v);
    let _ = coriolis_matrix(model, &mut d, &q, &v);
    let _ = kinetic_energy(model, &mut d, &q, &v);
    let _ = potential_energy(model, &mut d, &q);
    let _ = center_of_mass(model, &mut d, &q);
}
