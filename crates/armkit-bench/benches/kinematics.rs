//! Forward kinematics (all joints + tool frame) and the tool-frame Jacobian on the UR5 URDF and
//! the 7-DOF Panda, per call over 1000 precomputed random configurations.

use std::hint::black_box;

use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::Data;
use armkit_bench::{panda, random_inputs, ur5};
use criterion::{criterion_group, criterion_main, Criterion};

fn kinematics(c: &mut Criterion) {
    for model in [ur5(), panda()] {
        let mut data = Data::new(&model);
        let qs = random_inputs(&model, 1000, 0.0, 1);
        let tip = model.tip_frame;
        let mut i = 0;
        c.bench_function(&format!("{}/forward_kinematics", model.name), |b| {
            b.iter(|| {
                i = (i + 1) % qs.len();
                forward_kinematics(&model, &mut data, &qs[i]).unwrap();
                black_box(frame_placement(&model, &data, tip))
            })
        });
        c.bench_function(&format!("{}/frame_jacobian", model.name), |b| {
            b.iter(|| {
                i = (i + 1) % qs.len();
                let j = frame_jacobian(
                    &model,
                    &mut data,
                    &qs[i],
                    tip,
                    ReferenceFrame::LocalWorldAligned,
                );
                black_box(j.unwrap()[(0, 0)])
            })
        });
    }
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
