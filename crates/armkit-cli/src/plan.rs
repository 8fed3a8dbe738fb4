//! `armkit plan` (one query) and `armkit bench plan` (every valid problem of a
//! MotionBenchMaker file in one process).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use armkit::ik::{IkQuery, IkSolver, IkStatus};
use armkit::spatial::Se3;
use armkit::Model;
use armkit_collision::Scene;
use armkit_planning::{
    first_violation, path_length, snap_problem, verify_and_shorten, verify_path, ArmGeometry,
    DiscreteMotionValidator, DiskCache, GeometryChecker, Goal, JointSpace, PlanOptions,
    PlannerKind, PlanningRobot, Simplifier, Solution, SphereChecker, StateValidityChecker, Status,
    TableCache, Termination, LIMIT_TOLERANCE, VERIFY_RESOLUTION,
};
use serde_json::{json, Map, Value};

use crate::input::{numbers_n, pose7, UsageError};
use crate::output::write_atomic;
use crate::robot::{frame, RobotArgs};
use crate::NotDone;

/// Arguments of `armkit plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// SRDF whose `disable_collisions` pairs are excluded from self-collision checking.
    #[arg(long)]
    pub srdf: Option<PathBuf>,
    /// Scene in MotionBenchMaker JSON (box, cylinder, sphere, mesh arrays); mesh files resolve
    /// against its directory.
    #[arg(long)]
    pub scene: PathBuf,
    /// Start configuration \[rad\], comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// Goal configuration(s) \[rad\], comma-separated; several goals separated by ';'.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "goal_pose",
        required_unless_present = "goal_pose"
    )]
    pub goal: Option<String>,
    /// Goal pose "x,y,z,qw,qx,qy,qz" \[m, unit quaternion w first\] of `--goal-frame` in the
    /// base frame: every IK solution inside the limits and free of collision is a goal.
    #[arg(long, allow_hyphen_values = true)]
    pub goal_pose: Option<String>,
    /// Frame placed by `--goal-pose` (default: the model's tip frame).
    #[arg(long, requires = "goal_pose")]
    pub goal_frame: Option<String>,
    /// Planner: rrt, rrtstar or rrtconnect.
    #[arg(long, default_value = "rrtconnect")]
    pub planner: String,
    /// Time budget \[s\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub time_limit: f64,
    /// Seed of the sampler and the simplifier.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Shorten the path (shortcutting and vertex reduction).
    #[arg(long)]
    pub simplify: bool,
    /// Also write the result to this JSON file (atomically).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

fn time_limit(seconds: f64) -> Result<Duration, UsageError> {
    Duration::try_from_secs_f64(seconds)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| {
            UsageError(format!(
                "--time-limit {seconds}: expected a positive number of seconds"
            ))
        })
}

fn planner(name: &str) -> Result<PlannerKind, UsageError> {
    name.parse()
        .map_err(|e: armkit_planning::PlanningError| UsageError(format!("--planner: {e}")))
}

fn load_arm(model: &Model, srdf: Option<&Path>) -> anyhow::Result<ArmGeometry> {
    let text = match srdf {
        Some(p) => Some(
            std::fs::read_to_string(p)
                .with_context(|| format!("cannot read SRDF {}", p.display()))?,
        ),
        None => None,
    };
    ArmGeometry::from_model(model, text.as_deref())
        .context("building the robot's collision geometry")
}

/// Runs `build` with the user's table cache ([`DiskCache::from_env`], none when no cache
/// directory is known), then prints the cache's warnings on stderr.
fn with_user_cache<T>(
    build: impl FnOnce(Option<&dyn TableCache>) -> armkit_planning::Result<T>,
) -> anyhow::Result<T> {
    let cache = DiskCache::from_env();
    let built = build(cache.as_ref().map(|c| c as &dyn TableCache));
    for w in cache.iter().flat_map(DiskCache::warnings) {
        eprintln!("warning: {w}");
    }
    Ok(built?)
}

