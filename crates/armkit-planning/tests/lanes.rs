//! The lane-batched single-precision sphere checker against the `f64` sphere checker on the
//! MotionBenchMaker UR5 scenes: a batch it calls free is free in `f64` (it is conservative), and
//! it calls few free configurations colliding (its padding is small).

use std::path::PathBuf;

use armkit_collision::Scene;
use armkit_planning::*;
use serde_json::Value;

mod common;
use common::{mbm_dir, Mbm};

/// The fixture folder, the spherized UR5 with its SRDF exclusions, and the problems file.
fn mbm() -> (PathBuf, armkit::Model, ArmGeometry, Value) {
    let Mbm {
        model,
        arm,
        problems,
    } = common::mbm();
    (mbm_dir(), model, arm, problems)
}

#[test]
fn lanes_agree_with_f64_checker_on_every_mbm_scene() {
    let (dir, model, arm, problems) = mbm();
    let space = JointSpace::from_model(&model).unwrap();
    let dim = space.dim();
    let mut sampler = Sampler::new(17);
    let (mut configs, mut free_configs, mut too_careful) = (0, 0, 0);
    for ((name, list), width) in problems["problems"]
        .as_object()
        .unwrap()
        .iter()
        .zip([8, 16].into_iter().cycle())
    {
        // Both batch widths, whichever this CPU would choose.
        let p = &list[0];
        let scene = Scene::from_mbm_value(p, &dir).unwrap();
        let mut checker = SphereChecker::with_batch_width(&model, &arm, &scene, width).unwrap();
        assert_eq!(checker.batch_size(), width);
        // Random configurations, and configurations along edges from the start (near contact
        // more often than random ones).
        let start: Vec<f64> = serde_json::from_value(p["start"].clone()).unwrap();
        let mut qs = Vec::new();
        let mut q = vec![0.0; dim];
        let mut e = vec![0.0; dim];
        for k in 0..2000 {
            sampler.sample(&space, &mut q);
            if k % 2 == 0 {
                qs.extend_from_slice(&q);
            } else {
                space.interpolate(&start, &q, (k % 7) as f64 / 7.0, &mut e);
                qs.extend_from_slice(&e);
            }
        }
        for batch in qs.chunks(dim * width) {
            let exact: Vec<bool> = batch.chunks(dim).map(|q| checker.is_valid(q)).collect();
            let lanes_free = checker.all_valid(batch, dim);
            if lanes_free {
                assert!(
                    exact.iter().all(|&v| v),
                    "{name}: lanes call a colliding batch free"
                );
            }
            // One configuration at a time (a short batch repeats it).
            for (q, &free) in batch.chunks(dim).zip(&exact) {
                let lane_free = checker.all_valid(q, dim);
                assert!(free || !lane_free, "{name}: lanes call {q:?} free");
                configs += 1;
                free_configs += free as usize;
                too_careful += (free && !lane_free) as usize;
            }
        }
    }
    assert!(
        free_configs > configs / 5,
        "{free_configs} of {configs} free"
    );
    // The padding (tens of micrometres) may only matter for configurations that nearly touch.
    assert!(
        too_careful * 200 <= free_configs,
        "{too_careful} of {free_configs} free configurations called colliding"
    );
}

#[test]
fn lanes_reject_bad_batches() {
    let dir = mbm_dir();
    let model = armkit_urdf::load_urdf(&dir.join("ur5_spherized.urdf"), &Default::default())
        .unwrap()
        .model;
    let srdf = std::fs::read_to_string(dir.join("ur5.srdf")).unwrap();
    let arm = ArmGeometry::from_model(&model, Some(&srdf)).unwrap();
    let mut checker = SphereChecker::new(&model, &arm, &Scene::new()).unwrap();
    let zeros = [0.0; 6 * 3];
    assert!(checker.is_valid(&zeros[..6]) && checker.all_valid(&zeros, 6));
    // Not a whole number of configurations.
    assert!(!checker.all_valid(&[0.0; 7], 6));
    // Wrong dimension.
    assert!(!checker.all_valid(&[0.0; 10], 5));
    // NaN is never free.
    let mut q = vec![0.0; 6 * 3];
    q[8] = f64::NAN;
    assert!(!checker.all_valid(&q, 6));
}

/// Swept mode certifies whole edges: an edge it calls free has no colliding state even when
/// sampled 64 times more densely than the planner's resolution, and it calls few edges
/// colliding that the dense sampling finds free.
#[test]
fn swept_edges_are_free_between_samples() {
    let (dir, model, arm, problems) = mbm();
    let space = JointSpace::from_model(&model).unwrap();
    let dim = space.dim();
    let mut sampler = Sampler::new(5);
    let (mut edges, mut dense_free, mut swept_free) = (0, 0, 0);
    for (name, list) in problems["problems"].as_object().unwrap() {
        let p = &list[1];
        let scene = Scene::from_mbm_value(p, &dir).unwrap();
        let checker = SphereChecker::new(&model, &arm, &scene).unwrap();
        let mut swept = DiscreteMotionValidator::new(space.clone(), checker.clone());
        swept.set_swept(true);
        let mut exact = checker;
        let mut a = vec![0.0; dim];
        let mut b = vec![0.0; dim];
        let mut q = vec![0.0; dim];
        let mut tried = 0;
        while tried < 60 {
            sampler.sample(&space, &mut a);
            if !exact.is_valid(&a) {
                continue;
            }
            sampler.sample(&space, &mut b);
            // Edges of up to 0.6 rad: long enough to pass near obstacles, short enough to
            // be free often.
            let d = space.distance(&a, &b);
            let end = b.clone();
            space.interpolate(&a, &end, (0.6 / d).min(1.0), &mut b);
            tried += 1;
            let n = (space.distance(&a, &b) * 32.0 * 64.0).ceil() as usize;
            let free = (0..=n).all(|k| {
                space.interpolate(&a, &b, k as f64 / n as f64, &mut q);
                exact.is_valid(&q)
            });
            let certified = swept.check_motion(&a, &b);
            assert!(
                free || !certified,
                "{name}: swept mode calls a colliding edge free"
            );
            edges += 1;
            dense_free += free as usize;
            swept_free += certified as usize;
        }
    }
    assert!(dense_free > edges / 4, "{dense_free} of {edges} edges free");
    assert!(
        swept_free * 100 >= dense_free * 97,
        "swept mode certified {swept_free} of {dense_free} free edges"
    );
}

