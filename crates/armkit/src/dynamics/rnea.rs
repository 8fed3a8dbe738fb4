//! RNEA, the recursive Newton–Euler algorithm for inverse dynamics (Luh, Walker & Paul 1980;
//! Featherstone 2008, §5.3): `τ = M(q)·a + C(q, v)·v + g(q) − Σ J_iᵀ·f_ext,i`, the joints'
//! armature included in `M` (`armature_i·a_i`, as pinocchio).
//!
//! Without external forces, axis-aligned serial chains run in joint frames turned to rotate
//! about z ([`super::axis_chain`]); everything else in the model's joint frames.

use nalgebra::DVector;

use super::axis_chain::{
    add, add_force_to_parent, cross, inertia_mul, motion_in, with_perm, AxisLink, Vec3,
};
use super::{check_forces, check_inputs};
use crate::kinematics::local_placements;
use crate::spatial::trig::sin_cos_slice;
use crate::spatial::{Force, Motion};
use crate::{Data, Error, Model};

/// Joint torques [N·m or N] for positions `q`, velocities `v` and accelerations `a`, into
/// `data.tau`. Allocation-free.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    run(model, data, q, v, a, None);
    Ok(&data.tau)
}

/// RNEA with external forces `fext[i]` on each joint's body (joint frame, applied by the
/// environment on the robot).
pub fn rnea_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: &[Force],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    check_forces(model, fext)?;
    run(model, data, q, v, a, Some(fext));
    Ok(&data.tau)
}

pub(super) fn run(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<&[Force]>,
) {
    recursion(model, data, q, v, a, fext);
    for (i, joint) in model.joints.iter().enumerate() {
        data.tau[i] += joint.dynamics.armature * a[i];
    }
}

/// The recursion, without the armature's `armature·a`.
fn recursion(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<&[Force]>,
) {
    if let (Some(links), None) = (&data.axis_chain, fext) {
        let n = model.nv();
        sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
        let g = model.gravity;
        rnea_turned(
            links,
            &[g.x, g.y, g.z],
            &mut data.axis_forces,
            &data.sin,
            &data.cos,
            v,
            a,
            data.tau.as_mut_slice(),
        );
        return;
    }
    let base_acceleration = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    local_placements(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[i];
        let s = data.subspaces[i];
        let vj = s * v[i];
        let (vi, ai) = match joint.parent {
            Some(p) => (
                local.act_inv_motion(&data.velocities[p]) + vj,
                local.act_inv_motion(&data.accelerations[p]),
            ),
            None => (vj, local.act_inv_motion(&base_acceleration)),
        };
        let ai = ai + s * a[i] + vi.cross(&vj);
        data.velocities[i] = vi;
        data.accelerations[i] = ai;
        let body = &data.bodies[i];
        let mut f = body.mul(&ai) + vi.cross_force(&body.mul(&vi));
        if let Some(fext) = fext {
            f -= fext[i];
        }
        data.forces[i] = f;
    }
    for i in (0..model.nv()).rev() {
        let f = data.forces[i];
        data.tau[i] = data.subspaces[i].dot(&f);
        if let Some(p) = model.joints[i].parent {
            let fp = data.local_placements[i].act_force(&f);
            data.forces[p] += fp;
        }
    }
}

/// The outward state of RNEA at one body: velocity `(ω, v)` and spatial acceleration
/// `(α, a)` of the turned frame, in that frame.
#[derive(Clone, Copy)]
struct Kinematics {
    w: Vec3,
    v: Vec3,
    dw: Vec3,
    dv: Vec3,
}

/// One outward step across joint `i` with rate `qd` and acceleration `qdd`, then the body's
/// force `I·a + v ×* I·v` into `force`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rnea_out<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    qd: f64,
    qdd: f64,
    parent: &Kinematics,
    this: &mut Kinematics,
    force: &mut [Vec3; 2],
) {
    let [mut w, v] = motion_in::<A, B, C>(link, s, c, &parent.w, &parent.v);
    let [mut dw, mut dv] = motion_in::<A, B, C>(link, s, c, &parent.dw, &parent.dv);
    w[2] += qd;
    // v × (e_z·qd): angular ω × e_z·qd, linear v × e_z·qd.
    dw[0] += w[1] * qd;
    dw[1] -= w[0] * qd;
    dw[2] += qdd;
    dv[0] += v[1] * qd;
    dv[1] -= v[0] * qd;
    let body = &link.body;
    let (fa, na) = inertia_mul(body, &dw, &dv);
    let (fv, nv) = inertia_mul(body, &w, &v);
    // v ×* (f, n) = (ω × f, ω × n + v × f).
    let wf = cross(&w, &fv);
    let wn = cross(&w, &nv);
    let vf = cross(&v, &fv);
    *force = [
        add(&fa, &wf),
        [
            na[0] + wn[0] + vf[0],
            na[1] + wn[1] + vf[1],
            na[2] + wn[2] + vf[2],
        ],
    ];
    *this = Kinematics { w, v, dw, dv };
}

/// RNEA on the turned chain (Featherstone 2008, §5.3, in joint frames turned to rotate about
/// z): velocities and accelerations outward with gravity as the base acceleration, forces
/// inward, `τ_i` the z moment of body `i`'s force. `forces` has one entry per joint; `sin`,
/// `cos` hold `sin q`, `cos q`. Torques go into `tau`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn rnea_turned(
    links: &[AxisLink],
    gravity: &Vec3,
    forces: &mut [[Vec3; 2]],
    sin: &[f64],
    cos: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &mut [f64],
) {
    let mut state = Kinematics {
        w: [0.0; 3],
        v: [0.0; 3],
        dw: [0.0; 3],
        dv: [-gravity[0], -gravity[1], -gravity[2]],
    };
    for (i, link) in links.iter().enumerate() {
        let parent = state;
        let (s, c) = (sin[i], cos[i]);
        with_perm!(
            link.perm,
            rnea_out(link, s, c, v[i], a[i], &parent, &mut state, &mut forces[i])
        );
    }
    for i in (0..links.len()).rev() {
        tau[i] = forces[i][1][2];
        if i > 0 {
            let (head, tail) = forces.split_at_mut(i);
            let link = &links[i];
            with_perm!(
                link.perm,
                add_force_to_parent(link, sin[i], cos[i], &tail[0], &mut head[i - 1])
            );
        }
    }
}
