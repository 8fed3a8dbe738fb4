//! Dynamics identities with seeded random inputs: CRBA against RNEA columns, ABA∘RNEA = id,
//! Ṁ − 2C skew-symmetric, C·v + g = nle, M⁻¹·M = I, Newton–Euler = RNEA, the tip wrench mapping
//! to Jᵀ·w, energy conservation in free motion, and bad input.

use armkit::dynamics::{
    aba, coriolis_matrix, crba, gravity, kinetic_energy, mass_matrix_inverse, newton_euler,
    nonlinear_effects, potential_energy, rnea, rnea_with_forces,
};
use armkit::kinematics::{frame_jacobian, ReferenceFrame};
use armkit::model::dh::{Convention, DhJoint, DhTable};
use armkit::model::presets;
use armkit::spatial::{Force, Inertia, Se3};
use armkit::{Data, Error, Model};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random(n: usize, rng: &mut ChaCha8Rng, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-scale..scale)).collect()
}

/// A 7-DOF arm with random but physically consistent inertias, in both DH conventions.
fn random_arm(convention: Convention, rng: &mut ChaCha8Rng) -> Model {
    let joints = (0..7)
        .map(|_| {
            let mut row = DhJoint::revolute(
                rng.random_range(-0.3..0.3),
                rng.random_range(-1.6..1.6),
                rng.random_range(-0.3..0.3),
                rng.random_range(-1.0..1.0),
                -3.0,
                3.0,
            );
            let d = Vector3::new(
                rng.random_range(0.01..0.1),
                rng.random_range(0.01..0.1),
                rng.random_range(0.01..0.1),
            );
            row.inertia = Some(Inertia::new(
                rng.random_range(0.5..5.0),
                Vector3::new(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.1..0.1),
                ),
                Matrix3::from_diagonal(&Vector3::new(d.y + d.z, d.x + d.z, d.x + d.y)),
            ));
            row
        })
        .collect();
    DhTable {
        name: "random7".into(),
        convention,
        joints,
        flange: Se3::from_translation(0.0, 0.0, 0.1),
        tool: Se3::identity(),
    }
    .build()
    .unwrap()
}

/// A random rotational inertia about the centre of mass: `R·diag·Rᵀ` with principal moments
/// that satisfy the triangle inequality.
fn random_rotational(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let d = Vector3::new(
        rng.random_range(0.01..0.1),
        rng.random_range(0.01..0.1),
        rng.random_range(0.01..0.1),
    );
    let r = nalgebra::Rotation3::from_scaled_axis(Vector3::new(
        rng.random_range(-2.0..2.0),
        rng.random_range(-2.0..2.0),
        rng.random_range(-2.0..2.0),
    ));
    r.matrix()
        * Matrix3::from_diagonal(&Vector3::new(d.y + d.z, d.x + d.z, d.x + d.y))
        * r.matrix().transpose()
}

/// A URDF-like model: joint axes along ±x, ±y, ±z, placements turned by multiples of π/2
/// (some written as 1.57079632679, as URDF files do), full inertias off the joint axes.
/// With `branch`, a second arm hangs off joint 1, making the model a tree.
fn axis_aligned_arm(rng: &mut ChaCha8Rng, branch: bool) -> Model {
    let axes = [
        Vector3::z(),
        -Vector3::y(),
        Vector3::x(),
        -Vector3::z(),
        Vector3::y(),
        -Vector3::x(),
        Vector3::z(),
    ];
    let turns = [
        0.0,
        1.570796325,
        -std::f64::consts::FRAC_PI_2,
        std::f64::consts::PI,
    ];
    let mut b = armkit::model::ModelBuilder::new("axis-aligned");
    let add =
        |b: &mut armkit::model::ModelBuilder, name: &str, parent, axis, rng: &mut ChaCha8Rng| {
            let rpy = [0, 1, 2].map(|_| turns[rng.random_range(0..turns.len())]);
            let placement = Se3::new(
                *nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix(),
                Vector3::new(
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                ),
            );
            let id = b
                .add_joint(
                    name,
                    parent,
                    placement,
                    armkit::model::JointKind::Revolute,
                    axis,
                    armkit::model::JointLimits::position(-3.0, 3.0),
                )
                .unwrap();
            let com = Vector3::new(
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
            );
            let inertia = Inertia::new(rng.random_range(0.5..5.0), com, random_rotational(rng));
            b.add_inertia(name, Some(id), &Se3::identity(), inertia)
                .unwrap();
            id
        };
    let mut parent = None;
    for (k, axis) in axes.iter().enumerate() {
        parent = Some(add(&mut b, &format!("j{k}"), parent, *axis, rng));
    }
    if branch {
        let mut parent = Some(1);
        for (k, axis) in axes.iter().take(3).enumerate() {
            parent = Some(add(&mut b, &format!("b{k}"), parent, *axis, rng));
        }
    }
    b.build().unwrap()
}

