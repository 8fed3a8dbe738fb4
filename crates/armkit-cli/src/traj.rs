//! `armkit traj`: build a joint trajectory from a waypoints file, report its limit ratios, write
//! fixed-rate samples (CSV or JSON, atomically) and optionally plot them.

use crate::output::write_atomic;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use armkit::trajectory::{
    geometric_path, max_limit_ratios, sample_fixed_rate, time_optimal, uniform_time_scaling,
    CubicSpline, JointLimits, KnotSpacing, QuarticThreePoint, Quintic, SampledTrajectory,
    ScurveTrajectory, SplineBoundary, ThreePointConditions, ToppOptions, Trajectory,
};
use serde::Deserialize;
use serde_json::{json, Value};

/// Trajectory method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Natural cubic spline (zero end accelerations).
    Natural,
    /// Clamped cubic spline (end velocities `v0`, `v1`, default 0).
    Clamped,
    /// Cubic spline with two free control points (end velocities and accelerations).
    ControlPoints,
    /// Quintic between exactly two waypoints.
    Quintic,
    /// Two quartics through exactly three waypoints.
    Quartic,
    /// Time-optimal (TOPP-RA) along a natural spline path through the waypoints.
    Optimal,
    /// Jerk-limited S-curve moves, stopping at every waypoint.
    Scurve,
}

