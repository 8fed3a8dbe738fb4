//! RRT*: RRT whose new nodes choose the cheapest valid parent among their neighbours and then
//! rewire the neighbours through themselves when that shortens their paths; neighbours lie
//! within the radius `min(range, γ·(log n / n)^(1/d))` with
//! `γ = rewire_factor · (2·(1 + 1/d) · μ(X) / ζ_d)^(1/d)`, `μ(X)` the measure of the space
//! (an upper bound on the free space's) and `ζ_d` the volume of the unit d-ball
//! (S. Karaman and E. Frazzoli, "Sampling-based algorithms for optimal motion planning",
//! IJRR 30(7), 2011). Anytime: it keeps improving until the termination condition and records
//! the best cost over time.

use crate::error::{check_parameter, Result};
use crate::goal::{prepare, Goal};
use crate::motion::MotionValidator;
use crate::nearest::{Tree, NO_PARENT};
use crate::rrt::{check_goal_bias, check_range};
use crate::solution::{CostSample, Solution, Status};
use crate::state_space::Sampler;
use crate::termination::Termination;

/// Nodes preallocated.
const TREE_CAPACITY: usize = 8192;

/// RRT* parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtStar {
    range: f64,
    goal_bias: f64,
    rewire_factor: f64,
    seed: u64,
}

impl RrtStar {
    /// Default step size \[rad\].
    pub const DEFAULT_RANGE: f64 = 1.0;
    /// Default goal bias.
    pub const DEFAULT_GOAL_BIAS: f64 = 0.05;
    /// Default factor on the Karaman–Frazzoli lower bound of γ (> 1 keeps the guarantee).
    pub const DEFAULT_REWIRE_FACTOR: f64 = 1.1;

    /// RRT* with default parameters.
    pub fn new(seed: u64) -> Self {
        Self {
            range: Self::DEFAULT_RANGE,
            goal_bias: Self::DEFAULT_GOAL_BIAS,
            rewire_factor: Self::DEFAULT_REWIRE_FACTOR,
            seed,
        }
    }

    /// Sets the step size \[rad\] (finite, > 0), also the largest rewiring radius.
    pub fn with_range(mut self, range: f64) -> Result<Self> {
        self.range = check_range(range)?;
        Ok(self)
    }

    /// Sets the goal bias in [0, 1].
    pub fn with_goal_bias(mut self, goal_bias: f64) -> Result<Self> {
        self.goal_bias = check_goal_bias(goal_bias)?;
        Ok(self)
    }

    /// Sets the rewire factor (finite, > 0).
    pub fn with_rewire_factor(mut self, factor: f64) -> Result<Self> {
        let valid = factor.is_finite() && factor > 0.0;
        self.rewire_factor = check_parameter("rewire_factor", factor, valid, "finite and > 0")?;
        Ok(self)
    }

