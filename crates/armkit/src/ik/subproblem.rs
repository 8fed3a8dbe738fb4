//! The canonical geometric subproblems of inverse kinematics, in the form of IK-Geo
//! (A. J. Elias and J. T. Wen, "IK-Geo: Unified robot inverse kinematics using subproblem
//! decomposition", arXiv:2211.05737, 2022), itself after Paden and Kahan.
//!
//! `rot(k, θ)` is the rotation by `θ` [rad] about the unit axis `k` (right-handed). Every
//! function is allocation-free and reports whether its answer is exact or a least-squares
//! fallback, so that the callers can type unreachable and singular cases.

use nalgebra::Vector3;

/// Relative tolerance under which a subproblem counts as degenerate (its answer is free).
pub(crate) const DEGENERATE: f64 = 1e-12;

/// `rot(k, θ)·p` by Rodrigues' formula.
#[inline]
pub(crate) fn rotate(k: &Vector3<f64>, theta: f64, p: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = theta.sin_cos();
    rotate_sc(k, s, c, p)
}

/// Subproblem 1: `θ` with `rot(k, θ)·p = q` (least squares when `|p| ≠ |q|` or the
/// components along `k` differ). Returns `None` when `p` lies on the axis, where every `θ`
/// is a solution.
#[inline]
pub(crate) fn sp1(k: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>) -> Option<f64> {
    let kxp = k.cross(p);
    // Component of p perpendicular to k is -k×(k×p); its norm is |k×p|.
    let scale = p.norm().max(q.norm()).max(1e-300);
    if kxp.norm() < DEGENERATE * scale {
        return None;
    }
    let perp = kxp.cross(k); // p - (k·p)k
    Some(kxp.dot(q).atan2(perp.dot(q)))
}

/// The outcome of subproblem 4 (and 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sp4 {
    /// Two distinct exact solutions.
    Two(f64, f64),
    /// One (double) solution at a tangency (`|r/ρ|` in `[1, 1 + tangent_tol]`).
    Tangent(f64),
    /// Every angle solves it (`p` on the axis and the equation holds).
    Free,
    /// No exact solution: the least-squares angle and the residual of the equation.
    LeastSquares(f64, f64),
}

/// Subproblem 4: `θ` with `hᵀ·rot(k, θ)·p = d` (`h` need not be unit). `tangent_tol` is the
/// relative width of the band in which two solutions are merged into one tangent solution.
#[inline]
pub(crate) fn sp4(
    h: &Vector3<f64>,
    k: &Vector3<f64>,
    p: &Vector3<f64>,
    d: f64,
    tangent_tol: f64,
) -> Sp4 {
    // hᵀ rot p = c0 + b cos θ + a sin θ
    let kp = k.dot(p);
    let c0 = h.dot(k) * kp;
    let b = h.dot(p) - c0;
    let a = h.dot(&k.cross(p));
    let rho = a.hypot(b);
    let r = d - c0;
    let scale = h.norm() * p.norm();
    if rho <= DEGENERATE * scale.max(1e-300) {
        return if r.abs() <= 1e-9 * scale.max(1.0) {
            Sp4::Free
        } else {
            Sp4::LeastSquares(0.0, r.abs())
        };
    }
    let phi = a.atan2(b);
    let x = r / rho;
    if x.abs() > 1.0 + tangent_tol {
        let theta = if x > 0.0 {
            phi
        } else {
            phi + std::f64::consts::PI
        };
        return Sp4::LeastSquares(wrap_pi(theta), r.abs() - rho);
    }
    if x.abs() >= 1.0 {
        let theta = if x > 0.0 {
            phi
        } else {
            phi + std::f64::consts::PI
        };
        return Sp4::Tangent(wrap_pi(theta));
    }
    let delta = x.acos();
    Sp4::Two(wrap_pi(phi + delta), wrap_pi(phi - delta))
}

/// Subproblem 3: `θ` with `|rot(k, θ)·p1 − p2| = d`, reduced to subproblem 4.
#[inline]
pub(crate) fn sp3(
    k: &Vector3<f64>,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    d: f64,
    tangent_tol: f64,
) -> Sp4 {
    // |R p1|² + |p2|² − 2 p2ᵀ R p1 = d²
    let rhs = 0.5 * (p1.norm_squared() + p2.norm_squared() - d * d);
    sp4(p2, k, p1, rhs, tangent_tol)
}

/// The outcome of subproblem 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sp2 {
    /// Up to two exact solutions `(θ1, θ2)`; the second equals the first at a tangency.
    Exact([(f64, f64); 2], usize),
    /// No exact solution: the least-squares pair.
    LeastSquares(f64, f64),
    /// `θ1` is free (`p1` on `k1`); only `θ2` is determined for a given `θ1`.
    FreeFirst,
}

