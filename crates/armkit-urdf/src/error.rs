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
    #[error("{}", xacro_message(.path.as_deref()))]
    Xacro {
        /// The file (`None` for URDF text given directly).
        path: Option<PathBuf>,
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
    /// The joints to lock name a joint the URDF does not have.
    #[error("the joints to lock name unknown joint '{joint}'")]
    UnknownLockedJoint {
        /// The joint.
        joint: String,
    },
    /// The tip names a link the URDF does not have.
    #[error("the tip names unknown link '{link}'")]
    UnknownTipLink {
        /// The link.
        link: String,
    },
    /// The TOML DH file is malformed.
    #[error("malformed DH file: {0}")]
    DhSyntax(String),
    /// The model built from the file is invalid.
    #[error(transparent)]
    Model(#[from] armkit::Error),
}

fn xacro_message(path: Option<&Path>) -> String {
    match path {
        Some(p) => format!(
            "{} is a xacro file, not a URDF: expand it first with `xacro {} > {}`",
            p.display(),
            p.display(),
            expanded_name(p)
        ),
        None => "the text is a xacro file, not a URDF: expand it first with \
                 `xacro robot.urdf.xacro > robot.urdf`"
            .into(),
    }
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
