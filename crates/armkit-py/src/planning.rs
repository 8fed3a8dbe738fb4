//! Collision scenes, prepared checkers and motion planning: `armkit.Scene`,
//! `armkit.PlanningRobot`, `armkit.SceneChecker`, `armkit.plan`, `armkit.plan_many`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use armkit_collision::{Scene, Shape};
use armkit_planning::{
    path_length, ArmChecker, ArmGeometry, DiskCache, Goal, JointSpace, PlanOptions, PlannerKind,
    PlanningRobot, StateValidityChecker, TableCache, Termination,
};
use nalgebra::{Isometry3, Vector3};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};

use crate::array::{output, output_bool, se3_from_rows, Input};
use crate::batch::{check_threads, map_items};
use crate::errors::{Failure, Fallible, Kind};
use crate::model::PyModel;

/// Obstacles in the world frame (boxes, spheres, cylinders; meshes from MotionBenchMaker
/// files).
#[pyclass(name = "Scene", module = "armkit")]
#[derive(Clone)]
pub struct PyScene {
    scene: Scene,
}

fn pose_arg(pose: Option<&Bound<'_, PyAny>>) -> PyResult<Isometry3<f64>> {
    match pose {
        None => Ok(Isometry3::identity()),
        Some(p) => {
            let p = Input::new(p, "pose")?;
            Ok(se3_from_rows(p.expect("pose", &[4, 4])?)?.to_isometry())
        }
    }
}

impl PyScene {
    fn add(
        &mut self,
        kind: &str,
        shape: Result<Shape, armkit_collision::CollisionError>,
        pose: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<String> {
        let shape = shape.map_err(Failure::from)?;
        let pose = pose_arg(pose)?;
        let name = name.unwrap_or_else(|| {
            (0..)
                .map(|i| format!("{kind}_{i}"))
                .find(|n| self.scene.get(n).is_none())
                .expect("a free name exists")
        });
        self.scene
            .add(name.clone(), Arc::new(shape), pose)
            .map_err(Failure::from)?;
        Ok(name)
    }
}

#[pymethods]
impl PyScene {
    #[new]
    fn new() -> Self {
        Self {
            scene: Scene::new(),
        }
    }

    /// A MotionBenchMaker scene or problem: a dict, a JSON string, or the path of a JSON
    /// file (`box`, `cylinder`, `sphere`, `mesh` arrays; meshes resolve against `mesh_dir`,
    /// default the file's directory or ".").
    #[staticmethod]
    #[pyo3(signature = (source, mesh_dir=None))]
    fn from_mbm(source: &Bound<'_, PyAny>, mesh_dir: Option<PathBuf>) -> PyResult<Self> {
        let py = source.py();
        let (text, dir) = if source.is_instance_of::<PyDict>() {
            let json = py.import("json")?;
            let text: String = json.call_method1("dumps", (source,))?.extract()?;
            (text, PathBuf::from("."))
        } else if let Ok(s) = source.cast::<PyString>() {
            let s = s.to_cow()?.into_owned();
            if s.trim_start().starts_with('{') {
                (s, PathBuf::from("."))
            } else {
                file_text(Path::new(&s))?
            }
        } else {
            file_text(&source.extract::<PathBuf>()?)?
        };
        let dir = mesh_dir.unwrap_or(dir);
        Ok(Self {
            scene: Scene::from_mbm_json(&text, &dir).map_err(Failure::from)?,
        })
    }

