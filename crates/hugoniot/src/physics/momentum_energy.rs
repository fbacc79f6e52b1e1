//! Pass 2: acceleration and energy rate (PHYSICS.md section 2, seed 000 eq. 12-15).

use super::monaghan_viscosity::pi_ij;
use super::{Rates, SphParams};
use crate::math::{dot, norm2, sub};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use rayon::prelude::*;

/// Neighbours per chunk of the pair loop (see `momentum_energy`).
pub(crate) const CHUNK: usize = 64;

/// For every owned particle i:
///
///   d v_i/dt = -sum_j m_j ((p_i + p_j)/(rho_i rho_j) + Pi_ij) G_ij
///   d e_i/dt =  sum_j m_j (p_i/(rho_i rho_j) + Pi_ij/2) (v_i - v_j) . G_ij
///
/// This is the density-weighted (particle-volume) form of multi-material SPH (Monaghan
/// 1992 eq. 3.3 family; Colagrossi & Landrini 2003; Hu & Adams 2006): for one material it
/// is the same physics as PHYSICS.md's p_i/rho_i^2 + p_j/rho_j^2, but across an interface
/// of very different densities it weights a neighbour by its volume m_j/rho_j rather than
/// by m_j/rho_i, which cuts the interface defect of a Cu/Al impact from -45% to +8% and of
/// Al/WSA from -77% to +15% (tests/impedance_mismatch.rs). The pair is still
/// antisymmetric, and the energy equation is the compatible one, so
/// sum_i m_i (v_i . dv_i/dt + de_i/dt) = 0.
///
/// with G_ij = grad_i W(x_ij, h_ij), or, with the gradient correction, the pair-symmetric
/// G_ij = (L_i + L_j)/2 grad_i W_ij. G_ji = -G_ij bit for bit and every scalar factor is
/// symmetric, so the force i gets from j is exactly minus the force j gets from i:
/// momentum is conserved to round-off, and sum m (v . dv + de) = 0.
/// With strength the pressure becomes the full stress tensor (below).
pub fn momentum_energy<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    let n = rates.acc.len();
    let k = prm.kernel;
    let visc = prm.viscosity;
    let corr = &rates.correction;
    let art = &rates.art_stress;
    let split = rates.wall_ghost_start;
    let switched = !p.av_alpha.is_empty();
    let inv_alpha_max = if visc.alpha > 0.0 {
        1.0 / visc.alpha
    } else {
        0.0
    };
    let one = |i: usize| -> ([f64; D], f64, f64, [f64; D], [f64; D]) {
        let xi = p.x[i];
        let vi = p.v[i];
        let hi = p.h[i];
        let mut acc_total = [0.0; D];
        let mut acc_wall = [0.0; D];
        let mut acc_wall_av = [0.0; D];
        let mut de = 0.0;
        let mut max_mu = 0.0f64;
        let sig_i = stress_block::<D>(p.pressure[i], &p.stress_dev[i]);
        let mut fbuf = [0.0f64; CHUNK];
        for chunk in nl.of(i).chunks(CHUNK) {
            // First the kernel factor of every pair of the chunk: a short loop of independent
            // iterations (sqrt, two divisions), so their latencies overlap instead of
            // stalling the long pair body below.
            for (fk, &j) in fbuf.iter_mut().zip(chunk) {
                let j = j as usize;
                let r = norm2(&sub(&xi, &p.x[j])).sqrt();
                *fk = k.grad_over_r(r, 1.0 / (0.5 * (hi + p.h[j])));
            }
            for (&f, &j) in fbuf.iter().zip(chunk) {
                let j = j as usize;
                let mut acc = [0.0; D];
                let xij = sub(&xi, &p.x[j]);
                let r2 = norm2(&xij);
                let hij = 0.5 * (hi + p.h[j]);
                let w_of = |r: f64| k.w(r, hij);
                let mut g: [f64; D] = std::array::from_fn(|a| f * xij[a]);
                if prm.gradient_correction {
                    let (li, lj) = (&corr[i], &corr[j]);
                    let mut gc = [0.0; D];
                    for a in 0..D {
                        let mut s = 0.0;
                        for b in 0..D {
                            s += 0.5 * (li[a][b] + lj[a][b]) * g[b];
                        }
                        gc[a] = s;
                    }
                    g = gc;
                }
                let vij = sub(&vi, &p.v[j]);
                let vx = dot(&vij, &xij);
                // With the viscosity switch the pair uses the mean of the two alphas, and
                // beta scaled with it.
                let (alpha, beta) = if switched {
                    let a = 0.5 * (p.av_alpha[i] + p.av_alpha[j]);
                    (a, visc.beta * a * inv_alpha_max)
                } else {
                    (visc.alpha, visc.beta)
                };
                let (pi, mu) = pi_ij(
                    vx,
                    r2,
                    hij,
                    0.5 * (p.sound_speed[i] + p.sound_speed[j]),
                    0.5 * (p.rho[i] + p.rho[j]),
                    alpha,
                    beta,
                    visc.eta,
                );
                max_mu = max_mu.max(-mu);
                if let Some((_, n_exp)) = prm.artificial_stress {
                    let dp = hij / prm.h_factor;
                    let f = (w_of(r2.sqrt()) / k.w(dp, hij)).powf(n_exp);
                    let (ri, rj) = (&art[i], &art[j]);
                    for a in 0..D {
                        let mut t = 0.0;
                        for b in 0..D {
                            t += (ri[a][b] + rj[a][b]) * g[b];
                        }
                        acc[a] += p.mass[j] * f * t;
                    }
                }
                if prm.strength {
                    // Full stress sigma = -p I + S (tension positive):
                    //   a_i^a += m_j (sigma_i^ab + sigma_j^ab)/(rho_i rho_j) G^b - m_j Pi G^a
                    //   de_i  += -m_j sigma_i^ab v_ij^a G^b/(rho_i rho_j) + m_j Pi/2 v_ij . G
                    let w = p.mass[j] / (p.rho[i] * p.rho[j]);
                    let sj = stress_block::<D>(p.pressure[j], &p.stress_dev[j]);
                    let mut work = 0.0;
                    for a in 0..D {
                        let mut t = 0.0;
                        for b in 0..D {
                            t += (sig_i[a][b] + sj[a][b]) * g[b];
                            work += sig_i[a][b] * vij[a] * g[b];
                        }
                        acc[a] += w * t - p.mass[j] * pi * g[a];
                    }
                    de += -w * work + 0.5 * p.mass[j] * pi * dot(&vij, &g);
                } else {
                    let f =
                        p.mass[j] * ((p.pressure[i] + p.pressure[j]) / (p.rho[i] * p.rho[j]) + pi);
                    for a in 0..D {
                        acc[a] -= f * g[a];
                    }
                    de += p.mass[j]
                        * (p.pressure[i] / (p.rho[i] * p.rho[j]) + 0.5 * pi)
                        * dot(&vij, &g);
                }
                for a in 0..D {
                    acc_total[a] += acc[a];
                }
                if j >= split {
                    for a in 0..D {
                        acc_wall[a] += acc[a];
                        acc_wall_av[a] -= p.mass[j] * pi * g[a];
                    }
                }
            }
        }
        (acc_total, de, max_mu, acc_wall, acc_wall_av)
    };
    // Written in place (no per-step result buffer).
    let walls = split != usize::MAX;
    if walls {
        rates.acc_wall.resize(n, [0.0; D]);
        rates.acc_wall_av.resize(n, [0.0; D]);
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .zip(rates.acc_wall[..n].par_iter_mut())
            .zip(rates.acc_wall_av[..n].par_iter_mut())
            .enumerate()
            .for_each(|(i, ((((a, de), mu), aw), av))| {
                (*a, *de, *mu, *aw, *av) = one(i);
            });
    } else {
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .enumerate()
            .for_each(|(i, ((a, de), mu))| {
                let r = one(i);
                (*a, *de, *mu) = (r.0, r.1, r.2);
            });
    }
}

/// The in-plane D x D block of sigma = -p I + S, S stored as [xx, yy, zz, xy, yz, zx].
#[inline(always)]
pub fn stress_block<const D: usize>(pressure: f64, s: &[f64; 6]) -> [[f64; D]; D] {
    let full = [
        [s[0] - pressure, s[3], s[5]],
        [s[3], s[1] - pressure, s[4]],
        [s[5], s[4], s[2] - pressure],
    ];
    let mut m = [[0.0; D]; D];
    for a in 0..D {
        for b in 0..D {
            m[a][b] = full[a][b];
        }
    }
    m
}
