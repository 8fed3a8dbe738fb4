//! A lower bound on the distance between two oriented boxes (separating slabs on the face
//! normals and on one direction near the closest points), for distance pruning and for the
//! convex covers' early out.

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::tree::GroupBox;

/// A box frame (axes as columns, centre \[m\]) expressed in some mesh frame.
pub(super) type Frame = (Matrix3<f64>, Vector3<f64>);

/// Rotation and centre of box frame `b` in box frame `a`, both given in one mesh frame.
#[inline]
fn relative(a: &Frame, b: &Frame) -> Frame {
    (a.0.tr_mul(&b.0), a.0.tr_mul(&(b.1 - a.1)))
}

/// Whether box `a` of a mesh at world pose `pose_a` and box `b` of a mesh at `pose_b` are
/// provably farther apart than `gap` [m]: [`lower_bound`] on their distance exceeds it.
#[inline]
pub(crate) fn boxes_apart(
    a: &GroupBox,
    pose_a: &Isometry3<f64>,
    b: &GroupBox,
    pose_b: &Isometry3<f64>,
    gap: f64,
) -> bool {
    let rel = pose_a.inv_mul(pose_b);
    let r = rel.rotation.to_rotation_matrix().into_inner();
    let fb = (r * b.axes, r * b.center + rel.translation.vector);
    lower_bound(&(a.axes, a.center), &fb, &a.half, &b.half, gap) > gap
}

/// Lower bound \[m\] on the distance between boxes with half extents `a` and `b` and frames
/// `fa` and `fb` (given in one mesh frame): the largest gap between the boxes'
/// projections on A's 3 and B's 3 face normals and on one more direction, `q − p`, where `q`
/// is B's point nearest to A's point `p0` nearest B's centre and `p` is A's point nearest
/// `q` (one round of alternating closest-point projections, Cheney & Goldstein 1959, which
/// converge to the boxes' closest points, so this direction is close to the best one). Any
/// direction's gap bounds the distance from below (the slab between the projections separates
/// the boxes). Returns as soon as the bound reaches `best` (the caller prunes then), so a
/// value `>= best` may be smaller than the full bound.
#[inline]
pub(super) fn lower_bound(
    fa: &Frame,
    fb: &Frame,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    best: f64,
) -> f64 {
    // B's box at rotation r and centre t in A's box frame.
    let (r, t) = relative(fa, fb);
    let (r, t) = (&r, &t);
    let clamp = |v: Vector3<f64>, h: &Vector3<f64>| v.sup(&(-h)).inf(h);
    let q = t + r * clamp(r.tr_mul(&(clamp(*t, a) - t)), b);
    let n = q - clamp(q, a);
    let len2 = n.norm_squared();
    if len2 == 0.0 {
        return 0.0; // a point of B inside A: the boxes overlap
    }
    let g = n.dot(t).abs() - a.dot(&n.abs()) - b.dot(&r.tr_mul(&n).abs());
    let mut lb = if g > 0.0 { g / len2.sqrt() } else { 0.0 };
    if lb >= best {
        return lb;
    }
    let ar = r.abs();
    for i in 0..3 {
        lb = lb.max(t[i].abs() - a[i] - b.dot(&ar.row(i).transpose()));
    }
    for j in 0..3 {
        lb = lb.max(t.dot(&r.column(j)).abs() - b[j] - a.dot(&ar.column(j)));
    }
    lb
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obb::sat::{lane_separated, LaneNode, Motion};
    #[cfg(target_arch = "x86_64")]
    use crate::obb::sat_avx2 as avx;
    use crate::obb::tree::Node;
    use nalgebra::{Point3, Translation3, UnitQuaternion};

    /// Random boxes: the lower bound never exceeds the distance between sampled points of the
    /// boxes (an upper estimate of their distance), and boxes shown to overlap by a sampled
    /// point are never separated and have a zero bound.
    #[test]
    fn bound_is_below_sampled_distance() {
        let mut s = 12345u64;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let a = Vector3::new(rnd(), rnd(), rnd()) * 0.5;
            let b = Vector3::new(rnd(), rnd(), rnd()) * 0.5;
            let q = UnitQuaternion::from_euler_angles(rnd() * 6.0, rnd() * 6.0, rnd() * 6.0);
            let t = Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 4.0;
            let r = q.to_rotation_matrix().into_inner();
            let (fa, fb) = ((Matrix3::identity(), Vector3::zeros()), (r, t));
            let lb = lower_bound(&fa, &fb, &a, &b, f64::INFINITY);
            let iso = Isometry3::from_parts(Translation3::from(t), q);
            // Upper estimate of the distance: closest pair of points on sampled grids.
            let grid = |h: &Vector3<f64>| {
                let mut v = Vec::new();
                for x in 0..5 {
                    for y in 0..5 {
                        for z in 0..5 {
                            let f = |k: i32, e: f64| (k as f64 / 2.0 - 1.0) * e;
                            v.push(Point3::new(f(x, h.x), f(y, h.y), f(z, h.z)));
                        }
                    }
                }
                v
            };
            let pa = grid(&a);
            let pb: Vec<_> = grid(&b).iter().map(|p| iso * p).collect();
            let mut d = f64::INFINITY;
            for p in &pa {
                for q in &pb {
                    d = d.min((p - q).norm());
                }
            }
            assert!(lb <= d + 1e-12, "bound {lb} above distance {d}");
            // A point of B inside A: the boxes overlap, so no test may separate them.
            let inside = |p: &Point3<f64>| (0..3).all(|k| p[k].abs() <= a[k]);
            let lane = |h: &Vector3<f64>, f: &Frame| {
                LaneNode::new(&Node {
                    axes: f.0,
                    center: f.1,
                    half: *h,
                    radius: h.norm(),
                    index: 0,
                    leaf: true,
                })
            };
            let (la, lb_) = (lane(&a, &fa), lane(&b, &fb));
            let apart = lane_separated(&la.frame, &lb_.frame, &la, &lb_).is_none();
            if pb.iter().any(inside) {
                assert!(!apart);
                assert_eq!(lb, 0.0);
            }
            // Separation is only reported for boxes that are truly apart.
            if apart {
                assert!(d > 0.0);
            }
            // The AVX build of the test and of the box motion does the same arithmetic.
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                let sep = unsafe { avx::separated(&la.frame, &lb_.frame, &la, &lb_) };
                assert_eq!(sep, lane_separated(&la.frame, &lb_.frame, &la, &lb_));
                let m = Motion::new(&iso);
                let moved = unsafe { avx::moved(&la.frame, &m) };
                let want = la.frame.moved(&m);
                assert_eq!((moved.rows, moved.center), (want.rows, want.center));
            }
        }
    }
}
