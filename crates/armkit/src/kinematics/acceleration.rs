//! Forward kinematics to second order: the spatial velocity and acceleration of every joint
//! frame for `(q, v, a)`, as pinocchio's `forwardKinematics(model, data, q, v, a)`
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §5.3, the forward pass of RNEA).

use super::fk::{forward_kinematics, local_placements};
use crate::error::check_vector;
use crate::model::{Data, Model};
use crate::Error;

/// Computes `world_t_joint` into `data.joint_placements`, and each joint frame's spatial
/// velocity into `data.velocities` [m/s, rad/s] and spatial acceleration into
/// `data.accelerations` [m/s², rad/s²], both in that joint's own frame (linear parts: of the
/// body point at the frame origin). `q` [rad or m], `v` [rad/s or m/s], `a` [rad/s² or m/s²].
///
/// `v_i = iXp·v_p + S_i·v[i]` and `a_i = iXp·a_p + S_i·a[i] + v_i × S_i·v[i]`. The spatial
/// acceleration is not the acceleration of the frame origin; see
/// [`super::frame_classical_acceleration`]. No gravity is included. Allocation-free.
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<(), Error> {
    check_vector("v", v, model.nv())?;
    check_vector("a", a, model.nv())?;
    forward_kinematics(model, data, q)?;
    local_placements(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let s = data.subspaces[i];
        let own_v = s * v[i];
        let own_a = s * a[i];
        let (vel, acc) = match joint.parent {
            Some(p) => {
                let x = &data.local_placements[i];
                let vel = x.act_inv_motion(&data.velocities[p]) + own_v;
                let acc = x.act_inv_motion(&data.accelerations[p]) + own_a + vel.cross(&own_v);
                (vel, acc)
            }
            // v_i = S·v[i], so v_i × S·v[i] = 0.
            None => (own_v, own_a),
        };
        data.velocities[i] = vel;
        data.accelerations[i] = acc;
    }
    Ok(())
}
