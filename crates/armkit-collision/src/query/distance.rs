//! Distance query: minimum distance with the two closest points; signed (negative
//! penetration depth) when both shapes are convex solids.

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::closest_points::closest_points_support_map_support_map;
use parry3d_f64::query::{self, ClosestPoints};

use super::early_out::{covers_apart, hulls_apart};
use super::{check_poses, convex_in_mesh, parry_contact, parry_triangle};
use crate::adapter;
use crate::error::{CollisionError, Result};
use crate::mesh::TriangleMesh;
use crate::obb::ObbTree;
use crate::shape::{Shape, ShapeKind};
use crate::triangle;

/// Result of a distance query, in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceResult {
    /// Distance \[m\]. For two convex solids that overlap it is minus the penetration depth;
    /// when a mesh (a surface) is involved it is 0 on contact.
    pub distance: f64,
    /// Closest point on shape A, world frame \[m\] (deepest point when penetrating).
    pub point_a: Point3<f64>,
    /// Closest point on shape B, world frame \[m\].
    pub point_b: Point3<f64>,
}

/// Minimum distance between `a` at `pose_a` and `b` at `pose_b` (world frame) with the
/// closest points.
pub fn distance(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
) -> Result<DistanceResult> {
    check_poses(pose_a, pose_b)?;
    // Any finite bound would do as a start; an infinite one prunes nothing and finds the minimum.
    distance_below(a, pose_a, b, pose_b, f64::INFINITY, f64::NEG_INFINITY)?
        .ok_or(CollisionError::Unsupported { query: "distance" })
}

/// The distance if it is below `upper`, else `None`. The search stops early once a distance
/// `<= stop` is found (the result is then some distance `<= stop`, not necessarily the
/// minimum). Poses are assumed finite.
pub(crate) fn distance_below(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    upper: f64,
    stop: f64,
) -> Result<Option<DistanceResult>> {
    if upper.is_finite()
        && (hulls_apart(a, pose_a, b, pose_b, upper) || covers_apart(a, pose_a, b, pose_b, upper))
    {
        return Ok(None);
    }
    match (a.as_mesh(), b.as_mesh()) {
        (None, None) => convex_convex(a, pose_a, b, pose_b, upper),
        (Some(m), None) => Ok(mesh_convex(m, pose_a, b, pose_b, upper, stop)),
        (None, Some(m)) => {
            Ok(
                mesh_convex(m, pose_b, a, pose_a, upper, stop).map(|r| DistanceResult {
                    distance: r.distance,
                    point_a: r.point_b,
                    point_b: r.point_a,
                }),
            )
        }
        (Some(ma), Some(mb)) => Ok(mesh_mesh(ma, pose_a, mb, pose_b, upper, stop)),
    }
}

fn convex_convex(
    a: &Shape,
    pose_a: &Isometry3<f64>,
    b: &Shape,
    pose_b: &Isometry3<f64>,
    upper: f64,
) -> Result<Option<DistanceResult>> {
    let unsupported = CollisionError::Unsupported { query: "distance" };
    let (Some((sa, pa)), Some((sb, pb))) = (a.parry(pose_a), b.parry(pose_b)) else {
        return Err(unsupported);
    };
    let margin = if upper.is_finite() { upper } else { f64::MAX };
    match query::closest_points(&pa, &**sa, &pb, &**sb, margin).map_err(|_| unsupported)? {
        ClosestPoints::WithinMargin(p, q) => {
            let d = (p - q).length();
            Ok((d < upper).then(|| DistanceResult {
                distance: d,
                point_a: adapter::to_point(p),
                point_b: adapter::to_point(q),
            }))
        }
        ClosestPoints::Intersecting => {
            let c = parry_contact(&pa, &**sa, &pb, &**sb)
                .map_err(|_| CollisionError::Unsupported { query: "distance" })?;
            Ok(Some(match c {
                Some(c) => DistanceResult {
                    distance: c.dist.min(0.0),
                    point_a: adapter::to_point(c.point1),
                    point_b: adapter::to_point(c.point2),
                },
                None => {
                    let p = adapter::to_point(pa.translation);
                    DistanceResult {
                        distance: 0.0,
                        point_a: p,
                        point_b: p,
                    }
                }
            }))
        }
        ClosestPoints::Disjoint => Ok(None),
    }
}

fn mesh_convex(
    mesh: &TriangleMesh,
    pose_mesh: &Isometry3<f64>,
    shape: &Shape,
    pose_shape: &Isometry3<f64>,
    upper: f64,
    stop: f64,
) -> Option<DistanceResult> {
    let c = convex_in_mesh(shape, pose_shape, pose_mesh)?;
    // parry's dedicated triangle–cuboid closest points can return a far pair for axis-aligned
    // boxes (seen against FCL on the UR5's ee_link box); polyhedra go through plain GJK.
    let polyhedral = matches!(
        shape.kind(),
        ShapeKind::Box { .. } | ShapeKind::ConvexHull { .. }
    );
    let support = c.shape.as_support_map().filter(|_| polyhedral);
    let mut found: Option<(f64, Point3<f64>, Point3<f64>)> = None;
    mesh.bvh().min_distance(&c.aabb, upper, stop, |i, best| {
        let t = parry_triangle(&mesh.triangle(i));
        let margin = if best.is_finite() { best } else { f64::MAX };
        let result = match support {
            Some(sm) => Ok(
                match closest_points_support_map_support_map(&c.pose, &t, sm, margin) {
                    ClosestPoints::WithinMargin(p, q) => ClosestPoints::WithinMargin(p, c.pose * q),
                    other => other,
                },
            ),
            None => query::closest_points(&Pose::IDENTITY, &t, &c.pose, &**c.shape, margin),
        };
        match result {
            Ok(ClosestPoints::WithinMargin(p, q)) => {
                let d = (p - q).length();
                if d < best {
                    found = Some((d, adapter::to_point(p), adapter::to_point(q)));
                }
                d
            }
            Ok(ClosestPoints::Intersecting) => {
                let p = parry_contact(&Pose::IDENTITY, &t, &c.pose, &**c.shape)
                    .ok()
                    .flatten()
                    .map_or(t.a, |k| k.point1);
                found = Some((0.0, adapter::to_point(p), adapter::to_point(p)));
                0.0
            }
            _ => best,
        }
    });
    found.map(|(d, p, q)| DistanceResult {
        distance: d,
        point_a: pose_mesh * p,
        point_b: pose_mesh * q,
    })
}

fn mesh_mesh(
    ma: &TriangleMesh,
    pose_a: &Isometry3<f64>,
    mb: &TriangleMesh,
    pose_b: &Isometry3<f64>,
    upper: f64,
    stop: f64,
) -> Option<DistanceResult> {
    let b_in_a = pose_a.inv_mul(pose_b);
    let mut found: Option<(f64, Point3<f64>, Point3<f64>)> = None;
    ObbTree::min_pair_distance(ma.obb(), mb.obb(), &b_in_a, upper, stop, |i, j, best| {
        let ta = ma.triangle(i);
        let tb = mb.triangle(j).map(|p| b_in_a * p);
        match triangle::distance_below(&ta, &tb, best) {
            Some((d, p, q)) => {
                found = Some((d, p, q));
                d
            }
            None => best,
        }
    });
    found.map(|(d, p, q)| DistanceResult {
        distance: d,
        point_a: pose_a * p,
        point_b: pose_a * q,
    })
}
