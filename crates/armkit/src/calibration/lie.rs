//! SO(3) helpers used by the hand-eye solvers: logarithm, skew matrix, inverse Jacobians.

use std::f64::consts::{FRAC_PI_4, PI};

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Coefficients `a₀ … a₁₀` of `atan(u) ≈ u − u·(a₀u² + a₁u⁴ + … + a₁₀u²²)` for `|u| ≤ 7/16`,
/// fdlibm's `s_atan.c` values (bit for bit, in shortest decimal form). Its notice: "Copyright
/// (C) 1993 by Sun Microsystems, Inc. All rights reserved. Developed at SunPro, a Sun
/// Microsystems, Inc. business. Permission to use, copy, modify, and distribute this software
/// is freely granted, provided that this notice is preserved."
const ATAN_COEFFS: [f64; 11] = [
    0.333_333_333_333_329_3,
    -0.199_999_999_998_764_83,
    0.142_857_142_725_034_66,
    -0.111_111_104_054_623_56,
    0.090_908_871_334_365_07,
    -0.076_918_762_050_448_3,
    0.066_610_731_373_875_31,
    -0.058_335_701_337_905_735,
    0.049_768_779_946_159_324,
    -0.036_531_572_744_216_916,
    0.016_285_820_115_365_782,
];

/// `atan(u)/u` for `z = u²`, `|u| ≤ 7/16`, by the polynomial [`ATAN_COEFFS`] (split into two
/// halves in `u⁴` as in fdlibm).
fn atan_ratio(z: f64) -> f64 {
    let a = &ATAN_COEFFS;
    let w = z * z;
    let odd = z * (a[0] + w * (a[2] + w * (a[4] + w * (a[6] + w * (a[8] + w * a[10])))));
    let even = w * (a[1] + w * (a[3] + w * (a[5] + w * (a[7] + w * a[9]))));
    1.0 - (odd + even)
}

/// `tan(π/8)`: the reduced arguments of [`atan_ratio`] stay below it.
const TAN_PI_8: f64 = 0.414_213_562_373_095;

/// `atan2(n, w)` for `n > 0` [rad, in (0, π]]: half the rotation angle of a unit quaternion
/// `(w, v)` with `n = |v|` (`n² + w² = 1` to rounding). Agrees with `f64::atan2` to a few ulp
/// (see the test) at about a third of the instructions of the general library call, which
/// dominated the motion logarithms. With `d = 1 + |w|`, `t = n/d = tan(φ/2) ∈ (0, 1]` for
/// `φ = atan2(n, |w|) ∈ (0, π/2]`; beyond `tan(π/8)`, `atan(t) = π/4 + atan(u)` with
/// `u = (t − 1)/(t + 1) = (n − d)/(n + d)`.
fn half_angle(n: f64, w: f64) -> f64 {
    let d = 1.0 + w.abs();
    let quarter = if n <= TAN_PI_8 * d {
        let t = n / d;
        t * atan_ratio(t * t)
    } else {
        let u = (n - d) / (n + d);
        FRAC_PI_4 + u * atan_ratio(u * u)
    };
    if w < 0.0 {
        PI - 2.0 * quarter
    } else {
        2.0 * quarter
    }
}

/// Rotation vector (axis · angle [rad], angle in [0, π]) of a unit quaternion; accurate for
/// tiny angles and near π (atan2 form, no acos).
pub(crate) fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    if q.w < 0.0 {
        log_unwrapped(&UnitQuaternion::new_unchecked(-q.into_inner()))
    } else {
        log_unwrapped(q)
    }
}

/// Rotation vector of a quaternion without choosing the short way round: the angle
/// `θ = 2·atan2(|v|, w)` lies in [0, 2π], so `q` and `−q` give different (equivalent) vectors.
///
/// Up to 90° (`w ≥ 0` and `t = |v|/(1 + w) = tan(θ/4) ≤ tan(π/8)`), the factor
/// `θ/|v| = 4·(atan(t)/t)/(1 + w)` needs neither `|v|` nor a second division: the residuals of
/// the refinement, and most motions, take this way.
pub(crate) fn log_unwrapped(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = (q.w, q.imag());
    let n2 = v.norm_squared();
    let d = 1.0 + w.abs();
    if w >= 0.0 && n2 <= (TAN_PI_8 * d).powi(2) {
        let inv_d = 1.0 / d;
        return v * (4.0 * atan_ratio(n2 * inv_d * inv_d) * inv_d);
    }
    let n = n2.sqrt();
    if n < 1e-300 {
        return Vector3::zeros();
    }
    v * (2.0 * half_angle(n, w) / n)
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
///
/// `J_l⁻¹ = I − ½·[r]× + c·[r]×²` with `c = (1 − (θ/2)·cot(θ/2))/θ² = Σ_{k≥1} |B_2k|·θ^(2k−2)/(2k)!`
/// (Bernoulli numbers). Below θ = 0.1 rad (every refinement residual) five terms of the series
/// are exact to rounding (the sixth is below 1e-18 of `c`), and need neither `θ` nor a sine.
pub(crate) fn left_jacobian_inv(r: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = r.norm_squared();
    let k = skew(r);
    let c = if theta2 < 1e-2 {
        1.0 / 12.0
            + theta2
                * (1.0 / 720.0
                    + theta2
                        * (1.0 / 30_240.0 + theta2 * (1.0 / 1_209_600.0 + theta2 / 47_900_160.0)))
    } else {
        let theta = theta2.sqrt();
        (1.0 - theta * (theta / 2.0).cos() / (2.0 * (theta / 2.0).sin())) / theta2
    };
    Matrix3::identity() - 0.5 * k + c * k * k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_angle_matches_atan2() {
        let mut angles: Vec<f64> = (0..=4000).map(|k| PI * f64::from(k) / 4000.0).collect();
        angles.extend([1e-300, 1e-200, 1e-12, 1e-6, PI - 1e-6, PI - 1e-12]);
        for phi in angles {
            // Unit quaternions, also off by a few rounding errors of their norm.
            for scale in [1.0, 1.0 - 4.0 * f64::EPSILON, 1.0 + 4.0 * f64::EPSILON] {
                let (n, w) = (phi.sin() * scale, phi.cos() * scale);
                if n <= 0.0 {
                    continue;
                }
                let (got, want) = (half_angle(n, w), n.atan2(w));
                assert!(
                    (got - want).abs() <= 4.0 * f64::EPSILON * want,
                    "phi {phi:e} scale {scale}: {got:e} vs {want:e}"
                );
            }
        }
    }

    #[test]
    fn log_unwrapped_matches_atan2_form() {
        let axis = Vector3::new(0.3, -0.8, 0.5).normalize();
        let mut angles: Vec<f64> = (1..4000)
            .map(|k| 2.0 * PI * f64::from(k) / 4000.0)
            .collect();
        angles.extend([
            1e-150,
            1e-12,
            PI / 2.0 - 1e-9,
            PI / 2.0 + 1e-9,
            2.0 * PI - 1e-9,
        ]);
        for theta in angles {
            let q = UnitQuaternion::new_unchecked(nalgebra::Quaternion::from_parts(
                (theta / 2.0).cos(),
                axis * (theta / 2.0).sin(),
            ));
            let v = q.imag();
            let want = v * (2.0 * v.norm().atan2(q.w) / v.norm());
            let got = log_unwrapped(&q);
            assert!(
                (got - want).norm() <= 4.0 * f64::EPSILON * want.norm(),
                "theta {theta:e}: {got} vs {want}"
            );
        }
    }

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
