//! Trajectory benchmarks: natural cubic spline construction (6 joints × 1000 waypoints),
//! TOPP-RA with 1000 grid points on the 6-joint, 5-waypoint example, one spline sample.
//!
//! Run: `cargo bench -p armkit --bench trajectory`.

use std::hint::black_box;

use armkit::trajectory::{
    geometric_path, time_optimal, CubicSpline, JointLimits, JointSample, KnotSpacing, ToppOptions,
    Trajectory,
};
use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const WAYPOINTS: [[f64; 6]; 5] = [
    [0.0, -1.2, 1.4, -0.3, 1.2, 0.0],
    [0.6, -0.9, 1.0, -0.6, 1.0, 0.8],
    [1.2, -1.3, 0.4, -0.1, 0.6, 1.6],
    [0.8, -0.6, 0.9, 0.5, 0.2, 0.9],
    [1.5, -0.4, 0.2, 0.9, -0.4, -0.5],
];

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut t = 0.0;
    let times: Vec<f64> = (0..1000)
        .map(|_| {
            t += rng.random_range(0.05..0.2);
            t
        })
        .collect();
    let points: Vec<[f64; 6]> = (0..1000)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
        .collect();
    c.bench_function("cubic_natural_6x1000", |b| {
        b.iter(|| CubicSpline::natural(black_box(&times), black_box(&points)).unwrap())
    });

    let spline = CubicSpline::natural(&times, &points).unwrap();
    let mut s = JointSample::new(6);
    let mut k = 0usize;
    c.bench_function("cubic_sample_6dof_1000knots", |b| {
        b.iter(|| {
            k = (k + 7919) % 100_000;
            let tq = times[0] + (times[999] - times[0]) * k as f64 / 100_000.0;
            spline.sample_into(black_box(tq), &mut s).unwrap();
            black_box(s.position[0])
        })
    });

    let small = CubicSpline::natural(&[0.0, 1.0, 2.5, 3.2, 4.5], &WAYPOINTS).unwrap();
    c.bench_function("cubic_sample_6dof_5knots", |b| {
        b.iter(|| {
            k = (k + 7919) % 100_000;
            small
                .sample_into(black_box(4.5 * k as f64 / 100_000.0), &mut s)
                .unwrap();
            black_box(s.position[0])
        })
    });

    let path = geometric_path(&WAYPOINTS, KnotSpacing::ChordLength).unwrap();
    let limits = JointLimits::new(
        vec![2.0, 2.0, 2.5, 3.0, 3.0, 3.0],
        vec![5.0, 5.0, 6.0, 8.0, 8.0, 8.0],
    )
    .unwrap();
    let opts = ToppOptions::with_grid_points(1000);
    c.bench_function("topp_ra_1000_grid", |b| {
        b.iter(|| time_optimal(black_box(&path), &limits, &opts).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
