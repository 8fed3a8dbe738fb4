//! Kinetic and potential energy.

use super::check_inputs;
use crate::kinematics::{forward_kinematics, forward_kinematics_velocity};
use crate::{Data, Error, Model};

/// Kinetic energy `½·vᵀ·M(q)·v` \[J\], summed over bodies as `½·v_iᵀ·I_i·v_i`, plus the
/// rotors' `½·armature_i·v_i²`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64, Error> {
    check_inputs(model, &[("q", q), ("v", v)])?;
    forward_kinematics_velocity(model, data, q, v)?;
    Ok((0..model.nv())
        .map(|i| {
            let vi = &data.velocities[i];
            0.5 * vi.dot(&data.bodies[i].mul(vi))
                + 0.5 * model.joints[i].dynamics.armature * v[i] * v[i]
        })
        .sum())
}

/// Potential energy in the gravity field, `−Σ m_i·g·c_i` \[J\] (zero at the base origin).
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64, Error> {
    check_inputs(model, &[("q", q)])?;
    forward_kinematics(model, data, q)?;
    Ok((0..model.nv())
        .map(|i| {
            let t = &data.joint_placements[i];
            let b = &data.bodies[i];
            -model
                .gravity
                .dot(&(t.rotation * b.first_moment + b.mass * t.translation))
        })
        .sum())
}
