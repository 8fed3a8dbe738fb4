//! The HTML report of `armkit demo --report DIR`: a stage table, PNG plots and the 3D viewer,
//! written into DIR atomically (built in a sibling directory, then swapped in).

use std::fmt::Display;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{ensure, Context, Result};

use crate::viewer::{write_viewer, ViewerData};

/// One row of the stage table.
#[derive(Clone, Debug, PartialEq)]
pub struct StageRow {
    /// Stage name, e.g. `planning`.
    pub stage: String,
    /// Whether the stage met its checks.
    pub ok: bool,
    /// Key figures as (name, formatted value with unit).
    pub figures: Vec<(String, String)>,
}

impl StageRow {
    /// A row without figures.
    pub fn new(stage: impl Into<String>, ok: bool) -> Self {
        Self {
            stage: stage.into(),
            ok,
            figures: Vec::new(),
        }
    }

    /// Adds a key figure, e.g. `.figure("max tracking error", format!("{:.2} mm", e * 1e3))`.
    pub fn figure(mut self, name: impl Into<String>, value: impl Display) -> Self {
        self.figures.push((name.into(), value.to_string()));
        self
    }
}

/// One labelled line of a plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(x, y)` points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (targets, ideal responses).
    pub dashed: bool,
}

/// A line plot written as a PNG next to `index.html`.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// File name inside the report directory, e.g. `joints.png`.
    pub file: String,
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

impl Plot {
    /// An empty plot; add lines with [`Plot::line`] and [`Plot::dashed`].
    pub fn new(
        file: impl Into<String>,
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
        }
    }

    /// Adds a solid line through `(x[k], y[k])`.
    pub fn line(self, label: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.with(label.into(), x, y, false)
    }

    /// Adds a dashed line (a target or an ideal response).
    pub fn dashed(self, label: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.with(label.into(), x, y, true)
    }

    /// One line per joint over time: `rows[k]` is the joint vector at `times[k]`, lines labelled
    /// `{prefix}1`, `{prefix}2`, …
    pub fn joints(
        file: impl Into<String>,
        title: impl Into<String>,
        y_label: impl Into<String>,
        prefix: &str,
        times: &[f64],
        rows: &[Vec<f64>],
    ) -> Self {
        let dof = rows.first().map_or(0, Vec::len);
        (0..dof).fold(Self::new(file, title, "time [s]", y_label), |plot, j| {
            let y: Vec<f64> = rows
                .iter()
                .map(|r| r.get(j).copied().unwrap_or(f64::NAN))
                .collect();
            plot.line(format!("{prefix}{}", j + 1), times, &y)
        })
    }

    fn with(mut self, label: String, x: &[f64], y: &[f64], dashed: bool) -> Self {
        let points = x.iter().zip(y).map(|(&x, &y)| (x, y)).collect();
        self.series.push(Series {
            label,
            points,
            dashed,
        });
        self
    }
}

/// Everything in a report.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Page heading.
    pub title: String,
    /// The stage table, in order.
    pub stages: Vec<StageRow>,
    /// Plots, shown in order below the table.
    pub plots: Vec<Plot>,
    /// The 3D viewer, written as `viewer.html` and embedded in an iframe.
    pub viewer: Option<ViewerData>,
}

/// Writes `index.html`, the plots and `viewer.html` into `dir`. The files are built in a sibling
/// temporary directory; `dir` is replaced only once they are all complete, so readers see the old
/// report or the new one, never a mix.
pub fn write_report(dir: &Path, report: &Report) -> Result<()> {
    for (k, plot) in report.plots.iter().enumerate() {
        ensure!(
            plot.file.len() > 4 && !plot.file.contains(['/', '\\']) && plot.file.ends_with(".png"),
            "plot file '{}' must be a plain .png file name",
            plot.file
        );
        ensure!(
            report.plots[..k].iter().all(|p| p.file != plot.file),
            "two plots are called '{}'",
            plot.file
        );
    }
    replace_dir(dir, |tmp| {
        for plot in &report.plots {
            draw_plot(&tmp.join(&plot.file), plot)
                .with_context(|| format!("plot {}", plot.file))?;
        }
        if let Some(viewer) = &report.viewer {
            write_viewer(&tmp.join("viewer.html"), viewer)?;
        }
        fs::write(tmp.join("index.html"), index_html(report))?;
        Ok(())
    })
}

