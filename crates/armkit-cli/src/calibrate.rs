//! `armkit calibrate hand-eye`: hand-eye calibration from a pose file.
//!
//! Input, JSON: `{"gripper2base": [M, ...], "target2cam": [M, ...]}` with every `M` a row-major
//! 4×4 homogeneous matrix (nested `[[..4], ..4]` or flat 16 numbers), translations in metres.
//! Input, CSV (`.csv`): one pose pair per row, `x, y, z, qw, qx, qy, qz` of `gripper2base`
//! followed by the same seven of `target2cam` (metres, unit quaternion `[w, x, y, z]`); or,
//! with `--target2cam FILE`, two CSV files of seven columns each. A non-numeric first row is
//! a header and skipped.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use armkit::calibration::{
    calibrate_hand_eye, pose_from_matrix, pose_from_position_quaternion, HandEyeOptions, Method,
    PoseList, Setup,
};
use nalgebra::{Isometry3, Matrix4};
use serde_json::{json, Value};

/// Solver choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Axis alignment (SVD) + linear translation.
    Seed,
    /// Tsai–Lenz 1989.
    Tsai,
    /// Park–Martin 1994.
    Park,
    /// Daniilidis 1999 (dual quaternions).
    Daniilidis,
    /// Maximum-likelihood refinement (default).
    Refine,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Seed => Method::Seed,
            MethodArg::Tsai => Method::Tsai,
            MethodArg::Park => Method::Park,
            MethodArg::Daniilidis => Method::Daniilidis,
            MethodArg::Refine => Method::Refine,
        }
    }
}

/// Arguments of `armkit calibrate hand-eye`.
#[derive(Debug, Clone, clap::Args)]
pub struct HandEyeArgs {
    /// Pose file: JSON {"gripper2base": [4×4, ...], "target2cam": [4×4, ...]} or CSV.
    #[arg(long)]
    pub input: PathBuf,
    /// With a 7-column CSV `--input` of gripper2base poses: the CSV of target2cam poses.
    #[arg(long)]
    pub target2cam: Option<PathBuf>,
    /// Solver.
    #[arg(long, value_enum, default_value_t = MethodArg::Refine)]
    pub method: MethodArg,
    /// Reject outlier pose pairs (RANSAC + robust loss) and report them.
    #[arg(long)]
    pub robust: bool,
    /// Camera fixed in the world, target on the gripper (solves for cam2base).
    #[arg(long)]
    pub eye_to_hand: bool,
}

/// `(gripper2base, target2cam)` pose lists.
pub type PoseLists = (Vec<Isometry3<f64>>, Vec<Isometry3<f64>>);

fn matrix_from_json(v: &Value, list: PoseList, index: usize) -> Result<Isometry3<f64>> {
    let rows: Vec<f64> = match v.as_array() {
        Some(rows) if rows.len() == 4 && rows.iter().all(Value::is_array) => rows
            .iter()
            .map(|r| {
                r.as_array()
                    .filter(|r| r.len() == 4)
                    .context("a 4×4 matrix row must hold 4 numbers")
            })
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .flatten()
            .map(|x| x.as_f64().context("matrix entries must be numbers"))
            .collect::<Result<_>>()?,
        Some(flat) if flat.len() == 16 => flat
            .iter()
            .map(|x| x.as_f64().context("matrix entries must be numbers"))
            .collect::<Result<_>>()?,
        _ => bail!(
            "{list} pose {index}: expected a 4×4 matrix (nested rows or 16 numbers, row-major)"
        ),
    };
    let m = Matrix4::from_row_slice(&rows);
    Ok(pose_from_matrix(&m, list, index)?)
}

fn parse_json(text: &str) -> Result<PoseLists> {
    let doc: Value = serde_json::from_str(text).context("input is not valid JSON")?;
    let list = |key: &str, which: PoseList| -> Result<Vec<Isometry3<f64>>> {
        doc.get(key)
            .and_then(Value::as_array)
            .with_context(|| format!("missing array \"{key}\""))?
            .iter()
            .enumerate()
            .map(|(i, v)| matrix_from_json(v, which, i))
            .collect()
    };
    Ok((
        list("gripper2base", PoseList::GripperToBase)?,
        list("target2cam", PoseList::TargetToCamera)?,
    ))
}

