//! Two quartic segments through three points.
//!
//! Algorithm: segment 1 `p(τ) = Σ a_k τ^k` on `[0, T_1]`, segment 2 `r(τ) = Σ b_k τ^k` on
//! `[0, T_2]` (local times). The ten coefficients follow from ten linear conditions: position,
//! velocity and acceleration at the start (3) and at the end (3), the middle position reached by
//! both segments (2), and velocity and acceleration continuous at the middle (2). The 10×10
//! system depends only on `T_1, T_2`; it is LU-factorised once and solved for each joint
//! (polynomial interpolation with mixed conditions, e.g. Biagiotti & Melchiorri 2008, §2.1 and
//! §4.2).

use nalgebra::{SMatrix, SVector};

use super::sample::{JointSample, Trajectory};
use super::{check_vector, TrajectoryError};

/// Conditions for [`QuarticThreePoint`]; all vectors have one entry per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreePointConditions {
    /// Duration of the first segment \[s\].
    pub first_duration: f64,
    /// Duration of the second segment \[s\].
    pub second_duration: f64,
    /// Start position \[rad\].
    pub start_position: Vec<f64>,
    /// Start velocity [rad/s].
    pub start_velocity: Vec<f64>,
    /// Start acceleration [rad/s²].
    pub start_acceleration: Vec<f64>,
    /// Middle position, reached at `first_duration` \[rad\].
    pub middle_position: Vec<f64>,
    /// End position \[rad\].
    pub end_position: Vec<f64>,
    /// End velocity [rad/s].
    pub end_velocity: Vec<f64>,
    /// End acceleration [rad/s²].
    pub end_acceleration: Vec<f64>,
}

/// Two quartic segments per joint; see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct QuarticThreePoint {
    first_duration: f64,
    second_duration: f64,
    first: Vec<[f64; 5]>,
    second: Vec<[f64; 5]>,
}

impl QuarticThreePoint {
    /// Solves the 10×10 system for every joint.
    pub fn new(c: &ThreePointConditions) -> Result<Self, TrajectoryError> {
        let (t1, t2) = (c.first_duration, c.second_duration);
        for (what, value) in [("first_duration", t1), ("second_duration", t2)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrajectoryError::InvalidParameter { what, value });
            }
        }
        let dof = c.start_position.len();
        if dof == 0 {
            return Err(TrajectoryError::DimensionMismatch {
                what: "start_position",
                expected: 1,
                got: 0,
            });
        }
        check_vector("start_position", &c.start_position, dof)?;
        check_vector("start_velocity", &c.start_velocity, dof)?;
        check_vector("start_acceleration", &c.start_acceleration, dof)?;
        check_vector("middle_position", &c.middle_position, dof)?;
        check_vector("end_position", &c.end_position, dof)?;
        check_vector("end_velocity", &c.end_velocity, dof)?;
        check_vector("end_acceleration", &c.end_acceleration, dof)?;

        // Unknowns x = [a0..a4, b0..b4].
        let mut m = SMatrix::<f64, 10, 10>::zeros();
        m[(0, 0)] = 1.0; // p(0) = q0
        m[(1, 1)] = 1.0; // p'(0) = v0
        m[(2, 2)] = 2.0; // p''(0) = acc0
        for k in 0..5 {
            let kf = k as f64;
            m[(3, k)] = t1.powi(k as i32); // p(T1) = q_mid
            if k >= 1 {
                m[(5, k)] = kf * t1.powi(k as i32 - 1); // p'(T1) - r'(0) = 0
                m[(8, 5 + k)] = kf * t2.powi(k as i32 - 1); // r'(T2) = v_end
            }
            if k >= 2 {
                m[(6, k)] = kf * (kf - 1.0) * t1.powi(k as i32 - 2); // p''(T1) - r''(0) = 0
                m[(9, 5 + k)] = kf * (kf - 1.0) * t2.powi(k as i32 - 2); // r''(T2) = acc_end
            }
            m[(7, 5 + k)] = t2.powi(k as i32); // r(T2) = q_end
        }
        m[(4, 5)] = 1.0; // r(0) = q_mid
        m[(5, 6)] = -1.0;
        m[(6, 7)] = -2.0;
        let lu = m.lu();
        if !lu.is_invertible() {
            return Err(TrajectoryError::Singular {
                what: "three-point quartic",
            });
        }
        let mut first = Vec::with_capacity(dof);
        let mut second = Vec::with_capacity(dof);
        for j in 0..dof {
            let rhs = SVector::<f64, 10>::from_column_slice(&[
                c.start_position[j],
                c.start_velocity[j],
                c.start_acceleration[j],
                c.middle_position[j],
                c.middle_position[j],
                0.0,
                0.0,
                c.end_position[j],
                c.end_velocity[j],
                c.end_acceleration[j],
            ]);
            let x = lu.solve(&rhs).ok_or(TrajectoryError::Singular {
                what: "three-point quartic",
            })?;
            first.push([x[0], x[1], x[2], x[3], x[4]]);
            second.push([x[5], x[6], x[7], x[8], x[9]]);
        }
        super::check_finite("quartic coefficients", first.as_flattened())?;
        super::check_finite("quartic coefficients", second.as_flattened())?;
        Ok(Self {
            first_duration: t1,
            second_duration: t2,
            first,
            second,
        })
    }

    /// Coefficients `a_0..a_4` of the first segment per joint (local time \[s\]).
    pub fn first_segment(&self) -> &[[f64; 5]] {
        &self.first
    }

    /// Coefficients `b_0..b_4` of the second segment per joint (local time from the middle \[s\]).
    pub fn second_segment(&self) -> &[[f64; 5]] {
        &self.second
    }
}

#[inline]
fn eval_quartic(c: &[f64; 5], t: f64) -> [f64; 4] {
    let p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])));
    let v = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * 4.0 * c[4]));
    let a = 2.0 * c[2] + t * (6.0 * c[3] + t * 12.0 * c[4]);
    let j = 6.0 * c[3] + t * 24.0 * c[4];
    [p, v, a, j]
}

impl Trajectory for QuarticThreePoint {
    fn dof(&self) -> usize {
        self.first.len()
    }
    fn start_time(&self) -> f64 {
        0.0
    }
    fn duration(&self) -> f64 {
        self.first_duration + self.second_duration
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) -> Result<(), TrajectoryError> {
        out.check(self.first.len())?;
        if t.is_nan() {
            return Err(TrajectoryError::NonFinite {
                what: "t",
                index: 0,
            });
        }
        let t = t.clamp(0.0, self.duration());
        let (coeffs, tau) = if t < self.first_duration {
            (&self.first, t)
        } else {
            (&self.second, t - self.first_duration)
        };
        for (k, c) in coeffs.iter().enumerate() {
            let [p, v, a, j] = eval_quartic(c, tau);
            out.position[k] = p;
            out.velocity[k] = v;
            out.acceleration[k] = a;
            out.jerk[k] = j;
        }
        Ok(())
    }
}
