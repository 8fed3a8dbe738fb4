//! Continuous robot collision along a joint-space segment q(t) = q0 + t·(q1 − q0), t ∈ [0, 1],
//! by conservative advancement with per-link displacement bounds: a point of link k moves at
//! most Σⱼ |Δqⱼ|·leverₖⱼ per unit t, so no contact can happen before distance / speed.

use nalgebra::Isometry3;

use super::check::RobotState;
use super::RobotGeometry;
use crate::error::{check_positive, CollisionError, Result};
use crate::query::continuous::{advance, ContinuousOptions};
use crate::scene::Scene;

/// Per-link, per-joint lever arms [m/rad]: an upper bound, over all configurations, on the
/// distance of any point of link k from the axis of revolute joint j (0 if j does not move k).
#[derive(Clone, Debug, PartialEq)]
pub struct JointSegmentBound {
    joint_count: usize,
    /// Row-major link_count × joint_count.
    lever: Vec<f64>,
}

impl JointSegmentBound {
    /// Bound from an explicit row-major `link_count × joint_count` lever table [m/rad].
    pub fn new(link_count: usize, joint_count: usize, lever: Vec<f64>) -> Result<Self> {
        if lever.len() != link_count * joint_count {
            return Err(CollisionError::LengthMismatch {
                what: "lever table",
                expected: link_count * joint_count,
                got: lever.len(),
            });
        }
        if let Some(&v) = lever.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(CollisionError::InvalidDimension {
                what: "lever arm",
                value: v,
            });
        }
        Ok(Self { joint_count, lever })
    }

    /// Bound for a kinematic tree of revolute joints: `parent_of[l]` is link l's parent,
    /// `joint_of_link[l]` the index of the movable joint that connects l to its parent (`None`
    /// for fixed joints and the root), and `origin_distance[l]` the length \[m\] of l's frame
    /// origin in its parent's frame. Link radii come from `robot`.
    pub fn serial_chain(
        robot: &RobotGeometry,
        parent_of: &[Option<usize>],
        joint_of_link: &[Option<usize>],
        joint_count: usize,
        origin_distance: &[f64],
    ) -> Result<Self> {
        let n = robot.link_count();
        for (what, len) in [
            ("parent_of", parent_of.len()),
            ("joint_of_link", joint_of_link.len()),
            ("origin_distance", origin_distance.len()),
        ] {
            if len != n {
                return Err(CollisionError::LengthMismatch {
                    what,
                    expected: n,
                    got: len,
                });
            }
        }
        let mut lever = vec![0.0; n * joint_count];
        for k in 0..n {
            let mut acc = robot.link_bounding_radius(k);
            let mut cur = k;
            for _ in 0..n {
                if let Some(j) = joint_of_link[cur] {
                    if j >= joint_count {
                        return Err(CollisionError::LinkOutOfRange {
                            link: j,
                            link_count: joint_count,
                        });
                    }
                    lever[k * joint_count + j] = acc;
                }
                acc += origin_distance[cur].abs();
                match parent_of[cur] {
                    Some(p) if p < n => cur = p,
                    _ => break,
                }
            }
        }
        Self::new(n, joint_count, lever)
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.joint_count
    }

    /// Upper bound on the speed [m per unit t] of any point of `link` when the joints move by
    /// `dq` over t ∈ [0, 1].
    #[inline]
    pub fn link_speed(&self, link: usize, dq: &[f64]) -> f64 {
        let row = &self.lever[link * self.joint_count..(link + 1) * self.joint_count];
        row.iter().zip(dq).map(|(l, d)| l * d.abs()).sum()
    }
}

/// Scratch buffers for [`RobotState::segment_time_of_contact`] (allocated once).
#[derive(Clone, Debug)]
pub struct SegmentWorkspace {
    q: Vec<f64>,
    dq: Vec<f64>,
    poses: Vec<Isometry3<f64>>,
    speed: Vec<f64>,
}

impl SegmentWorkspace {
    /// Buffers for `robot` with `joint_count` joints.
    pub fn new(robot: &RobotGeometry, joint_count: usize) -> Self {
        Self {
            q: vec![0.0; joint_count],
            dq: vec![0.0; joint_count],
            poses: vec![Isometry3::identity(); robot.link_count()],
            speed: vec![0.0; robot.link_count()],
        }
    }
}

impl RobotState {
    /// First time t ∈ [0, 1] at which the robot moving along q(t) = q0 + t·(q1 − q0) comes
    /// within `options.tolerance` of the scene or of itself, or `None`. `fk(q, poses)` fills the
    /// link world poses for joint vector `q`. Never misses a contact between two collision-free
    /// end configurations, provided `bound` is a true bound for the robot.
    #[allow(clippy::too_many_arguments)]
    pub fn segment_time_of_contact(
        &mut self,
        robot: &RobotGeometry,
        scene: &Scene,
        bound: &JointSegmentBound,
        q0: &[f64],
        q1: &[f64],
        mut fk: impl FnMut(&[f64], &mut [Isometry3<f64>]),
        ws: &mut SegmentWorkspace,
        options: &ContinuousOptions,
    ) -> Result<Option<f64>> {
        let nj = bound.joint_count();
        for (what, len) in [
            ("q0", q0.len()),
            ("q1", q1.len()),
            ("segment workspace", ws.q.len()),
        ] {
            if len != nj {
                return Err(CollisionError::LengthMismatch {
                    what,
                    expected: nj,
                    got: len,
                });
            }
        }
        if ws.poses.len() != robot.link_count() {
            return Err(CollisionError::LengthMismatch {
                what: "segment workspace links",
                expected: robot.link_count(),
                got: ws.poses.len(),
            });
        }
        if let Some(index) = q0.iter().chain(q1).position(|v| !v.is_finite()) {
            return Err(CollisionError::NonFiniteJoint { index: index % nj });
        }
        check_positive(options.tolerance, "continuous tolerance")?;
        for ((d, a), b) in ws.dq.iter_mut().zip(q0).zip(q1) {
            *d = b - a;
        }
        for k in 0..robot.link_count() {
            ws.speed[k] = bound.link_speed(k, &ws.dq);
        }
        let tol = options.tolerance;
        advance(options, |t| {
            for ((q, a), d) in ws.q.iter_mut().zip(q0).zip(&ws.dq) {
                *q = a + t * d;
            }
            fk(&ws.q, &mut ws.poses);
            self.update(robot, &ws.poses)?;
            let mut step = f64::INFINITY;
            for k in 0..robot.link_count() {
                let s = ws.speed[k];
                let upper = if s > 0.0 { s * step } else { tol * 2.0 };
                let d = self.link_scene_distance(robot, scene, k, upper.max(tol * 2.0))?;
                if d <= tol {
                    return Ok(None);
                }
                if s > 0.0 {
                    step = step.min(d / s);
                }
            }
            for &(a, b) in robot.self_pairs() {
                let s = ws.speed[a] + ws.speed[b];
                let upper = if s > 0.0 { s * step } else { tol * 2.0 };
                let d = self.link_pair_distance(robot, a, b, upper.max(tol * 2.0))?;
                if d <= tol {
                    return Ok(None);
                }
                if s > 0.0 {
                    step = step.min(d / s);
                }
            }
            Ok(Some(step))
        })
    }
}
