//! The neighbour pick on AVX2 (CPUs without AVX-512, such as AMD Zen 3 and Intel's desktop
//! cores): the distance test of four candidates in one vector, and the indices of those
//! within the support packed together by a byte shuffle from a table of the 16 masks, then
//! stored at the end of the list. AVX2 has no compress instruction; the shuffle does its
//! work for four lanes.
//!
//! The same tests, term by term, as the portable path and the AVX-512 pick (`pick_avx512`): r^2
//! summed over the axes in order, the support as SUPPORT/2 (h_i + h_j) + delta. So the same
//! lists in the same order.

use crate::kernel::SUPPORT;
use std::arch::x86_64::*;

/// For each 4-bit mask, the byte shuffle that moves the selected u32 lanes, in order, to
/// the front (the rest of the bytes are taken from lane 0; they lie past the list's end).
static PACK: [[u8; 16]; 16] = pack_table();

const fn pack_table() -> [[u8; 16]; 16] {
    let mut t = [[0u8; 16]; 16];
    let mut m = 0;
    while m < 16 {
        let mut out = 0;
        let mut lane = 0;
        while lane < 4 {
            if m & (1 << lane) != 0 {
                let mut b = 0;
                while b < 4 {
                    t[m][out * 4 + b] = (lane * 4 + b) as u8;
                    b += 1;
                }
                out += 1;
            }
            lane += 1;
        }
        m += 1;
    }
    t
}

/// The lane masks of the first n (0..=4) of four lanes: the 64-bit form at offset 4 - n of
/// LIVE64, the 32-bit form at offset 4 - n of LIVE32.
static LIVE64: [i64; 8] = [-1, -1, -1, -1, 0, 0, 0, 0];
static LIVE32: [i32; 8] = [-1, -1, -1, -1, 0, 0, 0, 0];

/// The masks of the first `n` (<= 4) lanes: for four f64 and for four u32.
#[inline]
#[target_feature(enable = "avx2,avx")]
unsafe fn live4(n: usize) -> (__m256i, __m128i) {
    (
        _mm256_loadu_si256(LIVE64.as_ptr().add(4 - n) as *const __m256i),
        _mm_loadu_si128(LIVE32.as_ptr().add(4 - n) as *const __m128i),
    )
}

/// Store the lanes of `j` that `keep` (4 bits) selects, packed, at `out + end`, and return
/// the new end. Writes 4 entries from `out + end` on.
///
/// # Safety
/// `out + end + 4` lies within one allocation the caller may write.
#[inline]
#[target_feature(enable = "avx2,avx,popcnt")]
unsafe fn append_kept4(out: *mut u32, end: usize, keep: i32, j: __m128i) -> usize {
    let shuffle = _mm_loadu_si128(PACK[keep as usize].as_ptr() as *const __m128i);
    _mm_storeu_si128(out.add(end) as *mut __m128i, _mm_shuffle_epi8(j, shuffle));
    end + (keep as u32).count_ones() as usize
}

/// `pick::rows` on AVX2: append to `idx` the members `members[lo..hi]` of every range
/// within the support plus `delta` of the particle at `xi` with h `hi_own`, except `me`;
/// in range order, then member order.
///
/// # Safety
/// The CPU has AVX2 and POPCNT, and every range lies within `members`, each column of `pos`
/// and `hs`.
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx2,avx,popcnt")]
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
    // A packed vector is stored whole (4 lanes), past the kept ones.
    idx.reserve(total + 4);
    let mut end = idx.len();
    let out = idx.as_mut_ptr();
    let xv: [__m256d; D] = std::array::from_fn(|c| _mm256_set1_pd(xi[c]));
    let hv = _mm256_set1_pd(hi_own);
    let half = _mm256_set1_pd(SUPPORT * 0.5);
    let dv = _mm256_set1_pd(delta);
    let mev = _mm_set1_epi32(me as i32);
    for &(lo, hi) in ranges {
        let mut s = lo;
        while s < hi {
            let (l64, l32) = live4((hi - s).min(4));
            let mut r2 = _mm256_setzero_pd();
            for c in 0..D {
                let p = _mm256_maskload_pd(pos[c].as_ptr().add(s), l64);
                let d = _mm256_sub_pd(xv[c], p);
                r2 = _mm256_add_pd(r2, _mm256_mul_pd(d, d));
            }
            let h = _mm256_maskload_pd(hs.as_ptr().add(s), l64);
            let sup = _mm256_add_pd(_mm256_mul_pd(half, _mm256_add_pd(hv, h)), dv);
            let near = _mm256_cmp_pd::<_CMP_LT_OQ>(r2, _mm256_mul_pd(sup, sup));
            let j = _mm_maskload_epi32(members.as_ptr().add(s) as *const i32, l32);
            let not_me = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(j, mev))) ^ 0xf;
            let keep = _mm256_movemask_pd(_mm256_and_pd(near, _mm256_castsi256_pd(l64))) & not_me;
            end = append_kept4(out, end, keep, j);
            s += 4;
        }
    }
    idx.set_len(end);
}

