//! Search trees in flat arrays and their nearest-neighbour queries by linear scan.
//!
//! Trees in these problems hold tens to a few thousand nodes of dimension ≤ 7; at that size a
//! linear scan is cheap and handles continuous (wrapping) joints without special cases. States
//! are kept twice: node-major for reading one state, and joint-major (one column per joint) so
//! that the scan computes the distances of 8 nodes at once in independent lanes, which the
//! compiler turns into SIMD code.

use crate::state_space::JointSpace;

/// Marker for "no parent" (a root).
pub const NO_PARENT: u32 = u32::MAX;

/// A tree of configurations: states in one flat array (`dim` values per node) and parent
/// indices. Pushing does not allocate until the preallocated capacity is exceeded.
#[derive(Clone, Debug)]
pub struct Tree {
    dim: usize,
    states: Vec<f64>,
    /// `columns[j][i]`: joint `j` of node `i`.
    columns: Vec<Vec<f64>>,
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
            columns: (0..dim).map(|_| Vec::with_capacity(capacity)).collect(),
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
        self.columns.iter_mut().for_each(Vec::clear);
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
        self.states.extend_from_slice(&q[..self.dim]);
        for (c, &v) in self.columns.iter_mut().zip(q) {
            c.push(v);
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
        } else if self.len() < LANES {
            // Too few nodes for a block (the common case while dynamic-domain sampling rejects
            // most samples near a small tree).
            best = scan(&self.states, d, q, w, 0, best);
        } else {
            // Blocks of LANES nodes, joint by joint: independent lanes, vectorised; each lane
            // keeps its own best (a select, no branch), reduced after the scan.
            let n = self.len();
            let blocks = n / LANES;
            let mut lane_d = [f64::INFINITY; LANES];
            let mut lane_i = [0u32; LANES];
            for b in 0..blocks {
                let base = b * LANES;
                let mut acc = [0.0f64; LANES];
                for (j, col) in self.columns.iter().enumerate() {
                    let col = &col[base..base + LANES];
                    let (qj, wj) = (q[j], w[j]);
                    for k in 0..LANES {
                        let x = col[k] - qj;
                        acc[k] += wj * x * x;
                    }
                }
                for k in 0..LANES {
                    let closer = acc[k] < lane_d[k];
                    lane_d[k] = if closer { acc[k] } else { lane_d[k] };
                    lane_i[k] = if closer { (base + k) as u32 } else { lane_i[k] };
                }
            }
            for k in 0..LANES {
                // Ties go to the lower index, as in a plain scan.
                if lane_d[k] < best.1 || (lane_d[k] == best.1 && lane_i[k] < best.0) {
                    best = (lane_i[k], lane_d[k]);
                }
            }
            let tail = blocks * LANES;
            best = scan(&self.states[tail * d..], d, q, w, tail, best);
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

/// Node-major scan of `states` (`d` values per node, the first being node `first`) for the
/// node nearest to `q` under weights `w`; returns `best` (index, squared distance) improved.
#[inline(always)]
fn scan(
    states: &[f64],
    d: usize,
    q: &[f64],
    w: &[f64],
    first: usize,
    mut best: (u32, f64),
) -> (u32, f64) {
    for (i, s) in states.chunks_exact(d).enumerate() {
        let mut acc = 0.0;
        for ((a, b), w) in s.iter().zip(q).zip(w) {
            acc += w * (a - b) * (a - b);
        }
        if acc < best.1 {
            best = ((first + i) as u32, acc);
        }
    }
    best
}
