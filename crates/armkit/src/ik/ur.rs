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
//! Every angle is carried as a `(sin, cos)` pair through the branches (subproblems 3 and 4 by
//! their closed-form roots, subproblem 1 by its `atan2` arguments), in constant frames where
//! each joint rotation is a plane rotation ([`frames`](super::frames)): the shoulder frame for
//! `R1`, the arm plane for `R2`, `R3`, `R4` and the frame `(a6, h6 × a6, h6)` of axis 6 for
//! `R6`. The target enters once, as `R06` on that frame's axes; each branch then costs a few
//! scalar products, and the joint values are taken by one batch of `atan2` at the end, with
//! `q4` from the sum `ψ = q2 + q3 + q4`.
//!
//! All vectors in the base frame at `q = 0`; angles \[rad\], lengths \[m\].

use nalgebra::{Matrix3, Vector3};

use super::detect::{ur_pattern, ChainKey, DEFAULT_TOLERANCE, POLISH_ABOVE};
use super::frames::{frame, rotate_z, Shoulder, Swing};
use super::poe::Chain6;
use super::subproblem::{sp1_z, wrap_turn, SinCos, Sp3, Sp4};
use super::{
    branches, root_angle, Angles, Branches, Collector, IkError, JointBounds, Singularity, Solutions,
};
use crate::spatial::Se3;
use crate::Model;

/// Relative band in which subproblem roots are merged into one tangent root.
const TANGENT: f64 = 1e-12;

/// Analytic solver for the UR family, built for one model and frame.
#[derive(Clone, Debug)]
pub struct UrSolver {
    model_name: String,
    key: ChainKey,
    frame: usize,
    /// The frames of joint 1 and axes 2–4.
    shoulder: Shoulder,
    /// `R_6Tᵀ·F6ᵀ`, with `F6` the rows `a6`, `h6 × a6`, `h6` of axis 6's frame: the target
    /// rotation times it gives `R06` on those axes.
    tool: Matrix3<f64>,
    /// `R_6Tᵀ·p6T` [m]: `R06·p6T = R_0T·tool_offset`.
    tool_offset: Vector3<f64>,
    /// `p01` in the shoulder frame [m].
    origin: Vector3<f64>,
    /// `p12`, `p23`, `p34`, `p45` in arm-plane coordinates [m].
    p_plane: [Vector3<f64>; 4],
    /// `hᵀ·(p12 + p23 + p34 + p45)` [m]: the constant second row of `T_1^4`.
    offset: f64,
    /// `hᵢ = signᵢ·h` for joints 3 and 4.
    sign3: f64,
    sign4: f64,
    /// Step 2: `hᵀ·rot(h5, q5)·h6 = d5`, with the angle of its `φ` [rad].
    sp4_q5: Sp4,
    phi5: f64,
    /// `rot(h5, θ)·h` and `rot(h5, θ)·perp` in axis 6's frame.
    swing_h: Swing,
    swing_perp: Swing,
    /// Step 5: `|rot(h3, q3)·p34 + p23| = |v|`, with the angle of its `φ` [rad].
    sp3_q3: Sp3,
    phi3: f64,
    /// The exact chain (Newton polishing of near-singular or nearly-ideal solutions).
    chain: Chain6,
    polish_all: bool,
    bounds: JointBounds,
    /// A solution is flagged singular when the relevant sine (or root separation) is below
    /// this value \[rad\]; the shoulder test uses it as a distance \[m\]. Default 1e-6.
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
    pub fn with_tolerance(model: &Model, frame_id: usize, tol: f64) -> Result<Self, IkError> {
        let chain = Chain6::from_model(model, frame_id, "ur")?;
        let g = ur_pattern(&chain, tol).map_err(|reason| IkError::NotApplicable {
            solver: "ur",
            reason,
        })?;
        let (h, p) = (&g.h, &g.p);
        let axis = h[1];
        let shoulder = Shoulder::new(&h[0], &axis);
        // Axis 6's frame, with a6 along the part of h5 perpendicular to h6.
        let a6 = (h[4] - h[5] * h[4].dot(&h[5])).normalize();
        let f6 = frame(&a6, &h[5]);
        let r_t6 = g.r_6t.transpose();
        let perp = shoulder.frame().row(0).transpose();
        let sp4_q5 = Sp4::new(&axis, &h[4], &h[5]);
        let sp3_q3 = Sp3::new(&h[2], &p[3], &(-p[2]));
        let angle = |a: SinCos| a.s.atan2(a.c);
        Ok(Self {
            model_name: model.name.clone(),
            key: ChainKey::new(model, frame_id),
            frame: frame_id,
            tool: r_t6 * f6.transpose(),
            tool_offset: r_t6 * p[6],
            origin: shoulder.frame() * p[0],
            p_plane: [1, 2, 3, 4].map(|i| shoulder.in_plane(&p[i])),
            offset: axis.dot(&(p[1] + p[2] + p[3] + p[4])),
            sign3: h[2].dot(&axis).signum(),
            sign4: h[3].dot(&axis).signum(),
            phi5: angle(sp4_q5.phi()),
            sp4_q5,
            swing_h: Swing::new(&h[4], &axis, &f6),
            swing_perp: Swing::new(&h[4], &perp, &f6),
            phi3: angle(sp3_q3.phi()),
            sp3_q3,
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
    /// Errors: [`IkError::Unreachable`] (with a least-squares configuration that is not a
    /// solution), [`IkError::OutsideLimits`], [`IkError::ModelMismatch`] when `model` is not
    /// the model the solver was built for, and [`IkError::Input`] for a non-finite target.
    ///
    /// On x86-64 CPUs with AVX2 the same code runs compiled for AVX2 (three-operand
    /// instructions, one-instruction blends: about 5 % faster); it uses no fused multiply-add, so
    /// the results are the same bit for bit.
    pub fn solve(
        &self,
        model: &Model,
        target: &Se3,
        seed: Option<&[f64; 6]>,
        out: &mut Solutions,
    ) -> Result<(), IkError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, the only feature the function enables.
            return unsafe { self.solve_avx2(model, target, seed, out) };
        }
        self.solve_impl(model, target, seed, out)
    }

    /// [`UrSolver::solve_impl`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn solve_avx2(
        &self,
        model: &Model,
        target: &Se3,
        seed: Option<&[f64; 6]>,
        out: &mut Solutions,
    ) -> Result<(), IkError> {
        self.solve_impl(model, target, seed, out)
    }