    /// Adds a box of half side lengths `half_extents` [m] at `pose` (4×4 `world_t_box`, default
    /// identity); returns its name (default `box_<i>`).
    #[pyo3(signature = (half_extents, pose=None, name=None))]
    fn add_box(
        &mut self,
        half_extents: &Bound<'_, PyAny>,
        pose: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<String> {
        let h = Input::new(half_extents, "half_extents")?;
        let h = h.expect("half_extents", &[3])?;
        self.add(
            "box",
            Shape::cuboid(Vector3::new(h[0], h[1], h[2])),
            pose,
            name,
        )
    }

    /// Adds a sphere of `radius` [m] centred at the origin of `pose`.
    #[pyo3(signature = (radius, pose=None, name=None))]
    fn add_sphere(
        &mut self,
        radius: f64,
        pose: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<String> {
        self.add("sphere", Shape::sphere(radius), pose, name)
    }

    /// Adds a cylinder of `radius` and `length` [m] along the local z axis of `pose`, centred.
    #[pyo3(signature = (radius, length, pose=None, name=None))]
    fn add_cylinder(
        &mut self,
        radius: f64,
        length: f64,
        pose: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<String> {
        self.add("cylinder", Shape::cylinder(radius, length), pose, name)
    }

    /// Removes an object by name.
    fn remove(&mut self, name: &str) -> PyResult<()> {
        self.scene.remove(name).map_err(Failure::from)?;
        Ok(())
    }

    /// Object names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.scene
            .objects()
            .iter()
            .map(|o| o.name.clone())
            .collect()
    }

    fn __len__(&self) -> usize {
        self.scene.objects().len()
    }

    fn __repr__(&self) -> String {
        format!("Scene({} objects)", self.scene.objects().len())
    }
}

fn file_text(path: &Path) -> PyResult<(String, PathBuf)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("cannot read {}: {e}", path.display())))?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    Ok((text, dir))
}

/// A robot prepared for collision checking and planning: its model, its collision geometry
/// (self-collision exclusions from the SRDF) and, for sphere robots, the self-collision
/// tables (cached on disk: `$ARMKIT_CACHE_DIR`, else `$XDG_CACHE_HOME/armkit`, else
/// `~/.cache/armkit`).
#[pyclass(name = "PlanningRobot", module = "armkit", frozen)]
pub struct PyPlanningRobot {
    robot: Arc<PlanningRobot>,
    model: Py<PyModel>,
}

fn prepare(py: Python<'_>, model: &PyModel, srdf: Option<PathBuf>) -> PyResult<PlanningRobot> {
    if let Some(problem) = &model.collision_problem {
        return Err(Failure::new(Kind::Model, problem).into());
    }
    let srdf = srdf
        .map(|p| {
            std::fs::read_to_string(&p)
                .map_err(|e| Failure::input(format!("cannot read SRDF {}: {e}", p.display())))
        })
        .transpose()?;
    let arm = ArmGeometry::from_model(&model.model, srdf.as_deref()).map_err(Failure::from)?;
    let cache = DiskCache::from_env();
    let m = &model.model;
    let robot = py
        .detach(|| PlanningRobot::new(m, arm, cache.as_ref().map(|c| c as &dyn TableCache)))
        .map_err(Failure::from)?;
    for w in cache.iter().flat_map(DiskCache::warnings) {
        PyErr::warn(
            py,
            &py.get_type::<PyUserWarning>(),
            &std::ffi::CString::new(w)?,
            1,
        )?;
    }
    Ok(robot)
}

#[pymethods]
impl PyPlanningRobot {
    /// Prepares `model` (loaded with its collision meshes found); `srdf`: path of an SRDF
    /// whose `disable_collisions` pairs are not checked.
    #[new]
    #[pyo3(signature = (model, srdf=None))]
    fn new(model: Bound<'_, PyModel>, srdf: Option<PathBuf>) -> PyResult<Self> {
        let robot = prepare(model.py(), model.get(), srdf)?;
        Ok(Self {
            robot: Arc::new(robot),
            model: model.unbind(),
        })
    }

    /// `PlanningRobot(Model.from_urdf(urdf, package_dirs), srdf)`.
    #[staticmethod]
    #[pyo3(signature = (urdf, srdf=None, package_dirs=None))]
    fn from_urdf(
        py: Python<'_>,
        urdf: &Bound<'_, PyAny>,
        srdf: Option<PathBuf>,
        package_dirs: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let model = py
            .get_type::<PyModel>()
            .call_method1("from_urdf", (urdf, package_dirs))?
            .cast_into::<PyModel>()?;
        Self::new(model, srdf)
    }

