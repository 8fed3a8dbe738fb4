//! Triangle meshes: loading (STL, OBJ, DAE through mesh-loader), duplicate-vertex merging,
//! URDF scale, vertex-clustering decimation (for display), and the per-mesh trees used by mesh
//! queries: an AABB tree (mesh against convex shapes) and an OBB tree (mesh against mesh), both
//! built once per mesh.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Point3, Vector3};

use crate::bvh::{Aabb, Bvh};
use crate::error::{CollisionError, Result};
use crate::obb::ObbTree;

/// An indexed triangle mesh in its own frame \[m\], with its AABB and OBB trees over triangles.
///
/// Meshes are surfaces: like FCL, a query reports contact when the surfaces touch, not when one
/// mesh lies wholly inside another's closed volume.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    bvh: Bvh,
    obb: ObbTree,
    bounding_radius: f64,
}

/// A positive scale and a mesh format armkit reads (by the extension of `path`).
fn check_request(path: &Path, scale: &Vector3<f64>) -> Result<()> {
    for (what, s) in [
        ("mesh scale x", scale.x),
        ("mesh scale y", scale.y),
        ("mesh scale z", scale.z),
    ] {
        crate::error::check_positive(s, what)?;
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("stl" | "obj" | "dae")) {
        return Err(CollisionError::UnsupportedMeshFormat {
            path: path.to_owned(),
        });
    }
    Ok(())
}

impl TriangleMesh {
    /// Builds a mesh from vertices \[m\] and triangles (vertex indices, counter-clockwise seen
    /// from outside). Triangles that repeat a vertex index are dropped. `source_name` names the
    /// mesh in errors.
    pub fn new(
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
        source_name: &str,
    ) -> Result<Self> {
        for (index, v) in vertices.iter().enumerate() {
            if !v.coords.iter().all(|c| c.is_finite()) {
                return Err(CollisionError::NonFiniteVertex {
                    source_name: source_name.to_owned(),
                    index,
                });
            }
        }
        let mut kept = Vec::with_capacity(triangles.len());
        for (triangle, t) in triangles.into_iter().enumerate() {
            if let Some(&vertex) = t.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(CollisionError::BadTriangleIndex {
                    source_name: source_name.to_owned(),
                    triangle,
                    vertex,
                    vertex_count: vertices.len(),
                });
            }
            if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                kept.push(t);
            }
        }
        if kept.is_empty() {
            return Err(CollisionError::EmptyMesh {
                source_name: source_name.to_owned(),
            });
        }
        let aabbs: Vec<Aabb> = kept
            .iter()
            .map(|t| {
                let mut b = Aabb::empty();
                t.iter().for_each(|&i| b.include(&vertices[i as usize]));
                b
            })
            .collect();
        let bvh = Bvh::build(&aabbs);
        let obb = ObbTree::build(&vertices, &kept);
        let bounding_radius = vertices.iter().map(|v| v.coords.norm()).fold(0.0, f64::max);
        Ok(Self {
            vertices,
            triangles: kept,
            bvh,
            obb,
            bounding_radius,
        })
    }

    /// Loads an STL, OBJ or COLLADA (.dae) file, merges all its meshes and duplicate vertices,
    /// and multiplies coordinates by `scale` (the URDF `<mesh scale>`, per axis).
    pub fn load(path: &Path, scale: Vector3<f64>) -> Result<Self> {
        check_request(path, &scale)?;
        let bytes = std::fs::read(path).map_err(|source| CollisionError::MeshLoad {
            path: path.to_owned(),
            source,
        })?;
        Self::from_slice(&bytes, path, scale)
    }

    /// [`TriangleMesh::load`] of a file's bytes; `path` names the mesh and its extension the
    /// format. Only geometry is read: no other file (an OBJ's material library) is opened.
    pub fn from_slice(bytes: &[u8], path: &Path, scale: Vector3<f64>) -> Result<Self> {
        check_request(path, &scale)?;
        let no_other_files =
            |_: &Path| -> std::io::Result<Vec<u8>> { Err(std::io::ErrorKind::NotFound.into()) };
        // mesh-loader's COLLADA reader panics on some malformed documents (indices past its
        // inputs, `todo!` for unsupported primitives): a load error like any other.
        let loaded = std::panic::catch_unwind(|| {
            mesh_loader::Loader::default()
                .merge_meshes(true)
                .load_from_slice_with_reader(bytes, path, no_other_files)
        })
        .unwrap_or_else(|_| Err(std::io::Error::other("the mesh reader failed on this file")))
        .map_err(|source| CollisionError::MeshLoad {
            path: path.to_owned(),
            source,
        })?;
        let mut index_of: HashMap<[u32; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        let name = path.display().to_string();
        for m in &loaded.meshes {
            let mut remap = Vec::with_capacity(m.vertices.len());
            for v in &m.vertices {
                let key = [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()];
                let next = vertices.len() as u32;
                let id = *index_of.entry(key).or_insert_with(|| {
                    vertices.push(Point3::new(
                        f64::from(v[0]) * scale.x,
                        f64::from(v[1]) * scale.y,
                        f64::from(v[2]) * scale.z,
                    ));
                    next
                });
                remap.push(id);
            }
            for f in &m.faces {
                let mut t = [0u32; 3];
                for k in 0..3 {
                    t[k] = *remap
                        .get(f[k] as usize)
                        .ok_or(CollisionError::BadTriangleIndex {
                            source_name: name.clone(),
                            triangle: triangles.len(),
                            vertex: f[k],
                            vertex_count: m.vertices.len(),
                        })?;
                }
                triangles.push(t);
            }
        }
        Self::new(vertices, triangles, &name)
    }

    /// Vertices in the mesh frame \[m\].
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// Triangles as vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Largest distance of a vertex from the mesh origin \[m\].
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// Bounding box in the mesh frame \[m\].
    pub fn local_aabb(&self) -> Aabb {
        self.bvh.root_aabb()
    }

    /// The three corners of triangle `i` in the mesh frame \[m\].
    #[inline]
    pub(crate) fn triangle(&self, i: u32) -> [Point3<f64>; 3] {
        let t = self.triangles[i as usize];
        [
            self.vertices[t[0] as usize],
            self.vertices[t[1] as usize],
            self.vertices[t[2] as usize],
        ]
    }

    /// The mesh with at most `max_triangles` triangles, by vertex clustering on the coarsest
    /// grid needed (cells from 1e-6 of the bounding-box diagonal up, doubling): vertices in one
    /// cell become their mean and triangles that collapse are dropped. Vertices \[m\] and
    /// triangles as in [`Self::vertices`] and [`Self::triangles`].
    pub fn decimated(&self, max_triangles: usize) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let aabb = self.local_aabb();
        let diagonal = (aabb.max - aabb.min).norm().max(1e-9);
        let mut cell = diagonal * 1e-6;
        loop {
            let (v, t) = cluster(&self.vertices, &self.triangles, &aabb.min, cell);
            if t.len() <= max_triangles {
                return (v, t);
            }
            cell *= 2.0;
        }
    }

    pub(crate) fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    pub(crate) fn obb(&self) -> &ObbTree {
        &self.obb
    }
}

