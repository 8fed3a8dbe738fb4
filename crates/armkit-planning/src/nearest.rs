//! Search trees in flat arrays and their nearest-neighbour queries by linear scan.
//!
//! Trees in these problems hold tens to a few thousand nodes of dimension ≤ 7; at that size a
//! linear scan is cheap and handles continuous (wrapping) joints without special cases. States
//! are kept twice: node-major for reading one state, and in blocks of 8 nodes stored joint by
//! joint (padded with +∞ to whole blocks) so that the scan computes the distances of 8 nodes
//! at once in independent lanes, which the compiler turns into SIMD code, even for a tree of
//! one node.

use crate::state_space::JointSpace;

/// Marker for "no parent" (a root).
pub const NO_PARENT: u32 = u32::MAX;

/// A tree of configurations: states in one flat array (`dim` values per node) and parent
/// indices. Pushing does not allocate until the preallocated capacity is exceeded.
#[derive(Clone, Debug)]
pub struct Tree {
    dim: usize,
    states: Vec<f64>,
    /// Joint `j` of node `i` at `[(i / LANES)·dim + j][i % LANES]`; +∞ past the last node, to
    /// the end of its block (so padding is never nearest).
    blocks: Vec<[f64; LANES]>,
    parents: Vec<u32>,
}

/// Nodes per block of the vectorised scan.
const LANES: usize = 8;

impl Tree {
    /// An empty tree with room for `capacity` nodes.
    pub fn with_capacity(dim: usize, capacity: usize) -> Self {
        Self {
            dim,
            states: Vec::with_capacity(dim * capacity),
            blocks: Vec::with_capacity(dim * capacity.div_ceil(LANES)),
            parents: Vec::with_capacity(capacity),
        }
    }

    /// Joint count of the nodes.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Removes every node, keeping the storage.
    pub fn clear(&mut self) {
        self.states.clear();
        self.blocks.clear();
        self.parents.clear();
    }

    /// Number of nodes.
    #[inline]
    pub fn len(&self) -> usize {
        self.parents.len()
    }

    /// Whether the tree has no node.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }

    /// Adds a node; returns its index.
    #[inline]
    pub fn push(&mut self, q: &[f64], parent: u32) -> u32 {
        let n = self.parents.len();
        self.states.extend_from_slice(&q[..self.dim]);
        if n.is_multiple_of(LANES) {
            self.blocks
                .resize(self.blocks.len() + self.dim, [f64::INFINITY; LANES]);
        }
        let block = (n / LANES) * self.dim;
        for (j, &v) in q[..self.dim].iter().enumerate() {
            self.blocks[block + j][n % LANES] = v;
        }
        self.parents.push(parent);
        (self.parents.len() - 1) as u32
    }

    /// The state of node `i`.
    #[inline]
    pub fn state(&self, i: u32) -> &[f64] {
        let s = i as usize * self.dim;
        &self.states[s..s + self.dim]
    }

    /// The parent of node `i` ([`NO_PARENT`] for a root).
    #[inline]
    pub fn parent(&self, i: u32) -> u32 {
        self.parents[i as usize]
    }

    /// Re-parents node `i`.
    #[inline]
    pub fn set_parent(&mut self, i: u32, parent: u32) {
        self.parents[i as usize] = parent;
    }

    /// The node nearest to `q` (weighted distance) and its squared distance; `None` when empty.
    #[inline]
    pub fn nearest(&self, space: &JointSpace, q: &[f64]) -> Option<(u32, f64)> {
        let d = self.dim;
        let w = space.weights();
        let q = &q[..d];
        let mut best = (0u32, f64::INFINITY);
        if space.has_continuous() {
            for (i, s) in self.states.chunks_exact(d).enumerate() {
                let mut acc = 0.0;
                for j in 0..d {
                    let x = space.joint_difference(j, s[j], q[j]);
                    acc += w[j] * x * x;
                }
                if acc < best.1 {
                    best = (i as u32, acc);
                }
            }
        } else {
            best = scan_blocks(&self.blocks, q, w, space.has_unit_weights());
        }
        (best.1.is_finite()).then_some(best)
    }

    /// Pushes into `out` the nodes within squared distance `radius_squared` of `q`.
    pub fn near(&self, space: &JointSpace, q: &[f64], radius_squared: f64, out: &mut Vec<u32>) {
        out.clear();
        for (i, s) in self.states.chunks_exact(self.dim).enumerate() {
            if space.distance_squared(s, q) <= radius_squared {
                out.push(i as u32);
            }
        }
    }

    /// Appends the states from the root to node `i` to `out`.
    pub fn path_from_root(&self, i: u32, out: &mut Vec<Vec<f64>>) {
        let start = out.len();
        let mut n = i;
        while n != NO_PARENT {
            out.push(self.state(n).to_vec());
            n = self.parent(n);
        }
        out[start..].reverse();
    }
}