    #[getter]
    fn model(&self, py: Python<'_>) -> Py<PyModel> {
        self.model.clone_ref(py)
    }

    /// Whether the robot's collision geometry is all spheres (fast checker).
    #[getter]
    fn is_spherized(&self) -> bool {
        self.robot.arm().is_spherized()
    }

    /// A checker prepared for `scene`: use it for many checks (`check`, `check_many`).
    fn checker(&self, scene: &PyScene) -> PySceneChecker {
        PySceneChecker {
            checker: self.robot.checker(&scene.scene),
            model: self.robot.model().clone(),
        }
    }

    /// Whether `q` is free of collision with `scene` and of self-collision (joint limits are
    /// not checked). Prepares a checker on every call: use `checker(scene)` for many checks.
    fn check(&self, q: &Bound<'_, PyAny>, scene: &PyScene) -> PyResult<bool> {
        self.checker(scene).check(q)
    }

    fn __repr__(&self) -> String {
        format!(
            "PlanningRobot({}, spherized={})",
            self.model.get().__repr__(),
            self.robot.arm().is_spherized()
        )
    }
}

/// A robot's collision checker prepared for one scene.
#[pyclass(name = "SceneChecker", module = "armkit")]
pub struct PySceneChecker {
    checker: ArmChecker,
    model: armkit::Model,
}

/// Checks `qs` (rows of `dim`) into `out`, a batch at a time where the checker batches: a
/// batch it calls free is free; the others are checked one by one (in `f64`).
fn check_block(c: &mut ArmChecker, qs: &[f64], dim: usize, out: &mut [bool]) {
    let b = c.batch_size();
    for (chunk, o) in qs.chunks(b * dim).zip(out.chunks_mut(b)) {
        if b > 1 && chunk.len() == b * dim && c.all_valid(chunk, dim) {
            o.fill(true);
        } else {
            for (q, r) in chunk.chunks_exact(dim).zip(o.iter_mut()) {
                *r = c.is_valid(q);
            }
        }
    }
}

#[pymethods]
impl PySceneChecker {
    /// Whether `q` (nq,) is free of collision (robot–scene and self); limits not checked.
    fn check(&mut self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let q = Input::new(q, "q")?;
        let q = q.data();
        self.model.check_q(q).map_err(Failure::from)?;
        Ok(self.checker.is_valid(q))
    }

    /// `check` of every row of `qs` (N, nq), as a boolean array, on `threads` threads.
    #[pyo3(signature = (qs, threads=1))]
    fn check_many<'py>(
        &mut self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        threads: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        check_threads(threads)?;
        let dim = self.model.nv();
        let qs = Input::new(qs, "qs")?;
        let n = qs.expect_rows("qs", dim)?;
        let values = qs.data();
        for (i, q) in values.chunks_exact(dim).enumerate() {
            self.model
                .check_q(q)
                .map_err(|e| Failure::from(e).in_row(i))?;
        }
        let mut out = vec![false; n];
        let checker = &mut self.checker;
        py.detach(|| {
            let threads = threads.min(n).max(1);
            if threads == 1 {
                check_block(checker, values, dim, &mut out);
                return;
            }
            let per = n.div_ceil(threads);
            let proto = &*checker;
            std::thread::scope(|s| {
                for (block, o) in values.chunks(per * dim).zip(out.chunks_mut(per)) {
                    s.spawn(move || check_block(&mut proto.clone(), block, dim, o));
                }
            });
        });
        Ok(output_bool(py, out))
    }
}

