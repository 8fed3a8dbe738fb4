//! Joint-space and Cartesian trajectory generation.
//!
//! Every trajectory implements [`Trajectory`]: it has a number of joints, a start time and a
//! duration \[s\], and can be sampled allocation-free into a caller-owned [`JointSample`]
//! (position \[rad\], velocity [rad/s], acceleration [rad/s²], jerk [rad/s³]).
//!
//! | file | algorithm |
//! |---|---|
//! | `cubic.rs` | cubic spline, second-derivative form, Thomas solve: natural, clamped, control points |
//! | `quintic.rs` | quintic polynomial between two states |
//! | `quartic.rs` | two quartic segments through three points |
//! | `timing.rs` | shortest uniform time scaling of a cubic spline |
//! | `topp.rs` | time-optimal path parameterization by reachability analysis (TOPP-RA) |
//! | `scurve.rs` | jerk-limited rest-to-rest motion, time-synchronised across joints |
//! | `cartesian.rs` | straight line and circular arc with orientation slerp, IK through a closure |
//! | `sample.rs` | the [`Trajectory`] trait, [`JointSample`], fixed-rate sampling |

mod cartesian;
mod cubic;
mod quartic;
mod quintic;
mod sample;
mod scurve;
mod timing;
mod topp;

pub use cartesian::{
    cartesian_to_joints, CartesianPath, CartesianSampleOptions, CircularArc, LinearSegment,
};
pub use cubic::{CubicSpline, SplineBoundary};
pub use quartic::{QuarticThreePoint, ThreePointConditions};
pub use quintic::{Quintic, QuinticSegment};
pub use sample::{
    interpolate_waypoints, max_limit_ratios, resample_linear, sample_fixed_rate, JointSample,
    LimitRatios, SampledTrajectory, Trajectory,
};
pub use scurve::{ScurveProfile, ScurveTrajectory};
pub use timing::{uniform_time_scaling, UniformScaling};
pub use topp::{geometric_path, time_optimal, KnotSpacing, ToppOptions, ToppTrajectory};

/// Per-joint kinematic limits used by the timing algorithms. All entries must be positive and finite.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct JointLimits {
    /// Maximum absolute velocity per joint [rad/s].
    pub max_velocity: Vec<f64>,
    /// Maximum absolute acceleration per joint [rad/s²].
    pub max_acceleration: Vec<f64>,
    /// Maximum absolute jerk per joint [rad/s³]; `None` when jerk is not limited.
    pub max_jerk: Option<Vec<f64>>,
}

impl JointLimits {
    /// Velocity and acceleration limits; fails on a length mismatch or a non-positive or
    /// non-finite entry.
    pub fn new(
        max_velocity: Vec<f64>,
        max_acceleration: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        let limits = Self {
            max_velocity,
            max_acceleration,
            max_jerk: None,
        };
        limits.validate(limits.max_velocity.len())?;
        Ok(limits)
    }

    /// Adds jerk limits [rad/s³].
    pub fn with_jerk(mut self, max_jerk: Vec<f64>) -> Result<Self, TrajectoryError> {
        self.max_jerk = Some(max_jerk);
        self.validate(self.max_velocity.len())?;
        Ok(self)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.max_velocity.len()
    }

    /// Checks that every vector has `dof` positive finite entries.
    pub fn validate(&self, dof: usize) -> Result<(), TrajectoryError> {
        check_limit("max_velocity", &self.max_velocity, dof)?;
        check_limit("max_acceleration", &self.max_acceleration, dof)?;
        if let Some(j) = &self.max_jerk {
            check_limit("max_jerk", j, dof)?;
        }
        Ok(())
    }
}

fn check_limit(what: &'static str, v: &[f64], dof: usize) -> Result<(), TrajectoryError> {
    if v.len() != dof {
        return Err(TrajectoryError::DimensionMismatch {
            what,
            expected: dof,
            got: v.len(),
        });
    }
    for (joint, &value) in v.iter().enumerate() {
        if !(value.is_finite() && value > 0.0) {
            return Err(TrajectoryError::InvalidLimit { what, joint, value });
        }
    }
    Ok(())
}

