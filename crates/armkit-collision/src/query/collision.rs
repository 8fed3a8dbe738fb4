//! Collision query: do two shapes touch, and which features do.

use nalgebra::Isometry3;
use parry3d_f64::math::Pose;
use parry3d_f64::query;

use super::early_out::{covers_apart, hulls_apart};
use super::{check_poses, convex_in_mesh, parry_triangle};
use crate::error::{CollisionError, Result};
use crate::mesh::TriangleMesh;
use crate::obb::ObbTree;
use crate::shape::Shape;
use crate::triangle;

/// A colliding pair of features: the triangle index on each side that is a mesh, `None` on a
/// side that is a primitive or convex hull.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FeaturePair {
    /// Triangle of shape A (mesh only).
    pub triangle_a: Option<u32>,
    /// Triangle of shape B (mesh only).
    pub triangle_b: Option<u32>,
}

/// Whether shape `a` at `pose_a` and `b` at `pose_b` (world frame) touch or overlap.
/// Stops at the first contact found.
pub fn intersects(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
) -> Result<bool> {
    check_poses(pose_a, pose_b)?;
    visit(a, pose_a, b, pose_b, &mut |_| true)
}

/// Every colliding feature pair, written into `out` (cleared first); returns whether there is
/// at least one. Reuse `out` across calls to avoid allocating.
pub fn colliding_features(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    out: &mut Vec<FeaturePair>,
) -> Result<bool> {
    check_poses(pose_a, pose_b)?;
    out.clear();
    visit(a, pose_a, b, pose_b, &mut |p| {
        out.push(p);
        false
    })?;
    Ok(!out.is_empty())
}

/// Calls `f` on colliding feature pairs until it returns `true`; returns whether it did.
/// Poses are assumed finite.
pub(crate) fn visit(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    f: &mut dyn FnMut(FeaturePair) -> bool,
) -> Result<bool> {
    if hulls_apart(a, pose_a, b, pose_b, 0.0) || covers_apart(a, pose_a, b, pose_b, 0.0) {
        return Ok(false);
    }
    match (a.as_mesh(), b.as_mesh()) {
        (None, None) => {
            let (Some((sa, pa)), Some((sb, pb))) = (a.parry(pose_a), b.parry(pose_b)) else {
                return Err(CollisionError::Unsupported { query: "collision" });
            };
            let hit = query::intersection_test(&pa, &**sa, &pb, &**sb)
                .map_err(|_| CollisionError::Unsupported { query: "collision" })?
                .intersecting;
            Ok(hit
                && f(FeaturePair {
                    triangle_a: None,
                    triangle_b: None,
                }))
        }
        (Some(m), None) => Ok(mesh_convex(m, pose_a, b, pose_b, &mut |i| {
            f(FeaturePair {
                triangle_a: Some(i),
                triangle_b: None,
            })
        })),
        (None, Some(m)) => Ok(mesh_convex(m, pose_b, a, pose_a, &mut |i| {
            f(FeaturePair {
                triangle_a: None,
                triangle_b: Some(i),
            })
        })),
        (Some(ma), Some(mb)) => Ok(mesh_mesh(ma, pose_a, mb, pose_b, &mut |i, j| {
            f(FeaturePair {
                triangle_a: Some(i),
                triangle_b: Some(j),
            })
        })),
    }
}

/// Triangles of `mesh` touching convex `shape`; `f` returns `true` to stop.
fn mesh_convex(
    mesh: &TriangleMesh,
    pose_mesh: &Isometry3<f64>,
    shape: &Shape,
    pose_shape: &Isometry3<f64>,
    f: &mut dyn FnMut(u32) -> bool,
) -> bool {
    let Some(c) = convex_in_mesh(shape, pose_shape, pose_mesh) else {
        return false;
    };
    mesh.bvh().any_overlap(&c.aabb, |i| {
        let t = parry_triangle(&mesh.triangle(i));
        let hit = query::intersection_test(&Pose::IDENTITY, &t, &c.pose, &**c.shape)
            .is_ok_and(|r| r.intersecting);
        hit && f(i)
    })
}

/// Triangle pairs of two meshes that touch (two-tree OBB traversal); `f` returns `true` to stop.
fn mesh_mesh(
    ma: &TriangleMesh,
    pose_a: &Isometry3<f64>,
    mb: &TriangleMesh,
    pose_b: &Isometry3<f64>,
    f: &mut dyn FnMut(u32, u32) -> bool,
) -> bool {
    let b_in_a = pose_a.inv_mul(pose_b);
    ObbTree::any_pair_overlap(ma.obb(), mb.obb(), &b_in_a, |i, j| {
        let ta = ma.triangle(i);
        let tb = mb.triangle(j).map(|p| b_in_a * p);
        triangle::intersection_point(&ta, &tb).is_some() && f(i, j)
    })
}
