//! Planner selection and the one-call entry [`plan_path`]: a model, its collision geometry and a
//! scene in, a (simplified) collision-free path out.

use std::str::FromStr;
use std::time::{Duration, Instant};

use armkit::Model;
use armkit_collision::Scene;

use crate::error::{PlanningError, Result};
use crate::goal::{snap_problem, Goal};
use crate::motion::{DiscreteMotionValidator, MotionValidator, DEFAULT_RESOLUTION};
use crate::simplify::Simplifier;
use crate::solution::Solution;
use crate::state_space::{JointSpace, LimitViolation, LIMIT_TOLERANCE};
use crate::table_cache::TableCache;
use crate::termination::Termination;
use crate::validity::{ArmChecker, ArmGeometry, GeometryChecker, SphereChecker};
use crate::{Rrt, RrtConnect, RrtStar};

/// Which planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PlannerKind {
    /// [`Rrt`].
    Rrt,
    /// [`RrtStar`].
    RrtStar,
    /// [`RrtConnect`].
    RrtConnect,
}

impl PlannerKind {
    /// Every planner, for conformance tests.
    pub const ALL: [PlannerKind; 3] = [Self::Rrt, Self::RrtStar, Self::RrtConnect];

    /// Name as accepted by [`FromStr`]: `rrt`, `rrtstar`, `rrtconnect`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Rrt => "rrt",
            Self::RrtStar => "rrtstar",
            Self::RrtConnect => "rrtconnect",
        }
    }

    /// Runs the planner with its default parameters.
    pub fn solve(
        &self,
        seed: u64,
        mv: &mut impl MotionValidator,
        start: &[f64],
        goal: &Goal,
        termination: &Termination,
    ) -> Result<Solution> {
        match self {
            Self::Rrt => Rrt::new(seed).solve(mv, start, goal, termination),
            Self::RrtStar => RrtStar::new(seed).solve(mv, start, goal, termination),
            Self::RrtConnect => RrtConnect::new(seed).solve(mv, start, goal, termination),
        }
    }
}

impl FromStr for PlannerKind {
    type Err = PlanningError;

    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().replace(['-', '_', '*'], "").as_str() {
            "rrt" => Ok(Self::Rrt),
            "rrtstar" => Ok(Self::RrtStar),
            "rrtconnect" => Ok(Self::RrtConnect),
            _ => Err(PlanningError::UnknownPlanner { name: s.to_owned() }),
        }
    }
}

/// Options of [`plan_path`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// Planner.
    pub planner: PlannerKind,
    /// When to stop.
    pub termination: Termination,
    /// Seed of the planner and the simplifier.
    pub seed: u64,
    /// Whether to simplify the path.
    pub simplify: bool,
    /// Edge resolution of planning and simplification \[rad\].
    pub resolution: f64,
    /// Resolution at which the final path is verified and, where it fails, repaired \[rad\]
    /// (`None`: no verification). Discrete checking can clip an obstacle between two samples;
    /// the verification re-checks every segment in swept mode (pieces of this length, each
    /// covering its whole stretch of motion when the checker can bound it, as the sphere
    /// checker does; otherwise the same sample points as [`crate::first_violation`] at that
    /// resolution) and re-plans failing segments.
    pub verify_resolution: Option<f64>,
    /// A start or goal outside the joint limits by at most this much [rad or m] is moved onto
    /// them ([`snap_problem`]); farther out it is invalid.
    pub limit_tolerance: f64,
}

impl Default for PlanOptions {
    /// RRT-Connect, 1 s, seed 0, simplified, 1/32 rad, limit tolerance 1e-4.
    fn default() -> Self {
        Self {
            planner: PlannerKind::RrtConnect,
            termination: Termination::time(Duration::from_secs(1)),
            seed: 0,
            simplify: true,
            resolution: DEFAULT_RESOLUTION,
            verify_resolution: Some(VERIFY_RESOLUTION),
            limit_tolerance: LIMIT_TOLERANCE,
        }
    }
}