/// Errors of the trajectory module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// Fewer waypoints than the method needs.
    #[error("need at least {min} waypoints, got {got}")]
    TooFewWaypoints {
        /// Waypoints given.
        got: usize,
        /// Waypoints needed.
        min: usize,
    },
    /// A vector has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// NaN or infinity in an input.
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Flat index of the offending value.
        index: usize,
    },
    /// Knot times are not strictly increasing.
    #[error("times must be strictly increasing: t[{index}] = {value} after {previous}")]
    NonIncreasingTimes {
        /// Index of the offending time.
        index: usize,
        /// The time before it \[s\].
        previous: f64,
        /// The offending time \[s\].
        value: f64,
    },
    /// Sample times decrease.
    #[error("times must not decrease: t[{index}] = {value} after {previous}")]
    DecreasingTimes {
        /// Index of the offending time.
        index: usize,
        /// The time before it \[s\].
        previous: f64,
        /// The offending time \[s\].
        value: f64,
    },
    /// A limit is zero, negative or not finite.
    #[error("{what}[{joint}] = {value} must be positive and finite")]
    InvalidLimit {
        /// Which limit.
        what: &'static str,
        /// Joint index.
        joint: usize,
        /// Given value.
        value: f64,
    },
    /// A duration or rate is zero, negative or not finite.
    #[error("{what} = {value} must be positive and finite")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// Given value.
        value: f64,
    },
    /// A linear system of the method is singular.
    #[error("singular linear system in {what}")]
    Singular {
        /// Which method.
        what: &'static str,
    },
    /// Time-optimal parameterization found no feasible velocity at a grid point.
    #[error("path not traversable within the limits at grid point {stage} (s = {s})")]
    Infeasible {
        /// Grid index.
        stage: usize,
        /// Path parameter there.
        s: f64,
    },
    /// The inverse-kinematics closure found no solution.
    #[error("inverse kinematics failed at Cartesian sample {index} (path fraction {fraction}): unreachable, singular or outside joint limits")]
    IkFailed {
        /// Sample index.
        index: usize,
        /// Fraction of the path in [0, 1].
        fraction: f64,
    },
    /// Consecutive IK solutions jumped (branch switch or singularity).
    #[error("joint {joint} jumps by {delta} rad between Cartesian samples {index} and {} (allowed {max_delta} rad): singularity or branch switch", index + 1)]
    JointJump {
        /// Index of the sample before the jump.
        index: usize,
        /// Joint index.
        joint: usize,
        /// Size of the jump \[rad\].
        delta: f64,
        /// Largest allowed step \[rad\].
        max_delta: f64,
    },
    /// A method needs a limit that was not given.
    #[error("{what} is required by this method")]
    MissingLimit {
        /// Which limit.
        what: &'static str,
    },
    /// Degenerate Cartesian geometry (collinear arc points, zero-length path).
    #[error("degenerate geometry: {reason}")]
    DegenerateGeometry {
        /// What is degenerate.
        reason: &'static str,
    },
}

/// Checks waypoints: at least `min` of them, all the same length `dof > 0`, all finite.
/// Returns `dof` and the flattened row-major copy.
pub(crate) fn flatten_waypoints<W: AsRef<[f64]>>(
    waypoints: &[W],
    min: usize,
) -> Result<(usize, Vec<f64>), TrajectoryError> {
    if waypoints.len() < min {
        return Err(TrajectoryError::TooFewWaypoints {
            got: waypoints.len(),
            min,
        });
    }
    let dof = waypoints[0].as_ref().len();
    if dof == 0 {
        return Err(TrajectoryError::DimensionMismatch {
            what: "waypoint",
            expected: 1,
            got: 0,
        });
    }
    let mut flat = Vec::with_capacity(dof * waypoints.len());
    for w in waypoints {
        let w = w.as_ref();
        if w.len() != dof {
            return Err(TrajectoryError::DimensionMismatch {
                what: "waypoint",
                expected: dof,
                got: w.len(),
            });
        }
        flat.extend_from_slice(w);
    }
    check_finite("waypoints", &flat)?;
    Ok((dof, flat))
}

/// Fails with [`TrajectoryError::NonFinite`] on the first NaN or infinity.
pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<(), TrajectoryError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(TrajectoryError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Checks a vector's length and finiteness.
pub(crate) fn check_vector(
    what: &'static str,
    v: &[f64],
    dof: usize,
) -> Result<(), TrajectoryError> {
    if v.len() != dof {
        return Err(TrajectoryError::DimensionMismatch {
            what,
            expected: dof,
            got: v.len(),
        });
    }
    check_finite(what, v)
}

/// Checks that times are finite and strictly increasing.
pub(crate) fn check_times(times: &[f64], n: usize) -> Result<(), TrajectoryError> {
    if times.len() != n {
        return Err(TrajectoryError::DimensionMismatch {
            what: "times",
            expected: n,
            got: times.len(),
        });
    }
    check_finite("times", times)?;
    for i in 1..n {
        if times[i] <= times[i - 1] {
            return Err(TrajectoryError::NonIncreasingTimes {
                index: i,
                previous: times[i - 1],
                value: times[i],
            });
        }
    }
    Ok(())
}
