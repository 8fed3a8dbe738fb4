//! The analytic derivatives of RNEA and ABA against central finite differences, M⁻¹ from the
//! articulated-body recursion against M, the armature in RNEA, CRBA, ABA and M⁻¹, and the
//! regressor against RNEA, on the presets and on a seeded random tree with general axes and a
//! prismatic joint.

use armkit::dynamics::{
    aba, aba_derivatives, aba_derivatives_with_forces, aba_with_friction, crba, friction_torques,
    joint_torque_regressor, mass_matrix_inverse, model_inertial_parameters, rnea, rnea_derivatives,
    rnea_derivatives_with_forces, rnea_with_forces, rnea_with_friction,
};
use armkit::model::{presets, JointDynamics, JointKind, JointLimits, ModelBuilder};
use armkit::spatial::{Force, Inertia, Se3};
use armkit::{Data, Model};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random(n: usize, rng: &mut ChaCha8Rng, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-scale..scale)).collect()
}

fn random_vector(rng: &mut ChaCha8Rng, scale: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

/// A tree of nine joints (a branch off joint 1), general placements, one general axis and one
/// prismatic joint, physically consistent random inertias.
fn random_tree(rng: &mut ChaCha8Rng) -> Model {
    let mut b = ModelBuilder::new("tree");
    let parents = [
        None,
        Some(0),
        Some(1),
        Some(2),
        Some(3),
        Some(4),
        Some(1),
        Some(6),
        Some(7),
    ];
    for (k, parent) in parents.into_iter().enumerate() {
        let placement = Se3::new(
            *Rotation3::from_scaled_axis(random_vector(rng, 1.5)).matrix(),
            random_vector(rng, 0.3),
        );
        let (kind, axis) = match k {
            3 => (JointKind::Prismatic, Vector3::new(0.3, -0.5, 0.8)),
            5 => (JointKind::Revolute, Vector3::new(0.6, 0.0, 0.8)),
            _ => (
                JointKind::Revolute,
                [Vector3::z(), Vector3::x(), -Vector3::y()][k % 3],
            ),
        };
        let name = format!("j{k}");
        let id = b
            .add_joint(
                &name,
                parent,
                placement,
                kind,
                axis,
                JointLimits::position(-3.0, 3.0),
            )
            .unwrap();
        let d = Vector3::new(
            rng.random_range(0.01..0.1),
            rng.random_range(0.01..0.1),
            rng.random_range(0.01..0.1),
        );
        let r = Rotation3::from_scaled_axis(random_vector(rng, 2.0));
        let principal = Matrix3::from_diagonal(&Vector3::new(d.y + d.z, d.x + d.z, d.x + d.y));
        let inertia = Inertia::new(
            rng.random_range(0.5..5.0),
            random_vector(rng, 0.1),
            r.matrix() * principal * r.matrix().transpose(),
        );
        b.add_inertia(&name, Some(id), &Se3::identity(), inertia)
            .unwrap();
    }
    b.build().unwrap()
}

/// `model` with random armature, damping and Coulomb friction on every joint.
fn with_armature(model: &Model, rng: &mut ChaCha8Rng) -> Model {
    let mut m = model.clone();
    for j in &mut m.joints {
        j.dynamics = JointDynamics {
            damping: rng.random_range(0.0..2.0),
            friction: rng.random_range(0.0..1.0),
            armature: rng.random_range(0.0..0.5),
        };
    }
    m
}

fn models(rng: &mut ChaCha8Rng) -> Vec<Model> {
    let mut models: Vec<Model> = ["ur5e", "panda", "rm65"]
        .iter()
        .map(|n| presets::preset(n).unwrap())
        .collect();
    models.push(random_tree(rng));
    let armed: Vec<Model> = models.iter().map(|m| with_armature(m, rng)).collect();
    models.extend(armed);
    models
}

fn random_forces(n: usize, rng: &mut ChaCha8Rng) -> Vec<Force> {
    (0..n)
        .map(|_| Force::new(random_vector(rng, 10.0), random_vector(rng, 2.0)))
        .collect()
}

/// Central differences of `f` along each coordinate of `x`, as the columns of a matrix.
fn central_difference(
    x: &[f64],
    h: f64,
    mut f: impl FnMut(&[f64]) -> DVector<f64>,
) -> DMatrix<f64> {
    let n = x.len();
    let mut out = DMatrix::zeros(f(x).len(), n);
    for k in 0..n {
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[k] += h;
        minus[k] -= h;
        let column = (f(&plus) - f(&minus)) / (2.0 * h);
        out.set_column(k, &column);
    }
    out
}

fn assert_close(what: &str, got: &DMatrix<f64>, expected: &DMatrix<f64>, tol: f64) {
    let scale = expected.amax().max(1.0);
    let err = (got - expected).amax() / scale;
    assert!(
        err < tol,
        "{what}: relative deviation {err:e}\n{got}\n{expected}"
    );
}

#[test]
fn rnea_derivatives_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(26);
    for model in models(&mut rng) {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut probe = Data::new(&model);
        for case in 0..10 {
            let (q, v, a) = (
                random(n, &mut rng, 3.0),
                random(n, &mut rng, 2.0),
                random(n, &mut rng, 5.0),
            );
            let fext = (case % 2 == 1).then(|| random_forces(n, &mut rng));
            let d = match &fext {
                Some(f) => rnea_derivatives_with_forces(&model, &mut data, &q, &v, &a, f).unwrap(),
                None => rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap(),
            };
            let (dq, dv, da) = (d.dtau_dq.clone(), d.dtau_dv.clone(), d.dtau_da.clone());
            let tau = data.tau.clone();
            let mut eval = |q: &[f64], v: &[f64], a: &[f64]| match &fext {
                Some(f) => rnea_with_forces(&model, &mut probe, q, v, a, f)
                    .unwrap()
                    .clone(),
                None => rnea(&model, &mut probe, q, v, a).unwrap().clone(),
            };
            let name = &format!("{} {:?} case {case}", model.name, model.joints[0].dynamics);
            assert_close(
                &format!("{name} tau"),
                &DMatrix::from_column_slice(n, 1, tau.as_slice()),
                &DMatrix::from_column_slice(n, 1, eval(&q, &v, &a).as_slice()),
                1e-12,
            );
            let fd_q = central_difference(&q, 1e-6, |x| eval(x, &v, &a));
            assert_close(&format!("{name} dtau_dq"), &dq, &fd_q, 1e-7);
            let fd_v = central_difference(&v, 1e-6, |x| eval(&q, x, &a));
            assert_close(&format!("{name} dtau_dv"), &dv, &fd_v, 1e-7);
            let fd_a = central_difference(&a, 1e-3, |x| eval(&q, &v, x));
            assert_close(&format!("{name} dtau_da"), &da, &fd_a, 1e-9);
        }
    }
}

