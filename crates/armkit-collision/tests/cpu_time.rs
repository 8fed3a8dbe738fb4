//! Thread-CPU-time report of the benchmark cases (`cargo test --release --test cpu_time --
//! --ignored --nocapture`): on a shared, loaded machine criterion's wall-clock numbers are
//! inflated, thread CPU time from /proc is not. Linux only. Mesh cases also print `MIN`: the
//! minimum over 150 batches of ~1 ms of the wall time per call, the method of
//! tools/refgen/bench_fcl.cpp and bench_fcl.py for FCL (the table in benches/README.md).

mod common;
use armkit_collision::robot::RobotState;
use armkit_collision::{
    distance, intersects, robot, RobotGeometry, Scene, SphereRobot, SphereScene,
};
use nalgebra::Isometry3;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;
fn ticks() -> u64 {
    let s = std::fs::read_to_string("/proc/thread-self/stat").unwrap();
    let f: Vec<&str> = s.rsplit(')').next().unwrap().split_whitespace().collect();
    f[11].parse::<u64>().unwrap() + f[12].parse::<u64>().unwrap()
}
/// Seconds of wall time per case: `CPU_TIME_BUDGET` or 4.
fn budget() -> f64 {
    std::env::var("CPU_TIME_BUDGET")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4.0)
}
/// Only the cases whose name contains `CPU_TIME_FILTER` (all when unset).
fn selected(name: &str) -> bool {
    std::env::var("CPU_TIME_FILTER").map_or(true, |f| name.contains(&f))
}
/// Prints the minimum over 150 batches of about 1 ms of the wall time per call of `f`.
fn min_batch<F: FnMut()>(name: &str, mut f: F) {
    if !selected(name) {
        return;
    }
    let t = std::time::Instant::now();
    f();
    let n = ((1e-3 / t.elapsed().as_secs_f64()) as usize).max(1);
    let mut best = f64::INFINITY;
    for _ in 0..150 {
        let t = std::time::Instant::now();
        for _ in 0..n {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / n as f64);
    }
    println!("MIN {name}: {:.3} us/iter", best * 1e6);
}
fn cpu<F: FnMut()>(name: &str, mut f: F) {
    if !selected(name) {
        return;
    }
    let t0 = ticks();
    let w = std::time::Instant::now();
    let mut n = 0u64;
    while w.elapsed().as_secs_f64() < budget() {
        for _ in 0..100 {
            f();
        }
        n += 100;
    }
    let dt = (ticks() - t0) as f64 / 100.0;
    println!(
        "CPU {name}: {:.3} us/iter ({} iters, {:.2} s cpu)",
        dt / n as f64 * 1e6,
        n,
        dt
    );
}
#[test]
#[ignore]
fn cpu_time_report() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mbm");
    let urdf = common::load(&dir.join("ur5_spherized.urdf"), &common::UR5_JOINTS);
    let robot = urdf.robot(Some(
        &std::fs::read_to_string(dir.join("ur5.srdf")).unwrap(),
    ));
    let problems: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ur5_problems.json")).unwrap())
            .unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let poses: Vec<Vec<Isometry3<f64>>> = (0..256)
        .map(|_| {
            let q: Vec<f64> = (0..6)
                .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
                .collect();
            let mut o = vec![Isometry3::identity(); robot.link_count()];
            urdf.fk(&q, &mut o);
            o
        })
        .collect();
    for sc in ["table_pick", "bookshelf_small", "cage"] {
        let scene = Scene::from_mbm_value(&problems["problems"][sc][0], &dir).unwrap();
        let soa = SphereScene::from_scene(&scene).unwrap();
        let mut sp = SphereRobot::from_robot(&robot).unwrap();
        let mut i = 0;
        let mut h = 0usize;
        cpu(&format!("sphere_robot_check/{sc}"), || {
            i = (i + 1) & 255;
            sp.set_link_poses(&poses[i]).unwrap();
            h += sp.in_collision(&soa) as usize;
        });
        cpu(&format!("sphere_robot_set_poses/{sc}"), || {
            i = (i + 1) & 255;
            sp.set_link_poses(&poses[i]).unwrap();
        });
        let mut st = RobotState::new(&robot);
        cpu(&format!("robot_check_parry_spheres/{sc}"), || {
            i = (i + 1) & 255;
            st.update(&robot, &poses[i]).unwrap();
            h += st.in_collision(&robot, &scene).unwrap() as usize;
        });
        std::hint::black_box(h);
    }
    let fix = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    {
        let urdf = common::load(&fix.join("ur5/ur5_robot.urdf"), &common::UR5_JOINTS);
        let mut robot = RobotGeometry::from_elements(urdf.links.clone(), &urdf.elements).unwrap();
        robot.exclude_adjacent(&urdf.parent_of).unwrap();
        let scene = common::table_pick_scene();
        let base = common::mbm_base();
        let poses: Vec<Vec<Isometry3<f64>>> = (0..256)
            .map(|_| {
                let q: Vec<f64> = (0..6)
                    .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
                    .collect();
                let mut o = vec![Isometry3::identity(); robot.link_count()];
                urdf.fk_from(&base, &q, &mut o);
                o
            })
            .collect();
        let mut st = robot::RobotState::new(&robot);
        let mut i = 0;
        let mut h = 0usize;
        cpu("robot_check_mesh_ur5/table_pick", || {
            i = (i + 1) & 255;
            st.update(&robot, &poses[i]).unwrap();
            h += st.in_collision(&robot, &scene).unwrap() as usize;
        });
        println!("mesh UR5: {h} colliding checks");
        let mut d = 0.0;
        cpu("robot_min_distance_mesh_ur5/table_pick", || {
            i = (i + 1) & 255;
            st.update(&robot, &poses[i]).unwrap();
            d += st.min_distance(&robot, &scene).unwrap();
        });
        println!("mesh UR5: distance sum {d}");
    }
    let cases: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fix.join("collision_cases.json")).unwrap())
            .unwrap();
    for c in cases["discrete"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        if !(name.starts_with("tori")
            || name.starts_with("torus10k")
            || name.starts_with("ball_in_torus"))
        {
            continue;
        }
        let (a, b, pa, pb) = common::case_pair(&cases, c);
        cpu(&format!("mesh_collision/{name}"), || {
            std::hint::black_box(intersects(&a, &pa, &b, &pb).unwrap());
        });
        cpu(&format!("mesh_distance/{name}"), || {
            std::hint::black_box(distance(&a, &pa, &b, &pb).unwrap());
        });
        min_batch(&format!("mesh_collision/{name}"), || {
            std::hint::black_box(intersects(&a, &pa, &b, &pb).unwrap());
        });
        min_batch(&format!("mesh_distance/{name}"), || {
            std::hint::black_box(distance(&a, &pa, &b, &pb).unwrap());
        });
    }
}
