//! Joint frames turned so that every joint rotates about its own z axis, for chains whose
//! fixed placements only permute and flip coordinate axes (URDFs with `rpy` in multiples of
//! π/2 and DH tables with `α ∈ {0, ±π/2, π}`: the UR, Panda and RealMan arms).
//!
//! Frame `i'` is joint frame `i` turned by a constant signed permutation `Q_i` with
//! `Q_i·e_z = axis_i`. The placement of `i'` in its parent's turned frame `λ'` is then
//! `(P_i, p_i)·Rz(q_i)` with `P_i = Q_λᵀ·R_i·Q_i` again a signed permutation and
//! `p_i = Q_λᵀ·t_i` [m]. Moving a spatial inertia or force across a joint costs one planar
//! rotation, a relabelling of components and one shift, instead of a 3×3 rotation.

use nalgebra::{Matrix3, Vector3};
use wide::f64x2;

use super::BodyInertia;
use crate::model::{JointKind, Model};

/// Axis indices of the six independent entries of a symmetric 3×3 matrix, in storage order.
const SYM: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// The storage position of entry `(a, b)` of a symmetric 3×3 matrix.
const fn sym_index(a: usize, b: usize) -> usize {
    match (a, b) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) | (1, 0) => 3,
        (0, 2) | (2, 0) => 4,
        _ => 5,
    }
}

/// A spatial inertia in origin form with plain arrays: mass [kg], first moment `m·c` [kg·m] and
/// the rotational inertia about the frame origin [kg·m²] as `(xx, yy, zz, xy, xz, yz)`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Inertia6 {
    pub mass: f64,
    pub h: [f64; 3],
    pub i: [f64; 6],
}

/// One joint of the turned chain.
#[derive(Clone, Debug)]
pub(crate) struct AxisLink {
    /// `(P·v)[a] = sign[a]·v[perm[a]]`.
    perm: [usize; 3],
    sign: [f64; 3],
    /// Origin of frame `i'` in frame `λ'` [m].
    offset: [f64; 3],
    /// The body inertia in frame `i'`.
    pub body: Inertia6,
}

/// A signed permutation within `tol` of `r`, as `(perm, sign)`; `None` otherwise.
fn signed_permutation(r: &Matrix3<f64>, tol: f64) -> Option<([usize; 3], [f64; 3])> {
    let mut perm = [0; 3];
    let mut sign = [0.0; 3];
    for a in 0..3 {
        let b = (0..3).find(|&b| (r[(a, b)].abs() - 1.0).abs() < tol)?;
        if (0..3).any(|k| k != b && r[(a, k)].abs() > tol) {
            return None;
        }
        perm[a] = b;
        sign[a] = r[(a, b)].signum();
    }
    Some((perm, sign))
}

/// A proper rotation made of coordinate axes with third column `axis` (a signed unit axis).
fn turn_for_axis(axis: &Vector3<f64>, tol: f64) -> Option<Matrix3<f64>> {
    let k = (0..3).find(|&k| (axis[k].abs() - 1.0).abs() < tol)?;
    let mut z = Vector3::zeros();
    z[k] = axis[k].signum();
    let mut x = Vector3::zeros();
    x[(k + 1) % 3] = 1.0;
    Some(Matrix3::from_columns(&[x, z.cross(&x), z]))
}

