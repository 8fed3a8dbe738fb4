//! Errors of the simulator and its scenarios.

/// What can go wrong in the simulator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value is out of range.
    #[error("invalid simulator setting {name} = {value}: {reason}")]
    InvalidConfig {
        /// The setting.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The arm is in a protective stop and refuses commands.
    #[error("the arm is in a protective stop")]
    Stopped,
    /// The numerical integration diverged.
    #[error("the simulation diverged at t = {time} s")]
    Diverged {
        /// Simulated time \[s\].
        time: f64,
    },
    /// A controller error.
    #[error(transparent)]
    Control(#[from] armkit::control::ControlError),
    /// A model or dynamics error.
    #[error(transparent)]
    Model(#[from] armkit::Error),
}
