//! Spatial-algebra identities with seeded random inputs, including angles near 0 and near π.

use armkit::spatial::{so3, Force, Inertia, Motion, Se3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm() > 0.1 {
            return v.normalize();
        }
    }
}

/// Angles spread over (0, π], with many close to 0 and close to π.
fn angles(rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut out: Vec<f64> = (0..300).map(|_| rng.random_range(0.0..PI)).collect();
    for k in 1..12 {
        let eps = 10f64.powi(-k);
        out.extend([eps, PI - eps]);
    }
    out.push(PI);
    out
}

fn is_rotation(r: &Matrix3<f64>) -> bool {
    (r.transpose() * r - Matrix3::identity()).amax() < 1e-12
        && (r.determinant() - 1.0).abs() < 1e-12
}

#[test]
fn exp_log_round_trip() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for theta in angles(&mut rng) {
        let n = unit(&mut rng);
        let w = n * theta;
        let r = so3::exp(&w);
        assert!(is_rotation(&r));
        let back = so3::log(&r);
        // At exactly π both ±n are valid logarithms.
        let err = if (theta - PI).abs() < 1e-9 {
            (so3::exp(&back) - r).amax()
        } else {
            (back - w).norm()
        };
        assert!(err < 1e-9, "theta {theta}: {err:e}");
        assert!((so3::exp(&back) - r).amax() < 1e-12);
    }
    assert_eq!(so3::log(&Matrix3::identity()), Vector3::zeros());
}

#[test]
fn exp_matches_rodrigues_closed_form() {
    // Rotation by π/2 about z.
    let r = so3::exp(&Vector3::new(0.0, 0.0, PI / 2.0));
    let expected = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert!((r - expected).amax() < 1e-15);
}

#[test]
fn quaternion_matrix_round_trip() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for theta in angles(&mut rng) {
        let r = so3::exp(&(unit(&mut rng) * theta));
        let t = Se3::new(r, Vector3::zeros());
        let q = so3::quaternion_to_wxyz(&t.quaternion());
        assert!(q[0] >= 0.0);
        let back = so3::quaternion_from_wxyz(q)
            .unwrap()
            .to_rotation_matrix()
            .into_inner();
        assert!((back - r).amax() < 1e-12, "theta {theta}");
    }
    assert!(so3::quaternion_from_wxyz([0.0; 4]).is_err());
    assert!(so3::quaternion_from_wxyz([f64::NAN, 0.0, 0.0, 1.0]).is_err());
}

#[test]
fn rpy_round_trip_and_gimbal_lock() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..1000 {
        let rpy = Vector3::new(
            rng.random_range(-PI..PI),
            rng.random_range(-PI / 2.0..PI / 2.0),
            rng.random_range(-PI..PI),
        );
        let r = so3::from_rpy(&rpy);
        assert!(is_rotation(&r));
        assert!((so3::to_rpy(&r) - rpy).norm() < 1e-8);
    }
    for pitch in [PI / 2.0, -PI / 2.0] {
        let r = so3::from_rpy(&Vector3::new(0.3, pitch, -0.7));
        assert!((so3::from_rpy(&so3::to_rpy(&r)) - r).amax() < 1e-12);
    }
}

#[test]
fn zyz_round_trip_and_singular_cases() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..1000 {
        let e = Vector3::new(
            rng.random_range(-PI..PI),
            rng.random_range(1e-3..PI - 1e-3),
            rng.random_range(-PI..PI),
        );
        let r = so3::from_zyz(&e);
        let (back, case) = so3::to_zyz(&r, 0.0, 1e-9);
        assert_eq!(case, so3::ZyzCase::Regular);
        assert!((back - e).norm() < 1e-8);
        // The second decomposition reproduces the rotation too.
        let other = Vector3::new(back.x + PI, -back.y, back.z + PI);
        assert!((so3::from_zyz(&other) - r).amax() < 1e-12);
    }
    let r = so3::from_zyz(&Vector3::new(0.4, 0.0, 0.5));
    let (e, case) = so3::to_zyz(&r, 0.1, 1e-9);
    assert_eq!(case, so3::ZyzCase::BetaZero);
    assert!((e.x - 0.1).abs() < 1e-15 && (e.x + e.z - 0.9).abs() < 1e-12);
    let r = so3::from_zyz(&Vector3::new(0.4, PI, 0.5));
    let (e, case) = so3::to_zyz(&r, 0.2, 1e-9);
    assert_eq!(case, so3::ZyzCase::BetaPi);
    assert!((so3::from_zyz(&e) - r).amax() < 1e-12);
}

