//! Time-optimal path parameterization by reachability analysis (TOPP-RA).
//!
//! Algorithm: H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path Parameterization Based
//! on Reachability Analysis", *IEEE Transactions on Robotics* 34(3), 2018. The geometric path
//! `q(s)` is sampled on a uniform grid `s_0 < … < s_N` (`Δ = s_{i+1} - s_i`); the state is
//! `x = ṡ²`, the control `u = s̈`, and `x_{i+1} = x_i + 2Δu_i`. Joint velocity limits bound
//! `x_i ≤ min_j v_j² / q'_j(s_i)²`; joint acceleration limits `|q'_j u + q''_j x| ≤ a_j` are
//! imposed at `s_i` and, as toppra's default "interpolation" discretisation does, at `s_{i+1}`
//! on `(u_i, x_i + 2Δu_i)`.
//!
//! 1. Backward pass: controllable sets `K_N = {0}` (rest at the end), `K_i = {x : ∃u, constraints
//!    hold and x + 2Δu ∈ K_{i+1}}`. With only these constraints each stage is a two-variable LP in
//!    `(u, x)`; it is solved exactly by Fourier–Motzkin elimination of `u` (every pair of an upper
//!    and a lower bound on `u` gives a bound on `x`), so no LP solver is needed. The lower end of
//!    every `K_i` is 0 (`x = u = 0` is always feasible).
//! 2. Forward pass: from `x_0 = 0`, the 1-D problem in `u` given `x_i` is solved exactly: take the
//!    largest `u` allowed by the acceleration rows and by `x_i + 2Δu ∈ K_{i+1}`.
//! 3. Time parameterisation: `u` is constant on each interval, so `s(t)` is quadratic there and
//!    the interval lasts `2Δ / (ṡ_i + ṡ_{i+1})`. The limits hold at the grid points; between them
//!    the trajectory is checked on `verify_substeps` points per interval (with the parabolic
//!    estimate of the peak around the largest) and at the path's knots (where the acceleration has kinks) and, if any ratio exceeds 1, uniformly slowed by the smallest factor that brings it back (plus a 1e-6 relative margin).

use super::cubic::CubicSpline;
use super::sample::{JointSample, Trajectory};
use super::{flatten_waypoints, JointLimits, TrajectoryError};

/// Knot spacing of the path parameter for [`geometric_path`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum KnotSpacing {
    /// `s_i = i`.
    Uniform,
    /// `s_i` = cumulative Euclidean joint-space distance \[rad\].
    #[default]
    ChordLength,
}

/// Natural cubic spline through `waypoints` in a path parameter `s` starting at 0, the geometric
/// path given to [`time_optimal`]. Fails when two consecutive waypoints coincide under
/// chord-length spacing.
pub fn geometric_path<W: AsRef<[f64]>>(
    waypoints: &[W],
    spacing: KnotSpacing,
) -> Result<CubicSpline, TrajectoryError> {
    let (dof, flat) = flatten_waypoints(waypoints, 2)?;
    let n = waypoints.len();
    let mut s = Vec::with_capacity(n);
    s.push(0.0);
    for i in 1..n {
        let step = match spacing {
            KnotSpacing::Uniform => 1.0,
            KnotSpacing::ChordLength => (0..dof)
                .map(|k| (flat[i * dof + k] - flat[(i - 1) * dof + k]).powi(2))
                .sum::<f64>()
                .sqrt(),
        };
        if step <= 0.0 {
            return Err(TrajectoryError::DegenerateGeometry {
                reason: "two consecutive waypoints coincide",
            });
        }
        s.push(s[i - 1] + step);
    }
    CubicSpline::natural(&s, waypoints)
}

/// Options of [`time_optimal`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ToppOptions {
    /// Number of grid points `N + 1` (≥ 2), uniformly spaced in `s`.
    pub grid_points: usize,
    /// Points per interval at which the continuous trajectory is checked against the limits.
    pub verify_substeps: usize,
}

impl Default for ToppOptions {
    fn default() -> Self {
        Self {
            grid_points: 1000,
            verify_substeps: 16,
        }
    }
}