/// The node nearest to `q` in `blocks` (laid out as a tree's, `q.len()` joints per node) and
/// its squared distance (lowest index among equals); `unit`: every weight of `w` is 1, so none
/// is multiplied in. Compiled for AVX2 where the CPU has it (four `f64` per instruction;
/// multiplies and adds unfused, so every CPU finds the same node).
#[inline]
fn scan_blocks(blocks: &[[f64; LANES]], q: &[f64], w: &[f64], unit: bool) -> (u32, f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, the only feature the functions enable.
        return unsafe {
            if unit {
                scan_blocks_avx2::<false>(blocks, q, w)
            } else {
                scan_blocks_avx2::<true>(blocks, q, w)
            }
        };
    }
    if unit {
        scan_blocks_portable::<false>(blocks, q, w)
    } else {
        scan_blocks_portable::<true>(blocks, q, w)
    }
}

/// [`scan_blocks_portable`] in AVX2 instructions: each block as two vectors of four lanes.
/// The compiler's own vectorisation of the portable loop splits the eight lanes unevenly
/// (one, four, one and two) and needs twice the instructions. The same operations in the same
/// order as the portable scan, so the same node and distance.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn scan_blocks_avx2<const WEIGHTED: bool>(
    blocks: &[[f64; LANES]],
    q: &[f64],
    w: &[f64],
) -> (u32, f64) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_blendv_pd, _mm256_cmp_pd, _mm256_loadu_pd, _mm256_mul_pd,
        _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd, _CMP_LT_OQ,
    };
    let (mut best_lo, mut best_hi) = (_mm256_set1_pd(f64::INFINITY), _mm256_set1_pd(f64::INFINITY));
    let (mut block_lo, mut block_hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let (mut index, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
    for block in blocks.chunks_exact(q.len()) {
        let (mut acc_lo, mut acc_hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
        for (joint, (&qj, &wj)) in block.iter().zip(q.iter().zip(w)) {
            let qv = _mm256_set1_pd(qj);
            // SAFETY: `joint` holds eight `f64`: lanes 0–3 and 4–7.
            let (lo, hi) = unsafe {
                (
                    _mm256_loadu_pd(joint.as_ptr()),
                    _mm256_loadu_pd(joint.as_ptr().add(4)),
                )
            };
            let (x_lo, x_hi) = (_mm256_sub_pd(lo, qv), _mm256_sub_pd(hi, qv));
            let (t_lo, t_hi) = if WEIGHTED {
                let wv = _mm256_set1_pd(wj);
                (
                    _mm256_mul_pd(_mm256_mul_pd(wv, x_lo), x_lo),
                    _mm256_mul_pd(_mm256_mul_pd(wv, x_hi), x_hi),
                )
            } else {
                (_mm256_mul_pd(x_lo, x_lo), _mm256_mul_pd(x_hi, x_hi))
            };
            acc_lo = _mm256_add_pd(acc_lo, t_lo);
            acc_hi = _mm256_add_pd(acc_hi, t_hi);
        }
        let closer_lo = _mm256_cmp_pd::<_CMP_LT_OQ>(acc_lo, best_lo);
        let closer_hi = _mm256_cmp_pd::<_CMP_LT_OQ>(acc_hi, best_hi);
        best_lo = _mm256_blendv_pd(best_lo, acc_lo, closer_lo);
        best_hi = _mm256_blendv_pd(best_hi, acc_hi, closer_hi);
        block_lo = _mm256_blendv_pd(block_lo, index, closer_lo);
        block_hi = _mm256_blendv_pd(block_hi, index, closer_hi);
        index = _mm256_add_pd(index, one);
    }
    let (mut lane_d, mut lane_b) = ([0.0; LANES], [0.0; LANES]);
    // SAFETY: each array holds eight `f64`: lanes 0–3 and 4–7.
    unsafe {
        _mm256_storeu_pd(lane_d.as_mut_ptr(), best_lo);
        _mm256_storeu_pd(lane_d.as_mut_ptr().add(4), best_hi);
        _mm256_storeu_pd(lane_b.as_mut_ptr(), block_lo);
        _mm256_storeu_pd(lane_b.as_mut_ptr().add(4), block_hi);
    }
    reduce_lanes(&lane_d, &lane_b)
}

/// Block by block, joint by joint: independent lanes, vectorised; each lane keeps its own best
/// (a select, no branch), reduced at the end. `w · x · x` with a weight of 1 is `x · x`, so
/// `WEIGHTED` changes no result.
#[inline(always)]
fn scan_blocks_portable<const WEIGHTED: bool>(
    blocks: &[[f64; LANES]],
    q: &[f64],
    w: &[f64],
) -> (u32, f64) {
    let mut lane_d = [f64::INFINITY; LANES];
    // Per lane, the block of its best node, as a float: selected with the distances'
    // comparison masks, one blend per four lanes.
    let mut lane_b = [0.0f64; LANES];
    for (b, block) in blocks.chunks_exact(q.len()).enumerate() {
        let mut acc = [0.0f64; LANES];
        for (joint, (&qj, &wj)) in block.iter().zip(q.iter().zip(w)) {
            for k in 0..LANES {
                let x = joint[k] - qj;
                acc[k] += if WEIGHTED { wj * x * x } else { x * x };
            }
        }
        let block_index = b as f64;
        for k in 0..LANES {
            let closer = acc[k] < lane_d[k];
            lane_d[k] = if closer { acc[k] } else { lane_d[k] };
            lane_b[k] = if closer { block_index } else { lane_b[k] };
        }
    }
    reduce_lanes(&lane_d, &lane_b)
}

/// The scan's answer from each lane's least distance and the block holding it (as a float):
/// the least distance, then the lowest node among the lanes holding it. One lane nearly always
/// holds it, so the loop's branch is predictable (comparing the lanes in turn mispredicts on
/// the data).
#[inline(always)]
fn reduce_lanes(lane_d: &[f64; LANES], lane_b: &[f64; LANES]) -> (u32, f64) {
    let mut least = lane_d[0];
    for &d in &lane_d[1..] {
        least = if d < least { d } else { least };
    }
    let mut lanes = 0u32;
    for (k, &d) in lane_d.iter().enumerate() {
        lanes |= u32::from(d == least) << k;
    }
    if lanes == 0 {
        // NaN distances: no node.
        return (0, f64::INFINITY);
    }
    let mut best = u32::MAX;
    while lanes != 0 {
        let k = lanes.trailing_zeros();
        best = best.min(lane_b[k as usize] as u32 * LANES as u32 + k);
        lanes &= lanes - 1;
    }
    (best, least)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state_space::Sampler;

    /// The nearest node by a plain scan of every state (lowest index among equals).
    fn brute_force(tree: &Tree, space: &JointSpace, q: &[f64]) -> (u32, f64) {
        let mut best = (0, f64::INFINITY);
        for i in 0..tree.len() as u32 {
            let d = space.distance_squared(tree.state(i), q);
            if d < best.1 {
                best = (i, d);
            }
        }
        best
    }

    #[test]
    fn nearest_matches_a_plain_scan_across_block_boundaries_and_ties() {
        let unit = JointSpace::new(&[-3.0; 6], &[3.0; 6]).unwrap();
        let weighted = unit
            .clone()
            .with_weights(&[1.0, 2.0, 0.5, 1.0, 1.5, 1.0])
            .unwrap();
        assert!(unit.has_unit_weights() && !weighted.has_unit_weights());
        let mut sampler = Sampler::new(3);
        let mut tree = Tree::with_capacity(6, 4);
        let mut q = [0.0; 6];
        assert_eq!(tree.nearest(&unit, &q), None);
        for round in 0..6 {
            let space = if round < 3 { &weighted } else { &unit };
            tree.clear();
            for n in 1..=41u32 {
                sampler.sample(space, &mut q);
                // Every fifth node repeats an earlier one: equal distances.
                let node = if n % 5 == 0 {
                    tree.state(n / 3).to_vec()
                } else {
                    q.to_vec()
                };
                assert_eq!(tree.push(&node, n - 1), n - 1);
                for _ in 0..20 {
                    sampler.sample(space, &mut q);
                    let probe = if round % 3 == 1 {
                        tree.state(n / 2).to_vec()
                    } else {
                        q.to_vec()
                    };
                    let (i, d) = tree.nearest(space, &probe).unwrap();
                    assert_eq!((i, d), brute_force(&tree, space, &probe), "{n} nodes");
                }
            }
        }
        // The portable scan (for CPUs without AVX2) gives the same node and distance.
        for space in [&unit, &weighted] {
            let w = space.weights();
            for _ in 0..200 {
                sampler.sample(space, &mut q);
                let unit = space.has_unit_weights();
                let fast = scan_blocks(&tree.blocks, &q, w, unit);
                let portable = if unit {
                    scan_blocks_portable::<false>(&tree.blocks, &q, w)
                } else {
                    scan_blocks_portable::<true>(&tree.blocks, &q, w)
                };
                assert_eq!(fast, portable);
            }
        }
        // Wrapping joints take the shortest way round.
        let wrapping = JointSpace::with_continuous(&[-3.0; 2], &[3.0; 2], &[true, false]).unwrap();
        let mut tree = Tree::with_capacity(2, 8);
        tree.push(&[2.9, 0.0], NO_PARENT);
        tree.push(&[0.0, 0.0], 0);
        let (i, d) = tree.nearest(&wrapping, &[-2.9, 0.0]).unwrap();
        assert_eq!(i, 0);
        assert!((d - (2.0 * std::f64::consts::PI - 5.8).powi(2)).abs() < 1e-12);
    }
}