/// Models from DH tables (they have the `flange` frame).
fn dh_models(rng: &mut ChaCha8Rng) -> Vec<Model> {
    vec![
        presets::preset("ur5e").unwrap(),
        random_arm(Convention::Modified, rng),
        random_arm(Convention::Standard, rng),
    ]
}

/// The DH models, an axis-aligned serial arm and an axis-aligned tree.
fn models(rng: &mut ChaCha8Rng) -> Vec<Model> {
    let mut models = dh_models(rng);
    models.push(axis_aligned_arm(rng, false));
    models.push(axis_aligned_arm(rng, true));
    models
}

#[test]
fn crba_equals_rnea_columns() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for model in models(&mut rng) {
        let n = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let q = random(n, &mut rng, 3.0);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let g = gravity(&model, &mut data, &q).unwrap().clone();
            for i in 0..n {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                let col = rnea(&model, &mut data, &q, &vec![0.0; n], &e).unwrap() - &g;
                assert!((col - m.column(i)).amax() < 1e-12);
            }
            assert!((&m - m.transpose()).amax() < 1e-14);
        }
    }
}

#[test]
fn aba_inverts_rnea_and_minv_inverts_m() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for model in models(&mut rng) {
        let n = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..50 {
            let (q, v, a) = (
                random(n, &mut rng, 3.0),
                random(n, &mut rng, 2.0),
                random(n, &mut rng, 5.0),
            );
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let back = aba(&model, &mut data, &q, &v, tau.as_slice()).unwrap();
            assert!((back - DVector::from_column_slice(&a)).amax() < 1e-9);
            let minv = mass_matrix_inverse(&model, &mut data, &q).unwrap().clone();
            let m = crba(&model, &mut data, &q).unwrap().clone();
            assert!((minv * m - DMatrix::identity(n, n)).amax() < 1e-9);
        }
    }
}

#[test]
fn coriolis_matrix_is_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let h = 1e-6;
    for model in models(&mut rng) {
        let n = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let (q, v) = (random(n, &mut rng, 3.0), random(n, &mut rng, 2.0));
            let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap().clone();
            let nle = nonlinear_effects(&model, &mut data, &q, &v)
                .unwrap()
                .clone();
            let g = gravity(&model, &mut data, &q).unwrap().clone();
            assert!((&c * DVector::from_column_slice(&v) - (nle - g)).amax() < 1e-10);
            let qp: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + h * b).collect();
            let qm: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a - h * b).collect();
            let mp = crba(&model, &mut data, &qp).unwrap().clone();
            let mm = crba(&model, &mut data, &qm).unwrap().clone();
            let mdot = (mp - mm) / (2.0 * h);
            let s = &mdot - 2.0 * &c;
            assert!(
                (&s + s.transpose()).amax() < 1e-7,
                "Ṁ − 2C not skew: {:e}",
                (&s + s.transpose()).amax()
            );
        }
    }
}

#[test]
fn newton_euler_equals_rnea_and_tip_wrench_maps_through_jacobian() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for model in dh_models(&mut rng) {
        let n = model.nv();
        let flange = model.frame_id("flange").unwrap();
        let mut data = Data::new(&model);
        for _ in 0..30 {
            let (q, v, a) = (
                random(n, &mut rng, 3.0),
                random(n, &mut rng, 2.0),
                random(n, &mut rng, 5.0),
            );
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let ne = newton_euler(&model, &mut data, &q, &v, &a, None)
                .unwrap()
                .clone();
            assert!((&ne - &tau).amax() < 1e-10);
            // The end effector pushing on the environment with w (flange frame) costs Jᵀ·w.
            let w = Force::new(Vector3::new(3.0, -2.0, 7.0), Vector3::new(0.4, 0.1, -0.3));
            let ne_w = newton_euler(&model, &mut data, &q, &v, &a, Some(&w))
                .unwrap()
                .clone();
            let j = frame_jacobian(&model, &mut data, &q, flange, ReferenceFrame::Local)
                .unwrap()
                .clone();
            assert!((ne_w - &tau - j.transpose() * w.to_vector()).amax() < 1e-10);
            // The same wrench as an external force on the last body, applied by the environment.
            let mut fext = vec![Force::zero(); n];
            fext[n - 1] = model.frames[flange].placement.act_force(&-w);
            let r = rnea_with_forces(&model, &mut data, &q, &v, &a, &fext).unwrap();
            assert!((r - (&tau + j.transpose() * w.to_vector())).amax() < 1e-10);
        }
    }
}

