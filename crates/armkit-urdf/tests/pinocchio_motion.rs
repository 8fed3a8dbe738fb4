//! Joint and frame velocities and accelerations, classical accelerations, frame Jacobian time
//! variations and the centre of mass (position, velocity, Jacobian) of the UR5 and Panda URDFs
//! against pinocchio 4.1 (fixtures from `tools/refgen/kinematics_derivatives.py`).
//!
//! Each quantity is compared relative to its largest reference entry: `max|got − ref| /
//! max|ref| < 1e-9`.

use std::path::PathBuf;

use armkit::dynamics::{center_of_mass, center_of_mass_velocity, jacobian_center_of_mass};
use armkit::kinematics::{
    forward_kinematics_acceleration, frame_acceleration, frame_classical_acceleration,
    frame_jacobian_time_variation, frame_velocity, ReferenceFrame,
};
use armkit::spatial::Motion;
use armkit::{Data, Model};
use armkit_urdf::{load_urdf, UrdfOptions};
use serde_json::Value;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .flat_map(|x| match x.as_array() {
            Some(row) => row.iter().map(|y| y.as_f64().unwrap()).collect(),
            None => vec![x.as_f64().unwrap()],
        })
        .collect()
}

fn motion(m: &Motion) -> Vec<f64> {
    m.to_vector().iter().copied().collect()
}

/// Worst relative deviation per quantity name.
#[derive(Default)]
struct Worst(Vec<(String, f64)>);

impl Worst {
    fn compare(&mut self, what: &str, got: &[f64], expected: &[f64]) {
        assert_eq!(got.len(), expected.len(), "{what}");
        let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 0.0, "{what}: reference is zero");
        let e = got
            .iter()
            .zip(expected)
            .fold(0.0f64, |m, (g, x)| m.max((g - x).abs()))
            / scale;
        match self.0.iter_mut().find(|(n, _)| n == what) {
            Some((_, w)) => *w = w.max(e),
            None => self.0.push((what.to_string(), e)),
        }
    }
}

const REFERENCES: [(&str, ReferenceFrame); 3] = [
    ("world", ReferenceFrame::World),
    ("local", ReferenceFrame::Local),
    ("local_world_aligned", ReferenceFrame::LocalWorldAligned),
];

fn check(model: &Model, fixture: &str) {
    let text = std::fs::read_to_string(fixtures().join(fixture)).unwrap();
    let fx: Value = serde_json::from_str(&text).unwrap();
    let nv = model.nv();
    let mut data = Data::new(model);
    let cases = fx["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 30);
    let mut worst = Worst::default();
    for case in cases {
        let (q, v, a) = (
            numbers(&case["q"]),
            numbers(&case["v"]),
            numbers(&case["a"]),
        );
        forward_kinematics_acceleration(model, &mut data, &q, &v, &a).unwrap();
        for (i, (ev, ea)) in case["joint_velocities"]
            .as_array()
            .unwrap()
            .iter()
            .zip(case["joint_accelerations"].as_array().unwrap())
            .enumerate()
        {
            worst.compare("joint v", &motion(&data.velocities[i]), &numbers(ev));
            worst.compare("joint a", &motion(&data.accelerations[i]), &numbers(ea));
        }
        for (name, expected) in case["frames"].as_object().unwrap() {
            let frame = model.frame_id(name).unwrap();
            for (key, reference) in REFERENCES {
                let got = frame_velocity(model, &data, frame, reference).unwrap();
                worst.compare(
                    &format!("{name} v_{key}"),
                    &motion(&got),
                    &numbers(&expected[format!("v_{key}")]),
                );
                let got = frame_acceleration(model, &data, frame, reference).unwrap();
                worst.compare(
                    &format!("{name} a_{key}"),
                    &motion(&got),
                    &numbers(&expected[format!("a_{key}")]),
                );
                let got = frame_classical_acceleration(model, &data, frame, reference).unwrap();
                worst.compare(
                    &format!("{name} a_classical_{key}"),
                    &motion(&got),
                    &numbers(&expected[format!("a_classical_{key}")]),
                );
            }
        }
        // dJ after the frame motions: it overwrites data.velocities with (q, v) only.
        for (name, expected) in case["frames"].as_object().unwrap() {
            let frame = model.frame_id(name).unwrap();
            for (key, reference) in REFERENCES {
                let dj = frame_jacobian_time_variation(model, &mut data, &q, &v, frame, reference)
                    .unwrap();
                // Row-major like the fixture.
                let got: Vec<f64> = (0..6)
                    .flat_map(|r| (0..nv).map(move |c| (r, c)))
                    .map(|(r, c)| dj[(r, c)])
                    .collect();
                worst.compare(
                    &format!("{name} dJ_{key}"),
                    &got,
                    &numbers(&expected[format!("dJ_{key}")]),
                );
            }
        }
        let com = center_of_mass(model, &mut data, &q).unwrap();
        worst.compare("com", com.as_slice(), &numbers(&case["com"]));
        let vcom = center_of_mass_velocity(model, &mut data, &q, &v).unwrap();
        worst.compare(
            "com (velocity)",
            data.com.as_slice(),
            &numbers(&case["com"]),
        );
        worst.compare(
            "com velocity",
            vcom.as_slice(),
            &numbers(&case["com_velocity"]),
        );
        let j = jacobian_center_of_mass(model, &mut data, &q).unwrap();
        let got: Vec<f64> = (0..3)
            .flat_map(|r| (0..nv).map(move |c| (r, c)))
            .map(|(r, c)| j[(r, c)])
            .collect();
        worst.compare("com jacobian", &got, &numbers(&case["com_jacobian"]));
        worst.compare(
            "com (jacobian)",
            data.com.as_slice(),
            &numbers(&case["com"]),
        );
        let mass: f64 = model.inertias.iter().map(|i| i.mass).sum();
        worst.compare("mass", &[mass], &[case["mass"].as_f64().unwrap()]);
    }
    for (what, e) in &worst.0 {
        println!("{fixture}: {what}: {e:.1e}");
        assert!(*e < 1e-9, "{fixture}: {what}: relative deviation {e:e}");
    }
    // Joint v and a; 9 motions and 3 dJ per frame; com thrice, its velocity, Jacobian, mass.
    assert_eq!(worst.0.len(), 2 + 2 * (9 + 3) + 6);
}

#[test]
fn ur5_motion_matches_pinocchio() {
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/ur5")],
        ..Default::default()
    };
    let path = fixtures().join("robots/ur5/ur_description/urdf/ur5_robot.urdf");
    let model = load_urdf(&path, &options).unwrap().model;
    check(&model, "kinematics_motion_ur5.json");
}

#[test]
fn panda_motion_matches_pinocchio() {
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/panda")],
        lock: vec!["panda_finger_joint1".into(), "panda_finger_joint2".into()],
        ..Default::default()
    };
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let model = load_urdf(&path, &options).unwrap().model;
    check(&model, "kinematics_motion_panda.json");
}
