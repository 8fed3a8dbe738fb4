//! Inverse kinematics: analytic solvers for the two common 6R families and a numeric solver for
//! any chain.
//!
//! - [`UrSolver`] ([`ur`]): three consecutive parallel axes (joints 2–4) and intersecting
//!   axes 5 and 6, the Universal Robots geometry. Up to 8 solutions.
//! - [`SphericalWristSolver`] ([`spherical_wrist`]): joints 2 and 3 parallel and the last three
//!   axes through one point (RM65, Puma 560, most industrial 6R arms, with or without a
//!   shoulder offset). Up to 8 solutions.
//! - [`NumericIk`] ([`numeric`]): damped least squares / Levenberg–Marquardt with joint limits,
//!   random restarts within a time budget and a null-space term for redundant arms.
//!
//! [`IkSolver::solve`] answers any family with an [`IkStatus`].
//!
//! [`detect`] decides the family from the model's actual joint axes at `q = 0`, so the same
//! solver serves DH, modified-DH and URDF models; [`IkSolver::new`] picks it. The analytic
//! solvers work on an IK-Geo kinematic description (unit axes `h` and offsets `p` between
//! points on consecutive axes, all in the base frame at `q = 0`; Elias and Wen, "IK-Geo:
//! Unified robot inverse kinematics using subproblem decomposition", arXiv:2211.05737, 2022)
//! and write their results into a fixed-capacity [`Solutions`] set: no allocation after the
//! solver is built.

pub mod detect;
mod frames;
pub mod limits;
pub mod numeric;
mod poe;
mod solve;
pub mod spherical_wrist;
mod subproblem;
pub mod ur;

pub use detect::{detect, Family};
pub use limits::{count_distinct, same_modulo_tau, weighted_distance, JointBounds};
pub use numeric::{NumericIk, NumericOptions, NumericReport, NumericStatus};
pub use solve::{IkQuery, IkStatus};
pub use spherical_wrist::SphericalWristSolver;
pub use ur::UrSolver;

use crate::spatial::Se3;
use crate::Model;

/// Largest number of solutions of a 6R arm in general position for the analytic families.
pub const MAX_SOLUTIONS: usize = 8;

/// Which singular configurations a solution lies at (or within the singular tolerance of).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Singularity {
    /// Wrist singularity: the axes of joints 4 and 6 (spherical wrist) or of joints 6 and
    /// 2–4 (UR) are aligned, so only a combination of two joints is determined; the solver
    /// keeps the seed's value (or 0) for joint 4 (spherical) or joint 6 (UR).
    pub wrist: bool,
    /// Shoulder singularity: the wrist centre lies on the axis of joint 1, which is then free
    /// (set to the seed's value or 0).
    pub shoulder: bool,
    /// Elbow singularity: the arm is fully stretched or folded; the two elbow solutions merge.
    pub elbow: bool,
}

impl Singularity {
    /// Whether any singularity is flagged.
    pub fn any(&self) -> bool {
        self.wrist || self.shoulder || self.elbow
    }
}

/// A fixed-capacity set of up to [`MAX_SOLUTIONS`] joint configurations \[rad\] of a 6-joint
/// chain, each with its singularity flags. Lives on the stack; reuse one across calls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solutions {
    q: [[f64; 6]; MAX_SOLUTIONS],
    singular: [Singularity; MAX_SOLUTIONS],
    len: usize,
}

impl Default for Solutions {
    fn default() -> Self {
        Self::new()
    }
}

impl Solutions {
    /// An empty set.
    pub const fn new() -> Self {
        Self {
            q: [[0.0; 6]; MAX_SOLUTIONS],
            singular: [Singularity {
                wrist: false,
                shoulder: false,
                elbow: false,
            }; MAX_SOLUTIONS],
            len: 0,
        }
    }

    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The configurations \[rad\].
    pub fn as_slice(&self) -> &[[f64; 6]] {
        &self.q[..self.len]
    }

    /// The singularity flags, one per configuration.
    pub fn singularities(&self) -> &[Singularity] {
        &self.singular[..self.len]
    }

    /// Solution `i` and its flags.
    pub fn get(&self, i: usize) -> Option<(&[f64; 6], Singularity)> {
        (i < self.len).then(|| (&self.q[i], self.singular[i]))
    }

