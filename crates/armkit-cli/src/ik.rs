//! `armkit ik`: inverse kinematics from the command line, and `armkit bench ik`.
//!
//! Output: `{"solver": "ur" | "spherical_wrist" | "numeric", "status": "ok" | "unreachable" |
//! "outside_limits" | "not_converged", "solutions": [[q…], …], "singular": [bool…]}` with joint
//! values in radians (metres for prismatic joints). With `--seed` the solutions are moved to
//! their 2π-equivalents nearest the seed and sorted nearest first; with `--all` every
//! 2π-equivalent inside the joint limits is listed. An unreachable pose gives `"solutions": []`
//! and, for the analytic solvers, `"least_squares"`: the closest configuration, which is not a
//! solution.

use std::time::Instant;

use anyhow::{anyhow, bail, Context};
use armkit::ik::{IkQuery, IkSolver, IkStatus, NumericReport, NumericStatus, Solutions};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::spatial::{so3, Se3};
use armkit::{Data, Model};
use nalgebra::{Matrix4, Vector3};
use serde_json::{json, Value};

use crate::input::{matrix16, numbers_n, pose7, UsageError};
use crate::NotDone;

/// Arguments of `armkit ik`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct IkArgs {
    /// Target pose "x,y,z,qw,qx,qy,qz" [m, unit quaternion w first], in the base frame.
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["matrix", "cases"])]
    pub pose: Option<String>,
    /// Target pose as 16 numbers of a 4×4 homogeneous matrix, row-major \[m\].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "cases")]
    pub matrix: Option<String>,
    /// A JSON file with a list of targets: [{"pose": [7 numbers]} or {"matrix": [[4×4]]}, …];
    /// a case may carry its own "seed".
    #[arg(long)]
    pub cases: Option<std::path::PathBuf>,
    /// Frame to place (default: the model's tip frame).
    #[arg(long)]
    pub frame: Option<String>,
    /// Seed configuration "q1,q2,…" \[rad\]: nearest solution first; also the value kept for a
    /// joint left free by a singularity, and the start of the numeric solver.
    #[arg(long, allow_hyphen_values = true)]
    pub seed: Option<String>,
    /// List every 2π-equivalent of every solution inside the joint limits.
    #[arg(long)]
    pub all: bool,
}

/// A pose from "x,y,z,qw,qx,qy,qz".
pub fn pose_from_numbers(v: &[f64]) -> anyhow::Result<Se3> {
    if v.len() != 7 {
        bail!(
            "a pose has 7 numbers (x, y, z, qw, qx, qy, qz), got {}",
            v.len()
        );
    }
    let q = so3::quaternion_from_wxyz([v[3], v[4], v[5], v[6]])?;
    if v[..3].iter().any(|x| !x.is_finite()) {
        bail!("pose position is not finite");
    }
    Ok(Se3::new(
        q.to_rotation_matrix().into_inner(),
        Vector3::new(v[0], v[1], v[2]),
    ))
}

/// A pose from 16 row-major numbers.
pub fn pose_from_matrix(v: &[f64]) -> anyhow::Result<Se3> {
    if v.len() != 16 {
        bail!("a matrix has 16 numbers (row-major 4×4), got {}", v.len());
    }
    let m = Matrix4::from_row_slice(v);
    Ok(Se3::try_from_matrix(&m, 1e-6)?)
}

fn parse_seed(model: &Model, text: Option<&str>) -> Result<Option<Vec<f64>>, UsageError> {
    text.map(|t| numbers_n("seed", t, model.nv())).transpose()
}

fn frame_of(model: &Model, name: Option<&str>) -> anyhow::Result<usize> {
    match name {
        Some(n) => Ok(model.frame_id(n)?),
        None => Ok(model.tip_frame),
    }
}

/// Solves one target with an already built solver and returns its JSON answer.
fn solve(
    solver: &mut IkSolver,
    model: &Model,
    target: &Se3,
    seed: Option<&[f64]>,
    all: bool,
) -> anyhow::Result<Value> {
    let query = IkQuery {
        seed,
        all_equivalents: all,
        numeric_starts: 1,
    };
    let status = solver.solve(model, target, &query)?;
    let mut v = json!({
        "solver": solver.name(),
        "status": status.name(),
        "solutions": status.solutions(),
    });
    match &status {
        IkStatus::Solved {
            singular, numeric, ..
        } => {
            v["singular"] = json!(singular);
            if let Some(report) = numeric {
                v["numeric"] = numeric_json(report);
            }
        }
        IkStatus::Unreachable {
            least_squares,
            residual,
        } => {
            v["singular"] = json!([]);
            v["least_squares"] = json!(least_squares);
            v["residual"] = json!(residual);
        }
        IkStatus::OutsideLimits { count } => {
            v["singular"] = json!([]);
            v["outside_limits"] = json!(count);
        }
        IkStatus::NotConverged {
            least_squares,
            report,
        } => {
            v["singular"] = json!([]);
            v["least_squares"] = json!(least_squares);
            v["numeric"] = numeric_json(report);
        }
        _ => bail!("unknown IK status"),
    }
    Ok(v)
}

fn numeric_json(report: &NumericReport) -> Value {
    json!({
        "status": format!("{:?}", report.status),
        "iterations": report.iterations,
        "restarts": report.restarts,
        "position_error": report.position_error,
        "rotation_error": report.rotation_error,
    })
}

