//! Errors of the collision crate.

use std::path::PathBuf;

/// Everything that can go wrong when building geometry or running a query.
///
/// Input a user can reach (files, JSON, poses, joint vectors) never panics: it ends here.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// The mesh file could not be read or parsed.
    #[error("cannot load mesh {path}: {source}")]
    MeshLoad {
        /// File that failed.
        path: PathBuf,
        /// Underlying reader error.
        #[source]
        source: std::io::Error,
    },
    /// The mesh file's extension is none of stl, obj, dae.
    #[error("mesh {path}: unsupported format (expected .stl, .obj or .dae)")]
    UnsupportedMeshFormat {
        /// File that failed.
        path: PathBuf,
    },
    /// The mesh has no (non-degenerate) triangle.
    #[error("mesh {source_name} has no triangles")]
    EmptyMesh {
        /// File name or description of the mesh.
        source_name: String,
    },
    /// A mesh vertex coordinate is NaN or infinite.
    #[error("mesh {source_name}: vertex {index} is not finite")]
    NonFiniteVertex {
        /// File name or description of the mesh.
        source_name: String,
        /// Index of the offending vertex.
        index: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("mesh {source_name}: triangle {triangle} refers to vertex {vertex}, but there are {vertex_count} vertices")]
    BadTriangleIndex {
        /// File name or description of the mesh.
        source_name: String,
        /// Index of the triangle.
        triangle: usize,
        /// Vertex index it refers to.
        vertex: u32,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// A pose (or a point, a direction) has a NaN or infinite component.
    #[error("{what} is not finite")]
    NonFinitePose {
        /// Which pose.
        what: String,
    },
    /// A dimension (radius, length, half extent, scale, tolerance) is not finite and positive.
    #[error("{what} must be finite and positive, got {value}")]
    InvalidDimension {
        /// Which dimension.
        what: &'static str,
        /// Value given.
        value: f64,
    },
    /// A convex hull could not be built (fewer than 4 points, or all coplanar).
    #[error("convex hull of {points} points is degenerate")]
    DegenerateHull {
        /// Number of input points.
        points: usize,
    },
    /// A scene or case file is not valid JSON of the expected shape.
    #[error("invalid scene JSON: {source}")]
    SceneJson {
        /// Parser error.
        #[source]
        source: serde_json::Error,
    },
    /// A scene object with this name already exists.
    #[error("scene object {name:?} already exists")]
    DuplicateObject {
        /// Object name.
        name: String,
    },
    /// No scene object has this name.
    #[error("no scene object named {name:?}")]
    UnknownObject {
        /// Object name.
        name: String,
    },
    /// The SRDF could not be parsed.
    #[error("invalid SRDF: {message}")]
    Srdf {
        /// What was wrong.
        message: String,
    },
    /// An SRDF or attachment names a link the robot does not have.
    #[error("unknown link {name:?}")]
    UnknownLink {
        /// Link name.
        name: String,
    },
    /// A link index is out of range.
    #[error("link index {link} out of range: the robot has {link_count} links")]
    LinkOutOfRange {
        /// Index given.
        link: usize,
        /// Number of links.
        link_count: usize,
    },
    /// A slice has the wrong length (link poses, joint vectors, bounds).
    #[error("{what}: expected {expected} entries, got {got}")]
    LengthMismatch {
        /// Which slice.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A value in a joint vector is NaN or infinite.
    #[error("joint value {index} is not finite")]
    NonFiniteJoint {
        /// Joint index.
        index: usize,
    },
    /// parry does not support this shape pair for this query.
    #[error("unsupported shape pair for {query}")]
    Unsupported {
        /// Query name.
        query: &'static str,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, CollisionError>;

/// Checks that an isometry is finite; `what` names it in the error.
pub(crate) fn check_pose(pose: &nalgebra::Isometry3<f64>, what: &str) -> Result<()> {
    let t = &pose.translation.vector;
    let q = pose.rotation.quaternion();
    if t.iter().all(|v| v.is_finite()) && q.coords.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(CollisionError::NonFinitePose {
            what: what.to_owned(),
        })
    }
}

/// Checks that a dimension is finite and strictly positive.
pub(crate) fn check_positive(value: f64, what: &'static str) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CollisionError::InvalidDimension { what, value })
    }
}