/// The outcome of `plan`.
#[pyclass(name = "PlanResult", module = "armkit", frozen)]
pub struct PyPlanResult {
    /// "exact", "timeout", "approximate", "invalid_start" or "invalid_goal".
    #[pyo3(get)]
    status: &'static str,
    path: Vec<f64>,
    dof: usize,
    /// Index into `goals` of the goal reached.
    #[pyo3(get)]
    goal_index: Option<usize>,
    /// Wall-clock time of the planner [µs] (simplification and verification excluded).
    #[pyo3(get)]
    planning_time_us: f64,
    /// Time spent simplifying [µs].
    #[pyo3(get)]
    simplify_time_us: f64,
    /// Time spent verifying the final path at 1/128 rad (swept) and repairing it [µs].
    #[pyo3(get)]
    verify_time_us: f64,
    /// Length of `path` [rad] (weighted joint-space distance).
    #[pyo3(get)]
    path_length: f64,
    /// Length of the planner's path before simplification [rad].
    #[pyo3(get)]
    path_length_initial: f64,
    /// Configurations checked for collision.
    #[pyo3(get)]
    collision_checks: u64,
    /// Planner iterations.
    #[pyo3(get)]
    iterations: u64,
    /// Segments re-planned by the verification.
    #[pyo3(get)]
    repaired_segments: usize,
}

#[pymethods]
impl PyPlanResult {
    /// Waypoints (k, nq) [rad] joined by straight joint-space segments; (0, nq) without a
    /// path.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        output(py, &[self.path.len() / self.dof, self.dof], &self.path)
    }

    /// Whether a path to a goal was found (`status == "exact"`).
    #[getter]
    fn ok(&self) -> bool {
        self.status == "exact"
    }

    fn __repr__(&self) -> String {
        format!(
            "PlanResult(status={:?}, waypoints={}, path_length={:.3}, planning_time_us={:.0})",
            self.status,
            self.path.len() / self.dof,
            self.path_length,
            self.planning_time_us
        )
    }
}

/// One planning problem, read while holding the GIL.
struct Problem {
    scene: Scene,
    start: Vec<f64>,
    goals: Vec<Vec<f64>>,
}

fn read_problem(
    scene: &PyScene,
    start: &Bound<'_, PyAny>,
    goals: &Bound<'_, PyAny>,
    nq: usize,
) -> PyResult<Problem> {
    let start = Input::new(start, "start")?;
    let start = start.expect("start", &[nq])?.to_vec();
    let goals = Input::new(goals, "goals")?;
    let goals = match goals.batch("goals", &[nq])? {
        None => vec![goals.data().to_vec()],
        Some(_) => goals.data().chunks_exact(nq).map(<[f64]>::to_vec).collect(),
    };
    Ok(Problem {
        scene: scene.scene.clone(),
        start,
        goals,
    })
}

fn options(planner: &str, time_limit: f64, seed: u64, simplify: bool) -> Fallible<PlanOptions> {
    let planner: PlannerKind = planner.parse().map_err(Failure::from)?;
    let budget = Duration::try_from_secs_f64(time_limit)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| {
            Failure::input(format!(
                "time_limit = {time_limit}: expected a positive number of seconds"
            ))
        })?;
    Ok(PlanOptions {
        planner,
        termination: Termination::time(budget),
        seed,
        simplify,
        ..PlanOptions::default()
    })
}

fn solve(robot: &PlanningRobot, p: &Problem, options: &PlanOptions) -> Fallible<PyPlanResult> {
    let goal = Goal::any_of(p.goals.clone())?;
    let planned = robot.plan(&p.scene, &p.start, &goal, options)?;
    let space = JointSpace::from_model(robot.model())?;
    Ok(PyPlanResult {
        status: planned.solution.status.as_str(),
        dof: robot.model().nv(),
        path: planned.path.concat(),
        goal_index: planned.solution.goal_index,
        planning_time_us: planned.solution.planning_time.as_secs_f64() * 1e6,
        simplify_time_us: planned.simplify_time.as_secs_f64() * 1e6,
        verify_time_us: planned.verify_time.as_secs_f64() * 1e6,
        path_length: path_length(&space, &planned.path),
        path_length_initial: path_length(&space, &planned.solution.path),
        collision_checks: planned.collision_checks,
        iterations: planned.solution.iterations,
        repaired_segments: planned.repaired_segments,
    })
}

