//! One test per fault of the table: on each stack it applies to, the monitor reacts as the
//! table states, within its time, with the peak contact force and joint speeds inside the
//! bounds, no non-finite or out-of-limit command at the driver and the task resumed (or not) as
//! stated.

use armkit::model::presets;
use armkit_sim::fault_run::FaultRig;
use armkit_sim::faults::{cases, run_case};
use armkit_sim::scenarios::home_pose;
use armkit_sim::SimConfig;

fn check(name: &str) {
    let model = presets::preset("ur5e").unwrap();
    let rig = FaultRig::new(SimConfig::new(home_pose()));
    let case = cases().into_iter().find(|c| c.name == name).unwrap();
    for &stack in case.stacks {
        let row = run_case(&model, &rig, &case, stack).unwrap();
        eprintln!("{row:?}");
        assert!(
            row.within_bound,
            "{name} on {stack:?}: {:?}",
            row.violations
        );
    }
}

macro_rules! fault_tests {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { check(stringify!($name)); })*
        #[test]
        fn every_case_has_a_test() {
            let tested = [$(stringify!($name)),*];
            for c in cases() {
                assert!(tested.contains(&c.name), "no test for {}", c.name);
            }
        }
    };
}

fault_tests!(
    ft_spike,
    ft_bias,
    ft_saturation,
    ft_nan,
    ft_inf,
    ft_stale,
    ft_noise_x10,
    ft_dropped_5,
    ft_dropped_20,
    ft_dropped_100,
    late_2x,
    late_5x,
    missed_1,
    missed_5,
    missed_20,
    jitter,
    joint_target_beyond_limit,
    target_beyond_workspace,
    velocity_beyond_limit,
    command_nan,
    encoder_glitch,
    contact_loss,
    unexpected_wall,
    estop,
);
