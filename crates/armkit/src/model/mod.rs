//! Robot models: an immutable kinematic tree with joint limits, link inertias and named frames.
//!
//! Fixed joints are folded away when a model is built, as pinocchio does: their child links
//! become frames of the nearest moving ancestor joint and their inertias are merged into that
//! joint's body. Every joint of a [`Model`] therefore moves and has one degree of freedom, and
//! `nq == nv == joints.len()`; joint `i` drives `q[i]`.

mod builder;
mod data;
pub mod dh;
pub mod presets;

pub use builder::ModelBuilder;
pub use data::Data;

use nalgebra::Vector3;

use crate::spatial::{Inertia, Se3};
use crate::Error;

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis \[rad\], bounded by its position limits.
    Revolute,
    /// Rotation about the axis \[rad\] without position limits.
    Continuous,
    /// Translation along the axis \[m\].
    Prismatic,
}

/// A joint axis in the joint's own frame (unit length). The coordinate axes get fast paths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis {
    /// +x.
    X,
    /// +y.
    Y,
    /// +z.
    Z,
    /// Any other unit vector.
    Other(Vector3<f64>),
}

impl Axis {
    /// The axis of direction `v` (normalised); `None` for a zero or non-finite vector.
    pub fn from_vector(v: &Vector3<f64>) -> Option<Axis> {
        let n = v.norm();
        if !n.is_finite() || n < 1e-12 {
            return None;
        }
        let u = v / n;
        let exact = |i: usize| (u[i] - 1.0).abs() < 1e-14;
        Some(if exact(0) {
            Axis::X
        } else if exact(1) {
            Axis::Y
        } else if exact(2) {
            Axis::Z
        } else {
            Axis::Other(u)
        })
    }

    /// The unit vector.
    pub fn vector(&self) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
            Axis::Other(v) => *v,
        }
    }
}

/// Joint limits. Unbounded or unknown limits are `±f64::INFINITY`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit \[rad\] or \[m\].
    pub lower: f64,
    /// Upper position limit \[rad\] or \[m\].
    pub upper: f64,
    /// Maximum speed [rad/s] or [m/s].
    pub velocity: f64,
    /// Maximum effort [N·m] or \[N\].
    pub effort: f64,
}

impl JointLimits {
    /// No limits at all.
    pub fn unbounded() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }

    /// Position limits only.
    pub fn position(lower: f64, upper: f64) -> Self {
        Self {
            lower,
            upper,
            ..Self::unbounded()
        }
    }
}

/// One moving joint and the body it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name (unique in the model).
    pub name: String,
    /// Index of the parent joint; `None` when the parent is the fixed base.
    pub parent: Option<usize>,
    /// `parent_t_joint` at `q = 0` \[m\].
    pub placement: Se3,
    /// How it moves.
    pub kind: JointKind,
    /// Axis of motion in the joint frame.
    pub axis: Axis,
    /// Limits.
    pub limits: JointLimits,
    /// Friction, damping and armature (zero unless the source gives them).
    pub dynamics: JointDynamics,
}

/// Joint friction, damping and armature, as URDF's `<dynamics damping friction>` and
/// pinocchio's `model.damping`, `model.friction`, `model.armature`.
///
/// The friction torque opposing the motion is `τ_f = damping·v + friction·sign(v)` (viscous
/// plus Coulomb, [`JointDynamics::friction_torque`]); the armature (reflected rotor inertia)
/// adds `armature·a` to the joint's torque and `armature` to `M`'s diagonal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointDynamics {
    /// Viscous damping [N·m·s/rad or N·s/m].
    pub damping: f64,
    /// Coulomb friction [N·m or N].
    pub friction: f64,
    /// Armature: reflected rotor inertia [kg·m² or kg].
    pub armature: f64,
}

impl JointDynamics {
    /// `damping·v + friction·sign(v)` with `sign(0) = 0` [N·m or N]: the torque friction takes
    /// from a joint moving at `v`.
    pub fn friction_torque(&self, v: f64) -> f64 {
        let sign = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.damping * v + self.friction * sign
    }

    /// `damping·v + friction·tanh(v / v_s)` [N·m or N]: Coulomb friction smoothed over the
    /// speed `v_s` > 0 [rad/s or m/s], for integrators that need a continuous right-hand side.
    pub fn smooth_friction_torque(&self, v: f64, v_s: f64) -> f64 {
        self.damping * v + self.friction * (v / v_s).tanh()
    }

    /// Whether every coefficient is zero.
    pub fn is_zero(&self) -> bool {
        self.damping == 0.0 && self.friction == 0.0 && self.armature == 0.0
    }
}

/// What a named frame stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameKind {
    /// The frame of a moving joint (and of its child link in URDF).
    Joint,
    /// A link (URDF link, or DH link frame).
    Link,
    /// The frame of a fixed URDF joint.
    Fixed,
    /// A tool, flange or user-defined operational frame.
    Operational,
}

