//! Scene add / move / remove, robot exclusions and attached objects, checked on closed forms
//! (sphere–sphere and sphere–box distances).

use std::sync::Arc;

use armkit_collision::robot::{check_report, PairTarget, RobotState};
use armkit_collision::{CollisionElement, GeometrySpec, RobotGeometry, Scene, Shape};
use nalgebra::{Isometry3, Translation3, Vector3};

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), Default::default())
}

/// Two links, each a sphere of radius 0.1 at its origin.
fn two_link_robot() -> RobotGeometry {
    let elements: Vec<CollisionElement> = (0..2)
        .map(|link| CollisionElement {
            link,
            origin: Isometry3::identity(),
            geometry: GeometrySpec::Sphere { radius: 0.1 },
        })
        .collect();
    RobotGeometry::from_elements(vec!["a".into(), "b".into()], &elements).unwrap()
}

#[test]
fn scene_objects_move_and_go() {
    let robot = two_link_robot();
    let mut scene = Scene::new();
    scene
        .add(
            "ball",
            Arc::new(Shape::sphere(0.2).unwrap()),
            at(1.0, 0.0, 0.0),
        )
        .unwrap();
    assert!(scene
        .add(
            "ball",
            Arc::new(Shape::sphere(0.2).unwrap()),
            at(0.0, 0.0, 0.0)
        )
        .is_err());
    scene
        .add(
            "wall",
            Arc::new(Shape::cuboid(Vector3::new(0.05, 1.0, 1.0)).unwrap()),
            at(-1.0, 0.0, 0.0),
        )
        .unwrap();
    let poses = [at(0.0, 0.0, 0.0), at(0.0, 0.0, 5.0)];
    let mut state = RobotState::new(&robot);
    state.update(&robot, &poses).unwrap();
    assert!(!state.in_collision(&robot, &scene).unwrap());
    // Nearest: ball at 1.0 - 0.2 - 0.1 = 0.7, wall at 1.0 - 0.05 - 0.1 = 0.85.
    assert!((state.min_distance(&robot, &scene).unwrap() - 0.7).abs() < 1e-12);
    scene.set_pose("ball", at(0.25, 0.0, 0.0)).unwrap();
    let mut pairs = Vec::new();
    assert!(state.colliding_pairs(&robot, &scene, &mut pairs).unwrap());
    assert_eq!(pairs.len(), 1);
    assert_eq!(pairs[0].link, 0);
    assert!(matches!(pairs[0].other, PairTarget::Object(o) if scene.objects()[o].name == "ball"));
    // Penetration depth 0.05 as a negative distance (convex solids).
    assert!((state.min_distance(&robot, &scene).unwrap() + 0.05).abs() < 1e-9);
    let report = check_report(&robot, &scene, &poses).unwrap();
    assert_eq!(report.pairs, vec![["a".to_owned(), "ball".to_owned()]]);
    scene.remove("ball").unwrap();
    assert!(scene.remove("ball").is_err());
    assert!(scene.get("wall").is_some());
    state.update(&robot, &poses).unwrap();
    assert!(!state.in_collision(&robot, &scene).unwrap());
    assert!((state.min_distance(&robot, &scene).unwrap() - 0.85).abs() < 1e-12);
    assert!(state.update(&robot, &poses[..1]).is_err());
    let nan = [at(f64::NAN, 0.0, 0.0), at(0.0, 0.0, 5.0)];
    assert!(state.update(&robot, &nan).is_err());
}

#[test]
fn self_pairs_exclusions_and_attached_objects() {
    let mut robot = two_link_robot();
    let scene = Scene::new();
    let mut state = RobotState::new(&robot);
    let close = [at(0.0, 0.0, 0.0), at(0.15, 0.0, 0.0)];
    state.update(&robot, &close).unwrap();
    assert!(state.self_collision(&robot).unwrap());
    let srdf = r#"<robot name="r"><disable_collisions link1="a" link2="b" reason="Adjacent"/>
        <disable_collisions link1="a" link2="gripper" reason="Never"/></robot>"#;
    assert_eq!(robot.exclude_srdf(srdf).unwrap(), 1);
    assert!(robot.is_excluded(0, 1));
    state.update(&robot, &close).unwrap();
    assert!(!state.self_collision(&robot).unwrap());
    // A grasped box on link b, 0.3 m out along x: reaches the obstacle, then is released.
    let mut scene = scene;
    scene
        .add(
            "post",
            Arc::new(Shape::sphere(0.05).unwrap()),
            at(0.55, 0.0, 0.0),
        )
        .unwrap();
    let poses = [at(0.0, 0.0, 0.0), at(0.15, 0.0, 0.0)];
    state.update(&robot, &poses).unwrap();
    assert!(!state.in_collision(&robot, &scene).unwrap());
    robot
        .attach(
            1,
            "tool",
            at(0.3, 0.0, 0.0),
            Arc::new(Shape::cuboid(Vector3::repeat(0.06)).unwrap()),
        )
        .unwrap();
    assert!(robot
        .attach(
            1,
            "tool",
            Isometry3::identity(),
            Arc::new(Shape::sphere(0.1).unwrap())
        )
        .is_err());
    state.update(&robot, &poses).unwrap();
    assert!(state.in_collision(&robot, &scene).unwrap());
    // Tool face at 0.15 + 0.3 + 0.06 = 0.51; post surface moved from 0.50 to 0.60.
    scene.set_pose("post", at(0.65, 0.0, 0.0)).unwrap();
    state.update(&robot, &poses).unwrap();
    assert!((state.min_distance(&robot, &scene).unwrap() - 0.09).abs() < 1e-9);
    robot.detach("tool").unwrap();
    assert!(robot.detach("tool").is_err());
    state.update(&robot, &poses).unwrap();
    assert!(!state.in_collision(&robot, &scene).unwrap());
    assert!(robot.exclude_pair(0, 7).is_err());
}
