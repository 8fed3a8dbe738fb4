//! Frame velocities and accelerations and the centre of mass against finite differences, on the
//! presets with inertias (UR5e, RM65, Panda): the spatial acceleration is the derivative of the
//! spatial velocity along `(q + v·t, v + a·t)` in `Local` and `World`, the classical one that of
//! the `LocalWorldAligned` velocity; the centre-of-mass Jacobian is the derivative of the centre
//! of mass; `ċ = J·v`. Also the Jacobian time variation of an intermediate frame, and bad input.

use armkit::dynamics::{center_of_mass, center_of_mass_velocity, jacobian_center_of_mass};
use armkit::kinematics::{
    forward_kinematics_acceleration, forward_kinematics_velocity, frame_acceleration,
    frame_classical_acceleration, frame_jacobian, frame_jacobian_time_variation, frame_placement,
    frame_velocity, ReferenceFrame,
};
use armkit::model::presets;
use armkit::spatial::Motion;
use armkit::{Data, Error, Model};
use nalgebra::{Matrix6xX, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const WITH_INERTIAS: [&str; 3] = ["ur5e", "rm65", "panda"];
const REFERENCES: [ReferenceFrame; 3] = [
    ReferenceFrame::World,
    ReferenceFrame::Local,
    ReferenceFrame::LocalWorldAligned,
];

fn random_qva(model: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = model
        .joints
        .iter()
        .map(|j| rng.random_range(j.limits.lower.max(-3.0)..j.limits.upper.min(3.0)))
        .collect();
    let mut unit = || -> Vec<f64> {
        (0..model.nv())
            .map(|_| rng.random_range(-1.0..1.0))
            .collect()
    };
    let v = unit();
    (q, v, unit())
}

/// `x + s·dx`.
fn step(x: &[f64], dx: &[f64], s: f64) -> Vec<f64> {
    x.iter().zip(dx).map(|(a, b)| a + s * b).collect()
}

fn velocity_at(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: usize,
    reference: ReferenceFrame,
) -> Vector6<f64> {
    forward_kinematics_velocity(model, data, q, v).unwrap();
    frame_velocity(model, data, frame, reference)
        .unwrap()
        .to_vector()
}

/// The tip and the frame of the third joint.
fn frames(model: &Model) -> [usize; 2] {
    [
        model.tip_frame,
        model.joint_frame_id(&model.joints[2].name).unwrap(),
    ]
}

#[test]
fn frame_acceleration_is_the_derivative_of_frame_velocity() {
    let mut rng = ChaCha8Rng::seed_from_u64(26);
    let h = 1e-6;
    for name in WITH_INERTIAS {
        let model = presets::preset(name).unwrap();
        let mut data = Data::new(&model);
        for _ in 0..10 {
            let (q, v, a) = random_qva(&model, &mut rng);
            let (qp, vp) = (step(&q, &v, h), step(&v, &a, h));
            let (qm, vm) = (step(&q, &v, -h), step(&v, &a, -h));
            for frame in frames(&model) {
                for reference in REFERENCES {
                    let fd = (velocity_at(&model, &mut data, &qp, &vp, frame, reference)
                        - velocity_at(&model, &mut data, &qm, &vm, frame, reference))
                        / (2.0 * h);
                    forward_kinematics_acceleration(&model, &mut data, &q, &v, &a).unwrap();
                    let spatial = frame_acceleration(&model, &data, frame, reference).unwrap();
                    let classical =
                        frame_classical_acceleration(&model, &data, frame, reference).unwrap();
                    // The LWA axes turn with nothing, so its velocity's derivative is the
                    // origin's acceleration; Local and World velocities differentiate to the
                    // spatial acceleration.
                    let expected = match reference {
                        ReferenceFrame::LocalWorldAligned => classical,
                        _ => spatial,
                    };
                    let err = (fd - expected.to_vector()).amax();
                    assert!(err < 1e-7, "{name} {frame} {reference:?}: {err:e}");
                }
                // The origin's acceleration in frame axes is the LWA one turned back.
                let r = frame_placement(&model, &data, frame).rotation;
                let local =
                    frame_classical_acceleration(&model, &data, frame, ReferenceFrame::Local)
                        .unwrap();
                let aligned = frame_classical_acceleration(
                    &model,
                    &data,
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                )
                .unwrap();
                assert!((r * local.linear - aligned.linear).amax() < 1e-12);
                assert!((r * local.angular - aligned.angular).amax() < 1e-12);
            }
        }
    }
}

#[test]
fn jacobian_time_variation_of_an_intermediate_frame_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(27);
    let h = 1e-6;
    for name in WITH_INERTIAS {
        let model = presets::preset(name).unwrap();
        let frame = frames(&model)[1];
        let mut data = Data::new(&model);
        for reference in REFERENCES {
            for _ in 0..5 {
                let (q, v, _) = random_qva(&model, &mut rng);
                let dj = frame_jacobian_time_variation(&model, &mut data, &q, &v, frame, reference)
                    .unwrap()
                    .clone();
                let mut jacobian = |q: &[f64]| -> Matrix6xX<f64> {
                    frame_jacobian(&model, &mut data, q, frame, reference)
                        .unwrap()
                        .clone()
                };
                let fd = (jacobian(&step(&q, &v, h)) - jacobian(&step(&q, &v, -h))) / (2.0 * h);
                // Joints after the frame's parent do not move it.
                assert!(dj.columns(3, model.nv() - 3).amax() == 0.0);
                let err = (fd - &dj).amax();
                assert!(err < 1e-7, "{name} {reference:?}: {err:e}");
            }
        }
    }
}

