//! Family detection: which analytic solver (if any) applies to a model.
//!
//! Detection looks only at the model's joint axes and placements at `q = 0`, in the base frame
//! (never at a DH table), so that DH, modified-DH and URDF descriptions of one arm are
//! detected alike. A chain of six revolute joints in series is
//! - [`Family::Ur`] when axes 2, 3, 4 are parallel, axes 5 and 6 intersect, and neither axis 1
//!   nor axis 5 is parallel to axes 2–4;
//! - [`Family::SphericalWrist`] when axes 2 and 3 are parallel, axis 1 is not parallel to them,
//!   and axes 4, 5, 6 pass through one point with consecutive wrist axes not parallel;
//! - [`Family::Numeric`] otherwise (including 7-DOF arms and branched models).
//!
//! "Parallel" means `|hᵢ × hⱼ| ≤ tol` and "intersect" means a distance between the lines of at
//! most `tol` \[m\]. From the pattern the analytic solvers take an idealised IK-Geo kinematic
//! description ([`Ideal`]); when the model deviates from it by more than round-off their
//! solutions are polished by Newton steps on the exact chain.

use nalgebra::{Matrix3, Vector3};

use super::poe::{common_point, parallel, Chain6};
use super::IkError;
use crate::model::Axis;
use crate::Model;

/// Default detection tolerance [rad for directions, m for distances].
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// Deviation from the ideal geometry above which analytic solutions are Newton-polished.
pub(crate) const POLISH_ABOVE: f64 = 1e-13;

/// A solver family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Family {
    /// Three consecutive parallel axes (joints 2–4) and intersecting axes 5, 6: [`super::UrSolver`].
    Ur,
    /// Parallel axes 2, 3 and a spherical wrist: [`super::SphericalWristSolver`].
    SphericalWrist,
    /// Any chain: [`super::NumericIk`].
    Numeric,
}

impl Family {
    /// `"ur"`, `"spherical_wrist"` or `"numeric"`.
    pub fn name(&self) -> &'static str {
        match self {
            Family::Ur => "ur",
            Family::SphericalWrist => "spherical_wrist",
            Family::Numeric => "numeric",
        }
    }
}

/// The family of the chain from the base to `frame`, within `tol`. Errors only for an unknown
/// frame.
pub fn detect(model: &Model, frame: usize, tol: f64) -> Result<Family, IkError> {
    if frame >= model.frames.len() {
        return Err(IkError::Input(crate::Error::UnknownFrame {
            name: format!("#{frame}"),
        }));
    }
    let Ok(chain) = Chain6::from_model(model, frame, "analytic") else {
        return Ok(Family::Numeric);
    };
    if ur_pattern(&chain, tol).is_ok() {
        Ok(Family::Ur)
    } else if spherical_pattern(&chain, tol).is_ok() {
        Ok(Family::SphericalWrist)
    } else {
        Ok(Family::Numeric)
    }
}

/// An idealised IK-Geo kinematic description of a 6R chain, base frame at `q = 0`:
/// `R_0T = R1…R6·R_6T`, `p_0T = p01 + R1·p12 + … + R1…R6·p6T` with `Ri = rot(h[i], qi)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ideal {
    /// Unit axes (the parallel group made exactly parallel, with the model's signs).
    pub h: [Vector3<f64>; 6],
    /// `p01, p12, …, p56, p6T` [m].
    pub p: [Vector3<f64>; 7],
    /// `R_6T`: the frame's orientation at `q = 0`.
    pub r_6t: Matrix3<f64>,
    /// Largest deviation of the model from this ideal [rad or m].
    pub deviation: f64,
}

