//! Frame Jacobians and their time derivatives.
//!
//! The three reference frames follow pinocchio's definitions; rows are linear first:
//! - [`ReferenceFrame::LocalWorldAligned`]: velocity of the frame origin and angular velocity,
//!   both in world axes (the "geometric Jacobian" of most textbooks);
//! - [`ReferenceFrame::Local`]: the same velocity in the frame's own axes;
//! - [`ReferenceFrame::World`]: the spatial velocity in world coordinates, whose linear part is
//!   the velocity of the body point that coincides with the world origin.

use nalgebra::{Matrix6xX, Vector3};

use super::fk::{forward_kinematics, forward_kinematics_velocity, frame_placement, world_velocity};
use crate::model::{Axis, Data, JointKind, Model};
use crate::Error;

/// The frame in which a Jacobian expresses velocities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Spatial velocity in world coordinates.
    World,
    /// Frame velocity in the frame's own axes.
    Local,
    /// Frame-origin velocity in world axes.
    LocalWorldAligned,
}

impl std::str::FromStr for ReferenceFrame {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "world" => Ok(Self::World),
            "local" => Ok(Self::Local),
            "local_world_aligned" => Ok(Self::LocalWorldAligned),
            _ => Err(format!(
                "unknown reference '{s}' (expected world, local or local_world_aligned)"
            )),
        }
    }
}

impl ReferenceFrame {
    /// The name used on the command line and in JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Self::World => "world",
            Self::Local => "local",
            Self::LocalWorldAligned => "local_world_aligned",
        }
    }
}

/// The joint axis in world axes: a column of the joint's rotation for coordinate axes.
#[inline(always)]
pub(crate) fn world_axis(r: &nalgebra::Matrix3<f64>, axis: &Axis) -> Vector3<f64> {
    match axis {
        Axis::X => r.column(0).into(),
        Axis::Y => r.column(1).into(),
        Axis::Z => r.column(2).into(),
        Axis::Other(v) => r * v,
    }
}

pub(crate) fn check_frame(model: &Model, frame: usize) -> Result<(), Error> {
    if frame >= model.frames.len() {
        return Err(Error::UnknownFrame {
            name: format!("#{frame}"),
        });
    }
    Ok(())
}

/// Computes forward kinematics and the 6 × nv Jacobian of `frame` into `data.jacobian`.
/// Columns of joints that do not move the frame are zero. Allocation-free.
pub fn frame_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: usize,
    reference: ReferenceFrame,
) -> Result<&'a Matrix6xX<f64>, Error> {
    check_frame(model, frame)?;
    forward_kinematics(model, data, q)?;
    let world_t_frame = frame_placement(model, data, frame);
    let p_f = world_t_frame.translation;
    let r_f_t = world_t_frame.rotation.transpose();
    data.jacobian.fill(0.0);
    let mut next = model.frames[frame].parent;
    while let Some(j) = next {
        let joint = &model.joints[j];
        let placement = &data.joint_placements[j];
        let a = world_axis(&placement.rotation, &joint.axis);
        let p_j = placement.translation;
        let (mut linear, mut angular) = match joint.kind {
            JointKind::Prismatic => (a, Vector3::zeros()),
            JointKind::Revolute | JointKind::Continuous => match reference {
                ReferenceFrame::World => (p_j.cross(&a), a),
                _ => (a.cross(&(p_f - p_j)), a),
            },
        };
        if reference == ReferenceFrame::Local {
            linear = r_f_t * linear;
            angular = r_f_t * angular;
        }
        let mut col = data.jacobian.column_mut(j);
        col.fixed_rows_mut::<3>(0).copy_from(&linear);
        col.fixed_rows_mut::<3>(3).copy_from(&angular);
        next = joint.parent;
    }
    Ok(&data.jacobian)
}

/// Computes the Jacobian of `frame` into `data.jacobian` and its time derivative `dJ/dt` along
/// the joint velocity `v` into `data.jacobian_dot`, in the same reference. Allocation-free.
pub fn frame_jacobian_time_variation<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    frame: usize,
    reference: ReferenceFrame,
) -> Result<&'a Matrix6xX<f64>, Error> {
    check_frame(model, frame)?;
    forward_kinematics_velocity(model, data, q, v)?;
    let world_t_frame = frame_placement(model, data, frame);
    let p_f = world_t_frame.translation;
    let r_f_t = world_t_frame.rotation.transpose();
    // Velocity of the frame origin and angular velocity of the frame, world axes.
    let (pdot_f, w_f) = match model.frames[frame].parent {
        Some(j) => {
            let (v_j, w_j) = world_velocity(data, j);
            (
                v_j + w_j.cross(&(p_f - data.joint_placements[j].translation)),
                w_j,
            )
        }
        None => (Vector3::zeros(), Vector3::zeros()),
    };
    data.jacobian.fill(0.0);
    data.jacobian_dot.fill(0.0);
    let mut next = model.frames[frame].parent;
    while let Some(j) = next {
        let joint = &model.joints[j];
        let placement = &data.joint_placements[j];
        let a = world_axis(&placement.rotation, &joint.axis);
        let p_j = placement.translation;
        let (pdot_j, w_j) = world_velocity(data, j);
        let adot = w_j.cross(&a);
        let (mut lin, mut ang, mut lin_dot, mut ang_dot) = match joint.kind {
            JointKind::Prismatic => (a, Vector3::zeros(), adot, Vector3::zeros()),
            JointKind::Revolute | JointKind::Continuous => match reference {
                ReferenceFrame::World => {
                    (p_j.cross(&a), a, pdot_j.cross(&a) + p_j.cross(&adot), adot)
                }
                _ => (
                    a.cross(&(p_f - p_j)),
                    a,
                    adot.cross(&(p_f - p_j)) + a.cross(&(pdot_f - pdot_j)),
                    adot,
                ),
            },
        };
        if reference == ReferenceFrame::Local {
            // J_local = Rᵀ·J_lwa, so dJ_local = Rᵀ·(dJ_lwa − [ω_f]×·J_lwa).
            lin_dot = r_f_t * (lin_dot - w_f.cross(&lin));
            ang_dot = r_f_t * (ang_dot - w_f.cross(&ang));
            lin = r_f_t * lin;
            ang = r_f_t * ang;
        }
        let mut col = data.jacobian.column_mut(j);
        col.fixed_rows_mut::<3>(0).copy_from(&lin);
        col.fixed_rows_mut::<3>(3).copy_from(&ang);
        let mut col = data.jacobian_dot.column_mut(j);
        col.fixed_rows_mut::<3>(0).copy_from(&lin_dot);
        col.fixed_rows_mut::<3>(3).copy_from(&ang_dot);
        next = joint.parent;
    }
    Ok(&data.jacobian_dot)
}
