//! Kinematics and dynamics in pinocchio's calling convention: `f(model, data, q, ...)`.
//!
//! Every function takes one configuration (shape `(nq,)`, computed in `data`) or a batch
//! (shape `(N, nq)`, computed with the GIL released on `threads` worker threads with one
//! workspace each; `data` is then left as it was) and returns one result or the results
//! stacked along a first axis of length N.

use armkit::dynamics;
use armkit::kinematics::{self, ReferenceFrame};
use armkit::{Data, Model};
use pyo3::prelude::*;

use crate::array::{output, rows_of, se3_rows, Input};
use crate::batch::{check_threads, fill_rows};
use crate::errors::{Failure, Fallible};
use crate::model::{PyData, PyModel};

/// Up to three row inputs of one call.
type Rows<'a> = [&'a [f64]; 3];

/// Batch size shared by `inputs` (each of item shape `(nv,)`).
fn common_batch(inputs: &[(&str, &Input<'_>)], nv: usize) -> Fallible<Option<usize>> {
    let mut batch = None;
    for (k, (name, a)) in inputs.iter().enumerate() {
        let b = a.batch(name, &[nv])?;
        if k == 0 {
            batch = b;
        } else if b != batch {
            return Err(Failure::input(format!(
                "{name} has shape {}, but {} has shape {}: give all of them as one \
                 configuration or all as batches of the same length",
                crate::array::shape_text(a.shape()),
                inputs[0].0,
                crate::array::shape_text(inputs[0].1.shape())
            )));
        }
    }
    Ok(batch)
}

/// Computes `f` for one configuration (in `data`) or a batch, with output item shape
/// `item_shape`.
#[allow(clippy::too_many_arguments)]
fn evaluate<'py, F>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    inputs: &[(&str, &Input<'_>)],
    item_shape: &[usize],
    threads: usize,
    f: F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&Model, &mut Data, &Rows<'_>, &mut [f64]) -> Fallible<()> + Sync,
{
    data.check(model)?;
    check_threads(threads)?;
    let nv = model.model.nv();
    let width: usize = item_shape.iter().product();
    let empty: &[f64] = &[];
    match common_batch(inputs, nv)? {
        None => {
            let mut xs: Rows<'_> = [empty; 3];
            for (x, (_, a)) in xs.iter_mut().zip(inputs) {
                *x = a.data();
            }
            let mut out = vec![0.0; width];
            f(&model.model, &mut data.data, &xs, &mut out)?;
            Ok(output(py, item_shape, &out))
        }
        Some(n) => {
            let columns: Vec<&[f64]> = inputs.iter().map(|(_, a)| a.data()).collect();
            let mut out = vec![0.0; n * width];
            let m: &Model = &model.model;
            py.detach(|| {
                fill_rows(
                    n,
                    width,
                    threads,
                    &mut out,
                    || Data::new(m),
                    |i, d, row| {
                        let mut xs: Rows<'_> = [empty; 3];
                        for (x, c) in xs.iter_mut().zip(&columns) {
                            *x = &c[i * nv..(i + 1) * nv];
                        }
                        f(m, d, &xs, row)
                    },
                )
            })?;
            let mut shape = vec![n];
            shape.extend_from_slice(item_shape);
            Ok(output(py, &shape, &out))
        }
    }
}

/// Forward kinematics: `world_t_joint` of every joint, shape (nv, 4, 4) or (N, nv, 4, 4).
#[pyfunction]
#[pyo3(signature = (model, data, q, threads=1))]
pub fn forward_kinematics<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let q = Input::new(q, "q")?;
    let nv = model.model.nv();
    evaluate(
        py,
        model,
        &mut data,
        &[("q", &q)],
        &[nv, 4, 4],
        threads,
        |m, d, x, out| {
            let placements = kinematics::forward_kinematics(m, d, x[0])?;
            for (t, o) in placements.iter().zip(out.chunks_exact_mut(16)) {
                se3_rows(t, o);
            }
            Ok(())
        },
    )
}

/// `world_t_frame` (4×4) of `frame` (name or index): from the last forward kinematics in
/// `data`, or after forward kinematics of `q` when given ((N, 4, 4) for a batch).
#[pyfunction]
#[pyo3(signature = (model, data, frame, q=None, threads=1))]
pub fn frame_placement<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    frame: &Bound<'py, PyAny>,
    q: Option<&Bound<'py, PyAny>>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let f = model.frame_index(Some(frame))?;
    match q {
        None => {
            data.check(model)?;
            let mut out = [0.0; 16];
            se3_rows(
                &kinematics::frame_placement(&model.model, &data.data, f),
                &mut out,
            );
            Ok(output(py, &[4, 4], &out))
        }
        Some(q) => {
            let q = Input::new(q, "q")?;
            evaluate(
                py,
                model,
                &mut data,
                &[("q", &q)],
                &[4, 4],
                threads,
                |m, d, x, out| {
                    kinematics::forward_kinematics(m, d, x[0])?;
                    se3_rows(&kinematics::frame_placement(m, d, f), out);
                    Ok(())
                },
            )
        }
    }
}

