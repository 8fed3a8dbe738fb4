//! Safety: force and torque limits that trigger a protective stop, a watchdog on missed
//! cycles, Cartesian and joint velocity limits, and the clamping of commands before they are
//! written.

use nalgebra::{Vector3, Vector6};

use super::{check_finite, check_positive, ControlError};
use crate::spatial::{so3, Se3};
use crate::Model;

/// Why a [`SafetyMonitor`] stopped the arm.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum StopReason {
    /// The external force exceeded its limit.
    ForceLimit {
        /// Norm of the measured force \[N\].
        force: f64,
        /// The limit \[N\].
        limit: f64,
    },
    /// The external torque exceeded its limit.
    TorqueLimit {
        /// Norm of the measured torque [N·m].
        torque: f64,
        /// The limit [N·m].
        limit: f64,
    },
    /// Too many consecutive cycles ended without a command (a stalled loop).
    Watchdog {
        /// Consecutive missed cycles.
        missed: u64,
        /// The limit.
        limit: u64,
    },
    /// The wrench was not a number (a failed sensor).
    SensorFault,
    /// A force/torque axis read at or beyond the sensor's range: the true load is unknown.
    SensorSaturated {
        /// Sensor axis (0–5: fx, fy, fz, τx, τy, τz).
        axis: usize,
        /// The reading [N or N·m].
        value: f64,
        /// The range [N or N·m].
        range: f64,
    },
    /// The force/torque sensor delivered no new sample for too long.
    SensorTimeout {
        /// Consecutive cycles without a new sample.
        cycles: u64,
        /// The limit.
        limit: u64,
    },
    /// A joint's measured position jumped implausibly in consecutive samples.
    EncoderFault {
        /// The joint.
        joint: usize,
        /// Distance from the predicted position \[rad\].
        jump: f64,
    },
    /// A command would move a joint faster than its velocity limit.
    JointVelocityLimit {
        /// The joint.
        joint: usize,
        /// Commanded speed [rad/s].
        speed: f64,
        /// The limit [rad/s].
        limit: f64,
    },
    /// A command was not a number.
    CommandFault,
    /// The emergency-stop input was pressed.
    EmergencyStop,
}

impl StopReason {
    /// A short name: `force_limit`, `torque_limit`, `watchdog`, `sensor_fault`,
    /// `sensor_saturated`, `sensor_timeout`, `encoder_fault`, `joint_velocity_limit`,
    /// `command_fault`, `emergency_stop`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ForceLimit { .. } => "force_limit",
            Self::TorqueLimit { .. } => "torque_limit",
            Self::Watchdog { .. } => "watchdog",
            Self::SensorFault => "sensor_fault",
            Self::SensorSaturated { .. } => "sensor_saturated",
            Self::SensorTimeout { .. } => "sensor_timeout",
            Self::EncoderFault { .. } => "encoder_fault",
            Self::JointVelocityLimit { .. } => "joint_velocity_limit",
            Self::CommandFault => "command_fault",
            Self::EmergencyStop => "emergency_stop",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ForceLimit { force, limit } => {
                write!(f, "force {force:.1} N above the limit {limit} N")
            }
            Self::TorqueLimit { torque, limit } => {
                write!(f, "torque {torque:.2} N·m above the limit {limit} N·m")
            }
            Self::Watchdog { missed, limit } => {
                write!(f, "{missed} consecutive missed cycles (limit {limit})")
            }
            Self::SensorFault => write!(f, "non-finite force/torque reading"),
            Self::SensorSaturated { axis, value, range } => {
                write!(
                    f,
                    "force/torque axis {axis} reads {value:.1}, at its range {range}"
                )
            }
            Self::SensorTimeout { cycles, limit } => {
                write!(
                    f,
                    "no force/torque sample for {cycles} cycles (limit {limit})"
                )
            }
            Self::EncoderFault { joint, jump } => {
                write!(f, "joint {joint} encoder jumped {jump:.3} rad repeatedly")
            }
            Self::JointVelocityLimit {
                joint,
                speed,
                limit,
            } => write!(
                f,
                "command moves joint {joint} at {speed:.2} rad/s, above its limit {limit:.2} rad/s"
            ),
            Self::CommandFault => write!(f, "non-finite joint command"),
            Self::EmergencyStop => write!(f, "emergency stop pressed"),
        }
    }
}

/// Limits of a [`SafetyMonitor`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyLimits {
    /// Maximum external force \[N\].
    pub max_force: f64,
    /// Maximum external torque [N·m].
    pub max_torque: f64,
    /// Consecutive cycles without a command tolerated before the watchdog trips.
    pub max_missed_cycles: u64,
}

impl Default for SafetyLimits {
    /// 150 N, 15 N·m (ISO/TS 15066-like figures for a tool), 3 missed cycles.
    fn default() -> Self {
        Self {
            max_force: 150.0,
            max_torque: 15.0,
            max_missed_cycles: 3,
        }
    }
}

/// Checks each cycle's wrench and the driver's deadline-miss counter; the first violation
/// latches a protective stop until [`SafetyMonitor::reset`].
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyMonitor {
    limits: SafetyLimits,
    stop: Option<StopReason>,
    last_misses: Option<u64>,
    consecutive: u64,
}

