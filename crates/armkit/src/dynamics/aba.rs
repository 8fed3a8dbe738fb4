//! ABA, the articulated-body algorithm for forward dynamics (Featherstone 1983; Featherstone
//! 2008, §7.3): `a = M(q)⁻¹·(τ − C(q, v)·v − g(q) + Σ J_iᵀ·f_ext,i)` in O(n).
//!
//! Without external forces, axis-aligned serial chains run in joint frames turned to rotate
//! about z ([`super::axis_chain`]); everything else in the model's joint frames.

use nalgebra::{DVector, Matrix3, Matrix6, Vector6};

use super::axis_chain::{
    add, add_force_to_parent, cross, inertia_mul, motion_in, rotate_z_sym, sym_rows, with_perm,
    AxisLink, Vec3, SYM,
};
use super::{check_forces, check_inputs};
use crate::kinematics::local_placements;
use crate::spatial::trig::sin_cos_slice;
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

pub(super) fn run(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
) {
    let n = model.nv();
    if let (Some(links), None) = (&data.axis_chain, fext) {
        sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
        let g = model.gravity;
        aba_turned(
            links,
            &[g.x, g.y, g.z],
            &mut data.axis_aba,
            &data.sin,
            &data.cos,
            v,
            tau,
            data.ddq.as_mut_slice(),
        );
        return;
    }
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
        let d_inv = 1.0 / (si.dot(&u) + model.joints[i].dynamics.armature);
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

/// An articulated-body inertia in a turned frame, as blocks of the matrix acting on
/// `[linear; angular]` motions: `f = A·v + B·ω`, `n = Bᵀ·v + C·ω`. `A`, `C` symmetric in the
/// storage order `(xx, yy, zz, xy, xz, yz)` [kg, kg·m²]; `B` by rows [kg·m].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Articulated {
    a: [f64; 6],
    b: [[f64; 3]; 3],
    c: [f64; 6],
}

/// The per-joint results of the inward pass that the outward pass reads: `U = Ia·S`
/// (`[linear; angular]`), `1/D`, `u = τ − Sᵀ·pA`, and the bias acceleration `c = v × S·q̇`
/// (its x, y components: linear then angular; the z components are zero).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct AbaJoint {
    art: Articulated,
    bias: [Vec3; 2],
    u_vec: [Vec3; 2],
    d_inv: f64,
    u: f64,
    c: [f64; 4],
}

/// `Rz(θ)·M·Rz(θ)ᵀ` of a general 3×3 (rows), `(s, c)` = `(sin θ, cos θ)`.
#[inline(always)]
fn rotate_z_general(m: &[[f64; 3]; 3], s: f64, c: f64) -> [[f64; 3]; 3] {
    let rows = [
        [
            c * m[0][0] - s * m[1][0],
            c * m[0][1] - s * m[1][1],
            c * m[0][2] - s * m[1][2],
        ],
        [
            s * m[0][0] + c * m[1][0],
            s * m[0][1] + c * m[1][1],
            s * m[0][2] + c * m[1][2],
        ],
        m[2],
    ];
    rows.map(|r| [c * r[0] - s * r[1], s * r[0] + c * r[1], r[2]])
}

