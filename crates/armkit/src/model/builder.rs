//! Incremental construction of a [`Model`], with fixed joints folded into frames.

use nalgebra::Vector3;

use super::{
    Axis, Frame, FrameKind, Geometry, Joint, JointDynamics, JointKind, JointLimits, Model,
};
use crate::spatial::{Inertia, Se3};
use crate::Error;

/// Builds a [`Model`] joint by joint. Parents must be added before their children.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
    tip: Option<String>,
}

fn check_se3(what: &str, t: &Se3) -> Result<(), Error> {
    if t.rotation
        .iter()
        .chain(t.translation.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::InvalidModel {
            reason: format!("{what} has a non-finite placement"),
        });
    }
    Ok(())
}

impl ModelBuilder {
    /// An empty model called `name`, with gravity `(0, 0, −9.81)` m/s².
    pub fn new(name: &str) -> Self {
        Self {
            model: Model {
                name: name.into(),
                joints: Vec::new(),
                inertias: Vec::new(),
                frames: Vec::new(),
                collisions: Vec::new(),
                visuals: Vec::new(),
                gravity: Vector3::new(0.0, 0.0, -9.81),
                tip_frame: 0,
                has_inertias: false,
                translation_only: Vec::new(),
            },
            tip: None,
        }
    }

    /// Adds a moving joint under `parent` (`None` = base) at `placement` (`parent_t_joint` at
    /// `q = 0`). Also adds a frame of kind [`FrameKind::Joint`] with the joint's name.
    pub fn add_joint(
        &mut self,
        name: &str,
        parent: Option<usize>,
        placement: Se3,
        kind: JointKind,
        axis: Vector3<f64>,
        limits: JointLimits,
    ) -> Result<usize, Error> {
        if let Some(p) = parent {
            if p >= self.model.joints.len() {
                return Err(Error::InvalidModel {
                    reason: format!("joint '{name}' has unknown parent joint {p}"),
                });
            }
        }
        check_se3(&format!("joint '{name}'"), &placement)?;
        let axis = Axis::from_vector(&axis).ok_or_else(|| Error::InvalidModel {
            reason: format!("joint '{name}' has a zero or non-finite axis"),
        })?;
        if limits.lower.is_nan()
            || limits.upper.is_nan()
            || limits.lower > limits.upper
            || limits.velocity.is_nan()
            || limits.velocity <= 0.0
            || limits.effort.is_nan()
            || limits.effort <= 0.0
        {
            return Err(Error::InvalidModel {
                reason: format!(
                    "joint '{name}' has invalid limits (position [{}, {}], velocity {}, effort {})",
                    limits.lower, limits.upper, limits.velocity, limits.effort
                ),
            });
        }
        let id = self.model.joints.len();
        self.model.joints.push(Joint {
            name: name.into(),
            parent,
            placement,
            kind,
            axis,
            limits,
            dynamics: JointDynamics::default(),
        });
        self.model.inertias.push(Inertia::zero());
        self.add_frame(name, Some(id), Se3::identity(), FrameKind::Joint)?;
        Ok(id)
    }

    /// Sets the friction, damping and armature of joint `joint`. Each must be finite and not
    /// negative.
    pub fn set_joint_dynamics(
        &mut self,
        joint: usize,
        dynamics: JointDynamics,
    ) -> Result<(), Error> {
        let Some(j) = self.model.joints.get_mut(joint) else {
            return Err(Error::InvalidModel {
                reason: format!("joint dynamics for unknown joint {joint}"),
            });
        };
        let JointDynamics {
            damping,
            friction,
            armature,
        } = dynamics;
        if [damping, friction, armature]
            .iter()
            .any(|x| !x.is_finite() || *x < 0.0)
        {
            return Err(Error::InvalidModel {
                reason: format!(
                    "joint '{}' has invalid dynamics (damping {damping}, friction {friction}, \
                     armature {armature}): each must be finite and not negative",
                    j.name
                ),
            });
        }
        j.dynamics = dynamics;
        Ok(())
    }

