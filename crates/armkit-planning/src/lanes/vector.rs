//! [`LaneF32`]: `N` `f32` lanes with element-wise arithmetic written as fixed-length loops,
//! which the compiler turns into one vector instruction per sixteen lanes (AVX-512), eight
//! (AVX2) or four (SSE);
//! [`LaneMask`]: a set of lanes. Plain loops, no closures: every operation must inline into the
//! caller compiled for AVX-512 or AVX2 and FMA, since a function left out of line keeps the
//! baseline target features.

use std::ops::{Add, Mul, Neg, Sub};

/// `N` single-precision lanes (eight for AVX2, sixteen for AVX-512).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct LaneF32<const N: usize>(pub [f32; N]);

macro_rules! lanewise {
    ($a:expr, $b:expr, |$x:ident, $y:ident| $e:expr) => {{
        let (a, b) = ($a.0, $b.0);
        let mut out = [0.0f32; N];
        for l in 0..N {
            let ($x, $y) = (a[l], b[l]);
            out[l] = $e;
        }
        LaneF32(out)
    }};
}

impl<const N: usize> Default for LaneF32<N> {
    fn default() -> Self {
        Self([0.0; N])
    }
}

impl<const N: usize> LaneF32<N> {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        Self([v; N])
    }

    /// Lane-wise `self · b + c`: fused (one instruction, one rounding) when `FUSED`, for code
    /// compiled where the CPU has FMA; a multiply and an add otherwise.
    #[inline(always)]
    pub fn mul_add<const FUSED: bool>(self, b: Self, c: Self) -> Self {
        if !FUSED {
            return self * b + c;
        }
        let (a, b, c) = (self.0, b.0, c.0);
        let mut out = [0.0f32; N];
        for l in 0..N {
            out[l] = a[l].mul_add(b[l], c[l]);
        }
        LaneF32(out)
    }

    /// Lane-wise `|self|² = x² + y² + z²` of a vector of lanes.
    #[inline(always)]
    pub fn norm2<const FUSED: bool>(v: &[Self; 3]) -> Self {
        v[2].mul_add::<FUSED>(v[2], v[1].mul_add::<FUSED>(v[1], v[0] * v[0]))
    }

    /// Lane-wise `max(self, o)` (`o` when either is NaN).
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| if x > y { x } else { y })
    }

    /// Lane-wise `|self|`.
    #[inline(always)]
    pub fn abs(self) -> Self {
        let mut out = self.0;
        for v in &mut out {
            *v = f32::from_bits(v.to_bits() & 0x7fff_ffff);
        }
        Self(out)
    }

    /// Lane-wise square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let mut out = self.0;
        for v in &mut out {
            *v = v.sqrt();
        }
        Self(out)
    }

    /// The lanes where `self < o`.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // indexed: 1.6 % fewer instructions than zipped iterators
    pub fn lt(self, o: Self) -> LaneMask<N> {
        let mut out = [0i32; N];
        for l in 0..N {
            out[l] = -i32::from(self.0[l] < o.0[l]);
        }
        LaneMask(out)
    }

    /// Sines and cosines of `f64` angles \[rad\], `|x| ≤` [`super::MAX_ANGLE`], in single precision:
    /// rounded to `f32`, reduced by π/2 with Cephes' three-part constant, then Cephes'
    /// `sinf`/`cosf` minimax polynomials on `[−π/4, π/4]` (error below 5e-7 at |x| ≤ 8 and
    /// 1e-6 at 16, the rounding of x included).
    #[inline(always)]
    pub fn sin_cos<const FUSED: bool>(x: &[f64; N]) -> (Self, Self) {
        // Round to nearest by adding and removing 1.5·2^23; the low mantissa bits of the
        // shifted value are the quadrant.
        const SHIFTER: f32 = 12_582_912.0;
        const DP1: f32 = 1.570_312_5;
        const DP2: f32 = 4.837_513e-4;
        const DP3: f32 = 7.549_79e-8;
        // Converted in a loop of its own, so the arithmetic below runs on whole f32 vectors (a
        // mixed f64/f32 loop is vectorised at the f64 width).
        let mut xf = [0.0f32; N];
        for l in 0..N {
            xf[l] = x[l] as f32;
        }
        let x = Self(xf);
        let c = Self::splat;
        let shifted = x.mul_add::<FUSED>(c(std::f32::consts::FRAC_2_PI), c(SHIFTER));
        let k = shifted - c(SHIFTER);
        let minus_k = -k;
        let r = minus_k.mul_add::<FUSED>(
            c(DP3),
            minus_k.mul_add::<FUSED>(c(DP2), minus_k.mul_add::<FUSED>(c(DP1), x)),
        );
        let z = r * r;
        let sp = z.mul_add::<FUSED>(c(-1.951_529_6e-4), c(8.332_161e-3));
        let sp = z.mul_add::<FUSED>(sp, c(-1.666_665_5e-1));
        let sr = (r * z).mul_add::<FUSED>(sp, r);
        let cp = z.mul_add::<FUSED>(c(2.443_315_7e-5), c(-1.388_731_6e-3));
        let cp = z.mul_add::<FUSED>(cp, c(4.166_664_6e-2));
        let cr = (z * z).mul_add::<FUSED>(cp, z.mul_add::<FUSED>(c(-0.5), c(1.0)));
        let mut s = [0.0f32; N];
        let mut co = [0.0f32; N];
        for l in 0..N {
            let quadrant = shifted.0[l].to_bits();
            let (sr, cr) = (sr.0[l], cr.0[l]);
            let (sv, cv) = if quadrant & 1 == 0 {
                (sr, cr)
            } else {
                (cr, sr)
            };
            // Quadrants 2 and 3 negate the sine, 1 and 2 the cosine.
            let s_sign = (quadrant & 2) << 30;
            let c_sign = (quadrant.wrapping_add(1) & 2) << 30;
            s[l] = f32::from_bits(sv.to_bits() ^ s_sign);
            co[l] = f32::from_bits(cv.to_bits() ^ c_sign);
        }
        (Self(s), Self(co))
    }
}

