//! armkit's fuzz targets: one function per kind of outside input, each taking arbitrary bytes.
//! A target returns normally for every input (errors are the expected answer to bad input);
//! a panic, a hang or an allocation failure is a bug found. The same functions run under
//! libFuzzer (`fuzz_targets/`, `cargo +nightly fuzz run NAME`) and under the stable smoke
//! runner (`cargo run --bin smoke`), which replays `corpus/NAME/` and mutates it.

pub mod input;
mod targets;

pub use targets::*;

/// A fuzz target: a name (its corpus directory and libFuzzer binary) and its function.
pub struct Target {
    /// Name of the target, of `corpus/NAME/` and of `fuzz_targets/NAME.rs`.
    pub name: &'static str,
    /// Runs one input.
    pub run: fn(&[u8]),
}

/// Every target, in the order the smoke runner takes them.
pub const TARGETS: &[Target] = &[
    Target {
        name: "urdf",
        run: urdf,
    },
    Target {
        name: "srdf",
        run: srdf,
    },
    Target {
        name: "dh_toml",
        run: dh_toml,
    },
    Target {
        name: "mbm_scene",
        run: mbm_scene,
    },
    Target {
        name: "mbm_problems",
        run: mbm_problems,
    },
    Target {
        name: "cases",
        run: cases,
    },
    Target {
        name: "mesh_stl",
        run: mesh_stl,
    },
    Target {
        name: "mesh_obj",
        run: mesh_obj,
    },
    Target {
        name: "mesh_dae",
        run: mesh_dae,
    },
    Target {
        name: "hand_eye_json",
        run: hand_eye_json,
    },
    Target {
        name: "hand_eye_csv",
        run: hand_eye_csv,
    },
    Target {
        name: "waypoints",
        run: waypoints,
    },
    Target {
        name: "kinematics",
        run: kinematics,
    },
    Target {
        name: "ik",
        run: ik,
    },
    Target {
        name: "dynamics",
        run: dynamics,
    },
    Target {
        name: "collision",
        run: collision,
    },
    Target {
        name: "planning",
        run: planning,
    },
];

/// The target called `name`.
pub fn target(name: &str) -> Option<&'static Target> {
    TARGETS.iter().find(|t| t.name == name)
}
