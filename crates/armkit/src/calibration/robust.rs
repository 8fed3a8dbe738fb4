//! Outlier-robust hand-eye calibration: least-median-of-squares RANSAC over minimal sets of
//! three pose pairs (three motions, the Park–Martin closed form), then iteratively reweighted
//! [`refine`] with a Huber loss on the Mahalanobis residual, re-classifying every pose pair
//! against the χ²₆ 99.9 % bound until the inlier set is stable.

use nalgebra::Isometry3;

use super::degeneracy::check_motions;
use super::motion::{mean_target_pose, Motion};
use super::park::park;
use super::refine::{refine, NoiseModel, Refinement};
use super::{lie, CalibrationError, Setup};

/// χ²₆ quantile at 99.9 %: a pose pair beyond it is rejected.
const CHI2_6_999: f64 = 22.458;
/// Huber threshold on the Mahalanobis norm (√ of the χ²₆ 95 % quantile).
const HUBER_K: f64 = 3.548;
/// Most minimal sets tried (all of them when there are fewer).
const MAX_HYPOTHESES: usize = 100;
const MAX_REWEIGHTS: usize = 6;

/// Result of [`robust_refine`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RobustFit {
    /// The refinement on the inliers.
    pub refinement: Refinement,
    /// `inlier[i]` is false for the rejected pose pairs.
    pub inlier: Vec<bool>,
}

/// Deterministic SplitMix64 generator for drawing minimal sets.
struct SplitMix(u64);

impl SplitMix {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % n as u64) as usize
    }
}

fn triples(n: usize) -> Vec<[usize; 3]> {
    let total = n * (n - 1) * (n - 2) / 6;
    if total <= MAX_HYPOTHESES {
        let mut out = Vec::with_capacity(total);
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    out.push([i, j, k]);
                }
            }
        }
        return out;
    }
    let mut rng = SplitMix(0x5EED_CA11_B4A7_E000);
    (0..MAX_HYPOTHESES)
        .map(|_| loop {
            let t = [rng.below(n), rng.below(n), rng.below(n)];
            if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                break t;
            }
        })
        .collect()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Robust estimate over `robot` (as in [`refine`]) and `camera` poses. `min_rotation` and
/// `min_axis_spread` \[rad\] are the degeneracy thresholds a minimal set must pass.
pub fn robust_refine(
    robot: &[Isometry3<f64>],
    camera: &[Isometry3<f64>],
    setup: Setup,
    noise: Option<&NoiseModel>,
    min_rotation: f64,
    min_axis_spread: f64,
) -> Result<RobustFit, CalibrationError> {
    let n = robot.len();
    let min_inliers = 3.max(n.div_ceil(2));
    // Length that makes a rotation residual [rad] comparable with a translation one [m].
    let lever = median(
        &mut camera
            .iter()
            .map(|c| c.translation.vector.norm())
            .collect::<Vec<_>>(),
    );
    let distance = |x: &Isometry3<f64>, y: &Isometry3<f64>, i: usize| {
        let t = robot[i] * x * camera[i];
        let rot = lie::log(&(t.rotation * y.rotation.inverse())).norm();
        let trans = (t.translation.vector - y.translation.vector).norm();
        (trans * trans + (lever * rot).powi(2)).sqrt()
    };
    let mut best: Option<(f64, Vec<f64>)> = None;
    for [i, j, k] in triples(n) {
        let motions = [
            Motion::between(robot, camera, i, j),
            Motion::between(robot, camera, i, k),
            Motion::between(robot, camera, j, k),
        ];
        if check_motions(&motions, min_rotation, min_axis_spread).is_err() {
            continue;
        }
        let Ok(x) = park(&motions) else { continue };
        let y = mean_target_pose(
            &[robot[i], robot[j], robot[k]],
            &[camera[i], camera[j], camera[k]],
            &x,
        );
        let d: Vec<f64> = (0..n).map(|m| distance(&x, &y, m)).collect();
        let med = median(&mut d.clone());
        if best.as_ref().is_none_or(|(b, _)| med < *b) {
            best = Some((med, d));
        }
    }
    let (med, d) = best.ok_or(CalibrationError::TooFewInliers {
        inliers: 0,
        total: n,
        min: min_inliers,
    })?;
    let mut inlier: Vec<bool> = d.iter().map(|&di| di <= 3.0 * med).collect();
    let mut weights: Vec<f64> = inlier.iter().map(|&b| f64::from(u8::from(b))).collect();
    let too_few = |inlier: &[bool]| {
        let count = inlier.iter().filter(|&&b| b).count();
        (count < min_inliers).then_some(CalibrationError::TooFewInliers {
            inliers: count,
            total: n,
            min: min_inliers,
        })
    };
    if let Some(e) = too_few(&inlier) {
        return Err(e);
    }
    let inlier_robot: Vec<_> = (0..n).filter(|&i| inlier[i]).map(|i| robot[i]).collect();
    let inlier_camera: Vec<_> = (0..n).filter(|&i| inlier[i]).map(|i| camera[i]).collect();
    let start = park(&super::motion::all_pair_motions(
        &inlier_robot,
        &inlier_camera,
    ))?;
    let mut fit = refine(robot, camera, setup, &start, Some(&weights), noise)?;
    for _ in 0..MAX_REWEIGHTS {
        let next: Vec<bool> = fit
            .mahalanobis
            .iter()
            .map(|&m| m * m <= CHI2_6_999)
            .collect();
        if let Some(e) = too_few(&next) {
            return Err(e);
        }
        let changed = next != inlier;
        inlier = next;
        weights = fit
            .mahalanobis
            .iter()
            .zip(&inlier)
            .map(|(&m, &ok)| {
                if !ok {
                    0.0
                } else if m <= HUBER_K {
                    1.0
                } else {
                    HUBER_K / m
                }
            })
            .collect();
        let x0 = fit.x;
        fit = refine(robot, camera, setup, &x0, Some(&weights), noise)?;
        if !changed {
            break;
        }
    }
    Ok(RobustFit {
        refinement: fit,
        inlier,
    })
}