    /// Iterates over `(configuration, flags)`.
    pub fn iter(&self) -> impl Iterator<Item = (&[f64; 6], Singularity)> + '_ {
        self.as_slice()
            .iter()
            .zip(self.singularities().iter().copied())
    }

    /// Removes every solution.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Adds a solution; returns `false` (and drops it) when the set is full.
    pub fn push(&mut self, q: [f64; 6], singular: Singularity) -> bool {
        if self.len == MAX_SOLUTIONS {
            return false;
        }
        self.q[self.len] = q;
        self.singular[self.len] = singular;
        self.len += 1;
        true
    }

    /// Moves every solution to its 2π-equivalent inside `bounds` closest to `seed`, and sorts
    /// the set by the weighted joint distance to `seed` (nearest first; weights default to 1).
    pub fn sort_nearest(&mut self, seed: &[f64; 6], bounds: &JointBounds, weights: Option<&[f64]>) {
        for i in 0..self.len {
            if let Some(q) = bounds.wrap_near(&self.q[i], seed) {
                self.q[i] = q;
            }
        }
        // Insertion sort: at most 8 entries, no allocation.
        for i in 1..self.len {
            let mut j = i;
            while j > 0
                && weighted_distance(&self.q[j], seed, weights)
                    < weighted_distance(&self.q[j - 1], seed, weights)
            {
                self.q.swap(j, j - 1);
                self.singular.swap(j, j - 1);
                j -= 1;
            }
        }
    }

    /// Index of the solution nearest to `seed` by the weighted joint distance (after
    /// [`Solutions::sort_nearest`] it is 0).
    pub fn nearest(&self, seed: &[f64; 6], weights: Option<&[f64]>) -> Option<usize> {
        (0..self.len).min_by(|&a, &b| {
            weighted_distance(&self.q[a], seed, weights)
                .total_cmp(&weighted_distance(&self.q[b], seed, weights))
        })
    }
}

/// Errors of inverse kinematics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// No configuration reaches the pose. `nearest` is the least-squares configuration that
    /// comes closest (it is **not** a solution: its pose differs from the target), and
    /// `residual` the residual of the first subproblem that failed [m or rad].
    #[error("pose is unreachable (residual {residual:.3e})")]
    Unreachable {
        /// Least-squares configuration \[rad\]; not a solution.
        nearest: Option<[f64; 6]>,
        /// Residual of the failing subproblem [m or rad].
        residual: f64,
    },
    /// The pose is reachable, but every solution lies outside the joint limits.
    #[error("all {count} solutions lie outside the joint limits")]
    OutsideLimits {
        /// Number of exact solutions found before applying the limits.
        count: usize,
    },
    /// The solver was built for another model (or another frame).
    #[error("solver was built for model '{expected}', not for '{actual}' (or for another frame or geometry)")]
    ModelMismatch {
        /// Name of the model the solver was built for.
        expected: String,
        /// Name of the model given.
        actual: String,
    },
    /// The model does not have the geometry this analytic solver needs.
    #[error("{solver} solver does not apply to this model: {reason}")]
    NotApplicable {
        /// The solver.
        solver: &'static str,
        /// Which geometric condition fails.
        reason: String,
    },
    /// A bad input (wrong length, non-finite value, unknown frame).
    #[error(transparent)]
    Input(#[from] crate::Error),
}

/// Refuses a request made with another model than the one a solver was built for (compared by
/// the geometry of `frame`'s chain), or with a non-finite target.
pub(crate) fn check_request(
    model: &Model,
    frame: usize,
    key: &detect::ChainKey,
    expected_model: &str,
    target: &Se3,
) -> Result<(), IkError> {
    if !key.matches(model, frame) {
        return Err(IkError::ModelMismatch {
            expected: expected_model.to_string(),
            actual: model.name.clone(),
        });
    }
    check_target(target)
}

/// Checks that a target pose is finite: `v·0` is 0 for a finite `v` and NaN otherwise, so the
/// sum over the twelve entries is 0 exactly when all are finite (no branch per entry).
pub(crate) fn check_target(target: &Se3) -> Result<(), IkError> {
    let zeros = target.rotation.map(|v| v * 0.0).sum() + target.translation.map(|v| v * 0.0).sum();
    if zeros != 0.0 {
        return Err(IkError::Input(crate::Error::NotFinite {
            what: "target pose",
        }));
    }
    Ok(())
}

