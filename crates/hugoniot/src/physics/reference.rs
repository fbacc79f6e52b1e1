//! A slow, obvious reference of both pair passes, for tests only.
//!
//! Written straight from the equations (docs/theory.md section 2; the doc comments of
//! `kinematics::kinematics` and `momentum_energy::momentum_energy`): one particle at a time,
//! one neighbour at a time, in scalar f64, with the kernels written piecewise as their
//! papers give them (Monaghan & Lattanzio 1985; Wendland 1995 with the normalisations of
//! Dehnen & Aly 2012), the correction applied pair by pair (Randles & Libersky 1996; Bonet
//! & Lok 1999), the Monaghan (1992) viscosity, the artificial stress of Monaghan (2000) and
//! Gray, Monaghan & Swift (2001) and the density diffusion of Molteni & Colagrossi (2009).
//! Nothing here is tuned: no lanes, no shared reciprocals, no packed records. The fast
//! paths (f64, the fused passes, single precision, every instruction set) must agree with
//! it to their round-off (`tests/it/reference_passes.rs`).
//!
//! `arm_capture` / `take_capture` let a test get what the next pass 2 of this thread is
//! given (the particles with their ghosts, the lists, the parameters and pass 1's rates):
//! the state a real evaluation builds, walls and symmetry planes included, without copying
//! the simulation's ghost bookkeeping into the test.

use super::{Rates, SphParams};
use crate::kernel::Kernel;
use crate::math::{identity, invert, Matrix};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use crate::scenario::KernelKind;
use std::any::Any;
use std::cell::{Cell, RefCell};
use std::f64::consts::PI;

/// W(r, h) and dW/dr(r, h) of `k`'s kind in D dimensions, piecewise as written in the
/// papers (q = r/h, support 2h).
pub fn kernel<const D: usize>(k: &Kernel, r: f64, h: f64) -> (f64, f64) {
    let q = r / h;
    let hd = h.powi(D as i32);
    // (sigma_d, f(q), df/dq)
    let (sigma, f, df) = match k.kind {
        KernelKind::CubicSpline => {
            let sigma = [2.0 / 3.0, 10.0 / (7.0 * PI), 1.0 / PI][D - 1];
            if q < 1.0 {
                (
                    sigma,
                    1.0 - 1.5 * q * q + 0.75 * q * q * q,
                    -3.0 * q + 2.25 * q * q,
                )
            } else if q < 2.0 {
                let t = 2.0 - q;
                (sigma, 0.25 * t * t * t, -0.75 * t * t)
            } else {
                (sigma, 0.0, 0.0)
            }
        }
        KernelKind::WendlandC2 | KernelKind::WendlandC4 => {
            // In Dehnen & Aly's s = r / H, H = 2h: C2 is (1 - s)^3 (1 + 3 s) in 1D and
            // (1 - s)^4 (1 + 4 s) in 2D and 3D; C4 (1 - s)^5 (1 + 5 s + 8 s^2) and
            // (1 - s)^6 (1 + 6 s + 35/3 s^2). Their normalisations over H^d, as over h^d.
            let s = 0.5 * q;
            let c2 = k.kind == KernelKind::WendlandC2;
            let sigma = if c2 {
                [5.0 / 4.0 / 2.0, 7.0 / PI / 4.0, 21.0 / (2.0 * PI) / 8.0][D - 1]
            } else {
                [3.0 / 2.0 / 2.0, 9.0 / PI / 4.0, 495.0 / (32.0 * PI) / 8.0][D - 1]
            };
            if s >= 1.0 {
                (sigma, 0.0, 0.0)
            } else {
                let t = 1.0 - s;
                // (power of (1 - s), polynomial p(s), p'(s))
                let (n, p, dp) = match (c2, D) {
                    (true, 1) => (3, 1.0 + 3.0 * s, 3.0),
                    (true, _) => (4, 1.0 + 4.0 * s, 4.0),
                    (false, 1) => (5, 1.0 + 5.0 * s + 8.0 * s * s, 5.0 + 16.0 * s),
                    (false, _) => (6, 1.0 + 6.0 * s + 35.0 / 3.0 * s * s, 6.0 + 70.0 / 3.0 * s),
                };
                let f = t.powi(n) * p;
                let df_ds = -(n as f64) * t.powi(n - 1) * p + t.powi(n) * dp;
                (sigma, f, 0.5 * df_ds)
            }
        }
    };
    (sigma / hd * f, sigma / (hd * h) * df)
}

