//! `armkit demo`: the whole job on the built-in default — a UR5e on a table next to two shelf
//! poses with a box between them and a flat work surface (laid out for the UR5e and scaled by
//! reach for other presets with inertias). In order: IK for the pick and place
//! poses, RRT-Connect (and RRT* for comparison) around the box, time-optimal timing to the joint
//! limits, execution in the simulator under computed torque, a hybrid force/position wipe on the
//! surface, admittance hand-guiding, and hand-eye calibration on synthetic camera data.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use armkit::calibration::{calibrate_hand_eye, HandEyeOptions};
use armkit::ik::{IkQuery, IkSolver, IkStatus};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets;
use armkit::spatial::{so3, Se3};
use armkit::trajectory::{
    geometric_path, sample_fixed_rate, time_optimal, JointLimits, KnotSpacing, ScurveTrajectory,
    ToppOptions, Trajectory,
};
use armkit::{Data, Model};
use armkit_collision::Scene;
use armkit_planning::{
    first_violation, path_length, plan_path, ArmChecker, ArmGeometry, Goal, JointSpace,
    PlanOptions, PlannerKind, StateValidityChecker, Termination,
};
use armkit_sim::scenarios::{
    handguide, home_pose, hybrid_wipe, track_trajectory, HybridWipeConfig, PathShape,
};
use armkit_sim::SimConfig;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde_json::{json, Value};

use crate::report::{write_report, Plot, Report, StageRow};
use crate::viewer::{scene_items, ViewerData};
use armkit::trajectory::resample_linear;

/// Arguments of `armkit demo`.
#[derive(clap::Args)]
pub struct DemoArgs {
    /// Robot preset to run on (one with inertias: ur5e, rm65, panda; analytic IK where the arm
    /// has one, numeric otherwise).
    #[arg(long, default_value = "ur5e")]
    robot: String,
    /// Seed of the planners and of the synthetic calibration noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the stage results as one JSON document.
    #[arg(long)]
    json: bool,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// Write an HTML report with plots and a 3D viewer into this directory.
    #[arg(long, num_args = 0..=1, default_missing_value = "armkit-report")]
    report: Option<PathBuf>,
}

/// The built-in scene (MotionBenchMaker format, world = robot base frame) as laid out for the
/// UR5e: a table under the robot, a box between the two shelf poses, and a flat work surface in
/// front. [`Layout`] scales it for other arms.
const SCENE: &str = r#"{
  "box": [
    {"name": "table", "half_extents": [0.8, 0.8, 0.02], "position": [-0.2, 0.0, -0.1],
     "orientation_quat_xyzw": [0, 0, 0, 1]},
    {"name": "divider", "half_extents": [0.29, 0.03, 0.45], "position": [-0.51, 0.0, 0.35],
     "orientation_quat_xyzw": [0, 0, 0, 1]},
    {"name": "shelf_left", "half_extents": [0.12, 0.12, 0.01], "position": [-0.45, 0.4, 0.08],
     "orientation_quat_xyzw": [0, 0, 0, 1]},
    {"name": "shelf_right", "half_extents": [0.12, 0.12, 0.01], "position": [-0.45, -0.4, 0.08],
     "orientation_quat_xyzw": [0, 0, 0, 1]},
    {"name": "work_surface", "half_extents": [0.15, 0.15, 0.01], "position": [-0.55, 0.0, -0.07],
     "orientation_quat_xyzw": [0, 0, 0, 1]}
  ]
}"#;

/// Tool pointing down (`RotX(π)`), `[w, x, y, z]`.
const DOWN: [f64; 4] = [0.0, 1.0, 0.0, 0.0];
/// Pick pose above the left shelf and place pose above the right one \[m\] for the UR5e (the UR
/// base frame's −x axis points towards them).
const PICK: [f64; 3] = [-0.45, 0.4, 0.2];
const PLACE: [f64; 3] = [-0.45, -0.4, 0.2];
/// Joint seed of UR arms preferring the elbow-up, wrist-down branch facing −x \[rad\].
const UR_REST: [f64; 6] = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0];

