//! Convex covers of triangle meshes: a few convex hulls whose union contains the mesh, built
//! once per robot link mesh and used as a second, finer conservative early out after the
//! mesh's single convex hull.
//!
//! Construction: the mesh's triangles are partitioned into spatially compact groups, the
//! triangles under each node of one level of the mesh's OBB tree (Gottschalk, Lin & Manocha,
//! "OBBTree", SIGGRAPH 1996; the level with at least `triangles / 256` nodes, at most 16, so a
//! few thousand triangles give 8–16 parts and meshes under 512 triangles one part), and each
//! group is replaced by the exact convex hull of its vertices (parry's quickhull). This is the
//! cover side of approximate convex decomposition (e.g. Lien & Amato, "Approximate convex
//! decomposition of polyhedra", 2007; V-HACD), without the approximation: every triangle lies
//! inside the hull of its group, so the union of the parts contains the whole surface.
//!
//! Hence the cover is **conservative**: if every pair of parts of two covers (or a part and a
//! convex shape) is farther apart than `gap`, so are the meshes; the minimum over part pairs of
//! the convex distance is a lower bound on the mesh distance. It is used only to answer "no
//! contact" / "not closer than the bound" early (see `ConvexCover::apart`), never for a
//! reported distance or contact, so answers do not change.
//!
//! Units and frames: metres; parts are given in the mesh's own frame (the frame of its
//! vertices), and placed in the world by the mesh shape's pose.

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::SharedShape;

use crate::adapter;
use crate::mesh::TriangleMesh;
use crate::obb::{boxes_apart, GroupBox};
use crate::shape::Shape;

/// Slack \[m\] added to every gap, as for the single hull: rounding in the hull construction and
/// in GJK can never turn a contact into an early out.
const SLACK: f64 = 1e-6;
/// Triangles per part aimed at.
const TRIANGLES_PER_PART: usize = 256;
/// Most parts per mesh.
const MAX_PARTS: usize = 16;

/// One convex part of a cover: the hull of a group of the mesh's triangles.
#[derive(Clone, Debug)]
struct Part {
    /// The convex hull of the group's vertices, mesh frame.
    hull: SharedShape,
    /// Centre of a sphere holding the part, mesh frame \[m\].
    center: Point3<f64>,
    /// Radius of that sphere \[m\].
    radius: f64,
    /// The OBB-tree node box of the group, mesh frame (it holds the hull too).
    obb: GroupBox,
}

/// A convex cover of a triangle mesh: convex parts, in the mesh frame, whose union contains
/// every triangle (see the module documentation).
#[derive(Clone, Debug)]
pub struct ConvexCover {
    parts: Vec<Part>,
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

impl ConvexCover {
    /// The cover of `mesh`: `triangles / 256` parts (at least 1, at most 16, rounded up to a
    /// level of the OBB tree). `None` when some group is flat (no 3-D hull) at every level
    /// down to the whole mesh.
    pub fn build(mesh: &TriangleMesh) -> Option<Self> {
        let want = (mesh.triangles().len() / TRIANGLES_PER_PART).clamp(1, MAX_PARTS);
        let mut target = want;
        loop {
            if let Some(c) = Self::from_groups(mesh, &mesh.obb().groups(target)) {
                return Some(c);
            }
            if target == 1 {
                return None;
            }
            target /= 2;
        }
    }

    /// The hull of each group's vertices; `None` if one is degenerate.
    fn from_groups(mesh: &TriangleMesh, groups: &[(GroupBox, Vec<u32>)]) -> Option<Self> {
        let v = mesh.vertices();
        let mut parts = Vec::with_capacity(groups.len());
        for (obb, g) in groups {
            let mut idx: Vec<u32> = g
                .iter()
                .flat_map(|&t| mesh.triangles()[t as usize])
                .collect();
            idx.sort_unstable();
            idx.dedup();
            let points: Vec<_> = idx
                .iter()
                .map(|&i| adapter::to_vector(&v[i as usize]))
                .collect();
            let hull = SharedShape::convex_hull(&points)?;
            let (mut lo, mut hi) = (v[idx[0] as usize], v[idx[0] as usize]);
            for &i in &idx {
                lo = lo.inf(&v[i as usize]);
                hi = hi.sup(&v[i as usize]);
            }
            let center = nalgebra::center(&lo, &hi);
            let radius = idx
                .iter()
                .map(|&i| (v[i as usize] - center).norm())
                .fold(0.0, f64::max);
            parts.push(Part {
                hull,
                center,
                radius,
                obb: *obb,
            });
        }
        Some(Self { parts })
    }

