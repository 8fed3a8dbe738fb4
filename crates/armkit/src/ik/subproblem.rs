//! The canonical geometric subproblems of inverse kinematics, in the form of IK-Geo
//! (A. J. Elias and J. T. Wen, "IK-Geo: Unified robot inverse kinematics using subproblem
//! decomposition", arXiv:2211.05737, 2022), itself after Paden and Kahan.
//!
//! `rot(k, θ)` is the rotation by `θ` [rad] about the unit axis `k` (right-handed). Every angle
//! is carried as its [`SinCos`] pair rather than its value, so that a solver composes rotations
//! with products and square roots only and takes each joint angle's `atan2` once, at the end
//! (`acos x` becomes the pair `(√(1 − x²), x)`). Subproblems 2–4 are prepared once with their
//! constant vectors and solved per right-hand side. Every function is allocation-free and
//! reports whether its answer is exact or a least-squares fallback, so that the callers can
//! type unreachable and singular cases.

use nalgebra::Vector3;

use crate::spatial::trig;

/// Relative tolerance under which a subproblem counts as degenerate (its answer is free).
pub(crate) const DEGENERATE: f64 = 1e-12;

/// Within this distance of ±1 the cosine `x` of a subproblem-4 half-angle is a tangency: its
/// rounding alone moves the two roots `±acos x` apart by up to `2·√(2·ROUNDING)` ≈ 8e-8 rad.
const ROUNDING: f64 = 4.0 * f64::EPSILON;

/// An angle `θ` as `(sin θ, cos θ)`, a unit pair.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct SinCos {
    /// `sin θ`.
    pub s: f64,
    /// `cos θ`.
    pub c: f64,
}

impl SinCos {
    /// The zero angle.
    pub const ZERO: SinCos = SinCos { s: 0.0, c: 1.0 };
    /// The angle π.
    pub const PI: SinCos = SinCos { s: 0.0, c: -1.0 };

    /// The pair of an angle given by its value [rad].
    #[inline]
    pub fn of(theta: f64) -> Self {
        let (s, c) = trig::sin_cos(theta);
        Self { s, c }
    }

    /// The angle `atan2(y, x)` of a non-zero vector `(x, y)`, as a unit pair.
    #[inline]
    pub fn from_vector(y: f64, x: f64) -> Self {
        let inv = 1.0 / (x * x + y * y).sqrt();
        Self {
            s: y * inv,
            c: x * inv,
        }
    }

    /// `θ + φ`.
    #[inline]
    pub fn add(self, phi: SinCos) -> Self {
        Self {
            s: self.s * phi.c + self.c * phi.s,
            c: self.c * phi.c - self.s * phi.s,
        }
    }

    /// `θ − φ`.
    #[inline]
    pub fn sub(self, phi: SinCos) -> Self {
        self.add(phi.neg())
    }

    /// `−θ`.
    #[inline]
    pub fn neg(self) -> Self {
        Self {
            s: -self.s,
            c: self.c,
        }
    }
}

/// `rot(k, θ)·p` by Rodrigues' formula.
#[inline]
pub(crate) fn rotate(k: &Vector3<f64>, theta: SinCos, p: &Vector3<f64>) -> Vector3<f64> {
    let kp = k.dot(p);
    p * theta.c + k.cross(p) * theta.s + k * (kp * (1.0 - theta.c))
}

/// Subproblem 1: `θ` with `rot(k, θ)·p = q` (least squares when `|p| ≠ |q|` or the
/// components along `k` differ), as the `atan2` arguments `(y, x)`, proportional to
/// `(sin θ, cos θ)` by `|k × p|·|k × q|`. Returns `None` when `p` lies on the axis, where every
/// `θ` is a solution.
#[inline]
pub(crate) fn sp1(k: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>) -> Option<(f64, f64)> {
    let kxp = k.cross(p);
    // Component of p perpendicular to k is −k×(k×p); its norm is |k×p|.
    let scale2 = p.norm_squared().max(q.norm_squared());
    if kxp.norm_squared() <= DEGENERATE * DEGENERATE * scale2 {
        return None;
    }
    let perp = kxp.cross(k); // p − (k·p)k
    Some((kxp.dot(q), perp.dot(q)))
}

/// Subproblem 1 about the `z` axis of the vectors' frame: as [`sp1`] with `k = z`, given the
/// squared scale of `p` and `q` for the degenerate test (`|p|² = |q|²` for an exact solution).
#[inline]
pub(crate) fn sp1_z(p: &Vector3<f64>, q: &Vector3<f64>, scale2: f64) -> Option<(f64, f64)> {
    if p.x * p.x + p.y * p.y <= DEGENERATE * DEGENERATE * scale2 {
        return None;
    }
    Some((p.x * q.y - p.y * q.x, p.x * q.x + p.y * q.y))
}

