//! The `armkit` command-line tool.

use clap::{Parser, Subcommand};

mod traj;

#[derive(Parser)]
#[command(name = "armkit", about = "Robot-arm toolkit")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build, check and sample a joint trajectory.
    Traj(traj::TrajArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let out = match &cli.command {
        Command::Traj(args) => traj::run(args)?,
    };
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
