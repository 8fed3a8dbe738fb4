//! The joint-space state space: position limits, per-joint distance weights, straight-line
//! interpolation, continuous joints that wrap at ±π, and a seeded uniform sampler.
//!
//! Distances are weighted Euclidean, `sqrt(Σ wᵢ·Δqᵢ²)` \[rad\], with `Δqᵢ` the shortest signed
//! angle for continuous joints. Every planner sees only this space, a validity checker and a
//! motion validator (the OMPL design).

use std::f64::consts::PI;

use armkit::model::JointKind;
use armkit::Model;

use crate::error::{check_vector, PlanningError, Result};

const TWO_PI: f64 = 2.0 * PI;

/// Wraps an angle difference into [-π, π].
#[inline(always)]
fn wrap(d: f64) -> f64 {
    d - TWO_PI * (d / TWO_PI).round()
}

/// A joint space of dimension `dim`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Vec<f64>,
    /// Whether every weight is 1.
    unit_weights: bool,
    continuous: Vec<bool>,
    any_continuous: bool,
}

impl JointSpace {
    /// A space of bounded joints with limits `[lower[i], upper[i]]` [rad or m] and unit weights.
    pub fn new(lower: &[f64], upper: &[f64]) -> Result<Self> {
        Self::with_continuous(lower, upper, &vec![false; lower.len()])
    }

    /// A space where `continuous[i]` marks joints without limits: they are sampled in
    /// [-π, π) and interpolated along the shorter way round; their limits are ignored.
    pub fn with_continuous(lower: &[f64], upper: &[f64], continuous: &[bool]) -> Result<Self> {
        let n = lower.len();
        for (what, len) in [
            ("upper limits", upper.len()),
            ("continuous", continuous.len()),
        ] {
            if len != n {
                return Err(PlanningError::DimensionMismatch {
                    what,
                    expected: n,
                    got: len,
                });
            }
        }
        if n == 0 {
            return Err(PlanningError::DimensionMismatch {
                what: "lower limits",
                expected: 1,
                got: 0,
            });
        }
        let mut l = lower.to_vec();
        let mut u = upper.to_vec();
        for i in 0..n {
            if continuous[i] {
                (l[i], u[i]) = (-PI, PI);
            } else if !(l[i].is_finite() && u[i].is_finite() && l[i] < u[i]) {
                return Err(PlanningError::InvalidLimits {
                    joint: i,
                    lower: l[i],
                    upper: u[i],
                });
            }
        }
        Ok(Self {
            lower: l,
            upper: u,
            weights: vec![1.0; n],
            unit_weights: true,
            continuous: continuous.to_vec(),
            any_continuous: continuous.iter().any(|&c| c),
        })
    }

    /// The space of a model's joints: revolute and prismatic joints keep their position limits,
    /// continuous joints wrap. Fails on a revolute joint without finite limits.
    pub fn from_model(model: &Model) -> Result<Self> {
        let lower: Vec<f64> = model.joints.iter().map(|j| j.limits.lower).collect();
        let upper: Vec<f64> = model.joints.iter().map(|j| j.limits.upper).collect();
        let continuous: Vec<bool> = model
            .joints
            .iter()
            .map(|j| j.kind == JointKind::Continuous)
            .collect();
        Self::with_continuous(&lower, &upper, &continuous)
    }

    /// Sets per-joint distance weights (finite, > 0).
    pub fn with_weights(mut self, weights: &[f64]) -> Result<Self> {
        check_vector("weights", weights, self.dim())?;
        if let Some(&w) = weights.iter().find(|&&w| w <= 0.0) {
            return Err(PlanningError::InvalidParameter {
                name: "weight",
                value: w,
                expected: "> 0",
            });
        }
        self.weights = weights.to_vec();
        self.unit_weights = weights.iter().all(|&w| w == 1.0);
        Ok(self)
    }

    /// Number of joints.
    #[inline]
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Lower limits [rad or m] (−π for continuous joints).
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper limits [rad or m] (π for continuous joints).
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Distance weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Whether every distance weight is 1 (the default).
    #[inline]
    pub fn has_unit_weights(&self) -> bool {
        self.unit_weights
    }

    /// Whether any joint is continuous.
    #[inline]
    pub fn has_continuous(&self) -> bool {
        self.any_continuous
    }

    /// Whether joint `i` is continuous.
    pub fn is_continuous(&self, i: usize) -> bool {
        self.continuous.get(i).copied().unwrap_or(false)
    }