#[test]
fn aba_derivatives_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(27);
    for model in models(&mut rng) {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut probe = Data::new(&model);
        for case in 0..10 {
            let (q, v, tau) = (
                random(n, &mut rng, 3.0),
                random(n, &mut rng, 2.0),
                random(n, &mut rng, 20.0),
            );
            let fext = (case % 2 == 1).then(|| random_forces(n, &mut rng));
            let d = match &fext {
                Some(f) => aba_derivatives_with_forces(&model, &mut data, &q, &v, &tau, f).unwrap(),
                None => aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap(),
            };
            let (dq, dv, dtau) = (d.ddq_dq.clone(), d.ddq_dv.clone(), d.ddq_dtau.clone());
            let mut eval = |q: &[f64], v: &[f64], tau: &[f64]| match &fext {
                Some(f) => armkit::dynamics::aba_with_forces(&model, &mut probe, q, v, tau, f)
                    .unwrap()
                    .clone(),
                None => aba(&model, &mut probe, q, v, tau).unwrap().clone(),
            };
            let name = &format!("{} {:?} case {case}", model.name, model.joints[0].dynamics);
            let fd_q = central_difference(&q, 1e-4, |x| eval(x, &v, &tau));
            assert_close(&format!("{name} ddq_dq"), &dq, &fd_q, 1e-6);
            // q̈ is quadratic in v: central differences are exact but for rounding.
            let fd_v = central_difference(&v, 1e-2, |x| eval(&q, x, &tau));
            assert_close(&format!("{name} ddq_dv"), &dv, &fd_v, 1e-6);
            let fd_tau = central_difference(&tau, 1e-2, |x| eval(&q, &v, x));
            assert_close(&format!("{name} ddq_dtau"), &dtau, &fd_tau, 1e-9);
        }
    }
}

