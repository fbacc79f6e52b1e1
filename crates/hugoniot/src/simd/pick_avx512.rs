//! The neighbour pick on AVX-512: the distance test of eight candidates in one vector, and
//! the indices of those within the support packed together by a compress instruction and
//! stored at the end of the list. The portable path (`mask` and `near`, then a branch-free
//! pick) writes a byte per candidate and reads it back one candidate at a time; this path
//! writes neither, and it does not pad a row of cells to whole vectors in memory (the
//! last vector of a row is masked).
//!
//! Same tests, term by term, as the portable path (r^2 summed over the axes in order, the
//! support as SUPPORT/2 (h_i + h_j) + delta), so the same lists in the same order.

use super::avx512::{append_kept, live};
use crate::kernel::SUPPORT;
use std::arch::x86_64::*;

/// Append to `idx` the members `members[lo..hi]` of every range whose positions (columns
/// `pos`, h `hs`, both indexed like `members`) are within the support plus `delta` of the
/// particle at `xi` with h `hi_own`, except `me` itself; in range order, then member order.
///
/// # Safety
/// The CPU has AVX-512F, AVX-512VL and POPCNT, and every range lies within `members`, each column
/// of `pos` and `hs`.
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx512f,avx512vl,avx2,avx,popcnt")]
pub(crate) unsafe fn rows<const D: usize>(
    xi: &[f64; D],
    hi_own: f64,
    delta: f64,
    pos: &[&[f64]; D],
    hs: &[f64],
    members: &[u32],
    ranges: &[(usize, usize)],
    me: u32,
    idx: &mut Vec<u32>,
) {
    let total: usize = ranges.iter().map(|&(lo, hi)| hi - lo).sum();
    // A packed vector is stored whole (8 lanes), past the kept ones.
    idx.reserve(total + 8);
    let mut end = idx.len();
    let out = idx.as_mut_ptr();
    let xv: [__m512d; D] = std::array::from_fn(|c| _mm512_set1_pd(xi[c]));
    let hv = _mm512_set1_pd(hi_own);
    let half = _mm512_set1_pd(SUPPORT * 0.5);
    let dv = _mm512_set1_pd(delta);
    let mev = _mm256_set1_epi32(me as i32);
    for &(lo, hi) in ranges {
        let mut s = lo;
        while s < hi {
            let lanes = live((hi - s).min(8));
            let mut r2 = _mm512_setzero_pd();
            for c in 0..D {
                let p = _mm512_maskz_loadu_pd(lanes, pos[c].as_ptr().add(s));
                let d = _mm512_sub_pd(xv[c], p);
                r2 = _mm512_add_pd(r2, _mm512_mul_pd(d, d));
            }
            let h = _mm512_maskz_loadu_pd(lanes, hs.as_ptr().add(s));
            let sup = _mm512_add_pd(_mm512_mul_pd(half, _mm512_add_pd(hv, h)), dv);
            let near = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(lanes, r2, _mm512_mul_pd(sup, sup));
            let j = _mm256_maskz_loadu_epi32(lanes, members.as_ptr().add(s) as *const i32);
            let keep = _mm256_mask_cmpneq_epi32_mask(near, j, mev);
            end = append_kept(out, end, keep, j);
            s += 8;
        }
    }
    idx.set_len(end);
}

/// Append to `idx` the candidates `cand` within the support, plus `delta`, of the particle
/// at `xi` with h `hi_own` (positions and h gathered from `x` and `h`), in the candidates'
/// order.
///
/// # Safety
/// The CPU has AVX-512F, AVX-512VL and POPCNT; every candidate is below `x.len()` and `h.len()`,
/// and `D x.len()` fits an i32.
#[target_feature(enable = "avx512f,avx512vl,avx2,avx,popcnt")]
pub(crate) unsafe fn near<const D: usize>(
    xi: &[f64; D],
    hi_own: f64,
    delta: f64,
    x: &[[f64; D]],
    h: &[f64],
    cand: &[u32],
    idx: &mut Vec<u32>,
) {
    idx.reserve(cand.len() + 8);
    let mut end = idx.len();
    let out = idx.as_mut_ptr();
    let base = x.as_ptr() as *const f64;
    let xv: [__m512d; D] = std::array::from_fn(|c| _mm512_set1_pd(xi[c]));
    let hv = _mm512_set1_pd(hi_own);
    let half = _mm512_set1_pd(SUPPORT * 0.5);
    let dv = _mm512_set1_pd(delta);
    let stride = _mm256_set1_epi32(D as i32);
    let mut s = 0;
    while s < cand.len() {
        let lanes = live((cand.len() - s).min(8));
        let j = _mm256_maskz_loadu_epi32(lanes, cand.as_ptr().add(s) as *const i32);
        let at = _mm256_mullo_epi32(j, stride);
        let mut r2 = _mm512_setzero_pd();
        for c in 0..D {
            let p = _mm512_mask_i32gather_pd::<8>(_mm512_setzero_pd(), lanes, at, base.add(c));
            let d = _mm512_sub_pd(xv[c], p);
            r2 = _mm512_add_pd(r2, _mm512_mul_pd(d, d));
        }
        let hj = _mm512_mask_i32gather_pd::<8>(_mm512_setzero_pd(), lanes, j, h.as_ptr());
        let sup = _mm512_add_pd(_mm512_mul_pd(half, _mm512_add_pd(hv, hj)), dv);
        let keep = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(lanes, r2, _mm512_mul_pd(sup, sup));
        end = append_kept(out, end, keep, j);
        s += 8;
    }
    idx.set_len(end);
}
