//! The five queries between two shapes, each at a world pose (FCL's set): collision,
//! distance, tolerance verification, continuous collision and contact information.
//!
//! Dispatch: convex–convex pairs go to parry; pairs with a mesh walk our own trees (the
//! mesh's AABB tree against the convex shape's box, or the two meshes' OBB trees against each
//! other for mesh–mesh).

pub mod collision;
pub mod contact;
pub mod continuous;
pub mod distance;
pub mod tolerance;

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{SharedShape, Triangle};

use crate::adapter;
use crate::bvh::Aabb;
use crate::convex_cover::OtherSide;
use crate::error::{check_pose, Result};
use crate::shape::Shape;

/// Checks both poses of a pair query.
pub(crate) fn check_poses(pose_a: &Isometry3<f64>, pose_b: &Isometry3<f64>) -> Result<()> {
    check_pose(pose_a, "pose of shape A")?;
    check_pose(pose_b, "pose of shape B")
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

/// Slack \[m\] added to the gap in [`hulls_apart`], so that the rounding of the hull
/// construction and of GJK can never turn a contact into an early-out.
const HULL_SLACK: f64 = 1e-6;

/// Whether a pair that involves a mesh with a cached convex hull is provably farther apart
/// than `gap` \[m\] (≥ 0) through convex bounds (the hull for such a mesh, the shape itself when
/// convex): the mesh lies inside its hull, so hulls farther apart than `gap` mean the shapes
/// are too. `false` when there is no such bound or it proves nothing. Poses are world frame.
#[inline]
pub(crate) fn hulls_apart(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    gap: f64,
) -> bool {
    if !(a.has_hull() || b.has_hull()) {
        return false;
    }
    let (Some((sa, pa)), Some((sb, pb))) = (a.convex_bound(pose_a), b.convex_bound(pose_b)) else {
        return false;
    };
    matches!(
        query::closest_points(&pa, &**sa, &pb, &**sb, gap + HULL_SLACK),
        Ok(ClosestPoints::Disjoint)
    )
}

/// Whether a pair that involves a mesh with a cached convex cover is provably farther apart
/// than `gap` \[m\] (≥ 0) through the cover's parts: every part of one cover against every part
/// of the other, or against the other side's convex bound (its hull, or the shape itself when
/// convex). The second-level early out after [`hulls_apart`], for pairs whose hulls overlap;
/// the parts contain the mesh, so this never changes an answer. Poses are world frame.
#[inline]
pub(crate) fn covers_apart(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    gap: f64,
) -> bool {
    match (a.cover(), b.cover()) {
        (None, None) => false,
        (Some(ca), Some(cb)) => ca.apart(pose_a, OtherSide::Cover(cb, pose_b), gap),
        (Some(ca), None) => convex_side(b, pose_b).is_some_and(|o| ca.apart(pose_a, o, gap)),
        (None, Some(cb)) => convex_side(a, pose_a).is_some_and(|o| cb.apart(pose_b, o, gap)),
    }
}

/// Shape `s` at `pose` as the convex side of a cover test (`None` for a mesh without hull).
#[inline]
fn convex_side<'a>(s: &'a Shape, pose: &Isometry3<f64>) -> Option<OtherSide<'a>> {
    let (shape, p) = s.convex_bound(pose)?;
    Some(OtherSide::Convex {
        shape,
        pose: p,
        center: Point3::from(pose.translation.vector),
        radius: s.bounding_radius(),
    })
}
