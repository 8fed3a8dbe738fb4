//! The centre of mass of the robot, its velocity and its Jacobian: pinocchio's `centerOfMass`
//! and `jacobianCenterOfMass`.
//!
//! The bodies counted are those of the moving joints (links merged into them by fixed joints
//! included). Bodies fixed to the world (a URDF base link) are not, as in pinocchio, whose
//! `data.mass[0]` and `computeTotalMass` start at joint 1 and leave `model.inertias[0]` (the
//! universe) out: for the UR5 URDF that is 16.9939 kg without the 4 kg base link.

use nalgebra::{Matrix3xX, Vector3};

use super::check_inputs;
use crate::kinematics::{forward_kinematics, forward_kinematics_velocity, world_axis};
use crate::model::JointKind;
use crate::{Data, Error, Model};

/// The total mass of the moving bodies \[kg\], refused when not positive.
fn total_mass(model: &Model, data: &Data) -> Result<f64, Error> {
    let mass: f64 = data.bodies.iter().map(|b| b.mass).sum();
    if mass > 0.0 {
        Ok(mass)
    } else {
        Err(Error::InvalidModel {
            reason: format!(
                "model '{}' has no mass on its moving bodies: no centre of mass",
                model.name
            ),
        })
    }
}

/// `Σ m_i·c_i` [kg·m] in world coordinates, from the current joint placements.
fn world_first_moment(data: &Data) -> Vector3<f64> {
    data.bodies
        .iter()
        .zip(&data.joint_placements)
        .map(|(b, t)| t.rotation * b.first_moment + b.mass * t.translation)
        .sum()
}

/// Computes forward kinematics and the centre of mass \[m\] in world coordinates into
/// `data.com`. Allocation-free.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    let mass = total_mass(model, data)?;
    forward_kinematics(model, data, q)?;
    data.com = world_first_moment(data) / mass;
    Ok(data.com)
}

/// Computes forward kinematics with velocities, the centre of mass \[m\] into `data.com` and its
/// velocity [m/s] (world coordinates) into `data.com_velocity`, which it returns:
/// `Σ m_i·(v_i + ω_i × c_i) / m` over the bodies. Allocation-free.
pub fn center_of_mass_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<Vector3<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v)])?;
    let mass = total_mass(model, data)?;
    forward_kinematics_velocity(model, data, q, v)?;
    data.com = world_first_moment(data) / mass;
    let momentum: Vector3<f64> = data
        .bodies
        .iter()
        .zip(&data.joint_placements)
        .zip(&data.velocities)
        .map(|((b, t), m)| t.rotation * (b.mass * m.linear + m.angular.cross(&b.first_moment)))
        .sum();
    data.com_velocity = momentum / mass;
    Ok(data.com_velocity)
}

/// Computes forward kinematics, the centre of mass into `data.com` and the 3 × nv Jacobian of
/// the centre of mass into `data.com_jacobian` (world axes, `ċ = J·v`): column `j` is
/// `a_j × (c_j − p_j)·m_j / m` for a revolute joint with world axis `a_j` at `p_j` whose subtree
/// has mass `m_j` and centre of mass `c_j`, and `a_j·m_j / m` for a prismatic one.
/// Allocation-free.
pub fn jacobian_center_of_mass<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a Matrix3xX<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    let mass = total_mass(model, data)?;
    forward_kinematics(model, data, q)?;
    for (i, (b, t)) in data.bodies.iter().zip(&data.joint_placements).enumerate() {
        data.scratch.subtree_mass[i] = b.mass;
        data.scratch.subtree_moment[i] = t.rotation * b.first_moment + b.mass * t.translation;
    }
    // Joints are numbered parents first: accumulate the subtrees from the tips.
    for (i, joint) in model.joints.iter().enumerate().rev() {
        if let Some(p) = joint.parent {
            data.scratch.subtree_mass[p] += data.scratch.subtree_mass[i];
            let moment = data.scratch.subtree_moment[i];
            data.scratch.subtree_moment[p] += moment;
        }
    }
    let mut com_moment = Vector3::zeros();
    for (j, joint) in model.joints.iter().enumerate() {
        let t = &data.joint_placements[j];
        let a = world_axis(&t.rotation, &joint.axis);
        let (m_j, s_j) = (data.scratch.subtree_mass[j], data.scratch.subtree_moment[j]);
        let column = match joint.kind {
            JointKind::Prismatic => a * m_j,
            JointKind::Revolute | JointKind::Continuous => a.cross(&(s_j - m_j * t.translation)),
        } / mass;
        data.com_jacobian.set_column(j, &column);
        if joint.parent.is_none() {
            com_moment += s_j;
        }
    }
    data.com = com_moment / mass;
    Ok(&data.com_jacobian)
}
