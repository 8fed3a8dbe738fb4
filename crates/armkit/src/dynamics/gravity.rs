//! Generalised gravity `g(q)` and nonlinear effects `C(q, v)·v + g(q)` (RNEA with `a = 0`).

use nalgebra::DVector;

use super::check_inputs;
use crate::kinematics::{forward_kinematics, local_placements};
use crate::model::JointKind;
use crate::spatial::Motion;
use crate::{Data, Error, Model};

/// Generalised gravity `g(q) = rnea(q, 0, 0)` [N·m or N] into `data.gravity`. Allocation-free.
///
/// Computed in world coordinates from subtree masses and first moments: with `M_i` and `H_i` the
/// mass and `Σ m_k·c_k` of the subtree below joint `i`, a revolute joint holds
/// `g_i = a_i · ((H_i − M_i·p_i) × (−g))` and a prismatic one `g_i = a_i · (M_i·(−g))`.
pub fn gravity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    forward_kinematics(model, data, q)?;
    let n = model.nv();
    for i in 0..n {
        let world = &data.joint_placements[i];
        let body = &data.bodies[i];
        // Subtree mass in composites[i].mass, world first moment in composites[i].first_moment.
        data.composites[i].mass = body.mass;
        data.composites[i].first_moment =
            crate::spatial::mat3_vec(&world.rotation, &body.first_moment)
                + world.translation * body.mass;
    }
    let up = -model.gravity;
    for i in (0..n).rev() {
        let joint = &model.joints[i];
        let world = &data.joint_placements[i];
        let sub = data.composites[i];
        let axis = world.act_motion(&data.subspaces[i]);
        data.gravity[i] = match joint.kind {
            JointKind::Prismatic => axis.linear.dot(&(up * sub.mass)),
            _ => axis
                .angular
                .dot(&(sub.first_moment - world.translation * sub.mass).cross(&up)),
        };
        if let Some(p) = joint.parent {
            data.composites[p].mass += sub.mass;
            data.composites[p].first_moment += sub.first_moment;
        }
    }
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
    local_placements(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[i];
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
    backward(model, data);
    Ok(&data.tau)
}

fn backward(model: &Model, data: &mut Data) {
    for i in (0..model.nv()).rev() {
        let f = data.forces[i];
        data.tau[i] = data.subspaces[i].dot(&f);
        if let Some(p) = model.joints[i].parent {
            let fp = data.local_placements[i].act_force(&f);
            data.forces[p] += fp;
        }
    }
}
