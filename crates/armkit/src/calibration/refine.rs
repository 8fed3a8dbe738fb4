//! Maximum-likelihood refinement of `X` together with the fixed target pose `Y`.
//!
//! Instead of relative motions (whose noise is correlated between pairs), every recorded pose
//! pair `i` gives one residual of the loop `H_i · X · C_i = Y`, where `H_i` is the robot pose as
//! it enters `A·X = X·B` (`T_gripper2base`, or `T_base2gripper` for eye-to-hand), `C_i =
//! T_target2cam` and `Y` the constant target pose (`T_target2base`, or `T_target2gripper`):
//!
//! `r_i = (Log(R_{T_i}·R_Yᵀ), p_{T_i} − p_Y)`, `T_i = H_i·X·C_i`  (rad, m).
//!
//! Noise model (per axis, independent, on both pose lists): `R ← R·Exp(ω)`, `ω ~ N(0, σ_r²)`,
//! `p ← p + ε`, `ε ~ N(0, σ_t²)` in the pose's parent frame. To first order the residual then
//! has the 6×6 covariance `Σ_i = [[(σ_rR² + σ_rC²)·I, σ_rR²·[ℓ_i]×], [·ᵀ, σ_rR²·[ℓ_i]×[ℓ_i]×ᵀ +
//! (σ_tR² + σ_tC²)·I]]` with `ℓ_i` the lever from the robot flange to the target (robot rotation
//! noise moves the target by `ω × ℓ`). The refinement minimises `Σ w_i·r_iᵀ Σ_i⁻¹ r_i` by
//! Levenberg–Marquardt on `SO(3) × R³` for `X` and `Y` (left perturbations, exact SO(3)
//! Jacobians). Unless a [`NoiseModel`] is given, the scales are estimated from the residuals
//! (maximum likelihood over the two variance components, robot and camera assumed equally
//! noisy) and the problem is re-solved, at most three rounds in all (fewer once the ratio of
//! the two scales changes by less than 1 % between rounds). The covariance of `X` is the inverse Gauss–Newton Hessian at the optimum.
//!
//! This is the "AX = YB" formulation of Zhuang, Roth & Sudhakar (IEEE T-RA 10(4), 1994) with the
//! Mahalanobis weighting of Strobl & Hirzinger ("Optimal hand-eye calibration", IROS 2006).

use nalgebra::{
    Isometry3, Matrix3, Matrix6, SMatrix, SVector, Translation3, UnitQuaternion, Vector3, Vector6,
};

use super::lie::{left_jacobian_inv, log, skew};
use super::motion::mean_target_pose;
use super::{CalibrationError, Method, Setup};

/// Standard deviations of the pose noise, per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseModel {
    /// Robot pose rotation noise \[rad\].
    pub robot_rot_std: f64,
    /// Robot pose translation noise \[m\].
    pub robot_trans_std: f64,
    /// Camera (target detection) rotation noise \[rad\].
    pub camera_rot_std: f64,
    /// Camera (target detection) translation noise \[m\].
    pub camera_trans_std: f64,
}

/// Result of [`refine`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Refinement {
    /// `X`: `T_cam2gripper` (eye-in-hand) or `T_cam2base` (eye-to-hand).
    pub x: Isometry3<f64>,
    /// `Y`: `T_target2base` (eye-in-hand) or `T_target2gripper` (eye-to-hand).
    pub target: Isometry3<f64>,
    /// Noise scales used in the last round (given or estimated).
    pub noise: NoiseModel,
    /// Standard deviation of the rotation of `X`, per axis of the robot-side frame \[rad\].
    pub x_rot_std: Vector3<f64>,
    /// Standard deviation of the translation of `X`, per axis of the robot-side frame \[m\].
    pub x_trans_std: Vector3<f64>,
    /// Mahalanobis norm `√(r_iᵀ Σ_i⁻¹ r_i)` of every pose pair's residual (dimensionless).
    pub mahalanobis: Vec<f64>,
}

