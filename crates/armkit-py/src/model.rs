//! `armkit.Model` (immutable, shareable between threads) and `armkit.Data` (the workspace of
//! one thread), in pinocchio's split.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use armkit::ik::IkSolver;
use armkit::{Data, Model};
use armkit_urdf::{LoadedModel, UrdfOptions};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::array::{output, se3_rows};
use crate::errors::{Failure, Fallible};

/// A robot model. Units SI (m, rad, kg); `q[i]` drives joint `i`; `nq == nv`.
#[pyclass(name = "Model", module = "armkit", frozen)]
pub struct PyModel {
    pub model: Arc<Model>,
    /// Loader warnings (missing meshes), as text.
    warnings: Vec<String>,
    /// Why the model cannot be used for collision checking (a collision mesh not found).
    pub collision_problem: Option<String>,
    /// IK solvers built so far, per frame index.
    ik_solvers: Mutex<HashMap<usize, IkSolver>>,
}

impl PyModel {
    fn from_loaded(loaded: LoadedModel) -> Self {
        Self {
            collision_problem: loaded
                .require_collision_meshes()
                .err()
                .map(|e| e.to_string()),
            warnings: loaded.warnings.iter().map(|w| w.to_string()).collect(),
            model: Arc::new(loaded.model),
            ik_solvers: Mutex::new(HashMap::new()),
        }
    }

    /// The IK solver of `frame`, built on first use and cached (a clone is handed out, so that
    /// batches can give one to each thread).
    pub fn ik_solver(&self, frame: usize) -> Fallible<IkSolver> {
        let mut cache = self.ik_solvers.lock().expect("IK cache lock");
        if let Some(s) = cache.get(&frame) {
            return Ok(s.clone());
        }
        let solver = IkSolver::new(&self.model, frame)?;
        cache.insert(frame, solver.clone());
        Ok(solver)
    }

    /// Frame index from a name or an index; `None` gives the tip frame.
    pub fn frame_index(&self, frame: Option<&Bound<'_, PyAny>>) -> Fallible<usize> {
        let Some(frame) = frame else {
            return Ok(self.model.tip_frame);
        };
        if let Ok(name) = frame.cast::<PyString>() {
            let name = name.to_cow().map_err(Failure::input)?;
            return self.model.frame_id(&name).map_err(|e| {
                let names: Vec<&str> = self.model.frames.iter().map(|f| f.name.as_str()).collect();
                Failure::input(format!("{e} (frames: {})", names.join(", ")))
            });
        }
        match frame.extract::<usize>() {
            Ok(i) if i < self.model.frames.len() => Ok(i),
            Ok(i) => Err(Failure::input(format!(
                "frame index {i} out of range (the model has {} frames)",
                self.model.frames.len()
            ))),
            Err(_) => Err(Failure::input(
                "frame must be a frame name (str) or a frame index (int)",
            )),
        }
    }
}

fn path_text(path: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    path.extract::<PathBuf>()
}

#[pymethods]
impl PyModel {
    /// Loads a URDF. `package_dirs`: directories against which `package://NAME/REST` URIs
    /// resolve (a path or a list; each tried as `DIR/NAME/REST`, then `DIR/REST`, then
    /// `$ROS_PACKAGE_PATH`); `tip`: keep the chain from the root to this link; `lock`: joints
    /// fixed at zero.
    #[staticmethod]
    #[pyo3(signature = (path, package_dirs=None, tip=None, lock=None))]
    fn from_urdf(
        path: &Bound<'_, PyAny>,
        package_dirs: Option<&Bound<'_, PyAny>>,
        tip: Option<String>,
        lock: Option<Vec<String>>,
    ) -> PyResult<Self> {
        let path = path_text(path)?;
        let package_dirs: Vec<PathBuf> = match package_dirs {
            None => Vec::new(),
            Some(p) => match p.extract::<PathBuf>() {
                Ok(one) => vec![one],
                Err(_) => p.extract()?,
            },
        };
        let options = UrdfOptions {
            tip,
            lock: lock.unwrap_or_default(),
            package_dirs,
        };
        let loaded = armkit_urdf::load_urdf(&path, &options).map_err(Failure::from)?;
        Ok(Self::from_loaded(loaded))
    }

