//! The collision queries between two shapes with arbitrary sizes and poses: intersection,
//! colliding features, contacts, distance, distance tolerance and time of contact.

use std::sync::{Arc, OnceLock};

use armkit_collision::{
    colliding_features, contacts, distance, intersects, time_of_contact, within_distance,
    ContinuousOptions, PoseMotion, Shape, TriangleMesh,
};
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::fixtures;
use crate::input::Bytes;

/// Meshes of the fixtures (a box, a ball, a capsule), loaded once.
fn meshes() -> &'static [Arc<TriangleMesh>] {
    static MESHES: OnceLock<Vec<Arc<TriangleMesh>>> = OnceLock::new();
    MESHES.get_or_init(|| {
        ["box12.stl", "ball80.stl", "capsule.stl"]
            .iter()
            .map(|f| {
                let path = fixtures().join("meshes").join(f);
                Arc::new(TriangleMesh::load(&path, Vector3::repeat(1.0)).expect("fixture mesh"))
            })
            .collect()
    })
}

/// A shape of floats from the input (`None` where the constructor refused them).
fn shape(b: &mut Bytes) -> Option<Shape> {
    let mesh = |b: &mut Bytes| meshes()[b.choose(meshes().len())].clone();
    match b.choose(8) {
        0 => Shape::sphere(b.f64()).ok(),
        1 => Shape::cuboid(Vector3::new(b.f64(), b.f64(), b.f64())).ok(),
        2 => Shape::capsule(b.f64(), b.f64()).ok(),
        3 => Shape::cylinder(b.f64(), b.f64()).ok(),
        4 => {
            let n = b.choose(9);
            let points: Vec<Point3<f64>> = (0..n)
                .map(|_| Point3::new(b.f64(), b.f64(), b.f64()))
                .collect();
            Shape::convex_hull(&points).ok()
        }
        5 => Some(Shape::mesh(mesh(b))),
        6 => Some(Shape::mesh_with_hull(mesh(b))),
        _ => Some(Shape::mesh_with_cover(mesh(b))),
    }
}

/// A pose of floats: a translation and a quaternion normalised by nalgebra (not finite when
/// the floats are not, or for a zero quaternion).
fn pose(b: &mut Bytes) -> Isometry3<f64> {
    let t = Translation3::new(b.f64(), b.f64(), b.f64());
    let q = Quaternion::new(b.f64(), b.f64(), b.f64(), b.f64());
    Isometry3::from_parts(t, UnitQuaternion::new_normalize(q))
}

/// Every query on one pair of shapes.
pub fn collision(data: &[u8]) {
    let mut b = Bytes::new(data);
    let (Some(sa), Some(sb)) = (shape(&mut b), shape(&mut b)) else {
        return;
    };
    let (pa, pb) = (pose(&mut b), pose(&mut b));
    let _ = intersects(&sa, &pa, &sb, &pb);
    let _ = colliding_features(&sa, &pa, &sb, &pb, &mut Vec::new());
    let _ = contacts(&sa, &pa, &sb, &pb, &mut Vec::new());
    let _ = distance(&sa, &pa, &sb, &pb);
    let _ = within_distance(&sa, &pa, &sb, &pb, b.f64());
    let motion = PoseMotion {
        start: pa,
        end: pose(&mut b),
    };
    let options = ContinuousOptions {
        tolerance: b.f64(),
        max_iterations: usize::from(b.u16() % 1000),
    };
    let _ = time_of_contact(&sa, &motion, &sb, &pb, &options);
}
