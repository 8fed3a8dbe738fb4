//! A fast `sin_cos` for joint angles, the one transcendental call in every kinematic recursion.
//!
//! Cody–Waite reduction by π/2 with a three-part constant, then the minimax polynomials of
//! Sun's fdlibm (`k_sin.c`, `k_cos.c`) on `[−π/4, π/4]`. Accurate to about one ulp for
//! `|x| < 2^19·π/2`; larger arguments fall back to the standard library.

const INV_PIO2: f64 = 6.366_197_723_675_813_4e-1;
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

const C1: f64 = 4.166_666_666_666_660_2e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < 8.0e5) {
        return x.sin_cos();
    }
    // Round to nearest by adding and removing 1.5·2^52 (no libm call, no SSE4.1 needed).
    const SHIFTER: f64 = 6_755_399_441_055_744.0;
    let k = (x * INV_PIO2 + SHIFTER) - SHIFTER;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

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
        for x in [0.0, -0.0, 1e-300, 1e5, -7.5e5, 1e6, 1e300, f64::INFINITY, f64::NAN] {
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
