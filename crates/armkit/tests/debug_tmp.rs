use armkit::calibration::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
fn pw(v: &Value) -> Isometry3<f64> {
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
fn ps(v: &Value) -> Vec<Isometry3<f64>> {
    v.as_array().unwrap().iter().map(pw).collect()
}
#[test]
fn dbg() {
    for name in ["n10_low", "n10_high", "n20_high"] {
        let path = format!(
            "{}/../../tests/fixtures/hand_eye_{name}.json",
            env!("CARGO_MANIFEST_DIR")
        );
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let sr = doc["rot_noise_deg"].as_f64().unwrap().to_radians();
        let st = doc["trans_noise_mm"].as_f64().unwrap() * 1e-3;
        let truth = NoiseModel {
            robot_rot_std: sr,
            robot_trans_std: st,
            camera_rot_std: sr,
            camera_trans_std: st,
        };
        let mut acc = [[0.0; 2]; 4];
        let mut tsai_dev = 0.0f64;
        for case in doc["cases"].as_array().unwrap() {
            let g = ps(&case["gripper2base"]);
            let c = ps(&case["target2cam"]);
            let xt = pw(&case["x_true"]);
            let m = all_pair_motions(&g, &c);
            let x0 = park(&m).unwrap();
            let cv_tsai = pw(&case["opencv"]["tsai"]["x"]);
            let ts = tsai(&m).unwrap();
            tsai_dev = tsai_dev.max((ts.rotation * cv_tsai.rotation.inverse()).angle());
            let variants = [
                refine(&g, &c, Setup::EyeInHand, &x0, None, None).unwrap().x,
                refine(&g, &c, Setup::EyeInHand, &x0, None, Some(&truth))
                    .unwrap()
                    .x,
                refine(
                    &g,
                    &c,
                    Setup::EyeInHand,
                    &x0,
                    None,
                    Some(&NoiseModel {
                        robot_rot_std: 1e-9,
                        camera_rot_std: sr * 1.414,
                        ..truth
                    }),
                )
                .unwrap()
                .x,
                x0,
            ];
            for (k, x) in variants.iter().enumerate() {
                acc[k][0] += (x.rotation * xt.rotation.inverse()).angle().to_degrees() / 50.0;
                acc[k][1] += (x.translation.vector - xt.translation.vector).norm() * 1e3 / 50.0;
            }
        }
        println!("{name}: est/true/nolever/park {acc:?} tsai max dev vs opencv {tsai_dev:e}");
    }
}
