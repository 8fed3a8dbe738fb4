//! Collision detection for armkit: shapes (primitives, convex hulls, triangle meshes), scenes of
//! named objects, robot link geometry posed from forward kinematics, and FCL's five queries
//! (collision, distance, tolerance, continuous collision, contacts) between two shapes and
//! between a robot configuration and a scene.
//!
//! Units are SI (metres, radians); poses are `nalgebra::Isometry3<f64>` of a shape's frame in
//! the world frame. parry3d-f64 answers convex–convex pairs; meshes use this crate's own
//! trees: an AABB tree against convex shapes and OBB trees (Gottschalk et al. 1996) with a
//! two-tree traversal in the meshes' relative frame for mesh–mesh pairs.

mod adapter;
pub mod bvh;
pub mod convex_cover;
pub mod error;
pub mod mesh;
mod obb;
pub mod primitive;
pub mod query;
pub mod robot;
pub mod scene;
pub mod shape;
pub mod sphere_robot;
mod triangle;
pub mod wire;

pub use bvh::Aabb;
pub use convex_cover::ConvexCover;
pub use error::{CollisionError, Result};
pub use mesh::TriangleMesh;
pub use query::collision::{colliding_features, intersects, FeaturePair};
pub use query::contact::{contacts, Contact};
pub use query::continuous::{time_of_contact, ContinuousOptions, PoseMotion};
pub use query::distance::{distance, DistanceResult};
pub use query::tolerance::within_distance;
pub use robot::{CollisionElement, GeometrySpec, LinkShape, RobotGeometry};
pub use scene::{Scene, SceneObject};
pub use shape::{Shape, ShapeKind};
pub use sphere_robot::{SphereRobot, SphereScene};
