//! The pair terms of both passes, written once and generic over the scalar (`Real`: f64 for
//! the double-precision passes, f32 for `mixed`): the distance, the reciprocals of a pair
//! from one division, the Monaghan (1992) viscosity, the Randles & Libersky (1996)
//! correction of the kernel gradient in its pair-symmetric form (L_i + L_j)/2, and the
//! pass-2 acceleration and energy rate with pressure or the full stress (Libersky &
//! Petschek 1991; the particle-volume weighting of Colagrossi & Landrini 2003), and pass 1's
//! sums of the velocity-gradient and correction matrices.
//!
//! Each function is one pair (or one chunk's partial sums) in the order of operations that
//! sets the bits of every path: the lane loops of `kinematics`, `momentum_energy` and
//! `mixed` call them lane by lane inside their loops over a chunk, `#[inline(always)]`, so
//! the compiler still vectorises the loop (the lane width is the loop's, on every
//! instruction set `lane_dispatch!` compiles it for). No multiply-add is fused (Rust does
//! not contract a * b + c), so the same source gives the same bits on every instruction
//! set, and the f64 and f32 paths the same expressions in their own precision.
//!
//! What is not here: the kernel's shape, whose f32 form (`mixed::cubic_grad_over_r`)
//! associates its products differently from the f64 one (`kernel::Kernel::shape_of`), so that
//! one source would change the bits of one of them; and the AVX-512 register loops of the
//! cubic spline (`kinematics_avx512`, `momentum_energy_avx512`), written in intrinsics.

use crate::math::sym_index as comp;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// The floating-point operations the pair terms use, for f64 and f32: IEEE arithmetic,
/// element by element, each rounded once.
pub(crate) trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    const ZERO: Self;
    const HALF: Self;
    const ONE: Self;
    fn sqrt(self) -> Self;
    /// `f64::min` / `f32::min` (the other operand where one is NaN).
    fn min(self, other: Self) -> Self;
}

impl Real for f64 {
    const ZERO: f64 = 0.0;
    const HALF: f64 = 0.5;
    const ONE: f64 = 1.0;
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
}

impl Real for f32 {
    const ZERO: f32 = 0.0;
    const HALF: f32 = 0.5;
    const ONE: f32 = 1.0;
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn min(self, other: f32) -> f32 {
        f32::min(self, other)
    }
}

/// r^2 = |x_ij|^2 (summed over the axes in order) and r, from x_ij's components `x(a)`.
#[inline(always)]
pub(crate) fn distance<T: Real, const D: usize>(x: impl Fn(usize) -> T) -> (T, T) {
    let mut r2 = T::ZERO;
    for a in 0..D {
        r2 += x(a) * x(a);
    }
    (r2, r2.sqrt())
}

/// Pass 1's reciprocals of a pair: 1/h_ij, 1/r, 1/rho_j and (with WS, the kernel sums)
/// 1/rhobar_ij, rhobar_ij = (rho_i + rho_j)/2, from one division (a division costs as much
/// as a dozen products). r = 0 takes 1/r of r = 1 (the gradient factor is 0 there).
#[inline(always)]
pub(crate) fn pass1_reciprocals<T: Real, const WS: bool>(r: T, h: T, rho_i: T, rho_j: T) -> [T; 4] {
    let r_s = if r > T::ZERO { r } else { T::ONE };
    let rho_bar = if WS {
        T::HALF * (rho_i + rho_j)
    } else {
        T::ONE
    };
    let hr = h * r_s;
    let rr = rho_j * rho_bar;
    let inv = T::ONE / (hr * rr);
    let inv_hr = inv * rr;
    let inv_rr = inv * hr;
    [inv_hr * r_s, inv_hr * h, inv_rr * rho_bar, inv_rr * rho_j]
}

/// Pass 2's reciprocals of a pair (`pass2_reciprocals`).
pub(crate) struct Recip2<T> {
    /// 1/(rho_i rho_j).
    pub inv_rr: T,
    /// 1/h_ij.
    pub inv_h: T,
    /// 1/r (of r = 1 at r = 0).
    pub inv_r: T,
    /// 1/(r^2 + eta^2 h_ij^2), the viscosity's mu.
    pub inv_den: T,
    /// 1/rhobar_ij.
    pub inv_rho_bar: T,
}

