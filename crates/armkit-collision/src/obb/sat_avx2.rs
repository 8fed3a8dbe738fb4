//! The box test and box motion of the collision traversal in AVX intrinsics: the same
//! operations as [`super::sat::lane_separated`] and [`LaneFrame::moved`], one instruction per
//! four-lane operation (lane `k` broadcast by a permute). Only called on CPUs with AVX2.

use std::arch::x86_64::*;

use super::sat::{LaneFrame, LaneNode, Motion, ABS_R_EPS, L4};

#[inline(always)]
fn ld(v: &L4) -> __m256d {
    // SAFETY: `L4` is 32-byte aligned and holds four f64.
    unsafe { _mm256_load_pd(v.0.as_ptr()) }
}

#[inline(always)]
fn st(v: __m256d) -> L4 {
    let mut o = L4::default();
    // SAFETY: as in `ld`.
    unsafe { _mm256_store_pd(o.0.as_mut_ptr(), v) };
    o
}

#[inline]
#[target_feature(enable = "avx2")]
fn lane<const K: i32>(v: __m256d) -> __m256d {
    _mm256_permute4x64_pd::<K>(v)
}

/// `u·x + v·y + w·z` with `x, y, z` lanes 0, 1, 2 of `k` broadcast.
#[inline]
#[target_feature(enable = "avx2")]
fn comb(u: __m256d, v: __m256d, w: __m256d, k: __m256d) -> __m256d {
    let x = _mm256_mul_pd(u, lane::<0x00>(k));
    let y = _mm256_mul_pd(v, lane::<0x55>(k));
    let z = _mm256_mul_pd(w, lane::<0xAA>(k));
    _mm256_add_pd(_mm256_add_pd(x, y), z)
}

/// `u·k[j] + v·l[j] + w·m[j]`: the combination with lane `j` of three vectors.
#[inline]
#[target_feature(enable = "avx2")]
fn comb_lane<const J: i32>(
    u: __m256d,
    v: __m256d,
    w: __m256d,
    k: __m256d,
    l: __m256d,
    m: __m256d,
) -> __m256d {
    let x = _mm256_mul_pd(u, lane::<J>(k));
    let y = _mm256_mul_pd(v, lane::<J>(l));
    let z = _mm256_mul_pd(w, lane::<J>(m));
    _mm256_add_pd(_mm256_add_pd(x, y), z)
}

#[inline]
#[target_feature(enable = "avx2")]
fn abs(v: __m256d) -> __m256d {
    _mm256_andnot_pd(_mm256_set1_pd(-0.0), v)
}

#[inline]
#[target_feature(enable = "avx2")]
fn any_gt(x: __m256d, y: __m256d) -> bool {
    _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(x, y)) != 0
}

/// [`LaneFrame::moved`].
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn moved(f: &LaneFrame, m: &Motion) -> LaneFrame {
    let (u, v, w) = (ld(&f.rows[0]), ld(&f.rows[1]), ld(&f.rows[2]));
    let r = &m.rows;
    let row = |k: usize| {
        let x = _mm256_mul_pd(u, _mm256_set1_pd(r[k][0]));
        let y = _mm256_mul_pd(v, _mm256_set1_pd(r[k][1]));
        let z = _mm256_mul_pd(w, _mm256_set1_pd(r[k][2]));
        st(_mm256_add_pd(_mm256_add_pd(x, y), z))
    };
    let c = comb(
        ld(&m.cols[0]),
        ld(&m.cols[1]),
        ld(&m.cols[2]),
        ld(&f.center),
    );
    LaneFrame {
        rows: [row(0), row(1), row(2)],
        center: st(_mm256_add_pd(c, ld(&m.t))),
    }
}

/// [`super::sat::lane_separated`].
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn separated(
    fa: &LaneFrame,
    fb: &LaneFrame,
    na: &LaneNode,
    nb: &LaneNode,
) -> Option<f64> {
    let d = _mm256_sub_pd(ld(&fb.center), ld(&fa.center));
    let dd = st(d).0;
    let d2 = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2];
    let reach = na.radius + nb.radius;
    if d2 > reach * reach {
        return None;
    }
    let (c0, c1, c2) = (ld(&fa.rows[0]), ld(&fa.rows[1]), ld(&fa.rows[2]));
    let (b0, b1, b2) = (ld(&fb.rows[0]), ld(&fb.rows[1]), ld(&fb.rows[2]));
    let (ha, hb) = (ld(&na.half), ld(&nb.half));
    // A's face axes.
    let t = comb(c0, c1, c2, d);
    let col0 = comb_lane::<0x00>(c0, c1, c2, b0, b1, b2);
    let col1 = comb_lane::<0x55>(c0, c1, c2, b0, b1, b2);
    let col2 = comb_lane::<0xAA>(c0, c1, c2, b0, b1, b2);
    let reach_a = _mm256_add_pd(ha, comb(abs(col0), abs(col1), abs(col2), hb));
    if any_gt(abs(t), reach_a) {
        return None;
    }
    // B's face axes.
    let s = comb(b0, b1, b2, d);
    let row0 = comb_lane::<0x00>(b0, b1, b2, c0, c1, c2);
    let row1 = comb_lane::<0x55>(b0, b1, b2, c0, c1, c2);
    let row2 = comb_lane::<0xAA>(b0, b1, b2, c0, c1, c2);
    let (ar0, ar1, ar2) = (abs(row0), abs(row1), abs(row2));
    let reach_b = _mm256_add_pd(hb, comb(ar0, ar1, ar2, ha));
    if any_gt(abs(s), reach_b) {
        return None;
    }
    // Edge axes c_i × b_j, lanes j; (i, i1, i2) cyclic.
    let eps = _mm256_set1_pd(ABS_R_EPS);
    let ar = [
        _mm256_add_pd(ar0, eps),
        _mm256_add_pd(ar1, eps),
        _mm256_add_pd(ar2, eps),
    ];
    let row = [row0, row1, row2];
    let tl = [lane::<0x00>(t), lane::<0x55>(t), lane::<0xAA>(t)];
    let al = [lane::<0x00>(ha), lane::<0x55>(ha), lane::<0xAA>(ha)];
    // Lanes (1, 2, 0, 3) and (2, 0, 1, 3).
    let (hb1, hb2) = (lane::<0xC9>(hb), lane::<0xD2>(hb));
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let lhs = abs(_mm256_sub_pd(
            _mm256_mul_pd(row[i1], tl[i2]),
            _mm256_mul_pd(row[i2], tl[i1]),
        ));
        let ra = _mm256_add_pd(_mm256_mul_pd(ar[i2], al[i1]), _mm256_mul_pd(ar[i1], al[i2]));
        let rb = _mm256_add_pd(
            _mm256_mul_pd(hb1, lane::<0xD2>(ar[i])),
            _mm256_mul_pd(hb2, lane::<0xC9>(ar[i])),
        );
        if any_gt(lhs, _mm256_add_pd(ra, rb)) {
            return None;
        }
    }
    Some(d2)
}
