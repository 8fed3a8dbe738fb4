//! A fast `sin_cos` for joint angles, the one transcendental call in every kinematic recursion,
//! and a branch-free `atan2` for the analytic IK solvers, which take every joint angle from a
//! `(sin, cos)` pair in one batch at the end of a solve.
//!
//! `sin_cos`: Cody–Waite reduction by π/2 with a three-part constant, then the minimax
//! polynomials of Sun's fdlibm (`k_sin.c`, `k_cos.c`) on `[−π/4, π/4]`. Accurate to about one
//! ulp for `|x| < 2^19·π/2`; larger arguments fall back to the standard library.
//!
//! `atan2`: reduction to the first octant by symmetry, then by `atan(a) = π/4 + atan((a − 1) /
//! (a + 1))` to `|t| ≤ tan(π/8)`, inside the range `[0, 7/16]` of fdlibm's `s_atan.c` minimax
//! polynomial; one division per angle and no branch, so slices vectorise.

const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
// π/2 split so that k·PIO2_1 is exact for |k| < 2^20.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;

const S1: f64 = -1.666_666_666_666_663_2e-1;
const S2: f64 = 8.333_333_333_322_49e-3;
const S3: f64 = -1.984_126_982_985_795e-4;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;

const C1: f64 = 4.166_666_666_666_66e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= MAX_REDUCED {
        return std_sin_cos(x);
    }
    reduced_sin_cos(x)
}

/// The standard library's `sin_cos`, kept out of line: inlined, its speculatable intrinsics
/// let the compiler evaluate it on every call and select.
#[cold]
#[inline(never)]
fn std_sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// Sines and cosines of a slice, written into `sin` and `cos` (same length). Branch-free in the
/// common range, so the compiler evaluates two angles per vector instruction.
#[inline]
pub fn sin_cos_slice(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    if x.iter().all(|v| v.abs() < MAX_REDUCED) {
        for ((x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            (*s, *c) = reduced_sin_cos(*x);
        }
    } else {
        for ((x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            (*s, *c) = sin_cos(*x);
        }
    }
}

/// Arguments below this are reduced exactly with the three-part π/2.
const MAX_REDUCED: f64 = 8.0e5;

// fdlibm `s_atan.c`: atan(t) = t − t·(z·P(z²) + z²·Q(z²)), z = t², for |t| < 7/16.
const AT: [f64; 11] = [
    3.333_333_333_333_293e-1,
    -1.999_999_999_987_648_3e-1,
    1.428_571_427_250_346_6e-1,
    -1.111_111_040_546_235_6e-1,
    9.090_887_133_436_507e-2,
    -7.691_876_205_044_83e-2,
    6.661_073_137_387_531e-2,
    -5.833_570_133_790_573_5e-2,
    4.976_877_994_615_932_4e-2,
    -3.653_157_274_421_691_6e-2,
    1.628_582_011_536_578_2e-2,
];
/// tan(π/8) = √2 − 1.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
// π/4, π/2 and π as a double plus the rounding error of that double.
const PIO4_HI: f64 = std::f64::consts::FRAC_PI_4;
const PIO4_LO: f64 = 3.061_616_997_868_383e-17;
const PIO2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PIO2_LO: f64 = 6.123_233_995_736_766e-17;
const PI_HI: f64 = std::f64::consts::PI;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

/// `atan2(y, x)` \[rad\] in `[−π, π]`, within about two ulps of the standard library for finite
/// arguments, with the same signs of zero and `atan2(0, 0) = 0`; NaN in, NaN out (infinite
/// arguments are not supported).
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    // First octant: atan(lo/hi) with lo ≤ hi.
    let swap = ay > ax;
    let (hi, lo) = if swap { (ay, ax) } else { (ax, ay) };
    // Above tan(π/8), atan(lo/hi) = π/4 + atan((lo − hi)/(lo + hi)).
    let shift = lo > TAN_PI_8 * hi;
    let (num, den) = if shift { (lo - hi, lo + hi) } else { (lo, hi) };
    let t = if hi == 0.0 { 0.0 } else { num / den };
    let z = t * t;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let atan_t = t - t * (s1 + s2);
    let r = if shift {
        PIO4_HI + (atan_t + PIO4_LO)
    } else {
        atan_t
    };
    let r = if swap { (PIO2_HI - r) + PIO2_LO } else { r };
    let r = if x.is_sign_negative() {
        (PI_HI - r) + PI_LO
    } else {
        r
    };
    r.copysign(y)
}

/// `y[i] ← atan2(y[i], x[i])` for slices of one length (see [`atan2`]). On x86-64 CPUs with
/// AVX2 the loop runs four angles per instruction (one blend per select instead of three);
/// the arithmetic is the same, so are the results.
#[inline]
pub fn atan2_slice(y: &mut [f64], x: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, the only feature the function enables.
        unsafe { atan2_slice_avx2(y, x) };
        return;
    }
    atan2_loop(y, x);
}

