//! `armkit calibrate hand-eye` end to end on an OpenCV fixture case (JSON and CSV input).

use std::process::Command;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde_json::{json, Value};

fn pose(v: &Value) -> Isometry3<f64> {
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

fn case() -> (Vec<Isometry3<f64>>, Vec<Isometry3<f64>>, Isometry3<f64>) {
    let path = format!(
        "{}/../../tests/fixtures/hand_eye_n20_low.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let c = &doc["cases"][3];
    let list = |k: &str| {
        c[k].as_array()
            .unwrap()
            .iter()
            .map(pose)
            .collect::<Vec<_>>()
    };
    (list("gripper2base"), list("target2cam"), pose(&c["x_true"]))
}

fn rows(p: &Isometry3<f64>) -> Value {
    let m = p.to_homogeneous();
    json!((0..4)
        .map(|r| (0..4).map(|c| m[(r, c)]).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_armkit"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn check(out: &str, key: &str, truth: &Isometry3<f64>) -> Value {
    let v: Value = serde_json::from_str(out).unwrap();
    let p: Vec<f64> = v["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let q: Vec<f64> = v["quaternion_wxyz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    assert!((rot * truth.rotation.inverse()).angle().to_degrees() < 0.5);
    assert!((Vector3::new(p[0], p[1], p[2]) - truth.translation.vector).norm() < 5e-3);
    assert_eq!(v[key].as_array().unwrap().len(), 4);
    assert!(v["residual_rot_deg_rms"].as_f64().unwrap() > 0.0);
    assert!(v["residual_trans_mm_rms"].as_f64().unwrap() > 0.0);
    assert!(v["rejected"].is_array());
    v
}

#[test]
fn json_and_csv_inputs() {
    let (g, c, x) = case();
    let dir = std::env::temp_dir().join(format!("armkit-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json_path = dir.join("poses.json");
    let doc = json!({"gripper2base": g.iter().map(rows).collect::<Vec<_>>(), "target2cam": c.iter().map(rows).collect::<Vec<_>>()});
    std::fs::write(&json_path, doc.to_string()).unwrap();
    for method in ["seed", "tsai", "park", "daniilidis", "refine"] {
        let (ok, out, err) = run(&[
            "calibrate",
            "hand-eye",
            "--input",
            json_path.to_str().unwrap(),
            "--method",
            method,
        ]);
        assert!(ok, "{err}");
        assert_eq!(check(&out, "cam2gripper", &x)["method"], method);
    }
    let (ok, out, err) = run(&[
        "calibrate",
        "hand-eye",
        "--input",
        json_path.to_str().unwrap(),
        "--robust",
    ]);
    assert!(ok, "{err}");
    check(&out, "cam2gripper", &x);

    let csv_path = dir.join("poses.csv");
    let mut csv = String::from("gx,gy,gz,gqw,gqx,gqy,gqz,cx,cy,cz,cqw,cqx,cqy,cqz\n");
    for (gi, ci) in g.iter().zip(&c) {
        let f = |p: &Isometry3<f64>| {
            let (t, q) = (p.translation.vector, p.rotation);
            format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, q.w, q.i, q.j, q.k)
        };
        csv.push_str(&format!("{},{}\n", f(gi), f(ci)));
    }
    std::fs::write(&csv_path, csv).unwrap();
    let (ok, out, err) = run(&[
        "calibrate",
        "hand-eye",
        "--input",
        csv_path.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    check(&out, "cam2gripper", &x);

    // eye-to-hand: base2gripper in place of gripper2base turns the same data into an
    // eye-to-hand problem with the same X
    let inv: Vec<_> = g.iter().map(|p| rows(&p.inverse())).collect();
    std::fs::write(
        &json_path,
        json!({"gripper2base": inv, "target2cam": c.iter().map(rows).collect::<Vec<_>>()})
            .to_string(),
    )
    .unwrap();
    let (ok, out, err) = run(&[
        "calibrate",
        "hand-eye",
        "--input",
        json_path.to_str().unwrap(),
        "--eye-to-hand",
    ]);
    assert!(ok, "{err}");
    check(&out, "cam2base", &x);

    // bad input: a non-rigid matrix and mismatched lengths
    let mut bad = doc.clone();
    bad["gripper2base"][2][0][0] = json!(2.0);
    std::fs::write(&json_path, bad.to_string()).unwrap();
    let (ok, _, err) = run(&[
        "calibrate",
        "hand-eye",
        "--input",
        json_path.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("gripper2base pose 2 is not a rigid transform"),
        "{err}"
    );
    let mut bad = doc.clone();
    bad["target2cam"].as_array_mut().unwrap().pop();
    std::fs::write(&json_path, bad.to_string()).unwrap();
    let (ok, _, err) = run(&[
        "calibrate",
        "hand-eye",
        "--input",
        json_path.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("must pair one to one"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
