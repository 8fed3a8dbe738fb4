//! Text formats read by the libraries: URDF, SRDF, DH tables in TOML, MotionBenchMaker scenes.

use armkit::kinematics::forward_kinematics;
use armkit::{Data, Model};
use armkit_collision::{robot::srdf::parse_disable_collisions, Scene};
use armkit_planning::ArmGeometry;
use armkit_urdf::{parse_dh_toml, parse_urdf, UrdfOptions};

use super::{fixtures, mbm_ur5, text};

/// A model that loaded is used: its workspace built, forward kinematics at zero, an IK solver
/// for its last frame.
fn exercise(model: &Model) {
    let mut data = Data::new(model);
    let _ = forward_kinematics(model, &mut data, &vec![0.0; model.nv()]);
    if let Some(frame) = model.frames.len().checked_sub(1) {
        let _ = armkit::ik::IkSolver::new(model, frame);
    }
}

/// `parse_urdf` (meshes resolve against `tests/fixtures/robots`), then the model in use and,
/// when it has collision geometry, the planner's view of it.
pub fn urdf(data: &[u8]) {
    let Some(xml) = text(data) else { return };
    let base = fixtures().join("robots");
    if let Ok(loaded) = parse_urdf(xml, &base, &UrdfOptions::default()) {
        exercise(&loaded.model);
        let _ = ArmGeometry::from_model(&loaded.model, None);
    }
}

/// The SRDF's `disable_collisions` entries, and the MotionBenchMaker UR5's geometry with them.
pub fn srdf(data: &[u8]) {
    let Some(xml) = text(data) else { return };
    let _ = parse_disable_collisions(xml);
    let _ = ArmGeometry::from_model(&mbm_ur5().0, Some(xml));
}

/// `parse_dh_toml`, then the model in use.
pub fn dh_toml(data: &[u8]) {
    let Some(toml) = text(data) else { return };
    if let Ok(model) = parse_dh_toml(toml, "fuzz") {
        exercise(&model);
    }
}

/// A MotionBenchMaker scene (meshes resolve against `tests/fixtures/meshes`).
pub fn mbm_scene(data: &[u8]) {
    let Some(json) = text(data) else { return };
    let _ = Scene::from_mbm_json(json, &fixtures().join("meshes"));
}