/// Subproblem 2: `(θ1, θ2)` with `rot(k1, θ1)·p1 = rot(k2, θ2)·p2` for unit vectors `p1`,
/// `p2` and non-parallel unit axes `k1`, `k2`.
#[inline]
pub(crate) fn sp2(
    k1: &Vector3<f64>,
    p1: &Vector3<f64>,
    k2: &Vector3<f64>,
    p2: &Vector3<f64>,
) -> Sp2 {
    if k1.cross(p1).norm() < DEGENERATE {
        return Sp2::FreeFirst;
    }
    // x = α k1 + β k2 + γ (k1 × k2) with k1ᵀx = k1ᵀp1, k2ᵀx = k2ᵀp2, |x| = |p2|.
    let c = k1.dot(k2);
    let (u1, u2) = (k1.dot(p1), k2.dot(p2));
    let det = 1.0 - c * c;
    let alpha = (u1 - c * u2) / det;
    let beta = (u2 - c * u1) / det;
    let n = k1.cross(k2);
    let base = k1 * alpha + k2 * beta;
    let g2 = (p2.norm_squared() - base.norm_squared()) / n.norm_squared();
    let solve = |x: Vector3<f64>| -> Option<(f64, f64)> {
        // rot(k1, θ1) p1 = x  and  rot(k2, θ2) p2 = x
        Some((sp1(k1, p1, &x)?, sp1(k2, p2, &x)?))
    };
    if g2 < 0.0 {
        return match solve(base) {
            Some((t1, t2)) => Sp2::LeastSquares(t1, t2),
            None => Sp2::FreeFirst,
        };
    }
    let g = g2.sqrt();
    let (Some(a), Some(b)) = (solve(base + n * g), solve(base - n * g)) else {
        return Sp2::FreeFirst;
    };
    if g < 1e-15 {
        Sp2::Exact([a, a], 1)
    } else {
        Sp2::Exact([a, b], 2)
    }
}

/// `θ` wrapped into `(−π, π]` (no division for the common case `|θ| ≤ π`).
#[inline]
pub(crate) fn wrap_pi(theta: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if theta > -PI && theta <= PI {
        return theta;
    }
    let t = theta - TAU * (theta / TAU).round();
    if t <= -PI {
        t + TAU
    } else if t > PI {
        t - TAU
    } else {
        t
    }
}

/// `rot(k, θ)·p` with `(sin θ, cos θ)` given.
#[inline]
pub(crate) fn rotate_sc(k: &Vector3<f64>, s: f64, c: f64, p: &Vector3<f64>) -> Vector3<f64> {
    let kp = k.dot(p);
    p * c + k.cross(p) * s + k * (kp * (1.0 - c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z).normalize()
    }

    #[test]
    fn sp1_recovers_angle() {
        let k = unit(0.3, -0.2, 0.9);
        let p = Vector3::new(0.4, 1.0, -0.3);
        let q = rotate(&k, 1.234, &p);
        assert!((sp1(&k, &p, &q).unwrap() - 1.234).abs() < 1e-14);
        assert!(sp1(&k, &(k * 2.0), &q).is_none());
    }

    #[test]
    fn sp4_and_sp3_have_two_roots() {
        let k = unit(0.1, 0.7, 0.2);
        let h = Vector3::new(0.5, -0.1, 0.8);
        let p = Vector3::new(0.3, 0.2, -0.6);
        let d = h.dot(&rotate(&k, 0.7, &p));
        let Sp4::Two(a, b) = sp4(&h, &k, &p, d, 1e-9) else {
            panic!("expected two roots")
        };
        assert!((a - 0.7).abs() < 1e-12 || (b - 0.7).abs() < 1e-12);
        for t in [a, b] {
            assert!((h.dot(&rotate(&k, t, &p)) - d).abs() < 1e-14);
        }
        let p2 = Vector3::new(1.0, 0.0, 0.2);
        let d3 = (rotate(&k, -2.0, &p) - p2).norm();
        let Sp4::Two(a, b) = sp3(&k, &p, &p2, d3, 1e-9) else {
            panic!("expected two roots")
        };
        assert!((a + 2.0).abs() < 1e-12 || (b + 2.0).abs() < 1e-12);
        assert!(matches!(sp4(&h, &k, &p, 10.0, 1e-9), Sp4::LeastSquares(..)));
    }

    #[test]
    fn sp2_recovers_both_angles() {
        let k1 = unit(0.0, 0.2, 1.0);
        let k2 = unit(1.0, 0.1, 0.0);
        let p2 = unit(0.3, 0.5, 0.4);
        let (t1, t2) = (0.4, -1.1);
        // rot(k1, t1) p1 = rot(k2, t2) p2  with p1 = rot(k1, -t1) rot(k2, t2) p2
        let p1 = rotate(&k1, -t1, &rotate(&k2, t2, &p2));
        let Sp2::Exact(s, n) = sp2(&k1, &p1, &k2, &p2) else {
            panic!("expected exact")
        };
        assert_eq!(n, 2);
        assert!(s
            .iter()
            .any(|&(a, b)| (a - t1).abs() < 1e-12 && (b - t2).abs() < 1e-12));
    }
}
