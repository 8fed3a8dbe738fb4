//! Rotations (the group SO(3)): exponential and logarithm maps, and conversions between
//! rotation matrices, unit quaternions, rotation vectors (axis·angle), roll-pitch-yaw and ZYZ
//! Euler angles. All angles in radians.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The skew-symmetric matrix `[v]×` with `[v]× · u = v × u`.
pub fn hat(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The vector of the skew-symmetric part of `m`: `vee([v]×) = v`.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// The exponential map: the rotation by `|w|` \[rad\] about `w/|w|` (Rodrigues' formula).
pub fn exp(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = w.norm_squared();
    let theta = theta2.sqrt();
    // sin(θ)/θ and (1 − cos θ)/θ², by Taylor series near zero.
    let (a, b) = if theta < 1e-4 {
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        (theta.sin() / theta, (1.0 - theta.cos()) / theta2)
    };
    let k = hat(w);
    Matrix3::identity() + a * k + b * k * k
}

/// The logarithm map: the rotation vector `θ·n` with `θ ∈ [0, π]` such that `exp(θ·n) = r`.
///
/// Accurate near 0 (series) and near π (axis from the symmetric part).
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let cos_theta = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let w = vee(r); // = sin(θ)·n
    let sin_theta = w.norm();
    let theta = sin_theta.atan2(cos_theta);
    if theta < 1e-4 {
        // θ/sin θ ≈ 1 + θ²/6
        return w * (1.0 + theta * theta / 6.0);
    }
    if theta < std::f64::consts::PI - 1e-3 {
        return w * (theta / sin_theta);
    }
    // Near π: R + Rᵀ = 2 cos θ I + 2 (1 − cos θ) n nᵀ.
    let one_minus_cos = 1.0 - cos_theta;
    let d = Vector3::new(r[(0, 0)], r[(1, 1)], r[(2, 2)]);
    let i = d.imax();
    let mut n = Vector3::zeros();
    n[i] = ((d[i] - cos_theta) / one_minus_cos).max(0.0).sqrt();
    for j in 0..3 {
        if j != i {
            n[j] = (r[(i, j)] + r[(j, i)]) / (2.0 * one_minus_cos * n[i]);
        }
    }
    n.normalize_mut();
    if n.dot(&w) < 0.0 {
        n = -n;
    }
    n * theta
}

/// Roll-pitch-yaw `[roll, pitch, yaw]` to a rotation: `Rz(yaw)·Ry(pitch)·Rx(roll)` (URDF).
pub fn from_rpy(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let (sr, cr) = rpy.x.sin_cos();
    let (sp, cp) = rpy.y.sin_cos();
    let (sy, cy) = rpy.z.sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// A rotation to roll-pitch-yaw with pitch in `[−π/2, π/2]`. At gimbal lock (pitch = ±π/2)
/// roll is set to zero and yaw carries the whole rotation about the vertical.
pub fn to_rpy(r: &Matrix3<f64>) -> Vector3<f64> {
    let pitch = (-r[(2, 0)]).atan2((r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt());
    if (r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt() < 1e-12 {
        // With roll = 0, both pitch = ±π/2 give r01 = −sin(yaw), r11 = cos(yaw).
        return Vector3::new(0.0, pitch, (-r[(0, 1)]).atan2(r[(1, 1)]));
    }
    Vector3::new(
        r[(2, 1)].atan2(r[(2, 2)]),
        pitch,
        r[(1, 0)].atan2(r[(0, 0)]),
    )
}

/// ZYZ Euler angles `[alpha, beta, gamma]` to a rotation: `Rz(alpha)·Ry(beta)·Rz(gamma)`.
pub fn from_zyz(e: &Vector3<f64>) -> Matrix3<f64> {
    let (sa, ca) = e.x.sin_cos();
    let (sb, cb) = e.y.sin_cos();
    let (sg, cg) = e.z.sin_cos();
    Matrix3::new(
        ca * cb * cg - sa * sg,
        -ca * cb * sg - sa * cg,
        ca * sb,
        sa * cb * cg + ca * sg,
        -sa * cb * sg + ca * cg,
        sa * sb,
        -sb * cg,
        sb * sg,
        cb,
    )
}

/// Whether a ZYZ decomposition is at a singularity (`beta` = 0 or π).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZyzCase {
    /// `0 < beta < π`: two distinct decompositions (`beta` and `−beta`).
    Regular,
    /// `beta ≈ 0`: only `alpha + gamma` is determined; `alpha` is set to the caller's value.
    BetaZero,
    /// `beta ≈ π`: only `alpha − gamma` is determined; `alpha` is set to the caller's value.
    BetaPi,
}

/// A rotation to ZYZ Euler angles with `beta ∈ [0, π]`. When `sin(beta) < tol` the first and
/// last axes coincide; `alpha` is then fixed to `alpha_hint` and the case is reported.
/// The other regular solution is `(alpha + π, −beta, gamma + π)`.
pub fn to_zyz(r: &Matrix3<f64>, alpha_hint: f64, tol: f64) -> (Vector3<f64>, ZyzCase) {
    let sb = (r[(2, 0)].powi(2) + r[(2, 1)].powi(2)).sqrt();
    let beta = sb.atan2(r[(2, 2)]);
    if sb > tol {
        let alpha = r[(1, 2)].atan2(r[(0, 2)]);
        let gamma = r[(2, 1)].atan2(-r[(2, 0)]);
        return (Vector3::new(alpha, beta, gamma), ZyzCase::Regular);
    }
    if r[(2, 2)] > 0.0 {
        // R = Rz(alpha + gamma)
        let sum = r[(1, 0)].atan2(r[(0, 0)]);
        (
            Vector3::new(alpha_hint, 0.0, sum - alpha_hint),
            ZyzCase::BetaZero,
        )
    } else {
        // R = Rz(alpha)·Ry(π)·Rz(gamma): alpha − gamma = atan2(−r01, r11)
        let diff = (-r[(0, 1)]).atan2(r[(1, 1)]);
        (
            Vector3::new(alpha_hint, std::f64::consts::PI, alpha_hint - diff),
            ZyzCase::BetaPi,
        )
    }
}

/// A unit quaternion from `[w, x, y, z]` (normalised; zero or non-finite input is rejected).
pub fn quaternion_from_wxyz(q: [f64; 4]) -> Result<UnitQuaternion<f64>, crate::Error> {
    if q.iter().any(|v| !v.is_finite()) {
        return Err(crate::Error::NotFinite { what: "quaternion" });
    }
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n < 1e-9 {
        return Err(crate::Error::NotRigid {
            reason: "quaternion has zero norm".into(),
        });
    }
    Ok(UnitQuaternion::from_quaternion(Quaternion::new(
        q[0], q[1], q[2], q[3],
    )))
}

/// The quaternion as `[w, x, y, z]` with `w ≥ 0`.
pub fn quaternion_to_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}