fn case_target(case: &Value) -> anyhow::Result<Se3> {
    let flat = |v: &Value| -> anyhow::Result<Vec<f64>> {
        let mut out = Vec::new();
        let rows = v.as_array().ok_or_else(|| anyhow!("expected an array"))?;
        for r in rows {
            match r {
                Value::Array(cols) => {
                    for c in cols {
                        out.push(c.as_f64().ok_or_else(|| anyhow!("not a number: {c}"))?);
                    }
                }
                _ => out.push(r.as_f64().ok_or_else(|| anyhow!("not a number: {r}"))?),
            }
        }
        Ok(out)
    };
    if let Some(p) = case.get("pose") {
        pose_from_numbers(&flat(p)?)
    } else if let Some(m) = case.get("matrix") {
        pose_from_matrix(&flat(m)?)
    } else {
        bail!("a case needs \"pose\" [x, y, z, qw, qx, qy, qz] or \"matrix\" [[4×4]]")
    }
}

fn seed_of(model: &Model, case: &Value) -> anyhow::Result<Option<Vec<f64>>> {
    match case.get("seed") {
        None | Some(Value::Null) => Ok(None),
        Some(v) => {
            let q: Vec<f64> = v
                .as_array()
                .ok_or_else(|| anyhow!("\"seed\" must be an array"))?
                .iter()
                .map(|x| x.as_f64().ok_or_else(|| anyhow!("seed: not a number: {x}")))
                .collect::<anyhow::Result<_>>()?;
            model.check_q(&q).context("seed")?;
            Ok(Some(q))
        }
    }
}

/// Runs `armkit ik` and returns the JSON to print.
pub fn run(model: &Model, args: &IkArgs) -> anyhow::Result<Value> {
    let frame = frame_of(model, args.frame.as_deref())?;
    let seed = parse_seed(model, args.seed.as_deref())?;
    let mut solver = IkSolver::new(model, frame)?;
    if let Some(path) = &args.cases {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let cases: Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", path.display()))?;
        let list = cases
            .as_array()
            .ok_or_else(|| anyhow!("{} must hold a JSON list of cases", path.display()))?;
        let mut results = Vec::with_capacity(list.len());
        for (i, case) in list.iter().enumerate() {
            let target = case_target(case).with_context(|| format!("case {i}"))?;
            let case_seed = seed_of(model, case)
                .with_context(|| format!("case {i}"))?
                .or_else(|| seed.clone());
            results.push(solve(
                &mut solver,
                model,
                &target,
                case_seed.as_deref(),
                args.all,
            )?);
        }
        let unsolved = results.iter().filter(|r| r["status"] != "ok").count();
        if unsolved > 0 {
            return Err(NotDone {
                reason: format!("{unsolved} of {} targets not solved", results.len()),
                value: Value::Array(results),
            }
            .into());
        }
        return Ok(Value::Array(results));
    }
    let target = match (&args.pose, &args.matrix) {
        (Some(p), None) => pose7("pose", p)?,
        (None, Some(m)) => matrix16("matrix", m)?,
        _ => {
            return Err(UsageError("give exactly one of --pose, --matrix or --cases".into()).into())
        }
    };
    let value = solve(&mut solver, model, &target, seed.as_deref(), args.all)?;
    if value["status"] != "ok" {
        let reason = format!(
            "no IK solution: {}",
            value["status"].as_str().unwrap_or("?")
        );
        return Err(NotDone { value, reason }.into());
    }
    Ok(value)
}

/// `armkit bench ik`: times the model's solver in-process on targets from random
/// configurations inside the limits, and returns the median ns per call over batches.
pub fn bench(model: &Model) -> anyhow::Result<Value> {
    let frame = model.tip_frame;
    let mut solver = IkSolver::new(model, frame)?;
    let numeric = matches!(solver, IkSolver::Numeric(_));
    let (n, batches) = if numeric { (200, 11) } else { (1000, 31) };
    let mut data = Data::new(model);
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut targets = Vec::with_capacity(n);
    for _ in 0..n {
        let q: Vec<f64> = model
            .joints
            .iter()
            .map(|j| {
                let lo = j.limits.lower.max(-std::f64::consts::PI);
                let hi = j.limits.upper.min(std::f64::consts::PI);
                lo + uniform() * (hi - lo)
            })
            .collect();
        forward_kinematics(model, &mut data, &q)?;
        targets.push(frame_placement(model, &data, frame));
    }
    let mut out = Solutions::new();
    let mut q = vec![0.0; model.nv()];
    let mut per_call = Vec::with_capacity(batches);
    let mut found = 0usize;
    for _ in 0..batches {
        let start = Instant::now();
        for t in &targets {
            match &mut solver {
                IkSolver::Ur(s) => {
                    if s.solve(model, t, None, &mut out).is_ok() {
                        found += out.len();
                    }
                }
                IkSolver::SphericalWrist(s) => {
                    if s.solve(model, t, None, &mut out).is_ok() {
                        found += out.len();
                    }
                }
                IkSolver::Numeric(ik) => {
                    if ik.solve(model, t, None, &mut q)?.status == NumericStatus::Converged {
                        found += 1;
                    }
                }
                _ => bail!("unsupported solver"),
            }
        }
        per_call.push(start.elapsed().as_nanos() as f64 / n as f64);
    }
    per_call.sort_by(f64::total_cmp);
    Ok(json!({
        "robot": model.name,
        "solver": solver.name(),
        "median_ns": per_call[per_call.len() / 2],
        "min_ns": per_call[0],
        "calls_per_batch": n,
        "batches": batches,
        "solutions_per_call": found as f64 / (n * batches) as f64,
    }))
}
