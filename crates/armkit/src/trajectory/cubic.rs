//! Vector-valued cubic splines through waypoints at non-uniform times.
//!
//! Algorithm: the second-derivative ("m_i") formulation. On segment `i` (`h_i = t_{i+1} - t_i`,
//! `A = t_{i+1} - t`, `B = t - t_i`)
//!
//! `q(t) = m_i A³/(6h_i) + m_{i+1} B³/(6h_i) + (y_i/h_i - m_i h_i/6) A + (y_{i+1}/h_i - m_{i+1} h_i/6) B`,
//!
//! and velocity continuity at the interior knots gives the tridiagonal system
//! `h_{i-1} m_{i-1} + 2(h_{i-1}+h_i) m_i + h_i m_{i+1} = 6[(y_{i+1}-y_i)/h_i - (y_i-y_{i-1})/h_{i-1}]`,
//! closed by the boundary rows and solved for all joints at once with the Thomas algorithm in
//! O(n) (one factorisation, `dof` right-hand sides). See L. Biagiotti and C. Melchiorri,
//! *Trajectory Planning for Automatic Machines and Robots*, Springer 2008, §4.4 (natural,
//! clamped, and §4.4.4 the spline with two free control points that imposes initial and final
//! velocity and acceleration).

use super::sample::{JointSample, Trajectory};
use super::{check_times, check_vector, flatten_waypoints, TrajectoryError};

/// End conditions of a [`CubicSpline`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SplineBoundary {
    /// Zero acceleration at both ends.
    Natural,
    /// Given end velocities [rad/s].
    Clamped {
        /// Velocity at the first knot [rad/s].
        start_velocity: Vec<f64>,
        /// Velocity at the last knot [rad/s].
        end_velocity: Vec<f64>,
    },
    /// Given end velocities and accelerations, met by inserting a free control point at the
    /// middle of the first and of the last interval (at the thirds when there are only two
    /// waypoints) whose positions are solved for.
    ControlPoints {
        /// Velocity at the start [rad/s].
        start_velocity: Vec<f64>,
        /// Acceleration at the start [rad/s²].
        start_acceleration: Vec<f64>,
        /// Velocity at the end [rad/s].
        end_velocity: Vec<f64>,
        /// Acceleration at the end [rad/s²].
        end_acceleration: Vec<f64>,
    },
}

/// A C² piecewise-cubic joint trajectory. Data is row-major by knot: `[knot * dof + joint]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    dof: usize,
    /// Knot times [s].
    knots: Vec<f64>,
    /// Positions at the knots [rad].
    y: Vec<f64>,
    /// Second derivatives at the knots [rad/s²].
    m: Vec<f64>,
    /// Local power-basis coefficients `[(segment * dof + joint) * 4 + k]` of `τ^k`, `τ = t - t_i`.
    coeffs: Vec<f64>,
}

impl CubicSpline {
    /// Interpolates `waypoints` (each of the same length, the number of joints) at `times` \[s\]
    /// (strictly increasing, one per waypoint) with the given end conditions.
    pub fn new<W: AsRef<[f64]>>(
        times: &[f64],
        waypoints: &[W],
        boundary: &SplineBoundary,
    ) -> Result<Self, TrajectoryError> {
        let (dof, flat) = flatten_waypoints(waypoints, 2)?;
        let n = waypoints.len();
        check_times(times, n)?;
        match boundary {
            SplineBoundary::Natural => Ok(solve(
                dof,
                times.to_vec(),
                flat,
                None,
                End::Accel(None),
                End::Accel(None),
            )?),
            SplineBoundary::Clamped {
                start_velocity,
                end_velocity,
            } => {
                check_vector("start_velocity", start_velocity, dof)?;
                check_vector("end_velocity", end_velocity, dof)?;
                solve(
                    dof,
                    times.to_vec(),
                    flat,
                    None,
                    End::Velocity(start_velocity),
                    End::Velocity(end_velocity),
                )
            }
            SplineBoundary::ControlPoints {
                start_velocity,
                start_acceleration,
                end_velocity,
                end_acceleration,
            } => {
                check_vector("start_velocity", start_velocity, dof)?;
                check_vector("start_acceleration", start_acceleration, dof)?;
                check_vector("end_velocity", end_velocity, dof)?;
                check_vector("end_acceleration", end_acceleration, dof)?;
                // Knots: t0, (t0+t1)/2, t1, ..., t_{n-2}, (t_{n-2}+t_{n-1})/2, t_{n-1}; with only
                // two waypoints the single interval is split in thirds instead.
                let (first, last) = if n == 2 {
                    let h = times[1] - times[0];
                    (times[0] + h / 3.0, times[0] + 2.0 * h / 3.0)
                } else {
                    (
                        0.5 * (times[0] + times[1]),
                        0.5 * (times[n - 2] + times[n - 1]),
                    )
                };
                let mut knots = Vec::with_capacity(n + 2);
                let mut y = Vec::with_capacity((n + 2) * dof);
                knots.push(times[0]);
                knots.push(first);
                y.extend_from_slice(&flat[..dof]);
                y.extend_from_slice(&flat[..dof]); // placeholder, solved below
                knots.extend_from_slice(&times[1..n - 1]);
                y.extend_from_slice(&flat[dof..(n - 1) * dof]);
                knots.push(last);
                knots.push(times[n - 1]);
                y.extend_from_slice(&flat[(n - 1) * dof..]); // placeholder
                y.extend_from_slice(&flat[(n - 1) * dof..]);
                let cp = ControlPointData {
                    v0: start_velocity,
                    a0: start_acceleration,
                    v1: end_velocity,
                    a1: end_acceleration,
                };
                solve(
                    dof,
                    knots,
                    y,
                    Some(cp),
                    End::Accel(Some(start_acceleration)),
                    End::Accel(Some(end_acceleration)),
                )
            }
        }
    }

