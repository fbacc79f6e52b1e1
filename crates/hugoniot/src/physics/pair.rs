//! The pair terms of both passes, written once for the f64 passes (`kinematics`,
//! `momentum_energy`) and the f32 passes (`mixed`):
//!
//! - the distance and the reciprocals of a pair from one division (`pass1_reciprocals`,
//!   `pass2_reciprocals`),
//! - the Monaghan (1992) viscosity (`monaghan`),
//! - pass 1's partial sums of the velocity-gradient and correction matrices
//!   (`pass1_sums`),
//! - pass 2's pair term (`pass2_pair!`): the Randles & Libersky (1996) correction in its
//!   pair-symmetric form (L_i + L_j)/2, the acceleration and the energy rate with the
//!   pressure or the full stress (Libersky & Petschek 1991), in the particle-volume
//!   weighting of Colagrossi & Landrini (2003).
//!
//! The scalar pieces are functions generic over the scalar (`Real`: f64 and f32). Pass 2's
//! pair term is a macro that each lane loop expands in place: the loop the compiler sees is
//! then the one a hand-written copy would give. A function generic over the scalar and
//! called lane by lane (the same expressions, bit for bit) ran pass 2 10-22% slower side by
//! side (plate-1d, 1 thread, pass 2 5.60 -> 6.86 s; impact-3d mixed 6.59 -> 7.56 s on an
//! AVX2 Zen 3): the compiler no longer vectorised it as well (docs/decisions.md).
//!
//! Every expression is the one-pair-at-a-time form, in a fixed order, and Rust fuses no
//! multiply-add, so one source gives the same bits on every instruction set and lane
//! width, and the f64 and f32 paths the same expressions in their own precision.
//!
//! Not here: the kernel's shape, whose f32 form (`mixed::cubic_grad_over_r`) associates its
//! products differently from the f64 one (`kernel::Kernel::shape_of`: sharing it would
//! change the bits of the mixed passes), and the AVX-512 register loops of the cubic spline
//! (`kinematics_avx512`, `momentum_energy_avx512`, in intrinsics; `tests/it/
//! reference_passes.rs` holds every path to the scalar reference `physics::reference`).

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// The floating-point operations of the pair terms, for f64 and f32: IEEE arithmetic,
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
    /// `f64::min` / `f32::min` (the other operand where one is NaN).
    fn min(self, other: Self) -> Self;
}

impl Real for f64 {
    const ZERO: f64 = 0.0;
    const HALF: f64 = 0.5;
    const ONE: f64 = 1.0;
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
    fn min(self, other: f32) -> f32 {
        f32::min(self, other)
    }
}

/// Pass 1's reciprocals of a pair, `[1/h_ij, 1/r, 1/rho_j, 1/rhobar_ij]`, from one division
/// (a division costs as much as a dozen products). With WS (the kernel sums need it)
/// rhobar_ij = (rho_i + rho_j)/2, else 1 (then the last entry is rho_j/rho_j, unused).
/// r = 0 takes 1/r of r = 1 (the gradient factor is 0 there).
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
/// antisymmetric. `eta2` = eta^2, `rho_bar` = (rho_i + rho_j)/2.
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

/// The Monaghan (1992) viscosity with its reciprocals given; returns (Pi_ij, mu_ij):
///
///   mu_ij = h_ij min(v_ij . x_ij, 0) / (r^2 + eta^2 h_ij^2),
///   Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij,
///
/// branch-free (mu = 0, so Pi = 0, for a receding pair: whether a pair approaches is close
/// to a coin toss in a pair loop, and a mispredicted branch costs more than the arithmetic).
#[inline(always)]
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

/// Pass 1's partial sums of a chunk, lanes 0..end (whole lanes of W, the padding zero):
/// A = sum_j V_j v_ij (x) g_ij row by row, and with GC the upper triangle of
/// M = -sum_j V_j x_ij (x) g_ij, from vf = V_j (dW/dr)/r, x_ij and v_ij. Pair q goes into
/// partial sum q mod W. A row by row, and M, in loops of their own: the partial sums of all
/// of them (15 x 8 lanes in 3D) do not fit the registers of AVX2 together, and spilled,
/// every sum is loaded and stored at every pair. A row of A is D x W lanes.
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

