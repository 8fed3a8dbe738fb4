//! The planners with a tiny budget and arbitrary floats: start, goals, the obstacles of the
//! scene and the options. `PlanningRobot::plan` answers with an error or a result (found,
//! timed out, invalid start or goal), never a panic or a hang.

use std::sync::{Arc, OnceLock};
use std::time::Duration;

use armkit_collision::{Scene, Shape};
use armkit_planning::{
    verify_path, ArmGeometry, DiscreteMotionValidator, Goal, JointSpace, PlanOptions, PlannerKind,
    PlanningRobot, SphereChecker, Termination,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::{fixtures, mbm_ur5};
use crate::input::Bytes;

/// The spherized UR5 (the sphere checker, eight lanes) and the UR5 with its meshes (the
/// general checker on parry shapes), prepared once.
fn robots() -> &'static [PlanningRobot] {
    static ROBOTS: OnceLock<Vec<PlanningRobot>> = OnceLock::new();
    ROBOTS.get_or_init(|| {
        let (model, arm) = mbm_ur5();
        let spheres = PlanningRobot::new(model, arm.clone(), None).expect("the UR5 plans");
        let urdf = fixtures().join("ur5/ur5_robot.urdf");
        let meshed = armkit_urdf::load_urdf(&urdf, &Default::default())
            .expect("the meshed UR5 loads")
            .model;
        let arm = ArmGeometry::from_model(&meshed, None).expect("the meshed UR5's geometry");
        let general = PlanningRobot::new(&meshed, arm, None).expect("the meshed UR5 plans");
        vec![spheres, general]
    })
}

/// Up to three obstacles of floats.
fn scene(b: &mut Bytes) -> Scene {
    let mut scene = Scene::new();
    for i in 0..b.choose(4) {
        let shape = match b.choose(3) {
            0 => Shape::cuboid(Vector3::new(b.f64(), b.f64(), b.f64())),
            1 => Shape::sphere(b.f64()),
            _ => Shape::cylinder(b.f64(), b.f64()),
        };
        let t = Translation3::new(b.f64(), b.f64(), b.f64());
        let q = Quaternion::new(b.f64(), b.f64(), b.f64(), b.f64());
        let pose = Isometry3::from_parts(t, UnitQuaternion::new_normalize(q));
        if let Ok(shape) = shape {
            let _ = scene.add(format!("o{i}"), Arc::new(shape), pose);
        }
    }
    scene
}

/// The spherized UR5's sixteen-lane checker (AVX-512 where the CPU has it), built once.
fn sixteen_lanes() -> &'static SphereChecker {
    static CHECKER: OnceLock<SphereChecker> = OnceLock::new();
    CHECKER.get_or_init(|| {
        let (model, arm) = mbm_ur5();
        SphereChecker::with_batch_width(model, arm, &Scene::new(), 16).expect("sixteen lanes")
    })
}

/// One plan: the robot (sphere checker, general checker, or sixteen lanes through the planner
/// and the swept verification directly), planner, seed, at most 64 iterations and 20 ms,
/// resolution, verification and limit tolerance from the input.
pub fn planning(data: &[u8]) {
    let mut b = Bytes::new(data);
    let which = b.choose(robots().len() + 1);
    let model = match robots().get(which) {
        Some(r) => r.model(),
        None => &mbm_ur5().0,
    };
    let n = model.nv();
    let scene = scene(&mut b);
    let length = |b: &mut Bytes| match b.u8() {
        0 => n.saturating_sub(1),
        1 => n + 1,
        _ => n,
    };
    let len = length(&mut b);
    let start = b.f64s(len);
    let goals: Vec<Vec<f64>> = (0..1 + b.choose(3))
        .map(|_| {
            let len = length(&mut b);
            b.f64s(len)
        })
        .collect();
    let Ok(goal) = Goal::any_of(goals) else {
        return;
    };
    let flags = b.u8();
    let planner = [
        PlannerKind::Rrt,
        PlannerKind::RrtStar,
        PlannerKind::RrtConnect,
    ][b.choose(3)];
    let defaults = PlanOptions::default();
    let options = PlanOptions {
        planner,
        termination: Termination::iterations(1 + u64::from(b.u8() % 64))
            .with_time(Duration::from_millis(20)),
        seed: b.u64(),
        simplify: flags & 1 != 0,
        resolution: if flags & 2 != 0 {
            b.f64()
        } else {
            defaults.resolution
        },
        verify_resolution: match (flags >> 2) & 3 {
            0 => None,
            1 => Some(b.f64()),
            _ => defaults.verify_resolution,
        },
        limit_tolerance: if flags & 16 != 0 {
            b.f64()
        } else {
            defaults.limit_tolerance
        },
    };
    match robots().get(which) {
        Some(robot) => {
            let _ = robot.plan(&scene, &start, &goal, &options);
        }
        None => {
            let Ok(checker) = sixteen_lanes().with_scene(&scene) else {
                return;
            };
            let Ok(space) = JointSpace::from_model(model) else {
                return;
            };
            let Ok(mut mv) =
                DiscreteMotionValidator::new(space, checker).with_resolution(options.resolution)
            else {
                return;
            };
            let term = &options.termination;
            if let Ok(solution) = options
                .planner
                .solve(options.seed, &mut mv, &start, &goal, term)
            {
                if let Some(fine) = options.verify_resolution {
                    if mv.set_resolution(fine).is_ok() {
                        mv.set_swept(true);
                        let _ = verify_path(&mut mv, &solution.path, options.seed, term);
                    }
                }
            }
        }
    }
}