    /// Natural spline: zero end accelerations.
    pub fn natural<W: AsRef<[f64]>>(
        times: &[f64],
        waypoints: &[W],
    ) -> Result<Self, TrajectoryError> {
        Self::new(times, waypoints, &SplineBoundary::Natural)
    }

    /// Clamped spline: given end velocities [rad/s].
    pub fn clamped<W: AsRef<[f64]>>(
        times: &[f64],
        waypoints: &[W],
        start_velocity: &[f64],
        end_velocity: &[f64],
    ) -> Result<Self, TrajectoryError> {
        Self::new(
            times,
            waypoints,
            &SplineBoundary::Clamped {
                start_velocity: start_velocity.to_vec(),
                end_velocity: end_velocity.to_vec(),
            },
        )
    }

    /// Assembles the spline and its segment coefficients from knot values and second derivatives:
    /// `c_0 = y_i`, `c_1 = (y_{i+1} - y_i)/h - h(2m_i + m_{i+1})/6`, `c_2 = m_i/2`,
    /// `c_3 = (m_{i+1} - m_i)/(6h)`.
    #[inline(always)]
    fn from_knots(dof: usize, knots: Vec<f64>, y: Vec<f64>, m: Vec<f64>) -> Self {
        let nseg = knots.len() - 1;
        let mut coeffs = Vec::with_capacity(4 * nseg * dof);
        for i in 0..nseg {
            let h = knots[i + 1] - knots[i];
            let (inv_h, inv_6h, h_6) = (1.0 / h, 1.0 / (6.0 * h), h / 6.0);
            for k in 0..dof {
                let (y0, y1) = (y[i * dof + k], y[(i + 1) * dof + k]);
                let (m0, m1) = (m[i * dof + k], m[(i + 1) * dof + k]);
                coeffs.extend_from_slice(&[
                    y0,
                    (y1 - y0) * inv_h - h_6 * (2.0 * m0 + m1),
                    0.5 * m0,
                    (m1 - m0) * inv_6h,
                ]);
            }
        }
        Self {
            dof,
            knots,
            y,
            m,
            coeffs,
        }
    }

    /// Knot times \[s\] (for the control-point spline these include the two inserted knots).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Positions at knot `k` \[rad\] (for the control-point spline, knots 1 and n-2 are the solved
    /// control points). `None` when `k` is out of range.
    pub fn knot_position(&self, k: usize) -> Option<&[f64]> {
        self.y.get(k * self.dof..(k + 1) * self.dof)
    }

    /// Second derivatives at knot `k` [rad/s²]. `None` when `k` is out of range.
    pub fn knot_acceleration(&self, k: usize) -> Option<&[f64]> {
        self.m.get(k * self.dof..(k + 1) * self.dof)
    }

