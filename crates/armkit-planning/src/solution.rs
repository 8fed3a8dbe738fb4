//! What a planner returns: a status, the path, and counters.

use std::time::Duration;

/// Outcome of a planner call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Status {
    /// The path reaches a goal configuration exactly.
    Exact,
    /// The termination condition hit first; the path ends at the tree node closest to a goal
    /// (RRT and RRT*).
    Approximate,
    /// The termination condition hit first and there is no path (RRT-Connect).
    Timeout,
    /// The start is out of limits or in collision.
    InvalidStart,
    /// Every goal is out of limits or in collision.
    InvalidGoal,
}

impl Status {
    /// Lower-case name for output (`"exact"`, `"approximate"`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Exact => "exact",
            Status::Approximate => "approximate",
            Status::Timeout => "timeout",
            Status::InvalidStart => "invalid_start",
            Status::InvalidGoal => "invalid_goal",
        }
    }
}

/// The best solution cost after some planning time (RRT*'s anytime record).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostSample {
    /// Time since the start of planning.
    pub time: Duration,
    /// Iteration at which the cost was reached.
    pub iteration: u64,
    /// Path length \[rad\] (weighted joint-space distance).
    pub cost: f64,
}

/// A planner's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Outcome.
    pub status: Status,
    /// Waypoints from the start; consecutive waypoints are joined by straight joint-space
    /// segments that the motion validator accepted. Empty when there is no path.
    pub path: Vec<Vec<f64>>,
    /// Index of the goal reached (into the goal's configurations), for [`Status::Exact`].
    pub goal_index: Option<usize>,
    /// Iterations (samples) used.
    pub iterations: u64,
    /// Configurations checked for collision.
    pub collision_checks: u64,
    /// Wall-clock planning time.
    pub planning_time: Duration,
    /// Improvements of the solution cost over time (RRT*; a single entry for the others).
    pub cost_history: Vec<CostSample>,
}

impl Solution {
    /// Whether the path reaches a goal.
    pub fn is_exact(&self) -> bool {
        self.status == Status::Exact
    }

    pub(crate) fn failed(status: Status) -> Self {
        Self {
            status,
            path: Vec::new(),
            goal_index: None,
            iterations: 0,
            collision_checks: 0,
            planning_time: Duration::ZERO,
            cost_history: Vec::new(),
        }
    }
}
