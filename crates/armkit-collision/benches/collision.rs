//! Collision benchmarks: the spherized UR5 in MotionBenchMaker scenes (SoA checker and the
//! general parry-backed robot checker), and mesh–mesh collision and distance at 1k and 10k
//! triangles including the tilted / interlocked poses where parry's own composite traversal
//! is slow (parry's TriMesh–TriMesh query runs beside ours for the ratio).
//!
//! Run: `CARGO_TARGET_DIR=... cargo bench -p armkit-collision --bench collision`.
//! FCL on the same mesh cases: `tools/refgen/bench_fcl.py`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;

use armkit_collision::robot::RobotState;
use armkit_collision::wire::isometry_from_row_major;
use armkit_collision::{
    distance, intersects, Scene, Shape, SphereRobot, SphereScene, TriangleMesh,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

const JOINTS: [&str; 6] = common::UR5_JOINTS;

fn robot_benches(c: &mut Criterion) {
    let dir = root().join("mbm");
    let urdf = common::load(&dir.join("ur5_spherized.urdf"), &JOINTS);
    let srdf = std::fs::read_to_string(dir.join("ur5.srdf")).unwrap();
    let robot = urdf.robot(Some(&srdf));
    let problems: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ur5_problems.json")).unwrap())
            .unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for scene_name in ["table_pick", "bookshelf_small", "cage"] {
        let p = &problems["problems"][scene_name][0];
        let scene = Scene::from_mbm_value(p, &dir).unwrap();
        let soa = SphereScene::from_scene(&scene).unwrap();
        // 256 configurations with their link poses precomputed (FK is not what is measured).
        let poses: Vec<Vec<Isometry3<f64>>> = (0..256)
            .map(|_| {
                let q: Vec<f64> = (0..6)
                    .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
                    .collect();
                let mut out = vec![Isometry3::identity(); robot.link_count()];
                urdf.fk(&q, &mut out);
                out
            })
            .collect();
        let mut spheres = SphereRobot::from_robot(&robot).unwrap();
        let mut i = 0;
        c.bench_function(&format!("sphere_robot_check/{scene_name}"), |b| {
            b.iter(|| {
                i = (i + 1) & 255;
                spheres.set_link_poses(&poses[i]).unwrap();
                black_box(spheres.in_collision(&soa))
            })
        });
        if scene_name == "table_pick" {
            println!(
                "{} spheres, {} self-collision link pairs",
                spheres.sphere_count(),
                robot.self_pairs().len()
            );
            c.bench_function("sphere_robot_parts/set_link_poses", |b| {
                b.iter(|| {
                    i = (i + 1) & 255;
                    spheres.set_link_poses(&poses[i]).unwrap()
                })
            });
            let posed: Vec<SphereRobot> = poses
                .iter()
                .map(|p| {
                    let mut s = spheres.clone();
                    s.set_link_poses(p).unwrap();
                    s
                })
                .collect();
            c.bench_function("sphere_robot_parts/scene_collision", |b| {
                b.iter(|| {
                    i = (i + 1) & 255;
                    black_box(posed[i].scene_collision(&soa))
                })
            });
            c.bench_function("sphere_robot_parts/self_collision", |b| {
                b.iter(|| {
                    i = (i + 1) & 255;
                    black_box(posed[i].self_collision())
                })
            });
        }
        let mut state = RobotState::new(&robot);
        c.bench_function(&format!("robot_check_parry_spheres/{scene_name}"), |b| {
            b.iter(|| {
                i = (i + 1) & 255;
                state.update(&robot, &poses[i]).unwrap();
                black_box(state.in_collision(&robot, &scene).unwrap())
            })
        });
    }
}

/// The mesh UR5 (example-robot-data collision STLs) in the table_pick scene, base at the MBM
/// offset.
fn mesh_robot_bench(c: &mut Criterion) {
    let fix = root();
    let urdf = common::load(&fix.join("ur5/ur5_robot.urdf"), &JOINTS);
    let mut robot =
        armkit_collision::RobotGeometry::from_elements(urdf.links.clone(), &urdf.elements).unwrap();
    robot.exclude_adjacent(&urdf.parent_of).unwrap();
    let scene = common::table_pick_scene();
    let base = common::mbm_base();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let poses: Vec<Vec<Isometry3<f64>>> = (0..256)
        .map(|_| {
            let q: Vec<f64> = (0..6)
                .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
                .collect();
            let mut out = vec![Isometry3::identity(); robot.link_count()];
            urdf.fk_from(&base, &q, &mut out);
            out
        })
        .collect();
    let mut state = RobotState::new(&robot);
    let mut i = 0;
    c.bench_function("robot_check_mesh_ur5/table_pick", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            state.update(&robot, &poses[i]).unwrap();
            black_box(state.in_collision(&robot, &scene).unwrap())
        })
    });
}

