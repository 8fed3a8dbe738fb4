//! Motion validation: whether the straight joint-space segment between two configurations is
//! free, checked at a fixed resolution (default 1/32 rad) in bisection (van der Corput) order,
//! so that a collision in the middle of a long edge is found after a few checks.
//!
//! With a checker that takes batches of `B` configurations, the edge's `n` states are split
//! into `B` consecutive blocks of `m = ⌈n/B⌉`, one per lane, and each round checks the same
//! offset in every block (VAMP's "rake"): the first round covers the edge evenly at stride `m`,
//! the later ones bisect the blocks.
//!
//! In swept mode ([`DiscreteMotionValidator::set_swept`]) a checker that can bound the motion
//! of its geometry certifies the whole edge, not only its samples: the edge is cut into pieces
//! of the resolution, each checked at its middle with the geometry grown by how far it can move
//! within the piece; a piece that fails is halved, down to 2⁻¹² of its first length, before the
//! edge is declared in collision.

use crate::error::{check_parameter, Result};
use crate::state_space::JointSpace;
use crate::validity::StateValidityChecker;

/// Default edge resolution \[rad\]: the largest distance between two checked states of an edge.
pub const DEFAULT_RESOLUTION: f64 = 1.0 / 32.0;

/// What planners see: the state space, state validity (limits and collision), and edges.
pub trait MotionValidator {
    /// The state space.
    fn space(&self) -> &JointSpace;
    /// Whether `q` lies inside the limits and is collision-free.
    fn is_valid(&mut self, q: &[f64]) -> bool;
    /// Whether every configuration of `qs` (`dim` values each, back to back) is valid; a
    /// checker may answer conservatively (`false` for a set [`Self::is_valid`] would pass), so
    /// callers fall back to [`Self::is_valid`] on `false`.
    fn all_valid(&mut self, qs: &[f64]) -> bool {
        let dim = self.space().dim();
        qs.chunks(dim).all(|q| self.is_valid(q))
    }
    /// Whether the segment `a → b` is free, `b` included; `a` is taken as already valid and
    /// both as inside the limits (the joint box is convex, so the segment is too).
    fn check_motion(&mut self, a: &[f64], b: &[f64]) -> bool;
    /// Number of configurations checked for collision so far.
    fn collision_checks(&self) -> u64;
}

/// Checks edges by sampling states at most `resolution` apart (weighted distance).
#[derive(Clone, Debug)]
pub struct DiscreteMotionValidator<C> {
    space: JointSpace,
    checker: C,
    resolution: f64,
    scratch: Vec<f64>,
    /// Configurations of one batch, one after another.
    batch: Vec<f64>,
    checks: u64,
    /// Swept mode, and the scratch of batched checks: the edge's joint displacement, the pieces
    /// `(t0, t1)` still to check (a stack), and each batch lane's parameter or half-width.
    swept: bool,
    dq: Vec<f64>,
    pieces: Vec<(f64, f64)>,
    halves: Vec<f64>,
}

/// Halvings of a swept piece before its edge counts as colliding.
const MAX_SPLITS: i32 = 12;

impl<C: StateValidityChecker> DiscreteMotionValidator<C> {
    /// A validator with the default resolution of 1/32 rad.
    pub fn new(space: JointSpace, checker: C) -> Self {
        let scratch = vec![0.0; space.dim()];
        let lanes = checker.batch_size().max(1);
        let batch = vec![0.0; space.dim() * lanes];
        Self {
            dq: vec![0.0; space.dim()],
            space,
            checker,
            resolution: DEFAULT_RESOLUTION,
            scratch,
            batch,
            checks: 0,
            swept: false,
            pieces: Vec::new(),
            halves: vec![0.0; lanes],
        }
    }

    /// Sets the resolution \[rad\] (finite, > 0).
    pub fn with_resolution(mut self, resolution: f64) -> Result<Self> {
        self.set_resolution(resolution)?;
        Ok(self)
    }

    /// Changes the resolution \[rad\] (finite, > 0), e.g. to verify a path more densely than it
    /// was planned.
    pub fn set_resolution(&mut self, resolution: f64) -> Result<()> {
        let valid = resolution.is_finite() && resolution > 0.0;
        self.resolution = check_parameter("resolution", resolution, valid, "finite and > 0")?;
        Ok(())
    }

