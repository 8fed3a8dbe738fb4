//! Top-level hand-eye calibration: input validation, degeneracy checks, solver dispatch,
//! robust mode and the quality report.

use std::fmt;

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3,
};

use super::daniilidis::daniilidis;
use super::degeneracy::check_motions;
use super::motion::{all_pair_motions, mean_target_pose};
use super::park::park;
use super::refine::{refine, NoiseModel};
use super::robust::robust_refine;
use super::seed::seed;
use super::tsai::tsai;
use super::{lie, CalibrationError, PoseList};

/// Solver for `A·X = X·B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Method {
    /// Axis alignment (SVD) + linear translation ([`seed`](super::seed())).
    Seed,
    /// Tsai & Lenz 1989 ([`tsai`](super::tsai())).
    Tsai,
    /// Park & Martin 1994 ([`park`](super::park())).
    Park,
    /// Daniilidis 1999, dual quaternions ([`daniilidis`](super::daniilidis())).
    Daniilidis,
    /// Maximum-likelihood refinement started from Park–Martin ([`refine`](super::refine())).
    #[default]
    Refine,
}

impl Method {
    /// Every method, in the order of the CLI's `--method` values.
    pub const ALL: [Method; 5] = [
        Method::Seed,
        Method::Tsai,
        Method::Park,
        Method::Daniilidis,
        Method::Refine,
    ];

    /// Lower-case name, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Seed => "seed",
            Method::Tsai => "tsai",
            Method::Park => "park",
            Method::Daniilidis => "daniilidis",
            Method::Refine => "refine",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Where the camera is mounted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Setup {
    /// Camera on the gripper, target fixed in the world: `X = T_cam2gripper`.
    #[default]
    EyeInHand,
    /// Camera fixed in the world, target on the gripper: `X = T_cam2base`.
    EyeToHand,
}

/// Options of [`calibrate_hand_eye`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandEyeOptions {
    /// Solver (default [`Method::Refine`]).
    pub method: Method,
    /// Camera mounting (default eye-in-hand).
    pub setup: Setup,
    /// Reject outlier pose pairs (RANSAC + robust loss).
    pub robust: bool,
    /// Known pose noise; `None` estimates it from the residuals (refinement only).
    pub noise: Option<NoiseModel>,
    /// Smallest acceptable largest relative robot rotation \[rad\] (default 2°).
    pub min_rotation: f64,
    /// Smallest acceptable spread of the robot rotation axes \[rad\] (default 3°).
    pub min_axis_spread: f64,
}

impl Default for HandEyeOptions {
    fn default() -> Self {
        HandEyeOptions {
            method: Method::Refine,
            setup: Setup::EyeInHand,
            robust: false,
            noise: None,
            min_rotation: 2f64.to_radians(),
            min_axis_spread: 3f64.to_radians(),
        }
    }
}

/// Residual of one pose pair `i`: the discrepancy of the loop `H_i·X·C_i` from the estimated
/// target pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseResidual {
    /// Index of the pose pair in the input lists.
    pub index: usize,
    /// Rotation residual \[deg\].
    pub rot_deg: f64,
    /// Translation residual \[mm\].
    pub trans_mm: f64,
}

/// Quality report of a calibration.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct HandEyeReport {
    /// Per pose pair residuals (rejected pairs included).
    pub residuals: Vec<PoseResidual>,
    /// RMS of the rotation residuals over the kept pairs \[deg\].
    pub rot_rms_deg: f64,
    /// RMS of the translation residuals over the kept pairs \[mm\].
    pub trans_rms_mm: f64,
    /// Standard deviation of the rotation of `X` per axis of the robot-side frame \[deg\]
    /// (refinement only).
    pub x_rot_std_deg: Option<[f64; 3]>,
    /// Standard deviation of the translation of `X` per axis \[mm\] (refinement only).
    pub x_trans_std_mm: Option<[f64; 3]>,
    /// Noise scales used or estimated by the refinement.
    pub noise: Option<NoiseModel>,
}