/// The kind of a subproblem-4 (or 3) outcome.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RootKind {
    /// Two distinct exact solutions, `φ + δ` and `φ − δ`.
    Two,
    /// One (double) solution `φ + δ` at a tangency (`|r/ρ|` in `[1 − 4ε, 1 + tangent_tol]`,
    /// `δ` = 0 or π).
    Tangent,
    /// Every angle solves it (`p` on the axis and the equation holds); `δ` is 0 and the caller
    /// picks the angle.
    Free,
    /// No exact solution: `φ + δ` is the least-squares angle (`δ` = 0 or π), with the residual
    /// of the equation.
    LeastSquares(f64),
}

/// The roots `φ ± δ` of subproblem 4 (and 3), `δ ∈ [0, π]`: both for [`RootKind::Two`],
/// otherwise only `φ + δ`. `φ` depends only on the equation's coefficients, so a solver that
/// solves one equation for many right-hand sides takes its angle once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Roots {
    pub phi: SinCos,
    pub delta: SinCos,
    pub kind: RootKind,
}

/// Subproblem 4, `θ` with `hᵀ·rot(k, θ)·p = d` (`h` need not be unit), prepared for any `d`:
/// `hᵀ·rot(k, θ)·p = c0 + ρ·cos(θ − φ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sp4 {
    c0: f64,
    rho: f64,
    inv_rho: f64,
    phi: SinCos,
    /// `|h|·|p|`, the scale of the degenerate tests.
    scale: f64,
}

impl Sp4 {
    /// The coefficients of `hᵀ·rot(k, θ)·p` (`k` unit).
    pub fn new(h: &Vector3<f64>, k: &Vector3<f64>, p: &Vector3<f64>) -> Self {
        // hᵀ rot p = c0 + b cos θ + a sin θ
        let c0 = h.dot(k) * k.dot(p);
        let b = h.dot(p) - c0;
        let a = h.dot(&k.cross(p));
        Self::from_coefficients(c0, a, b, h.norm() * p.norm())
    }

    /// The equation `c0 + b·cos θ + a·sin θ = d` with the scale `|h|·|p|` of its terms.
    #[inline]
    pub fn from_coefficients(c0: f64, a: f64, b: f64, scale: f64) -> Self {
        let rho = (a * a + b * b).sqrt();
        let inv_rho = 1.0 / rho;
        Self {
            c0,
            rho,
            inv_rho,
            phi: if rho > 0.0 {
                SinCos {
                    s: a * inv_rho,
                    c: b * inv_rho,
                }
            } else {
                SinCos::ZERO
            },
            scale,
        }
    }

    /// `φ`: the roots are `φ ± δ`.
    pub fn phi(&self) -> SinCos {
        self.phi
    }

    /// The roots for the right-hand side `d`. `tangent_tol` is the relative width of the band
    /// in which two solutions are merged into one tangent solution.
    #[inline]
    pub fn solve(&self, d: f64, tangent_tol: f64) -> Roots {
        let r = d - self.c0;
        let roots = |delta, kind| Roots {
            phi: self.phi,
            delta,
            kind,
        };
        if self.rho <= DEGENERATE * self.scale.max(1e-300) {
            return if r.abs() <= 1e-9 * self.scale.max(1.0) {
                roots(SinCos::ZERO, RootKind::Free)
            } else {
                roots(SinCos::ZERO, RootKind::LeastSquares(r.abs()))
            };
        }
        // cos(θ − φ) = x: θ = φ ± acos x.
        let x = r * self.inv_rho;
        let nearest = || if x > 0.0 { SinCos::ZERO } else { SinCos::PI };
        if x.abs() > 1.0 + tangent_tol {
            return roots(nearest(), RootKind::LeastSquares(r.abs() - self.rho));
        }
        if x.abs() >= 1.0 - ROUNDING {
            return roots(nearest(), RootKind::Tangent);
        }
        let delta = SinCos {
            s: ((1.0 - x) * (1.0 + x)).sqrt(),
            c: x,
        };
        roots(delta, RootKind::Two)
    }
}

/// Subproblem 3, `θ` with `|rot(k, θ)·p1 − p2| = d`, prepared for any `d` as subproblem 4:
/// `p2ᵀ·rot(k, θ)·p1 = (|p1|² + |p2|² − d²)/2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sp3 {
    sp4: Sp4,
    half_sum: f64,
}