    /// The resolution \[rad\].
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Turns swept mode on or off (see the module documentation). Checkers that cannot bound
    /// their motion ([`StateValidityChecker::all_valid_swept`] gives `None`) keep being checked
    /// at samples.
    pub fn set_swept(&mut self, on: bool) {
        self.swept = on;
    }

    /// Whether swept mode is on.
    pub fn swept(&self) -> bool {
        self.swept
    }

    /// The state checker.
    pub fn checker(&self) -> &C {
        &self.checker
    }

    /// Resets the collision-check counter.
    pub fn reset_checks(&mut self) {
        self.checks = 0;
    }
}

impl<C: StateValidityChecker> MotionValidator for DiscreteMotionValidator<C> {
    #[inline]
    fn space(&self) -> &JointSpace {
        &self.space
    }

    #[inline]
    fn is_valid(&mut self, q: &[f64]) -> bool {
        if !self.space.contains(q) {
            return false;
        }
        self.checks += 1;
        self.checker.is_valid(q)
    }

    fn all_valid(&mut self, qs: &[f64]) -> bool {
        let dim = self.space.dim();
        if !qs.len().is_multiple_of(dim) || !qs.chunks(dim).all(|q| self.space.contains(q)) {
            return false;
        }
        self.checks += (qs.len() / dim) as u64;
        self.checker.all_valid(qs, dim)
    }

    fn check_motion(&mut self, a: &[f64], b: &[f64]) -> bool {
        let n = (self.space.distance(a, b) / self.resolution).ceil();
        if !n.is_finite() {
            return false;
        }
        if self.swept {
            if let Some(free) = self.check_swept(a, b, n.max(1.0) as usize) {
                return free;
            }
        }
        let lanes = self.checker.batch_size();
        if lanes > 1 && n >= 2.0 {
            return self.check_raked(a, b, n as usize, lanes);
        }
        self.checks += 1;
        if !self.checker.is_valid(b) {
            return false;
        }
        if n < 2.0 {
            return true;
        }
        let n = n as usize;
        // States k/n, k = 1..n-1, by decreasing power-of-two stride: k = s, 3s, 5s, ... for
        // s = 2^⌊log2(n-1)⌋ down to 1. Each k is visited once (its largest power-of-two factor).
        let mut stride = 1usize << (usize::BITS - 1 - (n - 1).leading_zeros());
        while stride > 0 {
            let mut k = stride;
            while k < n {
                self.space
                    .interpolate(a, b, k as f64 / n as f64, &mut self.scratch);
                self.checks += 1;
                if !self.checker.is_valid(&self.scratch) {
                    return false;
                }
                k += 2 * stride;
            }
            stride /= 2;
        }
        true
    }

    #[inline]
    fn collision_checks(&self) -> u64 {
        self.checks
    }
}

impl<C: StateValidityChecker> DiscreteMotionValidator<C> {
    /// Swept check of the edge `a → b` cut into `n` pieces; `None` when the checker cannot.
    fn check_swept(&mut self, a: &[f64], b: &[f64], n: usize) -> Option<bool> {
        let dim = self.space.dim();
        let lanes = self.halves.len();
        for (j, d) in self.dq.iter_mut().enumerate() {
            *d = self.space.joint_difference(j, a[j], b[j]);
        }
        let min_width = 1.0 / (n as f64 * 2f64.powi(MAX_SPLITS));
        self.pieces.clear();
        // The end of the edge first (popped first), as in the sampled check.
        self.pieces
            .extend((0..n).map(|k| (k as f64 / n as f64, (k + 1) as f64 / n as f64)));
        while !self.pieces.is_empty() {
            let take = lanes.min(self.pieces.len());
            let start = self.pieces.len() - take;
            for (l, &(t0, t1)) in self.pieces[start..].iter().enumerate() {
                let out = &mut self.batch[l * dim..(l + 1) * dim];
                self.space.interpolate(a, b, 0.5 * (t0 + t1), out);
                self.halves[l] = 0.5 * (t1 - t0);
            }
            self.checks += take as u64;
            let free = self.checker.all_valid_swept(
                &self.batch[..take * dim],
                dim,
                &self.dq,
                &self.halves[..take],
            )?;
            if free {
                self.pieces.truncate(start);
                continue;
            }
            // Some piece of the batch failed: halve them all (a free one costs a few checks).
            for k in start..start + take {
                let (t0, t1) = self.pieces[k];
                if t1 - t0 <= min_width {
                    return Some(false);
                }
                let mid = 0.5 * (t0 + t1);
                self.pieces[k] = (t0, mid);
                self.pieces.push((mid, t1));
            }
        }
        Some(true)
    }

