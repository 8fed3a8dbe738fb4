//! armkit for Python: the native module `armkit._armkit`, re-exported by the `armkit` package.
//!
//! The only crate of the workspace that knows Python. Conventions are armkit's: SI units and
//! radians, poses `a_t_b` as row-major 4×4 float64 arrays, 6-D vectors linear first. See
//! `python/armkit/_armkit.pyi` for the Python-side documentation of every function.

mod algorithms;
mod array;
mod batch;
mod errors;
mod ik;
mod model;
mod motion;
mod planning;

use pyo3::prelude::*;

#[pymodule]
fn _armkit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<model::PyData>()?;
    m.add_class::<planning::PyScene>()?;
    m.add_class::<planning::PyPlanningRobot>()?;
    m.add_class::<planning::PySceneChecker>()?;
    m.add_class::<planning::PyPlanResult>()?;
    m.add_function(wrap_pyfunction!(algorithms::forward_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::frame_placement, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::rnea, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::crba, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::aba, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::gravity, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(algorithms::coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(ik::ik, m)?)?;
    m.add_function(wrap_pyfunction!(planning::plan, m)?)?;
    m.add_function(wrap_pyfunction!(planning::plan_many, m)?)?;
    m.add_class::<motion::PyTrajectory>()?;
    m.add_class::<motion::PyHandEyeResult>()?;
    m.add_function(wrap_pyfunction!(motion::time_optimal, m)?)?;
    m.add_function(wrap_pyfunction!(motion::cubic_spline, m)?)?;
    m.add_function(wrap_pyfunction!(motion::calibrate_hand_eye, m)?)?;
    Ok(())
}
