//! Errors of model loading.

use std::path::PathBuf;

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