#[test]
fn center_of_mass_jacobian_and_velocity_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(28);
    let h = 1e-6;
    for name in WITH_INERTIAS {
        let model = presets::preset(name).unwrap();
        let mut data = Data::new(&model);
        for _ in 0..10 {
            let (q, v, _) = random_qva(&model, &mut rng);
            let com = center_of_mass(&model, &mut data, &q).unwrap();
            let j = jacobian_center_of_mass(&model, &mut data, &q)
                .unwrap()
                .clone();
            assert!((data.com - com).amax() < 1e-15);
            for k in 0..model.nv() {
                let mut e = vec![0.0; model.nv()];
                e[k] = 1.0;
                let fd = (center_of_mass(&model, &mut data, &step(&q, &e, h)).unwrap()
                    - center_of_mass(&model, &mut data, &step(&q, &e, -h)).unwrap())
                    / (2.0 * h);
                let err = (fd - j.column(k)).amax();
                assert!(err < 1e-8, "{name} column {k}: {err:e}");
            }
            let vcom = center_of_mass_velocity(&model, &mut data, &q, &v).unwrap();
            assert!((vcom - &j * nalgebra::DVector::from_column_slice(&v)).amax() < 1e-14);
            assert!((data.com - com).amax() < 1e-15);
            assert!(vcom.norm() > 1e-3, "{name}: the arm moves");
        }
    }
}

#[test]
fn center_of_mass_is_the_mass_weighted_mean_of_the_bodies() {
    let model = presets::preset("panda").unwrap();
    let mut data = Data::new(&model);
    let q = [0.3, -0.5, 0.2, -2.0, 0.1, 1.5, 0.4];
    let com = center_of_mass(&model, &mut data, &q).unwrap();
    let (mut mass, mut moment) = (0.0, nalgebra::Vector3::zeros());
    for (i, inertia) in model.inertias.iter().enumerate() {
        mass += inertia.mass;
        moment += inertia.mass * data.joint_placements[i].transform_point(&inertia.com);
    }
    assert!(mass > 10.0);
    assert!((com - moment / mass).amax() < 1e-15);
}

#[test]
fn bad_input_is_a_clear_error() {
    let model = presets::preset("ur5e").unwrap();
    let mut data = Data::new(&model);
    let q = [0.0; 6];
    let err = forward_kinematics_acceleration(&model, &mut data, &q, &q, &[0.0; 5]).unwrap_err();
    assert_eq!(
        err,
        Error::DimensionMismatch {
            what: "a",
            expected: 6,
            actual: 5
        }
    );
    let nan = [0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0];
    assert_eq!(
        forward_kinematics_acceleration(&model, &mut data, &q, &nan, &q).unwrap_err(),
        Error::NotFinite { what: "v" }
    );
    let frames = model.frames.len();
    for reference in REFERENCES {
        assert!(matches!(
            frame_velocity(&model, &data, frames, reference),
            Err(Error::UnknownFrame { .. })
        ));
        assert!(matches!(
            frame_classical_acceleration(&model, &data, frames, reference),
            Err(Error::UnknownFrame { .. })
        ));
    }
    // The kinematics-only presets have no masses: no centre of mass.
    let massless = presets::preset("ur5").unwrap();
    let mut data = Data::new(&massless);
    assert!(matches!(
        center_of_mass(&massless, &mut data, &q),
        Err(Error::InvalidModel { .. })
    ));
    assert!(matches!(
        jacobian_center_of_mass(&massless, &mut data, &q),
        Err(Error::InvalidModel { .. })
    ));
}

#[test]
fn a_frame_fixed_to_the_world_does_not_move() {
    let model = presets::preset("ur5e").unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, -1.2, 1.4, -0.3, 1.2, 0.5];
    forward_kinematics_acceleration(&model, &mut data, &q, &q, &q).unwrap();
    let fixed = model.frames.iter().position(|f| f.parent.is_none());
    let fixed = fixed.expect("the UR5e preset has a base frame");
    for reference in REFERENCES {
        assert_eq!(
            frame_velocity(&model, &data, fixed, reference).unwrap(),
            Motion::zero()
        );
        assert_eq!(
            frame_classical_acceleration(&model, &data, fixed, reference).unwrap(),
            Motion::zero()
        );
    }
}
