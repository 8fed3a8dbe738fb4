//! Forward kinematics: the placement of every joint frame for a configuration `q`.

use nalgebra::{Matrix3, Vector3};

use crate::model::{Axis, Data, Joint, JointKind, Model};
use crate::spatial::trig::sin_cos_slice;
use crate::spatial::{so3, Motion, Se3};
use crate::Error;

/// `parent_t_joint` for the joint value `q` [rad or m]: the fixed placement followed by the
/// joint motion about (or along) its axis.
#[inline(always)]
pub fn joint_local_placement(joint: &Joint, q: f64) -> Se3 {
    let (s, c) = crate::spatial::trig::sin_cos(q);
    local_from_sin_cos(joint, q, s, c)
}

/// [`joint_local_placement`] with `s = sin q`, `c = cos q` already known.
#[inline(always)]
fn local_from_sin_cos(joint: &Joint, q: f64, s: f64, c: f64) -> Se3 {
    let p = &joint.placement;
    match joint.kind {
        JointKind::Prismatic => Se3::new(
            p.rotation,
            p.translation + p.rotation * (joint.axis.vector() * q),
        ),
        JointKind::Revolute | JointKind::Continuous => {
            let r = &p.rotation;
            let rotation = match joint.axis {
                // R·Rx(q): columns (r0, c·r1 + s·r2, −s·r1 + c·r2)
                Axis::X => {
                    let (c1, c2) = (r.column(1), r.column(2));
                    Matrix3::from_columns(&[r.column(0).into(), c * c1 + s * c2, c * c2 - s * c1])
                }
                // R·Ry(q): columns (c·r0 − s·r2, r1, s·r0 + c·r2)
                Axis::Y => {
                    let (c0, c2) = (r.column(0), r.column(2));
                    Matrix3::from_columns(&[c * c0 - s * c2, r.column(1).into(), s * c0 + c * c2])
                }
                // R·Rz(q): columns (c·r0 + s·r1, −s·r0 + c·r1, r2)
                Axis::Z => {
                    let (c0, c1) = (r.column(0), r.column(1));
                    Matrix3::from_columns(&[c * c0 + s * c1, c * c1 - s * c0, r.column(2).into()])
                }
                Axis::Other(a) => r * so3::exp(&(a * q)),
            };
            Se3::new(rotation, p.translation)
        }
    }
}

/// Computes `world_t_joint` of every joint into `data.joint_placements`. Allocation-free.
pub fn forward_kinematics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a [Se3], Error> {
    model.check_q(q)?;
    let n = model.nv();
    sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
    for (i, joint) in model.joints.iter().enumerate() {
        let (s, c) = (data.sin[i], data.cos[i]);
        data.joint_placements[i] = match joint.parent {
            Some(p) if model.translation_only[i] => {
                turned(&data.joint_placements[p], joint, q[i], s, c)
            }
            Some(p) => data.joint_placements[p].compose(&local_from_sin_cos(joint, q[i], s, c)),
            None => local_from_sin_cos(joint, q[i], s, c),
        };
    }
    Ok(&data.joint_placements)
}

/// Fills `data.local_placements` (`parent_t_joint` for `q`, already checked). Allocation-free.
#[inline]
pub(crate) fn local_placements(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.nv();
    sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
    for (i, joint) in model.joints.iter().enumerate() {
        data.local_placements[i] = local_from_sin_cos(joint, q[i], data.sin[i], data.cos[i]);
    }
}

/// `parent · local` when the joint placement has no rotation: a revolute joint about a
/// coordinate axis then only mixes two of the parent's axes (12 products instead of 27).
#[inline(always)]
fn turned(parent: &Se3, joint: &Joint, q: f64, s: f64, c: f64) -> Se3 {
    let (a, b) = match (joint.kind, joint.axis) {
        (JointKind::Prismatic, _) | (_, Axis::Other(_)) => {
            return parent.compose(&local_from_sin_cos(joint, q, s, c))
        }
        (_, Axis::X) => (1, 2),
        (_, Axis::Y) => (2, 0),
        (_, Axis::Z) => (0, 1),
    };
    let r = &parent.rotation;
    let translation =
        crate::spatial::mat3_vec(r, &joint.placement.translation) + parent.translation;
    let (ca, cb) = (r.column(a), r.column(b));
    let mut rotation = *r;
    rotation.set_column(a, &(c * ca + s * cb));
    rotation.set_column(b, &(c * cb - s * ca));
    Se3::new(rotation, translation)
}

/// Forward kinematics with velocities: also fills `data.velocities` with each joint frame's
/// spatial velocity expressed in that frame (linear part: velocity of the frame origin).
pub fn forward_kinematics_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<(), Error> {
    crate::error::check_vector("v", v, model.nv())?;
    forward_kinematics(model, data, q)?;
    for (i, joint) in model.joints.iter().enumerate() {
        let own = data.subspaces[i] * v[i];
        data.velocities[i] = match joint.parent {
            Some(p) => joint_local_placement(joint, q[i]).act_inv_motion(&data.velocities[p]) + own,
            None => own,
        };
    }
    Ok(())
}

/// `world_t_frame` for a frame, from the joint placements of the last forward kinematics.
#[inline]
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Se3 {
    let f = &model.frames[frame];
    match f.parent {
        Some(j) => data.joint_placements[j].compose(&f.placement),
        None => f.placement,
    }
}

/// Fills `data.frame_placements` for every named frame (after forward kinematics).
pub fn update_frame_placements(model: &Model, data: &mut Data) {
    for i in 0..model.frames.len() {
        data.frame_placements[i] = frame_placement(model, data, i);
    }
}

/// The velocity of a joint frame's origin in world axes and its angular velocity, from
/// `data.velocities` (body frame) and `data.joint_placements`.
pub(crate) fn world_velocity(data: &Data, joint: usize) -> (Vector3<f64>, Vector3<f64>) {
    let r = &data.joint_placements[joint].rotation;
    let m: &Motion = &data.velocities[joint];
    (r * m.linear, r * m.angular)
}
