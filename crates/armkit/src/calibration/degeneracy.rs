//! Observability checks run before any solver: enough rotation, and rotation axes that are not
//! all parallel (Tsai & Lenz 1989 show that two motions with non-parallel axes are needed).

use nalgebra::{Matrix3, SymmetricEigen};

use super::{CalibrationError, Motion};

/// Fails with [`CalibrationError::RotationsTooSmall`] when no robot motion rotates by at least
/// `min_rotation` \[rad\], and with [`CalibrationError::ParallelRotationAxes`] when the axes of
/// the robot motions spread by less than `min_axis_spread` \[rad\].
///
/// The spread is `2·atan(√(λ₂/λ₁))` of the angle-weighted scatter `Σ log(R_A)·log(R_A)ᵀ`
/// (λ₁ ≥ λ₂ its largest eigenvalues): for two equal motions it is the angle between their
/// axes, and small (noisy-axis) motions count little.
pub fn check_motions(
    motions: &[Motion],
    min_rotation: f64,
    min_axis_spread: f64,
) -> Result<(), CalibrationError> {
    let mut max_angle = 0.0_f64;
    let mut scatter = Matrix3::zeros();
    for m in motions {
        let log_a = m.log_a();
        max_angle = max_angle.max(log_a.norm());
        scatter += log_a * log_a.transpose();
    }
    if max_angle < min_rotation {
        return Err(CalibrationError::RotationsTooSmall {
            max_deg: max_angle.to_degrees(),
            min_deg: min_rotation.to_degrees(),
        });
    }
    let eig = SymmetricEigen::new(scatter);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let (l1, l2) = (eig.eigenvalues[idx[0]], eig.eigenvalues[idx[1]].max(0.0));
    let spread = 2.0 * (l2 / l1).sqrt().atan();
    if spread < min_axis_spread {
        let axis = eig.eigenvectors.column(idx[0]);
        return Err(CalibrationError::ParallelRotationAxes {
            axis: [axis[0], axis[1], axis[2]],
            spread_deg: spread.to_degrees(),
            min_deg: min_axis_spread.to_degrees(),
        });
    }
    Ok(())
}
