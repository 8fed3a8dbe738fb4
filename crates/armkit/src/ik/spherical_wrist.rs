//! Analytic IK for 6R arms with parallel axes 2, 3 and a spherical wrist (axes 4, 5, 6 through
//! one point): RealMan RM65, Puma 560 (with its shoulder offset), KUKA, ABB and Fanuc 6R arms.
//! Up to 8 solutions.
//!
//! Method: the classic decoupling of Pieper (D. L. Pieper, "The kinematics of manipulators under
//! computer control", Stanford, 1968): the wrist centre follows from the target pose, joints
//! 1–3 place it, and the remaining rotation `R36 = R4·R5·R6` is an Euler-angle decomposition.
//! It is written with the subproblems of IK-Geo (A. J. Elias and J. T. Wen, arXiv:2211.05737,
//! 2022, "spherical wrist, two parallel axes") on the model's own axes, so the wrist axes need
//! not be mutually orthogonal; for the usual orthogonal wrist step 4 is the ZYZ decomposition.
//! With `w = p_0T − R_06·p_6T` the wrist centre and `h` the direction of axes 2, 3:
//! 1. `hᵀ·R1ᵀ·(w − p01) = hᵀ·(p12 + p23 + p34)`: subproblem 4, `q1` (free when the wrist centre
//!    is on axis 1 and there is no shoulder offset: shoulder singularity);
//! 2. `|p23 + R3·p34| = |R1ᵀ·(w − p01) − p12|`: subproblem 3, `q3` (elbow up / down);
//! 3. `R2·(p23 + R3·p34) = R1ᵀ·(w − p01) − p12`: subproblem 1, `q2`;
//! 4. `rot(h4, −q4)·R36·h6 = rot(h5, q5)·h6`: subproblem 2, `(q4, q5)` (two wrist flips; `q4`
//!    free at the wrist singularity, where the seed's value is kept), then subproblem 1 for `q6`.
//!
//! All vectors in the base frame at `q = 0`; angles [rad], lengths [m].

use nalgebra::Vector3;

use super::detect::{fingerprint, spherical_pattern, Ideal, DEFAULT_TOLERANCE, POLISH_ABOVE};
use super::poe::Chain6;
use super::subproblem::{rotate, rotate_sc, sp1, sp2, sp3, sp4, Sp2};
use super::{roots, Collector, IkError, JointBounds, Singularity, Solutions};
use crate::spatial::Se3;
use crate::Model;

/// Relative band in which subproblem roots are merged into one tangent root.
const TANGENT: f64 = 1e-12;

/// Analytic solver for the spherical-wrist family, built for one model and frame.
#[derive(Clone, Debug)]
pub struct SphericalWristSolver {
    model_name: String,
    fingerprint: u64,
    frame: usize,
    g: Ideal,
    /// `hᵀ·(p12 + p23 + p34)` [m]: the shoulder offset along axes 2, 3.
    offset: f64,
    /// A unit vector perpendicular to axis 6.
    perp6: Vector3<f64>,
    chain: Chain6,
    polish_all: bool,
    bounds: JointBounds,
    /// A solution is flagged singular when the relevant sine (or root separation) is below
    /// this value [rad]; the shoulder test uses it as a distance [m]. Default 1e-6.
    pub singular_tolerance: f64,
    /// Wrap solutions into the joint limits and drop those that cannot be (default true).
    pub apply_limits: bool,
}

impl SphericalWristSolver {
    /// Builds the solver for the chain from the base to `frame` (which must match the
    /// spherical-wrist pattern within [`DEFAULT_TOLERANCE`]).
    pub fn new(model: &Model, frame: usize) -> Result<Self, IkError> {
        Self::with_tolerance(model, frame, DEFAULT_TOLERANCE)
    }

    /// Builds the solver with a detection tolerance [rad, m].
    pub fn with_tolerance(model: &Model, frame: usize, tol: f64) -> Result<Self, IkError> {
        let chain = Chain6::from_model(model, frame, "spherical_wrist")?;
        let g = spherical_pattern(&chain, tol).map_err(|reason| IkError::NotApplicable {
            solver: "spherical_wrist",
            reason,
        })?;
        let h6 = g.h[5];
        let pick = if h6.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        Ok(Self {
            model_name: model.name.clone(),
            fingerprint: fingerprint(model, frame),
            frame,
            offset: g.h[1].dot(&(g.p[1] + g.p[2] + g.p[3])),
            perp6: h6.cross(&pick).normalize(),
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
    /// Errors as [`super::UrSolver::solve`].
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
        let shoulder_near = h[0].cross(&e1).norm() < tol;
        // R36 = (R1·R2·R3)ᵀ·R06 is only needed on h6 and on a perpendicular of it.
        let (u6, w6) = (r06 * h[5], r06 * self.perp6);
        let (q1s, n1, res1, sing1) =
            roots(sp4(&e1, &h[0], &h[1], self.offset, TANGENT), free[0], tol);
        for &q1 in &q1s[..n1] {
            let (s1, c1) = q1.sin_cos();
            let v = rotate_sc(&h[0], -s1, c1, &e1) - p[1];
            let (u1, w1) = (
                rotate_sc(&h[0], -s1, c1, &u6),
                rotate_sc(&h[0], -s1, c1, &w6),
            );
            let (q3s, n3, res3, elbow) =
                roots(sp3(&h[2], &p[3], &(-p[2]), v.norm(), TANGENT), free[2], tol);
            for &q3 in &q3s[..n3] {
                let y = p[2] + rotate(&h[2], q3, &p[3]);
                let q2 = sp1(&h[1], &y, &v).unwrap_or(free[1]);
                let (s2, c2) = q2.sin_cos();
                let (s3, c3) = q3.sin_cos();
                let back =
                    |x: &Vector3<f64>| rotate_sc(&h[2], -s3, c3, &rotate_sc(&h[1], -s2, c2, x));
                let (a6, b6) = (back(&u1), back(&w1)); // R36·h6, R36·perp6
                let wrist = h[3].cross(&a6).norm() < tol;
                let mut wrists = [(0.0, 0.0); 2];
                let mut res_w = 0.0;
                let nw = match sp2(&h[3], &a6, &h[4], &h[5]) {
                    Sp2::Exact(s, n) => {
                        for (w, (t1, t2)) in wrists.iter_mut().zip(s) {
                            *w = (-t1, t2);
                        }
                        n
                    }
                    Sp2::FreeFirst => {
                        let q4 = free[3];
                        let target6 = rotate(&h[3], -q4, &a6);
                        wrists[0] = (q4, sp1(&h[4], &h[5], &target6).unwrap_or(0.0));
                        1
                    }
                    Sp2::LeastSquares(t1, t2) => {
                        res_w = (rotate(&h[3], t1, &a6) - rotate(&h[4], t2, &h[5])).norm();
                        wrists[0] = (-t1, t2);
                        1
                    }
                };
                for &(q4, q5) in &wrists[..nw] {
                    let x = rotate(&h[4], -q5, &rotate(&h[3], -q4, &b6)); // R45ᵀ·R36·perp6
                    let q6 = sp1(&h[5], &self.perp6, &x).unwrap_or(0.0);
                    let q = [q1, q2, q3, q4, q5, q6];
                    let residual = res1.max(res3).max(res_w);
                    if residual > 0.0 {
                        c.least_squares(q, residual);
                    } else {
                        c.exact(
                            q,
                            Singularity {
                                wrist,
                                shoulder: sing1 || shoulder_near,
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
