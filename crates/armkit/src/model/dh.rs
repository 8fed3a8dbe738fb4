//! Models from Denavit–Hartenberg tables, in both conventions.
//!
//! - Standard DH: `T(i-1,i) = RotZ(θ_i + offset_i) · TransZ(d_i) · TransX(a_i) · RotX(α_i)`.
//! - Modified DH (Craig, *Introduction to Robotics*, 3rd ed., §3.4):
//!   `T(i-1,i) = RotX(α_{i-1}) · TransX(a_{i-1}) · RotZ(θ_i + offset_i) · TransZ(d_i)`.
//!
//! In both cases joint `i` turns (or slides) about the z axis of its joint frame. In the modified
//! convention the joint frame is DH frame `i`; in the standard convention it is DH frame `i-1`
//! turned by `θ_i`, and DH frame `i` is the joint frame times the fixed part of row `i`.
//! A built model names its frames `joint{i}` (joint frames), `link{i}` (DH frame `i`), `base`,
//! `flange` (DH frame `n` times the flange offset) and `tool` (flange · tool transform), with `tool` as the tip.

use nalgebra::Vector3;

use super::{
    FrameKind, Geometry, JointDynamics, JointKind, JointLimits, Model, ModelBuilder, Shape,
};
use crate::spatial::{Inertia, Se3};
use crate::Error;

/// Which Denavit–Hartenberg convention a table uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Standard (distal) DH.
    Standard,
    /// Modified (proximal) DH, Craig's convention.
    Modified,
}

/// One row of a DH table. In the modified convention `a` and `alpha` are `a[i-1]`, `alpha[i-1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DhJoint {
    /// Link length \[m\].
    pub a: f64,
    /// Link twist \[rad\].
    pub alpha: f64,
    /// Link offset \[m\] (for a prismatic joint, the offset added to `q`).
    pub d: f64,
    /// Joint angle offset \[rad\]: the DH angle is `q + offset`.
    pub offset: f64,
    /// Revolute (or continuous) or prismatic.
    pub kind: JointKind,
    /// Limits on `q`.
    pub limits: JointLimits,
    /// The link's inertia, expressed in DH link frame `i` (`None`: unknown, massless).
    pub inertia: Option<Inertia>,
    /// Collision radius of the link \[m\]: when given, the link carries a chain of spheres of this
    /// radius from its joint origin to the next joint origin (the flange for the last link).
    pub link_radius: Option<f64>,
    /// Friction, damping and armature of the joint.
    pub dynamics: JointDynamics,
}

impl DhJoint {
    /// A revolute row with position limits `[lower, upper]` \[rad\].
    pub fn revolute(a: f64, alpha: f64, d: f64, offset: f64, lower: f64, upper: f64) -> Self {
        Self {
            a,
            alpha,
            d,
            offset,
            kind: JointKind::Revolute,
            limits: JointLimits::position(lower, upper),
            inertia: None,
            link_radius: None,
            dynamics: JointDynamics::default(),
        }
    }
}

/// A DH table: the rows, the convention and the flange-to-tool transform.
#[derive(Clone, Debug, PartialEq)]
pub struct DhTable {
    /// Robot name.
    pub name: String,
    /// Convention of the rows.
    pub convention: Convention,
    /// One row per joint, base to tip.
    pub joints: Vec<DhJoint>,
    /// `last_t_flange`: the flange in the last DH frame \[m\] (identity for most arms; the
    /// Panda's flange sits 0.107 m beyond joint 7).
    pub flange: Se3,
    /// `flange_t_tool` \[m\].
    pub tool: Se3,
}

/// `RotZ(offset) · TransZ(d) · TransX(a) · RotX(alpha)`: the fixed part of a standard row.
fn standard_fixed(j: &DhJoint) -> Se3 {
    Se3::rot_z(j.offset) * Se3::from_translation(j.a, 0.0, j.d) * Se3::rot_x(j.alpha)
}

