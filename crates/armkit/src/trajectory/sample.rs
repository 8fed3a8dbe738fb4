//! Sampling: the [`Trajectory`] trait, allocation-free evaluation into a [`JointSample`],
//! fixed-rate sampling (e.g. 1 kHz) into a table, and linear interpolation of joint paths
//! (display frames along waypoints, a timed log resampled at another rate).

use super::{JointLimits, TrajectoryError};

/// Joint state at one instant, owned by the caller and reused between samples so that sampling
/// allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSample {
    /// Joint positions \[rad\].
    pub position: Vec<f64>,
    /// Joint velocities [rad/s].
    pub velocity: Vec<f64>,
    /// Joint accelerations [rad/s²].
    pub acceleration: Vec<f64>,
    /// Joint jerks [rad/s³].
    pub jerk: Vec<f64>,
}

impl JointSample {
    /// Zeroed buffers for `dof` joints (the only allocation).
    pub fn new(dof: usize) -> Self {
        Self {
            position: vec![0.0; dof],
            velocity: vec![0.0; dof],
            acceleration: vec![0.0; dof],
            jerk: vec![0.0; dof],
        }
    }

    /// Fails unless all four buffers have length `dof`.
    pub(crate) fn check(&self, dof: usize) -> Result<(), TrajectoryError> {
        for (what, len) in [
            ("sample.position", self.position.len()),
            ("sample.velocity", self.velocity.len()),
            ("sample.acceleration", self.acceleration.len()),
            ("sample.jerk", self.jerk.len()),
        ] {
            if len != dof {
                return Err(TrajectoryError::DimensionMismatch {
                    what,
                    expected: dof,
                    got: len,
                });
            }
        }
        Ok(())
    }
}

/// A time-parameterised joint trajectory.
pub trait Trajectory {
    /// Number of joints.
    fn dof(&self) -> usize;
    /// Time of the first state \[s\].
    fn start_time(&self) -> f64;
    /// Length in time \[s\].
    fn duration(&self) -> f64;
    /// Evaluates position, velocity, acceleration and jerk at time `t` \[s\] into `out` without
    /// allocating. `t` outside `[start_time, start_time + duration]` is clamped to that interval
    /// (the state at the end point, with its velocity). Fails on a buffer-length mismatch or NaN `t`.
    fn sample_into(&self, t: f64, out: &mut JointSample) -> Result<(), TrajectoryError>;
}

/// Trajectory sampled at a fixed rate: row `k` is time `times[k]`; per-quantity data is row-major
/// `[k * dof + joint]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrajectory {
    /// Number of joints.
    pub dof: usize,
    /// Sample times \[s\].
    pub times: Vec<f64>,
    /// Positions \[rad\].
    pub position: Vec<f64>,
    /// Velocities [rad/s].
    pub velocity: Vec<f64>,
    /// Accelerations [rad/s²].
    pub acceleration: Vec<f64>,
    /// Jerks [rad/s³].
    pub jerk: Vec<f64>,
}

impl SampledTrajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
}

/// Samples `traj` at `rate` \[Hz\] from its start time, at `t_k = start + k / rate`, always including
/// the end time as the last sample.
pub fn sample_fixed_rate<T: Trajectory + ?Sized>(
    traj: &T,
    rate: f64,
) -> Result<SampledTrajectory, TrajectoryError> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(TrajectoryError::InvalidParameter {
            what: "rate",
            value: rate,
        });
    }
    let dof = traj.dof();
    let t0 = traj.start_time();
    let duration = traj.duration();
    let steps = (duration * rate).floor() as usize;
    let mut times: Vec<f64> = (0..=steps).map(|k| t0 + k as f64 / rate).collect();
    if times.last().is_some_and(|&t| t < t0 + duration - 1e-12) {
        times.push(t0 + duration);
    }
    let n = times.len();
    let mut out = SampledTrajectory {
        dof,
        times,
        position: Vec::with_capacity(n * dof),
        velocity: Vec::with_capacity(n * dof),
        acceleration: Vec::with_capacity(n * dof),
        jerk: Vec::with_capacity(n * dof),
    };
    let mut s = JointSample::new(dof);
    for k in 0..n {
        traj.sample_into(out.times[k], &mut s)?;
        out.position.extend_from_slice(&s.position);
        out.velocity.extend_from_slice(&s.velocity);
        out.acceleration.extend_from_slice(&s.acceleration);
        out.jerk.extend_from_slice(&s.jerk);
    }
    Ok(out)
}

