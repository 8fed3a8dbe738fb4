//! Missing, corrupt and empty mesh files and NaN poses give clear errors, never panics.

use std::path::PathBuf;

use armkit_collision::{distance, intersects, CollisionError, Scene, Shape, TriangleMesh};
use nalgebra::{Isometry3, Point3, Translation3, Vector3};

fn tmp(name: &str, bytes: &[u8]) -> PathBuf {
    let p = std::env::temp_dir().join(format!("armkit-collision-{}-{name}", std::process::id()));
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn missing_mesh_file() {
    let e = TriangleMesh::load(
        std::path::Path::new("/nonexistent/x.stl"),
        Vector3::repeat(1.0),
    )
    .unwrap_err();
    assert!(matches!(e, CollisionError::MeshLoad { .. }), "{e}");
}

#[test]
fn corrupt_and_empty_mesh_files() {
    let corrupt = tmp(
        "corrupt.stl",
        b"solid x\n facet normal 0 0 1\n outer loop\n vertex 1 2\n",
    );
    assert!(TriangleMesh::load(&corrupt, Vector3::repeat(1.0)).is_err());
    let garbage_obj = tmp("garbage.obj", b"f 1 2 3\nv 0 0\n");
    assert!(TriangleMesh::load(&garbage_obj, Vector3::repeat(1.0)).is_err());
    let mut empty = vec![0u8; 80];
    empty.extend_from_slice(&0u32.to_le_bytes());
    let empty = tmp("empty.stl", &empty);
    let e = TriangleMesh::load(&empty, Vector3::repeat(1.0)).unwrap_err();
    assert!(
        matches!(
            e,
            CollisionError::EmptyMesh { .. } | CollisionError::MeshLoad { .. }
        ),
        "{e}"
    );
    let ply = tmp("x.ply", b"ply");
    let e = TriangleMesh::load(&ply, Vector3::repeat(1.0)).unwrap_err();
    assert!(matches!(e, CollisionError::UnsupportedMeshFormat { .. }));
    for p in [corrupt, garbage_obj, empty, ply] {
        std::fs::remove_file(p).unwrap();
    }
    let e = TriangleMesh::new(vec![Point3::origin(); 3], vec![[0, 1, 5]], "t").unwrap_err();
    assert!(matches!(
        e,
        CollisionError::BadTriangleIndex { vertex: 5, .. }
    ));
    let e = TriangleMesh::new(
        vec![Point3::new(f64::NAN, 0.0, 0.0); 3],
        vec![[0, 1, 2]],
        "t",
    )
    .unwrap_err();
    assert!(matches!(
        e,
        CollisionError::NonFiniteVertex { index: 0, .. }
    ));
}

#[test]
fn nan_pose_and_bad_dimensions() {
    let s = Shape::sphere(0.1).unwrap();
    let ok = Isometry3::identity();
    let nan = Isometry3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), Default::default());
    assert!(matches!(
        intersects(&s, &nan, &s, &ok),
        Err(CollisionError::NonFinitePose { .. })
    ));
    assert!(matches!(
        distance(&s, &ok, &s, &nan),
        Err(CollisionError::NonFinitePose { .. })
    ));
    assert!(matches!(
        Shape::sphere(-1.0),
        Err(CollisionError::InvalidDimension { .. })
    ));
    assert!(Shape::cylinder(0.1, f64::NAN).is_err());
    let bad = r#"{"box": [{"half_extents": [1, 1, 1], "position": [0, 0, "x"], "orientation_quat_xyzw": [0,0,0,1]}]}"#;
    assert!(matches!(
        Scene::from_mbm_json(bad, std::path::Path::new(".")),
        Err(CollisionError::SceneJson { .. })
    ));
    let zero_q = r#"{"box": [{"half_extents": [1, 1, 1], "position": [0, 0, 0], "orientation_quat_xyzw": [0,0,0,0]}]}"#;
    assert!(matches!(
        Scene::from_mbm_json(zero_q, std::path::Path::new(".")),
        Err(CollisionError::NonFinitePose { .. })
    ));
}
