//! Collision shapes: primitives (box, sphere, capsule, cylinder), convex hulls and triangle
//! meshes. Capsules and cylinders lie along their local z axis, as in URDF and MotionBenchMaker.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::SharedShape;

use crate::adapter;
use crate::bvh::Aabb;
use crate::convex_cover::ConvexCover;
use crate::error::{check_positive, CollisionError, Result};
use crate::mesh::TriangleMesh;

/// What a [`Shape`] is.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum ShapeKind {
    /// Box centred on the origin.
    Box {
        /// Half extents along x, y, z \[m\].
        half_extents: Vector3<f64>,
    },
    /// Sphere centred on the origin.
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// Capsule along z, centred on the origin.
    Capsule {
        /// Radius \[m\].
        radius: f64,
        /// Half the length of the axis segment, without the caps \[m\].
        half_length: f64,
    },
    /// Cylinder along z, centred on the origin.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Half the length \[m\].
        half_length: f64,
    },
    /// Convex hull of points (solid).
    ConvexHull {
        /// The hull's vertices \[m\].
        points: Vec<Point3<f64>>,
    },
    /// Triangle mesh (a surface).
    Mesh(Arc<TriangleMesh>),
}

/// A shape in its own frame, with what the queries need precomputed.
#[derive(Clone, Debug)]
pub struct Shape {
    kind: ShapeKind,
    /// parry's version of a convex shape (`None` for meshes, which use our own tree).
    convex: Option<SharedShape>,
    /// Pose of parry's shape in our shape frame (turns parry's y-axis cylinder onto z).
    convex_offset: Option<Isometry3<f64>>,
    /// For meshes built with [`Shape::mesh_with_hull`]: the convex hull of the vertices, which
    /// contains the mesh, for conservative early-outs (never for a reported answer).
    hull: Option<SharedShape>,
    /// For meshes built with [`Shape::mesh_with_cover`]: a convex cover with more than one
    /// part, for a finer conservative early-out after the hull's.
    cover: Option<Arc<ConvexCover>>,
    local_aabb: Aabb,
    bounding_radius: f64,
}

impl Shape {
    /// Box with half extents \[m\] (all finite and positive).
    pub fn cuboid(half_extents: Vector3<f64>) -> Result<Self> {
        check_positive(half_extents.x, "box half extent x")?;
        check_positive(half_extents.y, "box half extent y")?;
        check_positive(half_extents.z, "box half extent z")?;
        Ok(Self::convex_shape(
            ShapeKind::Box { half_extents },
            SharedShape::cuboid(half_extents.x, half_extents.y, half_extents.z),
            None,
            Aabb::from_center(Point3::origin(), half_extents),
            half_extents.norm(),
        ))
    }

    /// Sphere of radius \[m\].
    pub fn sphere(radius: f64) -> Result<Self> {
        check_positive(radius, "sphere radius")?;
        Ok(Self::convex_shape(
            ShapeKind::Sphere { radius },
            SharedShape::ball(radius),
            None,
            Aabb::from_center(Point3::origin(), Vector3::repeat(radius)),
            radius,
        ))
    }

    /// Capsule along z: `radius` \[m\] and `length` \[m\] of the axis segment between the cap
    /// centres (URDF's `<capsule length>`).
    pub fn capsule(radius: f64, length: f64) -> Result<Self> {
        check_positive(radius, "capsule radius")?;
        check_positive(length, "capsule length")?;
        let h = length / 2.0;
        Ok(Self::convex_shape(
            ShapeKind::Capsule {
                radius,
                half_length: h,
            },
            SharedShape::capsule_z(h, radius),
            None,
            Aabb::from_center(Point3::origin(), Vector3::new(radius, radius, h + radius)),
            h + radius,
        ))
    }

    /// Cylinder along z of `radius` \[m\] and total `length` \[m\].
    pub fn cylinder(radius: f64, length: f64) -> Result<Self> {
        check_positive(radius, "cylinder radius")?;
        check_positive(length, "cylinder length")?;
        let h = length / 2.0;
        // parry's cylinder is along y: rotate +90° about x to put y onto z.
        let offset = Isometry3::from_parts(
            nalgebra::Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        );
        Ok(Self::convex_shape(
            ShapeKind::Cylinder {
                radius,
                half_length: h,
            },
            SharedShape::cylinder(h, radius),
            Some(offset),
            Aabb::from_center(Point3::origin(), Vector3::new(radius, radius, h)),
            (radius * radius + h * h).sqrt(),
        ))
    }