/// The robot prepared for planning, its self-collision tables from the user's cache.
fn prepare(model: &Model, arm: ArmGeometry) -> anyhow::Result<PlanningRobot> {
    with_user_cache(|cache| PlanningRobot::new(model, arm, cache))
}

fn load_scene(path: &Path) -> anyhow::Result<Scene> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read scene {}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    Scene::from_mbm_json(&text, dir).with_context(|| format!("scene {}", path.display()))
}

/// Starts of the numeric solver for a pose goal on a chain without a closed-form IK.
const NUMERIC_GOAL_STARTS: usize = 16;

/// The goal set of `--goal-pose`: every IK solution of the pose for `frame` inside the joint
/// limits (every 2π-equivalent for the analytic solvers; the distinct solutions from
/// [`NUMERIC_GOAL_STARTS`] starts for the numeric one). `Err` holds why there is none.
fn pose_goal(
    model: &Model,
    frame: usize,
    target: &Se3,
    seed: &[f64],
) -> anyhow::Result<Result<Vec<Vec<f64>>, String>> {
    let mut solver = IkSolver::new(model, frame).context("inverse kinematics for --goal-pose")?;
    let query = IkQuery {
        seed: Some(seed),
        all_equivalents: true,
        numeric_starts: NUMERIC_GOAL_STARTS,
    };
    Ok(match solver.solve(model, target, &query)? {
        IkStatus::Solved { solutions, .. } => Ok(solutions),
        IkStatus::Unreachable { residual, .. } => Err(format!(
            "the goal pose is unreachable (IK residual {residual:.3e})"
        )),
        IkStatus::OutsideLimits { count } => Err(format!(
            "all {count} IK solutions of the goal pose lie outside the joint limits"
        )),
        IkStatus::NotConverged { report, .. } => Err(format!(
            "numeric IK did not reach the goal pose from {NUMERIC_GOAL_STARTS} starts \
             (best: {:.3e} m, {:.3e} rad)",
            report.position_error, report.rotation_error
        )),
        _ => Err("unknown IK status".into()),
    })
}

