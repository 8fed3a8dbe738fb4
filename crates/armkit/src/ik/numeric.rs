//! Numeric IK for any chain: damped least squares with Levenberg–Marquardt damping control on
//! the SE(3) error, joint limits by projection, random restarts within a time budget, and for
//! redundant arms a null-space term toward a rest posture.
//!
//! References: C. W. Wampler, "Manipulator inverse kinematic solutions based on vector
//! formulations and damped least-squares methods", IEEE Trans. SMC 16(1), 1986 (damped least
//! squares); T. Sugihara, "Solvability-unconcerned inverse kinematics by the
//! Levenberg–Marquardt method", IEEE Trans. Robotics 27(5), 2011 (damping tied to the error,
//! accept/reject steps); P. Beeson and B. Ames, "TRAC-IK", Humanoids 2015 (random restarts
//! within a time budget).
//!
//! The error is `e = [p_target − p; log(R_target·Rᵀ)]` [m, rad] in base-frame axes, the
//! Jacobian the frame's `LocalWorldAligned` one, and a step
//! `dq = Jᵀ·(J·Jᵀ + λ·I)⁻¹·e + (I − Jᵀ·(J·Jᵀ + λ·I)⁻¹·J)·k·(q_rest − q)`, which needs only a
//! 6×6 solve whatever the number of joints. After `NumericIk::new` nothing allocates.

use std::time::{Duration, Instant};

use nalgebra::{Matrix6, Vector3, Vector6};

use super::detect::ChainKey;
use super::IkError;
use crate::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use crate::model::{Data, Model};
use crate::spatial::{so3, Se3};

/// Settings of [`NumericIk`].
#[derive(Clone, Debug, PartialEq)]
pub struct NumericOptions {
    /// Iterations of one attempt before a random restart.
    pub max_iterations: usize,
    /// Wall-clock budget of one call, restarts included.
    pub time_budget: Duration,
    /// Largest restarts of one call (beyond the first attempt).
    pub max_restarts: usize,
    /// Position tolerance \[m\].
    pub position_tolerance: f64,
    /// Orientation tolerance \[rad\].
    pub rotation_tolerance: f64,
    /// Damping floor `λ` of `J·Jᵀ + λ·I` [m² or rad²].
    pub damping: f64,
    /// Error-proportional damping: each attempt starts from `λ = error_damping·|e|²`, and a
    /// successful step lowers `λ` toward it (Sugihara's `E + w̄`).
    pub error_damping: f64,
    /// Largest change of one joint in one step [rad or m]; longer steps are scaled down.
    pub max_step: f64,
    /// Gain `k` of the null-space term (redundant arms only; 0 disables it). It acts while the
    /// error is above 1e-3 so that it cannot stall the final convergence.
    pub null_space_gain: f64,
    /// Rest posture of the null-space term [rad or m]; the seed when `None`.
    pub rest: Option<Vec<f64>>,
    /// Seed of the restart generator (restarts are reproducible).
    pub rng_seed: u64,
}

impl Default for NumericOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            time_budget: Duration::from_millis(5),
            max_restarts: usize::MAX,
            position_tolerance: 1e-6,
            rotation_tolerance: 1e-6,
            damping: 1e-9,
            error_damping: 1e-2,
            max_step: 1.0,
            null_space_gain: 0.05,
            rest: None,
            rng_seed: 0x9e37_79b9_7f4a_7c15,
        }
    }
}

/// How a numeric solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum NumericStatus {
    /// Within both tolerances.
    Converged,
    /// Every allowed restart used its iterations without converging.
    MaxIterations,
    /// The time budget ran out.
    Timeout,
    /// The best attempt stalled at a singular configuration (smallest singular value of the
    /// Jacobian below 1e-5).
    Singular,
}

/// The result of a numeric solve; the configuration is written to the caller's buffer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumericReport {
    /// How it ended.
    pub status: NumericStatus,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Random restarts used.
    pub restarts: usize,
    /// Position error of the returned configuration \[m\].
    pub position_error: f64,
    /// Orientation error of the returned configuration \[rad\].
    pub rotation_error: f64,
}

/// Numeric IK solver for one model and frame, with its own preallocated workspace.
#[derive(Clone, Debug)]
pub struct NumericIk {
    model_name: String,
    key: ChainKey,
    frame: usize,
    /// Settings (may be changed between calls; `rest` must have one entry per joint).
    pub options: NumericOptions,
    data: Data,
    lower: Vec<f64>,
    upper: Vec<f64>,
    q: Vec<f64>,
    trial: Vec<f64>,
    best: Vec<f64>,
    rest: Vec<f64>,
    dq: Vec<f64>,
    active: Vec<bool>,
    rng: u64,
}

