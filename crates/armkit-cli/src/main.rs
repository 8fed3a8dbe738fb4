//! The `armkit` command-line tool (this branch wires only `calibrate hand-eye`).

mod calibrate;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "armkit", about = "Robot-arm toolkit")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Calibration tools.
    Calibrate {
        #[command(subcommand)]
        what: Calibrate,
    },
}

#[derive(Subcommand)]
enum Calibrate {
    /// Hand-eye calibration AX = XB (prints JSON).
    HandEye(calibrate::HandEyeArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Calibrate {
            what: Calibrate::HandEye(args),
        } => {
            println!("{}", serde_json::to_string_pretty(&calibrate::run(&args)?)?);
        }
    }
    Ok(())
}
