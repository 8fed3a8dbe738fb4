//! The planner hot paths (pose update + collision check) do not allocate: a counting global
//! allocator proves it.

mod common;

use armkit::alloc_count::{allocations, CountingAllocator};
use std::path::PathBuf;

use armkit_collision::robot::RobotState;
use armkit_collision::{Scene, SphereRobot, SphereScene};
use nalgebra::Isometry3;
use serde_json::Value;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn robot_checks_do_not_allocate() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mbm");
    let urdf = common::load(&dir.join("ur5_spherized.urdf"), &common::UR5_JOINTS);
    let robot = urdf.robot(Some(
        &std::fs::read_to_string(dir.join("ur5.srdf")).unwrap(),
    ));
    let problems: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ur5_problems.json")).unwrap())
            .unwrap();
    let p = &problems["problems"]["bookshelf_small"][0];
    let scene = Scene::from_mbm_value(p, &dir).unwrap();
    let soa = SphereScene::from_scene(&scene).unwrap();
    let mut spheres = SphereRobot::from_robot(&robot).unwrap();
    let mut state = RobotState::new(&robot);
    let configs = urdf.sweep_poses(64);
    let before = allocations();
    let mut hits = 0;
    for poses in &configs {
        spheres.set_link_poses(poses).unwrap();
        hits += spheres.in_collision(&soa) as usize;
        state.update(&robot, poses).unwrap();
        hits += state.in_collision(&robot, &scene).unwrap() as usize;
        let _ = state.min_distance(&robot, &scene).unwrap();
    }
    let after = allocations();
    assert_eq!(after - before, 0, "robot checks allocated ({hits} hits)");
    // Mesh–mesh queries (two-tree traversal with fixed stacks).
    let meshes = dir.join("../meshes");
    let torus = std::sync::Arc::new(
        armkit_collision::TriangleMesh::load(
            &meshes.join("torus1k.stl"),
            nalgebra::Vector3::repeat(1.0),
        )
        .unwrap(),
    );
    let shape = armkit_collision::Shape::mesh(torus.clone());
    // The same mesh with its cached convex hull (as robot links have), and a box.
    let hulled = armkit_collision::Shape::mesh_with_hull(torus);
    let block = armkit_collision::Shape::cuboid(nalgebra::Vector3::new(0.05, 0.1, 0.2)).unwrap();
    let pa = Isometry3::identity();
    let pb = Isometry3::from_parts(
        nalgebra::Translation3::new(0.3, 0.0, 0.0),
        nalgebra::UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    );
    let before_mesh = allocations();
    hits += armkit_collision::intersects(&shape, &pa, &shape, &pb).unwrap() as usize;
    let _ = armkit_collision::distance(&shape, &pa, &shape, &pb).unwrap();
    let _ = armkit_collision::within_distance(&shape, &pa, &shape, &pb, 0.2).unwrap();
    hits += armkit_collision::intersects(&hulled, &pa, &hulled, &pb).unwrap() as usize;
    hits += armkit_collision::intersects(&hulled, &pa, &block, &pb).unwrap() as usize;
    let _ = armkit_collision::within_distance(&hulled, &pa, &hulled, &pb, 0.01).unwrap();
    assert_eq!(
        allocations() - before_mesh,
        0,
        "mesh queries allocated ({hits} hits)"
    );
    mesh_robot_checks_with_covers_do_not_allocate();
}

/// The mesh UR5 (link meshes with hull and convex cover) against an MBM scene: the robot
/// checks and the pair queries that go through the cover do not allocate. Called from the one
/// test of this file, so no other test allocates while the counter is read.
fn mesh_robot_checks_with_covers_do_not_allocate() {
    let urdf = common::ur5();
    let mut robot = armkit_collision::RobotGeometry::from_elements_with_covers(
        urdf.links.clone(),
        &urdf.elements,
    )
    .unwrap();
    robot.exclude_adjacent(&urdf.parent_of).unwrap();
    assert!(robot.elements().iter().any(|e| e.shape.cover().is_some()));
    let scene = common::table_pick_scene();
    let mut state = RobotState::new(&robot);
    let configs = urdf.sweep_poses(64);
    let covered: Vec<_> = robot
        .elements()
        .iter()
        .filter(|e| e.shape.cover().is_some())
        .collect();
    let before = allocations();
    let mut hits = 0;
    for poses in &configs {
        state.update(&robot, poses).unwrap();
        hits += state.in_collision(&robot, &scene).unwrap() as usize;
        let _ = state.min_distance(&robot, &scene).unwrap();
        for (a, b) in covered.iter().zip(covered.iter().skip(1)) {
            let (pa, pb) = (poses[a.link] * a.origin, poses[b.link] * b.origin);
            hits += armkit_collision::intersects(&a.shape, &pa, &b.shape, &pb).unwrap() as usize;
            hits += armkit_collision::within_distance(&a.shape, &pa, &b.shape, &pb, 0.02).unwrap()
                as usize;
        }
    }
    assert_eq!(
        allocations() - before,
        0,
        "mesh robot checks allocated ({hits} hits)"
    );
}