const ROUNDS: usize = 3;
const MAX_ITERATIONS: usize = 50;
/// Levenberg–Marquardt stops when the predicted cost decrease falls below this fraction of the
/// cost (see [`Problem::solve`]).
const STOP_RATIO: f64 = 1e-12;

/// Residual of pose pair `(h, c)` (rad, m) and the lever `ℓ` of the noise model.
fn residual(
    h: &Isometry3<f64>,
    c: &Isometry3<f64>,
    x: &Isometry3<f64>,
    y: &Isometry3<f64>,
    setup: Setup,
) -> (Vector6<f64>, Vector3<f64>) {
    let t = h * x * c;
    let r_rot = log(&(t.rotation * y.rotation.inverse()));
    let r_trans = t.translation.vector - y.translation.vector;
    let lever = match setup {
        Setup::EyeInHand => t.translation.vector - h.translation.vector,
        Setup::EyeToHand => t.translation.vector,
    };
    let mut r = Vector6::zeros();
    r.fixed_rows_mut::<3>(0).copy_from(&r_rot);
    r.fixed_rows_mut::<3>(3).copy_from(&r_trans);
    (r, lever)
}

/// Residual of one pose pair and the nonzero 3×3 blocks of its Jacobian with respect to
/// `(δφ_X, δp_X, δφ_Y, δp_Y)`, rotation rows over translation rows:
/// `J = [[A, 0, B, 0], [C, R_H, 0, −I]]` with `A = J_l⁻¹(r_rot)·R_H`, `B = −J_l⁻¹(r_rot)ᵀ` and
/// `C = −R_H·[R_X·p_C]×` (`p_C` the translation of the camera pose).
struct Linearisation {
    r: Vector6<f64>,
    a: Matrix3<f64>,
    b: Matrix3<f64>,
    c: Matrix3<f64>,
    rh: Matrix3<f64>,
}

impl Linearisation {
    fn new(
        h: &Isometry3<f64>,
        c: &Isometry3<f64>,
        x: &Isometry3<f64>,
        y: &Isometry3<f64>,
        setup: Setup,
    ) -> Self {
        let (r, _) = residual(h, c, x, y, setup);
        let rh = h.rotation.to_rotation_matrix().into_inner();
        let jl = left_jacobian_inv(&r.fixed_rows::<3>(0).into_owned());
        Linearisation {
            r,
            a: jl * rh,
            b: -jl.transpose(),
            c: -rh * skew(&(x.rotation * c.translation.vector)),
            rh,
        }
    }

    /// Adds this pair's share of the Gauss–Newton system for the (symmetric) information `w`,
    /// weight included: the upper 3×3 blocks of `JᵀWJ` to `hess` (the caller mirrors them into the
    /// lower half) and `JᵀWr` to `grad`; returns `rᵀWr`.
    ///
    /// With the block columns `J_k` and `G_k = W·J_k` (split into rotation and translation rows
    /// `G_kr`, `G_kt`), `H_kl = G_kᵀ·J_l = J_kᵀ·G_l`. The zero and `−I` blocks of `J` leave 14
    /// products of 3×3 matrices instead of a dense 12×6×12 product: `H_12 = G_1tᵀ·R_H`,
    /// `H_13 = G_1rᵀ·B`, `H_23 = R_Hᵀ·G_3t`, and `H_14 = −G_1tᵀ`, `H_24 = −G_2tᵀ`,
    /// `H_34 = −G_3tᵀ`, `H_44 = W_tt` are free.
    fn accumulate(
        &self,
        w: &Matrix6<f64>,
        hess: &mut SMatrix<f64, 12, 12>,
        grad: &mut SVector<f64, 12>,
    ) -> f64 {
        let w_rr: Matrix3<f64> = w.fixed_view::<3, 3>(0, 0).into_owned();
        let w_rt: Matrix3<f64> = w.fixed_view::<3, 3>(0, 3).into_owned();
        let w_tr: Matrix3<f64> = w.fixed_view::<3, 3>(3, 0).into_owned();
        let w_tt: Matrix3<f64> = w.fixed_view::<3, 3>(3, 3).into_owned();
        let (a, b, c, rh) = (&self.a, &self.b, &self.c, &self.rh);
        let (g1r, g1t) = (w_rr * a + w_rt * c, w_tr * a + w_tt * c);
        let g2t = w_tt * rh;
        let (g3r, g3t) = (w_rr * b, w_tr * b);
        let (a_t, b_t, c_t, rh_t) = (a.transpose(), b.transpose(), c.transpose(), rh.transpose());
        let blocks = [
            (0, 0, a_t * g1r + c_t * g1t),
            (0, 3, g1t.transpose() * rh),
            (0, 6, g1r.transpose() * b),
            (0, 9, -g1t.transpose()),
            (3, 3, rh_t * g2t),
            (3, 6, rh_t * g3t),
            (3, 9, -g2t.transpose()),
            (6, 6, b_t * g3r),
            (6, 9, -g3t.transpose()),
            (9, 9, w_tt),
        ];
        for (i, j, block) in blocks {
            let mut view = hess.fixed_view_mut::<3, 3>(i, j);
            view += block;
        }
        let u = w * self.r;
        let (u_r, u_t) = (
            u.fixed_rows::<3>(0).into_owned(),
            u.fixed_rows::<3>(3).into_owned(),
        );
        for (k, g) in [a_t * u_r + c_t * u_t, rh_t * u_t, b_t * u_r, -u_t]
            .iter()
            .enumerate()
        {
            let mut view = grad.fixed_rows_mut::<3>(3 * k);
            view += g;
        }
        self.r.dot(&u)
    }
}

