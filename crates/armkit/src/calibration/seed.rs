//! The seed's method, made well-posed over all motions.
//!
//! Rotation: the least-squares rotation aligning every camera-motion axis `v_B` with its
//! robot-motion axis `v_A` (`R_X·v_B = v_A`), by SVD of `Σ v_A·v_Bᵀ` projected onto SO(3)
//! (orthogonal Procrustes / Kabsch). Translation: the stacked `(R_A − I)·p_X = R_X·p_B − p_A`
//! by linear least squares.

use nalgebra::{Isometry3, Matrix3};

use super::motion::{project_to_so3, translation_least_squares};
use super::{CalibrationError, Method, Motion};

/// Motions whose rotation is below this angle [rad] have no usable axis and are skipped.
const MIN_AXIS_ANGLE: f64 = 1e-6;

/// Solves `A·X = X·B` by axis alignment (unit axes, equal weights) and linear translation.
pub fn seed(motions: &[Motion]) -> Result<Isometry3<f64>, CalibrationError> {
    let mut m = Matrix3::zeros();
    for mo in motions {
        let (na, nb) = (mo.log_a.norm(), mo.log_b.norm());
        if na > MIN_AXIS_ANGLE && nb > MIN_AXIS_ANGLE {
            m += (mo.log_a / na) * (mo.log_b / nb).transpose();
        }
    }
    let rotation = project_to_so3(&m).ok_or(CalibrationError::SolverFailed {
        method: Method::Seed,
        reason: "SVD of the axis correlation did not converge",
    })?;
    let t = translation_least_squares(motions, &rotation, Method::Seed)?;
    Ok(Isometry3::from_parts(t.into(), rotation))
}
