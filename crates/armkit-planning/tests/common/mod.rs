//! The MotionBenchMaker UR5 fixture shared by the planning tests.
#![allow(dead_code)] // each test binary uses its own part

use std::path::PathBuf;

use armkit::Model;
use armkit_planning::ArmGeometry;
use serde_json::Value;

/// `tests/fixtures/mbm` of the workspace.
pub fn mbm_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mbm")
}

/// The spherized UR5, its collision geometry with the SRDF exclusions, and the problems file.
pub struct Mbm {
    pub model: Model,
    pub arm: ArmGeometry,
    pub problems: Value,
}

/// Loads the fixture and checks that the problems' joints are the model's, in order.
pub fn mbm() -> Mbm {
    let dir = mbm_dir();
    let model = armkit_urdf::load_urdf(&dir.join("ur5_spherized.urdf"), &Default::default())
        .unwrap()
        .model;
    let srdf = std::fs::read_to_string(dir.join("ur5.srdf")).unwrap();
    let arm = ArmGeometry::from_model(&model, Some(&srdf)).unwrap();
    let problems: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ur5_problems.json")).unwrap())
            .unwrap();
    let names: Vec<&str> = problems["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let model_names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, model_names);
    Mbm {
        model,
        arm,
        problems,
    }
}
