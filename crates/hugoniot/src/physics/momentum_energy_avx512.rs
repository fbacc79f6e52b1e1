//! Pass 2's pair loop for the cubic spline in 2D and 3D on AVX-512 intrinsics: eight pairs
//! at a time, the pair quantities and the partial sums in registers (the portable loop,
//! `momentum_energy::lane_arithmetic`, stores every pair quantity to lanes in memory and
//! reads it back). Without the viscosity switch and the artificial stress, which the
//! portable loop handles.
//!
//! The same expressions in the same order as the portable loop, `kernel::shape_of` and
//! `monaghan_viscosity::pi_ij_inv`, element by element; pair q of a list goes to partial
//! sum q mod 8 as there, and the wall sums run pair by pair in list order: the same bits
//! (test `vector_paths`).

use super::momentum_energy::{comp, Own, Src};
use crate::kernel::Kernel;
use crate::simd::avx512::{cubic_pieces, distance, live, pair_differences};
use std::arch::x86_64::*;

/// What one particle's list gives: the partial sums of the acceleration and of the energy
/// rate lane by lane, the largest -mu, and the sums over the wall's ghosts.
pub(super) struct Out<const D: usize> {
    pub sacc: [[f64; 8]; D],
    pub sde: [f64; 8],
    pub mu_max: f64,
    pub acc_wall: [f64; D],
    pub acc_wall_av: [f64; D],
}

