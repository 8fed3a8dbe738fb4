//! Analytic derivatives of inverse dynamics, after Carpentier & Mansard, "Analytical
//! derivatives of rigid body dynamics algorithms" (RSS 2018; pinocchio's
//! `computeRNEADerivatives`): `∂τ/∂q`, `∂τ/∂v` and `∂τ/∂a = M(q)`, in O(n²).
//!
//! Everything is in world coordinates. With `S_k` the world axis of joint `k`, a change of
//! `q_k` turns the subtree of `k` rigidly about `S_k` and, besides, changes its velocities and
//! accelerations by the parts that do not turn with it: `∂v = v_λ × S_k` and
//! `∂a = a_λ × S_k + v_λ × (v_λ × S_k) + ∂v × v`. The rigid part cancels in `τ_i = S_iᵀ·F_i`
//! when joint `i` lies in the subtree of `k`, and is `S_k ×* F_k` on the forces seen by the
//! ancestors of `k`. The remaining part of a subtree's force is `Iᶜ·∂a + B·∂v`, with `Iᶜ` the
//! composite inertia and `B` the composite of `x ↦ I·(x × v) + v ×* (I·x) + x ×* (I·v)`.
//! The same with `∂v = S_k`, `∂a = 2·v_λ × S_k + S_k × v` gives `∂τ/∂v`.

use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

use super::world::{
    ang, force_cross, inertia_mul, join, lin, motion_cross, world_axes_and_inertias,
};
use super::{check_forces, check_inputs};
use crate::spatial::so3::hat;
use crate::spatial::Force;
use crate::{Data, Error, Model};

/// The three partial derivatives of inverse dynamics, borrowed from `data`.
#[derive(Clone, Copy, Debug)]
pub struct RneaDerivatives<'a> {
    /// `∂τ/∂q`, nv × nv [N·m/rad] (`data.derivatives.dtau_dq`).
    pub dtau_dq: &'a DMatrix<f64>,
    /// `∂τ/∂v`, nv × nv [N·m·s/rad] (`data.derivatives.dtau_dv`).
    pub dtau_dv: &'a DMatrix<f64>,
    /// `∂τ/∂a = M(q)`, full symmetric, armature included (`data.mass_matrix`).
    pub dtau_da: &'a DMatrix<f64>,
}

/// The derivatives of [`super::rnea`] at `(q, v, a)` into `data.derivatives.dtau_dq`,
/// `.dtau_dv` and `data.mass_matrix`; also leaves `τ` in `data.tau`. Allocation-free.
pub fn rnea_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<RneaDerivatives<'a>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    world_axes_and_inertias(model, data, q);
    from_world(model, data, v, a, None);
    Ok(borrow(data))
}

/// [`rnea_derivatives`] of [`super::rnea_with_forces`], with external forces `fext[i]` on each
/// joint's body (joint frame, applied by the environment on the robot).
pub fn rnea_derivatives_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: &[Force],
) -> Result<RneaDerivatives<'a>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    check_forces(model, fext)?;
    world_axes_and_inertias(model, data, q);
    from_world(model, data, v, a, Some(fext));
    Ok(borrow(data))
}

fn borrow(data: &Data) -> RneaDerivatives<'_> {
    RneaDerivatives {
        dtau_dq: &data.derivatives.dtau_dq,
        dtau_dv: &data.derivatives.dtau_dv,
        dtau_da: &data.mass_matrix,
    }
}

/// `B₂₂` of one body: `[ω]×·I_o − I_o·[ω]× − [v]×[h]× − [h]×[v]× − [n]×` for velocity
/// `(v, ω)`, first moment `h`, rotational inertia `I_o` and angular momentum `n`.
#[inline(always)]
fn variation(
    w: &Vector3<f64>,
    v: &Vector3<f64>,
    h: &Vector3<f64>,
    io: &Matrix3<f64>,
    n: &Vector3<f64>,
) -> Matrix3<f64> {
    let k = hat(w) * io;
    // [v]×[h]× + [h]×[v]× = v·hᵀ + h·vᵀ − 2(v·h)·1.
    let vh = v * h.transpose();
    k + k.transpose() - vh - vh.transpose() + Matrix3::identity() * (2.0 * v.dot(h)) - hat(n)
}