    /// Adds a named frame attached to `parent` (`None` = base) at `joint_t_frame`. Names are
    /// unique among body frames and among joint frames (moving and fixed); a body and a joint
    /// frame may share one (a URDF link named like a joint).
    pub fn add_frame(
        &mut self,
        name: &str,
        parent: Option<usize>,
        placement: Se3,
        kind: FrameKind,
    ) -> Result<usize, Error> {
        check_se3(&format!("frame '{name}'"), &placement)?;
        let group = |k: FrameKind| match k {
            FrameKind::Joint | FrameKind::Fixed => 0,
            FrameKind::Link => 1,
            FrameKind::Operational => 2,
        };
        if self
            .model
            .frames
            .iter()
            .any(|f| f.name == name && group(f.kind) == group(kind))
        {
            return Err(Error::InvalidModel {
                reason: format!("duplicate frame name '{name}'"),
            });
        }
        self.model.frames.push(Frame {
            name: name.into(),
            parent,
            placement,
            kind,
        });
        Ok(self.model.frames.len() - 1)
    }

    /// Adds a body's inertia, given in the frame `joint_t_body` of joint `parent`, to that joint's
    /// body (bodies on the base are ignored: they never move). `link` names it in errors; an
    /// inertia that is not physically consistent ([`Inertia::check`]) is refused.
    pub fn add_inertia(
        &mut self,
        link: &str,
        parent: Option<usize>,
        joint_t_body: &Se3,
        inertia: Inertia,
    ) -> Result<(), Error> {
        inertia.check().map_err(|reason| Error::InvalidInertia {
            link: link.into(),
            reason,
        })?;
        self.merge_inertia(parent, joint_t_body, inertia);
        Ok(())
    }

    /// [`ModelBuilder::add_inertia`] that refuses only non-finite values and negative masses
    /// ([`Inertia::check_finite`]), as pinocchio does: an inertia that is otherwise not
    /// physically consistent is added, and the violation returned.
    pub fn add_inertia_lenient(
        &mut self,
        link: &str,
        parent: Option<usize>,
        joint_t_body: &Se3,
        inertia: Inertia,
    ) -> Result<Option<String>, Error> {
        inertia
            .check_finite()
            .map_err(|reason| Error::InvalidInertia {
                link: link.into(),
                reason,
            })?;
        let violation = inertia.check().err();
        self.merge_inertia(parent, joint_t_body, inertia);
        Ok(violation)
    }

    fn merge_inertia(&mut self, parent: Option<usize>, joint_t_body: &Se3, inertia: Inertia) {
        if let Some(j) = parent {
            let merged = self.model.inertias[j] + inertia.transformed(joint_t_body);
            self.model.inertias[j] = merged;
            self.model.has_inertias = true;
        }
    }

    /// Adds a collision element.
    pub fn add_collision(&mut self, geometry: Geometry) {
        self.model.collisions.push(geometry);
    }

    /// Adds a visual element.
    pub fn add_visual(&mut self, geometry: Geometry) {
        self.model.visuals.push(geometry);
    }

    /// Sets gravity in the base frame [m/s²].
    pub fn gravity(&mut self, g: Vector3<f64>) {
        self.model.gravity = g;
    }

    /// Names the default end-effector frame (otherwise the last frame added).
    pub fn tip(&mut self, frame: &str) {
        self.tip = Some(frame.into());
    }

    /// Finishes the model. A model without moving joints (every link fixed to the base) is
    /// valid, as in pinocchio; it needs at least one frame.
    pub fn build(mut self) -> Result<Model, Error> {
        if self.model.frames.is_empty() {
            return Err(Error::InvalidModel {
                reason: "the model has no frame".into(),
            });
        }
        self.model.translation_only = self
            .model
            .joints
            .iter()
            .map(|j| j.placement.rotation == nalgebra::Matrix3::identity())
            .collect();
        self.model.tip_frame = match &self.tip {
            Some(name) => self.model.frame_id(name)?,
            None => self.model.frames.len() - 1,
        };
        Ok(self.model)
    }
}
