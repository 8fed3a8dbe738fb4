//! Generalised gravity `g(q)` and nonlinear effects `C(q, v)·v + g(q)`, by RNEA with the
//! vanishing terms skipped.

use nalgebra::DVector;

use super::check_inputs;
use crate::kinematics::joint_local_placement;
use crate::spatial::Motion;
use crate::{Data, Error, Model};

/// Generalised gravity `g(q) = rnea(q, 0, 0)` [N·m or N] into `data.gravity`. Allocation-free.
pub fn gravity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    let base_acceleration = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for (i, joint) in model.joints.iter().enumerate() {
        let local = joint_local_placement(joint, q[i]);
        data.local_placements[i] = local;
        // Without velocity, only the linear part of the base acceleration propagates.
        let ai = match joint.parent {
            Some(p) => local.act_inv_motion(&data.accelerations[p]),
            None => local.act_inv_motion(&base_acceleration),
        };
        data.accelerations[i] = ai;
        data.forces[i] = data.bodies[i].mul(&ai);
    }
    backward(model, data, Target::Gravity);
    Ok(&data.gravity)
}

/// Nonlinear effects `C(q, v)·v + g(q) = rnea(q, v, 0)` [N·m or N] into `data.tau`.
/// Allocation-free.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v)])?;
    let base_acceleration = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for (i, joint) in model.joints.iter().enumerate() {
        let local = joint_local_placement(joint, q[i]);
        data.local_placements[i] = local;
        let vj = data.subspaces[i] * v[i];
        let (vi, ai) = match joint.parent {
            Some(p) => (
                local.act_inv_motion(&data.velocities[p]) + vj,
                local.act_inv_motion(&data.accelerations[p]),
            ),
            None => (vj, local.act_inv_motion(&base_acceleration)),
        };
        let ai = ai + vi.cross(&vj);
        data.velocities[i] = vi;
        data.accelerations[i] = ai;
        let body = &data.bodies[i];
        data.forces[i] = body.mul(&ai) + vi.cross_force(&body.mul(&vi));
    }
    backward(model, data, Target::Tau);
    Ok(&data.tau)
}

enum Target {
    Gravity,
    Tau,
}

fn backward(model: &Model, data: &mut Data, target: Target) {
    for i in (0..model.nv()).rev() {
        let f = data.forces[i];
        let t = data.subspaces[i].dot(&f);
        match target {
            Target::Gravity => data.gravity[i] = t,
            Target::Tau => data.tau[i] = t,
        }
        if let Some(p) = model.joints[i].parent {
            let fp = data.local_placements[i].act_force(&f);
            data.forces[p] += fp;
        }
    }
}
