//! Criterion benchmarks: one admittance cycle, one hybrid cycle (wrench processing, safety,
//! controller, DLS step, clamping) and one simulator period (1 kHz, 4 sub-steps) on the UR5e.

use std::hint::black_box;

use armkit::control::{
    AdmittanceParams, CommandMode, Driver, HybridParams, HybridTarget, JointCommand, RobotState,
    Selection, WrenchConfig,
};
use armkit::model::presets;
use armkit::spatial::Se3;
use armkit_sim::scenarios::home_pose;
use armkit_sim::{AdmittanceStack, HybridStack, SimConfig, Simulator, StackConfig};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector6;

fn control(c: &mut Criterion) {
    let model = presets::preset("ur5e").unwrap();
    let mut sim = Simulator::new(&model, SimConfig::new(home_pose())).unwrap();
    let mut state = RobotState::new(6);
    sim.read(&mut state).unwrap();
    let wrench = WrenchConfig {
        tool_mass: 0.5,
        ..WrenchConfig::default()
    };
    let params = AdmittanceParams::new([5.0; 6], [100.0; 6], [500.0; 6]);
    let mut adm = AdmittanceStack::new(&model, params, StackConfig::new(wrench)).unwrap();
    adm.start(&state).unwrap();
    c.bench_function("admittance_step", |b| {
        b.iter(|| black_box(adm.step(black_box(&state), 0).unwrap()))
    });
    let s = Selection::new([false, false, true, false, false, false]);
    let mut hyb = HybridStack::new(&model, HybridParams::new(s), StackConfig::new(wrench)).unwrap();
    hyb.start(&state, &Se3::identity()).unwrap();
    let target = HybridTarget {
        task_t_reference: *hyb.hybrid().world_t_goal(),
        wrench: Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0),
        wrench_rate: Vector6::zeros(),
    };
    c.bench_function("hybrid_step", |b| {
        b.iter(|| black_box(hyb.step(black_box(&state), &target, 0).unwrap()))
    });
    let hold = home_pose();
    c.bench_function("simulator_period_1khz", |b| {
        b.iter(|| {
            sim.write(JointCommand {
                mode: CommandMode::Position,
                values: &hold,
            })
            .unwrap();
            sim.read(&mut state).unwrap();
        })
    });
}

criterion_group!(benches, control);
criterion_main!(benches);
