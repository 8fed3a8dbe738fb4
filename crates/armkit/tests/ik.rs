//! Inverse kinematics: FK∘IK round trips on every preset, family detection, singular and
//! unreachable poses, limits and 2π-equivalents, numeric IK on the Panda and the UR5, and the
//! solution counts of IK-Geo on the UR5 (fixture from `tools/refgen/ik_counts.py`).

use std::f64::consts::PI;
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
                assert!(
                    *v >= l.lower - 1e-12 && *v <= l.upper + 1e-12,
                    "limit {i}: {v}"
                );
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
    assert!(
        r.worst_position <= 1e-9,
        "{name}: position {:e}",
        r.worst_position
    );
    assert!(
        r.worst_rotation <= 1e-9,
        "{name}: rotation {:e}",
        r.worst_rotation
    );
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
        assert_eq!(
            IkSolver::new(&model, model.tip_frame).unwrap().family(),
            expected
        );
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

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn matrix_pose(v: &serde_json::Value) -> Se3 {
    let mut m = nalgebra::Matrix4::zeros();
    for (r, row) in v.as_array().unwrap().iter().enumerate() {
        for (c, x) in row.as_array().unwrap().iter().enumerate() {
            m[(r, c)] = x.as_f64().unwrap();
        }
    }
    Se3::try_from_matrix(&m, 1e-9).unwrap()
}