/// Draws `plot` as a PNG at `path` (1000 × 500 px, embedded font).
pub fn draw_plot(path: &Path, plot: &Plot) -> Result<()> {
    use plotters::prelude::*;
    let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let points = || {
        plot.series
            .iter()
            .flat_map(|s| s.points.iter().filter(|p| finite(p)))
    };
    ensure!(
        points().next().is_some(),
        "plot '{}' has no finite points",
        plot.title
    );
    let bounds = |f: fn(&(f64, f64)) -> f64| {
        points()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let widen = |(lo, hi): (f64, f64), fraction: f64| {
        let pad = if hi > lo {
            fraction * (hi - lo)
        } else {
            0.5 * lo.abs().max(1.0)
        };
        (lo - pad, hi + pad)
    };
    let (x0, x1) = widen(bounds(|p| p.0), 0.0);
    let (y0, y1) = widen(bounds(|p| p.1), 0.05);

    crate::output::register_font();
    let root = BitMapBackend::new(path, (1000, 500)).into_drawing_area();
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&plot.title, ("sans-serif", 22))
            .margin(12)
            .margin_right(28)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(plot.x_label.as_str())
            .y_desc(plot.y_label.as_str())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (k, series) in plot.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let style = color.stroke_width(2);
            let pts: Vec<(f64, f64)> = series.points.iter().copied().filter(finite).collect();
            let drawn = if series.dashed {
                chart.draw_series(DashedLineSeries::new(pts, 10, 6, style))?
            } else {
                chart.draw_series(LineSeries::new(pts, style))?
            };
            let dashed = series.dashed;
            drawn.label(series.label.as_str()).legend(move |(x, y)| {
                let dash = |a, b| PathElement::new(vec![(x + a, y), (x + b, y)], style);
                // Two strokes with a gap for dashed lines, touching for solid ones.
                let gap = if dashed { 4 } else { 0 };
                EmptyElement::at((0, 0)) + dash(0, 9) + dash(9 + gap, 22)
            });
        }
        chart
            .configure_series_labels()
            .position(legend_corner(plot, (x0, x1), (y0, y1)))
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| anyhow::anyhow!("drawing {}: {e}", path.display()))
}

/// The corner of the plot area with the fewest data points under it, for the legend.
fn legend_corner(
    plot: &Plot,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> plotters::chart::SeriesLabelPosition {
    use plotters::chart::SeriesLabelPosition as P;
    // The legend box covers about this fraction of the width and, per line, of the height.
    let w = 0.2 * (x1 - x0);
    let h = (0.06 * plot.series.len() as f64 + 0.04).min(0.9) * (y1 - y0);
    let corners = [
        (P::UpperRight, x1 - w, x1, y1 - h, y1),
        (P::UpperLeft, x0, x0 + w, y1 - h, y1),
        (P::LowerRight, x1 - w, x1, y0, y0 + h),
        (P::LowerLeft, x0, x0 + w, y0, y0 + h),
    ];
    let covered = |&(_, xa, xb, ya, yb): &(P, f64, f64, f64, f64)| {
        plot.series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|&&(x, y)| x >= xa && x <= xb && y >= ya && y <= yb)
            .count()
    };
    let best = corners
        .iter()
        .min_by_key(|c| covered(c))
        .expect("four corners");
    best.0.clone()
}

