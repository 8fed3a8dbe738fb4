//! Analytic IK on the UR5 URDF (joint frames differ from the DH frames; axes alternate z/y;
//! elbow limited to ±π): detection, FK∘IK round trips, and agreement with the UR5 DH preset.

use std::f64::consts::PI;
use std::path::PathBuf;

use armkit::ik::{limits::same_modulo_tau, Family, IkError, IkSolver, Solutions, UrSolver};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets::preset;
use armkit::spatial::{so3, Se3};
use armkit::{Data, Model};
use armkit_urdf::{load_urdf, UrdfOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn ur5_urdf() -> Model {
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let options = UrdfOptions {
        package_dirs: vec![fixtures.join("robots/ur5")],
        ..Default::default()
    };
    load_urdf(
        &fixtures.join("robots/ur5/ur_description/urdf/ur5_robot.urdf"),
        &options,
    )
    .unwrap()
    .model
}

fn tool0(model: &Model) -> usize {
    model.frame_id("tool0").unwrap()
}

fn fk(model: &Model, data: &mut Data, q: &[f64]) -> Se3 {
    forward_kinematics(model, data, q).unwrap();
    frame_placement(model, data, tool0(model))
}

fn round_trip(n: usize) {
    let model = ur5_urdf();
    let solver = IkSolver::new(&model, tool0(&model)).unwrap();
    assert_eq!(solver.family(), Family::Ur);
    let IkSolver::Ur(solver) = solver else {
        unreachable!()
    };
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut out = Solutions::new();
    let (mut worst_p, mut worst_r, mut missing, mut total) = (0.0f64, 0.0f64, 0, 0);
    for _ in 0..n {
        let q: Vec<f64> = model
            .joints
            .iter()
            .map(|j| rng.random_range(j.limits.lower..j.limits.upper))
            .collect();
        let target = fk(&model, &mut data, &q);
        solver.solve(&model, &target, None, &mut out).unwrap();
        total += out.len();
        for s in out.as_slice() {
            let t = fk(&model, &mut data, s);
            worst_p = worst_p.max((t.translation - target.translation).norm());
            worst_r = worst_r.max(so3::log(&(t.rotation * target.rotation.transpose())).norm());
            assert!(s[2].abs() <= PI + 1e-12, "elbow outside ±π: {}", s[2]);
        }
        if !out.as_slice().iter().any(|s| same_modulo_tau(s, &q, 1e-7)) {
            missing += 1;
        }
    }
    eprintln!(
        "ur5 urdf: {n} poses, {:.3} solutions/pose, worst {worst_p:.2e} m {worst_r:.2e} rad, missing {missing}",
        total as f64 / n as f64
    );
    assert!(
        worst_p <= 1e-9 && worst_r <= 1e-9,
        "{worst_p:e} m {worst_r:e} rad"
    );
    assert_eq!(missing, 0);
}

#[test]
fn ur5_urdf_round_trip() {
    round_trip(5_000);
}

/// The full sweep of the issue (run with `--release -- --ignored`).
#[test]
#[ignore]
fn ur5_urdf_round_trip_100k() {
    round_trip(100_000);
}

#[test]
fn urdf_and_dh_ur5_give_the_same_solution_sets() {
    // tool0 = RotZ(π)·(DH flange) in the URDF's base, whose base_link is turned by π: solve
    // the same physical pose with both and compare the joint values.
    let urdf = ur5_urdf();
    let dh = preset("ur5").unwrap();
    let su = UrSolver::new(&urdf, tool0(&urdf)).unwrap();
    let sd = UrSolver::new(&dh, dh.tip_frame).unwrap();
    let (mut du, mut dd) = (Data::new(&urdf), Data::new(&dh));
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut ou, mut od) = (Solutions::new(), Solutions::new());
    for _ in 0..200 {
        let q: Vec<f64> = (0..6).map(|_| rng.random_range(-PI..PI)).collect();
        let tu = fk(&urdf, &mut du, &q);
        let td = {
            forward_kinematics(&dh, &mut dd, &q).unwrap();
            frame_placement(&dh, &dd, dh.tip_frame)
        };
        su.solve(&urdf, &tu, None, &mut ou).unwrap();
        sd.solve(&dh, &td, None, &mut od).unwrap();
        // The URDF's elbow limit (±π) never removes a solution whose elbow is in (−π, π].
        assert_eq!(ou.len(), od.len());
        for s in ou.as_slice() {
            assert!(od.as_slice().iter().any(|t| same_modulo_tau(s, t, 1e-7)));
        }
    }
}

#[test]
fn a_solver_refuses_another_model() {
    let urdf = ur5_urdf();
    let dh = preset("ur5").unwrap();
    let su = UrSolver::new(&urdf, tool0(&urdf)).unwrap();
    let mut out = Solutions::new();
    let err = su.solve(&dh, &Se3::identity(), None, &mut out).unwrap_err();
    assert!(matches!(err, IkError::ModelMismatch { .. }), "{err}");
}