/// `armkit plan`. A path found is the job done; a timeout, an approximate path, an invalid
/// start or goal (out of limits, in collision, an unreachable goal pose) is a result that is
/// still printed, with exit status 1.
pub fn run(args: &PlanArgs) -> anyhow::Result<Value> {
    let kind = planner(&args.planner)?;
    let budget = time_limit(args.time_limit)?;
    let model = args.robot.load_with_collision_meshes()?;
    let n = model.nv();
    let start = numbers_n("start", &args.start, n)?;
    let goals = match (&args.goal, &args.goal_pose) {
        (Some(g), _) => {
            let goals = g
                .split(';')
                .filter(|s| !s.trim().is_empty())
                .map(|s| numbers_n("goal", s, n))
                .collect::<Result<Vec<_>, _>>()?;
            if goals.is_empty() {
                return Err(UsageError("--goal: no configuration given".into()).into());
            }
            goals
        }
        (None, Some(p)) => {
            let target = pose7("goal-pose", p)?;
            let frame = frame(&model, args.goal_frame.as_deref())?;
            match pose_goal(&model, frame, &target, &start)? {
                Ok(goals) => goals,
                Err(reason) => {
                    let value = json!({
                        "status": Status::InvalidGoal.as_str(),
                        "planner": kind.name(),
                        "reason": reason,
                        "path": [],
                        "goals": 0,
                    });
                    write_output(args, &value)?;
                    return Err(NotDone { value, reason }.into());
                }
            }
        }
        (None, None) => return Err(UsageError("give --goal or --goal-pose".into()).into()),
    };
    let goal = Goal::any_of(goals.clone())?;
    let scene = load_scene(&args.scene)?;
    let robot = prepare(&model, load_arm(&model, args.srdf.as_deref())?)?;
    let options = PlanOptions {
        planner: kind,
        termination: Termination::time(budget),
        seed: args.seed,
        simplify: args.simplify,
        ..PlanOptions::default()
    };
    let planned = robot.plan(&scene, &start, &goal, &options)?;
    let space = JointSpace::from_model(&model)?;
    let status = planned.solution.status;
    let mut value = json!({
        "status": status.as_str(),
        "planner": kind.name(),
        "path": planned.path,
        "goal_index": planned.solution.goal_index,
        "goal": planned.solution.goal_index.map(|i| &goals[i]),
        "goals": goals.len(),
        "planning_time_us": planned.solution.planning_time.as_secs_f64() * 1e6,
        "simplify_time_us": planned.simplify_time.as_secs_f64() * 1e6,
        "verify_time_us": planned.verify_time.as_secs_f64() * 1e6,
        "path_length": path_length(&space, &planned.path),
        "path_length_initial": path_length(&space, &planned.solution.path),
        "collision_checks": planned.collision_checks,
        "repaired_segments": planned.repaired_segments,
    });
    let limits = planned.limit_violation.map(|v| {
        format!(
            "{} lies outside the joint limits by more than {}: {} ({v})",
            if status == Status::InvalidStart {
                "the start"
            } else {
                "every goal"
            },
            options.limit_tolerance,
            model.joints[v.joint].name,
        )
    });
    let reason = match status {
        _ if limits.is_some() => limits,
        Status::Exact => None,
        Status::InvalidStart => {
            Some("the start is outside the joint limits or in collision".to_string())
        }
        Status::InvalidGoal if args.goal_pose.is_some() => Some(format!(
            "every one of the {} IK solutions of the goal pose is in collision",
            goals.len()
        )),
        Status::InvalidGoal => {
            Some("every goal is outside the joint limits or in collision".into())
        }
        Status::Timeout => Some(format!(
            "no path within the time limit ({} s)",
            args.time_limit
        )),
        other => Some(format!("no exact path ({})", other.as_str())),
    };
    if let Some(r) = &reason {
        value["reason"] = json!(r);
    }
    write_output(args, &value)?;
    match reason {
        None => Ok(value),
        Some(reason) => Err(NotDone { value, reason }.into()),
    }
}

fn write_output(args: &PlanArgs, value: &Value) -> anyhow::Result<()> {
    if let Some(out) = &args.output {
        write_atomic(out, serde_json::to_string_pretty(value)?.as_bytes())?;
    }
    Ok(())
}

/// `--batch-width`: 8 or 16.
fn batch_width(text: &str) -> Result<usize, String> {
    match text {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("{text:?}: the batch width is 8 or 16")),
    }
}

/// Arguments of `armkit bench plan`.
#[derive(clap::Args)]
pub struct BenchPlanArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// SRDF of the robot.
    #[arg(long)]
    pub srdf: Option<PathBuf>,
    /// MotionBenchMaker problems file (`{"joints", "problems": {scene: [...]}}`).
    #[arg(long)]
    pub problems: PathBuf,
    /// Planner: rrt, rrtstar or rrtconnect.
    #[arg(long, default_value = "rrtconnect")]
    pub planner: String,
    /// Simplify every path (timed separately).
    #[arg(long)]
    pub simplify: bool,
    /// Time budget per problem \[s\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    pub time_limit: f64,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Plan every problem this many times (the same seed gives the same path) and report the
    /// median planning time, to steady the figures on a busy machine. Repeats of one search
    /// run warm (caches and branch predictors trained on that very search) and read lower
    /// than the single call of the default.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeat: u32,
    /// Configurations per collision batch: 8 (VAMP's width, the default) or 16 (AVX-512:
    /// faster in open scenes, slower in narrow passages; see the planning benchmarks).
    #[arg(long, default_value_t = 8, value_parser = batch_width)]
    pub batch_width: usize,
    /// Print one JSON line per problem.
    #[arg(long)]
    pub json: bool,
}

