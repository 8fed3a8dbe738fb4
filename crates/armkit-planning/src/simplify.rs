//! Path simplification: vertex reduction (greedy: from each kept waypoint, jump to the farthest
//! later waypoint reachable by one valid edge) and random shortcutting between points anywhere
//! on the path (not only at waypoints), every new edge (including the pieces left of cut edges)
//! checked by the motion validator. A shortcut is only checked when it saves at least a minimum
//! length (half the default edge resolution): the many that would save less cost as much to
//! check and together shorten the path by little. The path never gets longer. The result goes
//! to `armkit::trajectory` for timing.

use crate::error::{check_parameter, Result};
use crate::motion::{path_length, MotionValidator};
use crate::state_space::Sampler;

/// Simplification parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Simplifier {
    shortcut_attempts: usize,
    min_gain: f64,
    seed: u64,
}

impl Default for Simplifier {
    fn default() -> Self {
        Self::new(0)
    }
}

impl Simplifier {
    /// Default number of random shortcut attempts. With [`Self::DEFAULT_MIN_GAIN`], on the
    /// MotionBenchMaker UR5 problems (8 seeds, alternated with the previous defaults), 300
    /// attempts give a median simplified path of 6.39 rad in a median 187 µs, where 120
    /// attempts checking every shortcut that saved anything gave 6.49 rad in 326 µs (and
    /// left twice as many grazing edges for the final dense verification to repair); 200
    /// attempts with a least gain of 0.01 rad: 6.44 rad in 189 µs.
    pub const DEFAULT_SHORTCUT_ATTEMPTS: usize = 300;

    /// Default least length a shortcut must save to be checked \[rad\]: half the default edge
    /// resolution. With 300 attempts, 0.01 and 0.02 rad measured within 0.02 rad of its
    /// median path and 7 % of its time.
    pub const DEFAULT_MIN_GAIN: f64 = crate::motion::DEFAULT_RESOLUTION / 2.0;

    /// A simplifier with the default number of attempts and least gain; `seed` drives the
    /// shortcut choice.
    pub fn new(seed: u64) -> Self {
        Self {
            shortcut_attempts: Self::DEFAULT_SHORTCUT_ATTEMPTS,
            min_gain: Self::DEFAULT_MIN_GAIN,
            seed,
        }
    }

    /// Sets the least length \[rad, weighted distance\] a shortcut must save to be checked
    /// (finite, ≥ 0; 0 checks every shortcut that saves anything).
    pub fn with_min_gain(mut self, gain: f64) -> Result<Self> {
        let valid = gain.is_finite() && gain >= 0.0;
        self.min_gain = check_parameter("minimum shortcut gain", gain, valid, "finite and >= 0")?;
        Ok(self)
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
            if space.distance(&a, &b) > detour - self.min_gain.max(1e-9) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::DiscreteMotionValidator;
    use crate::state_space::JointSpace;

    /// A 10 × 10 square with a wall at 4 ≤ x ≤ 6 below y = 8, and a path over the wall whose
    /// corners only shortcuts between points inside its edges can cut (no two of its
    /// waypoints but neighbours see each other).
    fn over_the_wall() -> (impl MotionValidator, Vec<Vec<f64>>) {
        let space = JointSpace::new(&[0.0, 0.0], &[10.0, 10.0]).unwrap();
        let free = |q: &[f64]| !((4.0..=6.0).contains(&q[0]) && q[1] <= 8.0);
        let path = vec![
            vec![1.0, 1.0],
            vec![3.0, 9.0],
            vec![7.0, 9.0],
            vec![9.0, 1.0],
        ];
        (DiscreteMotionValidator::new(space, free), path)
    }

    #[test]
    fn shortcuts_saving_less_than_the_least_gain_are_not_taken() {
        let (mut mv, path) = over_the_wall();
        let before = path_length(mv.space(), &path);
        // No shortcut saves 100 rad: the result is the vertex reduction's, here the input.
        let none = Simplifier::new(3)
            .with_min_gain(100.0)
            .unwrap()
            .simplify(&mut mv, &path);
        assert_eq!(none, path);
        let short = Simplifier::new(3).simplify(&mut mv, &path);
        let after = path_length(mv.space(), &short);
        assert!(after < before - 1.0, "{before} → {after}");
        assert_eq!((short.first(), short.last()), (path.first(), path.last()));
        assert!(short.windows(2).all(|e| mv.check_motion(&e[0], &e[1])));
        // A kept shortcut saves at least the gain asked for, and nothing else shortens this
        // path: with a gain of 2 it is either unchanged or at least 2 shorter.
        for seed in 0..8 {
            let coarse = Simplifier::new(seed)
                .with_min_gain(2.0)
                .unwrap()
                .simplify(&mut mv, &path);
            let length = path_length(mv.space(), &coarse);
            assert!(
                length == before || length <= before - 2.0,
                "{before} → {length}"
            );
        }
        for bad in [f64::NAN, -0.1, f64::INFINITY] {
            assert!(Simplifier::new(3).with_min_gain(bad).is_err());
        }
    }
}
