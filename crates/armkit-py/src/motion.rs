//! Trajectories (`armkit.time_optimal`, `armkit.cubic_spline`) and hand-eye calibration
//! (`armkit.calibrate_hand_eye`).

use armkit::calibration::{
    calibrate_hand_eye as calibrate, pose_from_matrix, HandEyeOptions, Method, PoseList, Setup,
};
use armkit::trajectory::{
    geometric_path, time_optimal as topp, CubicSpline, JointLimits, JointSample, KnotSpacing,
    ToppOptions, Trajectory,
};
use nalgebra::{Isometry3, Matrix4};
use pyo3::prelude::*;

use crate::array::{output, Input};
use crate::errors::{Failure, Fallible};

/// A timed joint trajectory; positions [rad], velocities [rad/s], accelerations [rad/s²].
#[pyclass(name = "Trajectory", module = "armkit", frozen)]
pub struct PyTrajectory {
    inner: Box<dyn Trajectory + Send + Sync>,
}

#[pymethods]
impl PyTrajectory {
    /// Duration [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// `(q, v, a)` at times `t` [s] (a number or an array of shape (T,); clamped to the
    /// trajectory): arrays (n,) or (T, n).
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let times = Input::new(t, "t")?;
        let n = self.inner.dof();
        let scalar = times.shape().is_empty();
        if !scalar && times.shape().len() != 1 {
            return Err(Failure::input("t must be a number or a 1-D array of times").into());
        }
        let ts = times.data();
        let mut sample = JointSample::new(n);
        let (mut q, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
        for &t in ts {
            let t = self.inner.start_time() + t;
            self.inner
                .sample_into(t, &mut sample)
                .map_err(Failure::from)?;
            q.extend_from_slice(&sample.position);
            v.extend_from_slice(&sample.velocity);
            a.extend_from_slice(&sample.acceleration);
        }
        let shape = if scalar { vec![n] } else { vec![ts.len(), n] };
        Ok((
            output(py, &shape, &q),
            output(py, &shape, &v),
            output(py, &shape, &a),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory(dof={}, duration={:.4} s)",
            self.inner.dof(),
            self.inner.duration()
        )
    }
}

fn waypoints(path: &Bound<'_, PyAny>) -> PyResult<(Vec<Vec<f64>>, usize)> {
    let p = Input::new(path, "path")?;
    let [_, n] = p.shape() else {
        return Err(Failure::input(format!(
            "path must have shape (N, n), got {}",
            crate::array::shape_text(p.shape())
        ))
        .into());
    };
    let n = *n;
    Ok((
        p.data()
            .chunks_exact(n.max(1))
            .map(<[f64]>::to_vec)
            .collect(),
        n,
    ))
}

fn limits(v_max: &Bound<'_, PyAny>, a_max: &Bound<'_, PyAny>, n: usize) -> PyResult<JointLimits> {
    let v = Input::new(v_max, "v_max")?;
    let a = Input::new(a_max, "a_max")?;
    let v = v.expect("v_max", &[n])?.to_vec();
    let a = a.expect("a_max", &[n])?.to_vec();
    Ok(JointLimits::new(v, a).map_err(Failure::from)?)
}

/// Time-optimal rest-to-rest timing (TOPP-RA) of the natural cubic spline through the
/// waypoints `path` (N, n) [rad] (chord-length knots) under per-joint `v_max` [rad/s] and
/// `a_max` [rad/s²]; `grid_points` of the path parameter.
#[pyfunction]
#[pyo3(signature = (path, v_max, a_max, grid_points=1000))]
pub fn time_optimal(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    v_max: &Bound<'_, PyAny>,
    a_max: &Bound<'_, PyAny>,
    grid_points: usize,
) -> PyResult<PyTrajectory> {
    let (points, n) = waypoints(path)?;
    let limits = limits(v_max, a_max, n)?;
    let trajectory = py.detach(|| -> Fallible<_> {
        let spline = geometric_path(&points, KnotSpacing::ChordLength)?;
        Ok(topp(
            &spline,
            &limits,
            &ToppOptions::with_grid_points(grid_points),
        )?)
    })?;
    Ok(PyTrajectory {
        inner: Box::new(trajectory),
    })
}

/// Cubic spline through `waypoints` (N, n) [rad] at increasing `times` (N,) [s]: natural
/// (zero end accelerations) or clamped (zero end velocities, `clamped=True`).
#[pyfunction]
#[pyo3(signature = (times, waypoints, clamped=false))]
pub fn cubic_spline(
    times: &Bound<'_, PyAny>,
    waypoints: &Bound<'_, PyAny>,
    clamped: bool,
) -> PyResult<PyTrajectory> {
    let (points, n) = self::waypoints(waypoints)?;
    let t = Input::new(times, "times")?;
    let t = t.expect("times", &[points.len()])?;
    let spline = if clamped {
        CubicSpline::clamped(t, &points, &vec![0.0; n], &vec![0.0; n])
    } else {
        CubicSpline::natural(t, &points)
    }
    .map_err(Failure::from)?;
    Ok(PyTrajectory {
        inner: Box::new(spline),
    })
}

/// The result of `calibrate_hand_eye`.
#[pyclass(name = "HandEyeResult", module = "armkit", frozen)]
pub struct PyHandEyeResult {
    x: Isometry3<f64>,
    target: Isometry3<f64>,
    /// Method used.
    #[pyo3(get)]
    method: &'static str,
    /// RMS rotation residual over the kept pairs [deg].
    #[pyo3(get)]
    rot_rms_deg: f64,
    /// RMS translation residual over the kept pairs [mm].
    #[pyo3(get)]
    trans_rms_mm: f64,
    /// Indices of pose pairs rejected as outliers (robust mode).
    #[pyo3(get)]
    rejected: Vec<usize>,
}

fn matrix<'py>(py: Python<'py>, iso: &Isometry3<f64>) -> Bound<'py, PyAny> {
    let m = iso.to_homogeneous();
    let mut rows = [0.0; 16];
    crate::array::rows_of(&m, &mut rows);
    output(py, &[4, 4], &rows)
}

