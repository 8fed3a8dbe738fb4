//! Joint friction in the dynamics: the torque `τ_f,i = damping_i·v_i + friction_i·sign(v_i)`
//! (viscous plus Coulomb, [`crate::model::JointDynamics`]) that each joint loses to friction.
//!
//! With friction, the motor torque that produces `a` is `τ = RNEA(q, v, a) + τ_f(v)`
//! ([`rnea_with_friction`]) and a motor torque `τ` produces `a = ABA(q, v, τ − τ_f(v))`
//! ([`aba_with_friction`]), so the two invert each other. `sign(0) = 0`: a joint at rest feels
//! no Coulomb friction here (there is no stiction model); the simulator smooths `sign` with
//! `tanh(v / v_s)` so that its integrator sees a continuous right-hand side.

use nalgebra::DVector;

use super::check_inputs;
use crate::{Data, Error, Model};

/// The friction torques `τ_f(v)` [N·m or N] into `out` (one per joint).
pub fn friction_torques(model: &Model, v: &[f64], out: &mut [f64]) -> Result<(), Error> {
    crate::error::check_vector("v", v, model.nv())?;
    if out.len() != model.nv() {
        return Err(Error::DimensionMismatch {
            what: "friction torques",
            expected: model.nv(),
            actual: out.len(),
        });
    }
    for ((o, j), &vi) in out.iter_mut().zip(&model.joints).zip(v) {
        *o = j.dynamics.friction_torque(vi);
    }
    Ok(())
}

/// Joint torques [N·m or N] that produce `a` at `(q, v)` against friction:
/// [`super::rnea`] plus `τ_f(v)`, into `data.tau`. Allocation-free.
pub fn rnea_with_friction<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    super::rnea::run(model, data, q, v, a, None);
    for ((t, j), &vi) in data.tau.iter_mut().zip(&model.joints).zip(v) {
        *t += j.dynamics.friction_torque(vi);
    }
    Ok(&data.tau)
}

/// Joint accelerations [rad/s² or m/s²] for motor torques `tau` against friction:
/// [`super::aba`] of `τ − τ_f(v)`, into `data.ddq`. Allocation-free.
pub fn aba_with_friction<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("tau", tau)])?;
    let mut net = std::mem::take(&mut data.derivatives.joint_vector);
    for (((n, j), &vi), &t) in net.iter_mut().zip(&model.joints).zip(v).zip(tau) {
        *n = t - j.dynamics.friction_torque(vi);
    }
    super::aba::run(model, data, q, v, &net, None);
    data.derivatives.joint_vector = net;
    Ok(&data.ddq)
}
