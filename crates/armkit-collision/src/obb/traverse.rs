//! The two-tree traversals of mesh–mesh collision (any pair of leaf boxes that may overlap)
//! and distance (the smallest leaf-pair distance), depth first, splitting the larger node, in
//! the relative frame of the two meshes.

use nalgebra::Isometry3;

use super::bound::{lower_bound, Frame};
use super::sat::{lane_separated, LaneFrame, LaneNode, Motion};
#[cfg(target_arch = "x86_64")]
use super::sat_avx2 as avx;
use super::tree::{Node, ObbTree};

/// Capacity of the traversal stack: depth first with two pushes per expansion needs at most
/// depth(A) + depth(B) + 2 ≤ 2·32 + 2 entries.
const STACK: usize = 80;

/// The relative rigid transform between the two meshes, both ways.
struct Relative {
    /// Rotation and translation of B's mesh frame in A's.
    b_in_a: Frame,
    /// Rotation and translation of A's mesh frame in B's.
    a_in_b: Frame,
}

impl Relative {
    fn new(b_in_a: &Isometry3<f64>) -> Self {
        let r = b_in_a.rotation.to_rotation_matrix().into_inner();
        let t = b_in_a.translation.vector;
        Self {
            b_in_a: (r, t),
            a_in_b: (r.transpose(), -r.tr_mul(&t)),
        }
    }
}

/// Node `n`'s box frame moved by the rigid transform `by` into the other mesh's frame.
#[inline]
fn place(n: &Node, by: &Frame) -> Frame {
    (by.0 * n.axes, by.0 * n.center + by.1)
}

/// Which node of an inner pair to split: A's (`true`) when B's is a leaf or A's is larger.
#[inline]
fn split_a(na: &Node, nb: &Node) -> bool {
    match (na.leaf, nb.leaf) {
        (false, true) => true,
        (true, false) => false,
        _ => na.size() >= nb.size(),
    }
}

impl ObbTree {
    /// Runs `test(frame_a, frame_b, node_a, node_b)` (the two boxes' frames in one mesh frame)
    /// on the two child pairs of the pair (`ia`, `ib`) after splitting the larger node. When A
    /// is split, B's box is moved into A's mesh frame once; when B is split, A's box is moved
    /// into B's mesh frame once.
    #[inline]
    fn children<T>(
        a: &ObbTree,
        b: &ObbTree,
        (ia, ib): (u32, u32),
        rel: &Relative,
        mut test: impl FnMut(&Frame, &Frame, &Node, &Node) -> T,
    ) -> [((u32, u32), T); 2] {
        let (na, nb) = (a.node(ia), b.node(ib));
        if split_a(na, nb) {
            let fb = place(nb, &rel.b_in_a);
            [na.index, na.index + 1].map(|c| {
                let nc = a.node(c);
                ((c, ib), test(&(nc.axes, nc.center), &fb, nc, nb))
            })
        } else {
            let fa = place(na, &rel.a_in_b);
            [nb.index, nb.index + 1].map(|c| {
                let nc = b.node(c);
                ((ia, c), test(&fa, &(nc.axes, nc.center), na, nc))
            })
        }
    }

    /// The root boxes' frames, both in A's mesh frame.
    fn roots(a: &ObbTree, b: &ObbTree, rel: &Relative) -> (Frame, Frame) {
        let (na, nb) = (a.node(0), b.node(0));
        ((na.axes, na.center), place(nb, &rel.b_in_a))
    }