    /// A built-in robot: one of `Model.presets()`.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let model = armkit::model::presets::preset(name).map_err(|e| {
            Failure::input(format!(
                "{e} (presets: {})",
                armkit::model::presets::NAMES.join(", ")
            ))
        })?;
        Ok(Self::from_loaded(LoadedModel::new(model)))
    }

    /// Names of the built-in robots.
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        armkit::model::presets::NAMES.to_vec()
    }

    /// Loads a DH table in TOML (see `examples/rm65.toml`).
    #[staticmethod]
    fn from_dh_toml(path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let model = armkit_urdf::load_dh_toml(&path_text(path)?).map_err(Failure::from)?;
        Ok(Self::from_loaded(LoadedModel::new(model)))
    }

    /// A new workspace for this model (one per thread).
    fn create_data(&self) -> PyData {
        PyData {
            data: Data::new(&self.model),
            model: self.model.clone(),
        }
    }

    #[getter]
    fn name(&self) -> &str {
        &self.model.name
    }

    #[getter]
    fn nq(&self) -> usize {
        self.model.nv()
    }

    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints.iter().map(|j| j.name.clone()).collect()
    }

    #[getter]
    fn frames(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }

    #[getter]
    fn tip_frame(&self) -> &str {
        &self.model.frames[self.model.tip_frame].name
    }

    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let v: Vec<f64> = self.model.lower_limits().collect();
        output(py, &[v.len()], &v)
    }

    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let v: Vec<f64> = self.model.upper_limits().collect();
        output(py, &[v.len()], &v)
    }

    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let v: Vec<f64> = self
            .model
            .joints
            .iter()
            .map(|j| j.limits.velocity)
            .collect();
        output(py, &[v.len()], &v)
    }

    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let v: Vec<f64> = self.model.joints.iter().map(|j| j.limits.effort).collect();
        output(py, &[v.len()], &v)
    }

    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        output(py, &[3], self.model.gravity.as_slice())
    }

    #[getter]
    fn has_inertias(&self) -> bool {
        self.model.has_inertias
    }

    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Index of a frame by name.
    fn frame_id(&self, name: &str) -> PyResult<usize> {
        Ok(self.model.frame_id(name).map_err(Failure::from)?)
    }

    /// Index of a joint by name.
    fn joint_id(&self, name: &str) -> PyResult<usize> {
        Ok(self.model.joint_id(name).map_err(Failure::from)?)
    }

    /// Name of the IK family chosen for `frame` (default the tip): "ur", "spherical_wrist" or
    /// "numeric".
    #[pyo3(signature = (frame=None))]
    fn ik_family(&self, frame: Option<&Bound<'_, PyAny>>) -> PyResult<&'static str> {
        let f = self.frame_index(frame)?;
        Ok(self.ik_solver(f)?.name())
    }

    pub fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, nq={}, tip_frame={:?})",
            self.model.name,
            self.model.nv(),
            self.model.frames[self.model.tip_frame].name
        )
    }
}

/// The workspace of one model for one thread; algorithms write their results into it.
#[pyclass(name = "Data", module = "armkit")]
pub struct PyData {
    pub data: Data,
    pub model: Arc<Model>,
}

impl PyData {
    /// Fails unless this workspace was made by `model`.
    pub fn check(&self, model: &PyModel) -> Fallible<()> {
        if Arc::ptr_eq(&self.model, &model.model) {
            Ok(())
        } else {
            Err(Failure::input(
                "data was created by another model (use model.create_data())",
            ))
        }
    }
}

#[pymethods]
impl PyData {
    /// `world_t_joint` of every joint after the last forward kinematics, shape (nv, 4, 4).
    #[getter]
    fn joint_placements<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let n = self.model.nv();
        let mut v = vec![0.0; n * 16];
        for (t, out) in self
            .data
            .joint_placements
            .iter()
            .zip(v.chunks_exact_mut(16))
        {
            se3_rows(t, out);
        }
        output(py, &[n, 4, 4], &v)
    }
}