/// Residual of pose pair `(h, c)` and its dense 6×12 Jacobian, assembled from the blocks of
/// [`Linearisation`] (for the finite-difference test).
#[cfg(test)]
fn linearise(
    h: &Isometry3<f64>,
    c: &Isometry3<f64>,
    x: &Isometry3<f64>,
    y: &Isometry3<f64>,
    setup: Setup,
) -> (Vector6<f64>, SMatrix<f64, 6, 12>) {
    let lin = Linearisation::new(h, c, x, y, setup);
    let mut jac = SMatrix::<f64, 6, 12>::zeros();
    jac.fixed_view_mut::<3, 3>(0, 0).copy_from(&lin.a);
    jac.fixed_view_mut::<3, 3>(0, 6).copy_from(&lin.b);
    jac.fixed_view_mut::<3, 3>(3, 0).copy_from(&lin.c);
    jac.fixed_view_mut::<3, 3>(3, 3).copy_from(&lin.rh);
    jac.fixed_view_mut::<3, 3>(3, 9)
        .copy_from(&(-Matrix3::identity()));
    (lin.r, jac)
}

/// Closed-form inverse of the residual covariance `[[a·I, b·L], [b·Lᵀ, b·LLᵀ + s·I]]`
/// (`L = [ℓ]×`, `a = σ_rR² + σ_rC²`, `b = σ_rR²`, `s` the summed translation variance), by the
/// Schur complement `S = s·I + κ·(|ℓ|²·I − ℓℓᵀ)`, `κ = b·(a − b)/a`, whose inverse is
/// `α·I + β·ℓℓᵀ` with `α = 1/(s + κ|ℓ|²)`, `β = κ·α/s`:
/// `Σ⁻¹ = [[I/a + c·(|ℓ|²·I − ℓℓᵀ), −g·L], [g·L, α·I + β·ℓℓᵀ]]` with `g = b·α/a`, `c = b·g/a`.
struct InverseCovariance {
    lever: Vector3<f64>,
    l2: f64,
    inv_a: f64,
    c: f64,
    g: f64,
    alpha: f64,
    beta: f64,
}

impl InverseCovariance {
    /// `None` unless `a, s > 0` (and finite).
    fn new(a: f64, b: f64, s: f64, lever: &Vector3<f64>) -> Option<Self> {
        if !(a > 0.0 && s > 0.0 && a.is_finite() && s.is_finite()) {
            return None;
        }
        let l2 = lever.norm_squared();
        let inv_a = 1.0 / a;
        let kappa = b * (a - b) * inv_a;
        let alpha = 1.0 / (s + kappa * l2);
        let g = b * alpha * inv_a;
        Some(InverseCovariance {
            lever: *lever,
            l2,
            inv_a,
            c: b * g * inv_a,
            g,
            alpha,
            beta: kappa * alpha / s,
        })
    }