/// Free motion without gravity, integrated with ABA and RK4 for 2 s, conserves kinetic energy.
#[test]
fn free_motion_conserves_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut model = random_arm(Convention::Modified, &mut rng);
    model.gravity = Vector3::zeros();
    let n = model.nv();
    let mut data = Data::new(&model);
    let zero = vec![0.0; n];
    let mut q = DVector::from_vec(random(n, &mut rng, 2.0));
    let mut v = DVector::from_vec(random(n, &mut rng, 1.0));
    let e0 = kinetic_energy(&model, &mut data, q.as_slice(), v.as_slice()).unwrap();
    let dt = 1e-3;
    let mut f = |q: &DVector<f64>, v: &DVector<f64>| {
        aba(&model, &mut data, q.as_slice(), v.as_slice(), &zero)
            .unwrap()
            .clone()
    };
    for _ in 0..2000 {
        let a1 = f(&q, &v);
        let (q2, v2) = (&q + &v * (dt / 2.0), &v + &a1 * (dt / 2.0));
        let a2 = f(&q2, &v2);
        let (q3, v3) = (&q + &v2 * (dt / 2.0), &v + &a2 * (dt / 2.0));
        let a3 = f(&q3, &v3);
        let (q4, v4) = (&q + &v3 * dt, &v + &a3 * dt);
        let a4 = f(&q4, &v4);
        q += (&v + &v2 * 2.0 + &v3 * 2.0 + &v4) * (dt / 6.0);
        v += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
    }
    let mut data = Data::new(&model);
    let e1 = kinetic_energy(&model, &mut data, q.as_slice(), v.as_slice()).unwrap();
    assert!(
        ((e1 - e0) / e0).abs() < 1e-6,
        "energy drift {:e}",
        (e1 - e0) / e0
    );
    assert!(
        potential_energy(&model, &mut data, q.as_slice())
            .unwrap()
            .abs()
            < 1e-15
    );
}

#[test]
fn kinetic_energy_is_half_v_m_v() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let model = presets::preset("ur5e").unwrap();
    let mut data = Data::new(&model);
    let (q, v) = (random(6, &mut rng, 3.0), random(6, &mut rng, 2.0));
    let m = crba(&model, &mut data, &q).unwrap().clone();
    let vv = DVector::from_column_slice(&v);
    let expected = 0.5 * vv.dot(&(m * &vv));
    assert!((kinetic_energy(&model, &mut data, &q, &v).unwrap() - expected).abs() < 1e-12);
}

#[test]
fn bad_dynamics_input_is_a_clear_error() {
    let model = presets::preset("ur5e").unwrap();
    let mut data = Data::new(&model);
    let z = [0.0; 6];
    assert!(matches!(
        rnea(&model, &mut data, &z, &z[..5], &z),
        Err(Error::DimensionMismatch { what: "v", .. })
    ));
    let mut bad = z;
    bad[2] = f64::NAN;
    assert!(matches!(
        aba(&model, &mut data, &z, &z, &bad),
        Err(Error::NotFinite { what: "tau" })
    ));
    // Presets without published inertias are refused, not silently massless.
    let massless = presets::preset("ur5").unwrap();
    let mut data = Data::new(&massless);
    let err = crba(&massless, &mut data, &z).unwrap_err();
    assert!(err.to_string().contains("no inertial data"), "{err}");
    // A link whose inertia is not positive semi-definite is rejected when the model is built.
    let mut table = presets::table("ur5e").unwrap();
    table.joints[2].inertia = Some(Inertia::new(
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)),
    ));
    let err = table.build().unwrap_err();
    assert!(matches!(err, Error::InvalidInertia { .. }), "{err}");
}