/// Where the demo puts things for a model. The scene, the pick and place poses and the start
/// pose of the force-control stages are the UR5e's, with every position and size scaled by the
/// model's reach over the UR5e's, so that the same task fits an arm of any size.
struct Layout {
    /// Reach of the model over the UR5e's \[1\] (reach: the summed distances between consecutive
    /// joint origins from the second joint to the tool, the farthest the tool gets from the
    /// shoulder).
    scale: f64,
    /// The scene, scaled (MotionBenchMaker JSON).
    scene: String,
    /// IK seed and centre of the calibration poses \[rad\]: UR arms the elbow-up, wrist-down
    /// branch, other arms the middle of their joint ranges.
    rest: Vec<f64>,
    /// Start pose of the force-control stages \[rad\]: the IK solution nearest `rest` of the
    /// UR5e's [`home_pose`] tool pose (tool down), position scaled.
    home: Vec<f64>,
}

/// The start pose of the force-control stages for `model` \[rad\] (see [`Layout`]), which
/// `armkit sim` starts from too.
pub(crate) fn force_home(model: &Model) -> anyhow::Result<Vec<f64>> {
    Ok(Layout::new(model)?.home)
}

/// Reach of `model` from its second joint to the tip frame \[m\].
fn reach(model: &Model) -> anyhow::Result<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nv()])?;
    let mut points: Vec<Vector3<f64>> = data
        .joint_placements
        .iter()
        .skip(1)
        .map(|t| t.translation)
        .collect();
    points.push(frame_placement(model, &data, model.tip_frame).translation);
    Ok(points.windows(2).map(|w| (w[1] - w[0]).norm()).sum())
}

impl Layout {
    fn new(model: &Model) -> anyhow::Result<Self> {
        let reference = presets::preset("ur5e")?;
        let scale = reach(model)? / reach(&reference)?;
        let mut scene: Value = serde_json::from_str(SCENE)?;
        for item in scene["box"].as_array_mut().into_iter().flatten() {
            for key in ["half_extents", "position"] {
                for v in item[key].as_array_mut().into_iter().flatten() {
                    *v = json!(v.as_f64().unwrap_or(0.0) * scale);
                }
            }
        }
        let solver = IkSolver::new(model, model.tip_frame)?;
        let rest = if matches!(solver, IkSolver::Ur(_)) {
            UR_REST.to_vec()
        } else {
            model
                .joints
                .iter()
                .map(|j| 0.5 * (j.limits.lower + j.limits.upper))
                .collect()
        };
        let mut data = Data::new(&reference);
        forward_kinematics(&reference, &mut data, &home_pose())?;
        let ur_home = frame_placement(&reference, &data, reference.tip_frame);
        let target = Se3::new(ur_home.rotation, ur_home.translation * scale);
        let Some(home) = solve_ik(model, &target, &rest)?.into_iter().next() else {
            bail!("no IK solution for the home pose of the force-control stages");
        };
        Ok(Self {
            scale,
            scene: serde_json::to_string(&scene)?,
            rest,
            home,
        })
    }

    /// A UR5e position \[m\] scaled to the model.
    fn place(&self, p: [f64; 3]) -> [f64; 3] {
        p.map(|x| x * self.scale)
    }
}

struct Stage {
    row: StageRow,
    json: Value,
}

struct Printer {
    quiet: bool,
}

impl Printer {
    /// Runs `f`, with a spinner on stderr when it takes long and the output is a terminal.
    fn stage<T>(&self, name: &str, f: impl FnOnce() -> anyhow::Result<T>) -> anyhow::Result<T> {
        let bar = (!self.quiet).then(|| {
            let bar = indicatif::ProgressBar::new_spinner().with_message(name.to_string());
            bar.enable_steady_tick(Duration::from_millis(120));
            bar
        });
        let out = f().with_context(|| format!("demo stage '{name}'"));
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
        out
    }

