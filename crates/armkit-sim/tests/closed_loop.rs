//! Closed-loop acceptance checks of the force controllers in the simulator (UR5e, 1 kHz).

use armkit::control::{
    AdmittanceParams, CommandMode, Driver, JointCommand, RobotState, SafetyLimits, StopReason,
    WrenchConfig,
};
use armkit::model::presets;
use armkit_sim::scenarios::{
    admittance_step, home_pose, hybrid_wipe, AdmittanceStepConfig, HybridWipeConfig, PathShape,
};
use armkit_sim::{AdmittanceStack, ScriptedForce, SimConfig, Simulator, StackConfig};
use nalgebra::Vector3;

fn ur5e() -> armkit::Model {
    presets::preset("ur5e").unwrap()
}

fn check_step(m: f64, d: f64, k: f64, duration: f64) {
    let report = admittance_step(&ur5e(), &AdmittanceStepConfig::new(m, d, k, duration)).unwrap();
    eprintln!(
        "M {m} D {d} K {k}: zeta {:.3} ideal {:?} measured {:?} errors: overshoot {:.4} settling {:.4} final {:.4} max dev {:.2e} m, wall/sim {:.3}",
        report.damping_ratio,
        report.ideal,
        report.measured,
        report.overshoot_error,
        report.settling_time_error,
        report.final_value_error,
        report.max_deviation,
        report.wall_per_sim_second
    );
    assert!(report.overshoot_error <= 0.02);
    assert!(report.settling_time_error <= 0.02);
    assert!(report.final_value_error <= 0.02);
}

#[test]
fn admittance_step_underdamped() {
    check_step(10.0, 2.0 * 0.3 * 100.0, 1000.0, 2.2);
}

#[test]
fn admittance_step_critically_damped() {
    check_step(10.0, 2.0 * 100.0, 1000.0, 1.2);
}

#[test]
fn admittance_step_overdamped() {
    check_step(10.0, 2.0 * 2.0 * 100.0, 1000.0, 2.2);
}

#[test]
fn admittance_zero_stiffness_drifts_at_f_over_d() {
    check_step(10.0, 100.0, 0.0, 0.8);
}

fn wipe(stiffness: f64, path: PathShape) -> armkit_sim::scenarios::HybridWipeReport {
    let mut config = HybridWipeConfig::new(10.0, stiffness, path);
    if path == PathShape::Hold {
        config.settle = 2.5;
    }
    let r = hybrid_wipe(&ur5e(), &config).unwrap();
    eprintln!(
        "k {stiffness:e} {path:?}: contact {:.3} s, force rms {:.3} max {:.3} mean {:.3} sensed rms {:.3} N, path rms {:.2e} max {:.2e} m, p2p end {:.3} N, losses {}",
        r.contact_time, r.force_rms_error, r.force_max_error, r.force_mean, r.sensed_force_rms_error,
        r.path_rms_error, r.path_max_error, r.force_peak_to_peak_end, r.contact_losses
    );
    r
}

#[test]
fn hybrid_line_on_1e4_plane() {
    let r = wipe(1e4, PathShape::Line);
    assert!(r.force_rms_error <= 0.2);
    assert!(r.path_max_error <= 5e-4);
    assert_eq!(r.contact_losses, 0);
}

#[test]
fn hybrid_stable_from_1e3_to_1e5() {
    for k in [1e3, 1e5] {
        let r = wipe(k, PathShape::Hold);
        assert_eq!(r.contact_losses, 0);
        assert!(r.force_peak_to_peak_end < 0.5, "limit cycle at k = {k}");
    }
}

