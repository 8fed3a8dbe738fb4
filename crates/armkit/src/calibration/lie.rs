//! SO(3) helpers used by the hand-eye solvers: logarithm, skew matrix, inverse Jacobians.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Rotation vector (axis · angle [rad], angle in [0, π]) of a unit quaternion; accurate for
/// tiny angles and near π (atan2 form, no acos).
pub(crate) fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = (q.w, q.imag());
    let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
    let n = v.norm();
    if n < 1e-300 {
        return Vector3::zeros();
    }
    let angle = 2.0 * n.atan2(w);
    v * (angle / n)
}

/// Rotation vector of a quaternion without choosing the short way round: the angle
/// `2·atan2(|v|, w)` lies in [0, 2π], so `q` and `−q` give different (equivalent) vectors.
pub(crate) fn log_unwrapped(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let v = q.imag();
    let n = v.norm();
    if n < 1e-300 {
        return Vector3::zeros();
    }
    v * (2.0 * n.atan2(q.w) / n)
}

/// `(R − I)·p` for the rotation `R` of the unit quaternion `q = (w, v)`: `2·v × (w·p + v × p)`
/// (Rodrigues' formula in quaternion form), without forming `R·p` and cancelling `p`.
pub(crate) fn rotation_minus_identity(q: &UnitQuaternion<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    let v = q.imag();
    v.cross(&(p * q.w + v.cross(p))) * 2.0
}

/// Skew-symmetric matrix `[v]×` with `[v]× u = v × u`.
pub(crate) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Inverse left Jacobian of SO(3): `Log(Exp(δ) Exp(r)) ≈ r + J_l⁻¹(r) δ`.
/// The inverse right Jacobian is its transpose (`J_r⁻¹(r) = J_l⁻¹(−r)`).
pub(crate) fn left_jacobian_inv(r: &Vector3<f64>) -> Matrix3<f64> {
    let theta = r.norm();
    let k = skew(r);
    let c = if theta < 1e-4 {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        (1.0 - theta * (theta / 2.0).cos() / (2.0 * (theta / 2.0).sin())) / (theta * theta)
    };
    Matrix3::identity() - 0.5 * k + c * k * k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_inverts_exp_and_jacobian_matches_finite_difference() {
        for r in [
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(1e-7, 2e-7, -3e-7),
            Vector3::new(0.0, 3.1, 0.0),
        ] {
            let q = UnitQuaternion::from_scaled_axis(r);
            assert!((log(&q) - r).norm() < 1e-12 * r.norm().max(1.0));
            let jinv = left_jacobian_inv(&r);
            let h = 1e-7;
            for i in 0..3 {
                let mut d = Vector3::zeros();
                d[i] = h;
                let fd = (log(&(UnitQuaternion::from_scaled_axis(d) * q)) - r) / h;
                assert!(
                    (fd - jinv.column(i)).norm() < 1e-5,
                    "{fd} vs {}",
                    jinv.column(i)
                );
            }
        }
    }
}
