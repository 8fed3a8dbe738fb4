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
use armkit::ik::{IkError, IkSolver, NumericStatus, Solutions};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::spatial::{so3, Se3};
use armkit::{Data, Model};
use nalgebra::{Matrix4, Vector3};
use serde_json::{json, Value};

/// Arguments of `armkit ik`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct IkArgs {
    /// Target pose "x,y,z,qw,qx,qy,qz" [m, unit quaternion w first], in the base frame.
    #[arg(long, conflicts_with_all = ["matrix", "cases"])]
    pub pose: Option<String>,
    /// Target pose as 16 numbers of a 4×4 homogeneous matrix, row-major \[m\].
    #[arg(long, conflicts_with = "cases")]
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
    #[arg(long)]
    pub seed: Option<String>,
    /// List every 2π-equivalent of every solution inside the joint limits.
    #[arg(long)]
    pub all: bool,
}

fn numbers(text: &str) -> anyhow::Result<Vec<f64>> {
    text.split([',', ' ', ';'])
        .filter(|s| !s.trim().is_empty())
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .with_context(|| format!("'{s}' is not a number"))
        })
        .collect()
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

fn parse_seed(model: &Model, text: Option<&str>) -> anyhow::Result<Option<Vec<f64>>> {
    let Some(text) = text else { return Ok(None) };
    let q = numbers(text)?;
    model.check_q(&q).context("--seed")?;
    Ok(Some(q))
}

fn frame_of(model: &Model, name: Option<&str>) -> anyhow::Result<usize> {
    match name {
        Some(n) => Ok(model.frame_id(n)?),
        None => Ok(model.tip_frame),
    }
}

/// Solves one target with an already built solver.
fn solve(
    solver: &mut IkSolver,
    model: &Model,
    target: &Se3,
    seed: Option<&[f64]>,
    all: bool,
) -> anyhow::Result<Value> {
    let name = solver.name();
    match solver {
        IkSolver::Ur(_) | IkSolver::SphericalWrist(_) => {
            let seed6: Option<[f64; 6]> = seed.map(|s| {
                let mut a = [0.0; 6];
                a.copy_from_slice(s);
                a
            });
            let mut out = Solutions::new();
            let (result, bounds) = match solver {
                IkSolver::Ur(s) => (
                    s.solve(model, target, seed6.as_ref(), &mut out),
                    *s.bounds(),
                ),
                IkSolver::SphericalWrist(s) => (
                    s.solve(model, target, seed6.as_ref(), &mut out),
                    *s.bounds(),
                ),
                _ => unreachable!("matched above"),
            };
            match result {
                Ok(()) => {}
                Err(IkError::Unreachable { nearest, residual }) => {
                    return Ok(json!({
                        "solver": name, "status": "unreachable", "solutions": [], "singular": [],
                        "least_squares": nearest, "residual": residual,
                    }))
                }
                Err(IkError::OutsideLimits { count }) => {
                    return Ok(json!({
                        "solver": name, "status": "outside_limits", "solutions": [],
                        "singular": [], "outside_limits": count,
                    }))
                }
                Err(e) => return Err(e.into()),
            }
            if let Some(s) = &seed6 {
                out.sort_nearest(s, &bounds, None);
            }
            let mut rows: Vec<([f64; 6], bool)> = Vec::new();
            for (q, flags) in out.iter() {
                if all {
                    rows.extend(bounds.equivalents(q).map(|e| (e, flags.any())));
                } else {
                    rows.push((*q, flags.any()));
                }
            }
            if let (true, Some(s)) = (all, &seed6) {
                rows.sort_by(|a, b| {
                    armkit::ik::weighted_distance(&a.0, s, None)
                        .total_cmp(&armkit::ik::weighted_distance(&b.0, s, None))
                });
            }
            Ok(json!({
                "solver": name,
                "status": "ok",
                "solutions": rows.iter().map(|r| r.0.to_vec()).collect::<Vec<_>>(),
                "singular": rows.iter().map(|r| r.1).collect::<Vec<_>>(),
            }))
        }
        IkSolver::Numeric(ik) => {
            let mut q = vec![0.0; model.nv()];
            let report = ik.solve(model, target, seed, &mut q)?;
            let converged = report.status == NumericStatus::Converged;
            let status = match report.status {
                NumericStatus::Converged => "ok",
                _ => "not_converged",
            };
            let mut v = json!({
                "solver": name,
                "status": status,
                "solutions": if converged { vec![q.clone()] } else { vec![] },
                "singular": if converged { vec![false] } else { vec![] },
                "numeric": {
                    "status": format!("{:?}", report.status),
                    "iterations": report.iterations,
                    "restarts": report.restarts,
                    "position_error": report.position_error,
                    "rotation_error": report.rotation_error,
                },
            });
            if !converged {
                v["least_squares"] = json!(q);
            }
            Ok(v)
        }
        _ => bail!("unsupported solver"),
    }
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
        return Ok(Value::Array(results));
    }
    let target = match (&args.pose, &args.matrix) {
        (Some(p), None) => pose_from_numbers(&numbers(p)?)?,
        (None, Some(m)) => pose_from_matrix(&numbers(m)?)?,
        _ => bail!("give exactly one of --pose, --matrix or --cases"),
    };
    solve(&mut solver, model, &target, seed.as_deref(), args.all)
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
