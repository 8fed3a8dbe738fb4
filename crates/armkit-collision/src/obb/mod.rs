//! Oriented-bounding-box trees over a mesh's triangles and the two-tree traversals of
//! mesh–mesh collision and distance.
//!
//! Method: the OBBTree of Gottschalk, Lin & Manocha, "OBBTree: A Hierarchical Structure for
//! Rapid Interference Detection" (SIGGRAPH 1996). Each node's box is aligned with the
//! principal axes (eigenvectors of the covariance) of its triangles' corners and fitted to
//! their projections; the node is split at the median of the triangle centroids along one of
//! its axes, the one whose two child boxes have the least total volume (a cost heuristic on
//! balanced splits), so the tree is balanced (depth ≤ ⌈log2 n⌉). Collision tests every box
//! pair, inner or leaf, with the paper's separating-axis test on all 15 axes (the 6 face
//! normals, then the 9 edge–edge cross products): the edge axes prune interlocked and tilted
//! pairs that the face axes alone cannot, and each pruned inner pair saves an expansion (two
//! more box tests). Distance prunes with a lower bound on the distance between two boxes: if
//! their projections on a direction `L` are apart by `g`, every pair of points of the boxes is
//! at least `g / |L|` apart (the separating-slab argument behind the SAT), taken over the face
//! normals and a direction close to the boxes' closest points (see [`bound`]); it is nearly
//! the exact box distance at a fraction of the cost of an exact box–box or RSS–RSS (Larsen et
//! al. 1999) distance.
//!
//! Traversal is done in the relative frame of the two meshes (one box of a pair moved into the
//! other mesh's frame by one rigid transform, then into the other box's frame), depth first,
//! splitting the larger node. Collision visits the overlapping child pair with closer box
//! centres first; distance descends the child pair with the smaller bound first (closer
//! centres breaking ties), so the first leaves reached give a small upper bound early.
//!
//! Units: metres. Boxes are stored in their mesh's frame.
//!
//! * [`tree`]: the nodes and the tree ([`ObbTree`]), the groups of a tree level.
//! * [`build`]: fitting boxes and splitting nodes.
//! * [`sat`]: the 15-axis test in lane form (portable); [`sat_avx2`]: the same in AVX2.
//! * [`traverse`]: the two-tree collision and distance traversals.
//! * [`bound`]: the lower bound on the distance between two boxes.

mod bound;
mod build;
mod sat;
#[cfg(target_arch = "x86_64")]
mod sat_avx2;
mod traverse;
mod tree;

pub(crate) use bound::boxes_apart;
pub(crate) use tree::{GroupBox, ObbTree};
