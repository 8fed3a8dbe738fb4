//! The spherized UR5 against the MotionBenchMaker problems' valid flags, the SoA sphere checker
//! against the general robot checker, and the joint-segment continuous check against dense
//! sampling.

mod common;

use std::path::PathBuf;

use armkit_collision::query::continuous::ContinuousOptions;
use armkit_collision::robot::{JointSegmentBound, RobotState, SegmentWorkspace};
use armkit_collision::{Scene, SphereRobot, SphereScene};
use nalgebra::Isometry3;
use rand::{Rng, SeedableRng};
use serde_json::Value;

const JOINTS: [&str; 6] = common::UR5_JOINTS;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mbm")
}

fn q(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn valid_flags_and_sphere_checker_agree() {
    let urdf = common::load(&dir().join("ur5_spherized.urdf"), &JOINTS);
    let srdf = std::fs::read_to_string(dir().join("ur5.srdf")).unwrap();
    let robot = urdf.robot(Some(&srdf));
    assert_eq!(robot.elements().len(), 40);
    let mut spheres = SphereRobot::from_robot(&robot).unwrap();
    let mut state = RobotState::new(&robot);
    let problems: Value =
        serde_json::from_str(&std::fs::read_to_string(dir().join("ur5_problems.json")).unwrap())
            .unwrap();
    let mut poses = vec![Isometry3::identity(); robot.link_count()];
    let (mut valid, mut invalid, mut invalid_detected) = (0, 0, 0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut random_checked = 0;
    let mut random_colliding = 0;
    for (scene_name, list) in problems["problems"].as_object().unwrap() {
        for p in list.as_array().unwrap() {
            let scene = Scene::from_mbm_value(p, &dir()).unwrap();
            let soa = SphereScene::from_scene(&scene).unwrap();
            let mut configs = vec![q(&p["start"])];
            configs.extend(p["goals"].as_array().unwrap().iter().map(q));
            let mut any = false;
            for c in &configs {
                urdf.fk(c, &mut poses);
                state.update(&robot, &poses).unwrap();
                let hit = state.in_collision(&robot, &scene).unwrap();
                spheres.set_link_poses(&poses).unwrap();
                assert_eq!(
                    spheres.in_collision(&soa),
                    hit,
                    "{scene_name} {}: SoA vs general",
                    p["index"]
                );
                any |= hit;
            }
            if p["valid"].as_bool().unwrap() {
                valid += 1;
                if any {
                    let mut pairs = Vec::new();
                    for c in &configs {
                        urdf.fk(c, &mut poses);
                        state.update(&robot, &poses).unwrap();
                        state.colliding_pairs(&robot, &scene, &mut pairs).unwrap();
                        let names: Vec<String> = pairs
                            .iter()
                            .map(|x| format!("{} / {:?}", robot.link_names()[x.link], x.other))
                            .collect();
                        println!(
                            "{names:?} objects {:?}",
                            scene.objects().iter().map(|o| &o.name).collect::<Vec<_>>()
                        );
                    }
                }
                assert!(
                    !any,
                    "{scene_name} problem {}: valid but in collision",
                    p["index"]
                );
            } else {
                invalid += 1;
                invalid_detected += any as usize;
            }
            // Random configurations: the SoA checker agrees with parry-based checking.
            for _ in 0..10 {
                let c: Vec<f64> = (0..6)
                    .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
                    .collect();
                urdf.fk(&c, &mut poses);
                state.update(&robot, &poses).unwrap();
                spheres.set_link_poses(&poses).unwrap();
                let hit = state.in_collision(&robot, &scene).unwrap();
                assert_eq!(
                    spheres.in_collision(&soa),
                    hit,
                    "{scene_name}: random {c:?}"
                );
                random_checked += 1;
                random_colliding += hit as usize;
            }
        }
    }
    println!(
        "MBM: {valid}/{valid} valid problems collision-free; {invalid_detected}/{invalid} invalid problems detected in collision; \
         SoA = general on {random_checked} random configurations ({random_colliding} colliding)"
    );
    assert!(valid >= 340);
}

#[test]
fn joint_segment_never_misses_a_contact() {
    let urdf = common::load(&dir().join("ur5_spherized.urdf"), &JOINTS);
    let srdf = std::fs::read_to_string(dir().join("ur5.srdf")).unwrap();
    let robot = urdf.robot(Some(&srdf));
    let bound = JointSegmentBound::serial_chain(
        &robot,
        &urdf.parent_of,
        &urdf.joint_of_link,
        6,
        &urdf.origin_distance,
    )
    .unwrap();
    let problems: Value =
        serde_json::from_str(&std::fs::read_to_string(dir().join("ur5_problems.json")).unwrap())
            .unwrap();
    let mut state = RobotState::new(&robot);
    let mut ws = SegmentWorkspace::new(&robot, 6);
    let mut poses = vec![Isometry3::identity(); robot.link_count()];
    let options = ContinuousOptions {
        tolerance: 1e-4,
        max_iterations: 100_000,
    };
    let (mut hits, mut free) = (0, 0);
    for p in problems["problems"]["bookshelf_small"]
        .as_array()
        .unwrap()
        .iter()
        .take(12)
    {
        if !p["valid"].as_bool().unwrap() {
            continue;
        }
        let scene = Scene::from_mbm_value(p, &dir()).unwrap();
        let start = q(&p["start"]);
        let goal = q(&p["goals"][0]);
        // The straight segment to the goal, and a short one from the start (usually free).
        let short: Vec<f64> = start
            .iter()
            .zip(&goal)
            .map(|(a, b)| a + 0.05 * (b - a))
            .collect();
        for (q0, q1) in [(start.clone(), goal), (start, short)] {
            let toc = state
                .segment_time_of_contact(
                    &robot,
                    &scene,
                    &bound,
                    &q0,
                    &q1,
                    |q, out| urdf.fk(q, out),
                    &mut ws,
                    &options,
                )
                .unwrap();
            // Dense reference: first sampled collision time.
            let mut first = None;
            for k in 0..=2000 {
                let t = k as f64 / 2000.0;
                let qt: Vec<f64> = q0.iter().zip(&q1).map(|(a, b)| a + t * (b - a)).collect();
                urdf.fk(&qt, &mut poses);
                state.update(&robot, &poses).unwrap();
                if state.in_collision(&robot, &scene).unwrap() {
                    first = Some(t);
                    break;
                }
            }
            match (toc, first) {
                (Some(t), Some(f)) => {
                    assert!(t <= f + 1e-12, "contact at {f} but CCD said {t}");
                    hits += 1;
                }
                (Some(_), None) => hits += 1, // contact between samples, or a near miss within tolerance
                (None, Some(f)) => panic!("CCD missed the contact at t = {f}"),
                (None, None) => free += 1,
            }
        }
    }
    println!("segment CCD: {hits} segments with contact, {free} free");
    assert!(hits + free > 0);
}
