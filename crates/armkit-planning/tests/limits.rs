//! Starts and goals at the joint limits: within the tolerance they are moved onto the limit
//! and planned from there; beyond it the problem is invalid, naming the joint, the value and
//! the limit.

mod common;

use armkit_collision::Scene;
use armkit_planning::{
    snap_problem, Goal, JointSpace, PlanOptions, PlanningRobot, Status, LIMIT_TOLERANCE,
};
use common::mbm;

#[test]
fn snapping_moves_values_within_the_tolerance_onto_the_limit() {
    let space = JointSpace::new(&[-1.0, -2.0], &[1.0, 2.0]).unwrap();
    let mut q = vec![1.0 + 1e-6, -2.0 - 5e-5];
    assert_eq!(space.snap_to_limits(&mut q, LIMIT_TOLERANCE), Ok(2));
    assert_eq!(q, vec![1.0, -2.0]);
    let mut inside = vec![0.5, 0.5];
    assert_eq!(space.snap_to_limits(&mut inside, LIMIT_TOLERANCE), Ok(0));
    let mut far = vec![0.0, 2.0 + 1e-2];
    let v = space.snap_to_limits(&mut far, LIMIT_TOLERANCE).unwrap_err();
    assert_eq!(
        (v.joint, v.value, v.lower, v.upper),
        (1, 2.0 + 1e-2, -2.0, 2.0)
    );
    assert_eq!(far, vec![0.0, 2.0 + 1e-2], "unchanged when refused");
    assert!(v.to_string().contains("joint 1"));
    let mut nan = vec![f64::NAN, 0.0];
    assert_eq!(space.snap_to_limits(&mut nan, 1.0).unwrap_err().joint, 0);
    // Goals beyond the tolerance stay as they are (their indices too) unless all are.
    let goal = Goal::any_of(vec![vec![3.0, 0.0], vec![1.0 + 1e-6, 0.0]]).unwrap();
    let (start, goal) = snap_problem(&space, &[0.0, 0.0], &goal, LIMIT_TOLERANCE)
        .unwrap()
        .unwrap();
    assert_eq!(start, vec![0.0, 0.0]);
    assert_eq!(goal.configurations(), &[vec![3.0, 0.0], vec![1.0, 0.0]]);
    let none = Goal::any_of(vec![vec![3.0, 0.0]]).unwrap();
    let (status, v) = snap_problem(&space, &[0.0, 0.0], &none, LIMIT_TOLERANCE)
        .unwrap()
        .unwrap_err();
    assert_eq!((status, v.joint), (Status::InvalidGoal, 0));
    assert!(
        snap_problem(&space, &[0.0], &none, LIMIT_TOLERANCE).is_err(),
        "wrong length"
    );
}

#[test]
fn a_start_just_outside_a_limit_is_planned_from_the_limit() {
    let m = mbm();
    let p = &m.problems["problems"]["table_pick"][0];
    let q = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let scene = Scene::from_mbm_value(p, &common::mbm_dir()).unwrap();
    let robot = PlanningRobot::new(&m.model, m.arm.clone(), None).unwrap();
    let space = JointSpace::from_model(&m.model).unwrap();
    let goal = Goal::any_of(vec![q(&p["goals"][0])]).unwrap();
    let upper = space.upper()[5];
    let mut start = q(&p["start"]);
    start[5] = upper + 1e-6;
    let planned = robot
        .plan(&scene, &start, &goal, &PlanOptions::default())
        .unwrap();
    assert_eq!(planned.solution.status, Status::Exact);
    assert_eq!(planned.path[0][5], upper, "the path starts on the limit");
    assert!(planned.limit_violation.is_none());
    start[5] = upper + 1e-2;
    let planned = robot
        .plan(&scene, &start, &goal, &PlanOptions::default())
        .unwrap();
    assert_eq!(planned.solution.status, Status::InvalidStart);
    let v = planned.limit_violation.expect("the joint is named");
    assert_eq!((v.joint, v.value, v.upper), (5, upper + 1e-2, upper));
    assert!(planned.path.is_empty());
    // A tolerance of zero refuses even 1e-6.
    start[5] = upper + 1e-6;
    let strict = PlanOptions {
        limit_tolerance: 0.0,
        ..PlanOptions::default()
    };
    let planned = robot.plan(&scene, &start, &goal, &strict).unwrap();
    assert_eq!(planned.solution.status, Status::InvalidStart);
}
