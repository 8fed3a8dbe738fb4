//! A fast `sin_cos` for joint angles, the one transcendental call in every kinematic recursion.
//!
//! Cody–Waite reduction by π/2 with a three-part constant, then the minimax polynomials of
//! Sun's fdlibm (`k_sin.c`, `k_cos.c`) on `[−π/4, π/4]`. Accurate to about one ulp for
//! `|x| < 2^19·π/2`; larger arguments fall back to the standard library.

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
        return x.sin_cos();
    }
    reduced_sin_cos(x)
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
    use super::sin_cos;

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
