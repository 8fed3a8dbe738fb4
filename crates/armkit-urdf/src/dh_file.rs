//! DH tables in TOML.
//!
//! ```toml
//! name = "my_arm"
//! convention = "modified"        # or "standard"
//! [[joint]]                      # one table per joint, base to tip
//! a = 0.0                        # \[m\]   (modified: a[i-1])
//! alpha = 0.0                    # \[rad\] (modified: alpha[i-1])
//! d = 0.2405                     # \[m\]
//! offset = 0.0                   # \[rad\], optional
//! type = "revolute"              # revolute | continuous | prismatic, optional
//! lower = -3.1                   # position limits, optional (default unbounded)
//! upper = 3.1
//! velocity = 3.14                # [rad/s], optional
//! effort = 150.0                 # [N·m], optional
//! mass = 3.7                     # \[kg\], optional
//! com = [0.0, -0.02, 0.0]        # \[m\] in DH link frame i
//! inertia = [ixx, iyy, izz, ixy, ixz, iyz]   # [kg·m²] about the CoM, link-frame axes
//! radius = 0.05                  # \[m\], optional: collision spheres along the link
//! damping = 0.5                  # [N·m·s/rad], optional: viscous friction
//! friction = 1.2                 # [N·m], optional: Coulomb friction
//! armature = 0.1                 # [kg·m²], optional: reflected rotor inertia, or instead
//! rotor_inertia = 6.0e-5         # [kg·m²] of the motor's rotor, with
//! gear_ratio = 100.0             # the reduction: armature = rotor_inertia · gear_ratio²
//! [flange]                       # last DH frame → flange, optional
//! xyz = [0.0, 0.0, 0.107]
//! [tool]                         # flange → tool, optional
//! xyz = [0.0, 0.0, 0.1]
//! rpy = [0.0, 0.0, 0.0]
//! ```

use std::path::Path;

use armkit::model::dh::{Convention, DhJoint, DhTable};
use armkit::model::{JointDynamics, JointKind, JointLimits};
use armkit::spatial::{so3, Inertia, Se3};
use armkit::Model;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use crate::LoadError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    convention: String,
    joint: Vec<Row>,
    flange: Option<Tool>,
    tool: Option<Tool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Row {
    a: f64,
    alpha: f64,
    d: f64,
    #[serde(default)]
    offset: f64,
    #[serde(rename = "type")]
    kind: Option<String>,
    lower: Option<f64>,
    upper: Option<f64>,
    velocity: Option<f64>,
    effort: Option<f64>,
    mass: Option<f64>,
    com: Option<[f64; 3]>,
    inertia: Option<[f64; 6]>,
    radius: Option<f64>,
    damping: Option<f64>,
    friction: Option<f64>,
    armature: Option<f64>,
    rotor_inertia: Option<f64>,
    gear_ratio: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Tool {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

/// Reads a TOML DH file and builds its model.
pub fn load_dh_toml(path: &Path) -> Result<Model, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.into(),
        source,
    })?;
    let default_name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "robot".into());
    parse_dh_toml(&text, &default_name)
}

/// Parses a TOML DH table (see the module docs) and builds its model.
pub fn parse_dh_toml(text: &str, default_name: &str) -> Result<Model, LoadError> {
    let file: File = toml::from_str(text).map_err(|e| LoadError::DhSyntax(e.to_string()))?;
    let convention = match file.convention.as_str() {
        "standard" => Convention::Standard,
        "modified" => Convention::Modified,
        other => {
            return Err(LoadError::DhSyntax(format!(
                "convention '{other}' (expected \"standard\" or \"modified\")"
            )))
        }
    };
    let mut joints = Vec::with_capacity(file.joint.len());
    for (i, r) in file.joint.iter().enumerate() {
        let kind = match r.kind.as_deref().unwrap_or("revolute") {
            "revolute" => JointKind::Revolute,
            "continuous" => JointKind::Continuous,
            "prismatic" => JointKind::Prismatic,
            other => {
                return Err(LoadError::DhSyntax(format!(
                    "joint {}: type '{other}' (expected revolute, continuous or prismatic)",
                    i + 1
                )))
            }
        };
        let inertia = match (r.mass, r.com, r.inertia) {
            (None, None, None) => None,
            (Some(mass), com, inertia) => {
                let [ixx, iyy, izz, ixy, ixz, iyz] = inertia.unwrap_or([0.0; 6]);
                Some(Inertia::new(
                    mass,
                    Vector3::from(com.unwrap_or([0.0; 3])),
                    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz),
                ))
            }
            _ => {
                return Err(LoadError::DhSyntax(format!(
                    "joint {}: com or inertia given without mass",
                    i + 1
                )))
            }
        };
        let armature = match (r.armature, r.rotor_inertia, r.gear_ratio) {
            (Some(_), Some(_), _) => {
                return Err(LoadError::DhSyntax(format!(
                    "joint {}: give armature or rotor_inertia (with gear_ratio), not both",
                    i + 1
                )))
            }
            (None, None, Some(_)) => {
                return Err(LoadError::DhSyntax(format!(
                    "joint {}: gear_ratio given without rotor_inertia",
                    i + 1
                )))
            }
            (Some(a), None, _) => a,
            (None, Some(rotor), ratio) => rotor * ratio.unwrap_or(1.0).powi(2),
            (None, None, None) => 0.0,
        };
        joints.push(DhJoint {
            a: r.a,
            alpha: r.alpha,
            d: r.d,
            offset: r.offset,
            kind,
            limits: JointLimits {
                lower: r.lower.unwrap_or(f64::NEG_INFINITY),
                upper: r.upper.unwrap_or(f64::INFINITY),
                velocity: r.velocity.unwrap_or(f64::INFINITY),
                effort: r.effort.unwrap_or(f64::INFINITY),
            },
            inertia,
            link_radius: r.radius,
            dynamics: JointDynamics {
                damping: r.damping.unwrap_or(0.0),
                friction: r.friction.unwrap_or(0.0),
                armature,
            },
        });
    }
    let placement = |t: Option<Tool>| {
        t.map_or(Se3::identity(), |t| {
            Se3::new(so3::from_rpy(&Vector3::from(t.rpy)), Vector3::from(t.xyz))
        })
    };
    let table = DhTable {
        name: file.name.unwrap_or_else(|| default_name.into()),
        convention,
        joints,
        flange: placement(file.flange),
        tool: placement(file.tool),
    };
    Ok(table.build()?)
}
