//! Robot link geometry: collision elements attached to links (several per link), posed from a
//! slice of link world poses computed by forward kinematics, with the link pairs excluded from
//! self-collision checking, and attached tools or grasped objects.

pub mod check;
pub mod continuous;
pub mod srdf;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use crate::error::{check_pose, CollisionError, Result};
use crate::mesh::TriangleMesh;
use crate::shape::Shape;

pub use check::{check_report, CheckReport, CollisionPair, PairTarget, RobotState};
pub use continuous::{JointSegmentBound, SegmentWorkspace};
pub use srdf::{parse_disable_collisions, DisabledPair};

/// Geometry of a URDF `<collision>` element.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum GeometrySpec {
    /// Mesh file (STL, OBJ, DAE) with the URDF per-axis `scale`.
    Mesh {
        /// Path of the file (already resolved from `package://`).
        path: PathBuf,
        /// Scale per axis.
        scale: Vector3<f64>,
    },
    /// Box; URDF gives full sizes, this takes half extents \[m\].
    Box {
        /// Half extents \[m\].
        half_extents: Vector3<f64>,
    },
    /// Sphere of radius \[m\].
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// Cylinder along local z.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Total length \[m\].
        length: f64,
    },
    /// Capsule along local z.
    Capsule {
        /// Radius \[m\].
        radius: f64,
        /// Length of the axis segment between the cap centres \[m\].
        length: f64,
    },
}

/// A URDF collision element: geometry at `origin` in the frame of link `link`.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionElement {
    /// Link index (into the link poses slice).
    pub link: usize,
    /// Pose of the geometry in the link frame.
    pub origin: Isometry3<f64>,
    /// The geometry.
    pub geometry: GeometrySpec,
}

/// A built collision element.
#[derive(Clone, Debug)]
pub struct LinkShape {
    /// Link index.
    pub link: usize,
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: Arc<Shape>,
    /// Name of the attached object, `None` for the robot's own geometry.
    pub attached: Option<String>,
}

/// Collision geometry of a robot, independent of how its forward kinematics is computed.
#[derive(Clone, Debug)]
pub struct RobotGeometry {
    link_names: Vec<String>,
    /// Elements sorted by link.
    elements: Vec<LinkShape>,
    /// Per link, the range of its elements.
    link_ranges: Vec<(usize, usize)>,
    /// Per link, radius of a sphere about the link origin holding all its geometry \[m\].
    link_radius: Vec<f64>,
    /// link_count × link_count, `true` where the pair is not checked.
    excluded: Vec<bool>,
    /// Link pairs (a < b) both with geometry and not excluded.
    self_pairs: Vec<(usize, usize)>,
}

impl RobotGeometry {
    /// Robot from link names (index = position in the link poses slice) and built elements.
    pub fn new(link_names: Vec<String>, elements: Vec<LinkShape>) -> Result<Self> {
        let n = link_names.len();
        for e in &elements {
            if e.link >= n {
                return Err(CollisionError::LinkOutOfRange {
                    link: e.link,
                    link_count: n,
                });
            }
            check_pose(&e.origin, &format!("collision origin on link {}", e.link))?;
        }
        let mut r = Self {
            link_names,
            elements,
            link_ranges: Vec::new(),
            link_radius: Vec::new(),
            excluded: vec![false; n * n],
            self_pairs: Vec::new(),
        };
        for i in 0..n {
            r.excluded[i * n + i] = true;
        }
        r.reindex();
        Ok(r)
    }

    /// Robot from URDF-style element descriptions; mesh files are loaded once per
    /// (path, scale), with their trees and their convex hull ([`Shape::mesh_with_hull`]) built
    /// then and shared by every element and query that uses them.
    pub fn from_elements(link_names: Vec<String>, elements: &[CollisionElement]) -> Result<Self> {
        Self::build(link_names, elements, Shape::mesh_with_hull)
    }

    /// [`Self::from_elements`] with each link mesh's convex cover as well
    /// ([`Shape::mesh_with_cover`]), which queries consult after the hull: a second proof that
    /// a pair is apart before the mesh traversal. On the UR5's meshes (446–1176 triangles, 1–4
    /// parts) the cover's convex-distance tests cost more than the traversals they save
    /// (`crates/armkit-collision/benches/README.md`), so it is opt-in.
    pub fn from_elements_with_covers(
        link_names: Vec<String>,
        elements: &[CollisionElement],
    ) -> Result<Self> {
        Self::build(link_names, elements, Shape::mesh_with_cover)
    }

