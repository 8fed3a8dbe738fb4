//! Runs one fixture case's mesh–mesh query N times (for callgrind / perf).
//! `cargo run --release --example prof_case -- NAME [collision|distance] \[N\]`
use armkit_collision::{distance, intersects, wire, Shape, TriangleMesh};
use nalgebra::Vector3;
use std::path::PathBuf;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = &args[1];
    let kind = args.get(2).map_or("collision", |s| s.as_str());
    let n: usize = args.get(3).map_or(100000, |s| s.parse().unwrap());
    let fix = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let cases: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fix.join("collision_cases.json")).unwrap())
            .unwrap();
    let c = cases["discrete"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name.as_str())
        .unwrap();
    let m = |k: &str| {
        Shape::mesh(std::sync::Arc::new(
            TriangleMesh::load(
                &fix.join(
                    cases["meshes"][c[k].as_str().unwrap()]["file"]
                        .as_str()
                        .unwrap(),
                ),
                Vector3::repeat(1.0),
            )
            .unwrap(),
        ))
    };
    let p = |k: &str| {
        let f: Vec<f64> = c[k]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
            .collect();
        wire::isometry_from_row_major(&f).unwrap()
    };
    let (a, b, pa, pb) = (m("A"), m("B"), p("pose_A"), p("pose_B"));
    let mut h = 0usize;
    for _ in 0..n {
        if kind == "collision" {
            h += std::hint::black_box(intersects(&a, &pa, &b, &pb).unwrap()) as usize;
        } else {
            h +=
                (std::hint::black_box(distance(&a, &pa, &b, &pb).unwrap()).distance > 0.1) as usize;
        }
    }
    println!("{name} {kind} x{n}: {h}");
}
