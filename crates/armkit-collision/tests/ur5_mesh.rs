//! The mesh UR5 (example-robot-data collision STLs) posed by FK against FCL on 1000 random
//! configurations: self pairs (collision and distance) and pairs with an MBM scene.

mod common;

use std::collections::BTreeSet;
use std::path::PathBuf;

use armkit_collision::robot::{PairTarget, RobotState};
use armkit_collision::{distance, intersects};
use nalgebra::Isometry3;
use serde_json::Value;

const JOINTS: [&str; 6] = common::UR5_JOINTS;

#[test]
fn mesh_ur5_matches_fcl_on_1000_configurations() {
    let fix = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let urdf = common::load(&fix.join("ur5/ur5_robot.urdf"), &JOINTS);
    let mut robot =
        armkit_collision::RobotGeometry::from_elements(urdf.links.clone(), &urdf.elements).unwrap();
    robot.exclude_adjacent(&urdf.parent_of).unwrap();
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(fix.join("ur5_mesh_fcl.json")).unwrap())
            .unwrap();
    let scene = common::table_pick_scene();
    let base = common::mbm_base();
    let pairs: Vec<(usize, usize)> = reference["self_pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                robot.link_index(p[0].as_str().unwrap()).unwrap(),
                robot.link_index(p[1].as_str().unwrap()).unwrap(),
            )
        })
        .collect();
    let our_pairs: BTreeSet<(usize, usize)> = robot.self_pairs().iter().copied().collect();
    assert_eq!(
        our_pairs,
        pairs.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect(),
        "checked self pairs"
    );
    let element = |link: usize| robot.elements().iter().find(|e| e.link == link).unwrap();
    let mut poses = vec![Isometry3::identity(); robot.link_count()];
    let mut state = RobotState::new(&robot);
    let mut out = Vec::new();
    let (mut hits, mut dist_checked, mut worst) = (0, 0, 0.0f64);
    let mut bad_pairs = BTreeSet::new();
    for (n, case) in reference["cases"].as_array().unwrap().iter().enumerate() {
        let q: Vec<f64> = case["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        urdf.fk_from(&base, &q, &mut poses);
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let (ea, eb) = (element(a), element(b));
            let (pa, pb) = (poses[a] * ea.origin, poses[b] * eb.origin);
            let want = case["self_collision"][k].as_bool().unwrap();
            assert_eq!(
                intersects(&ea.shape, &pa, &eb.shape, &pb).unwrap(),
                want,
                "config {n} pair {k}"
            );
            hits += want as usize;
            if !want {
                let d = distance(&ea.shape, &pa, &eb.shape, &pb).unwrap().distance;
                let err = (d - case["self_distance"][k].as_f64().unwrap()).abs();
                if err > 1e-6 {
                    bad_pairs
                        .insert((robot.link_names()[a].clone(), robot.link_names()[b].clone()));
                }
                worst = worst.max(err);
                dist_checked += 1;
            }
        }
        // The robot checker reports exactly FCL's colliding self and scene pairs.
        state.update(&robot, &poses).unwrap();
        state.colliding_pairs(&robot, &scene, &mut out).unwrap();
        let got: BTreeSet<(String, String)> = out
            .iter()
            .map(|p| {
                let other = match p.other {
                    PairTarget::Object(o) => scene.objects()[o].name.clone(),
                    PairTarget::Link(l) => robot.link_names()[l].clone(),
                    _ => unreachable!(),
                };
                (robot.link_names()[p.link].clone(), other)
            })
            .collect();
        let mut want: BTreeSet<(String, String)> = case["scene_pairs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                (
                    p[0].as_str().unwrap().to_owned(),
                    p[1].as_str().unwrap().to_owned(),
                )
            })
            .collect();
        for (k, &(a, b)) in pairs.iter().enumerate() {
            if case["self_collision"][k].as_bool().unwrap() {
                let (a, b) = (a.min(b), a.max(b));
                want.insert((robot.link_names()[a].clone(), robot.link_names()[b].clone()));
            }
        }
        assert_eq!(got, want, "config {n}");
    }
    println!("mesh UR5: 1000 configs, {hits} colliding self-pair instances identical to FCL; {dist_checked} distances, worst error {worst:.2e} m");
    println!("pairs with distance error > 1e-6: {bad_pairs:?}");
    assert!(worst < 1e-6);
}