    /// Two-tree collision traversal: calls `f(triangle_a, triangle_b)` for every triangle pair
    /// whose leaf boxes may overlap (no separating axis among the 15), with B's mesh frame at
    /// `b_in_a` in A's. Stops and returns `true` once `f` does.
    ///
    /// Every box pair, inner or leaf, gets the full separating-axis test ([`lane_separated`]):
    /// the 9 edge–edge axes prune interlocked and tilted pairs that the 6 face axes cannot,
    /// and each pruned inner pair saves an expansion (two more box tests).
    pub(crate) fn any_pair_overlap(
        a: &ObbTree,
        b: &ObbTree,
        b_in_a: &Isometry3<f64>,
        f: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { Self::any_pair_overlap_avx2(a, b, b_in_a, f) };
        }
        Self::overlap_traversal::<false>(a, b, b_in_a, f)
    }

    /// [`Self::overlap_traversal`] compiled for AVX2, with the box test and box motion in
    /// AVX intrinsics ([`avx`]): each four-lane operation is one instruction. No FMA: the
    /// arithmetic is the portable version's, operation for operation.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn any_pair_overlap_avx2(
        a: &ObbTree,
        b: &ObbTree,
        b_in_a: &Isometry3<f64>,
        f: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        Self::overlap_traversal::<true>(a, b, b_in_a, f)
    }

    /// The traversal of [`Self::any_pair_overlap`]; `AVX`: use the [`avx`] box test and
    /// motion (only from [`Self::any_pair_overlap_avx2`], on a CPU with AVX2).
    #[inline(always)]
    fn overlap_traversal<const AVX: bool>(
        a: &ObbTree,
        b: &ObbTree,
        b_in_a: &Isometry3<f64>,
        mut f: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        let b_in_a = Motion::new(b_in_a);
        let a_in_b = Motion::new(&b_in_a.inverse);
        let (ra, rb) = (&a.lanes[0], &b.lanes[0]);
        if sat::<AVX>(&ra.frame, &move_frame::<AVX>(&rb.frame, &b_in_a), ra, rb).is_none() {
            return false;
        }
        let mut stack = [(0u32, 0u32); STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (ia, ib) = stack[top];
            let (na, nb) = (&a.lanes[ia as usize], &b.lanes[ib as usize]);
            if na.leaf && nb.leaf {
                if f(na.index, nb.index) {
                    return true;
                }
                continue;
            }
            // Split the larger node (A's when B's is a leaf, B's when A's is); move the other
            // box into the split node's mesh frame once and test it against both children.
            let split_a = match (na.leaf, nb.leaf) {
                (false, true) => true,
                (true, false) => false,
                _ => na.radius >= nb.radius,
            };
            let (p, q) = if split_a {
                let fb = move_frame::<AVX>(&nb.frame, &b_in_a);
                let c = na.index as usize;
                let (c0, c1) = (&a.lanes[c], &a.lanes[c + 1]);
                (
                    ((c as u32, ib), sat::<AVX>(&c0.frame, &fb, c0, nb)),
                    ((c as u32 + 1, ib), sat::<AVX>(&c1.frame, &fb, c1, nb)),
                )
            } else {
                let fa = move_frame::<AVX>(&na.frame, &a_in_b);
                let c = nb.index as usize;
                let (c0, c1) = (&b.lanes[c], &b.lanes[c + 1]);
                (
                    ((ia, c as u32), sat::<AVX>(&fa, &c0.frame, na, c0)),
                    ((ia, c as u32 + 1), sat::<AVX>(&fa, &c1.frame, na, c1)),
                )
            };
            // Visit first the overlapping pair whose centres are closer (push it last).
            let (far, near) = match (p.1, q.1) {
                (Some(dp), Some(dq)) if dq < dp => (p, q),
                _ => (q, p),
            };
            for (pair, overlap) in [far, near] {
                if overlap.is_some() {
                    stack[top] = pair;
                    top += 1;
                }
            }
        }
        false
    }

    /// Two-tree distance traversal: the smallest `leaf(triangle_a, triangle_b, best)` over
    /// triangle pairs whose boxes may be closer than the running `best` \[m\] (start with the
    /// given `best`, an upper bound), with B's mesh frame at `b_in_a` in A's. `leaf` returns
    /// the pair's distance, or `best` when it is no smaller. Stops once `best <= stop`.
    pub(crate) fn min_pair_distance(
        a: &ObbTree,
        b: &ObbTree,
        b_in_a: &Isometry3<f64>,
        mut best: f64,
        stop: f64,
        mut leaf: impl FnMut(u32, u32, f64) -> f64,
    ) -> f64 {
        let rel = Relative::new(b_in_a);
        let (fa, fb) = Self::roots(a, b, &rel);
        let mut stack = [(0u32, 0u32, 0.0f64); STACK];
        stack[0].2 = lower_bound(&fa, &fb, &a.node(0).half, &b.node(0).half, best);
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (ia, ib, lb) = stack[top];
            if lb >= best {
                continue;
            }
            let (na, nb) = (a.node(ia), b.node(ib));
            if na.leaf && nb.leaf {
                best = best.min(leaf(na.index, nb.index, best));
                if best <= stop {
                    return best;
                }
                continue;
            }
            let [(p, (dp, cp)), (q, (dq, cq))] =
                Self::children(a, b, (ia, ib), &rel, |fa, fb, na, nb| {
                    let lb = lower_bound(fa, fb, &na.half, &nb.half, best);
                    (lb, (fb.1 - fa.1).norm_squared())
                });
            // Push the farther pair first so the nearer is expanded first (closer box centres
            // break ties, e.g. two overlapping pairs); drop pruned ones.
            let (far, near) = if (dp, cp) <= (dq, cq) {
                ((q, dq), (p, dp))
            } else {
                ((p, dp), (q, dq))
            };
            for (pair, d) in [far, near] {
                if d < best {
                    stack[top] = (pair.0, pair.1, d);
                    top += 1;
                }
            }
        }
        best
    }
}

/// [`lane_separated`], by AVX intrinsics when `AVX` (only under [`ObbTree::any_pair_overlap_avx2`]).
#[inline(always)]
fn sat<const AVX: bool>(
    fa: &LaneFrame,
    fb: &LaneFrame,
    na: &LaneNode,
    nb: &LaneNode,
) -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is only set on the AVX2 path, taken after runtime detection.
        return unsafe { avx::separated(fa, fb, na, nb) };
    }
    lane_separated(fa, fb, na, nb)
}

/// [`LaneFrame::moved`], by AVX intrinsics when `AVX`.
#[inline(always)]
fn move_frame<const AVX: bool>(f: &LaneFrame, m: &Motion) -> LaneFrame {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: as in [`sat`].
        return unsafe { avx::moved(f, m) };
    }
    f.moved(m)
}
