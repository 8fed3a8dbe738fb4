mod collide;

use clap::{Parser, Subcommand};

/// armkit: robot-arm control stack.
#[derive(Parser, Debug)]
#[command(name = "armkit", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Collision, distance, tolerance, contacts and time of contact between meshes.
    Collide(collide::CollideArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let out = match &cli.command {
        Command::Collide(args) => collide::run(args)?,
    };
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