#[test]
fn se3_actions_are_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..200 {
        let a = Se3::new(
            so3::exp(&(unit(&mut rng) * rng.random_range(0.0..3.0))),
            Vector3::new(0.3, -0.2, 1.1),
        );
        let b = Se3::new(
            so3::exp(&(unit(&mut rng) * rng.random_range(0.0..3.0))),
            Vector3::new(-0.5, 0.4, 0.2),
        );
        assert!(((a * b).to_matrix() - a.to_matrix() * b.to_matrix()).amax() < 1e-12);
        assert!(((a * a.inverse()).to_matrix() - Matrix4::identity()).amax() < 1e-12);
        assert!((a.inv_mul(&b).to_matrix() - (a.inverse() * b).to_matrix()).amax() < 1e-12);
        let m = Motion::new(unit(&mut rng), unit(&mut rng));
        let f = Force::new(unit(&mut rng), unit(&mut rng));
        // Power is frame-invariant; inverse actions undo actions.
        assert!((a.act_motion(&m).dot(&a.act_force(&f)) - m.dot(&f)).abs() < 1e-12);
        assert!((a.act_inv_motion(&a.act_motion(&m)) - m).to_vector().norm() < 1e-12);
        assert!((a.act_inv_force(&a.act_force(&f)) - f).to_vector().norm() < 1e-12);
        let back = Se3::try_from_matrix(&a.to_matrix(), 1e-9).unwrap();
        assert!((back.to_matrix() - a.to_matrix()).amax() < 1e-12);
    }
    let mut bad = Matrix4::identity();
    bad[(0, 0)] = 2.0;
    assert!(Se3::try_from_matrix(&bad, 1e-6).is_err());
    bad[(0, 0)] = f64::NAN;
    assert!(Se3::try_from_matrix(&bad, 1e-6).is_err());
}

#[test]
fn inertia_matrix_and_parallel_axis() {
    // A 2 kg point mass at (0, 0, 0.5): I about origin = m·diag(d², d², 0).
    let i = Inertia::new(2.0, Vector3::new(0.0, 0.0, 0.5), Matrix3::zeros());
    let io = i.inertia_origin();
    assert!((io - Matrix3::from_diagonal(&Vector3::new(0.5, 0.5, 0.0))).amax() < 1e-15);
    let v = Motion::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(-0.3, 0.5, 0.7));
    let f = i.mul_motion(&v);
    assert!((f.to_vector() - i.to_matrix() * v.to_vector()).norm() < 1e-14);
    // Combining two halves of a body gives the whole.
    let half = Inertia::new(1.0, Vector3::new(0.1, 0.0, 0.0), Matrix3::identity() * 0.01);
    let other = Inertia::new(
        1.0,
        Vector3::new(-0.1, 0.0, 0.0),
        Matrix3::identity() * 0.01,
    );
    let sum = half + other;
    assert!((sum.com).norm() < 1e-15);
    let expected = Matrix3::from_diagonal(&Vector3::new(0.02, 0.04, 0.04));
    assert!((sum.inertia_com - expected).amax() < 1e-15);
    assert!(Inertia::new(
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0))
    )
    .check()
    .is_err());
    assert!(Inertia::new(-1.0, Vector3::zeros(), Matrix3::identity())
        .check()
        .is_err());
}
