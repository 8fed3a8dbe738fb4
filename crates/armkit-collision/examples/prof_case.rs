//! Runs one fixture case's mesh–mesh query N times (for callgrind / perf).
//! `cargo run --release --example prof_case -- NAME [collision|distance] \[N\]`
use armkit_collision::{distance, intersects};

#[path = "../tests/common/mod.rs"]
mod common;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = &args[1];
    let kind = args.get(2).map_or("collision", |s| s.as_str());
    let n: usize = args.get(3).map_or(100000, |s| s.parse().unwrap());
    let fix = common::fixtures();
    let cases: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fix.join("collision_cases.json")).unwrap())
            .unwrap();
    let c = cases["discrete"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name.as_str())
        .unwrap();
    let (a, b, pa, pb) = common::case_pair(&cases, c);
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