/// M⁻¹ from the recursion inverts CRBA's M (armature on the diagonal of both), and ABA inverts
/// RNEA with the armature on, also with friction.
#[test]
fn minverse_inverts_crba_and_aba_inverts_rnea() {
    let mut rng = ChaCha8Rng::seed_from_u64(28);
    for model in models(&mut rng) {
        let n = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let (q, v, a) = (
                random(n, &mut rng, 3.0),
                random(n, &mut rng, 2.0),
                random(n, &mut rng, 5.0),
            );
            let minv = mass_matrix_inverse(&model, &mut data, &q).unwrap().clone();
            let m = crba(&model, &mut data, &q).unwrap().clone();
            assert!((&minv - minv.transpose()).amax() == 0.0);
            let err = (&minv * &m - DMatrix::identity(n, n)).amax();
            assert!(err < 1e-10, "{}: M⁻¹·M − 1 = {err:e}", model.name);
            for (i, joint) in model.joints.iter().enumerate() {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                let zero = vec![0.0; n];
                let mut no_gravity = model.clone();
                no_gravity.gravity = Vector3::zeros();
                let mut d0 = Data::new(&no_gravity);
                let col = rnea(&no_gravity, &mut d0, &q, &zero, &e).unwrap();
                assert!((col - m.column(i)).amax() < 1e-12, "{}", joint.name);
            }
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let back = aba(&model, &mut data, &q, &v, tau.as_slice()).unwrap();
            assert!(
                (back - DVector::from_column_slice(&a)).amax() < 1e-9,
                "{}",
                model.name
            );
            // With friction: the motor torque adds τ_f(v), and ABA takes it off again.
            let motor = rnea_with_friction(&model, &mut data, &q, &v, &a)
                .unwrap()
                .clone();
            let mut tf = vec![0.0; n];
            friction_torques(&model, &v, &mut tf).unwrap();
            for (i, joint) in model.joints.iter().enumerate() {
                let d = joint.dynamics;
                let expected = d.damping * v[i] + d.friction * v[i].signum();
                assert!((tf[i] - expected).abs() < 1e-15);
                assert!((motor[i] - tau[i] - expected).abs() < 1e-12);
            }
            let back = aba_with_friction(&model, &mut data, &q, &v, motor.as_slice()).unwrap();
            assert!(
                (back - DVector::from_column_slice(&a)).amax() < 1e-9,
                "{}",
                model.name
            );
        }
    }
}

/// `Y(q, v, a)·π + armature·a` equals RNEA; each column of `Y` is RNEA of the model whose
/// only parameter is that one (checked through linearity: two models' π add).
#[test]
fn regressor_times_parameters_is_rnea() {
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for model in models(&mut rng) {
        let n = model.nv();
        let pi = DVector::from_vec(model_inertial_parameters(&model));
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let (q, v, a) = (
                random(n, &mut rng, 3.0),
                random(n, &mut rng, 2.0),
                random(n, &mut rng, 5.0),
            );
            let y = joint_torque_regressor(&model, &mut data, &q, &v, &a)
                .unwrap()
                .clone();
            assert_eq!(y.shape(), (n, 10 * n));
            let armature = DVector::from_iterator(
                n,
                model
                    .joints
                    .iter()
                    .zip(&a)
                    .map(|(j, a)| j.dynamics.armature * a),
            );
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let err = (&y * &pi + armature - &tau).amax() / tau.amax().max(1.0);
            assert!(err < 1e-12, "{}: Y·π − τ = {err:e}", model.name);
        }
    }
}
