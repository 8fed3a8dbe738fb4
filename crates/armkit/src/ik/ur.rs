//! Analytic IK for 6R arms with three consecutive parallel axes (joints 2, 3, 4) and
//! intersecting axes 5 and 6: the Universal Robots geometry, up to 8 solutions.
//!
//! Method: the geometric form of the classic UR decomposition (K. P. Hawkins, "Analytic inverse
//! kinematics for the Universal Robots UR-5/UR-10 arms", Georgia Tech, 2013: the second row of
//! `T_1^4` is constant because joints 2–4 are parallel), written with the subproblems of IK-Geo
//! (A. J. Elias and J. T. Wen, arXiv:2211.05737, 2022, "three parallel axes, two intersecting")
//! on the model's own axes rather than on a DH table. With `h` the common direction of axes
//! 2–4, `p` the offsets of the [`Ideal`](super::detect) description and `e` the intersection of
//! axes 5 and 6 (from the target: `e = p_0T − R_06·p_6T`):
//! 1. `hᵀ·R1ᵀ·(e − p01) = hᵀ·(p12 + p23 + p34 + p45)` (the constant row): subproblem 4, `q1`;
//! 2. `hᵀ·R1ᵀ·R06·h6 = hᵀ·R5·h6`: subproblem 4, `q5`;
//! 3. `R6·(R06ᵀ·R1·h) = R5ᵀ·h`: subproblem 1, `q6` (free at the wrist singularity);
//! 4. `R234 = R1ᵀ·R06·R6ᵀ·R5ᵀ` is a rotation about `h`: subproblem 1 gives `q2 + q3 + q4`;
//! 5. the planar 3R problem `R2·(p23 + R3·p34) = R1ᵀ·(e − p01) − p12 − R234·p45`:
//!    subproblem 3 for `q3`, subproblem 1 for `q2`, and `q4` from the sum.
//!
//! All vectors in the base frame at `q = 0`; angles [rad], lengths [m].

use nalgebra::Vector3;

use super::detect::{fingerprint, ur_pattern, Ideal, DEFAULT_TOLERANCE, POLISH_ABOVE};
use super::poe::Chain6;
use super::subproblem::{rotate, rotate_sc, sp1, sp3, sp4};
use super::{roots, Collector, IkError, JointBounds, Singularity, Solutions};
use crate::spatial::{so3, Se3};
use crate::Model;

/// Relative band in which subproblem roots are merged into one tangent root.
const TANGENT: f64 = 1e-12;

/// Analytic solver for the UR family, built for one model and frame.
#[derive(Clone, Debug)]
pub struct UrSolver {
    model_name: String,
    fingerprint: u64,
    frame: usize,
    g: Ideal,
    /// `hᵀ·(p12 + p23 + p34 + p45)` [m]: the constant second row of `T_1^4`.
    offset: f64,
    /// A unit vector perpendicular to `h`.
    perp: Vector3<f64>,
    /// `hᵢ = signᵢ·h` for joints 3 and 4.
    sign3: f64,
    sign4: f64,
    /// The exact chain (Newton polishing of near-singular or nearly-ideal solutions).
    chain: Chain6,
    polish_all: bool,
    bounds: JointBounds,
    /// A solution is flagged singular when the relevant sine (or root separation) is below
    /// this value [rad]; the shoulder test uses it as a distance [m]. Default 1e-6.
    pub singular_tolerance: f64,
    /// Wrap solutions into the joint limits and drop those that cannot be (default true).
    pub apply_limits: bool,
}

impl UrSolver {
    /// Builds the solver for the chain from the base to `frame` (which must match the UR
    /// pattern within [`DEFAULT_TOLERANCE`]).
    pub fn new(model: &Model, frame: usize) -> Result<Self, IkError> {
        Self::with_tolerance(model, frame, DEFAULT_TOLERANCE)
    }

    /// Builds the solver with a detection tolerance [rad, m].
    pub fn with_tolerance(model: &Model, frame: usize, tol: f64) -> Result<Self, IkError> {
        let chain = Chain6::from_model(model, frame, "ur")?;
        let g = ur_pattern(&chain, tol).map_err(|reason| IkError::NotApplicable {
            solver: "ur",
            reason,
        })?;
        let h = g.h[1];
        let offset = h.dot(&(g.p[1] + g.p[2] + g.p[3] + g.p[4]));
        let perp = h.cross(&g.h[0]).normalize();
        Ok(Self {
            model_name: model.name.clone(),
            fingerprint: fingerprint(model, frame),
            frame,
            sign3: g.h[2].dot(&h).signum(),
            sign4: g.h[3].dot(&h).signum(),
            offset,
            perp,
            polish_all: g.deviation > POLISH_ABOVE,
            chain,
            g,
            bounds: JointBounds::from_model(model),
            singular_tolerance: 1e-6,
            apply_limits: true,
        })
    }