/// `RotX(alpha) · TransX(a) · RotZ(offset) · TransZ(d)`: the fixed part of a modified row.
fn modified_fixed(j: &DhJoint) -> Se3 {
    Se3::rot_x(j.alpha)
        * Se3::from_translation(j.a, 0.0, 0.0)
        * Se3::rot_z(j.offset)
        * Se3::from_translation(0.0, 0.0, j.d)
}

/// Most spheres along one link (a radius a thousandth of the link's length needs a thousand).
const MAX_LINK_SPHERES: usize = 10_000;

/// Spheres of `radius` [m] spaced at most one radius apart along the segment from the origin of
/// joint `joint` to `end` (in that joint's frame), as collision geometry of link `joint + 1`.
fn add_link_spheres(
    b: &mut ModelBuilder,
    joint: usize,
    end: &Vector3<f64>,
    radius: f64,
) -> Result<(), Error> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Error::InvalidModel {
            reason: format!("link {} has collision radius {radius}", joint + 1),
        });
    }
    let count = (end.norm() / radius).ceil().max(1.0);
    if count.is_nan() || count > MAX_LINK_SPHERES as f64 {
        return Err(Error::InvalidModel {
            reason: format!(
                "link {} would need {count} collision spheres of radius {radius} \
                 (at most {MAX_LINK_SPHERES})",
                joint + 1
            ),
        });
    }
    let count = count as usize;
    for k in 0..=count {
        let centre = end * (k as f64 / count as f64);
        b.add_collision(Geometry {
            link: format!("link{}", joint + 1),
            parent: Some(joint),
            placement: Se3::new(nalgebra::Matrix3::identity(), centre),
            shape: Shape::Sphere { radius },
        });
    }
    Ok(())
}

impl DhTable {
    /// Builds the model.
    pub fn build(&self) -> Result<Model, Error> {
        if self.joints.is_empty() {
            return Err(Error::InvalidModel {
                reason: "DH table has no rows".into(),
            });
        }
        for (i, j) in self.joints.iter().enumerate() {
            if ![j.a, j.alpha, j.d, j.offset].iter().all(|v| v.is_finite()) {
                return Err(Error::InvalidModel {
                    reason: format!("DH row {} has a non-finite parameter", i + 1),
                });
            }
        }
        let mut b = ModelBuilder::new(&self.name);
        // Joint-frame placements of each joint's successor (next joint or flange), for spheres.
        let mut segments: Vec<(usize, Vector3<f64>)> = Vec::new();
        b.add_frame("base", None, Se3::identity(), FrameKind::Link)?;
        let mut parent = None;
        let mut previous_fixed = Se3::identity();
        for (i, row) in self.joints.iter().enumerate() {
            let n = i + 1;
            let (placement, joint_t_link) = match self.convention {
                Convention::Standard => {
                    let fixed = standard_fixed(row);
                    let placement = previous_fixed;
                    previous_fixed = fixed;
                    (placement, fixed)
                }
                Convention::Modified => (modified_fixed(row), Se3::identity()),
            };
            let id = b.add_joint(
                &format!("joint{n}"),
                parent,
                placement,
                row.kind,
                Vector3::z(),
                row.limits,
            )?;
            b.set_joint_dynamics(id, row.dynamics)?;
            b.add_frame(&format!("link{n}"), Some(id), joint_t_link, FrameKind::Link)?;
            if let Some(inertia) = row.inertia {
                b.add_inertia(&format!("link{n}"), Some(id), &joint_t_link, inertia)?;
            }
            if let Some(prev) = parent {
                segments.push((prev, placement.translation));
            }
            parent = Some(id);
        }
        let last = parent;
        let flange = match self.convention {
            Convention::Standard => previous_fixed * self.flange,
            Convention::Modified => self.flange,
        };
        if let Some(l) = last {
            segments.push((l, flange.translation));
        }
        for (joint, end) in segments {
            if let Some(radius) = self.joints[joint].link_radius {
                add_link_spheres(&mut b, joint, &end, radius)?;
            }
        }
        b.add_frame("flange", last, flange, FrameKind::Operational)?;
        b.add_frame("tool", last, flange * self.tool, FrameKind::Operational)?;
        b.tip("tool");
        b.build()
    }
}