/// Random restarts sample joints without finite limits in `[−π, π]`.
const UNBOUNDED_SPAN: f64 = std::f64::consts::PI;

impl NumericIk {
    /// Builds the solver for the chain from the base to `frame`.
    pub fn new(model: &Model, frame: usize, options: NumericOptions) -> Result<Self, IkError> {
        if frame >= model.frames.len() {
            return Err(IkError::Input(crate::Error::UnknownFrame {
                name: format!("#{frame}"),
            }));
        }
        let n = model.nv();
        if let Some(rest) = &options.rest {
            crate::error::check_vector("rest", rest, n)?;
        }
        let finite = |v: f64, d: f64| if v.is_finite() { v } else { d };
        Ok(Self {
            model_name: model.name.clone(),
            key: ChainKey::new(model, frame),
            frame,
            rng: options.rng_seed | 1,
            options,
            data: Data::new(model),
            lower: model
                .lower_limits()
                .map(|v| finite(v, -UNBOUNDED_SPAN))
                .collect(),
            upper: model
                .upper_limits()
                .map(|v| finite(v, UNBOUNDED_SPAN))
                .collect(),
            q: vec![0.0; n],
            trial: vec![0.0; n],
            best: vec![0.0; n],
            rest: vec![0.0; n],
            dq: vec![0.0; n],
            active: vec![true; n],
        })
    }

    /// The frame this solver places.
    pub fn frame(&self) -> usize {
        self.frame
    }

    fn error(&mut self, model: &Model, target: &Se3, q_is_trial: bool) -> Vector6<f64> {
        let q = if q_is_trial { &self.trial } else { &self.q };
        // q has the right length and is finite (checked on entry, kept by clamping).
        if forward_kinematics(model, &mut self.data, q).is_err() {
            return Vector6::repeat(f64::INFINITY);
        }
        let t = frame_placement(model, &self.data, self.frame);
        let dp: Vector3<f64> = target.translation - t.translation;
        let dr = so3::log(&(target.rotation * t.rotation.transpose()));
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }

    fn converged(&self, e: &Vector6<f64>) -> bool {
        e.fixed_rows::<3>(0).norm() <= self.options.position_tolerance
            && e.fixed_rows::<3>(3).norm() <= self.options.rotation_tolerance
    }

