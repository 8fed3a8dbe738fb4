//! RRT-Connect: two trees, one from the start and one from the goals, grown towards random
//! samples; after each extension the other tree greedily connects to the new node
//! (J. J. Kuffner and S. M. LaValle, "RRT-Connect: An efficient approach to single-query path
//! planning", ICRA 2000).
//!
//! Two refinements, both on by default, save collision checks:
//! * dynamic domain (A. Yershova, L. Jaillet, T. Siméon and S. M. LaValle, "Dynamic-domain
//!   RRTs: efficient exploration by controlling the sampling domain", ICRA 2005): a node whose
//!   extension failed gets a radius, and samples farther from it than that radius are dropped
//!   before any check; the radius shrinks on further failures and grows on successes;
//! * balance: the smaller tree is the one extended, so neither tree grows alone into a dead end.
//!
//! Before any sampling the direct start → goal edges are tried. Both trees live in flat arrays
//! kept per thread between calls ([`Storage`]): the extend/connect loop does not allocate
//! until they outgrow it, and repeated planning neither allocates nor touches fresh memory
//! (fresh pages of a large allocation cost more than a whole easy problem).

use std::cell::Cell;

use crate::error::Result;
use crate::goal::{prepare, Goal};
use crate::motion::{path_length, MotionValidator};
use crate::nearest::{Tree, NO_PARENT};
use crate::solution::{CostSample, Solution, Status};
use crate::state_space::Sampler;
use crate::termination::{Clock, Termination};

/// Nodes preallocated per tree.
const TREE_CAPACITY: usize = 4096;

/// The two trees and their dynamic-domain radii, reused by the next call on the same thread.
struct Storage {
    a: Tree,
    b: Tree,
    ra: Vec<f64>,
    rb: Vec<f64>,
}

impl Storage {
    fn new(dim: usize) -> Self {
        Self {
            a: Tree::with_capacity(dim, TREE_CAPACITY),
            b: Tree::with_capacity(dim, TREE_CAPACITY),
            ra: Vec::with_capacity(TREE_CAPACITY),
            rb: Vec::with_capacity(TREE_CAPACITY),
        }
    }

    /// This thread's storage for `dim` joints, emptied (new when there is none, or it is for
    /// another dimension or already in use by an enclosing call).
    fn take(dim: usize) -> Self {
        let mut storage = STORAGE
            .with(Cell::take)
            .filter(|s| s.a.dim() == dim)
            .unwrap_or_else(|| Self::new(dim));
        storage.a.clear();
        storage.b.clear();
        storage.ra.clear();
        storage.rb.clear();
        storage
    }

    /// Keeps the storage for the next call.
    fn put_back(self) {
        STORAGE.with(|s| s.set(Some(self)));
    }
}

thread_local! {
    static STORAGE: Cell<Option<Storage>> = const { Cell::new(None) };
}

/// RRT-Connect parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtConnect {
    range: f64,
    seed: u64,
    dynamic_domain: bool,
    balance: bool,
}

/// Dynamic-domain radius given to a node at its first failed extension \[rad\].
const DOMAIN_RADIUS: f64 = 4.0;
/// Smallest dynamic-domain radius \[rad\].
const DOMAIN_MIN_RADIUS: f64 = 1.0;
/// Relative change of a node's radius per failure (shrink) or success (grow). With the
/// strictly-smaller-tree balancing, on the MotionBenchMaker UR5 problems (alternated seed by
/// seed, 32–64 seeds), 2·10⁻³ takes cage's median 10–20 % below that of 10⁻⁴ (the rate
/// used before) and leaves the other scenes where they were; 5·10⁻³ is slower again (too
/// many samples dropped), and 10⁻² takes 1.7 times as long with a third fewer collision
/// checks.
const DOMAIN_RATE: f64 = 2e-3;

impl RrtConnect {
    /// Default extension range \[rad\]. On the MotionBenchMaker UR5 problems (12 seeds × 50
    /// problems per scene, exact instruction counts, median problem) 1.5 rad needs 17 % less
    /// work than 2 rad in `cage` and 5–13 % less in the bookshelves, 8–11 % more in `box` and
    /// `table_under_pick`; 1.25 rad counts a little less in `cage` but measured slower there
    /// (16 seeds: 653 against 599 µs) and 20 % more in `box`; 1.75 rad lies between 1.5 and
    /// 2 rad; 3 rad is worse everywhere.
    pub const DEFAULT_RANGE: f64 = 1.5;

