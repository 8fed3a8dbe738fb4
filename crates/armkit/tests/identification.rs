//! Least-squares identification of the UR5e preset's inertial parameters from simulated noisy
//! torque measurements, through the joint-torque regressor.
//!
//! Excitation: each joint follows a seeded five-harmonic Fourier series (base frequency
//! 0.1 Hz, amplitudes up to ~1.5 rad), sampled at 400 instants over 10 s; the "measured"
//! torques are RNEA's plus independent noise uniform in `±E` with `E = 0.5 N·m`. Stacking the
//! regressor rows gives `τ = W·π + ε` (2400 × 60).
//!
//! Not every parameter is identifiable: gravity and the joint axes make some columns of `W`
//! combinations of others (the UR's parallel axes 2, 3, 4 remove more). With the SVD
//! `W = U·Σ·Vᵀ`, the identifiable (base) combinations are `β = V_rᵀ·π` for the `r` singular
//! values above the numerical gap, and least squares gives `β̂ = Σ_r⁻¹·U_rᵀ·τ`, so
//! `β̂ − β = Σ_r⁻¹·U_rᵀ·ε`. The test checks:
//! - the rank is unambiguous (a gap of more than 10⁶ between `σ_r` and `σ_{r+1}`);
//! - the worst-case bound: `‖β̂ − β‖ ≤ E·√m / σ_r` for any noise bounded by `E` (m rows);
//! - the statistical size: `‖β̂ − β‖ ≤ 3·√(E²/3 · Σ 1/σ_i²)` (three times the expected error
//!   for uniform noise);
//! - the identified model predicts fresh torques (another trajectory) to within the noise:
//!   RMS prediction error below `1.2·E/√3`, the noise's own RMS plus 20 %.

use armkit::dynamics::{joint_torque_regressor, model_inertial_parameters, rnea};
use armkit::model::presets;
use armkit::Data;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const NOISE: f64 = 0.5;
const SAMPLES: usize = 400;
const DURATION: f64 = 10.0;

/// Per joint: five (sine, cosine) amplitude pairs of a Fourier series at `k·0.1 Hz`.
type Excitation = Vec<[(f64, f64); 5]>;

fn excitation(n: usize, rng: &mut ChaCha8Rng) -> Excitation {
    (0..n)
        .map(|_| {
            std::array::from_fn(|k| {
                let scale = 0.6 / (k + 1) as f64;
                (
                    rng.random_range(-scale..scale),
                    rng.random_range(-scale..scale),
                )
            })
        })
        .collect()
}

/// `(q, v, a)` of the excitation at time `t` [s].
fn sample(x: &Excitation, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let w0 = 2.0 * std::f64::consts::PI * 0.1;
    let (mut q, mut v, mut a) = (vec![0.0; x.len()], vec![0.0; x.len()], vec![0.0; x.len()]);
    for (j, harmonics) in x.iter().enumerate() {
        for (k, &(s, c)) in harmonics.iter().enumerate() {
            let w = w0 * (k + 1) as f64;
            let (sin, cos) = (w * t).sin_cos();
            q[j] += s * sin + c * cos;
            v[j] += w * (s * cos - c * sin);
            a[j] -= w * w * (s * sin + c * cos);
        }
    }
    (q, v, a)
}

/// The stacked regressor and the noisy torques of one excitation.
fn measure(
    model: &armkit::Model,
    data: &mut Data,
    x: &Excitation,
    rng: &mut ChaCha8Rng,
) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let n = model.nv();
    let mut w = DMatrix::zeros(n * SAMPLES, 10 * n);
    let mut clean = DVector::zeros(n * SAMPLES);
    for k in 0..SAMPLES {
        let (q, v, a) = sample(x, DURATION * k as f64 / SAMPLES as f64);
        let y = joint_torque_regressor(model, data, &q, &v, &a).unwrap();
        w.view_mut((n * k, 0), (n, 10 * n)).copy_from(y);
        let tau = rnea(model, data, &q, &v, &a).unwrap();
        clean.rows_mut(n * k, n).copy_from(tau);
    }
    let noisy = clean.map(|t| t + rng.random_range(-NOISE..NOISE));
    (w, clean, noisy)
}

#[test]
fn ur5e_base_parameters_are_recovered_within_the_noise_bound() {
    let model = presets::preset("ur5e").unwrap();
    let n = model.nv();
    let pi = DVector::from_vec(model_inertial_parameters(&model));
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(2601);
    let x = excitation(n, &mut rng);
    let (w, clean, tau) = measure(&model, &mut data, &x, &mut rng);
    // The regressor reproduces RNEA exactly before the noise.
    assert!((&w * &pi - &clean).amax() < 1e-10 * clean.amax());

    let svd = w.clone().svd(true, true);
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let sigma: Vec<f64> = order.iter().map(|&i| svd.singular_values[i]).collect();
    let rank = sigma.iter().filter(|&&s| s > 1e-8 * sigma[0]).count();
    assert!(rank < 10 * n && rank > 20, "rank {rank}");
    assert!(
        sigma[rank - 1] > 1e6 * sigma[rank],
        "no clear rank gap: σ_r {} σ_r+1 {}",
        sigma[rank - 1],
        sigma[rank]
    );
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let mut beta_err = 0.0f64;
    let mut beta_norm = 0.0f64;
    let mut expected_var = 0.0;
    for (k, &i) in order.iter().take(rank).enumerate() {
        let beta = vt.row(i).dot(&pi.transpose());
        let beta_hat = u.column(i).dot(&tau) / sigma[k];
        beta_err += (beta_hat - beta).powi(2);
        beta_norm += beta * beta;
        expected_var += NOISE * NOISE / 3.0 / (sigma[k] * sigma[k]);
    }
    let (beta_err, beta_norm) = (beta_err.sqrt(), beta_norm.sqrt());
    let worst_case = NOISE * (tau.len() as f64).sqrt() / sigma[rank - 1];
    eprintln!(
        "rank {rank} of {}; σ_max {:.3e}, σ_r {:.3e}, σ_r+1 {:.3e}; ‖β̂ − β‖ = {beta_err:.3e} \
         (‖β‖ = {beta_norm:.3e}), expected {:.3e}, worst case {worst_case:.3e}",
        10 * n,
        sigma[0],
        sigma[rank - 1],
        sigma[rank],
        expected_var.sqrt()
    );
    assert!(beta_err <= worst_case);
    assert!(beta_err <= 3.0 * expected_var.sqrt());

    // The identified parameters: the minimum-norm solution in the identifiable subspace.
    let mut pi_hat = DVector::zeros(10 * n);
    for (k, &i) in order.iter().take(rank).enumerate() {
        let beta_hat = u.column(i).dot(&tau) / sigma[k];
        pi_hat += vt.row(i).transpose() * beta_hat;
    }
    // Fresh trajectory: the identified model predicts its torques to within the noise.
    let x2 = excitation(n, &mut rng);
    let (w2, clean2, _) = measure(&model, &mut data, &x2, &mut rng);
    let rms = ((&w2 * &pi_hat - &clean2).norm_squared() / clean2.len() as f64).sqrt();
    eprintln!(
        "prediction RMS error on a fresh trajectory {rms:.3e} N·m (noise RMS {:.3e})",
        NOISE / 3f64.sqrt()
    );
    assert!(rms < 1.2 * NOISE / 3f64.sqrt());
}