    /// Signed difference `b − a` of joint `i` (shortest way round for continuous joints).
    #[inline(always)]
    pub fn joint_difference(&self, i: usize, a: f64, b: f64) -> f64 {
        let d = b - a;
        if self.any_continuous && self.continuous[i] {
            wrap(d)
        } else {
            d
        }
    }

    /// Squared weighted distance.
    #[inline]
    pub fn distance_squared(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..a.len().min(b.len()) {
            let d = self.joint_difference(i, a[i], b[i]);
            s += self.weights[i] * d * d;
        }
        s
    }

    /// Weighted distance \[rad\].
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.distance_squared(a, b).sqrt()
    }

    /// `out = a + t·(b − a)` for `t` in [0, 1]; continuous joints move the shorter way and are
    /// wrapped back into [-π, π). Bounded joints stay between their two end values: rounding
    /// would otherwise carry `t = 1` an ulp past `b`, out of the limits when `b` is on one.
    #[inline]
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for i in 0..out.len().min(a.len()).min(b.len()) {
            let v = a[i] + t * self.joint_difference(i, a[i], b[i]);
            out[i] = if self.any_continuous && self.continuous[i] {
                wrap(v)
            } else {
                v.max(a[i].min(b[i])).min(a[i].max(b[i]))
            };
        }
    }

    /// Joint `i`'s value at fraction `u` ∈ [0, 1) of its range \[rad or m\].
    #[inline]
    pub fn at_fraction(&self, i: usize, u: f64) -> f64 {
        self.lower[i] + u * (self.upper[i] - self.lower[i])
    }

    /// Whether `q` has the right length, is finite and lies within the limits (continuous
    /// joints: any finite value).
    pub fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.dim()
            && q.iter().enumerate().all(|(i, &v)| {
                v.is_finite() && (self.continuous[i] || (v >= self.lower[i] && v <= self.upper[i]))
            })
    }

    /// Moves every joint of `q` that lies outside its limits by at most `tolerance` [rad or m]
    /// onto the limit (as MoveIt fixes a start state "slightly outside bounds"); continuous
    /// joints are left alone. Returns how many joints moved, or the first joint farther out
    /// (then `q` is unchanged). `q` must have the space's length.
    pub fn snap_to_limits(
        &self,
        q: &mut [f64],
        tolerance: f64,
    ) -> std::result::Result<usize, LimitViolation> {
        let mut moved = 0;
        for (i, &v) in q.iter().enumerate() {
            if self.continuous[i] || (v >= self.lower[i] && v <= self.upper[i]) {
                continue;
            }
            // NaN fails both comparisons: it is outside by more than any tolerance.
            if !(v >= self.lower[i] - tolerance && v <= self.upper[i] + tolerance) {
                return Err(LimitViolation {
                    joint: i,
                    value: v,
                    lower: self.lower[i],
                    upper: self.upper[i],
                });
            }
            moved += 1;
        }
        if moved > 0 {
            for (i, v) in q.iter_mut().enumerate() {
                if !self.continuous[i] {
                    *v = v.clamp(self.lower[i], self.upper[i]);
                }
            }
        }
        Ok(moved)
    }

    /// Checks length and finiteness (errors), not the limits (see [`JointSpace::contains`]).
    pub fn check(&self, what: &'static str, q: &[f64]) -> Result<()> {
        check_vector(what, q, self.dim())
    }

    /// Lebesgue measure of the weighted space, `Π (upperᵢ − lowerᵢ)·√wᵢ` (for RRT*'s radius).
    pub fn measure(&self) -> f64 {
        (0..self.dim())
            .map(|i| (self.upper[i] - self.lower[i]) * self.weights[i].sqrt())
            .product()
    }
}

/// How far outside its limits a start or goal may lie and still be planned from the limit
/// \[rad or m\] (MoveIt's default for a start "slightly outside bounds" is of this order;
/// MotionBenchMaker's Fetch problems put roll joints at ±π against limits written ±3.14159).
pub const LIMIT_TOLERANCE: f64 = 1e-4;

/// A joint value outside its limits by more than the tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitViolation {
    /// Joint index.
    pub joint: usize,
    /// The value [rad or m].
    pub value: f64,
    /// Lower limit [rad or m].
    pub lower: f64,
    /// Upper limit [rad or m].
    pub upper: f64,
}

