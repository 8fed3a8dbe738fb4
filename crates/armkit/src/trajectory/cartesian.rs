//! Cartesian paths: straight line and circular arc with orientation slerp, converted to joint
//! space through a caller-supplied inverse-kinematics closure.
//!
//! Algorithm: position by linear interpolation or along the circle through three points (centre
//! from the circumcentre formula, angle measured in the arc's plane), orientation by quaternion
//! spherical linear interpolation (K. Shoemake, "Animating rotation with quaternion curves",
//! SIGGRAPH 1985), both at the same path fraction. Conversion samples the path, calls the IK
//! closure with the previous joint vector so that it can pick the solution nearest to it (one
//! branch), and stops with an error at a failed IK call (unreachable, singular, outside limits)
//! or at a step larger than the allowed joint step (branch switch near a singularity) instead
//! of jumping.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::{check_vector, TrajectoryError};

/// Straight line between two poses \[m\], orientation slerped.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSegment {
    /// Start pose of the tool in the base frame.
    pub base_t_start: Isometry3<f64>,
    /// End pose of the tool in the base frame.
    pub base_t_end: Isometry3<f64>,
}

/// Circular arc from the start pose's position through `via` to the end pose's position \[m\],
/// orientation slerped from start to end.
#[derive(Debug, Clone, PartialEq)]
pub struct CircularArc {
    /// Start pose of the tool in the base frame.
    pub base_t_start: Isometry3<f64>,
    /// A point on the arc strictly between start and end, in the base frame \[m\].
    pub via: Point3<f64>,
    /// End pose of the tool in the base frame.
    pub base_t_end: Isometry3<f64>,
}

/// A Cartesian path parameterised by the fraction `f ∈ [0, 1]`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CartesianPath {
    /// Straight line.
    Line(LinearSegment),
    /// Circular arc.
    Arc(CircularArc),
}

/// Precomputed circle: centre, radius, in-plane axes, swept angle.
struct Circle {
    centre: Vector3<f64>,
    radius: f64,
    u: Vector3<f64>,
    w: Vector3<f64>,
    angle: f64,
}

fn circle(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> Result<Circle, TrajectoryError> {
    let (pa, pb, pc) = (a.coords, b.coords, c.coords);
    let x = pa - pc;
    let y = pb - pc;
    let cross = x.cross(&y);
    let scale = x.norm().max(y.norm()).max(f64::MIN_POSITIVE);
    if cross.norm() <= 1e-12 * scale * scale {
        return Err(TrajectoryError::DegenerateGeometry {
            reason: "arc points are collinear or coincide",
        });
    }
    let centre = pc
        + (y * x.norm_squared() - x * y.norm_squared()).cross(&cross)
            / (2.0 * cross.norm_squared());
    let normal = (pb - pa).cross(&(pc - pb)).normalize();
    let radius = (pa - centre).norm();
    let u = (pa - centre) / radius;
    let w = normal.cross(&u);
    let rel = pc - centre;
    let mut angle = rel.dot(&w).atan2(rel.dot(&u));
    if angle <= 0.0 {
        angle += std::f64::consts::TAU;
    }
    Ok(Circle {
        centre,
        radius,
        u,
        w,
        angle,
    })
}

fn slerp(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, f: f64) -> UnitQuaternion<f64> {
    // Shortest way: flip the sign of b when the quaternions point apart.
    let b = if a.coords.dot(&b.coords) < 0.0 {
        UnitQuaternion::new_unchecked(-b.into_inner())
    } else {
        *b
    };
    a.try_slerp(&b, f, 1e-12).unwrap_or(b)
}

impl CartesianPath {
    /// Checks the geometry (finite poses, non-degenerate arc).
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        let (s, e) = self.end_poses();
        let finite = |p: &Isometry3<f64>| {
            p.translation
                .vector
                .iter()
                .chain(p.rotation.coords.iter())
                .all(|x| x.is_finite())
        };
        if !finite(s) || !finite(e) {
            return Err(TrajectoryError::NonFinite {
                what: "pose",
                index: 0,
            });
        }
        if let CartesianPath::Arc(arc) = self {
            if !arc.via.coords.iter().all(|x| x.is_finite()) {
                return Err(TrajectoryError::NonFinite {
                    what: "via",
                    index: 0,
                });
            }
            circle(
                &s.translation.vector.into(),
                &arc.via,
                &e.translation.vector.into(),
            )?;
        }
        Ok(())
    }

    fn end_poses(&self) -> (&Isometry3<f64>, &Isometry3<f64>) {
        match self {
            CartesianPath::Line(l) => (&l.base_t_start, &l.base_t_end),
            CartesianPath::Arc(a) => (&a.base_t_start, &a.base_t_end),
        }
    }

    /// Length of the positional path \[m\].
    pub fn length(&self) -> Result<f64, TrajectoryError> {
        self.validate()?;
        Ok(match self {
            CartesianPath::Line(l) => {
                (l.base_t_end.translation.vector - l.base_t_start.translation.vector).norm()
            }
            CartesianPath::Arc(a) => {
                let c = circle(
                    &a.base_t_start.translation.vector.into(),
                    &a.via,
                    &a.base_t_end.translation.vector.into(),
                )?;
                c.radius * c.angle
            }
        })
    }

    /// Pose at the fraction `f ∈ [0, 1]` (clamped) of the path.
    pub fn pose_at(&self, f: f64) -> Result<Isometry3<f64>, TrajectoryError> {
        self.validate()?;
        Ok(self.pose_at_unchecked(f))
    }

    fn pose_at_unchecked(&self, f: f64) -> Isometry3<f64> {
        let f = f.clamp(0.0, 1.0);
        let (s, e) = self.end_poses();
        let rotation = slerp(&s.rotation, &e.rotation, f);
        let position = match self {
            CartesianPath::Line(_) => s.translation.vector.lerp(&e.translation.vector, f),
            CartesianPath::Arc(a) => match circle(
                &s.translation.vector.into(),
                &a.via,
                &e.translation.vector.into(),
            ) {
                Ok(c) => {
                    let th = f * c.angle;
                    c.centre + c.radius * (c.u * th.cos() + c.w * th.sin())
                }
                Err(_) => s.translation.vector.lerp(&e.translation.vector, f),
            },
        };
        Isometry3::from_parts(Translation3::from(position), rotation)
    }
}