    fn line(&self, stage: &Stage) {
        if !self.quiet {
            let figures: Vec<String> = stage
                .row
                .figures
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect();
            let mark = if stage.row.ok { "ok " } else { "FAIL" };
            println!("[{mark}] {:<12} {}", stage.row.stage, figures.join(", "));
        }
    }
}

fn pose(position: [f64; 3], wxyz: [f64; 4]) -> anyhow::Result<Se3> {
    let q = so3::quaternion_from_wxyz(wxyz)?;
    Ok(Se3::new(
        q.to_rotation_matrix().into_inner(),
        Vector3::from(position),
    ))
}

/// Every IK solution of `target` for the tip frame inside the limits, nearest `seed` first
/// (`IkSolver::solve`; arms without a closed form: the distinct numeric solutions from nine
/// starts).
fn solve_ik(model: &Model, target: &Se3, seed: &[f64]) -> anyhow::Result<Vec<Vec<f64>>> {
    let mut solver = IkSolver::new(model, model.tip_frame)?;
    let query = IkQuery {
        seed: Some(seed),
        all_equivalents: false,
        numeric_starts: 9,
    };
    match solver.solve(model, target, &query)? {
        IkStatus::Solved { solutions, .. } => Ok(solutions),
        other => bail!("no IK solution for a demo pose: {}", other.name()),
    }
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1e3)
}