    fn matrix(&self) -> Matrix6<f64> {
        let ll = self.lever * self.lever.transpose();
        let l = skew(&self.lever);
        let mut inv = Matrix6::zeros();
        inv.fixed_view_mut::<3, 3>(0, 0).copy_from(
            &(Matrix3::identity() * self.inv_a + (Matrix3::identity() * self.l2 - ll) * self.c),
        );
        inv.fixed_view_mut::<3, 3>(0, 3).copy_from(&(l * -self.g));
        inv.fixed_view_mut::<3, 3>(3, 0).copy_from(&(l * self.g));
        inv.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.alpha + ll * self.beta));
        inv
    }

    /// Rotation and translation parts of `Σ⁻¹·r`, without forming `Σ⁻¹`.
    fn apply(&self, r: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let l = &self.lever;
        let (r_r, r_t): (Vector3<f64>, Vector3<f64>) =
            (r.fixed_rows::<3>(0).into(), r.fixed_rows::<3>(3).into());
        let u_r =
            r_r * self.inv_a + (r_r * self.l2 - l * l.dot(&r_r)) * self.c - l.cross(&r_t) * self.g;
        let u_t = l.cross(&r_r) * self.g + r_t * self.alpha + l * (l.dot(&r_t) * self.beta);
        (u_r, u_t)
    }
}

/// [`InverseCovariance`] as a matrix; `None` unless `a, s > 0`.
fn covariance_inverse(a: f64, b: f64, s: f64, lever: &Vector3<f64>) -> Option<Matrix6<f64>> {
    InverseCovariance::new(a, b, s, lever).map(|inv| inv.matrix())
}

/// Information matrix `Σ⁻¹` of one residual under `noise` (see the module doc).
fn information(noise: &NoiseModel, lever: &Vector3<f64>) -> Option<Matrix6<f64>> {
    let (srr, src) = (noise.robot_rot_std.powi(2), noise.camera_rot_std.powi(2));
    let st = noise.robot_trans_std.powi(2) + noise.camera_trans_std.powi(2);
    covariance_inverse(srr + src, srr, st, lever)
}

/// The sums of one residual `r` in the variance-component fixed point of [`estimate_noise`]
/// under `Σ⁻¹ = inv` (robot and camera equally noisy: `Σ = σ_r²·Q_r + σ_t²·Q_t` with
/// `Q_r = [[2·I, L], [Lᵀ, LLᵀ]]`, `Q_t = [[0, 0], [0, 2·I]]`):
/// `(rᵀΣ⁻¹Q_rΣ⁻¹r, tr(Σ⁻¹Q_r), rᵀΣ⁻¹Q_tΣ⁻¹r, tr(Σ⁻¹Q_t))`. With `u = Σ⁻¹r`,
/// `uᵀQ_ru = |u_r|² + |u_r + ℓ × u_t|²`, `uᵀQ_tu = 2·|u_t|²`, and from the blocks of `Σ⁻¹`
/// `tr(Σ⁻¹Q_r) = 6/a + 4·|ℓ|²·(c − g) + 2·α·|ℓ|²`, `tr(Σ⁻¹Q_t) = 6·α + 2·β·|ℓ|²`.
fn variance_component_terms(inv: &InverseCovariance, r: &Vector6<f64>) -> [f64; 4] {
    let (u_r, u_t) = inv.apply(r);
    let l2 = inv.l2;
    [
        u_r.norm_squared() + (u_r + inv.lever.cross(&u_t)).norm_squared(),
        6.0 * inv.inv_a + 4.0 * l2 * (inv.c - inv.g) + 2.0 * inv.alpha * l2,
        2.0 * u_t.norm_squared(),
        6.0 * inv.alpha + 2.0 * inv.beta * l2,
    ]
}

