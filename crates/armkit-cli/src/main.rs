//! `armkit`: robot-arm kinematics, dynamics and planning from the command line.
//! JSON results on stdout; errors on stderr with exit status 1 (2 for usage errors).

mod bench;
mod bench_collision;
mod calibrate;
mod check;
mod collide;
mod demo;
mod dynamics;
mod ik;
mod input;
mod kinematics;
mod model;
mod output;
mod plan;
mod report;
mod robot;
mod sim;
mod traj;
mod viewer;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Robot-arm kinematics, dynamics, planning and control.
#[derive(Parser)]
#[command(name = "armkit", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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
    /// Write an offline 3D viewer (one HTML file) of a robot moving along a joint path.
    View(viewer::ViewArgs),
}

#[derive(Subcommand)]
enum Calibrate {
    /// Hand-eye calibration AX = XB, eye-in-hand or eye-to-hand.
    HandEye(calibrate::HandEyeArgs),
}

fn run(cli: Cli) -> anyhow::Result<serde_json::Value> {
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
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(serde_json::Value::Null) => ExitCode::SUCCESS,
        Ok(value) => {
            use std::io::Write;
            let text = serde_json::to_string_pretty(&value).expect("JSON values serialise");
            // A closed pipe (`armkit ... | head`) is not an error of ours.
            let _ = writeln!(std::io::stdout().lock(), "{text}");
            ExitCode::SUCCESS
        }
        Err(err) => {
            eprintln!("error: {err:#}");
            if err.downcast_ref::<input::UsageError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
