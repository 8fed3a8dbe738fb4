//! Oriented-bounding-box trees over a mesh's triangles and the two-tree traversals of
//! mesh–mesh collision and distance.
//!
//! Method: the OBBTree of Gottschalk, Lin & Manocha, "OBBTree: A Hierarchical Structure for
//! Rapid Interference Detection" (SIGGRAPH 1996). Each node's box is aligned with the
//! principal axes (eigenvectors of the covariance) of its triangles' corners and fitted to
//! their projections; the node is split at the median of the triangle centroids along one of
//! its axes, the one whose two child boxes have the least total volume (a cost heuristic on
//! balanced splits), so the tree is balanced (depth ≤ ⌈log2 n⌉). Collision prunes inner node
//! pairs with the separating-axis test on the 6 face normals only, the "SAT-lite" of van den
//! Bergen ("Efficient Collision Detection of Complex Deformable Models using AABB Trees",
//! 1997): conservative (it may miss a separation that only an edge–edge axis shows, never
//! report a false one) and cheaper per pair; pairs of leaf boxes get the paper's full 15
//! axes, which is cheaper than the triangle–triangle test it saves. Distance prunes with a
//! lower bound on the distance between two boxes: if their projections on a direction `L` are
//! apart by `g`, every pair of points of the boxes is at least `g / |L|` apart (the
//! separating-slab argument behind the SAT), taken over the face normals and a direction close
//! to the boxes' closest points (see [`lower_bound`]); it is nearly the exact box distance at a
//! fraction of the cost of an exact box–box or RSS–RSS (Larsen et al. 1999) distance.
//!
//! Traversal is done in the relative frame of the two meshes (one box of a pair moved into the
//! other mesh's frame by one rigid transform, then into the other box's frame), depth first,
//! splitting the larger node. Collision visits the overlapping child pair with closer box
//! centres first; distance descends the child pair with the smaller bound first (closer
//! centres breaking ties), so the first leaves reached give a small upper bound early.
//!
//! Units: metres. Boxes are stored in their mesh's frame.

use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Vector3};

/// Added to every |R_ij| of the relative rotation in the edge–edge axes, as in Gottschalk et
/// al. (their 1e-6), so that near-parallel edge pairs, whose cross product is almost zero,
/// cannot report a spurious separation through rounding.
const ABS_R_EPS: f64 = 1e-6;
/// Relative padding of a fitted box [m per m of box size and position], so that the triangles
/// stay inside it despite rounding in the relative transforms.
const PAD_REL: f64 = 1e-9;
/// Capacity of the traversal stack: depth first with two pushes per expansion needs at most
/// depth(A) + depth(B) + 2 ≤ 2·32 + 2 entries.
const STACK: usize = 80;

/// One node: a box and either one triangle (a leaf) or two children.
#[derive(Clone, Copy, Debug)]
struct Node {
    /// Box axes as columns, mesh frame (orthonormal, right-handed).
    axes: Matrix3<f64>,
    /// Box centre, mesh frame [m].
    center: Vector3<f64>,
    /// Half extents along the axes [m].
    half: Vector3<f64>,
    /// Half diagonal, the radius of the box's circumscribed sphere [m].
    radius: f64,
    /// Leaf: the triangle index; inner node: index of the first child (the second follows).
    index: u32,
    /// Whether the node is a leaf.
    leaf: bool,
}

impl Node {
    /// Half diagonal [m], to choose which node of a pair to split.
    #[inline]
    fn size(&self) -> f64 {
        self.radius
    }
}

/// An OBB tree over a mesh's triangles, one triangle per leaf.
#[derive(Clone, Debug)]
pub(crate) struct ObbTree {
    nodes: Vec<Node>,
}

impl ObbTree {
    /// Builds the tree over `triangles` (vertex indices into `vertices`, mesh frame [m]);
    /// leaf indices are positions in `triangles`. `triangles` must not be empty.
    pub(crate) fn build(vertices: &[Point3<f64>], triangles: &[[u32; 3]]) -> Self {
        let centroids: Vec<Vector3<f64>> = triangles
            .iter()
            .map(|t| {
                t.iter()
                    .map(|&i| vertices[i as usize].coords)
                    .sum::<Vector3<f64>>()
                    / 3.0
            })
            .collect();
        let mut items: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut tree = Self {
            nodes: Vec::with_capacity(2 * triangles.len()),
        };
        let ctx = Fit {
            vertices,
            triangles,
            centroids: &centroids,
        };
        tree.nodes.push(ctx.node(&items));
        tree.split(0, &mut items, &ctx);
        tree
    }