    /// RRT-Connect with the default range, dynamic domain and balancing, and the given seed.
    pub fn new(seed: u64) -> Self {
        Self {
            range: Self::DEFAULT_RANGE,
            seed,
            dynamic_domain: true,
            balance: true,
        }
    }

    /// Turns dynamic-domain sampling on or off.
    pub fn with_dynamic_domain(mut self, on: bool) -> Self {
        self.dynamic_domain = on;
        self
    }

    /// Turns tree balancing on or off (off: the trees take turns).
    pub fn with_balance(mut self, on: bool) -> Self {
        self.balance = on;
        self
    }

    /// Sets the extension range \[rad\]: the longest edge added in one extension (finite, > 0).
    pub fn with_range(mut self, range: f64) -> Result<Self> {
        self.range = crate::rrt::check_range(range)?;
        Ok(self)
    }

    /// Plans from `start` to any configuration of `goal`.
    pub fn solve(
        &self,
        mv: &mut impl MotionValidator,
        start: &[f64],
        goal: &Goal,
        termination: &Termination,
    ) -> Result<Solution> {
        let clock = termination.start();
        let checks0 = mv.collision_checks();
        let goals = match prepare(mv, start, goal, &clock)? {
            Ok(g) => g,
            Err(failed) => return Ok(failed),
        };
        let configs = goal.configurations();
        for &g in &goals {
            if mv.check_motion(start, &configs[g]) {
                let path = vec![start.to_vec(), configs[g].clone()];
                return Ok(finish(mv, &clock, checks0, path, Some(g), 0));
            }
        }

        let mut storage = Storage::take(mv.space().dim());
        let solution = self.grow(mv, start, goal, &goals, &clock, checks0, &mut storage);
        storage.put_back();
        Ok(solution)
    }

    /// The two-tree search from `start` to the valid `goals` (indices into `goal`'s
    /// configurations) in `storage`'s emptied trees.
    #[allow(clippy::too_many_arguments)] // the call's problem, clock and storage, passed on
    fn grow(
        &self,
        mv: &mut impl MotionValidator,
        start: &[f64],
        goal: &Goal,
        goals: &[usize],
        clock: &Clock,
        checks0: u64,
        storage: &mut Storage,
    ) -> Solution {
        let configs = goal.configurations();
        let space = mv.space().clone();
        let dim = space.dim();
        let Storage { a, b, ra, rb } = storage;
        // Dynamic-domain radius per node (squared; infinite until an extension fails).
        a.push(start, NO_PARENT);
        ra.push(f64::INFINITY);
        for &g in goals {
            b.push(&configs[g], NO_PARENT);
            rb.push(f64::INFINITY);
        }
        let goal_roots = goals.len() as u32;
        let mut a_is_start = true;
        let mut sampler = Sampler::new(self.seed);
        let mut q_rand = vec![0.0; dim];
        let mut q_new = vec![0.0; dim];
        let range2 = self.range * self.range;
        let mut iteration = 0u64;
        loop {
            if clock.expired(iteration) {
                return finish(mv, clock, checks0, Vec::new(), None, iteration);
            }
            iteration += 1;
            let lone = self.dynamic_domain && a.len() == 1 && ra[0].is_finite();
            let kept = self.balance && b.len() > 1;
            let direct = if lone && kept {
                sampler.sample_in_ball(&space, &mut q_rand, a.state(0), ra[0])
            } else {
                None
            };
            let (near, d2) = if let Some(d2) = direct {
                // A lone node with a domain, extended again after every dropped sample (the
                // other tree is larger): the first sample its domain keeps, drawn directly.
                (0, d2)
            } else if lone {
                // A lone node with a domain: drop the sample as soon as its first joints put it
                // outside (most samples, while a tree is stuck at its root).
                match sampler.sample_near(&space, &mut q_rand, a.state(0), ra[0]) {
                    Some(d2) => (0, d2),
                    None => {
                        self.next_tree(a, b, ra, rb, &mut a_is_start);
                        continue;
                    }
                }
            } else {
                sampler.sample(&space, &mut q_rand);
                let Some(nearest) = a.nearest(&space, &q_rand) else {
                    continue;
                };
                nearest
            };
            // Extend tree `a` one step towards the sample.
            let domain2 = ra[near as usize];
            if self.dynamic_domain && d2 > domain2 {
                // Outside the nearest node's domain: drop the sample, check nothing.
                self.next_tree(a, b, ra, rb, &mut a_is_start);
                continue;
            }
            if d2 > range2 {
                let t = self.range / d2.sqrt();
                space.interpolate(a.state(near), &q_rand, t, &mut q_new);
            } else {
                q_new.copy_from_slice(&q_rand);
            }
            if mv.check_motion(a.state(near), &q_new) {
                let added = a.push(&q_new, near);
                ra.push(f64::INFINITY);
                if self.dynamic_domain && domain2.is_finite() {
                    ra[near as usize] = domain2 * (1.0 + DOMAIN_RATE).powi(2);
                }
                // Greedy connect of tree `b` to the new node.
                let joint = connect(mv, &space, b, &q_new, &mut q_rand, range2, self.range);
                rb.resize(b.len(), f64::INFINITY);
                if let Some(joint) = joint {
                    let (start_tree, start_node, goal_tree, goal_node) = if a_is_start {
                        (&*a, added, &*b, joint)
                    } else {
                        (&*b, joint, &*a, added)
                    };
                    let mut path = Vec::new();
                    start_tree.path_from_root(start_node, &mut path);
                    let mut tail = Vec::new();
                    goal_tree.path_from_root(goal_node, &mut tail);
                    let mut root = goal_node;
                    while goal_tree.parent(root) != NO_PARENT {
                        root = goal_tree.parent(root);
                    }
                    debug_assert!(root < goal_roots);
                    path.extend(tail.into_iter().rev());
                    let g = goals[root as usize];
                    return finish(mv, clock, checks0, path, Some(g), iteration);
                }
            } else if self.dynamic_domain {
                let r = &mut ra[near as usize];
                *r = if r.is_finite() {
                    (*r * (1.0 - DOMAIN_RATE).powi(2)).max(DOMAIN_MIN_RADIUS * DOMAIN_MIN_RADIUS)
                } else {
                    DOMAIN_RADIUS * DOMAIN_RADIUS
                };
            }
            self.next_tree(a, b, ra, rb, &mut a_is_start);
        }
    }

