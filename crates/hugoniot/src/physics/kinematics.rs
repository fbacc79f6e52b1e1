//! Pass 1: correction matrix, density rate, velocity gradient, XSPH.

use super::{Rates, SphParams};
use crate::math::{identity, invert, mat_vec, norm2, sub, Matrix};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use rayon::prelude::*;

/// One particle's pass-1 results.
struct Kin<const D: usize> {
    correction: Matrix<D>,
    drho: f64,
    rho_sum: f64,
    grad_v: Matrix<D>,
    xsph_dv: [f64; D],
}

/// Compute, for every owned particle i (PHYSICS.md section 2):
///
/// - M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij and the corrected gradient
///   L_i grad_i W_ij with L_i = M_i^-T (Randles & Libersky 1996; Bonet & Lok 1999), so that
///   a linear velocity field has an exact gradient; L_i = I where M_i is singular
///   (a particle with too few neighbours) or when the correction is off;
/// - d rho_i/dt = rho_i sum_j V_j (v_i - v_j) . L_i grad_i W_ij = -rho_i tr(grad v)_i, the
///   volume-weighted continuity of multi-material SPH (Colagrossi & Landrini 2003). The
///   textbook sum_j m_j (v_i - v_j) . grad W assumes rho_j ~ rho_i and, at an interface of
///   very different densities, gets the neighbours' weight wrong by their density ratio;
/// - (grad v)_i^ab = -sum_j V_j (v_i - v_j)^a (L_i grad_i W_ij)^b;
/// - summation density when asked: sum_j m_j W(r_ij, h_ij) + m_i W(0, h_i) (the simulation
///   rescales it by its value in the initial state, see `Simulation::evaluate`);
/// - XSPH: dx_i/dt = v_i + xsph sum_j (m_j / rhobar_ij) (v_j - v_i) W_ij (Monaghan 1989).
///
/// V_j = m_j / rho_j, h_ij = (h_i + h_j)/2, x_ij = x_i - x_j.
pub fn kinematics<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    let n = rates.drho.len();
    let k = prm.kernel;
    let one = |i: usize| -> Kin<D> {
        let xi = p.x[i];
        let vi = p.v[i];
        let hi = p.h[i];
        let neigh = nl.of(i);
        let mut l = identity::<D>();
        if prm.gradient_correction {
            let mut m = [[0.0; D]; D];
            for &j in neigh {
                let j = j as usize;
                let xij = sub(&xi, &p.x[j]);
                let r = norm2(&xij).sqrt();
                let g = k.gradient(&xij, r, 0.5 * (hi + p.h[j]));
                let vol = p.mass[j] / p.rho[j];
                for a in 0..D {
                    for b in 0..D {
                        m[a][b] -= vol * xij[a] * g[b];
                    }
                }
            }
            if let Some(inv) = invert(&m) {
                for a in 0..D {
                    for b in 0..D {
                        l[a][b] = inv[b][a];
                    }
                }
            }
        }
        let mut drho = 0.0;
        let mut grad_v = [[0.0; D]; D];
        let mut rho_sum = if prm.summation_density {
            p.mass[i] * k.w(0.0, hi)
        } else {
            0.0
        };
        let mut xsph_dv = [0.0; D];
        for &j in neigh {
            let j = j as usize;
            let xij = sub(&xi, &p.x[j]);
            let r = norm2(&xij).sqrt();
            let hij = 0.5 * (hi + p.h[j]);
            let (w, dw) = k.w_and_dw(r, hij);
            let mut g = [0.0; D];
            if r > 0.0 {
                for a in 0..D {
                    g[a] = dw / r * xij[a];
                }
            }
            let g = if prm.gradient_correction {
                mat_vec(&l, &g)
            } else {
                g
            };
            let vij = sub(&vi, &p.v[j]);
            let vol = p.mass[j] / p.rho[j];
            let mut vg = 0.0;
            for a in 0..D {
                vg += vij[a] * g[a];
                for b in 0..D {
                    grad_v[a][b] -= vol * vij[a] * g[b];
                }
            }
            drho += vol * vg;
            if prm.summation_density {
                rho_sum += p.mass[j] * w;
            }
            if prm.xsph != 0.0 {
                let f = prm.xsph * p.mass[j] / (0.5 * (p.rho[i] + p.rho[j])) * w;
                for a in 0..D {
                    xsph_dv[a] -= f * vij[a];
                }
            }
        }
        Kin {
            correction: l,
            drho: p.rho[i] * drho,
            rho_sum,
            grad_v,
            xsph_dv,
        }
    };
    // Written in place (no per-step result buffer).
    rates.correction[..n]
        .par_iter_mut()
        .zip(rates.drho[..n].par_iter_mut())
        .zip(rates.rho_sum[..n].par_iter_mut())
        .zip(rates.grad_v[..n].par_iter_mut())
        .zip(rates.xsph_dv[..n].par_iter_mut())
        .enumerate()
        .for_each(|(i, ((((c, d), rs), g), x))| {
            let r = one(i);
            *c = r.correction;
            *d = r.drho;
            *rs = r.rho_sum;
            *g = r.grad_v;
            *x = r.xsph_dv;
        });
}
