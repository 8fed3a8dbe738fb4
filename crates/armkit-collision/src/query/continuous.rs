//! Continuous collision: time of first contact along a motion, by conservative advancement
//! (it never steps past a contact, so it cannot tunnel through thin shapes).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use super::check_poses;
use super::distance::distance_below;
use crate::error::{check_positive, Result};
use crate::shape::Shape;

/// A rigid motion over t ∈ [0, 1]: translation linear, rotation
/// R(t) = R0·exp(t·log(R0ᵀ·R1)) (constant angular velocity about a fixed axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseMotion {
    /// Pose at t = 0, world frame.
    pub start: Isometry3<f64>,
    /// Pose at t = 1, world frame.
    pub end: Isometry3<f64>,
}

impl PoseMotion {
    /// Pose at time `t` ∈ [0, 1].
    pub fn at(&self, t: f64) -> Isometry3<f64> {
        let r0 = self.start.rotation;
        let rel = r0.inverse() * self.end.rotation;
        let r = r0 * UnitQuaternion::from_scaled_axis(rel.scaled_axis() * t);
        let p = self
            .start
            .translation
            .vector
            .lerp(&self.end.translation.vector, t);
        Isometry3::from_parts(Translation3::from(p), r)
    }

    /// Upper bound on the speed [m per unit t] of any point within `radius` \[m\] of the moving
    /// frame's origin: |Δp| + θ·radius.
    pub fn speed_bound(&self, radius: f64) -> f64 {
        let dp = (self.end.translation.vector - self.start.translation.vector).norm();
        let theta = (self.start.rotation.inverse() * self.end.rotation).angle();
        dp + theta * radius
    }
}

/// Options of conservative advancement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousOptions {
    /// Distance \[m\] at which the shapes count as in contact; the reported time is when the
    /// distance first drops to this (so slightly before the exact contact).
    pub tolerance: f64,
    /// Most advancement steps; if exhausted the current time is reported as a contact
    /// (conservative: never a missed contact).
    pub max_iterations: usize,
}

impl Default for ContinuousOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 10_000,
        }
    }
}

/// Time t ∈ [0, 1] of first contact between `a` moving along `motion_a` and `b` fixed at
/// `pose_b`, or `None` if they never come within `options.tolerance`.
pub fn time_of_contact(
    a: &Shape,
    motion_a: &PoseMotion,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    options: &ContinuousOptions,
) -> Result<Option<f64>> {
    check_poses(&motion_a.start, pose_b)?;
    check_poses(&motion_a.end, pose_b)?;
    check_positive(options.tolerance, "continuous tolerance")?;
    let speed = motion_a.speed_bound(a.bounding_radius());
    advance(options, |t| {
        let pose = motion_a.at(t);
        let d = distance_below(a, &pose, b, pose_b, f64::INFINITY, f64::NEG_INFINITY)?
            .map_or(0.0, |r| r.distance);
        Ok((d > options.tolerance).then(|| d / speed))
    })
}

/// Conservative advancement driver: `safe_step(t)` returns `None` at a contact, or a step in t
/// that is guaranteed contact-free (distance over speed bound; may be infinite).
pub(crate) fn advance(
    options: &ContinuousOptions,
    mut safe_step: impl FnMut(f64) -> Result<Option<f64>>,
) -> Result<Option<f64>> {
    let mut t = 0.0;
    for _ in 0..options.max_iterations {
        match safe_step(t)? {
            None => return Ok(Some(t)),
            Some(dt) => {
                t += dt;
                // NaN (0/0 cannot happen: a step is only taken when distance > tolerance) or
                // past the end: no contact in [0, 1].
                if t.is_nan() || t > 1.0 {
                    return Ok(None);
                }
            }
        }
    }
    Ok(Some(t))
}