    /// The body of [`UrSolver::solve`].
    #[inline(always)]
    fn solve_impl(
        &self,
        model: &Model,
        target: &Se3,
        seed: Option<&[f64; 6]>,
        out: &mut Solutions,
    ) -> Result<(), IkError> {
        super::check_request(model, self.frame, &self.key, &self.model_name, target)?;
        let free = seed.copied().unwrap_or([0.0; 6]);
        let tol = self.singular_tolerance;
        let [p12, p23, p34, p45] = &self.p_plane;
        // The target in the shoulder frame: R06 on axis 6's frame (columns) and the
        // intersection e of axes 5 and 6, relative to p01.
        let m = self.shoulder.frame() * target.rotation;
        let u = m * self.tool;
        let e1 = self.shoulder.frame() * target.translation - self.origin - m * self.tool_offset;
        let mut c = Collector::new(
            out,
            &self.bounds,
            self.apply_limits,
            &self.chain,
            self.polish_all,
            target,
        );
        let mut angles = Angles::new();
        // Angle slots: q1 = φ1 ± δ1, q5 = φ5 ± δ5, q3 = φ3 ± δ3 (φ5, φ3 constant), by the
        // roots (a, b, k) taken at the three branching levels.
        const PHI1: usize = 0;
        const DELTA1: usize = 1;
        let delta5 = |a: usize| 2 + a;
        let q6_slot = |a: usize, b: usize| 4 + 2 * a + b;
        let psi_slot = |a: usize, b: usize| 8 + 2 * a + b;
        let delta3 = |a: usize, b: usize| 12 + 2 * a + b;
        let q2_slot = |a: usize, b: usize, k: usize| 16 + 4 * a + 2 * b + k;
        // The branches are solved level by level (all q1 roots, then all (q1, q5) pairs, then
        // all elbows), so that the square roots and divisions of independent branches overlap.
        // 1. q1 from the constant row: e1ᵀ·rot(h1, q1)·h = offset.
        let s1 = self.shoulder.q1(&e1).solve(self.offset, TANGENT);
        angles.set_sc(PHI1, s1.phi);
        let b1 = branches(s1, free[0], tol);
        angles.set_sc(DELTA1, b1.delta);
        // 2. Per q1 (both lanes, as in step 3): R1ᵀ·R06 on axis 6's frame in arm-plane
        // coordinates (column j holds (R1·perp, R1·(h × perp), R1·h)ᵀ·R06·f6_j),
        // R1ᵀ·(e − p01) − p12, and q5 from hᵀ·R5·h6 = (R1·h)ᵀ·R06·h6.
        let mut uj = [[Vector3::zeros(); 3]; 2];
        let mut e = [Vector3::zeros(); 2];
        let mut b5 = [Branches::default(); 2];
        for a in 0..2 {
            let q1 = b1.roots[a];
            uj[a] = [0, 1, 2].map(|j| self.shoulder.unwind(q1, &u.column(j).into_owned()));
            e[a] = self.shoulder.unwind(q1, &e1) - p12;
        }
        for a in 0..b1.n {
            b5[a] = branches(self.sp4_q5.solve(uj[a][2].z, TANGENT), free[4], tol);
            angles.set_sc(delta5(a), b5[a].delta);
        }
        // 3–5. Per (q1, q5): q6, ψ, the planar target v and the elbow roots. The arithmetic
        // runs on all four lanes (a, b) = (i / 2, i % 2), roots or not (the lane of a missing
        // root holds finite placeholder values, or NaN, and is never read), so that the
        // compiler interleaves and pairs the lanes; the root finding follows per valid lane.
        let seed6 = SinCos::of(free[5]);
        let mut v = [[Vector3::zeros(); 2]; 2];
        let mut v2 = [[0.0; 2]; 2];
        let mut wrist = [[false; 2]; 2];
        for i in 0..4 {
            let (a, b) = (i / 2, i % 2);
            let (uj, q5) = (&uj[a], b5[a].roots[b]);
            let v6 = Vector3::new(uj[0].z, uj[1].z, uj[2].z); // R6ᵀ·R5ᵀ·h in axis 6's frame
                                                              // 3. q6: rot(h6, q6)·v6 = R5ᵀ·h, both unit (free when axis 6 lines up with axes
                                                              // 2–4).
            let r5t_h = self.swing_h.at(q5.neg());
            wrist[a][b] = r5t_h.x * r5t_h.x + r5t_h.y * r5t_h.y < tol * tol;
            let q6 = match sp1_z(&v6, &r5t_h, 1.0) {
                Some((y, x)) => SinCos::from_vector(y, x),
                None => seed6,
            };
            angles.set_sc(q6_slot(a, b), q6);
            // 4. ψ = q2 + q3 + q4 (with the axis signs): R234 = R1ᵀ·R06·R6ᵀ·R5ᵀ is a rotation
            // about h, read on perp.
            let y = rotate_z(q6.neg(), &self.swing_perp.at(q5.neg()));
            let psi = SinCos {
                s: y.x * uj[0].y + y.y * uj[1].y + y.z * uj[2].y,
                c: y.x * uj[0].x + y.y * uj[1].x + y.z * uj[2].x,
            };
            angles.set_sc(psi_slot(a, b), psi);
            // 5. Planar 3R: R2·(p23 + R3·p34) = v.
            v[a][b] = e[a] - rotate_z(psi, p45);
            v2[a][b] = v[a][b].norm_squared();
        }
        let mut b3 = [[Branches::default(); 2]; 2];
        for a in 0..b1.n {
            for b in 0..b5[a].n {
                b3[a][b] = branches(self.sp3_q3.solve(v2[a][b], TANGENT), free[2], tol);
                angles.set_sc(delta3(a, b), b3[a][b].delta);
            }
        }
        // 5. Per (q1, q5, q3): q2.
        for a in 0..b1.n {
            for b in 0..b5[a].n {
                let b3 = &b3[a][b];
                for k in 0..b3.n {
                    let q3 = b3.roots[k];
                    // rot(h3, q3) = rot(h, sign3·q3).
                    let turn3 = SinCos {
                        s: self.sign3 * q3.s,
                        c: q3.c,
                    };
                    let y = p23 + rotate_z(turn3, p34);
                    match sp1_z(&y, &v[a][b], v2[a][b]) {
                        Some((y, x)) => angles.set(q2_slot(a, b, k), y, x),
                        None => angles.set_sc(q2_slot(a, b, k), SinCos::of(free[1])),
                    }
                }
            }
        }
        // The values, and the candidates: q4 = sign4·(ψ − q2 − sign3·q3), with q3 wrapped
        // first so that q4 stays within 3π.
        let value = angles.evaluate(24);
        for a in 0..b1.n {
            let q1 = root_angle(value[PHI1], value[DELTA1], a);
            for b in 0..b5[a].n {
                let q5 = root_angle(self.phi5, value[delta5(a)], b);
                let (q6, psi) = (value[q6_slot(a, b)], value[psi_slot(a, b)]);
                let b3 = &b3[a][b];
                let singular = Singularity {
                    wrist: wrist[a][b],
                    shoulder: b1.singular,
                    elbow: b3.singular,
                };
                let residual = b1.residual.max(b5[a].residual).max(b3.residual);
                for k in 0..b3.n {
                    let q3 = wrap_turn(root_angle(self.phi3, value[delta3(a, b)], k));
                    let q2 = value[q2_slot(a, b, k)];
                    let q4 = self.sign4 * (psi - q2 - self.sign3 * q3);
                    c.emit([q1, q2, q3, q4, q5, q6], singular, residual);
                }
            }
        }
        c.finish()
    }
}