    fn random(&mut self) -> f64 {
        // xorshift64*
        self.rng ^= self.rng >> 12;
        self.rng ^= self.rng << 25;
        self.rng ^= self.rng >> 27;
        (self.rng.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Solves `base_t_frame(q) = target` from `seed` (mid-range of the limits when `None`),
    /// writing the best configuration found into `q_out` [rad or m], inside the joint limits.
    /// Allocation-free.
    pub fn solve(
        &mut self,
        model: &Model,
        target: &Se3,
        seed: Option<&[f64]>,
        q_out: &mut [f64],
    ) -> Result<NumericReport, IkError> {
        super::check_request(model, self.frame, &self.key, &self.model_name, target)?;
        let n = self.q.len();
        if q_out.len() != n {
            return Err(IkError::Input(crate::Error::DimensionMismatch {
                what: "q_out",
                expected: n,
                actual: q_out.len(),
            }));
        }
        match seed {
            Some(s) => {
                crate::error::check_vector("seed", s, n)?;
                self.q.copy_from_slice(s);
            }
            None => {
                for i in 0..n {
                    self.q[i] = 0.5 * (self.lower[i] + self.upper[i]);
                }
            }
        }
        self.clamp_q();
        match &self.options.rest {
            Some(r) => self.rest.copy_from_slice(r),
            None => self.rest.copy_from_slice(&self.q),
        }
        let start = Instant::now();
        let mut iterations = 0;
        let mut restarts = 0;
        let mut best_norm = f64::INFINITY;
        let mut best_err = Vector6::repeat(f64::INFINITY);
        let mut best_singular = false;
        let mut timed_out = false;
        let redundant = n > 6 && self.options.null_space_gain > 0.0;
        'attempts: loop {
            let mut e = self.error(model, target, false);
            let mut lambda = self
                .options
                .damping
                .max(self.options.error_damping * e.norm_squared());
            let mut singular = false;
            let mut checkpoint = e.norm();
            for it in 0..self.options.max_iterations {
                if it % 10 == 9 {
                    // Restart when ten iterations did not halve the error.
                    let now = e.norm();
                    if now > 0.5 * checkpoint {
                        break;
                    }
                    checkpoint = now;
                }
                if self.converged(&e) {
                    break;
                }
                if start.elapsed() > self.options.time_budget {
                    timed_out = true;
                    break;
                }
                iterations += 1;
                let j = match frame_jacobian(
                    model,
                    &mut self.data,
                    &self.q,
                    self.frame,
                    ReferenceFrame::LocalWorldAligned,
                ) {
                    Ok(j) => j,
                    Err(_) => break,
                };
                // Active set: a joint at a limit whose step points outward is frozen and
                // the step is solved again without it.
                for a in self.active.iter_mut() {
                    *a = true;
                }
                let mut chol = None;
                for _pass in 0..3 {
                    let mut jjt = Matrix6::zeros();
                    for (c, _) in j.column_iter().zip(&self.active).filter(|(_, a)| **a) {
                        jjt += c * c.transpose();
                    }
                    singular = jjt.symmetric_eigenvalues().min() < 1e-10;
                    let Some(ch) = (jjt + Matrix6::identity() * lambda).cholesky() else {
                        break;
                    };
                    let y = ch.solve(&e);
                    let mut blocked = false;
                    for (i, c) in j.column_iter().enumerate() {
                        self.dq[i] = if self.active[i] { c.dot(&y) } else { 0.0 };
                        let at_lower = self.q[i] <= self.lower[i] && self.dq[i] < 0.0;
                        let at_upper = self.q[i] >= self.upper[i] && self.dq[i] > 0.0;
                        if self.active[i] && (at_lower || at_upper) {
                            self.active[i] = false;
                            blocked = true;
                        }
                    }
                    chol = Some(ch);
                    if !blocked {
                        break;
                    }
                }
                let Some(chol) = chol else {
                    lambda *= 10.0;
                    continue;
                };
                if redundant && e.norm() > 1e-3 {
                    // (I − Jᵀ A⁻¹ J)·k·(rest − q)
                    let k = self.options.null_space_gain;
                    let mut jz = Vector6::zeros();
                    for (i, c) in j.column_iter().enumerate() {
                        jz += c * (k * (self.rest[i] - self.q[i]));
                    }
                    let w = chol.solve(&jz);
                    for (i, c) in j.column_iter().enumerate() {
                        self.dq[i] += k * (self.rest[i] - self.q[i]) - c.dot(&w);
                    }
                }
                let longest = self.dq.iter().fold(0.0f64, |m, d| m.max(d.abs()));
                let scale = if longest > self.options.max_step {
                    self.options.max_step / longest
                } else {
                    1.0
                };
                for i in 0..n {
                    self.trial[i] =
                        (self.q[i] + scale * self.dq[i]).clamp(self.lower[i], self.upper[i]);
                }
                let e_trial = self.error(model, target, true);
                if e_trial.norm_squared() < e.norm_squared() {
                    std::mem::swap(&mut self.q, &mut self.trial);
                    e = e_trial;
                    lambda = (lambda * 0.1).max(
                        self.options
                            .damping
                            .max(self.options.error_damping * e.norm_squared()),
                    );
                } else {
                    lambda *= 10.0;
                    if lambda > 1e6 {
                        break; // stalled: restart
                    }
                }
            }
            let norm = e.norm();
            if norm < best_norm {
                best_norm = norm;
                best_err = e;
                best_singular = singular;
                self.best.copy_from_slice(&self.q);
            }
            if self.converged(&e) || timed_out || restarts >= self.options.max_restarts {
                break 'attempts;
            }
            if start.elapsed() > self.options.time_budget {
                timed_out = true;
                break 'attempts;
            }
            restarts += 1;
            for i in 0..n {
                let u = self.random();
                self.q[i] = self.lower[i] + u * (self.upper[i] - self.lower[i]);
            }
        }
        q_out.copy_from_slice(&self.best);
        let status = if self.converged(&best_err) {
            NumericStatus::Converged
        } else if best_singular {
            NumericStatus::Singular
        } else if timed_out {
            NumericStatus::Timeout
        } else {
            NumericStatus::MaxIterations
        };
        Ok(NumericReport {
            status,
            iterations,
            restarts,
            position_error: best_err.fixed_rows::<3>(0).norm(),
            rotation_error: best_err.fixed_rows::<3>(3).norm(),
        })
    }

    fn clamp_q(&mut self) {
        for i in 0..self.q.len() {
            self.q[i] = self.q[i].clamp(self.lower[i], self.upper[i]);
        }
    }
}