/// Pass 1's results of the owned particles (see `kinematics::kinematics`).
#[derive(Debug, Clone)]
pub struct Pass1<const D: usize> {
    /// L_i (identity where M_i is singular or the correction is off).
    pub correction: Vec<Matrix<D>>,
    pub drho: Vec<f64>,
    /// The summation density (0 when off).
    pub rho_sum: Vec<f64>,
    pub grad_v: Vec<Matrix<D>>,
    pub xsph_dv: Vec<[f64; D]>,
}

/// Pass 2's results of the owned particles (see `momentum_energy::momentum_energy`).
#[derive(Debug, Clone)]
pub struct Pass2<const D: usize> {
    pub acc: Vec<[f64; D]>,
    pub de: Vec<f64>,
    pub max_mu: Vec<f64>,
    /// The mirror-wall ghosts' share of `acc`, and its viscous part (zero without walls).
    pub acc_wall: Vec<[f64; D]>,
    pub acc_wall_av: Vec<[f64; D]>,
}

/// x_i - x_j.
fn diff<const D: usize>(a: &[f64; D], b: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|k| a[k] - b[k])
}

fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    (0..D).map(|k| a[k] * b[k]).sum()
}

/// grad_i W(x_ij, h_ij) = dW/dr x_ij / r (0 at r = 0).
fn grad_w<const D: usize>(k: &Kernel, x_ij: &[f64; D], h: f64) -> [f64; D] {
    let r = dot(x_ij, x_ij).sqrt();
    if r == 0.0 {
        return [0.0; D];
    }
    let dw = kernel::<D>(k, r, h).1;
    std::array::from_fn(|a| dw * x_ij[a] / r)
}

/// M v (a matrix times a vector).
fn mat_vec<const D: usize>(m: &Matrix<D>, v: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|a| dot(&m[a], v))
}

