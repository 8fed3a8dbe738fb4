//! The exact product-of-exponentials form of a 6R chain, taken from a [`Model`] at `q = 0`
//! (Brockett, "Robotic manipulators and the product of exponentials formula", 1984):
//! `base_t_frame(q) = Π exp(ξᵢ qᵢ) · base_t_frame(0)` with each twist `ξᵢ` a rotation about the
//! line through `o[i]` along `h[i]` (base frame).
//!
//! The analytic solvers solve an idealised copy of this geometry (axes made exactly parallel
//! or intersecting); when the model deviates from the ideal by more than round-off, their
//! answers are polished here by Newton steps on the exact chain.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::IkError;
use crate::kinematics::{forward_kinematics, frame_placement};
use crate::model::{Data, JointKind, Model};
use crate::spatial::{so3, Se3};

/// A serial 6R chain in product-of-exponentials form.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Chain6 {
    /// Unit joint axes in the base frame at `q = 0`.
    pub h: [Vector3<f64>; 6],
    /// A point on each axis (the joint frame origin) in the base frame at `q = 0` [m].
    pub o: [Vector3<f64>; 6],
    /// `base_t_frame` at `q = 0`.
    pub home: Se3,
}

impl Chain6 {
    /// The chain from the base to `frame`, which must be carried by six revolute joints
    /// `0..6` in series.
    pub fn from_model(model: &Model, frame: usize, solver: &'static str) -> Result<Self, IkError> {
        let not = |reason: String| IkError::NotApplicable { solver, reason };
        let f = model.frames.get(frame).ok_or_else(|| {
            IkError::Input(crate::Error::UnknownFrame {
                name: format!("#{frame}"),
            })
        })?;
        if model.nv() != 6 {
            return Err(not(format!("the model has {} joints, not 6", model.nv())));
        }
        for (i, j) in model.joints.iter().enumerate() {
            if j.kind == JointKind::Prismatic {
                return Err(not(format!("joint '{}' is prismatic", j.name)));
            }
            if j.parent != i.checked_sub(1) {
                return Err(not("the joints do not form a serial chain".into()));
            }
        }
        if f.parent != Some(5) {
            return Err(not(format!("frame '{}' is not carried by joint 6", f.name)));
        }
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &[0.0; 6])?;
        let mut h = [Vector3::zeros(); 6];
        let mut o = [Vector3::zeros(); 6];
        for i in 0..6 {
            let p = &data.joint_placements[i];
            h[i] = p.rotation * model.joints[i].axis.vector();
            o[i] = p.translation;
        }
        Ok(Self {
            h,
            o,
            home: frame_placement(model, &data, frame),
        })
    }

    /// `base_t_frame(q)`.
    pub fn fk(&self, q: &[f64; 6]) -> Se3 {
        let mut acc = Se3::identity();
        for (i, &qi) in q.iter().enumerate() {
            acc = acc * self.joint_motion(i, qi);
        }
        acc * self.home
    }

    fn joint_motion(&self, i: usize, q: f64) -> Se3 {
        let r = so3::exp(&(self.h[i] * q));
        Se3::new(r, self.o[i] - r * self.o[i])
    }

    /// Pose error `[p_target − p; log(R_target·Rᵀ)]` [m, rad] at `q`.
    fn error(&self, target: &Se3, q: &[f64; 6]) -> Vector6<f64> {
        let t = self.fk(q);
        let dp = target.translation - t.translation;
        let dr = so3::log(&(target.rotation * t.rotation.transpose()));
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }

    /// Newton steps on the exact chain from `q`; keeps a step only when it reduces the error.
    /// Returns the final error norm.
    pub fn refine(&self, target: &Se3, q: &mut [f64; 6], iterations: usize) -> f64 {
        let mut e = self.error(target, q);
        for _ in 0..iterations {
            if e.norm() < 1e-14 {
                break;
            }
            let j = self.jacobian(q);
            let Some(dq) = j.lu().solve(&e) else { break };
            let mut trial = *q;
            for (t, d) in trial.iter_mut().zip(dq.iter()) {
                *t += d;
            }
            let e_new = self.error(target, &trial);
            if e_new.norm() >= e.norm() {
                break;
            }
            *q = trial;
            e = e_new;
        }
        e.norm()
    }

    /// The 6×6 Jacobian of the frame origin velocity and angular velocity (base axes).
    fn jacobian(&self, q: &[f64; 6]) -> Matrix6<f64> {
        let mut acc = Se3::identity();
        let mut axes = [(Vector3::zeros(), Vector3::zeros()); 6];
        for i in 0..6 {
            axes[i] = (acc.rotation * self.h[i], acc.transform_point(&self.o[i]));
            acc = acc * self.joint_motion(i, q[i]);
        }
        let p = (acc * self.home).translation;
        let mut j = Matrix6::zeros();
        for (i, (w, c)) in axes.iter().enumerate() {
            let v = w.cross(&(p - c));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(w);
        }
        j
    }
}

/// Whether two unit directions are parallel (or anti-parallel) within `tol` [rad].
pub(crate) fn parallel(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    a.cross(b).norm() <= tol
}

/// The point closest to all the lines `(o[i], h[i])` in the least-squares sense, and the
/// largest distance from it to one of them [m]. `None` when the lines are all parallel.
pub(crate) fn common_point(lines: &[(Vector3<f64>, Vector3<f64>)]) -> Option<(Vector3<f64>, f64)> {
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    for (o, h) in lines {
        let m = Matrix3::identity() - h * h.transpose();
        a += m;
        b += m * o;
    }
    let w = a.lu().solve(&b)?;
    if !w.iter().all(|v| v.is_finite()) || a.determinant().abs() < 1e-9 {
        return None;
    }
    let worst = lines
        .iter()
        .map(|(o, h)| h.cross(&(w - o)).norm())
        .fold(0.0, f64::max);
    Some((w, worst))
}
