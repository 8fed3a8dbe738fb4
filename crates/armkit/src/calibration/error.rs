//! Errors of the hand-eye calibration module.

use std::fmt;

use super::Method;

/// Which input list a pose came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PoseList {
    /// `gripper2base`: robot flange (gripper) pose in the robot base frame.
    GripperToBase,
    /// `target2cam`: calibration target pose in the camera frame.
    TargetToCamera,
}

impl fmt::Display for PoseList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PoseList::GripperToBase => "gripper2base",
            PoseList::TargetToCamera => "target2cam",
        })
    }
}

/// Everything that can go wrong in hand-eye calibration; user-reachable input never panics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// The two pose lists do not pair one to one.
    #[error("gripper2base has {gripper} poses but target2cam has {camera}: the lists must pair one to one")]
    LengthMismatch {
        /// Number of robot poses.
        gripper: usize,
        /// Number of camera poses.
        camera: usize,
    },
    /// Fewer poses than the problem needs.
    #[error("hand-eye calibration needs at least {min} poses, got {got}: record more robot poses with the target in view")]
    TooFewPoses {
        /// Poses given.
        got: usize,
        /// Poses needed.
        min: usize,
    },
    /// A pose holds NaN or infinity.
    #[error("{list} pose {index} is not finite (NaN or infinity)")]
    NonFinite {
        /// Which list.
        list: PoseList,
        /// Index in the list (0-based).
        index: usize,
    },
    /// A 4×4 matrix or quaternion given as a pose is not a rigid transform.
    #[error("{list} pose {index} is not a rigid transform: |RᵀR − I| = {orthogonality_error:.3e}, det R = {determinant:.6}, |bottom row − [0 0 0 1]| = {bottom_row_error:.3e}")]
    NotRigid {
        /// Which list.
        list: PoseList,
        /// Index in the list (0-based).
        index: usize,
        /// Max-abs entry of RᵀR − I (a unit quaternion's |q| − 1 for quaternion input).
        orthogonality_error: f64,
        /// Determinant of the rotation block (must be +1).
        determinant: f64,
        /// Max-abs deviation of the bottom row from [0, 0, 0, 1].
        bottom_row_error: f64,
    },
    /// No robot motion rotates enough for the rotation axes to be measured.
    #[error("the largest relative rotation between robot poses is {max_deg:.3}° (need ≥ {min_deg}°): add poses that tilt and turn the gripper by tens of degrees")]
    RotationsTooSmall {
        /// Largest rotation angle among the relative robot motions \[deg\].
        max_deg: f64,
        /// Required minimum \[deg\].
        min_deg: f64,
    },
    /// All rotation axes are nearly parallel: rotation about that axis (and translation along
    /// it) is unobservable.
    #[error("all robot rotation axes lie within {spread_deg:.3}° of the axis {axis:?} (need ≥ {min_deg}° between axes): rotation about it is unobservable; add a pose that rotates the gripper about an axis perpendicular to it")]
    ParallelRotationAxes {
        /// Common rotation axis (unit, in the gripper frame of the motions).
        axis: [f64; 3],
        /// Largest angle of any motion axis from `axis` \[deg\].
        spread_deg: f64,
        /// Required minimum \[deg\].
        min_deg: f64,
    },
    /// Robust mode kept too few mutually consistent poses.
    #[error("robust mode found only {inliers} mutually consistent poses out of {total} (need ≥ {min}): check the recording or add poses")]
    TooFewInliers {
        /// Poses kept.
        inliers: usize,
        /// Poses given.
        total: usize,
        /// Poses needed.
        min: usize,
    },
    /// A linear system of a solver was singular (degenerate data not caught by the checks).
    #[error("{method} solver failed: {reason}")]
    SolverFailed {
        /// The solver.
        method: Method,
        /// What was singular.
        reason: &'static str,
    },
}