/// A named frame rigidly attached to a joint (or to the base).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame name (unique in the model).
    pub name: String,
    /// Joint it moves with; `None` for frames fixed to the base.
    pub parent: Option<usize>,
    /// `joint_t_frame` \[m\].
    pub placement: Se3,
    /// What the frame stands for.
    pub kind: FrameKind,
}

/// Shape of a collision or visual element, in the element's own frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis-aligned box with full side lengths \[m\].
    Box {
        /// Side lengths along x, y, z \[m\].
        size: Vector3<f64>,
    },
    /// Cylinder along z, centred on the origin.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Length along z \[m\].
        length: f64,
    },
    /// Capsule along z, centred on the origin (length excludes the end caps).
    Capsule {
        /// Radius \[m\].
        radius: f64,
        /// Length of the cylindrical part along z \[m\].
        length: f64,
    },
    /// Sphere centred on the origin.
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// Triangle mesh stored in a file (path resolved when the model was loaded).
    Mesh {
        /// Path of the mesh file.
        path: String,
        /// Scale per axis.
        scale: Vector3<f64>,
    },
}

/// A collision or visual element attached to a link.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Name of the link it belongs to.
    pub link: String,
    /// Joint the link moves with; `None` for the base.
    pub parent: Option<usize>,
    /// `joint_t_geometry` \[m\].
    pub placement: Se3,
    /// The shape.
    pub shape: Shape,
}

/// An immutable robot model. `Send + Sync`; share it between threads and give each thread its
/// own [`Data`].
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Moving joints in topological order (a parent comes before its children).
    pub joints: Vec<Joint>,
    /// The body carried by each joint, expressed in that joint's frame.
    pub inertias: Vec<Inertia>,
    /// Named frames.
    pub frames: Vec<Frame>,
    /// Collision geometry.
    pub collisions: Vec<Geometry>,
    /// Visual geometry.
    pub visuals: Vec<Geometry>,
    /// Gravity in the base frame [m/s²].
    pub gravity: Vector3<f64>,
    /// Index of the default end-effector frame (tool, flange or tip link).
    pub tip_frame: usize,
    /// Whether link masses and inertias come from a published or measured source.
    pub has_inertias: bool,
    /// Per joint: the placement has no rotation (the common URDF case), which lets forward
    /// kinematics turn the parent's axes directly.
    pub(crate) translation_only: Vec<bool>,
}

impl Model {
    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.joints.len()
    }

    /// Index of the frame called `name`; where a body frame and a joint frame share the name
    /// (a URDF link named like a joint), the body frame.
    pub fn frame_id(&self, name: &str) -> Result<usize, Error> {
        self.frames
            .iter()
            .position(|f| f.name == name && f.kind == FrameKind::Link)
            .or_else(|| self.frames.iter().position(|f| f.name == name))
            .ok_or_else(|| Error::UnknownFrame { name: name.into() })
    }

    /// Index of the joint frame (of a moving or a fixed joint) called `name`.
    pub fn joint_frame_id(&self, name: &str) -> Result<usize, Error> {
        self.frames
            .iter()
            .position(|f| f.name == name && matches!(f.kind, FrameKind::Joint | FrameKind::Fixed))
            .ok_or_else(|| Error::UnknownFrame { name: name.into() })
    }

    /// Index of the joint called `name`.
    pub fn joint_id(&self, name: &str) -> Result<usize, Error> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownJoint { name: name.into() })
    }

    /// Lower position limits [rad or m].
    pub fn lower_limits(&self) -> impl Iterator<Item = f64> + '_ {
        self.joints.iter().map(|j| j.limits.lower)
    }

    /// Upper position limits [rad or m].
    pub fn upper_limits(&self) -> impl Iterator<Item = f64> + '_ {
        self.joints.iter().map(|j| j.limits.upper)
    }

    /// Checks that `q` has one finite entry per joint.
    pub fn check_q(&self, q: &[f64]) -> Result<(), Error> {
        crate::error::check_vector("q", q, self.nv())
    }

    /// Checks that `q` lies inside the position limits.
    pub fn check_limits(&self, q: &[f64]) -> Result<(), Error> {
        self.check_q(q)?;
        for (j, &value) in self.joints.iter().zip(q) {
            if value < j.limits.lower || value > j.limits.upper {
                return Err(Error::JointLimit {
                    joint: j.name.clone(),
                    value,
                    min: j.limits.lower,
                    max: j.limits.upper,
                });
            }
        }
        Ok(())
    }

    /// Whether joint `ancestor` lies on the path from the base to joint `joint` (inclusive).
    pub fn supports(&self, ancestor: usize, joint: usize) -> bool {
        let mut j = Some(joint);
        while let Some(i) = j {
            if i == ancestor {
                return true;
            }
            if i < ancestor {
                return false;
            }
            j = self.joints[i].parent;
        }
        false
    }
}
