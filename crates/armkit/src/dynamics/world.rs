//! Spatial algebra on 6-vectors `[linear; angular]` in world coordinates, and the first pass
//! shared by the world-frame algorithms (M⁻¹, the RNEA and ABA derivatives): joint placements,
//! joint axes and body inertias in the world frame.

use nalgebra::{Vector3, Vector6};

use super::BodyInertia;
use crate::kinematics::{forward_kinematics, world_axis};
use crate::model::JointKind;
use crate::{Data, Model};

#[inline(always)]
pub(crate) fn lin(x: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

#[inline(always)]
pub(crate) fn ang(x: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(x[3], x[4], x[5])
}

#[inline(always)]
pub(crate) fn join(l: &Vector3<f64>, a: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

/// The motion cross product `m × x` (both motions): `(ω × x_v + v × x_ω, ω × x_ω)`.
#[inline(always)]
pub(crate) fn motion_cross(m: &Vector6<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (lin(m), ang(m));
    let (xv, xw) = (lin(x), ang(x));
    join(&(w.cross(&xv) + v.cross(&xw)), &w.cross(&xw))
}

/// The dual cross product `m ×* f` (`m` a motion, `f` a force): `(ω × f, ω × n + v × f)`.
#[inline(always)]
pub(crate) fn force_cross(m: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (lin(m), ang(m));
    let (fl, fa) = (lin(f), ang(f));
    join(&w.cross(&fl), &(w.cross(&fa) + v.cross(&fl)))
}

/// Forward kinematics, then each joint's world axis of motion `S` into
/// `data.derivatives.bodies[i].s` and its body inertia about the world origin into `.body`.
/// `q` must have been checked.
pub(crate) fn world_axes_and_inertias(model: &Model, data: &mut Data, q: &[f64]) {
    let _ = forward_kinematics(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let t = &data.joint_placements[i];
        let a = world_axis(&t.rotation, &joint.axis);
        let body = &mut data.derivatives.bodies[i];
        body.s = match joint.kind {
            JointKind::Prismatic => join(&a, &Vector3::zeros()),
            JointKind::Revolute | JointKind::Continuous => join(&t.translation.cross(&a), &a),
        };
        body.body = data.bodies[i].transformed(t);
    }
}

/// `I·x` for an inertia in origin form: `(m·v − h × ω, I_o·ω + h × v)`.
#[inline(always)]
pub(crate) fn inertia_mul(b: &BodyInertia, x: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (lin(x), ang(x));
    let h = &b.first_moment;
    join(
        &(b.mass * v - h.cross(&w)),
        &(b.rotational * w + h.cross(&v)),
    )
}