    /// The states `k/n`, `k = 1..=n`, of the edge `a → b` in rounds of `lanes` (see the module
    /// documentation); `n ≥ 2`.
    fn check_raked(&mut self, a: &[f64], b: &[f64], n: usize, lanes: usize) -> bool {
        let dim = self.space.dim();
        let m = n.div_ceil(lanes);
        for (j, d) in self.dq.iter_mut().enumerate() {
            *d = self.space.joint_difference(j, a[j], b[j]);
        }
        // States past the end repeat it. The state indices are counted in floating point
        // (exact: they are small integers) and scaled by `1/n`, not divided by `n`: integer
        // conversions and a division per lane cost more than the rest of the round's bookkeeping.
        // `1 − (n − k)/n` keeps the end exactly 1 without a branch per lane (which the CPU
        // mispredicts once a round).
        let (m_f, n_f, inv_n) = (m as f64, n as f64, 1.0 / n as f64);
        let round = |offset: usize, this: &mut Self| {
            let mut distinct = 0;
            let mut k = offset as f64;
            for t in this.halves.iter_mut() {
                distinct += usize::from(k <= n_f);
                *t = 1.0 - (n_f - k.min(n_f)) * inv_n;
                k += m_f;
            }
            this.checks += distinct.max(1) as u64;
            if let Some(free) = this.checker.all_valid_along(a, &this.dq, &this.halves) {
                return free;
            }
            for (lane, &t) in this.halves.iter().enumerate() {
                let out = &mut this.batch[lane * dim..(lane + 1) * dim];
                this.space.interpolate(a, b, t, out);
            }
            this.checker.all_valid(&this.batch, dim)
        };
        // First the block ends (b among them), then offsets 1..m by decreasing stride.
        if !round(m, self) {
            return false;
        }
        if m < 2 {
            return true;
        }
        let mut stride = 1usize << (usize::BITS - 1 - (m - 1).leading_zeros());
        while stride > 0 {
            let mut offset = stride;
            while offset < m {
                if !round(offset, self) {
                    return false;
                }
                offset += 2 * stride;
            }
            stride /= 2;
        }
        true
    }
}

/// Where a dense re-check of a path failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathViolation {
    /// Index of the segment (`path[segment] → path[segment + 1]`).
    pub segment: usize,
    /// Fraction along the segment in [0, 1].
    pub t: f64,
    /// Whether the state is outside the limits (otherwise: in collision).
    pub out_of_limits: bool,
}

/// Re-checks a whole path independently of any planner: every waypoint and states at most
/// `resolution` apart on every segment, in order, against limits and `checker`. Returns the
/// first violation.
pub fn first_violation(
    space: &JointSpace,
    checker: &mut impl StateValidityChecker,
    path: &[Vec<f64>],
    resolution: f64,
) -> Option<PathViolation> {
    let mut q = vec![0.0; space.dim()];
    let check = |q: &[f64], checker: &mut dyn FnMut(&[f64]) -> bool| {
        if !space.contains(q) {
            Some(true)
        } else if !checker(q) {
            Some(false)
        } else {
            None
        }
    };
    let mut is_valid = |q: &[f64]| checker.is_valid(q);
    if let Some(first) = path.first() {
        if let Some(out_of_limits) = check(first, &mut is_valid) {
            return Some(PathViolation {
                segment: 0,
                t: 0.0,
                out_of_limits,
            });
        }
    }
    for (segment, w) in path.windows(2).enumerate() {
        let n = (space.distance(&w[0], &w[1]) / resolution).ceil().max(1.0) as usize;
        for k in 1..=n {
            let t = k as f64 / n as f64;
            space.interpolate(&w[0], &w[1], t, &mut q);
            if let Some(out_of_limits) = check(&q, &mut is_valid) {
                return Some(PathViolation {
                    segment,
                    t,
                    out_of_limits,
                });
            }
        }
    }
    None
}

