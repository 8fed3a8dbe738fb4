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
