//! When a planner stops: a time budget, an iteration cap, or both (whichever comes first).

use std::time::{Duration, Instant};

/// A termination condition. There is no unbounded condition: every planner call ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Termination {
    time_budget: Option<Duration>,
    max_iterations: Option<u64>,
    first_solution: bool,
}

impl Default for Termination {
    /// One second.
    fn default() -> Self {
        Self::time(Duration::from_secs(1))
    }
}

impl Termination {
    /// Stop after `budget` of wall-clock time.
    pub fn time(budget: Duration) -> Self {
        Self {
            time_budget: Some(budget),
            max_iterations: None,
            first_solution: false,
        }
    }

    /// Stop after `n` iterations (samples drawn).
    pub fn iterations(n: u64) -> Self {
        Self {
            time_budget: None,
            max_iterations: Some(n),
            first_solution: false,
        }
    }

    /// Also stop after `n` iterations.
    pub fn with_iterations(mut self, n: u64) -> Self {
        self.max_iterations = Some(n);
        self
    }

    /// Also stop after `budget`.
    pub fn with_time(mut self, budget: Duration) -> Self {
        self.time_budget = Some(budget);
        self
    }

    /// Also stop at the first exact solution (makes the anytime RRT* stop early; the other
    /// planners always do).
    pub fn with_first_solution(mut self) -> Self {
        self.first_solution = true;
        self
    }

    /// Whether planners stop at the first exact solution.
    pub fn stops_at_first_solution(&self) -> bool {
        self.first_solution
    }

    /// The time budget.
    pub fn time_budget(&self) -> Option<Duration> {
        self.time_budget
    }

    /// The iteration cap.
    pub fn max_iterations(&self) -> Option<u64> {
        self.max_iterations
    }

    /// Starts the clock.
    pub(crate) fn start(&self) -> Clock {
        let start = Instant::now();
        Clock {
            start,
            deadline: self.time_budget.and_then(|b| start.checked_add(b)),
            unlimited_time: self
                .time_budget
                .is_some_and(|b| start.checked_add(b).is_none()),
            max_iterations: self.max_iterations,
        }
    }
}

/// Iterations between two readings of the clock.
const CLOCK_STRIDE: u64 = 8;

/// A running termination condition.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Clock {
    start: Instant,
    deadline: Option<Instant>,
    /// The budget overflows `Instant` (e.g. `Duration::MAX`): no time limit.
    unlimited_time: bool,
    max_iterations: Option<u64>,
}

impl Clock {
    /// Whether to stop before iteration `iteration` (0-based). The clock is read every
    /// [`CLOCK_STRIDE`] iterations (an iteration takes microseconds; reading the clock is a
    /// noticeable share of that).
    #[inline]
    pub(crate) fn expired(&self, iteration: u64) -> bool {
        if self.max_iterations.is_some_and(|m| iteration >= m) {
            return true;
        }
        match self.deadline {
            Some(d) => iteration.is_multiple_of(CLOCK_STRIDE) && Instant::now() >= d,
            None => !self.unlimited_time && self.max_iterations.is_none(),
        }
    }

    /// Time since the start.
    #[inline]
    pub(crate) fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }
}
