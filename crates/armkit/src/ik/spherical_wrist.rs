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
//! Every angle is carried as a `(sin, cos)` pair through the branches, `R2·R3` is the single
//! rotation `rot(h, q2 ± q3)`, and `R06 = R_0T·R_6Tᵀ` enters only on `h6` and on a perpendicular
//! of it; the joint values are taken by one batch of `atan2` at the end.
//!
//! All vectors in the base frame at `q = 0`; angles [rad], lengths [m].

use nalgebra::{Matrix3, Vector3};

use super::detect::{fingerprint, spherical_pattern, Ideal, DEFAULT_TOLERANCE, POLISH_ABOVE};
use super::poe::Chain6;
use super::subproblem::{rotate, sp1, SinCos, Sp2, Sp2Roots, Sp3, Sp4};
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
    /// `R_6Tᵀ`, so that `R06 = R_0T·R_6Tᵀ`.
    r_t6: Matrix3<f64>,
    /// `hᵀ·(p12 + p23 + p34)` [m]: the shoulder offset along axes 2, 3.
    offset: f64,
    /// `h3 = sign3·h2`.
    sign3: f64,
    /// A unit vector perpendicular to axis 6.
    perp6: Vector3<f64>,
    /// Step 2: `|rot(h3, q3)·p34 + p23| = |v|`.
    sp3_q3: Sp3,
    /// Step 4: `rot(h4, −q4)·R36·h6 = rot(h5, q5)·h6`.
    sp2_wrist: Sp2,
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
            r_t6: g.r_6t.transpose(),
            offset: g.h[1].dot(&(g.p[1] + g.p[2] + g.p[3])),
            sign3: g.h[2].dot(&g.h[1]).signum(),
            perp6: h6.cross(&pick).normalize(),
            sp3_q3: Sp3::new(&g.h[2], &g.p[3], &(-g.p[2])),
            sp2_wrist: Sp2::new(&g.h[3], &g.h[4], &g.h[5]),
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
        let free = seed.copied().unwrap_or([0.0; 6]);
        let tol = self.singular_tolerance;
        let (h, p) = (&self.g.h, &self.g.p);
        let r06 = target.rotation * self.r_t6;
        let e1 = target.translation - r06 * p[6] - p[0];
        let mut c = Collector::new(
            out,
            &self.bounds,
            self.apply_limits,
            &self.chain,
            self.polish_all,
            target,
        );
        let shoulder_near = h[0].cross(&e1).norm_squared() < tol * tol;
        // R36 = (R1·R2·R3)ᵀ·R06 is only needed on h6 and on a perpendicular of it.
        let (u6, w6) = (r06 * h[5], r06 * self.perp6);
        // 1. q1: e1ᵀ·rot(h1, q1)·h = offset.
        let (q1s, n1, res1, sing1) = roots(
            Sp4::new(&e1, &h[0], &h[1]).solve(self.offset, TANGENT),
            free[0],
            tol,
        );
        for &q1 in &q1s[..n1] {
            let i1 = c.angles.push_sc(q1);
            let v = rotate(&h[0], q1.neg(), &e1) - p[1];
            let (u1, w1) = (rotate(&h[0], q1.neg(), &u6), rotate(&h[0], q1.neg(), &w6));
            // 2. q3 (elbow up / down).
            let (q3s, n3, res3, elbow) =
                roots(self.sp3_q3.solve(v.norm_squared(), TANGENT), free[2], tol);
            for &q3 in &q3s[..n3] {
                let i3 = c.angles.push_sc(q3);
                // 3. q2.
                let y = p[2] + rotate(&h[2], q3, &p[3]);
                let q2 = match sp1(&h[1], &y, &v) {
                    Some((y, x)) => SinCos::from_vector(y, x),
                    None => SinCos::of(free[1]),
                };
                let i2 = c.angles.push_sc(q2);
                // R2·R3 = rot(h, q2 + sign3·q3).
                let q23 = q2.add(if self.sign3 > 0.0 { q3 } else { q3.neg() });
                let (a6, b6) = (rotate(&h[1], q23.neg(), &u1), rotate(&h[1], q23.neg(), &w1)); // R36·h6, R36·perp6
                let wrist = h[3].cross(&a6).norm_squared() < tol * tol;
                // 4. (q4, q5), then q6.
                let mut wrists = [(SinCos::ZERO, SinCos::ZERO); 2];
                let mut res_w = 0.0;
                let nw = match self.sp2_wrist.solve(&a6) {
                    Sp2Roots::Exact(s, n) => {
                        for (w, (t1, t2)) in wrists.iter_mut().zip(s) {
                            *w = (t1.neg(), t2);
                        }
                        n
                    }
                    Sp2Roots::FreeFirst => {
                        let q4 = SinCos::of(free[3]);
                        let target6 = rotate(&h[3], q4.neg(), &a6);
                        let q5 = match sp1(&h[4], &h[5], &target6) {
                            Some((y, x)) => SinCos::from_vector(y, x),
                            None => SinCos::ZERO,
                        };
                        wrists[0] = (q4, q5);
                        1
                    }
                    Sp2Roots::LeastSquares(t1, t2) => {
                        res_w = (rotate(&h[3], t1, &a6) - rotate(&h[4], t2, &h[5])).norm();
                        wrists[0] = (t1.neg(), t2);
                        1
                    }
                };
                for &(q4, q5) in &wrists[..nw] {
                    let x = rotate(&h[4], q5.neg(), &rotate(&h[3], q4.neg(), &b6)); // R45ᵀ·R36·perp6
                    let i6 = match sp1(&h[5], &self.perp6, &x) {
                        Some((y, x)) => c.angles.push(y, x),
                        None => c.angles.push_sc(SinCos::ZERO),
                    };
                    let (i4, i5) = (c.angles.push_sc(q4), c.angles.push_sc(q5));
                    let singular = Singularity {
                        wrist,
                        shoulder: sing1 || shoulder_near,
                        elbow,
                    };
                    let residual = res1.max(res3).max(res_w);
                    c.candidate([i1, i2, i3, i4, i5, i6], singular, residual);
                }
            }
        }
        c.finish(|v, i| i.map(|k| v[k as usize]))
    }
}