/// Largest ratios |value| / limit over all samples and joints (dimensionless; ≤ 1 means within
/// the limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitRatios {
    /// max |q̇_j| / v_max_j.
    pub velocity: f64,
    /// max |q̈_j| / a_max_j.
    pub acceleration: f64,
    /// max |q⃛_j| / j_max_j, or 0 when the limits carry no jerk limit.
    pub jerk: f64,
}

/// Computes [`LimitRatios`] of a sampled trajectory.
pub fn max_limit_ratios(
    samples: &SampledTrajectory,
    limits: &JointLimits,
) -> Result<LimitRatios, TrajectoryError> {
    limits.validate(samples.dof)?;
    let dof = samples.dof;
    let mut r = LimitRatios {
        velocity: 0.0,
        acceleration: 0.0,
        jerk: 0.0,
    };
    for k in 0..samples.len() {
        for j in 0..dof {
            let idx = k * dof + j;
            r.velocity = r
                .velocity
                .max(samples.velocity[idx].abs() / limits.max_velocity[j]);
            r.acceleration = r
                .acceleration
                .max(samples.acceleration[idx].abs() / limits.max_acceleration[j]);
            if let Some(jm) = &limits.max_jerk {
                r.jerk = r.jerk.max(samples.jerk[idx].abs() / jm[j]);
            }
        }
    }
    Ok(r)
}

/// Frames along a joint path: linear interpolation with `per_segment` frames per segment
/// (at least one), ending exactly on the last waypoint. Positions \[rad or m\].
pub fn interpolate_waypoints(waypoints: &[Vec<f64>], per_segment: usize) -> Vec<Vec<f64>> {
    let n = per_segment.max(1);
    let mut out: Vec<Vec<f64>> = Vec::new();
    for pair in waypoints.windows(2) {
        for k in 0..n {
            let s = k as f64 / n as f64;
            out.push(
                pair[0]
                    .iter()
                    .zip(&pair[1])
                    .map(|(a, b)| a + s * (b - a))
                    .collect(),
            );
        }
    }
    out.extend(waypoints.last().cloned());
    out
}

/// Resamples a timed joint path (`times` \[s\] non-decreasing, one configuration each) at
/// `rate` \[Hz\] by linear interpolation, from the first time to the last, e.g. a 1 kHz
/// simulation log down to 30 display frames per second.
pub fn resample_linear(
    times: &[f64],
    qs: &[Vec<f64>],
    rate: f64,
) -> Result<Vec<Vec<f64>>, TrajectoryError> {
    if qs.is_empty() {
        return Err(TrajectoryError::TooFewWaypoints { got: 0, min: 1 });
    }
    if times.len() != qs.len() {
        return Err(TrajectoryError::DimensionMismatch {
            what: "times",
            expected: qs.len(),
            got: times.len(),
        });
    }
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(TrajectoryError::InvalidParameter {
            what: "rate",
            value: rate,
        });
    }
    if let Some(index) = times.iter().position(|t| !t.is_finite()) {
        return Err(TrajectoryError::NonFinite {
            what: "times",
            index,
        });
    }
    if let Some(k) = times.windows(2).position(|w| w[1] < w[0]) {
        return Err(TrajectoryError::DecreasingTimes {
            index: k + 1,
            previous: times[k],
            value: times[k + 1],
        });
    }
    let (t0, t1) = (times[0], times[times.len() - 1]);
    let count = ((t1 - t0) * rate).floor() as usize + 1;
    let mut i = 0;
    Ok((0..count)
        .map(|k| {
            let t = t0 + k as f64 / rate;
            while i + 2 < times.len() && times[i + 1] < t {
                i += 1;
            }
            let j = (i + 1).min(times.len() - 1);
            let span = times[j] - times[i];
            let s = if span > 0.0 {
                ((t - times[i]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            qs[i]
                .iter()
                .zip(&qs[j])
                .map(|(a, b)| a + s * (b - a))
                .collect()
        })
        .collect())
}
