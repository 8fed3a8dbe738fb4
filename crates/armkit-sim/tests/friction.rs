//! Joint friction in the simulator: the energy the arm loses equals the work of friction
//! (energy balance), and bad friction settings are refused.

use armkit::control::{CommandMode, Driver, JointCommand, RobotState};
use armkit::dynamics::{kinetic_energy, potential_energy};
use armkit::model::{presets, JointDynamics};
use armkit::Data;
use armkit_sim::scenarios::home_pose;
use armkit_sim::{SimConfig, SimError, Simulator};

/// Released with zero torque from the home pose, the UR5e falls under gravity against its
/// joint friction: over 0.5 s the kinetic plus potential energy drops by the work friction
/// did, to 1 % of that work (the semi-implicit Euler integrator at 50 µs steps makes the rest).
#[test]
fn energy_lost_equals_friction_work() {
    let model = presets::preset("ur5e").unwrap();
    for dynamics in [
        armkit_sim::DEFAULT_JOINT_DYNAMICS,
        JointDynamics {
            damping: 2.0,
            friction: 3.0,
            armature: 0.2,
        },
    ] {
        let mut config = SimConfig::new(home_pose());
        config.substeps = 20;
        config.joint_dynamics = Some(vec![dynamics; 6]);
        let mut sim = Simulator::new(&model, config).unwrap();
        let plant = sim.plant().clone();
        assert!(plant.joints.iter().all(|j| j.dynamics == dynamics));
        let mut data = Data::new(&plant);
        let energy = |sim: &Simulator, data: &mut Data| {
            kinetic_energy(&plant, data, sim.q(), sim.v()).unwrap()
                + potential_energy(&plant, data, sim.q()).unwrap()
        };
        let mut state = RobotState::new(6);
        let zero = [0.0; 6];
        sim.read(&mut state).unwrap();
        let e0 = energy(&sim, &mut data);
        for _ in 0..500 {
            sim.write(JointCommand {
                mode: CommandMode::Torque,
                values: &zero,
            })
            .unwrap();
            sim.read(&mut state).unwrap();
        }
        let lost = e0 - energy(&sim, &mut data);
        let work = sim.friction_work();
        let speed = sim.v().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        eprintln!(
            "{dynamics:?}: energy lost {lost:.4} J, friction work {work:.4} J, |v| {speed:.2}"
        );
        assert!(speed > 0.1, "the arm moved");
        assert!(work > 0.1, "friction did work");
        assert!(
            (lost - work).abs() < 0.01 * work,
            "lost {lost} J, work {work} J"
        );
    }
}

#[test]
fn bad_friction_settings_are_refused() {
    let model = presets::preset("ur5e").unwrap();
    let mut config = SimConfig::new(home_pose());
    config.joint_dynamics = Some(vec![JointDynamics::default(); 5]);
    let err = Simulator::new(&model, config).unwrap_err();
    assert!(
        matches!(
            err,
            SimError::InvalidConfig {
                name: "joint_dynamics",
                ..
            }
        ),
        "{err}"
    );
    let mut config = SimConfig::new(home_pose());
    let bad = JointDynamics {
        damping: -1.0,
        ..JointDynamics::default()
    };
    config.joint_dynamics = Some(vec![bad; 6]);
    assert!(Simulator::new(&model, config).is_err());
    let mut config = SimConfig::new(home_pose());
    config.friction_smoothing = 0.0;
    assert!(Simulator::new(&model, config).is_err());
}