impl Sp3 {
    /// Prepares the subproblem (`k` unit).
    pub fn new(k: &Vector3<f64>, p1: &Vector3<f64>, p2: &Vector3<f64>) -> Self {
        Self {
            sp4: Sp4::new(p2, k, p1),
            half_sum: 0.5 * (p1.norm_squared() + p2.norm_squared()),
        }
    }

    /// `φ`: the roots are `φ ± δ`.
    pub fn phi(&self) -> SinCos {
        self.sp4.phi()
    }

    /// The roots for the distance `d` given as `d²` [m²].
    #[inline]
    pub fn solve(&self, d_squared: f64, tangent_tol: f64) -> Roots {
        self.sp4.solve(self.half_sum - 0.5 * d_squared, tangent_tol)
    }
}

/// The outcome of subproblem 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sp2Roots {
    /// Up to two exact solutions `(θ1, θ2)`; the second equals the first at a tangency.
    Exact([(SinCos, SinCos); 2], usize),
    /// No exact solution: the least-squares pair.
    LeastSquares(SinCos, SinCos),
    /// `θ1` is free (`p1` on `k1`); only `θ2` is determined for a given `θ1`.
    FreeFirst,
}

/// Subproblem 2, `(θ1, θ2)` with `rot(k1, θ1)·p1 = rot(k2, θ2)·p2` for unit vectors `p1`, `p2`
/// and non-parallel unit axes `k1`, `k2`, prepared for any `p1`. The common point is
/// `x = α·k1 + β·k2 ± γ·(k1 × k2)` with `k1ᵀx = k1ᵀp1`, `k2ᵀx = k2ᵀp2` and `|x| = |p2|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sp2 {
    k1: Vector3<f64>,
    k2: Vector3<f64>,
    p2: Vector3<f64>,
    /// `k1ᵀk2`.
    c: f64,
    /// `1 − (k1ᵀk2)²`.
    det: f64,
    /// `k1 × k2` and its squared norm.
    n: Vector3<f64>,
    n2: f64,
}

impl Sp2 {
    /// Prepares the subproblem for the axes `k1`, `k2` and the vector `p2`.
    pub fn new(k1: &Vector3<f64>, k2: &Vector3<f64>, p2: &Vector3<f64>) -> Self {
        let c = k1.dot(k2);
        let n = k1.cross(k2);
        Self {
            k1: *k1,
            k2: *k2,
            p2: *p2,
            c,
            det: 1.0 - c * c,
            n,
            n2: n.norm_squared(),
        }
    }

    /// The solutions for `p1`.
    #[inline]
    pub fn solve(&self, p1: &Vector3<f64>) -> Sp2Roots {
        let (k1, k2, p2) = (&self.k1, &self.k2, &self.p2);
        if k1.cross(p1).norm_squared() < DEGENERATE * DEGENERATE {
            return Sp2Roots::FreeFirst;
        }
        let (u1, u2) = (k1.dot(p1), k2.dot(p2));
        let alpha = (u1 - self.c * u2) / self.det;
        let beta = (u2 - self.c * u1) / self.det;
        let base = k1 * alpha + k2 * beta;
        let g2 = (p2.norm_squared() - base.norm_squared()) / self.n2;
        // rot(k1, θ1) p1 = x  and  rot(k2, θ2) p2 = x
        let solve = |x: &Vector3<f64>| -> Option<(SinCos, SinCos)> {
            let (y1, x1) = sp1(k1, p1, x)?;
            let (y2, x2) = sp1(k2, p2, x)?;
            Some((SinCos::from_vector(y1, x1), SinCos::from_vector(y2, x2)))
        };
        if g2 < 0.0 {
            return match solve(&base) {
                Some((t1, t2)) => Sp2Roots::LeastSquares(t1, t2),
                None => Sp2Roots::FreeFirst,
            };
        }
        let g = g2.sqrt();
        let (Some(a), Some(b)) = (solve(&(base + self.n * g)), solve(&(base - self.n * g))) else {
            return Sp2Roots::FreeFirst;
        };
        if g < 1e-15 {
            Sp2Roots::Exact([a, a], 1)
        } else {
            Sp2Roots::Exact([a, b], 2)
        }
    }
}