fn config(v: &Value, what: &str) -> anyhow::Result<Vec<f64>> {
    v.as_array()
        .with_context(|| format!("{what} is not an array"))?
        .iter()
        .map(|x| {
            x.as_f64()
                .with_context(|| format!("{what} holds a non-number"))
        })
        .collect()
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

#[derive(Default)]
struct SceneStats {
    total: usize,
    solved: usize,
    verified: usize,
    plan_us: Vec<f64>,
    simplify_us: Vec<f64>,
    length_initial: Vec<f64>,
    length_final: Vec<f64>,
}

impl SceneStats {
    fn summary(&mut self) -> Value {
        for v in [
            &mut self.plan_us,
            &mut self.simplify_us,
            &mut self.length_initial,
            &mut self.length_final,
        ] {
            v.sort_by(f64::total_cmp);
        }
        json!({
            "problems": self.total,
            "solved": self.solved,
            "solved_percent": 100.0 * self.solved as f64 / self.total.max(1) as f64,
            "paths_verified": self.verified,
            "planning_time_us_median": percentile(&self.plan_us, 0.5),
            "planning_time_us_p95": percentile(&self.plan_us, 0.95),
            "simplify_time_us_median": percentile(&self.simplify_us, 0.5),
            "path_length_initial_median": percentile(&self.length_initial, 0.5),
            "path_length_simplified_median": percentile(&self.length_final, 0.5),
        })
    }
}

/// One problem's timed planning and simplification, verified after the scene's timed calls.
struct Planned {
    index: u64,
    scene: Scene,
    solution: Solution,
    short: Vec<Vec<f64>>,
    plan_us: f64,
    simplify_us: f64,
    mv: DiscreteMotionValidator<SphereChecker>,
}

/// `armkit bench plan`: plans every valid problem of the file (single thread, sphere checker,
/// 1/32 rad edges), simplifies when asked, and once a scene's problems are planned verifies
/// each final path at 1/128 rad (repairing failing segments) and re-checks it with the
/// independent parry checker. Prints one JSON line per problem with `--json`; returns the
/// per-scene summary.
pub fn bench_plan(args: &BenchPlanArgs) -> anyhow::Result<Value> {
    let kind = planner(&args.planner)?;
    let budget = time_limit(args.time_limit)?;
    let model = args.robot.load_with_collision_meshes()?;
    let arm = load_arm(&model, args.srdf.as_deref())?;
    let space = JointSpace::from_model(&model)?;
    let text = std::fs::read_to_string(&args.problems)
        .with_context(|| format!("cannot read problems {}", args.problems.display()))?;
    let file: Value = serde_json::from_str(&text).context("problems file is not JSON")?;
    let dir = args.problems.parent().unwrap_or(Path::new("."));
    if let Some(joints) = file["joints"].as_array() {
        let names: Vec<&str> = joints.iter().filter_map(Value::as_str).collect();
        let model_names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
        if names != model_names {
            anyhow::bail!("problem joints {names:?} differ from the robot's {model_names:?}");
        }
    }
    let scenes = file["problems"]
        .as_object()
        .context("no \"problems\" object")?;
    let termination = Termination::time(budget);
    let mut summary = Map::new();
    let mut all = SceneStats::default();
    // The robot's precomputation once; each problem only adds its scene.
    let robot = with_user_cache(|cache| {
        SphereChecker::with_cache(&model, &arm, &Scene::new(), args.batch_width, cache)
    })?;
    for (scene_name, list) in scenes {
        let mut stats = SceneStats::default();
        let mut planned = Vec::new();
        for (i, p) in list
            .as_array()
            .context("scene is not an array")?
            .iter()
            .enumerate()
        {
            if p["valid"].as_bool() == Some(false) {
                continue;
            }
            let index = p["index"].as_u64().unwrap_or(i as u64);
            let scene =
                Scene::from_mbm_value(p, dir).with_context(|| format!("{scene_name} {index}"))?;
            let start = config(&p["start"], "start")?;
            let goals = p["goals"]
                .as_array()
                .context("goals is not an array")?
                .iter()
                .map(|g| config(g, "goal"))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let goal = Goal::any_of(goals)?;
            let (start, goal) = match snap_problem(&space, &start, &goal, LIMIT_TOLERANCE)? {
                Ok(snapped) => snapped,
                Err((status, violation)) => {
                    // Outside the limits beyond the tolerance: counted as unsolved, not timed.
                    stats.total += 1;
                    all.total += 1;
                    if args.json {
                        println!(
                            "{}",
                            json!({"scene": scene_name, "index": index, "solved": false,
                                   "status": status.as_str(), "reason": violation.to_string()})
                        );
                    }
                    continue;
                }
            };
            let checker = robot.with_scene(&scene)?;
            let fresh = DiscreteMotionValidator::new(space.clone(), checker);
            let mut times = Vec::with_capacity(args.repeat as usize);
            let mut run = None;
            for _ in 0..args.repeat {
                let mut mv = fresh.clone();
                let t = Instant::now();
                let s = kind.solve(
                    args.seed,
                    &mut mv,
                    &start,
                    &goal,
                    &termination.with_first_solution(),
                )?;
                times.push(t.elapsed().as_secs_f64() * 1e6);
                run = Some((s, mv));
            }
            let (s, mut mv) = run.context("no planning run")?;
            times.sort_by(f64::total_cmp);
            let plan_us = percentile(&times, 0.5);
            let t = Instant::now();
            let short = if args.simplify && s.is_exact() {
                Simplifier::new(args.seed).simplify(&mut mv, &s.path)
            } else {
                s.path.clone()
            };
            let simplify_us = t.elapsed().as_secs_f64() * 1e6;
            planned.push(Planned {
                index,
                scene,
                solution: s,
                short,
                plan_us,
                simplify_us,
                mv,
            });
        }
        // Verification after the scene's timed calls, so that its dense checks do not run
        // between them (a timed call after them started measurably colder).
        for mut run in planned {
            let (s, short, mv) = (&run.solution, &run.short, &mut run.mv);
            let (index, plan_us, simplify_us) = (run.index, run.plan_us, run.simplify_us);
            let t = Instant::now();
            mv.set_resolution(VERIFY_RESOLUTION)?;
            mv.set_swept(true);
            let verified = if s.is_exact() && args.simplify {
                verify_and_shorten(mv, short, args.seed, &termination)?
            } else if s.is_exact() {
                verify_path(mv, short, args.seed, &termination)?
            } else {
                None
            };
            let verify_us = t.elapsed().as_secs_f64() * 1e6;
            let solved = verified.is_some();
            let (final_path, repaired) = verified.unwrap_or_default();
            let mut independent = GeometryChecker::new(&model, &arm, &run.scene);
            let path_valid = solved
                && first_violation(&space, &mut independent, &final_path, VERIFY_RESOLUTION)
                    .is_none();
            let (l0, l1) = (
                path_length(&space, &s.path),
                path_length(&space, &final_path),
            );
            if args.json {
                println!(
                    "{}",
                    json!({
                        "scene": scene_name, "index": index, "solved": solved,
                        "status": s.status.as_str(),
                        "planning_time_us": plan_us, "simplify_time_us": simplify_us,
                        "verify_time_us": verify_us, "repaired_segments": repaired,
                        "path_length_initial": l0, "path_length_simplified": l1,
                        "collision_checks": s.collision_checks, "path_valid": path_valid,
                    })
                );
            }
            for st in [&mut stats, &mut all] {
                st.total += 1;
                st.plan_us.push(plan_us);
                if solved {
                    st.solved += 1;
                    st.verified += path_valid as usize;
                    st.simplify_us.push(simplify_us);
                    st.length_initial.push(l0);
                    st.length_final.push(l1);
                }
            }
        }
        summary.insert(scene_name.clone(), stats.summary());
    }
    summary.insert("all".into(), all.summary());
    Ok(json!({
        "planner": kind.name(),
        "simplify": args.simplify,
        "batch_width": robot.batch_size(),
        "scenes": summary,
    }))
}
