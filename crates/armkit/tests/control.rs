//! Units of the control module and its rejection of bad input.

use armkit::control::{
    pose_error, AdmittanceController, AdmittanceParams, CartesianToJoint, ControlError,
    ControlFrame, DlsStep, HybridController, HybridParams, HybridTarget, JointLimiter,
    SafetyLimits, SafetyMonitor, Selection, StopReason, WrenchConfig, WrenchProcessor,
};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets;
use armkit::spatial::{so3, Se3};
use armkit::Data;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

fn params() -> AdmittanceParams {
    AdmittanceParams::new([10.0; 6], [200.0; 6], [1000.0; 6])
}

#[test]
fn bad_admittance_parameters_are_rejected() {
    let mut p = params();
    p.mass[2] = 0.0;
    let e = AdmittanceController::new(p, 1e-3).unwrap_err();
    assert!(matches!(
        e,
        ControlError::InvalidParameter {
            name: "mass",
            axis: Some(2),
            ..
        }
    ));
    assert!(e.to_string().contains("mass[2]"), "{e}");
    let mut p = params();
    p.mass[0] = -1.0;
    assert!(AdmittanceController::new(p, 1e-3).is_err());
    let mut p = params();
    p.damping[4] = -0.1;
    assert!(matches!(
        AdmittanceController::new(p, 1e-3),
        Err(ControlError::InvalidParameter {
            name: "damping",
            axis: Some(4),
            ..
        })
    ));
    let mut p = params();
    p.stiffness[1] = f64::NAN;
    assert!(AdmittanceController::new(p, 1e-3).is_err());
    assert!(AdmittanceController::new(params(), 0.0).is_err());
    assert!(AdmittanceParams::with_damping_ratio([1.0; 6], [0.0; 6], [1.0; 6]).is_err());
}

#[test]
fn nan_wrench_is_an_error() {
    let mut c = AdmittanceController::new(params(), 1e-3).unwrap();
    c.reset(&Se3::identity()).unwrap();
    let mut w = Vector6::zeros();
    w[3] = f64::NAN;
    assert_eq!(c.step(&w), Err(ControlError::NotFinite { what: "wrench" }));
    let mut p = WrenchProcessor::new(WrenchConfig::default(), 1e-3).unwrap();
    assert!(matches!(
        p.process(&w, &Matrix3::identity()),
        Err(ControlError::NotFinite { .. })
    ));
}

#[test]
fn zoh_discretisation_matches_the_closed_form() {
    // Critically damped, M = 10, K = 1000: x(t) = F/K·(1 − e^{−ωt}(1 + ωt)).
    let mut c = AdmittanceController::new(params(), 1e-3).unwrap();
    c.reset(&Se3::identity()).unwrap();
    let f = Vector6::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..300 {
        c.step(&f).unwrap();
    }
    let t: f64 = 0.3;
    let w: f64 = 10.0;
    let exact = 0.01 * (1.0 - (-w * t).exp() * (1.0 + w * t));
    assert!((c.displacement()[0] - exact).abs() < 1e-12);
    assert!((c.world_t_goal().translation.x - exact).abs() < 1e-12);
}

#[test]
fn stays_stable_over_the_whole_parameter_range() {
    for &(m, d, k) in &[
        (0.01, 0.0, 1e6),
        (0.01, 1e4, 1e6),
        (100.0, 1e-3, 0.0),
        (1e-3, 1e3, 1e5),
    ] {
        for period in [1e-3, 2e-3] {
            let p = AdmittanceParams::new([m; 6], [d; 6], [k; 6]);
            let mut c = AdmittanceController::new(p, period).unwrap();
            c.reset(&Se3::identity()).unwrap();
            let f = Vector6::repeat(1.0);
            for _ in 0..5000 {
                c.step(&f).unwrap();
            }
            let x = c.displacement()[0];
            assert!(x.is_finite());
            if k > 0.0 && d > 0.0 {
                assert!(
                    (x - 1.0 / k).abs() < 1e-6 * (1.0 + 1.0 / k),
                    "m {m} d {d} k {k}: {x}"
                );
            }
        }
    }
}