/// Pass 2's term of the pair in lane `q`, G_ij = f x_ij or, with GC, (L_i/2 + L_j/2) f x_ij:
///
/// ```text
///   without strength (STR):
///     d v_i/dt += -m_j ((p_i + p_j)/(rho_i rho_j) + Pi_ij) G_ij
///     d e_i/dt +=  m_j (p_i/(rho_i rho_j) + Pi_ij/2) v_ij . G_ij
///   with the full stress sigma = -p I + S (tension positive):
///     d v_i/dt^a += m_j (sigma_i^ab + sigma_j^ab)/(rho_i rho_j) G^b - m_j Pi_ij G^a
///     d e_i/dt   += -m_j sigma_i^ab v_ij^a G^b/(rho_i rho_j) + m_j Pi_ij/2 v_ij . G
/// ```
///
/// Arguments: the scalar type and D, GC, STR; `own` (sigma_i as `sig`, L_i/2 as `l`, both
/// symmetric and D x D, and p_i as `p`); the lane index; the lanes x_ij and v_ij
/// (`[[T; _]; D]`); the pair's kernel factor f = (dW/dr)/r, m_j, h_ij, cbar_ij, its
/// reciprocals and the viscosity's alpha and beta (values); L_j/2 and sigma_j as
/// `(lanes, first row)` (entry k of [xx, yy, zz, xy, yz, zx] in row first + k), p_j (a
/// value); where to write the acceleration (`[[T; _]; D]`), the energy rate and mu (within
/// the support, else 0: the time step's). Evaluates to (G_ij, Pi_ij).
macro_rules! pass2_pair {
    (
        $T:ty, $D:expr, $GC:expr, $STR:expr;
        own: $o:expr, lane: $q:expr;
        x: $x:expr, v: $v:expr;
        f: $f:expr, m: $m:expr, h: $h:expr, c_bar: $cb:expr,
        inv_den: $iden:expr, inv_rho_bar: $irb:expr, inv_rr: $irr:expr,
        alpha: $alpha:expr, beta: $beta:expr;
        l_j: ($l:expr, $l0:expr), s_j: ($s:expr, $s0:expr), p_j: $pj:expr;
        acc: $acc:expr, de: $de:expr, mu: $mu:expr $(,)?
    ) => {{
        use $crate::math::sym_index as comp;
        let q = $q;
        let f: $T = $f;
        let mut g: [$T; $D] = std::array::from_fn(|a| f * $x[a][q]);
        if $GC {
            let mut gc: [$T; $D] = [0.0; $D];
            // (L_i + L_j)/2 as L_i/2 + L_j/2 (the same bits: halving is exact). Both are
            // symmetric: the upper triangle of each, so that an entry and its mirror share
            // one sum.
            for a in 0..$D {
                let mut s: $T = 0.0;
                for b in 0..$D {
                    let li = $o.l[a.min(b)][a.max(b)];
                    s += (li + $l[$l0 + comp(a, b)][q]) * g[b];
                }
                gc[a] = s;
            }
            g = gc;
        }
        let mut vx: $T = 0.0;
        for a in 0..$D {
            vx += $v[a][q] * $x[a][q];
        }
        let (pi, mu) =
            $crate::physics::pair::monaghan::<$T>(vx, $h, $iden, $cb, $irb, $alpha, $beta);
        let m: $T = $m;
        let mut vg: $T = 0.0;
        for a in 0..$D {
            vg += $v[a][q] * g[a];
        }
        if $STR {
            let w = m * $irr;
            let mut work: $T = 0.0;
            for a in 0..$D {
                let mut t: $T = 0.0;
                for b in 0..$D {
                    // (sigma_i symmetric: its upper triangle, so that mirrors share a sum.)
                    let si = $o.sig[a.min(b)][a.max(b)];
                    t += (si + $s[$s0 + comp(a, b)][q]) * g[b];
                    work += $o.sig[a][b] * $v[a][q] * g[b];
                }
                $acc[a][q] = w * t - m * pi * g[a];
            }
            // (0.5 (m pi): the bits of (0.5 m) pi, halving being exact, and m pi is the
            // acceleration's.)
            $de[q] = -w * work + 0.5 * (m * pi) * vg;
        } else {
            let fp = m * (($o.p + $pj) * $irr + pi);
            for a in 0..$D {
                $acc[a][q] = 0.0 - fp * g[a];
            }
            $de[q] = m * ($o.p * $irr + 0.5 * pi) * vg;
        }
        // The largest mu (for the time step) is over the pairs within the support (a list
        // may hold pairs beyond it, see `NeighborList::update`): every other term of such a
        // pair is 0, as the kernel factor f is, but its mu is not.
        $mu[q] = if f != 0.0 { mu } else { 0.0 };
        (g, pi)
    }};
}
pub(crate) use pass2_pair;
