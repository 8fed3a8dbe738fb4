//! One entry for every IK family: [`IkSolver::solve`] answers a target pose with an
//! [`IkStatus`] (solved, unreachable, outside the limits, not converged) instead of an error, so
//! that callers (the command line, pose goals of the planner, bindings) need not match the
//! solver variants. Errors are left for bad input and a model the solver was not built for.

use crate::ik::{
    same_modulo_tau, weighted_distance, IkError, IkSolver, NumericReport, NumericStatus, Solutions,
};
use crate::model::Model;
use crate::spatial::Se3;

/// What [`IkSolver::solve`] is asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IkQuery<'a> {
    /// Seed configuration [rad or m]: solutions nearest it first; the value of a joint left free
    /// by a singularity; the start of the numeric solver.
    pub seed: Option<&'a [f64]>,
    /// Analytic solvers: every 2π-equivalent of every solution inside the joint limits, not only
    /// the one nearest the seed (or zero). Numeric solver: no effect.
    pub all_equivalents: bool,
    /// Numeric solver: solves started from this many configurations (the seed, then points of
    /// a fixed low-discrepancy sequence inside the limits); the distinct converged solutions are
    /// returned. 0 counts as 1. Analytic solvers: no effect.
    pub numeric_starts: usize,
}

/// The answer to a target pose.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum IkStatus {
    /// Configurations placing the frame at the target, inside the joint limits [rad or m],
    /// nearest the seed first when one was given; `singular[i]` flags a solution at a
    /// singularity.
    Solved {
        /// The solutions.
        solutions: Vec<Vec<f64>>,
        /// Whether each solution is singular.
        singular: Vec<bool>,
        /// Numeric solver: the report of the solve that found the first solution.
        numeric: Option<NumericReport>,
    },
    /// No configuration reaches the pose (analytic solvers). `least_squares` comes closest; it
    /// is not a solution. `residual` is that of the first failing subproblem [m or rad].
    Unreachable {
        /// The least-squares configuration \[rad\], when the solver has one.
        least_squares: Option<Vec<f64>>,
        /// Residual of the failing subproblem [m or rad].
        residual: f64,
    },
    /// The pose is reachable, but all `count` exact solutions lie outside the joint limits.
    OutsideLimits {
        /// Exact solutions found before the limits were applied.
        count: usize,
    },
    /// The numeric solver did not converge from any start; `least_squares` is its best
    /// configuration (inside the limits) and `report` how its last solve ended.
    NotConverged {
        /// Best configuration [rad or m]; not a solution.
        least_squares: Vec<f64>,
        /// The numeric solver's report of its best attempt.
        report: NumericReport,
    },
}

impl IkStatus {
    /// The solutions (empty unless [`IkStatus::Solved`]).
    pub fn solutions(&self) -> &[Vec<f64>] {
        match self {
            Self::Solved { solutions, .. } => solutions,
            _ => &[],
        }
    }

    /// `"ok"`, `"unreachable"`, `"outside_limits"` or `"not_converged"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Solved { .. } => "ok",
            Self::Unreachable { .. } => "unreachable",
            Self::OutsideLimits { .. } => "outside_limits",
            Self::NotConverged { .. } => "not_converged",
        }
    }
}

/// Joint distance \[rad\] under which two numeric solutions count as one (modulo 2π).
const SAME_SOLUTION: f64 = 1e-4;