/// A set of lanes: all bits set in a member lane, clear elsewhere (the layout of a SIMD
/// comparison result, so sets stay in vector registers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LaneMask<const N: usize>(pub [i32; N]);

impl<const N: usize> LaneMask<N> {
    /// Whether the set has a lane.
    #[inline(always)]
    pub fn any(self) -> bool {
        let mut acc = 0;
        for l in 0..N {
            acc |= self.0[l];
        }
        acc != 0
    }
}

impl<const N: usize> std::ops::BitAnd for LaneMask<N> {
    type Output = Self;
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // indexed, as in `LaneF32::lt`
    fn bitand(self, o: Self) -> Self {
        let mut out = self.0;
        for l in 0..N {
            out[l] &= o.0[l];
        }
        Self(out)
    }
}

impl<const N: usize> Add for LaneF32<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| x + y)
    }
}

impl<const N: usize> Sub for LaneF32<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| x - y)
    }
}

impl<const N: usize> Mul for LaneF32<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| x * y)
    }
}

impl<const N: usize> Mul<f32> for LaneF32<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f32) -> Self {
        self * LaneF32::splat(o)
    }
}

impl<const N: usize> Neg for LaneF32<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut out = self.0;
        for v in &mut out {
            *v = -*v;
        }
        Self(out)
    }
}

/// The sphere–primitive test of `armkit_collision::primitive` on lanes.
impl<const N: usize> armkit_collision::primitive::Lanes for LaneF32<N> {
    type Scalar = f32;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        LaneF32::splat(x)
    }
    #[inline(always)]
    fn zero() -> Self {
        LaneF32::splat(0.0)
    }
    #[inline(always)]
    fn mul_add<const FUSED: bool>(self, b: Self, c: Self) -> Self {
        LaneF32::mul_add::<FUSED>(self, b, c)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        LaneF32::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        LaneF32::max(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        LaneF32::sqrt(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const LANES: usize = 16;

    #[test]
    fn sin_cos_matches_std_over_joint_ranges() {
        let mut worst = 0.0f64;
        for i in 0..20_000 {
            let mut x = [0.0; LANES];
            for (l, v) in x.iter_mut().enumerate() {
                *v = -16.0 + 32.0 * ((i * LANES + l) as f64 / (20_000.0 * LANES as f64));
            }
            let (s, c) = LaneF32::sin_cos::<false>(&x);
            let (fs, fc) = LaneF32::sin_cos::<true>(&x);
            for l in 0..LANES {
                assert!((fs.0[l] - s.0[l]).abs() < 1e-6 && (fc.0[l] - c.0[l]).abs() < 1e-6);
            }
            for ((x, s), c) in x.iter().zip(s.0).zip(c.0) {
                worst = worst
                    .max((s as f64 - x.sin()).abs())
                    .max((c as f64 - x.cos()).abs());
            }
        }
        assert!(worst < 1e-6, "worst error {worst}");
    }

    #[test]
    fn lane_ops() {
        lane_ops_at::<8>();
        lane_ops_at::<16>();
    }

    fn lane_ops_at<const N: usize>() {
        let a = LaneF32::<N>(std::array::from_fn(|l| {
            let v = (l % 8 + 1) as f32;
            if l % 2 == 0 {
                v
            } else {
                -v
            }
        }));
        let b = LaneF32::splat(2.0);
        assert_eq!((a * b).0[1], -4.0);
        assert_eq!((a - b).0[2], 1.0);
        assert_eq!(a.abs().0[3], 4.0);
        assert_eq!(a.max(b).0[1], 2.0);
        assert_eq!((-a).0[0], -1.0);
        assert_eq!(LaneF32::<N>::splat(9.0).sqrt().0[5], 3.0);
        let m = a.lt(LaneF32::splat(-5.5));
        let expected: [i32; N] = std::array::from_fn(|l| -i32::from(l % 8 == 5 || l % 8 == 7));
        assert_eq!(m.0, expected);
        assert!(m.any());
        assert!(!a.lt(LaneF32::splat(-8.0)).any());
        let last: [i32; N] = std::array::from_fn(|l| -i32::from(l % 8 == 7));
        assert_eq!((m & a.lt(LaneF32::splat(-7.0))).0, last);
    }
}