/// base[at] for the four offsets `at` (f64), by scalar loads: on Zen 3 a vector gather of
/// four costs more than four loads.
///
/// # Safety
/// Every offset lies within the allocation at `base`.
#[inline]
#[target_feature(enable = "avx2,avx")]
unsafe fn gather4(base: *const f64, at: __m128i) -> __m256d {
    let ld = |k: i32| *base.offset(k as isize);
    _mm256_set_pd(
        ld(_mm_extract_epi32::<3>(at)),
        ld(_mm_extract_epi32::<2>(at)),
        ld(_mm_extract_epi32::<1>(at)),
        ld(_mm_extract_epi32::<0>(at)),
    )
}

/// `pick::near` on AVX2: append to `idx` the candidates `cand` within the support, plus
/// `delta`, of the particle at `xi` with h `hi_own` (positions and h gathered from `x` and
/// `h`), in the candidates' order.
///
/// # Safety
/// The CPU has AVX2 and POPCNT; every candidate is below `x.len()` and `h.len()`, and
/// `D x.len()` fits an i32.
#[target_feature(enable = "avx2,avx,popcnt")]
pub(crate) unsafe fn near<const D: usize>(
    xi: &[f64; D],
    hi_own: f64,
    delta: f64,
    x: &[[f64; D]],
    h: &[f64],
    cand: &[u32],
    idx: &mut Vec<u32>,
) {
    idx.reserve(cand.len() + 4);
    let mut end = idx.len();
    let out = idx.as_mut_ptr();
    let base = x.as_ptr() as *const f64;
    let xv: [__m256d; D] = std::array::from_fn(|c| _mm256_set1_pd(xi[c]));
    let hv = _mm256_set1_pd(hi_own);
    let half = _mm256_set1_pd(SUPPORT * 0.5);
    let dv = _mm256_set1_pd(delta);
    let stride = _mm_set1_epi32(D as i32);
    let zero = _mm256_setzero_pd();
    let mut s = 0;
    // Lanes past the candidates load index 0 (in bounds: there is a candidate) and are
    // masked out of `keep`.
    while s < cand.len() {
        let (l64, l32) = live4((cand.len() - s).min(4));
        let lanes = _mm256_castsi256_pd(l64);
        let j = _mm_maskload_epi32(cand.as_ptr().add(s) as *const i32, l32);
        let at = _mm_mullo_epi32(j, stride);
        let mut r2 = zero;
        for c in 0..D {
            let p = gather4(base.add(c), at);
            let d = _mm256_sub_pd(xv[c], p);
            r2 = _mm256_add_pd(r2, _mm256_mul_pd(d, d));
        }
        let hj = gather4(h.as_ptr(), j);
        let sup = _mm256_add_pd(_mm256_mul_pd(half, _mm256_add_pd(hv, hj)), dv);
        let near = _mm256_cmp_pd::<_CMP_LT_OQ>(r2, _mm256_mul_pd(sup, sup));
        let keep = _mm256_movemask_pd(_mm256_and_pd(near, lanes));
        end = append_kept4(out, end, keep, j);
        s += 4;
    }
    idx.set_len(end);
}
