//! Goals: one or several joint configurations (reaching any one solves the problem), or a
//! Cartesian pose turned into goal configurations by an inverse-kinematics solver.

use nalgebra::Isometry3;

use crate::error::{PlanningError, Result};
use crate::motion::MotionValidator;
use crate::solution::Status;
use crate::state_space::{JointSpace, LimitViolation};

/// An inverse-kinematics solver: every joint configuration that places the tool at a pose.
/// Closures `Fn(&Isometry3<f64>) -> Vec<Vec<f64>>` implement it, so armkit's analytic IK plugs
/// in as `&|pose| ik.solve_all(pose)`.
pub trait InverseKinematics {
    /// All configurations \[rad\] with `world_t_tool == pose`; empty when unreachable.
    fn solutions(&self, world_t_tool: &Isometry3<f64>) -> Vec<Vec<f64>>;
}

impl<F: Fn(&Isometry3<f64>) -> Vec<Vec<f64>>> InverseKinematics for F {
    fn solutions(&self, world_t_tool: &Isometry3<f64>) -> Vec<Vec<f64>> {
        self(world_t_tool)
    }
}

/// A set of goal configurations.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    configurations: Vec<Vec<f64>>,
}

impl Goal {
    /// A single goal configuration \[rad\].
    pub fn configuration(q: Vec<f64>) -> Self {
        Self {
            configurations: vec![q],
        }
    }

    /// Several goal configurations; reaching any one solves the problem.
    pub fn any_of(configurations: Vec<Vec<f64>>) -> Result<Self> {
        if configurations.is_empty() {
            return Err(PlanningError::EmptyGoal);
        }
        Ok(Self { configurations })
    }

    /// The configurations that `ik` returns for the pose `world_t_tool`.
    pub fn from_pose(world_t_tool: &Isometry3<f64>, ik: &dyn InverseKinematics) -> Result<Self> {
        let finite = world_t_tool
            .translation
            .vector
            .iter()
            .chain(world_t_tool.rotation.coords.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(PlanningError::NonFinitePose);
        }
        let configurations = ik.solutions(world_t_tool);
        if configurations.is_empty() {
            return Err(PlanningError::UnreachablePose);
        }
        Ok(Self { configurations })
    }

    /// The goal configurations.
    pub fn configurations(&self) -> &[Vec<f64>] {
        &self.configurations
    }
}

/// A problem moved onto the joint limits (start, goals), or why it cannot be planned (the
/// status and the joint beyond the tolerance).
pub type Snapped = std::result::Result<(Vec<f64>, Goal), (Status, LimitViolation)>;

/// A problem whose start or goals lie slightly outside the joint limits, moved onto them
/// ([`JointSpace::snap_to_limits`] with `tolerance`). A start farther out gives
/// [`Status::InvalidStart`] and the violation. A goal farther out is kept as it is (so goal
/// indices do not change; the planner finds it invalid), and when every goal is,
/// [`Status::InvalidGoal`] and the first goal's violation.
pub fn snap_problem(
    space: &JointSpace,
    start: &[f64],
    goal: &Goal,
    tolerance: f64,
) -> Result<Snapped> {
    space.check("start", start)?;
    let mut snapped_start = start.to_vec();
    if let Err(v) = space.snap_to_limits(&mut snapped_start, tolerance) {
        return Ok(Err((Status::InvalidStart, v)));
    }
    let mut goals = goal.configurations.clone();
    let mut first = None;
    let mut inside = 0;
    for g in &mut goals {
        space.check("goal", g)?;
        match space.snap_to_limits(g, tolerance) {
            Ok(_) => inside += 1,
            Err(v) => {
                first.get_or_insert(v);
            }
        }
    }
    match (inside, first) {
        (0, Some(v)) => Ok(Err((Status::InvalidGoal, v))),
        _ => Ok(Ok((snapped_start, Goal::any_of(goals)?))),
    }
}

/// Validates a problem before planning: wrong lengths and non-finite values are errors; a start
/// out of limits or in collision gives, inside `Ok`, the finished `Err(solution)` with status
/// `InvalidStart`, and a goal set without any valid configuration one with `InvalidGoal` (its
/// checks and time counted from `clock`). Otherwise returns the indices of the valid goals.
pub(crate) fn prepare(
    mv: &mut impl MotionValidator,
    start: &[f64],
    goal: &Goal,
    clock: &crate::termination::Clock,
) -> Result<std::result::Result<Vec<usize>, crate::Solution>> {
    let checks0 = mv.collision_checks();
    Ok(validate(mv, start, goal)?.map_err(|status| {
        let mut s = crate::Solution::failed(status);
        s.collision_checks = mv.collision_checks() - checks0;
        s.planning_time = clock.elapsed();
        s
    }))
}

/// Checks lengths and finiteness, then the validity of the start and of each goal.
fn validate(
    mv: &mut impl MotionValidator,
    start: &[f64],
    goal: &Goal,
) -> Result<std::result::Result<Vec<usize>, Status>> {
    let dim = mv.space().dim();
    crate::error::check_vector("start", start, dim)?;
    if goal.configurations.is_empty() {
        return Err(PlanningError::EmptyGoal);
    }
    for g in &goal.configurations {
        crate::error::check_vector("goal", g, dim)?;
    }
    // Usually all are valid: one batch answers for the start and every goal.
    let all: Vec<f64> = std::iter::once(start)
        .chain(goal.configurations.iter().map(Vec::as_slice))
        .flatten()
        .copied()
        .collect();
    if mv.all_valid(&all) {
        return Ok(Ok((0..goal.configurations.len()).collect()));
    }
    if !mv.is_valid(start) {
        return Ok(Err(Status::InvalidStart));
    }
    let valid: Vec<usize> = (0..goal.configurations.len())
        .filter(|&i| mv.is_valid(&goal.configurations[i]))
        .collect();
    if valid.is_empty() {
        return Ok(Err(Status::InvalidGoal));
    }
    Ok(Ok(valid))
}
