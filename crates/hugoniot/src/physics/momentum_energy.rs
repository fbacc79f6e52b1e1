//! Pass 2: acceleration and energy rate (docs/theory.md section 2, seed 000 eq. 12-15).

use super::pair;
use super::{Rates, SphParams};
use crate::kernel::Kernel;
/// The component of sigma (or L) stored as [xx, yy, zz, xy, yz, zx] at row a, column b.
pub(super) use crate::math::sym_index as comp;
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use crate::simd::isa::{lane_dispatch, LANES};
use crate::simd::scratch::Pooled;
use rayon::prelude::*;

/// Neighbours per chunk of the pair loop (see `momentum_energy`).
pub(crate) use crate::simd::CHUNK;

/// For every owned particle i:
///
///   d v_i/dt = -sum_j m_j ((p_i + p_j)/(rho_i rho_j) + Pi_ij) G_ij
///   d e_i/dt =  sum_j m_j (p_i/(rho_i rho_j) + Pi_ij/2) (v_i - v_j) . G_ij
///
/// This is the density-weighted (particle-volume) form of multi-material SPH (Monaghan
/// 1992 eq. 3.3 family; Colagrossi & Landrini 2003; Hu & Adams 2006): for one material it
/// is the same physics as docs/theory.md's p_i/rho_i^2 + p_j/rho_j^2, but across an interface
/// of very different densities it weights a neighbour by its volume m_j/rho_j rather than
/// by m_j/rho_i, which cuts the interface defect of a Cu/Al impact from -45% to +8% and of
/// Al/WSA from -77% to +15% (tests/it/impedance_mismatch.rs). The pair is still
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
    super::reference::offer(p, nl, prm, rates);
    match (prm.gradient_correction, prm.strength) {
        (false, false) => run::<D, false, false, false, false>(p, nl, prm, rates),
        (false, true) => run::<D, false, true, false, false>(p, nl, prm, rates),
        (true, false) => run::<D, true, false, false, false>(p, nl, prm, rates),
        (true, true) => run::<D, true, true, false, false>(p, nl, prm, rates),
    }
}

/// Whether pass 2 reads nothing that pass 1 writes, so that the two can share one loop over
/// the neighbours (`fused_passes`): not with the gradient correction (pass 2 reads L_j),
/// summation density (the EOS reads pass 1's density), density diffusion or the artificial
/// stress (not in the shared loop); nor in single precision (`mixed`: two passes of its own).
pub fn can_fuse(prm: &SphParams) -> bool {
    !prm.mixed
        && !prm.gradient_correction
        && !prm.summation_density
        && prm.density_diffusion == 0.0
        && prm.artificial_stress.is_none()
}

/// Pass 1 (`kinematics`: d rho/dt, grad v and XSPH) and pass 2 (`momentum_energy`) in one
/// loop over the neighbours, where `can_fuse` holds: each pair is gathered, and its
/// distance, reciprocals and kernel gradient found, once instead of twice (pass 1 was a
/// third of the step of the 2D peer bar). The EOS runs before, not between, the passes.
/// Pass 2's results are its own bits (the same arithmetic); pass 1's differ from
/// `kinematics` by round-off (its 1/rho_j and kernel factor come from pass 2's
/// reciprocals). It runs the lane loops on every instruction set, also where AVX-512 has
/// register loops for the two passes apart (the cubic spline): the bits of a run must not
/// depend on the instruction set, and the register loops give the lanes' bits.
pub fn fused_passes<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    assert!(
        can_fuse(prm),
        "fused passes asked for where pass 2 reads pass 1"
    );
    super::reference::offer(p, nl, prm, rates);
    match (prm.strength, prm.xsph != 0.0) {
        (false, false) => run::<D, false, false, true, false>(p, nl, prm, rates),
        (false, true) => run::<D, false, false, true, true>(p, nl, prm, rates),
        (true, false) => run::<D, false, true, true, false>(p, nl, prm, rates),
        (true, true) => run::<D, false, true, true, true>(p, nl, prm, rates),
    }
}

