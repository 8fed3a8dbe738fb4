//! Forward kinematics and Jacobians.

mod fk;
mod jacobian;

pub(crate) use fk::local_placements;
pub use fk::{
    forward_kinematics, forward_kinematics_velocity, frame_placement, joint_local_placement,
    update_frame_placements,
};
pub(crate) use jacobian::world_axis;
pub use jacobian::{frame_jacobian, frame_jacobian_time_variation, ReferenceFrame};