    /// Convex hull of points \[m\] (at least 4, not coplanar).
    pub fn convex_hull(points: &[Point3<f64>]) -> Result<Self> {
        let degenerate = CollisionError::DegenerateHull {
            points: points.len(),
        };
        if points.len() < 4
            || !points
                .iter()
                .all(|p| p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(degenerate);
        }
        let pts: Vec<_> = points.iter().map(adapter::to_vector).collect();
        let hull = SharedShape::convex_hull(&pts).ok_or(degenerate)?;
        let mut aabb = Aabb::empty();
        points.iter().for_each(|p| aabb.include(p));
        let r = points.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
        Ok(Self::convex_shape(
            ShapeKind::ConvexHull {
                points: points.to_vec(),
            },
            hull,
            None,
            aabb,
            r,
        ))
    }

    /// Convex hull of a mesh's vertices.
    pub fn convex_hull_of(mesh: &TriangleMesh) -> Result<Self> {
        Self::convex_hull(mesh.vertices())
    }

    /// Triangle mesh.
    pub fn mesh(mesh: Arc<TriangleMesh>) -> Self {
        Self {
            local_aabb: mesh.local_aabb(),
            bounding_radius: mesh.bounding_radius(),
            kind: ShapeKind::Mesh(mesh),
            convex: None,
            convex_offset: None,
            hull: None,
            cover: None,
        }
    }

    /// Triangle mesh with the convex hull of its vertices computed once and kept: queries
    /// against it first test the hull (which contains the mesh), and answer "no contact" /
    /// "not closer than the bound" without walking the triangles when the hull is provably
    /// farther than that. Answers are unchanged: only the exact mesh is ever reported. Robot
    /// link meshes are built this way. A flat mesh (no 3-D hull) gets no hull.
    pub fn mesh_with_hull(mesh: Arc<TriangleMesh>) -> Self {
        let points: Vec<_> = mesh.vertices().iter().map(adapter::to_vector).collect();
        Self {
            hull: SharedShape::convex_hull(&points),
            ..Self::mesh(mesh)
        }
    }

    /// [`Shape::mesh_with_hull`] plus a convex cover of the mesh ([`ConvexCover`]: the
    /// convex hulls of a few groups of triangles, whose union contains the mesh), computed once
    /// and kept: when the hulls of a pair overlap, queries then test the cover's parts and
    /// answer "no contact" / "not closer than the bound" when every part pair is provably
    /// farther than that, still without walking the triangles. Answers are unchanged. Robot
    /// link meshes are built this way. Meshes small enough for a one-part cover (under 512
    /// triangles) keep the hull only.
    pub fn mesh_with_cover(mesh: Arc<TriangleMesh>) -> Self {
        let cover = ConvexCover::build(&mesh)
            .filter(|c| c.len() > 1)
            .map(Arc::new);
        Self {
            cover,
            ..Self::mesh_with_hull(mesh)
        }
    }

    fn convex_shape(
        kind: ShapeKind,
        convex: SharedShape,
        convex_offset: Option<Isometry3<f64>>,
        local_aabb: Aabb,
        bounding_radius: f64,
    ) -> Self {
        Self {
            kind,
            convex: Some(convex),
            convex_offset,
            hull: None,
            cover: None,
            local_aabb,
            bounding_radius,
        }
    }

    /// What the shape is.
    pub fn kind(&self) -> &ShapeKind {
        &self.kind
    }

    /// Bounding box in the shape frame \[m\].
    pub fn local_aabb(&self) -> Aabb {
        self.local_aabb
    }

    /// Largest distance of a point of the shape from its frame origin \[m\].
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// Whether the shape is a convex solid (signed distance and penetration depth apply).
    pub fn is_convex(&self) -> bool {
        self.convex.is_some()
    }

    /// The mesh, for mesh shapes.
    pub(crate) fn as_mesh(&self) -> Option<&TriangleMesh> {
        match &self.kind {
            ShapeKind::Mesh(m) => Some(m),
            _ => None,
        }
    }

    /// Whether a convex hull is cached (meshes built with [`Shape::mesh_with_hull`]).
    pub fn has_hull(&self) -> bool {
        self.hull.is_some()
    }

    /// The cached convex cover (meshes built with [`Shape::mesh_with_cover`], more than one
    /// part).
    pub fn cover(&self) -> Option<&ConvexCover> {
        self.cover.as_deref()
    }

    /// A convex parry shape containing this one, with its pose, for a shape at `pose`: the
    /// shape itself when convex, a mesh's cached hull, `None` for a mesh without one.
    #[inline]
    pub(crate) fn convex_bound(&self, pose: &Isometry3<f64>) -> Option<(&SharedShape, Pose)> {
        match &self.hull {
            Some(h) => Some((h, adapter::to_pose(pose))),
            None => self.parry(pose),
        }
    }

    /// parry's convex shape and its pose, for a shape at `pose`.
    #[inline]
    pub(crate) fn parry(&self, pose: &Isometry3<f64>) -> Option<(&SharedShape, Pose)> {
        let shape = self.convex.as_ref()?;
        Some(match &self.convex_offset {
            Some(off) => (shape, adapter::to_pose(&(pose * off))),
            None => (shape, adapter::to_pose(pose)),
        })
    }
}