/// Maximum-likelihood estimate of the noise scales `(σ_r², σ_t²)` from residuals (robot and
/// camera equally noisy), by the multiplicative fixed point of the variance-component
/// likelihood equations, `θ_k ← θ_k · Σ rᵀΣ⁻¹Q_kΣ⁻¹r / Σ tr(Σ⁻¹Q_k)`, corrected for the 12
/// fitted parameters. It uses the rotation–translation correlation through the lever, which
/// separates robot rotation noise from translation noise far better than matching norms.
///
/// `start` is the raw `(σ_r², σ_t²)` of a previous round (the second value returned), from which
/// the fixed point converges in a step or two; `None` starts from moment estimates.
fn estimate_noise(
    residuals: &[(Vector6<f64>, Vector3<f64>, f64)],
    start: Option<(f64, f64)>,
) -> (NoiseModel, (f64, f64)) {
    let (mut wsum, mut rot2, mut trans2) = (0.0, 0.0, 0.0);
    for (r, _, w) in residuals {
        wsum += w;
        rot2 += w * r.fixed_rows::<3>(0).norm_squared();
        trans2 += w * r.fixed_rows::<3>(3).norm_squared();
    }
    let wsum = wsum.max(f64::MIN_POSITIVE);
    let dof = ((6.0 * wsum - 12.0) / (6.0 * wsum)).max(1.0 / (6.0 * wsum));
    // Start: moment estimates, all translation residual attributed to translation noise.
    let (mut sr2, mut st2) = start.unwrap_or((
        (rot2 / wsum / 6.0).max(1e-30),
        (trans2 / wsum / 6.0).max(1e-30),
    ));
    for _ in 0..20 {
        let (mut num_r, mut den_r, mut num_t, mut den_t) = (0.0, 0.0, 0.0, 0.0);
        for (r, l, w) in residuals.iter().filter(|(_, _, w)| *w > 0.0) {
            let Some(inv) = InverseCovariance::new(2.0 * sr2, sr2, 2.0 * st2, l) else {
                continue;
            };
            let [qr, tr_r, qt, tr_t] = variance_component_terms(&inv, r);
            num_r += w * qr;
            den_r += w * tr_r;
            num_t += w * qt;
            den_t += w * tr_t;
        }
        if !(den_r > 0.0 && den_t > 0.0) {
            break;
        }
        let (nr, nt) = (
            (sr2 * num_r / den_r).max(1e-30),
            (st2 * num_t / den_t).max(1e-30),
        );
        let done = (nr / sr2 - 1.0).abs() < 1e-3 && (nt / st2 - 1.0).abs() < 1e-3;
        (sr2, st2) = (nr, nt);
        if done {
            break;
        }
    }
    let raw = (sr2, st2);
    let (sr2, st2) = (sr2 / dof, st2 / dof);
    // Keep both weights finite relative to each other (1 m reference lever).
    let (sr2, st2) = (sr2.max(1e-8 * st2), st2.max(1e-8 * sr2));
    let model = NoiseModel {
        robot_rot_std: sr2.sqrt(),
        robot_trans_std: st2.sqrt(),
        camera_rot_std: sr2.sqrt(),
        camera_trans_std: st2.sqrt(),
    };
    (model, raw)
}

fn retract(
    x: &Isometry3<f64>,
    y: &Isometry3<f64>,
    d: &SVector<f64, 12>,
) -> (Isometry3<f64>, Isometry3<f64>) {
    let v = |k: usize| Vector3::new(d[k], d[k + 1], d[k + 2]);
    let x2 = Isometry3::from_parts(
        Translation3::from(x.translation.vector + v(3)),
        UnitQuaternion::from_scaled_axis(v(0)) * x.rotation,
    );
    let y2 = Isometry3::from_parts(
        Translation3::from(y.translation.vector + v(9)),
        UnitQuaternion::from_scaled_axis(v(6)) * y.rotation,
    );
    (x2, y2)
}

struct Problem<'a> {
    robot: &'a [Isometry3<f64>],
    camera: &'a [Isometry3<f64>],
    weights: &'a [f64],
    setup: Setup,
}