impl SafetyMonitor {
    /// A monitor with `limits`.
    pub fn new(limits: SafetyLimits) -> Result<Self, ControlError> {
        check_positive("max_force", None, limits.max_force, false)?;
        check_positive("max_torque", None, limits.max_torque, false)?;
        Ok(Self {
            limits,
            stop: None,
            last_misses: None,
            consecutive: 0,
        })
    }

    /// One cycle's check of the external wrench (unfiltered, so that a spike is seen in the
    /// cycle it happens [N, N·m]) and of the driver's total deadline misses. Returns the
    /// (latched) stop reason, if any.
    pub fn check(&mut self, wrench: &Vector6<f64>, deadline_misses: u64) -> Option<StopReason> {
        if self.stop.is_some() {
            return self.stop;
        }
        let new_misses = self
            .last_misses
            .map_or(0, |last| deadline_misses.saturating_sub(last));
        self.last_misses = Some(deadline_misses);
        self.consecutive = if new_misses > 0 {
            self.consecutive + new_misses
        } else {
            0
        };
        let force = wrench.fixed_rows::<3>(0).norm();
        let torque = wrench.fixed_rows::<3>(3).norm();
        self.stop = if !(force.is_finite() && torque.is_finite()) {
            Some(StopReason::SensorFault)
        } else if force > self.limits.max_force {
            Some(StopReason::ForceLimit {
                force,
                limit: self.limits.max_force,
            })
        } else if torque > self.limits.max_torque {
            Some(StopReason::TorqueLimit {
                torque,
                limit: self.limits.max_torque,
            })
        } else if self.consecutive > self.limits.max_missed_cycles {
            Some(StopReason::Watchdog {
                missed: self.consecutive,
                limit: self.limits.max_missed_cycles,
            })
        } else {
            None
        };
        self.stop
    }

    /// The latched stop, if any.
    pub fn stopped(&self) -> Option<StopReason> {
        self.stop
    }

    /// Clears a latched stop (after the operator acknowledged it).
    pub fn reset(&mut self) {
        self.stop = None;
        self.last_misses = None;
        self.consecutive = 0;
    }
}

/// Limits the motion from `previous` to `goal` in one cycle of `period` \[s\] to `max_linear`
/// [m/s] of the frame origin and `max_angular` [rad/s], scaling both parts by the same factor
/// so that the path keeps its direction. Returns whether it clamped.
pub fn limit_pose_step(
    previous: &Se3,
    goal: &mut Se3,
    period: f64,
    max_linear: f64,
    max_angular: f64,
) -> bool {
    let dp: Vector3<f64> = goal.translation - previous.translation;
    let dr = so3::log(&(goal.rotation * previous.rotation.transpose()));
    let scale = (max_linear * period / dp.norm())
        .min(max_angular * period / dr.norm())
        .min(1.0);
    if scale < 1.0 {
        goal.translation = previous.translation + dp * scale;
        goal.rotation = so3::exp(&(dr * scale)) * previous.rotation;
        true
    } else {
        false
    }
}

/// Clamps joint position commands to the position limits and to the velocity limits of each
/// joint, before they are written. Allocation-free after construction.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimiter {
    lower: Vec<f64>,
    upper: Vec<f64>,
    max_velocity: Vec<f64>,
}

impl JointLimiter {
    /// The model's position and velocity limits, velocities scaled by `velocity_scale`
    /// (in (0, 1]).
    pub fn new(model: &Model, velocity_scale: f64) -> Result<Self, ControlError> {
        if !(velocity_scale > 0.0 && velocity_scale <= 1.0) {
            return Err(ControlError::InvalidParameter {
                name: "velocity_scale",
                axis: None,
                value: velocity_scale,
                reason: "must lie in (0, 1]",
            });
        }
        Ok(Self {
            lower: model.lower_limits().collect(),
            upper: model.upper_limits().collect(),
            max_velocity: model
                .joints
                .iter()
                .map(|j| j.limits.velocity * velocity_scale)
                .collect(),
        })
    }

    /// Maximum joint speeds [rad/s].
    pub fn max_velocity(&self) -> &[f64] {
        &self.max_velocity
    }

    /// Clamps `q_command` \[rad\] in place so that moving from `q_previous` within `period` \[s\]
    /// respects the velocity limits (all joints scaled by one factor, keeping the direction)
    /// and the result lies within the position limits. Returns whether it clamped.
    pub fn clamp(
        &self,
        q_previous: &[f64],
        q_command: &mut [f64],
        period: f64,
    ) -> Result<bool, ControlError> {
        let n = self.lower.len();
        for (what, len) in [
            ("q_previous", q_previous.len()),
            ("q_command", q_command.len()),
        ] {
            if len != n {
                return Err(ControlError::DimensionMismatch {
                    what,
                    expected: n,
                    actual: len,
                });
            }
        }
        check_finite("q_previous", q_previous)?;
        check_finite("q_command", q_command.iter())?;
        let mut scale: f64 = 1.0;
        for i in 0..n {
            let step = (q_command[i] - q_previous[i]).abs();
            if step > 0.0 {
                scale = scale.min(self.max_velocity[i] * period / step);
            }
        }
        let mut clamped = scale < 1.0;
        for i in 0..n {
            if scale < 1.0 {
                q_command[i] = q_previous[i] + (q_command[i] - q_previous[i]) * scale;
            }
            let c = q_command[i].clamp(self.lower[i], self.upper[i]);
            clamped |= c != q_command[i];
            q_command[i] = c;
        }
        Ok(clamped)
    }
}
