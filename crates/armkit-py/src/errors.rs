//! The `armkit.Error` hierarchy and the mapping of every armkit error type onto it.
//!
//! ```text
//! Exception
//! └── armkit.Error                      every error raised by armkit
//!     ├── armkit.InputError (ValueError) bad input: shape, length, NaN, unknown name, bad pose
//!     ├── armkit.ModelError             a model that cannot be loaded or used for this call
//!     ├── armkit.PlanningError          collision geometry or planning failures
//!     ├── armkit.TrajectoryError        degenerate trajectory input
//!     └── armkit.CalibrationError       degenerate hand-eye data
//! ```
//!
//! Wrong dtypes (complex, strings, objects, booleans) raise `TypeError`.
//!
//! Errors are first turned into a [`Failure`] (no Python object, so worker threads can carry
//! it) and become Python exceptions when they reach the interpreter.

use std::fmt::Display;

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// Which `armkit` exception class an error maps to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Input,
    Model,
    Planning,
    Trajectory,
    Calibration,
}

/// An error on its way to Python.
#[derive(Clone, Debug)]
pub struct Failure {
    pub kind: Kind,
    pub message: String,
}

impl Failure {
    pub fn input(message: impl Display) -> Self {
        Self::new(Kind::Input, message)
    }

    pub fn new(kind: Kind, message: impl Display) -> Self {
        Self {
            kind,
            message: message.to_string(),
        }
    }

    /// The same error, prefixed by the batch row it happened in.
    pub fn in_row(self, row: usize) -> Self {
        Self {
            kind: self.kind,
            message: format!("row {row}: {}", self.message),
        }
    }
}

struct Classes {
    error: Py<PyType>,
    input: Py<PyType>,
    model: Py<PyType>,
    planning: Py<PyType>,
    trajectory: Py<PyType>,
    calibration: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

fn make_class(
    py: Python<'_>,
    name: &str,
    bases: Bound<'_, PyTuple>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "armkit")?;
    namespace.set_item("__doc__", doc)?;
    let class = py
        .get_type::<PyType>()
        .call1((name, bases, namespace))?
        .cast_into::<PyType>()?;
    Ok(class.unbind())
}

fn classes(py: Python<'_>) -> PyResult<&'static Classes> {
    CLASSES.get_or_try_init(py, || {
        let exception = py.get_type::<pyo3::exceptions::PyException>();
        let value_error = py.get_type::<pyo3::exceptions::PyValueError>();
        let error = make_class(
            py,
            "Error",
            PyTuple::new(py, [exception])?,
            "Base class of every error armkit raises.",
        )?;
        let base = error.bind(py).clone();
        let sub =
            |name: &str, doc: &str| make_class(py, name, PyTuple::new(py, [base.clone()])?, doc);
        Ok(Classes {
            input: make_class(
                py,
                "InputError",
                PyTuple::new(py, [base.clone(), value_error])?,
                "Bad input: wrong shape or length, NaN or infinity, an unknown frame or joint \
                 name, a matrix that is not a rigid transform. Also a ValueError.",
            )?,
            model: sub(
                "ModelError",
                "A model that cannot be loaded (missing file, bad URDF, missing mesh) or that \
                 does not support the call (no inertias, no IK solver for the chain).",
            )?,
            planning: sub(
                "PlanningError",
                "Collision geometry that cannot be used, or a planner failure that is not a \
                 status.",
            )?,
            trajectory: sub(
                "TrajectoryError",
                "Trajectory input that cannot be timed (coinciding waypoints, bad limits).",
            )?,
            calibration: sub(
                "CalibrationError",
                "Hand-eye data that cannot be calibrated (too few poses, unobservable motion).",
            )?,
            error,
        })
    })
}

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let c = classes(m.py())?;
    for (name, class) in [
        ("Error", &c.error),
        ("InputError", &c.input),
        ("ModelError", &c.model),
        ("PlanningError", &c.planning),
        ("TrajectoryError", &c.trajectory),
        ("CalibrationError", &c.calibration),
    ] {
        m.add(name, class.bind(m.py()))?;
    }
    Ok(())
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        Python::attach(|py| match classes(py) {
            Ok(c) => {
                let class = match f.kind {
                    Kind::Input => &c.input,
                    Kind::Model => &c.model,
                    Kind::Planning => &c.planning,
                    Kind::Trajectory => &c.trajectory,
                    Kind::Calibration => &c.calibration,
                };
                PyErr::from_type(class.bind(py).clone(), f.message)
            }
            Err(e) => e,
        })
    }
}

impl From<armkit::Error> for Failure {
    fn from(e: armkit::Error) -> Self {
        let kind = match e {
            armkit::Error::InvalidModel { .. } | armkit::Error::InvalidInertia { .. } => {
                Kind::Model
            }
            _ => Kind::Input,
        };
        Self::new(kind, e)
    }
}

impl From<armkit::ik::IkError> for Failure {
    fn from(e: armkit::ik::IkError) -> Self {
        match e {
            armkit::ik::IkError::Input(inner) => inner.into(),
            other => Self::new(Kind::Model, other),
        }
    }
}

impl From<armkit_urdf::LoadError> for Failure {
    fn from(e: armkit_urdf::LoadError) -> Self {
        Self::new(Kind::Model, e)
    }
}

impl From<armkit_collision::CollisionError> for Failure {
    fn from(e: armkit_collision::CollisionError) -> Self {
        use armkit_collision::CollisionError as C;
        let kind = match e {
            C::NonFinitePose { .. }
            | C::InvalidDimension { .. }
            | C::SceneJson { .. }
            | C::DuplicateObject { .. }
            | C::UnknownObject { .. }
            | C::LengthMismatch { .. }
            | C::NonFiniteJoint { .. } => Kind::Input,
            _ => Kind::Planning,
        };
        Self::new(kind, e)
    }
}

impl From<armkit_planning::PlanningError> for Failure {
    fn from(e: armkit_planning::PlanningError) -> Self {
        use armkit_planning::PlanningError as P;
        match e {
            P::Kinematics(inner) => inner.into(),
            P::Collision(inner) => inner.into(),
            P::DimensionMismatch { .. }
            | P::NonFinite { .. }
            | P::InvalidParameter { .. }
            | P::UnknownPlanner { .. }
            | P::EmptyGoal
            | P::NonFinitePose => Self::input(e),
            other => Self::new(Kind::Planning, other),
        }
    }
}

impl From<armkit::trajectory::TrajectoryError> for Failure {
    fn from(e: armkit::trajectory::TrajectoryError) -> Self {
        use armkit::trajectory::TrajectoryError as T;
        let kind = match e {
            T::TooFewWaypoints { .. }
            | T::DimensionMismatch { .. }
            | T::NonFinite { .. }
            | T::NonIncreasingTimes { .. }
            | T::InvalidLimit { .. }
            | T::InvalidParameter { .. }
            | T::MissingLimit { .. } => Kind::Input,
            _ => Kind::Trajectory,
        };
        Self::new(kind, e)
    }
}

impl From<armkit::calibration::CalibrationError> for Failure {
    fn from(e: armkit::calibration::CalibrationError) -> Self {
        use armkit::calibration::CalibrationError as C;
        let kind = match e {
            C::LengthMismatch { .. }
            | C::TooFewPoses { .. }
            | C::NonFinite { .. }
            | C::NotRigid { .. } => Kind::Input,
            _ => Kind::Calibration,
        };
        Self::new(kind, e)
    }
}

/// `Result` whose error becomes an `armkit` exception.
pub type Fallible<T> = Result<T, Failure>;
