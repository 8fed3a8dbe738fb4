//! Hand-eye calibration: solve `A·X = X·B` for the camera mounting `X` from paired robot and
//! camera poses.
//!
//! Eye-in-hand (camera on the gripper): from poses `i`, `j`,
//! `A = T_gripper2base[j]⁻¹·T_gripper2base[i]`, `B = T_target2cam[j]·T_target2cam[i]⁻¹` and
//! `X = T_cam2gripper`. Eye-to-hand (camera fixed, target on the gripper) uses
//! `T_base2gripper` in place of the robot poses, and `X = T_cam2base`.
//!
//! Solvers, all over every pair of poses: [`seed()`] (axis alignment), [`tsai()`] (Tsai–Lenz
//! 1989), [`park()`] (Park–Martin 1994), [`daniilidis()`] (dual quaternions, 1999) and
//! [`refine()`], a maximum-likelihood refinement on `SO(3) × R³` of `X` and the target pose,
//! the default. [`robust_refine`] rejects outlier pose pairs. [`calibrate_hand_eye`] runs
//! the checks, the chosen solver and the quality report. Units: metres and radians (the report
//! gives degrees and millimetres, as named).

mod daniilidis;
mod degeneracy;
mod error;
mod hand_eye;
mod lie;
mod motion;
mod park;
mod refine;
mod robust;
mod seed;
mod tsai;

pub use daniilidis::daniilidis;
pub use degeneracy::check_motions;
pub use error::{CalibrationError, PoseList};
pub use hand_eye::{
    calibrate_hand_eye, pose_from_matrix, pose_from_position_quaternion, HandEyeCalibration,
    HandEyeOptions, HandEyeReport, Method, PoseResidual, Setup,
};
pub use motion::{all_pair_motions, Motion};
pub use park::park;
pub use refine::{refine, NoiseModel, Refinement};
pub use robust::{robust_refine, RobustFit};
pub use seed::seed;
pub use tsai::tsai;