/// A planned path.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPath {
    /// The planner's answer (its path before simplification).
    pub solution: Solution,
    /// The path handed on: simplified when asked (and exact), else the planner's.
    pub path: Vec<Vec<f64>>,
    /// Time spent simplifying.
    pub simplify_time: Duration,
    /// Time spent verifying the path at the verification resolution (and repairing it).
    pub verify_time: Duration,
    /// Segments that failed verification and were re-planned.
    pub repaired_segments: usize,
    /// Collision checks of planning, simplification and verification.
    pub collision_checks: u64,
    /// For [`crate::Status::InvalidStart`] and [`crate::Status::InvalidGoal`] from the limits:
    /// the joint beyond [`PlanOptions::limit_tolerance`].
    pub limit_violation: Option<LimitViolation>,
}

/// A robot ready to plan in any scene: its model, its collision geometry and, when it is all
/// spheres, the sphere checker with the robot's self-collision tables, built once (or read from
/// a [`TableCache`]) and shared by every scene.
#[derive(Clone, Debug)]
pub struct PlanningRobot {
    model: Model,
    arm: ArmGeometry,
    spheres: Option<SphereChecker>,
}

impl PlanningRobot {
    /// Prepares `model` with geometry `arm`; the self-collision tables of a sphere robot come
    /// from `cache` when it holds them.
    pub fn new(model: &Model, arm: ArmGeometry, cache: Option<&dyn TableCache>) -> Result<Self> {
        let spheres = if arm.is_spherized() {
            Some(SphereChecker::with_cache(
                model,
                &arm,
                &Scene::new(),
                8,
                cache,
            )?)
        } else {
            None
        };
        Ok(Self {
            model: model.clone(),
            arm,
            spheres,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The collision geometry.
    pub fn arm(&self) -> &ArmGeometry {
        &self.arm
    }

    /// The fastest checker in `scene`: the sphere checker when the robot is all spheres and
    /// the scene all primitives, else the general (parry) checker.
    pub fn checker(&self, scene: &Scene) -> ArmChecker {
        if let Some(Ok(c)) = self.spheres.as_ref().map(|s| s.with_scene(scene)) {
            return ArmChecker::Spheres(Box::new(c));
        }
        ArmChecker::General(Box::new(GeometryChecker::new(
            &self.model,
            &self.arm,
            scene,
        )))
    }

    /// Plans from `start` to `goal` in `scene`, then simplifies an exact path and verifies it
    /// (see [`PlanOptions`]).
    pub fn plan(
        &self,
        scene: &Scene,
        start: &[f64],
        goal: &Goal,
        options: &PlanOptions,
    ) -> Result<PlannedPath> {
        let space = JointSpace::from_model(&self.model)?;
        let (start, goal) = match snap_problem(&space, start, goal, options.limit_tolerance)? {
            Ok(snapped) => snapped,
            Err((status, violation)) => {
                return Ok(PlannedPath {
                    solution: Solution::failed(status),
                    path: Vec::new(),
                    simplify_time: Duration::ZERO,
                    verify_time: Duration::ZERO,
                    repaired_segments: 0,
                    collision_checks: 0,
                    limit_violation: Some(violation),
                })
            }
        };
        let (start, goal) = (start.as_slice(), &goal);
        let mut mv = DiscreteMotionValidator::new(space, self.checker(scene))
            .with_resolution(options.resolution)?;
        let solution =
            options
                .planner
                .solve(options.seed, &mut mv, start, goal, &options.termination)?;
        let t = Instant::now();
        let mut path = if options.simplify && solution.is_exact() {
            Simplifier::new(options.seed).simplify(&mut mv, &solution.path)
        } else {
            solution.path.clone()
        };
        let simplify_time = t.elapsed();
        let t = Instant::now();
        let mut repaired_segments = 0;
        if let (Some(fine), true) = (options.verify_resolution, solution.is_exact()) {
            mv.set_resolution(fine)?;
            mv.set_swept(true);
            let verified = if options.simplify {
                verify_and_shorten(&mut mv, &path, options.seed, &options.termination)?
            } else {
                verify_path(&mut mv, &path, options.seed, &options.termination)?
            };
            match verified {
                Some((verified, repaired)) => {
                    path = verified;
                    repaired_segments = repaired;
                }
                None => {
                    let mut failed = solution.clone();
                    failed.status = crate::Status::Timeout;
                    failed.path.clear();
                    return Ok(PlannedPath {
                        simplify_time,
                        verify_time: t.elapsed(),
                        repaired_segments: 0,
                        collision_checks: mv.collision_checks(),
                        solution: failed,
                        path: Vec::new(),
                        limit_violation: None,
                    });
                }
            }
        }
        Ok(PlannedPath {
            simplify_time,
            verify_time: t.elapsed(),
            repaired_segments,
            collision_checks: mv.collision_checks(),
            solution,
            path,
            limit_violation: None,
        })
    }
}

/// Plans from `start` to `goal` for `model` with geometry `arm` in `scene` (sphere checker when
/// the robot is spherized, parry otherwise), then simplifies an exact path. One call; a robot
/// that plans in many scenes is prepared once with [`PlanningRobot`].
pub fn plan_path(
    model: &Model,
    arm: &ArmGeometry,
    scene: &Scene,
    start: &[f64],
    goal: &Goal,
    options: &PlanOptions,
) -> Result<PlannedPath> {
    PlanningRobot::new(model, arm.clone(), None)?.plan(scene, start, goal, options)
}

/// Default verification resolution \[rad\].
pub const VERIFY_RESOLUTION: f64 = 1.0 / 128.0;

/// Checks every segment of `path` with `mv` (at its current resolution); where a segment
/// fails, RRT-Connect under `mv` re-plans from its first waypoint to any later waypoint and
/// the piece is spliced in. Any later one, not only the next: a waypoint can graze an obstacle
/// (discrete checking placed it between two samples of an edge that clipped one) so closely
/// that no edge ending there passes a swept check; the repair then passes it by. Returns the
/// verified path and the number of repaired pieces, or `None` when a repair did not succeed
/// within `termination`.
pub fn verify_path(
    mv: &mut impl MotionValidator,
    path: &[Vec<f64>],
    seed: u64,
    termination: &Termination,
) -> Result<Option<(Vec<Vec<f64>>, usize)>> {
    let Some(first) = path.first() else {
        return Ok(Some((Vec::new(), 0)));
    };
    let mut out = vec![first.clone()];
    let mut repaired = 0;
    let mut i = 0;
    while i + 1 < path.len() {
        if mv.check_motion(&path[i], &path[i + 1]) {
            out.push(path[i + 1].clone());
            i += 1;
            continue;
        }
        let later = Goal::any_of(path[i + 1..].to_vec())?;
        let s = RrtConnect::new(seed).solve(mv, &path[i], &later, termination)?;
        let (true, Some(reached)) = (s.is_exact(), s.goal_index) else {
            return Ok(None);
        };
        out.extend(s.path.into_iter().skip(1));
        i += 1 + reached;
        repaired += 1;
    }
    Ok(Some((out, repaired)))
}

/// [`verify_path`], then, if segments had to be re-planned (raw RRT-Connect pieces), the
/// simplifier again at the validator's resolution; it checks every edge it creates, so the
/// result stays verified at that resolution.
pub fn verify_and_shorten(
    mv: &mut impl MotionValidator,
    path: &[Vec<f64>],
    seed: u64,
    termination: &Termination,
) -> Result<Option<(Vec<Vec<f64>>, usize)>> {
    Ok(match verify_path(mv, path, seed, termination)? {
        Some((verified, repaired)) if repaired > 0 => {
            Some((Simplifier::new(seed).simplify(mv, &verified), repaired))
        }
        other => other,
    })
}