/// The turned chain of `model`, or `None` when the model is not a serial chain (joint `i` the
/// child of `i − 1`), a joint is prismatic, has an axis other than a signed coordinate axis, or
/// a placement rotation that is not a signed permutation.
///
/// Entries within 1e-9 of 0 or ±1 are taken as exact: URDFs often write π/2 as `1.57079632679`,
/// 4.9e-12 rad short, which changes `M` by about that much relative.
pub(crate) fn axis_chain(model: &Model, bodies: &[BodyInertia]) -> Option<Vec<AxisLink>> {
    const TOL: f64 = 1e-9;
    let mut turns: Vec<Matrix3<f64>> = Vec::with_capacity(model.nv());
    let mut links = Vec::with_capacity(model.nv());
    for (i, joint) in model.joints.iter().enumerate() {
        if joint.kind == JointKind::Prismatic || joint.parent != i.checked_sub(1) {
            return None;
        }
        let q = turn_for_axis(&joint.axis.vector(), TOL)?;
        let parent_turn = joint.parent.map_or(Matrix3::identity(), |p| turns[p]);
        let placement = parent_turn.transpose() * joint.placement.rotation * q;
        let (perm, sign) = signed_permutation(&placement, TOL)?;
        let offset = parent_turn.transpose() * joint.placement.translation;
        let body = &bodies[i];
        let h = q.transpose() * body.first_moment;
        let r = q.transpose() * body.rotational * q;
        links.push(AxisLink {
            perm,
            sign,
            offset: [offset.x, offset.y, offset.z],
            body: Inertia6 {
                mass: body.mass,
                h: [h.x, h.y, h.z],
                i: SYM.map(|(a, b)| r[(a, b)]),
            },
        });
        turns.push(q);
    }
    Some(links)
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

    // Composite inertia: Rz(θ)·I·Rz(θ)ᵀ with double angles, Rz(θ)·h.
    let [xx, yy, zz, xy, xz, yz] = x.i;
    let (c2, sn2) = (c * c - s * s, 2.0 * s * c);
    let (mean, half) = (0.5 * (xx + yy), 0.5 * (xx - yy));
    let (hc, xys) = (half * c2, xy * sn2);
    let r = [
        mean + hc - xys,
        mean - hc + xys,
        zz,
        half * sn2 + xy * c2,
        c * xz - s * yz,
        s * xz + c * yz,
    ];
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
        match link.perm {
            [0, 1, 2] => step::<0, 1, 2>(link, s, c, pairs, x, parent, out),
            [0, 2, 1] => step::<0, 2, 1>(link, s, c, pairs, x, parent, out),
            [1, 0, 2] => step::<1, 0, 2>(link, s, c, pairs, x, parent, out),
            [1, 2, 0] => step::<1, 2, 0>(link, s, c, pairs, x, parent, out),
            [2, 0, 1] => step::<2, 0, 1>(link, s, c, pairs, x, parent, out),
            _ => step::<2, 1, 0>(link, s, c, pairs, x, parent, out),
        }
        for j in i..n {
            let m = columns[(n - 1 - j) / 2].n[2].to_array()[(n - 1 - j) % 2];
            mass_matrix[(i - 1, j)] = m;
            mass_matrix[(j, i - 1)] = m;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::crba;
    use crate::model::presets;
    use crate::Data;

    /// The turned chain is taken for the axis-aligned presets, and its mass matrix equals the
    /// world-frame CRBA of the same model with the turned chain switched off. Presets without
    /// published inertias get made-up ones, off-axis and not diagonal.
    #[test]
    fn turned_chain_matches_world_crba() {
        for name in ["ur5e", "rm65", "panda"] {
            let mut model = presets::preset(name).unwrap();
            if !model.has_inertias {
                for (i, inertia) in model.inertias.iter_mut().enumerate() {
                    let k = i as f64;
                    let rot = Matrix3::new(
                        0.05 + 0.01 * k,
                        0.004,
                        -0.003,
                        0.004,
                        0.06,
                        0.002 * k,
                        -0.003,
                        0.002 * k,
                        0.07,
                    );
                    let com = Vector3::new(0.02 * k, -0.05, 0.1 - 0.01 * k);
                    *inertia = crate::spatial::Inertia::new(1.0 + k, com, rot);
                }
                model.has_inertias = true;
            }
            let mut turned = Data::new(&model);
            assert!(turned.axis_chain.is_some(), "{name}");
            let mut world = Data::new(&model);
            world.axis_chain = None;
            for k in 0..20 {
                let q: Vec<f64> = (0..model.nv())
                    .map(|i| ((k * 7 + i * 3) as f64 * 0.37).sin() * 3.0)
                    .collect();
                let a = crba(&model, &mut turned, &q).unwrap().clone();
                let b = crba(&model, &mut world, &q).unwrap();
                assert!((a - b).amax() < 1e-12 * b.amax(), "{name}");
            }
        }
    }

    #[test]
    fn general_axes_are_not_turned() {
        let mut table = presets::preset("ur5e").unwrap();
        table.joints[2].axis = crate::model::Axis::Other(Vector3::new(0.6, 0.0, 0.8));
        assert!(axis_chain(&table, &Data::new(&table).bodies).is_none());
    }
}
