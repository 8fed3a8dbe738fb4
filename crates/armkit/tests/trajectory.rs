//! Trajectory module tests: scipy / toppra fixtures (tools/refgen/trajectory.py), closed forms,
//! limits at 1 kHz, bad input, allocation-free sampling.

use armkit::alloc_count::{allocations, CountingAllocator};
use armkit::trajectory::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

// ---------- example data ----------
const WAYPOINTS: [[f64; 6]; 5] = [
    [0.0, -1.2, 1.4, -0.3, 1.2, 0.0],
    [0.6, -0.9, 1.0, -0.6, 1.0, 0.8],
    [1.2, -1.3, 0.4, -0.1, 0.6, 1.6],
    [0.8, -0.6, 0.9, 0.5, 0.2, 0.9],
    [1.5, -0.4, 0.2, 0.9, -0.4, -0.5],
];
const V_MAX: [f64; 6] = [2.0, 2.0, 2.5, 3.0, 3.0, 3.0];
const A_MAX: [f64; 6] = [5.0, 5.0, 6.0, 8.0, 8.0, 8.0];
const J_MAX: [f64; 6] = [50.0, 50.0, 60.0, 80.0, 80.0, 80.0];

fn limits() -> JointLimits {
    JointLimits::new(V_MAX.to_vec(), A_MAX.to_vec()).unwrap()
}

fn fixture(name: &str) -> Value {
    let path = format!("{}/../../tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn vecf(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn state<T: Trajectory>(traj: &T, t: f64) -> JointSample {
    let mut s = JointSample::new(traj.dof());
    traj.sample_into(t, &mut s).unwrap();
    s
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: length");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * (1.0 + y.abs()),
            "{what}[{k}]: {x} vs {y} (tol {tol})"
        );
    }
}

/// Asserts that a trajectory sampled at 1 kHz stays within the limits (1e-9 relative).
fn assert_within_limits<T: Trajectory>(traj: &T, lim: &JointLimits) -> LimitRatios {
    let samples = sample_fixed_rate(traj, 1000.0).unwrap();
    let r = max_limit_ratios(&samples, lim).unwrap();
    assert!(r.velocity <= 1.0 + 1e-9, "velocity ratio {}", r.velocity);
    assert!(
        r.acceleration <= 1.0 + 1e-9,
        "acceleration ratio {}",
        r.acceleration
    );
    assert!(r.jerk <= 1.0 + 1e-9, "jerk ratio {}", r.jerk);
    r
}

// ---------- cubic splines ----------
fn check_against_scipy(spline: &CubicSpline, reference: &Value, sample_times: &[f64]) {
    let mut s = JointSample::new(6);
    for (k, &t) in sample_times.iter().enumerate() {
        spline.sample_into(t, &mut s).unwrap();
        for (field, got) in [
            ("position", &s.position),
            ("velocity", &s.velocity),
            ("acceleration", &s.acceleration),
            ("jerk", &s.jerk),
        ] {
            let want = vecf(&reference[field][k]);
            assert_close(got, &want, 1e-12, &format!("{field} at t={t}"));
        }
    }
}

#[test]
fn natural_and_clamped_match_scipy() {
    let fx = fixture("trajectory_cubic.json");
    let times = vecf(&fx["times"]);
    let ts = vecf(&fx["sample_times"]);
    let natural = CubicSpline::natural(&times, &WAYPOINTS).unwrap();
    check_against_scipy(&natural, &fx["natural"], &ts);
    let v0 = vecf(&fx["clamped_start_velocity"]);
    let v1 = vecf(&fx["clamped_end_velocity"]);
    let clamped = CubicSpline::clamped(&times, &WAYPOINTS, &v0, &v1).unwrap();
    check_against_scipy(&clamped, &fx["clamped"], &ts);
    let rest = CubicSpline::clamped(&times, &WAYPOINTS, &[0.0; 6], &[0.0; 6]).unwrap();
    check_against_scipy(&rest, &fx["clamped_rest"], &ts);
}

