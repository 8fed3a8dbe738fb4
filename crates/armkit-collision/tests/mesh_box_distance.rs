//! Regression: mesh–box distance equals the distance to the same box as a 12-triangle mesh
//! (parry's triangle–cuboid closest points is wrong for axis-aligned boxes; we use GJK).

use armkit_collision::{distance, Shape, TriangleMesh};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::sync::Arc;
#[test]
fn mesh_box_distance_equals_box_as_mesh() {
    // triangle at x = 0.3 plane facing the box; box half 0.005 at origin rotated
    let tri = TriangleMesh::new(
        vec![
            Point3::new(0.3, -1.0, -1.0),
            Point3::new(0.3, 1.0, -1.0),
            Point3::new(0.3, 0.0, 1.0),
        ],
        vec![[0, 1, 2]],
        "t",
    )
    .unwrap();
    let m = Shape::mesh(Arc::new(tri));
    let b = Shape::cuboid(Vector3::repeat(0.005)).unwrap();
    let bm = TriangleMesh::new(
        (0..8)
            .map(|i| {
                Point3::new(
                    if i & 1 == 0 { -0.005 } else { 0.005 },
                    if i & 2 == 0 { -0.005 } else { 0.005 },
                    if i & 4 == 0 { -0.005 } else { 0.005 },
                )
            })
            .collect(),
        vec![
            [0, 1, 3],
            [0, 3, 2],
            [4, 7, 5],
            [4, 6, 7],
            [0, 5, 1],
            [0, 4, 5],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ],
        "b",
    )
    .unwrap();
    let bm = Shape::mesh(Arc::new(bm));
    for k in 0..20 {
        let r = UnitQuaternion::from_euler_angles(0.3 * k as f64, 0.7 * k as f64, 0.11 * k as f64);
        let p = Isometry3::from_parts(Translation3::new(0.0, 0.01 * k as f64, 0.0), r);
        let d1 = distance(&m, &Isometry3::identity(), &b, &p)
            .unwrap()
            .distance;
        let d2 = distance(&m, &Isometry3::identity(), &bm, &p)
            .unwrap()
            .distance;
        assert!((d1 - d2).abs() < 1e-9, "{k}: primitive {d1} vs mesh {d2}");
    }
}
