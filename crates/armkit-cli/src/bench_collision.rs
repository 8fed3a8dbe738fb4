//! `armkit bench collision`: robot–scene plus self collision checks per configuration, with the
//! sphere checker and with the general (parry) checker, on one MotionBenchMaker scene.

use std::hint::black_box;
use std::path::PathBuf;

use anyhow::Context;
use armkit_collision::Scene;
use armkit_planning::{ArmGeometry, GeometryChecker, SphereChecker, StateValidityChecker};
use serde_json::{json, Value};

use crate::robot::RobotArgs;
use armkit_bench::random_inputs;
use armkit_bench::stats::{median_ns, BATCH, BATCHES};

/// Arguments of `armkit bench collision`.
#[derive(clap::Args)]
pub struct BenchCollisionArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// SRDF whose `disable_collisions` pairs are not checked.
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// MotionBenchMaker problems file; the scene of the first problem of `--scene` is used.
    #[arg(long)]
    problems: PathBuf,
    /// Scene name in the problems file.
    #[arg(long, default_value = "table_pick")]
    scene: String,
    /// Print JSON (the default output is a table).
    #[arg(long)]
    json: bool,
}

/// Runs `armkit bench collision`.
pub fn run(args: &BenchCollisionArgs) -> anyhow::Result<Value> {
    let model = args.robot.load_with_collision_meshes()?;
    let srdf = args
        .srdf
        .as_ref()
        .map(|p| std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display())))
        .transpose()?;
    let text = std::fs::read_to_string(&args.problems)
        .with_context(|| format!("cannot read {}", args.problems.display()))?;
    let file: Value = serde_json::from_str(&text).context("problems file is not JSON")?;
    let problem = file["problems"][&args.scene]
        .get(0)
        .with_context(|| format!("no problem in scene '{}'", args.scene))?;
    let dir = args.problems.parent().unwrap_or(std::path::Path::new("."));
    let scene = Scene::from_mbm_value(problem, dir)?;
    let arm = ArmGeometry::from_model(&model, srdf.as_deref())?;
    let qs = random_inputs(&model, 1000, 0.0, 7);
    let mut spheres = SphereChecker::new(&model, &arm, &scene)?;
    let mut general = GeometryChecker::new(&model, &arm, &scene);
    let colliding = qs.iter().filter(|q| !spheres.is_valid(q)).count();
    // Edge checks test batches of collision-free configurations: time a batch width of free
    // ones at once.
    let dim = model.nv();
    let lanes = spheres.batch_size();
    let free: Vec<f64> = qs
        .iter()
        .filter(|q| spheres.is_valid(q))
        .flatten()
        .copied()
        .collect();
    let batches: Vec<&[f64]> = free
        .chunks_exact(dim * lanes)
        .filter(|b| spheres.clone().all_valid(b, dim))
        .collect();
    anyhow::ensure!(
        !batches.is_empty(),
        "too few free configurations in '{}'",
        args.scene
    );
    let timings = json!({
        "scene": args.scene,
        "scene_objects": scene.objects().len(),
        "colliding_fraction": colliding as f64 / qs.len() as f64,
        "sphere_check_ns": median_ns(BATCH, BATCHES, |i| {
            black_box(spheres.is_valid(&qs[i]));
        }),
        "batch_width": lanes,
        "sphere_batch_ns_per_configuration": median_ns(BATCH, BATCHES, |i| {
            black_box(spheres.all_valid(batches[i % batches.len()], dim));
        }) / lanes as f64,
        "geometry_check_ns": median_ns(BATCH, BATCHES, |i| {
            black_box(general.is_valid(&qs[i]));
        }),
    });
    if args.json {
        return Ok(timings);
    }
    println!(
        "{} in {}: median ns per configuration (FK + robot–scene + self):",
        model.name, args.scene
    );
    for key in [
        "sphere_check_ns",
        "sphere_batch_ns_per_configuration",
        "geometry_check_ns",
    ] {
        println!(
            "  {key:<20} {:>10.1}",
            timings[key].as_f64().unwrap_or(f64::NAN)
        );
    }
    Ok(Value::Null)
}
