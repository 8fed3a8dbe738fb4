//! Conservative early outs of the pair queries: proofs that two shapes are farther apart than
//! a gap, through convex bounds that contain them (a mesh's convex hull, then the parts of its
//! convex cover, [`crate::convex_cover`]). A proof never changes an answer: it only lets
//! collision answer "no contact" and distance skip a pair that cannot beat its bound.
//!
//! Every test adds a slack of 1e-6 m to the gap, so that the rounding of the hull
//! construction and of GJK can never turn a contact into an early out. Poses are world frame,
//! gaps in metres.

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::SharedShape;

use crate::adapter;
use crate::convex_cover::ConvexCover;
use crate::obb::{boxes_apart, GroupBox};
use crate::shape::Shape;

/// Slack \[m\] added to every gap (see the module documentation).
const SLACK: f64 = 1e-6;

/// Whether a pair that involves a mesh with a cached convex hull is provably farther apart
/// than `gap` \[m\] (≥ 0) through convex bounds (the hull for such a mesh, the shape itself when
/// convex): the mesh lies inside its hull, so hulls farther apart than `gap` mean the shapes
/// are too. `false` when there is no such bound or it proves nothing.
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
        query::closest_points(&pa, &**sa, &pb, &**sb, gap + SLACK),
        Ok(ClosestPoints::Disjoint)
    )
}

/// Whether a pair that involves a mesh with a cached convex cover is provably farther apart
/// than `gap` \[m\] (≥ 0) through the cover's parts: every part of one cover against every part
/// of the other, or against the other side's convex bound (its hull, or the shape itself when
/// convex). The second-level early out after [`hulls_apart`], for pairs whose hulls overlap;
/// the parts contain the mesh, so this never changes an answer.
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
        (Some(ca), Some(cb)) => cover_apart(ca, pose_a, OtherSide::Cover(cb, pose_b), gap),
        (Some(ca), None) => convex_side(b, pose_b).is_some_and(|o| cover_apart(ca, pose_a, o, gap)),
        (None, Some(cb)) => convex_side(a, pose_a).is_some_and(|o| cover_apart(cb, pose_b, o, gap)),
    }
}

/// Whether `a` at `pose_a` and `b` at `pose_b` (world frame) are provably farther apart than
/// `gap` \[m\] (≥ 0) through the convex cover of at least one of them ([`Shape::cover`]; the
/// other side's hull or convex shape otherwise): the test the queries run after the hull test.
/// `false` when neither has a cover or it proves nothing; `true` implies the shapes are
/// farther apart than `gap`.
pub fn proves_apart(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    gap: f64,
) -> bool {
    covers_apart(a, pose_a, b, pose_b, gap.max(0.0))
}

/// The other side of a cover test.
enum OtherSide<'a> {
    /// Another mesh's cover at its world pose.
    Cover(&'a ConvexCover, &'a Isometry3<f64>),
    /// A convex set (a shape or a hull) at a parry pose, inside the sphere of `radius` \[m\]
    /// about `center` (world frame).
    Convex {
        shape: &'a SharedShape,
        pose: Pose,
        center: Point3<f64>,
        radius: f64,
    },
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

/// A convex bound of one side of a pair at its world pose: a part or a whole convex shape.
struct Bound<'a> {
    shape: &'a SharedShape,
    pose: Pose,
    /// Bounding sphere centre, world frame \[m\], and radius \[m\].
    center: Point3<f64>,
    radius: f64,
    /// For a part: its group's box and the mesh's world pose.
    obb: Option<(&'a GroupBox, &'a Isometry3<f64>)>,
}

/// Calls `f` on each part of `cover` at `pose` (the mesh's world pose) until it returns
/// `false`.
#[inline]
fn part_bounds<'a>(
    cover: &'a ConvexCover,
    pose: &'a Isometry3<f64>,
    mut f: impl FnMut(&Bound<'a>) -> bool,
) -> bool {
    let p = adapter::to_pose(pose);
    cover.parts().iter().all(|part| {
        f(&Bound {
            shape: &part.hull,
            pose: p,
            center: pose * part.center,
            radius: part.radius,
            obb: Some((&part.obb, pose)),
        })
    })
}

/// Whether the mesh covered by `cover` at `pose` is provably farther than `gap` \[m\] (≥ 0)
/// from `other` (a convex set, or the mesh another cover covers): every part pair is farther
/// apart than `gap` (bounding spheres first, then, for two parts, the groups' boxes, then GJK
/// on the hulls, with [`SLACK`]). Allocation-free.
#[inline]
fn cover_apart(cover: &ConvexCover, pose: &Isometry3<f64>, other: OtherSide, gap: f64) -> bool {
    let margin = gap + SLACK;
    let pair = |a: &Bound, b: &Bound| {
        let reach = a.radius + b.radius + margin;
        (a.center - b.center).norm_squared() > reach * reach
            || matches!((a.obb, b.obb), (Some((ba, pa)), Some((bb, pb))) if boxes_apart(ba, pa, bb, pb, margin))
            || matches!(
                query::closest_points(&a.pose, &**a.shape, &b.pose, &**b.shape, margin),
                Ok(ClosestPoints::Disjoint)
            )
    };
    match other {
        OtherSide::Cover(other_cover, other_pose) => part_bounds(cover, pose, |a| {
            part_bounds(other_cover, other_pose, |b| pair(a, b))
        }),
        OtherSide::Convex {
            shape,
            pose: other_pose,
            center,
            radius,
        } => {
            let b = Bound {
                shape,
                pose: other_pose,
                center,
                radius,
                obb: None,
            };
            part_bounds(cover, pose, |a| pair(a, &b))
        }
    }
}
