//! `armkit bench control`: median time of the admittance and hybrid controller cycles and the
//! simulator's real-time factor.

use std::time::Instant;

use serde_json::{json, Value};

use armkit::control::{
    AdmittanceParams, Driver, HybridParams, HybridTarget, RobotState, Selection, WrenchConfig,
};
use armkit::model::presets;
use nalgebra::Vector6;

use crate::scenarios::home_pose;
use crate::{AdmittanceStack, HybridStack, SimConfig, Simulator, StackConfig};

/// Median ns per call of `f` over 51 batches of 1000 calls.
fn median_ns(mut f: impl FnMut()) -> f64 {
    armkit_bench::stats::median_ns(1000, 51, |_| f())
}

/// Times one admittance cycle and one hybrid cycle (wrench processing, safety, controller,
/// DLS step, clamping) on the UR5e, and the simulator's speed at 1 kHz with 4 sub-steps.
pub fn bench() -> Value {
    let model = presets::preset("ur5e").expect("the UR5e preset builds");
    let mut sim = Simulator::new(&model, SimConfig::new(home_pose())).expect("valid simulator");
    let mut state = RobotState::new(6);
    sim.read(&mut state).expect("simulator reads");
    let wrench = WrenchConfig {
        tool_mass: 0.5,
        ..WrenchConfig::default()
    };
    let params = AdmittanceParams::new([5.0; 6], [100.0; 6], [500.0; 6]);
    let mut adm = AdmittanceStack::new(&model, params, StackConfig::new(wrench)).expect("valid");
    adm.start(&state).expect("start");
    let mut k = 0u32;
    let admittance_ns = median_ns(|| {
        k = k.wrapping_add(1);
        state.flange_wrench[0] = (k % 7) as f64;
        std::hint::black_box(adm.step(&state, 0).expect("step"));
    });
    let mut hyb = HybridStack::new(
        &model,
        HybridParams::new(Selection::new([false, false, true, false, false, false])),
        StackConfig::new(wrench),
    )
    .expect("valid");
    let world_t_task = armkit::spatial::Se3::identity();
    hyb.start(&state, &world_t_task).expect("start");
    let target = HybridTarget {
        task_t_reference: *hyb.hybrid().world_t_goal(),
        wrench: Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0),
        wrench_rate: Vector6::zeros(),
    };
    let hybrid_ns = median_ns(|| {
        k = k.wrapping_add(1);
        state.flange_wrench[2] = (k % 5) as f64;
        std::hint::black_box(hyb.step(&state, &target, 0).expect("step"));
    });
    // Simulator: hold position for 2 simulated seconds.
    let cycles = 2000;
    let hold = home_pose();
    let t = Instant::now();
    for _ in 0..cycles {
        sim.write(armkit::control::JointCommand {
            mode: armkit::control::CommandMode::Position,
            values: &hold,
        })
        .expect("write");
        sim.read(&mut state).expect("read");
    }
    let wall = t.elapsed().as_secs_f64();
    let simulated = cycles as f64 * sim.period();
    json!({
        "robot": "ur5e",
        "admittance_step_ns": admittance_ns,
        "hybrid_step_ns": hybrid_ns,
        "simulator": {
            "rate_hz": 1.0 / sim.period(),
            "substeps": sim.config().substeps,
            "simulated_s": simulated,
            "wall_s": wall,
            "real_time_factor": simulated / wall,
        },
    })
}
