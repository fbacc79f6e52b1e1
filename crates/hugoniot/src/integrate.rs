//! Time step selection and the kick-drift-kick integrator (docs/theory.md section 10).
//!
//! One rate evaluation per step (second order, time-reversible for fixed dt):
//!
//! ```text
//!     v_half   = v_n   + dt/2 a_n,      rho_half = rho_n + dt/2 drho_n,   e_half = e_n + dt/2 de_n
//!     x_{n+1}  = x_n   + dt (v_half + XSPH correction)
//!     predict  v*, rho*, e* = half-step values + dt/2 (old rates); evaluate rates there
//!     v_{n+1}  = v_half + dt/2 a_{n+1}, and the same for rho and e.
//! ```
//!
//! The time step (seed 002 eq. 8, Monaghan 1992):
//!
//! ```text
//!     dt = cfl * min_i min( h_i / (c_i + |v_i| + 1.2 beta max_j |mu_ij|), sqrt(h_i / |a_i|) )
//! ```
//! The viscous term adds only the beta (quadratic) part of Monaghan's signal speed; the
//! linear part is of the order of c_i and is covered by the CFL term.

use crate::math::norm2;
use crate::particles::Particles;
use crate::physics::Rates;
use rayon::prelude::*;

/// Half-kick and drift: returns nothing, updates `p` in place to the predicted state and
/// fills `half` with the half-step values (v, rho, e) the corrector starts from.
pub fn kick_drift<const D: usize>(
    p: &mut Particles<D>,
    r: &Rates<D>,
    dt: f64,
    summation_density: bool,
    half: &mut HalfStep<D>,
) {
    let n = r.acc.len();
    half.v.resize(n, [0.0; D]);
    half.rho.resize(n, 0.0);
    half.e.resize(n, 0.0);
    let hdt = 0.5 * dt;
    p.x[..n]
        .par_iter_mut()
        .zip(p.v[..n].par_iter_mut())
        .zip(p.rho[..n].par_iter_mut())
        .zip(p.e[..n].par_iter_mut())
        .zip(half.v.par_iter_mut())
        .zip(half.rho.par_iter_mut())
        .zip(half.e.par_iter_mut())
        .enumerate()
        .with_min_len(crate::parallel::light(n))
        .for_each(|(i, ((((((x, v), rho), e), hv), hrho), he))| {
            let xsph = r.xsph_dv.get(i).copied().unwrap_or([0.0; D]);
            for k in 0..D {
                hv[k] = v[k] + hdt * r.acc[i][k];
                x[k] += dt * (hv[k] + xsph[k]);
                v[k] = hv[k] + hdt * r.acc[i][k];
            }
            *hrho = *rho + hdt * r.drho[i];
            if !summation_density {
                *rho = *hrho + hdt * r.drho[i];
            }
            *he = *e + hdt * r.de[i];
            *e = *he + hdt * r.de[i];
        });
}

/// The half-step values saved between the predictor and the corrector.
#[derive(Debug, Clone, Default)]
pub struct HalfStep<const D: usize> {
    pub v: Vec<[f64; D]>,
    pub rho: Vec<f64>,
    pub e: Vec<f64>,
}

/// Second half-kick with the new rates.
pub fn kick<const D: usize>(
    p: &mut Particles<D>,
    r: &Rates<D>,
    dt: f64,
    summation_density: bool,
    half: &HalfStep<D>,
) {
    let n = r.acc.len();
    let hdt = 0.5 * dt;
    p.v[..n]
        .par_iter_mut()
        .zip(p.rho[..n].par_iter_mut())
        .zip(p.e[..n].par_iter_mut())
        .enumerate()
        .with_min_len(crate::parallel::light(n))
        .for_each(|(i, ((v, rho), e))| {
            for k in 0..D {
                v[k] = half.v[i][k] + hdt * r.acc[i][k];
            }
            if !summation_density {
                *rho = half.rho[i] + hdt * r.drho[i];
            }
            *e = half.e[i] + hdt * r.de[i];
        });
}

/// The stable time step (see the module doc) and the particle that sets it.
pub fn stable_dt<const D: usize>(
    p: &Particles<D>,
    r: &Rates<D>,
    cfl: f64,
    beta: f64,
) -> (f64, usize) {
    let n = r.acc.len();
    (0..n)
        .into_par_iter()
        .with_min_len(crate::parallel::light(n))
        .map(|i| {
            let h = p.h[i];
            let signal = p.sound_speed[i] + norm2(&p.v[i]).sqrt() + 1.2 * beta * r.max_mu[i];
            let mut dt = if signal > 0.0 {
                h / signal
            } else {
                f64::INFINITY
            };
            let a = norm2(&r.acc[i]).sqrt();
            if a > 0.0 {
                dt = dt.min((h / a).sqrt());
            }
            (cfl * dt, i)
        })
        .reduce(
            || (f64::INFINITY, usize::MAX),
            |a, b| {
                if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) {
                    b
                } else {
                    a
                }
            },
        )
}
