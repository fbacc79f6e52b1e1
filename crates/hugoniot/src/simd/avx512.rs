//! Pieces the AVX-512 loops share (the neighbour pick and both passes' cubic-spline pair
//! loops): each is the portable code's own expression, in the same order.

use std::arch::x86_64::*;

/// The mask of the first `n` (<= 8) lanes.
#[inline]
pub(crate) fn live(n: usize) -> __mmask8 {
    ((1u32 << n) - 1) as __mmask8
}

/// Store the lanes of `j` that `keep` selects, packed, at `out + end`, and return the new
/// end. Writes 8 entries from `out + end` on.
///
/// # Safety
/// `out + end + 8` lies within one allocation the caller may write.
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,avx,popcnt")]
pub(crate) unsafe fn append_kept(out: *mut u32, end: usize, keep: __mmask8, j: __m256i) -> usize {
    _mm256_storeu_si256(
        out.add(end) as *mut __m256i,
        _mm256_maskz_compress_epi32(keep, j),
    );
    end + keep.count_ones() as usize
}

/// x_i - x_j and v_i - v_j of the live lanes (zero elsewhere), gathered from the flat
/// arrays `xb` and `vb` (D per particle) at the offsets `jd` = D j.
///
/// # Safety
/// Every live offset plus D lies within both arrays.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
pub(crate) unsafe fn pair_differences<const D: usize>(
    ox: &[__m512d; D],
    ov: &[__m512d; D],
    xb: *const f64,
    vb: *const f64,
    live: __mmask8,
    jd: __m256i,
) -> ([__m512d; D], [__m512d; D]) {
    let zero = _mm512_setzero_pd();
    let mut x = [zero; D];
    let mut v = [zero; D];
    for a in 0..D {
        x[a] = _mm512_sub_pd(
            ox[a],
            _mm512_mask_i32gather_pd::<8>(zero, live, jd, xb.add(a)),
        );
        v[a] = _mm512_sub_pd(
            ov[a],
            _mm512_mask_i32gather_pd::<8>(zero, live, jd, vb.add(a)),
        );
    }
    (x, v)
}

/// r^2 (summed over the axes in order, from 0), r, the lanes with r > 0, and r with 1 where
/// it is 0 (the divisor the pair loops use).
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
pub(crate) fn distance<const D: usize>(x: &[__m512d; D]) -> (__m512d, __m512d, __mmask8, __m512d) {
    let zero = _mm512_setzero_pd();
    let mut r2 = zero;
    for xa in x.iter() {
        r2 = _mm512_add_pd(r2, _mm512_mul_pd(*xa, *xa));
    }
    let r = _mm512_sqrt_pd(r2);
    let pos = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(r, zero);
    (
        r2,
        r,
        pos,
        _mm512_mask_blend_pd(pos, _mm512_set1_pd(1.0), r),
    )
}

/// The cubic spline's pieces at q = r / h (`kernel::shape_of`): t = max(2 - q, 0),
/// u = max(1 - q, 0) and their squares.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
pub(crate) fn cubic_pieces(r: __m512d, ih: __m512d) -> (__m512d, __m512d, __m512d, __m512d) {
    let zero = _mm512_setzero_pd();
    let q = _mm512_mul_pd(r, ih);
    let t = _mm512_max_pd(_mm512_sub_pd(_mm512_set1_pd(2.0), q), zero);
    let u = _mm512_max_pd(_mm512_sub_pd(_mm512_set1_pd(1.0), q), zero);
    (t, u, _mm512_mul_pd(t, t), _mm512_mul_pd(u, u))
}
