//! The closed-form step response of the mass–damper–spring `m·ẍ + d·ẋ + k·x = f` from rest,
//! and the step metrics (overshoot, 2 % settling time, final value) of a response.

use serde::Serialize;

/// Metrics of a step response.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepMetrics {
    /// Peak overshoot as a fraction of the final value.
    pub overshoot: f64,
    /// Last time the response is outside the ±2 % band around the ideal final value \[s\].
    pub settling_time: f64,
    /// Final value \[m\] (for `k = 0`: the final velocity [m/s]).
    pub final_value: f64,
}

/// `x(t)` \[m\] of the ideal response to a force step `f` \[N\] at `t = 0`, from rest.
pub fn ideal_displacement(m: f64, d: f64, k: f64, f: f64, t: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    if k == 0.0 {
        let tau = m / d;
        return f / d * (t - tau * (1.0 - (-t / tau).exp()));
    }
    let xs = f / k;
    let w = (k / m).sqrt();
    let z = d / (2.0 * (m * k).sqrt());
    if (z - 1.0).abs() < 1e-9 {
        xs * (1.0 - (-w * t).exp() * (1.0 + w * t))
    } else if z < 1.0 {
        let r = (1.0 - z * z).sqrt();
        let wd = w * r;
        xs * (1.0 - (-z * w * t).exp() * ((wd * t).cos() + z / r * (wd * t).sin()))
    } else {
        let r = (z * z - 1.0).sqrt();
        let s1 = -w * (z - r);
        let s2 = -w * (z + r);
        xs * (1.0 + (s2 * (s1 * t).exp() - s1 * (s2 * t).exp()) / (s1 - s2))
    }
}

/// `ẋ(t)` [m/s] of the ideal response for `k = 0`: `f/d·(1 − e^{−d·t/m})`.
pub fn ideal_velocity_zero_stiffness(m: f64, d: f64, f: f64, t: f64) -> f64 {
    if t <= 0.0 {
        0.0
    } else {
        f / d * (1.0 - (-d * t / m).exp())
    }
}

/// Metrics of samples `(t, x)` (times from the step) against the band ±2 % of `target`.
pub fn metrics(samples: &[(f64, f64)], target: f64) -> StepMetrics {
    let peak = samples
        .iter()
        .map(|s| s.1 * target.signum())
        .fold(f64::NEG_INFINITY, f64::max);
    let band = 0.02 * target.abs();
    let settling_time = samples
        .iter()
        .rev()
        .find(|s| (s.1 - target).abs() > band)
        .map_or(0.0, |s| s.0);
    // Final value: mean over the last 5 % of the samples.
    let tail = (samples.len() / 20).max(1);
    let final_value = samples[samples.len() - tail..]
        .iter()
        .map(|s| s.1)
        .sum::<f64>()
        / tail as f64;
    StepMetrics {
        overshoot: ((peak - target.abs()) / target.abs()).max(0.0),
        settling_time,
        final_value,
    }
}

/// Metrics of the ideal response sampled every `dt` \[s\] up to `horizon` \[s\].
pub fn ideal_metrics(m: f64, d: f64, k: f64, f: f64, horizon: f64, dt: f64) -> StepMetrics {
    let n = (horizon / dt).ceil() as usize;
    let samples: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let t = i as f64 * dt;
            (t, ideal_displacement(m, d, k, f, t))
        })
        .collect();
    let mut out = metrics(&samples, f / k);
    out.final_value = f / k;
    out
}
