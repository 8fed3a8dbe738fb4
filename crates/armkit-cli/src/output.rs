//! JSON shapes shared by the commands, and atomic file output.

use std::path::Path;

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

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, then a rename,
/// so a reader never sees a half-written file and a failure leaves the old file intact.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file path", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot replace {}", path.display())
    })
}