/// `θ ∈ (−3π, 3π)` wrapped into `(−π, π]` by at most one turn, without branches: the solvers
/// wrap sums of two angles, half of which lie outside, so a branch would be mispredicted half
/// the time. Exact for `|θ| < π`.
#[inline]
pub(crate) fn wrap_turn(theta: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // Two masks and two additions (at most one of them is not 0).
    let down = if theta > PI { TAU } else { 0.0 };
    let up = if theta <= -PI { TAU } else { 0.0 };
    (theta - down) + up
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z).normalize()
    }

    fn angle(a: SinCos) -> f64 {
        a.s.atan2(a.c)
    }

    #[test]
    fn sin_cos_pairs_compose() {
        let (a, b) = (SinCos::of(0.4), SinCos::of(-1.3));
        assert!((angle(a.add(b)) + 0.9).abs() < 1e-15);
        assert!((angle(a.sub(b)) - 1.7).abs() < 1e-15);
        assert!((angle(a.add(SinCos::PI)) - (0.4 - std::f64::consts::PI)).abs() < 1e-15);
        assert!((angle(SinCos::from_vector(-3.0, 4.0)) - (-3.0f64).atan2(4.0)).abs() < 1e-15);
    }

    #[test]
    fn wrap_turn_wraps() {
        use std::f64::consts::PI;
        for (theta, expected) in [
            (0.3, 0.3),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI - 0.5, PI - 0.5),
            (-3.0 * PI + 0.25, -PI + 0.25),
            (-1.5 * PI, 0.5 * PI),
        ] {
            assert!((wrap_turn(theta) - expected).abs() < 1e-15, "{theta}");
        }
        assert_eq!(wrap_turn(-0.7), -0.7);
    }

    #[test]
    fn sp1_recovers_angle() {
        let k = unit(0.3, -0.2, 0.9);
        let p = Vector3::new(0.4, 1.0, -0.3);
        let q = rotate(&k, SinCos::of(1.234), &p);
        let (y, x) = sp1(&k, &p, &q).unwrap();
        assert!((y.atan2(x) - 1.234).abs() < 1e-14);
        assert!(sp1(&k, &(k * 2.0), &q).is_none());
        let scale2 = p.norm_squared();
        assert_eq!(sp1_z(&p, &q, scale2), sp1(&Vector3::z(), &p, &q));
        assert!(sp1_z(&Vector3::z(), &q, 1.0).is_none());
    }

    #[test]
    fn sp4_and_sp3_have_two_roots() {
        let k = unit(0.1, 0.7, 0.2);
        let h = Vector3::new(0.5, -0.1, 0.8);
        let p = Vector3::new(0.3, 0.2, -0.6);
        let d = h.dot(&rotate(&k, SinCos::of(0.7), &p));
        let sp4 = Sp4::new(&h, &k, &p);
        let r = sp4.solve(d, 1e-9);
        assert_eq!(r.kind, RootKind::Two);
        let (a, b) = (r.phi.add(r.delta), r.phi.sub(r.delta));
        assert!((angle(a) - 0.7).abs() < 1e-12 || (angle(b) - 0.7).abs() < 1e-12);
        for t in [a, b] {
            assert!((h.dot(&rotate(&k, t, &p)) - d).abs() < 1e-14);
        }
        let p2 = Vector3::new(1.0, 0.0, 0.2);
        let d3 = (rotate(&k, SinCos::of(-2.0), &p) - p2).norm();
        let r = Sp3::new(&k, &p, &p2).solve(d3 * d3, 1e-9);
        assert_eq!(r.kind, RootKind::Two);
        let (a, b) = (r.phi.add(r.delta), r.phi.sub(r.delta));
        assert!((angle(a) + 2.0).abs() < 1e-12 || (angle(b) + 2.0).abs() < 1e-12);
        assert!(matches!(
            sp4.solve(10.0, 1e-9).kind,
            RootKind::LeastSquares(..)
        ));
    }

    #[test]
    fn sp2_recovers_both_angles() {
        let k1 = unit(0.0, 0.2, 1.0);
        let k2 = unit(1.0, 0.1, 0.0);
        let p2 = unit(0.3, 0.5, 0.4);
        let (t1, t2) = (0.4, -1.1);
        // rot(k1, t1) p1 = rot(k2, t2) p2  with p1 = rot(k1, -t1) rot(k2, t2) p2
        let p1 = rotate(&k1, SinCos::of(-t1), &rotate(&k2, SinCos::of(t2), &p2));
        let Sp2Roots::Exact(s, n) = Sp2::new(&k1, &k2, &p2).solve(&p1) else {
            panic!("expected exact")
        };
        assert_eq!(n, 2);
        assert!(s
            .iter()
            .any(|&(a, b)| (angle(a) - t1).abs() < 1e-12 && (angle(b) - t2).abs() < 1e-12));
    }
}