/// C² continuity at every interior knot, both sides evaluated on their own polynomial.
fn assert_c2(spline: &CubicSpline) {
    let knots = spline.knots().to_vec();
    let mut l = JointSample::new(spline.dof());
    let mut r = JointSample::new(spline.dof());
    for (i, &t) in knots.iter().enumerate().take(knots.len() - 1).skip(1) {
        spline.sample_segment_into(i - 1, t, &mut l).unwrap();
        spline.sample_segment_into(i, t, &mut r).unwrap();
        assert_close(&l.position, &r.position, 1e-12, "C0");
        assert_close(&l.velocity, &r.velocity, 1e-12, "C1");
        assert_close(&l.acceleration, &r.acceleration, 1e-12, "C2");
    }
}

#[test]
fn boundary_conditions_and_continuity() {
    let times = [0.0, 1.0, 2.5, 3.2, 4.5];
    let natural = CubicSpline::natural(&times, &WAYPOINTS).unwrap();
    assert_c2(&natural);
    for (t, w) in times.iter().zip(&WAYPOINTS) {
        assert_close(&state(&natural, *t).position, w, 1e-12, "interpolation");
    }
    assert_close(
        &state(&natural, 0.0).acceleration,
        &[0.0; 6],
        1e-12,
        "natural a(0)",
    );
    assert_close(
        &state(&natural, 4.5).acceleration,
        &[0.0; 6],
        1e-12,
        "natural a(T)",
    );

    let v0 = [0.1, -0.2, 0.3, 0.0, -0.5, 0.4];
    let v1 = [-0.3, 0.2, 0.0, 0.1, 0.6, -0.2];
    let clamped = CubicSpline::clamped(&times, &WAYPOINTS, &v0, &v1).unwrap();
    assert_c2(&clamped);
    assert_close(&state(&clamped, 0.0).velocity, &v0, 1e-12, "clamped v(0)");
    assert_close(&state(&clamped, 4.5).velocity, &v1, 1e-12, "clamped v(T)");
}

#[test]
fn control_point_spline_meets_six_end_conditions() {
    let times = [0.0, 1.0, 2.5, 3.2, 4.5];
    let (v0, a0) = (
        [0.1, -0.2, 0.3, 0.0, -0.5, 0.4],
        [0.5, 0.0, -0.4, 0.2, 0.1, -0.3],
    );
    let (v1, a1) = (
        [-0.3, 0.2, 0.0, 0.1, 0.6, -0.2],
        [0.0, 0.3, 0.2, -0.6, 0.0, 0.4],
    );
    let bc = SplineBoundary::ControlPoints {
        start_velocity: v0.to_vec(),
        start_acceleration: a0.to_vec(),
        end_velocity: v1.to_vec(),
        end_acceleration: a1.to_vec(),
    };
    let s = CubicSpline::new(&times, &WAYPOINTS, &bc).unwrap();
    assert_eq!(s.knots().len(), 7);
    assert_c2(&s);
    let start = state(&s, 0.0);
    let end = state(&s, 4.5);
    assert_close(&start.position, &WAYPOINTS[0], 1e-12, "q(0)");
    assert_close(&start.velocity, &v0, 1e-12, "v(0)");
    assert_close(&start.acceleration, &a0, 1e-12, "a(0)");
    assert_close(&end.position, &WAYPOINTS[4], 1e-12, "q(T)");
    assert_close(&end.velocity, &v1, 1e-12, "v(T)");
    assert_close(&end.acceleration, &a1, 1e-12, "a(T)");
    for (t, w) in times.iter().zip(&WAYPOINTS) {
        assert_close(&state(&s, *t).position, w, 1e-12, "interpolation");
    }
    // Two waypoints only: both control points adjacent.
    let two = CubicSpline::new(&[0.0, 2.0], &[WAYPOINTS[0], WAYPOINTS[4]], &bc).unwrap();
    assert_c2(&two);
    assert_close(&state(&two, 2.0).acceleration, &a1, 1e-12, "a(T), n=2");
    assert_close(&state(&two, 0.0).velocity, &v0, 1e-12, "v(0), n=2");
}

