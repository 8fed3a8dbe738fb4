//! CRBA, the composite rigid-body algorithm for the joint-space inertia matrix (Walker & Orin
//! 1982; Featherstone 2008, §6.2).
//!
//! Serial chains of revolute joints whose axes and fixed placements are axis-aligned (the UR,
//! Panda and RealMan arms) run in joint frames turned to rotate about z
//! ([`super::axis_chain`]). Every other model runs in world coordinates: composite inertias of
//! subtrees then add without transforms, and `M_ij = S_iᵀ·(I^c_j·S_j)` needs only dot products
//! with the world-frame joint axes `S_i`.

use nalgebra::{DMatrix, Vector3};
use wide::f64x2;

use super::axis_chain::{rotate_z_sym, sym_index, with_perm, AxisLink, Inertia6, SYM};
use super::check_inputs;
use crate::kinematics::{forward_kinematics, world_axis};
use crate::model::JointKind;
use crate::spatial::trig::sin_cos_slice;
use crate::spatial::Motion;
use crate::{Data, Error, Model};

/// The joint-space inertia matrix `M(q)` (full, symmetric; the joints' armature on its
/// diagonal) into `data.mass_matrix`.
/// Allocation-free.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    run(model, data, q);
    Ok(&data.mass_matrix)
}

pub(super) fn run(model: &Model, data: &mut Data, q: &[f64]) {
    composite_inertias(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        data.mass_matrix[(i, i)] += joint.dynamics.armature;
    }
}

/// `M(q)` without the armature.
fn composite_inertias(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.nv();
    if let Some(links) = &data.axis_chain {
        sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
        crba_turned(
            links,
            &mut data.axis_composites,
            &mut data.axis_columns,
            &data.sin,
            &data.cos,
            &mut data.mass_matrix,
        );
        return;
    }
    // Joint placements are valid: q was checked by the caller.
    let _ = forward_kinematics(model, data, q);
    for i in 0..n {
        let world = &data.joint_placements[i];
        data.composites[i] = data.bodies[i].transformed(world);
        let joint = &model.joints[i];
        let a = world_axis(&world.rotation, &joint.axis);
        data.world_axes[i] = match joint.kind {
            JointKind::Prismatic => Motion::new(a, Vector3::zeros()),
            _ => Motion::new(world.translation.cross(&a), a),
        };
    }
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent {
            let child = data.composites[i];
            data.composites[p].add(&child);
        }
    }
    data.mass_matrix.fill(0.0);
    for j in 0..n {
        let f = data.composites[j].mul(&data.world_axes[j]);
        data.mass_matrix[(j, j)] = data.world_axes[j].dot(&f);
        let mut next = model.joints[j].parent;
        while let Some(i) = next {
            let m = data.world_axes[i].dot(&f);
            data.mass_matrix[(i, j)] = m;
            data.mass_matrix[(j, i)] = m;
            next = model.joints[i].parent;
        }
    }
}

/// Two CRBA columns `2k` and `2k + 1` side by side: forces `(f, n)` [N, N·m] in a turned
/// joint frame, one column per SIMD lane.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ColumnPair {
    f: [f64x2; 3],
    n: [f64x2; 3],
}

