//! Errors of the control module.

/// What can go wrong when configuring or stepping a controller. Safety stops are not errors:
/// they are reported as [`StopReason`](super::StopReason).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A parameter is out of its admissible range.
    #[error("invalid parameter {name}{} = {value}: {reason}", axis.map(|a| format!("[{a}]")).unwrap_or_default())]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// The axis or joint index, for per-axis parameters.
        axis: Option<usize>,
        /// The value given.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// An input (wrench, pose, joint vector) contains NaN or infinity.
    #[error("{what} contains a non-finite value (NaN or infinity)")]
    NotFinite {
        /// Which input.
        what: &'static str,
    },
    /// A selection matrix is not diagonal with entries 0 or 1.
    #[error(
        "selection matrix entry ({row}, {col}) = {value}: S must be diagonal with 0/1 entries"
    )]
    InvalidSelection {
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// Its value.
        value: f64,
    },
    /// A vector has the wrong number of entries.
    #[error("{what} has {actual} entries, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        actual: usize,
    },
    /// The Cartesian-to-joint mapping could not solve (singular damped system).
    #[error("the damped least-squares system is singular (damping {damping})")]
    Singular {
        /// The damping used [m or rad].
        damping: f64,
    },
    /// Kinematics failed (bad joint vector, unknown frame).
    #[error(transparent)]
    Kinematics(#[from] crate::Error),
}
