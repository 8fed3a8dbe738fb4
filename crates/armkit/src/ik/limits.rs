//! Joint limits and multiples of 2π for revolute joints: wrapping an analytic solution into the
//! limits, enumerating every 2π-equivalent inside them, the weighted joint distance used by
//! `nearest(seed)`, and the distinct-solution count used to compare with IK-Geo.

use std::f64::consts::TAU;

use crate::model::{JointKind, Model};

/// Position limits of a 6-joint chain \[rad\], and which joints may be shifted by 2π.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointBounds {
    /// Lower limits \[rad\]; `-∞` for none.
    pub lower: [f64; 6],
    /// Upper limits \[rad\]; `+∞` for none.
    pub upper: [f64; 6],
}

impl JointBounds {
    /// The limits of the first six joints of `model` (continuous joints are unbounded).
    pub fn from_model(model: &Model) -> Self {
        let mut b = Self::unbounded();
        for (i, j) in model.joints.iter().take(6).enumerate() {
            if j.kind != JointKind::Continuous {
                b.lower[i] = j.limits.lower;
                b.upper[i] = j.limits.upper;
            }
        }
        b
    }

    /// No limits.
    pub fn unbounded() -> Self {
        Self {
            lower: [f64::NEG_INFINITY; 6],
            upper: [f64::INFINITY; 6],
        }
    }

    /// `q` with every joint moved by a multiple of 2π to the equivalent inside the limits that
    /// is closest to `reference[i]`; `None` when some joint has no equivalent inside its limits.
    #[inline]
    pub fn wrap_near(&self, q: &[f64; 6], reference: &[f64; 6]) -> Option<[f64; 6]> {
        let mut out = *q;
        for i in 0..6 {
            out[i] = closest_equivalent(q[i], reference[i], self.lower[i], self.upper[i])?;
        }
        Some(out)
    }

    /// Whether every joint's limits contain `[−π, π]`, so that [`JointBounds::wrap`] leaves a
    /// configuration in `(−π, π]` unchanged.
    #[inline]
    pub fn contains_principal(&self) -> bool {
        use std::f64::consts::PI;
        (0..6).all(|i| self.lower[i] <= -PI && self.upper[i] >= PI)
    }

    /// `q` wrapped into the limits, each joint at the equivalent closest to its value in
    /// `(−π, π]` (that is, closest to zero).
    #[inline]
    pub fn wrap(&self, q: &[f64; 6]) -> Option<[f64; 6]> {
        self.wrap_near(q, &[0.0; 6])
    }

    /// Every 2π-equivalent of `q` inside the limits (an allocation-free iterator). Joints
    /// without finite limits contribute only the value closest to zero.
    pub fn equivalents(&self, q: &[f64; 6]) -> Equivalents {
        let mut first = [0.0; 6];
        let mut count = [0usize; 6];
        let mut empty = false;
        for i in 0..6 {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if lo.is_finite() && hi.is_finite() {
                // Smallest q + 2πk ≥ lo.
                let k = ((lo - q[i]) / TAU).ceil();
                let v = q[i] + k * TAU;
                let mut v = if v - TAU >= lo - EDGE { v - TAU } else { v };
                if v < lo - EDGE {
                    v += TAU;
                }
                first[i] = v;
                count[i] = if v > hi + EDGE {
                    0
                } else {
                    ((hi + EDGE - v) / TAU).floor() as usize + 1
                };
            } else {
                match closest_equivalent(q[i], 0.0, lo, hi) {
                    Some(v) => {
                        first[i] = v;
                        count[i] = 1;
                    }
                    None => count[i] = 0,
                }
            }
            empty |= count[i] == 0;
        }
        Equivalents {
            first,
            count,
            index: [0; 6],
            done: empty,
        }
    }
}

/// Slack on the limits [rad] so that a solution computed exactly at a limit is kept.
const EDGE: f64 = 1e-12;

/// `value + 2πk` inside `[lo, hi]` closest to `reference`, if any.
#[inline]
pub fn closest_equivalent(value: f64, reference: f64, lo: f64, hi: f64) -> Option<f64> {
    if lo > hi {
        return None;
    }
    let target = reference.clamp(lo, hi);
    if value >= lo && value <= hi && (value - target).abs() <= std::f64::consts::PI {
        return Some(value); // the common case, without rounding
    }
    let v = value + ((target - value) / TAU).round() * TAU;
    [v, v - TAU, v + TAU]
        .into_iter()
        .filter(|c| *c >= lo - EDGE && *c <= hi + EDGE)
        .min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs()))
}

