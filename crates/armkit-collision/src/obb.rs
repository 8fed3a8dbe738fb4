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
    /// Box centre, mesh frame \[m\].
    center: Vector3<f64>,
    /// Half extents along the axes \[m\].
    half: Vector3<f64>,
    /// Half diagonal, the radius of the box's circumscribed sphere \[m\].
    radius: f64,
    /// Leaf: the triangle index; inner node: index of the first child (the second follows).
    index: u32,
    /// Whether the node is a leaf.
    leaf: bool,
}

impl Node {
    /// Half diagonal \[m\], to choose which node of a pair to split.
    #[inline]
    fn size(&self) -> f64 {
        self.radius
    }
}

/// An OBB tree over a mesh's triangles, one triangle per leaf.
#[derive(Clone, Debug)]
pub(crate) struct ObbTree {
    nodes: Vec<Node>,
    /// The same nodes in lane form for the collision traversal (same indices).
    lanes: Vec<LaneNode>,
}

impl ObbTree {
    /// Builds the tree over `triangles` (vertex indices into `vertices`, mesh frame \[m\]);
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
            lanes: Vec::new(),
        };
        let ctx = Fit {
            vertices,
            triangles,
            centroids: &centroids,
        };
        tree.nodes.push(ctx.node(&items));
        tree.split(0, &mut items, &ctx);
        tree.lanes = tree.nodes.iter().map(LaneNode::new).collect();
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

/// A box frame (axes as columns, centre \[m\]) expressed in some mesh frame.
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

    /// The triangles under the nodes of the shallowest tree level with at least `parts`
    /// nodes (leaves above it kept as they are): a partition of the mesh's triangles into
    /// spatially compact groups, one per node, each given as the node's box (which holds the
    /// group) and triangle indices.
    pub(crate) fn groups(&self, parts: usize) -> Vec<(GroupBox, Vec<u32>)> {
        let mut front = vec![0u32];
        while front.len() < parts && front.iter().any(|&i| !self.node(i).leaf) {
            front = front
                .iter()
                .flat_map(|&i| {
                    let n = self.node(i);
                    if n.leaf {
                        vec![i]
                    } else {
                        vec![n.index, n.index + 1]
                    }
                })
                .collect();
        }
        front
            .iter()
            .map(|&root| {
                let (mut out, mut stack) = (Vec::new(), vec![root]);
                while let Some(i) = stack.pop() {
                    let n = self.node(i);
                    if n.leaf {
                        out.push(n.index);
                    } else {
                        stack.extend([n.index, n.index + 1]);
                    }
                }
                let n = self.node(root);
                (
                    GroupBox {
                        axes: n.axes,
                        center: n.center,
                        half: n.half,
                    },
                    out,
                )
            })
            .collect()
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

/// What fitting a node needs: the mesh and its triangle centroids.
struct Fit<'a> {
    vertices: &'a [Point3<f64>],
    triangles: &'a [[u32; 3]],
    centroids: &'a [Vector3<f64>],
}

impl Fit<'_> {
    /// Corners of the listed triangles, mesh frame \[m\].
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

/// Four `f64` lanes holding a 3-vector (x, y, z) and a zero, written so that the compiler
/// turns each operation into a few SIMD instructions (two SSE2 ones on baseline x86-64).
/// Lane 3 stays zero in every vector built from the tree (or a non-negative padding where
/// stated), so comparisons over all four lanes are comparisons over the three axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
struct L4([f64; 4]);

impl L4 {
    #[inline(always)]
    fn new(v: &Vector3<f64>) -> Self {
        Self([v.x, v.y, v.z, 0.0])
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.0, o.0);
        Self([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |x, y| x + y)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |x, y| x - y)
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.zip(o, |x, y| x * y)
    }
    #[inline(always)]
    fn scale(self, k: f64) -> Self {
        self.mul(Self([k; 4]))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        let a = self.0;
        Self([a[0].abs(), a[1].abs(), a[2].abs(), a[3].abs()])
    }
    /// Lanes in the order `(k, k + 1, k + 2) mod 3`, lane 3 kept: `rot(1)` of (x, y, z) is
    /// (y, z, x).
    #[inline(always)]
    fn rot(self, k: usize) -> Self {
        let a = self.0;
        Self([a[k % 3], a[(k + 1) % 3], a[(k + 2) % 3], a[3]])
    }
    /// Whether some lane of `self` exceeds the same lane of `o`.
    #[inline(always)]
    fn any_gt(self, o: Self) -> bool {
        let (a, b) = (self.0, o.0);
        (a[0] > b[0]) | (a[1] > b[1]) | (a[2] > b[2]) | (a[3] > b[3])
    }
    /// `u·x + v·y + w·z` for lanes `u, v, w` and scalars `x, y, z` (a matrix–vector product
    /// with the matrix given by columns).
    #[inline(always)]
    fn comb(u: Self, v: Self, w: Self, k: [f64; 3]) -> Self {
        u.scale(k[0]).add(v.scale(k[1])).add(w.scale(k[2]))
    }
}

