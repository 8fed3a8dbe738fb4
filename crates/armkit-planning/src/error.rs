//! Errors of the planning crate. Problems a planner can run into at run time (start or goal in
//! collision, out of limits, time budget exhausted) are a [`crate::Status`], not an error;
//! errors are malformed input that no planner could use.

use thiserror::Error;

/// Planning errors.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PlanningError {
    /// A configuration or parameter vector has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    DimensionMismatch {
        /// Which vector.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("{what}[{index}] is not finite ({value})")]
    NonFinite {
        /// Which vector.
        what: &'static str,
        /// Index of the offending entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A joint's limits are unusable for sampling (lower ≥ upper, or infinite on a joint that
    /// is not continuous).
    #[error("joint {joint}: limits [{lower}, {upper}] cannot be sampled")]
    InvalidLimits {
        /// Joint index.
        joint: usize,
        /// Lower limit [rad or m].
        lower: f64,
        /// Upper limit [rad or m].
        upper: f64,
    },
    /// A planner or validator parameter is out of its range.
    #[error("parameter {name} = {value} is out of range ({expected})")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// What it must satisfy.
        expected: &'static str,
    },
    /// A planner name that is not `rrt`, `rrtstar` or `rrtconnect`.
    #[error("unknown planner {name:?} (expected rrt, rrtstar or rrtconnect)")]
    UnknownPlanner {
        /// The name given.
        name: String,
    },
    /// No goal configuration was given.
    #[error("no goal configuration given")]
    EmptyGoal,
    /// The inverse kinematics found no configuration for the goal pose.
    #[error("goal pose is unreachable: inverse kinematics returned no configuration")]
    UnreachablePose,
    /// The goal pose is not finite.
    #[error("goal pose is not finite")]
    NonFinitePose,
    /// The robot's collision geometry cannot be used by this checker.
    #[error("robot geometry: {reason}")]
    Geometry {
        /// What is wrong.
        reason: String,
    },
    /// An error from the collision crate.
    #[error(transparent)]
    Collision(#[from] armkit_collision::CollisionError),
    /// An error from armkit's kinematics.
    #[error(transparent)]
    Kinematics(#[from] armkit::Error),
}

/// Result alias.
pub type Result<T> = std::result::Result<T, PlanningError>;

/// `value` when it is `valid`, else the [`PlanningError::InvalidParameter`] saying that
/// parameter `name` must be `expected`.
pub(crate) fn check_parameter(
    name: &'static str,
    value: f64,
    valid: bool,
    expected: &'static str,
) -> Result<f64> {
    if valid {
        Ok(value)
    } else {
        Err(PlanningError::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}

/// Checks a vector's length and that every entry is finite.
pub(crate) fn check_vector(what: &'static str, v: &[f64], expected: usize) -> Result<()> {
    if v.len() != expected {
        return Err(PlanningError::DimensionMismatch {
            what,
            expected,
            got: v.len(),
        });
    }
    if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(PlanningError::NonFinite { what, index, value });
    }
    Ok(())
}
