//! Malformed URDFs and DH files give clear errors, never panics.

use std::path::Path;

use armkit_urdf::{parse_dh_toml, parse_urdf, LoadError, LoadWarning, UrdfOptions};

fn load(xml: &str) -> Result<armkit::Model, LoadError> {
    parse_urdf(xml, Path::new("."), &UrdfOptions::default()).map(|l| l.model)
}

const GOOD: &str = r#"<robot name="r">
  <link name="base"/><link name="l1"/><link name="l2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/></joint>
</robot>"#;

#[test]
fn good_urdf_loads() {
    let m = load(GOOD).unwrap();
    assert_eq!(m.nv(), 2);
    assert_eq!(m.joints[1].kind, armkit::model::JointKind::Continuous);
    assert!(m.joints[1].limits.upper.is_infinite());
    assert_eq!(m.frames[m.tip_frame].name, "l2");
}

#[test]
fn missing_parent_link() {
    let err =
        load(&GOOD.replace(r#"<parent link="l1"/>"#, r#"<parent link="ghost"/>"#)).unwrap_err();
    assert!(err.to_string().contains("missing link 'ghost'"), "{err}");
}

#[test]
fn cycle() {
    let xml = GOOD.replace(
        "</robot>",
        r#"<joint name="j3" type="fixed"><parent link="l2"/><child link="base"/></joint></robot>"#,
    );
    let err = load(&xml).unwrap_err();
    assert!(err.to_string().contains("cycle"), "{err}");
}

#[test]
fn unknown_joint_type() {
    let err = load(&GOOD.replace(r#"type="continuous""#, r#"type="twisty""#)).unwrap_err();
    assert!(matches!(err, LoadError::UrdfSyntax(_)), "{err}");
    let err = load(&GOOD.replace(r#"type="continuous""#, r#"type="floating""#)).unwrap_err();
    assert!(matches!(err, LoadError::UnsupportedJoint { .. }), "{err}");
}

#[test]
fn nan_in_origin() {
    let err = load(&GOOD.replace(r#"xyz="0 0 0.2""#, r#"xyz="0 NaN 0.2""#)).unwrap_err();
    assert!(err.to_string().contains("non-finite"), "{err}");
}

#[test]
fn not_xml() {
    assert!(matches!(
        load("<robot name='r'><link"),
        Err(LoadError::UrdfSyntax(_))
    ));
}

#[test]
fn inconsistent_inertia_is_a_warning_nan_or_negative_mass_an_error() {
    let with = |inertial: &str| {
        GOOD.replace(
            r#"<link name="l1"/>"#,
            &format!(r#"<link name="l1"><inertial>{inertial}</inertial></link>"#),
        )
    };
    // Not positive semi-definite: kept, as pinocchio keeps it.
    let xml =
        with(r#"<mass value="1"/><inertia ixx="1" iyy="-1" izz="1" ixy="0" ixz="0" iyz="0"/>"#);
    let loaded = parse_urdf(&xml, Path::new("."), &UrdfOptions::default()).unwrap();
    assert_eq!(loaded.model.inertias[0].mass, 1.0);
    assert!(matches!(
        &loaded.warnings[..],
        [LoadWarning::NonPhysicalInertia { link, .. }] if link == "l1"
    ));
    assert!(loaded.warnings[0]
        .to_string()
        .contains("not positive semi-definite"));
    // Triangle inequality violated: kept.
    let xml =
        with(r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="3" ixy="0" ixz="0" iyz="0"/>"#);
    let loaded = parse_urdf(&xml, Path::new("."), &UrdfOptions::default()).unwrap();
    assert!(loaded.warnings[0].to_string().contains("triangle"));
    // Negative or NaN mass: refused, naming the link.
    for mass in ["-1", "NaN"] {
        let xml = with(&format!(
            r#"<mass value="{mass}"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>"#
        ));
        let err = load(&xml).unwrap_err();
        assert!(
            matches!(&err, LoadError::Model(armkit::Error::InvalidInertia { link, .. }) if link == "l1"),
            "{err}"
        );
    }
}

#[test]
fn lock_and_tip_options() {
    let options = UrdfOptions {
        lock: vec!["j2".into()],
        ..Default::default()
    };
    assert_eq!(
        parse_urdf(GOOD, Path::new("."), &options)
            .unwrap()
            .model
            .nv(),
        1
    );
    let options = UrdfOptions {
        tip: Some("l1".into()),
        ..Default::default()
    };
    assert_eq!(
        parse_urdf(GOOD, Path::new("."), &options)
            .unwrap()
            .model
            .nv(),
        1
    );
    let options = UrdfOptions {
        lock: vec!["nope".into()],
        ..Default::default()
    };
    assert!(parse_urdf(GOOD, Path::new("."), &options).is_err());
    let options = UrdfOptions {
        tip: Some("nope".into()),
        ..Default::default()
    };
    assert!(parse_urdf(GOOD, Path::new("."), &options).is_err());
}

#[test]
fn dh_toml_round_trip_and_errors() {
    let text = r#"
name = "rm65_copy"
convention = "modified"
[[joint]]
a = 0.0
alpha = 0.0
d = 0.2405
lower = -3.1
upper = 3.1
[[joint]]
a = 0.0
alpha = 1.5707963267948966
d = 0.0
offset = 1.5707963267948966
mass = 1.0
com = [0.0, 0.0, 0.1]
inertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]
[tool]
xyz = [0.0, 0.0, 0.1]
"#;
    let m = parse_dh_toml(text, "x").unwrap();
    assert_eq!(m.nv(), 2);
    assert_eq!(m.name, "rm65_copy");
    assert!(m.has_inertias);
    assert!(parse_dh_toml(&text.replace("modified", "sideways"), "x").is_err());
    assert!(parse_dh_toml(&text.replace("alpha = 0.0\n", ""), "x").is_err());
    assert!(parse_dh_toml(&text.replace("d = 0.2405", "d = nan"), "x").is_err());
    assert!(parse_dh_toml("convention = \"standard\"\njoint = []\n", "x").is_err());
}