#[test]
fn velocity_limit_and_workspace_clamp() {
    let mut p = AdmittanceParams::new([1.0; 6], [1.0; 6], [0.0; 6]);
    p.max_linear_velocity = 0.1;
    p.workspace = Some((Vector3::repeat(-0.05), Vector3::repeat(0.05)));
    let mut c = AdmittanceController::new(p, 1e-3).unwrap();
    c.reset(&Se3::identity()).unwrap();
    let f = Vector6::new(100.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..2000 {
        c.step(&f).unwrap();
        assert!(c.velocity().fixed_rows::<3>(0).norm() <= 0.1 + 1e-12);
    }
    assert!((c.world_t_goal().translation.x - 0.05).abs() < 1e-12);
}

#[test]
fn tool_frame_rotation_uses_rotation_vectors() {
    let mut p = AdmittanceParams::new([1.0; 6], [10.0; 6], [10.0; 6]);
    p.frame = ControlFrame::Tool;
    let mut c = AdmittanceController::new(p, 1e-3).unwrap();
    let start = Se3::rot_x(0.5);
    c.reset(&start).unwrap();
    let w = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    for _ in 0..20000 {
        c.step(&w).unwrap();
    }
    // Steady state: 0.1 rad about the tool's own z axis.
    let rel = start.rotation.transpose() * c.world_t_goal().rotation;
    let r = so3::log(&rel);
    assert!((r - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-6, "{r}");
}

#[test]
fn selection_must_be_a_0_1_diagonal() {
    assert!(Selection::from_diagonal([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).is_ok());
    assert_eq!(
        Selection::from_diagonal([0.0, 0.0, 0.5, 0.0, 0.0, 0.0]),
        Err(ControlError::InvalidSelection {
            row: 2,
            col: 2,
            value: 0.5
        })
    );
    let mut s = Matrix6::zeros();
    s[(2, 2)] = 1.0;
    assert!(Selection::from_matrix(&s).unwrap().is_force(2));
    s[(0, 1)] = 0.1;
    assert_eq!(
        Selection::from_matrix(&s),
        Err(ControlError::InvalidSelection {
            row: 0,
            col: 1,
            value: 0.1
        })
    );
    s[(0, 1)] = f64::NAN;
    assert!(Selection::from_matrix(&s).is_err());
}

#[test]
fn hybrid_approaches_then_presses_with_pi() {
    let s = Selection::new([false, false, true, false, false, false]);
    let mut p = HybridParams::new(s);
    p.force_integral_gain[2] = 1e-4;
    let mut c = HybridController::new(p, 1e-3).unwrap();
    c.reset(&Se3::identity(), &Se3::identity()).unwrap();
    let target = HybridTarget {
        task_t_reference: Se3::from_translation(0.01, 0.0, 0.0),
        wrench: Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0),
        wrench_rate: Vector6::zeros(),
    };
    // Plane at z = −2 mm, stiffness 1e4 N/m, ideal position tracking.
    let mut z: f64 = 0.0;
    let mut reached = false;
    for _ in 0..30000 {
        let f = (1e4 * (-0.002 - z)).max(0.0);
        let goal = *c
            .step(&target, &Vector6::new(0.0, 0.0, f, 0.0, 0.0, 0.0))
            .unwrap();
        assert_eq!(goal.translation.x, 0.01);
        z = goal.translation.z;
        reached |= c.state() == armkit::control::ContactState::Contact;
    }
    assert!(reached);
    assert!((1e4 * (-0.002 - z) - 10.0).abs() < 1e-3, "z {z}");
    let mut bad = target;
    bad.wrench[0] = f64::NAN;
    assert!(c.step(&bad, &Vector6::zeros()).is_err());
    let mut p = HybridParams::new(s);
    p.loss_force = 5.0;
    assert!(HybridController::new(p, 1e-3).is_err());
}

#[test]
fn wrench_processing_removes_bias_and_tool_weight() {
    let config = WrenchConfig {
        tool_mass: 1.0,
        tool_com: Vector3::new(0.0, 0.0, 0.1),
        cutoff_frequency: f64::INFINITY,
        force_deadband: 0.5,
        ..WrenchConfig::default()
    };
    let mut p = WrenchProcessor::new(config, 1e-3).unwrap();
    let bias = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
    let r0 = Matrix3::identity();
    p.zero_bias(&(bias + p.tool_gravity(&r0)), &r0).unwrap();
    // Rotate the sensor: the tool's weight moves, the processor follows.
    let r1 = so3::exp(&Vector3::new(0.7, -0.2, 0.4));
    let ext = Vector6::new(0.0, 5.0, 0.0, 0.0, 0.0, 0.0);
    let out = p.process(&(bias + p.tool_gravity(&r1) + ext), &r1).unwrap();
    assert!((out - ext).norm() < 1e-12, "{out}");
    // Below the deadband the force reads zero.
    let small = Vector6::new(0.3, 0.0, 0.0, 0.0, 0.0, 0.0);
    let out = p
        .process(&(bias + p.tool_gravity(&r1) + small), &r1)
        .unwrap();
    assert_eq!(out.fixed_rows::<3>(0).norm(), 0.0);
    // Moving the wrench to a tool point 0.2 m along the sensor's z adds the moment.
    let sensor = Se3::identity();
    let tool = Se3::from_translation(0.0, 0.0, 0.2);
    let w = WrenchProcessor::to_control_frame(&ext, &sensor, &tool, ControlFrame::Base);
    assert!(
        (w - Vector6::new(0.0, 5.0, 0.0, 1.0, 0.0, 0.0)).norm() < 1e-12,
        "{w}"
    );
    assert!(WrenchProcessor::new(
        WrenchConfig {
            cutoff_frequency: 0.0,
            ..config
        },
        1e-3
    )
    .is_err());
}

#[test]
fn safety_monitor_latches_force_torque_and_watchdog_stops() {
    let limits = SafetyLimits {
        max_force: 50.0,
        max_torque: 5.0,
        max_missed_cycles: 2,
    };
    let mut m = SafetyMonitor::new(limits).unwrap();
    assert_eq!(m.check(&Vector6::repeat(1.0), 0), None);
    let spike = Vector6::new(60.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        m.check(&spike, 0),
        Some(StopReason::ForceLimit { .. })
    ));
    assert!(m.check(&Vector6::zeros(), 0).is_some(), "latched");
    m.reset();
    assert!(matches!(
        m.check(&Vector6::new(0.0, 0.0, 0.0, 6.0, 0.0, 0.0), 0),
        Some(StopReason::TorqueLimit { .. })
    ));
    m.reset();
    assert_eq!(m.check(&Vector6::zeros(), 10), None);
    assert_eq!(m.check(&Vector6::zeros(), 12), None);
    assert_eq!(m.check(&Vector6::zeros(), 12), None);
    assert_eq!(
        m.check(&Vector6::zeros(), 15),
        Some(StopReason::Watchdog {
            missed: 3,
            limit: 2
        })
    );
    assert!(SafetyMonitor::new(SafetyLimits {
        max_force: -1.0,
        ..limits
    })
    .is_err());
}

#[test]
fn joint_limiter_and_dls_step() {
    let model = presets::preset("ur5e").unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, -1.4, 1.5, -1.6, -1.5, 0.2];
    let limiter = JointLimiter::new(&model, 0.5).unwrap();
    let mut cmd = q;
    cmd[0] += 1.0;
    cmd[1] += 0.1;
    assert!(limiter.clamp(&q, &mut cmd, 1e-3).unwrap());
    let max = limiter.max_velocity()[0] * 1e-3;
    assert!(((cmd[0] - q[0]) - max).abs() < 1e-12);
    assert!(
        ((cmd[1] - q[1]) - 0.1 * max).abs() < 1e-12,
        "direction kept"
    );
    let mut nan = q;
    nan[3] = f64::NAN;
    assert!(limiter.clamp(&q, &mut nan, 1e-3).is_err());

    let tool = model.frame_id("tool").unwrap();
    let mut dls = DlsStep::new(&model, tool, 1e-3, 1).unwrap();
    forward_kinematics(&model, &mut data, &q).unwrap();
    let start = frame_placement(&model, &data, tool);
    let mut goal = start;
    goal.translation += Vector3::new(1e-3, -5e-4, 2e-4);
    goal.rotation = so3::exp(&Vector3::new(1e-3, 0.0, -1e-3)) * goal.rotation;
    let mut out = [0.0; 6];
    dls.solve(&model, &mut data, &goal, &q, &mut out).unwrap();
    forward_kinematics(&model, &mut data, &out).unwrap();
    let e = pose_error(&goal, &frame_placement(&model, &data, tool));
    assert!(e.norm() < 1e-5, "{e}");
    assert!(DlsStep::new(&model, 99, 1e-3, 1).is_err());
    assert!(DlsStep::new(&model, tool, -1.0, 1).is_err());
}
