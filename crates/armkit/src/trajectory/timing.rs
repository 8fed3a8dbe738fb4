//! Shortest uniform time scaling of a cubic spline under per-joint limits.
//!
//! Algorithm: traversing `q(t)` as `q(t/λ)` divides velocity by `λ`, acceleration by `λ²` and
//! jerk by `λ³`, so the smallest admissible factor is
//! `λ = max(ρ_v, √ρ_a, ∛ρ_j)` with `ρ` the largest ratio |derivative| / limit of the unscaled
//! spline. For a cubic spline these maxima are exact: on each segment the velocity is quadratic
//! (extremum at the zero of the linear acceleration, or at the knots), the acceleration is linear
//! (extremum at the knots) and the jerk is constant. (Uniform time scaling, e.g. K. M. Lynch and
//! F. C. Park, *Modern Robotics*, 2017, §9.4.)

use super::cubic::CubicSpline;
use super::{JointLimits, TrajectoryError};

/// Result of [`uniform_time_scaling`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct UniformScaling {
    /// Factor `λ` by which time is stretched (`< 1` speeds up).
    pub factor: f64,
    /// Largest |velocity| / limit of the input spline.
    pub velocity_ratio: f64,
    /// Largest |acceleration| / limit of the input spline.
    pub acceleration_ratio: f64,
    /// Largest |jerk| / limit of the input spline (0 without jerk limits).
    pub jerk_ratio: f64,
    /// The scaled spline; its tightest limit ratio is exactly 1.
    pub spline: CubicSpline,
}

/// Finds the shortest uniform time scaling of `spline` that respects `limits` (velocity,
/// acceleration and, if present, jerk per joint).
pub fn uniform_time_scaling(
    spline: &CubicSpline,
    limits: &JointLimits,
) -> Result<UniformScaling, TrajectoryError> {
    let dof = spline.dof();
    limits.validate(dof)?;
    let knots = spline.knots();
    let (mut rv, mut ra, mut rj) = (0.0f64, 0.0f64, 0.0f64);
    let mut p = vec![0.0; dof];
    let mut v0 = vec![0.0; dof];
    let mut a0 = vec![0.0; dof];
    let mut jk = vec![0.0; dof];
    let mut v1 = vec![0.0; dof];
    let mut a1 = vec![0.0; dof];
    let mut vs = vec![0.0; dof];
    let mut scratch = vec![0.0; dof];
    for i in 0..knots.len() - 1 {
        let (ta, tb) = (knots[i], knots[i + 1]);
        spline.eval(ta, &mut p, &mut v0, &mut a0, &mut jk);
        spline.eval(tb, &mut p, &mut v1, &mut a1, &mut scratch);
        // Jerk on the segment is constant; evaluate in the middle to be inside the segment.
        spline.eval(0.5 * (ta + tb), &mut p, &mut vs, &mut scratch, &mut jk);
        // `eval(tb)` already sits on the next segment for the acceleration; both sides of a knot
        // are equal (C²), so knot values are exact.
        for j in 0..dof {
            let vmax = limits.max_velocity[j];
            let amax = limits.max_acceleration[j];
            rv = rv.max(v0[j].abs() / vmax).max(v1[j].abs() / vmax);
            ra = ra.max(a0[j].abs() / amax).max(a1[j].abs() / amax);
            if let Some(jm) = &limits.max_jerk {
                rj = rj.max(jk[j].abs() / jm[j]);
            }
            // Stationary point of the velocity: a(t) = a0 + jk (t - ta) = 0.
            if jk[j] != 0.0 {
                let ts = ta - a0[j] / jk[j];
                if ts > ta && ts < tb {
                    let vstat = v0[j] - 0.5 * a0[j] * a0[j] / jk[j];
                    rv = rv.max(vstat.abs() / vmax);
                }
            }
        }
    }
    let factor = rv.max(ra.sqrt()).max(rj.cbrt());
    if !(factor.is_finite() && factor > 0.0) {
        return Err(TrajectoryError::DegenerateGeometry {
            reason: "the spline does not move",
        });
    }
    let scaled = spline.time_scaled(factor)?;
    Ok(UniformScaling {
        factor,
        velocity_ratio: rv,
        acceleration_ratio: ra,
        jerk_ratio: rj,
        spline: scaled,
    })
}
