//! Quick MotionBenchMaker probe: cost of one sphere-checker configuration, of FK and of the
//! self-collision part, then RRT-Connect on every valid problem (range from the first argument,
//! default [`RrtConnect::DEFAULT_RANGE`]). `cargo run --release -p armkit-planning --example mbm_quick -- 1.5`.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use armkit_collision::Scene;
use armkit_planning::*;

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mbm");
    let model = armkit_urdf::load_urdf(&dir.join("ur5_spherized.urdf"), &Default::default())
        .unwrap()
        .model;
    println!(
        "joints {:?}",
        model
            .joints
            .iter()
            .map(|j| (&j.name, j.limits.lower, j.limits.upper))
            .collect::<Vec<_>>()
    );
    let srdf = std::fs::read_to_string(dir.join("ur5.srdf")).unwrap();
    let arm = ArmGeometry::from_model(&model, Some(&srdf)).unwrap();
    println!(
        "spherized {} pairs {}",
        arm.is_spherized(),
        arm.geometry().self_pairs().len()
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ur5_problems.json")).unwrap())
            .unwrap();
    {
        let p = &v["problems"]["table_pick"][0];
        let scene = Scene::from_mbm_value(p, &dir).unwrap();
        let mut checker = SphereChecker::new(&model, &arm, &scene).unwrap();
        let space = JointSpace::from_model(&model).unwrap();
        let mut s = Sampler::new(3);
        let qs: Vec<Vec<f64>> = (0..10000)
            .map(|_| {
                let mut q = vec![0.0; 6];
                s.sample(&space, &mut q);
                q
            })
            .collect();
        let t = Instant::now();
        let mut free = 0;
        for _ in 0..10 {
            for q in &qs {
                free += checker.is_valid(q) as usize;
            }
        }
        println!(
            "check: {:.0} ns/config ({} free of 100000)",
            t.elapsed().as_secs_f64() * 1e9 / 1e5,
            free
        );
        let mut tot = 0u128;
        let mut hits = 0;
        for q in &qs {
            checker.is_valid(q);
            let t = Instant::now();
            hits += std::hint::black_box(checker.robot().self_collision()) as usize;
            tot += t.elapsed().as_nanos();
        }
        println!("self: {} ns/config, {} self-colliding", tot / 10000, hits);
        let mut data = armkit::Data::new(&model);
        let t = Instant::now();
        for _ in 0..10 {
            for q in &qs {
                std::hint::black_box(
                    armkit::kinematics::forward_kinematics(&model, &mut data, q).unwrap(),
                );
            }
        }
        println!("fk: {:.0} ns", t.elapsed().as_secs_f64() * 1e9 / 1e5);
        println!("obstacles {}", scene.objects().len());
    }
    let range: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(RrtConnect::DEFAULT_RANGE);
    let q = |v: &serde_json::Value| {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<f64>>()
    };
    for (name, list) in v["problems"].as_object().unwrap() {
        let mut times = vec![];
        let mut solved = 0;
        let mut total = 0;
        let mut checks = 0;
        for p in list.as_array().unwrap() {
            if !p["valid"].as_bool().unwrap() {
                continue;
            }
            total += 1;
            let scene = Scene::from_mbm_value(p, &dir).unwrap();
            let checker = SphereChecker::new(&model, &arm, &scene).unwrap();
            let mut mv =
                DiscreteMotionValidator::new(JointSpace::from_model(&model).unwrap(), checker);
            let goal =
                Goal::any_of(p["goals"].as_array().unwrap().iter().map(q).collect()).unwrap();
            let t = Instant::now();
            let s = RrtConnect::new(1)
                .with_range(range)
                .unwrap()
                .solve(
                    &mut mv,
                    &q(&p["start"]),
                    &goal,
                    &Termination::time(Duration::from_secs(5)),
                )
                .unwrap();
            times.push(t.elapsed().as_secs_f64() * 1e6);
            checks += s.collision_checks;
            if s.is_exact() {
                solved += 1;
            } else {
                println!("{name} {:?}", s.status);
            }
        }
        times.sort_by(|a, b| a.partial_cmp(b).unwrap());
        println!(
            "{name}: {solved}/{total} median {:.0} us p95 {:.0} us, mean checks {}",
            times[times.len() / 2],
            times[times.len() * 95 / 100],
            checks / total as u64
        );
    }
}
