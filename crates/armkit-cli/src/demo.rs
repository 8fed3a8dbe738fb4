//! `armkit demo`: the whole job on the built-in default robot.

use armkit::dynamics::{gravity, rnea};
use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::model::presets;
use armkit::Data;
use serde_json::{json, Value};

/// Arguments of `armkit demo`.
#[derive(clap::Args)]
pub struct DemoArgs {
    /// Robot preset to run on.
    #[arg(long, default_value = "ur5e")]
    robot: String,
    /// Print the stage results as JSON only.
    #[arg(long)]
    json: bool,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
}

/// Runs `armkit demo`.
pub fn run(args: &DemoArgs) -> anyhow::Result<Value> {
    let model = presets::preset(&args.robot)?;
    let mut data = Data::new(&model);
    let q = [0.0, -1.2, 1.4, -0.3, 1.2, 0.0];
    let q = &q[..model.nv().min(6)];
    anyhow::ensure!(q.len() == model.nv(), "the demo drives 6-DOF presets");
    forward_kinematics(&model, &mut data, q)?;
    let tool = frame_placement(&model, &data, model.tip_frame);
    let j = frame_jacobian(
        &model,
        &mut data,
        q,
        model.tip_frame,
        ReferenceFrame::LocalWorldAligned,
    )?;
    let manipulability = (j * j.transpose()).determinant().max(0.0).sqrt();
    let mut stages = vec![json!({
        "stage": "kinematics",
        "robot": model.name,
        "q": q,
        "tool_position": [tool.translation.x, tool.translation.y, tool.translation.z],
        "manipulability": manipulability,
    })];
    if model.has_inertias {
        let g = gravity(&model, &mut data, q)?.as_slice().to_vec();
        let tau = rnea(&model, &mut data, q, &[0.5; 6], &[1.0; 6])?
            .as_slice()
            .to_vec();
        stages.push(json!({"stage": "dynamics", "gravity": g, "rnea": tau}));
    }
    let result = json!({"robot": model.name, "stages": stages});
    if args.json {
        return Ok(result);
    }
    if !args.quiet {
        println!("armkit demo on {} ({} DOF)", model.name, model.nv());
        for stage in &stages {
            println!("  {}", stage);
        }
    }
    Ok(Value::Null)
}
