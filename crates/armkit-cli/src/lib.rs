//! The `armkit` command line: argument parsing ([`Cli`]), one module per command, and
//! [`run`], which executes a parsed command and returns the JSON to print. The binary
//! (`main.rs`) maps the outcome to an exit status ([`exit_status`]): 0 the job was done, 1 it
//! could not be done (the JSON result, when there is one, is still printed), 2 a usage error.

pub mod bench;
pub mod bench_collision;
pub mod calibrate;
pub mod check;
pub mod collide;
pub mod demo;
pub mod dynamics;
pub mod ik;
pub mod input;
pub mod kinematics;
pub mod model;
pub mod output;
pub mod plan;
pub mod report;
pub mod robot;
pub mod sim;
pub mod srdf;
pub mod traj;
pub mod viewer;

use clap::{Parser, Subcommand};

/// Robot-arm kinematics, dynamics, planning and control.
#[derive(Parser)]
#[command(name = "armkit", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// List the built-in robots.
    Robots,
    /// What armkit made of a robot: joints, frames, inertias, IK family, loader warnings.
    Model(model::ModelArgs),
    /// Forward kinematics: the pose of a frame.
    Fk(kinematics::FkArgs),
    /// The Jacobian of a frame.
    Jacobian(kinematics::JacobianArgs),
    /// Check one configuration of a robot against a scene (robot–scene and self collision).
    Check(check::CheckArgs),
    /// Collision, distance, tolerance, contacts and time of contact between meshes.
    Collide(collide::CollideArgs),
    /// Inverse kinematics: every analytic solution, or the numeric solver.
    Ik {
        #[command(flatten)]
        robot: robot::RobotArgs,
        #[command(flatten)]
        args: ik::IkArgs,
    },
    /// Rigid-body dynamics: rnea, crba, aba, gravity, nle, coriolis.
    Dynamics(dynamics::DynamicsArgs),
    /// Build, check and sample a joint trajectory.
    Traj(traj::TrajArgs),
    /// Calibration: hand-eye (AX = XB).
    Calibrate {
        #[command(subcommand)]
        what: Calibrate,
    },
    /// Plan a collision-free joint path in a scene (RRT, RRT*, RRT-Connect).
    Plan(plan::PlanArgs),
    /// Time armkit's algorithms in-process.
    Bench(bench::BenchArgs),
    /// Force control in closed loop against the built-in simulator.
    Sim(sim::SimArgs),
    /// Run the whole job on the built-in default robot and scene.
    Demo(demo::DemoArgs),
    /// Find the link pairs whose self-collision checks can be disabled; write them as an SRDF.
    Srdf(srdf::SrdfArgs),
    /// Write an offline 3D viewer (one HTML file) of a robot moving along a joint path.
    View(viewer::ViewArgs),
}

#[derive(Subcommand)]
pub enum Calibrate {
    /// Hand-eye calibration AX = XB, eye-in-hand or eye-to-hand.
    HandEye(calibrate::HandEyeArgs),
}

/// Runs a parsed command; `Ok` holds the JSON to print (`Null`: nothing).
pub fn run(cli: Cli) -> anyhow::Result<serde_json::Value> {
    match cli.command {
        Command::Robots => Ok(robot::list()),
        Command::Model(args) => model::run(&args),
        Command::Fk(args) => kinematics::fk(&args),
        Command::Jacobian(args) => kinematics::jacobian(&args),
        Command::Check(args) => check::run(&args),
        Command::Collide(args) => collide::run(&args),
        Command::Ik { robot, args } => ik::run(&robot.load()?, &args),
        Command::Dynamics(args) => dynamics::run(&args),
        Command::Traj(args) => traj::run(&args),
        Command::Calibrate {
            what: Calibrate::HandEye(args),
        } => calibrate::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::View(args) => viewer::run(&args),
        Command::Sim(args) => sim::run(&args),
        Command::Srdf(args) => srdf::run(&args),
    }
}

/// A job that ran but could not be done (no path within the time limit, an unreachable pose, a
/// start in collision, a failed demo stage): `value` is the command's JSON result, still
/// printed on stdout; the exit status is 1.
#[derive(Debug, thiserror::Error)]
#[error("{reason}")]
pub struct NotDone {
    /// The JSON result.
    pub value: serde_json::Value,
    /// Why the job is not done (printed on stderr).
    pub reason: String,
}

/// The exit status of a failed command: 2 for a usage error ([`input::UsageError`]: unknown
/// flags are clap's, which exits 2 itself; unparsable numbers, vectors of the wrong length),
/// otherwise 1.
pub fn exit_status(err: &anyhow::Error) -> u8 {
    if err.downcast_ref::<input::UsageError>().is_some() {
        2
    } else {
        1
    }
}
