//! `armkit model` through the real binary: joint order, counts and JSON shape on a tree URDF
//! (Solo), a chain with an SRDF (the MotionBenchMaker UR5), a preset, and a bad robot.

use std::process::Command;

use serde_json::Value;

fn fixtures() -> String {
    format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"))
}

fn armkit(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_armkit"))
        .args(args)
        .env_remove("ROS_PACKAGE_PATH")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn names<'a>(v: &'a Value, key: &str) -> Vec<&'a str> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x[key].as_str().unwrap())
        .collect()
}

#[test]
fn solo_tree_in_pinocchio_order() {
    let urdf = format!("{}/robots/solo/solo.urdf", fixtures());
    let (code, out, err) = armkit(&["model", "--robot", &urdf]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let fixture: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/urdf_tree_solo.json", fixtures())).unwrap(),
    )
    .unwrap();
    let expected: Vec<&str> = fixture["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(names(&v["joints"], "name"), expected);
    assert_eq!(v["nq"], 8);

    let joint = &v["joints"][0];
    assert_eq!(joint["type"], "revolute");
    assert_eq!(joint["axis"], serde_json::json!([0.0, 1.0, 0.0]));
    assert_eq!(joint["limits"]["lower"], -10.0);
    assert_eq!(joint["limits"]["upper"], 10.0);
    assert_eq!(joint["limits"]["velocity"], 1000.0);
    assert_eq!(joint["limits"]["effort"], 1000.0);
    assert!(joint["mimic"].is_null());

    // 13 links, 8 joints, 4 fixed ankles.
    let frames = v["frames"].as_array().unwrap();
    let count = |kind: &str| frames.iter().filter(|f| f["kind"] == kind).count();
    assert_eq!(
        (count("body"), count("joint"), count("fixed_joint")),
        (13, 8, 4)
    );
    let knee = frames.iter().find(|f| f["name"] == "FL_LOWER_LEG").unwrap();
    assert_eq!(knee["parent_joint"], "FL_KFE");
    let base = frames.iter().find(|f| f["name"] == "base_link").unwrap();
    assert!(base["parent_joint"].is_null());

    // One inertial per moving body; the base link (1.43315091 kg) is fixed to the world.
    let inertials = v["inertials"].as_array().unwrap();
    assert_eq!(inertials.len(), 8);
    assert_eq!(inertials[1]["joint"], "FL_KFE");
    assert_eq!(inertials[1]["link"], "FL_LOWER_LEG");
    let masses: f64 = inertials.iter().map(|i| i["mass"].as_f64().unwrap()).sum();
    assert!((v["total_mass"].as_f64().unwrap() - masses).abs() < 1e-12);
    assert!(masses > 0.5 && masses < 2.0, "{masses}");
    assert_eq!(inertials[0]["com"].as_array().unwrap().len(), 3);
    assert_eq!(inertials[0]["inertia"].as_array().unwrap().len(), 3);

    assert_eq!(v["ik_family"], "numeric");
    assert!(v.get("srdf_disabled_pairs").is_none());
    // The meshes are not in the repository: kinematics loads, the loader says so.
    let warnings = v["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 26, "{warnings:?}");
    assert!(warnings[0]
        .as_str()
        .unwrap()
        .contains("solo_body.obj' not found"));
}

#[test]
fn ur5_with_srdf() {
    let urdf = format!("{}/mbm/ur5_spherized.urdf", fixtures());
    let srdf = format!("{}/mbm/ur5.srdf", fixtures());
    let (code, out, err) = armkit(&["model", "--robot", &urdf, "--srdf", &srdf]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["joints"].as_array().unwrap().len(), 6);
    assert_eq!(v["ik_family"], "ur");
    let pairs = v["srdf_disabled_pairs"].as_array().unwrap();
    assert!(!pairs.is_empty());
    assert!(pairs[0]["link1"].is_string() && pairs[0]["link2"].is_string());
    // Its collision geometry is spheres; only the visual meshes are absent.
    let warnings = v["warnings"].as_array().unwrap();
    assert!(!warnings.is_empty());
    assert!(
        warnings
            .iter()
            .all(|w| w.as_str().unwrap().contains("visual mesh")),
        "{warnings:?}"
    );
}

#[test]
fn preset_has_user_frames() {
    let (code, out, err) = armkit(&["model", "--robot", "ur5e"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["joints"].as_array().unwrap().len(), 6);
    assert!(v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f["name"] == "tool" && f["kind"] == "user"));
    assert!((v["total_mass"].as_f64().unwrap() - 17.7).abs() < 0.01);
}

#[test]
fn bad_robot_exits_1() {
    let (code, out, err) = armkit(&["model", "--robot", "no_such_robot"]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(err.contains("no_such_robot"), "{err}");
    let missing = format!("{}/robots/none.urdf", fixtures());
    let (code, _, err) = armkit(&["model", "--robot", &missing]);
    assert_eq!(code, 1);
    assert!(err.contains("none.urdf"), "{err}");
}

#[test]
fn missing_collision_mesh_fails_check_but_not_model() {
    let dir = std::env::temp_dir().join(format!("armkit-model-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("r.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="r"><link name="base"/>
  <link name="l1"><collision><geometry><mesh filename="package://pkg/l1.stl"/></geometry></collision></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint></robot>"#,
    )
    .unwrap();
    let scene = dir.join("scene.json");
    std::fs::write(&scene, "{}").unwrap();
    let (urdf, scene) = (urdf.to_str().unwrap(), scene.to_str().unwrap());
    let pkgs = dir.join("pkgs");
    let pkgs = pkgs.to_str().unwrap();

    let (code, out, err) = armkit(&["model", "--robot", urdf, "--package-dir", pkgs]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["warnings"].as_array().unwrap().len(), 1);

    let (code, _, err) = armkit(&[
        "check",
        "--robot",
        urdf,
        "--package-dir",
        pkgs,
        "--scene",
        scene,
        "--q",
        "0",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains(&format!(
            "mesh 'package://pkg/l1.stl' not found (tried {pkgs}/pkg/l1.stl, {pkgs}/l1.stl)"
        )),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A link and a joint called `gripper` (as z1.urdf's `gripperStator`, so100.urdf's `gripper`):
/// the link sits 0.1 m above the arm's joint, the joint `gripper` leads from it 0.2 m further.
const SHARED_NAME: &str = r#"<robot name="r">
  <link name="base"/><link name="arm"/><link name="gripper"/><link name="tip_link"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="mount" type="fixed"><parent link="arm"/><child link="gripper"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="gripper" type="fixed"><parent link="gripper"/><child link="tip_link"/>
    <origin xyz="0 0 0.2"/></joint>
</robot>"#;

#[test]
fn a_link_and_a_joint_sharing_a_name_keep_both_frames() {
    let dir = std::env::temp_dir().join(format!("armkit-shared-name-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("r.urdf");
    std::fs::write(&urdf, SHARED_NAME).unwrap();
    let urdf = urdf.to_str().unwrap();

    let (code, out, err) = armkit(&["model", "--robot", urdf]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let kinds: Vec<&str> = v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["name"] == "gripper")
        .map(|f| f["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["body", "fixed_joint"]);

    let z = |frame: &str| {
        let (code, out, err) = armkit(&["fk", "--robot", urdf, "--q", "0", "--frame", frame]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["frame"], "gripper");
        v["position"][2].as_f64().unwrap()
    };
    assert!((z("gripper") - 0.1).abs() < 1e-12, "the link");
    assert!((z("joint:gripper") - 0.3).abs() < 1e-12, "the joint");
    let (code, _, err) = armkit(&["fk", "--robot", urdf, "--q", "0", "--frame", "joint:arm"]);
    assert_eq!(code, 1);
    assert!(err.contains("'arm'"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn package_uris_resolve_through_every_package_dir_then_ros_package_path() {
    let dir = std::env::temp_dir().join(format!("armkit-pkg-test-{}", std::process::id()));
    let found = dir.join("ws/src");
    std::fs::create_dir_all(found.join("pkg/meshes")).unwrap();
    std::fs::write(found.join("pkg/meshes/l1.stl"), b"").unwrap();
    let urdf = dir.join("r.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="r"><link name="base"/>
  <link name="l1"><collision><geometry><mesh filename="package://pkg/meshes/l1.stl"/></geometry></collision></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint></robot>"#,
    )
    .unwrap();
    let (urdf, found) = (urdf.to_str().unwrap(), found.to_str().unwrap());
    let empty = dir.join("empty");
    let empty = empty.to_str().unwrap();
    let warnings = |args: &[&str], ros: Option<String>| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_armkit"));
        cmd.args(["model", "--robot", urdf]).args(args);
        match ros {
            Some(v) => cmd.env("ROS_PACKAGE_PATH", v),
            None => cmd.env_remove("ROS_PACKAGE_PATH"),
        };
        let out = cmd.output().unwrap();
        assert!(out.status.success());
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v["warnings"].as_array().unwrap().len()
    };
    assert_eq!(warnings(&["--package-dir", empty], None), 1);
    assert_eq!(
        warnings(&["--package-dir", empty, "--package-dir", found], None),
        0
    );
    assert_eq!(
        warnings(
            &["--package-dir", empty],
            Some(format!("/nonexistent:{found}"))
        ),
        0
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
