//! The separating-axis test of two oriented boxes on all 15 axes (Gottschalk, Lin & Manocha
//! 1996) in lane form: boxes, frames and rigid motions as four-`f64`-lane vectors, portable
//! code ([`super::sat_avx2`] is the same arithmetic in AVX2 intrinsics).

use nalgebra::{Isometry3, Vector3};

/// Added to every |R_ij| of the relative rotation in the edge–edge axes, as in Gottschalk et
/// al. (their 1e-6), so that near-parallel edge pairs, whose cross product is almost zero,
/// cannot report a spurious separation through rounding.
pub(super) const ABS_R_EPS: f64 = 1e-6;

/// Four `f64` lanes holding a 3-vector (x, y, z) and a zero, written so that the compiler
/// turns each operation into a few SIMD instructions (two SSE2 ones on baseline x86-64).
/// Lane 3 stays zero in every vector built from the tree (or a non-negative padding where
/// stated), so comparisons over all four lanes are comparisons over the three axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub(super) struct L4(pub(super) [f64; 4]);

impl L4 {
    #[inline(always)]
    pub(super) fn new(v: &Vector3<f64>) -> Self {
        Self([v.x, v.y, v.z, 0.0])
    }
    #[inline(always)]
    pub(super) fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.0, o.0);
        Self([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }
    #[inline(always)]
    pub(super) fn add(self, o: Self) -> Self {
        self.zip(o, |x, y| x + y)
    }
    #[inline(always)]
    pub(super) fn sub(self, o: Self) -> Self {
        self.zip(o, |x, y| x - y)
    }
    #[inline(always)]
    pub(super) fn mul(self, o: Self) -> Self {
        self.zip(o, |x, y| x * y)
    }
    #[inline(always)]
    pub(super) fn scale(self, k: f64) -> Self {
        self.mul(Self([k; 4]))
    }
    #[inline(always)]
    pub(super) fn abs(self) -> Self {
        let a = self.0;
        Self([a[0].abs(), a[1].abs(), a[2].abs(), a[3].abs()])
    }
    /// Lanes in the order `(k, k + 1, k + 2) mod 3`, lane 3 kept: `rot(1)` of (x, y, z) is
    /// (y, z, x).
    #[inline(always)]
    pub(super) fn rot(self, k: usize) -> Self {
        let a = self.0;
        Self([a[k % 3], a[(k + 1) % 3], a[(k + 2) % 3], a[3]])
    }
    /// Whether some lane of `self` exceeds the same lane of `o`.
    #[inline(always)]
    pub(super) fn any_gt(self, o: Self) -> bool {
        let (a, b) = (self.0, o.0);
        (a[0] > b[0]) | (a[1] > b[1]) | (a[2] > b[2]) | (a[3] > b[3])
    }
    /// `u·x + v·y + w·z` for lanes `u, v, w` and scalars `x, y, z` (a matrix–vector product
    /// with the matrix given by columns).
    #[inline(always)]
    pub(super) fn comb(u: Self, v: Self, w: Self, k: [f64; 3]) -> Self {
        u.scale(k[0]).add(v.scale(k[1])).add(w.scale(k[2]))
    }
}

/// A box frame in lane form: `rows[k]` holds the k-th components of the three box axes (so
/// `rows[k][i]` is entry (k, i) of the axes matrix), `center` the centre \[m\].
#[derive(Clone, Copy, Debug)]
pub(super) struct LaneFrame {
    pub(super) rows: [L4; 3],
    pub(super) center: L4,
}

impl LaneFrame {
    /// This frame moved by the rigid motion `m` (into the other mesh's frame): axes `M·A`,
    /// centre `M·c + t`.
    #[inline(always)]
    pub(super) fn moved(&self, m: &Motion) -> Self {
        let r = &m.rows;
        let [u, v, w] = self.rows;
        Self {
            rows: tri(|k| L4::comb(u, v, w, r[k])),
            center: L4::comb(m.cols[0], m.cols[1], m.cols[2], first3(self.center)).add(m.t),
        }
    }
}

