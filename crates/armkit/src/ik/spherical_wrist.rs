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
//! Every angle is carried as a `(sin, cos)` pair through the branches. Joints 1–3 are solved in
//! the constant frames of [`frames`](super::frames), where `R1` and `R2·R3 = rot(h, q2 ± q3)`
//! are plane rotations, and the wrist in arm-plane coordinates; the target enters once, as
//! `R06` on `h6` and on a perpendicular of it. The joint values are taken by one batch of
//! `atan2` at the end.
//!
//! All vectors in the base frame at `q = 0`; angles \[rad\], lengths \[m\].

use nalgebra::Vector3;

use super::detect::{spherical_pattern, ChainKey, DEFAULT_TOLERANCE, POLISH_ABOVE};
use super::frames::{rotate_z, Shoulder};
use super::poe::Chain6;
use super::subproblem::{rotate, sp1, sp1_z, SinCos, Sp2, Sp2Roots, Sp3};
use super::{
    branches, root_angle, Angles, Branches, Collector, IkError, JointBounds, Singularity, Solutions,
};
use crate::spatial::Se3;
use crate::Model;

/// Relative band in which subproblem roots are merged into one tangent root.
const TANGENT: f64 = 1e-12;

/// Analytic solver for the spherical-wrist family, built for one model and frame.
#[derive(Clone, Debug)]
pub struct SphericalWristSolver {
    model_name: String,
    key: ChainKey,
    frame: usize,
    /// The frames of joint 1 and axes 2, 3.
    shoulder: Shoulder,
    /// `R_6Tᵀ·h6`, `R_6Tᵀ·perp6` and `R_6Tᵀ·p6T`: the target rotation times them gives `R06`
    /// on `h6`, on `perp6` and on `p6T`.
    tool_axis: Vector3<f64>,
    tool_perp: Vector3<f64>,
    tool_offset: Vector3<f64>,
    /// `p01` in the shoulder frame [m].
    origin: Vector3<f64>,
    /// `p12`, `p23`, `p34` in arm-plane coordinates [m].
    p_plane: [Vector3<f64>; 3],
    /// `hᵀ·(p12 + p23 + p34)` [m]: the shoulder offset along axes 2, 3.
    offset: f64,
    /// `h3 = sign3·h2`.
    sign3: f64,
    /// Axes 4, 5, 6 and a unit vector perpendicular to axis 6, in arm-plane coordinates.
    wrist_axes: [Vector3<f64>; 3],
    perp6: Vector3<f64>,
    /// Step 2: `|rot(h3, q3)·p34 + p23| = |v|`, with the angle of its `φ` [rad].
    sp3_q3: Sp3,
    phi3: f64,
    /// Step 4: `rot(h4, −q4)·R36·h6 = rot(h5, q5)·h6` (arm-plane coordinates).
    sp2_wrist: Sp2,
    chain: Chain6,
    polish_all: bool,
    bounds: JointBounds,
    /// A solution is flagged singular when the relevant sine (or root separation) is below
    /// this value \[rad\]; the shoulder test uses it as a distance \[m\]. Default 1e-6.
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
        let (h, p) = (&g.h, &g.p);
        let shoulder = Shoulder::new(&h[0], &h[1]);
        let pick = if h[5].x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let perp6 = h[5].cross(&pick).normalize();
        let r_t6 = g.r_6t.transpose();
        let wrist_axes = [3, 4, 5].map(|i| shoulder.in_plane(&h[i]));
        let sp3_q3 = Sp3::new(&h[2], &p[3], &(-p[2]));
        Ok(Self {
            model_name: model.name.clone(),
            key: ChainKey::new(model, frame),
            frame,
            tool_axis: r_t6 * h[5],
            tool_perp: r_t6 * perp6,
            tool_offset: r_t6 * p[6],
            origin: shoulder.frame() * p[0],
            p_plane: [1, 2, 3].map(|i| shoulder.in_plane(&p[i])),
            offset: h[1].dot(&(p[1] + p[2] + p[3])),
            sign3: h[2].dot(&h[1]).signum(),
            perp6: shoulder.in_plane(&perp6),
            phi3: sp3_q3.phi().s.atan2(sp3_q3.phi().c),
            sp3_q3,
            sp2_wrist: Sp2::new(&wrist_axes[0], &wrist_axes[1], &wrist_axes[2]),
            wrist_axes,
            polish_all: g.deviation > POLISH_ABOVE,
            shoulder,
            chain,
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
    /// into the joint limits. `seed` \[rad\] supplies the value of a joint left free by a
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
        super::check_request(model, self.frame, &self.key, &self.model_name, target)?;
        let free = seed.copied().unwrap_or([0.0; 6]);
        let tol = self.singular_tolerance;
        let [p12, p23, p34] = &self.p_plane;
        let [h4, h5, h6] = &self.wrist_axes;
        // The target in the shoulder frame: the wrist centre relative to p01, and R06 on h6
        // and perp6 (R36 = (R1·R2·R3)ᵀ·R06 is only needed on those).
        let m = self.shoulder.frame() * target.rotation;
        let e1 = self.shoulder.frame() * target.translation - self.origin - m * self.tool_offset;
        let (u6, w6) = (m * self.tool_axis, m * self.tool_perp);
        let mut c = Collector::new(
            out,
            &self.bounds,
            self.apply_limits,
            &self.chain,
            self.polish_all,
            target,
        );
        let shoulder_near = e1.x * e1.x + e1.y * e1.y < tol * tol; // |h1 × e1| < tol
        let mut angles = Angles::new();
        // Angle slots: q1 = φ1 ± δ1, q3 = φ3 ± δ3 (φ3 constant), by the roots (a, k, w)
        // taken at the three branching levels (q1, q3, wrist).
        const PHI1: usize = 0;
        const DELTA1: usize = 1;
        let delta3 = |a: usize| 2 + a;
        let q2_slot = |a: usize, k: usize| 4 + 2 * a + k;
        let wrist_slot = |j: usize, a: usize, k: usize, w: usize| 8 * j + 4 * a + 2 * k + w;
        // 1. q1: e1ᵀ·rot(h1, q1)·h = offset.
        let s1 = self.shoulder.q1(&e1).solve(self.offset, TANGENT);
        angles.set_sc(PHI1, s1.phi);
        let b1 = branches(s1, free[0], tol);
        angles.set_sc(DELTA1, b1.delta);
        // Per (q1, q3): the elbow roots, and the wrist solutions with their flags.
        let mut b3 = [Branches::default(); 2];
        let mut wrist = [[(0, false, 0.0); 2]; 2]; // (count, singular, residual)
        for (a, &q1) in b1.roots[..b1.n].iter().enumerate() {
            // Arm-plane coordinates of R1ᵀ·(e − p01) − p12, R1ᵀ·R06·h6 and R1ᵀ·R06·perp6.
            let v = self.shoulder.unwind(q1, &e1) - p12;
            let (u1, w1) = (self.shoulder.unwind(q1, &u6), self.shoulder.unwind(q1, &w6));
            // 2. q3 (elbow up / down).
            let v2 = v.norm_squared();
            b3[a] = branches(self.sp3_q3.solve(v2, TANGENT), free[2], tol);
            angles.set_sc(delta3(a), b3[a].delta);
            for (k, &q3) in b3[a].roots[..b3[a].n].iter().enumerate() {
                // 3. q2: rot(h, q2)·(p23 + R3·p34) = v, with R3 = rot(h, sign3·q3).
                let turn3 = SinCos {
                    s: self.sign3 * q3.s,
                    c: q3.c,
                };
                let q2 = match sp1_z(&(p23 + rotate_z(turn3, p34)), &v, v2) {
                    Some((y, x)) => SinCos::from_vector(y, x),
                    None => SinCos::of(free[1]),
                };
                angles.set_sc(q2_slot(a, k), q2);
                // R36·h6 and R36·perp6, with R2·R3 = rot(h, q2 + sign3·q3).
                let q23 = q2.add(turn3).neg();
                let (a6, b6) = (rotate_z(q23, &u1), rotate_z(q23, &w1));
                let singular = h4.cross(&a6).norm_squared() < tol * tol;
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
                        let target6 = rotate(h4, q4.neg(), &a6);
                        let q5 = match sp1(h5, h6, &target6) {
                            Some((y, x)) => SinCos::from_vector(y, x),
                            None => SinCos::ZERO,
                        };
                        wrists[0] = (q4, q5);
                        1
                    }
                    Sp2Roots::LeastSquares(t1, t2) => {
                        res_w = (rotate(h4, t1, &a6) - rotate(h5, t2, h6)).norm();
                        wrists[0] = (t1.neg(), t2);
                        1
                    }
                };
                for (w, &(q4, q5)) in wrists[..nw].iter().enumerate() {
                    let x = rotate(h5, q5.neg(), &rotate(h4, q4.neg(), &b6)); // R45ᵀ·R36·perp6
                    match sp1(h6, &self.perp6, &x) {
                        Some((y, x)) => angles.set(wrist_slot(3, a, k, w), y, x),
                        None => angles.set_sc(wrist_slot(3, a, k, w), SinCos::ZERO),
                    }
                    angles.set_sc(wrist_slot(1, a, k, w), q4);
                    angles.set_sc(wrist_slot(2, a, k, w), q5);
                }
                wrist[a][k] = (nw, singular, res_w);
            }
        }
        // The values, and the candidates.
        let value = angles.evaluate(32);
        for a in 0..b1.n {
            let q1 = root_angle(value[PHI1], value[DELTA1], a);
            for k in 0..b3[a].n {
                let q3 = root_angle(self.phi3, value[delta3(a)], k);
                let q2 = value[q2_slot(a, k)];
                let (nw, singular, res_w) = wrist[a][k];
                let singular = Singularity {
                    wrist: singular,
                    shoulder: b1.singular || shoulder_near,
                    elbow: b3[a].singular,
                };
                let residual = b1.residual.max(b3[a].residual).max(res_w);
                for w in 0..nw {
                    let [q4, q5, q6] = [1, 2, 3].map(|j| value[wrist_slot(j, a, k, w)]);
                    c.emit([q1, q2, q3, q4, q5, q6], singular, residual);
                }
            }
        }
        c.finish()
    }
}
