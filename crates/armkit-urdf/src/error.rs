//! Errors of model loading.

use std::path::{Path, PathBuf};

/// What can go wrong while loading a model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The URDF is not well-formed XML or does not follow the URDF schema.
    #[error("malformed URDF: {0}")]
    UrdfSyntax(String),
    /// The URDF describes no link at all (`<robot name="x"/>`).
    #[error("URDF robot '{robot}' has no links")]
    NoLinks {
        /// The robot's `name` attribute (empty when absent).
        robot: String,
    },
    /// The file is a xacro macro file, not a URDF.
    #[error("{} is a xacro file, not a URDF: expand it first with `xacro {} > {}`", .path.display(), .path.display(), expanded_name(.path))]
    Xacro {
        /// The file.
        path: PathBuf,
    },
    /// A mesh that collision geometry needs was found under none of the paths its URI resolves
    /// to.
    #[error("link '{link}': mesh '{filename}' not found (tried {})", list(.tried))]
    MeshNotFound {
        /// The link whose geometry names the mesh.
        link: String,
        /// The `filename` attribute as written in the URDF.
        filename: String,
        /// Every path tried, in order.
        tried: Vec<PathBuf>,
    },
    /// The URDF is well-formed but does not describe a valid tree.
    #[error("invalid URDF: {0}")]
    UrdfStructure(String),
    /// A joint type armkit does not model.
    #[error("joint '{joint}' has unsupported type {kind} (supported: revolute, continuous, prismatic, fixed)")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A `<mimic>` joint is left in the model.
    #[error("joint '{joint}' mimics '{mimicked}': mimic joints are not supported; drop it with --tip or fix it with --lock {joint}")]
    Mimic {
        /// The mimic joint.
        joint: String,
        /// The joint it follows.
        mimicked: String,
    },
    /// The TOML DH file is malformed.
    #[error("malformed DH file: {0}")]
    DhSyntax(String),
    /// The model built from the file is invalid.
    #[error(transparent)]
    Model(#[from] armkit::Error),
}

/// `robot.urdf.xacro` → `robot.urdf`, `robot.xacro` → `robot.urdf`.
fn expanded_name(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = name.strip_suffix(".xacro").unwrap_or(&name);
    let stem = stem.strip_suffix(".urdf").unwrap_or(stem);
    format!("{}.urdf", if stem.is_empty() { "robot" } else { stem })
}

fn list(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
