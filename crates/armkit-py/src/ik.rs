//! `armkit.ik`: every configuration placing a frame at a pose, through
//! `armkit::ik::IkSolver::solve` (the solver of each frame is built once per model).

use armkit::ik::{IkQuery, IkSolver, IkStatus};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::array::{output, se3_from_rows, Input};
use crate::batch::{check_threads, map_items};
use crate::errors::{Failure, Fallible};
use crate::model::PyModel;

/// One answer: solutions (row-major, `nq` per row) and the status name.
struct Answer {
    solutions: Vec<f64>,
    count: usize,
    status: &'static str,
}

fn solve_one(
    model: &armkit::Model,
    solver: &mut IkSolver,
    pose: &[f64],
    seed: Option<&[f64]>,
    all: bool,
    equivalents: bool,
    numeric_starts: usize,
) -> Fallible<Answer> {
    let target = se3_from_rows(pose)?;
    let query = IkQuery {
        seed,
        all_equivalents: equivalents,
        numeric_starts,
    };
    let status = solver.solve(model, &target, &query)?;
    let name = status.name();
    let solutions = match &status {
        IkStatus::Solved { solutions, .. } if all || equivalents => solutions.clone(),
        IkStatus::Solved { solutions, .. } => solutions.iter().take(1).cloned().collect(),
        _ => Vec::new(),
    };
    Ok(Answer {
        count: solutions.len(),
        solutions: solutions.concat(),
        status: name,
    })
}

fn to_python<'py>(py: Python<'py>, a: &Answer, nq: usize) -> PyResult<Bound<'py, PyAny>> {
    let solutions = output(py, &[a.count, nq], &a.solutions);
    Ok((solutions, a.status).into_pyobject(py)?.into_any())
}

/// Inverse kinematics of `frame` (default the tip) for `pose` = `base_t_frame` (4×4, [m]):
/// `(solutions, status)` with solutions of shape (k, nq) inside the joint limits, nearest
/// `seed` first, and status "ok", "unreachable", "outside_limits" or "not_converged" (k = 0
/// unless "ok"). `all`: every solution branch (up to 8 for analytic solvers); otherwise only
/// the nearest. `equivalents`: also every 2π-equivalent inside the limits (analytic
/// solvers; implies `all`). `numeric_starts`: starts of the numeric solver
/// (7-DOF arms). A batch of poses (N, 4, 4) gives a list of N such tuples; `seed` is then
/// (nq,) for all or (N, nq).
#[pyfunction]
#[pyo3(signature = (model, pose, all=true, seed=None, frame=None, equivalents=false, numeric_starts=1, threads=1))]
#[allow(clippy::too_many_arguments)]
pub fn ik<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    pose: &Bound<'py, PyAny>,
    all: bool,
    seed: Option<&Bound<'py, PyAny>>,
    frame: Option<&Bound<'py, PyAny>>,
    equivalents: bool,
    numeric_starts: usize,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let pm = model.get();
    check_threads(threads)?;
    let m = &pm.model;
    let nq = m.nv();
    let f = pm.frame_index(frame)?;
    let pose = Input::new(pose, "pose")?;
    let seed = seed.map(|s| Input::new(s, "seed")).transpose()?;
    let batch = pose.batch("pose", &[4, 4])?;
    let seed_batch = match &seed {
        Some(s) => s.batch("seed", &[nq])?,
        None => None,
    };
    let mut solver = pm.ik_solver(f)?;
    match batch {
        None => {
            if seed_batch.is_some() {
                return Err(Failure::input("one pose takes one seed of shape (nq,)").into());
            }
            let a = solve_one(
                m,
                &mut solver,
                pose.data(),
                seed.as_ref().map(|s| s.data()),
                all,
                equivalents,
                numeric_starts,
            )?;
            to_python(py, &a, nq)
        }
        Some(n) => {
            if let Some(k) = seed_batch {
                if k != n {
                    return Err(Failure::input(format!(
                        "{n} poses but {k} seeds (give one seed (nq,) or one per pose)"
                    ))
                    .into());
                }
            }
            let poses = pose.data();
            let seeds = seed.as_ref().map(|s| s.data());
            let answers = py.detach(|| {
                map_items(
                    n,
                    threads,
                    || solver.clone(),
                    |i, s| {
                        let seed = seeds.map(|v| match seed_batch {
                            Some(_) => &v[i * nq..(i + 1) * nq],
                            None => v,
                        });
                        let pose = &poses[i * 16..(i + 1) * 16];
                        solve_one(m, s, pose, seed, all, equivalents, numeric_starts)
                            .map_err(|e| e.in_row(i))
                    },
                )
            });
            let list = PyList::empty(py);
            for a in answers {
                list.append(to_python(py, &a?, nq)?)?;
            }
            Ok(list.into_any())
        }
    }
}