    /// The frame this solver places.
    pub fn frame(&self) -> usize {
        self.frame
    }

    /// The joint limits solutions are wrapped into.
    pub fn bounds(&self) -> &JointBounds {
        &self.bounds
    }

    /// Every solution for `base_t_frame = target` into `out` (cleared first), each wrapped
    /// into the joint limits. `seed` [rad] supplies the value of a joint left free by a
    /// singularity (0 without a seed). Allocation-free.
    ///
    /// Errors: [`IkError::Unreachable`] (with a least-squares configuration that is not a
    /// solution), [`IkError::OutsideLimits`], [`IkError::ModelMismatch`] when `model` is not
    /// the model the solver was built for, and [`IkError::Input`] for a non-finite target.
    pub fn solve(
        &self,
        model: &Model,
        target: &Se3,
        seed: Option<&[f64; 6]>,
        out: &mut Solutions,
    ) -> Result<(), IkError> {
        super::check_request(
            model,
            self.frame,
            self.fingerprint,
            &self.model_name,
            target,
        )?;
        out.clear();
        let free = seed.copied().unwrap_or([0.0; 6]);
        let tol = self.singular_tolerance;
        let (h, p) = (&self.g.h, &self.g.p);
        let axis = h[1];
        let r06 = target.rotation * self.g.r_6t.transpose();
        let e1 = target.translation - r06 * p[6] - p[0];
        let mut c = Collector {
            out,
            bounds: &self.bounds,
            apply_limits: self.apply_limits,
            chain: &self.chain,
            polish_all: self.polish_all,
            target,
            exact: 0,
            least_squares: None,
        };
        // 1. q1 from the constant row.
        let (q1s, n1, res1, sing1) =
            roots(sp4(&e1, &h[0], &axis, self.offset, TANGENT), free[0], tol);
        for &q1 in &q1s[..n1] {
            let r1 = so3::exp(&(h[0] * q1));
            let m = r1.transpose() * r06; // R234·R5·R6
                                          // 2. q5.
            let d5 = axis.dot(&(m * h[5]));
            let (q5s, n5, res5, _) = roots(sp4(&axis, &h[4], &h[5], d5, TANGENT), free[4], tol);
            for &q5 in &q5s[..n5] {
                let (s5, c5) = q5.sin_cos();
                let r5t_h = rotate_sc(&h[4], -s5, c5, &axis);
                // 3. q6 (free when axis 6 lines up with axes 2–4).
                let wrist = h[5].cross(&r5t_h).norm() < tol;
                let q6 = sp1(&h[5], &(m.transpose() * axis), &r5t_h).unwrap_or(free[5]);
                let (s6, c6) = q6.sin_cos();
                // 4. q2 + q3 + q4 from R234 = m·R6ᵀ·R5ᵀ applied to vectors.
                let r234 =
                    |x: &Vector3<f64>| m * rotate_sc(&h[5], -s6, c6, &rotate_sc(&h[4], -s5, c5, x));
                let psi = sp1(&axis, &self.perp, &r234(&self.perp)).unwrap_or(0.0);
                // 5. Planar 3R.
                let v = r1.transpose() * e1 - p[1] - r234(&p[4]);
                let (q3s, n3, res3, elbow) =
                    roots(sp3(&h[2], &p[3], &(-p[2]), v.norm(), TANGENT), free[2], tol);
                for &q3 in &q3s[..n3] {
                    let y = p[2] + rotate(&h[2], q3, &p[3]);
                    let q2 = sp1(&axis, &y, &v).unwrap_or(free[1]);
                    let q4 = self.sign4 * (psi - q2 - self.sign3 * q3);
                    let q = [q1, q2, q3, q4, q5, q6];
                    let residual = res1.max(res5).max(res3);
                    if residual > 0.0 {
                        c.least_squares(q, residual);
                    } else {
                        c.exact(
                            q,
                            Singularity {
                                wrist,
                                shoulder: sing1,
                                elbow,
                            },
                        );
                    }
                }
            }
        }
        c.finish()
    }
}
