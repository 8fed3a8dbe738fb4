//! Path simplification: vertex reduction (greedy: from each kept waypoint, jump to the farthest
//! later waypoint reachable by one valid edge) and random shortcutting between points anywhere
//! on the path (not only at waypoints), every new edge (including the pieces left of cut edges)
//! checked by the motion validator. The path never gets longer. The result goes to `armkit::trajectory` for timing.

use crate::motion::{path_length, MotionValidator};
use crate::state_space::Sampler;

/// Simplification parameters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Simplifier {
    shortcut_attempts: usize,
    seed: u64,
}

impl Default for Simplifier {
    fn default() -> Self {
        Self::new(0)
    }
}

impl Simplifier {
    /// Default number of random shortcut attempts.
    pub const DEFAULT_SHORTCUT_ATTEMPTS: usize = 120;

    /// A simplifier with the default number of attempts; `seed` drives the shortcut choice.
    pub fn new(seed: u64) -> Self {
        Self {
            shortcut_attempts: Self::DEFAULT_SHORTCUT_ATTEMPTS,
            seed,
        }
    }

    /// Sets the number of random shortcut attempts (0: vertex reduction only).
    pub fn with_shortcut_attempts(mut self, attempts: usize) -> Self {
        self.shortcut_attempts = attempts;
        self
    }

    /// A shorter path with the same end points whose every new edge passed `mv`; the input
    /// path's edges are assumed valid.
    pub fn simplify(&self, mv: &mut impl MotionValidator, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let mut path = reduce_vertices(mv, path);
        if path.len() < 3 {
            return path;
        }
        let mut sampler = Sampler::new(self.seed);
        let dim = mv.space().dim();
        let mut a = vec![0.0; dim];
        let mut b = vec![0.0; dim];
        for _ in 0..self.shortcut_attempts {
            if path.len() < 3 {
                break;
            }
            let segments = path.len() - 1;
            let (mut i, mut j) = (sampler.index(segments), sampler.index(segments));
            if i == j {
                continue;
            }
            if i > j {
                std::mem::swap(&mut i, &mut j);
            }
            let (ti, tj) = (sampler.unit(), sampler.unit());
            let space = mv.space();
            space.interpolate(&path[i], &path[i + 1], ti, &mut a);
            space.interpolate(&path[j], &path[j + 1], tj, &mut b);
            // Length of the detour a → path[i+1] … path[j] → b against the shortcut.
            let detour = space.distance(&a, &path[i + 1])
                + path_length(space, &path[i + 1..=j])
                + space.distance(&path[j], &b);
            if space.distance(&a, &b) >= detour - 1e-9 {
                continue;
            }
            // `a` and `b` cut validated edges between their checked samples, so the two
            // remaining pieces of those edges are checked as edges of their own too: every
            // edge of the result has passed `check_motion` with its own samples. The shortcut
            // goes first: most attempts fail there, and then the pieces cost nothing.
            if mv.check_motion(&a, &b)
                && mv.check_motion(&path[i], &a)
                && mv.check_motion(&b, &path[j + 1])
            {
                let tail = path.split_off(j + 1);
                path.truncate(i + 1);
                path.push(a.clone());
                path.push(b.clone());
                path.extend(tail);
            }
        }
        reduce_vertices(mv, &path)
    }
}

/// Greedy vertex reduction: keeps the first waypoint, then repeatedly the farthest later
/// waypoint joined to the last kept one by a valid edge.
pub fn reduce_vertices(mv: &mut impl MotionValidator, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let mut out = vec![first.clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            if mv.check_motion(&path[i], &path[j]) {
                next = j;
                break;
            }
        }
        out.push(path[next].clone());
        i = next;
    }
    out
}