    /// The same path traversed `factor` times slower: `q_new(t) = q((t - t0)/factor + t0)`.
    /// Velocities scale by `1/factor`, accelerations by `1/factor²`.
    pub fn time_scaled(&self, factor: f64) -> Result<Self, TrajectoryError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(TrajectoryError::InvalidParameter {
                what: "time scale factor",
                value: factor,
            });
        }
        let t0 = self.knots[0];
        Ok(Self::from_knots(
            self.dof,
            self.knots.iter().map(|&t| t0 + (t - t0) * factor).collect(),
            self.y.clone(),
            self.m.iter().map(|&m| m / (factor * factor)).collect(),
        ))
    }

    /// Index of the segment containing `t` (clamped to the valid range).
    #[inline]
    pub(crate) fn segment(&self, t: f64) -> usize {
        let nseg = self.knots.len() - 1;
        self.knots
            .partition_point(|&k| k <= t)
            .saturating_sub(1)
            .min(nseg - 1)
    }

    /// Evaluates at `t` (clamped) into slices of length `dof`; never allocates.
    #[inline]
    pub(crate) fn eval(&self, t: f64, p: &mut [f64], v: &mut [f64], a: &mut [f64], j: &mut [f64]) {
        let t = t.clamp(self.knots[0], self.knots[self.knots.len() - 1]);
        self.eval_segment(self.segment(t), t, p, v, a, j);
    }

    /// Evaluates the polynomial of segment `i` at `t` (not clamped; may lie outside the segment).
    #[inline]
    fn eval_segment(
        &self,
        i: usize,
        t: f64,
        p: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        j: &mut [f64],
    ) {
        let dof = self.dof;
        let tau = t - self.knots[i];
        let c = &self.coeffs[4 * i * dof..4 * (i + 1) * dof];
        let outputs = p
            .iter_mut()
            .zip(v.iter_mut())
            .zip(a.iter_mut().zip(j.iter_mut()));
        for (c, ((p, v), (a, j))) in c.chunks_exact(4).zip(outputs) {
            let (c0, c1, c2, c3) = (c[0], c[1], c[2], c[3]);
            *p = c0 + tau * (c1 + tau * (c2 + tau * c3));
            *v = c1 + tau * (2.0 * c2 + 3.0 * c3 * tau);
            *a = 2.0 * c2 + 6.0 * c3 * tau;
            *j = 6.0 * c3;
        }
    }

    /// Evaluates the cubic of segment `segment` (between knots `segment` and `segment + 1`) at
    /// `t` \[s\] without choosing the segment from `t`, e.g. to compare the two sides of a knot.
    pub fn sample_segment_into(
        &self,
        segment: usize,
        t: f64,
        out: &mut JointSample,
    ) -> Result<(), TrajectoryError> {
        out.check(self.dof)?;
        let nseg = self.knots.len() - 1;
        if segment >= nseg {
            return Err(TrajectoryError::DimensionMismatch {
                what: "segment index",
                expected: nseg,
                got: segment,
            });
        }
        if !t.is_finite() {
            return Err(TrajectoryError::NonFinite {
                what: "t",
                index: 0,
            });
        }
        self.eval_segment(
            segment,
            t,
            &mut out.position,
            &mut out.velocity,
            &mut out.acceleration,
            &mut out.jerk,
        );
        Ok(())
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }
}

impl Trajectory for CubicSpline {
    fn dof(&self) -> usize {
        self.dof
    }
    fn start_time(&self) -> f64 {
        self.knots[0]
    }
    fn duration(&self) -> f64 {
        self.knots[self.knots.len() - 1] - self.knots[0]
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) -> Result<(), TrajectoryError> {
        out.check(self.dof)?;
        if t.is_nan() {
            return Err(TrajectoryError::NonFinite {
                what: "t",
                index: 0,
            });
        }
        self.eval(
            t,
            &mut out.position,
            &mut out.velocity,
            &mut out.acceleration,
            &mut out.jerk,
        );
        Ok(())
    }
}

enum End<'a> {
    /// Given second derivative (`None` = zero).
    Accel(Option<&'a Vec<f64>>),
    /// Given first derivative.
    Velocity(&'a Vec<f64>),
}

struct ControlPointData<'a> {
    v0: &'a [f64],
    a0: &'a [f64],
    v1: &'a [f64],
    a1: &'a [f64],
}

/// Builds and solves the tridiagonal system for the second derivatives.
///
/// Knot positions may be affine in the unknown at the same knot, `y_k = c_k + d_k m_k` (the two
/// control points: `y_1 = y_0 + h_0 v_0 + h_0² a_0/3 + h_0² m_1/6` from the start-velocity
/// condition, symmetrically at the end); substituting keeps the system tridiagonal.
fn solve(
    dof: usize,
    knots: Vec<f64>,
    y: Vec<f64>,
    control: Option<ControlPointData<'_>>,
    start: End<'_>,
    end: End<'_>,
) -> Result<CubicSpline, TrajectoryError> {
    // The common arm sizes get their own copy with the joint count a constant, so that the
    // per-joint inner loops unroll and vectorise.
    match dof {
        6 => solve_for(6, knots, y, control, start, end),
        7 => solve_for(7, knots, y, control, start, end),
        _ => solve_for(dof, knots, y, control, start, end),
    }
}

