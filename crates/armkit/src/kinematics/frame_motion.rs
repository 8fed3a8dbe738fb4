//! The velocity and acceleration of any frame in one of the three reference frames, from the
//! joint motions of the last forward kinematics: pinocchio's `getFrameVelocity`,
//! `getFrameAcceleration` and `getFrameClassicalAcceleration`.
//!
//! With `R` = the frame's rotation in the world and `p` its origin (world coordinates):
//! - [`ReferenceFrame::Local`]: the frame's spatial motion in its own axes, linear part of its
//!   origin;
//! - [`ReferenceFrame::LocalWorldAligned`]: the same vector rotated by `R` into world axes;
//! - [`ReferenceFrame::World`]: the spatial motion in world coordinates, linear part of the body
//!   point at the world origin (`v_o = v_p − ω × p`).

use super::fk::frame_placement;
use super::jacobian::check_frame;
use super::ReferenceFrame;
use crate::model::{Data, Model};
use crate::spatial::Motion;
use crate::Error;

/// Expresses `motion` (of the frame's parent joint, in that joint's frame) for `frame`.
fn express(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
    joint_motion: impl Fn(usize) -> Motion,
) -> Result<Motion, Error> {
    check_frame(model, frame)?;
    let f = &model.frames[frame];
    let Some(j) = f.parent else {
        // Fixed to the world: it does not move.
        return Ok(Motion::zero());
    };
    let m = joint_motion(j);
    Ok(match reference {
        ReferenceFrame::World => data.joint_placements[j].act_motion(&m),
        ReferenceFrame::Local => f.placement.act_inv_motion(&m),
        ReferenceFrame::LocalWorldAligned => {
            let local = f.placement.act_inv_motion(&m);
            let r = frame_placement(model, data, frame).rotation;
            Motion::new(r * local.linear, r * local.angular)
        }
    })
}

/// The spatial velocity of `frame` [m/s, rad/s] in `reference`, from `data.velocities` and
/// `data.joint_placements` (after [`super::forward_kinematics_velocity`] or
/// [`super::forward_kinematics_acceleration`]). In `Local` and `LocalWorldAligned` the linear
/// part is the velocity of the frame origin. Allocation-free.
pub fn frame_velocity(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
) -> Result<Motion, Error> {
    express(model, data, frame, reference, |j| data.velocities[j])
}

/// The spatial acceleration of `frame` [m/s², rad/s²] in `reference`, from
/// `data.accelerations` (after [`super::forward_kinematics_acceleration`]). Its linear part is
/// the derivative of the spatial velocity, not the acceleration of a point: for that, see
/// [`frame_classical_acceleration`]. Allocation-free.
pub fn frame_acceleration(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
) -> Result<Motion, Error> {
    express(model, data, frame, reference, |j| data.accelerations[j])
}

/// The classical acceleration of `frame` [m/s², rad/s²] in `reference`: the spatial
/// acceleration with `ω × v` added to its linear part (both from `reference`), as pinocchio's
/// `getFrameClassicalAcceleration`. In `Local` and `LocalWorldAligned` the linear part is the
/// acceleration of the frame origin (in frame or world axes); in `World` it is that of the
/// world-origin point moving with the body. After [`super::forward_kinematics_acceleration`].
/// Allocation-free.
pub fn frame_classical_acceleration(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
) -> Result<Motion, Error> {
    let vel = frame_velocity(model, data, frame, reference)?;
    let mut acc = frame_acceleration(model, data, frame, reference)?;
    acc.linear += vel.angular.cross(&vel.linear);
    Ok(acc)
}