/// Every reciprocal pass 2 needs of a pair from one division. Each factor is symmetric in
/// i, j bit for bit, and so is every reciprocal: the pair force stays exactly
/// antisymmetric. `eta2` = eta^2.
#[inline(always)]
pub(crate) fn pass2_reciprocals<T: Real>(
    r2: T,
    r: T,
    h: T,
    eta2: T,
    rho_i: T,
    rho_j: T,
    rho_bar: T,
) -> Recip2<T> {
    let r_s = if r > T::ZERO { r } else { T::ONE };
    let den = r2 + eta2 * h * h;
    let rr = rho_i * rho_j;
    let hr = h * r_s;
    let db = den * rho_bar;
    let c = hr * db;
    let inv = T::ONE / (c * rr);
    let inv_c = inv * rr;
    let inv_hr = inv_c * db;
    let inv_db = inv_c * hr;
    Recip2 {
        inv_rr: inv * c,
        inv_h: inv_hr * r_s,
        inv_r: inv_hr * h,
        inv_den: inv_db * rho_bar,
        inv_rho_bar: inv_db * den,
    }
}

/// The Monaghan (1992) viscosity with its reciprocals given: returns (Pi_ij, mu_ij),
///
///   mu_ij = h_ij min(v_ij . x_ij, 0) / (r^2 + eta^2 h_ij^2),
///   Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij,
///
/// branch-free (mu = 0, so Pi = 0, for a receding pair: whether a pair approaches is close
/// to a coin toss in a pair loop, and a mispredicted branch costs more than the arithmetic).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn monaghan<T: Real>(
    vx: T,
    h: T,
    inv_den: T,
    c_bar: T,
    inv_rho_bar: T,
    alpha: T,
    beta: T,
) -> (T, T) {
    let mu = h * vx.min(T::ZERO) * inv_den;
    ((-alpha * c_bar * mu + beta * mu * mu) * inv_rho_bar, mu)
}

/// What pass 2's pair term needs of particle i: sigma_i (with strength; symmetric, read by
/// its upper triangle), L_i / 2 (with the correction; symmetric) and p_i.
pub(crate) struct OwnTerms<'a, T, const D: usize> {
    pub sig: &'a [[T; D]; D],
    pub l: &'a [[T; D]; D],
    pub p: T,
}

/// What pass 2's pair term needs of the pair (its reciprocals from `pass2_reciprocals`).
pub(crate) struct PairIn<T, const D: usize> {
    pub x: [T; D],
    pub v: [T; D],
    /// The kernel factor (dW/dr)/r (0 at r = 0 and beyond the support).
    pub f: T,
    pub m: T,
    pub h: T,
    pub c_bar: T,
    pub inv_den: T,
    pub inv_rho_bar: T,
    pub inv_rr: T,
    pub alpha: T,
    pub beta: T,
}

/// Pass 2's pair term (`PairOut`).
pub(crate) struct PairOut<T, const D: usize> {
    /// j's share of d v_i/dt.
    pub acc: [T; D],
    /// j's share of d e_i/dt.
    pub de: T,
    pub pi: T,
    /// mu_ij within the support, else 0 (for the time step).
    pub mu: T,
    /// G_ij, corrected with GC.
    pub g: [T; D],
}