// ---------- quintic / quartic ----------
#[test]
fn quintic_closed_forms() {
    // Rest to rest 0 → 1 in 1 s: q = 10t³ − 15t⁴ + 6t⁵ (the minimum-jerk polynomial).
    let q = Quintic::new(1.0, &[0.0], &[0.0], &[0.0], &[1.0], &[0.0], &[0.0]).unwrap();
    assert_close(
        &q.joints()[0].coefficients,
        &[0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
        1e-14,
        "coefficients",
    );
    let s = state(&q, 0.5);
    assert!((s.position[0] - 0.5).abs() < 1e-15);
    assert!((s.velocity[0] - 1.875).abs() < 1e-14); // 30t² − 60t³ + 30t⁴ at 0.5
                                                    // Constant velocity is reproduced exactly: q = t.
    let q = Quintic::new(2.0, &[0.0], &[1.0], &[0.0], &[2.0], &[1.0], &[0.0]).unwrap();
    assert_close(
        &q.joints()[0].coefficients,
        &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        1e-14,
        "linear",
    );
    // General end conditions hold.
    let q = Quintic::new(
        1.7,
        &[0.3, -1.0],
        &[0.5, 0.0],
        &[-2.0, 1.0],
        &[1.1, 2.0],
        &[-0.4, 0.2],
        &[0.7, -1.5],
    )
    .unwrap();
    let (a, b) = (state(&q, 0.0), state(&q, 1.7));
    assert_close(&a.position, &[0.3, -1.0], 1e-12, "q0");
    assert_close(&a.velocity, &[0.5, 0.0], 1e-12, "v0");
    assert_close(&a.acceleration, &[-2.0, 1.0], 1e-12, "a0");
    assert_close(&b.position, &[1.1, 2.0], 1e-12, "q1");
    assert_close(&b.velocity, &[-0.4, 0.2], 1e-12, "v1");
    assert_close(&b.acceleration, &[0.7, -1.5], 1e-12, "a1");
}

fn three_point(t1: f64, t2: f64, q: [f64; 3], v: [f64; 2], a: [f64; 2]) -> QuarticThreePoint {
    QuarticThreePoint::new(&ThreePointConditions {
        first_duration: t1,
        second_duration: t2,
        start_position: vec![q[0]],
        start_velocity: vec![v[0]],
        start_acceleration: vec![a[0]],
        middle_position: vec![q[1]],
        end_position: vec![q[2]],
        end_velocity: vec![v[1]],
        end_acceleration: vec![a[1]],
    })
    .unwrap()
}

#[test]
fn quartic_closed_forms() {
    // 0 → 1 → 0 at rest, T1 = T2 = 1: by symmetry the middle velocity is 0, so
    // p(τ) = 4τ³ − 3τ⁴ and r(τ) = p(1 − τ) = 1 − 6τ² + 8τ³ − 3τ⁴.
    let q = three_point(1.0, 1.0, [0.0, 1.0, 0.0], [0.0, 0.0], [0.0, 0.0]);
    assert_close(
        &q.first_segment()[0],
        &[0.0, 0.0, 0.0, 4.0, -3.0],
        1e-12,
        "first",
    );
    assert_close(
        &q.second_segment()[0],
        &[1.0, 0.0, -6.0, 8.0, -3.0],
        1e-12,
        "second",
    );
    // Data taken from one quartic Q(t) = 1 + 2t − t² + 0.5t³ − 0.25t⁴ on [0, 0.8 + 1.3] is
    // reproduced by both segments (the solution is unique).
    let qf = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t.powi(3) - 0.25 * t.powi(4);
    let vf = |t: f64| 2.0 - 2.0 * t + 1.5 * t * t - t.powi(3);
    let af = |t: f64| -2.0 + 3.0 * t - 3.0 * t * t;
    let (t1, t2) = (0.8, 1.3);
    let q = three_point(
        t1,
        t2,
        [qf(0.0), qf(t1), qf(t1 + t2)],
        [vf(0.0), vf(t1 + t2)],
        [af(0.0), af(t1 + t2)],
    );
    assert_close(
        &q.first_segment()[0],
        &[1.0, 2.0, -1.0, 0.5, -0.25],
        1e-12,
        "global quartic",
    );
    for k in 0..=20 {
        let t = (t1 + t2) * k as f64 / 20.0;
        let s = state(&q, t);
        assert!((s.position[0] - qf(t)).abs() < 1e-12, "t={t}");
        assert!((s.velocity[0] - vf(t)).abs() < 1e-11, "t={t}");
    }
}

// ---------- timing ----------
#[test]
fn uniform_scaling_respects_limits_and_is_tight() {
    let times = [0.0, 1.0, 2.5, 3.2, 4.5];
    let spline = CubicSpline::clamped(&times, &WAYPOINTS, &[0.0; 6], &[0.0; 6]).unwrap();
    let lim = limits().with_jerk(J_MAX.to_vec()).unwrap();
    let scaled = uniform_time_scaling(&spline, &lim).unwrap();
    let r = assert_within_limits(&scaled.spline, &lim);
    let tightest = r.velocity.max(r.acceleration).max(r.jerk);
    assert!(tightest > 0.999, "not tight: {r:?}");
    assert!((scaled.spline.duration() - 4.5 * scaled.factor).abs() < 1e-12);
}

#[test]
fn topp_matches_toppra_and_respects_limits() {
    let fx = fixture("trajectory_topp.json");
    let reference = fx["toppra_discrete_duration"].as_f64().unwrap();
    let path = geometric_path(&WAYPOINTS, KnotSpacing::ChordLength).unwrap();
    assert_close(
        path.knots(),
        &vecf(&fx["path_knots"]),
        1e-12,
        "chord-length knots",
    );
    let lim = limits();
    let topp = time_optimal(&path, &lim, &ToppOptions::with_grid_points(1000)).unwrap();
    let rel = (topp.duration() - reference).abs() / reference;
    println!(
        "TOPP duration {} (discrete {}, scale {}), toppra {reference}, rel diff {rel:.2e}",
        topp.duration(),
        topp.discrete_duration(),
        topp.time_scale()
    );
    assert!(rel < 0.01, "TOPP {} vs toppra {reference}", topp.duration());
    let r = assert_within_limits(&topp, &lim);
    assert!(
        r.velocity.max(r.acceleration) > 0.99,
        "not time-optimal: {r:?}"
    );
    // Rest at both ends, and the path's end points are reached.
    let (a, b) = (state(&topp, 0.0), state(&topp, topp.duration()));
    assert_close(&a.velocity, &[0.0; 6], 1e-12, "v(0)");
    assert_close(&b.velocity, &[0.0; 6], 1e-12, "v(T)");
    assert_close(&b.position, &WAYPOINTS[4], 1e-12, "q(T)");
    // Never longer than the uniform scaling of the same path spline.
    let uniform = uniform_time_scaling(&path, &lim).unwrap();
    assert!(
        topp.duration() <= uniform.spline.duration(),
        "{} > {}",
        topp.duration(),
        uniform.spline.duration()
    );
}

#[test]
fn topp_times_a_planner_path() {
    // A piecewise-linear path from a planner: TOPP along a spline through its vertices.
    let verts = [
        [0.0, 0.0, 0.0],
        [0.5, 0.2, -0.1],
        [0.9, 0.9, 0.3],
        [1.0, 1.5, 0.0],
    ];
    let path = geometric_path(&verts, KnotSpacing::ChordLength).unwrap();
    let lim = JointLimits::new(vec![1.0, 1.5, 2.0], vec![3.0, 3.0, 4.0]).unwrap();
    let topp = time_optimal(&path, &lim, &ToppOptions::with_grid_points(400)).unwrap();
    assert_within_limits(&topp, &lim);
    // Or exactly along the segments, stopping at each vertex.
    let lim = lim.with_jerk(vec![20.0, 20.0, 30.0]).unwrap();
    let stop = ScurveTrajectory::through_waypoints(&verts, &lim).unwrap();
    assert_within_limits(&stop, &lim);
    assert_close(
        &state(&stop, stop.duration()).position,
        &verts[3],
        1e-12,
        "end",
    );
}

#[test]
fn scurve_closed_form_and_synchronisation() {
    // D = 10, v = 2, a = 5, j = 50: vj ≥ a², Tj = a/j = 0.1, Ta = Tj + v/a = 0.5, Tv = D/v − Ta = 4.5.
    let p = ScurveProfile::new(10.0, 2.0, 5.0, 50.0);
    assert!((p.jerk_time - 0.1).abs() < 1e-15 && (p.acceleration_time - 0.5).abs() < 1e-15);
    assert!((p.cruise_time - 4.5).abs() < 1e-14 && (p.duration() - 5.5).abs() < 1e-14);
    assert!((p.eval(p.duration())[0] - 10.0).abs() < 1e-12);
    // Short move, D < 2a³/j² = 0.1: Tj = ∛(D/(2j)), Ta = 2Tj.
    let p = ScurveProfile::new(0.01, 2.0, 5.0, 50.0);
    let tj = (0.01f64 / 100.0).cbrt();
    assert!((p.jerk_time - tj).abs() < 1e-15 && (p.duration() - 4.0 * tj).abs() < 1e-14);
    assert!((p.eval(p.duration())[0] - 0.01).abs() < 1e-15);

    let lim = limits().with_jerk(J_MAX.to_vec()).unwrap();
    let traj = ScurveTrajectory::point_to_point(&WAYPOINTS[0], &WAYPOINTS[4], &lim).unwrap();
    let slowest = (0..6)
        .map(|k| {
            ScurveProfile::new(
                WAYPOINTS[4][k] - WAYPOINTS[0][k],
                V_MAX[k],
                A_MAX[k],
                J_MAX[k],
            )
            .duration()
        })
        .fold(0.0, f64::max);
    // One profile of the path parameter under the tightest scaled limits drives every joint.
    let scaled = |limit: &[f64], k: usize| limit[k] / (WAYPOINTS[4][k] - WAYPOINTS[0][k]).abs();
    let tightest = |limit: &[f64]| {
        (0..6)
            .filter(|&k| WAYPOINTS[4][k] != WAYPOINTS[0][k])
            .map(|k| scaled(limit, k))
            .fold(f64::INFINITY, f64::min)
    };
    let path = ScurveProfile::new(1.0, tightest(&V_MAX), tightest(&A_MAX), tightest(&J_MAX));
    assert!((traj.duration() - path.duration()).abs() < 1e-12);
    assert!(traj.duration() >= slowest - 1e-12);
    assert_within_limits(&traj, &lim);
    // Straight line: every joint has covered the same fraction of its displacement.
    for i in 1..50 {
        let q = state(&traj, traj.duration() * i as f64 / 50.0).position;
        let fractions: Vec<f64> = (0..6)
            .filter(|&k| WAYPOINTS[4][k] != WAYPOINTS[0][k])
            .map(|k| (q[k] - WAYPOINTS[0][k]) / (WAYPOINTS[4][k] - WAYPOINTS[0][k]))
            .collect();
        assert!(
            fractions.iter().all(|f| (f - fractions[0]).abs() < 1e-12),
            "off the segment: {fractions:?}"
        );
    }
    let end = state(&traj, traj.duration());
    assert_close(&end.position, &WAYPOINTS[4], 1e-12, "end position");
    assert_close(&end.velocity, &[0.0; 6], 1e-12, "end velocity");
    assert_close(&end.acceleration, &[0.0; 6], 1e-12, "end acceleration");
    // Synchronised: every joint is still moving just before the end.
    let near = state(&traj, traj.duration() * 0.99);
    assert!(near
        .velocity
        .iter()
        .zip(WAYPOINTS[4].iter().zip(&WAYPOINTS[0]))
        .all(|(v, (b, a))| (b - a) == 0.0 || v.abs() > 0.0));
}

// ---------- Cartesian ----------
/// A Cartesian "robot": joints = tool position; fails outside |x| ≤ 1.
fn xyz_ik(pose: &Isometry3<f64>, _prev: &[f64]) -> Option<Vec<f64>> {
    let p = pose.translation.vector;
    (p.x.abs() <= 1.0).then(|| vec![p.x, p.y, p.z])
}

#[test]
fn cartesian_line_and_arc() {
    let start = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.5), UnitQuaternion::identity());
    let end = Isometry3::from_parts(
        Translation3::new(0.6, 0.0, 0.5),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0),
    );
    let line = CartesianPath::Line(LinearSegment {
        base_t_start: start,
        base_t_end: end,
    });
    let mid = line.pose_at(0.5).unwrap();
    assert!((mid.translation.vector - Vector3::new(0.3, 0.0, 0.5)).norm() < 1e-15);
    assert!((mid.rotation.angle() - 0.5).abs() < 1e-12);
    let q = cartesian_to_joints(
        &line,
        &[0.0, 0.0, 0.5],
        &CartesianSampleOptions::new(31, 0.05),
        xyz_ik,
    )
    .unwrap();
    assert_eq!(q.len(), 31);
    assert_close(&q[30], &[0.6, 0.0, 0.5], 1e-15, "line end");

    // Quarter circle of radius 0.5 around (0, 0, 0.5) through (0.5 cos 45°, 0.5 sin 45°).
    let r = 0.5;
    let s = Isometry3::from_parts(Translation3::new(r, 0.0, 0.5), UnitQuaternion::identity());
    let e = Isometry3::from_parts(Translation3::new(0.0, r, 0.5), UnitQuaternion::identity());
    let via = Point3::new(
        r * std::f64::consts::FRAC_1_SQRT_2,
        r * std::f64::consts::FRAC_1_SQRT_2,
        0.5,
    );
    let arc = CartesianPath::Arc(CircularArc {
        base_t_start: s,
        via,
        base_t_end: e,
    });
    assert!((arc.length().unwrap() - r * std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    for k in 0..=10 {
        let p = arc.pose_at(k as f64 / 10.0).unwrap().translation.vector;
        assert!(((p - Vector3::new(0.0, 0.0, 0.5)).norm() - r).abs() < 1e-12);
        let angle = p.y.atan2(p.x);
        assert!((angle - std::f64::consts::FRAC_PI_2 * k as f64 / 10.0).abs() < 1e-12);
    }
    // Collinear arc points are rejected.
    let bad = CartesianPath::Arc(CircularArc {
        base_t_start: start,
        via: Point3::new(0.3, 0.0, 0.5),
        base_t_end: end,
    });
    assert!(matches!(
        bad.validate(),
        Err(TrajectoryError::DegenerateGeometry { .. })
    ));
}

#[test]
fn cartesian_fails_instead_of_jumping() {
    let start = Isometry3::translation(0.0, 0.0, 0.0);
    let end = Isometry3::translation(2.0, 0.0, 0.0);
    let line = CartesianPath::Line(LinearSegment {
        base_t_start: start,
        base_t_end: end,
    });
    // Unreachable beyond x = 1.
    let err = cartesian_to_joints(
        &line,
        &[0.0; 3],
        &CartesianSampleOptions::new(21, 0.5),
        xyz_ik,
    )
    .unwrap_err();
    assert!(
        matches!(err, TrajectoryError::IkFailed { index: 11, .. }),
        "{err}"
    );
    // A solver that switches branch (elbow flip) half-way.
    let flip = |pose: &Isometry3<f64>, _prev: &[f64]| {
        let x = pose.translation.vector.x;
        Some(vec![x, if x > 1.0 { -1.0 } else { 1.0 }, 0.0])
    };
    let err = cartesian_to_joints(
        &line,
        &[0.0, 1.0, 0.0],
        &CartesianSampleOptions::new(21, 0.5),
        flip,
    )
    .unwrap_err();
    assert!(
        matches!(err, TrajectoryError::JointJump { joint: 1, .. }),
        "{err}"
    );
}

// ---------- bad input ----------
#[test]
fn bad_input_gives_clear_errors() {
    let one = [[0.0, 1.0]];
    assert!(matches!(
        CubicSpline::natural(&[0.0], &one),
        Err(TrajectoryError::TooFewWaypoints { got: 1, min: 2 })
    ));
    let two = [[0.0, 1.0], [1.0, 2.0]];
    assert!(matches!(
        CubicSpline::natural(&[1.0, 1.0], &two),
        Err(TrajectoryError::NonIncreasingTimes { index: 1, .. })
    ));
    assert!(matches!(
        CubicSpline::natural(&[0.0, f64::NAN], &two),
        Err(TrajectoryError::NonFinite { .. })
    ));
    let nan = [[0.0, 1.0], [f64::NAN, 2.0]];
    assert!(matches!(
        CubicSpline::natural(&[0.0, 1.0], &nan),
        Err(TrajectoryError::NonFinite { .. })
    ));
    let ragged: [&[f64]; 2] = [&[0.0, 1.0], &[1.0]];
    assert!(matches!(
        CubicSpline::natural(&[0.0, 1.0], &ragged),
        Err(TrajectoryError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        JointLimits::new(vec![1.0, 0.0], vec![1.0, 1.0]),
        Err(TrajectoryError::InvalidLimit { joint: 1, .. })
    ));
    assert!(matches!(
        JointLimits::new(vec![1.0, 1.0], vec![-1.0, 1.0]),
        Err(TrajectoryError::InvalidLimit { joint: 0, .. })
    ));
    assert!(matches!(
        JointLimits::new(vec![1.0, f64::NAN], vec![1.0, 1.0]),
        Err(TrajectoryError::InvalidLimit { .. })
    ));
    assert!(matches!(
        Quintic::new(0.0, &[0.0], &[0.0], &[0.0], &[1.0], &[0.0], &[0.0]),
        Err(TrajectoryError::InvalidParameter { .. })
    ));
    let lim = JointLimits::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap();
    assert!(matches!(
        ScurveTrajectory::point_to_point(&[0.0, 0.0], &[1.0, 1.0], &lim),
        Err(TrajectoryError::MissingLimit { .. })
    ));
    assert!(matches!(
        geometric_path(&[[0.0, 0.0], [0.0, 0.0]], KnotSpacing::ChordLength),
        Err(TrajectoryError::DegenerateGeometry { .. })
    ));
    let spline = CubicSpline::natural(&[0.0, 1.0], &two).unwrap();
    let mut wrong = JointSample::new(3);
    assert!(matches!(
        spline.sample_into(0.5, &mut wrong),
        Err(TrajectoryError::DimensionMismatch { .. })
    ));
    let mut ok = JointSample::new(2);
    assert!(matches!(
        spline.sample_into(f64::NAN, &mut ok),
        Err(TrajectoryError::NonFinite { .. })
    ));
    assert!(sample_fixed_rate(&spline, 0.0).is_err());
    // Messages are readable.
    let msg = CubicSpline::natural(&[0.0], &one).unwrap_err().to_string();
    assert_eq!(msg, "need at least 2 waypoints, got 1");
}

// ---------- allocation-free sampling ----------
#[test]
fn sampling_allocates_nothing() {
    let times = [0.0, 1.0, 2.5, 3.2, 4.5];
    let spline = CubicSpline::natural(&times, &WAYPOINTS).unwrap();
    let lim = limits().with_jerk(J_MAX.to_vec()).unwrap();
    let topp = time_optimal(
        &geometric_path(&WAYPOINTS, KnotSpacing::ChordLength).unwrap(),
        &lim,
        &ToppOptions::default(),
    )
    .unwrap();
    let scurve = ScurveTrajectory::through_waypoints(&WAYPOINTS, &lim).unwrap();
    let quintic = Quintic::new(
        1.0,
        &WAYPOINTS[0],
        &[0.0; 6],
        &[0.0; 6],
        &WAYPOINTS[1],
        &[0.0; 6],
        &[0.0; 6],
    )
    .unwrap();
    let trajs: [&dyn Trajectory; 4] = [&spline, &topp, &scurve, &quintic];
    let mut s = JointSample::new(6);
    let before = allocations();
    for traj in trajs {
        for k in 0..1000 {
            traj.sample_into(traj.duration() * k as f64 / 999.0, &mut s)
                .unwrap();
        }
    }
    assert_eq!(allocations() - before, 0);
}

// ---------- seeded random sweep ----------
#[test]
fn random_sweep_limits_and_continuity() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(61);
    for case in 0..12 {
        let dof = rng.random_range(1..=6);
        let n = rng.random_range(2..=7);
        let wp: Vec<Vec<f64>> = (0..n)
            .map(|_| (0..dof).map(|_| rng.random_range(-2.0..2.0)).collect())
            .collect();
        let mut t = 0.0;
        let times: Vec<f64> = (0..n)
            .map(|i| {
                if i > 0 {
                    t += rng.random_range(0.2..1.5);
                }
                t
            })
            .collect();
        assert_c2(&CubicSpline::natural(&times, &wp).unwrap());
        let v: Vec<f64> = (0..dof).map(|_| rng.random_range(0.5..3.0)).collect();
        let a: Vec<f64> = (0..dof).map(|_| rng.random_range(1.0..10.0)).collect();
        let j: Vec<f64> = (0..dof).map(|_| rng.random_range(10.0..100.0)).collect();
        let lim = JointLimits::new(v, a).unwrap().with_jerk(j).unwrap();
        let path = geometric_path(&wp, KnotSpacing::ChordLength).unwrap();
        let topp = time_optimal(&path, &lim, &ToppOptions::with_grid_points(300)).unwrap();
        let samples = sample_fixed_rate(&topp, 1000.0).unwrap();
        let r = max_limit_ratios(&samples, &lim).unwrap();
        assert!(
            r.velocity <= 1.0 + 1e-9 && r.acceleration <= 1.0 + 1e-9,
            "case {case}: {r:?}"
        );
        let uniform = uniform_time_scaling(&path, &lim).unwrap();
        assert_within_limits(&uniform.spline, &lim);
        assert_within_limits(
            &ScurveTrajectory::through_waypoints(&wp, &lim).unwrap(),
            &lim,
        );
    }
}