fn admittance_rig(pushes: Vec<ScriptedForce>) -> (Simulator, AdmittanceStack, RobotState) {
    let model = ur5e();
    let mut sim_config = SimConfig::new(home_pose());
    sim_config.pushes = pushes;
    let mut sim = Simulator::new(&model, sim_config.clone()).unwrap();
    let wrench = WrenchConfig {
        tool_mass: sim_config.tool.mass,
        tool_com: sim_config.tool.com,
        ..WrenchConfig::default()
    };
    let mut config = StackConfig::new(wrench);
    config.limits = SafetyLimits {
        max_force: 50.0,
        max_torque: 10.0,
        max_missed_cycles: 3,
    };
    let params = AdmittanceParams::new([5.0; 6], [50.0; 6], [0.0; 6]);
    let mut stack = AdmittanceStack::new(&model, params, config).unwrap();
    let mut state = RobotState::new(6);
    sim.read(&mut state).unwrap();
    stack.start(&state).unwrap();
    (sim, stack, state)
}

#[test]
fn force_spike_stops_within_one_cycle() {
    // A 10 N push moves the arm; a 100 N spike at t = 0.3 s must stop it in that cycle.
    let mut spike = ScriptedForce::step(0.3, Vector3::new(100.0, 0.0, 0.0));
    spike.duration = 0.002;
    let push = ScriptedForce::step(0.05, Vector3::new(10.0, 0.0, 0.0));
    let (mut sim, mut stack, mut state) = admittance_rig(vec![push, spike]);
    let mut stopped_at = None;
    for _ in 0..400 {
        match stack.step(&state, sim.deadline_misses()).unwrap() {
            None => sim.write(stack.command()).unwrap(),
            Some(reason) => {
                assert!(
                    matches!(reason, StopReason::ForceLimit { .. }),
                    "{reason:?}"
                );
                sim.protective_stop().unwrap();
                stopped_at = Some(state.time);
                break;
            }
        }
        sim.read(&mut state).unwrap();
    }
    let t = stopped_at.expect("the spike stops the arm");
    eprintln!("spike at 0.300 s, stop commanded at {t:.4} s");
    assert!((0.3..=0.3 + 1.001e-3).contains(&t), "stop at {t}");
    // The arm comes to rest and refuses commands.
    let q_stop = state.q.clone();
    for _ in 0..100 {
        sim.read(&mut state).unwrap();
    }
    let speed: f64 = state.dq.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let drift: f64 = state
        .q
        .iter()
        .zip(&q_stop)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("after 100 ms: max joint speed {speed:.2e} rad/s, drift {drift:.2e} rad");
    assert!(speed < 1e-3 && drift < 2e-3);
    assert!(sim
        .write(JointCommand {
            mode: CommandMode::Position,
            values: &q_stop
        })
        .is_err());
}

#[test]
fn stalled_loop_trips_the_watchdog() {
    let (mut sim, mut stack, mut state) = admittance_rig(Vec::new());
    for _ in 0..20 {
        assert!(stack.step(&state, sim.deadline_misses()).unwrap().is_none());
        sim.write(stack.command()).unwrap();
        sim.read(&mut state).unwrap();
    }
    // The loop stalls: five cycles pass without a command.
    for _ in 0..5 {
        sim.read(&mut state).unwrap();
    }
    assert_eq!(sim.deadline_misses(), 5);
    let stop = stack.step(&state, sim.deadline_misses()).unwrap();
    assert_eq!(
        stop,
        Some(StopReason::Watchdog {
            missed: 5,
            limit: 3
        })
    );
}

#[test]
fn computed_torque_tracks_a_quintic() {
    let q0 = home_pose();
    let q1 = [0.6, -1.2, 1.2, -1.9, -1.2, 0.5];
    let z = [0.0; 6];
    let traj = armkit::trajectory::Quintic::new(1.5, &q0, &z, &z, &q1, &z, &z).unwrap();
    let r =
        armkit_sim::scenarios::track_trajectory(&ur5e(), &traj, 40.0, SimConfig::new(q0)).unwrap();
    eprintln!("quintic tracking: {r:?}");
    assert!(r.max_error < 1e-3 && r.max_tool_error < 1e-3, "{r:?}");
}