/// Result of [`calibrate_hand_eye`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct HandEyeCalibration {
    /// Solver used.
    pub method: Method,
    /// Camera mounting.
    pub setup: Setup,
    /// `X`: `T_cam2gripper` (eye-in-hand) or `T_cam2base` (eye-to-hand), translation \[m\].
    pub x: Isometry3<f64>,
    /// The fixed target pose: `T_target2base` (eye-in-hand) or `T_target2gripper`
    /// (eye-to-hand), translation \[m\].
    pub target: Isometry3<f64>,
    /// Residuals and uncertainty.
    pub report: HandEyeReport,
    /// Indices of the pose pairs rejected as outliers (robust mode; otherwise empty).
    pub rejected: Vec<usize>,
}

/// A rigid pose from a row-major 4×4 homogeneous matrix (translation \[m\]); rejects NaN and
/// matrices that are not rotations (tolerance 1e-6 on `RᵀR − I`, det and bottom row).
pub fn pose_from_matrix(
    m: &Matrix4<f64>,
    list: PoseList,
    index: usize,
) -> Result<Isometry3<f64>, CalibrationError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(CalibrationError::NonFinite { list, index });
    }
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let orthogonality_error = (r.transpose() * r - Matrix3::identity()).amax();
    let determinant = r.determinant();
    let bottom_row_error = (m[(3, 0)].abs())
        .max(m[(3, 1)].abs())
        .max(m[(3, 2)].abs())
        .max((m[(3, 3)] - 1.0).abs());
    if orthogonality_error > 1e-6 || (determinant - 1.0).abs() > 1e-6 || bottom_row_error > 1e-9 {
        return Err(CalibrationError::NotRigid {
            list,
            index,
            orthogonality_error,
            determinant,
            bottom_row_error,
        });
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        rotation,
    ))
}

/// A rigid pose from a position \[m\] and a quaternion `[w, x, y, z]`; the quaternion must be
/// unit within 1e-3 (it is then normalised).
pub fn pose_from_position_quaternion(
    position: [f64; 3],
    quaternion_wxyz: [f64; 4],
    list: PoseList,
    index: usize,
) -> Result<Isometry3<f64>, CalibrationError> {
    if position
        .iter()
        .chain(&quaternion_wxyz)
        .any(|v| !v.is_finite())
    {
        return Err(CalibrationError::NonFinite { list, index });
    }
    let [w, x, y, z] = quaternion_wxyz;
    let q = Quaternion::new(w, x, y, z);
    let norm_error = (q.norm() - 1.0).abs();
    if norm_error > 1e-3 {
        return Err(CalibrationError::NotRigid {
            list,
            index,
            orthogonality_error: norm_error,
            determinant: q.norm_squared().powi(3),
            bottom_row_error: 0.0,
        });
    }
    Ok(Isometry3::from_parts(
        Translation3::from(Vector3::from(position)),
        UnitQuaternion::from_quaternion(q),
    ))
}

fn validate(
    gripper2base: &[Isometry3<f64>],
    target2cam: &[Isometry3<f64>],
    min: usize,
) -> Result<(), CalibrationError> {
    if gripper2base.len() != target2cam.len() {
        return Err(CalibrationError::LengthMismatch {
            gripper: gripper2base.len(),
            camera: target2cam.len(),
        });
    }
    if gripper2base.len() < min {
        return Err(CalibrationError::TooFewPoses {
            got: gripper2base.len(),
            min,
        });
    }
    for (list, poses) in [
        (PoseList::GripperToBase, gripper2base),
        (PoseList::TargetToCamera, target2cam),
    ] {
        for (index, p) in poses.iter().enumerate() {
            let q = p.rotation.quaternion();
            if p.translation
                .vector
                .iter()
                .chain(q.coords.iter())
                .any(|v| !v.is_finite())
            {
                return Err(CalibrationError::NonFinite { list, index });
            }
            let norm_error = (q.norm() - 1.0).abs();
            if norm_error > 1e-6 {
                return Err(CalibrationError::NotRigid {
                    list,
                    index,
                    orthogonality_error: norm_error,
                    determinant: q.norm_squared().powi(3),
                    bottom_row_error: 0.0,
                });
            }
        }
    }
    Ok(())
}

fn closed_form(
    method: Method,
    motions: &[super::Motion],
) -> Result<Isometry3<f64>, CalibrationError> {
    match method {
        Method::Seed => seed(motions),
        Method::Tsai => tsai(motions),
        Method::Daniilidis => daniilidis(motions),
        Method::Park | Method::Refine => park(motions),
    }
}

