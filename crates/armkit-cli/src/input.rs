//! Parsing of command-line vectors, poses and case files.

use std::path::Path;

use anyhow::Context;
use armkit::spatial::{so3, Se3};
use nalgebra::{Matrix4, Vector3};
use serde_json::Value;

/// A mistake in the command line itself (exit status 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Parses a comma- or space-separated list of finite numbers (a leading minus is a sign: every
/// number-list flag is declared with `allow_hyphen_values`).
pub fn numbers(what: &str, text: &str) -> Result<Vec<f64>, UsageError> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(UsageError(format!("--{what}: '{s}' is not finite"))),
            Err(_) => Err(UsageError(format!("--{what}: '{s}' is not a number"))),
        })
        .collect()
}

/// Parses a list of exactly `n` numbers.
pub fn numbers_n(what: &str, text: &str, n: usize) -> Result<Vec<f64>, UsageError> {
    let v = numbers(what, text)?;
    if v.len() != n {
        return Err(UsageError(format!(
            "--{what} has {} values, expected {n}",
            v.len()
        )));
    }
    Ok(v)
}

/// A pose from "x,y,z,qw,qx,qy,qz" \[m, unit quaternion w first\] (the quaternion is normalised;
/// a zero quaternion is refused).
pub fn pose7(what: &str, text: &str) -> Result<Se3, UsageError> {
    let v = numbers_n(what, text, 7)?;
    let q = so3::quaternion_from_wxyz([v[3], v[4], v[5], v[6]])
        .map_err(|e| UsageError(format!("--{what}: {e}")))?;
    Ok(Se3::new(
        q.to_rotation_matrix().into_inner(),
        Vector3::new(v[0], v[1], v[2]),
    ))
}

/// A pose from the 16 numbers of a 4×4 homogeneous matrix, row-major \[m\] (rotation
/// orthonormal to 1e-6).
pub fn matrix16(what: &str, text: &str) -> Result<Se3, UsageError> {
    let v = numbers_n(what, text, 16)?;
    Se3::try_from_matrix(&Matrix4::from_row_slice(&v), 1e-6)
        .map_err(|e| UsageError(format!("--{what}: {e}")))
}

/// Reads a JSON array of case objects.
pub fn cases(path: &Path) -> anyhow::Result<Vec<Value>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read cases file {}", path.display()))?;
    let value: Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not valid JSON", path.display()))?;
    match value {
        Value::Array(items) => Ok(items),
        _ => anyhow::bail!("{} must hold a JSON array of cases", path.display()),
    }
}

/// A numeric array field of a case (`None` when absent).
pub fn case_vector(case: &Value, field: &str) -> anyhow::Result<Option<Vec<f64>>> {
    match case.get(field) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Array(items)) => items
            .iter()
            .map(|x| {
                x.as_f64()
                    .ok_or_else(|| anyhow::anyhow!("field '{field}' must hold numbers"))
            })
            .collect::<anyhow::Result<Vec<f64>>>()
            .map(Some),
        Some(_) => anyhow::bail!("field '{field}' must be an array of numbers"),
    }
}

/// A string field of a case.
pub fn case_string(case: &Value, field: &str) -> anyhow::Result<Option<String>> {
    match case.get(field) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(_) => anyhow::bail!("field '{field}' must be a string"),
    }
}