impl Problem<'_> {
    fn cost(&self, x: &Isometry3<f64>, y: &Isometry3<f64>, info: &[Matrix6<f64>]) -> f64 {
        let mut cost = 0.0;
        for (i, inf) in info.iter().enumerate() {
            if self.weights[i] > 0.0 {
                let (r, _) = residual(&self.robot[i], &self.camera[i], x, y, self.setup);
                cost += self.weights[i] * (r.transpose() * inf * r)[0];
            }
        }
        cost
    }

    /// Levenberg–Marquardt with fixed information matrices; returns the final Hessian.
    ///
    /// Stops once the Gauss–Newton model predicts a decrease below [`STOP_RATIO`] of the
    /// cost: the step is then a negligible fraction of the parameters' standard deviations
    /// (`δᵀ·H·δ` is the predicted decrease), so it is taken without re-evaluating the cost.
    fn solve(
        &self,
        x: &mut Isometry3<f64>,
        y: &mut Isometry3<f64>,
        info: &[Matrix6<f64>],
    ) -> SMatrix<f64, 12, 12> {
        let mut lambda = 1e-6;
        let mut hess = SMatrix::<f64, 12, 12>::zeros();
        for _ in 0..MAX_ITERATIONS {
            hess.fill(0.0);
            let mut grad = SVector::<f64, 12>::zeros();
            let mut cost = 0.0;
            for (i, inf) in info.iter().enumerate() {
                if self.weights[i] > 0.0 {
                    let lin = Linearisation::new(&self.robot[i], &self.camera[i], x, y, self.setup);
                    cost += lin.accumulate(&(inf * self.weights[i]), &mut hess, &mut grad);
                }
            }
            hess.fill_lower_triangle_with_upper_triangle();
            let mut improved = false;
            while lambda < 1e12 {
                let mut damped = hess;
                for k in 0..12 {
                    damped[(k, k)] += lambda * hess[(k, k)].max(1e-300);
                }
                let Some(step) = damped.cholesky().map(|c| -c.solve(&grad)) else {
                    lambda *= 10.0;
                    continue;
                };
                let (x2, y2) = retract(x, y, &step);
                if -grad.dot(&step) <= STOP_RATIO * cost {
                    (*x, *y) = (x2, y2);
                    break;
                }
                if self.cost(&x2, &y2, info) <= cost {
                    (*x, *y) = (x2, y2);
                    lambda = (lambda / 10.0).max(1e-12);
                    improved = true;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        hess
    }
}

/// Refines `x0` (and the target pose it implies) by weighted nonlinear least squares over all
/// pose pairs; see the module documentation for the cost and the noise model.
///
/// * `robot` — robot poses as they enter `A·X = X·B`: `T_gripper2base` for eye-in-hand,
///   `T_base2gripper` for eye-to-hand (translation \[m\]).
/// * `camera` — `T_target2cam` (translation \[m\]).
/// * `weights` — per pose-pair weight (`0` drops the pair; `None` = all `1`).
/// * `noise` — known noise scales; `None` estimates them from the residuals.
pub fn refine(
    robot: &[Isometry3<f64>],
    camera: &[Isometry3<f64>],
    setup: Setup,
    x0: &Isometry3<f64>,
    weights: Option<&[f64]>,
    noise: Option<&NoiseModel>,
) -> Result<Refinement, CalibrationError> {
    let n = robot.len();
    if camera.len() != n || weights.is_some_and(|w| w.len() != n) {
        return Err(CalibrationError::LengthMismatch {
            gripper: n,
            camera: camera.len(),
        });
    }
    let ones = vec![1.0; n];
    let weights = weights.unwrap_or(&ones);
    let rx: Vec<_> = (0..n)
        .filter(|&i| weights[i] > 0.0)
        .map(|i| robot[i])
        .collect();
    let ry: Vec<_> = (0..n)
        .filter(|&i| weights[i] > 0.0)
        .map(|i| camera[i])
        .collect();
    if rx.len() < 3 {
        return Err(CalibrationError::TooFewPoses {
            got: rx.len(),
            min: 3,
        });
    }
    let problem = Problem {
        robot,
        camera,
        weights,
        setup,
    };
    let mut x = *x0;
    let mut y = mean_target_pose(&rx, &ry, &x);
    let failed = CalibrationError::SolverFailed {
        method: Method::Refine,
        reason: "singular residual covariance or normal equations",
    };
    let mut model = *noise.unwrap_or(&NoiseModel {
        robot_rot_std: 1.0,
        robot_trans_std: 1.0,
        camera_rot_std: 1.0,
        camera_trans_std: 1.0,
    });
    let mut hess = SMatrix::<f64, 12, 12>::zeros();
    let mut info = vec![Matrix6::identity(); n];
    let mut raw_noise = None;
    for _ in 0..ROUNDS {
        let lin: Vec<_> = (0..n)
            .map(|i| {
                let (r, l) = residual(&robot[i], &camera[i], &x, &y, setup);
                (r, l, weights[i])
            })
            .collect();
        if noise.is_none() {
            let (estimate, raw) = estimate_noise(&lin, raw_noise);
            // Only the ratio of the two variances moves the optimum: once it has settled,
            // another round would not change `X`.
            if raw_noise.is_some_and(|(r0, t0)| ((raw.0 * t0) / (raw.1 * r0) - 1.0).abs() < 1e-2) {
                break;
            }
            (model, raw_noise) = (estimate, Some(raw));
        }
        for (inf, (_, l, _)) in info.iter_mut().zip(&lin) {
            *inf = information(&model, l).ok_or(failed.clone())?;
        }
        hess = problem.solve(&mut x, &mut y, &info);
        if noise.is_some() {
            break;
        }
    }
    // Only the variances of X are reported: with H = L·Lᵀ, (H⁻¹)_kk = |L⁻¹·e_k|², one forward
    // substitution each instead of the whole inverse.
    let l = hess.cholesky().ok_or(failed)?.l();
    let variance = |k: usize| {
        l.solve_lower_triangular(&SVector::<f64, 12>::ith(k, 1.0))
            .map_or(f64::NAN, |u| u.norm_squared())
    };
    let mahalanobis = (0..n)
        .map(|i| {
            let (r, l) = residual(&robot[i], &camera[i], &x, &y, setup);
            let inf = information(&model, &l).unwrap_or(info[i]);
            (r.transpose() * inf * r)[0].max(0.0).sqrt()
        })
        .collect();
    Ok(Refinement {
        x,
        target: y,
        noise: model,
        x_rot_std: Vector3::new(variance(0), variance(1), variance(2)).map(f64::sqrt),
        x_trans_std: Vector3::new(variance(3), variance(4), variance(5)).map(f64::sqrt),
        mahalanobis,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_information_inverts_the_covariance() {
        let lever = Vector3::new(0.3, -0.5, 0.2);
        let (srr, src, st) = (2e-6, 5e-6, 3e-6);
        let l = skew(&lever);
        let mut cov = Matrix6::zeros();
        cov.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * (srr + src)));
        cov.fixed_view_mut::<3, 3>(0, 3).copy_from(&(l * srr));
        cov.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(l.transpose() * srr));
        cov.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(l * l.transpose() * srr + Matrix3::identity() * st));
        let inv = covariance_inverse(srr + src, srr, st, &lever).unwrap();
        assert!((inv * cov - Matrix6::identity()).amax() < 1e-10);
        assert!(covariance_inverse(0.0, 0.0, st, &lever).is_none());
    }

    /// Residual covariance blocks for unit rotation / translation variance (dense `Q_r`, `Q_t`
    /// of [`variance_component_terms`]).
    fn unit_covariances(lever: &Vector3<f64>) -> (Matrix6<f64>, Matrix6<f64>) {
        let l = skew(lever);
        let mut qr = Matrix6::zeros();
        qr.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * 2.0));
        qr.fixed_view_mut::<3, 3>(0, 3).copy_from(&l);
        qr.fixed_view_mut::<3, 3>(3, 0).copy_from(&l.transpose());
        qr.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(l * l.transpose()));
        let mut qt = Matrix6::zeros();
        qt.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * 2.0));
        (qr, qt)
    }

    #[test]
    fn variance_component_terms_match_dense_products() {
        let lever = Vector3::new(0.3, -0.5, 0.2);
        let r = Vector6::new(1e-3, -2e-3, 5e-4, 2e-3, 1e-3, -3e-3);
        let (sr2, st2) = (3e-6, 2e-6);
        let inv = InverseCovariance::new(2.0 * sr2, sr2, 2.0 * st2, &lever).unwrap();
        let dense = inv.matrix();
        let (qr, qt) = unit_covariances(&lever);
        let u = dense * r;
        let expected = [
            (u.transpose() * qr * u)[0],
            dense.component_mul(&qr).sum(),
            (u.transpose() * qt * u)[0],
            dense.component_mul(&qt).sum(),
        ];
        let (u_r, u_t) = inv.apply(&r);
        assert!((u.fixed_rows::<3>(0) - u_r).norm() < 1e-12 * u.norm());
        assert!((u.fixed_rows::<3>(3) - u_t).norm() < 1e-12 * u.norm());
        for (got, want) in variance_component_terms(&inv, &r).iter().zip(expected) {
            assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
        }
    }

    #[test]
    fn block_accumulation_matches_dense_normal_equations() {
        let h = Isometry3::new(Vector3::new(0.3, -0.2, 0.5), Vector3::new(0.4, 0.1, -0.7));
        let c = Isometry3::new(Vector3::new(0.05, 0.02, 0.4), Vector3::new(-0.3, 0.8, 0.2));
        let x = Isometry3::new(
            Vector3::new(0.02, 0.07, -0.03),
            Vector3::new(1.0, -0.5, 0.3),
        );
        let y = Isometry3::new(Vector3::new(0.6, 0.1, 0.2), Vector3::new(0.2, 0.3, -0.1));
        let w = covariance_inverse(5e-6, 2e-6, 3e-6, &Vector3::new(0.3, -0.5, 0.2)).unwrap() * 0.7;
        let (r, jac) = linearise(&h, &c, &x, &y, Setup::EyeInHand);
        let (mut hess, mut grad) = (SMatrix::<f64, 12, 12>::zeros(), SVector::<f64, 12>::zeros());
        let cost = Linearisation::new(&h, &c, &x, &y, Setup::EyeInHand)
            .accumulate(&w, &mut hess, &mut grad);
        hess.fill_lower_triangle_with_upper_triangle();
        let dense = jac.transpose() * w * jac;
        assert!((hess - dense).amax() < 1e-9 * dense.amax());
        assert!((grad - jac.transpose() * w * r).amax() < 1e-9 * grad.amax());
        assert!((cost - (r.transpose() * w * r)[0]).abs() < 1e-12 * cost);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let h = Isometry3::new(Vector3::new(0.3, -0.2, 0.5), Vector3::new(0.4, 0.1, -0.7));
        let c = Isometry3::new(Vector3::new(0.05, 0.02, 0.4), Vector3::new(-0.3, 0.8, 0.2));
        let x = Isometry3::new(
            Vector3::new(0.02, 0.07, -0.03),
            Vector3::new(1.0, -0.5, 0.3),
        );
        let y0 = h * x * c;
        let y = Isometry3::new(
            y0.translation.vector + Vector3::new(0.01, -0.02, 0.005),
            Vector3::zeros(),
        ) * Isometry3::rotation(Vector3::new(0.05, 0.1, -0.02))
            * Isometry3::from_parts(Translation3::identity(), y0.rotation);
        let (r0, jac) = linearise(&h, &c, &x, &y, Setup::EyeInHand);
        for k in 0..12 {
            let mut d = SVector::<f64, 12>::zeros();
            d[k] = 1e-7;
            let (x2, y2) = retract(&x, &y, &d);
            let (r1, _) = linearise(&h, &c, &x2, &y2, Setup::EyeInHand);
            let fd = (r1 - r0) / 1e-7;
            assert!(
                (fd - jac.column(k)).norm() < 1e-5,
                "column {k}: {fd} vs {}",
                jac.column(k)
            );
        }
    }
}
