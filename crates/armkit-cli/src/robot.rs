//! The `--robot` option shared by every command.

use std::path::PathBuf;

use anyhow::Context;
use armkit::model::presets;
use armkit::Model;
use armkit_urdf::{load_robot, ros_package_path, LoadedModel, UrdfOptions};
use serde_json::{json, Value};

/// Which robot to load.
#[derive(clap::Args, Clone, Debug)]
pub struct RobotArgs {
    /// A preset name (see `armkit robots`), a `.urdf` file or a `.toml` DH file.
    #[arg(long, default_value = "ur5e")]
    pub robot: String,
    /// URDF only: keep the chain from the root to this link.
    #[arg(long)]
    pub tip: Option<String>,
    /// URDF only: directory against which `package://NAME/...` paths resolve (as DIR/NAME/...,
    /// then DIR/...); repeatable, tried in order, then the entries of `ROS_PACKAGE_PATH`.
    #[arg(long)]
    pub package_dir: Vec<PathBuf>,
    /// URDF only: joints to fix at zero, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub lock: Vec<String>,
}

impl RobotArgs {
    /// Loads the robot with the loader's warnings.
    pub fn load_with_warnings(&self) -> anyhow::Result<LoadedModel> {
        let mut package_dirs = self.package_dir.clone();
        if let Some(value) = std::env::var_os("ROS_PACKAGE_PATH") {
            package_dirs.extend(ros_package_path(&value));
        }
        let options = UrdfOptions {
            tip: self.tip.clone(),
            lock: self.lock.clone(),
            package_dirs,
        };
        load_robot(&self.robot, &options).with_context(|| format!("loading robot '{}'", self.robot))
    }

    /// Loads the robot for kinematics and dynamics (meshes that are not found do not matter).
    pub fn load(&self) -> anyhow::Result<Model> {
        Ok(self.load_with_warnings()?.model)
    }

    /// Loads the robot for collision checking: every collision mesh must be found.
    pub fn load_with_collision_meshes(&self) -> anyhow::Result<Model> {
        let loaded = self.load_with_warnings()?;
        loaded
            .require_collision_meshes()
            .with_context(|| format!("loading robot '{}'", self.robot))?;
        Ok(loaded.model)
    }
}

/// `armkit robots`.
pub fn list() -> Value {
    Value::from(
        presets::NAMES
            .iter()
            .map(|name| {
                let model = presets::preset(name).expect("presets build");
                json!({
                    "name": name,
                    "dof": model.nv(),
                    "description": presets::describe(name),
                    "inertias": model.has_inertias,
                })
            })
            .collect::<Vec<_>>(),
    )
}

/// Resolves `--frame` (default: the model's tip frame): `NAME` is the body frame where a link
/// and a joint share the name, `joint:NAME` the joint frame.
pub fn frame(model: &Model, name: Option<&str>) -> anyhow::Result<usize> {
    let found = |n: &str| match n.strip_prefix("joint:") {
        Some(joint) => model.joint_frame_id(joint),
        None => model.frame_id(n),
    };
    match name {
        None => Ok(model.tip_frame),
        Some(n) => found(n).map_err(|e| {
            let names: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
            anyhow::anyhow!("{e} (frames: {})", names.join(", "))
        }),
    }
}