/// Vertex clustering on a grid of `cell` \[m\] from `origin`: vertices in one cell become their
/// mean, and triangles that collapse are dropped.
fn cluster(
    vertices: &[Point3<f64>],
    triangles: &[[u32; 3]],
    origin: &Point3<f64>,
    cell: f64,
) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut index_of: HashMap<[i64; 3], u32> = HashMap::new();
    let mut sums: Vec<(Vector3<f64>, f64)> = Vec::new();
    let remap: Vec<u32> = vertices
        .iter()
        .map(|v| {
            let key = ((v - origin) / cell).map(|x| x.floor() as i64);
            let id = *index_of.entry([key.x, key.y, key.z]).or_insert_with(|| {
                sums.push((Vector3::zeros(), 0.0));
                (sums.len() - 1) as u32
            });
            sums[id as usize].0 += v.coords;
            sums[id as usize].1 += 1.0;
            id
        })
        .collect();
    let kept = triangles
        .iter()
        .map(|t| t.map(|k| remap[k as usize]))
        .filter(|[a, b, c]| a != b && b != c && a != c)
        .collect();
    let vertices = sums.into_iter().map(|(s, n)| Point3::from(s / n)).collect();
    (vertices, kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clustering_decimates_a_dense_grid() {
        let n = 200;
        let vertices: Vec<Point3<f64>> = (0..n * n)
            .map(|k| Point3::new((k % n) as f64, (k / n) as f64, 0.0))
            .collect();
        let mut triangles = Vec::new();
        for y in 0..n - 1 {
            for x in 0..n - 1 {
                let k = (y * n + x) as u32;
                let n = n as u32;
                triangles.push([k, k + 1, k + n]);
                triangles.push([k + 1, k + n + 1, k + n]);
            }
        }
        let (v, t) = cluster(&vertices, &triangles, &Point3::origin(), 4.0);
        assert_eq!(v.len(), 50 * 50);
        assert!(t.len() < triangles.len() / 10 && !t.is_empty());
        let mesh = TriangleMesh::new(vertices, triangles, "grid").unwrap();
        let (_, t) = mesh.decimated(1000);
        assert!(t.len() <= 1000 && !t.is_empty());
    }
}
