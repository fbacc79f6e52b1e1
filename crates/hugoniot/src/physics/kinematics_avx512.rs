//! Pass 1's pair loop for the cubic spline in 2D and 3D, written with AVX-512 intrinsics:
//! eight pairs at a time, every pair quantity and every partial sum in a register. The
//! portable loop (`kinematics::kernel_lanes`) stores each pair quantity to lanes in memory
//! and reads it back in the next loop, and a pair cost it about 50 loads and stores.
//!
//! The same expressions in the same order as the portable loop and the kernel's
//! `shape_of`, element by element, and pair q of a list goes to partial sum q mod 8 as
//! there: the same bits (test `vector_paths`).

use super::kinematics::{Own, Src};
use crate::kernel::Kernel;
use crate::simd::avx512::{cubic_pieces, distance, live, pair_differences};
use std::arch::x86_64::*;

/// Add the pairs of `idx` to the partial sums (zero on entry; lane by lane, as
/// `kinematics::Lanes` holds them): A (D x D), the upper triangle of M, sum m W and the XSPH
/// sum. D is 2 or 3, the kernel the cubic spline.
///
/// # Safety
/// The CPU has AVX-512F (and AVX-512DQ, VL); every index of `idx` is below `src.bound`,
/// and D times that bound fits an i32.
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
pub(super) unsafe fn cubic_pairs<const D: usize, const GC: bool, const WS: bool>(
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    k: &Kernel,
    out_sa: &mut [[[f64; 8]; D]; D],
    out_sm: &mut [[[f64; 8]; D]; D],
    out_ss: &mut [f64; 8],
    out_sx: &mut [[f64; 8]; D],
) {
    let zero = _mm512_setzero_pd();
    let one = _mm512_set1_pd(1.0);
    let half = _mm512_set1_pd(0.5);
    let quarter = _mm512_set1_pd(0.25);
    let m075 = _mm512_set1_pd(-0.75);
    let three = _mm512_set1_pd(3.0);
    let sigma = _mm512_set1_pd(k.sigma());
    let ox: [__m512d; D] = std::array::from_fn(|a| _mm512_set1_pd(o.x[a]));
    let ov: [__m512d; D] = std::array::from_fn(|a| _mm512_set1_pd(o.v[a]));
    let oh = _mm512_set1_pd(o.h);
    let orho = _mm512_set1_pd(o.rho);
    let stride = _mm256_set1_epi32(D as i32);
    let xb = src.x.as_ptr() as *const f64;
    let vb = src.v.as_ptr() as *const f64;
    let mut sa = [[zero; D]; D];
    let mut sm = [[zero; D]; D];
    let mut ss = zero;
    let mut sx = [zero; D];
    let len = idx.len();
    let mut b = 0;
    while b < len {
        let n = (len - b).min(8);
        let live = live(n);
        let j = _mm256_maskz_loadu_epi32(live, idx.as_ptr().add(b) as *const i32);
        let jd = _mm256_mullo_epi32(j, stride);
        let (mut x, mut v) = pair_differences(&ox, &ov, xb, vb, live, jd);
        let hj = _mm512_mask_i32gather_pd::<8>(one, live, j, src.h.as_ptr());
        let mj = _mm512_mask_i32gather_pd::<8>(zero, live, j, src.m.as_ptr());
        let rj = _mm512_mask_i32gather_pd::<8>(one, live, j, src.rho.as_ptr());
        let h = _mm512_mul_pd(half, _mm512_add_pd(oh, hj));
        let (_, r, pos, r_s) = distance(&x);
        let rho_bar = if WS {
            _mm512_mul_pd(half, _mm512_add_pd(orho, rj))
        } else {
            one
        };
        let hr = _mm512_mul_pd(h, r_s);
        let rr = _mm512_mul_pd(rj, rho_bar);
        let inv = _mm512_div_pd(one, _mm512_mul_pd(hr, rr));
        let inv_hr = _mm512_mul_pd(inv, rr);
        let inv_rr = _mm512_mul_pd(inv, hr);
        let ih = _mm512_mul_pd(inv_hr, r_s);
        let ir = _mm512_mul_pd(inv_hr, h);
        let inv_rho = _mm512_mul_pd(inv_rr, rho_bar);
        let inv_rho_bar = _mm512_mul_pd(inv_rr, rj);
        // The cubic spline (kernel::shape_of) and its normalisation sigma / h^D.
        let ih2 = _mm512_mul_pd(ih, ih);
        let pw = if D == 2 { ih2 } else { _mm512_mul_pd(ih, ih2) };
        let norm = _mm512_mul_pd(sigma, pw);
        let (t, u, t2, u2) = cubic_pieces(r, ih);
        let s = _mm512_sub_pd(
            _mm512_mul_pd(_mm512_mul_pd(quarter, t2), t),
            _mm512_mul_pd(u2, u),
        );
        let ds = _mm512_add_pd(_mm512_mul_pd(m075, t2), _mm512_mul_pd(three, u2));
        let w = _mm512_mul_pd(norm, s);
        let f = _mm512_maskz_mov_pd(
            pos,
            _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(norm, ih), ds), ir),
        );
        // Lanes past the list add nothing (zeros, as the portable loop pads).
        let vf = _mm512_maskz_mov_pd(live, _mm512_mul_pd(_mm512_mul_pd(mj, inv_rho), f));
        for a in 0..D {
            x[a] = _mm512_maskz_mov_pd(live, x[a]);
            v[a] = _mm512_maskz_mov_pd(live, v[a]);
        }
        if WS {
            let mw = _mm512_maskz_mov_pd(live, _mm512_mul_pd(mj, w));
            let fw = _mm512_maskz_mov_pd(live, _mm512_mul_pd(_mm512_mul_pd(mj, inv_rho_bar), w));
            ss = _mm512_add_pd(ss, mw);
            for a in 0..D {
                sx[a] = _mm512_sub_pd(sx[a], _mm512_mul_pd(fw, v[a]));
            }
        }
        for a in 0..D {
            let va = _mm512_mul_pd(vf, v[a]);
            for c in 0..D {
                sa[a][c] = _mm512_add_pd(sa[a][c], _mm512_mul_pd(va, x[c]));
            }
        }
        if GC {
            for a in 0..D {
                let xa = _mm512_mul_pd(vf, x[a]);
                for c in a..D {
                    sm[a][c] = _mm512_sub_pd(sm[a][c], _mm512_mul_pd(xa, x[c]));
                }
            }
        }
        b += 8;
    }
    for a in 0..D {
        for c in 0..D {
            _mm512_storeu_pd(out_sa[a][c].as_mut_ptr(), sa[a][c]);
            _mm512_storeu_pd(out_sm[a][c].as_mut_ptr(), sm[a][c]);
        }
        _mm512_storeu_pd(out_sx[a].as_mut_ptr(), sx[a]);
    }
    _mm512_storeu_pd(out_ss.as_mut_ptr(), ss);
}
