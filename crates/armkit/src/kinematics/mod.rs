//! Forward kinematics, frame velocities and accelerations, and Jacobians.

mod acceleration;
mod fk;
mod frame_motion;
mod jacobian;

pub use acceleration::forward_kinematics_acceleration;
pub(crate) use fk::local_placements;
pub use fk::{
    forward_kinematics, forward_kinematics_velocity, frame_placement, joint_local_placement,
    update_frame_placements,
};
pub use frame_motion::{frame_acceleration, frame_classical_acceleration, frame_velocity};
pub(crate) use jacobian::world_axis;
pub use jacobian::{frame_jacobian, frame_jacobian_time_variation, ReferenceFrame};
