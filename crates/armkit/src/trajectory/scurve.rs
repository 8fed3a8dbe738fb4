//! Jerk-limited ("S-curve", double-S) rest-to-rest motion, time-synchronised across joints.
//!
//! Algorithm: the seven-segment double-S velocity profile with zero boundary velocities and
//! accelerations of L. Biagiotti and C. Melchiorri, *Trajectory Planning for Automatic Machines
//! and Robots*, Springer 2008, §3.4 (eqs. 3.30a–3.33): per joint, with distance `D`, limits
//! `v, a, j`: if `v j ≥ a²`, `T_j = a/j`, `T_a = T_j + v/a`, otherwise `T_j = √(v/j)`,
//! `T_a = 2T_j`; cruise `T_v = D/v - T_a`; when `T_v < 0` the maximum velocity is not reached and
//! `T_v = 0`, `T_j = a/j`, `T_a = T_j/2 + √((T_j/2)² + D/a)` if `D ≥ 2a³/j²`, else
//! `T_j = ∛(D/(2j))`, `T_a = 2T_j`. Deceleration mirrors acceleration; duration `2T_a + T_v`.
//!
//! Time synchronisation: the slowest joint sets the duration `T`; every other joint's profile is
//! uniformly stretched to `T` (`q_k(t) = p_k(t T_k / T)`), which scales its velocity, acceleration
//! and jerk by `κ, κ², κ³` with `κ = T_k/T ≤ 1`, so all limits still hold and all joints start
//! and stop together.

use super::sample::{JointSample, Trajectory};
use super::{check_vector, flatten_waypoints, JointLimits, TrajectoryError};

/// Double-S profile of one joint for a non-negative distance; see the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScurveProfile {
    /// Distance to travel \[rad\] (≥ 0).
    pub distance: f64,
    /// Duration of each constant-jerk phase \[s\].
    pub jerk_time: f64,
    /// Duration of the acceleration phase \[s\].
    pub acceleration_time: f64,
    /// Duration of the constant-velocity phase \[s\].
    pub cruise_time: f64,
    /// Jerk used [rad/s³].
    pub jerk: f64,
    /// Peak acceleration reached [rad/s²].
    pub peak_acceleration: f64,
    /// Peak velocity reached [rad/s].
    pub peak_velocity: f64,
}

impl ScurveProfile {
    /// Minimum-time profile for `distance` \[rad\] (≥ 0) under `max_velocity` [rad/s],
    /// `max_acceleration` [rad/s²] and `max_jerk` [rad/s³] (all > 0, checked by the caller).
    pub fn new(distance: f64, max_velocity: f64, max_acceleration: f64, max_jerk: f64) -> Self {
        let (d, v, a, j) = (distance.abs(), max_velocity, max_acceleration, max_jerk);
        if d == 0.0 {
            return Self {
                distance: 0.0,
                jerk_time: 0.0,
                acceleration_time: 0.0,
                cruise_time: 0.0,
                jerk: j,
                peak_acceleration: 0.0,
                peak_velocity: 0.0,
            };
        }
        let (mut tj, mut ta) = if v * j >= a * a {
            (a / j, a / j + v / a)
        } else {
            ((v / j).sqrt(), 2.0 * (v / j).sqrt())
        };
        let mut tv = d / v - ta;
        if tv < 0.0 {
            tv = 0.0;
            if d >= 2.0 * a * a * a / (j * j) {
                tj = a / j;
                ta = 0.5 * tj + ((0.5 * tj).powi(2) + d / a).sqrt();
            } else {
                tj = (d / (2.0 * j)).cbrt();
                ta = 2.0 * tj;
            }
        }
        let alim = j * tj;
        let vlim = (ta - tj) * alim;
        Self {
            distance: d,
            jerk_time: tj,
            acceleration_time: ta,
            cruise_time: tv.max(0.0),
            jerk: j,
            peak_acceleration: alim,
            peak_velocity: vlim,
        }
    }

    /// Duration \[s\].
    pub fn duration(&self) -> f64 {
        2.0 * self.acceleration_time + self.cruise_time
    }

    /// Displacement, velocity, acceleration and jerk at local time `t` \[s\] (clamped).
    pub fn eval(&self, t: f64) -> [f64; 4] {
        let total = self.duration();
        if total == 0.0 {
            return [0.0; 4];
        }
        let t = t.clamp(0.0, total);
        let ta = self.acceleration_time;
        if t <= ta {
            self.eval_acc(t)
        } else if t <= ta + self.cruise_time {
            let [p, v, _, _] = self.eval_acc(ta);
            [p + v * (t - ta), v, 0.0, 0.0]
        } else {
            let [p, v, a, j] = self.eval_acc(total - t);
            [self.distance - p, v, -a, j]
        }
    }

