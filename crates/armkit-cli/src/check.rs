//! `armkit check`: one robot configuration against a scene (robot–scene and self collision).

use std::path::PathBuf;

use anyhow::Context;
use armkit::kinematics::forward_kinematics;
use armkit::Data;
use armkit_collision::robot::check_report;
use armkit_collision::Scene;
use armkit_planning::ArmGeometry;
use nalgebra::Isometry3;
use serde_json::{json, Value};

use crate::input::numbers_n;
use crate::robot::RobotArgs;

/// Arguments of `armkit check`.
#[derive(clap::Args)]
pub struct CheckArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// SRDF whose `disable_collisions` pairs are not checked.
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// Scene in the MotionBenchMaker JSON format (boxes, cylinders, spheres, meshes).
    #[arg(long)]
    scene: PathBuf,
    /// Joint positions [rad or m].
    #[arg(long, allow_hyphen_values = true)]
    q: String,
}

/// Runs `armkit check`.
pub fn run(args: &CheckArgs) -> anyhow::Result<Value> {
    let model = args.robot.load_with_collision_meshes()?;
    let q = numbers_n("q", &args.q, model.nv())?;
    let srdf = args
        .srdf
        .as_ref()
        .map(|p| std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display())))
        .transpose()?;
    let text = std::fs::read_to_string(&args.scene)
        .with_context(|| format!("cannot read scene {}", args.scene.display()))?;
    let dir = args.scene.parent().unwrap_or(std::path::Path::new("."));
    let scene = Scene::from_mbm_json(&text, dir)?;
    let arm = ArmGeometry::from_model(&model, srdf.as_deref())?;
    let mut data = Data::new(&model);
    let placements = forward_kinematics(&model, &mut data, &q)?;
    let poses: Vec<Isometry3<f64>> = arm
        .link_joints()
        .iter()
        .map(|j| j.map_or(Isometry3::identity(), |j| placements[j].to_isometry()))
        .collect();
    let report = check_report(arm.geometry(), &scene, &poses)?;
    Ok(json!({
        "collision": report.collision,
        "min_distance": report.min_distance,
        "pairs": report.pairs,
    }))
}
