//! The hot paths allocate nothing after `Data::new`: FK (to second order), frame velocities and
//! accelerations, Jacobians, the centre of mass and its Jacobian, RNEA, CRBA, ABA, gravity,
//! nonlinear effects, Coriolis, M⁻¹, Newton–Euler and the RNEA and ABA derivatives, checked with a counting global allocator.
//! Each thread counts its own allocations, so the harness's threads do not disturb the count.

use armkit::alloc_count::{allocations_during, CountingAllocator};
use armkit::dynamics::{
    aba, aba_derivatives, aba_derivatives_with_forces, center_of_mass, center_of_mass_velocity,
    coriolis_matrix, crba, gravity, jacobian_center_of_mass, mass_matrix_inverse, newton_euler,
    nonlinear_effects, rnea, rnea_derivatives, rnea_derivatives_with_forces,
};
use armkit::kinematics::{
    forward_kinematics, forward_kinematics_acceleration, frame_acceleration,
    frame_classical_acceleration, frame_jacobian, frame_jacobian_time_variation, frame_velocity,
    update_frame_placements, ReferenceFrame,
};
use armkit::model::presets;
use armkit::Data;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn the_counter_sees_this_threads_allocations() {
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(vec![0u8; 64]))),
        1
    );
}

/// The UR5e (axis-aligned: the turned-frame dynamics) and the same arm with one joint
/// placement turned by 0.3 rad about its axis (not axis-aligned: the general recursions).
fn models() -> [armkit::Model; 2] {
    let aligned = presets::preset("ur5e").unwrap();
    let mut turned = aligned.clone();
    let p = &mut turned.joints[2].placement;
    p.rotation *= armkit::spatial::Se3::rot_z(0.3).rotation;
    [aligned, turned]
}

#[test]
fn hot_paths_do_not_allocate() {
    for model in models() {
        hot_paths_of(&model);
    }
    // The counter itself works.
    assert!(allocations_during(|| drop(vec![1u8; 16])) > 0);
}

fn hot_paths_of(model: &armkit::Model) {
    let model = model.clone();
    let mut data = Data::new(&model);
    let q = [0.1, -1.2, 1.4, -0.3, 1.2, 0.5];
    let v = [0.3, -0.2, 0.5, 0.1, -0.4, 0.2];
    let a = [1.0, 0.5, -0.5, 0.2, 0.1, -0.3];
    let tip = model.tip_frame;
    let fext = vec![
        armkit::spatial::Force::new(
            nalgebra::Vector3::new(1.0, -2.0, 3.0),
            nalgebra::Vector3::new(0.1, 0.2, -0.3)
        );
        model.nv()
    ];
    let n = allocations_during(|| {
        for _ in 0..10 {
            forward_kinematics(&model, &mut data, &q).unwrap();
            update_frame_placements(&model, &mut data);
            forward_kinematics_acceleration(&model, &mut data, &q, &v, &a).unwrap();
            for r in [
                ReferenceFrame::World,
                ReferenceFrame::Local,
                ReferenceFrame::LocalWorldAligned,
            ] {
                frame_jacobian(&model, &mut data, &q, tip, r).unwrap();
                std::hint::black_box(frame_velocity(&model, &data, tip, r).unwrap());
                std::hint::black_box(frame_acceleration(&model, &data, tip, r).unwrap());
                std::hint::black_box(frame_classical_acceleration(&model, &data, tip, r).unwrap());
                frame_jacobian_time_variation(&model, &mut data, &q, &v, tip, r).unwrap();
            }
            center_of_mass(&model, &mut data, &q).unwrap();
            center_of_mass_velocity(&model, &mut data, &q, &v).unwrap();
            jacobian_center_of_mass(&model, &mut data, &q).unwrap();
            rnea(&model, &mut data, &q, &v, &a).unwrap();
            crba(&model, &mut data, &q).unwrap();
            aba(&model, &mut data, &q, &v, &a).unwrap();
            gravity(&model, &mut data, &q).unwrap();
            nonlinear_effects(&model, &mut data, &q, &v).unwrap();
            coriolis_matrix(&model, &mut data, &q, &v).unwrap();
            mass_matrix_inverse(&model, &mut data, &q).unwrap();
            newton_euler(&model, &mut data, &q, &v, &a, None).unwrap();
            rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            rnea_derivatives_with_forces(&model, &mut data, &q, &v, &a, &fext).unwrap();
            aba_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            aba_derivatives_with_forces(&model, &mut data, &q, &v, &a, &fext).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations in the hot paths of {}", model.name);
}