    /// Acceleration phase, `0 ≤ t ≤ T_a`.
    fn eval_acc(&self, t: f64) -> [f64; 4] {
        let (tj, ta, j) = (self.jerk_time, self.acceleration_time, self.jerk);
        let (alim, vlim) = (self.peak_acceleration, self.peak_velocity);
        if t < tj {
            [j * t * t * t / 6.0, 0.5 * j * t * t, j * t, j]
        } else if t < ta - tj {
            [
                alim / 6.0 * (3.0 * t * t - 3.0 * tj * t + tj * tj),
                alim * (t - 0.5 * tj),
                alim,
                0.0,
            ]
        } else {
            let r = ta - t;
            [
                vlim * ta * 0.5 - vlim * r + j * r * r * r / 6.0,
                vlim - 0.5 * j * r * r,
                j * r,
                -j,
            ]
        }
    }
}

/// One synchronised rest-to-rest move.
#[derive(Debug, Clone, PartialEq)]
struct Move {
    start_time: f64,
    duration: f64,
    /// Start positions [rad].
    start: Vec<f64>,
    /// Direction sign per joint.
    sign: Vec<f64>,
    /// Per-joint profile and its stretch `κ = T_k / T`.
    profiles: Vec<(ScurveProfile, f64)>,
}

/// Sequence of synchronised S-curve moves, at rest at every waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct ScurveTrajectory {
    dof: usize,
    moves: Vec<Move>,
    /// Start time of each move, for the segment search [s].
    starts: Vec<f64>,
    end: Vec<f64>,
}

impl ScurveTrajectory {
    /// Rest-to-rest move from `start` to `end` \[rad\]; `limits` must include jerk limits.
    pub fn point_to_point(
        start: &[f64],
        end: &[f64],
        limits: &JointLimits,
    ) -> Result<Self, TrajectoryError> {
        Self::through_waypoints(&[start, end], limits)
    }

    /// Straight joint-space moves through all `waypoints`, stopping at each (suits a planner's
    /// piecewise-linear path: the motion stays on the checked segments). Zero-length moves are
    /// skipped.
    pub fn through_waypoints<W: AsRef<[f64]>>(
        waypoints: &[W],
        limits: &JointLimits,
    ) -> Result<Self, TrajectoryError> {
        let (dof, flat) = flatten_waypoints(waypoints, 2)?;
        limits.validate(dof)?;
        let jmax = limits
            .max_jerk
            .as_ref()
            .ok_or(TrajectoryError::MissingLimit { what: "max_jerk" })?;
        check_vector("max_jerk", jmax, dof)?;
        let mut moves = Vec::new();
        let mut starts = Vec::new();
        let mut time = 0.0;
        for w in flat.chunks_exact(dof).collect::<Vec<_>>().windows(2) {
            let (q0, q1) = (w[0], w[1]);
            let profiles: Vec<ScurveProfile> = (0..dof)
                .map(|k| {
                    ScurveProfile::new(
                        q1[k] - q0[k],
                        limits.max_velocity[k],
                        limits.max_acceleration[k],
                        jmax[k],
                    )
                })
                .collect();
            let duration = profiles
                .iter()
                .map(ScurveProfile::duration)
                .fold(0.0, f64::max);
            if duration == 0.0 {
                continue;
            }
            starts.push(time);
            moves.push(Move {
                start_time: time,
                duration,
                start: q0.to_vec(),
                sign: (0..dof)
                    .map(|k| if q1[k] >= q0[k] { 1.0 } else { -1.0 })
                    .collect(),
                profiles: profiles
                    .into_iter()
                    .map(|p| (p, p.duration() / duration))
                    .collect(),
            });
            time += duration;
        }
        let end = flat[flat.len() - dof..].to_vec();
        Ok(Self {
            dof,
            moves,
            starts,
            end,
        })
    }
}

impl Trajectory for ScurveTrajectory {
    fn dof(&self) -> usize {
        self.dof
    }
    fn start_time(&self) -> f64 {
        0.0
    }
    fn duration(&self) -> f64 {
        self.moves.last().map_or(0.0, |m| m.start_time + m.duration)
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) -> Result<(), TrajectoryError> {
        out.check(self.dof)?;
        if t.is_nan() {
            return Err(TrajectoryError::NonFinite {
                what: "t",
                index: 0,
            });
        }
        if self.moves.is_empty() {
            out.position.copy_from_slice(&self.end);
            out.velocity.fill(0.0);
            out.acceleration.fill(0.0);
            out.jerk.fill(0.0);
            return Ok(());
        }
        let i = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        let m = &self.moves[i];
        let tau = (t - m.start_time).clamp(0.0, m.duration);
        for k in 0..self.dof {
            let (profile, kappa) = &m.profiles[k];
            let [p, v, a, j] = profile.eval(tau * kappa);
            let sgn = m.sign[k];
            out.position[k] = m.start[k] + sgn * p;
            out.velocity[k] = sgn * v * kappa;
            out.acceleration[k] = sgn * a * kappa * kappa;
            out.jerk[k] = sgn * j * kappa * kappa * kappa;
        }
        Ok(())
    }
}
