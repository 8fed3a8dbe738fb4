//! Mesh files: STL (ASCII and binary), Wavefront OBJ, COLLADA. A mesh that loads is also
//! queried (convex hull, a collision and a distance against a box), since the loader's output
//! feeds the trees the queries walk.

use std::path::Path;
use std::sync::Arc;

use armkit_collision::{distance, intersects, Shape, TriangleMesh};
use nalgebra::{Isometry3, Vector3};

use crate::input::Bytes;

/// Loads `data` as a mesh named `name` (its extension picks the format); the first byte picks
/// a scale.
fn mesh(data: &[u8], name: &str) {
    let mut b = Bytes::new(data);
    let scale = match b.u8() {
        0 => Vector3::new(0.001, 0.001, 0.001),
        1 => Vector3::new(1.0, -1.0, 1.0),
        2 => Vector3::new(1e300, 1.0, 1e-300),
        _ => Vector3::repeat(1.0),
    };
    let Ok(m) = TriangleMesh::from_slice(b.rest(), Path::new(name), scale) else {
        return;
    };
    let m = Arc::new(m);
    let _ = Shape::convex_hull_of(&m);
    let shape = Shape::mesh_with_hull(m);
    if let Ok(cube) = Shape::cuboid(Vector3::repeat(0.05)) {
        let at = Isometry3::translation(0.02, 0.0, 0.0);
        let _ = intersects(&shape, &Isometry3::identity(), &cube, &at);
        let _ = distance(&shape, &Isometry3::identity(), &cube, &at);
    }
}

/// An STL file, ASCII or binary.
pub fn mesh_stl(data: &[u8]) {
    mesh(data, "fuzz.stl");
}

/// A Wavefront OBJ file.
pub fn mesh_obj(data: &[u8]) {
    mesh(data, "fuzz.obj");
}

/// A COLLADA file.
pub fn mesh_dae(data: &[u8]) {
    mesh(data, "fuzz.dae");
}
