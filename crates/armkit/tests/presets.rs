//! Presets against outside references: RM65 and Panda MDH models built in pinocchio from the same
//! tables, and the UR5e against the closed-form product of its standard DH matrices (numpy).
//! Fixtures from `tools/refgen/kinematics.py`.

use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::model::presets;
use armkit::{Data, Model};
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/");
    serde_json::from_str(&std::fs::read_to_string(format!("{path}{name}")).unwrap()).unwrap()
}

fn max_dev(got: impl Fn(usize, usize) -> f64, expected: &Value) -> f64 {
    let mut worst = 0.0f64;
    for (r, row) in expected.as_array().unwrap().iter().enumerate() {
        for (c, v) in row.as_array().unwrap().iter().enumerate() {
            worst = worst.max((got(r, c) - v.as_f64().unwrap()).abs());
        }
    }
    worst
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Joint frames, the flange and the three Jacobians of the flange.
fn check(model: &Model, fx: &Value) {
    let flange = model.frame_id("flange").unwrap();
    let mut data = Data::new(model);
    let mut worst = 0.0f64;
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= 100);
    for case in cases {
        let q = vector(&case["q"]);
        forward_kinematics(model, &mut data, &q).unwrap();
        for (i, m) in case["joint_placements"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
        {
            let t = data.joint_placements[i].to_rows();
            worst = worst.max(max_dev(|r, c| t[r][c], m));
        }
        let t = frame_placement(model, &data, flange).to_rows();
        worst = worst.max(max_dev(|r, c| t[r][c], &case["frame_placement"]));
        for (key, reference) in [
            ("J_world", ReferenceFrame::World),
            ("J_local", ReferenceFrame::Local),
            ("J_local_world_aligned", ReferenceFrame::LocalWorldAligned),
        ] {
            let j = frame_jacobian(model, &mut data, &q, flange, reference).unwrap();
            worst = worst.max(max_dev(|r, c| j[(r, c)], &case[key]));
        }
    }
    assert!(worst < 1e-10, "{}: worst deviation {worst:e}", model.name);
}

#[test]
fn rm65_matches_pinocchio_mdh_model() {
    let model = presets::preset("rm65").unwrap();
    check(&model, &load("kinematics_rm65.json"));
}

#[test]
fn rm65_stands_upright_at_zero() {
    let model = presets::preset("rm65").unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0; 6]).unwrap();
    let t = frame_placement(&model, &data, model.frame_id("flange").unwrap());
    assert!((t.translation - nalgebra::Vector3::new(0.0, 0.0, 0.8505)).norm() < 1e-12);
}

#[test]
fn panda_matches_pinocchio_mdh_model() {
    let model = presets::preset("panda").unwrap();
    check(&model, &load("kinematics_panda_mdh.json"));
}

#[test]
fn ur5e_matches_closed_form_dh_product() {
    let model = presets::preset("ur5e").unwrap();
    let fx = load("kinematics_ur5e.json");
    check(&model, &fx);
    // DH link frames T_0i from the numpy product of the published DH matrices.
    let mut data = Data::new(&model);
    for case in fx["cases"].as_array().unwrap() {
        forward_kinematics(&model, &mut data, &vector(&case["q"])).unwrap();
        for (i, m) in case["dh_frames"].as_array().unwrap().iter().enumerate() {
            let id = model.frame_id(&format!("link{}", i + 1)).unwrap();
            let t = frame_placement(&model, &data, id).to_rows();
            assert!(max_dev(|r, c| t[r][c], m) < 1e-12);
        }
    }
}

#[test]
fn every_preset_builds_with_limits() {
    for name in presets::NAMES {
        let model = presets::preset(name).unwrap();
        assert!(model.nv() == 6 || model.nv() == 7, "{name}");
        assert!(model.joints.iter().all(|j| j.limits.lower < j.limits.upper));
        assert!(presets::describe(name).is_some());
    }
    assert!(presets::preset("nope").is_err());
}