impl IkSolver {
    /// Every configuration placing the solver's frame at `target` (in the base frame), as an
    /// [`IkStatus`]. Allocates the returned vectors; the hot-path, allocation-free calls are the
    /// solvers' own `solve` methods.
    ///
    /// Errors: [`IkError::ModelMismatch`] and [`IkError::Input`] (non-finite target, a seed of
    /// the wrong length).
    pub fn solve(
        &mut self,
        model: &Model,
        target: &Se3,
        query: &IkQuery<'_>,
    ) -> Result<IkStatus, IkError> {
        if let Some(seed) = query.seed {
            crate::error::check_vector("seed", seed, model.nv())?;
        }
        match self {
            IkSolver::Ur(_) | IkSolver::SphericalWrist(_) => {
                self.solve_analytic(model, target, query)
            }
            IkSolver::Numeric(ik) => {
                let n = model.nv();
                let starts = query.numeric_starts.max(1);
                let mut solutions: Vec<Vec<f64>> = Vec::new();
                let mut best: Option<(Vec<f64>, NumericReport)> = None;
                let mut first: Option<NumericReport> = None;
                let mut q = vec![0.0; n];
                let mut start = vec![0.0; n];
                for k in 0..starts {
                    let seed = if k == 0 {
                        query.seed
                    } else {
                        halton_in_limits(model, k, &mut start);
                        Some(start.as_slice())
                    };
                    let report = ik.solve(model, target, seed, &mut q)?;
                    if report.status == NumericStatus::Converged {
                        first.get_or_insert(report);
                        if !solutions
                            .iter()
                            .any(|s| same_modulo_tau(s, &q, SAME_SOLUTION))
                        {
                            solutions.push(q.clone());
                        }
                    } else if best.as_ref().is_none_or(|(_, b)| {
                        b.position_error + b.rotation_error
                            > report.position_error + report.rotation_error
                    }) {
                        best = Some((q.clone(), report));
                    }
                }
                if solutions.is_empty() {
                    let (least_squares, report) = best.expect("at least one start ran");
                    return Ok(IkStatus::NotConverged {
                        least_squares,
                        report,
                    });
                }
                if let Some(seed) = query.seed {
                    solutions.sort_by(|a, b| {
                        weighted_distance(a, seed, None)
                            .total_cmp(&weighted_distance(b, seed, None))
                    });
                }
                let singular = vec![false; solutions.len()];
                Ok(IkStatus::Solved {
                    solutions,
                    singular,
                    numeric: first,
                })
            }
        }
    }

    fn solve_analytic(
        &self,
        model: &Model,
        target: &Se3,
        query: &IkQuery<'_>,
    ) -> Result<IkStatus, IkError> {
        let seed6: Option<[f64; 6]> = query.seed.map(|s| std::array::from_fn(|i| s[i]));
        let mut out = Solutions::new();
        let (result, bounds) = match self {
            IkSolver::Ur(s) => (
                s.solve(model, target, seed6.as_ref(), &mut out),
                *s.bounds(),
            ),
            IkSolver::SphericalWrist(s) => (
                s.solve(model, target, seed6.as_ref(), &mut out),
                *s.bounds(),
            ),
            IkSolver::Numeric(_) => unreachable!("solve_analytic is called for analytic solvers"),
        };
        match result {
            Ok(()) => {}
            Err(IkError::Unreachable { nearest, residual }) => {
                return Ok(IkStatus::Unreachable {
                    least_squares: nearest.map(|q| q.to_vec()),
                    residual,
                })
            }
            Err(IkError::OutsideLimits { count }) => return Ok(IkStatus::OutsideLimits { count }),
            Err(e) => return Err(e),
        }
        if let Some(s) = &seed6 {
            out.sort_nearest(s, &bounds, None);
        }
        let mut rows: Vec<([f64; 6], bool)> = Vec::new();
        for (q, flags) in out.iter() {
            if query.all_equivalents {
                rows.extend(bounds.equivalents(q).map(|e| (e, flags.any())));
            } else {
                rows.push((*q, flags.any()));
            }
        }
        if let (true, Some(s)) = (query.all_equivalents, &seed6) {
            rows.sort_by(|a, b| {
                weighted_distance(&a.0, s, None).total_cmp(&weighted_distance(&b.0, s, None))
            });
        }
        Ok(IkStatus::Solved {
            solutions: rows.iter().map(|r| r.0.to_vec()).collect(),
            singular: rows.iter().map(|r| r.1).collect(),
            numeric: None,
        })
    }
}

/// Point `k` (from 1) of the Halton sequence over the joint limits (bases 2, 3, 5, …; joints
/// without finite limits span `[−π, π]`), written into `out`.
fn halton_in_limits(model: &Model, k: usize, out: &mut [f64]) {
    const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    for (i, (o, j)) in out.iter_mut().zip(&model.joints).enumerate() {
        let base = PRIMES[i % PRIMES.len()];
        let (mut f, mut r, mut x) = (1.0, 0.0, k);
        while x > 0 {
            f /= base as f64;
            r += f * (x % base) as f64;
            x /= base;
        }
        let (lo, hi) = if j.limits.lower.is_finite() && j.limits.upper.is_finite() {
            (j.limits.lower, j.limits.upper)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        *o = lo + r * (hi - lo);
    }
}
