//! RRT: a single tree grown from the start towards uniform samples, with goal bias and a step
//! size (S. M. LaValle, "Rapidly-exploring random trees: A new tool for path planning",
//! TR 98-11, Iowa State University, 1998).

use crate::error::{check_parameter, Result};
use crate::goal::{prepare, Goal};
use crate::motion::{path_length, MotionValidator};
use crate::nearest::{Tree, NO_PARENT};
use crate::solution::{CostSample, Solution, Status};
use crate::state_space::Sampler;
use crate::termination::Termination;

/// Nodes preallocated.
const TREE_CAPACITY: usize = 4096;

/// RRT parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Rrt {
    range: f64,
    goal_bias: f64,
    seed: u64,
}

impl Rrt {
    /// Default step size \[rad\].
    pub const DEFAULT_RANGE: f64 = 1.0;
    /// Default probability of sampling a goal.
    pub const DEFAULT_GOAL_BIAS: f64 = 0.05;

    /// RRT with the default step size and goal bias.
    pub fn new(seed: u64) -> Self {
        Self {
            range: Self::DEFAULT_RANGE,
            goal_bias: Self::DEFAULT_GOAL_BIAS,
            seed,
        }
    }

    /// Sets the step size \[rad\] (finite, > 0).
    pub fn with_range(mut self, range: f64) -> Result<Self> {
        self.range = check_range(range)?;
        Ok(self)
    }

    /// Sets the goal bias, the probability in [0, 1] of steering towards a goal.
    pub fn with_goal_bias(mut self, goal_bias: f64) -> Result<Self> {
        self.goal_bias = check_goal_bias(goal_bias)?;
        Ok(self)
    }

    /// Plans from `start` to any configuration of `goal`. On termination without reaching a
    /// goal, returns [`Status::Approximate`] with the path to the node closest to a goal.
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
        let mut tree = Tree::with_capacity(dim, TREE_CAPACITY);
        tree.push(start, NO_PARENT);
        let mut sampler = Sampler::new(self.seed);
        let mut target = vec![0.0; dim];
        let mut q_new = vec![0.0; dim];
        let range2 = self.range * self.range;
        let closest_goal = |q: &[f64]| {
            goals
                .iter()
                .map(|&g| space.distance_squared(q, &configs[g]))
                .fold(f64::INFINITY, f64::min)
        };
        let mut closest = (0u32, closest_goal(start));
        let mut iteration = 0u64;
        let mut reached = None;
        while !clock.expired(iteration) {
            iteration += 1;
            let goal_target = if sampler.unit() < self.goal_bias {
                let g = goals[sampler.index(goals.len())];
                target.copy_from_slice(&configs[g]);
                Some(g)
            } else {
                sampler.sample(&space, &mut target);
                None
            };
            let Some((near, d2)) = tree.nearest(&space, &target) else {
                break;
            };
            let at_target = d2 <= range2;
            if at_target {
                q_new.copy_from_slice(&target);
            } else {
                space.interpolate(
                    tree.state(near),
                    &target,
                    self.range / d2.sqrt(),
                    &mut q_new,
                );
            }
            if !mv.check_motion(tree.state(near), &q_new) {
                continue;
            }
            let node = tree.push(&q_new, near);
            if let (true, Some(g)) = (at_target, goal_target) {
                reached = Some((node, g));
                break;
            }
            let d = closest_goal(&q_new);
            if d < closest.1 {
                closest = (node, d);
            }
        }
        let (status, node, goal_index) = match reached {
            Some((node, g)) => (Status::Exact, node, Some(g)),
            None => (Status::Approximate, closest.0, None),
        };
        let mut path = Vec::new();
        tree.path_from_root(node, &mut path);
        let planning_time = clock.elapsed();
        let cost_history = vec![CostSample {
            time: planning_time,
            iteration,
            cost: path_length(&space, &path),
        }];
        Ok(Solution {
            status,
            path,
            goal_index,
            iterations: iteration,
            collision_checks: mv.collision_checks() - checks0,
            planning_time,
            cost_history,
        })
    }
}

pub(crate) fn check_range(range: f64) -> Result<f64> {
    let valid = range.is_finite() && range > 0.0;
    check_parameter("range", range, valid, "finite and > 0")
}

pub(crate) fn check_goal_bias(goal_bias: f64) -> Result<f64> {
    let valid = (0.0..=1.0).contains(&goal_bias);
    check_parameter("goal_bias", goal_bias, valid, "in [0, 1]")
}
