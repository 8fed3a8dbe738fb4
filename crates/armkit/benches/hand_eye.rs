//! Hand-eye calibration timings on the first N = 20 case of the OpenCV fixture
//! (0.1°/1 mm noise): the four closed forms (all 190 pairs, motions included) and the full
//! default refinement. Run: `cargo bench -p armkit --bench hand_eye`.

use armkit::calibration::{
    all_pair_motions, calibrate_hand_eye, daniilidis, park, seed, tsai, HandEyeOptions, Motion,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::hint::black_box;

fn data() -> (Vec<Isometry3<f64>>, Vec<Isometry3<f64>>) {
    let path = format!(
        "{}/../../tests/fixtures/hand_eye_n20_low.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let list = |k: &str| {
        doc["cases"][0][k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| {
                let f: Vec<f64> = v
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                Isometry3::from_parts(
                    Translation3::new(f[3], f[4], f[5]),
                    UnitQuaternion::from_scaled_axis(Vector3::new(f[0], f[1], f[2])),
                )
            })
            .collect::<Vec<_>>()
    };
    (list("gripper2base"), list("target2cam"))
}

type Solver = fn(&[Motion]) -> Result<Isometry3<f64>, armkit::calibration::CalibrationError>;

fn bench(c: &mut Criterion) {
    let (g, t) = data();
    c.bench_function("hand_eye/motions_all_pairs_n20", |b| {
        b.iter(|| all_pair_motions(black_box(&g), black_box(&t)))
    });
    let solvers: [(&str, Solver); 4] = [
        ("seed", seed),
        ("tsai", tsai),
        ("park", park),
        ("daniilidis", daniilidis),
    ];
    for (name, solve) in solvers {
        c.bench_function(&format!("hand_eye/{name}_n20"), |b| {
            b.iter(|| solve(&all_pair_motions(black_box(&g), black_box(&t))).unwrap())
        });
    }
    let opts = HandEyeOptions::default();
    c.bench_function("hand_eye/refine_n20", |b| {
        b.iter(|| calibrate_hand_eye(black_box(&g), black_box(&t), &opts).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