impl ToppOptions {
    /// Options with `grid_points` grid points and the default verification.
    pub fn with_grid_points(grid_points: usize) -> Self {
        Self {
            grid_points,
            ..Self::default()
        }
    }
}

/// Time-parameterised path from [`time_optimal`], at rest at both ends.
#[derive(Debug, Clone, PartialEq)]
pub struct ToppTrajectory {
    path: CubicSpline,
    /// Grid path parameters.
    s: Vec<f64>,
    /// ṡ at the grid points (before `time_scale`).
    sd: Vec<f64>,
    /// s̈ on each interval (before `time_scale`).
    u: Vec<f64>,
    /// Time of each grid point (before `time_scale`) [s].
    t: Vec<f64>,
    time_scale: f64,
}

impl ToppTrajectory {
    /// Duration of the discrete optimal profile before the verification rescale \[s\].
    pub fn discrete_duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Uniform slow-down applied after verification (1 when none was needed).
    pub fn time_scale(&self) -> f64 {
        self.time_scale
    }

    /// The geometric path `q(s)`.
    pub fn path(&self) -> &CubicSpline {
        &self.path
    }

    /// Grid path parameters `s_i` and squared path velocities `x_i = ṡ_i²` [1/s²] after scaling.
    pub fn profile(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let l2 = self.time_scale * self.time_scale;
        self.s
            .iter()
            .zip(&self.sd)
            .map(move |(&s, &sd)| (s, sd * sd / l2))
    }

    /// Evaluates without the time scale: returns the buffers filled for internal time `tau`.
    #[inline]
    fn eval_unscaled(&self, tau: f64, out: &mut JointSample) {
        let n = self.t.len();
        let tau = tau.clamp(0.0, self.t[n - 1]);
        let i = self
            .t
            .partition_point(|&ti| ti <= tau)
            .saturating_sub(1)
            .min(n - 2);
        self.eval_interval(i, tau - self.t[i], out);
    }

    #[inline]
    fn eval_interval(&self, i: usize, sigma: f64, out: &mut JointSample) {
        let u = self.u[i];
        let sd = (self.sd[i] + u * sigma).max(0.0);
        let s = (self.s[i] + self.sd[i] * sigma + 0.5 * u * sigma * sigma)
            .clamp(self.s[i], self.s[i + 1]);
        self.path.eval(
            s,
            &mut out.position,
            &mut out.velocity,
            &mut out.acceleration,
            &mut out.jerk,
        );
        for k in 0..out.position.len() {
            let (d1, d2, d3) = (out.velocity[k], out.acceleration[k], out.jerk[k]);
            out.velocity[k] = d1 * sd;
            out.acceleration[k] = d2 * sd * sd + d1 * u;
            out.jerk[k] = d3 * sd * sd * sd + 3.0 * d2 * sd * u;
        }
    }
}

impl Trajectory for ToppTrajectory {
    fn dof(&self) -> usize {
        self.path.dof()
    }
    fn start_time(&self) -> f64 {
        0.0
    }
    fn duration(&self) -> f64 {
        self.discrete_duration() * self.time_scale
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) -> Result<(), TrajectoryError> {
        out.check(self.path.dof())?;
        if t.is_nan() {
            return Err(TrajectoryError::NonFinite {
                what: "t",
                index: 0,
            });
        }
        let l = self.time_scale;
        self.eval_unscaled(t / l, out);
        for k in 0..out.position.len() {
            out.velocity[k] /= l;
            out.acceleration[k] /= l * l;
            out.jerk[k] /= l * l * l;
        }
        Ok(())
    }
}

/// One linear constraint `a u + b x ≤ c`.
#[derive(Clone, Copy)]
struct Row {
    a: f64,
    b: f64,
    c: f64,
}

