//! Quintic polynomial between two joint states.
//!
//! Algorithm: the six coefficients of `q(τ) = Σ c_k τ^k`, `τ ∈ [0, T]`, from position, velocity
//! and acceleration at both ends, in closed form (Biagiotti & Melchiorri, *Trajectory Planning for
//! Automatic Machines and Robots*, 2008, §2.1.5). With `h = q_1 - q_0`:
//! `c_0 = q_0, c_1 = v_0, c_2 = acc_0/2`,
//! `c_3 = (20h - (8v_1 + 12v_0)T - (3acc_0 - acc_1)T²) / (2T³)`,
//! `c_4 = (-30h + (14v_1 + 16v_0)T + (3acc_0 - 2acc_1)T²) / (2T⁴)`,
//! `c_5 = (12h - 6(v_1 + v_0)T + (acc_1 - acc_0)T²) / (2T⁵)`.
//! End accelerations are named `start_acceleration` / `end_acceleration` so that they do not
//! clash with the coefficients `c_k`.

use super::sample::{JointSample, Trajectory};
use super::{check_vector, TrajectoryError};

/// The quintic polynomial of one joint in a [`Quintic`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuinticSegment {
    /// Coefficients `c_0..c_5` of `q(τ) = Σ c_k τ^k` [rad/s^k], `τ` \[s\] from the segment start.
    pub coefficients: [f64; 6],
}

impl QuinticSegment {
    /// Position, velocity, acceleration and jerk at local time `tau` \[s\].
    #[inline]
    pub fn eval(&self, tau: f64) -> [f64; 4] {
        let c = &self.coefficients;
        let p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let v =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        let j = 6.0 * c[3] + tau * (24.0 * c[4] + tau * 60.0 * c[5]);
        [p, v, a, j]
    }
}

/// Multi-joint quintic from one state to another in time `duration` \[s\].
#[derive(Debug, Clone, PartialEq)]
pub struct Quintic {
    duration: f64,
    joints: Vec<QuinticSegment>,
}

impl Quintic {
    /// Quintic from (`start_position` \[rad\], `start_velocity` [rad/s], `start_acceleration`
    /// [rad/s²]) to the end state in `duration` \[s\] > 0.
    pub fn new(
        duration: f64,
        start_position: &[f64],
        start_velocity: &[f64],
        start_acceleration: &[f64],
        end_position: &[f64],
        end_velocity: &[f64],
        end_acceleration: &[f64],
    ) -> Result<Self, TrajectoryError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(TrajectoryError::InvalidParameter {
                what: "duration",
                value: duration,
            });
        }
        let dof = start_position.len();
        if dof == 0 {
            return Err(TrajectoryError::DimensionMismatch {
                what: "start_position",
                expected: 1,
                got: 0,
            });
        }
        check_vector("start_position", start_position, dof)?;
        check_vector("start_velocity", start_velocity, dof)?;
        check_vector("start_acceleration", start_acceleration, dof)?;
        check_vector("end_position", end_position, dof)?;
        check_vector("end_velocity", end_velocity, dof)?;
        check_vector("end_acceleration", end_acceleration, dof)?;
        let t = duration;
        let joints = (0..dof)
            .map(|k| {
                let (q0, v0, acc0) = (start_position[k], start_velocity[k], start_acceleration[k]);
                let (q1, v1, acc1) = (end_position[k], end_velocity[k], end_acceleration[k]);
                let h = q1 - q0;
                QuinticSegment {
                    coefficients: [
                        q0,
                        v0,
                        0.5 * acc0,
                        (20.0 * h - (8.0 * v1 + 12.0 * v0) * t - (3.0 * acc0 - acc1) * t * t)
                            / (2.0 * t.powi(3)),
                        (-30.0 * h
                            + (14.0 * v1 + 16.0 * v0) * t
                            + (3.0 * acc0 - 2.0 * acc1) * t * t)
                            / (2.0 * t.powi(4)),
                        (12.0 * h - 6.0 * (v1 + v0) * t + (acc1 - acc0) * t * t)
                            / (2.0 * t.powi(5)),
                    ],
                }
            })
            .collect();
        Ok(Self { duration, joints })
    }

    /// Per-joint polynomials.
    pub fn joints(&self) -> &[QuinticSegment] {
        &self.joints
    }
}

impl Trajectory for Quintic {
    fn dof(&self) -> usize {
        self.joints.len()
    }
    fn start_time(&self) -> f64 {
        0.0
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) -> Result<(), TrajectoryError> {
        out.check(self.joints.len())?;
        if t.is_nan() {
            return Err(TrajectoryError::NonFinite {
                what: "t",
                index: 0,
            });
        }
        let tau = t.clamp(0.0, self.duration);
        for (k, seg) in self.joints.iter().enumerate() {
            let [p, v, a, j] = seg.eval(tau);
            out.position[k] = p;
            out.velocity[k] = v;
            out.acceleration[k] = a;
            out.jerk[k] = j;
        }
        Ok(())
    }
}
