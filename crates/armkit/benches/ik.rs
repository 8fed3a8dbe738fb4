//! IK timings: the analytic solvers (all solutions) on the UR5 and the RM65, and the numeric
//! solver on the Panda and the UR5 from the mid-range seed. `cargo bench -p armkit --bench ik`.
//! The comparison with ik-geo and rs-opw-kinematics is in `crates/armkit-bench`.

use std::f64::consts::PI;
use std::hint::black_box;

use armkit::ik::{NumericIk, NumericOptions, Solutions, SphericalWristSolver, UrSolver};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets::preset;
use armkit::spatial::Se3;
use armkit::{Data, Model};
use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 1000;

fn targets(model: &Model) -> Vec<Se3> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut data = Data::new(model);
    (0..N)
        .map(|_| {
            let q: Vec<f64> = model
                .joints
                .iter()
                .map(|j| rng.random_range(j.limits.lower.max(-PI)..j.limits.upper.min(PI)))
                .collect();
            forward_kinematics(model, &mut data, &q).unwrap();
            frame_placement(model, &data, model.tip_frame)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut out = Solutions::new();
    let ur5 = preset("ur5").unwrap();
    let ts = targets(&ur5);
    let ur = UrSolver::new(&ur5, ur5.tip_frame).unwrap();
    let mut i = 0;
    c.bench_function("ik/ur5/ur_all_solutions", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            ur.solve(&ur5, black_box(&ts[i]), None, &mut out).ok();
            black_box(out.len())
        })
    });
    let rm65 = preset("rm65").unwrap();
    let ts_rm = targets(&rm65);
    let sw = SphericalWristSolver::new(&rm65, rm65.tip_frame).unwrap();
    c.bench_function("ik/rm65/spherical_wrist_all_solutions", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            sw.solve(&rm65, black_box(&ts_rm[i]), None, &mut out).ok();
            black_box(out.len())
        })
    });
    for (name, model, ts) in [
        ("panda", preset("panda").unwrap(), None),
        ("ur5", ur5.clone(), Some(ts.clone())),
    ] {
        let ts = ts.unwrap_or_else(|| targets(&model));
        let mut ik = NumericIk::new(&model, model.tip_frame, NumericOptions::default()).unwrap();
        let mut q = vec![0.0; model.nv()];
        c.bench_function(&format!("ik/{name}/numeric"), |b| {
            b.iter(|| {
                i = (i + 1) % N;
                black_box(ik.solve(&model, black_box(&ts[i]), None, &mut q).ok())
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