/// Runs `armkit demo`.
pub fn run(args: &DemoArgs) -> anyhow::Result<Value> {
    let started = Instant::now();
    let printer = Printer {
        quiet: args.quiet || args.json,
    };
    let model = presets::preset(&args.robot)?;
    if !model.has_inertias {
        bail!(
            "the demo drives a preset with inertial data (ur5e, rm65, panda); '{}' has none",
            args.robot
        );
    }
    let n = model.nv();
    let layout = Layout::new(&model)?;
    if !printer.quiet {
        println!(
            "armkit demo: {} ({} DOF) in the built-in scene, seed {}",
            model.name,
            model.nv(),
            args.seed
        );
    }
    let mut stages: Vec<Stage> = Vec::new();
    let mut report = Report {
        title: format!("armkit demo — {}", model.name),
        ..Default::default()
    };
    let scene = Scene::from_mbm_json(&layout.scene, std::path::Path::new("."))?;
    let arm = ArmGeometry::from_model(&model, None)?;

    // 1. IK for the pick and place poses.
    let (pick_solutions, place_solutions, ik_time) = printer.stage("ik", || {
        let t = Instant::now();
        let pick = solve_ik(&model, &pose(layout.place(PICK), DOWN)?, &layout.rest)?;
        let place = solve_ik(&model, &pose(layout.place(PLACE), DOWN)?, &layout.rest)?;
        Ok((pick, place, t.elapsed()))
    })?;
    let mut checker = ArmChecker::new(&model, &arm, &scene);
    let free = |checker: &mut ArmChecker, s: &[Vec<f64>]| -> Vec<Vec<f64>> {
        s.iter().filter(|q| checker.is_valid(q)).cloned().collect()
    };
    let pick_free = free(&mut checker, &pick_solutions);
    let place_free = free(&mut checker, &place_solutions);
    let (Some(q_pick), Some(q_place)) = (pick_free.first().cloned(), place_free.first().cloned())
    else {
        bail!("no collision-free IK solution for the pick or place pose");
    };
    let stage = Stage {
        row: StageRow::new("ik", true)
            .figure("pick solutions", pick_solutions.len())
            .figure("place solutions", place_solutions.len())
            .figure(
                "collision-free",
                format!("{}/{}", pick_free.len(), place_free.len()),
            )
            .figure("time", ms(ik_time)),
        json: json!({
            "stage": "ik",
            "pick_solutions": pick_solutions,
            "place_solutions": place_solutions,
            "pick": q_pick,
            "place": q_place,
            "time_us": ik_time.as_secs_f64() * 1e6,
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    // 2. Planning: RRT-Connect (the path used), RRT* for comparison.
    let plan = |planner: PlannerKind, budget: Duration| {
        let options = PlanOptions {
            planner,
            termination: Termination::time(budget),
            seed: args.seed,
            ..PlanOptions::default()
        };
        plan_path(
            &model,
            &arm,
            &scene,
            &q_pick,
            &Goal::configuration(q_place.clone()),
            &options,
        )
    };
    let connect = printer.stage("rrt-connect", || {
        Ok(plan(PlannerKind::RrtConnect, Duration::from_secs(2))?)
    })?;
    let star = printer.stage("rrt*", || {
        Ok(plan(PlannerKind::RrtStar, Duration::from_secs(1))?)
    })?;
    if !connect.solution.is_exact() || connect.path.len() < 2 {
        bail!(
            "RRT-Connect found no path ({})",
            connect.solution.status.as_str()
        );
    }
    let space = JointSpace::from_model(&model)?;
    let length = |p: &[Vec<f64>]| path_length(&space, p);
    // Independent dense re-check of the planner's edges.
    let dense_free = first_violation(&space, &mut checker, &connect.path, 1.0 / 128.0).is_none();
    let stage = Stage {
        row: StageRow::new("plan", connect.solution.is_exact() && dense_free)
            .figure("rrt-connect", ms(connect.solution.planning_time))
            .figure("waypoints", connect.path.len())
            .figure("length", format!("{:.2} rad", length(&connect.path)))
            .figure(
                "rrt* (1 s)",
                format!(
                    "{} {:.2} rad",
                    star.solution.status.as_str(),
                    length(&star.path)
                ),
            )
            .figure(
                "re-check 1/128 rad",
                if dense_free { "free" } else { "COLLISION" },
            ),
        json: json!({
            "stage": "plan",
            "status": connect.solution.status.as_str(),
            "planning_time_us": connect.solution.planning_time.as_secs_f64() * 1e6,
            "path": connect.path,
            "path_length_initial": length(&connect.solution.path),
            "path_length": length(&connect.path),
            "collision_checks": connect.collision_checks,
            "collision_free": dense_free,
            "rrtstar_status": star.solution.status.as_str(),
            "rrtstar_path_length": length(&star.path),
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    // 3. Time-optimal timing to the joint limits (TOPP-RA along a spline through the waypoints;
    // S-curve moves along the exact segments if the spline leaves free space).
    let v_max: Vec<f64> = model.joints.iter().map(|j| j.limits.velocity).collect();
    let a_max = vec![4.0; n];
    let limits = JointLimits::new(v_max.clone(), a_max.clone())?.with_jerk(vec![40.0; n])?;
    let (trajectory, timing_method): (Box<dyn Trajectory>, &str) =
        printer.stage("timing", || {
            let spline = geometric_path(&connect.path, KnotSpacing::ChordLength)?;
            let topp = time_optimal(&spline, &limits, &ToppOptions::with_grid_points(1000))?;
            let sampled = sample_fixed_rate(&topp, 200.0)?;
            let spline_free = sampled.position.chunks(n).all(|q| checker.is_valid(q));
            Ok(if spline_free {
                (Box::new(topp) as Box<dyn Trajectory>, "topp-ra")
            } else {
                let s = ScurveTrajectory::through_waypoints(&connect.path, &limits)?;
                (Box::new(s) as Box<dyn Trajectory>, "s-curve")
            })
        })?;
    let samples = sample_fixed_rate(trajectory.as_ref(), 1000.0)?;
    let ratio = |values: &[f64], limit: &[f64]| {
        values
            .chunks(n)
            .flat_map(|row| row.iter().zip(limit).map(|(v, l)| v.abs() / l))
            .fold(0.0f64, f64::max)
    };
    let v_ratio = ratio(&samples.velocity, &v_max);
    let a_ratio = ratio(&samples.acceleration, &a_max);
    let timed_free = samples.position.chunks(n).all(|q| checker.is_valid(q));
    let stage = Stage {
        row: StageRow::new(
            "timing",
            v_ratio <= 1.0 + 1e-9 && a_ratio <= 1.0 + 1e-9 && timed_free,
        )
        .figure("method", timing_method)
        .figure("duration", format!("{:.3} s", trajectory.duration()))
        .figure("max v/v_max", format!("{v_ratio:.3}"))
        .figure("max a/a_max", format!("{a_ratio:.3}")),
        json: json!({
            "stage": "timing",
            "method": timing_method,
            "duration": trajectory.duration(),
            "max_velocity_ratio": v_ratio,
            "max_acceleration_ratio": a_ratio,
            "collision_free": timed_free,
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    // 4. Execution in the simulator with computed torque (RNEA feed-forward).
    let track = printer.stage("execute", || {
        Ok(track_trajectory(
            &model,
            trajectory.as_ref(),
            40.0,
            SimConfig::new(layout.home.clone()),
        )?)
    })?;
    let stage = Stage {
        row: StageRow::new("execute", track.max_tool_error < 5e-3)
            .figure("joint rms", format!("{:.2e} rad", track.rms_error))
            .figure("joint max", format!("{:.2e} rad", track.max_error))
            .figure("tool max", format!("{:.2} mm", track.max_tool_error * 1e3))
            .figure(
                "real-time factor",
                format!("{:.0}×", 1.0 / track.wall_per_sim_second),
            ),
        json: json!({
            "stage": "execute",
            "rms_error": track.rms_error,
            "max_error": track.max_error,
            "max_tool_error": track.max_tool_error,
            "real_time_factor": 1.0 / track.wall_per_sim_second,
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    // 5. Approach, contact and a hybrid force/position wipe along a line at 10 N.
    let wipe = printer.stage("wipe", || {
        let mut config = HybridWipeConfig::new(10.0, 1e4, PathShape::Line);
        config.sim = SimConfig::new(layout.home.clone());
        Ok(hybrid_wipe(&model, &config)?)
    })?;
    let stage = Stage {
        row: StageRow::new(
            "wipe",
            wipe.force_rms_error <= 0.2 && wipe.path_max_error <= 5e-4,
        )
        .figure("force rms error", format!("{:.3} N", wipe.force_rms_error))
        .figure(
            "path max error",
            format!("{:.3} mm", wipe.path_max_error * 1e3),
        )
        .figure("contact losses", wipe.contact_losses),
        json: json!({
            "stage": "wipe",
            "force_rms_error": wipe.force_rms_error,
            "force_max_error": wipe.force_max_error,
            "force_mean": wipe.force_mean,
            "path_rms_error": wipe.path_rms_error,
            "path_max_error": wipe.path_max_error,
            "contact_losses": wipe.contact_losses,
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    // 6. Admittance hand-guiding: a scripted push moves the arm compliantly.
    let guide = printer.stage("handguide", || {
        Ok(handguide(
            &model,
            10.0,
            100.0,
            3.0,
            SimConfig::new(layout.home.clone()),
        )?)
    })?;
    let moved = Vector3::from(guide.displacement).norm();
    let stage = Stage {
        row: StageRow::new("handguide", guide.max_deviation < 2e-3 && moved > 0.01)
            .figure("moved", format!("{:.1} mm", moved * 1e3))
            .figure(
                "max deviation from ideal",
                format!("{:.2} mm", guide.max_deviation * 1e3),
            )
            .figure("peak speed", format!("{:.3} m/s", guide.peak_speed)),
        json: json!({
            "stage": "handguide",
            "displacement": guide.displacement,
            "ideal_displacement": guide.ideal_displacement,
            "max_deviation": guide.max_deviation,
            "peak_speed": guide.peak_speed,
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    // 7. Hand-eye calibration on synthetic camera data.
    let (calib, truth) = printer.stage("hand-eye", || hand_eye(&model, &layout.rest, args.seed))?;
    let rot_err = (calib.x.rotation.inverse() * truth.rotation)
        .angle()
        .to_degrees();
    let trans_err = (calib.x.translation.vector - truth.translation.vector).norm() * 1e3;
    let stage = Stage {
        row: StageRow::new("hand-eye", rot_err < 0.2 && trans_err < 2.0)
            .figure("error", format!("{rot_err:.3}° / {trans_err:.3} mm"))
            .figure(
                "residual rms",
                format!(
                    "{:.3}° / {:.3} mm",
                    calib.report.rot_rms_deg, calib.report.trans_rms_mm
                ),
            ),
        json: json!({
            "stage": "hand-eye",
            "rotation_error_deg": rot_err,
            "translation_error_mm": trans_err,
            "residual_rot_deg_rms": calib.report.rot_rms_deg,
            "residual_trans_mm_rms": calib.report.trans_rms_mm,
        }),
    };
    printer.line(&stage);
    stages.push(stage);

    let all_ok = stages.iter().all(|s| s.row.ok);
    let elapsed = started.elapsed();
    if let Some(dir) = &args.report {
        printer.stage("report", || {
            report.stages = stages.iter().map(|s| s.row.clone()).collect();
            report.plots = plots(n, &samples, &track, &wipe, &guide);
            let times: Vec<f64> = track.trace.iter().map(|s| s.t).collect();
            let qs: Vec<Vec<f64>> = track.trace.iter().map(|s| s.q.clone()).collect();
            let mut viewer =
                ViewerData::new(&model, &resample_linear(&times, &qs, 30.0)?, 1.0 / 30.0)?;
            viewer.scene = scene_items(&layout.scene, std::path::Path::new("."))?;
            report.viewer = Some(viewer);
            write_report(dir, &report)
        })?;
    }
    let summary = json!({
        "all_ok": all_ok,
        "elapsed_s": elapsed.as_secs_f64(),
        "report": args.report.as_ref().map(|d| d.join("index.html")),
    });
    if args.json {
        let value = json!({
            "robot": model.name,
            "seed": args.seed,
            "stages": stages
                .iter()
                .map(|s| {
                    let mut j = s.json.clone();
                    j["ok"] = json!(s.row.ok);
                    j
                })
                .collect::<Vec<_>>(),
            "summary": summary,
        });
        if !all_ok {
            return Err(crate::NotDone {
                value,
                reason: "a demo stage missed its threshold (see \"stages\")".into(),
            }
            .into());
        }
        return Ok(value);
    }
    if !printer.quiet {
        println!();
        println!("{:<12} {:<6} key figures", "stage", "result");
        for s in &stages {
            let first: Vec<String> = s
                .row
                .figures
                .iter()
                .take(2)
                .map(|(k, v)| format!("{k} {v}"))
                .collect();
            println!(
                "{:<12} {:<6} {}",
                s.row.stage,
                if s.row.ok { "ok" } else { "FAIL" },
                first.join(", ")
            );
        }
        println!(
            "total {:.2} s{}",
            elapsed.as_secs_f64(),
            match &args.report {
                Some(d) => format!(", report in {}", d.join("index.html").display()),
                None => String::new(),
            }
        );
    }
    if !all_ok {
        bail!("a demo stage missed its threshold (see the table above)");
    }
    Ok(Value::Null)
}

/// Synthetic eye-in-hand data: 15 robot poses (joints within ±0.5 rad of `rest`) around a
/// target, a camera 8 cm off the flange,
/// noise of 0.05° and 0.5 mm per axis on both pose lists; returns the calibration and the true
/// camera-to-gripper transform.
fn hand_eye(
    model: &Model,
    rest: &[f64],
    seed: u64,
) -> anyhow::Result<(armkit::calibration::HandEyeCalibration, Isometry3<f64>)> {
    let truth = Isometry3::from_parts(
        Translation3::new(0.03, -0.08, 0.05),
        UnitQuaternion::from_euler_angles(0.1, -0.2, 1.4),
    );
    let target2base = Isometry3::from_parts(
        Translation3::new(0.5, 0.1, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
    );
    let mut rng = SplitMix(seed);
    let mut data = Data::new(model);
    let (mut robot, mut camera) = (Vec::new(), Vec::new());
    while robot.len() < 15 {
        let q: Vec<f64> = rest.iter().map(|r| r + 0.5 * rng.symmetric()).collect();
        forward_kinematics(model, &mut data, &q)?;
        let g2b = frame_placement(model, &data, model.tip_frame).to_isometry();
        let t2c = (g2b * truth).inverse() * target2base;
        let noisy = |iso: Isometry3<f64>, rng: &mut SplitMix| {
            let dr = Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric())
                * 0.05f64.to_radians();
            let dt = Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()) * 5e-4;
            Isometry3::from_parts(
                Translation3::from(iso.translation.vector + dt),
                UnitQuaternion::from_scaled_axis(dr) * iso.rotation,
            )
        };
        robot.push(noisy(g2b, &mut rng));
        camera.push(noisy(t2c, &mut rng));
    }
    let calib = calibrate_hand_eye(&robot, &camera, &HandEyeOptions::default())?;
    Ok((calib, truth))
}

/// SplitMix64, for reproducible synthetic data.
struct SplitMix(u64);

impl SplitMix {
    /// Uniform in `[−1, 1)`.
    fn symmetric(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        2.0 * ((z ^ (z >> 31)) as f64 / u64::MAX as f64) - 1.0
    }
}

fn plots(
    n: usize,
    samples: &armkit::trajectory::SampledTrajectory,
    track: &armkit_sim::scenarios::TrackReport,
    wipe: &armkit_sim::scenarios::HybridWipeReport,
    guide: &armkit_sim::scenarios::HandguideReport,
) -> Vec<Plot> {
    let rows = |flat: &[f64]| flat.chunks(n).map(<[f64]>::to_vec).collect::<Vec<_>>();
    let t_track: Vec<f64> = track.trace.iter().map(|s| s.t).collect();
    let err_mm: Vec<f64> = track.trace.iter().map(|s| s.tool_error * 1e3).collect();
    let t_wipe: Vec<f64> = wipe.trace.iter().map(|s| s.t).collect();
    let force: Vec<f64> = wipe.trace.iter().map(|s| s.normal_force).collect();
    let target: Vec<f64> = wipe
        .trace
        .iter()
        .map(|s| if s.in_contact { 10.0 } else { 0.0 })
        .collect();
    let t_guide: Vec<f64> = guide.trace.iter().map(|s| s.t).collect();
    let x: Vec<f64> = guide
        .trace
        .iter()
        .map(|s| s.displacement[0] * 1e3)
        .collect();
    let x_ideal: Vec<f64> = guide.trace.iter().map(|s| s.ideal[0] * 1e3).collect();
    let y: Vec<f64> = guide
        .trace
        .iter()
        .map(|s| s.displacement[1] * 1e3)
        .collect();
    let y_ideal: Vec<f64> = guide.trace.iter().map(|s| s.ideal[1] * 1e3).collect();
    vec![
        Plot::joints(
            "positions.png",
            "Joint positions (timed path)",
            "q [rad]",
            "q",
            &samples.times,
            &rows(&samples.position),
        ),
        Plot::joints(
            "velocities.png",
            "Joint velocities (timed path)",
            "dq/dt [rad/s]",
            "v",
            &samples.times,
            &rows(&samples.velocity),
        ),
        Plot::new(
            "tracking.png",
            "Tool tracking error in the simulator",
            "t [s]",
            "error [mm]",
        )
        .line("computed torque", &t_track, &err_mm),
        Plot::new(
            "force.png",
            "Contact force during the wipe",
            "t [s]",
            "force [N]",
        )
        .line("measured normal force", &t_wipe, &force)
        .dashed("target", &t_wipe, &target),
        Plot::new(
            "admittance.png",
            "Hand-guiding: admittance response vs ideal",
            "t [s]",
            "displacement [mm]",
        )
        .line("x", &t_guide, &x)
        .dashed("x ideal", &t_guide, &x_ideal)
        .line("y", &t_guide, &y)
        .dashed("y ideal", &t_guide, &y_ideal),
    ]
}