/// Numeric rows of a CSV file (header skipped), each with exactly `cols` values.
fn csv_rows(text: &str, cols: usize, path: &Path) -> Result<Vec<Vec<f64>>> {
    let mut rows = vec![];
    for (line_no, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match parsed {
            Ok(v) if v.len() == cols => rows.push(v),
            Ok(v) => bail!(
                "{}:{}: expected {cols} columns, found {}",
                path.display(),
                line_no + 1,
                v.len()
            ),
            Err(_) if rows.is_empty() && line_no == 0 => continue,
            Err(e) => bail!("{}:{}: {e}", path.display(), line_no + 1),
        }
    }
    Ok(rows)
}

fn pose_from_row(r: &[f64], list: PoseList, index: usize) -> Result<Isometry3<f64>> {
    Ok(pose_from_position_quaternion(
        [r[0], r[1], r[2]],
        [r[3], r[4], r[5], r[6]],
        list,
        index,
    )?)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// Reads the two pose lists from the input file(s).
pub fn load_poses(args: &HandEyeArgs) -> Result<PoseLists> {
    let text = read(&args.input)?;
    let is_csv = args
        .input
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    match (&args.target2cam, is_csv) {
        (Some(cam_path), _) => {
            let g = csv_rows(&text, 7, &args.input)?;
            let c = csv_rows(&read(cam_path)?, 7, cam_path)?;
            let g = g
                .iter()
                .enumerate()
                .map(|(i, r)| pose_from_row(r, PoseList::GripperToBase, i))
                .collect::<Result<_>>()?;
            let c = c
                .iter()
                .enumerate()
                .map(|(i, r)| pose_from_row(r, PoseList::TargetToCamera, i))
                .collect::<Result<_>>()?;
            Ok((g, c))
        }
        (None, true) => {
            let rows = csv_rows(&text, 14, &args.input)?;
            let g = rows
                .iter()
                .enumerate()
                .map(|(i, r)| pose_from_row(&r[..7], PoseList::GripperToBase, i))
                .collect::<Result<_>>()?;
            let c = rows
                .iter()
                .enumerate()
                .map(|(i, r)| pose_from_row(&r[7..], PoseList::TargetToCamera, i))
                .collect::<Result<_>>()?;
            Ok((g, c))
        }
        (None, false) => parse_json(&text),
    }
}

fn matrix_rows(p: &Isometry3<f64>) -> Vec<Vec<f64>> {
    let m = p.to_homogeneous();
    (0..4)
        .map(|r| (0..4).map(|c| m[(r, c)]).collect())
        .collect()
}

/// Runs the calibration and returns the JSON document the CLI prints.
pub fn run(args: &HandEyeArgs) -> Result<Value> {
    let (gripper2base, target2cam) = load_poses(args)?;
    let options = HandEyeOptions {
        method: args.method.into(),
        setup: if args.eye_to_hand {
            Setup::EyeToHand
        } else {
            Setup::EyeInHand
        },
        robust: args.robust,
        ..HandEyeOptions::default()
    };
    let cal = calibrate_hand_eye(&gripper2base, &target2cam, &options)
        .context("hand-eye calibration failed")?;
    let q = cal.x.rotation;
    let key = if args.eye_to_hand {
        "cam2base"
    } else {
        "cam2gripper"
    };
    let target_key = if args.eye_to_hand {
        "target2gripper"
    } else {
        "target2base"
    };
    let rep = &cal.report;
    Ok(json!({
        "method": cal.method.name(),
        key: matrix_rows(&cal.x),
        "position": [cal.x.translation.x, cal.x.translation.y, cal.x.translation.z],
        "quaternion_wxyz": [q.w, q.i, q.j, q.k],
        target_key: matrix_rows(&cal.target),
        "residual_rot_deg_rms": rep.rot_rms_deg,
        "residual_trans_mm_rms": rep.trans_rms_mm,
        "residuals": rep.residuals.iter().map(|r| json!({"index": r.index, "rot_deg": r.rot_deg, "trans_mm": r.trans_mm})).collect::<Vec<_>>(),
        "std_rot_deg": rep.x_rot_std_deg,
        "std_trans_mm": rep.x_trans_std_mm,
        "rejected": cal.rejected,
    }))
}