/// Time-optimal rest-to-rest traversal of `path` (parameter = the spline's knot variable) under
/// per-joint velocity and acceleration limits (jerk limits, if present, are ignored).
pub fn time_optimal(
    path: &CubicSpline,
    limits: &JointLimits,
    options: &ToppOptions,
) -> Result<ToppTrajectory, TrajectoryError> {
    let dof = path.dof();
    limits.validate(dof)?;
    if options.grid_points < 2 {
        return Err(TrajectoryError::InvalidParameter {
            what: "grid_points",
            value: options.grid_points as f64,
        });
    }
    let npts = options.grid_points;
    let knots = path.knots();
    let (s0, s_end) = (knots[0], knots[knots.len() - 1]);
    let delta = (s_end - s0) / (npts - 1) as f64;
    let s: Vec<f64> = (0..npts)
        .map(|i| {
            if i + 1 == npts {
                s_end
            } else {
                s0 + delta * i as f64
            }
        })
        .collect();

    // Path derivatives at the grid points, row-major [i * dof + j].
    let mut d1 = vec![0.0; npts * dof];
    let mut d2 = vec![0.0; npts * dof];
    let mut p = vec![0.0; dof];
    let mut d3 = vec![0.0; dof];
    let mut xv = vec![f64::INFINITY; npts];
    for i in 0..npts {
        path.eval(
            s[i],
            &mut p,
            &mut d1[i * dof..(i + 1) * dof],
            &mut d2[i * dof..(i + 1) * dof],
            &mut d3,
        );
        for j in 0..dof {
            let q1 = d1[i * dof + j];
            if q1 != 0.0 {
                xv[i] = xv[i].min(limits.max_velocity[j].powi(2) / (q1 * q1));
            }
        }
    }

    // Constraint rows of stage i (interval i → i+1), without the reachability rows.
    let nrows = 4 * dof + 2;
    let mut rows = vec![
        Row {
            a: 0.0,
            b: 0.0,
            c: 0.0
        };
        nrows
    ];
    let fill_rows = |i: usize, rows: &mut [Row]| {
        for j in 0..dof {
            let amax = limits.max_acceleration[j];
            let (a0, b0) = (d1[i * dof + j], d2[i * dof + j]);
            let (a1n, b1n) = (d1[(i + 1) * dof + j], d2[(i + 1) * dof + j]);
            let a1 = a1n + 2.0 * delta * b1n;
            rows[4 * j] = Row {
                a: a0,
                b: b0,
                c: amax,
            };
            rows[4 * j + 1] = Row {
                a: -a0,
                b: -b0,
                c: amax,
            };
            rows[4 * j + 2] = Row {
                a: a1,
                b: b1n,
                c: amax,
            };
            rows[4 * j + 3] = Row {
                a: -a1,
                b: -b1n,
                c: amax,
            };
        }
    };

    // Backward pass: upper ends of the controllable sets (lower ends are 0).
    let mut k_hi = vec![0.0; npts];
    for i in (0..npts - 1).rev() {
        fill_rows(i, &mut rows);
        let hi_next = k_hi[i + 1];
        rows[4 * dof] = Row {
            a: 2.0 * delta,
            b: 1.0,
            c: hi_next,
        };
        rows[4 * dof + 1] = Row {
            a: -2.0 * delta,
            b: -1.0,
            c: 0.0,
        };
        let mut x_hi = xv[i];
        for rk in rows.iter() {
            if rk.a == 0.0 {
                if rk.b > 0.0 {
                    x_hi = x_hi.min(rk.c / rk.b);
                }
                continue;
            }
            if rk.a > 0.0 {
                continue;
            }
            for rm in rows.iter().filter(|r| r.a > 0.0) {
                // rk: u ≥ (c_k - b_k x)/a_k ; rm: u ≤ (c_m - b_m x)/a_m.
                let alpha = rm.a * rk.b - rk.a * rm.b;
                let beta = rm.a * rk.c - rk.a * rm.c;
                if alpha > 0.0 {
                    x_hi = x_hi.min(beta / alpha);
                }
            }
        }
        if x_hi.is_nan() || x_hi < -1e-12 * (1.0 + hi_next) {
            return Err(TrajectoryError::Infeasible { stage: i, s: s[i] });
        }
        k_hi[i] = x_hi.max(0.0);
    }

    // Forward pass: greedy largest u.
    let mut x = vec![0.0; npts];
    for i in 0..npts - 1 {
        fill_rows(i, &mut rows);
        let xi = x[i];
        let mut u_max = (k_hi[i + 1] - xi) / (2.0 * delta);
        let mut u_min = -xi / (2.0 * delta);
        for r in &rows[..4 * dof] {
            if r.a > 0.0 {
                u_max = u_max.min((r.c - r.b * xi) / r.a);
            } else if r.a < 0.0 {
                u_min = u_min.max((r.c - r.b * xi) / r.a);
            }
        }
        let u = u_max.max(u_min);
        x[i + 1] = (xi + 2.0 * delta * u).clamp(0.0, k_hi[i + 1]);
    }

    // Time parameterisation.
    let sd: Vec<f64> = x.iter().map(|&xi| xi.sqrt()).collect();
    let mut t = vec![0.0; npts];
    let mut u = vec![0.0; npts - 1];
    for i in 0..npts - 1 {
        let sum = sd[i] + sd[i + 1];
        if sum <= 0.0 {
            return Err(TrajectoryError::Infeasible { stage: i, s: s[i] });
        }
        t[i + 1] = t[i] + 2.0 * delta / sum;
        u[i] = (x[i + 1] - x[i]) / (2.0 * delta);
    }
    let mut traj = ToppTrajectory {
        path: path.clone(),
        s,
        sd,
        u,
        t,
        time_scale: 1.0,
    };

    // Verification on sub-steps of every interval (with a parabolic peak estimate) and at the path
    // knots, then a uniform rescale if needed.
    let mut buf = JointSample::new(dof);
    let mut ratio = |traj: &ToppTrajectory, i: usize, sigma: f64| -> f64 {
        traj.eval_interval(i, sigma, &mut buf);
        let (mut rv, mut ra) = (0.0f64, 0.0f64);
        for j in 0..dof {
            rv = rv.max(buf.velocity[j].abs() / limits.max_velocity[j]);
            ra = ra.max(buf.acceleration[j].abs() / limits.max_acceleration[j]);
        }
        // The uniform slow-down that this point alone would need.
        rv.max(ra.sqrt())
    };
    let m = options.verify_substeps.max(2);
    let mut sub = vec![0.0; m + 1];
    let mut needed = 0.0f64;
    let mut next_knot = 1;
    for i in 0..npts - 1 {
        let dt = traj.t[i + 1] - traj.t[i];
        let (mut best, mut best_k) = (f64::NEG_INFINITY, 0);
        for (k, r) in sub.iter_mut().enumerate() {
            *r = ratio(&traj, i, dt * k as f64 / m as f64);
            if *r > best {
                (best, best_k) = (*r, k);
            }
        }
        needed = needed.max(best);
        // A smooth maximum between sub-steps: the vertex of the parabola through the largest
        // sample and its neighbours.
        if best_k > 0 && best_k < m {
            let (f0, f1, f2) = (sub[best_k - 1], best, sub[best_k + 1]);
            let curvature = 2.0 * f1 - f0 - f2;
            if curvature > 0.0 {
                let peak = f1 + (f2 - f0) * (f2 - f0) / (8.0 * curvature);
                needed = needed.max(peak.min(2.0 * f1 - f0.min(f2)));
            }
        }
        // The path's jerk jumps at its knots, so the acceleration has a kink (a possible peak)
        // there: check every knot inside the interval at its exact time,
        // σ = 2(s_k - s_i) / (ṡ_i + √(ṡ_i² + 2u(s_k - s_i))).
        while next_knot < knots.len() - 1 && knots[next_knot] < traj.s[i + 1] {
            let ds = knots[next_knot] - traj.s[i];
            if ds > 0.0 {
                let sd = traj.sd[i];
                let denom = sd + (sd * sd + 2.0 * traj.u[i] * ds).max(0.0).sqrt();
                if denom > 0.0 {
                    needed = needed.max(ratio(&traj, i, (2.0 * ds / denom).min(dt)));
                }
            }
            next_knot += 1;
        }
    }
    if needed > 1.0 {
        traj.time_scale = needed * (1.0 + 1e-6);
    }
    Ok(traj)
}