/// Options of [`cartesian_to_joints`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CartesianSampleOptions {
    /// Number of samples along the path, including both ends (≥ 2).
    pub samples: usize,
    /// Largest allowed change of any joint between consecutive samples \[rad\].
    pub max_joint_step: f64,
}

impl CartesianSampleOptions {
    /// `samples` samples with at most `max_joint_step` \[rad\] per step.
    pub fn new(samples: usize, max_joint_step: f64) -> Self {
        Self {
            samples,
            max_joint_step,
        }
    }
}

/// Samples `path` uniformly in its fraction and converts every pose to joints with `ik`, which is
/// given the pose and the previous joint vector (`q_start` for the first sample) and must return
/// the solution nearest to it, or `None` when there is none (unreachable, singular, outside the
/// joint limits). Returns one joint vector \[rad\] per sample. Fails with
/// [`TrajectoryError::IkFailed`] or [`TrajectoryError::JointJump`] instead of jumping.
pub fn cartesian_to_joints<F>(
    path: &CartesianPath,
    q_start: &[f64],
    options: &CartesianSampleOptions,
    mut ik: F,
) -> Result<Vec<Vec<f64>>, TrajectoryError>
where
    F: FnMut(&Isometry3<f64>, &[f64]) -> Option<Vec<f64>>,
{
    path.validate()?;
    let dof = q_start.len();
    check_vector("q_start", q_start, dof)?;
    if options.samples < 2 {
        return Err(TrajectoryError::InvalidParameter {
            what: "samples",
            value: options.samples as f64,
        });
    }
    if !(options.max_joint_step.is_finite() && options.max_joint_step > 0.0) {
        return Err(TrajectoryError::InvalidParameter {
            what: "max_joint_step",
            value: options.max_joint_step,
        });
    }
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(options.samples);
    for index in 0..options.samples {
        let fraction = index as f64 / (options.samples - 1) as f64;
        let pose = path.pose_at_unchecked(fraction);
        let prev = out.last().map_or(q_start, |q| q.as_slice());
        let q = ik(&pose, prev).ok_or(TrajectoryError::IkFailed { index, fraction })?;
        if q.len() != dof || q.iter().any(|x| !x.is_finite()) {
            return Err(TrajectoryError::IkFailed { index, fraction });
        }
        for (joint, (&a, &b)) in prev.iter().zip(&q).enumerate() {
            let delta = (b - a).abs();
            if delta > options.max_joint_step {
                return Err(TrajectoryError::JointJump {
                    index: index.saturating_sub(1),
                    joint,
                    delta,
                    max_delta: options.max_joint_step,
                });
            }
        }
        out.push(q);
    }
    Ok(out)
}