fn sign(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    if a.dot(b) >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Builds the description from points chosen on each axis (`pts[i]` on axis `i`).
fn ideal(chain: &Chain6, h: [Vector3<f64>; 6], pts: [Vector3<f64>; 6], deviation: f64) -> Ideal {
    let mut p = [Vector3::zeros(); 7];
    p[0] = pts[0];
    for i in 1..6 {
        p[i] = pts[i] - pts[i - 1];
    }
    p[6] = chain.home.translation - pts[5];
    Ideal {
        h,
        p,
        r_6t: chain.home.rotation,
        deviation,
    }
}

/// Checks the UR pattern (axes 2–4 parallel, axes 5 and 6 intersecting) and returns the ideal
/// description with the intersection of axes 5, 6 as their common point (`p56 = 0`).
pub(crate) fn ur_pattern(chain: &Chain6, tol: f64) -> Result<Ideal, String> {
    let h = &chain.h;
    let axis = h[1];
    for i in [2, 3] {
        if !parallel(&h[i], &axis, tol) {
            return Err(format!("axis {} is not parallel to axis 2", i + 1));
        }
    }
    if parallel(&h[0], &axis, tol) {
        return Err("axis 1 is parallel to axes 2-4".into());
    }
    if parallel(&h[4], &axis, tol) {
        return Err("axis 5 is parallel to axes 2-4".into());
    }
    if parallel(&h[4], &h[5], tol) {
        return Err("axes 5 and 6 are parallel".into());
    }
    let (w, dist) = common_point(&[(chain.o[4], h[4]), (chain.o[5], h[5])])
        .ok_or("axes 5 and 6 do not intersect")?;
    if dist > tol {
        return Err(format!("axes 5 and 6 miss each other by {dist:.3e} m"));
    }
    let dev = [2, 3]
        .iter()
        .map(|&i| h[i].cross(&axis).norm())
        .fold(dist, f64::max);
    let hi = [
        h[0],
        axis,
        axis * sign(&h[2], &axis),
        axis * sign(&h[3], &axis),
        h[4],
        h[5],
    ];
    Ok(ideal(
        chain,
        hi,
        [chain.o[0], chain.o[1], chain.o[2], chain.o[3], w, w],
        dev,
    ))
}

/// Checks the spherical-wrist pattern (axes 2, 3 parallel, axes 4–6 through one point) and
/// returns the ideal description with the wrist centre as the point of axes 4–6.
pub(crate) fn spherical_pattern(chain: &Chain6, tol: f64) -> Result<Ideal, String> {
    let h = &chain.h;
    let axis = h[1];
    if !parallel(&h[2], &axis, tol) {
        return Err("axes 2 and 3 are not parallel".into());
    }
    if parallel(&h[0], &axis, tol) {
        return Err("axis 1 is parallel to axes 2 and 3".into());
    }
    if parallel(&h[3], &h[4], tol) || parallel(&h[4], &h[5], tol) {
        return Err("consecutive wrist axes are parallel".into());
    }
    let (w, dist) = common_point(&[(chain.o[3], h[3]), (chain.o[4], h[4]), (chain.o[5], h[5])])
        .ok_or("wrist axes have no common point")?;
    if dist > tol {
        return Err(format!("wrist axes miss a common point by {dist:.3e} m"));
    }
    let dev = dist.max(h[2].cross(&axis).norm());
    let hi = [h[0], axis, axis * sign(&h[2], &axis), h[3], h[4], h[5]];
    Ok(ideal(
        chain,
        hi,
        [chain.o[0], chain.o[1], chain.o[2], w, w, w],
        dev,
    ))
}

/// The geometry that the kinematics of a frame depend on (every joint's parent, origin and
/// axis, and the frame's parent and origin), kept by a solver and compared on every call, so
/// that a solver built for one model refuses another: a few loads and comparisons, and no
/// hash collisions.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ChainKey {
    joints: Vec<(Option<usize>, Vector3<f64>, Axis)>,
    frame: Option<(Option<usize>, Vector3<f64>)>,
}

impl ChainKey {
    /// The key of `frame`'s chain in `model`.
    pub fn new(model: &Model, frame: usize) -> Self {
        Self {
            joints: model
                .joints
                .iter()
                .map(|j| (j.parent, j.placement.translation, j.axis))
                .collect(),
            frame: model
                .frames
                .get(frame)
                .map(|f| (f.parent, f.placement.translation)),
        }
    }

    /// Whether `frame`'s chain in `model` has this geometry (bit for bit; one branch per
    /// joint rather than one per coordinate).
    #[inline]
    pub fn matches(&self, model: &Model, frame: usize) -> bool {
        let same = |a: &Vector3<f64>, b: &Vector3<f64>| {
            ((a.x.to_bits() ^ b.x.to_bits())
                | (a.y.to_bits() ^ b.y.to_bits())
                | (a.z.to_bits() ^ b.z.to_bits()))
                == 0
        };
        self.joints.len() == model.joints.len()
            && self
                .joints
                .iter()
                .zip(&model.joints)
                .all(|(&(parent, t, axis), j)| {
                    (parent == j.parent) & same(&t, &j.placement.translation) & (axis == j.axis)
                })
            && match (&self.frame, model.frames.get(frame)) {
                (Some((parent, t)), Some(f)) => {
                    (*parent == f.parent) & same(t, &f.placement.translation)
                }
                (None, None) => true,
                _ => false,
            }
    }
}