/// A box frame in lane form: `rows[k]` holds the k-th components of the three box axes (so
/// `rows[k][i]` is entry (k, i) of the axes matrix), `center` the centre \[m\].
#[derive(Clone, Copy, Debug)]
struct LaneFrame {
    rows: [L4; 3],
    center: L4,
}

impl LaneFrame {
    /// This frame moved by the rigid motion `m` (into the other mesh's frame): axes `M·A`,
    /// centre `M·c + t`.
    #[inline(always)]
    fn moved(&self, m: &Motion) -> Self {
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
fn tri<T>(f: impl Fn(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

#[inline(always)]
fn first3(v: L4) -> [f64; 3] {
    [v.0[0], v.0[1], v.0[2]]
}

/// One tree node in lane form, for the collision traversal.
#[derive(Clone, Copy, Debug)]
struct LaneNode {
    frame: LaneFrame,
    /// Half extents along the box axes, lane 3 zero \[m\].
    half: L4,
    /// Radius of the circumscribed sphere \[m\].
    radius: f64,
    /// Leaf: the triangle index; inner node: index of the first child.
    index: u32,
    leaf: bool,
}

impl LaneNode {
    fn new(n: &Node) -> Self {
        let a = &n.axes;
        Self {
            frame: LaneFrame {
                rows: tri(|k| L4([a[(k, 0)], a[(k, 1)], a[(k, 2)], 0.0])),
                center: L4::new(&n.center),
            },
            half: L4::new(&n.half),
            radius: n.radius,
            index: n.index,
            leaf: n.leaf,
        }
    }
}

/// A rigid motion in lane form: rotation rows as scalars, rotation columns and translation as
/// lanes, and its inverse.
struct Motion {
    rows: [[f64; 3]; 3],
    cols: [L4; 3],
    t: L4,
    inverse: Isometry3<f64>,
}

impl Motion {
    fn new(m: &Isometry3<f64>) -> Self {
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
fn lane_separated(fa: &LaneFrame, fb: &LaneFrame, na: &LaneNode, nb: &LaneNode) -> Option<f64> {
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

/// The box test and box motion of the collision traversal in AVX intrinsics: the same
/// operations as [`lane_separated`] and [`LaneFrame::moved`], one instruction per four-lane
/// operation (lane `k` broadcast by a permute).
#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::*;

    use super::{LaneFrame, LaneNode, Motion, ABS_R_EPS, L4};

    #[inline(always)]
    fn ld(v: &L4) -> __m256d {
        // SAFETY: `L4` is 32-byte aligned and holds four f64.
        unsafe { _mm256_load_pd(v.0.as_ptr()) }
    }

    #[inline(always)]
    fn st(v: __m256d) -> L4 {
        let mut o = L4::default();
        // SAFETY: as in `ld`.
        unsafe { _mm256_store_pd(o.0.as_mut_ptr(), v) };
        o
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn lane<const K: i32>(v: __m256d) -> __m256d {
        _mm256_permute4x64_pd::<K>(v)
    }

    /// `u·x + v·y + w·z` with `x, y, z` lanes 0, 1, 2 of `k` broadcast.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn comb(u: __m256d, v: __m256d, w: __m256d, k: __m256d) -> __m256d {
        let x = _mm256_mul_pd(u, lane::<0x00>(k));
        let y = _mm256_mul_pd(v, lane::<0x55>(k));
        let z = _mm256_mul_pd(w, lane::<0xAA>(k));
        _mm256_add_pd(_mm256_add_pd(x, y), z)
    }

    /// `u·k[j] + v·l[j] + w·m[j]`: the combination with lane `j` of three vectors.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn comb_lane<const J: i32>(
        u: __m256d,
        v: __m256d,
        w: __m256d,
        k: __m256d,
        l: __m256d,
        m: __m256d,
    ) -> __m256d {
        let x = _mm256_mul_pd(u, lane::<J>(k));
        let y = _mm256_mul_pd(v, lane::<J>(l));
        let z = _mm256_mul_pd(w, lane::<J>(m));
        _mm256_add_pd(_mm256_add_pd(x, y), z)
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn abs(v: __m256d) -> __m256d {
        _mm256_andnot_pd(_mm256_set1_pd(-0.0), v)
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    fn any_gt(x: __m256d, y: __m256d) -> bool {
        _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(x, y)) != 0
    }

    /// [`LaneFrame::moved`].
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn moved(f: &LaneFrame, m: &Motion) -> LaneFrame {
        let (u, v, w) = (ld(&f.rows[0]), ld(&f.rows[1]), ld(&f.rows[2]));
        let r = &m.rows;
        let row = |k: usize| {
            let x = _mm256_mul_pd(u, _mm256_set1_pd(r[k][0]));
            let y = _mm256_mul_pd(v, _mm256_set1_pd(r[k][1]));
            let z = _mm256_mul_pd(w, _mm256_set1_pd(r[k][2]));
            st(_mm256_add_pd(_mm256_add_pd(x, y), z))
        };
        let c = comb(
            ld(&m.cols[0]),
            ld(&m.cols[1]),
            ld(&m.cols[2]),
            ld(&f.center),
        );
        LaneFrame {
            rows: [row(0), row(1), row(2)],
            center: st(_mm256_add_pd(c, ld(&m.t))),
        }
    }

    /// [`super::lane_separated`].
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn separated(
        fa: &LaneFrame,
        fb: &LaneFrame,
        na: &LaneNode,
        nb: &LaneNode,
    ) -> Option<f64> {
        let d = _mm256_sub_pd(ld(&fb.center), ld(&fa.center));
        let dd = st(d).0;
        let d2 = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2];
        let reach = na.radius + nb.radius;
        if d2 > reach * reach {
            return None;
        }
        let (c0, c1, c2) = (ld(&fa.rows[0]), ld(&fa.rows[1]), ld(&fa.rows[2]));
        let (b0, b1, b2) = (ld(&fb.rows[0]), ld(&fb.rows[1]), ld(&fb.rows[2]));
        let (ha, hb) = (ld(&na.half), ld(&nb.half));
        // A's face axes.
        let t = comb(c0, c1, c2, d);
        let col0 = comb_lane::<0x00>(c0, c1, c2, b0, b1, b2);
        let col1 = comb_lane::<0x55>(c0, c1, c2, b0, b1, b2);
        let col2 = comb_lane::<0xAA>(c0, c1, c2, b0, b1, b2);
        let reach_a = _mm256_add_pd(ha, comb(abs(col0), abs(col1), abs(col2), hb));
        if any_gt(abs(t), reach_a) {
            return None;
        }
        // B's face axes.
        let s = comb(b0, b1, b2, d);
        let row0 = comb_lane::<0x00>(b0, b1, b2, c0, c1, c2);
        let row1 = comb_lane::<0x55>(b0, b1, b2, c0, c1, c2);
        let row2 = comb_lane::<0xAA>(b0, b1, b2, c0, c1, c2);
        let (ar0, ar1, ar2) = (abs(row0), abs(row1), abs(row2));
        let reach_b = _mm256_add_pd(hb, comb(ar0, ar1, ar2, ha));
        if any_gt(abs(s), reach_b) {
            return None;
        }
        // Edge axes c_i × b_j, lanes j; (i, i1, i2) cyclic.
        let eps = _mm256_set1_pd(ABS_R_EPS);
        let ar = [
            _mm256_add_pd(ar0, eps),
            _mm256_add_pd(ar1, eps),
            _mm256_add_pd(ar2, eps),
        ];
        let row = [row0, row1, row2];
        let tl = [lane::<0x00>(t), lane::<0x55>(t), lane::<0xAA>(t)];
        let al = [lane::<0x00>(ha), lane::<0x55>(ha), lane::<0xAA>(ha)];
        // Lanes (1, 2, 0, 3) and (2, 0, 1, 3).
        let (hb1, hb2) = (lane::<0xC9>(hb), lane::<0xD2>(hb));
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            let lhs = abs(_mm256_sub_pd(
                _mm256_mul_pd(row[i1], tl[i2]),
                _mm256_mul_pd(row[i2], tl[i1]),
            ));
            let ra = _mm256_add_pd(_mm256_mul_pd(ar[i2], al[i1]), _mm256_mul_pd(ar[i1], al[i2]));
            let rb = _mm256_add_pd(
                _mm256_mul_pd(hb1, lane::<0xD2>(ar[i])),
                _mm256_mul_pd(hb2, lane::<0xC9>(ar[i])),
            );
            if any_gt(lhs, _mm256_add_pd(ra, rb)) {
                return None;
            }
        }
        Some(d2)
    }
}

/// An oriented box in a mesh frame: axes as columns, centre and half extents \[m\].
#[derive(Clone, Copy, Debug)]
pub(crate) struct GroupBox {
    pub axes: Matrix3<f64>,
    pub center: Vector3<f64>,
    pub half: Vector3<f64>,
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
