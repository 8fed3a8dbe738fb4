//! Force control: wrench processing, admittance control, hybrid force/position control, safety
//! limits and the fault monitor, the Cartesian-to-joint mapping and the driver interface of the
//! real-time loop.
//!
//! One cycle of a controller, at the driver's fixed period `T` \[s\]:
//!
//! ```text
//! Driver::read ─► FaultMonitor::check_sample ─► WrenchProcessor::process ─► FaultMonitor::check_wrench
//!      ▲           (e-stop, NaN, saturation,      (bias, tool gravity,        (force/torque limits,
//!      │            stale sample, encoders)        low-pass, deadband)          watchdog)
//!      │                                                                            │
//!      │                              AdmittanceController::step or HybridController::step
//!      │                                                                            │ world_t_goal
//!      │                                                                            ▼
//!      │                    limit_pose_step ◄──────────────── FaultMonitor::check_goal (workspace)
//!      │                           │
//!      │                           ▼
//! Driver::write ◄── FaultMonitor::check_command ◄── JointLimiter::clamp ◄── CartesianToJoint::solve
//!                   (NaN, joint limits, velocity)
//! ```
//!
//! Each check of the [`FaultMonitor`] yields a [`Reaction`]: proceed, filter, hold the last
//! safe command, ramp to zero velocity, or a protective stop with its [`StopReason`].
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
mod fault_monitor;
mod hybrid;
mod limits;
mod reaction;
mod wrench;

pub use admittance::{AdmittanceController, AdmittanceParams};
pub use cartesian_to_joint::{pose_error, CartesianToJoint, DlsStep};
pub use driver::{CommandMode, Driver, JointCommand, RobotState};
pub use error::ControlError;
pub use fault_monitor::{FaultLimits, FaultMonitor};
pub use hybrid::{ContactState, HybridController, HybridParams, HybridTarget, Selection};
pub use limits::{limit_pose_step, JointLimiter, SafetyLimits, SafetyMonitor, StopReason};
pub use reaction::{Anomaly, Reaction};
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
