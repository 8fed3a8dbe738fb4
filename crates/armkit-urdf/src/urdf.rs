//! URDF to [`armkit::Model`], following the URDF specification (wiki.ros.org/urdf/XML) and
//! loading what pinocchio's URDF parser (urdfdom underneath) loads.
//!
//! Moving joints become model joints in pinocchio's order: depth first from the root, each joint
//! numbered when it is reached, a link's child joints in the order of their names (urdfdom keeps
//! joints in a name-sorted map, and pinocchio visits children in that order) — a quadruped's
//! hip and knee of one leg, then the next leg's. Fixed and locked joints are folded into frames
//! of their moving ancestor, and their links' inertias are merged into its body. Each link
//! becomes a body frame ([`FrameKind::Link`]), each joint a joint frame; a link and a joint may
//! share a name. Collision and visual elements are kept with resolved mesh paths.
//!
//! Accepted with a warning ([`LoadWarning`]), as pinocchio accepts them: meshes found nowhere,
//! inertias that are not physically consistent (not positive semi-definite, or violating the
//! triangle inequality), and mimic joints, which are loaded as independent joints. Refused: NaN
//! or infinite values, negative masses, cycles, several roots, joint types other than revolute,
//! continuous, prismatic and fixed.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use armkit::model::{
    FrameKind, Geometry, JointDynamics, JointKind, JointLimits, ModelBuilder, Shape,
};
use armkit::spatial::{so3, Inertia, Se3};
use nalgebra::{Matrix3, Vector3};

use crate::xml::{self, GeometryXml, JointXml, LinkXml, Origin};
use crate::{LoadError, LoadWarning, LoadedModel};

/// Options of URDF loading.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Keep only the chain from the root to this link (or fixed-joint child); other branches
    /// are dropped.
    pub tip: Option<String>,
    /// Joints to fix at zero.
    pub lock: Vec<String>,
    /// Directories against which `package://NAME/REST` paths resolve, tried in order, each as
    /// `DIR/NAME/REST` then `DIR/REST` (a directory that is the package itself). Without any,
    /// paths resolve against the URDF's directory. A caller following ROS appends the entries
    /// of `ROS_PACKAGE_PATH` here (see [`ros_package_path`]).
    pub package_dirs: Vec<PathBuf>,
}

/// The directories of a `ROS_PACKAGE_PATH` value, in order (empty entries dropped).
pub fn ros_package_path(value: &std::ffi::OsStr) -> Vec<PathBuf> {
    std::env::split_paths(value)
        .filter(|p| !p.as_os_str().is_empty())
        .collect()
}

/// Reads and converts a URDF file. A xacro file (by its `.xacro` extension or its xacro
/// elements) is refused with [`LoadError::Xacro`].
pub fn load_urdf(path: &Path, options: &UrdfOptions) -> Result<LoadedModel, LoadError> {
    let xacro = || LoadError::Xacro {
        path: Some(path.into()),
    };
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
    {
        return Err(xacro());
    }
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.into(),
        source,
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_urdf(&text, base, options).map_err(|e| match e {
        LoadError::Xacro { .. } => xacro(),
        e => e,
    })
}

fn pose(o: &Origin, what: &str) -> Result<Se3, LoadError> {
    if o.xyz.iter().chain(o.rpy.iter()).any(|v| !v.is_finite()) {
        return Err(LoadError::UrdfStructure(format!(
            "{what} has a non-finite origin"
        )));
    }
    Ok(Se3::new(
        so3::from_rpy(&Vector3::from(o.rpy)),
        Vector3::from(o.xyz),
    ))
}

/// The paths a mesh URI may name, in the order they are tried: `package://NAME/REST` as
/// `ROOT/NAME/REST` then `ROOT/REST` for each package directory (the URDF's directory when
/// none is given); `file://` and plain paths as given, relative ones against the URDF's
/// directory.
fn candidates(filename: &str, base: &Path, options: &UrdfOptions) -> Vec<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let roots: Vec<&Path> = if options.package_dirs.is_empty() {
            vec![base]
        } else {
            options.package_dirs.iter().map(PathBuf::as_path).collect()
        };
        let mut paths = Vec::new();
        for root in roots {
            paths.push(root.join(rest));
            if let Some((_, path)) = rest.split_once('/') {
                paths.push(root.join(path));
            }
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

/// Resolving geometry: where relative paths start and where warnings go.
struct Geometries<'a> {
    base: &'a Path,
    options: &'a UrdfOptions,
    warnings: &'a mut Vec<LoadWarning>,
}