/// Configurations built in the lanes from a segment give the answers of the same
/// configurations interpolated and passed one after another.
#[test]
fn along_a_segment_matches_interpolated_batches() {
    let (dir, model, arm, problems) = mbm();
    let scene = Scene::from_mbm_value(&problems["problems"]["bookshelf_thin"][0], &dir).unwrap();
    let mut checker = SphereChecker::new(&model, &arm, &scene).unwrap();
    let space = JointSpace::from_model(&model).unwrap();
    let dim = space.dim();
    let mut sampler = Sampler::new(23);
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    let mut both = [0, 0];
    for trial in 0..400 {
        sampler.sample(&space, &mut a);
        sampler.sample(&space, &mut b);
        let d: Vec<f64> = (0..dim)
            .map(|j| space.joint_difference(j, a[j], b[j]))
            .collect();
        let count = 1 + trial % 11;
        let ts: Vec<f64> = (1..=count).map(|k| k as f64 / count as f64).collect();
        let mut qs = vec![0.0; dim * count];
        for (q, &t) in qs.chunks_mut(dim).zip(&ts) {
            space.interpolate(&a, &b, t, q);
        }
        let along = checker.all_valid_along(&a, &d, &ts).unwrap();
        assert_eq!(along, checker.all_valid(&qs, dim), "trial {trial}");
        both[along as usize] += 1;
    }
    assert!(both[0] > 40 && both[1] > 40, "{both:?}");
}

/// The self-collision tables skip the sphere tests of a body pair only where it cannot touch:
/// configurations within 0.02 rad of self-contact (found by bisecting edges from free to
/// self-colliding configurations, in an empty scene) are never called free by the lanes when
/// the `f64` checker finds them colliding. The lanes still call most of the free ones free
/// (not all: an edge grazing a contact stays within the padding of it for a while).
#[test]
fn self_tables_keep_every_self_collision_near_contact() {
    let (_, model, arm, _) = mbm();
    let space = JointSpace::from_model(&model).unwrap();
    let dim = space.dim();
    let robot = SphereChecker::new(&model, &arm, &Scene::new()).unwrap();
    let mut checker = robot.with_scene(&Scene::new()).unwrap();
    let mut sampler = Sampler::new(31);
    let (mut a, mut b, mut q) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let (mut colliding, mut free, mut lanes_free) = (0, 0, 0);
    while colliding < 300 {
        sampler.sample(&space, &mut a);
        sampler.sample(&space, &mut b);
        if !checker.is_valid(&a) || checker.is_valid(&b) {
            continue;
        }
        // Bisect to the first contact, then check states just before and after it.
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            space.interpolate(&a, &b, mid, &mut q);
            if checker.is_valid(&q) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let d = space.distance(&a, &b);
        for offset in [-0.02, -0.01, -0.005, -0.002, 0.0, 0.002, 0.005, 0.01, 0.02] {
            space.interpolate(&a, &b, (lo + offset / d).clamp(0.0, 1.0), &mut q);
            let exact = checker.is_valid(&q);
            let lane = checker.all_valid(&q, dim);
            assert!(exact || !lane, "lanes call the self-colliding {q:?} free");
            colliding += usize::from(!exact);
            free += usize::from(exact);
            lanes_free += usize::from(lane);
        }
    }
    assert!(free > 300, "{free} free states near contact");
    assert!(lanes_free * 2 >= free, "{lanes_free} of {free} called free");
}

/// A checker moved to another scene answers like one built for that scene.
#[test]
fn with_scene_matches_a_checker_built_for_the_scene() {
    let (dir, model, arm, problems) = mbm();
    let space = JointSpace::from_model(&model).unwrap();
    let dim = space.dim();
    let robot = SphereChecker::new(&model, &arm, &Scene::new()).unwrap();
    let mut sampler = Sampler::new(41);
    // Two configurations a batch: random batches of a whole lane vector nearly always collide.
    let mut qs = vec![0.0; dim * 2];
    let mut answers = [0, 0];
    for (name, list) in problems["problems"].as_object().unwrap() {
        let scene = Scene::from_mbm_value(&list[2], &dir).unwrap();
        let mut moved = robot.with_scene(&scene).unwrap();
        let mut built = SphereChecker::new(&model, &arm, &scene).unwrap();
        for _ in 0..200 {
            for q in qs.chunks_mut(dim) {
                sampler.sample(&space, q);
            }
            let free = built.all_valid(&qs, dim);
            assert_eq!(moved.all_valid(&qs, dim), free, "{name}");
            assert_eq!(
                moved.is_valid(&qs[..dim]),
                built.is_valid(&qs[..dim]),
                "{name}"
            );
            answers[free as usize] += 1;
        }
    }
    assert!(answers[0] > 50 && answers[1] > 50, "{answers:?}");
}
