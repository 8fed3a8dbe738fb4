//! Stand-in for `armkit ik` / `armkit bench ik` until `main.rs` wires the subcommand:
//! `cargo run -p armkit-cli --example ik -- --robot ur5 --pose "0.4,0.1,0.3,0,1,0,0" --all`
//! and `cargo run --release -p armkit-cli --example ik -- --robot ur5 --bench`.

#[path = "../src/ik.rs"]
mod ik;

use clap::Parser;

#[derive(Parser)]
struct Cli {
    /// Preset name, .urdf or .toml file.
    #[arg(long)]
    robot: String,
    /// Run the in-process benchmark instead.
    #[arg(long)]
    bench: bool,
    /// Solve one case given as JSON, e.g. '{"pose": [0.4, 0.1, 0.3, 0, 1, 0, 0]}'.
    #[arg(long)]
    case: Option<String>,
    #[command(flatten)]
    ik: ik::IkArgs,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let model = armkit_urdf::load_robot(&cli.robot, &Default::default())?;
    let out = if cli.bench {
        ik::bench(&model)?
    } else if let Some(case) = &cli.case {
        ik::run_case(&model, &serde_json::from_str(case)?)?
    } else {
        ik::run(&model, &cli.ik)?
    };
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}
