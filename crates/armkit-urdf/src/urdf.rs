//! URDF to [`armkit::Model`], following the URDF specification (wiki.ros.org/urdf/XML).
//!
//! Moving joints become model joints in pinocchio's order: depth first from the root, children
//! in file order, each joint numbered when it is reached (a quadruped's hip and knee of one leg,
//! then the next leg's). Fixed and locked joints are folded into frames of their moving
//! ancestor, and their links' inertias are merged into its body. Each link becomes a frame;
//! collision and visual elements are kept with resolved mesh paths, and a mesh found nowhere is
//! a warning ([`LoadWarning::MeshNotFound`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use armkit::model::{FrameKind, Geometry, JointKind, JointLimits, ModelBuilder, Shape};
use armkit::spatial::{so3, Inertia, Se3};
use nalgebra::{Matrix3, Vector3};

use crate::{LoadError, LoadWarning, LoadedModel};

/// Options of URDF loading.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Keep only the chain from the root to this link (or fixed-joint child); other branches
    /// are dropped.
    pub tip: Option<String>,
    /// Joints to fix at zero.
    pub lock: Vec<String>,
    /// Directory against which `package://NAME/...` paths resolve (tried as `DIR/NAME/...`,
    /// then `DIR/...`). Without it, paths resolve against the URDF's directory.
    pub package_dir: Option<PathBuf>,
}

/// Reads and converts a URDF file. A xacro file (by its `.xacro` extension or its `xacro:`
/// elements) is refused with [`LoadError::Xacro`].
pub fn load_urdf(path: &Path, options: &UrdfOptions) -> Result<LoadedModel, LoadError> {
    if is_xacro_name(path) {
        return Err(LoadError::Xacro { path: path.into() });
    }
    let xml = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.into(),
        source,
    })?;
    if xml.contains("<xacro:") {
        return Err(LoadError::Xacro { path: path.into() });
    }
    let base = path.parent().unwrap_or(Path::new("."));
    parse_urdf(&xml, base, options)
}

/// Whether the file name ends in `.xacro` (any case).
fn is_xacro_name(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
}

fn pose(p: &urdf_rs::Pose, what: &str) -> Result<Se3, LoadError> {
    if p.xyz.iter().chain(p.rpy.iter()).any(|v| !v.is_finite()) {
        return Err(LoadError::UrdfStructure(format!(
            "{what} has a non-finite origin"
        )));
    }
    Ok(Se3::new(
        so3::from_rpy(&Vector3::from(p.rpy.0)),
        Vector3::from(p.xyz.0),
    ))
}

/// The paths a mesh URI may name, in the order they are tried: `package://NAME/REST` as
/// `ROOT/NAME/REST` then `ROOT/REST` (`ROOT` = the package directory, else the URDF's directory);
/// `file://` and plain paths as given, relative ones against the URDF's directory.
fn candidates(filename: &str, base: &Path, options: &UrdfOptions) -> Vec<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let root = options.package_dir.as_deref().unwrap_or(base);
        let mut paths = vec![root.join(rest)];
        if let Some((_, path)) = rest.split_once('/') {
            paths.push(root.join(path));
        }
        return paths;
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    vec![if path.is_absolute() {
        path.into()
    } else {
        base.join(path)
    }]
}

/// Resolving the geometry of one link: where relative paths start and where warnings go.
struct Geometries<'a> {
    base: &'a Path,
    options: &'a UrdfOptions,
    warnings: &'a mut Vec<LoadWarning>,
}

impl Geometries<'_> {
    /// The model's shape of `g`; a mesh found nowhere keeps its first candidate path and adds a
    /// warning.
    fn shape(&mut self, g: &urdf_rs::Geometry, link: &str, collision: bool) -> Shape {
        match g {
            urdf_rs::Geometry::Box { size } => Shape::Box {
                size: Vector3::from(size.0),
            },
            urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let tried = candidates(filename, self.base, self.options);
                let path = match tried.iter().find(|p| p.exists()) {
                    Some(found) => found.clone(),
                    None => {
                        self.warnings.push(LoadWarning::MeshNotFound {
                            link: link.into(),
                            filename: filename.clone(),
                            tried: tried.clone(),
                            collision,
                        });
                        tried[0].clone()
                    }
                };
                Shape::Mesh {
                    path: path.to_string_lossy().into_owned(),
                    scale: scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0)),
                }
            }
        }
    }
}

