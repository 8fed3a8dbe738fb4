//! `armkit sim`: force control in closed loop against the built-in simulator.
//!
//! `armkit sim admittance` runs a 10 N force step (or a hand-guiding push sequence) against the
//! admittance controller and compares the tool's displacement with the ideal mass–damper–spring
//! response; `armkit sim hybrid` presses on a plane while following a line or circle. Each
//! prints a JSON summary; `-o` writes the trace as CSV, `--plot` draws it (.png or .svg).
//! `armkit sim faults` runs the fault table (every injected fault on the admittance and hybrid
//! stacks, the safety monitor's reaction and its bounds) and can write `docs/safety.md`;
//! `armkit sim soak` runs hand-guiding and wiping for a long stretch of simulated time.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use armkit_sim::fault_run::FaultRig;
use armkit_sim::faults::{fault_table, safety_doc};
use armkit_sim::scenarios::{
    admittance_step, handguide, hybrid_wipe, AdmittanceStepConfig, HybridWipeConfig, PathShape,
};
use armkit_sim::soak::{soak, SoakConfig};
use armkit_sim::SimConfig;
use serde_json::{json, Value};

use crate::input::UsageError;
use crate::output::write_atomic;
use crate::robot::RobotArgs;
use crate::NotDone;

/// Arguments of `armkit sim`.
#[derive(clap::Args)]
pub struct SimArgs {
    #[command(subcommand)]
    mode: Mode,
}

#[derive(clap::Subcommand)]
enum Mode {
    /// Admittance control: force step or hand guiding.
    Admittance(AdmittanceArgs),
    /// Hybrid force/position control on a plane.
    Hybrid(HybridArgs),
    /// Inject every fault of the fault table into both stacks; report reactions and bounds.
    Faults(FaultsArgs),
    /// Hand-guiding with random pushes and hybrid wipes, in turn, for a long simulated time.
    Soak(SoakArgs),
}

#[derive(clap::Args)]
struct FaultsArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Print the rows as JSON (the default output is the Markdown table).
    #[arg(long)]
    json: bool,
    /// Write the safety document (reactions, thresholds and the table) to this file.
    #[arg(long)]
    doc: Option<PathBuf>,
}

#[derive(clap::Args)]
struct SoakArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Simulated time \[s\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 3600.0)]
    duration: f64,
    /// Length of each phase (hand-guiding, then wiping) \[s\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    phase: f64,
    /// Seed of the pushes.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Scenario {
    /// A force step along world x, compared with the ideal response.
    Step,
    /// Pushes along x then y with zero stiffness.
    Handguide,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum PathArg {
    /// A straight line along world x.
    Line,
    /// A circle in the plane.
    Circle,
    /// Press without moving.
    Hold,
}

#[derive(clap::Args)]
struct AdmittanceArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// What to simulate.
    #[arg(long, value_enum, default_value = "step")]
    scenario: Scenario,
    /// Virtual mass of the linear axes \[kg\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    mass: f64,
    /// Damping [N·s/m] (default: from --damping-ratio, or 100 for zero stiffness).
    #[arg(long, allow_negative_numbers = true)]
    damping: Option<f64>,
    /// Damping ratio ζ, used when --damping is not given.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.7)]
    damping_ratio: f64,
    /// Stiffness [N/m] (step scenario; hand guiding uses 0).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    stiffness: f64,
    /// Force step \[N\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    force: f64,
    /// Simulated time after the step \[s\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 2.0)]
    duration: f64,
    /// Write the trace as CSV.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Plot the trace (.png or .svg).
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(clap::Args)]
struct HybridArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Target normal force \[N\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    force: f64,
    /// Surface stiffness [N/m].
    #[arg(long, allow_negative_numbers = true, default_value_t = 1e4)]
    surface_stiffness: f64,
    /// Path followed on the position axes.
    #[arg(long, value_enum, default_value = "line")]
    path: PathArg,
    /// Time on the path at 2 cm/s \[s\] (path length = 0.02 m/s × duration).
    #[arg(long, allow_negative_numbers = true, default_value_t = 5.0)]
    duration: f64,
    /// Write the trace as CSV.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Plot the trace (.png or .svg).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// Runs `armkit sim`.
pub fn run(args: &SimArgs) -> Result<Value> {
    match &args.mode {
        Mode::Admittance(a) => admittance(a),
        Mode::Hybrid(h) => hybrid(h),
        Mode::Faults(f) => faults(f),
        Mode::Soak(s) => soak_run(s),
    }
}

fn faults(f: &FaultsArgs) -> Result<Value> {
    let model = f.robot.load()?;
    let rig = FaultRig::new(SimConfig::new(crate::demo::force_home(&model)?));
    let rows = fault_table(&model, &rig)?;
    if let Some(path) = &f.doc {
        write_atomic(path, safety_doc(&f.robot.robot, &rig, &rows).as_bytes())?;
    }
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| !r.within_bound)
        .map(|r| {
            format!(
                "{} on {}: {}",
                r.fault,
                r.stack.name(),
                r.violations.join("; ")
            )
        })
        .collect();
    let value = serde_json::to_value(&rows)?;
    if !f.json {
        print!("{}", safety_doc(&f.robot.robot, &rig, &rows));
    }
    if !failed.is_empty() {
        let reason = format!("faults outside their bounds: {}", failed.join(" | "));
        return Err(NotDone { value, reason }.into());
    }
    Ok(if f.json { value } else { Value::Null })
}