fn reference_frame(name: &str) -> Fallible<ReferenceFrame> {
    name.parse().map_err(Failure::input)
}

/// The 6×nv Jacobian of `frame` at `q` (linear rows first), in `reference`: "world",
/// "local" or "local_world_aligned" (pinocchio's WORLD, LOCAL, LOCAL_WORLD_ALIGNED).
#[pyfunction]
#[pyo3(signature = (model, data, q, frame, reference="local_world_aligned", threads=1))]
#[allow(clippy::too_many_arguments)]
pub fn frame_jacobian<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    reference: &str,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let f = model.frame_index(Some(frame))?;
    let reference = reference_frame(reference)?;
    let q = Input::new(q, "q")?;
    let nv = model.model.nv();
    evaluate(
        py,
        model,
        &mut data,
        &[("q", &q)],
        &[6, nv],
        threads,
        |m, d, x, out| {
            rows_of(kinematics::frame_jacobian(m, d, x[0], f, reference)?, out);
            Ok(())
        },
    )
}

/// Inverse dynamics (recursive Newton–Euler, Featherstone 2008): τ [N·m or N] with
/// `M(q)·a + C(q, v)·v + g(q) = τ`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, threads=1))]
#[allow(clippy::too_many_arguments)]
pub fn rnea<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let (q, v, a) = (
        Input::new(q, "q")?,
        Input::new(v, "v")?,
        Input::new(a, "a")?,
    );
    let nv = model.model.nv();
    let inputs = [("q", &q), ("v", &v), ("a", &a)];
    evaluate(
        py,
        model,
        &mut data,
        &inputs,
        &[nv],
        threads,
        |m, d, x, out| {
            out.copy_from_slice(dynamics::rnea(m, d, x[0], x[1], x[2])?.as_slice());
            Ok(())
        },
    )
}

/// Joint-space inertia matrix M(q) (composite rigid body algorithm), shape (nv, nv), full
/// (both triangles).
#[pyfunction]
#[pyo3(signature = (model, data, q, threads=1))]
pub fn crba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let q = Input::new(q, "q")?;
    let nv = model.model.nv();
    evaluate(
        py,
        model,
        &mut data,
        &[("q", &q)],
        &[nv, nv],
        threads,
        |m, d, x, out| {
            // Symmetric: column-major storage read as row-major is the same matrix.
            out.copy_from_slice(dynamics::crba(m, d, x[0])?.as_slice());
            Ok(())
        },
    )
}

/// Forward dynamics (articulated body algorithm, Featherstone 1983): joint accelerations
/// [rad/s² or m/s²] for torques τ.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, threads=1))]
#[allow(clippy::too_many_arguments)]
pub fn aba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let (q, v, t) = (
        Input::new(q, "q")?,
        Input::new(v, "v")?,
        Input::new(tau, "tau")?,
    );
    let nv = model.model.nv();
    let inputs = [("q", &q), ("v", &v), ("tau", &t)];
    evaluate(
        py,
        model,
        &mut data,
        &inputs,
        &[nv],
        threads,
        |m, d, x, out| {
            out.copy_from_slice(dynamics::aba(m, d, x[0], x[1], x[2])?.as_slice());
            Ok(())
        },
    )
}

/// Generalised gravity g(q) = rnea(q, 0, 0) [N·m or N].
#[pyfunction]
#[pyo3(signature = (model, data, q, threads=1))]
pub fn gravity<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let q = Input::new(q, "q")?;
    let nv = model.model.nv();
    evaluate(
        py,
        model,
        &mut data,
        &[("q", &q)],
        &[nv],
        threads,
        |m, d, x, out| {
            out.copy_from_slice(dynamics::gravity(m, d, x[0])?.as_slice());
            Ok(())
        },
    )
}

/// Nonlinear effects C(q, v)·v + g(q) = rnea(q, v, 0) [N·m or N].
#[pyfunction]
#[pyo3(signature = (model, data, q, v, threads=1))]
pub fn nonlinear_effects<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let (q, v) = (Input::new(q, "q")?, Input::new(v, "v")?);
    let nv = model.model.nv();
    let inputs = [("q", &q), ("v", &v)];
    evaluate(
        py,
        model,
        &mut data,
        &inputs,
        &[nv],
        threads,
        |m, d, x, out| {
            out.copy_from_slice(dynamics::nonlinear_effects(m, d, x[0], x[1])?.as_slice());
            Ok(())
        },
    )
}

/// The Coriolis matrix C(q, v) (nv × nv) with C(q, v)·v the Coriolis and centrifugal torques
/// and Ṁ − 2C skew-symmetric.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, threads=1))]
pub fn coriolis_matrix<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = model.get();
    let (q, v) = (Input::new(q, "q")?, Input::new(v, "v")?);
    let nv = model.model.nv();
    let inputs = [("q", &q), ("v", &v)];
    evaluate(
        py,
        model,
        &mut data,
        &inputs,
        &[nv, nv],
        threads,
        |m, d, x, out| {
            rows_of(dynamics::coriolis_matrix(m, d, x[0], x[1])?, out);
            Ok(())
        },
    )
}
