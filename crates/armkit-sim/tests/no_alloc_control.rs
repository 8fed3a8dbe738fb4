//! The admittance and hybrid controller cycles (wrench processing, safety check, controller,
//! Cartesian limit, DLS step, joint clamping) allocate nothing. Each thread counts its own
//! allocations, so the harness's threads do not disturb the count.

use armkit::alloc_count::{allocations_during, CountingAllocator};
use armkit::control::{
    AdmittanceParams, ControlFrame, Driver, HybridParams, HybridTarget, RobotState, Selection,
    WrenchConfig,
};
use armkit::model::presets;
use armkit::spatial::Se3;
use armkit_sim::scenarios::home_pose;
use armkit_sim::{AdmittanceStack, HybridStack, SimConfig, Simulator, StackConfig};
use nalgebra::Vector6;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn the_counter_sees_this_threads_allocations() {
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(vec![0u8; 64]))),
        1
    );
}

#[test]
fn controller_steps_do_not_allocate() {
    let model = presets::preset("ur5e").unwrap();
    let mut sim = Simulator::new(&model, SimConfig::new(home_pose())).unwrap();
    let mut state = RobotState::new(6);
    sim.read(&mut state).unwrap();
    let wrench = WrenchConfig {
        tool_mass: 0.5,
        ..WrenchConfig::default()
    };
    let mut params = AdmittanceParams::new([5.0; 6], [100.0; 6], [500.0; 6]);
    params.max_linear_velocity = 0.2;
    let mut adm = AdmittanceStack::new(&model, params.clone(), StackConfig::new(wrench)).unwrap();
    adm.start(&state).unwrap();
    params.frame = ControlFrame::Tool;
    let mut adm_tool = AdmittanceStack::new(&model, params, StackConfig::new(wrench)).unwrap();
    adm_tool.start(&state).unwrap();
    let s = Selection::new([false, false, true, false, false, false]);
    let mut hyb = HybridStack::new(&model, HybridParams::new(s), StackConfig::new(wrench)).unwrap();
    hyb.start(&state, &Se3::identity()).unwrap();
    let target = HybridTarget {
        task_t_reference: *hyb.hybrid().world_t_goal(),
        wrench: Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0),
        wrench_rate: Vector6::zeros(),
    };
    let n = allocations_during(|| {
        for k in 0..200 {
            state.flange_wrench[0] += (k % 3) as f64;
            adm.step(&state, 0).unwrap();
            adm_tool.step(&state, 0).unwrap();
            hyb.step(&state, &target, 0).unwrap();
            sim.write(adm.command()).unwrap();
            sim.read(&mut state).unwrap();
        }
    });
    assert_eq!(
        n, 0,
        "controller cycles (and the simulator) allocated {n} times"
    );
}
