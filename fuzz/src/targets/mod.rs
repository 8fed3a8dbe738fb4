//! The target functions, grouped by what they feed: text formats, meshes, command-line input
//! files, and the numeric library entries.

mod cli;
mod collision;
mod mesh;
mod numeric;
mod planning;
mod text;

pub use cli::{cases, hand_eye_csv, hand_eye_json, mbm_problems, waypoints};
pub use collision::collision;
pub use mesh::{mesh_dae, mesh_obj, mesh_stl};
pub use numeric::{dynamics, ik, kinematics};
pub use planning::planning;
pub use text::{dh_toml, mbm_scene, srdf, urdf};

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use armkit::Model;
use armkit_planning::ArmGeometry;

/// `tests/fixtures` of the repository.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures")
}

/// The MotionBenchMaker UR5 (spheres for collision) and its SRDF-excluded geometry, loaded once.
pub(crate) fn mbm_ur5() -> &'static (Model, ArmGeometry) {
    static ROBOT: OnceLock<(Model, ArmGeometry)> = OnceLock::new();
    ROBOT.get_or_init(|| {
        let dir = fixtures().join("mbm");
        let model = armkit_urdf::load_urdf(&dir.join("ur5_spherized.urdf"), &Default::default())
            .expect("the fixture URDF loads")
            .model;
        let srdf = std::fs::read_to_string(dir.join("ur5.srdf")).expect("the fixture SRDF");
        let arm = ArmGeometry::from_model(&model, Some(&srdf)).expect("the fixture geometry");
        (model, arm)
    })
}

/// Text of the input, if it is UTF-8 (the text formats are read with `read_to_string`).
pub(crate) fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}
