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
//! Time synchronisation along the straight line: one double-S profile `s(t)` from 0 to 1 drives
//! every joint, `q_k(t) = q0_k + Δ_k s(t)`, so the motion stays on the segment between the two
//! waypoints (what a planner checked). Its limits are the tightest of the joints' scaled limits,
//! `v_s = min_k v_k/|Δ_k|` (likewise acceleration and jerk), so `|q̇_k| = |Δ_k| ṡ ≤ v_k` and every
//! joint respects its own limits; the joints whose ratio is smallest move at their limit.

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
    /// Displacement per joint [rad].
    delta: Vec<f64>,
    /// Profile of the path parameter `s`, from 0 to 1.
    profile: ScurveProfile,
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
            // The path parameter's limits: the tightest joint, scaled by its displacement.
            let mut path_limits = [f64::INFINITY; 3];
            for k in 0..dof {
                let d = (q1[k] - q0[k]).abs();
                if d > 0.0 {
                    let joint = [limits.max_velocity[k], limits.max_acceleration[k], jmax[k]];
                    for (p, l) in path_limits.iter_mut().zip(joint) {
                        *p = p.min(l / d);
                    }
                }
            }
            if path_limits[0].is_infinite() {
                continue;
            }
            let profile = ScurveProfile::new(1.0, path_limits[0], path_limits[1], path_limits[2]);
            let duration = profile.duration();
            starts.push(time);
            moves.push(Move {
                start_time: time,
                duration,
                start: q0.to_vec(),
                delta: (0..dof).map(|k| q1[k] - q0[k]).collect(),
                profile,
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
        let [s, ds, dds, ddds] = m.profile.eval(tau);
        for k in 0..self.dof {
            let d = m.delta[k];
            out.position[k] = m.start[k] + d * s;
            out.velocity[k] = d * ds;
            out.acceleration[k] = d * dds;
            out.jerk[k] = d * ddds;
        }
        Ok(())
    }
}
