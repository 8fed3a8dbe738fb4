//! `armkit fk` and `armkit jacobian`.

use std::path::PathBuf;

use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::{Data, Model};
use serde_json::{json, Value};

use crate::input::{case_string, case_vector, cases, numbers_n, UsageError};
use crate::output::{pose, rows};
use crate::robot::{frame, RobotArgs};

/// Arguments of `armkit fk`.
#[derive(clap::Args)]
pub struct FkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint positions [rad or m], comma-separated.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "cases")]
    q: Option<String>,
    /// Frame to report (default: the tool or tip frame).
    #[arg(long)]
    frame: Option<String>,
    /// JSON array of cases `[{"q": [...], "frame"?: "..."}]`, answered in one process.
    #[arg(long, conflicts_with = "q")]
    cases: Option<PathBuf>,
}

/// Arguments of `armkit jacobian`.
#[derive(clap::Args)]
pub struct JacobianArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint positions [rad or m], comma-separated.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "cases")]
    q: Option<String>,
    /// Frame (default: the tool or tip frame).
    #[arg(long)]
    frame: Option<String>,
    /// world | local | local_world_aligned.
    #[arg(long, default_value = "local_world_aligned", value_parser = parse_reference)]
    reference: ReferenceFrame,
    /// JSON array of cases `[{"q": [...], "frame"?, "reference"?}]`.
    #[arg(long, conflicts_with = "q")]
    cases: Option<PathBuf>,
}

fn parse_reference(s: &str) -> Result<ReferenceFrame, String> {
    s.parse()
}

fn fk_one(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame_name: Option<&str>,
) -> anyhow::Result<Value> {
    let f = frame(model, frame_name)?;
    forward_kinematics(model, data, q)?;
    let mut out = pose(&frame_placement(model, data, f));
    out["frame"] = json!(model.frames[f].name);
    Ok(out)
}

fn jacobian_one(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame_name: Option<&str>,
    reference: ReferenceFrame,
) -> anyhow::Result<Value> {
    let f = frame(model, frame_name)?;
    let j = frame_jacobian(model, data, q, f, reference)?;
    Ok(json!({
        "frame": model.frames[f].name,
        "reference": reference.name(),
        "jacobian": rows(j),
    }))
}

fn q_arg(model: &Model, q: &Option<String>) -> Result<Vec<f64>, UsageError> {
    numbers_n("q", q.as_deref().unwrap_or_default(), model.nv())
}

/// Runs `armkit fk`.
pub fn fk(args: &FkArgs) -> anyhow::Result<Value> {
    let model = args.robot.load()?;
    let mut data = Data::new(&model);
    match &args.cases {
        None => fk_one(
            &model,
            &mut data,
            &q_arg(&model, &args.q)?,
            args.frame.as_deref(),
        ),
        Some(path) => per_case(path, |case| {
            let q = case_vector(case, "q")?.ok_or_else(|| anyhow::anyhow!("case without \"q\""))?;
            let f = case_string(case, "frame")?.or_else(|| args.frame.clone());
            fk_one(&model, &mut data, &q, f.as_deref())
        }),
    }
}

/// Runs `armkit jacobian`.
pub fn jacobian(args: &JacobianArgs) -> anyhow::Result<Value> {
    let model = args.robot.load()?;
    let mut data = Data::new(&model);
    match &args.cases {
        None => jacobian_one(
            &model,
            &mut data,
            &q_arg(&model, &args.q)?,
            args.frame.as_deref(),
            args.reference,
        ),
        Some(path) => per_case(path, |case| {
            let q = case_vector(case, "q")?.ok_or_else(|| anyhow::anyhow!("case without \"q\""))?;
            let f = case_string(case, "frame")?.or_else(|| args.frame.clone());
            let reference = match case_string(case, "reference")? {
                Some(r) => r.parse().map_err(anyhow::Error::msg)?,
                None => args.reference,
            };
            jacobian_one(&model, &mut data, &q, f.as_deref(), reference)
        }),
    }
}

/// Answers every case of a file; a failing case yields `{"error": "..."}` in its place so one bad
/// case does not lose the others.
pub fn per_case(
    path: &std::path::Path,
    mut f: impl FnMut(&Value) -> anyhow::Result<Value>,
) -> anyhow::Result<Value> {
    let items = cases(path)?;
    let mut failed = 0;
    let answers: Vec<Value> = items
        .iter()
        .map(|case| {
            f(case).unwrap_or_else(|e| {
                failed += 1;
                json!({"error": format!("{e:#}")})
            })
        })
        .collect();
    if failed > 0 {
        return Err(crate::NotDone {
            value: Value::from(answers),
            reason: format!("{failed} of {} cases failed", items.len()),
        }
        .into());
    }
    Ok(Value::from(answers))
}
