//! The admittance and hybrid controller cycles (wrench processing, safety check, controller,
//! Cartesian limit, DLS step, joint clamping) allocate nothing. Each thread counts its own
//! allocations, so the harness's threads do not disturb the count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use armkit::control::{
    AdmittanceParams, ControlFrame, Driver, HybridParams, HybridTarget, RobotState, Selection,
    WrenchConfig,
};
use armkit::model::presets;
use armkit::spatial::Se3;
use armkit_sim::scenarios::home_pose;
use armkit_sim::{AdmittanceStack, HybridStack, SimConfig, Simulator, StackConfig};
use nalgebra::Vector6;

struct Counting;
thread_local! {
    /// Allocations made by this thread (the test harness's own threads are not counted).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Counts one allocation of the calling thread.
fn count_one() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// This thread's allocations so far.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count(f: impl FnOnce()) -> usize {
    let before = allocations();
    f();
    allocations() - before
}

#[test]
fn the_counter_sees_this_threads_allocations() {
    assert_eq!(count(|| drop(std::hint::black_box(vec![0u8; 64]))), 1);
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
    let n = count(|| {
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