/// `X*·Ia·X⁻¹` into the parent's turned frame for `X = (P·Rz(θ), p)`, added into `out`:
/// with the rotated blocks `A', B', C'` and `[p]×`, the parent blocks are `A'`,
/// `B' − A'·[p]×` and `C' + [p]×·B' − B'ᵀ·[p]× − [p]×·A'·[p]×` (Featherstone 2008, §2.21).
#[inline(always)]
fn carry_articulated<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    ia: &Articulated,
    out: &mut Articulated,
) {
    let perm = [A, B, C];
    let sg = link.sign;
    let ra = sym_rows(&rotate_z_sym(&ia.a, s, c));
    let rb = rotate_z_general(&ia.b, s, c);
    let rc = sym_rows(&rotate_z_sym(&ia.c, s, c));
    // P·M·Pᵀ: entry (i, j) is σ_i·σ_j·M[perm i][perm j].
    let turn = |m: &[[f64; 3]; 3]| {
        let mut t = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                t[i][j] = sg[i] * sg[j] * m[perm[i]][perm[j]];
            }
        }
        t
    };
    let (a, b, cc) = (turn(&ra), turn(&rb), turn(&rc));
    let p = &link.offset;
    // Column j of M·[p]× is M·(p × e_j); [p]×·M column j is p × M[:, j].
    let px_cols = [[0.0, p[2], -p[1]], [-p[2], 0.0, p[0]], [p[1], -p[0], 0.0]];
    let times_px = |m: &[[f64; 3]; 3]| {
        let mut t = [[0.0; 3]; 3];
        for (j, col) in px_cols.iter().enumerate() {
            for i in 0..3 {
                t[i][j] = m[i][0] * col[0] + m[i][1] * col[1] + m[i][2] * col[2];
            }
        }
        t
    };
    let px_times = |m: &[[f64; 3]; 3]| {
        let mut t = [[0.0; 3]; 3];
        for j in 0..3 {
            let col = cross(p, &[m[0][j], m[1][j], m[2][j]]);
            for i in 0..3 {
                t[i][j] = col[i];
            }
        }
        t
    };
    let ap = times_px(&a);
    let pb = px_times(&b);
    let pap = px_times(&ap);
    for (k, &(i, j)) in SYM.iter().enumerate() {
        out.a[k] += a[i][j];
        out.c[k] += cc[i][j] + pb[i][j] + pb[j][i] - pap[i][j];
    }
    for ((row, b), ap) in out.b.iter_mut().zip(&b).zip(&ap) {
        for ((o, b), ap) in row.iter_mut().zip(b).zip(ap) {
            *o += b - ap;
        }
    }
}

/// One outward step of the first ABA pass: the body's velocity, bias acceleration, own
/// articulated inertia and bias force `v ×* I·v`. Returns the velocity `(ω, v)`.
#[inline(always)]
fn aba_out<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    qd: f64,
    parent: &[Vec3; 2],
    joint: &mut AbaJoint,
) -> [Vec3; 2] {
    let [mut w, v] = motion_in::<A, B, C>(link, s, c, &parent[0], &parent[1]);
    w[2] += qd;
    let body = &link.body;
    let h = body.h;
    let (fv, nv) = inertia_mul(body, &w, &v);
    let wn = cross(&w, &nv);
    let vf = cross(&v, &fv);
    *joint = AbaJoint {
        art: Articulated {
            a: [body.mass, body.mass, body.mass, 0.0, 0.0, 0.0],
            // B = −[h]×.
            b: [[0.0, h[2], -h[1]], [-h[2], 0.0, h[0]], [h[1], -h[0], 0.0]],
            c: body.i,
        },
        bias: [cross(&w, &fv), add(&wn, &vf)],
        c: [v[1] * qd, -v[0] * qd, w[1] * qd, -w[0] * qd],
        ..*joint
    };
    [w, v]
}

