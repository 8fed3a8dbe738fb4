//! Contact information: contact points, normals and penetration depths.

use nalgebra::{Isometry3, Point3, Vector3};

use super::collision::{visit, FeaturePair};
use super::{check_poses, parry_contact, parry_triangle};
use crate::adapter;
use crate::error::Result;
use crate::shape::Shape;
use crate::triangle;

/// One contact between two shapes, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point \[m\], midway between the deepest points of the two shapes.
    pub point: Point3<f64>,
    /// Unit contact normal, pointing from shape A towards shape B.
    pub normal: Vector3<f64>,
    /// Penetration depth \[m\] (≥ 0; 0 for surfaces that only cross).
    pub depth: f64,
    /// The features in contact (triangle indices for meshes).
    pub features: FeaturePair,
}

/// Every contact between `a` at `pose_a` and `b` at `pose_b` (world frame), one per colliding
/// feature pair, written into `out` (cleared first); returns whether there is any.
pub fn contacts(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    out: &mut Vec<Contact>,
) -> Result<bool> {
    check_poses(pose_a, pose_b)?;
    out.clear();
    visit(a, pose_a, b, pose_b, &mut |features| {
        out.push(feature_contact(a, pose_a, b, pose_b, features));
        false
    })?;
    Ok(!out.is_empty())
}

/// The parry shape and parry pose of one feature (a triangle or the whole convex shape).
fn feature_contact(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    f: FeaturePair,
) -> Contact {
    let tri = |s: &Shape, i: u32| s.as_mesh().map(|m| m.triangle(i));
    let ta = f.triangle_a.and_then(|i| tri(a, i));
    let tb = f.triangle_b.and_then(|i| tri(b, i));
    let pa = adapter::to_pose(pose_a);
    let pb = adapter::to_pose(pose_b);
    let tria = ta.as_ref().map(parry_triangle);
    let trib = tb.as_ref().map(parry_triangle);
    let ca = a.parry(pose_a);
    let cb = b.parry(pose_b);
    let (sa, posa): (&dyn parry3d_f64::shape::Shape, _) = match (&tria, &ca) {
        (Some(t), _) => (t, pa),
        (None, Some((s, p))) => (&***s, *p),
        (None, None) => unreachable_pair(),
    };
    let (sb, posb): (&dyn parry3d_f64::shape::Shape, _) = match (&trib, &cb) {
        (Some(t), _) => (t, pb),
        (None, Some((s, p))) => (&***s, *p),
        (None, None) => unreachable_pair(),
    };
    if let Ok(Some(c)) = parry_contact(&posa, sa, &posb, sb) {
        let p1 = adapter::to_point(c.point1);
        let p2 = adapter::to_point(c.point2);
        return Contact {
            point: nalgebra::center(&p1, &p2),
            normal: adapter::to_na_vector(c.normal1),
            depth: (-c.dist).max(0.0),
            features: f,
        };
    }
    // Flat triangles that merely cross: report the crossing point, depth 0, and the normal of
    // B's triangle (or the direction between centres) oriented from A to B.
    let world = |t: Option<[Point3<f64>; 3]>, pose: &Isometry3<f64>| t.map(|t| t.map(|p| pose * p));
    let wa = world(ta, pose_a);
    let wb = world(tb, pose_b);
    let point = match (&wa, &wb) {
        (Some(x), Some(y)) => triangle::intersection_point(x, y).unwrap_or(x[0]),
        (Some(x), None) | (None, Some(x)) => x[0],
        (None, None) => Point3::from(pose_a.translation.vector),
    };
    let centre_dir = pose_b.translation.vector - pose_a.translation.vector;
    let mut normal = match &wb {
        Some(y) => (y[1] - y[0]).cross(&(y[2] - y[0])),
        None => centre_dir,
    };
    if normal.dot(&centre_dir) < 0.0 {
        normal = -normal;
    }
    let normal = normal.try_normalize(0.0).unwrap_or_else(Vector3::z);
    Contact {
        point,
        normal,
        depth: 0.0,
        features: f,
    }
}

/// A feature is a triangle on mesh sides and the whole shape on convex sides, so one of the
/// two always exists.
fn unreachable_pair() -> ! {
    unreachable!("every shape is either a mesh or convex")
}