fn soak_run(s: &SoakArgs) -> Result<Value> {
    let model = s.robot.load()?;
    check("duration", s.duration, 0.0)?;
    check("phase", s.phase, 2.0 - 1e-9)?;
    let mut config = SoakConfig::new(s.duration, SimConfig::new(crate::demo::force_home(&model)?));
    config.phase = s.phase;
    config.seed = s.seed;
    let r = soak(&model, &config)?;
    let value = serde_json::to_value(&r)?;
    match &r.stop {
        Some(stop) => Err(NotDone {
            value,
            reason: format!("protective stop during the soak run: {stop}"),
        }
        .into()),
        None => Ok(value),
    }
}

fn check(name: &str, value: f64, min: f64) -> Result<(), UsageError> {
    if !(value.is_finite() && value > min) {
        return Err(UsageError(format!(
            "--{name} must be a finite number above {min}, got {value}"
        )));
    }
    Ok(())
}

fn admittance(a: &AdmittanceArgs) -> Result<Value> {
    let model = a.robot.load()?;
    check("mass", a.mass, 0.0)?;
    check("duration", a.duration, 0.0)?;
    check("stiffness", a.stiffness, -1e-300)?;
    let damping = match a.damping {
        Some(d) => d,
        None if a.stiffness > 0.0 => 2.0 * a.damping_ratio * (a.mass * a.stiffness).sqrt(),
        None => 100.0,
    };
    check("damping", damping, -1e-300)?;
    match a.scenario {
        Scenario::Step => {
            let mut config = AdmittanceStepConfig::new(a.mass, damping, a.stiffness, a.duration);
            config.force = a.force;
            config.sim = SimConfig::new(crate::demo::force_home(&model)?);
            let r = admittance_step(&model, &config)?;
            let rows: Vec<Vec<f64>> = r
                .trace
                .iter()
                .map(|s| vec![s.t, s.ideal, s.reference, s.measured])
                .collect();
            outputs(
                a.output.as_deref(),
                a.plot.as_deref(),
                &["t", "ideal", "reference", "measured"],
                &rows,
                "admittance step: displacement [m]",
            )?;
            Ok(json!({
                "scenario": "step",
                "mass": a.mass, "damping": damping, "stiffness": a.stiffness, "force": a.force,
                "report": r,
            }))
        }
        Scenario::Handguide => {
            let r = handguide(
                &model,
                a.mass,
                damping,
                a.duration,
                SimConfig::new(crate::demo::force_home(&model)?),
            )?;
            let rows: Vec<Vec<f64>> = r.trace.iter().map(|s| s.row()[..7].to_vec()).collect();
            outputs(
                a.output.as_deref(),
                a.plot.as_deref(),
                &["t", "x", "y", "z", "ideal_x", "ideal_y", "ideal_z"],
                &rows,
                "hand guiding: displacement [m]",
            )?;
            Ok(json!({"scenario": "handguide", "mass": a.mass, "damping": damping, "report": r}))
        }
    }
}

