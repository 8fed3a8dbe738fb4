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
//! contact" / "not closer than the bound" early (the tests are in [`crate::query::early_out`]),
//! never for a reported distance or contact, so answers do not change.
//!
//! Units and frames: metres; parts are given in the mesh's own frame (the frame of its
//! vertices), and placed in the world by the mesh shape's pose.

use nalgebra::Point3;
use parry3d_f64::shape::SharedShape;

use crate::adapter;
use crate::mesh::TriangleMesh;
use crate::obb::GroupBox;

/// Triangles per part aimed at.
const TRIANGLES_PER_PART: usize = 256;
/// Most parts per mesh.
const MAX_PARTS: usize = 16;

/// One convex part of a cover: the hull of a group of the mesh's triangles.
#[derive(Clone, Debug)]
pub(crate) struct Part {
    /// The convex hull of the group's vertices, mesh frame.
    pub hull: SharedShape,
    /// Centre of a sphere holding the part, mesh frame \[m\].
    pub center: Point3<f64>,
    /// Radius of that sphere \[m\].
    pub radius: f64,
    /// The OBB-tree node box of the group, mesh frame (it holds the hull too).
    pub obb: GroupBox,
}

/// A convex cover of a triangle mesh: convex parts, in the mesh frame, whose union contains
/// every triangle (see the module documentation).
#[derive(Clone, Debug)]
pub struct ConvexCover {
    parts: Vec<Part>,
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

    /// The parts, mesh frame.
    pub(crate) fn parts(&self) -> &[Part] {
        &self.parts
    }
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