    fn build(
        link_names: Vec<String>,
        elements: &[CollisionElement],
        mesh_shape: fn(Arc<TriangleMesh>) -> Shape,
    ) -> Result<Self> {
        let mut meshes: HashMap<(PathBuf, [u64; 3]), Arc<Shape>> = HashMap::new();
        let mut built = Vec::with_capacity(elements.len());
        for e in elements {
            let shape = match &e.geometry {
                GeometrySpec::Mesh { path, scale } => {
                    let key = (
                        path.clone(),
                        [scale.x.to_bits(), scale.y.to_bits(), scale.z.to_bits()],
                    );
                    match meshes.get(&key) {
                        Some(m) => m.clone(),
                        None => {
                            let mesh = Arc::new(TriangleMesh::load(path, *scale)?);
                            let m = Arc::new(mesh_shape(mesh));
                            meshes.insert(key, m.clone());
                            m
                        }
                    }
                }
                GeometrySpec::Box { half_extents } => Arc::new(Shape::cuboid(*half_extents)?),
                GeometrySpec::Sphere { radius } => Arc::new(Shape::sphere(*radius)?),
                GeometrySpec::Cylinder { radius, length } => {
                    Arc::new(Shape::cylinder(*radius, *length)?)
                }
                GeometrySpec::Capsule { radius, length } => {
                    Arc::new(Shape::capsule(*radius, *length)?)
                }
            };
            built.push(LinkShape {
                link: e.link,
                origin: e.origin,
                shape,
                attached: None,
            });
        }
        Self::new(link_names, built)
    }

    /// Number of links (length of the link poses slice).
    pub fn link_count(&self) -> usize {
        self.link_names.len()
    }

