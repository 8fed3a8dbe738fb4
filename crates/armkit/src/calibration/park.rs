//! Park & Martin, "Robot sensor calibration: solving AX = XB on the Euclidean group",
//! IEEE Trans. Robotics and Automation 10(5), 1994.
//!
//! Rotation: with `α = log R_A`, `β = log R_B` and `M = Σ β·αᵀ`, `R_X = (MᵀM)^{-1/2}·Mᵀ`, the
//! least-squares solution of `R_X·β = α`. Translation: stacked `(R_A − I)·p_X = R_X·p_B − p_A`.

use nalgebra::{Isometry3, Matrix3, Rotation3, SymmetricEigen, UnitQuaternion};

use super::motion::{project_to_so3, translation_least_squares};
use super::{CalibrationError, Method, Motion};

/// Solves `A·X = X·B` by the Park–Martin closed form.
pub fn park(motions: &[Motion]) -> Result<Isometry3<f64>, CalibrationError> {
    let m: Matrix3<f64> = motions
        .iter()
        .map(|mo| mo.log_b() * mo.log_a().transpose())
        .sum();
    let eig = SymmetricEigen::new(m.transpose() * m);
    let min_eig = eig.eigenvalues.min();
    let rotation = if min_eig > 1e-12 * eig.eigenvalues.max() {
        let inv_sqrt = eig.eigenvectors
            * Matrix3::from_diagonal(&eig.eigenvalues.map(|l| 1.0 / l.sqrt()))
            * eig.eigenvectors.transpose();
        let r = inv_sqrt * m.transpose();
        // (MᵀM)^{-1/2}Mᵀ is orthogonal; a reflection (det −1) only arises from gross outliers.
        if r.determinant() > 0.0 {
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r))
        } else {
            project_to_so3(&m.transpose()).ok_or(SOLVER_FAILED)?
        }
    } else {
        // Rank-deficient M (all axes parallel): the SVD projection still gives a rotation.
        project_to_so3(&m.transpose()).ok_or(SOLVER_FAILED)?
    };
    let t = translation_least_squares(motions, &rotation, Method::Park)?;
    Ok(Isometry3::from_parts(t.into(), rotation))
}

const SOLVER_FAILED: CalibrationError = CalibrationError::SolverFailed {
    method: Method::Park,
    reason: "SVD of Σ β·αᵀ did not converge",
};
