//! `armkit dynamics rnea|crba|aba|gravity|nle|coriolis`.

use std::path::PathBuf;

use armkit::dynamics::{
    aba_with_forces, coriolis_matrix, crba, gravity, nonlinear_effects, rnea_with_forces,
};
use armkit::spatial::Force;
use armkit::{Data, Model};
use nalgebra::Vector3;
use serde_json::{json, Value};

use crate::input::{case_vector, numbers_n, UsageError};
use crate::kinematics::per_case;
use crate::output::rows;
use crate::robot::{frame, RobotArgs};

/// Which dynamics quantity to compute.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum Algorithm {
    /// Inverse dynamics τ(q, v, a) (recursive Newton–Euler).
    Rnea,
    /// Joint-space inertia matrix M(q) (composite rigid body).
    Crba,
    /// Forward dynamics a(q, v, τ) (articulated body).
    Aba,
    /// Generalised gravity g(q).
    Gravity,
    /// Nonlinear effects C(q, v)·v + g(q).
    Nle,
    /// Coriolis matrix C(q, v).
    Coriolis,
}

/// Arguments of `armkit dynamics`.
#[derive(clap::Args)]
pub struct DynamicsArgs {
    /// The quantity to compute.
    algorithm: Algorithm,
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint positions [rad or m].
    #[arg(long, allow_hyphen_values = true, required_unless_present = "cases")]
    q: Option<String>,
    /// Joint velocities [rad/s or m/s] (default 0).
    #[arg(long, allow_hyphen_values = true)]
    v: Option<String>,
    /// Joint accelerations [rad/s² or m/s²] for rnea (default 0).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "tau")]
    a: Option<String>,
    /// Joint torques [N·m or N] for aba (default 0).
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<String>,
    /// External wrench "fx,fy,fz,nx,ny,nz" [N, N·m] the environment applies at --wrench-frame
    /// (in that frame's axes, moment about its origin); rnea and aba.
    #[arg(long, allow_hyphen_values = true)]
    wrench: Option<String>,
    /// Frame of --wrench (default: the tool or tip frame).
    #[arg(long)]
    wrench_frame: Option<String>,
    /// JSON array of cases `[{"q", "v"?, "a"? | "tau"?, "wrench"?}]`.
    #[arg(long, conflicts_with = "q")]
    cases: Option<PathBuf>,
}

struct Inputs {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    wrench: Option<Vec<f64>>,
}

fn compute(
    model: &Model,
    data: &mut Data,
    algorithm: Algorithm,
    inputs: &Inputs,
    wrench_frame: usize,
) -> anyhow::Result<Value> {
    let mut fext = vec![Force::zero(); model.nv()];
    if let Some(w) = &inputs.wrench {
        if w.len() != 6 {
            return Err(UsageError(format!("wrench has {} values, expected 6", w.len())).into());
        }
        let f = &model.frames[wrench_frame];
        let joint = f.parent.ok_or_else(|| {
            anyhow::anyhow!(
                "frame '{}' is fixed to the base; a wrench there moves nothing",
                f.name
            )
        })?;
        let wrench = Force::new(
            Vector3::new(w[0], w[1], w[2]),
            Vector3::new(w[3], w[4], w[5]),
        );
        fext[joint] = f.placement.act_force(&wrench);
    }
    let (q, v) = (&inputs.q, &inputs.v);
    Ok(match algorithm {
        Algorithm::Rnea => {
            json!({"tau": rnea_with_forces(model, data, q, v, &inputs.a, &fext)?.as_slice()})
        }
        Algorithm::Crba => json!({"mass_matrix": rows(crba(model, data, q)?)}),
        Algorithm::Aba => {
            json!({"ddq": aba_with_forces(model, data, q, v, &inputs.tau, &fext)?.as_slice()})
        }
        Algorithm::Gravity => json!({"gravity": gravity(model, data, q)?.as_slice()}),
        Algorithm::Nle => json!({"nle": nonlinear_effects(model, data, q, v)?.as_slice()}),
        Algorithm::Coriolis => json!({"coriolis": rows(coriolis_matrix(model, data, q, v)?)}),
    })
}

fn or_zero(v: Option<Vec<f64>>, n: usize) -> Vec<f64> {
    v.unwrap_or_else(|| vec![0.0; n])
}

/// Runs `armkit dynamics`.
pub fn run(args: &DynamicsArgs) -> anyhow::Result<Value> {
    let model = args.robot.load()?;
    let n = model.nv();
    let mut data = Data::new(&model);
    let wrench_frame = frame(&model, args.wrench_frame.as_deref())?;
    let parse = |name: &str, v: &Option<String>| -> Result<Option<Vec<f64>>, UsageError> {
        v.as_deref().map(|s| numbers_n(name, s, n)).transpose()
    };
    match &args.cases {
        None => {
            let inputs = Inputs {
                q: numbers_n("q", args.q.as_deref().unwrap_or_default(), n)?,
                v: or_zero(parse("v", &args.v)?, n),
                a: or_zero(parse("a", &args.a)?, n),
                tau: or_zero(parse("tau", &args.tau)?, n),
                wrench: args
                    .wrench
                    .as_deref()
                    .map(|w| numbers_n("wrench", w, 6))
                    .transpose()?,
            };
            compute(&model, &mut data, args.algorithm, &inputs, wrench_frame)
        }
        Some(path) => per_case(path, |case| {
            let inputs = Inputs {
                q: case_vector(case, "q")?.ok_or_else(|| anyhow::anyhow!("case without \"q\""))?,
                v: or_zero(case_vector(case, "v")?, n),
                a: or_zero(case_vector(case, "a")?, n),
                tau: or_zero(case_vector(case, "tau")?, n),
                wrench: case_vector(case, "wrench")?,
            };
            compute(&model, &mut data, args.algorithm, &inputs, wrench_frame)
        }),
    }
}
