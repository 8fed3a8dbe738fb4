//! Random fault schedules (seeded): whatever the faults, no non-finite command and no command
//! outside the position limits or faster than the velocity limits reaches the driver, on
//! either stack, and the loop never fails with an error.

use armkit::model::presets;
use armkit_sim::fault_run::{run_faults, FaultRig, StackKind};
use armkit_sim::scenarios::home_pose;
use armkit_sim::{FaultSchedule, SimConfig};

#[test]
fn no_nan_or_out_of_limit_command_reaches_the_driver() {
    let model = presets::preset("ur5e").unwrap();
    let rig = FaultRig::new(SimConfig::new(home_pose()));
    let (mut runs, mut stops, mut commands) = (0, 0, 0);
    for seed in 0..32 {
        for stack in [StackKind::Admittance, StackKind::Hybrid] {
            let schedule = FaultSchedule::random(seed, 1 + seed as usize % 3, 0.8, model.nv());
            let r = run_faults(&model, stack, &schedule, &rig)
                .unwrap_or_else(|e| panic!("seed {seed} {stack:?}: {e}\n{schedule:?}"));
            assert!(
                !r.nan_reached_driver && r.limit_violations == 0,
                "seed {seed} {stack:?}: {r:?}\n{schedule:?}"
            );
            runs += 1;
            stops += usize::from(r.stopped);
            commands += r.commands;
        }
    }
    eprintln!("{runs} runs, {stops} ended in a protective stop, {commands} commands checked");
    // The schedules do provoke stops, and most runs wrote commands before them.
    assert!(stops > 0 && stops < runs, "{stops} stops in {runs} runs");
    assert!(commands > 300 * runs as u64);
}