    /// Link names, by index.
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Result<usize> {
        self.link_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| CollisionError::UnknownLink {
                name: name.to_owned(),
            })
    }

    /// All elements, sorted by link.
    pub fn elements(&self) -> &[LinkShape] {
        &self.elements
    }

    /// Radius of a sphere about link `link`'s origin that holds all its geometry \[m\].
    pub fn link_bounding_radius(&self, link: usize) -> f64 {
        self.link_radius.get(link).copied().unwrap_or(0.0)
    }

    /// Whether the pair of links is excluded from self-collision checking.
    pub fn is_excluded(&self, a: usize, b: usize) -> bool {
        let n = self.link_count();
        a >= n || b >= n || self.excluded[a * n + b]
    }

    /// Link pairs that are checked for self-collision (a < b).
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// Excludes one pair of links from self-collision checking.
    pub fn exclude_pair(&mut self, a: usize, b: usize) -> Result<()> {
        let n = self.link_count();
        for link in [a, b] {
            if link >= n {
                return Err(CollisionError::LinkOutOfRange {
                    link,
                    link_count: n,
                });
            }
        }
        self.excluded[a * n + b] = true;
        self.excluded[b * n + a] = true;
        self.reindex();
        Ok(())
    }

    /// Excludes every link paired with its parent (`parent_of[link]`, `None` for the root).
    pub fn exclude_adjacent(&mut self, parent_of: &[Option<usize>]) -> Result<()> {
        if parent_of.len() != self.link_count() {
            return Err(CollisionError::LengthMismatch {
                what: "parent_of",
                expected: self.link_count(),
                got: parent_of.len(),
            });
        }
        for (child, parent) in parent_of.iter().enumerate() {
            if let Some(p) = *parent {
                self.exclude_pair(child, p)?;
            }
        }
        Ok(())
    }

    /// Excludes the SRDF's `disable_collisions` pairs; returns how many were applied. Pairs
    /// naming links this robot does not have are skipped (SRDFs often list gripper links of
    /// other variants); use [`parse_disable_collisions`] to inspect them.
    pub fn exclude_srdf(&mut self, srdf_xml: &str) -> Result<usize> {
        let mut applied = 0;
        for p in parse_disable_collisions(srdf_xml)? {
            if let (Ok(a), Ok(b)) = (self.link_index(&p.link1), self.link_index(&p.link2)) {
                self.exclude_pair(a, b)?;
                applied += 1;
            }
        }
        Ok(applied)
    }

    /// Excludes the pairs that never touch over `samples` configurations: `fk(i, poses)` fills
    /// the link world poses of sample `i` (e.g. a seeded random configuration). Use many
    /// samples (MoveIt's setup uses 10 000+): a pair that touches rarely may be missed.
    /// Returns the pairs excluded.
    pub fn exclude_never_colliding(
        &mut self,
        samples: usize,
        fk: impl FnMut(usize, &mut [Isometry3<f64>]),
    ) -> Result<Vec<(usize, usize)>> {
        self.exclude_sampled(samples, fk, |hits| hits == 0)
    }

    /// Excludes the pairs that touch in every one of `samples` configurations (e.g. a sensor
    /// flange spinning on the axis of the link it sits next to). Returns the pairs excluded.
    pub fn exclude_always_colliding(
        &mut self,
        samples: usize,
        fk: impl FnMut(usize, &mut [Isometry3<f64>]),
    ) -> Result<Vec<(usize, usize)>> {
        self.exclude_sampled(samples, fk, |hits| hits == samples)
    }

    fn exclude_sampled(
        &mut self,
        samples: usize,
        mut fk: impl FnMut(usize, &mut [Isometry3<f64>]),
        exclude: impl Fn(usize) -> bool,
    ) -> Result<Vec<(usize, usize)>> {
        let n = self.link_count();
        let mut poses = vec![Isometry3::identity(); n];
        let mut hits = vec![0usize; self.self_pairs.len()];
        let mut state = RobotState::new(self);
        for s in 0..samples {
            fk(s, &mut poses);
            state.update(self, &poses)?;
            for (k, &(a, b)) in self.self_pairs.iter().enumerate() {
                if state.link_pair_collides(self, a, b) {
                    hits[k] += 1;
                }
            }
        }
        let pairs: Vec<(usize, usize)> = self
            .self_pairs
            .iter()
            .zip(&hits)
            .filter(|(_, &h)| exclude(h))
            .map(|(&p, _)| p)
            .collect();
        for &(a, b) in &pairs {
            self.excluded[a * n + b] = true;
            self.excluded[b * n + a] = true;
        }
        self.reindex();
        Ok(pairs)
    }

    /// Attaches a tool or grasped object to link `link` at `origin` (link frame). It is checked
    /// against the scene and, as part of that link, against the links not excluded with it.
    pub fn attach(
        &mut self,
        link: usize,
        name: &str,
        origin: Isometry3<f64>,
        shape: Arc<Shape>,
    ) -> Result<()> {
        if link >= self.link_count() {
            return Err(CollisionError::LinkOutOfRange {
                link,
                link_count: self.link_count(),
            });
        }
        check_pose(&origin, &format!("origin of attached object {name:?}"))?;
        if self
            .elements
            .iter()
            .any(|e| e.attached.as_deref() == Some(name))
        {
            return Err(CollisionError::DuplicateObject {
                name: name.to_owned(),
            });
        }
        self.elements.push(LinkShape {
            link,
            origin,
            shape,
            attached: Some(name.to_owned()),
        });
        self.reindex();
        Ok(())
    }

    /// Removes an attached object.
    pub fn detach(&mut self, name: &str) -> Result<()> {
        let before = self.elements.len();
        self.elements
            .retain(|e| e.attached.as_deref() != Some(name));
        if self.elements.len() == before {
            return Err(CollisionError::UnknownObject {
                name: name.to_owned(),
            });
        }
        self.reindex();
        Ok(())
    }

    pub(crate) fn link_elements(&self, link: usize) -> std::ops::Range<usize> {
        let (s, e) = self.link_ranges[link];
        s..e
    }

    fn reindex(&mut self) {
        let n = self.link_count();
        self.elements.sort_by_key(|e| e.link);
        self.link_ranges = vec![(0, 0); n];
        self.link_radius = vec![0.0; n];
        let mut i = 0;
        for link in 0..n {
            let s = i;
            while i < self.elements.len() && self.elements[i].link == link {
                let e = &self.elements[i];
                let r = e.origin.translation.vector.norm() + e.shape.bounding_radius();
                self.link_radius[link] = self.link_radius[link].max(r);
                i += 1;
            }
            self.link_ranges[link] = (s, i);
        }
        self.self_pairs.clear();
        for a in 0..n {
            for b in a + 1..n {
                let has = |l: usize| self.link_ranges[l].1 > self.link_ranges[l].0;
                if !self.excluded[a * n + b] && has(a) && has(b) {
                    self.self_pairs.push((a, b));
                }
            }
        }
    }
}