/// Arguments of `armkit traj`.
#[derive(Debug, Clone, clap::Args)]
pub struct TrajArgs {
    /// Trajectory method.
    #[arg(long, value_enum)]
    pub method: Method,
    /// JSON file: {"waypoints": [[q...], ...], "times"?, "v_max"?, "a_max"?, "j_max"?, "v0"?, "a0"?, "v1"?, "a1"?}.
    #[arg(long)]
    pub waypoints: PathBuf,
    /// Knot times \[s\], comma- or space-separated (overrides the file).
    #[arg(long, allow_hyphen_values = true)]
    pub times: Option<String>,
    /// Velocity limits [rad/s] per joint (overrides the file).
    #[arg(long, allow_hyphen_values = true)]
    pub vmax: Option<String>,
    /// Acceleration limits [rad/s²] per joint (overrides the file).
    #[arg(long, allow_hyphen_values = true)]
    pub amax: Option<String>,
    /// Jerk limits [rad/s³] per joint (overrides the file).
    #[arg(long, allow_hyphen_values = true)]
    pub jmax: Option<String>,
    /// Sampling rate \[Hz\].
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub rate: f64,
    /// Write the samples here (.csv or .json).
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Plot position, velocity and acceleration per joint (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WaypointsFile {
    waypoints: Vec<Vec<f64>>,
    times: Option<Vec<f64>>,
    v_max: Option<Vec<f64>>,
    a_max: Option<Vec<f64>>,
    j_max: Option<Vec<f64>>,
    v0: Option<Vec<f64>>,
    a0: Option<Vec<f64>>,
    v1: Option<Vec<f64>>,
    a1: Option<Vec<f64>>,
}

/// Chord-length knot times: 1 s per radian of joint-space distance.
fn chord_times(waypoints: &[Vec<f64>]) -> Vec<f64> {
    let mut t = vec![0.0];
    for w in waypoints.windows(2) {
        let d: f64 = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (b - a).powi(2))
            .sum::<f64>()
            .sqrt();
        t.push(t[t.len() - 1] + d.max(1e-9));
    }
    t
}

/// Runs `armkit traj` and returns the JSON summary.
pub fn run(args: &TrajArgs) -> Result<Value> {
    let text = fs::read_to_string(&args.waypoints)
        .with_context(|| format!("reading {}", args.waypoints.display()))?;
    let file: WaypointsFile = serde_json::from_str(&text)
        .with_context(|| format!("parsing {}", args.waypoints.display()))?;
    let wp = &file.waypoints;
    let dof = wp.first().map_or(0, Vec::len);
    let zeros = vec![0.0; dof];
    let times = match &args.times {
        Some(s) => Some(crate::input::numbers_n("times", s, wp.len())?),
        None => file.times.clone(),
    };
    let pick = |cli: &Option<String>,
                what: &str,
                from_file: &Option<Vec<f64>>|
     -> Result<Option<Vec<f64>>> {
        match cli {
            Some(s) => Ok(Some(crate::input::numbers_n(what, s, dof)?)),
            None => Ok(from_file.clone()),
        }
    };
    let v_max = pick(&args.vmax, "vmax", &file.v_max)?;
    let a_max = pick(&args.amax, "amax", &file.a_max)?;
    let j_max = pick(&args.jmax, "jmax", &file.j_max)?;
    let limits = match (&v_max, &a_max) {
        (Some(v), Some(a)) => {
            let l = JointLimits::new(v.clone(), a.clone())?;
            Some(match &j_max {
                Some(j) => l.with_jerk(j.clone())?,
                None => l,
            })
        }
        (None, None) => None,
        _ => bail!("give both velocity and acceleration limits (--vmax and --amax) or neither"),
    };
    let v0 = file.v0.clone().unwrap_or_else(|| zeros.clone());
    let a0 = file.a0.clone().unwrap_or_else(|| zeros.clone());
    let v1 = file.v1.clone().unwrap_or_else(|| zeros.clone());
    let a1 = file.a1.clone().unwrap_or_else(|| zeros.clone());

    let mut extra = serde_json::Map::new();
    let traj: Box<dyn Trajectory> = match args.method {
        Method::Natural | Method::Clamped | Method::ControlPoints => {
            let boundary = match args.method {
                Method::Natural => SplineBoundary::Natural,
                Method::Clamped => SplineBoundary::Clamped {
                    start_velocity: v0,
                    end_velocity: v1,
                },
                _ => SplineBoundary::ControlPoints {
                    start_velocity: v0,
                    start_acceleration: a0,
                    end_velocity: v1,
                    end_acceleration: a1,
                },
            };
            let given = times.is_some();
            let t = times.unwrap_or_else(|| chord_times(wp));
            let spline = CubicSpline::new(&t, wp, &boundary)?;
            match (&limits, given) {
                // Without times, stretch the chord-length spline to the limits.
                (Some(l), false) => {
                    let scaled = uniform_time_scaling(&spline, l)?;
                    extra.insert("time_scaling".into(), json!(scaled.factor));
                    Box::new(scaled.spline)
                }
                _ => Box::new(spline),
            }
        }
        Method::Quintic => {
            if wp.len() != 2 {
                bail!(
                    "--method quintic needs exactly 2 waypoints, got {}",
                    wp.len()
                );
            }
            let t = times.unwrap_or_else(|| chord_times(wp));
            if t.len() != 2 {
                bail!("--method quintic needs 2 times, got {}", t.len());
            }
            Box::new(Quintic::new(
                t[1] - t[0],
                &wp[0],
                &v0,
                &a0,
                &wp[1],
                &v1,
                &a1,
            )?)
        }
        Method::Quartic => {
            if wp.len() != 3 {
                bail!(
                    "--method quartic needs exactly 3 waypoints, got {}",
                    wp.len()
                );
            }
            let t = times.unwrap_or_else(|| chord_times(wp));
            if t.len() != 3 {
                bail!("--method quartic needs 3 times, got {}", t.len());
            }
            Box::new(QuarticThreePoint::new(&ThreePointConditions {
                first_duration: t[1] - t[0],
                second_duration: t[2] - t[1],
                start_position: wp[0].clone(),
                start_velocity: v0,
                start_acceleration: a0,
                middle_position: wp[1].clone(),
                end_position: wp[2].clone(),
                end_velocity: v1,
                end_acceleration: a1,
            })?)
        }
        Method::Optimal => {
            let l = limits
                .as_ref()
                .context("--method optimal needs --vmax and --amax")?;
            let path = geometric_path(wp, KnotSpacing::ChordLength)?;
            let topp = time_optimal(&path, l, &ToppOptions::default())?;
            extra.insert("discrete_duration".into(), json!(topp.discrete_duration()));
            extra.insert("verification_time_scale".into(), json!(topp.time_scale()));
            extra.insert("jerk_limit_enforced".into(), json!(false));
            Box::new(topp)
        }
        Method::Scurve => {
            let l = limits
                .as_ref()
                .context("--method scurve needs --vmax, --amax and --jmax")?;
            Box::new(ScurveTrajectory::through_waypoints(wp, l)?)
        }
    };

    let samples = sample_fixed_rate(traj.as_ref(), args.rate)?;
    let mut out = serde_json::Map::new();
    out.insert(
        "method".into(),
        json!(format!("{:?}", args.method).to_lowercase()),
    );
    out.insert("duration".into(), json!(traj.duration()));
    match &limits {
        Some(l) => {
            let r = max_limit_ratios(&samples, l)?;
            out.insert("max_velocity_ratio".into(), json!(r.velocity));
            out.insert("max_acceleration_ratio".into(), json!(r.acceleration));
            if l.max_jerk.is_some() {
                out.insert("max_jerk_ratio".into(), json!(r.jerk));
            }
        }
        None => {
            out.insert("max_velocity_ratio".into(), Value::Null);
            out.insert("max_acceleration_ratio".into(), Value::Null);
        }
    }
    out.insert("samples".into(), json!(samples.len()));
    out.insert("rate".into(), json!(args.rate));
    out.extend(extra);
    if let Some(path) = &args.output {
        let bytes = match extension(path).as_str() {
            "csv" => to_csv(&samples),
            "json" => serde_json::to_vec(&to_json(&samples))?,
            other => bail!(
                "-o {}: unknown extension '{other}' (use .csv or .json)",
                path.display()
            ),
        };
        write_atomic(path, &bytes)?;
        out.insert("output".into(), json!(path.display().to_string()));
    }
    if let Some(path) = &args.plot {
        plot(path, &samples)?;
        out.insert("plot".into(), json!(path.display().to_string()));
    }
    Ok(Value::Object(out))
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

fn to_csv(s: &SampledTrajectory) -> Vec<u8> {
    let mut out = String::from("t");
    for prefix in ["q", "qd", "qdd", "qddd"] {
        for j in 0..s.dof {
            out.push_str(&format!(",{prefix}{j}"));
        }
    }
    out.push('\n');
    for k in 0..s.len() {
        out.push_str(&format!("{}", s.times[k]));
        for data in [&s.position, &s.velocity, &s.acceleration, &s.jerk] {
            for v in &data[k * s.dof..(k + 1) * s.dof] {
                out.push_str(&format!(",{v}"));
            }
        }
        out.push('\n');
    }
    out.into_bytes()
}

fn to_json(s: &SampledTrajectory) -> Value {
    fn rows(data: &[f64], dof: usize) -> Vec<&[f64]> {
        data.chunks(dof).collect()
    }
    json!({
        "dof": s.dof,
        "t": s.times,
        "position": rows(&s.position, s.dof),
        "velocity": rows(&s.velocity, s.dof),
        "acceleration": rows(&s.acceleration, s.dof),
        "jerk": rows(&s.jerk, s.dof),
    })
}

fn plot(path: &Path, s: &SampledTrajectory) -> Result<()> {
    use plotters::prelude::*;
    const SIZE: (u32, u32) = (1200, 1100);
    match extension(path).as_str() {
        "png" => {
            crate::output::register_font();
            // Draw into a temporary file then rename, like the sample output.
            let dir = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let tmp = dir.join(format!(".plot-{}.png", std::process::id()));
            let drawn = (|| -> Result<()> {
                let root = BitMapBackend::new(&tmp, SIZE).into_drawing_area();
                draw(&root, s)?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("writing PNG: {e}"))?;
                Ok(())
            })();
            match drawn {
                Ok(()) => fs::rename(&tmp, path)
                    .with_context(|| format!("renaming to {}", path.display())),
                Err(e) => {
                    let _ = fs::remove_file(&tmp);
                    Err(e)
                }
            }
        }
        "svg" => {
            // plotters measures text with the same font renderer for SVG layout.
            crate::output::register_font();
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                draw(&root, s)?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("rendering SVG: {e}"))?;
            }
            write_atomic(path, svg.as_bytes())
        }
        other => bail!(
            "--plot {}: unknown extension '{other}' (use .png or .svg)",
            path.display()
        ),
    }
}