/// Joint-space length of a path, the sum of the weighted distances of its segments \[rad\].
pub fn path_length(space: &JointSpace, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A checker taking batches of `lanes`, recording every configuration it is shown; a
    /// configuration is in collision when its first coordinate lies in `blocked`.
    struct Recorder {
        lanes: usize,
        blocked: std::ops::Range<f64>,
        seen: Vec<f64>,
    }

    impl StateValidityChecker for Recorder {
        fn is_valid(&mut self, q: &[f64]) -> bool {
            self.seen.push(q[0]);
            !self.blocked.contains(&q[0])
        }
        fn batch_size(&self) -> usize {
            self.lanes
        }
        fn all_valid(&mut self, qs: &[f64], dim: usize) -> bool {
            assert_eq!(qs.len(), dim * self.lanes);
            // Every configuration is recorded, as a batch is evaluated whole.
            let verdicts: Vec<bool> = qs.chunks(dim).map(|q| self.is_valid(q)).collect();
            verdicts.iter().all(|&v| v)
        }
    }

    fn validator(lanes: usize, blocked: std::ops::Range<f64>) -> DiscreteMotionValidator<Recorder> {
        let space = JointSpace::new(&[-10.0, -1.0], &[10.0, 1.0]).unwrap();
        let checker = Recorder {
            lanes,
            blocked,
            seen: Vec::new(),
        };
        DiscreteMotionValidator::new(space, checker)
    }

    #[test]
    fn raked_edges_visit_every_state_and_the_end_first() {
        for (lanes, n) in [
            (8usize, 2usize),
            (8, 7),
            (8, 8),
            (8, 9),
            (8, 64),
            (8, 101),
            (4, 33),
        ] {
            let mut mv = validator(lanes, 100.0..100.0);
            let b = n as f64 * DEFAULT_RESOLUTION;
            assert!(mv.check_motion(&[0.0, 0.0], &[b, 0.0]));
            let seen = &mv.checker.seen;
            // The end state is in the first round.
            assert!(seen[..lanes].iter().any(|&x| (x - b).abs() < 1e-12));
            let mut ks: Vec<i64> = seen
                .iter()
                .map(|x| (x / DEFAULT_RESOLUTION).round() as i64)
                .collect();
            ks.sort_unstable();
            ks.dedup();
            assert_eq!(
                ks,
                (1..=n as i64).collect::<Vec<_>>(),
                "lanes {lanes}, n {n}"
            );
            // The first round spreads over the edge: its states are m = ⌈n/lanes⌉ apart.
            let m = n.div_ceil(lanes) as f64 * DEFAULT_RESOLUTION;
            let first = &seen[..lanes];
            assert!(first.iter().all(|&x| {
                let k = x / m;
                (k - k.round()).abs() < 1e-9 || (x - b).abs() < 1e-12
            }));
        }
    }

    #[test]
    fn raked_edges_find_a_short_obstacle_and_stop() {
        // An obstacle one state wide on a 100-state edge: blocks of m = 13 states, and state
        // 34 = 2·13 + 8 has offset 8, the first one bisected after the block ends.
        let k = 34.0 * DEFAULT_RESOLUTION;
        let mut mv = validator(8, k - 1e-9..k + 1e-9);
        assert!(!mv.check_motion(&[0.0, 0.0], &[100.0 * DEFAULT_RESOLUTION, 0.0]));
        assert_eq!(mv.checker.seen.len(), 16);
        // The same edge with single-state checking.
        let mut mv = validator(1, k - 1e-9..k + 1e-9);
        assert!(!mv.check_motion(&[0.0, 0.0], &[100.0 * DEFAULT_RESOLUTION, 0.0]));
    }
}