/// Iterator over the 2π-equivalents of a configuration inside the limits, from
/// [`JointBounds::equivalents`].
#[derive(Clone, Debug)]
pub struct Equivalents {
    first: [f64; 6],
    count: [usize; 6],
    index: [usize; 6],
    done: bool,
}

impl Iterator for Equivalents {
    type Item = [f64; 6];

    fn next(&mut self) -> Option<[f64; 6]> {
        if self.done {
            return None;
        }
        let mut q = self.first;
        for (v, k) in q.iter_mut().zip(&self.index) {
            *v += *k as f64 * TAU;
        }
        // Advance the mixed-radix counter.
        let mut i = 0;
        loop {
            if i == 6 {
                self.done = true;
                break;
            }
            self.index[i] += 1;
            if self.index[i] < self.count[i] {
                break;
            }
            self.index[i] = 0;
            i += 1;
        }
        Some(q)
    }
}

/// Weighted joint distance `sqrt(Σ wᵢ (aᵢ − bᵢ)²)` \[rad\]. Missing weights count as 1.
pub fn weighted_distance(a: &[f64], b: &[f64], weights: Option<&[f64]>) -> f64 {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let w = weights.and_then(|w| w.get(i)).copied().unwrap_or(1.0);
            w * (x - y) * (x - y)
        })
        .sum::<f64>()
        .sqrt()
}

/// Whether `a` and `b` are the same configuration modulo 2π on every joint, within `tol` \[rad\].
pub fn same_modulo_tau(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            let d = (x - y).rem_euclid(TAU);
            d.min(TAU - d) <= tol
        })
}

/// The number of distinct configurations in `solutions` (modulo 2π, within `tol` \[rad\] on
/// every joint): IK-Geo's count of exact solutions, where its least-squares results have been
/// left out and coincident roots count once.
pub fn count_distinct(solutions: &[[f64; 6]], tol: f64) -> usize {
    let mut n = 0;
    for (i, s) in solutions.iter().enumerate() {
        if !solutions[..i].iter().any(|t| same_modulo_tau(s, t, tol)) {
            n += 1;
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn equivalents_span_the_limits() {
        let mut b = JointBounds::unbounded();
        b.lower = [-TAU; 6];
        b.upper = [TAU; 6];
        b.lower[2] = -PI;
        b.upper[2] = PI;
        let q = [0.5, -3.0, 1.0, 0.0, 3.0, -0.1];
        let all: Vec<_> = b.equivalents(&q).collect();
        // Joint 3 (±π) has one value, joint 4 (0 in [−2π, 2π]) three, the others two each.
        assert_eq!(all.len(), 2 * 2 * 3 * 2 * 2);
        for e in &all {
            assert!(same_modulo_tau(e, &q, 1e-12));
            assert!((0..6).all(|i| e[i] >= b.lower[i] && e[i] <= b.upper[i]));
        }
        assert_eq!(count_distinct(&all, 1e-9), 1);
        // [−π, π] on joint 3 and [−2π, 2π] elsewhere: wrap keeps a configuration in (−π, π].
        assert!(b.contains_principal());
        let q = [PI, -3.0, 1.0, 0.0, 3.0, -0.1];
        assert_eq!(b.wrap(&q), Some(q));
        b.upper[2] = 3.0;
        assert!(!b.contains_principal());
    }

    #[test]
    fn closest_equivalent_respects_limits() {
        assert_eq!(closest_equivalent(3.0, -3.0, -PI, PI), Some(3.0));
        let v = closest_equivalent(3.0, -3.0, -TAU, TAU).unwrap();
        assert!((v - (3.0 - TAU)).abs() < 1e-15);
        assert_eq!(closest_equivalent(3.0, 0.0, -1.0, 1.0), None);
        let w = closest_equivalent(-0.1, 100.0, -TAU, TAU).unwrap();
        assert!((w - (TAU - 0.1)).abs() < 1e-12);
    }
}
