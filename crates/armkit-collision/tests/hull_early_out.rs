//! The convex-hull early-out of meshes built with `Shape::mesh_with_hull` never changes an
//! answer: collision, colliding features and tolerance verification agree with the plain mesh
//! on random poses around contact (torus against ball mesh, capsule mesh and box primitive).

use std::path::PathBuf;
use std::sync::Arc;

use armkit_collision::{colliding_features, intersects, within_distance, Shape, TriangleMesh};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

fn mesh(name: &str) -> Arc<TriangleMesh> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/meshes");
    Arc::new(TriangleMesh::load(&dir.join(name), Vector3::repeat(1.0)).unwrap())
}

#[test]
fn hull_early_out_keeps_answers() {
    let torus = mesh("torus1k.stl");
    let (plain, hulled) = (Shape::mesh(torus.clone()), Shape::mesh_with_hull(torus));
    assert!(hulled.has_hull() && !plain.has_hull());
    let others = [
        Shape::mesh_with_hull(mesh("ball80.stl")),
        Shape::mesh(mesh("capsule.stl")),
        Shape::cuboid(Vector3::new(0.04, 0.05, 0.06)).unwrap(),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut fa, mut fb) = (Vec::new(), Vec::new());
    let mut hits = 0;
    for k in 0..600 {
        let other = &others[k % others.len()];
        // Around the tube (radius 0.3 ± 0.06) and through the hole.
        let pose_b = Isometry3::from_parts(
            Translation3::new(
                rng.random_range(-0.45..0.45),
                rng.random_range(-0.45..0.45),
                rng.random_range(-0.15..0.15),
            ),
            UnitQuaternion::from_euler_angles(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            ),
        );
        let pose_a = Isometry3::identity();
        let hit = intersects(&plain, &pose_a, other, &pose_b).unwrap();
        hits += hit as usize;
        assert_eq!(hit, intersects(&hulled, &pose_a, other, &pose_b).unwrap());
        assert_eq!(hit, intersects(other, &pose_b, &hulled, &pose_a).unwrap());
        colliding_features(&plain, &pose_a, other, &pose_b, &mut fa).unwrap();
        colliding_features(&hulled, &pose_a, other, &pose_b, &mut fb).unwrap();
        assert_eq!(fa, fb);
        for tol in [1e-4, 0.01, 0.05] {
            assert_eq!(
                within_distance(&plain, &pose_a, other, &pose_b, tol).unwrap(),
                within_distance(&hulled, &pose_a, other, &pose_b, tol).unwrap(),
            );
        }
    }
    assert!(
        hits > 30 && hits < 570,
        "poses should mix contact and free: {hits}"
    );
}
