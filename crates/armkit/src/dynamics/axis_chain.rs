//! Joint frames turned so that every joint rotates about its own z axis, for chains whose
//! fixed placements only permute and flip coordinate axes (URDFs with `rpy` in multiples of
//! π/2 and DH tables with `α ∈ {0, ±π/2, π}`: the UR, Panda and RealMan arms).
//!
//! Frame `i'` is joint frame `i` turned by a constant signed permutation `Q_i` with
//! `Q_i·e_z = axis_i`. The placement of `i'` in its parent's turned frame `λ'` is then
//! `(P_i, p_i)·Rz(q_i)` with `P_i = Q_λᵀ·R_i·Q_i` again a signed permutation and
//! `p_i = Q_λᵀ·t_i` [m]. Moving a spatial inertia, motion or force across a joint costs one
//! planar rotation, a relabelling of components (fixed at compile time per link, see
//! `with_perm`) and one shift, instead of a 3×3 rotation. CRBA, RNEA and ABA use these frames
//! for such chains (their kernels live in their own files).

use nalgebra::{Matrix3, Vector3};

use super::BodyInertia;
use crate::model::{JointKind, Model};

/// Axis indices of the six independent entries of a symmetric 3×3 matrix, in storage order.
pub(super) const SYM: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// The storage position of entry `(a, b)` of a symmetric 3×3 matrix.
pub(super) const fn sym_index(a: usize, b: usize) -> usize {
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
pub(super) use with_perm;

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
    /// The joint's armature [kg·m²].
    pub armature: f64,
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
            armature: joint.dynamics.armature,
        });
        turns.push(q);
    }
    Some(links)
}

/// A spatial motion or force with plain arrays: angular and linear parts for motions
/// ([rad/s, m/s] or their rates), linear and moment parts for forces [N, N·m].
pub(super) type Vec3 = [f64; 3];

#[inline(always)]
pub(super) fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub(super) fn add(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `Rᵀ·v` for `R = P·Rz(θ)`: undo the relabelling, then rotate by `−θ`.
#[inline(always)]
pub(super) fn turn_in<const A: usize, const B: usize, const C: usize>(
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
pub(super) fn turn_out<const A: usize, const B: usize, const C: usize>(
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

/// A spatial motion `(ω, v)` of the parent's turned frame expressed in frame `i'`:
/// `(Rᵀ·ω, Rᵀ·(v + ω × p))` for `R = P·Rz(θ)`, `p` the link offset.
#[inline(always)]
pub(super) fn motion_in<const A: usize, const B: usize, const C: usize>(
    link: &AxisLink,
    s: f64,
    c: f64,
    w: &Vec3,
    v: &Vec3,
) -> [Vec3; 2] {
    [
        turn_in::<A, B, C>(link, s, c, w),
        turn_in::<A, B, C>(link, s, c, &add(v, &cross(w, &link.offset))),
    ]
}

/// Adds the force `(f, n)` of frame `i'` to `parent` in the parent's turned frame:
/// `(R·f, R·n + p × R·f)` for `R = P·Rz(θ)`.
#[inline(always)]
pub(super) fn add_force_to_parent<const A: usize, const B: usize, const C: usize>(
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
    parent[1] = add(&add(&parent[1], &n), &pf);
}

/// The body's momentum-like product `I·(ω, v)` in origin form: `(m·v − h × ω, I·ω + h × v)`.
#[inline(always)]
pub(super) fn inertia_mul(x: &Inertia6, w: &Vec3, v: &Vec3) -> (Vec3, Vec3) {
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

/// Symmetric 3×3 from storage order to rows.
#[inline(always)]
pub(super) fn sym_rows(m: &[f64; 6]) -> [[f64; 3]; 3] {
    let [xx, yy, zz, xy, xz, yz] = *m;
    [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
}

/// `Rz(θ)·M·Rz(θ)ᵀ` of a symmetric 3×3 in storage order, with double angles.
#[inline(always)]
pub(super) fn rotate_z_sym(m: &[f64; 6], s: f64, c: f64) -> [f64; 6] {
    let [xx, yy, zz, xy, xz, yz] = *m;
    let (c2, s2) = (c * c - s * s, 2.0 * s * c);
    let (mean, half) = (0.5 * (xx + yy), 0.5 * (xx - yy));
    [
        mean + half * c2 - xy * s2,
        mean - half * c2 + xy * s2,
        zz,
        half * s2 + xy * c2,
        c * xz - s * yz,
        s * xz + c * yz,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::crba;
    use crate::model::presets;
    use crate::Data;

    /// The turned chain is taken for the axis-aligned presets, and its mass matrix equals the
    /// world-frame CRBA of the same model with the turned chain switched off (the presets'
    /// published inertias have off-axis centres of mass and off-diagonal tensors).
    #[test]
    fn turned_chain_matches_world_crba() {
        for name in ["ur5e", "rm65", "panda"] {
            let model = presets::preset(name).unwrap();
            assert!(model.has_inertias, "{name}");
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

    /// RNEA and ABA on the turned chain equal the general joint-frame recursions.
    #[test]
    fn turned_rnea_and_aba_match_joint_frame_recursions() {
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
            let tau = wave(3, 50.0);
            let x = crate::dynamics::aba(&model, &mut turned, &q, &v, &tau)
                .unwrap()
                .clone();
            let y = crate::dynamics::aba(&model, &mut general, &q, &v, &tau).unwrap();
            assert!((x - y).amax() < 1e-9 * y.amax());
        }
    }

    #[test]
    fn general_axes_are_not_turned() {
        let mut table = presets::preset("ur5e").unwrap();
        table.joints[2].axis = crate::model::Axis::Other(Vector3::new(0.6, 0.0, 0.8));
        assert!(axis_chain(&table, &Data::new(&table).bodies).is_none());
    }
}