    /// Plans from `start` to any configuration of `goal`, improving the path until the
    /// termination condition. Exact once a goal is in the tree; otherwise
    /// [`Status::Approximate`] with the path to the node closest to a goal.
    pub fn solve(
        &self,
        mv: &mut impl MotionValidator,
        start: &[f64],
        goal: &Goal,
        termination: &Termination,
    ) -> Result<Solution> {
        let clock = termination.start();
        let checks0 = mv.collision_checks();
        let goals = match prepare(mv, start, goal, &clock)? {
            Ok(g) => g,
            Err(failed) => return Ok(failed),
        };
        let configs = goal.configurations();
        let space = mv.space().clone();
        let dim = space.dim();
        let d = dim as f64;
        let gamma = self.rewire_factor
            * (2.0 * (1.0 + 1.0 / d) * space.measure() / unit_ball_volume(dim)).powf(1.0 / d);

        let mut tree = Tree::with_capacity(dim, TREE_CAPACITY);
        let mut cost: Vec<f64> = Vec::with_capacity(TREE_CAPACITY);
        let mut first_child: Vec<u32> = Vec::with_capacity(TREE_CAPACITY);
        let mut next_sibling: Vec<u32> = Vec::with_capacity(TREE_CAPACITY);
        tree.push(start, NO_PARENT);
        cost.push(0.0);
        first_child.push(NO_PARENT);
        next_sibling.push(NO_PARENT);
        // Tree node of each valid goal once reached.
        let mut goal_node = vec![NO_PARENT; goals.len()];

        let mut sampler = Sampler::new(self.seed);
        let mut target = vec![0.0; dim];
        let mut q_new = vec![0.0; dim];
        let mut near: Vec<u32> = Vec::with_capacity(256);
        let mut candidates: Vec<(f64, u32)> = Vec::with_capacity(256);
        let mut stack: Vec<u32> = Vec::with_capacity(256);
        let range2 = self.range * self.range;
        let closest_goal = |q: &[f64]| {
            goals
                .iter()
                .map(|&g| space.distance_squared(q, &configs[g]))
                .fold(f64::INFINITY, f64::min)
        };
        let mut closest = (0u32, closest_goal(start));
        let mut best: Option<(f64, usize)> = None;
        let mut history = Vec::new();
        let mut iteration = 0u64;

        while !clock.expired(iteration) {
            iteration += 1;
            let open: Option<usize> = (0..goals.len()).find(|&k| goal_node[k] == NO_PARENT);
            let goal_target = match open {
                Some(_) if sampler.unit() < self.goal_bias => {
                    // A goal not yet in the tree, uniformly among those.
                    let unreached = goal_node.iter().filter(|&&n| n == NO_PARENT).count();
                    let pick = sampler.index(unreached);
                    let k = (0..goals.len())
                        .filter(|&k| goal_node[k] == NO_PARENT)
                        .nth(pick)
                        .unwrap_or(0);
                    target.copy_from_slice(&configs[goals[k]]);
                    Some(k)
                }
                _ => {
                    sampler.sample(&space, &mut target);
                    None
                }
            };
            let Some((nearest, d2)) = tree.nearest(&space, &target) else {
                break;
            };
            let at_target = d2 <= range2;
            if at_target {
                q_new.copy_from_slice(&target);
            } else {
                space.interpolate(
                    tree.state(nearest),
                    &target,
                    self.range / d2.sqrt(),
                    &mut q_new,
                );
            }
            if !mv.check_motion(tree.state(nearest), &q_new) {
                continue;
            }
            // Choose parent among the neighbours, cheapest first.
            let n = (tree.len() + 1) as f64;
            let radius = (gamma * (n.ln() / n).powf(1.0 / d)).min(self.range);
            tree.near(&space, &q_new, radius * radius, &mut near);
            candidates.clear();
            candidates.extend(
                near.iter()
                    .map(|&i| (cost[i as usize] + space.distance(tree.state(i), &q_new), i)),
            );
            candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            let mut parent = nearest;
            let mut parent_cost =
                cost[nearest as usize] + space.distance(tree.state(nearest), &q_new);
            for &(c, i) in &candidates {
                if c >= parent_cost {
                    break;
                }
                if i != nearest && mv.check_motion(tree.state(i), &q_new) {
                    (parent, parent_cost) = (i, c);
                    break;
                }
            }
            let node = tree.push(&q_new, parent);
            cost.push(parent_cost);
            first_child.push(NO_PARENT);
            next_sibling.push(first_child[parent as usize]);
            first_child[parent as usize] = node;
            if let (true, Some(k)) = (at_target, goal_target) {
                goal_node[k] = node;
            }
            // Rewire the neighbours through the new node.
            for &i in &near {
                if i == parent {
                    continue;
                }
                let c = parent_cost + space.distance(&q_new, tree.state(i));
                if c >= cost[i as usize] - 1e-12 || !mv.check_motion(&q_new, tree.state(i)) {
                    continue;
                }
                // Unlink i from its old parent's children.
                let old = tree.parent(i);
                let mut link = first_child[old as usize];
                if link == i {
                    first_child[old as usize] = next_sibling[i as usize];
                } else {
                    while link != NO_PARENT {
                        let next = next_sibling[link as usize];
                        if next == i {
                            next_sibling[link as usize] = next_sibling[i as usize];
                            break;
                        }
                        link = next;
                    }
                }
                tree.set_parent(i, node);
                next_sibling[i as usize] = first_child[node as usize];
                first_child[node as usize] = i;
                // Propagate the cost change down the subtree.
                let delta = c - cost[i as usize];
                stack.clear();
                stack.push(i);
                while let Some(j) = stack.pop() {
                    cost[j as usize] += delta;
                    let mut ch = first_child[j as usize];
                    while ch != NO_PARENT {
                        stack.push(ch);
                        ch = next_sibling[ch as usize];
                    }
                }
            }
            let dg = closest_goal(&q_new);
            if dg < closest.1 {
                closest = (node, dg);
            }
            // Best goal cost after this iteration.
            let current = goal_node
                .iter()
                .enumerate()
                .filter(|(_, &n)| n != NO_PARENT)
                .map(|(k, &n)| (cost[n as usize], k))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((c, k)) = current {
                if best.is_none_or(|(b, _)| c < b - 1e-12) {
                    best = Some((c, k));
                    history.push(CostSample {
                        time: clock.elapsed(),
                        iteration,
                        cost: c,
                    });
                }
                if termination.stops_at_first_solution() {
                    break;
                }
            }
        }
        let (status, node, goal_index) = match best {
            Some((_, k)) => (Status::Exact, goal_node[k], Some(goals[k])),
            None => (Status::Approximate, closest.0, None),
        };
        let mut path = Vec::new();
        tree.path_from_root(node, &mut path);
        Ok(Solution {
            status,
            path,
            goal_index,
            iterations: iteration,
            collision_checks: mv.collision_checks() - checks0,
            planning_time: clock.elapsed(),
            cost_history: history,
        })
    }
}

/// Volume of the unit ball in `d` dimensions, `π^(d/2) / Γ(d/2 + 1)`.
fn unit_ball_volume(d: usize) -> f64 {
    // Γ(d/2 + 1) by recursion from Γ(1) = 1 or Γ(3/2) = √π / 2.
    let (mut x, mut gamma) = if d.is_multiple_of(2) {
        (1.0, 1.0)
    } else {
        (1.5, std::f64::consts::PI.sqrt() / 2.0)
    };
    let target = d as f64 / 2.0 + 1.0;
    while x < target - 0.25 {
        gamma *= x;
        x += 1.0;
    }
    std::f64::consts::PI.powf(d as f64 / 2.0) / gamma
}

#[cfg(test)]
mod tests {
    #[test]
    fn unit_ball_volumes() {
        let pi = std::f64::consts::PI;
        assert!((super::unit_ball_volume(1) - 2.0).abs() < 1e-12);
        assert!((super::unit_ball_volume(2) - pi).abs() < 1e-12);
        assert!((super::unit_ball_volume(3) - 4.0 / 3.0 * pi).abs() < 1e-12);
        assert!((super::unit_ball_volume(6) - pi.powi(3) / 6.0).abs() < 1e-12);
    }
}