/// One particle's sums: pass 2's, and with the fused passes pass 1's.
struct Sums<const D: usize> {
    acc: [f64; D],
    de: f64,
    mu: f64,
    acc_wall: [f64; D],
    acc_wall_av: [f64; D],
    grad_v: [[f64; D]; D],
    drho: f64,
    xsph_dv: [f64; D],
}

/// What pass 2 needs of particle i itself.
pub(super) struct Own<const D: usize> {
    pub x: [f64; D],
    pub v: [f64; D],
    pub h: f64,
    pub c: f64,
    pub alpha: f64,
    pub rho: f64,
    pub p: f64,
    /// sigma_i = -p_i I + S_i (with strength).
    pub sig: [[f64; D]; D],
    /// L_i / 2 (with the gradient correction; symmetric).
    pub l: [[f64; D]; D],
}

/// The particle arrays pass 2 reads of the neighbours.
pub(super) struct Src<'a, const D: usize> {
    pub x: &'a [[f64; D]],
    pub v: &'a [[f64; D]],
    pub h: &'a [f64],
    pub c: &'a [f64],
    pub rho: &'a [f64],
    pub p: &'a [f64],
    pub m: &'a [f64],
    /// [h, c, rho, m] of every particle side by side (`Rates::neighbour_scalars`), or
    /// empty where the gather reads the arrays above.
    pub rec: &'a [[f64; 4]],
    pub s: &'a [[f64; 6]],
    /// L_j / 2's upper triangle (`Rates::half_correction`).
    pub l: &'a [crate::math::Sym],
    /// Empty without the viscosity switch.
    pub alpha: &'a [f64],
    pub beta: f64,
    pub inv_alpha_max: f64,
    /// The shortest of the slices above that the pass reads.
    pub bound: usize,
}