/// [`atan2_loop`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn atan2_slice_avx2(y: &mut [f64], x: &[f64]) {
    atan2_loop(y, x);
}

#[inline(always)]
fn atan2_loop(y: &mut [f64], x: &[f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y = atan2(*y, *x);
    }
}

#[inline(always)]
fn reduced_sin_cos(x: f64) -> (f64, f64) {
    // Round to nearest by adding and removing 1.5·2^52 (no libm call); the low mantissa bits
    // of the shifted value are the quadrant.
    const SHIFTER: f64 = 6_755_399_441_055_744.0;
    let shifted = x * INV_PIO2 + SHIFTER;
    let quadrant = shifted.to_bits();
    let k = shifted - SHIFTER;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    // Quadrant 1: (c, −s); 2: (−s, −c); 3: (−c, s).
    let swap = quadrant & 1 == 1;
    let (sin, cos) = if swap { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(sin.to_bits() ^ sin_sign),
        f64::from_bits(cos.to_bits() ^ cos_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::{atan2, sin_cos};

    #[test]
    fn atan2_matches_the_standard_library() {
        let mut worst = 0.0f64;
        let mut x = -3.0;
        while x < 3.0 {
            let mut y = -3.0;
            while y < 3.0 {
                let (a, a0) = (atan2(y, x), y.atan2(x));
                worst = worst.max((a - a0).abs() / a0.abs().max(f64::MIN_POSITIVE));
                y += 7.31e-3;
            }
            x += 6.97e-3;
        }
        // Near the octant boundaries, the axes and tan(π/8), and across scales.
        for &(y, x) in &[
            (1.0, 1.0),
            (1.0, 1.0 + 1e-15),
            (0.414_213_562_373_095, 1.0),
            (0.414_213_562_373_096, 1.0),
            (1e-300, 1.0),
            (1.0, 1e-300),
            (-1e-20, -1.0),
            (3e200, -2e200),
            (-0.5, 1e-17),
        ] {
            for (y, x) in [(y, x), (-y, x), (y, -x), (-y, -x), (x, y)] {
                let (a, a0) = (atan2(y, x), y.atan2(x));
                worst = worst.max((a - a0).abs() / a0.abs());
            }
        }
        assert!(worst < 4.5e-16, "worst relative error {worst:e}");
        for (y, x) in [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (0.0, -1.0),
        ] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "({y}, {x})");
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        let (ys, xs) = ([0.3, -2.0, 0.0], [-1.0, 0.5, 2.0]);
        let mut out = ys;
        super::atan2_slice(&mut out, &xs);
        for i in 0..3 {
            assert_eq!(out[i].to_bits(), atan2(ys[i], xs[i]).to_bits());
        }
    }

    #[test]
    fn slice_version_matches() {
        let x: Vec<f64> = (0..100)
            .map(|i| i as f64 * 0.37 - 18.0)
            .chain([1e7, f64::NAN])
            .collect();
        let (mut s, mut c) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        super::sin_cos_slice(&x, &mut s, &mut c);
        for i in 0..x.len() {
            let (s0, c0) = sin_cos(x[i]);
            assert!(s[i].to_bits() == s0.to_bits() && c[i].to_bits() == c0.to_bits());
        }
    }

    #[test]
    fn matches_the_standard_library() {
        let mut worst = 0.0f64;
        let mut x = -40.0;
        while x < 40.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            x += 1.234_567e-3;
        }
        assert!(worst < 4e-16, "worst {worst:e}");
        for x in [
            0.0,
            -0.0,
            1e-300,
            1e5,
            -7.5e5,
            1e6,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s.is_nan() && s0.is_nan()) || (s - s0).abs() <= 1e-15 * x.abs().max(1.0),
                "{x}"
            );
            assert!((c.is_nan() && c0.is_nan()) || (c - c0).abs() <= 1e-15 * x.abs().max(1.0));
        }
    }
}
