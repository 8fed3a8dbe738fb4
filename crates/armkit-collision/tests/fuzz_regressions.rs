//! Inputs the fuzz targets (`fuzz/`) found to crash the collision crate, kept as tests: each
//! is now an error or an answer.

use std::path::Path;
use std::sync::Arc;

use armkit_collision::{contacts, CollisionError, Shape, TriangleMesh};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// Malformed COLLADA documents on which the COLLADA reader panicked (an index past an empty
/// input list, a missing source, an unwrapped `None`, a `todo!` for an unsupported primitive)
/// are load errors.
#[test]
fn malformed_collada_is_a_load_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_inputs");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "dae"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 5);
    for path in files {
        let bytes = std::fs::read(&path).unwrap();
        match TriangleMesh::from_slice(&bytes, &path, Vector3::repeat(1.0)) {
            Err(CollisionError::MeshLoad { .. }) => {}
            other => panic!("{}: expected a load error, got {other:?}", path.display()),
        }
        assert!(matches!(
            TriangleMesh::load(&path, Vector3::repeat(1.0)),
            Err(CollisionError::MeshLoad { .. })
        ));
    }
}

/// A capsule inside a cylinder of radius 24.5 m and length 6.8·10¹⁹⁹ m: parry's EPA panicked
/// on the degenerate simplex. The pair collides, and the contact comes from the fallback.
#[test]
fn contact_of_a_capsule_inside_a_huge_cylinder() {
    let pose = |t: [f64; 3], q: [f64; 4]| {
        Isometry3::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            UnitQuaternion::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    };
    let a = Arc::new(Shape::capsule(0.099609375, 0.400390625).unwrap());
    let b = Arc::new(Shape::cylinder(24.533203125, 6.753758952239443e199).unwrap());
    let pa = pose(
        [6.775962901883759e-9, 0.2509765625, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    );
    let pb = pose([0.0, 0.0, 0.2998046875], [0.349609375, 0.0, 0.25, 0.0]);
    let mut out = Vec::new();
    assert!(contacts(&a, &pa, &b, &pb, &mut out).unwrap());
    assert!(out
        .iter()
        .all(|c| c.point.coords.iter().all(|x| x.is_finite()) && c.depth >= 0.0));
}

/// The same pair through `distance`: overlapping convex shapes take parry's contact query for
/// the penetration depth, whose EPA panicked; the distance is then the fallback's, ≤ 0.
#[test]
fn distance_of_a_capsule_inside_a_huge_cylinder() {
    let pose = |t: [f64; 3], q: [f64; 4]| {
        Isometry3::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            UnitQuaternion::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    };
    let a = Shape::capsule(0.099609375, 0.400390625).unwrap();
    let b = Shape::cylinder(24.533203125, 6.753758952239443e199).unwrap();
    let pa = pose(
        [6.775962901883759e-9, 0.2509765625, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    );
    let pb = pose([0.0, 0.0, 0.2998046875], [0.349609375, 0.0, 0.25, 0.0]);
    match armkit_collision::distance(&a, &pa, &b, &pb) {
        Ok(d) => assert!(d.distance <= 0.0, "the capsule is inside: {}", d.distance),
        Err(e) => assert!(e.to_string().contains("distance"), "{e}"),
    }
}