fn limits(j: &urdf_rs::Joint) -> JointLimits {
    let positive_or_inf = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
    let l = &j.limit;
    match j.joint_type {
        urdf_rs::JointType::Continuous => JointLimits {
            velocity: positive_or_inf(l.velocity),
            effort: positive_or_inf(l.effort),
            ..JointLimits::unbounded()
        },
        _ => {
            let (lower, upper) = if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper
            {
                (l.lower, l.upper)
            } else if l.lower == l.upper && l.lower == 0.0 {
                (f64::NEG_INFINITY, f64::INFINITY)
            } else {
                (l.lower, l.upper)
            };
            JointLimits {
                lower,
                upper,
                velocity: positive_or_inf(l.velocity),
                effort: positive_or_inf(l.effort),
            }
        }
    }
}

/// Adds joint `j` (a moving joint, or a fixed or locked one as a frame) below the moving joint
/// `parent` at `parent_t_link` (the pose of `j`'s parent link); returns the moving joint its child
/// link moves with and that link's pose in it.
fn add_joint(
    b: &mut ModelBuilder,
    j: &urdf_rs::Joint,
    parent: Option<usize>,
    parent_t_link: &Se3,
    options: &UrdfOptions,
) -> Result<(Option<usize>, Se3), LoadError> {
    let origin = pose(&j.origin, &format!("joint '{}'", j.name))?;
    let placement = parent_t_link * &origin;
    let moving = match j.joint_type {
        urdf_rs::JointType::Fixed => None,
        urdf_rs::JointType::Revolute => Some(JointKind::Revolute),
        urdf_rs::JointType::Continuous => Some(JointKind::Continuous),
        urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
        ref other => {
            return Err(LoadError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            })
        }
    };
    match moving.filter(|_| !options.lock.contains(&j.name)) {
        None => {
            b.add_frame(&j.name, parent, placement, FrameKind::Fixed)?;
            Ok((parent, placement))
        }
        Some(kind) => {
            if let Some(m) = &j.mimic {
                return Err(LoadError::Mimic {
                    joint: j.name.clone(),
                    mimicked: m.joint.clone(),
                });
            }
            let axis = Vector3::from(j.axis.xyz.0);
            let id = b.add_joint(&j.name, parent, placement, kind, axis, limits(j))?;
            Ok((Some(id), Se3::identity()))
        }
    }
}