fn mesh_benches(c: &mut Criterion) {
    let fix = root();
    let cases: Value =
        serde_json::from_str(&std::fs::read_to_string(fix.join("collision_cases.json")).unwrap())
            .unwrap();
    let mesh = |name: &str| {
        let file = cases["meshes"][name]["file"].as_str().unwrap();
        Arc::new(TriangleMesh::load(&fix.join(file), Vector3::repeat(1.0)).unwrap())
    };
    let pose = |v: &Value| {
        let flat: Vec<f64> = v
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
            .collect();
        isometry_from_row_major(&flat).unwrap()
    };
    for name in [
        "tori_interlocked_free",
        "tori_interlocked_tilted_free",
        "tori_interlocked_overlapping",
        "tori10k_interlocked_free",
        "tori10k_interlocked_tilted",
        "tori10k_1k_overlap",
        "torus10k_box_tilted",
        "ball_in_torus_hole",
        "ball_in_torus10k_hole_tilted",
        "tori_interlocked_near_touching",
        "tori10k_1k_separated_stacked",
    ] {
        let case = cases["discrete"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap();
        let (ma, mb) = (
            mesh(case["A"].as_str().unwrap()),
            mesh(case["B"].as_str().unwrap()),
        );
        let (a, b) = (Shape::mesh(ma.clone()), Shape::mesh(mb.clone()));
        let (pa, pb) = (pose(&case["pose_A"]), pose(&case["pose_B"]));
        c.bench_function(&format!("mesh_collision/{name}"), |bch| {
            bch.iter(|| black_box(intersects(&a, &pa, &b, &pb).unwrap()))
        });
        c.bench_function(&format!("mesh_distance/{name}"), |bch| {
            bch.iter(|| black_box(distance(&a, &pa, &b, &pb).unwrap()))
        });
        // parry's own trimesh–trimesh distance on the same pair (the weakness we avoid).
        let to_parry = |m: &TriangleMesh| {
            let v = m
                .vertices()
                .iter()
                .map(|p| parry3d_f64::math::Vector::new(p.x, p.y, p.z))
                .collect();
            parry3d_f64::shape::TriMesh::new(v, m.triangles().to_vec()).unwrap()
        };
        let (ta, tb) = (to_parry(&ma), to_parry(&mb));
        let pp = |p: &Isometry3<f64>| {
            let q = p.rotation.quaternion();
            let t = p.translation.vector;
            parry3d_f64::math::Pose::from_parts(
                parry3d_f64::math::Vector::new(t.x, t.y, t.z),
                parry3d_f64::math::Rotation::from_xyzw(q.i, q.j, q.k, q.w),
            )
        };
        let (qa, qb) = (pp(&pa), pp(&pb));
        let mut g = c.benchmark_group(format!("parry_trimesh_distance/{name}"));
        g.sample_size(10);
        g.bench_function("parry", |bch| {
            bch.iter(|| black_box(parry3d_f64::query::distance(&qa, &ta, &qb, &tb).unwrap()))
        });
        g.finish();
    }
}

criterion_group!(benches, robot_benches, mesh_robot_bench, mesh_benches);
criterion_main!(benches);
