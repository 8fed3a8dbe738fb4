//! The five queries between two shapes, each at a world pose (FCL's set): collision,
//! distance, tolerance verification, continuous collision and contact information.
//!
//! Dispatch: convex–convex pairs go to parry; pairs with a mesh walk our own trees (the
//! mesh's AABB tree against the convex shape's box, or the two meshes' OBB trees against each
//! other for mesh–mesh), after the conservative early outs of [`early_out`].

pub mod collision;
pub mod contact;
pub mod continuous;
pub mod distance;
pub mod early_out;
pub mod tolerance;

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::{SharedShape, Triangle};

use crate::adapter;
use crate::bvh::Aabb;
use crate::error::{check_pose, Result};
use crate::shape::Shape;

/// Checks both poses of a pair query.
pub(crate) fn check_poses(pose_a: &Isometry3<f64>, pose_b: &Isometry3<f64>) -> Result<()> {
    check_pose(pose_a, "pose of shape A")?;
    check_pose(pose_b, "pose of shape B")
}

/// parry's contact query between `g1` at `pos1` and `g2` at `pos2`. parry's EPA panics on a
/// degenerate simplex (an index past its face list); that panic is a failed query like any
/// other, reported as `Unsupported` so that each caller takes its own fallback.
pub(crate) fn parry_contact(
    pos1: &Pose,
    g1: &dyn parry3d_f64::shape::Shape,
    pos2: &Pose,
    g2: &dyn parry3d_f64::shape::Shape,
) -> std::result::Result<Option<parry3d_f64::query::Contact>, parry3d_f64::query::Unsupported> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        parry3d_f64::query::contact(pos1, g1, pos2, g2, 0.0)
    }))
    .unwrap_or(Err(parry3d_f64::query::Unsupported))
}

/// parry triangle from three points in the mesh frame.
#[inline]
pub(crate) fn parry_triangle(t: &[Point3<f64>; 3]) -> Triangle {
    Triangle::new(
        adapter::to_vector(&t[0]),
        adapter::to_vector(&t[1]),
        adapter::to_vector(&t[2]),
    )
}

/// A convex shape expressed in a mesh's frame: parry shape, its parry pose there, and its box.
pub(crate) struct ConvexInMesh<'a> {
    pub shape: &'a SharedShape,
    pub pose: Pose,
    pub aabb: Aabb,
}

/// Puts convex `shape` at `pose_convex` into the frame of a mesh at `pose_mesh`.
#[inline]
pub(crate) fn convex_in_mesh<'a>(
    shape: &'a Shape,
    pose_convex: &Isometry3<f64>,
    pose_mesh: &Isometry3<f64>,
) -> Option<ConvexInMesh<'a>> {
    let rel = pose_mesh.inv_mul(pose_convex);
    let (s, pose) = shape.parry(&rel)?;
    Some(ConvexInMesh {
        shape: s,
        pose,
        aabb: shape.local_aabb().transformed(&rel),
    })
}