#[test]
fn ur5_solution_counts_match_ik_geo() {
    let text = std::fs::read_to_string(fixtures().join("ik_ur5_counts.json")).unwrap();
    let fx: serde_json::Value = serde_json::from_str(&text).unwrap();
    let model = preset("ur5").unwrap();
    let frame = model.frame_id(fx["frame"].as_str().unwrap()).unwrap();
    let solver = UrSolver::new(&model, frame).unwrap();
    let mut out = Solutions::new();
    let mut histogram = [0usize; 9];
    let cases = fx["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 1000);
    for (i, case) in cases.iter().enumerate() {
        let target = matrix_pose(&case["matrix"]);
        solver.solve(&model, &target, None, &mut out).unwrap();
        let n = count_distinct(out.as_slice(), 1e-6);
        assert_eq!(n, case["count"].as_u64().unwrap() as usize, "case {i}");
        histogram[n] += 1;
    }
    eprintln!(
        "ur5 counts: 8: {}, 6: {}, 4: {}, 2: {}",
        histogram[8], histogram[6], histogram[4], histogram[2]
    );
}

#[test]
fn wrist_singularity_is_flagged_and_keeps_the_seed() {
    let model = preset("ur5").unwrap();
    let solver = UrSolver::new(&model, model.tip_frame).unwrap();
    let mut data = Data::new(&model);
    let mut out = Solutions::new();
    for q5 in [0.0, 1e-7, -5e-7] {
        let q = [0.3, -1.0, 1.2, -0.5, q5, 0.7];
        let target = fk(&model, &mut data, &q);
        solver.solve(&model, &target, Some(&q), &mut out).unwrap();
        assert!(!out.is_empty());
        let mut found = false;
        for (s, flags) in out.iter() {
            let (dp, dr) = pose_error(&fk(&model, &mut data, s), &target);
            assert!(dp < 1e-9 && dr < 1e-9, "q5 = {q5}: {dp:e} {dr:e}");
            if (s[4].sin()).abs() < 1e-6 {
                assert!(flags.wrist, "q5 = {q5}: {s:?} not flagged");
            }
            found |= same_modulo_tau(s, &q, 1e-6);
        }
        assert!(
            found,
            "q5 = {q5}: the seed's configuration is not among the solutions"
        );
    }
    // Exactly singular: joint 6 keeps the seed's value.
    let q = [0.3, -1.0, 1.2, -0.5, 0.0, 0.7];
    let target = fk(&model, &mut data, &q);
    let seed = [0.0, 0.0, 0.0, 0.0, 0.0, -1.3];
    solver
        .solve(&model, &target, Some(&seed), &mut out)
        .unwrap();
    let (s, flags) = out.iter().find(|(s, _)| s[4].abs() < 1e-9).unwrap();
    assert!(flags.wrist);
    assert!((s[5] + 1.3).abs() < 1e-12);
}

#[test]
fn stretched_arm_is_an_elbow_singularity() {
    let model = preset("ur5").unwrap();
    let solver = UrSolver::new(&model, model.tip_frame).unwrap();
    let mut data = Data::new(&model);
    let mut out = Solutions::new();
    let q = [0.5, -0.7, 0.0, 0.4, 1.1, -0.2];
    let target = fk(&model, &mut data, &q);
    solver.solve(&model, &target, None, &mut out).unwrap();
    let (s, flags) = out
        .iter()
        .find(|(s, _)| same_modulo_tau(*s, &q, 1e-6))
        .unwrap();
    assert!(flags.elbow && !flags.wrist, "{flags:?}");
    let (dp, dr) = pose_error(&fk(&model, &mut data, s), &target);
    assert!(dp < 1e-9 && dr < 1e-9);
    // A little further is out of reach.
    let far = Se3::new(target.rotation, target.translation * 2.0);
    assert!(matches!(
        solver.solve(&model, &far, None, &mut out),
        Err(IkError::Unreachable { .. })
    ));
}

#[test]
fn wrist_centre_on_the_base_axis() {
    // RM65 (no shoulder offset): joint 1 is free, flagged as a shoulder singularity.
    let model = preset("rm65").unwrap();
    let solver = SphericalWristSolver::new(&model, model.tip_frame).unwrap();
    let mut data = Data::new(&model);
    let q = [0.2, 0.4, 0.3, 0.5, 0.8, -0.4];
    let flange = fk(&model, &mut data, &q);
    let wrist = data.joint_placements[4].translation; // joint 5's origin is the wrist centre
    let c = flange.rotation.transpose() * (wrist - flange.translation);
    let r = so3::exp(&nalgebra::Vector3::new(0.3, -0.5, 0.2));
    let w = nalgebra::Vector3::new(0.0, 0.0, 0.55);
    let target = Se3::new(r, w - r * c);
    let mut out = Solutions::new();
    solver
        .solve(
            &model,
            &target,
            Some(&[0.25, 0.0, 0.0, 0.0, 0.0, 0.0]),
            &mut out,
        )
        .unwrap();
    assert!(!out.is_empty());
    for (s, flags) in out.iter() {
        assert!(flags.shoulder);
        assert!(
            (s[0] - 0.25).abs() < 1e-12,
            "joint 1 keeps the seed: {}",
            s[0]
        );
        let (dp, dr) = pose_error(&fk(&model, &mut data, s), &target);
        assert!(dp < 1e-9 && dr < 1e-9, "{dp:e} {dr:e}");
    }
    // UR5 (shoulder offset d4): a wrist point on the base axis cannot be reached.
    let model = preset("ur5").unwrap();
    let solver = UrSolver::new(&model, model.tip_frame).unwrap();
    let mut data = Data::new(&model);
    let q = [0.2, -0.9, 1.0, 0.5, 0.8, -0.4];
    let flange = fk(&model, &mut data, &q);
    let wrist = data.joint_placements[5].translation; // on axes 5 and 6
    let c = flange.rotation.transpose() * (wrist - flange.translation);
    let target = Se3::new(r, w - r * c);
    let err = solver.solve(&model, &target, None, &mut out).unwrap_err();
    assert!(matches!(err, IkError::Unreachable { .. }), "{err}");
}

#[test]
fn unreachable_pose_gives_a_flagged_least_squares_configuration() {
    let mut data;
    for name in ["ur5e", "rm65"] {
        let model = preset(name).unwrap();
        data = Data::new(&model);
        let solver = IkSolver::new(&model, model.tip_frame).unwrap();
        let target = Se3::new(
            so3::exp(&nalgebra::Vector3::new(0.1, 0.2, 0.3)),
            nalgebra::Vector3::new(2.0, 1.0, 0.5),
        );
        let mut out = Solutions::new();
        let err = solve_any(&solver, &model, &target, &mut out).unwrap_err();
        let IkError::Unreachable { nearest, residual } = err else {
            panic!("{name}: {err}")
        };
        assert!(residual > 0.5, "{name}: residual {residual}");
        let q = nearest.expect("least-squares configuration");
        let (dp, _) = pose_error(&fk(&model, &mut data, &q), &target);
        assert!(
            dp > 0.5,
            "{name}: the least-squares configuration is not a solution"
        );
        assert!(out.is_empty());
    }
}

#[test]
fn outside_limits_and_bad_input_are_typed() {
    let mut model = preset("ur5").unwrap();
    model.joints[0].limits.lower = 1.0;
    model.joints[0].limits.upper = 1.1;
    let solver = UrSolver::new(&model, model.tip_frame).unwrap();
    let mut data = Data::new(&model);
    let target = fk(&model, &mut data, &[-2.0, -1.0, 1.0, 0.3, 0.4, 0.5]);
    let mut out = Solutions::new();
    let err = solver.solve(&model, &target, None, &mut out).unwrap_err();
    assert!(
        matches!(err, IkError::OutsideLimits { count } if count > 0),
        "{err}"
    );
    let mut nan = target;
    nan.translation.x = f64::NAN;
    assert!(matches!(
        solver.solve(&model, &nan, None, &mut out),
        Err(IkError::Input(_))
    ));
    let other = preset("ur10").unwrap();
    assert!(matches!(
        solver.solve(&other, &target, None, &mut out),
        Err(IkError::ModelMismatch { .. })
    ));
    // A solver of one family refuses a model of another.
    assert!(matches!(
        SphericalWristSolver::new(&model, model.tip_frame),
        Err(IkError::NotApplicable { .. })
    ));
    assert!(matches!(
        UrSolver::new(&preset("panda").unwrap(), 0),
        Err(IkError::NotApplicable { .. })
    ));
}

#[test]
fn equivalents_and_nearest_seed() {
    let model = preset("ur5").unwrap();
    let solver = UrSolver::new(&model, model.tip_frame).unwrap();
    let mut data = Data::new(&model);
    let q = [0.5, -1.0, 1.5, -0.3, 1.0, 2.0];
    let target = fk(&model, &mut data, &q);
    let mut out = Solutions::new();
    solver.solve(&model, &target, None, &mut out).unwrap();
    assert_eq!(out.len(), 8);
    let bounds = JointBounds::from_model(&model);
    for s in out.as_slice() {
        // ±2π on every joint: each value has two equivalents inside the limits.
        let all: Vec<_> = bounds.equivalents(s).collect();
        assert_eq!(all.len(), 64);
        assert!(all.iter().all(|e| same_modulo_tau(e, s, 1e-12)));
    }
    let seed = [0.5 - 2.0 * PI, -1.0, 1.5, -0.3, 1.0, 2.0 - 2.0 * PI];
    out.sort_nearest(&seed, &bounds, None);
    let first = out.as_slice()[0];
    assert!(
        first.iter().zip(&seed).all(|(a, b)| (a - b).abs() < 1e-9),
        "{first:?}"
    );
    assert_eq!(out.nearest(&seed, None), Some(0));
}

fn numeric_success(
    model: &Model,
    n: usize,
    budget_ms: u64,
    max_restarts: usize,
) -> (f64, f64, f64) {
    let mut ik = NumericIk::new(
        model,
        model.tip_frame,
        NumericOptions {
            time_budget: std::time::Duration::from_millis(budget_ms),
            max_restarts,
            ..Default::default()
        },
    )
    .unwrap();
    let mut data = Data::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut q_out = vec![0.0; model.nv()];
    let mut ok = 0;
    let mut times = Vec::with_capacity(n);
    for _ in 0..n {
        let q = random_q(model, &mut rng);
        let target = fk(model, &mut data, &q);
        let t0 = std::time::Instant::now();
        let report = ik.solve(model, &target, None, &mut q_out).unwrap();
        times.push(t0.elapsed().as_secs_f64());
        if report.status == NumericStatus::Converged {
            let (dp, dr) = pose_error(&fk(model, &mut data, &q_out), &target);
            assert!(dp <= 1e-6 && dr <= 1e-6);
            model.check_limits(&q_out).unwrap();
            ok += 1;
        }
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / n as f64;
    (ok as f64 / n as f64, times[n / 2], mean)
}

#[test]
fn numeric_ik_on_panda_and_ur5() {
    for name in ["panda", "ur5"] {
        let model = preset(name).unwrap();
        // Deterministic: bounded by restarts, not by the (debug-build, shared-CPU) clock.
        let (rate, median, mean) = numeric_success(&model, 200, 60_000, 100);
        eprintln!(
            "{name}: numeric success {:.2} %, median {:.1} µs, mean {:.1} µs (debug)",
            rate * 100.0,
            median * 1e6,
            mean * 1e6
        );
        assert!(rate >= 0.98, "{name}: {rate}");
    }
}

/// The sweep of the issue: 10 000 poses, 5 ms each (run with `--release -- --ignored`).
#[test]
#[ignore]
fn numeric_ik_10k_on_panda_and_ur5() {
    for name in ["panda", "ur5"] {
        let model = preset(name).unwrap();
        let (rate, median, mean) = numeric_success(&model, 10_000, 5, usize::MAX);
        eprintln!(
            "{name}: numeric success {:.3} %, median {:.1} µs, mean {:.1} µs",
            rate * 100.0,
            median * 1e6,
            mean * 1e6
        );
        assert!(rate >= 0.995, "{name}: {rate}");
    }
}

#[test]
fn numeric_ik_rejects_bad_input() {
    let model = preset("panda").unwrap();
    let mut ik = NumericIk::new(&model, model.tip_frame, NumericOptions::default()).unwrap();
    let mut q = vec![0.0; 7];
    assert!(ik
        .solve(&model, &Se3::identity(), Some(&[0.0; 3]), &mut q)
        .is_err());
    assert!(ik
        .solve(&model, &Se3::identity(), None, &mut [0.0; 6])
        .is_err());
    let mut far = Se3::identity();
    far.translation.x = 5.0;
    ik.options.time_budget = std::time::Duration::from_millis(2);
    let r = ik.solve(&model, &far, None, &mut q).unwrap();
    assert_ne!(r.status, NumericStatus::Converged);
}

/// `IkSolver::solve`, the one entry for every family: every solution it returns reaches the
/// target; analytic families list every 2π-equivalent inside the limits on request; the
/// numeric solver returns distinct solutions from several starts; failures are statuses.
#[test]
fn solve_answers_every_family_with_a_status() {
    use armkit::ik::{IkQuery, IkStatus};
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for name in ["ur5e", "rm65", "panda"] {
        let model = preset(name).unwrap();
        let mut data = Data::new(&model);
        let mut solver = IkSolver::new(&model, model.tip_frame).unwrap();
        for _ in 0..5 {
            let q = random_q(&model, &mut rng);
            let target = fk(&model, &mut data, &q);
            let query = IkQuery {
                seed: Some(&q),
                all_equivalents: true,
                numeric_starts: 8,
            };
            let status = solver.solve(&model, &target, &query).unwrap();
            let IkStatus::Solved {
                solutions,
                singular,
                ..
            } = &status
            else {
                panic!("{name}: {status:?}");
            };
            assert_eq!(solutions.len(), singular.len());
            assert!(!solutions.is_empty());
            for s in solutions {
                let (dp, dr) = pose_error(&fk(&model, &mut data, s), &target);
                assert!(dp < 1e-5 && dr < 1e-5, "{name}: {dp} {dr}");
                for (v, j) in s.iter().zip(&model.joints) {
                    assert!(*v >= j.limits.lower - 1e-9 && *v <= j.limits.upper + 1e-9);
                }
            }
            for (i, a) in solutions.iter().enumerate() {
                assert!(
                    solutions[..i].iter().all(|b| a != b),
                    "{name}: duplicate solution"
                );
            }
            if name == "panda" {
                // Distinct modulo 2π, from several starts.
                for (i, a) in solutions.iter().enumerate() {
                    assert!(solutions[..i].iter().all(|b| !same_modulo_tau(a, b, 1e-4)));
                }
            } else {
                // The seed's own configuration is among the equivalents, nearest first.
                assert!(same_modulo_tau(&solutions[0], &q, 1e-6) || solutions[0] == q);
            }
        }
        let far = Se3::new(
            nalgebra::Matrix3::identity(),
            nalgebra::Vector3::new(5.0, 0.0, 0.0),
        );
        let status = solver.solve(&model, &far, &IkQuery::default()).unwrap();
        assert!(status.solutions().is_empty());
        let expected = if name == "panda" {
            "not_converged"
        } else {
            "unreachable"
        };
        assert_eq!(status.name(), expected, "{name}");
        let bad = IkQuery {
            seed: Some(&[0.0, 1.0]),
            ..IkQuery::default()
        };
        assert!(
            solver.solve(&model, &far, &bad).is_err(),
            "{name}: a seed of two values"
        );
    }
}
