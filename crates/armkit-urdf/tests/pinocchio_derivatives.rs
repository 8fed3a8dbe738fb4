//! The RNEA and ABA derivatives (with and without external forces), M⁻¹, the centre of mass,
//! its velocity and Jacobian, and the joint-torque regressor of the UR5, Panda, xArm7 and RM65
//! URDFs against pinocchio 4.1 (fixtures from `tools/refgen/dynamics_derivatives.py`).

use std::path::PathBuf;

use armkit::dynamics::{
    aba_derivatives, aba_derivatives_with_forces, center_of_mass_velocity, jacobian_center_of_mass,
    joint_torque_regressor, mass_matrix_inverse, rnea_derivatives, rnea_derivatives_with_forces,
};
use armkit::spatial::Force;
use armkit::{Data, Model};
use armkit_urdf::{load_urdf, UrdfOptions};
use nalgebra::{DMatrix, Vector3};
use serde_json::Value;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A row-major nested list as a matrix.
fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vector).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// max |got − expected| / max(1, |expected|∞).
fn rel(got: &DMatrix<f64>, expected: &DMatrix<f64>) -> f64 {
    assert_eq!(got.shape(), expected.shape());
    (got - expected).amax() / expected.amax().max(1.0)
}

fn load(urdf: &str, package: &str, lock: &[&str]) -> Model {
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join(package)],
        lock: lock.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    load_urdf(&fixtures().join(urdf), &options).unwrap().model
}

fn check(model: &Model, fixture: &str) {
    let fx: Value =
        serde_json::from_str(&std::fs::read_to_string(fixtures().join(fixture)).unwrap()).unwrap();
    assert_eq!(
        Vector3::from_column_slice(&vector(&fx["meta"]["gravity"])),
        model.gravity
    );
    let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    let expected_names: Vec<String> = fx["meta"]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    assert_eq!(names, expected_names, "{fixture}: joint order");
    let mut data = Data::new(model);
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= 40);
    let mut worst: Vec<(&str, f64)> = Vec::new();
    let mut record = |what: &'static str, err: f64| match worst.iter_mut().find(|w| w.0 == what) {
        Some(w) => w.1 = w.1.max(err),
        None => worst.push((what, err)),
    };
    for case in cases {
        let [q, v, a, tau] = ["q", "v", "a", "tau"].map(|k| vector(&case[k]));
        let fext: Vec<Force> = case["fext"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| {
                let w = vector(w);
                Force::new(
                    Vector3::new(w[0], w[1], w[2]),
                    Vector3::new(w[3], w[4], w[5]),
                )
            })
            .collect();
        let d = rnea_derivatives(model, &mut data, &q, &v, &a).unwrap();
        record("dtau_dq", rel(d.dtau_dq, &matrix(&case["dtau_dq"])));
        record("dtau_dv", rel(d.dtau_dv, &matrix(&case["dtau_dv"])));
        record("dtau_da", rel(d.dtau_da, &matrix(&case["dtau_da"])));
        let d = rnea_derivatives_with_forces(model, &mut data, &q, &v, &a, &fext).unwrap();
        record(
            "dtau_dq_fext",
            rel(d.dtau_dq, &matrix(&case["dtau_dq_fext"])),
        );
        record(
            "dtau_dv_fext",
            rel(d.dtau_dv, &matrix(&case["dtau_dv_fext"])),
        );
        let d = aba_derivatives(model, &mut data, &q, &v, &tau).unwrap();
        record("ddq_dq", rel(d.ddq_dq, &matrix(&case["ddq_dq"])));
        record("ddq_dv", rel(d.ddq_dv, &matrix(&case["ddq_dv"])));
        record("ddq_dtau", rel(d.ddq_dtau, &matrix(&case["ddq_dtau"])));
        let d = aba_derivatives_with_forces(model, &mut data, &q, &v, &tau, &fext).unwrap();
        record("ddq_dq_fext", rel(d.ddq_dq, &matrix(&case["ddq_dq_fext"])));
        record("ddq_dv_fext", rel(d.ddq_dv, &matrix(&case["ddq_dv_fext"])));
        let minv = mass_matrix_inverse(model, &mut data, &q).unwrap();
        record("minverse", rel(minv, &matrix(&case["minverse"])));
        let vcom = center_of_mass_velocity(model, &mut data, &q, &v).unwrap();
        let column = |x: Vec<f64>| DMatrix::from_column_slice(x.len(), 1, &x);
        record(
            "com",
            rel(
                &column(data.com.as_slice().to_vec()),
                &column(vector(&case["com"])),
            ),
        );
        record(
            "com_velocity",
            rel(
                &column(vcom.as_slice().to_vec()),
                &column(vector(&case["com_velocity"])),
            ),
        );
        let jc = jacobian_center_of_mass(model, &mut data, &q).unwrap();
        let jc = DMatrix::from_column_slice(3, jc.ncols(), jc.as_slice());
        record("com_jacobian", rel(&jc, &matrix(&case["com_jacobian"])));
        let y = joint_torque_regressor(model, &mut data, &q, &v, &a).unwrap();
        record("regressor", rel(y, &matrix(&case["regressor"])));
    }
    for (name, w) in worst {
        assert!(w < 1e-9, "{fixture}: {name} relative deviation {w:e}");
    }
}

#[test]
fn ur5_derivatives_match_pinocchio() {
    let model = load(
        "robots/ur5/ur_description/urdf/ur5_robot.urdf",
        "robots/ur5",
        &[],
    );
    check(&model, "dynamics_derivatives_ur5.json");
}

#[test]
fn panda_derivatives_match_pinocchio() {
    let model = load(
        "robots/panda/panda_description/urdf/panda.urdf",
        "robots/panda",
        &["panda_finger_joint1", "panda_finger_joint2"],
    );
    check(&model, "dynamics_derivatives_panda.json");
}

#[test]
fn xarm7_derivatives_match_pinocchio() {
    let model = load(
        "robots/xarm7/xarm_description/urdf/xarm7.urdf",
        "robots/xarm7",
        &[],
    );
    check(&model, "dynamics_derivatives_xarm7.json");
}

#[test]
fn rm65_derivatives_match_pinocchio() {
    let model = load(
        "robots/rm65/rm_description/urdf/rm_65.urdf",
        "robots/rm65",
        &[],
    );
    check(&model, "dynamics_derivatives_rm65.json");
}
