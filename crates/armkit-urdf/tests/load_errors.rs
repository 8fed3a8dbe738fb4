//! Errors that name the problem: an empty URDF, a xacro file, a collision mesh found nowhere.

use std::path::{Path, PathBuf};

use armkit_urdf::{load_robot, load_urdf, parse_urdf, LoadError, LoadWarning, UrdfOptions};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

/// A fresh directory under the system's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armkit_urdf_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn empty_urdf_says_it_has_no_links() {
    let err = load_urdf(
        &fixtures().join("robots/empty.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, LoadError::NoLinks { robot } if robot == "x"),
        "{err:?}"
    );
    assert_eq!(err.to_string(), "URDF robot 'x' has no links");
}

#[test]
fn xacro_file_says_to_expand_it() {
    let dir = scratch("xacro");
    let xacro = dir.join("arm.urdf.xacro");
    std::fs::write(
        &xacro,
        r#"<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="l" value="0.3"/><link name="base"/></robot>"#,
    )
    .unwrap();
    let err = load_robot(xacro.to_str().unwrap(), &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&err, LoadError::Xacro { path } if path.as_deref() == Some(xacro.as_path())),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains(&format!(
            "expand it first with `xacro {} > arm.urdf`",
            xacro.display()
        )),
        "{text}"
    );
    // The same content under a .urdf name is recognised by its xacro: elements.
    let urdf = dir.join("arm.urdf");
    std::fs::copy(&xacro, &urdf).unwrap();
    let err = load_urdf(&urdf, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&err, LoadError::Xacro { path } if path.as_deref() == Some(urdf.as_path())),
        "{err:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

const MESH_URDF: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="l1">
    <visual><geometry><mesh filename="package://pkg/meshes/l1.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://pkg/meshes/l1.stl"/></geometry></collision>
  </link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint>
</robot>"#;

#[test]
fn missing_collision_mesh_names_every_path_tried() {
    let root = Path::new("/nonexistent/pkgs");
    let options = UrdfOptions {
        package_dirs: vec![root.into()],
        ..Default::default()
    };
    // Kinematics loads; the missing meshes are warnings.
    let loaded = parse_urdf(MESH_URDF, Path::new("."), &options).unwrap();
    assert_eq!(loaded.model.nv(), 1);
    assert_eq!(loaded.warnings.len(), 2);
    assert!(matches!(
        &loaded.warnings[1],
        LoadWarning::MeshNotFound {
            collision: false,
            ..
        }
    ));
    // Collision geometry needs them.
    let err = loaded.require_collision_meshes().unwrap_err();
    let tried = vec![root.join("pkg/meshes/l1.stl"), root.join("meshes/l1.stl")];
    match &err {
        LoadError::MeshNotFound {
            link,
            filename,
            tried: t,
        } => {
            assert_eq!(link, "l1");
            assert_eq!(filename, "package://pkg/meshes/l1.stl");
            assert_eq!(*t, tried);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        err.to_string(),
        "link 'l1': mesh 'package://pkg/meshes/l1.stl' not found (tried \
         /nonexistent/pkgs/pkg/meshes/l1.stl, /nonexistent/pkgs/meshes/l1.stl)"
    );
}

#[test]
fn found_collision_mesh_is_not_an_error() {
    let dir = scratch("mesh");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("meshes/l1.stl"), b"").unwrap();
    let options = UrdfOptions {
        package_dirs: vec![dir.clone()],
        ..Default::default()
    };
    let loaded = parse_urdf(MESH_URDF, Path::new("."), &options).unwrap();
    // Found as ROOT/REST after ROOT/NAME/REST; only the visual mesh is missing.
    assert_eq!(loaded.warnings.len(), 1);
    loaded.require_collision_meshes().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}
