//! Tsai & Lenz, "A new technique for fully autonomous and efficient 3D robotics hand/eye
//! calibration", IEEE Trans. Robotics and Automation 5(3), 1989.
//!
//! Rotation: with the modified Rodrigues vectors `P = 2·sin(θ/2)·n` of `R_A` and `R_B` (twice
//! the sign-consistent quaternion vector parts), the
//! stacked `[P_A + P_B]×·P′ = P_B − P_A` is solved by least squares for
//! `P′ = tan(θ_X/2)·n_X`. Translation: stacked `(R_A − I)·p_X = R_X·p_B − p_A`.
//! The parametrisation is singular for a 180° rotation of `X` (as in the paper).

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::lie::skew;
use super::motion::translation_least_squares;
use super::{CalibrationError, Method, Motion};

/// Solves `A·X = X·B` by the Tsai–Lenz closed form.
pub fn tsai(motions: &[Motion]) -> Result<Isometry3<f64>, CalibrationError> {
    // With `p = P_A + P_B`: `[p]×ᵀ[p]× = |p|²·I − p·pᵀ` and `[p]×ᵀ·x = x × p`, so the normal
    // matrix is `tr(S)·I − S` with `S = Σ p·pᵀ`.
    let mut pp = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for m in motions {
        let (pa, pb) = (m.a.rotation.imag() * 2.0, m.b.rotation.imag() * 2.0);
        let p = pa + pb;
        pp += p * p.transpose();
        rhs += (pb - pa).cross(&p);
    }
    let lhs = Matrix3::identity() * pp.trace() - pp;
    let p_prime = lhs
        .cholesky()
        .map(|c| c.solve(&rhs))
        .ok_or(CalibrationError::SolverFailed {
            method: Method::Tsai,
            reason: "the rotation system [P_A + P_B]× is singular",
        })?;
    let p = p_prime * (2.0 / (1.0 + p_prime.norm_squared()).sqrt());
    let p2 = p.norm_squared();
    let r = Matrix3::identity() * (1.0 - p2 / 2.0)
        + 0.5 * (p * p.transpose() + (4.0 - p2).max(0.0).sqrt() * skew(&p));
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let t = translation_least_squares(motions, &rotation, Method::Tsai)?;
    Ok(Isometry3::from_parts(t.into(), rotation))
}