/// A solver for one model and frame, of the family [`detect`] chose.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum IkSolver {
    /// Three parallel axes.
    Ur(UrSolver),
    /// Spherical wrist.
    SphericalWrist(SphericalWristSolver),
    /// Numeric (any chain).
    Numeric(Box<NumericIk>),
}

impl IkSolver {
    /// Detects the family of the chain from the base to `frame` (with the default tolerance
    /// [`detect::DEFAULT_TOLERANCE`]) and builds the matching solver.
    pub fn new(model: &Model, frame: usize) -> Result<Self, IkError> {
        Ok(match detect(model, frame, detect::DEFAULT_TOLERANCE)? {
            Family::Ur => IkSolver::Ur(UrSolver::new(model, frame)?),
            Family::SphericalWrist => {
                IkSolver::SphericalWrist(SphericalWristSolver::new(model, frame)?)
            }
            Family::Numeric => IkSolver::Numeric(Box::new(NumericIk::new(
                model,
                frame,
                NumericOptions::default(),
            )?)),
        })
    }

    /// The family's name: `"ur"`, `"spherical_wrist"` or `"numeric"`.
    pub fn name(&self) -> &'static str {
        self.family().name()
    }

    /// The family.
    pub fn family(&self) -> Family {
        match self {
            IkSolver::Ur(_) => Family::Ur,
            IkSolver::SphericalWrist(_) => Family::SphericalWrist,
            IkSolver::Numeric(_) => Family::Numeric,
        }
    }
}

/// Slots of one solve's [`Angles`].
pub(crate) const MAX_ANGLES: usize = 32;

/// The joint angles of one analytic solve, kept as `atan2` arguments (proportional to
/// `(sin θ, cos θ)`) in slots that the solver assigns to the branches, and evaluated together
/// in one vectorised [`atan2_slice`](crate::spatial::trig::atan2_slice) at the end. An angle
/// shared by several solutions is evaluated once.
pub(crate) struct Angles {
    y: [f64; MAX_ANGLES],
    x: [f64; MAX_ANGLES],
}

impl Angles {
    /// Every slot at angle 0.
    #[inline]
    pub fn new() -> Self {
        Self {
            y: [0.0; MAX_ANGLES],
            x: [0.0; MAX_ANGLES],
        }
    }

    /// Sets slot `i` to the angle `atan2(y, x)`.
    #[inline]
    pub fn set(&mut self, i: usize, y: f64, x: f64) {
        self.y[i] = y;
        self.x[i] = x;
    }

    /// Sets slot `i` to the angle of a pair.
    #[inline]
    pub fn set_sc(&mut self, i: usize, a: subproblem::SinCos) {
        self.set(i, a.s, a.c);
    }

    /// The values [rad] of the first `slots` angles (the others are not meaningful).
    #[inline]
    pub fn evaluate(&mut self, slots: usize) -> &[f64; MAX_ANGLES] {
        crate::spatial::trig::atan2_slice(&mut self.y[..slots], &self.x[..slots]);
        &self.y
    }
}

/// Gathers the candidates of an analytic solver: wraps them into the limits, polishes them on
/// the exact chain when the model is only nearly ideal, and keeps the best least-squares
/// candidate for the `Unreachable` error.
pub(crate) struct Collector<'a> {
    out: &'a mut Solutions,
    bounds: &'a JointBounds,
    /// Wrap into the limits (off when not asked for, or when the limits contain `[−π, π]`,
    /// where the wrapped angles are already the equivalents closest to zero).
    wrap: bool,
    /// The exact chain, for Newton polishing.
    chain: &'a poe::Chain6,
    /// Polish every solution (the model is only nearly ideal); otherwise only those in a
    /// singular band, where the closed form loses digits.
    polish_all: bool,
    target: &'a Se3,
    exact: usize,
    least_squares: Option<([f64; 6], f64)>,
}

