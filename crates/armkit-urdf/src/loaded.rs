//! What a loader returns: the model and what it noticed on the way.

use std::fmt;
use std::path::PathBuf;

use armkit::Model;

use crate::LoadError;

/// A model loaded from a file, with the loader's warnings.
#[derive(Clone, Debug)]
pub struct LoadedModel {
    /// The model.
    pub model: Model,
    /// What the loader accepted but a user should know, in the order it was met.
    pub warnings: Vec<LoadWarning>,
}

impl LoadedModel {
    /// A model without warnings (presets, DH tables).
    pub fn new(model: Model) -> Self {
        Self {
            model,
            warnings: Vec::new(),
        }
    }

    /// Fails with [`LoadError::MeshNotFound`] for the first collision mesh that was not found:
    /// call it before building collision geometry. Kinematics and dynamics need no meshes.
    pub fn require_collision_meshes(&self) -> Result<(), LoadError> {
        for w in &self.warnings {
            if let LoadWarning::MeshNotFound {
                link,
                filename,
                tried,
                collision: true,
            } = w
            {
                return Err(LoadError::MeshNotFound {
                    link: link.clone(),
                    filename: filename.clone(),
                    tried: tried.clone(),
                });
            }
        }
        Ok(())
    }
}

/// Something the loader accepted but a user should know.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum LoadWarning {
    /// A mesh was found under none of the paths its URI resolves to; the model's geometry keeps
    /// the first of them.
    MeshNotFound {
        /// The link whose geometry names the mesh.
        link: String,
        /// The `filename` attribute as written.
        filename: String,
        /// Every path tried, in order.
        tried: Vec<PathBuf>,
        /// Whether it is collision geometry (else visual).
        collision: bool,
    },
    /// A link's inertia is not physically consistent (not positive semi-definite, or its
    /// principal moments violate the triangle inequality); it is kept as given, as pinocchio
    /// keeps it.
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// A `<mimic>` joint, loaded as an independent joint (pinocchio's default).
    MimicIndependent {
        /// The mimic joint.
        joint: String,
        /// The joint it follows in the URDF.
        mimicked: String,
    },
}

impl fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadWarning::MeshNotFound {
                link,
                filename,
                tried,
                collision,
            } => {
                let tried: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
                write!(
                    f,
                    "link '{link}': {} mesh '{filename}' not found (tried {})",
                    if *collision { "collision" } else { "visual" },
                    tried.join(", ")
                )
            }
            LoadWarning::NonPhysicalInertia { link, reason } => {
                write!(f, "link '{link}': {reason} (kept as given)")
            }
            LoadWarning::MimicIndependent { joint, mimicked } => {
                write!(
                    f,
                    "mimic joint {joint} follows {mimicked} (loaded as independent)"
                )
            }
        }
    }
}
