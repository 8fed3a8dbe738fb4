//! Loading armkit models from files: URDF (with `package://` resolution, chain extraction and
//! joint locking) and DH tables in TOML, plus one entry point, [`load_robot`], that also accepts
//! the built-in preset names.

mod dh_file;
mod error;
mod loaded;
mod urdf;
mod xml;

pub use dh_file::{load_dh_toml, parse_dh_toml};
pub use error::LoadError;
pub use loaded::{LoadWarning, LoadedModel};
pub use urdf::{load_urdf, parse_urdf, ros_package_path, UrdfOptions};

use std::path::Path;

/// Loads a robot from a preset name, a `.urdf` file or a `.toml` DH file (a `.xacro` file is
/// refused with [`LoadError::Xacro`]).
pub fn load_robot(spec: &str, options: &UrdfOptions) -> Result<LoadedModel, LoadError> {
    let lower = spec.to_ascii_lowercase();
    if lower.ends_with(".urdf") || lower.ends_with(".xml") || lower.ends_with(".xacro") {
        load_urdf(Path::new(spec), options)
    } else if lower.ends_with(".toml") {
        load_dh_toml(Path::new(spec)).map(LoadedModel::new)
    } else {
        armkit::model::presets::preset(spec)
            .map(LoadedModel::new)
            .map_err(LoadError::Model)
    }
}
