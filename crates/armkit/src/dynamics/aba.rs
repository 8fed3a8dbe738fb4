//! ABA, the articulated-body algorithm for forward dynamics (Featherstone 1983; Featherstone
//! 2008, §7.3): `a = M(q)⁻¹·(τ − C(q, v)·v − g(q) + Σ J_iᵀ·f_ext,i)` in O(n).

use nalgebra::{DVector, Matrix3, Matrix6, Vector6};

use super::{check_forces, check_inputs};
use crate::kinematics::local_placements;
use crate::spatial::{so3::hat, Force, Motion, Se3};
use crate::{Data, Error, Model};

/// Joint accelerations [rad/s² or m/s²] for torques `tau`, into `data.ddq`. Allocation-free.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("tau", tau)])?;
    run(model, data, q, v, tau, None);
    Ok(&data.ddq)
}

/// ABA with external forces `fext[i]` on each joint's body (joint frame, applied by the
/// environment on the robot).
pub fn aba_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: &[Force],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("tau", tau)])?;
    check_forces(model, fext)?;
    run(model, data, q, v, tau, Some(fext));
    Ok(&data.ddq)
}

/// `X·Ia·Xᵀ` for the force transform `X` of `t` = `parent_t_child`, block by block: with
/// `Ia = [[A, B], [Bᵀ, C]]` rotated to `A', B', C'` and `P = [p]×`, the parent blocks are
/// `A'`, `B' − A'·P` and `C' + P·B' − B'ᵀ·P − P·A'·P`.
fn transform_articulated(t: &Se3, ia: &Matrix6<f64>) -> Matrix6<f64> {
    let r = &t.rotation;
    let rt = r.transpose();
    let a: Matrix3<f64> = r * ia.fixed_view::<3, 3>(0, 0) * rt;
    let b: Matrix3<f64> = r * ia.fixed_view::<3, 3>(0, 3) * rt;
    let c: Matrix3<f64> = r * ia.fixed_view::<3, 3>(3, 3) * rt;
    let p = hat(&t.translation);
    let ap = a * p;
    let b_p = b - ap;
    let pb = p * b;
    let c_p = c + pb + pb.transpose() - p * ap;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b_p);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&b_p.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&c_p);
    out
}

fn run(model: &Model, data: &mut Data, q: &[f64], v: &[f64], tau: &[f64], fext: Option<&[Force]>) {
    let n = model.nv();
    // Pass 1: velocities, bias accelerations and the bodies' own inertias and bias forces.
    local_placements(model, data, q);
    let s = &mut data.scratch;
    for (i, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[i];
        let vj = data.subspaces[i] * v[i];
        let vi = match joint.parent {
            Some(p) => local.act_inv_motion(&data.velocities[p]) + vj,
            None => vj,
        };
        data.velocities[i] = vi;
        s.bias_accel[i] = vi.cross(&vj);
        let body = &data.bodies[i];
        s.articulated[i] = body.to_matrix();
        let mut pa = vi.cross_force(&body.mul(&vi));
        if let Some(fext) = fext {
            pa -= fext[i];
        }
        s.bias[i] = pa.to_vector();
    }
    // Pass 2: articulated inertias and bias forces, tip to base.
    for i in (0..n).rev() {
        let si = data.subspaces[i].to_vector();
        let u = s.articulated[i] * si;
        let d_inv = 1.0 / si.dot(&u);
        let ui = tau[i] - si.dot(&s.bias[i]);
        s.u_vec[i] = u;
        s.d_inv[i] = d_inv;
        s.u_scalar[i] = ui;
        if let Some(p) = model.joints[i].parent {
            let ia = s.articulated[i] - (u * u.transpose()) * d_inv;
            let c = s.bias_accel[i].to_vector();
            let pa: Vector6<f64> = s.bias[i] + ia * c + u * (ui * d_inv);
            let local = &data.local_placements[i];
            let moved = transform_articulated(local, &ia);
            s.articulated[p] += moved;
            let fp = local.act_force(&Force::from_vector(&pa)).to_vector();
            s.bias[p] += fp;
        }
    }
    // Pass 3: accelerations, base to tip.
    let base_acceleration = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for (i, joint) in model.joints.iter().enumerate() {
        let local = &data.local_placements[i];
        let ap = match joint.parent {
            Some(p) => local.act_inv_motion(&data.accelerations[p]),
            None => local.act_inv_motion(&base_acceleration),
        };
        let ai = ap + s.bias_accel[i];
        let ddq = (s.u_scalar[i] - s.u_vec[i].dot(&ai.to_vector())) * s.d_inv[i];
        data.ddq[i] = ddq;
        data.accelerations[i] = ai + data.subspaces[i] * ddq;
    }
}
