//! The analytic IK solvers and the numeric solver allocate nothing after setup (a counting
//! global allocator counting the allocations of the calling thread only).

use armkit::alloc_count::{allocations, CountingAllocator};
use armkit::ik::{NumericIk, NumericOptions, Solutions, SphericalWristSolver, UrSolver};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets::preset;
use armkit::spatial::Se3;
use armkit::{Data, Model};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn targets(model: &Model, qs: &[[f64; 6]]) -> Vec<Se3> {
    let mut data = Data::new(model);
    qs.iter()
        .map(|q| {
            forward_kinematics(model, &mut data, q).unwrap();
            frame_placement(model, &data, model.tip_frame)
        })
        .collect()
}

#[test]
fn ik_hot_paths_do_not_allocate() {
    let qs = [
        [0.3, -1.0, 1.2, -0.5, 0.8, 0.7],
        [0.3, -1.0, 1.2, -0.5, 0.0, 0.7], // wrist singular (polished)
        [0.5, -0.7, 0.0, 0.4, 1.1, -0.2], // elbow singular
        [-2.0, 0.4, -0.3, 1.5, -0.9, 2.2],
    ];
    let ur5 = preset("ur5").unwrap();
    let rm65 = preset("rm65").unwrap();
    let panda = preset("panda").unwrap();
    let ur_targets = targets(&ur5, &qs);
    let rm_targets = targets(&rm65, &qs);
    let mut far = Se3::identity();
    far.translation.x = 3.0;
    let ur = UrSolver::new(&ur5, ur5.tip_frame).unwrap();
    let sw = SphericalWristSolver::new(&rm65, rm65.tip_frame).unwrap();
    // A generous budget: a debug build on a shared CPU must not time out.
    let options = NumericOptions {
        time_budget: std::time::Duration::from_secs(10),
        ..Default::default()
    };
    let mut numeric = NumericIk::new(&panda, panda.tip_frame, options).unwrap();
    let mut data = Data::new(&panda);
    let q7 = [0.1, -0.3, 0.2, -2.0, 0.1, 1.5, 0.3];
    forward_kinematics(&panda, &mut data, &q7).unwrap();
    let panda_target = frame_placement(&panda, &data, panda.tip_frame);
    let mut q_out = [0.0; 7];
    let mut out = Solutions::new();

    let before = allocations();
    let mut found = 0;
    for t in &ur_targets {
        ur.solve(&ur5, t, None, &mut out).unwrap();
        found += out.len();
    }
    for t in &rm_targets {
        sw.solve(&rm65, t, Some(&[0.0; 6]), &mut out).ok();
        found += out.len();
    }
    let unreachable = ur.solve(&ur5, &far, None, &mut out).is_err();
    let report = numeric
        .solve(&panda, &panda_target, None, &mut q_out)
        .unwrap();
    let after = allocations();

    assert!(found > 0 && unreachable);
    assert_eq!(report.status, armkit::ik::NumericStatus::Converged);
    assert_eq!(after - before, 0, "IK allocated {} times", after - before);
}
