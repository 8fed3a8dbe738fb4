//! Anti-windup of the admittance stack: a push harder than the stack's velocity limit lets the
//! arm follow, then released. The controller's goal follows the rate-limited command, so the
//! arm stops within the damped response of the limited speed once the push ends, instead of
//! running on towards a goal that kept integrating while the command was clamped.

use armkit::control::{AdmittanceParams, Driver, RobotState, WrenchConfig};
use armkit::model::presets;
use armkit_sim::scenarios::home_pose;
use armkit_sim::{AdmittanceStack, ScriptedForce, SimConfig, Simulator, StackConfig};
use nalgebra::Vector3;

/// Runs the push and returns (tool travel after the push ended \[m\], the controller goal's
/// lead over the tool when the push ended \[m\], the stack's velocity limit \[m/s\]).
fn push_and_release(mass: f64, damping: f64, force: f64) -> (f64, f64, f64) {
    let model = presets::preset("ur5e").unwrap();
    let (push_end, settle) = (0.6, 1.5);
    let mut sim_config = SimConfig::new(home_pose());
    sim_config.pushes = vec![ScriptedForce {
        start: 0.05,
        duration: push_end - 0.05,
        ramp: 0.02,
        force: Vector3::new(force, 0.0, 0.0),
        torque: Vector3::zeros(),
    }];
    let mut sim = Simulator::new(&model, sim_config.clone()).unwrap();
    let wrench = WrenchConfig {
        tool_mass: sim_config.tool.mass,
        tool_com: sim_config.tool.com,
        ..WrenchConfig::default()
    };
    let config = StackConfig::new(wrench);
    let v_max = config.max_linear_velocity;
    // The controller's own limits far above the stack's: only the stack's rate limit acts.
    let params = AdmittanceParams {
        selected: [true, true, true, false, false, false],
        max_linear_velocity: 100.0,
        max_linear_acceleration: 1e4,
        ..AdmittanceParams::new([mass; 6], [damping; 6], [0.0; 6])
    };
    let mut stack = AdmittanceStack::new(&model, params, config).unwrap();
    let mut state = RobotState::new(model.nv());
    sim.read(&mut state).unwrap();
    stack.start(&state).unwrap();
    let (mut at_release, mut lead) = (None, 0.0);
    while state.time < push_end + settle {
        assert!(stack.step(&state, sim.deadline_misses()).unwrap().is_none());
        sim.write(stack.command()).unwrap();
        sim.read(&mut state).unwrap();
        if at_release.is_none() && state.time >= push_end {
            let p = sim.world_t_tool().unwrap().translation;
            lead = (stack.admittance().world_t_goal().translation - p).norm();
            at_release = Some(p);
        }
    }
    let end = sim.world_t_tool().unwrap().translation;
    let travel = (end - at_release.unwrap()).norm();
    (travel, lead, v_max)
}

#[test]
fn the_arm_stops_after_a_push_beyond_the_velocity_limit() {
    // 60 N against 10 N·s/m: the unconstrained admittance would reach 6 m/s, 24× the stack's
    // 0.25 m/s.
    let (mass, damping) = (5.0, 10.0);
    let (travel, lead, v_max) = push_and_release(mass, damping, 60.0);
    // Bound: the commanded speed at release (≤ v_max) decaying with time constant m/d, plus
    // 1 cm of servo lag.
    let bound = v_max * mass / damping + 0.01;
    eprintln!("travel after release {travel:.4} m (bound {bound:.4}), goal lead {lead:.4} m");
    assert!(travel <= bound, "travel {travel} > {bound}");
    assert!(lead < 0.05, "the controller's goal ran ahead by {lead} m");
    assert!(travel > 0.0, "the arm was moving at release");
}
