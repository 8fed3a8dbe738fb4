//! RNEA, CRBA, ABA, gravity and nonlinear effects of the UR5 and Panda URDFs and of the UR5e
//! preset against pinocchio 4.1 (fixtures from `tools/refgen/dynamics.py` / `dyn_ref.py`).

use std::path::PathBuf;

use armkit::dynamics::{
    aba, crba, gravity, newton_euler, nonlinear_effects, rnea, rnea_with_forces,
};
use armkit::model::presets;
use armkit::spatial::Force;
use armkit::{Data, Model};
use armkit_urdf::{load_urdf, UrdfOptions};
use nalgebra::Vector3;
use serde_json::Value;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// max |got − expected| / max(1, |expected|∞).
fn rel(got: &[f64], expected: &[f64]) -> f64 {
    assert_eq!(got.len(), expected.len());
    let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(expected)
        .fold(0.0f64, |m, (g, e)| m.max((g - e).abs()))
        / scale
}

fn check(model: &Model, fixture: &str) {
    let fx: Value =
        serde_json::from_str(&std::fs::read_to_string(fixtures().join(fixture)).unwrap()).unwrap();
    let g = vector(&fx["meta"]["gravity"]);
    assert_eq!(Vector3::from_column_slice(&g), model.gravity);
    let mut data = Data::new(model);
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= 100);
    let mut worst = [0.0f64; 5];
    for case in cases {
        let (q, v, a, tau) = (
            vector(&case["q"]),
            vector(&case["v"]),
            vector(&case["a"]),
            vector(&case["tau"]),
        );
        let r = rnea(model, &mut data, &q, &v, &a).unwrap();
        worst[0] = worst[0].max(rel(r.as_slice(), &vector(&case["rnea_tau"])));
        let m = crba(model, &mut data, &q).unwrap();
        let expected: Vec<f64> = case["crba_M"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(vector)
            .collect();
        let got: Vec<f64> = m.transpose().iter().copied().collect(); // row-major
        worst[1] = worst[1].max(rel(&got, &expected));
        let dd = aba(model, &mut data, &q, &v, &tau).unwrap();
        worst[2] = worst[2].max(rel(dd.as_slice(), &vector(&case["aba_ddq"])));
        let gg = gravity(model, &mut data, &q).unwrap();
        worst[3] = worst[3].max(rel(gg.as_slice(), &vector(&case["gravity_g"])));
        let nle = nonlinear_effects(model, &mut data, &q, &v).unwrap();
        worst[4] = worst[4].max(rel(nle.as_slice(), &vector(&case["nle"])));
    }
    for (name, w) in ["rnea", "crba", "aba", "gravity", "nle"].iter().zip(worst) {
        assert!(w < 1e-10, "{fixture}: {name} relative deviation {w:e}");
    }
}

#[test]
fn ur5_urdf_dynamics_match_pinocchio() {
    let path = fixtures().join("robots/ur5/ur_description/urdf/ur5_robot.urdf");
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/ur5")],
        ..Default::default()
    };
    check(
        &load_urdf(&path, &options).unwrap().model,
        "dynamics_ur5.json",
    );
}

#[test]
fn panda_urdf_dynamics_match_pinocchio() {
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/panda")],
        lock: vec!["panda_finger_joint1".into(), "panda_finger_joint2".into()],
        ..Default::default()
    };
    check(
        &load_urdf(&path, &options).unwrap().model,
        "dynamics_panda.json",
    );
}

#[test]
fn ur5e_preset_dynamics_match_pinocchio() {
    let model = presets::preset("ur5e").unwrap();
    check(&model, "dynamics_ur5e.json");
}

/// The end-effector wrench: pinocchio's RNEA with the environment pushing on the flange with
/// `w` equals armkit's RNEA with that external force on the last body, and the seed's Newton–Euler
/// recursion with the end effector pushing on the environment with `−w`.
#[test]
fn ur5e_tip_wrench_matches_pinocchio() {
    let model = presets::preset("ur5e").unwrap();
    let fx: Value = serde_json::from_str(
        &std::fs::read_to_string(fixtures().join("dynamics_ur5e.json")).unwrap(),
    )
    .unwrap();
    let w = vector(&fx["meta"]["wrench_flange"]);
    let wrench = Force::new(
        Vector3::new(w[0], w[1], w[2]),
        Vector3::new(w[3], w[4], w[5]),
    );
    let flange = model.frame_id("flange").unwrap();
    let mut fext = vec![Force::zero(); model.nv()];
    fext[5] = model.frames[flange].placement.act_force(&wrench);
    let mut data = Data::new(&model);
    let (mut worst_rnea, mut worst_ne) = (0.0f64, 0.0f64);
    for case in fx["cases"].as_array().unwrap() {
        let (q, v, a) = (vector(&case["q"]), vector(&case["v"]), vector(&case["a"]));
        let expected = vector(&case["rnea_tau_wrench"]);
        let t = rnea_with_forces(&model, &mut data, &q, &v, &a, &fext).unwrap();
        worst_rnea = worst_rnea.max(rel(t.as_slice(), &expected));
        let t = newton_euler(&model, &mut data, &q, &v, &a, Some(&-wrench)).unwrap();
        worst_ne = worst_ne.max(rel(t.as_slice(), &expected));
        let t = newton_euler(&model, &mut data, &q, &v, &a, None).unwrap();
        worst_ne = worst_ne.max(rel(t.as_slice(), &vector(&case["rnea_tau"])));
    }
    assert!(worst_rnea < 1e-10, "rnea with wrench: {worst_rnea:e}");
    assert!(worst_ne < 1e-10, "newton_euler: {worst_ne:e}");
}
