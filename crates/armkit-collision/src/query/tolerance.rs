//! Tolerance verification: are two shapes closer than a distance? Exits at the first pair of
//! features found closer, so it is cheaper than a full distance query.

use nalgebra::Isometry3;

use super::check_poses;
use super::distance::distance_below;
use crate::error::{check_positive, Result};
use crate::shape::Shape;

/// Whether `a` at `pose_a` and `b` at `pose_b` (world frame) are closer than `tolerance` \[m\]
/// (finite, positive). Touching or overlapping shapes are closer than any tolerance.
pub fn within_distance(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    tolerance: f64,
) -> Result<bool> {
    check_poses(pose_a, pose_b)?;
    check_positive(tolerance, "tolerance")?;
    Ok(distance_below(a, pose_a, b, pose_b, tolerance, below(tolerance))?.is_some())
}

/// Largest float strictly below a positive finite `x`: stopping at `<= below(x)` is stopping
/// at the first value `< x`.
pub(crate) fn below(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}