/// Pass 1 of the first `n` particles: for each owned i, over its neighbours j in `nl`,
///
/// - M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij, L_i = M_i^-T (I if singular or off);
/// - (grad v)_i = -sum_j V_j v_ij (x) L_i grad_i W_ij, d rho_i/dt = -rho_i tr(grad v)_i;
/// - rho_sum_i = m_i W(0, h_i) + sum_j m_j W_ij (with summation density);
/// - XSPH: xsph sum_j m_j / rhobar_ij W_ij (v_j - v_i);
/// - density diffusion: d rho_i/dt += 2 delta h_i c_i sum_j V_j (rho_i - rho_j)
///   (dW/dr)_ij / r_ij over the neighbours of i's material.
///
/// V_j = m_j / rho_j, h_ij = (h_i + h_j)/2.
pub fn pass1<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    n: usize,
) -> Pass1<D> {
    let k = &prm.kernel;
    let mut out = Pass1 {
        correction: vec![identity::<D>(); n],
        drho: vec![0.0; n],
        rho_sum: vec![0.0; n],
        grad_v: vec![[[0.0; D]; D]; n],
        xsph_dv: vec![[0.0; D]; n],
    };
    for i in 0..n {
        let list = nl.of(i);
        let h_ij = |j: usize| 0.5 * (p.h[i] + p.h[j]);
        let vol = |j: usize| p.mass[j] / p.rho[j];
        let mut l = identity::<D>();
        if prm.gradient_correction {
            let mut m = [[0.0; D]; D];
            for &j in list {
                let j = j as usize;
                let x_ji = diff(&p.x[j], &p.x[i]);
                let g = grad_w(k, &diff(&p.x[i], &p.x[j]), h_ij(j));
                for a in 0..D {
                    for b in 0..D {
                        m[a][b] += vol(j) * x_ji[a] * g[b];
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
        let mut grad_v = [[0.0; D]; D];
        let mut rho_sum = p.mass[i] * kernel::<D>(k, 0.0, p.h[i]).0;
        let mut xsph = [0.0; D];
        let mut lap = 0.0;
        for &j in list {
            let j = j as usize;
            let x_ij = diff(&p.x[i], &p.x[j]);
            let v_ij = diff(&p.v[i], &p.v[j]);
            let r = dot(&x_ij, &x_ij).sqrt();
            let (w, dw) = kernel::<D>(k, r, h_ij(j));
            let g = mat_vec(&l, &grad_w(k, &x_ij, h_ij(j)));
            for a in 0..D {
                for b in 0..D {
                    grad_v[a][b] -= vol(j) * v_ij[a] * g[b];
                }
            }
            rho_sum += p.mass[j] * w;
            let rho_bar = 0.5 * (p.rho[i] + p.rho[j]);
            for a in 0..D {
                xsph[a] += p.mass[j] / rho_bar * w * (p.v[j][a] - p.v[i][a]);
            }
            if prm.density_diffusion > 0.0 && p.material[j] == p.material[i] && r > 0.0 {
                lap += vol(j) * (p.rho[i] - p.rho[j]) * dw / r;
            }
        }
        let div: f64 = (0..D).map(|a| grad_v[a][a]).sum();
        out.drho[i] =
            -p.rho[i] * div + 2.0 * prm.density_diffusion * p.h[i] * p.sound_speed[i] * lap;
        out.grad_v[i] = grad_v;
        out.correction[i] = l;
        if prm.summation_density {
            out.rho_sum[i] = rho_sum;
        }
        out.xsph_dv[i] = xsph.map(|x| prm.xsph * x);
    }
    out
}

/// The pass-2 term of the pair (i, j): j's share of m_i-less d v_i/dt, of d e_i/dt, mu_ij
/// and the viscous part -m_j Pi_ij G_ij. `l` holds every particle's L (see `pass2`), `art`
/// every particle's artificial stress R (empty when off).
pub fn pair_term<const D: usize>(
    p: &Particles<D>,
    prm: &SphParams,
    l: &[Matrix<D>],
    art: &[Matrix<D>],
    i: usize,
    j: usize,
) -> ([f64; D], f64, f64, [f64; D]) {
    let k = &prm.kernel;
    let visc = &prm.viscosity;
    let x_ij = diff(&p.x[i], &p.x[j]);
    let v_ij = diff(&p.v[i], &p.v[j]);
    let r2 = dot(&x_ij, &x_ij);
    let r = r2.sqrt();
    let h = 0.5 * (p.h[i] + p.h[j]);
    let g0 = grad_w(k, &x_ij, h);
    // G_ij = (L_i + L_j)/2 grad_i W_ij with the correction.
    let g = if prm.gradient_correction {
        let mut lm = [[0.0; D]; D];
        for a in 0..D {
            for b in 0..D {
                lm[a][b] = 0.5 * (l[i][a][b] + l[j][a][b]);
            }
        }
        mat_vec(&lm, &g0)
    } else {
        g0
    };
    // Monaghan (1992): Pi_ij = (-alpha cbar mu + beta mu^2) / rhobar on approach, with
    // mu = h_ij v_ij . x_ij / (r^2 + eta^2 h_ij^2); with the switch, alpha_ij the mean of
    // the two and beta scaled by alpha_ij / alpha.
    let (alpha, beta) = if p.av_alpha.is_empty() {
        (visc.alpha, visc.beta)
    } else {
        let a = 0.5 * (p.av_alpha[i] + p.av_alpha[j]);
        (a, visc.beta * a / visc.alpha)
    };
    let vx = dot(&v_ij, &x_ij);
    let mu = if vx < 0.0 {
        h * vx / (r2 + visc.eta * visc.eta * h * h)
    } else {
        0.0
    };
    let c_bar = 0.5 * (p.sound_speed[i] + p.sound_speed[j]);
    let rho_bar = 0.5 * (p.rho[i] + p.rho[j]);
    let pi = (-alpha * c_bar * mu + beta * mu * mu) / rho_bar;
    let m = p.mass[j];
    let rr = p.rho[i] * p.rho[j];
    let mut acc = [0.0; D];
    let de;
    let vg = dot(&v_ij, &g);
    if prm.strength {
        let si = super::momentum_energy::stress_block::<D>(p.pressure[i], &p.stress_dev[i]);
        let sj = super::momentum_energy::stress_block::<D>(p.pressure[j], &p.stress_dev[j]);
        let mut work = 0.0;
        for a in 0..D {
            for b in 0..D {
                acc[a] += m * (si[a][b] + sj[a][b]) / rr * g[b];
                work += si[a][b] * v_ij[a] * g[b];
            }
            acc[a] -= m * pi * g[a];
        }
        de = -m * work / rr + 0.5 * m * pi * vg;
    } else {
        let (pi_i, pj) = (p.pressure[i], p.pressure[j]);
        for a in 0..D {
            acc[a] = -m * ((pi_i + pj) / rr + pi) * g[a];
        }
        de = m * (pi_i / rr + 0.5 * pi) * vg;
    }
    if let Some((_, n_exp)) = prm.artificial_stress {
        // m_j f^n (R_i + R_j) G_ij, f = W(r) / W(dp), dp = h_ij / h_factor.
        let f = kernel::<D>(k, r, h).0 / kernel::<D>(k, h / prm.h_factor, h).0;
        let t = mat_vec(
            &std::array::from_fn(|a| std::array::from_fn(|b| art[i][a][b] + art[j][a][b])),
            &g,
        );
        for a in 0..D {
            acc[a] += m * f.powf(n_exp) * t[a];
        }
    }
    let viscous = std::array::from_fn(|a| -m * pi * g[a]);
    // mu counts for the time step only within the support.
    let within = r > 0.0 && r < crate::kernel::SUPPORT * h;
    (acc, de, if within { mu } else { 0.0 }, viscous)
}

/// Pass 2 of the first `n` particles (see `momentum_energy::momentum_energy`), with pass 1's
/// correction and the artificial stress taken from `rates` (`half_correction` holds L/2 of
/// every particle, ghosts included; `art_stress` R; `wall_ghost_start` the first wall ghost).
pub fn pass2<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &Rates<D>,
    n: usize,
) -> Pass2<D> {
    let l: Vec<Matrix<D>> = if prm.gradient_correction {
        rates
            .half_correction
            .iter()
            .map(|s| crate::math::sym_matrix::<D>(s).map(|row| row.map(|x| 2.0 * x)))
            .collect()
    } else {
        Vec::new()
    };
    let art: &[Matrix<D>] = if prm.artificial_stress.is_some() {
        &rates.art_stress
    } else {
        &[]
    };
    let split = rates.wall_ghost_start;
    let mut out = Pass2 {
        acc: vec![[0.0; D]; n],
        de: vec![0.0; n],
        max_mu: vec![0.0; n],
        acc_wall: vec![[0.0; D]; n],
        acc_wall_av: vec![[0.0; D]; n],
    };
    for i in 0..n {
        for &j in nl.of(i) {
            let j = j as usize;
            let (acc, de, mu, viscous) = pair_term(p, prm, &l, art, i, j);
            for a in 0..D {
                out.acc[i][a] += acc[a];
                if j >= split {
                    out.acc_wall[i][a] += acc[a];
                    out.acc_wall_av[i][a] += viscous[a];
                }
            }
            out.de[i] += de;
            out.max_mu[i] = out.max_mu[i].max(-mu);
        }
    }
    out
}

/// What a pass 2 was given (see the module documentation).
#[derive(Debug, Clone)]
pub struct Captured<const D: usize> {
    pub particles: Particles<D>,
    pub neighbors: NeighborList,
    pub params: SphParams,
    pub rates: Rates<D>,
}

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static SLOT: RefCell<Option<Box<dyn Any>>> = const { RefCell::new(None) };
}

/// Keep a copy of what the next pass 2 on this thread is given (`take_capture`).
pub fn arm_capture() {
    ARMED.with(|a| a.set(true));
}

/// The copy `arm_capture` asked for, if a pass 2 in D dimensions ran since.
pub fn take_capture<const D: usize>() -> Option<Captured<D>> {
    let b = SLOT.with(|s| s.borrow_mut().take())?;
    b.downcast::<Captured<D>>().ok().map(|b| *b)
}

/// Called at the start of every pass 2: copies its inputs when armed (one thread-local
/// read otherwise).
#[inline]
pub(crate) fn offer<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &Rates<D>,
) {
    if ARMED.with(|a| a.replace(false)) {
        let c = Captured {
            particles: p.clone(),
            neighbors: nl.clone(),
            params: *prm,
            rates: rates.clone(),
        };
        SLOT.with(|s| *s.borrow_mut() = Some(Box::new(c)));
    }
}