/// Plans from `start` (nq,) to any of `goals` ((nq,) or (k, nq)) in `scene`, then simplifies
/// (when `simplify`) and verifies the path at 1/128 rad in swept mode. `planner`: "rrt",
/// "rrtstar" or "rrtconnect"; `time_limit` [s]; `seed` makes the run repeatable. Runs with
/// the GIL released.
#[pyfunction]
#[pyo3(signature = (robot, scene, start, goals, planner="rrtconnect", time_limit=1.0, seed=0, simplify=true))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    robot: &Bound<'_, PyPlanningRobot>,
    scene: PyRef<'_, PyScene>,
    start: &Bound<'_, PyAny>,
    goals: &Bound<'_, PyAny>,
    planner: &str,
    time_limit: f64,
    seed: u64,
    simplify: bool,
) -> PyResult<PyPlanResult> {
    let robot = &robot.get().robot;
    let problem = read_problem(&scene, start, goals, robot.model().nv())?;
    let options = options(planner, time_limit, seed, simplify)?;
    Ok(py.detach(|| solve(robot, &problem, &options))?)
}

/// `plan` for every problem of `problems` (tuples `(scene, start, goals)` or dicts with those
/// keys) on `threads` threads, problems handed out one at a time; results in order.
#[pyfunction]
#[pyo3(signature = (robot, problems, threads=1, planner="rrtconnect", time_limit=1.0, seed=0, simplify=true))]
#[allow(clippy::too_many_arguments)]
pub fn plan_many(
    py: Python<'_>,
    robot: &Bound<'_, PyPlanningRobot>,
    problems: &Bound<'_, PyAny>,
    threads: usize,
    planner: &str,
    time_limit: f64,
    seed: u64,
    simplify: bool,
) -> PyResult<Py<PyList>> {
    check_threads(threads)?;
    let robot = &robot.get().robot;
    let nq = robot.model().nv();
    let options = options(planner, time_limit, seed, simplify)?;
    let mut list = Vec::new();
    for (i, item) in problems.try_iter()?.enumerate() {
        let item = item?;
        let (scene, start, goals) = if let Ok(d) = item.cast::<PyDict>() {
            let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
                d.get_item(k)?.ok_or_else(|| {
                    Failure::input(format!("problem {i}: no key {k:?} (scene, start, goals)"))
                        .into()
                })
            };
            (get("scene")?, get("start")?, get("goals")?)
        } else if let Ok(t) = item.cast::<PyTuple>() {
            if t.len() != 3 {
                return Err(Failure::input(format!(
                    "problem {i}: expected (scene, start, goals), got {} items",
                    t.len()
                ))
                .into());
            }
            (t.get_item(0)?, t.get_item(1)?, t.get_item(2)?)
        } else {
            return Err(Failure::input(format!(
                "problem {i}: expected a tuple (scene, start, goals) or a dict"
            ))
            .into());
        };
        let scene = scene.cast::<PyScene>()?.borrow();
        list.push(
            read_problem(&scene, &start, &goals, nq)
                .map_err(|e| prefix(py, e, &format!("problem {i}: ")))?,
        );
    }
    let results = py.detach(|| {
        map_items(
            list.len(),
            threads,
            || (),
            |i, _| solve(robot, &list[i], &options).map_err(|e| e.in_row(i)),
        )
    });
    let out = PyList::empty(py);
    for r in results {
        out.append(Py::new(py, r?)?)?;
    }
    Ok(out.unbind())
}

/// The same exception with `text` before its message.
fn prefix(py: Python<'_>, e: PyErr, text: &str) -> PyErr {
    let message = format!("{text}{}", e.value(py));
    PyErr::from_type(e.get_type(py), message)
}
