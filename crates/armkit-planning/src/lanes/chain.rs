//! Forward kinematics of a joint tree for `N` configurations at once.
//!
//! Each joint frame is turned by a constant rotation `C` whose z column is the joint axis, so
//! that every joint rotates about (or slides along) its own z: with `G = world_t_joint · C`,
//! `G_i = G_parent · P_i · Rz(q_i)` for the constant `P_i = C_parentᵀ · placement_i · C_i`
//! (Craig's convention of putting the joint on z). Crossing a joint then costs one matrix
//! product with a constant and one planar rotation per lane.

use armkit::model::{JointKind, Model};
use nalgebra::{Matrix3, Vector3};

use super::vector::LaneF32;

/// A rotation (row-major) and translation per lane.
#[derive(Clone, Copy, Debug, Default)]
pub struct LaneFrame<const N: usize> {
    /// `r[3·i + j]`: row `i`, column `j`.
    pub r: [LaneF32<N>; 9],
    /// Translation \[m\].
    pub t: [LaneF32<N>; 3],
}

impl<const N: usize> LaneFrame<N> {
    /// The identity in every lane (the world frame).
    pub const IDENTITY: LaneFrame<N> = LaneFrame {
        r: [
            LaneF32([1.0; N]),
            LaneF32([0.0; N]),
            LaneF32([0.0; N]),
            LaneF32([0.0; N]),
            LaneF32([1.0; N]),
            LaneF32([0.0; N]),
            LaneF32([0.0; N]),
            LaneF32([0.0; N]),
            LaneF32([1.0; N]),
        ],
        t: [LaneF32([0.0; N]); 3],
    };

    /// Lane-wise `self · p` for a point `p` given in the frame \[m\] (fused multiply-adds
    /// when `FUSED`).
    #[inline(always)]
    pub fn point<const FUSED: bool>(&self, p: &[f32; 3]) -> [LaneF32<N>; 3] {
        // No closures or `array::from_fn` on this path: a part not inlined into the caller
        // would lose its target features (and call a library `fmaf`).
        let (r, t) = (&self.r, &self.t);
        let (x, y, z) = (
            LaneF32::splat(p[0]),
            LaneF32::splat(p[1]),
            LaneF32::splat(p[2]),
        );
        let mut out = [LaneF32::default(); 3];
        for (k, o) in out.iter_mut().enumerate() {
            let tz = r[3 * k + 2].mul_add::<FUSED>(z, t[k]);
            *o = r[3 * k].mul_add::<FUSED>(x, r[3 * k + 1].mul_add::<FUSED>(y, tz));
        }
        out
    }
}

impl<const N: usize> LaneFrame<N> {
    /// Lane-wise `selfᵀ · (p − t)`: a world point `p` \[m\] in the frame.
    #[inline(always)]
    pub fn local_point(&self, p: &[LaneF32<N>; 3]) -> [LaneF32<N>; 3] {
        let (r, t) = (&self.r, &self.t);
        let d = [p[0] - t[0], p[1] - t[1], p[2] - t[2]];
        let mut out = [LaneF32::default(); 3];
        for (k, o) in out.iter_mut().enumerate() {
            *o = r[k] * d[0] + r[3 + k] * d[1] + r[6 + k] * d[2];
        }
        out
    }
}

/// How a joint's constant rotation `P` turns its parent's frame.
#[derive(Clone, Copy, Debug)]
enum Turn {
    /// Any rotation: `G · P` by multiply-adds.
    General,
    /// Every column of `P` is a unit axis or its opposite (quarter turns, the common case):
    /// column `c` of `G · P` is `sign[c]` times column `source[c]` of `G`.
    Axes { source: [usize; 3], sign: [f32; 3] },
}