#[pymethods]
impl PyHandEyeResult {
    /// X (4×4, [m]): `gripper_t_camera` (eye-in-hand) or `base_t_camera` (eye-to-hand).
    #[getter]
    #[allow(non_snake_case)]
    fn X<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.x)
    }

    /// The fixed target: `base_t_target` (eye-in-hand) or `gripper_t_target` (eye-to-hand).
    #[getter]
    fn target<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        matrix(py, &self.target)
    }
}

fn pose_list(obj: &Bound<'_, PyAny>, what: &str, list: PoseList) -> PyResult<Vec<Isometry3<f64>>> {
    let a = Input::new(obj, what)?;
    let n = a
        .batch(what, &[4, 4])?
        .ok_or_else(|| Failure::input(format!("{what} must have shape (N, 4, 4)")))?;
    let mut out = Vec::with_capacity(n);
    for (i, m) in a.data().chunks_exact(16).enumerate() {
        out.push(pose_from_matrix(&Matrix4::from_row_slice(m), list, i).map_err(Failure::from)?);
    }
    Ok(out)
}

/// Hand-eye calibration A·X = X·B from `robot_poses` (N, 4, 4) = `base_t_gripper` and
/// `camera_poses` (N, 4, 4) = `camera_t_target` [m]. `method`: "seed", "tsai", "park",
/// "daniilidis" or "refine" (maximum likelihood from Park–Martin); `robust`: reject outlier
/// pairs; `eye_to_hand`: camera fixed in the world.
#[pyfunction]
#[pyo3(signature = (robot_poses, camera_poses, method="refine", robust=false, eye_to_hand=false))]
pub fn calibrate_hand_eye(
    py: Python<'_>,
    robot_poses: &Bound<'_, PyAny>,
    camera_poses: &Bound<'_, PyAny>,
    method: &str,
    robust: bool,
    eye_to_hand: bool,
) -> PyResult<PyHandEyeResult> {
    let method = Method::ALL
        .into_iter()
        .find(|m| m.name() == method)
        .ok_or_else(|| {
            Failure::input(format!(
                "unknown method {method:?} (seed, tsai, park, daniilidis, refine)"
            ))
        })?;
    let robot = pose_list(robot_poses, "robot_poses", PoseList::GripperToBase)?;
    let camera = pose_list(camera_poses, "camera_poses", PoseList::TargetToCamera)?;
    let options = HandEyeOptions {
        method,
        setup: if eye_to_hand {
            Setup::EyeToHand
        } else {
            Setup::EyeInHand
        },
        robust,
        ..HandEyeOptions::default()
    };
    let c = py
        .detach(|| calibrate(&robot, &camera, &options))
        .map_err(Failure::from)?;
    Ok(PyHandEyeResult {
        x: c.x,
        target: c.target,
        method: c.method.name(),
        rot_rms_deg: c.report.rot_rms_deg,
        trans_rms_mm: c.report.trans_rms_mm,
        rejected: c.rejected,
    })
}
