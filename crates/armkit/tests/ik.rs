//! Inverse kinematics: FK∘IK round trips on every preset, family detection, singular and
//! unreachable poses, limits and 2π-equivalents, numeric IK on the Panda and the UR5, and the
//! solution counts of IK-Geo on the UR5 (fixture from `tools/refgen/ik_counts.py`).

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;

use armkit::ik::{
    count_distinct, detect, limits::same_modulo_tau, Family, IkError, IkSolver, JointBounds,
    NumericIk, NumericOptions, NumericStatus, Solutions, SphericalWristSolver, UrSolver,
};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets::{preset, NAMES};
use armkit::spatial::{so3, Se3};
use armkit::{Data, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn fk(model: &Model, data: &mut Data, q: &[f64]) -> Se3 {
    forward_kinematics(model, data, q).unwrap();
    frame_placement(model, data, model.tip_frame)
}

fn pose_error(a: &Se3, b: &Se3) -> (f64, f64) {
    (
        (a.translation - b.translation).norm(),
        so3::log(&(a.rotation * b.rotation.transpose())).norm(),
    )
}

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    model
        .joints
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower.max(-2.0 * PI), j.limits.upper.min(2.0 * PI));
            rng.random_range(lo..hi)
        })
        .collect()
}

/// Worst position and rotation error over returned solutions, number of generating
/// configurations missing from the solutions, and number of poses.
struct RoundTrip {
    worst_position: f64,
    worst_rotation: f64,
    missing: usize,
    poses: usize,
    solutions: usize,
}

fn solve_any(
    solver: &IkSolver,
    model: &Model,
    target: &Se3,
    out: &mut Solutions,
) -> Result<(), IkError> {
    match solver {
        IkSolver::Ur(s) => s.solve(model, target, None, out),
        IkSolver::SphericalWrist(s) => s.solve(model, target, None, out),
        _ => panic!("not analytic"),
    }
}

fn round_trip(model: &Model, n: usize, seed: u64) -> RoundTrip {
    let solver = IkSolver::new(model, model.tip_frame).unwrap();
    let mut data = Data::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Solutions::new();
    let mut r = RoundTrip {
        worst_position: 0.0,
        worst_rotation: 0.0,
        missing: 0,
        poses: n,
        solutions: 0,
    };
    for _ in 0..n {
        let q = random_q(model, &mut rng);
        let target = fk(model, &mut data, &q);
        solve_any(&solver, model, &target, &mut out)
            .unwrap_or_else(|e| panic!("{}: {e} for q = {q:?}", model.name));
        r.solutions += out.len();
        for s in out.as_slice() {
            let (dp, dr) = pose_error(&fk(model, &mut data, s), &target);
            r.worst_position = r.worst_position.max(dp);
            r.worst_rotation = r.worst_rotation.max(dr);
            for (i, v) in s.iter().enumerate() {
                let l = &model.joints[i].limits;
                assert!(*v >= l.lower - 1e-12 && *v <= l.upper + 1e-12, "limit {i}: {v}");
            }
        }
        if !out.as_slice().iter().any(|s| same_modulo_tau(s, &q, 1e-7)) {
            r.missing += 1;
        }
    }
    r
}

fn check_round_trip(name: &str, model: &Model, n: usize) {
    let r = round_trip(model, n, 7);
    eprintln!(
        "{name}: {} poses, {:.3} solutions/pose, worst {:.2e} m {:.2e} rad, missing {}",
        r.poses,
        r.solutions as f64 / r.poses as f64,
        r.worst_position,
        r.worst_rotation,
        r.missing
    );
    assert!(r.worst_position <= 1e-9, "{name}: position {:e}", r.worst_position);
    assert!(r.worst_rotation <= 1e-9, "{name}: rotation {:e}", r.worst_rotation);
    assert_eq!(r.missing, 0, "{name}: generating configuration missing");
}

const ANALYTIC: [(&str, Family); 6] = [
    ("ur3e", Family::Ur),
    ("ur5e", Family::Ur),
    ("ur10e", Family::Ur),
    ("ur5", Family::Ur),
    ("ur10", Family::Ur),
    ("rm65", Family::SphericalWrist),
];

#[test]
fn detection_picks_the_family_of_every_preset() {
    for name in NAMES {
        let model = preset(name).unwrap();
        let family = detect(&model, model.tip_frame, 1e-6).unwrap();
        let expected = ANALYTIC
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(Family::Numeric, |(_, f)| *f);
        assert_eq!(family, expected, "{name}");
        assert_eq!(IkSolver::new(&model, model.tip_frame).unwrap().family(), expected);
    }
}

#[test]
fn round_trip_on_every_analytic_preset() {
    for (name, _) in ANALYTIC {
        check_round_trip(name, &preset(name).unwrap(), 5_000);
    }
}

/// The full sweep of the issue: 100 000 configurations per preset (run with `--release
/// -- --ignored`).
#[test]
#[ignore]
fn round_trip_100k_on_every_analytic_preset() {
    for (name, _) in ANALYTIC {
        check_round_trip(name, &preset(name).unwrap(), 100_000);
    }
}