impl Geometries<'_> {
    /// The model's shape of `g`; a mesh found nowhere keeps its first candidate path and adds a
    /// warning.
    fn shape(&mut self, g: &GeometryXml, link: &str, collision: bool) -> Shape {
        match g {
            GeometryXml::Box(size) => Shape::Box {
                size: Vector3::from(*size),
            },
            GeometryXml::Cylinder { radius, length } => Shape::Cylinder {
                radius: *radius,
                length: *length,
            },
            GeometryXml::Capsule { radius, length } => Shape::Capsule {
                radius: *radius,
                length: *length,
            },
            GeometryXml::Sphere(radius) => Shape::Sphere { radius: *radius },
            GeometryXml::Mesh { filename, scale } => {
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
                    scale: Vector3::from(*scale),
                }
            }
        }
    }
}

fn limits(j: &JointXml, kind: JointKind) -> JointLimits {
    let positive_or_inf = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
    let l = &j.limit;
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        // No limits given (urdfdom's zeros): unbounded.
        _ if l.lower == 0.0 && l.upper == 0.0 => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (l.lower, l.upper),
    };
    JointLimits {
        lower,
        upper,
        velocity: positive_or_inf(l.velocity),
        effort: positive_or_inf(l.effort),
    }
}

/// Adds joint `j` (a moving joint, or a fixed or locked one as a frame) below the moving joint
/// `parent` at `parent_t_link` (the pose of `j`'s parent link); returns the moving joint its child
/// link moves with and that link's pose in it.
fn add_joint(
    b: &mut ModelBuilder,
    j: &JointXml,
    parent: Option<usize>,
    parent_t_link: &Se3,
    options: &UrdfOptions,
    warnings: &mut Vec<LoadWarning>,
) -> Result<(Option<usize>, Se3), LoadError> {
    let origin = pose(&j.origin, &format!("joint '{}'", j.name))?;
    let placement = parent_t_link * &origin;
    let moving = match j.kind.as_str() {
        "fixed" => None,
        "revolute" => Some(JointKind::Revolute),
        "continuous" => Some(JointKind::Continuous),
        "prismatic" => Some(JointKind::Prismatic),
        other => {
            return Err(LoadError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: other.into(),
            })
        }
    };
    match moving.filter(|_| !options.lock.contains(&j.name)) {
        None => {
            b.add_frame(&j.name, parent, placement, FrameKind::Fixed)?;
            Ok((parent, placement))
        }
        Some(kind) => {
            if let Some(mimicked) = &j.mimic {
                warnings.push(LoadWarning::MimicIndependent {
                    joint: j.name.clone(),
                    mimicked: mimicked.clone(),
                });
            }
            let axis = Vector3::from(j.axis);
            let id = b.add_joint(&j.name, parent, placement, kind, axis, limits(j, kind))?;
            let dynamics = JointDynamics {
                damping: j.damping,
                friction: j.friction,
                armature: 0.0,
            };
            b.set_joint_dynamics(id, dynamics)?;
            Ok((Some(id), Se3::identity()))
        }
    }
}

/// Adds the inertial of `link` (carried by moving joint `parent` at `parent_t_link`); one that
/// is not physically consistent is kept with a warning.
fn add_inertial(
    b: &mut ModelBuilder,
    link: &LinkXml,
    parent: Option<usize>,
    parent_t_link: &Se3,
    warnings: &mut Vec<LoadWarning>,
) -> Result<(), LoadError> {
    let Some(inertial) = &link.inertial else {
        return Ok(());
    };
    let body = pose(
        &inertial.origin,
        &format!("inertial of link '{}'", link.name),
    )?;
    let [ixx, iyy, izz, ixy, ixz, iyz] = inertial.inertia;
    let local = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let inertia = Inertia::new(
        inertial.mass,
        body.translation,
        body.rotation * local * body.rotation.transpose(),
    );
    if let Some(reason) = b.add_inertia_lenient(&link.name, parent, parent_t_link, inertia)? {
        warnings.push(LoadWarning::NonPhysicalInertia {
            link: link.name.clone(),
            reason,
        });
    }
    Ok(())
}