/// One inward step of CRBA across joint `i` (turned frame `i'` to `λ'`), with the permutation
/// `P` fixed at compile time (`P·v = (σ₀·v[A], σ₁·v[B], σ₂·v[C])`) so that it costs nothing:
/// - every column pair: `f' = P·Rz(θ)·f`, `n' = P·Rz(θ)·n + p × f'`;
/// - the composite inertia `x` of joint `i`: `Rz(θ)`, then `P·I·Pᵀ`, `P·h`, then the shift of
///   the origin by `p` in origin form; `out = parent + that`, the parent's composite.
///
/// `(s, c)` = `(sin θ, cos θ)`.
#[inline(always)]
fn step<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    pairs: &mut [ColumnPair],
    x: &Inertia6,
    parent: &Inertia6,
    out: &mut Inertia6,
) {
    let [s0, s1, s2] = link.sign;
    let p = link.offset;
    // Columns. Row a of P·Rz is σ_a·(row perm[a] of Rz): fold each sign into its row.
    let mut tau = [0.0; 3];
    tau[A] = s0;
    tau[B] = s1;
    tau[C] = s2;
    let (c0, n0) = (f64x2::splat(tau[0] * c), f64x2::splat(tau[0] * s));
    let (c1, n1) = (f64x2::splat(tau[1] * c), f64x2::splat(tau[1] * s));
    let t2 = f64x2::splat(tau[2]);
    let [px, py, pz] = p.map(f64x2::splat);
    let turn = |v: &[f64x2; 3]| {
        let g = [c0 * v[0] - n0 * v[1], n1 * v[0] + c1 * v[1], t2 * v[2]];
        [g[A], g[B], g[C]]
    };
    for pair in pairs {
        let f = turn(&pair.f);
        let n = turn(&pair.n);
        pair.n = [
            n[0] + py * f[2] - pz * f[1],
            n[1] + pz * f[0] - px * f[2],
            n[2] + px * f[1] - py * f[0],
        ];
        pair.f = f;
    }

    // Composite inertia: Rz(θ)·I·Rz(θ)ᵀ, Rz(θ)·h.
    let r = rotate_z_sym(&x.i, s, c);
    let rh = [c * x.h[0] - s * x.h[1], s * x.h[0] + c * x.h[1], x.h[2]];
    // P·I·Pᵀ: entry (a, b) is σ_a·σ_b·I[perm a][perm b]; the diagonal keeps its sign.
    let perm = [A, B, C];
    let pi = [
        r[sym_index(A, A)],
        r[sym_index(B, B)],
        r[sym_index(C, C)],
        s0 * s1 * r[sym_index(perm[0], perm[1])],
        s0 * s2 * r[sym_index(perm[0], perm[2])],
        s1 * s2 * r[sym_index(perm[1], perm[2])],
    ];
    let h = [s0 * rh[A], s1 * rh[B], s2 * rh[C]];
    // Shift: I' = I − (h·pᵀ + p·hᵀ − 2(h·p)·1) − m·(p·pᵀ − (p·p)·1), h' = h + m·p.
    let m = x.mass;
    let mp = [m * p[0], m * p[1], m * p[2]];
    let diag = 2.0 * (h[0] * p[0] + h[1] * p[1] + h[2] * p[2])
        + (mp[0] * p[0] + mp[1] * p[1] + mp[2] * p[2]);
    out.mass = parent.mass + m;
    for a in 0..3 {
        out.h[a] = parent.h[a] + h[a] + mp[a];
    }
    for (k, &(a, b)) in SYM.iter().enumerate() {
        let shift = if a == b {
            diag - p[a] * (2.0 * h[a] + mp[a])
        } else {
            -h[a] * p[b] - p[a] * (h[b] + mp[b])
        };
        out.i[k] = parent.i[k] + pi[k] + shift;
    }
}

/// CRBA on the turned chain (Featherstone 2008, §6.2, in joint frames): composite inertias
/// inward; column `j` is `I^c_j·S_j`, carried inward one joint per step and read as `M_ij`, its z
/// moment in each ancestor's frame. The chain is serial, so at step `i` every column `j ≥ i` is
/// in frame `i'` and they all move together, two per instruction. `composites` has one entry
/// per joint, `columns` one per pair of joints; `sin`, `cos` hold `sin q`, `cos q`.
pub(crate) fn crba_turned(
    links: &[AxisLink],
    composites: &mut [Inertia6],
    columns: &mut [ColumnPair],
    sin: &[f64],
    cos: &[f64],
    mass_matrix: &mut nalgebra::DMatrix<f64>,
) {
    let n = links.len();
    composites[n - 1] = links[n - 1].body;
    for i in (0..n).rev() {
        let ic = composites[i];
        // I^c_i·e_z (angular): f = −h × e_z, n = I·e_z. Pairs count from the tip, so that
        // the columns of every step fill whole pairs except perhaps the last: column j is lane
        // (n − 1 − j) % 2 of pair (n − 1 − j) / 2. Whole vectors are written: lane 0 starts a
        // pair, lane 1 keeps its partner (column i + 1, already started).
        let (k, lane) = ((n - 1 - i) / 2, (n - 1 - i) % 2);
        let pair = &mut columns[k];
        let start = [[-ic.h[1], ic.h[0], 0.0], [ic.i[4], ic.i[5], ic.i[2]]];
        for (v, new) in [&mut pair.f, &mut pair.n].into_iter().zip(start) {
            for (x, value) in v.iter_mut().zip(new) {
                *x = if lane == 0 {
                    f64x2::from([value, 0.0])
                } else {
                    f64x2::from([x.to_array()[0], value])
                };
            }
        }
        mass_matrix[(i, i)] = ic.i[2];
        if i == 0 {
            break;
        }
        let (s, c) = (sin[i], cos[i]);
        let link = &links[i];
        // When column i opened pair k, its lane 1 is column i − 1, not started: carried, unread.
        let (head, tail) = composites.split_at_mut(i);
        let (pairs, out) = (&mut columns[..=k], &mut head[i - 1]);
        let (x, parent) = (&tail[0], &links[i - 1].body);
        with_perm!(link.perm, step(link, s, c, pairs, x, parent, out));
        for j in i..n {
            let m = columns[(n - 1 - j) / 2].n[2].to_array()[(n - 1 - j) % 2];
            mass_matrix[(i - 1, j)] = m;
            mass_matrix[(j, i - 1)] = m;
        }
    }
}