/// One inward step of the second ABA pass for joint `i` with torque `tau`: `U`, `D`, `u`,
/// then the articulated inertia and bias force handed to the parent, added into `parent`.
#[inline(always)]
fn aba_in<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    tau: f64,
    joint: &mut AbaJoint,
    parent: Option<&mut AbaJoint>,
) {
    let art = joint.art;
    let ub = [art.b[0][2], art.b[1][2], art.b[2][2]];
    let uc = [art.c[4], art.c[5], art.c[2]];
    let d_inv = 1.0 / (art.c[2] + link.armature);
    let u = tau - joint.bias[1][2];
    joint.u_vec = [ub, uc];
    joint.d_inv = d_inv;
    joint.u = u;
    let Some(parent) = parent else {
        return;
    };
    // Ia = IA − U·Uᵀ/D.
    let mut ia = art;
    for (k, &(i, j)) in SYM.iter().enumerate() {
        ia.a[k] -= ub[i] * ub[j] * d_inv;
        ia.c[k] -= uc[i] * uc[j] * d_inv;
    }
    for (row, ub) in ia.b.iter_mut().zip(ub) {
        for (x, uc) in row.iter_mut().zip(uc) {
            *x -= ub * uc * d_inv;
        }
    }
    // pa = pA + Ia·c + U·u/D, with c = (c0, c1, 0 | c2, c3, 0).
    let [c0, c1, c2, c3] = joint.c;
    let (a, b, cc) = (sym_rows(&ia.a), ia.b, sym_rows(&ia.c));
    let k = u * d_inv;
    let f: Vec3 = std::array::from_fn(|r| {
        joint.bias[0][r] + a[r][0] * c0 + a[r][1] * c1 + b[r][0] * c2 + b[r][1] * c3 + ub[r] * k
    });
    let n: Vec3 = std::array::from_fn(|r| {
        joint.bias[1][r] + b[0][r] * c0 + b[1][r] * c1 + cc[r][0] * c2 + cc[r][1] * c3 + uc[r] * k
    });
    carry_articulated::<A, B, C>(link, s, c, &ia, &mut parent.art);
    add_force_to_parent::<A, B, C>(link, s, c, &[f, n], &mut parent.bias);
}

/// One outward step of the third ABA pass: the joint acceleration and the body's spatial
/// acceleration `(α, a)`, returned.
#[inline(always)]
fn aba_accel<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    parent: &[Vec3; 2],
    joint: &AbaJoint,
    ddq: &mut f64,
) -> [Vec3; 2] {
    let [mut dw, mut dv] = motion_in::<A, B, C>(link, s, c, &parent[0], &parent[1]);
    let [c0, c1, c2, c3] = joint.c;
    dv[0] += c0;
    dv[1] += c1;
    dw[0] += c2;
    dw[1] += c3;
    let [ub, uc] = &joint.u_vec;
    let dot = ub[0] * dv[0]
        + ub[1] * dv[1]
        + ub[2] * dv[2]
        + uc[0] * dw[0]
        + uc[1] * dw[1]
        + uc[2] * dw[2];
    let qdd = (joint.u - dot) * joint.d_inv;
    dw[2] += qdd;
    *ddq = qdd;
    [dw, dv]
}

/// ABA on the turned chain (Featherstone 2008, §7.3, in joint frames turned to rotate about
/// z): velocities outward, articulated inertias and bias forces inward, accelerations outward
/// with gravity as the base acceleration. `joints` has one entry per joint; `sin`, `cos` hold
/// `sin q`, `cos q`. Joint accelerations go into `ddq`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn aba_turned(
    links: &[AxisLink],
    gravity: &Vec3,
    joints: &mut [AbaJoint],
    sin: &[f64],
    cos: &[f64],
    v: &[f64],
    tau: &[f64],
    ddq: &mut [f64],
) {
    let n = links.len();
    let mut state = [[0.0; 3]; 2];
    for (i, link) in links.iter().enumerate() {
        let (s, c) = (sin[i], cos[i]);
        state = with_perm!(link.perm, aba_out(link, s, c, v[i], &state, &mut joints[i]));
    }
    for i in (0..n).rev() {
        let (head, tail) = joints.split_at_mut(i);
        let link = &links[i];
        let (s, c) = (sin[i], cos[i]);
        with_perm!(
            link.perm,
            aba_in(link, s, c, tau[i], &mut tail[0], head.last_mut())
        );
    }
    let mut accel = [[0.0; 3], [-gravity[0], -gravity[1], -gravity[2]]];
    for (i, link) in links.iter().enumerate() {
        let (s, c) = (sin[i], cos[i]);
        accel = with_perm!(
            link.perm,
            aba_accel(link, s, c, &accel, &joints[i], &mut ddq[i])
        );
    }
}