/// The pairs of particle `o`'s list `idx`, with the wall's ghosts from index `split` on
/// (usize::MAX: none). D is 2 or 3, the kernel the cubic spline, alpha and beta constants.
///
/// # Safety
/// The CPU has AVX-512F, DQ and VL; every index is below `src.bound`, and 9 times that
/// bound fits an i32 (the gathers' offsets are at most 6 times an index).
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
pub(super) unsafe fn cubic_pairs<const D: usize, const GC: bool, const STR: bool>(
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    k: &Kernel,
    eta: f64,
    alpha: f64,
    beta: f64,
    split: usize,
) -> Out<D> {
    let zero = _mm512_setzero_pd();
    let sign = _mm512_set1_pd(-0.0);
    let one = _mm512_set1_pd(1.0);
    let half = _mm512_set1_pd(0.5);
    let m075 = _mm512_set1_pd(-0.75);
    let three = _mm512_set1_pd(3.0);
    let sigma = _mm512_set1_pd(k.sigma());
    let eta2 = _mm512_set1_pd(eta * eta);
    let neg_alpha = _mm512_set1_pd(-alpha);
    let beta_v = _mm512_set1_pd(beta);
    let ox: [__m512d; D] = std::array::from_fn(|a| _mm512_set1_pd(o.x[a]));
    let ov: [__m512d; D] = std::array::from_fn(|a| _mm512_set1_pd(o.v[a]));
    let oh = _mm512_set1_pd(o.h);
    let oc = _mm512_set1_pd(o.c);
    let orho = _mm512_set1_pd(o.rho);
    let op = _mm512_set1_pd(o.p);
    let xb = src.x.as_ptr() as *const f64;
    let vb = src.v.as_ptr() as *const f64;
    let sb = src.s.as_ptr() as *const f64;
    let lb = src.l.as_ptr() as *const f64;
    let by_d = _mm256_set1_epi32(D as i32);
    let by_6 = _mm256_set1_epi32(6);
    let wall_from = _mm256_set1_epi32(split.min(u32::MAX as usize) as u32 as i32);
    let mut sacc = [zero; D];
    let mut sde = zero;
    let mut top = zero;
    let mut acc_wall = [0.0; D];
    let mut acc_wall_av = [0.0; D];
    let len = idx.len();
    let mut b = 0;
    while b < len {
        let n = (len - b).min(8);
        let live = live(n);
        let j = _mm256_maskz_loadu_epi32(live, idx.as_ptr().add(b) as *const i32);
        let jd = _mm256_mullo_epi32(j, by_d);
        let (x, v) = pair_differences(&ox, &ov, xb, vb, live, jd);
        let hj = _mm512_mask_i32gather_pd::<8>(one, live, j, src.h.as_ptr());
        let cj = _mm512_mask_i32gather_pd::<8>(zero, live, j, src.c.as_ptr());
        let rj = _mm512_mask_i32gather_pd::<8>(one, live, j, src.rho.as_ptr());
        let pj = _mm512_mask_i32gather_pd::<8>(zero, live, j, src.p.as_ptr());
        let mj = _mm512_mask_i32gather_pd::<8>(zero, live, j, src.m.as_ptr());
        let h = _mm512_mul_pd(half, _mm512_add_pd(oh, hj));
        let c_bar = _mm512_mul_pd(half, _mm512_add_pd(oc, cj));
        let rho_bar = _mm512_mul_pd(half, _mm512_add_pd(orho, rj));
        // sigma_j as [xx, yy, zz, xy, yz, zx] (the diagonal less p_j), only the D x D block.
        let mut s = [zero; 6];
        if STR {
            let js = _mm256_mullo_epi32(j, by_6);
            for c in 0..6 {
                let used = c < D || c == 3 || (D == 3 && c >= 4);
                if used {
                    let sj = _mm512_mask_i32gather_pd::<8>(zero, live, js, sb.add(c));
                    s[c] = if c < D { _mm512_sub_pd(sj, pj) } else { sj };
                }
            }
        }
        // L_j / 2's upper triangle, in the same layout (`Rates::half_correction`).
        let mut l = [zero; 6];
        if GC {
            let jl = _mm256_mullo_epi32(j, by_6);
            for c in 0..6 {
                let used = c < D || c == 3 || (D == 3 && c >= 4);
                if used {
                    l[c] = _mm512_mask_i32gather_pd::<8>(zero, live, jl, lb.add(c));
                }
            }
        }
        let (r2, r, pos, r_s) = distance(&x);
        let den = _mm512_add_pd(r2, _mm512_mul_pd(_mm512_mul_pd(eta2, h), h));
        let rr = _mm512_mul_pd(orho, rj);
        let hr = _mm512_mul_pd(h, r_s);
        let db = _mm512_mul_pd(den, rho_bar);
        let cc = _mm512_mul_pd(hr, db);
        let inv = _mm512_div_pd(one, _mm512_mul_pd(cc, rr));
        let inv_c = _mm512_mul_pd(inv, rr);
        let inv_hr = _mm512_mul_pd(inv_c, db);
        let inv_db = _mm512_mul_pd(inv_c, hr);
        let inv_rr = _mm512_mul_pd(inv, cc);
        let ih = _mm512_mul_pd(inv_hr, r_s);
        let ir = _mm512_mul_pd(inv_hr, h);
        let inv_den = _mm512_mul_pd(inv_db, rho_bar);
        let inv_rho_bar = _mm512_mul_pd(inv_db, den);
        // The cubic spline's (dW/dr)/r (kernel::grad_over_r_lanes): sigma / h^(D+1) ds / r.
        let ih2 = _mm512_mul_pd(ih, ih);
        let pw = if D == 2 {
            _mm512_mul_pd(ih, ih2)
        } else {
            _mm512_mul_pd(ih2, ih2)
        };
        let norm = _mm512_mul_pd(sigma, pw);
        let (_, _, t2, u2) = cubic_pieces(r, ih);
        let ds = _mm512_add_pd(_mm512_mul_pd(m075, t2), _mm512_mul_pd(three, u2));
        let f = _mm512_maskz_mov_pd(pos, _mm512_mul_pd(_mm512_mul_pd(norm, ds), ir));
        let mut g: [__m512d; D] = std::array::from_fn(|a| _mm512_mul_pd(f, x[a]));
        if GC {
            let mut gc = [zero; D];
            for a in 0..D {
                let mut acc = zero;
                for c in 0..D {
                    let li = _mm512_set1_pd(o.l[a][c]);
                    // L_i/2 + L_j/2 (`Rates::half_correction`).
                    let lm = _mm512_add_pd(li, l[comp(a, c)]);
                    acc = _mm512_add_pd(acc, _mm512_mul_pd(lm, g[c]));
                }
                gc[a] = acc;
            }
            g = gc;
        }
        let mut vx = zero;
        for a in 0..D {
            vx = _mm512_add_pd(vx, _mm512_mul_pd(v[a], x[a]));
        }
        // monaghan_viscosity::pi_ij_inv.
        let mu = _mm512_mul_pd(_mm512_mul_pd(h, _mm512_min_pd(vx, zero)), inv_den);
        let pi = _mm512_mul_pd(
            _mm512_add_pd(
                _mm512_mul_pd(_mm512_mul_pd(neg_alpha, c_bar), mu),
                _mm512_mul_pd(_mm512_mul_pd(beta_v, mu), mu),
            ),
            inv_rho_bar,
        );
        let mut vg = zero;
        for a in 0..D {
            vg = _mm512_add_pd(vg, _mm512_mul_pd(v[a], g[a]));
        }
        let mpi = _mm512_mul_pd(mj, pi);
        let mut acc = [zero; D];
        let de;
        if STR {
            let w = _mm512_mul_pd(mj, inv_rr);
            let mut work = zero;
            for a in 0..D {
                let mut t = zero;
                for c in 0..D {
                    let sig = _mm512_set1_pd(o.sig[a][c]);
                    t = _mm512_add_pd(t, _mm512_mul_pd(_mm512_add_pd(sig, s[comp(a, c)]), g[c]));
                    work = _mm512_add_pd(work, _mm512_mul_pd(_mm512_mul_pd(sig, v[a]), g[c]));
                }
                acc[a] = _mm512_sub_pd(_mm512_mul_pd(w, t), _mm512_mul_pd(mpi, g[a]));
            }
            // -w: a sign flip, as Rust's negation.
            let neg_w = _mm512_xor_pd(w, sign);
            de = _mm512_add_pd(
                _mm512_mul_pd(neg_w, work),
                _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(half, mj), pi), vg),
            );
        } else {
            let fp = _mm512_mul_pd(
                mj,
                _mm512_add_pd(_mm512_mul_pd(_mm512_add_pd(op, pj), inv_rr), pi),
            );
            for a in 0..D {
                acc[a] = _mm512_sub_pd(zero, _mm512_mul_pd(fp, g[a]));
            }
            de = _mm512_mul_pd(
                _mm512_mul_pd(
                    mj,
                    _mm512_add_pd(_mm512_mul_pd(op, inv_rr), _mm512_mul_pd(half, pi)),
                ),
                vg,
            );
        }
        // Lanes past the list add nothing (zeros, as the portable loop pads).
        for a in 0..D {
            acc[a] = _mm512_maskz_mov_pd(live, acc[a]);
            sacc[a] = _mm512_add_pd(sacc[a], acc[a]);
        }
        sde = _mm512_add_pd(sde, _mm512_maskz_mov_pd(live, de));
        // The largest -mu of the live lanes with a kernel factor f != 0 (a comparison, which
        // skips NaN, as there): a list may hold pairs beyond the support, where f is 0 but
        // mu is not (momentum_energy's test, term by term).
        let within = _mm512_mask_cmp_pd_mask::<_CMP_NEQ_UQ>(live, f, zero);
        let nm = _mm512_xor_pd(mu, sign);
        let bigger = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(within, nm, top);
        top = _mm512_mask_blend_pd(bigger, top, nm);
        if split != usize::MAX {
            let wall = _mm256_mask_cmpge_epu32_mask(live, j, wall_from);
            if wall != 0 {
                let mut a_l = [[0.0; 8]; D];
                let mut av_l = [[0.0; 8]; D];
                for a in 0..D {
                    _mm512_storeu_pd(a_l[a].as_mut_ptr(), acc[a]);
                    _mm512_storeu_pd(av_l[a].as_mut_ptr(), _mm512_mul_pd(mpi, g[a]));
                }
                for lane in 0..8 {
                    if wall & (1 << lane) != 0 {
                        for a in 0..D {
                            acc_wall[a] += a_l[a][lane];
                            acc_wall_av[a] -= av_l[a][lane];
                        }
                    }
                }
            }
        }
        b += 8;
    }
    let mut out = Out {
        sacc: [[0.0; 8]; D],
        sde: [0.0; 8],
        mu_max: 0.0,
        acc_wall,
        acc_wall_av,
    };
    for a in 0..D {
        _mm512_storeu_pd(out.sacc[a].as_mut_ptr(), sacc[a]);
    }
    _mm512_storeu_pd(out.sde.as_mut_ptr(), sde);
    let mut t = [0.0; 8];
    _mm512_storeu_pd(t.as_mut_ptr(), top);
    out.mu_max = t.iter().fold(0.0, |m, &x| if x > m { x } else { m });
    out
}
