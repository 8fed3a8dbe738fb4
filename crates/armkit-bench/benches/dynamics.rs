//! RNEA, CRBA, ABA and generalised gravity on the UR5 URDF and the 7-DOF Panda, per call over
//! 1000 precomputed random inputs.

use std::hint::black_box;

use armkit::dynamics::{aba, crba, gravity, rnea};
use armkit::Data;
use armkit_bench::{panda, random_inputs, ur5};
use criterion::{criterion_group, criterion_main, Criterion};

fn dynamics(c: &mut Criterion) {
    for model in [ur5(), panda()] {
        let mut data = Data::new(&model);
        let qs = random_inputs(&model, 1000, 0.0, 1);
        let vs = random_inputs(&model, 1000, 1.0, 2);
        let als = random_inputs(&model, 1000, 1.0, 3);
        let mut i = 0;
        let name = &model.name;
        c.bench_function(&format!("{name}/rnea"), |b| {
            b.iter(|| {
                i = (i + 1) % 1000;
                black_box(rnea(&model, &mut data, &qs[i], &vs[i], &als[i]).unwrap()[0])
            })
        });
        c.bench_function(&format!("{name}/crba"), |b| {
            b.iter(|| {
                i = (i + 1) % 1000;
                black_box(crba(&model, &mut data, &qs[i]).unwrap()[(0, 0)])
            })
        });
        c.bench_function(&format!("{name}/aba"), |b| {
            b.iter(|| {
                i = (i + 1) % 1000;
                black_box(aba(&model, &mut data, &qs[i], &vs[i], &als[i]).unwrap()[0])
            })
        });
        c.bench_function(&format!("{name}/gravity"), |b| {
            b.iter(|| {
                i = (i + 1) % 1000;
                black_box(gravity(&model, &mut data, &qs[i]).unwrap()[0])
            })
        });
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