#[inline(always)]
fn solve_for(
    dof: usize,
    knots: Vec<f64>,
    mut y: Vec<f64>,
    control: Option<ControlPointData<'_>>,
    start: End<'_>,
    end: End<'_>,
) -> Result<CubicSpline, TrajectoryError> {
    let n = knots.len();
    let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
    // Affine knot positions: d[k] scalar per knot, c stored in y.
    let mut d = vec![0.0; n];
    if let Some(cp) = &control {
        let (h0, hl) = (h[0], h[n - 2]);
        let (a0, a1) = (cp.a0, cp.a1);
        for k in 0..dof {
            y[dof + k] = y[k] + h0 * cp.v0[k] + h0 * h0 * a0[k] / 3.0;
            let ylast = y[(n - 1) * dof + k];
            y[(n - 2) * dof + k] = ylast - hl * cp.v1[k] + hl * hl * a1[k] / 3.0;
        }
        d[1] = h0 * h0 / 6.0;
        d[n - 2] = hl * hl / 6.0;
    }
    let mut sub = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![0.0; n * dof];
    match start {
        End::Accel(a) => {
            diag[0] = 1.0;
            if let Some(a) = a {
                rhs[..dof].copy_from_slice(a);
            }
        }
        End::Velocity(v0) => {
            diag[0] = 2.0 * h[0];
            sup[0] = h[0];
            for k in 0..dof {
                rhs[k] = 6.0 * ((y[dof + k] - y[k]) / h[0] - v0[k]);
            }
        }
    }
    match end {
        End::Accel(a) => {
            diag[n - 1] = 1.0;
            if let Some(a) = a {
                rhs[(n - 1) * dof..].copy_from_slice(a);
            }
        }
        End::Velocity(v1) => {
            let hl = h[n - 2];
            sub[n - 1] = hl;
            diag[n - 1] = 2.0 * hl;
            for k in 0..dof {
                rhs[(n - 1) * dof + k] =
                    6.0 * (v1[k] - (y[(n - 1) * dof + k] - y[(n - 2) * dof + k]) / hl);
            }
        }
    }
    for i in 1..n - 1 {
        let (hp, hn) = (h[i - 1], h[i]);
        let (alpha, gamma) = (6.0 / hp, 6.0 / hn);
        let beta = -(alpha + gamma);
        sub[i] = hp - alpha * d[i - 1];
        diag[i] = 2.0 * (hp + hn) - beta * d[i];
        sup[i] = hn - gamma * d[i + 1];
        for k in 0..dof {
            rhs[i * dof + k] =
                alpha * y[(i - 1) * dof + k] + beta * y[i * dof + k] + gamma * y[(i + 1) * dof + k];
        }
    }
    // Thomas algorithm (no pivoting; the system is diagonally dominant).
    for i in 0..n {
        if i > 0 {
            let w = sub[i];
            diag[i] -= w * sup[i - 1];
            let (prev, cur) = rhs.split_at_mut(i * dof);
            for k in 0..dof {
                cur[k] -= w * prev[(i - 1) * dof + k];
            }
        }
        if diag[i].abs() < f64::MIN_POSITIVE || !diag[i].is_finite() {
            return Err(TrajectoryError::Singular {
                what: "cubic spline",
            });
        }
        let inv = 1.0 / diag[i];
        sup[i] *= inv;
        for r in &mut rhs[i * dof..(i + 1) * dof] {
            *r *= inv;
        }
    }
    for i in (0..n - 1).rev() {
        let s = sup[i];
        let (cur, next) = rhs.split_at_mut((i + 1) * dof);
        for k in 0..dof {
            cur[i * dof + k] -= s * next[k];
        }
    }
    let m = rhs;
    for kn in [1, n - 2] {
        if d[kn] != 0.0 {
            for k in 0..dof {
                y[kn * dof + k] += d[kn] * m[kn * dof + k];
            }
        }
    }
    super::check_finite("spline coefficients", &m)?;
    Ok(CubicSpline::from_knots(dof, knots, y, m))
}
