//! numpy in and out.
//!
//! Inputs: float64 arrays of any memory order (C-contiguous ones are read in place, others
//! are copied once into row-major order); integer and float32 arrays and nested sequences of
//! numbers are converted to float64; booleans, complex numbers, strings and objects raise
//! `TypeError`. Outputs are fresh C-ordered float64 arrays.

use numpy::{
    PyArray, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyAnyMethods;

use crate::errors::Failure;

/// A float64 input array, row-major.
pub struct Input<'py> {
    storage: Storage<'py>,
    shape: Vec<usize>,
}

enum Storage<'py> {
    Borrowed(PyReadonlyArrayDyn<'py, f64>),
    Owned(Vec<f64>),
}

impl<'py> Input<'py> {
    /// Reads `obj` (named `what` in errors) as float64.
    pub fn new(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Self> {
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
            return Self::from_array(a, what);
        }
        let py = obj.py();
        let np = py.import("numpy")?;
        let arr = np.call_method1("asarray", (obj,)).map_err(|e| {
            PyTypeError::new_err(format!("{what}: cannot be read as a float64 array ({e})"))
        })?;
        let array = arr
            .cast::<numpy::PyUntypedArray>()
            .map_err(|_| PyTypeError::new_err(format!("{what}: expected a float64 array")))?;
        let dtype = array.dtype();
        let kind = dtype.kind() as char;
        if !matches!(kind, 'i' | 'u' | 'f') {
            return Err(PyTypeError::new_err(format!(
                "{what}: expected a float64 array (integer and float32 arrays are converted), \
                 got dtype {}",
                dtype.str()?
            )));
        }
        let converted = arr.call_method1("astype", (np.getattr("float64")?,))?;
        let a = converted.cast::<PyArrayDyn<f64>>()?;
        Self::from_array(a, what)
    }

    fn from_array(a: &Bound<'py, PyArrayDyn<f64>>, what: &str) -> PyResult<Self> {
        let shape = a.shape().to_vec();
        let ro = a
            .try_readonly()
            .map_err(|e| PyTypeError::new_err(format!("{what}: {e}")))?;
        // `as_slice` also accepts Fortran order; only C order is row-major.
        let storage = if a.is_c_contiguous() && ro.as_slice().is_ok() {
            Storage::Borrowed(ro)
        } else {
            Storage::Owned(ro.as_array().iter().copied().collect())
        };
        Ok(Self { storage, shape })
    }

    /// The values in row-major order.
    pub fn data(&self) -> &[f64] {
        match &self.storage {
            Storage::Borrowed(ro) => ro.as_slice().expect("checked C-contiguous"),
            Storage::Owned(v) => v,
        }
    }

    pub fn shape(&self) -> &[usize] {
        &self.shape
    }

    /// Number of items when the array is one item of shape `item` or a batch `(N, *item)`:
    /// `None` for one item, `Some(N)` for a batch; an [`Failure::input`] naming `what`
    /// otherwise.
    pub fn batch(&self, what: &str, item: &[usize]) -> Result<Option<usize>, Failure> {
        if self.shape == item {
            Ok(None)
        } else if self.shape.len() == item.len() + 1 && self.shape[1..] == *item {
            Ok(Some(self.shape[0]))
        } else {
            Err(Failure::input(format!(
                "{what} must have shape {} or (N, {}), got {}",
                shape_text(item),
                item.iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                shape_text(&self.shape)
            )))
        }
    }

    /// Checks that the array has exactly `shape`.
    pub fn expect(&self, what: &str, shape: &[usize]) -> Result<&[f64], Failure> {
        if self.shape != shape {
            return Err(Failure::input(format!(
                "{what} must have shape {}, got {}",
                shape_text(shape),
                shape_text(&self.shape)
            )));
        }
        Ok(self.data())
    }

    /// Number of rows of a batch that must have shape `(N, width)`.
    pub fn expect_rows(&self, what: &str, width: usize) -> Result<usize, Failure> {
        match self.shape.as_slice() {
            [n, w] if *w == width => Ok(*n),
            _ => Err(Failure::input(format!(
                "{what} must have shape (N, {width}), got {}",
                shape_text(&self.shape)
            ))),
        }
    }
}

/// `(6,)`, `(6, 6)`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A new C-ordered float64 array of `shape` holding `values` (row-major).
pub fn output<'py>(py: Python<'py>, shape: &[usize], values: &[f64]) -> Bound<'py, PyAny> {
    debug_assert_eq!(shape.iter().product::<usize>(), values.len());
    // SAFETY: the array is created here, uninitialised, and filled completely before anyone
    // else can see it.
    unsafe {
        let array = PyArray::<f64, _>::new(py, numpy::IxDyn(shape), false);
        array
            .as_slice_mut()
            .expect("a new array is contiguous")
            .copy_from_slice(values);
        array.into_any()
    }
}

/// A new 1-D boolean array.
pub fn output_bool<'py>(py: Python<'py>, values: Vec<bool>) -> Bound<'py, PyAny> {
    PyArray::from_vec(py, values).into_any()
}

/// Row-major 4×4 of a transform.
pub fn se3_rows(t: &armkit::spatial::Se3, out: &mut [f64]) {
    for (r, row) in t.to_rows().iter().enumerate() {
        out[4 * r..4 * r + 4].copy_from_slice(row);
    }
}

/// A rigid transform from 16 row-major values (rotation orthonormal within 1e-6).
pub fn se3_from_rows(values: &[f64]) -> Result<armkit::spatial::Se3, Failure> {
    let m = nalgebra::Matrix4::from_row_slice(values);
    Ok(armkit::spatial::Se3::try_from_matrix(&m, 1e-6)?)
}

/// Copies a column-major nalgebra matrix into row-major `out`.
pub fn rows_of<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
    out: &mut [f64],
) {
    let cols = m.ncols();
    for r in 0..m.nrows() {
        for c in 0..cols {
            out[r * cols + c] = m[(r, c)];
        }
    }
}