/// `B·x = (−2·p × x_ω, B₂₂·x_ω)`.
#[inline(always)]
fn variation_mul(p: &Vector3<f64>, b22: &Matrix3<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let xw = ang(x);
    join(&(-2.0 * p.cross(&xw)), &(b22 * xw))
}

/// The recursion after [`world_axes_and_inertias`]: outward velocities, accelerations and the
/// per-joint derivative directions; inward composites and the matrix entries.
pub(super) fn from_world(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    a: &[f64],
    fext: Option<&[Force]>,
) {
    let n = model.nv();
    let w = &mut data.derivatives;
    let base = join(&(-model.gravity), &Vector3::zeros());
    for (i, joint) in model.joints.iter().enumerate() {
        let (vp, ap) = match joint.parent {
            Some(p) => (w.bodies[p].v, w.bodies[p].a),
            None => (Vector6::zeros(), base),
        };
        let b = &mut w.bodies[i];
        let s = b.s;
        b.dv_dq = motion_cross(&vp, &s);
        b.v = vp + s * v[i];
        b.a = ap + s * a[i] + b.dv_dq * v[i];
        b.da_dq = motion_cross(&ap, &s) + motion_cross(&vp, &b.dv_dq);
        b.da_dv = 2.0 * b.dv_dq;
        let momentum = inertia_mul(&b.body, &b.v);
        let mut f = inertia_mul(&b.body, &b.a) + force_cross(&b.v, &momentum);
        if let Some(fext) = fext {
            let fw = data.joint_placements[i].act_force(&fext[i]);
            f -= fw.to_vector();
        }
        b.force = f;
        b.composite = b.body;
        b.momentum = lin(&momentum);
        b.variation = variation(
            &ang(&b.v),
            &lin(&b.v),
            &b.body.first_moment,
            &b.body.rotational,
            &ang(&momentum),
        );
    }
    let dq = w.dtau_dq.as_mut_slice(); // column-major: (i, k) at k·n + i
    let dv = w.dtau_dv.as_mut_slice();
    let m = data.mass_matrix.as_mut_slice();
    dq.fill(0.0);
    dv.fill(0.0);
    m.fill(0.0);
    for i in (0..n).rev() {
        let b = w.bodies[i];
        data.tau[i] = b.s.dot(&b.force);
        // Row i against joint i and its ancestors k: S_iᵀ·(Iᶜ_i·∂a_k + B_i·∂v_k).
        let row_i = inertia_mul(&b.composite, &b.s);
        let row_b = join(
            &Vector3::zeros(),
            &(2.0 * b.momentum.cross(&lin(&b.s)) + b.variation.transpose() * ang(&b.s)),
        );
        let own = std::iter::once(i).chain(w.ancestors[i].iter().copied());
        for k in own {
            let bk = &w.bodies[k];
            dq[k * n + i] = row_i.dot(&bk.da_dq) + row_b.dot(&bk.dv_dq);
            dv[k * n + i] = row_i.dot(&bk.da_dv) + row_b.dot(&bk.s);
            let mk = row_i.dot(&bk.s);
            m[k * n + i] = mk;
            m[i * n + k] = mk;
        }
        // Column i for the ancestors of i: S_kᵀ·(S_i ×* F_i + Iᶜ_i·∂a_i + B_i·∂v_i).
        let z_dq = force_cross(&b.s, &b.force)
            + inertia_mul(&b.composite, &b.da_dq)
            + variation_mul(&b.momentum, &b.variation, &b.dv_dq);
        let z_dv =
            inertia_mul(&b.composite, &b.da_dv) + variation_mul(&b.momentum, &b.variation, &b.s);
        for &k in &w.ancestors[i] {
            let sk = &w.bodies[k].s;
            dq[i * n + k] = sk.dot(&z_dq);
            dv[i * n + k] = sk.dot(&z_dv);
        }
        if let Some(p) = model.joints[i].parent {
            let parent = &mut w.bodies[p];
            parent.composite.add(&b.composite);
            parent.momentum += b.momentum;
            parent.variation += b.variation;
            parent.force += b.force;
        }
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let armature = joint.dynamics.armature;
        m[i * n + i] += armature;
        data.tau[i] += armature * a[i];
    }
}