fn hybrid(h: &HybridArgs) -> Result<Value> {
    let model = h.robot.load()?;
    check("force", h.force, 0.0)?;
    check("surface-stiffness", h.surface_stiffness, 0.0)?;
    check("duration", h.duration, 0.0)?;
    let path = match h.path {
        PathArg::Line => PathShape::Line,
        PathArg::Circle => PathShape::Circle,
        PathArg::Hold => PathShape::Hold,
    };
    let mut config = HybridWipeConfig::new(h.force, h.surface_stiffness, path);
    config.sim = SimConfig::new(crate::demo::force_home(&model)?);
    config.length = config.speed * h.duration;
    let r = hybrid_wipe(&model, &config)?;
    let rows: Vec<Vec<f64>> = r.trace.iter().map(|s| s.row().to_vec()).collect();
    outputs(
        h.output.as_deref(),
        h.plot.as_deref(),
        &[
            "t", "x_ref", "y_ref", "x", "y", "z", "f_normal", "f_sensed", "contact",
        ],
        &rows,
        "hybrid: positions [m], forces [N]",
    )?;
    Ok(json!({
        "force": h.force, "surface_stiffness": h.surface_stiffness,
        "path": format!("{path:?}").to_lowercase(), "report": r,
    }))
}

fn outputs(
    csv: Option<&Path>,
    plot: Option<&Path>,
    header: &[&str],
    rows: &[Vec<f64>],
    title: &str,
) -> Result<()> {
    if let Some(path) = csv {
        let mut out = header.join(",");
        out.push('\n');
        for r in rows {
            let line: Vec<String> = r.iter().map(|v| v.to_string()).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        write_atomic(path, out.as_bytes())?;
    }
    if let Some(path) = plot {
        draw_file(path, header, rows, title)?;
    }
    Ok(())
}

fn draw_file(path: &Path, header: &[&str], rows: &[Vec<f64>], title: &str) -> Result<()> {
    use plotters::prelude::*;
    const SIZE: (u32, u32) = (1200, 800);
    crate::output::register_font();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "svg" => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                draw(&root, header, rows, title)?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("rendering SVG: {e}"))?;
            }
            write_atomic(path, svg.as_bytes())
        }
        "png" => {
            let dir = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let tmp = dir.join(format!(".sim-plot-{}.png", std::process::id()));
            let drawn = (|| -> Result<()> {
                let root = BitMapBackend::new(&tmp, SIZE).into_drawing_area();
                draw(&root, header, rows, title)?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("writing PNG: {e}"))?;
                Ok(())
            })();
            match drawn {
                Ok(()) => Ok(std::fs::rename(&tmp, path)?),
                Err(e) => {
                    let _ = std::fs::remove_file(&tmp);
                    Err(e)
                }
            }
        }
        other => bail!(
            "--plot {}: unknown extension '{other}' (use .png or .svg)",
            path.display()
        ),
    }
}

/// One panel per column group: the displacement-like columns (all but forces) on top, forces
/// (names starting with `f_`) below when present.
fn draw<DB: plotters::prelude::DrawingBackend>(
    root: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    header: &[&str],
    rows: &[Vec<f64>],
    title: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    root.fill(&WHITE).map_err(err)?;
    let forces: Vec<usize> = (1..header.len())
        .filter(|&c| header[c].starts_with("f_"))
        .collect();
    let others: Vec<usize> = (1..header.len())
        .filter(|&c| !header[c].starts_with("f_") && header[c] != "contact")
        .collect();
    let groups: Vec<(&str, Vec<usize>)> = if forces.is_empty() {
        vec![(title, others)]
    } else {
        vec![(title, others), ("force [N]", forces)]
    };
    let panels = root.split_evenly((groups.len(), 1));
    let t_end = rows.last().map_or(1.0, |r| r[0]).max(1e-9);
    let t_start = rows.first().map_or(0.0, |r| r[0]).min(t_end - 1e-9);
    for (panel, (name, cols)) in panels.iter().zip(&groups) {
        let (lo, hi) = rows
            .iter()
            .flat_map(|r| cols.iter().map(move |&c| r[c]))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let pad = ((hi - lo) * 0.05).max(1e-9);
        let mut chart = ChartBuilder::on(panel)
            .caption(*name, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(t_start..t_end, (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(err)?;
        for (i, &c) in cols.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    rows.iter().map(|r| (r[0], r[c])),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(header[c])
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}
