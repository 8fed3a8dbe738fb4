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

/// Calls `$f::<A, B, C>(args)` for the permutation `$perm = [A, B, C]` of a turned link, so
/// that the kernels index with constants.
macro_rules! with_perm {
    ($perm:expr, $f:ident($($arg:expr),* $(,)?)) => {
        match $perm {
            [0, 1, 2] => $f::<0, 1, 2>($($arg),*),
            [0, 2, 1] => $f::<0, 2, 1>($($arg),*),
            [1, 0, 2] => $f::<1, 0, 2>($($arg),*),
            [1, 2, 0] => $f::<1, 2, 0>($($arg),*),
            [2, 0, 1] => $f::<2, 0, 1>($($arg),*),
            _ => $f::<2, 1, 0>($($arg),*),
        }
    };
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
    pub perm: [usize; 3],
    pub sign: [f64; 3],
    /// Origin of frame `i'` in frame `λ'` [m].
    pub offset: [f64; 3],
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
        with_perm!(link.perm, step(link, s, c, pairs, x, parent, out));
        for j in i..n {
            let m = columns[(n - 1 - j) / 2].n[2].to_array()[(n - 1 - j) % 2];
            mass_matrix[(i - 1, j)] = m;
            mass_matrix[(j, i - 1)] = m;
        }
    }
}

/// A spatial motion or force with plain arrays: angular and linear parts for motions
/// ([rad/s, m/s] or their rates), linear and moment parts for forces [N, N·m].
type Vec3 = [f64; 3];

#[inline(always)]
fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn add(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `Rᵀ·v` for `R = P·Rz(θ)`: undo the relabelling, then rotate by `−θ`.
#[inline(always)]
fn turn_in<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    v: &Vec3,
) -> Vec3 {
    let mut u = [0.0; 3];
    u[A] = link.sign[0] * v[0];
    u[B] = link.sign[1] * v[1];
    u[C] = link.sign[2] * v[2];
    [c * u[0] + s * u[1], c * u[1] - s * u[0], u[2]]
}

/// `R·v` for `R = P·Rz(θ)`.
#[inline(always)]
fn turn_out<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    v: &Vec3,
) -> Vec3 {
    let g = [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]];
    [
        link.sign[0] * g[A],
        link.sign[1] * g[B],
        link.sign[2] * g[C],
    ]
}

/// The body's momentum-like product `I·(ω, v)` in origin form: `(m·v − h × ω, I·ω + h × v)`.
#[inline(always)]
fn inertia_mul(x: &Inertia6, w: &Vec3, v: &Vec3) -> (Vec3, Vec3) {
    let [xx, yy, zz, xy, xz, yz] = x.i;
    let hw = cross(&x.h, w);
    let hv = cross(&x.h, v);
    (
        [
            x.mass * v[0] - hw[0],
            x.mass * v[1] - hw[1],
            x.mass * v[2] - hw[2],
        ],
        [
            xx * w[0] + xy * w[1] + xz * w[2] + hv[0],
            xy * w[0] + yy * w[1] + yz * w[2] + hv[1],
            xz * w[0] + yz * w[1] + zz * w[2] + hv[2],
        ],
    )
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
    let p = &link.offset;
    let mut w = turn_in::<A, B, C>(link, s, c, &parent.w);
    let v = turn_in::<A, B, C>(link, s, c, &add(&parent.v, &cross(&parent.w, p)));
    let mut dw = turn_in::<A, B, C>(link, s, c, &parent.dw);
    let mut dv = turn_in::<A, B, C>(link, s, c, &add(&parent.dv, &cross(&parent.dw, p)));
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

/// The force of body `i` carried to its parent's turned frame: `(R·f, R·n + p × R·f)`, added.
#[inline(always)]
fn rnea_in<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    force: &[Vec3; 2],
    parent: &mut [Vec3; 2],
) {
    let f = turn_out::<A, B, C>(link, s, c, &force[0]);
    let n = turn_out::<A, B, C>(link, s, c, &force[1]);
    let pf = cross(&link.offset, &f);
    parent[0] = add(&parent[0], &f);
    parent[1] = [
        parent[1][0] + n[0] + pf[0],
        parent[1][1] + n[1] + pf[1],
        parent[1][2] + n[2] + pf[2],
    ];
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
                rnea_in(link, sin[i], cos[i], &tail[0], &mut head[i - 1])
            );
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

    /// RNEA on the turned chain equals the general joint-frame RNEA.
    #[test]
    fn turned_rnea_matches_joint_frame_rnea() {
        let model = presets::preset("ur5e").unwrap();
        let mut turned = Data::new(&model);
        let mut general = Data::new(&model);
        general.axis_chain = None;
        for k in 0..20 {
            let wave = |shift: usize, scale: f64| -> Vec<f64> {
                (0..6)
                    .map(|i| ((k * 5 + i * 3 + shift) as f64 * 0.41).sin() * scale)
                    .collect()
            };
            let (q, v, a) = (wave(0, 3.0), wave(1, 2.0), wave(2, 5.0));
            let x = crate::dynamics::rnea(&model, &mut turned, &q, &v, &a)
                .unwrap()
                .clone();
            let y = crate::dynamics::rnea(&model, &mut general, &q, &v, &a).unwrap();
            assert!((x - y).amax() < 1e-11 * y.amax());
        }
    }

    #[test]
    fn general_axes_are_not_turned() {
        let mut table = presets::preset("ur5e").unwrap();
        table.joints[2].axis = crate::model::Axis::Other(Vector3::new(0.6, 0.0, 0.8));
        assert!(axis_chain(&table, &Data::new(&table).bodies).is_none());
    }
}