    /// Number of convex parts.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Whether the cover has no parts (never, for a built cover).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The parts' convex hulls, mesh frame.
    pub fn hulls(&self) -> impl Iterator<Item = &SharedShape> {
        self.parts.iter().map(|p| &p.hull)
    }

    /// Calls `f` on each part at `pose` (the mesh's world pose) until it returns `false`.
    #[inline]
    fn bounds<'a>(
        &'a self,
        pose: &'a Isometry3<f64>,
        mut f: impl FnMut(&Bound<'a>) -> bool,
    ) -> bool {
        let p = adapter::to_pose(pose);
        self.parts.iter().all(|part| {
            f(&Bound {
                shape: &part.hull,
                pose: p,
                center: pose * part.center,
                radius: part.radius,
                obb: Some((&part.obb, pose)),
            })
        })
    }

    /// Whether the mesh covered by `self` at `pose` is provably farther than `gap` \[m\] (≥ 0)
    /// from the convex set `other` (a parry shape at parry pose `other_pose`, inside the sphere
    /// of `other_radius` \[m\] about `other_center`, world frame) or, with `other_cover`, from
    /// the mesh that cover covers: every part pair is farther apart than `gap` (bounding
    /// spheres first, then GJK with [`SLACK`]). Allocation-free.
    #[inline]
    pub(crate) fn apart(&self, pose: &Isometry3<f64>, other: OtherSide, gap: f64) -> bool {
        let margin = gap + SLACK;
        // Bounding spheres, then (two parts) the groups' boxes, then GJK on the hulls.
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
            OtherSide::Cover(cover, other_pose) => {
                self.bounds(pose, |a| cover.bounds(other_pose, |b| pair(a, b)))
            }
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
                self.bounds(pose, |a| pair(a, &b))
            }
        }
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
    crate::query::covers_apart(a, pose_a, b, pose_b, gap.max(0.0))
}

/// The other side of a cover test.
pub(crate) enum OtherSide<'a> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn ur5_mesh(name: &str) -> TriangleMesh {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/ur5/collision")
            .join(name);
        TriangleMesh::load(&dir, nalgebra::Vector3::repeat(1.0)).unwrap()
    }

    /// Every vertex, and all three corners of every triangle together, lie inside or on one
    /// part's hull (within 1e-9 m), so the union of the parts contains the mesh; meshes of a
    /// few thousand triangles get several parts, small ones one.
    #[test]
    fn cover_contains_every_vertex_and_triangle() {
        let fix = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
        let mut names: Vec<String> = std::fs::read_dir(fix.join("ur5/collision"))
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.ends_with(".stl"))
            .collect();
        names.sort();
        assert!(names.len() >= 6);
        let mut meshes: Vec<(String, TriangleMesh)> =
            names.iter().map(|n| (n.clone(), ur5_mesh(n))).collect();
        for f in ["torus1k.stl", "torus10k.stl", "ball80.stl"] {
            meshes.push((
                f.to_owned(),
                TriangleMesh::load(&fix.join("meshes").join(f), nalgebra::Vector3::repeat(1.0))
                    .unwrap(),
            ));
        }
        let mut multi = 0;
        for (name, mesh) in &meshes {
            let cover = ConvexCover::build(mesh).unwrap();
            let n = mesh.triangles().len();
            if n < 2 * TRIANGLES_PER_PART {
                assert_eq!(cover.len(), 1, "{name}");
            } else {
                assert!(cover.len() >= 2 && cover.len() <= MAX_PARTS, "{name}");
                multi += 1;
            }
            // Signed distance of a point to a part's hull (negative inside) [m].
            let depth = |h: &SharedShape, p: &Point3<f64>| {
                let proj = h.project_local_point(adapter::to_vector(p), true);
                let d = (adapter::to_point(proj.point) - p).norm();
                if proj.is_inside {
                    -d
                } else {
                    d
                }
            };
            let v = mesh.vertices();
            for (k, t) in mesh.triangles().iter().enumerate() {
                let held = cover
                    .hulls()
                    .any(|h| t.iter().all(|&i| depth(h, &v[i as usize]) <= 1e-9));
                assert!(held, "{name}: triangle {k} in no part");
            }
            for (k, p) in v.iter().enumerate() {
                let d = cover
                    .hulls()
                    .map(|h| depth(h, p))
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= 1e-9, "{name}: vertex {k} {d} m outside every part");
            }
        }
        assert!(multi >= 4, "several meshes with more than one part");
    }
}