    fn split(&mut self, index: usize, items: &mut [u32], ctx: &Fit) {
        if items.len() == 1 {
            self.nodes[index].index = items[0];
            self.nodes[index].leaf = true;
            return;
        }
        // Median split across each of the node's three axes; keep the one whose two child
        // boxes have the least total volume (a cost heuristic in the spirit of the
        // surface-area heuristic, on balanced splits: smaller boxes are hit by fewer queries).
        let mid = items.len() / 2;
        let axes = self.nodes[index].axes;
        let mut best: Option<(f64, Vec<u32>, Node, Node)> = None;
        for k in 0..3 {
            let axis = axes.column(k).into_owned();
            items.select_nth_unstable_by(mid, |&p, &q| {
                let kp = axis.dot(&ctx.centroids[p as usize]);
                let kq = axis.dot(&ctx.centroids[q as usize]);
                kp.total_cmp(&kq)
            });
            let (l, r) = items.split_at(mid);
            let (nl, nr) = (ctx.node(l), ctx.node(r));
            let cost = volume(&nl.half) + volume(&nr.half);
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, items.to_vec(), nl, nr));
            }
        }
        let Some((_, order, nl, nr)) = best else {
            unreachable!("three candidate splits")
        };
        items.copy_from_slice(&order);
        let (l, r) = items.split_at_mut(mid);
        let first = self.nodes.len();
        self.nodes.push(nl);
        self.nodes.push(nr);
        self.nodes[index].index = first as u32;
        self.split(first, l, ctx);
        self.split(first + 1, r, ctx);
    }
}

/// A box frame (axes as columns, centre [m]) expressed in some mesh frame.
type Frame = (Matrix3<f64>, Vector3<f64>);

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

