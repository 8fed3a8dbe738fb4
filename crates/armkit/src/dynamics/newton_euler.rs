//! The explicit Newton–Euler recursion in link frames, as in Craig, *Introduction to Robotics*
//! (3rd ed., §6.5, eqs. 6.45–6.53), for serial chains whose joints act about their frame's z
//! axis (every model built from a DH or modified-DH table).
//!
//! Outward, for each link `i+1` (with `R = ⁱR_{i+1}`, `P = ⁱP_{i+1}`, `Z` the joint axis):
//! `ω_{i+1} = Rᵀω_i + θ̇Z`, `ω̇_{i+1} = Rᵀω̇_i + Rᵀω_i × θ̇Z + θ̈Z`,
//! `v̇_{i+1} = Rᵀ(ω̇_i × P + ω_i × (ω_i × P) + v̇_i)`, `v̇_c = ω̇ × P_c + ω × (ω × P_c) + v̇`,
//! `F = m·v̇_c`, `N = I_c·ω̇ + ω × I_c·ω` with the inertia `I_c` **about the centre of mass**, in
//! link-frame axes. Inward: `f_i = R·f_{i+1} + F_i`,
//! `n_i = N_i + R·n_{i+1} + P_c × F_i + P × R·f_{i+1}` (the `P_c × F_i` term moves `F_i` from
//! the centre of mass to the frame origin), `τ_i = n_i·Z` (prismatic: `f_i·Z`).
//! Gravity enters as the base acceleration `v̇_0 = −g`.

use nalgebra::{DVector, Vector3};

use super::check_inputs;
use crate::kinematics::local_placements;
use crate::model::{Axis, JointKind};
use crate::spatial::Force;
use crate::{Data, Error, Model};

/// Joint torques [N·m or N] into `data.tau`. `tip_wrench` is the wrench `(f_{n+1}, n_{n+1})` the
/// end effector exerts on the environment, expressed in the `flange` frame (the tip frame when the
/// model has no `flange`), moment about that frame's origin. Allocation-free.
pub fn newton_euler<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tip_wrench: Option<&Force>,
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    for (i, j) in model.joints.iter().enumerate() {
        if j.parent != i.checked_sub(1) || j.axis != Axis::Z {
            return Err(Error::InvalidModel {
                reason: format!(
                    "newton_euler needs a serial chain acting about z (a DH model); joint '{}' is not",
                    j.name
                ),
            });
        }
    }
    if let Some(w) = tip_wrench {
        if w.linear
            .iter()
            .chain(w.angular.iter())
            .any(|x| !x.is_finite())
        {
            return Err(Error::NotFinite { what: "tip wrench" });
        }
    }
    let n = model.nv();
    let z = Vector3::z();
    let (mut w, mut wd, mut vd) = (Vector3::zeros(), Vector3::zeros(), -model.gravity);
    // Outward: store ω, ω̇ in velocities[i].angular / accelerations[i].angular, v̇ in
    // accelerations[i].linear, and F_i, N_i in forces[i].
    local_placements(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[i];
        let rt = local.rotation.transpose();
        let p = &local.translation;
        let vd_next = rt * (wd.cross(p) + w.cross(&w.cross(p)) + vd);
        let w_in = rt * w;
        let wd_in = rt * wd;
        (w, wd, vd) = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => (
                w_in + z * v[i],
                wd_in + w_in.cross(&(z * v[i])) + z * a[i],
                vd_next,
            ),
            JointKind::Prismatic => (
                w_in,
                wd_in,
                vd_next + 2.0 * w_in.cross(&(z * v[i])) + z * a[i],
            ),
        };
        let inertia = &model.inertias[i];
        let pc = &inertia.com;
        let vdc = wd.cross(pc) + w.cross(&w.cross(pc)) + vd;
        let f = inertia.mass * vdc;
        let ic = &inertia.inertia_com;
        let moment = ic * wd + w.cross(&(ic * w));
        data.velocities[i].angular = w;
        data.forces[i] = Force::new(f, moment);
    }
    // Inward, starting from the tool wrench moved into the last joint frame.
    let (mut f_next, mut n_next) = match tip_wrench {
        Some(wrench) => {
            let flange = model.frame_id("flange").unwrap_or(model.tip_frame);
            let moved = model.frames[flange].placement.act_force(wrench);
            (moved.linear, moved.angular)
        }
        None => (Vector3::zeros(), Vector3::zeros()),
    };
    let mut next_local: Option<crate::spatial::Se3> = None;
    for i in (0..n).rev() {
        let (rf, rn, p) = match &next_local {
            Some(t) => (t.rotation * f_next, t.rotation * n_next, t.translation),
            None => (f_next, n_next, Vector3::zeros()),
        };
        let big_f = data.forces[i].linear;
        let big_n = data.forces[i].angular;
        let pc = &model.inertias[i].com;
        let f = rf + big_f;
        let moment = big_n + rn + pc.cross(&big_f) + p.cross(&rf);
        data.tau[i] = match model.joints[i].kind {
            JointKind::Prismatic => f.z,
            _ => moment.z,
        };
        f_next = f;
        n_next = moment;
        next_local = Some(data.local_placements[i]);
    }
    Ok(&data.tau)
}
