//! Shared setup of the armkit benchmarks: the robots of the pinocchio comparison and seeded
//! random inputs, and the timing statistics of `armkit bench`.

pub mod stats;

use std::path::PathBuf;

use armkit::Model;
use armkit_urdf::{load_urdf, UrdfOptions};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/robots")
}

/// The UR5 URDF of example-robot-data (tip frame `tool0`).
pub fn ur5() -> Model {
    let dir = fixtures().join("ur5");
    let options = UrdfOptions {
        package_dirs: vec![dir.clone()],
        tip: Some("tool0".into()),
        ..Default::default()
    };
    load_urdf(&dir.join("ur_description/urdf/ur5_robot.urdf"), &options)
        .expect("UR5 URDF")
        .model
}

/// The Panda URDF with both finger joints locked (7 DOF, tip frame `panda_hand_tcp`).
pub fn panda() -> Model {
    let dir = fixtures().join("panda");
    let options = UrdfOptions {
        package_dirs: vec![dir.clone()],
        lock: vec!["panda_finger_joint1".into(), "panda_finger_joint2".into()],
        ..Default::default()
    };
    let mut model = load_urdf(&dir.join("panda_description/urdf/panda.urdf"), &options)
        .expect("Panda URDF")
        .model;
    model.tip_frame = model.frame_id("panda_hand_tcp").expect("panda_hand_tcp");
    model
}

/// `count` joint vectors: positions uniform in the limits clipped to ±π when `scale` is 0,
/// otherwise uniform in `[−scale, scale]`. SplitMix64 with a fixed seed.
pub fn random_inputs(model: &Model, count: usize, scale: f64, seed: u64) -> Vec<Vec<f64>> {
    let mut state = seed;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    (0..count)
        .map(|_| {
            model
                .joints
                .iter()
                .map(|j| {
                    let lo = j.limits.lower.max(-std::f64::consts::PI);
                    let hi = j.limits.upper.min(std::f64::consts::PI);
                    if scale == 0.0 {
                        lo + (hi - lo) * next()
                    } else {
                        scale * (2.0 * next() - 1.0)
                    }
                })
                .collect()
        })
        .collect()
}
