//! Building an OBB tree: each node's box on the principal axes of its triangles' corners,
//! split at the median centroid along the axis with the least total child volume.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use super::sat::{tri, LaneFrame, LaneNode, L4};
use super::tree::{Node, ObbTree};

/// Relative padding of a fitted box [m per m of box size and position], so that the triangles
/// stay inside it despite rounding in the relative transforms.
const PAD_REL: f64 = 1e-9;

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

impl LaneNode {
    /// The node in lane form.
    pub(super) fn new(n: &Node) -> Self {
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