/// One joint's constants, in single precision.
#[derive(Clone, Copy, Debug)]
struct LaneJoint {
    parent: Option<usize>,
    /// `P = C_parentᵀ · placement · C`, row-major rotation and translation.
    pr: [f32; 9],
    pt: [f32; 3],
    turn: Turn,
    /// The axis `k` of `pt`'s only nonzero entry, when it has one only.
    offset_axis: Option<usize>,
    prismatic: bool,
    /// Largest distance \[m\] the joint frame's origin can be from its parent's: the offset, plus
    /// the travel of a prismatic joint (infinite when unbounded).
    reach: f64,
    /// The offset of the frame's origin from its parent's at zero travel \[m\] (in the turned
    /// parent frame; for a root joint, in the world).
    offset: Vector3<f64>,
}

/// Placement offsets this close to 0 are taken as 0 (URDFs write π/2 as 1.57079632679, whose
/// cosine is 4.9e-12, so turned offsets keep such residues).
const EXACT: f64 = 1e-9;

/// Rotation entries this close to 0 or ±1 are taken as such when a joint's turn is classed
/// as [`Turn::Axes`] (URDFs write π/2 as 1.570796325, whose cosine is 1.8e-9): below single
/// precision's resolution of 1, so the frames move by less than their own rounding.
const AXIS_EXACT: f64 = 1e-7;

/// The class of the rotation `r` (see [`Turn`]).
fn turn_of(r: &Matrix3<f64>) -> Turn {
    let mut source = [0; 3];
    let mut sign = [0.0; 3];
    for c in 0..3 {
        let big: Vec<usize> = (0..3).filter(|&k| r[(k, c)].abs() > AXIS_EXACT).collect();
        match big[..] {
            [k] if (r[(k, c)].abs() - 1.0).abs() <= AXIS_EXACT => {
                source[c] = k;
                sign[c] = r[(k, c)].signum() as f32;
            }
            _ => return Turn::General,
        }
    }
    Turn::Axes { source, sign }
}

/// The turned joint tree of a model.
#[derive(Clone, Debug)]
pub struct LaneChain {
    joints: Vec<LaneJoint>,
    /// Per joint, the turn `C` (joint frame to turned frame), in `f64`.
    turns: Vec<Matrix3<f64>>,
}

/// Per joint, the turned frames of the last [`LaneChain::forward`] call.
#[derive(Clone, Debug)]
pub struct LaneFrames<const N: usize> {
    frames: Vec<LaneFrame<N>>,
}

impl<const N: usize> LaneFrames<N> {
    /// The turned frame of joint `j`.
    #[inline(always)]
    pub fn joint(&self, j: usize) -> &LaneFrame<N> {
        &self.frames[j]
    }
}

/// A rotation whose third column is the unit vector `a`.
fn turn_to(a: &Vector3<f64>) -> Matrix3<f64> {
    if (a - Vector3::z()).norm() < 1e-15 {
        return Matrix3::identity();
    }
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let x = (helper - a * a.dot(&helper)).normalize();
    let y = a.cross(&x);
    Matrix3::from_columns(&[x, y, *a])
}

