//! JSON shapes shared by the commands, and atomic file output.

use std::path::Path;

use std::fs;
use std::io::Write;

use anyhow::Context;
use armkit::spatial::{so3, Se3};
use serde_json::{json, Value};

/// `{"matrix" (row-major), "position", "quaternion_wxyz"}` of a pose.
pub fn pose(t: &Se3) -> Value {
    json!({
        "matrix": t.to_rows(),
        "position": [t.translation.x, t.translation.y, t.translation.z],
        "quaternion_wxyz": so3::quaternion_to_wxyz(&t.quaternion()),
    })
}

/// A matrix as a list of rows.
pub fn rows<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::storage::Storage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Value {
    Value::from(
        (0..m.nrows())
            .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect::<Vec<f64>>())
            .collect::<Vec<_>>(),
    )
}

/// Writes `bytes` to a temporary file in the target's directory, syncs it and renames it over
/// `path`, so readers never see a partial file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .context("output path has no file name")?
        .to_string_lossy();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| -> anyhow::Result<()> {
        let mut f =
            fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// DejaVu Sans (Bitstream Vera licence, `assets/LICENSE_DEJAVU`), embedded so that plots have
/// readable labels on machines without system fonts.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the embedded font as plotters' "sans-serif", once.
pub fn register_font() {
    static DONE: std::sync::Once = std::sync::Once::new();
    DONE.call_once(|| {
        // The embedded font is a valid TrueType file, so registration cannot fail.
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT);
    });
}