/// Hand-eye calibration `A·X = X·B` from paired robot and camera poses.
///
/// * `gripper2base[i]` — `T_gripper2base` (flange pose in the robot base frame) at pose `i`.
/// * `target2cam[i]` — `T_target2cam` (calibration target pose in the camera frame) at pose `i`.
///
/// Motions are formed from all pairs `(i, j)`, `i < j` (see [`all_pair_motions`]). Eye-to-hand
/// runs the same solvers on `T_base2gripper = T_gripper2base⁻¹`. Fails on mismatched lengths,
/// fewer than three poses, NaN, non-unit quaternions and unobservable motion (see
/// [`check_motions`](super::check_motions)).
pub fn calibrate_hand_eye(
    gripper2base: &[Isometry3<f64>],
    target2cam: &[Isometry3<f64>],
    options: &HandEyeOptions,
) -> Result<HandEyeCalibration, CalibrationError> {
    validate(gripper2base, target2cam, if options.robust { 5 } else { 3 })?;
    let robot: Vec<Isometry3<f64>> = match options.setup {
        Setup::EyeInHand => gripper2base.to_vec(),
        Setup::EyeToHand => gripper2base.iter().map(Isometry3::inverse).collect(),
    };
    let camera = target2cam;
    let n = robot.len();
    let motions = all_pair_motions(&robot, camera);
    check_motions(&motions, options.min_rotation, options.min_axis_spread)?;

    let (x, target, refinement, inlier) = if options.robust {
        let fit = robust_refine(
            &robot,
            camera,
            options.setup,
            options.noise.as_ref(),
            options.min_rotation,
            options.min_axis_spread,
        )?;
        if options.method == Method::Refine {
            (
                fit.refinement.x,
                fit.refinement.target,
                Some(fit.refinement),
                fit.inlier,
            )
        } else {
            let kr: Vec<_> = (0..n)
                .filter(|&i| fit.inlier[i])
                .map(|i| robot[i])
                .collect();
            let kc: Vec<_> = (0..n)
                .filter(|&i| fit.inlier[i])
                .map(|i| camera[i])
                .collect();
            let kept = all_pair_motions(&kr, &kc);
            check_motions(&kept, options.min_rotation, options.min_axis_spread)?;
            let x = closed_form(options.method, &kept)?;
            (x, mean_target_pose(&kr, &kc, &x), None, fit.inlier)
        }
    } else {
        let x = closed_form(options.method, &motions)?;
        if options.method == Method::Refine {
            let r = refine(
                &robot,
                camera,
                options.setup,
                &x,
                None,
                options.noise.as_ref(),
            )?;
            (r.x, r.target, Some(r), vec![true; n])
        } else {
            (x, mean_target_pose(&robot, camera, &x), None, vec![true; n])
        }
    };

    let residuals: Vec<PoseResidual> = (0..n)
        .map(|i| {
            let t = robot[i] * x * camera[i];
            PoseResidual {
                index: i,
                rot_deg: lie::log(&(t.rotation * target.rotation.inverse()))
                    .norm()
                    .to_degrees(),
                trans_mm: (t.translation.vector - target.translation.vector).norm() * 1e3,
            }
        })
        .collect();
    let kept: Vec<&PoseResidual> = residuals.iter().filter(|r| inlier[r.index]).collect();
    let rms = |f: fn(&PoseResidual) -> f64| {
        (kept.iter().map(|r| f(r).powi(2)).sum::<f64>() / kept.len().max(1) as f64).sqrt()
    };
    let report = HandEyeReport {
        rot_rms_deg: rms(|r| r.rot_deg),
        trans_rms_mm: rms(|r| r.trans_mm),
        x_rot_std_deg: refinement
            .as_ref()
            .map(|r| r.x_rot_std.map(f64::to_degrees).into()),
        x_trans_std_mm: refinement.as_ref().map(|r| (r.x_trans_std * 1e3).into()),
        noise: refinement.as_ref().map(|r| r.noise),
        residuals,
    };
    Ok(HandEyeCalibration {
        method: options.method,
        setup: options.setup,
        x,
        target,
        report,
        rejected: (0..n).filter(|&i| !inlier[i]).collect(),
    })
}