    /// Picks the tree to extend next: the other one, or with balancing the strictly smaller
    /// one (the other on a tie). On the MotionBenchMaker UR5 problems (24 seeds) this needs
    /// up to 9 % fewer collision checks than extending the smaller tree only while it is
    /// under half the other's size (cage 3.5 %, box 9 %, the others 0.5–4.5 %), and cage about
    /// 5 % less time: there the goal tree, inside the cage, fails nearly every extension, and
    /// every extension of the start tree meanwhile only grows the tree the goal tree must
    /// reach.
    fn next_tree(
        &self,
        a: &mut Tree,
        b: &mut Tree,
        ra: &mut Vec<f64>,
        rb: &mut Vec<f64>,
        a_is_start: &mut bool,
    ) {
        if !self.balance || b.len() <= a.len() {
            std::mem::swap(a, b);
            std::mem::swap(ra, rb);
            *a_is_start = !*a_is_start;
        }
    }
}

/// Greedy connect (Kuffner & LaValle's CONNECT): extends `tree` from its node nearest to
/// `target` in steps of at most `range` (`q` is scratch space) until it reaches `target` (returns the tree node joined
/// to it by a valid edge) or is trapped (`None`).
fn connect(
    mv: &mut impl MotionValidator,
    space: &crate::state_space::JointSpace,
    tree: &mut Tree,
    target: &[f64],
    q: &mut [f64],
    range2: f64,
    range: f64,
) -> Option<u32> {
    let (mut node, mut d2) = tree.nearest(space, target)?;
    loop {
        if d2 <= range2 {
            return mv.check_motion(tree.state(node), target).then_some(node);
        }
        space.interpolate(tree.state(node), target, range / d2.sqrt(), q);
        if !mv.check_motion(tree.state(node), q) {
            return None;
        }
        node = tree.push(q, node);
        d2 = space.distance_squared(tree.state(node), target);
    }
}

fn finish(
    mv: &impl MotionValidator,
    clock: &Clock,
    checks0: u64,
    path: Vec<Vec<f64>>,
    goal_index: Option<usize>,
    iterations: u64,
) -> Solution {
    let planning_time = clock.elapsed();
    let (status, cost_history) = if path.is_empty() {
        (Status::Timeout, Vec::new())
    } else {
        let cost = path_length(mv.space(), &path);
        (
            Status::Exact,
            vec![CostSample {
                time: planning_time,
                iteration: iterations,
                cost,
            }],
        )
    };
    Solution {
        status,
        path,
        goal_index,
        iterations,
        collision_checks: mv.collision_checks() - checks0,
        planning_time,
        cost_history,
    }
}
