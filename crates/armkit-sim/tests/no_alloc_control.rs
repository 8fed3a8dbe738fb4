//! The admittance and hybrid controller cycles (wrench processing, safety check, controller,
//! Cartesian limit, DLS step, joint clamping) allocate nothing. One test function only, so no
//! other test thread allocates while counting.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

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
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    ALLOCATIONS.load(Ordering::SeqCst) - before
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
