//! Loading armkit models from files: URDF (with `package://` resolution, chain extraction and
//! joint locking) and DH tables in TOML, plus one entry point, [`load_robot`], that also accepts
//! the built-in preset names.

mod dh_file;
mod error;
mod urdf;

pub use dh_file::{load_dh_toml, parse_dh_toml};
pub use error::LoadError;
pub use urdf::{load_urdf, parse_urdf, UrdfOptions};

use std::path::Path;

use armkit::Model;

/// Loads a robot from a preset name, a `.urdf` file or a `.toml` DH file.
pub fn load_robot(spec: &str, options: &UrdfOptions) -> Result<Model, LoadError> {
    let lower = spec.to_ascii_lowercase();
    if lower.ends_with(".urdf") || lower.ends_with(".xml") {
        load_urdf(Path::new(spec), options)
    } else if lower.ends_with(".toml") {
        load_dh_toml(Path::new(spec))
    } else {
        armkit::model::presets::preset(spec).map_err(LoadError::Model)
    }
}