impl<'a> Collector<'a> {
    /// An empty collection writing into `out` (cleared).
    pub fn new(
        out: &'a mut Solutions,
        bounds: &'a JointBounds,
        apply_limits: bool,
        chain: &'a poe::Chain6,
        polish_all: bool,
        target: &'a Se3,
    ) -> Self {
        out.clear();
        Self {
            out,
            bounds,
            wrap: apply_limits && !bounds.contains_principal(),
            chain,
            polish_all,
            target,
            exact: 0,
            least_squares: None,
        }
    }

    /// A candidate: joint values [rad] in `(−3π, 3π)` (wrapped here into `(−π, π]`), its
    /// flags, and the residual of its failing subproblem (0 for an exact solution).
    #[inline(always)]
    pub fn emit(&mut self, q: [f64; 6], singular: Singularity, residual: f64) {
        // Built in place in the next free entry of `out` (the solvers emit at most
        // MAX_SOLUTIONS candidates), element by element: no copy of the configuration.
        let n = self.out.len;
        let q = {
            let slot = &mut self.out.q[n];
            *slot = q.map(subproblem::wrap_turn);
            slot
        };
        if residual > 0.0 {
            match self.least_squares {
                Some((_, r)) if r <= residual => {}
                _ => self.least_squares = Some((*q, residual)),
            }
            return;
        }
        if self.polish_all || singular.any() {
            self.chain.refine(self.target, q, 4);
        }
        self.exact += 1;
        if self.wrap {
            let b = self.bounds;
            let inside = (0..6).all(|i| {
                match limits::closest_equivalent(q[i], 0.0, b.lower[i], b.upper[i]) {
                    Some(v) => {
                        q[i] = v;
                        true
                    }
                    None => false,
                }
            });
            if !inside {
                return;
            }
        }
        self.out.singular[n] = singular;
        self.out.len = n + 1;
    }

    /// The typed result.
    pub fn finish(self) -> Result<(), IkError> {
        if !self.out.is_empty() {
            Ok(())
        } else if self.exact > 0 {
            Err(IkError::OutsideLimits { count: self.exact })
        } else {
            let (nearest, residual) = match self.least_squares {
                Some((q, r)) => (Some(q), r),
                None => (None, f64::INFINITY),
            };
            Err(IkError::Unreachable { nearest, residual })
        }
    }
}

/// The branches of a subproblem-4 (or 3) outcome (the default has none).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Branches {
    /// The roots `φ + δ`, `φ − δ` as pairs; the first `n` count.
    pub roots: [subproblem::SinCos; 2],
    pub n: usize,
    /// `δ`, for the angle table: root `i` is `φ + (1 − 2i)·δ`. When every angle solves the
    /// equation, `φ + δ` is the seed's angle.
    pub delta: subproblem::SinCos,
    /// Residual of the equation (0 when exact).
    pub residual: f64,
    /// Whether the roots count as singular: merged, or closer than `2·tol` [rad].
    pub singular: bool,
}

/// The branches of `roots`, with the seed's angle `free` [rad] when every angle solves it.
#[inline(always)]
pub(crate) fn branches(roots: subproblem::Roots, free: f64, tol: f64) -> Branches {
    use subproblem::{RootKind, SinCos};
    let subproblem::Roots { phi, delta, kind } = roots;
    let (delta, n, residual, singular) = match kind {
        RootKind::Two => {
            // The roots differ by 2δ: sin 2δ = 2·sin δ·cos δ, cos 2δ = cos²δ − sin²δ.
            let near = delta.c * delta.c > delta.s * delta.s && (delta.s * delta.c).abs() < tol;
            (delta, 2, 0.0, near)
        }
        RootKind::Tangent => (delta, 1, 0.0, true),
        RootKind::Free => (SinCos::of(free).sub(phi), 1, 0.0, true),
        RootKind::LeastSquares(r) => (delta, 1, r, false),
    };
    Branches {
        roots: [phi.add(delta), phi.sub(delta)],
        n,
        delta,
        residual,
        singular,
    }
}

/// The angle [rad] of root `i` of a [`Branches`]: `φ + δ` for root 0, `φ − δ` for root 1 (by
/// the sign bit, without a branch, which would be mispredicted half the time).
#[inline]
pub(crate) fn root_angle(phi: f64, delta: f64, i: usize) -> f64 {
    phi + f64::from_bits(delta.to_bits() ^ (((i & 1) as u64) << 63))
}