impl LaneChain {
    /// The turned tree of `model` (joints ordered parent first, as models are built).
    pub fn new(model: &Model) -> Self {
        let turns: Vec<Matrix3<f64>> = model
            .joints
            .iter()
            .map(|j| turn_to(&j.axis.vector()))
            .collect();
        let joints = model
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let parent_turn = j.parent.map_or(Matrix3::identity(), |p| turns[p]);
                let r = parent_turn.transpose() * j.placement.rotation * turns[i];
                let t = parent_turn.transpose() * j.placement.translation;
                let t = t.map(|v| if v.abs() < EXACT { 0.0 } else { v });
                let travel = if j.kind == JointKind::Prismatic {
                    j.limits.lower.abs().max(j.limits.upper.abs())
                } else {
                    0.0
                };
                let nonzero: Vec<usize> = (0..3).filter(|&k| t[k] != 0.0).collect();
                LaneJoint {
                    parent: j.parent,
                    pr: std::array::from_fn(|k| r[(k / 3, k % 3)] as f32),
                    pt: std::array::from_fn(|k| t[k] as f32),
                    turn: turn_of(&r),
                    offset_axis: (nonzero.len() == 1).then(|| nonzero[0]),
                    prismatic: j.kind == JointKind::Prismatic,
                    reach: t.norm() + travel,
                    offset: t,
                }
            })
            .collect();
        Self { joints, turns }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The parent of joint `j` (`None` for a root joint).
    pub fn parent(&self, j: usize) -> Option<usize> {
        self.joints[j].parent
    }

    /// Whether joint `j` is prismatic (else revolute).
    pub fn is_prismatic(&self, j: usize) -> bool {
        self.joints[j].prismatic
    }

    /// `Cᵀ · p`: a point `p` of joint `j`'s frame \[m\] in its turned frame.
    pub fn to_turned(&self, j: usize, p: &Vector3<f64>) -> Vector3<f64> {
        self.turns[j].transpose() * p
    }

    /// Lever arms of a point `p` of joint `k`'s turned frame \[m\] (its offset from that frame's
    /// origin): `out[j]` bounds, over every configuration, the speed of the point per unit speed
    /// of joint `j` — its distance from the axis of an ancestor (or `k` itself) when revolute,
    /// 1 when prismatic, 0 for joints that do not move it. So a point moves at most
    /// `Σⱼ out[j]·|Δqⱼ|` along a straight joint-space segment `Δq`.
    pub fn lever_arms(&self, k: usize, p: &Vector3<f64>, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        // Distance bound from the point to the origin of the joint being visited.
        let mut arm = p.norm();
        let mut j = Some(k);
        while let Some(i) = j {
            let joint = &self.joints[i];
            out[i] = if joint.prismatic { 1.0 } else { arm };
            arm += joint.reach;
            j = joint.parent;
        }
    }

    /// A sphere holding every position of the point `p` of joint `k`'s turned frame \[m\] over
    /// all configurations: centred on the root joint's origin, which only a prismatic root can
    /// move, with the distance bound of [`Self::lever_arms`] plus that travel. World frame \[m\].
    pub fn reach(&self, k: usize, p: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let mut arm = p.norm();
        let mut i = k;
        while let Some(parent) = self.joints[i].parent {
            arm += self.joints[i].reach;
            i = parent;
        }
        let root = &self.joints[i];
        (root.offset, arm + (root.reach - root.offset.norm()))
    }

    /// Storage for the frames of this chain.
    pub fn frames<const N: usize>(&self) -> LaneFrames<N> {
        LaneFrames {
            frames: vec![LaneFrame::default(); self.joints.len()],
        }
    }

    /// Poses every turned joint frame for the configurations `q[j][l]` (joint `j`, lane `l`;
    /// finite, `|q| ≤` [`super::MAX_ANGLE`]), with fused multiply-adds when `FUSED`.
    /// Allocation-free.
    #[inline(always)]
    pub fn forward<const N: usize, const FUSED: bool>(
        &self,
        q: &[[f64; N]],
        out: &mut LaneFrames<N>,
    ) {
        for (i, joint) in self.joints.iter().enumerate() {
            // Parents come first: read the parent's frame in place, write joint i's.
            let (done, rest) = out.frames.split_at_mut(i);
            let frame = &mut rest[0];
            let (pr, pt) = (&joint.pr, &joint.pt);
            // M = G_parent · P_rot; t = G_parent · P_t + t_parent: the constants themselves for
            // a root joint, the columns of G that quarter turns select, and multiply-adds for
            // the other rotations and offsets (one along the axis of a single offset). A branch
            // per joint, the same every batch: on the UR5 12 % less time than multiply-adds
            // everywhere (a loop over the nonzero offsets instead took 60 % more).
            let mut m = [LaneF32::splat(0.0); 9];
            let mut t;
            match joint.parent.map(|p| &done[p]) {
                None => {
                    m = pr.map(LaneF32::splat);
                    t = pt.map(LaneF32::splat);
                }
                Some(parent) => {
                    let g = &parent.r;
                    match joint.turn {
                        Turn::Axes { source, sign } => {
                            for row in 0..3 {
                                for col in 0..3 {
                                    m[3 * row + col] = g[3 * row + source[col]] * sign[col];
                                }
                            }
                        }
                        Turn::General => {
                            for row in 0..3 {
                                for col in 0..3 {
                                    m[3 * row + col] = g[3 * row].mul_add::<FUSED>(
                                        LaneF32::splat(pr[col]),
                                        g[3 * row + 1].mul_add::<FUSED>(
                                            LaneF32::splat(pr[3 + col]),
                                            g[3 * row + 2] * pr[6 + col],
                                        ),
                                    );
                                }
                            }
                        }
                    }
                    t = parent.t;
                    if let Some(k) = joint.offset_axis {
                        let offset = LaneF32::splat(pt[k]);
                        for row in 0..3 {
                            t[row] = g[3 * row + k].mul_add::<FUSED>(offset, t[row]);
                        }
                    } else {
                        for (k, &offset) in pt.iter().enumerate() {
                            for row in 0..3 {
                                t[row] =
                                    g[3 * row + k].mul_add::<FUSED>(LaneF32::splat(offset), t[row]);
                            }
                        }
                    }
                }
            }
            if joint.prismatic {
                for row in 0..3 {
                    t[row] =
                        m[3 * row + 2].mul_add::<FUSED>(LaneF32(q[i].map(|v| v as f32)), t[row]);
                }
                frame.r = m;
            } else {
                // M · Rz(q): columns (c·m0 + s·m1, c·m1 − s·m0, m2).
                let (s, c) = LaneF32::sin_cos::<FUSED>(&q[i]);
                let minus_s = -s;
                for row in 0..3 {
                    let (m0, m1) = (m[3 * row], m[3 * row + 1]);
                    frame.r[3 * row] = c.mul_add::<FUSED>(m0, s * m1);
                    frame.r[3 * row + 1] = c.mul_add::<FUSED>(m1, minus_s * m0);
                    frame.r[3 * row + 2] = m[3 * row + 2];
                }
            }
            frame.t = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const LANES: usize = 16;
    use armkit::kinematics::forward_kinematics;
    use armkit::model::presets;
    use armkit::Data;

    #[test]
    #[allow(clippy::needless_range_loop)] // `l` picks one lane of every joint's vector
    fn lanes_match_forward_kinematics() {
        // The presets turn by quarter turns; a UR5e with skewed twists and offsets exercises
        // the general rotations.
        let mut skewed = presets::table("ur5e").unwrap();
        for (k, j) in skewed.joints.iter_mut().enumerate() {
            j.alpha += 0.3 + 0.1 * k as f64;
            j.offset += 0.2;
        }
        let models = ["ur5e", "rm65", "panda"]
            .map(|name| (name, presets::preset(name).unwrap()))
            .into_iter()
            .chain([("skewed ur5e", skewed.build().unwrap())]);
        let (mut general, mut axes) = (0, 0);
        for (name, model) in models {
            let chain = LaneChain::new(&model);
            for joint in chain.joints.iter().filter(|j| j.parent.is_some()) {
                match joint.turn {
                    Turn::General => general += 1,
                    Turn::Axes { .. } => axes += 1,
                }
            }
            let mut frames = chain.frames();
            let mut data = Data::new(&model);
            let n = model.nv();
            let mut q = vec![[0.0; LANES]; n];
            for (j, col) in q.iter_mut().enumerate() {
                for (l, v) in col.iter_mut().enumerate() {
                    *v = ((j * 7 + l * 13) as f64 * 0.731).sin() * 3.0;
                }
            }
            let mut fused = chain.frames();
            chain.forward::<LANES, false>(&q, &mut frames);
            chain.forward::<LANES, true>(&q, &mut fused);
            let probe = Vector3::new(0.1, -0.2, 0.3);
            for l in 0..LANES {
                let ql: Vec<f64> = q.iter().map(|col| col[l]).collect();
                let placements = forward_kinematics(&model, &mut data, &ql).unwrap();
                for (j, placement) in placements.iter().enumerate() {
                    let expected = placement.transform_point(&probe);
                    let p = chain.to_turned(j, &probe);
                    let p = [p.x as f32, p.y as f32, p.z as f32];
                    let got = frames.joint(j).point::<false>(&p);
                    let got_fused = fused.joint(j).point::<true>(&p);
                    for k in 0..3 {
                        for got in [got[k].0[l], got_fused[k].0[l]] {
                            assert!(
                                (got as f64 - expected[k]).abs() < 5e-6,
                                "{name} joint {j} lane {l}: {got} vs {}",
                                expected[k]
                            );
                        }
                    }
                }
            }
        }
        assert!(
            general >= 5 && axes >= 10,
            "{general} general, {axes} quarter turns"
        );
    }

    #[test]
    fn reach_holds_every_position() {
        for name in ["ur5e", "rm65", "panda"] {
            let model = presets::preset(name).unwrap();
            let chain = LaneChain::new(&model);
            let mut data = Data::new(&model);
            let n = model.nv();
            let probe = Vector3::new(0.05, 0.1, -0.08);
            let mut farthest = vec![0.0f64; n];
            for trial in 0..2000 {
                let q: Vec<f64> = (0..n)
                    .map(|j| ((trial * 31 + j * 17) as f64 * 0.377).sin() * 3.1)
                    .collect();
                let placements = forward_kinematics(&model, &mut data, &q).unwrap();
                for k in 0..n {
                    let (centre, radius) = chain.reach(k, &probe);
                    let p = placements[k].transform_point(&(chain.turns[k] * probe));
                    let d = (p - centre).norm();
                    assert!(d <= radius + 1e-12, "{name} joint {k}: {d} > {radius}");
                    farthest[k] = farthest[k].max(d / radius);
                }
            }
            // Reached in some configuration within the triangle-inequality slack.
            assert!(farthest.iter().all(|&f| f > 0.5), "{name}: {farthest:?}");
        }
    }

    #[test]
    fn lever_arms_bound_point_speeds() {
        for name in ["ur5e", "rm65", "panda"] {
            let model = presets::preset(name).unwrap();
            let chain = LaneChain::new(&model);
            let mut data = Data::new(&model);
            let n = model.nv();
            let mut arms = vec![0.0; n];
            let probe = Vector3::new(0.05, 0.1, -0.08);
            for trial in 0..200 {
                let q: Vec<f64> = (0..n)
                    .map(|j| ((trial * 31 + j * 17) as f64 * 0.377).sin() * 3.0)
                    .collect();
                let dq: Vec<f64> = (0..n)
                    .map(|j| ((trial * 13 + j * 7) as f64 * 0.911).cos() * 1e-4)
                    .collect();
                let q1: Vec<f64> = q.iter().zip(&dq).map(|(a, d)| a + d).collect();
                let p0 = forward_kinematics(&model, &mut data, &q).unwrap().to_vec();
                let p1 = forward_kinematics(&model, &mut data, &q1).unwrap().to_vec();
                for k in 0..n {
                    let local = chain.turns[k] * probe;
                    let moved =
                        (p1[k].transform_point(&local) - p0[k].transform_point(&local)).norm();
                    chain.lever_arms(k, &probe, &mut arms);
                    let bound: f64 = arms.iter().zip(&dq).map(|(a, d)| a * d.abs()).sum();
                    assert!(
                        moved <= bound * (1.0 + 1e-3) + 1e-12,
                        "{name} joint {k}: moved {moved} > bound {bound}"
                    );
                }
            }
        }
    }
}