impl std::fmt::Display for LimitViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "joint {} at {} lies outside its limits [{}, {}]",
            self.joint, self.value, self.lower, self.upper
        )
    }
}

/// A seeded uniform sampler: xoshiro256++ (D. Blackman and S. Vigna, "Scrambled linear
/// pseudorandom number generators", ACM TOMS 2021), seeded through SplitMix64. The same seed
/// gives the same sequence on every platform; a draw costs a few integer instructions.
#[derive(Clone, Debug)]
pub struct Sampler {
    s: [u64; 4],
    /// Scratch of [`Self::sample_in_ball`]: per joint, the low end and width of the box.
    boxes: Vec<(f64, f64)>,
}

impl Sampler {
    /// A sampler from a seed.
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut next = || {
            // SplitMix64 (Steele, Lea and Flood 2014): never yields an all-zero state.
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
            boxes: Vec::new(),
        }
    }

    /// The next 64 random bits.
    #[inline]
    fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let out = (s[0].wrapping_add(s[3])).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// Writes a uniform sample of the space into `out`: two joints per 64 random bits, 32 bits
    /// each (a resolution of 2⁻³² of the joint's range).
    #[inline]
    pub fn sample(&mut self, space: &JointSpace, out: &mut [f64]) {
        let dim = space.dim().min(out.len());
        let (lower, upper, out) = (&space.lower[..dim], &space.upper[..dim], &mut out[..dim]);
        // Index pairs the compiler sees in bounds (an iterator chain here costs more than the
        // arithmetic); an odd last joint takes the first of its two numbers.
        let mut j = 0;
        while j + 1 < dim {
            let [u, v] = self.two_units();
            out[j] = lower[j] + u * (upper[j] - lower[j]);
            out[j + 1] = lower[j + 1] + v * (upper[j + 1] - lower[j + 1]);
            j += 2;
        }
        if j < dim {
            let [u, _] = self.two_units();
            out[j] = lower[j] + u * (upper[j] - lower[j]);
        }
    }

    /// Like [`Self::sample`], but gives up as soon as the joints drawn so far put the sample
    /// farther than `sqrt(radius2)` from `centre` (weighted distance, wrapping joints
    /// included): `None` then, else the squared distance. Rejection sampling of the ball
    /// without drawing the joints of a sample already rejected. Allocation-free.
    #[inline]
    pub fn sample_near(
        &mut self,
        space: &JointSpace,
        out: &mut [f64],
        centre: &[f64],
        radius2: f64,
    ) -> Option<f64> {
        self.draw_within(space, out, centre, radius2, |i, u| space.at_fraction(i, u))
    }

    /// A uniform sample of the part of the ball of radius `sqrt(radius2)` about `centre`
    /// (weighted distance) inside the joint limits, and its squared distance to `centre`:
    /// uniform in the box that bounds that part, rejected until inside the ball (in six
    /// dimensions π³/384 ≈ 8 % of a ball's bounding box is ball: about 12 draws for a ball
    /// inside the limits, most given up after two or four joints; the whole space can need
    /// thousands when the ball is small). `None` for spaces with continuous joints (their ball wraps) or after 64
    /// rejections. Allocation-free after the first call.
    #[inline]
    pub fn sample_in_ball(
        &mut self,
        space: &JointSpace,
        out: &mut [f64],
        centre: &[f64],
        radius2: f64,
    ) -> Option<f64> {
        if space.has_continuous() {
            return None;
        }
        let radius = radius2.sqrt();
        let dim = space.dim().min(centre.len());
        let mut boxes = std::mem::take(&mut self.boxes);
        boxes.clear();
        boxes.extend((0..dim).map(|i| {
            let half = radius / space.weights[i].sqrt();
            let lo = space.lower[i].max(centre[i] - half);
            (lo, space.upper[i].min(centre[i] + half) - lo)
        }));
        let in_box = |i: usize, u: f64| boxes[i].0 + u * boxes[i].1;
        let found = (0..64).find_map(|_| self.draw_within(space, out, centre, radius2, in_box));
        self.boxes = boxes;
        found
    }

    /// Draws `out` two joints per 64 random bits, joint `i` as `value(i, u)` for a uniform
    /// `u`, and gives up (`None`) as soon as the joints so far are farther than
    /// `sqrt(radius2)` from `centre`; else the squared distance.
    #[inline(always)]
    fn draw_within(
        &mut self,
        space: &JointSpace,
        out: &mut [f64],
        centre: &[f64],
        radius2: f64,
        value: impl Fn(usize, f64) -> f64,
    ) -> Option<f64> {
        let dim = space.dim().min(out.len()).min(centre.len());
        let mut d2 = 0.0;
        for (k, o) in out[..dim].chunks_mut(2).enumerate() {
            for ((v, u), i) in o.iter_mut().zip(self.two_units()).zip(2 * k..) {
                *v = value(i, u);
                let d = space.joint_difference(i, centre[i], *v);
                d2 += space.weights[i] * d * d;
            }
            if d2 > radius2 {
                return None;
            }
        }
        Some(d2)
    }

    /// Two uniform numbers in [0, 1) from one 64-bit draw, 32 bits each.
    #[inline]
    fn two_units(&mut self) -> [f64; 2] {
        const SCALE: f64 = 1.0 / (1u64 << 32) as f64;
        let bits = self.next_u64();
        [(bits >> 32) as f64 * SCALE, (bits as u32) as f64 * SCALE]
    }

    /// A uniform number in [0, 1): the top 53 bits as a fraction.
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform index in `0..n` (`n > 0`): the high word of a 64 × 64-bit product (bias
    /// below `n / 2⁶⁴`).
    #[inline]
    pub fn index(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n.max(1) as u128) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_ends_on_the_end_values_inside_the_limits() {
        // The UR5 limit of the MotionBenchMaker URDF (π rounded to 8 decimals).
        #[allow(clippy::approx_constant)]
        let limit = 3.14159265;
        let space = JointSpace::new(&[-limit], &[limit]).unwrap();
        let (a, b) = ([1.119192743634639], [limit]);
        // Plain a + t·(b − a) overshoots here: 3.1415926500000007 at t = 1.
        assert!(a[0] + (b[0] - a[0]) > limit);
        let mut q = [0.0];
        space.interpolate(&a, &b, 1.0, &mut q);
        assert_eq!(q, b);
        assert!(space.contains(&q));
        space.interpolate(&b, &a, 0.0, &mut q);
        assert_eq!(q, b);
        space.interpolate(&a, &b, 0.5, &mut q);
        assert!(q[0] > a[0] && q[0] < b[0]);
    }

    #[test]
    fn sampler_is_seeded_uniform_and_in_range() {
        let (mut a, mut b) = (Sampler::new(7), Sampler::new(7));
        let mut c = Sampler::new(8);
        let n = 200_000;
        let (mut sum, mut differ) = (0.0, 0);
        let mut bins = [0u32; 10];
        for _ in 0..n {
            let u = a.unit();
            assert_eq!(u, b.unit());
            assert!((0.0..1.0).contains(&u));
            differ += usize::from(u != c.unit());
            sum += u;
            bins[(u * 10.0) as usize] += 1;
        }
        assert!(differ > n - 10, "seeds 7 and 8 agree too often");
        // Mean within 5 standard deviations (σ = 1/√(12 n)).
        assert!((sum / n as f64 - 0.5).abs() < 5.0 / (12.0 * n as f64).sqrt());
        let expected = n as f64 / 10.0;
        let chi2: f64 = bins
            .iter()
            .map(|&k| (k as f64 - expected).powi(2) / expected)
            .sum();
        assert!(chi2 < 30.0, "chi² {chi2} over 9 degrees of freedom");
        let mut hits = [0u32; 7];
        for _ in 0..70_000 {
            hits[a.index(7)] += 1;
        }
        assert!(
            hits.iter().all(|&h| (9_000..11_000).contains(&h)),
            "{hits:?}"
        );
        // Joint samples: inside the limits, every joint (both halves of a draw) uniform.
        let space = JointSpace::new(&[-1.0, 0.0, 2.0], &[1.0, 4.0, 3.0]).unwrap();
        let mut q = [0.0; 3];
        let mut joint_bins = [[0u32; 10]; 3];
        for _ in 0..100_000 {
            a.sample(&space, &mut q);
            for (j, v) in q.iter().enumerate() {
                let (lo, hi) = (space.lower()[j], space.upper()[j]);
                assert!((lo..hi).contains(v));
                joint_bins[j][((v - lo) / (hi - lo) * 10.0) as usize] += 1;
            }
        }
        for bins in &joint_bins {
            assert!(
                bins.iter().all(|&k| (9_500..10_500).contains(&k)),
                "{bins:?}"
            );
        }
    }

    #[test]
    fn sample_in_ball_is_uniform_in_the_ball_clipped_by_the_limits() {
        // Weighted joints, and a ball reaching past the limits on several joints.
        let space = JointSpace::new(&[-3.0; 6], &[3.0; 6])
            .unwrap()
            .with_weights(&[1.0, 2.0, 1.0, 0.5, 1.0, 1.0])
            .unwrap();
        let centre = [0.5, -2.0, 0.0, 2.5, -0.5, 1.0];
        let r2 = 9.0;
        let (mut ball, mut plain) = (Sampler::new(13), Sampler::new(14));
        let mut q = [0.0; 6];
        let n = 40_000;
        let (mut mean, mut mean_ref) = ([0.0; 6], [0.0; 6]);
        let (mut d2_sum, mut d2_ref) = (0.0, 0.0);
        let mut inside = 0usize;
        for _ in 0..n {
            let d2 = ball.sample_in_ball(&space, &mut q, &centre, r2).unwrap();
            assert!((d2 - space.distance_squared(&q, &centre)).abs() < 1e-12);
            assert!(d2 <= r2 && space.contains(&q));
            d2_sum += d2;
            for (m, v) in mean.iter_mut().zip(&q) {
                *m += v;
            }
        }
        // The reference: uniform samples of the whole space that fall in the ball.
        while inside < n {
            plain.sample(&space, &mut q);
            let d2 = space.distance_squared(&q, &centre);
            if d2 <= r2 {
                inside += 1;
                d2_ref += d2;
                for (m, v) in mean_ref.iter_mut().zip(&q) {
                    *m += v;
                }
            }
        }
        for (m, m_ref) in mean.iter().zip(&mean_ref) {
            let (m, m_ref) = (m / n as f64, m_ref / n as f64);
            assert!((m - m_ref).abs() < 0.03, "mean {m} vs {m_ref}");
        }
        let (d2_mean, d2_ref) = (d2_sum / n as f64, d2_ref / n as f64);
        assert!((d2_mean - d2_ref).abs() < 0.05, "{d2_mean} vs {d2_ref}");
        // Wrapping joints are left to rejection sampling.
        let wrapping = JointSpace::with_continuous(&[-3.0; 2], &[3.0; 2], &[true, false]).unwrap();
        assert!(ball
            .sample_in_ball(&wrapping, &mut q, &[0.0; 2], 1.0)
            .is_none());
    }

    #[test]
    fn sample_near_is_rejection_sampling_of_the_ball() {
        let space = JointSpace::new(&[-3.0; 6], &[3.0; 6]).unwrap();
        let centre = [0.5, -1.0, 0.0, 2.0, -0.5, 1.0];
        let r2 = 16.0;
        let (mut near, mut plain) = (Sampler::new(11), Sampler::new(12));
        let mut q = [0.0; 6];
        let n = 40_000;
        let (mut accepted, mut inside) = (0usize, 0usize);
        let (mut mean, mut mean_ref) = ([0.0; 6], [0.0; 6]);
        for _ in 0..n {
            if let Some(d2) = near.sample_near(&space, &mut q, &centre, r2) {
                accepted += 1;
                assert!((d2 - space.distance_squared(&q, &centre)).abs() < 1e-12);
                assert!(d2 <= r2 && space.contains(&q));
                for (m, v) in mean.iter_mut().zip(&q) {
                    *m += v;
                }
            }
            plain.sample(&space, &mut q);
            if space.distance_squared(&q, &centre) <= r2 {
                inside += 1;
                for (m, v) in mean_ref.iter_mut().zip(&q) {
                    *m += v;
                }
            }
        }
        // Same acceptance as drawing whole samples and testing them (within 5 σ).
        let (p, p_ref) = (accepted as f64 / n as f64, inside as f64 / n as f64);
        let sigma = (p_ref * (1.0 - p_ref) / n as f64).sqrt();
        assert!(
            (p - p_ref).abs() < 5.0 * sigma * 2f64.sqrt(),
            "{p} vs {p_ref}"
        );
        // The same distribution: uniform in the ball clipped by the box (means within 0.05 of
        // each other, a few standard errors).
        for (m, m_ref) in mean.iter().zip(&mean_ref) {
            let (m, m_ref) = (m / accepted as f64, m_ref / inside as f64);
            assert!((m - m_ref).abs() < 0.05, "mean {m} vs {m_ref}");
        }
    }
}
