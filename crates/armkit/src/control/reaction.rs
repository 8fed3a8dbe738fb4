//! What a [`FaultMonitor`](super::FaultMonitor) does about a cycle: a named reaction and the
//! anomaly or stop reason behind it.

use super::StopReason;

/// An abnormal sample or command that the monitor filtered, held or ramped out (not a stop).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Anomaly {
    /// The force/torque sample is not new (its time did not advance); the last one is used.
    StaleSample {
        /// Consecutive cycles without a new sample.
        cycles: u64,
    },
    /// No new force/torque sample for longer than the monitor holds the last one.
    SensorLost {
        /// Consecutive cycles without a new sample.
        cycles: u64,
    },
    /// A joint's measured position is far from its prediction `q + q̇·Δt`; the prediction is
    /// used in its place.
    EncoderGlitch {
        /// The joint.
        joint: usize,
        /// Distance from the prediction \[rad\].
        jump: f64,
    },
    /// The goal of the tool lies outside the workspace box.
    OutsideWorkspace {
        /// World axis (0, 1, 2 = x, y, z).
        axis: usize,
        /// The goal's coordinate \[m\].
        value: f64,
    },
    /// A joint command lies outside the joint's position limits.
    BeyondJointLimit {
        /// The joint.
        joint: usize,
        /// The command \[rad\].
        value: f64,
        /// Lower limit \[rad\].
        min: f64,
        /// Upper limit \[rad\].
        max: f64,
    },
    /// After missed cycles the command was further from the drives' target than the velocity
    /// limits allow in one period; it was scaled back (resynchronisation).
    Resync {
        /// The joint with the largest excess.
        joint: usize,
        /// The speed the command asked for [rad/s].
        speed: f64,
        /// The limit [rad/s].
        limit: f64,
    },
}

impl Anomaly {
    /// A short name: `stale_sample`, `sensor_lost`, `encoder_glitch`, `outside_workspace`,
    /// `beyond_joint_limit`, `resync`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::StaleSample { .. } => "stale_sample",
            Self::SensorLost { .. } => "sensor_lost",
            Self::EncoderGlitch { .. } => "encoder_glitch",
            Self::OutsideWorkspace { .. } => "outside_workspace",
            Self::BeyondJointLimit { .. } => "beyond_joint_limit",
            Self::Resync { .. } => "resync",
        }
    }
}

/// The monitor's reaction to one cycle, from mildest to strongest.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Reaction {
    /// Nothing abnormal.
    Proceed,
    /// The anomaly was filtered out (a sample replaced, a command scaled); the task goes on.
    Filter(Anomaly),
    /// The command is the drives' current target: the last safe command is held.
    Hold(Anomaly),
    /// Joint velocities ramp linearly to zero within the monitor's ramp time, then hold.
    Ramp(Anomaly),
    /// Protective stop, latched until the monitor is reset.
    Stop(StopReason),
}

impl Reaction {
    /// `none`, `filter`, `hold`, `ramp` or `stop`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Proceed => "none",
            Self::Filter(_) => "filter",
            Self::Hold(_) => "hold",
            Self::Ramp(_) => "ramp",
            Self::Stop(_) => "stop",
        }
    }

    /// The name of the anomaly or stop reason (`None` for [`Reaction::Proceed`]).
    pub fn reason(&self) -> Option<&'static str> {
        match self {
            Self::Proceed => None,
            Self::Filter(a) | Self::Hold(a) | Self::Ramp(a) => Some(a.name()),
            Self::Stop(s) => Some(s.name()),
        }
    }

    /// 0 (proceed) to 4 (stop).
    pub fn severity(&self) -> u8 {
        match self {
            Self::Proceed => 0,
            Self::Filter(_) => 1,
            Self::Hold(_) => 2,
            Self::Ramp(_) => 3,
            Self::Stop(_) => 4,
        }
    }

    /// The stop reason, for [`Reaction::Stop`].
    pub fn stop(&self) -> Option<StopReason> {
        match self {
            Self::Stop(s) => Some(*s),
            _ => None,
        }
    }
}
