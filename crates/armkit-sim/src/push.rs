//! Scripted external forces: a hand pushing the tool.

use nalgebra::Vector3;

/// A force and torque applied at the tool point, in world axes, with a trapezoidal profile:
/// zero before `start`, a linear ramp over `ramp`, held, ramped down to zero at
/// `start + duration`. `ramp = 0` gives a step; `duration = ∞` holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScriptedForce {
    /// Start time \[s\].
    pub start: f64,
    /// Total duration, ramps included \[s\].
    pub duration: f64,
    /// Ramp time at each end \[s\].
    pub ramp: f64,
    /// Peak force, world axes \[N\].
    pub force: Vector3<f64>,
    /// Peak torque, world axes [N·m].
    pub torque: Vector3<f64>,
}

impl ScriptedForce {
    /// A force step of `force` \[N\] at `start` \[s\], held.
    pub fn step(start: f64, force: Vector3<f64>) -> Self {
        Self {
            start,
            duration: f64::INFINITY,
            ramp: 0.0,
            force,
            torque: Vector3::zeros(),
        }
    }

    /// The profile's scale in [0, 1] at time `t` \[s\].
    pub fn scale(&self, t: f64) -> f64 {
        let s = t - self.start;
        let end = self.duration;
        if s < 0.0 || s >= end {
            return 0.0;
        }
        if self.ramp <= 0.0 {
            return 1.0;
        }
        (s / self.ramp).min((end - s) / self.ramp).min(1.0)
    }
}