/// Converts URDF text; relative mesh paths resolve against `base`. Meshes that are not found
/// are warnings (kinematics and dynamics need none; see
/// [`LoadedModel::require_collision_meshes`]).
pub fn parse_urdf(xml: &str, base: &Path, options: &UrdfOptions) -> Result<LoadedModel, LoadError> {
    let robot = xml::read(xml)?;
    if robot.links.is_empty() {
        return Err(LoadError::NoLinks { robot: robot.name });
    }
    let links: HashMap<&str, &LinkXml> = robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    if links.len() != robot.links.len() {
        return Err(LoadError::UrdfStructure("duplicate link names".into()));
    }
    let joint_names: HashSet<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    if joint_names.len() != robot.joints.len() {
        return Err(LoadError::UrdfStructure("duplicate joint names".into()));
    }
    let mut parent_of: HashMap<&str, &JointXml> = HashMap::new();
    for j in &robot.joints {
        for link in [&j.parent, &j.child] {
            if !links.contains_key(link.as_str()) {
                return Err(LoadError::UrdfStructure(format!(
                    "joint '{}' refers to missing link '{link}'",
                    j.name
                )));
            }
        }
        if parent_of.insert(j.child.as_str(), j).is_some() {
            return Err(LoadError::UrdfStructure(format!(
                "link '{}' has more than one parent joint",
                j.child
            )));
        }
    }
    for name in &options.lock {
        if !joint_names.contains(name.as_str()) {
            return Err(LoadError::UnknownLockedJoint {
                joint: name.clone(),
            });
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
                return Err(LoadError::UnknownTipLink { link: tip.clone() });
            }
            let mut chain = vec![tip.as_str()];
            let mut link = tip.as_str();
            while let Some(j) = parent_of.get(link) {
                link = j.parent.as_str();
                chain.push(link);
            }
            Some(chain)
        }
    };
    let mut children: HashMap<&str, Vec<&JointXml>> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.as_str()).or_default().push(j);
    }
    // urdfdom's order: by joint name (byte-wise, as std::map<std::string, _>).
    for kids in children.values_mut() {
        kids.sort_by(|a, b| a.name.cmp(&b.name));
    }

    let mut b = ModelBuilder::new(&robot.name);
    let mut warnings = Vec::new();
    let mut visited = 0usize;
    // Depth first from the root: a joint is added when it is reached, so that a leg's hip and
    // knee come before the next leg's hip. Entries: (link, joint into it (None for the root),
    // moving ancestor joint, ancestor_t_parent_link).
    let mut stack: Vec<(&str, Option<&JointXml>, Option<usize>, Se3)> =
        vec![(root, None, None, Se3::identity())];
    let mut last_link = root;
    while let Some((link_name, via, ancestor, ancestor_t_parent_link)) = stack.pop() {
        visited += 1;
        if visited > robot.links.len() {
            return Err(LoadError::UrdfStructure("the joints form a cycle".into()));
        }
        let (parent, parent_t_link) = match via {
            None => (ancestor, ancestor_t_parent_link),
            Some(j) => add_joint(
                &mut b,
                j,
                ancestor,
                &ancestor_t_parent_link,
                options,
                &mut warnings,
            )?,
        };
        last_link = link_name;
        let link = links[link_name];
        b.add_frame(link_name, parent, parent_t_link, FrameKind::Link)?;
        add_inertial(&mut b, link, parent, &parent_t_link, &mut warnings)?;
        let mut geometries = Geometries {
            base,
            options,
            warnings: &mut warnings,
        };
        for (elements, collision) in [(&link.collisions, true), (&link.visuals, false)] {
            for e in elements {
                let what = if collision { "collision" } else { "visual" };
                let origin = pose(&e.origin, &format!("{what} of link '{link_name}'"))?;
                let geometry = Geometry {
                    link: link_name.into(),
                    parent,
                    placement: parent_t_link * origin,
                    shape: geometries.shape(&e.geometry, link_name, collision),
                };
                if collision {
                    b.add_collision(geometry);
                } else {
                    b.add_visual(geometry);
                }
            }
        }
        let kids = children.get(link_name).map(Vec::as_slice).unwrap_or(&[]);
        // Pushed in reverse so that the first child is expanded first.
        for j in kids.iter().rev() {
            if let Some(chain) = &keep {
                if !chain.contains(&j.child.as_str()) {
                    continue;
                }
            }
            stack.push((j.child.as_str(), Some(j), parent, parent_t_link));
        }
    }
    b.tip(options.tip.as_deref().unwrap_or(last_link));
    Ok(LoadedModel {
        model: b.build()?,
        warnings,
    })
}
