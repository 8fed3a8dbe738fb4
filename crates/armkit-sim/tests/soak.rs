//! The soak run: a minute of hand-guiding and wiping in the normal suite, ten minutes in the
//! ignored suite (`cargo test -p armkit-sim --release --test soak -- --ignored`). Nothing
//! drifts, the arm comes to rest, no protective stop, and the loop allocates nothing.

use armkit::alloc_count::CountingAllocator;
use armkit::model::presets;
use armkit_sim::scenarios::home_pose;
use armkit_sim::soak::{soak, SoakConfig};
use armkit_sim::SimConfig;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn check(duration: f64) {
    let model = presets::preset("ur5e").unwrap();
    let r = soak(
        &model,
        &SoakConfig::new(duration, SimConfig::new(home_pose())),
    )
    .unwrap();
    eprintln!("{r:#?}");
    assert_eq!(r.stop, None);
    assert!((r.simulated_s - duration).abs() < 1e-6);
    assert!(r.allocations_counted);
    assert_eq!(r.allocations, 0, "the loop allocated");
    assert!(r.pushes > 0 && r.admittance_phases > 0 && r.hybrid_phases > 0);
    // At rest the goal is where the tool is, and the arm holds still.
    assert!(r.goal_pose_drift_m < 1e-3, "{}", r.goal_pose_drift_m);
    assert!(
        r.rest_kinetic_energy_max_j < 2e-3,
        "{}",
        r.rest_kinetic_energy_max_j
    );
    assert!(
        r.hybrid_force_rms_error_n < 1.0,
        "{}",
        r.hybrid_force_rms_error_n
    );
    assert!(r.peak_contact_force_n < 30.0 && r.peak_sensed_force_n < 40.0);
}

#[test]
fn soak_one_minute() {
    check(60.0);
}

#[test]
#[ignore = "ten minutes of simulated time; run with --release"]
fn soak_ten_minutes() {
    check(600.0);
}