/// Tableau 10: distinguishable line colours.
const PALETTE: [plotters::style::RGBColor; 10] = {
    use plotters::style::RGBColor as C;
    [
        C(31, 119, 180),
        C(255, 127, 14),
        C(44, 160, 44),
        C(214, 39, 40),
        C(148, 103, 189),
        C(140, 86, 75),
        C(227, 119, 194),
        C(127, 127, 127),
        C(188, 189, 34),
        C(23, 190, 207),
    ]
};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn index_html(report: &Report) -> String {
    let title = escape(&report.title);
    let mut rows = String::new();
    for s in &report.stages {
        let figures = s
            .figures
            .iter()
            .map(|(k, v)| format!("{}: <b>{}</b>", escape(k), escape(v)))
            .collect::<Vec<_>>()
            .join("<br>");
        let (class, status) = if s.ok {
            ("ok", "ok")
        } else {
            ("fail", "FAILED")
        };
        rows.push_str(&format!(
            "<tr><td>{}</td><td class=\"{class}\">{status}</td><td>{figures}</td></tr>\n",
            escape(&s.stage)
        ));
    }
    let plots: String = report
        .plots
        .iter()
        .map(|p| {
            format!(
                "<figure><img src=\"{}\" alt=\"{}\" width=\"1000\" height=\"500\"></figure>\n",
                escape(&p.file),
                escape(&p.title)
            )
        })
        .collect();
    let viewer = if report.viewer.is_some() {
        "<h2>3D view</h2>\n<p><a href=\"viewer.html\">Open the viewer on its own page</a> \
         (drag to turn, shift-drag to pan, wheel to zoom).</p>\n\
         <iframe src=\"viewer.html\" title=\"3D viewer\"></iframe>\n"
    } else {
        ""
    };
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
  body {{ font: 15px system-ui, sans-serif; margin: 24px auto; max-width: 1040px; color: #222; }}
  table {{ border-collapse: collapse; width: 100%; }}
  th, td {{ border: 1px solid #ccc; padding: 6px 10px; text-align: left; vertical-align: top; }}
  th {{ background: #f0f2f5; }}
  .ok {{ color: #1b7f3b; font-weight: bold; }}
  .fail {{ color: #c62828; font-weight: bold; }}
  figure {{ margin: 16px 0; }}
  img {{ max-width: 100%; height: auto; border: 1px solid #ddd; }}
  iframe {{ width: 100%; height: 600px; border: 1px solid #ccc; }}
</style>
</head>
<body>
<h1>{title}</h1>
<h2>Stages</h2>
<table>
<tr><th>stage</th><th>status</th><th>key figures</th></tr>
{rows}</table>
{plots_heading}{plots}{viewer}</body>
</html>
"#,
        plots_heading = if report.plots.is_empty() {
            ""
        } else {
            "<h2>Plots</h2>\n"
        },
    )
}

/// Builds a new directory with `build` next to `dir`, then swaps it in: the old `dir` is renamed
/// aside, the new one renamed to `dir`, and the old one deleted.
fn replace_dir(dir: &Path, build: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = dir
        .file_name()
        .context("report directory has no name")?
        .to_string_lossy()
        .into_owned();
    ensure!(
        !dir.exists() || dir.is_dir(),
        "{} exists and is not a directory",
        dir.display()
    );
    fs::create_dir_all(parent).with_context(|| format!("creating {}", parent.display()))?;
    let sibling =
        |what: &str| -> PathBuf { parent.join(format!(".{name}.{what}-{}", std::process::id())) };
    let (tmp, old) = (sibling("tmp"), sibling("old"));
    let _ = fs::remove_dir_all(&tmp);
    fs::create_dir(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let built = build(&tmp).and_then(|()| sync_dir(&tmp));
    if let Err(e) = built {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if dir.exists() {
        let _ = fs::remove_dir_all(&old);
        fs::rename(dir, &old).with_context(|| format!("moving {} aside", dir.display()))?;
        if let Err(e) = fs::rename(&tmp, dir) {
            let _ = fs::rename(&old, dir);
            let _ = fs::remove_dir_all(&tmp);
            return Err(e).with_context(|| format!("renaming the new report to {}", dir.display()));
        }
        fs::remove_dir_all(&old).with_context(|| format!("removing {}", old.display()))?;
    } else {
        fs::rename(&tmp, dir).with_context(|| format!("renaming to {}", dir.display()))?;
    }
    Ok(())
}

/// Flushes every file of `dir` to disk.
fn sync_dir(dir: &Path) -> Result<()> {
    for entry in fs::read_dir(dir)? {
        fs::File::open(entry?.path())?.sync_all()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewer::ViewerData;
    use armkit::trajectory::interpolate_waypoints;

    fn sample_report() -> Report {
        let model = armkit::model::presets::preset("ur5e").unwrap();
        let waypoints = vec![
            vec![0.0, -1.2, 1.4, -0.3, 1.2, 0.0],
            vec![0.6, -0.9, 1.0, -0.6, 1.0, 0.8],
        ];
        let frames = interpolate_waypoints(&waypoints, 20);
        let times: Vec<f64> = (0..frames.len()).map(|k| k as f64 * 0.05).collect();
        let target: Vec<f64> = times.iter().map(|_| 10.0).collect();
        let force: Vec<f64> = times
            .iter()
            .map(|t| 10.0 * (1.0 - (-5.0 * t).exp()))
            .collect();
        Report {
            title: "armkit demo <ur5e>".into(),
            stages: vec![
                StageRow::new("kinematics", true).figure("manipulability", 0.0123),
                StageRow::new("force control", false).figure("max force error", "1.2 N"),
            ],
            plots: vec![
                Plot::joints(
                    "joints.png",
                    "Joint positions",
                    "q [rad]",
                    "q",
                    &times,
                    &frames,
                ),
                Plot::new("force.png", "Contact force", "time [s]", "force [N]")
                    .line("measured", &times, &force)
                    .dashed("target", &times, &target),
            ],
            viewer: Some(ViewerData::new(&model, &frames, 1.0 / 30.0).unwrap()),
        }
    }

    #[test]
    fn writes_and_replaces_a_report_directory() {
        let parent =
            std::env::temp_dir().join(format!("armkit-report-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&parent);
        let dir = parent.join("report");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("stale.txt"), "old").unwrap();
        let report = sample_report();
        write_report(&dir, &report).unwrap();

        let index = fs::read_to_string(dir.join("index.html")).unwrap();
        assert!(index.contains("armkit demo &lt;ur5e&gt;"));
        assert!(index.contains("<td>force control</td><td class=\"fail\">FAILED</td>"));
        assert!(index.contains("manipulability: <b>0.0123</b>"));
        assert!(index.contains("src=\"joints.png\"") && index.contains("src=\"force.png\""));
        assert!(index.contains("<iframe src=\"viewer.html\""));
        for png in ["joints.png", "force.png"] {
            let bytes = fs::read(dir.join(png)).unwrap();
            assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{png} is a PNG");
            assert!(bytes.len() > 10_000, "{png} has content");
        }
        let viewer = fs::read_to_string(dir.join("viewer.html")).unwrap();
        let json = crate::viewer::tests::embedded_json(&viewer);
        assert_eq!(json["poses"].as_array().unwrap().len(), 21);
        assert!(
            !dir.join("stale.txt").exists(),
            "the old directory was replaced"
        );

        // A failing build leaves the previous report untouched.
        let mut bad = report.clone();
        bad.plots.push(Plot::new("empty.png", "Empty", "x", "y"));
        assert!(write_report(&dir, &bad).is_err());
        bad.plots[2] = bad.plots[0].clone();
        assert!(write_report(&dir, &bad).is_err(), "duplicate file names");
        assert!(dir.join("index.html").exists() && !dir.join("empty.png").exists());
        let names: Vec<_> = fs::read_dir(&parent)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("report")],
            "no temporary leftovers"
        );
        fs::remove_dir_all(&parent).unwrap();
    }
}
