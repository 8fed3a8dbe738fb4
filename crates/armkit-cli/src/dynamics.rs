//! `armkit dynamics rnea|crba|aba|gravity|nle|coriolis|rnea_derivatives|aba_derivatives|
//! minverse|com|regressor`.

use std::path::PathBuf;

use armkit::dynamics::{
    aba_derivatives_with_forces, aba_with_forces, center_of_mass_velocity, coriolis_matrix, crba,
    friction_torques, gravity, jacobian_center_of_mass, joint_torque_regressor,
    mass_matrix_inverse, nonlinear_effects, rnea_derivatives_with_forces, rnea_with_forces,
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
    /// ∂τ/∂q, ∂τ/∂v, ∂τ/∂a = M of inverse dynamics at (q, v, a).
    #[value(name = "rnea_derivatives")]
    RneaDerivatives,
    /// ∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ = M⁻¹ of forward dynamics at (q, v, τ).
    #[value(name = "aba_derivatives")]
    AbaDerivatives,
    /// M(q)⁻¹ (articulated-body recursion).
    Minverse,
    /// Centre of mass, its velocity and its 3 × nv Jacobian (world).
    Com,
    /// Joint-torque regressor Y(q, v, a), τ = Y·π (10 parameters per body).
    Regressor,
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
    /// Joint accelerations [rad/s² or m/s²] for rnea, rnea_derivatives, regressor (default 0).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "tau")]
    a: Option<String>,
    /// Joint torques [N·m or N] for aba, aba_derivatives (default 0).
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<String>,
    /// External wrench "fx,fy,fz,nx,ny,nz" [N, N·m] the environment applies at --wrench-frame
    /// (in that frame's axes, moment about its origin); rnea, aba and their derivatives.
    #[arg(long, allow_hyphen_values = true)]
    wrench: Option<String>,
    /// Frame of --wrench (default: the tool or tip frame).
    #[arg(long)]
    wrench_frame: Option<String>,
    /// Joint friction on (rnea adds τ_f(v) = damping·v + friction·sign(v), aba subtracts it
    /// from τ), with the model's URDF/TOML friction values.
    #[arg(long)]
    friction: bool,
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
    friction: bool,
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
    let (q, v, a) = (&inputs.q, &inputs.v, &inputs.a);
    let mut tau_f = vec![0.0; model.nv()];
    if friction {
        friction_torques(model, v, &mut tau_f)?;
    }
    Ok(match algorithm {
        Algorithm::Rnea => {
            let tau = rnea_with_forces(model, data, q, v, a, &fext)?;
            let tau: Vec<f64> = tau.iter().zip(&tau_f).map(|(t, f)| t + f).collect();
            json!({ "tau": tau })
        }
        Algorithm::Crba => json!({"mass_matrix": rows(crba(model, data, q)?)}),
        Algorithm::Aba => {
            let net: Vec<f64> = inputs.tau.iter().zip(&tau_f).map(|(t, f)| t - f).collect();
            json!({"ddq": aba_with_forces(model, data, q, v, &net, &fext)?.as_slice()})
        }
        Algorithm::RneaDerivatives => {
            let d = rnea_derivatives_with_forces(model, data, q, v, a, &fext)?;
            json!({
                "dtau_dq": rows(d.dtau_dq),
                "dtau_dv": rows(d.dtau_dv),
                "dtau_da": rows(d.dtau_da),
            })
        }
        Algorithm::AbaDerivatives => {
            let d = aba_derivatives_with_forces(model, data, q, v, &inputs.tau, &fext)?;
            json!({
                "ddq_dq": rows(d.ddq_dq),
                "ddq_dv": rows(d.ddq_dv),
                "ddq_dtau": rows(d.ddq_dtau),
            })
        }
        Algorithm::Minverse => json!({"minverse": rows(mass_matrix_inverse(model, data, q)?)}),
        Algorithm::Com => {
            let com_velocity = center_of_mass_velocity(model, data, q, v)?;
            let jacobian = rows(jacobian_center_of_mass(model, data, q)?);
            json!({
                "com": data.com.as_slice(),
                "com_velocity": com_velocity.as_slice(),
                "com_jacobian": jacobian,
            })
        }
        Algorithm::Regressor => {
            json!({"regressor": rows(joint_torque_regressor(model, data, q, v, a)?)})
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
            compute(
                &model,
                &mut data,
                args.algorithm,
                &inputs,
                wrench_frame,
                args.friction,
            )
        }
        Some(path) => per_case(path, |case| {
            let inputs = Inputs {
                q: case_vector(case, "q")?.ok_or_else(|| anyhow::anyhow!("case without \"q\""))?,
                v: or_zero(case_vector(case, "v")?, n),
                a: or_zero(case_vector(case, "a")?, n),
                tau: or_zero(case_vector(case, "tau")?, n),
                wrench: case_vector(case, "wrench")?,
            };
            compute(
                &model,
                &mut data,
                args.algorithm,
                &inputs,
                wrench_frame,
                args.friction,
            )
        }),
    }
}