/// Rotation and centre of box frame `b` in box frame `a`, both given in one mesh frame.
#[inline]
fn relative(a: &Frame, b: &Frame) -> Frame {
    (a.0.tr_mul(&b.0), a.0.tr_mul(&(b.1 - a.1)))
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
    #[inline]
    fn node(&self, i: u32) -> &Node {
        &self.nodes[i as usize]
    }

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
    /// whose leaf boxes may overlap (no separating face axis), with B's mesh frame at `b_in_a` in A's. Stops and returns
    /// `true` once `f` does.
    pub(crate) fn any_pair_overlap(
        a: &ObbTree,
        b: &ObbTree,
        b_in_a: &Isometry3<f64>,
        mut f: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        let rel = Relative::new(b_in_a);
        let (fa, fb) = Self::roots(a, b, &rel);
        let (ra, rb) = (a.node(0), b.node(0));
        if separated(&fa, &fb, &ra.half, &rb.half, ra.radius + rb.radius, false) {
            return false;
        }
        let mut stack = [(0u32, 0u32); STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (ia, ib) = stack[top];
            let (na, nb) = (a.node(ia), b.node(ib));
            if na.leaf && nb.leaf {
                if f(na.index, nb.index) {
                    return true;
                }
                continue;
            }
            let [p, q] = Self::children(a, b, (ia, ib), &rel, |fa, fb, na, nb| {
                (!separated(
                    fa,
                    fb,
                    &na.half,
                    &nb.half,
                    na.radius + nb.radius,
                    na.leaf && nb.leaf,
                ))
                .then(|| (fb.1 - fa.1).norm_squared())
            });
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
    /// triangle pairs whose boxes may be closer than the running `best` [m] (start with the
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

/// What fitting a node needs: the mesh and its triangle centroids.
struct Fit<'a> {
    vertices: &'a [Point3<f64>],
    triangles: &'a [[u32; 3]],
    centroids: &'a [Vector3<f64>],
}

impl Fit<'_> {
    /// Corners of the listed triangles, mesh frame [m].
    fn corners<'b>(&'b self, items: &'b [u32]) -> impl Iterator<Item = Vector3<f64>> + 'b {
        items.iter().flat_map(move |&t| {
            self.triangles[t as usize]
                .iter()
                .map(move |&i| self.vertices[i as usize].coords)
        })
    }

    /// The box of a set of triangles: principal axes of the covariance of their corners
    /// (sorted by decreasing variance, made right-handed), fitted to the corners and padded.
    fn node(&self, items: &[u32]) -> Node {
        let count = (3 * items.len()) as f64;
        let mean = self.corners(items).sum::<Vector3<f64>>() / count;
        let cov = self
            .corners(items)
            .map(|p| (p - mean) * (p - mean).transpose())
            .sum::<Matrix3<f64>>()
            / count;
        let axes = principal_axes(cov);
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in self.corners(items) {
            let x = axes.tr_mul(&p);
            lo = lo.inf(&x);
            hi = hi.sup(&x);
        }
        let half = (hi - lo) * 0.5;
        let center = axes * ((hi + lo) * 0.5);
        let pad = PAD_REL * (half.norm() + center.norm()) + f64::MIN_POSITIVE;
        let half = half.add_scalar(pad);
        Node {
            axes,
            center,
            half,
            radius: half.norm(),
            index: 0,
            leaf: false,
        }
    }
}

/// Volume of a box with half extents `h`, up to the factor 8 [m³].
fn volume(h: &Vector3<f64>) -> f64 {
    h.x * h.y * h.z
}

/// Orthonormal right-handed eigenvector basis of a symmetric 3×3 matrix, columns sorted by
/// decreasing eigenvalue (identity if the decomposition is not finite).
fn principal_axes(cov: Matrix3<f64>) -> Matrix3<f64> {
    let eig = SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let e0 = eig.eigenvectors.column(order[0]).into_owned();
    let e1 = eig.eigenvectors.column(order[1]).into_owned();
    let (Some(a0), Some(a1)) = (
        e0.try_normalize(1e-12),
        (e1 - e0 * e0.dot(&e1)).try_normalize(1e-12),
    ) else {
        return Matrix3::identity();
    };
    let a1 = (a1 - a0 * a0.dot(&a1)).normalize();
    Matrix3::from_columns(&[a0, a1, a0.cross(&a1)])
}

/// Separating-axis test: whether boxes with half extents `a` and `b` and frames `fa` and `fb`
/// (given in one mesh frame) are provably disjoint; `reach` is the sum of their half
/// diagonals. Tests the circumscribed spheres, then A's 3 face axes and B's 3 and, with
/// `edges`, the 9 edge cross products of Gottschalk et al.; it exits at the first separating
/// one, and the relative rotation is built one row per A axis, so an early exit skips most of
/// it. Face axes are unit vectors and need no epsilon (the boxes' padding covers rounding);
/// edge axes get [`ABS_R_EPS`].
#[inline]
fn separated(
    fa: &Frame,
    fb: &Frame,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    reach: f64,
    edges: bool,
) -> bool {
    let d = fb.1 - fa.1;
    // Circumscribed spheres (radii summing to `reach`) apart: a quick exit before the axes.
    if d.norm_squared() > reach * reach {
        return true;
    }
    let mut r = Matrix3::zeros();
    let mut t = Vector3::zeros();
    for i in 0..3 {
        let axis = fa.0.column(i);
        t[i] = axis.dot(&d);
        let row = fb.0.tr_mul(&axis);
        if t[i].abs() > a[i] + b.dot(&row.abs()) {
            return true;
        }
        r.set_row(i, &row.transpose());
    }
    let ar = r.abs();
    for j in 0..3 {
        if t.dot(&r.column(j)).abs() > b[j] + a.dot(&ar.column(j)) {
            return true;
        }
    }
    if !edges {
        return false;
    }
    let ar = ar.add_scalar(ABS_R_EPS);
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let ra = a[i1] * ar[(i2, j)] + a[i2] * ar[(i1, j)];
            let rb = b[j1] * ar[(i, j2)] + b[j2] * ar[(i, j1)];
            if (t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)]).abs() > ra + rb {
                return true;
            }
        }
    }
    false
}

/// Lower bound [m] on the distance between boxes with half extents `a` and `b` and frames
/// `fa` and `fb` (given in one mesh frame): the largest gap between the boxes'
/// projections on A's 3 and B's 3 face normals and on one more direction, `q − p`, where `q`
/// is B's point nearest to A's point `p0` nearest B's centre and `p` is A's point nearest
/// `q` (one round of alternating closest-point projections, Cheney & Goldstein 1959, which
/// converge to the boxes' closest points, so this direction is close to the best one). Any
/// direction's gap bounds the distance from below (the slab between the projections separates
/// the boxes). Returns as soon as the bound reaches `best` (the caller prunes then), so a
/// value `>= best` may be smaller than the full bound.
#[inline]
fn lower_bound(fa: &Frame, fb: &Frame, a: &Vector3<f64>, b: &Vector3<f64>, best: f64) -> f64 {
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
    use nalgebra::{Translation3, UnitQuaternion};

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
            if pb.iter().any(inside) {
                assert!(!separated(&fa, &fb, &a, &b, a.norm() + b.norm(), true));
                assert_eq!(lb, 0.0);
            }
        }
    }
}
