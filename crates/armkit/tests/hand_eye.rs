//! Hand-eye calibration against known X (noise-free) and against OpenCV's
//! cv2.calibrateHandEye on identical noisy data (fixtures from tools/refgen/hand_eye_opencv.py).

use armkit::calibration::{
    calibrate_hand_eye, pose_from_matrix, CalibrationError, HandEyeOptions, Method, PoseList, Setup,
};
use nalgebra::{Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let v = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    UnitQuaternion::from_scaled_axis(v * 2.5)
}

/// A noise-free scene: (X, gripper2base, target2cam) for the given setup.
fn scene(
    rng: &mut ChaCha8Rng,
    n: usize,
    setup: Setup,
) -> (Isometry3<f64>, Vec<Isometry3<f64>>, Vec<Isometry3<f64>>) {
    let x = Isometry3::from_parts(
        Translation3::new(
            rng.random_range(-0.1..0.1),
            rng.random_range(-0.1..0.1),
            rng.random_range(-0.1..0.1),
        ),
        random_rotation(rng),
    );
    let y = Isometry3::from_parts(Translation3::new(0.6, 0.1, -0.05), random_rotation(rng));
    let mut grippers = vec![];
    let mut cams = vec![];
    for _ in 0..n {
        let g = Isometry3::from_parts(
            Translation3::new(
                rng.random_range(0.2..0.6),
                rng.random_range(-0.3..0.3),
                rng.random_range(0.2..0.6),
            ),
            UnitQuaternion::from_scaled_axis(Vector3::new(
                rng.random_range(-0.8..0.8),
                rng.random_range(-0.8..0.8),
                rng.random_range(-1.5..1.5),
            )),
        );
        // eye-in-hand: G X C = Y (Y = target2base); eye-to-hand: G⁻¹ X C = Y (Y = target2gripper)
        let c = match setup {
            Setup::EyeInHand => (g * x).inverse() * y,
            _ => (g.inverse() * x).inverse() * y,
        };
        grippers.push(g);
        cams.push(c);
    }
    (x, grippers, cams)
}

fn errors(est: &Isometry3<f64>, truth: &Isometry3<f64>) -> (f64, f64) {
    let rot = (est.rotation * truth.rotation.inverse())
        .angle()
        .to_degrees();
    let trans = (est.translation.vector - truth.translation.vector).norm() * 1e3;
    (rot, trans)
}

fn options(method: Method, setup: Setup, robust: bool) -> HandEyeOptions {
    HandEyeOptions {
        method,
        setup,
        robust,
        ..HandEyeOptions::default()
    }
}

#[test]
fn noise_free_every_method_recovers_x() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        for n in [3, 5, 12] {
            for _ in 0..5 {
                let (x, g, c) = scene(&mut rng, n, setup);
                for method in Method::ALL {
                    for robust in [false, true] {
                        if robust && n < 5 {
                            continue;
                        }
                        let cal =
                            calibrate_hand_eye(&g, &c, &options(method, setup, robust)).unwrap();
                        let dr = (cal.x.rotation * x.rotation.inverse()).angle();
                        let dt = (cal.x.translation.vector - x.translation.vector).norm();
                        assert!(
                            dr < 1e-9 && dt < 1e-9,
                            "{method} {setup:?} robust={robust} n={n}: {dr:e} rad {dt:e} m"
                        );
                        assert!(
                            cal.rejected.is_empty(),
                            "{method} robust rejected {:?}",
                            cal.rejected
                        );
                    }
                }
            }
        }
    }
}

fn pose_from_wire(v: &Value) -> Isometry3<f64> {
    let f: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Isometry3::from_parts(
        Translation3::new(f[3], f[4], f[5]),
        UnitQuaternion::from_scaled_axis(Vector3::new(f[0], f[1], f[2])),
    )
}

fn poses(v: &Value) -> Vec<Isometry3<f64>> {
    v.as_array().unwrap().iter().map(pose_from_wire).collect()
}

