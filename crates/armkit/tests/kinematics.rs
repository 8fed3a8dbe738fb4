//! Kinematic identities: Jacobians against finite differences of forward kinematics, the
//! Jacobian time derivative against finite differences of the Jacobian, and bad input.

use armkit::kinematics::{
    forward_kinematics, frame_jacobian, frame_jacobian_time_variation, frame_placement,
    ReferenceFrame,
};
use armkit::model::presets;
use armkit::spatial::so3;
use armkit::{Data, Error, Model};
use nalgebra::{Matrix6xX, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    model
        .joints
        .iter()
        .map(|j| rng.random_range(j.limits.lower.max(-3.0)..j.limits.upper.min(3.0)))
        .collect()
}

/// LOCAL_WORLD_ALIGNED twist from two poses a small step apart: origin velocity and the rotation
/// vector of `R1·R0ᵀ`, both in world axes.
fn twist(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    q1: &[f64],
    frame: usize,
    h: f64,
) -> Vector6<f64> {
    forward_kinematics(model, data, q0).unwrap();
    let t0 = frame_placement(model, data, frame);
    forward_kinematics(model, data, q1).unwrap();
    let t1 = frame_placement(model, data, frame);
    let lin = (t1.translation - t0.translation) / (2.0 * h);
    let ang = so3::log(&(t1.rotation * t0.rotation.transpose())) / (2.0 * h);
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let h = 1e-6;
    for name in presets::NAMES {
        let model = presets::preset(name).unwrap();
        let frame = model.tip_frame;
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let q = random_q(&model, &mut rng);
            let j = frame_jacobian(
                &model,
                &mut data,
                &q,
                frame,
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap()
            .clone();
            for k in 0..model.nv() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[k] += h;
                qm[k] -= h;
                let col = twist(&model, &mut data, &qm, &qp, frame, h);
                assert!((col - j.column(k)).norm() < 1e-8, "{name} column {k}");
            }
            // Local = blockdiag(Rᵀ, Rᵀ)·LWA; World: v_o = v − ω × p.
            let local = frame_jacobian(&model, &mut data, &q, frame, ReferenceFrame::Local)
                .unwrap()
                .clone();
            let world = frame_jacobian(&model, &mut data, &q, frame, ReferenceFrame::World)
                .unwrap()
                .clone();
            let t = frame_placement(&model, &data, frame);
            for k in 0..model.nv() {
                let lin = j.fixed_view::<3, 1>(0, k).into_owned();
                let ang = j.fixed_view::<3, 1>(3, k).into_owned();
                assert!(
                    (local.fixed_view::<3, 1>(0, k) - t.rotation.transpose() * lin).norm() < 1e-12
                );
                assert!(
                    (local.fixed_view::<3, 1>(3, k) - t.rotation.transpose() * ang).norm() < 1e-12
                );
                let vo = lin - ang.cross(&t.translation);
                assert!((world.fixed_view::<3, 1>(0, k) - vo).norm() < 1e-12);
            }
        }
    }
}

#[test]
fn jacobian_time_variation_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let h = 1e-6;
    for name in ["ur5e", "panda", "rm65"] {
        let model = presets::preset(name).unwrap();
        let frame = model.tip_frame;
        let mut data = Data::new(&model);
        for reference in [
            ReferenceFrame::World,
            ReferenceFrame::Local,
            ReferenceFrame::LocalWorldAligned,
        ] {
            for _ in 0..10 {
                let q = random_q(&model, &mut rng);
                let v: Vec<f64> = (0..model.nv())
                    .map(|_| rng.random_range(-1.0..1.0))
                    .collect();
                let dj = frame_jacobian_time_variation(&model, &mut data, &q, &v, frame, reference)
                    .unwrap()
                    .clone();
                let qp: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + h * b).collect();
                let qm: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a - h * b).collect();
                let jp: Matrix6xX<f64> = frame_jacobian(&model, &mut data, &qp, frame, reference)
                    .unwrap()
                    .clone();
                let jm: Matrix6xX<f64> = frame_jacobian(&model, &mut data, &qm, frame, reference)
                    .unwrap()
                    .clone();
                let fd = (jp - jm) / (2.0 * h);
                let err = (fd - &dj).amax();
                assert!(err < 1e-7, "{name} {reference:?}: {err:e}");
            }
        }
    }
}

#[test]
fn bad_q_is_a_clear_error() {
    let model = presets::preset("ur5e").unwrap();
    let mut data = Data::new(&model);
    let err = forward_kinematics(&model, &mut data, &[0.0; 5]).unwrap_err();
    assert_eq!(
        err,
        Error::DimensionMismatch {
            what: "q",
            expected: 6,
            actual: 5
        }
    );
    assert!(err.to_string().contains("expected 6"));
    let err =
        forward_kinematics(&model, &mut data, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
    assert_eq!(err, Error::NotFinite { what: "q" });
    let err = frame_jacobian(&model, &mut data, &[0.0; 6], 999, ReferenceFrame::World).unwrap_err();
    assert!(matches!(err, Error::UnknownFrame { .. }));
    assert!(matches!(
        model.frame_id("nope"),
        Err(Error::UnknownFrame { .. })
    ));
    let err = model
        .check_limits(&[7.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert!(matches!(err, Error::JointLimit { .. }), "{err}");
}

#[test]
fn model_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Model>();
    assert_send_sync::<Data>();
}