/// Pass 2's term of the pair (i, j), G_ij = f x_ij or, with GC, (L_i/2 + L_j/2) f x_ij:
///
///   without strength (STR):
///     d v_i/dt += -m_j ((p_i + p_j)/(rho_i rho_j) + Pi_ij) G_ij
///     d e_i/dt +=  m_j (p_i/(rho_i rho_j) + Pi_ij/2) v_ij . G_ij
///   with the full stress sigma = -p I + S (tension positive):
///     d v_i/dt^a += m_j (sigma_i^ab + sigma_j^ab)/(rho_i rho_j) G^b - m_j Pi_ij G^a
///     d e_i/dt   += -m_j sigma_i^ab v_ij^a G^b/(rho_i rho_j) + m_j Pi_ij/2 v_ij . G
///
/// `l_j(k)` and `s_j(k)` are entry k ([xx, yy, zz, xy, yz, zx]) of L_j/2 and sigma_j,
/// `p_j` the pressure (without strength).
#[inline(always)]
pub(crate) fn pass2_pair<T: Real, const D: usize, const GC: bool, const STR: bool>(
    o: &OwnTerms<T, D>,
    q: &PairIn<T, D>,
    l_j: impl Fn(usize) -> T,
    s_j: impl Fn(usize) -> T,
    p_j: impl Fn() -> T,
) -> PairOut<T, D> {
    let f = q.f;
    let mut g: [T; D] = std::array::from_fn(|a| f * q.x[a]);
    if GC {
        let mut gc = [T::ZERO; D];
        // (L_i + L_j)/2 as L_i/2 + L_j/2 (the same bits: halving is exact). Both are
        // symmetric: the upper triangle of each, so that an entry and its mirror share
        // one sum.
        for a in 0..D {
            let mut s = T::ZERO;
            for b in 0..D {
                let li = o.l[a.min(b)][a.max(b)];
                s += (li + l_j(comp(a, b))) * g[b];
            }
            gc[a] = s;
        }
        g = gc;
    }
    let mut vx = T::ZERO;
    for a in 0..D {
        vx += q.v[a] * q.x[a];
    }
    let (pi, mu) = monaghan(vx, q.h, q.inv_den, q.c_bar, q.inv_rho_bar, q.alpha, q.beta);
    let m = q.m;
    let mut vg = T::ZERO;
    for a in 0..D {
        vg += q.v[a] * g[a];
    }
    let mut acc = [T::ZERO; D];
    let de;
    if STR {
        let w = m * q.inv_rr;
        let mut work = T::ZERO;
        for a in 0..D {
            let mut t = T::ZERO;
            for b in 0..D {
                // (sigma_i symmetric: its upper triangle, so that mirrors share a sum.)
                let si = o.sig[a.min(b)][a.max(b)];
                t += (si + s_j(comp(a, b))) * g[b];
                work += o.sig[a][b] * q.v[a] * g[b];
            }
            acc[a] = w * t - m * pi * g[a];
        }
        // (0.5 (m pi): the bits of (0.5 m) pi, halving being exact, and m pi is the
        // acceleration's.)
        de = -w * work + T::HALF * (m * pi) * vg;
    } else {
        let fp = m * ((o.p + p_j()) * q.inv_rr + pi);
        for a in 0..D {
            acc[a] = T::ZERO - fp * g[a];
        }
        de = m * (o.p * q.inv_rr + T::HALF * pi) * vg;
    }
    // The largest mu (for the time step) is over the pairs within the support (a list may
    // hold pairs beyond it): every other term of such a pair is 0, as f is, but its mu is
    // not.
    PairOut {
        acc,
        de,
        pi,
        mu: if f != T::ZERO { mu } else { T::ZERO },
        g,
    }
}

/// Pass 1's partial sums of a chunk, lanes 0..end (whole lanes of W, the padding zero):
/// A = sum_j V_j v_ij (x) g_ij row by row, and with GC the upper triangle of
/// M = -sum_j V_j x_ij (x) g_ij, from vf = V_j (dW/dr)/r, x_ij and v_ij. Pair q goes into
/// partial sum q mod W. A row by row, and M, in loops of their own: the partial sums of all
/// of them (15 x 8 lanes in 3D) do not fit the registers of AVX2 together, and spilled,
/// every sum is loaded and stored at every pair.
#[inline(always)]
#[allow(clippy::type_complexity)]
pub(crate) fn pass1_sums<
    T: Real,
    const D: usize,
    const W: usize,
    const C: usize,
    const GC: bool,
>(
    sa: &mut [[[T; W]; D]; D],
    sm: &mut [[[T; W]; D]; D],
    vf: &[T; C],
    x: &[[T; C]; D],
    v: &[[T; C]; D],
    end: usize,
) {
    for a in 0..D {
        let mut s = sa[a];
        for blk in (0..end).step_by(W) {
            for l in 0..W {
                let q = blk + l;
                let va = vf[q] * v[a][q];
                for b in 0..D {
                    s[b][l] += va * x[b][q];
                }
            }
        }
        sa[a] = s;
    }
    // Without the correction the sums of M are neither read nor written.
    if GC {
        let mut s = *sm;
        for blk in (0..end).step_by(W) {
            for l in 0..W {
                let q = blk + l;
                let vf = vf[q];
                for a in 0..D {
                    let xa = vf * x[a][q];
                    for b in a..D {
                        s[a][b][l] -= xa * x[b][q];
                    }
                }
            }
        }
        *sm = s;
    }
}
