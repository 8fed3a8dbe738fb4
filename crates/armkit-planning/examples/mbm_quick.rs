use std::path::PathBuf;
use std::time::{Duration, Instant};

use armkit_collision::Scene;
use armkit_planning::*;

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mbm");
    let model =
        armkit_urdf::load_urdf(&dir.join("ur5_spherized.urdf"), &Default::default()).unwrap();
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
    let range: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2.0);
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