/// Converts URDF text; relative mesh paths resolve against `base`. Meshes that are not found
/// are warnings (kinematics and dynamics need none; see
/// [`LoadedModel::require_collision_meshes`]).
pub fn parse_urdf(xml: &str, base: &Path, options: &UrdfOptions) -> Result<LoadedModel, LoadError> {
    let robot = urdf_rs::read_from_string(xml).map_err(|e| LoadError::UrdfSyntax(e.to_string()))?;
    if robot.links.is_empty() {
        return Err(LoadError::NoLinks { robot: robot.name });
    }
    let links: HashMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    if links.len() != robot.links.len() {
        return Err(LoadError::UrdfStructure("duplicate link names".into()));
    }
    let mut parent_of: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    for j in &robot.joints {
        for link in [&j.parent.link, &j.child.link] {
            if !links.contains_key(link.as_str()) {
                return Err(LoadError::UrdfStructure(format!(
                    "joint '{}' refers to missing link '{link}'",
                    j.name
                )));
            }
        }
        if parent_of.insert(j.child.link.as_str(), j).is_some() {
            return Err(LoadError::UrdfStructure(format!(
                "link '{}' has more than one parent joint",
                j.child.link
            )));
        }
    }
    for name in &options.lock {
        if !robot.joints.iter().any(|j| &j.name == name) {
            return Err(LoadError::UrdfStructure(format!(
                "--lock names unknown joint '{name}'"
            )));
        }
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|l| !parent_of.contains_key(l))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(LoadError::UrdfStructure(
                "no root link (the joints form a cycle)".into(),
            ))
        }
        many => {
            return Err(LoadError::UrdfStructure(format!(
                "several root links: {}",
                many.join(", ")
            )))
        }
    };
    // Links kept: all, or only the chain root → tip.
    let keep: Option<Vec<&str>> = match &options.tip {
        None => None,
        Some(tip) => {
            if !links.contains_key(tip.as_str()) {
                return Err(LoadError::UrdfStructure(format!(
                    "--tip names unknown link '{tip}'"
                )));
            }
            let mut chain = vec![tip.as_str()];
            let mut link = tip.as_str();
            while let Some(j) = parent_of.get(link) {
                link = j.parent.link.as_str();
                chain.push(link);
            }
            Some(chain)
        }
    };
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
    }

    let mut b = ModelBuilder::new(&robot.name);
    let mut warnings = Vec::new();
    let mut geometries = Geometries {
        base,
        options,
        warnings: &mut warnings,
    };
    let mut visited = 0usize;
    // Depth first from the root, children in file order (as pinocchio's URDF parser): a joint
    // is added when it is reached, so a leg's hip and knee come before the next leg's hip.
    // Entries: (link, joint into it (None for the root), moving ancestor joint,
    // ancestor_t_parent_link).
    let mut stack: Vec<(&str, Option<&urdf_rs::Joint>, Option<usize>, Se3)> =
        vec![(root, None, None, Se3::identity())];
    let mut last_link = root;
    while let Some((link_name, via, ancestor, ancestor_t_parent_link)) = stack.pop() {
        visited += 1;
        if visited > robot.links.len() {
            return Err(LoadError::UrdfStructure("the joints form a cycle".into()));
        }
        let (parent, parent_t_link) = match via {
            None => (ancestor, ancestor_t_parent_link),
            Some(j) => add_joint(&mut b, j, ancestor, &ancestor_t_parent_link, options)?,
        };
        last_link = link_name;
        let link = links[link_name];
        b.add_frame(link_name, parent, parent_t_link, FrameKind::Link)?;
        let inertial = &link.inertial;
        if inertial.mass.value != 0.0 || inertial.inertia.ixx != 0.0 {
            let body = pose(&inertial.origin, &format!("inertial of link '{link_name}'"))?;
            let i = &inertial.inertia;
            let local = Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            );
            let inertia = Inertia::new(
                inertial.mass.value,
                body.translation,
                body.rotation * local * body.rotation.transpose(),
            );
            b.add_inertia(link_name, parent, &parent_t_link, inertia)?;
        }
        for c in &link.collision {
            let origin = pose(&c.origin, &format!("collision of link '{link_name}'"))?;
            b.add_collision(Geometry {
                link: link_name.into(),
                parent,
                placement: parent_t_link * origin,
                shape: geometries.shape(&c.geometry, link_name, true),
            });
        }
        for v in &link.visual {
            let origin = pose(&v.origin, &format!("visual of link '{link_name}'"))?;
            b.add_visual(Geometry {
                link: link_name.into(),
                parent,
                placement: parent_t_link * origin,
                shape: geometries.shape(&v.geometry, link_name, false),
            });
        }
        let kids = children.get(link_name).map(Vec::as_slice).unwrap_or(&[]);
        // Pushed in reverse so that the first child in the file is expanded first.
        for j in kids.iter().rev() {
            if let Some(chain) = &keep {
                if !chain.contains(&j.child.link.as_str()) {
                    continue;
                }
            }
            stack.push((j.child.link.as_str(), Some(j), parent, parent_t_link));
        }
    }
    b.tip(options.tip.as_deref().unwrap_or(last_link));
    Ok(LoadedModel {
        model: b.build()?,
        warnings,
    })
}
