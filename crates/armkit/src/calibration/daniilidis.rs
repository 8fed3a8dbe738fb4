//! Daniilidis, "Hand-eye calibration using dual quaternions", Int. J. Robotics Research 18(3),
//! 1999.
//!
//! Each motion's dual quaternions `ǎ = a + ε·a′`, `b̌` (signs made consistent) give
//! the 6×8 block `[[a − b, [a + b]×, 0, 0], [a′ − b′, [a′ + b′]×, a − b, [a + b]×]]` acting on
//! `(q, q′)` of `X`; rotation and translation come together from the two-dimensional null
//! space of the stacked blocks (here via the 8×8 normal matrix) and the unit / orthogonality
//! constraints `|q| = 1`, `q·q′ = 0`.

use nalgebra::{
    Isometry3, Matrix4, Quaternion, SMatrix, SVector, SymmetricEigen, UnitQuaternion, Vector3,
    Vector4,
};

use super::lie::skew;
use super::{CalibrationError, Method, Motion};

/// Real and dual part of the unit dual quaternion of `m` (the sign of `m`'s quaternion kept).
fn dual_quaternion(m: &Isometry3<f64>) -> (Quaternion<f64>, Quaternion<f64>) {
    let q = *m.rotation.quaternion();
    let t = m.translation.vector;
    let dual = Quaternion::new(0.0, t.x, t.y, t.z) * q * 0.5;
    (q, dual)
}

/// Solves `A·X = X·B` by Daniilidis' dual-quaternion method.
pub fn daniilidis(motions: &[Motion]) -> Result<Isometry3<f64>, CalibrationError> {
    // With `S₁ = [a − b, [a + b]×]` and `S₂ = [a′ − b′, [a′ + b′]×]` (3×4) a block is
    // `[[S₁, 0], [S₂, S₁]]`, so its normal matrix is `[[S₁ᵀS₁ + S₂ᵀS₂, S₂ᵀS₁], [S₁ᵀS₂, S₁ᵀS₁]]`:
    // three 4×4 sums suffice.
    let (mut s11, mut s22, mut s21) = (Matrix4::zeros(), Matrix4::zeros(), Matrix4::zeros());
    for m in motions {
        let (qa, da) = dual_quaternion(&m.a);
        let (qb, db) = dual_quaternion(&m.b);
        let (a, b, a_, b_) = (qa.imag(), qb.imag(), da.imag(), db.imag());
        let block = |d: Vector3<f64>, s: Vector3<f64>| {
            let mut out = SMatrix::<f64, 3, 4>::zeros();
            out.set_column(0, &d);
            out.fixed_view_mut::<3, 3>(0, 1).copy_from(&skew(&s));
            out
        };
        let (s1, s2) = (block(a - b, a + b), block(a_ - b_, a_ + b_));
        s11 += s1.transpose() * s1;
        s22 += s2.transpose() * s2;
        s21 += s2.transpose() * s1;
    }
    let mut normal = SMatrix::<f64, 8, 8>::zeros();
    normal.fixed_view_mut::<4, 4>(0, 0).copy_from(&(s11 + s22));
    normal.fixed_view_mut::<4, 4>(0, 4).copy_from(&s21);
    normal
        .fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&s21.transpose());
    normal.fixed_view_mut::<4, 4>(4, 4).copy_from(&s11);
    let eig = SymmetricEigen::new(normal);
    let mut idx: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
    idx.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let v1: SVector<f64, 8> = eig.eigenvectors.column(idx[0]).into();
    let v2: SVector<f64, 8> = eig.eigenvectors.column(idx[1]).into();
    let (u1, w1) = (
        v1.fixed_rows::<4>(0).into_owned(),
        v1.fixed_rows::<4>(4).into_owned(),
    );
    let (u2, w2) = (
        v2.fixed_rows::<4>(0).into_owned(),
        v2.fixed_rows::<4>(4).into_owned(),
    );
    // Both roots of the orthogonality constraint give a candidate; with noise the textbook
    // rule (larger real-part norm) can pick the spurious one, so keep the one that fits the
    // motions best (Frobenius norm of A·X − X·B: metres and unitless rotation entries; for
    // rotations `‖R₁ − R₂‖² = 8·(1 − (q₁·q₂)²)`).
    let mut best: Option<(f64, Isometry3<f64>)> = None;
    for (l1, l2) in null_space_weights(&u1, &w1, &u2, &w2).into_iter().flatten() {
        let Some(x) = candidate(&(u1 * l1 + u2 * l2), &(w1 * l1 + w2 * l2)) else {
            continue;
        };
        let misfit: f64 = motions
            .iter()
            .map(|m| {
                let (ax, xb) = (m.a * x, x * m.b);
                let cos = ax.rotation.coords.dot(&xb.rotation.coords);
                8.0 * (1.0 - cos * cos)
                    + (ax.translation.vector - xb.translation.vector).norm_squared()
            })
            .sum();
        if best.as_ref().is_none_or(|(b, _)| misfit < *b) {
            best = Some((misfit, x));
        }
    }
    best.map(|(_, x)| x).ok_or(CalibrationError::SolverFailed {
        method: Method::Daniilidis,
        reason: "no unit dual quaternion in the null space",
    })
}

/// `X` from the real part `q` and the dual part `d` of its dual quaternion.
fn candidate(q: &Vector4<f64>, d: &Vector4<f64>) -> Option<Isometry3<f64>> {
    let q = Quaternion::new(q[0], q[1], q[2], q[3]);
    let d = Quaternion::new(d[0], d[1], d[2], d[3]);
    let rotation = UnitQuaternion::try_new(q, 1e-300)?;
    let t = (d * rotation.quaternion().conjugate() * 2.0).imag();
    Some(Isometry3::from_parts(t.into(), rotation))
}

/// Both `(λ₁, λ₂)` (one per root) with `|λ₁u₁ + λ₂u₂| = 1` and `(λ₁u₁ + λ₂u₂)·(λ₁w₁ + λ₂w₂) = 0`.
fn null_space_weights(
    u1: &Vector4<f64>,
    w1: &Vector4<f64>,
    u2: &Vector4<f64>,
    w2: &Vector4<f64>,
) -> [Option<(f64, f64)>; 2] {
    // Orthogonality: a·s² + b·s + c = 0 for s = λ₁/λ₂ (or, swapped, for λ₂/λ₁).
    let (a, b, c) = (u1.dot(w1), u1.dot(w2) + u2.dot(w1), u2.dot(w2));
    let swapped = a.abs() < c.abs();
    let (a, c) = if swapped { (c, a) } else { (a, c) };
    let (p, q) = if swapped { (u2, u1) } else { (u1, u2) };
    let roots = if a.abs() > 1e-300 {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)]
    } else if b.abs() > 1e-300 {
        [-c / b, -c / b]
    } else {
        [0.0, 0.0]
    };
    // Norm: |s·p + q|² · λ² = 1.
    roots.map(|s| {
        let n2 = (p * s + q).norm_squared();
        if n2.is_nan() || n2 <= 1e-300 {
            return None;
        }
        let lq = 1.0 / n2.sqrt();
        let lp = s * lq;
        Some(if swapped { (lq, lp) } else { (lp, lq) })
    })
}