fn draw<DB: plotters::prelude::DrawingBackend>(
    root: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    s: &SampledTrajectory,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((3, 1));
    let t_end = s.times.last().copied().unwrap_or(1.0).max(1e-9);
    let series = [
        ("position", "q [rad]", &s.position),
        ("velocity", "dq/dt [rad/s]", &s.velocity),
        (
            "acceleration",
            "d\u{b2}q/dt\u{b2} [rad/s\u{b2}]",
            &s.acceleration,
        ),
    ];
    for (panel, (title, ylabel, data)) in panels.iter().zip(series) {
        let (lo, hi) = data
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let pad = ((hi - lo) * 0.05).max(1e-6);
        let mut chart = ChartBuilder::on(panel)
            .caption(title, ("sans-serif", 24))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc(ylabel)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(err)?;
        for j in 0..s.dof {
            let color = Palette99::pick(j).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    (0..s.len()).map(|k| (s.times[k], data[k * s.dof + j])),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(format!("joint {j}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"{"waypoints": [[0,-1.2,1.4,-0.3,1.2,0], [0.6,-0.9,1.0,-0.6,1.0,0.8],
        [1.2,-1.3,0.4,-0.1,0.6,1.6], [0.8,-0.6,0.9,0.5,0.2,0.9], [1.5,-0.4,0.2,0.9,-0.4,-0.5]],
        "v_max": [2,2,2.5,3,3,3], "a_max": [5,5,6,8,8,8], "j_max": [50,50,60,80,80,80]}"#;

    fn args(dir: &Path, method: Method, output: &str) -> TrajArgs {
        TrajArgs {
            method,
            waypoints: dir.join("example.json"),
            times: None,
            vmax: None,
            amax: None,
            jmax: None,
            rate: 1000.0,
            output: Some(dir.join(output)),
            plot: None,
        }
    }

    #[test]
    fn runs_every_timed_method_within_limits() {
        let dir = std::env::temp_dir().join(format!("armkit-traj-test-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("example.json"), EXAMPLE).unwrap();
        for (method, out) in [
            (Method::Optimal, "opt.csv"),
            (Method::Scurve, "s.json"),
            (Method::Natural, "n.csv"),
            (Method::Clamped, "c.csv"),
            (Method::ControlPoints, "cp.csv"),
        ] {
            let v = run(&args(&dir, method, out)).unwrap();
            assert!(
                v["max_velocity_ratio"].as_f64().unwrap() <= 1.0 + 1e-9,
                "{v}"
            );
            assert!(
                v["max_acceleration_ratio"].as_f64().unwrap() <= 1.0 + 1e-9,
                "{v}"
            );
            assert!(dir.join(out).exists());
        }
        let csv = fs::read_to_string(dir.join("opt.csv")).unwrap();
        assert!(csv.starts_with("t,q0,q1,q2,q3,q4,q5,qd0"));
        let json: Value =
            serde_json::from_str(&fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
        assert_eq!(json["dof"], 6);
        // No temporary files are left behind.
        assert!(fs::read_dir(&dir).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .contains(".tmp-")));
        let mut bad = args(&dir, Method::Quintic, "q.csv");
        assert!(run(&bad)
            .unwrap_err()
            .to_string()
            .contains("exactly 2 waypoints"));
        bad.method = Method::Natural;
        bad.times = Some("0 1 1 2 3".into());
        assert!(run(&bad).is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
