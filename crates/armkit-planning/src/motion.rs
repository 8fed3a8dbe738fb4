//! Motion validation: whether the straight joint-space segment between two configurations is
//! free, checked at a fixed resolution (default 1/32 rad) in bisection (van der Corput) order,
//! so that a collision in the middle of a long edge is found after a few checks.

use crate::error::{PlanningError, Result};
use crate::state_space::JointSpace;
use crate::validity::StateValidityChecker;

/// Default edge resolution [rad]: the largest distance between two checked states of an edge.
pub const DEFAULT_RESOLUTION: f64 = 1.0 / 32.0;

/// What planners see: the state space, state validity (limits and collision), and edges.
pub trait MotionValidator {
    /// The state space.
    fn space(&self) -> &JointSpace;
    /// Whether `q` lies inside the limits and is collision-free.
    fn is_valid(&mut self, q: &[f64]) -> bool;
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
    checks: u64,
}

impl<C: StateValidityChecker> DiscreteMotionValidator<C> {
    /// A validator with the default resolution of 1/32 rad.
    pub fn new(space: JointSpace, checker: C) -> Self {
        let scratch = vec![0.0; space.dim()];
        Self {
            space,
            checker,
            resolution: DEFAULT_RESOLUTION,
            scratch,
            checks: 0,
        }
    }

    /// Sets the resolution [rad] (finite, > 0).
    pub fn with_resolution(mut self, resolution: f64) -> Result<Self> {
        self.set_resolution(resolution)?;
        Ok(self)
    }

    /// Changes the resolution [rad] (finite, > 0), e.g. to verify a path more densely than it
    /// was planned.
    pub fn set_resolution(&mut self, resolution: f64) -> Result<()> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(PlanningError::InvalidParameter {
                name: "resolution",
                value: resolution,
                expected: "finite and > 0",
            });
        }
        self.resolution = resolution;
        Ok(())
    }

    /// The resolution [rad].
    pub fn resolution(&self) -> f64 {
        self.resolution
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

    fn check_motion(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.checks += 1;
        if !self.checker.is_valid(b) {
            return false;
        }
        let n = (self.space.distance(a, b) / self.resolution).ceil();
        if !n.is_finite() {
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

/// Joint-space length of a path, the sum of the weighted distances of its segments [rad].
pub fn path_length(space: &JointSpace, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}
