//! Joint friction, damping and armature from URDF `<dynamics>` and from TOML DH files.

use std::path::PathBuf;

use armkit::dynamics::{aba, crba, rnea};
use armkit::model::JointDynamics;
use armkit::Data;
use armkit_urdf::{load_urdf, parse_dh_toml, UrdfOptions};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

#[test]
fn urdf_dynamics_tags_give_damping_and_friction() {
    let path = fixtures().join("robots/xarm7/xarm_description/urdf/xarm7.urdf");
    let model = load_urdf(&path, &UrdfOptions::default()).unwrap().model;
    let damping: Vec<f64> = model.joints.iter().map(|j| j.dynamics.damping).collect();
    assert_eq!(damping, [10.0, 10.0, 5.0, 5.0, 5.0, 2.0, 2.0]);
    assert!(model.joints.iter().all(|j| j.dynamics.friction == 1.0));
    assert!(model.joints.iter().all(|j| j.dynamics.armature == 0.0));
    // Panda: damping="0.003" friction="0.0" (and franka's own attributes, ignored).
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let options = UrdfOptions {
        package_dirs: vec![fixtures().join("robots/panda")],
        ..Default::default()
    };
    let model = load_urdf(&path, &options).unwrap().model;
    assert_eq!(model.joints[0].dynamics.damping, 0.003);
    assert_eq!(model.joints[0].dynamics.friction, 0.0);
}

#[test]
fn negative_damping_in_urdf_is_refused() {
    let xml = r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/>
        <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/>
        <dynamics damping="-1"/></joint></robot>"#;
    let err = armkit_urdf::parse_urdf(xml, std::path::Path::new("."), &UrdfOptions::default())
        .unwrap_err();
    assert!(err.to_string().contains("damping -1"), "{err}");
}

const TABLE: &str = r#"
convention = "modified"
[[joint]]
a = 0.0
alpha = 0.0
d = 0.2
mass = 2.0
com = [0.0, 0.1, 0.0]
inertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]
damping = 0.5
friction = 1.5
rotor_inertia = 2.0e-5
gear_ratio = 100.0
[[joint]]
a = 0.0
alpha = 1.5707963267948966
d = 0.0
mass = 1.0
com = [0.2, 0.0, 0.0]
inertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]
armature = 0.05
"#;

/// The armature (rotor inertia times the gear ratio squared) adds to M's diagonal, to RNEA as
/// `armature·a`, and ABA inverts RNEA with it.
#[test]
fn toml_armature_enters_crba_rnea_and_aba() {
    let model = parse_dh_toml(TABLE, "two").unwrap();
    assert_eq!(
        model.joints[0].dynamics,
        JointDynamics {
            damping: 0.5,
            friction: 1.5,
            armature: 2.0e-5 * 100.0 * 100.0,
        }
    );
    assert_eq!(model.joints[1].dynamics.armature, 0.05);
    let mut bare = model.clone();
    for j in &mut bare.joints {
        j.dynamics = JointDynamics::default();
    }
    let (mut d, mut d0) = (Data::new(&model), Data::new(&bare));
    let (q, v, a) = ([0.3, -0.7], [0.4, 1.1], [2.0, -3.0]);
    let m = crba(&model, &mut d, &q).unwrap().clone();
    let m0 = crba(&bare, &mut d0, &q).unwrap();
    assert!((m[(0, 0)] - m0[(0, 0)] - 0.2).abs() < 1e-15);
    assert!((m[(1, 1)] - m0[(1, 1)] - 0.05).abs() < 1e-15);
    assert_eq!(m[(0, 1)], m0[(0, 1)]);
    let tau = rnea(&model, &mut d, &q, &v, &a).unwrap().clone();
    let tau0 = rnea(&bare, &mut d0, &q, &v, &a).unwrap();
    assert!((tau[0] - tau0[0] - 0.2 * 2.0).abs() < 1e-12);
    assert!((tau[1] - tau0[1] + 0.05 * 3.0).abs() < 1e-12);
    let back = aba(&model, &mut d, &q, &v, tau.as_slice()).unwrap();
    assert!((back[0] - 2.0).abs() < 1e-12 && (back[1] + 3.0).abs() < 1e-12);
}

#[test]
fn toml_armature_and_rotor_inertia_together_are_refused() {
    let text = TABLE.replace("armature = 0.05", "armature = 0.05\nrotor_inertia = 1e-5");
    let err = parse_dh_toml(&text, "two").unwrap_err();
    assert!(err.to_string().contains("not both"), "{err}");
    let text = TABLE.replace("damping = 0.5", "damping = -0.5");
    let err = parse_dh_toml(&text, "two").unwrap_err();
    assert!(err.to_string().contains("damping -0.5"), "{err}");
}