/// `[f(0), f(1), f(2)]` (unlike `array::map`, always inlined, also into the AVX2 build).
#[inline(always)]
pub(super) fn tri<T>(f: impl Fn(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

#[inline(always)]
pub(super) fn first3(v: L4) -> [f64; 3] {
    [v.0[0], v.0[1], v.0[2]]
}

/// One tree node in lane form, for the collision traversal.
#[derive(Clone, Copy, Debug)]
pub(super) struct LaneNode {
    pub(super) frame: LaneFrame,
    /// Half extents along the box axes, lane 3 zero \[m\].
    pub(super) half: L4,
    /// Radius of the circumscribed sphere \[m\].
    pub(super) radius: f64,
    /// Leaf: the triangle index; inner node: index of the first child.
    pub(super) index: u32,
    pub(super) leaf: bool,
}

/// A rigid motion in lane form: rotation rows as scalars, rotation columns and translation as
/// lanes, and its inverse.
pub(super) struct Motion {
    pub(super) rows: [[f64; 3]; 3],
    pub(super) cols: [L4; 3],
    pub(super) t: L4,
    pub(super) inverse: Isometry3<f64>,
}

impl Motion {
    pub(super) fn new(m: &Isometry3<f64>) -> Self {
        let r = m.rotation.to_rotation_matrix().into_inner();
        Self {
            rows: tri(|k| [r[(k, 0)], r[(k, 1)], r[(k, 2)]]),
            cols: tri(|j| L4::new(&r.column(j).into_owned())),
            t: L4::new(&m.translation.vector),
            inverse: m.inverse(),
        }
    }
}

/// Separating-axis test of Gottschalk, Lin & Manocha (1996) on all 15 axes, in lane form:
/// `None` when boxes `na` and `nb` with frames `fa` and `fb` (given in one mesh frame) are
/// provably disjoint, else `Some(squared distance between the centres)` [m²].
///
/// Order: the circumscribed spheres, A's 3 face axes at once, B's 3 face axes at once, then
/// the 9 edge cross products three at a time (one A edge against B's three); it exits at the
/// first group with a separating axis. With `c_i`, `b_j` the axes and `d` the centre offset,
/// `R_ij = c_i·b_j` and `t_i = c_i·d`: axis `c_i` separates when `|t_i| > a_i + Σ_j b_j
/// |R_ij|`, axis `b_j` when `|b_j·d| > b_j + Σ_i a_i |R_ij|`, and axis `c_i × b_j` when
/// `|t_i2 R_i1j − t_i1 R_i2j| > a_i1 |R_i2j| + a_i2 |R_i1j| + b_j1 |R_ij2| + b_j2 |R_ij1|`
/// ((i, i1, i2) and (j, j1, j2) cyclic). Face axes are unit vectors and need no epsilon (the
/// boxes' padding covers rounding); the edge axes get [`ABS_R_EPS`] on every `|R_ij|`, so that
/// near-parallel edges, whose cross product is almost zero, cannot separate through rounding.
#[inline(always)]
pub(super) fn lane_separated(
    fa: &LaneFrame,
    fb: &LaneFrame,
    na: &LaneNode,
    nb: &LaneNode,
) -> Option<f64> {
    let d = fb.center.sub(fa.center);
    let dd = first3(d);
    let d2 = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2];
    let reach = na.radius + nb.radius;
    if d2 > reach * reach {
        return None;
    }
    let ([c0, c1, c2], [b0, b1, b2]) = (fa.rows, fb.rows);
    let (ha, hb) = (na.half, nb.half);
    let (a, b) = (first3(ha), first3(hb));
    // A's face axes: t (lanes i) and R's columns (lanes i).
    let t = L4::comb(c0, c1, c2, dd);
    let col = tri(|j| L4::comb(c0, c1, c2, [b0.0[j], b1.0[j], b2.0[j]]));
    let reach_a = ha.add(L4::comb(col[0].abs(), col[1].abs(), col[2].abs(), b));
    if t.abs().any_gt(reach_a) {
        return None;
    }
    // B's face axes: b_j·d and R's rows (lanes j).
    let s = L4::comb(b0, b1, b2, dd);
    let row = tri(|i| L4::comb(b0, b1, b2, [c0.0[i], c1.0[i], c2.0[i]]));
    let abs_row = tri(|i| row[i].abs());
    let reach_b = hb.add(L4::comb(abs_row[0], abs_row[1], abs_row[2], a));
    if s.abs().any_gt(reach_b) {
        return None;
    }
    // Edge axes c_i × b_j, lanes j.
    let eps = L4([ABS_R_EPS; 4]);
    let ar = tri(|i| abs_row[i].add(eps));
    let (hb1, hb2) = (hb.rot(1), hb.rot(2));
    let tt = first3(t);
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let lhs = row[i1].scale(tt[i2]).sub(row[i2].scale(tt[i1])).abs();
        let ra = ar[i2].scale(a[i1]).add(ar[i1].scale(a[i2]));
        let rb = hb1.mul(ar[i].rot(2)).add(hb2.mul(ar[i].rot(1)));
        if lhs.any_gt(ra.add(rb)) {
            return None;
        }
    }
    Some(d2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obb::tree::Node;
    use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

    /// The full 15-axis test is exact for boxes up to its padding: against parry's box–box
    /// distance on random pairs, every pair parry finds intersecting is kept, and every pair
    /// parry finds more than 1e-4 m apart is separated (on some pairs only by an edge axis).
    #[test]
    fn lane_test_matches_exact_box_distance() {
        use parry3d_f64::shape::Cuboid;
        let mut s = 777u64;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut kept, mut cut, mut cut_by_edges) = (0, 0, 0);
        for _ in 0..20000 {
            let a = Vector3::new(rnd(), rnd(), rnd()) * 0.5 + Vector3::repeat(0.01);
            let b = Vector3::new(rnd(), rnd(), rnd()) * 0.5 + Vector3::repeat(0.01);
            let qa = UnitQuaternion::from_euler_angles(rnd() * 6.0, rnd() * 6.0, rnd() * 6.0);
            let qb = UnitQuaternion::from_euler_angles(rnd() * 6.0, rnd() * 6.0, rnd() * 6.0);
            let ta = Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
            let tb = Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 2.5;
            let node = |h: &Vector3<f64>, q: &UnitQuaternion<f64>, t: &Vector3<f64>| {
                LaneNode::new(&Node {
                    axes: q.to_rotation_matrix().into_inner(),
                    center: *t,
                    half: *h,
                    radius: h.norm(),
                    index: 0,
                    leaf: true,
                })
            };
            let (na, nb) = (node(&a, &qa, &ta), node(&b, &qb, &tb));
            let apart = lane_separated(&na.frame, &nb.frame, &na, &nb).is_none();
            let pose = |q: &UnitQuaternion<f64>, t: &Vector3<f64>| {
                crate::adapter::to_pose(&Isometry3::from_parts(Translation3::from(*t), *q))
            };
            let d = parry3d_f64::query::distance(
                &pose(&qa, &ta),
                &Cuboid::new(crate::adapter::to_vector(&Point3::from(a))),
                &pose(&qb, &tb),
                &Cuboid::new(crate::adapter::to_vector(&Point3::from(b))),
            )
            .unwrap()
            .distance;
            if d <= 0.0 {
                assert!(!apart, "intersecting boxes separated");
                kept += 1;
            } else if d > 1e-4 {
                assert!(apart, "boxes {d} m apart not separated");
                cut += 1;
                // Would the 6 face axes alone have separated them?
                let faces = {
                    let r = qa
                        .to_rotation_matrix()
                        .into_inner()
                        .tr_mul(&qb.to_rotation_matrix().into_inner());
                    let t = qa.to_rotation_matrix().into_inner().tr_mul(&(tb - ta));
                    let ar = r.abs();
                    (0..3).any(|i| t[i].abs() > a[i] + b.dot(&ar.row(i).transpose()))
                        || (0..3).any(|j| t.dot(&r.column(j)).abs() > b[j] + a.dot(&ar.column(j)))
                };
                cut_by_edges += !faces as usize;
            }
        }
        assert!(
            kept > 1000 && cut > 1000 && cut_by_edges > 50,
            "{kept} {cut} {cut_by_edges}"
        );
    }
}
