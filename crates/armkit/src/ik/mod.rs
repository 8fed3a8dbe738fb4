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
//! [`detect`] decides the family from the model's actual joint axes at `q = 0`, so the same
//! solver serves DH, modified-DH and URDF models; [`IkSolver::new`] picks it. The analytic
//! solvers work on an IK-Geo kinematic description (unit axes `h` and offsets `p` between
//! points on consecutive axes, all in the base frame at `q = 0`; Elias and Wen, "IK-Geo:
//! Unified robot inverse kinematics using subproblem decomposition", arXiv:2211.05737, 2022)
//! and write their results into a fixed-capacity [`Solutions`] set: no allocation after the
//! solver is built.

pub mod detect;
pub mod limits;
pub mod numeric;
mod poe;
pub mod spherical_wrist;
mod subproblem;
pub mod ur;

pub use detect::{detect, Family};
pub use limits::{count_distinct, weighted_distance, JointBounds};
pub use numeric::{NumericIk, NumericOptions, NumericReport, NumericStatus};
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

/// A fixed-capacity set of up to [`MAX_SOLUTIONS`] joint configurations [rad] of a 6-joint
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

    /// The configurations [rad].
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
        /// Least-squares configuration [rad]; not a solution.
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

/// Checks that a target pose is finite.
/// Refuses a request made with another model than the one a solver was built for (compared by
/// the geometry fingerprint of `frame`'s chain), or with a non-finite target.
pub(crate) fn check_request(
    model: &Model,
    frame: usize,
    expected_fingerprint: u64,
    expected_model: &str,
    target: &Se3,
) -> Result<(), IkError> {
    if detect::fingerprint(model, frame) != expected_fingerprint {
        return Err(IkError::ModelMismatch {
            expected: expected_model.to_string(),
            actual: model.name.clone(),
        });
    }
    check_target(target)
}

pub(crate) fn check_target(target: &Se3) -> Result<(), IkError> {
    if target
        .rotation
        .iter()
        .chain(target.translation.iter())
        .any(|v| !v.is_finite())
    {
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

/// Gathers the candidates of an analytic solver: wraps them into the limits, polishes them on
/// the exact chain when the model is only nearly ideal, and keeps the best least-squares
/// candidate for the `Unreachable` error.
pub(crate) struct Collector<'a> {
    pub out: &'a mut Solutions,
    pub bounds: &'a JointBounds,
    pub apply_limits: bool,
    /// The exact chain, for Newton polishing.
    pub chain: &'a poe::Chain6,
    /// Polish every solution (the model is only nearly ideal); otherwise only those in a
    /// singular band, where the closed form loses digits.
    pub polish_all: bool,
    pub target: &'a Se3,
    pub exact: usize,
    pub least_squares: Option<([f64; 6], f64)>,
}

impl Collector<'_> {
    /// An exact solution.
    pub fn exact(&mut self, mut q: [f64; 6], singular: Singularity) {
        for v in q.iter_mut() {
            *v = subproblem::wrap_pi(*v);
        }
        if self.polish_all || singular.any() {
            self.chain.refine(self.target, &mut q, 4);
        }
        self.exact += 1;
        let q = if self.apply_limits {
            match self.bounds.wrap(&q) {
                Some(q) => q,
                None => return,
            }
        } else {
            q
        };
        self.out.push(q, singular);
    }

    /// A least-squares candidate with the residual of its failing subproblem.
    pub fn least_squares(&mut self, mut q: [f64; 6], residual: f64) {
        for v in q.iter_mut() {
            *v = subproblem::wrap_pi(*v);
        }
        match self.least_squares {
            Some((_, r)) if r <= residual => {}
            _ => self.least_squares = Some((q, residual)),
        }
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

/// The roots of a subproblem-4 outcome, whether they are exact, their residual, and whether
/// they count as singular (merged or closer than `2·tol` [rad]).
pub(crate) fn roots(s: subproblem::Sp4, free: f64, tol: f64) -> ([f64; 2], usize, f64, bool) {
    use subproblem::Sp4;
    match s {
        Sp4::Two(a, b) => {
            let near = subproblem::wrap_pi(a - b).abs() < 2.0 * tol;
            ([a, b], 2, 0.0, near)
        }
        Sp4::Tangent(a) => ([a, a], 1, 0.0, true),
        Sp4::Free => ([free, free], 1, 0.0, true),
        Sp4::LeastSquares(a, r) => ([a, a], 1, r, false),
    }
}
