//! The generated self-collision matrix (`armkit_planning::srdf`) on robots whose answer is
//! known: the boxes of `tests/fixtures/robots/boxes` (worked out in the URDF's comment) and the
//! UR5 fixture with its meshes.

use std::path::PathBuf;

use armkit_collision::robot::parse_disable_collisions;
use armkit_planning::{compute_disabled_collisions, count_pair_collisions, DisableReason};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(rel: &str, package_dir: Option<&str>) -> armkit::Model {
    let options = armkit_urdf::UrdfOptions {
        package_dirs: package_dir.map(|d| repo().join(d)).into_iter().collect(),
        ..Default::default()
    };
    armkit_urdf::load_urdf(&repo().join(rel), &options)
        .unwrap()
        .model
}

fn pairs(m: &armkit_planning::CollisionMatrix, reason: DisableReason) -> Vec<[&str; 2]> {
    m.with_reason(reason)
        .map(|d| [d.link1.as_str(), d.link2.as_str()])
        .collect()
}

#[test]
fn boxes_get_the_reasons_worked_out_by_hand() {
    let model = load("tests/fixtures/robots/boxes/boxes.urdf", None);
    let m = compute_disabled_collisions(&model, 2000, 7).unwrap();
    let mut adjacent = pairs(&m, DisableReason::Adjacent);
    adjacent.iter_mut().for_each(|p| p.sort());
    adjacent.sort();
    assert_eq!(
        adjacent,
        [
            ["base", "far"],
            ["base", "link1"],
            ["base", "post"],
            ["far", "link1"],
            ["far", "post"],
            ["link1", "link2"],
            ["link1", "post"],
        ]
    );
    assert!(pairs(&m, DisableReason::Always).is_empty());
    assert_eq!(pairs(&m, DisableReason::Never), [["far", "link2"]]);
    // Touching at q = 0 but not always: kept checked, and reported.
    let pair = |a: &str, b: &str| [a.to_owned(), b.to_owned()];
    assert_eq!(m.checked, [pair("base", "link2"), pair("link2", "post")]);
    assert_eq!(m.default_contacts, [pair("base", "link2")]);
    // The checked pair really touches sometimes; the Never pair never does.
    let hits =
        count_pair_collisions(&model, &[("link2", "post"), ("far", "link2")], 2000, 8).unwrap();
    assert!(hits[0] > 0 && hits[1] == 0, "{hits:?}");
}

#[test]
fn zero_samples_is_an_error() {
    let model = load("tests/fixtures/robots/boxes/boxes.urdf", None);
    assert!(compute_disabled_collisions(&model, 0, 1).is_err());
    assert!(count_pair_collisions(&model, &[("base", "nope")], 10, 1).is_err());
}

#[test]
fn ur5_srdf_parses_back_with_every_adjacent_pair_and_is_deterministic() {
    let model = load(
        "tests/fixtures/robots/ur5/ur_description/urdf/ur5_robot.urdf",
        Some("tests/fixtures/robots/ur5"),
    );
    let m = compute_disabled_collisions(&model, 1500, 3).unwrap();
    assert_eq!(m, compute_disabled_collisions(&model, 1500, 3).unwrap());
    let parsed = parse_disable_collisions(&m.to_srdf()).unwrap();
    assert_eq!(parsed.len(), m.disabled.len());
    let chain = [
        "base_link",
        "shoulder_link",
        "upper_arm_link",
        "forearm_link",
        "wrist_1_link",
        "wrist_2_link",
        "wrist_3_link",
    ];
    for w in chain.windows(2) {
        assert!(
            parsed.iter().any(|p| p.reason == "Adjacent"
                && ((p.link1 == w[0] && p.link2 == w[1]) || (p.link1 == w[1] && p.link2 == w[0]))),
            "{w:?} missing"
        );
    }
    // Base against forearm can meet (the arm folds down): never disabled.
    assert!(!parsed
        .iter()
        .any(|p| [p.link1.as_str(), p.link2.as_str()] == ["base_link", "forearm_link"]));
}
