//! `armkit bench`: in-process timing of the hot paths, median nanoseconds per call.
//!
//! Each function runs on batches of 1000 precomputed random inputs (fixed seed); the figure is
//! the median over 101 batches of the mean time per call in a batch, as the pinocchio benchmark
//! in `shared/bench/pinocchio` measures.

use std::hint::black_box;

use armkit::dynamics::{
    aba, aba_derivatives, crba, gravity, jacobian_center_of_mass, mass_matrix_inverse, rnea,
    rnea_derivatives,
};
use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::{Data, Model};
use serde_json::{json, Map, Value};

use armkit_bench::random_inputs;
use armkit_bench::stats::{median_ns, BATCH, BATCHES};

use crate::robot::RobotArgs;

/// What to time.
#[derive(clap::Subcommand)]
pub enum Suite {
    /// Forward kinematics (all joints + tool frame) and the tool-frame Jacobian.
    Kinematics(RobotBench),
    /// RNEA, CRBA, ABA and generalised gravity.
    Dynamics(RobotBench),
    /// Inverse kinematics (the solver `armkit ik` picks for the robot).
    Ik(RobotBench),
    /// Admittance and hybrid controller steps and the simulator's real-time factor.
    Control(RobotBench),
    /// Collision checks per configuration (sphere and general checkers) in a MotionBenchMaker scene.
    Collision(crate::bench_collision::BenchCollisionArgs),
    /// A planner on every valid problem of a MotionBenchMaker file.
    Plan(crate::plan::BenchPlanArgs),
}

/// Arguments of `armkit bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    suite: Suite,
}

/// The robot and output format of a timing suite.
#[derive(clap::Args)]
pub struct RobotBench {
    #[command(flatten)]
    robot: RobotArgs,
    /// Print JSON (the default output is a table).
    #[arg(long)]
    json: bool,
}

fn kinematics(model: &Model) -> Map<String, Value> {
    let mut data = Data::new(model);
    let qs = random_inputs(model, BATCH, 0.0, 1);
    let tip = model.tip_frame;
    let mut out = Map::new();
    out.insert(
        "forward_kinematics".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            forward_kinematics(model, &mut data, &qs[i]).unwrap();
            black_box(frame_placement(model, &data, tip));
        })),
    );
    out.insert(
        "frame_jacobian".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(
                frame_jacobian(
                    model,
                    &mut data,
                    &qs[i],
                    tip,
                    ReferenceFrame::LocalWorldAligned,
                )
                .unwrap(),
            );
        })),
    );
    out
}

fn dynamics(model: &Model) -> Map<String, Value> {
    let mut data = Data::new(model);
    let qs = random_inputs(model, BATCH, 0.0, 1);
    let vs = random_inputs(model, BATCH, 1.0, 2);
    let als = random_inputs(model, BATCH, 1.0, 3);
    let mut out = Map::new();
    out.insert(
        "rnea".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(rnea(model, &mut data, &qs[i], &vs[i], &als[i]).unwrap());
        })),
    );
    out.insert(
        "crba".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(crba(model, &mut data, &qs[i]).unwrap());
        })),
    );
    out.insert(
        "aba".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(aba(model, &mut data, &qs[i], &vs[i], &als[i]).unwrap());
        })),
    );
    out.insert(
        "gravity".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(gravity(model, &mut data, &qs[i]).unwrap());
        })),
    );
    out.insert(
        "rnea_derivatives".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(rnea_derivatives(model, &mut data, &qs[i], &vs[i], &als[i]).unwrap());
        })),
    );
    out.insert(
        "aba_derivatives".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(aba_derivatives(model, &mut data, &qs[i], &vs[i], &als[i]).unwrap());
        })),
    );
    out.insert(
        "minverse".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(mass_matrix_inverse(model, &mut data, &qs[i]).unwrap());
        })),
    );
    out.insert(
        "com_jacobian".into(),
        json!(median_ns(BATCH, BATCHES, |i| {
            black_box(jacobian_center_of_mass(model, &mut data, &qs[i]).unwrap());
        })),
    );
    out
}

/// Runs `armkit bench`.
pub fn run(args: &BenchArgs) -> anyhow::Result<Value> {
    let robot_bench = match &args.suite {
        Suite::Plan(plan) => return crate::plan::bench_plan(plan),
        Suite::Collision(c) => return crate::bench_collision::run(c),
        Suite::Kinematics(r) | Suite::Dynamics(r) | Suite::Ik(r) | Suite::Control(r) => r,
    };
    let model = robot_bench.robot.load()?;
    let as_map = |value: Value, key: &str| match value {
        Value::Object(map) => map,
        other => Map::from_iter([(key.to_string(), other)]),
    };
    let timings = match &args.suite {
        Suite::Kinematics(_) => kinematics(&model),
        Suite::Dynamics(_) => {
            if !model.has_inertias {
                anyhow::bail!(
                    "robot '{}' has no inertial data to time dynamics on",
                    model.name
                );
            }
            dynamics(&model)
        }
        Suite::Control(_) => as_map(armkit_sim::bench(), "control"),
        _ => as_map(crate::ik::bench(&model)?, "ik"),
    };
    if robot_bench.json {
        return Ok(Value::Object(timings));
    }
    println!("{} ({} DOF), median ns per call:", model.name, model.nv());
    for (name, ns) in &timings {
        println!("  {name:<20} {:>10.1}", ns.as_f64().unwrap_or(f64::NAN));
    }
    Ok(Value::Null)
}
