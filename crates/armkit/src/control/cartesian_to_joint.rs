//! Mapping a Cartesian goal pose to joint positions. [`DlsStep`] takes damped-least-squares
//! Jacobian steps (Wampler 1986; Nakamura & Hanafusa 1986): `Δq = Jᵀ·(J·Jᵀ + λ²·I)⁻¹·e`, with
//! `e` the pose error of the goal from the forward kinematics of the seed. An analytic IK
//! solver can implement [`CartesianToJoint`] in its place.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::{check_finite, check_positive, ControlError};
use crate::kinematics::{frame_jacobian, frame_placement, ReferenceFrame};
use crate::spatial::{so3, Se3};
use crate::{Data, Model};

/// Maps a goal pose of a frame to joint positions near a seed.
pub trait CartesianToJoint {
    /// Joint positions \[rad\] into `q_out` that put the mapped frame at `world_t_goal`, starting
    /// from (and staying near) `q_seed`. Allocation-free.
    fn solve(
        &mut self,
        model: &Model,
        data: &mut Data,
        world_t_goal: &Se3,
        q_seed: &[f64],
        q_out: &mut [f64],
    ) -> Result<(), ControlError>;
}

/// Pose error `[p_goal − p; log(R_goal·Rᵀ)]` in world axes [m, rad]: the twist (frame-origin
/// velocity and angular velocity, world axes) that moves `world_t_frame` to `world_t_goal` in
/// unit time.
pub fn pose_error(world_t_goal: &Se3, world_t_frame: &Se3) -> Vector6<f64> {
    let dp: Vector3<f64> = world_t_goal.translation - world_t_frame.translation;
    let dr = so3::log(&(world_t_goal.rotation * world_t_frame.rotation.transpose()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Damped-least-squares Jacobian steps on one frame, with the Jacobian in
/// [`ReferenceFrame::LocalWorldAligned`].
#[derive(Clone, Debug, PartialEq)]
pub struct DlsStep {
    frame: usize,
    damping: f64,
    iterations: usize,
}

impl DlsStep {
    /// Steps for `frame` with damping `λ` (in the units of the pose error; 1e-3 to 1e-2 is
    /// typical) and `iterations` Newton steps per solve (1 suffices at 500 Hz–1 kHz, where
    /// the goal moves little per cycle and the residual is corrected in the next cycle).
    pub fn new(
        model: &Model,
        frame: usize,
        damping: f64,
        iterations: usize,
    ) -> Result<Self, ControlError> {
        if frame >= model.frames.len() {
            return Err(crate::Error::UnknownFrame {
                name: format!("#{frame}"),
            }
            .into());
        }
        check_positive("damping", None, damping, false)?;
        if iterations == 0 {
            return Err(ControlError::InvalidParameter {
                name: "iterations",
                axis: None,
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(Self {
            frame,
            damping,
            iterations,
        })
    }

    /// The frame it maps.
    pub fn frame(&self) -> usize {
        self.frame
    }
}

impl CartesianToJoint for DlsStep {
    fn solve(
        &mut self,
        model: &Model,
        data: &mut Data,
        world_t_goal: &Se3,
        q_seed: &[f64],
        q_out: &mut [f64],
    ) -> Result<(), ControlError> {
        let n = model.nv();
        if q_out.len() != n {
            return Err(ControlError::DimensionMismatch {
                what: "q_out",
                expected: n,
                actual: q_out.len(),
            });
        }
        check_finite(
            "world_t_goal",
            world_t_goal
                .rotation
                .iter()
                .chain(world_t_goal.translation.iter()),
        )?;
        model.check_q(q_seed)?;
        q_out.copy_from_slice(q_seed);
        let lambda2 = self.damping * self.damping;
        for _ in 0..self.iterations {
            frame_jacobian(
                model,
                data,
                q_out,
                self.frame,
                ReferenceFrame::LocalWorldAligned,
            )?;
            let world_t_frame = frame_placement(model, data, self.frame);
            let e = pose_error(world_t_goal, &world_t_frame);
            let j = &data.jacobian;
            let mut jjt = Matrix6::identity() * lambda2;
            for c in 0..n {
                let col = j.fixed_view::<6, 1>(0, c);
                jjt += col * col.transpose();
            }
            let y = jjt
                .cholesky()
                .ok_or(ControlError::Singular {
                    damping: self.damping,
                })?
                .solve(&e);
            for (c, q) in q_out.iter_mut().enumerate() {
                *q += j.fixed_view::<6, 1>(0, c).dot(&y);
            }
        }
        Ok(())
    }
}
