//! Joint placements, tool frames and Jacobians of the UR5 and Panda URDFs against pinocchio 4.1
//! (fixtures from `tools/refgen/kinematics.py`).

use std::path::PathBuf;

use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::{Data, Model};
use armkit_urdf::{load_urdf, LoadWarning, UrdfOptions};
use serde_json::Value;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn check(model: &Model, fixture: &str) {
    let text = std::fs::read_to_string(fixtures().join(fixture)).unwrap();
    let fx: Value = serde_json::from_str(&text).unwrap();
    let frame = model.frame_id(fx["frame"].as_str().unwrap()).unwrap();
    let mut data = Data::new(model);
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= 100);
    let mut worst = 0.0f64;
    for case in cases {
        let q: Vec<f64> = case["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        forward_kinematics(model, &mut data, &q).unwrap();
        for (i, expected) in case["joint_placements"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
        {
            let got = data.joint_placements[i].to_rows();
            for (r, row) in matrix(expected).iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    worst = worst.max((got[r][c] - v).abs());
                }
            }
        }
        let got = frame_placement(model, &data, frame).to_rows();
        for (r, row) in matrix(&case["frame_placement"]).iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                worst = worst.max((got[r][c] - v).abs());
            }
        }
        for (key, reference) in [
            ("J_world", ReferenceFrame::World),
            ("J_local", ReferenceFrame::Local),
            ("J_local_world_aligned", ReferenceFrame::LocalWorldAligned),
        ] {
            let j = frame_jacobian(model, &mut data, &q, frame, reference).unwrap();
            for (r, row) in matrix(&case[key]).iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    worst = worst.max((j[(r, c)] - v).abs());
                }
            }
        }
    }
    assert!(worst < 1e-10, "{fixture}: worst deviation {worst:e}");
}

#[test]
fn ur5_urdf_matches_pinocchio() {
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/ur5")],
        ..Default::default()
    };
    let path = fixtures().join("robots/ur5/ur_description/urdf/ur5_robot.urdf");
    let model = load_urdf(&path, &options).unwrap().model;
    assert_eq!(model.nv(), 6);
    check(&model, "kinematics_ur5.json");
}

#[test]
fn panda_urdf_with_locked_fingers_matches_pinocchio() {
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/panda")],
        lock: vec!["panda_finger_joint1".into(), "panda_finger_joint2".into()],
        ..Default::default()
    };
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let model = load_urdf(&path, &options).unwrap().model;
    assert_eq!(model.nv(), 7);
    check(&model, "kinematics_panda.json");
}

#[test]
fn panda_urdf_cut_at_tip_matches_pinocchio() {
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/panda")],
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let model = load_urdf(&path, &options).unwrap().model;
    assert_eq!(model.nv(), 7);
    assert_eq!(model.frames[model.tip_frame].name, "panda_hand_tcp");
    check(&model, "kinematics_panda.json");
}

#[test]
fn panda_urdf_mimic_finger_loads_as_an_independent_joint() {
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let loaded = load_urdf(&path, &UrdfOptions::default()).unwrap();
    assert_eq!(loaded.model.nv(), 9);
    let mimic: Vec<String> = loaded
        .warnings
        .iter()
        .filter(|w| matches!(w, LoadWarning::MimicIndependent { .. }))
        .map(ToString::to_string)
        .collect();
    assert_eq!(
        mimic,
        ["mimic joint panda_finger_joint2 follows panda_finger_joint1 (loaded as independent)"]
    );
}