/// Gathers the neighbours `idx` into lanes 0..idx.len(), in loops the compiler can turn into
/// vector gathers.
///
/// # Safety
/// Every index in `idx` is below `src.bound`, the length of the shortest slice of `src`
/// that the flags read, and `largest` is the largest of them (`lane_arithmetic` checks it).
#[inline(always)]
unsafe fn gather<const D: usize, const GC: bool, const STR: bool>(
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    largest: usize,
    ln: &mut Lanes<D>,
) {
    let len = idx.len().min(CHUNK);
    super::kinematics::differences(o.x, o.v, src.x, src.v, idx, largest, (&mut ln.x, &mut ln.v));
    // h, c, rho and m of whole groups of four from the packed records where they are
    // built (AVX2: `gather_avx2::scalars`, the same values), the rest one by one.
    #[cfg(target_arch = "x86_64")]
    let packed = if src.rec.is_empty() {
        0
    } else {
        // SAFETY: AVX2 (the records are built only then); indices below src.bound, which
        // is the records' length.
        let own = [o.h, o.c, o.rho];
        let out = (
            &mut ln.h,
            &mut ln.c_bar,
            &mut ln.rho_bar,
            &mut ln.rho,
            &mut ln.m,
        );
        crate::simd::gather_avx2::scalars(idx, src.rec, own, out)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let packed = 0;
    for q in packed..len {
        let j = *idx.get_unchecked(q) as usize;
        ln.h[q] = 0.5 * (o.h + *src.h.get_unchecked(j));
        ln.c_bar[q] = 0.5 * (o.c + *src.c.get_unchecked(j));
        let rj = *src.rho.get_unchecked(j);
        ln.rho_bar[q] = 0.5 * (o.rho + rj);
        ln.rho[q] = rj;
        ln.m[q] = *src.m.get_unchecked(j);
    }
    if !STR {
        // (With strength the stress lanes hold p_j.)
        for q in 0..len {
            ln.p[q] = *src.p.get_unchecked(*idx.get_unchecked(q) as usize);
        }
    }
    // The stress and the correction of whole groups of four neighbours as vectors where
    // AVX2 is at hand (`gather_avx2`: the same values), the rest one by one.
    #[cfg(target_arch = "x86_64")]
    let done = if (STR || GC)
        && (D == 2 || D == 3)
        && crate::simd::isa::isa() != crate::simd::isa::Isa::Baseline
    {
        // SAFETY: AVX2 (the instruction set in use has it); indices below src.bound.
        crate::simd::gather_avx2::stress_and_correction::<D, GC, STR>(
            idx, src.s, src.p, src.l, &mut ln.s, &mut ln.l,
        )
    } else {
        0
    };
    #[cfg(not(target_arch = "x86_64"))]
    let done = 0;
    if STR {
        for q in done..len {
            let j = *idx.get_unchecked(q) as usize;
            let sj = src.s.get_unchecked(j);
            let pj = *src.p.get_unchecked(j);
            for c in 0..D {
                ln.s[c][q] = sj[c] - pj;
            }
            if D >= 2 {
                ln.s[3][q] = sj[3];
            }
            if D == 3 {
                ln.s[4][q] = sj[4];
                ln.s[5][q] = sj[5];
            }
        }
    }
    if GC {
        // L_j / 2's upper triangle, in the stress's layout.
        for q in done..len {
            let j = *idx.get_unchecked(q) as usize;
            let lj = src.l.get_unchecked(j);
            for a in 0..D {
                for b in a..D {
                    ln.l[comp(a, b)][q] = lj[comp(a, b)];
                }
            }
        }
    }
    if !src.alpha.is_empty() {
        // The pair uses the mean of the two alphas, and beta scaled with it.
        for q in 0..len {
            let j = *idx.get_unchecked(q) as usize;
            let a = 0.5 * (o.alpha + *src.alpha.get_unchecked(j));
            ln.alpha[q] = a;
            ln.beta[q] = src.beta * a * src.inv_alpha_max;
        }
    }
}

/// One chunk of neighbours in lanes (structure of arrays), pair quantities first gathered
/// from the particle arrays, then the pair arithmetic's results.
struct Lanes<const D: usize> {
    /// x_ij = x_i - x_j.
    x: [[f64; CHUNK]; D],
    /// v_ij = v_i - v_j.
    v: [[f64; CHUNK]; D],
    /// h_ij = (h_i + h_j)/2, and its inverse.
    h: [f64; CHUNK],
    inv_h: [f64; CHUNK],
    /// |x_ij| and 1/|x_ij|.
    r: [f64; CHUNK],
    inv_r: [f64; CHUNK],
    /// 1/(r^2 + eta^2 h_ij^2), 1/rhobar and 1/(rho_i rho_j).
    inv_den: [f64; CHUNK],
    inv_rho_bar: [f64; CHUNK],
    inv_rr: [f64; CHUNK],
    /// (c_i + c_j)/2 and (rho_i + rho_j)/2.
    c_bar: [f64; CHUNK],
    rho_bar: [f64; CHUNK],
    rho: [f64; CHUNK],
    p: [f64; CHUNK],
    m: [f64; CHUNK],
    /// sigma_j as [xx, yy, zz, xy, yz, zx] (with strength).
    s: [[f64; CHUNK]; 6],
    /// L_j / 2 as [xx, yy, zz, xy, yz, zx], as sigma_j (with the gradient correction: L is
    /// symmetric); without it, in the fused passes, the pair lanes of pass 1 (rows `KW`,
    /// `VF`, `XW`).
    l: [[f64; CHUNK]; 9],
    alpha: [f64; CHUNK],
    beta: [f64; CHUNK],
    /// The kernel factor (dW/dr)/r.
    f: [f64; CHUNK],
    // Results, pair by pair.
    acc: [[f64; CHUNK]; D],
    de: [f64; CHUNK],
    mu: [f64; CHUNK],
    pi: [f64; CHUNK],
    /// G_ij (corrected when the correction is on).
    g: [[f64; CHUNK]; D],
    /// The largest -mu_ij of the chunk.
    mu_max: f64,
    /// Partial sums of the acceleration and the energy rate, lane by lane (see `W`).
    sacc: [[f64; W]; D],
    sde: [f64; W],
    // Pass 1's share in the fused passes (see `fused_passes`), which run without the
    // gradient correction: its lanes `l` hold W_ij, V_j f (V_j = m_j / rho_j) and
    // m_j / rhobar_ij W_ij pair by pair (rows KW, VF, XW), and these are the partial sums of
    // A = sum V_j v_ij (x) G_ij and of the XSPH sum -sum m_j / rhobar_ij W_ij v_ij.
    sa: [[[f64; W]; D]; D],
    sx: [[f64; W]; D],
}

/// The partial sums, lane by lane (see `LANES`).
const W: usize = LANES;

/// The rows of `Lanes::l` that the fused passes use (see `Lanes::sa`).
const KW: usize = 0;
const VF: usize = 1;
const XW: usize = 2;

impl<const D: usize> Lanes<D> {
    fn new(alpha: f64, beta: f64) -> Box<Self> {
        let z = [0.0; CHUNK];
        Box::new(Lanes {
            x: [z; D],
            v: [z; D],
            h: z,
            inv_h: z,
            r: z,
            inv_r: z,
            inv_den: z,
            inv_rho_bar: z,
            inv_rr: z,
            c_bar: z,
            rho_bar: z,
            rho: z,
            p: z,
            m: z,
            s: [z; 6],
            l: [z; 9],
            alpha: [alpha; CHUNK],
            beta: [beta; CHUNK],
            f: z,
            acc: [z; D],
            de: z,
            mu: z,
            pi: z,
            g: [z; D],
            mu_max: 0.0,
            sacc: [[0.0; W]; D],
            sde: [0.0; W],
            sa: [[[0.0; W]; D]; D],
            sx: [[0.0; W]; D],
        })
    }
}

/// The pair arithmetic of one gathered chunk, lanes 0..len: branch-free and over contiguous
/// lanes, so that it vectorises. Every expression is the one-pair-at-a-time form, in the
/// same order, so the bits do not depend on the lane width.
///
/// With KIN (the fused passes) it also adds the chunk's share of pass 1's sums (`kin_sums`),
/// and with XS that of the XSPH sum, which needs W_ij too.
#[inline(always)]
fn lane_arithmetic<
    const D: usize,
    const GC: bool,
    const STR: bool,
    const KIN: bool,
    const XS: bool,
>(
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    ln: &mut Lanes<D>,
    k: &Kernel,
    eta: f64,
) {
    // The gather reads without bounds checks (so that it vectorises); one check of the
    // chunk's largest index instead (a vectorised maximum).
    let top = idx.iter().fold(0u32, |m, &j| m.max(j)) as usize;
    assert!(
        idx.is_empty() || top < src.bound,
        "pass 2: neighbour index {top} beyond the particle arrays ({})",
        src.bound
    );
    // SAFETY: every index of `idx` is below `src.bound`, the shortest slice read.
    unsafe { gather::<D, GC, STR>(o, src, idx, top, ln) };
    let len = idx.len().min(CHUNK);
    let eta2 = eta * eta;
    for q in 0..len {
        let mut r2 = 0.0;
        for a in 0..D {
            r2 += ln.x[a][q] * ln.x[a][q];
        }
        let r = r2.sqrt();
        ln.r[q] = r;
        // Every reciprocal of the pair from one division (a division costs as much as a
        // dozen products): 1/h_ij, 1/r, 1/(r^2 + eta^2 h_ij^2) (the viscosity's mu),
        // 1/rhobar and 1/(rho_i rho_j). Each factor is symmetric in i, j bit for bit, and
        // so is every reciprocal: the pair force stays exactly antisymmetric.
        let rc = pair::pass2_reciprocals(r2, r, ln.h[q], eta2, o.rho, ln.rho[q], ln.rho_bar[q]);
        ln.inv_rr[q] = rc.inv_rr;
        ln.inv_h[q] = rc.inv_h;
        ln.inv_r[q] = rc.inv_r;
        ln.inv_den[q] = rc.inv_den;
        ln.inv_rho_bar[q] = rc.inv_rho_bar;
    }
    if XS {
        k.w_and_grad_over_r_lanes(
            &ln.r[..len],
            &ln.inv_h[..len],
            &ln.inv_r[..len],
            &mut ln.l[KW][..len],
            &mut ln.f[..len],
            crate::kernel::GradOrder::Pass2,
        );
    } else {
        k.grad_over_r_lanes(
            &ln.r[..len],
            &ln.inv_h[..len],
            &ln.inv_r[..len],
            &mut ln.f[..len],
        );
    }
    for q in 0..len {
        let (g, pi) = pair::pass2_pair!(
            f64, D, GC, STR;
            own: o, lane: q;
            x: ln.x, v: ln.v;
            f: ln.f[q], m: ln.m[q], h: ln.h[q], c_bar: ln.c_bar[q],
            inv_den: ln.inv_den[q], inv_rho_bar: ln.inv_rho_bar[q], inv_rr: ln.inv_rr[q],
            alpha: ln.alpha[q], beta: ln.beta[q];
            l_j: (ln.l, 0), s_j: (ln.s, 0), p_j: ln.p[q];
            acc: ln.acc, de: ln.de, mu: ln.mu,
        );
        ln.pi[q] = pi;
        for a in 0..D {
            ln.g[a][q] = g[a];
        }
    }
    // A maximum does not depend on the order: lane by lane, with a comparison (which skips
    // NaN as f64::max does) where f64::max would not vectorise.
    let bigger = |m: f64, x: f64| if x > m { x } else { m };
    let mut top = [0.0f64; W];
    let whole = len / W * W;
    for blk in (0..whole).step_by(W) {
        for l in 0..W {
            top[l] = bigger(top[l], -ln.mu[blk + l]);
        }
    }
    for q in whole..len {
        top[0] = bigger(top[0], -ln.mu[q]);
    }
    ln.mu_max = top.iter().fold(0.0, |m, &x| bigger(m, x));
    if KIN {
        // (Folded away: `fused_passes` never sets both.)
        assert!(
            !GC,
            "the fused passes keep pass 1's lanes in the correction's"
        );
        kin_sums::<D, XS>(o, ln, len);
    }
}

/// Pass 1's sums (without the gradient correction, see `kinematics`) from a chunk's lanes
/// of pass 2: x_ij, v_ij, m_j, f, 1/(rho_i rho_j), 1/rhobar_ij and, with XS, W_ij. Written
/// as pass 1 writes them, lane by lane; the lanes past `len` are cleared to whole vectors
/// (pass 2 reads none of them again).
#[inline(always)]
fn kin_sums<const D: usize, const XS: bool>(o: &Own<D>, ln: &mut Lanes<D>, len: usize) {
    let end = len.div_ceil(W) * W;
    for q in 0..len {
        // 1/rho_j = rho_i / (rho_i rho_j).
        ln.l[VF][q] = ln.m[q] * (o.rho * ln.inv_rr[q]) * ln.f[q];
    }
    if XS {
        for q in 0..len {
            ln.l[XW][q] = ln.m[q] * ln.inv_rho_bar[q] * ln.l[KW][q];
        }
    }
    for q in len..end {
        ln.l[VF][q] = 0.0;
        ln.l[XW][q] = 0.0;
        for a in 0..D {
            ln.x[a][q] = 0.0;
            ln.v[a][q] = 0.0;
        }
    }
    if XS {
        let mut sx = ln.sx;
        for blk in (0..end).step_by(W) {
            for l in 0..W {
                let q = blk + l;
                for a in 0..D {
                    sx[a][l] -= ln.l[XW][q] * ln.v[a][q];
                }
            }
        }
        ln.sx = sx;
    }
    let mut sa = ln.sa;
    for blk in (0..end).step_by(W) {
        for l in 0..W {
            let q = blk + l;
            let vf = ln.l[VF][q];
            for a in 0..D {
                let va = vf * ln.v[a][q];
                for b in 0..D {
                    sa[a][b][l] += va * ln.x[b][q];
                }
            }
        }
    }
    ln.sa = sa;
}

/// Adds lanes 0..len of the pairs' acceleration and energy rate to the partial sums.
#[inline(always)]
fn accumulate<const D: usize>(ln: &mut Lanes<D>, len: usize) {
    let len = len.min(CHUNK);
    let end = len.div_ceil(W) * W;
    for q in len..end {
        for a in 0..D {
            ln.acc[a][q] = 0.0;
        }
        ln.de[q] = 0.0;
    }
    let (mut sacc, mut sde) = (ln.sacc, ln.sde);
    for blk in (0..end).step_by(W) {
        for l in 0..W {
            for a in 0..D {
                sacc[a][l] += ln.acc[a][blk + l];
            }
            sde[l] += ln.de[blk + l];
        }
    }
    (ln.sacc, ln.sde) = (sacc, sde);
}

lane_dispatch! {
    fn accumulate_isa<const D: usize>(ln: &mut Lanes<D>, len: usize) => accumulate
}

lane_dispatch! {
    fn lane_arithmetic_isa<const D: usize, const GC: bool, const STR: bool, const KIN: bool, const XS: bool>(
        o: &Own<D>,
        src: &Src<D>,
        idx: &[u32],
        ln: &mut Lanes<D>,
        k: &Kernel,
        eta: f64,
    ) => lane_arithmetic
}

fn run<const D: usize, const GC: bool, const STR: bool, const KIN: bool, const XS: bool>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    let n = rates.acc.len();
    let k = prm.kernel;
    let visc = prm.viscosity;
    let corr = &rates.half_correction;
    let art = &rates.art_stress;
    let split = rates.wall_ghost_start;
    let switched = !p.av_alpha.is_empty();
    let inv_alpha_max = if visc.alpha > 0.0 {
        1.0 / visc.alpha
    } else {
        0.0
    };
    let np = p.x.len();
    let mut bound = [p.v.len(), p.h.len(), p.sound_speed.len(), p.rho.len()]
        .into_iter()
        .chain([p.pressure.len(), p.mass.len()])
        .fold(np, usize::min);
    if STR {
        bound = bound.min(p.stress_dev.len());
    }
    if GC {
        bound = bound.min(corr.len());
    }
    if switched {
        bound = bound.min(p.av_alpha.len());
    }
    // The cubic spline in 2D and 3D on AVX-512, without the switch and the artificial
    // stress: the pair loop in registers (see `momentum_energy_avx512`; the same bits). Its
    // gathers take i32 offsets.
    let cubic_wide = !KIN
        && super::cubic_avx512(&k, D)
        && !switched
        && prm.artificial_stress.is_none()
        && 9 * bound < i32::MAX as usize;
    let mut buffer = std::mem::take(&mut rates.neighbour_scalars);
    let rec = super::pack_scalars(p, bound, !cubic_wide, &mut buffer);
    let src = Src {
        rec,
        x: &p.x,
        v: &p.v,
        h: &p.h,
        c: &p.sound_speed,
        rho: &p.rho,
        p: &p.pressure,
        m: &p.mass,
        s: &p.stress_dev,
        l: corr,
        alpha: if switched { &p.av_alpha } else { &[] },
        beta: visc.beta,
        inv_alpha_max,
        bound,
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = cubic_wide;
    let one = |ln: &mut Lanes<D>, i: usize| -> Sums<D> {
        let xi = p.x[i];
        let vi = p.v[i];
        let hi = p.h[i];
        let (ci, rhoi) = (p.sound_speed[i], p.rho[i]);
        let own = Own {
            x: xi,
            v: vi,
            h: hi,
            c: ci,
            alpha: if switched { p.av_alpha[i] } else { 0.0 },
            rho: rhoi,
            p: p.pressure[i],
            sig: if STR {
                stress_block::<D>(p.pressure[i], &p.stress_dev[i])
            } else {
                [[0.0; D]; D]
            },
            l: if GC {
                crate::math::sym_matrix::<D>(&corr[i])
            } else {
                [[0.0; D]; D]
            },
        };
        let mut acc_total = [0.0; D];
        let mut acc_wall = [0.0; D];
        let mut acc_wall_av = [0.0; D];
        let mut max_mu = 0.0f64;
        ln.sacc = [[0.0; W]; D];
        ln.sde = [0.0; W];
        if KIN {
            ln.sa = [[[0.0; W]; D]; D];
        }
        if XS {
            ln.sx = [[0.0; W]; D];
        }
        let mut sums = Sums {
            acc: [0.0; D],
            de: 0.0,
            mu: 0.0,
            acc_wall: [0.0; D],
            acc_wall_av: [0.0; D],
            grad_v: [[0.0; D]; D],
            drho: 0.0,
            xsph_dv: [0.0; D],
        };
        #[cfg(target_arch = "x86_64")]
        if cubic_wide {
            let list = nl.of(i);
            let largest = list.iter().copied().max().unwrap_or(0) as usize;
            assert!(
                list.is_empty() || largest < src.bound,
                "pass 2: neighbour index {largest} beyond the particle arrays ({})",
                src.bound
            );
            // SAFETY: AVX-512 and 9 x bound < 2^31 (cubic_wide); every index below the bound.
            let out = unsafe {
                super::momentum_energy_avx512::cubic_pairs::<D, GC, STR>(
                    &own, &src, list, &k, visc.eta, visc.alpha, visc.beta, split,
                )
            };
            let mut acc_total = [0.0; D];
            for a in 0..D {
                acc_total[a] = out.sacc[a].iter().sum();
            }
            sums.acc = acc_total;
            sums.de = out.sde.iter().sum();
            sums.mu = out.mu_max;
            sums.acc_wall = out.acc_wall;
            sums.acc_wall_av = out.acc_wall_av;
            return sums;
        }
        for chunk in nl.of(i).chunks(CHUNK) {
            let len = chunk.len();
            lane_arithmetic_isa::<D, GC, STR, KIN, XS>(&own, &src, chunk, ln, &k, visc.eta);
            if let Some((_, n_exp)) = prm.artificial_stress {
                // The artificial stress (Monaghan 2000; Gray et al. 2001) adds
                // m_j f^n (R_i + R_j) G, f = W(r)/W(dp): a power, left out of the lanes.
                for (q, &j) in chunk.iter().enumerate() {
                    let j = j as usize;
                    let hij = ln.h[q];
                    let dp = hij / prm.h_factor;
                    let f = (k.w(ln.r[q], hij) / k.w(dp, hij)).powf(n_exp);
                    let (ri, rj) = (&art[i], &art[j]);
                    for a in 0..D {
                        let mut t = 0.0;
                        for b in 0..D {
                            t += (ri[a][b] + rj[a][b]) * ln.g[b][q];
                        }
                        ln.acc[a][q] += p.mass[j] * f * t;
                    }
                }
            }
            accumulate_isa::<D>(ln, len);
            max_mu = max_mu.max(ln.mu_max);
            if split != usize::MAX {
                for (q, &j) in chunk.iter().enumerate() {
                    if j as usize >= split {
                        for a in 0..D {
                            acc_wall[a] += ln.acc[a][q];
                            acc_wall_av[a] -= ln.m[q] * ln.pi[q] * ln.g[a][q];
                        }
                    }
                }
            }
        }
        for a in 0..D {
            acc_total[a] = ln.sacc[a].iter().sum();
        }
        sums.acc = acc_total;
        sums.de = ln.sde.iter().sum();
        sums.mu = max_mu;
        sums.acc_wall = acc_wall;
        sums.acc_wall_av = acc_wall_av;
        if KIN {
            // As `kinematics` finishes its sums without the correction: grad v = -A,
            // d rho/dt = -rho tr(grad v), XSPH scaled by its factor.
            let mut div = 0.0;
            for a in 0..D {
                for b in 0..D {
                    sums.grad_v[a][b] = -ln.sa[a][b].iter().sum::<f64>();
                }
                div += sums.grad_v[a][a];
            }
            sums.drho = -rhoi * div;
            if XS {
                for a in 0..D {
                    sums.xsph_dv[a] = prm.xsph * ln.sx[a].iter().sum::<f64>();
                }
            }
        }
        sums
    };
    // Written in place (no per-step result buffer); one set of lanes per rayon job.
    let init = || {
        let mut ln = Pooled::take(|| Lanes::<D>::new(visc.alpha, visc.beta));
        // The lanes the gather leaves alone without the viscosity switch; every other lane
        // is written before it is read.
        ln.alpha = [visc.alpha; CHUNK];
        ln.beta = [visc.beta; CHUNK];
        ln
    };
    let walls = split != usize::MAX;
    if walls {
        rates.acc_wall.resize(n, [0.0; D]);
        rates.acc_wall_av.resize(n, [0.0; D]);
    }
    if KIN {
        // Every buffer the fused passes write, the optional ones only with their option.
        let (aw, av): (&mut [[f64; D]], &mut [[f64; D]]) = if walls {
            (&mut rates.acc_wall[..n], &mut rates.acc_wall_av[..n])
        } else {
            (&mut [], &mut [])
        };
        let xsph: &mut [[f64; D]] = if XS { &mut rates.xsph_dv[..n] } else { &mut [] };
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .zip(rates.drho[..n].par_iter_mut())
            .zip(rates.grad_v[..n].par_iter_mut())
            .zip(super::kinematics::optional(xsph, n))
            .zip(super::kinematics::optional(aw, n))
            .zip(super::kinematics::optional(av, n))
            .enumerate()
            .for_each_init(
                init,
                |ln, (i, (((((((a, de), mu), dr), g), x), aw), av))| {
                    let r = one(ln, i);
                    (*a, *de, *mu, *dr, *g) = (r.acc, r.de, r.mu, r.drho, r.grad_v);
                    if let Some(x) = x {
                        *x = r.xsph_dv;
                    }
                    if let (Some(aw), Some(av)) = (aw, av) {
                        (*aw, *av) = (r.acc_wall, r.acc_wall_av);
                    }
                },
            );
    } else if walls {
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .zip(rates.acc_wall[..n].par_iter_mut())
            .zip(rates.acc_wall_av[..n].par_iter_mut())
            .enumerate()
            .for_each_init(init, |ln, (i, ((((a, de), mu), aw), av))| {
                let r = one(ln, i);
                (*a, *de, *mu, *aw, *av) = (r.acc, r.de, r.mu, r.acc_wall, r.acc_wall_av);
            });
    } else {
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .enumerate()
            .for_each_init(init, |ln, (i, ((a, de), mu))| {
                let r = one(ln, i);
                (*a, *de, *mu) = (r.acc, r.de, r.mu);
            });
    }
    rates.neighbour_scalars = buffer;
}

/// The in-plane D x D block of sigma = -p I + S, S stored as [xx, yy, zz, xy, yz, zx].
#[inline(always)]
pub fn stress_block<const D: usize>(pressure: f64, s: &[f64; 6]) -> [[f64; D]; D] {
    let mut m = crate::math::sym_matrix::<D>(s);
    for a in 0..D {
        m[a][a] = s[a] - pressure;
    }
    m
}
