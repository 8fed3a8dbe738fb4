//! Force control: wrench processing, admittance control, hybrid force/position control, safety
//! limits, the Cartesian-to-joint mapping and the driver interface of the real-time loop.
//!
//! One cycle of a controller, at the driver's fixed period `T` \[s\]:
//!
//! ```text
//! Driver::read ─► WrenchProcessor::process ─► SafetyMonitor::check ─► AdmittanceController::step
//!      ▲            (bias, tool gravity,         (force/torque limits,     or HybridController::step
//!      │             low-pass, deadband,          watchdog)                   │ world_t_goal
//!      │             control frame)                                           ▼
//! Driver::write ◄── JointLimiter::clamp ◄── CartesianToJoint::solve ◄── limit_pose_step
//! ```
//!
//! The controllers output a Cartesian goal pose (`world_t_goal` of the tool frame); a
//! [`CartesianToJoint`] maps it to joint positions. [`DlsStep`] is the damped-least-squares
//! Jacobian step; an analytic IK solver can implement the same trait. Every `step`, `process`,
//! `check`, `solve` and `clamp` allocates nothing: all buffers are sized by the constructors.
//!
//! Conventions: SI units, 6-D vectors linear first ([N, N·m], [m/s, rad/s]); wrenches are the
//! wrench the environment applies to the tool, unless a name says otherwise.

mod admittance;
mod cartesian_to_joint;
mod driver;
mod error;
mod hybrid;
mod limits;
mod wrench;

pub use admittance::{AdmittanceController, AdmittanceParams};
pub use cartesian_to_joint::{pose_error, CartesianToJoint, DlsStep};
pub use driver::{CommandMode, Driver, JointCommand, RobotState};
pub use error::ControlError;
pub use hybrid::{ContactState, HybridController, HybridParams, HybridTarget, Selection};
pub use limits::{limit_pose_step, JointLimiter, SafetyLimits, SafetyMonitor, StopReason};
pub use wrench::{WrenchConfig, WrenchProcessor};

/// The frame in which a controller takes its wrench and expresses its motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ControlFrame {
    /// Base (world) axes, at the tool point.
    Base,
    /// The tool's own axes (of the current goal pose), at the tool point.
    Tool,
}

/// Fails with [`ControlError::NotFinite`] unless every entry is finite.
pub(crate) fn check_finite<'a>(
    what: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), ControlError> {
    if values.into_iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ControlError::NotFinite { what })
    }
}

/// Fails with [`ControlError::InvalidParameter`] unless `value` is finite and `value > 0`
/// (or `value >= 0` when `allow_zero`).
pub(crate) fn check_positive(
    name: &'static str,
    axis: Option<usize>,
    value: f64,
    allow_zero: bool,
) -> Result<(), ControlError> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(())
    } else {
        Err(ControlError::InvalidParameter {
            name,
            axis,
            value,
            reason: if allow_zero {
                "must be finite and non-negative"
            } else {
                "must be finite and positive"
            },
        })
    }
}
