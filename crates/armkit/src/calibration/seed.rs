//! The seed's method, made well-posed over all motions.
//!
//! Rotation: the least-squares rotation aligning every camera-motion axis `v_B` with its
//! robot-motion axis `v_A` (`R_X·v_B = v_A`), by SVD of `Σ v_A·v_Bᵀ` projected onto SO(3)
//! (orthogonal Procrustes / Kabsch). Translation: the stacked `(R_A − I)·p_X = R_X·p_B − p_A`
//! by linear least squares.

use nalgebra::{Isometry3, Matrix3};

use super::motion::{project_to_so3, translation_least_squares};
use super::{CalibrationError, Method, Motion};

/// Motions rotating by less than 1e-6 rad have no usable axis and are skipped. The test is on
/// the quaternion vector part, `|v| = sin(θ/2) > sin(0.5e-6) = 5e-7`, so no angle is computed.
const MIN_AXIS_SIN: f64 = 5e-7;

/// Solves `A·X = X·B` by axis alignment (unit axes, equal weights) and linear translation.
pub fn seed(motions: &[Motion]) -> Result<Isometry3<f64>, CalibrationError> {
    let mut m = Matrix3::zeros();
    for mo in motions {
        let (va, vb) = (mo.a.rotation.imag(), mo.b.rotation.imag());
        let (na, nb) = (va.norm(), vb.norm());
        if na > MIN_AXIS_SIN && nb > MIN_AXIS_SIN {
            m += va * vb.transpose() * (1.0 / (na * nb));
        }
    }
    let rotation = project_to_so3(&m).ok_or(CalibrationError::SolverFailed {
        method: Method::Seed,
        reason: "SVD of the axis correlation did not converge",
    })?;
    let t = translation_least_squares(motions, &rotation, Method::Seed)?;
    Ok(Isometry3::from_parts(t.into(), rotation))
}