fn fixture(name: &str) -> Value {
    let path = format!(
        "{}/../../tests/fixtures/hand_eye_{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const SETTINGS: [&str; 4] = ["n10_low", "n10_high", "n20_low", "n20_high"];

/// Mean (rotation [deg], translation [mm]) error of `method` over the fixture's cases.
fn mean_errors(doc: &Value, method: Method) -> (f64, f64) {
    let cases = doc["cases"].as_array().unwrap();
    let (mut sr, mut st) = (0.0, 0.0);
    for case in cases {
        let cal = calibrate_hand_eye(
            &poses(&case["gripper2base"]),
            &poses(&case["target2cam"]),
            &options(method, Setup::EyeInHand, false),
        )
        .unwrap();
        let (er, et) = errors(&cal.x, &pose_from_wire(&case["x_true"]));
        sr += er;
        st += et;
    }
    (sr / cases.len() as f64, st / cases.len() as f64)
}

#[test]
fn default_method_beats_best_opencv_method() {
    for name in SETTINGS {
        let doc = fixture(name);
        assert!(doc["cases"].as_array().unwrap().len() >= 50);
        let means = doc["opencv_mean"].as_object().unwrap();
        let best_rot = means
            .values()
            .map(|m| m["rot_err_deg"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let best_trans = means
            .values()
            .map(|m| m["trans_err_mm"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let (rot, trans) = mean_errors(&doc, Method::default());
        println!("{name}: refine {rot:.4} deg {trans:.3} mm; best OpenCV {best_rot:.4} deg {best_trans:.3} mm");
        for m in [Method::Seed, Method::Tsai, Method::Park, Method::Daniilidis] {
            let (r, t) = mean_errors(&doc, m);
            println!("  {m}: {r:.4} deg {t:.3} mm");
        }
        assert!(
            rot <= best_rot && trans <= best_trans,
            "{name}: {rot} deg {trans} mm vs OpenCV {best_rot} deg {best_trans} mm"
        );
    }
}

/// Replaces 20 % of the pose pairs by wrong poses: a camera pose off by a gross rotation and
/// shift (a bad detection) or a robot pose from another time. Returns the bad indices.
fn corrupt(rng: &mut ChaCha8Rng, g: &mut [Isometry3<f64>], c: &mut [Isometry3<f64>]) -> Vec<usize> {
    let n = g.len();
    let mut bad: Vec<usize> = vec![];
    while bad.len() < n / 5 {
        let i = rng.random_range(0..n);
        if !bad.contains(&i) {
            bad.push(i);
        }
    }
    for (k, &i) in bad.iter().enumerate() {
        if k % 2 == 0 {
            let axis = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let shift = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            c[i] = Isometry3::from_parts(
                Translation3::from(shift * rng.random_range(0.03..0.1)),
                UnitQuaternion::from_scaled_axis(axis * rng.random_range(5f64..20.0).to_radians()),
            ) * c[i];
        } else {
            // a robot pose from another time, at least 10 degrees away from the right one
            let j = loop {
                let j = (i + 1 + rng.random_range(0..n - 1)) % n;
                if (g[j].rotation * g[i].rotation.inverse()).angle() > 10f64.to_radians() {
                    break j;
                }
            };
            g[i] = g[j];
        }
    }
    bad.sort_unstable();
    bad
}

#[test]
fn robust_mode_rejects_wrong_poses() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for name in ["n20_low", "n20_high"] {
        let doc = fixture(name);
        let cases = doc["cases"].as_array().unwrap();
        let (mut clean, mut robust) = ([0.0; 2], [0.0; 2]);
        let mut missed = 0;
        let mut false_rejections = 0;
        for case in cases {
            let xt = pose_from_wire(&case["x_true"]);
            let (mut g, mut c) = (poses(&case["gripper2base"]), poses(&case["target2cam"]));
            let cal = calibrate_hand_eye(&g, &c, &options(Method::Refine, Setup::EyeInHand, false))
                .unwrap();
            let (r, t) = errors(&cal.x, &xt);
            clean[0] += r;
            clean[1] += t;
            let bad = corrupt(&mut rng, &mut g, &mut c);
            let cal = calibrate_hand_eye(&g, &c, &options(Method::Refine, Setup::EyeInHand, true))
                .unwrap();
            let (r, t) = errors(&cal.x, &xt);
            robust[0] += r;
            robust[1] += t;
            missed += bad.iter().filter(|i| !cal.rejected.contains(i)).count();
            false_rejections += cal.rejected.iter().filter(|i| !bad.contains(i)).count();
        }
        let n = cases.len() as f64;
        let (clean, robust) = ([clean[0] / n, clean[1] / n], [robust[0] / n, robust[1] / n]);
        println!("{name}: clean {:.4} deg {:.3} mm, robust with 20 % wrong poses {:.4} deg {:.3} mm, missed {missed}, false rejections {false_rejections}", clean[0], clean[1], robust[0], robust[1]);
        assert!(robust[0] <= 1.5 * clean[0] && robust[1] <= 1.5 * clean[1]);
        assert_eq!(missed, 0, "every wrong pose must be named");
        assert!(
            false_rejections <= cases.len() / 5,
            "{false_rejections} good poses rejected"
        );
    }
}

#[test]
fn robust_mode_with_closed_forms_and_eye_to_hand() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (x, mut g, mut c) = scene(&mut rng, 15, setup);
        let bad = corrupt(&mut rng, &mut g, &mut c);
        for method in Method::ALL {
            let cal = calibrate_hand_eye(&g, &c, &options(method, setup, true)).unwrap();
            assert_eq!(cal.rejected, bad, "{method} {setup:?}");
            let (r, t) = errors(&cal.x, &x);
            assert!(r < 1e-7 && t < 1e-7, "{method} {setup:?}: {r} deg {t} mm");
        }
    }
}

#[test]
fn report_has_residuals_and_uncertainty() {
    let doc = fixture("n20_low");
    let case = &doc["cases"][0];
    let cal = calibrate_hand_eye(
        &poses(&case["gripper2base"]),
        &poses(&case["target2cam"]),
        &HandEyeOptions::default(),
    )
    .unwrap();
    let rep = &cal.report;
    assert_eq!(rep.residuals.len(), 20);
    // 0.1 deg / 1 mm per axis on both pose lists: residuals of that order.
    assert!(
        rep.rot_rms_deg > 0.05 && rep.rot_rms_deg < 0.5,
        "{}",
        rep.rot_rms_deg
    );
    assert!(
        rep.trans_rms_mm > 0.5 && rep.trans_rms_mm < 10.0,
        "{}",
        rep.trans_rms_mm
    );
    let (er, et) = errors(&cal.x, &pose_from_wire(&case["x_true"]));
    let sr = rep.x_rot_std_deg.unwrap();
    let st = rep.x_trans_std_mm.unwrap();
    let sr = (sr.iter().map(|s| s * s).sum::<f64>()).sqrt();
    let st = (st.iter().map(|s| s * s).sum::<f64>()).sqrt();
    assert!(
        sr > 0.2 * er && sr < 20.0 * er.max(0.01),
        "rot std {sr} vs error {er}"
    );
    assert!(
        st > 0.2 * et && st < 20.0 * et.max(0.1),
        "trans std {st} vs error {et}"
    );
    let noise = rep.noise.unwrap();
    assert!(
        (noise.robot_rot_std.to_degrees() - 0.1).abs() < 0.05,
        "{noise:?}"
    );
    assert!((noise.robot_trans_std * 1e3 - 1.0).abs() < 0.5, "{noise:?}");
}

#[test]
fn bad_input_gives_clear_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (_, g, c) = scene(&mut rng, 6, Setup::EyeInHand);
    let opts = HandEyeOptions::default();
    // mismatched lengths
    let e = calibrate_hand_eye(&g, &c[..5], &opts).unwrap_err();
    assert_eq!(
        e,
        CalibrationError::LengthMismatch {
            gripper: 6,
            camera: 5
        }
    );
    assert!(e.to_string().contains("6") && e.to_string().contains("5"));
    // too few poses
    let e = calibrate_hand_eye(&g[..2], &c[..2], &opts).unwrap_err();
    assert_eq!(e, CalibrationError::TooFewPoses { got: 2, min: 3 });
    // NaN
    let mut gn = g.clone();
    gn[4].translation.vector.y = f64::NAN;
    let e = calibrate_hand_eye(&gn, &c, &opts).unwrap_err();
    assert_eq!(
        e,
        CalibrationError::NonFinite {
            list: PoseList::GripperToBase,
            index: 4
        }
    );
    // non-rigid matrices
    let mut m = Matrix4::identity();
    m[(0, 0)] = 1.2;
    assert!(matches!(
        pose_from_matrix(&m, PoseList::TargetToCamera, 2),
        Err(CalibrationError::NotRigid { index: 2, .. })
    ));
    let mut m = Matrix4::identity();
    m[(2, 2)] = -1.0;
    let e = pose_from_matrix(&m, PoseList::TargetToCamera, 0).unwrap_err();
    assert!(matches!(e, CalibrationError::NotRigid { determinant, .. } if determinant < 0.0));
    let mut m = Matrix4::identity();
    m[(3, 0)] = 0.5;
    assert!(pose_from_matrix(&m, PoseList::GripperToBase, 0).is_err());
    m[(3, 0)] = f64::NAN;
    assert!(matches!(
        pose_from_matrix(&m, PoseList::GripperToBase, 0),
        Err(CalibrationError::NonFinite { .. })
    ));
    // a valid matrix round-trips
    let p = pose_from_matrix(&g[1].to_homogeneous(), PoseList::GripperToBase, 1).unwrap();
    assert!((p.to_homogeneous() - g[1].to_homogeneous()).amax() < 1e-14);
}

/// Scene whose robot rotations all share one axis (or barely rotate).
fn degenerate_scene(axis_spread: f64, angle: f64) -> (Vec<Isometry3<f64>>, Vec<Isometry3<f64>>) {
    let x = Isometry3::new(Vector3::new(0.05, 0.0, 0.1), Vector3::new(0.3, 0.2, 0.1));
    let y = Isometry3::new(Vector3::new(0.6, 0.0, 0.0), Vector3::zeros());
    let mut g = vec![];
    let mut c = vec![];
    for k in 0..6 {
        let kf = k as f64;
        let axis = Vector3::new(
            axis_spread * (kf * 1.3).sin(),
            axis_spread * (kf * 2.1).cos(),
            1.0,
        )
        .normalize();
        let gi = Isometry3::new(
            Vector3::new(0.3 + 0.05 * kf, 0.1 * (kf * 0.7).sin(), 0.4),
            axis * angle * kf,
        );
        c.push((gi * x).inverse() * y);
        g.push(gi);
    }
    (g, c)
}

#[test]
fn degenerate_motion_says_what_to_add() {
    let opts = HandEyeOptions::default();
    let (g, c) = degenerate_scene(0.0, 0.3);
    let e = calibrate_hand_eye(&g, &c, &opts).unwrap_err();
    let CalibrationError::ParallelRotationAxes { axis, .. } = e else {
        panic!("{e}")
    };
    assert!(axis[2].abs() > 0.999, "{axis:?}");
    assert!(e.to_string().contains("perpendicular"), "{e}");
    let (g, c) = degenerate_scene(1e-3, 0.3);
    assert!(matches!(
        calibrate_hand_eye(&g, &c, &opts),
        Err(CalibrationError::ParallelRotationAxes { .. })
    ));
    let (g, c) = degenerate_scene(0.8, 0.001);
    let e = calibrate_hand_eye(&g, &c, &opts).unwrap_err();
    assert!(
        matches!(e, CalibrationError::RotationsTooSmall { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("tens of degrees"), "{e}");
    // well-conditioned version of the same scene works
    let (g, c) = degenerate_scene(0.8, 0.3);
    assert!(calibrate_hand_eye(&g, &c, &opts).is_ok());
}
