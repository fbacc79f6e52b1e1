//! Pass 1: correction matrix, density rate, velocity gradient, XSPH.

use super::momentum_energy::CHUNK;
use super::{Rates, SphParams};
use crate::kernel::Kernel;
use crate::math::{identity, invert, Matrix};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use crate::simd::isa::{lane_dispatch, LANES};
use crate::simd::scratch::Pooled;
use rayon::iter::Either;
use rayon::prelude::*;

/// One particle's pass-1 results.
struct Kin<const D: usize> {
    correction: Matrix<D>,
    drho: f64,
    rho_sum: f64,
    grad_v: Matrix<D>,
    xsph_dv: [f64; D],
}

/// Compute, for every owned particle i (docs/theory.md section 2):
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
/// - XSPH: dx_i/dt = v_i + xsph sum_j (m_j / rhobar_ij) (v_j - v_i) W_ij (Monaghan 1989);
/// - with `density_diffusion` = delta > 0, the density diffusion of Molteni & Colagrossi
///   (2009), the delta-SPH term: d rho_i/dt += 2 delta h_i c_i sum_j V_j (rho_i - rho_j)
///   (dW/dr)_ij / r_ij over the neighbours of i's own material. It is the SPH Laplacian of
///   rho, so it smooths the high-frequency pressure noise of a weakly compressible fluid
///   (at a wall, say) without the momentum dissipation of the artificial viscosity; a
///   mirror image has its particle's density, so nothing diffuses through a wall.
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
    let gc = prm.gradient_correction;
    // One loop over the neighbours: every result is linear in the kernel gradient, so the
    // raw sums M = -sum V x_ij (x) g and A = sum V v_ij (x) g are gathered together and the
    // correction is applied to A afterwards: grad v = -A L^T and
    // d rho/dt = rho sum V v_ij . L g = -rho tr(grad v). (Applying L pair by pair needs M
    // first, so a second loop over the neighbours.)
    // The kernel sums (summation density, XSPH) only when one of them is on.
    let ws = prm.summation_density || prm.xsph != 0.0;
    // Density diffusion takes the lane loops (it needs the neighbours' material).
    let dd = prm.density_diffusion > 0.0;
    let bound =
        p.x.len()
            .min(p.v.len())
            .min(p.h.len())
            .min(p.mass.len())
            .min(p.rho.len());
    // The cubic spline in 2D and 3D on AVX-512: the pair loop in registers (see
    // `kinematics_avx512`; the same bits). Its gathers take i32 offsets.
    let cubic_wide = !dd && super::cubic_avx512(&k, D) && D * bound < i32::MAX as usize;
    let mut buffer = std::mem::take(&mut rates.neighbour_scalars);
    let rec = super::pack_scalars(p, bound, !cubic_wide, &mut buffer);
    let src = Src {
        x: &p.x,
        v: &p.v,
        h: &p.h,
        m: &p.mass,
        rho: &p.rho,
        material: dd.then_some(p.material.as_slice()),
        rec,
        bound,
    };
    let one = |ln: &mut Lanes<D>, i: usize| -> Kin<D> {
        let xi = p.x[i];
        let vi = p.v[i];
        let hi = p.h[i];
        let mut m = [[0.0; D]; D];
        let mut a_sum = [[0.0; D]; D];
        let mut rho_sum = if prm.summation_density {
            p.mass[i] * k.w(0.0, hi)
        } else {
            0.0
        };
        // Only the sums this run reads (each is read, and written, only with its option).
        ln.sa = [[[0.0; W]; D]; D];
        if gc {
            ln.sm = [[[0.0; W]; D]; D];
        }
        if ws {
            ln.ss = [0.0; W];
            ln.sx = [[0.0; W]; D];
        }
        if dd {
            ln.sd = [0.0; W];
        }
        let own = Own {
            x: xi,
            v: vi,
            h: hi,
            rho: p.rho[i],
            material: p.material[i],
        };
        if cubic_wide {
            let list = nl.of(i);
            let largest = list.iter().copied().max().unwrap_or(0) as usize;
            assert!(
                list.is_empty() || largest < src.bound,
                "neighbour index out of range"
            );
            let (sa, sm, ss, sx) = (&mut ln.sa, &mut ln.sm, &mut ln.ss, &mut ln.sx);
            // SAFETY: AVX-512 and D x bound < 2^31 (cubic_wide); every index below the bound.
            #[cfg(target_arch = "x86_64")]
            unsafe {
                use super::kinematics_avx512::cubic_pairs;
                match (gc, ws) {
                    (false, false) => {
                        cubic_pairs::<D, false, false>(&own, &src, list, &k, sa, sm, ss, sx)
                    }
                    (false, true) => {
                        cubic_pairs::<D, false, true>(&own, &src, list, &k, sa, sm, ss, sx)
                    }
                    (true, false) => {
                        cubic_pairs::<D, true, false>(&own, &src, list, &k, sa, sm, ss, sx)
                    }
                    (true, true) => {
                        cubic_pairs::<D, true, true>(&own, &src, list, &k, sa, sm, ss, sx)
                    }
                }
            }
        }
        for chunk in nl.of(i).chunks(CHUNK).filter(|_| !cubic_wide) {
            // Gather the chunk into lanes, then the kernel of every pair in one vectorised
            // loop, then the sums lane by lane.
            match (gc, ws) {
                (false, false) => kernel_lanes_isa::<D, false, false>(ln, &own, &src, chunk, &k),
                (false, true) => kernel_lanes_isa::<D, false, true>(ln, &own, &src, chunk, &k),
                (true, false) => kernel_lanes_isa::<D, true, false>(ln, &own, &src, chunk, &k),
                (true, true) => kernel_lanes_isa::<D, true, true>(ln, &own, &src, chunk, &k),
            }
        }
        let mut xsph_dv = [0.0; D];
        if ws {
            if prm.summation_density {
                rho_sum += ln.ss.iter().sum::<f64>();
            }
            for a in 0..D {
                xsph_dv[a] = prm.xsph * ln.sx[a].iter().sum::<f64>();
            }
        }
        // The lanes' partial sums, in lane order.
        for a in 0..D {
            for b in 0..D {
                a_sum[a][b] = ln.sa[a][b].iter().sum();
                if gc && b >= a {
                    m[a][b] = ln.sm[a][b].iter().sum();
                    m[b][a] = m[a][b];
                }
            }
        }
        let (l, grad_v, mut drho) = finish(&a_sum, gc.then_some(&m), p.rho[i]);
        if dd {
            let lap: f64 = ln.sd.iter().sum();
            drho += 2.0 * prm.density_diffusion * hi * p.sound_speed[i] * lap;
        }
        Kin {
            correction: l,
            drho,
            rho_sum,
            grad_v,
            xsph_dv,
        }
    };
    // Written in place (no per-step result buffer); the correction, summation density and
    // XSPH buffers are empty when their option is off (memory: 80 B per particle in 3D).
    rates.drho[..n]
        .par_iter_mut()
        .zip(rates.grad_v[..n].par_iter_mut())
        .zip(optional(&mut rates.half_correction, n))
        .zip(optional(&mut rates.rho_sum, n))
        .zip(optional(&mut rates.xsph_dv, n))
        .enumerate()
        .for_each_init(
            // Every lane is written before it is read, so a reused buffer needs no reset.
            || Pooled::take(Lanes::<D>::new),
            |ln, (i, ((((d, g), c), rs), x))| {
                let r = one(ln, i);
                *d = r.drho;
                *g = r.grad_v;
                if let Some(c) = c {
                    // (Halved exactly: see `Rates::half_correction`.)
                    *c = crate::math::sym_of(&r.correction).map(|x| 0.5 * x);
                }
                if let Some(rs) = rs {
                    *rs = r.rho_sum;
                }
                if let Some(x) = x {
                    *x = r.xsph_dv;
                }
            },
        );
    rates.neighbour_scalars = buffer;
}

/// Pass 1's results of particle i from its sums A = sum V_j v_ij (x) G and, with the
/// correction, M = -sum V_j x_ij (x) G: L_i = M^-T (I where M is singular, or without M),
/// grad v = -A L^T and d rho/dt = -rho_i tr(grad v).
pub(super) fn finish<const D: usize>(
    a_sum: &Matrix<D>,
    m: Option<&Matrix<D>>,
    rho: f64,
) -> (Matrix<D>, Matrix<D>, f64) {
    let mut l = identity::<D>();
    if let Some(inv) = m.and_then(invert) {
        for a in 0..D {
            for b in 0..D {
                l[a][b] = inv[b][a];
            }
        }
    }
    let mut grad_v = [[0.0; D]; D];
    for a in 0..D {
        for b in 0..D {
            grad_v[a][b] = if m.is_some() {
                let mut s = 0.0;
                for c in 0..D {
                    s += a_sum[a][c] * l[b][c];
                }
                -s
            } else {
                -a_sum[a][b]
            };
        }
    }
    let mut div = 0.0;
    for a in 0..D {
        div += grad_v[a][a];
    }
    (l, grad_v, -rho * div)
}

/// x_ij = x_i - x_j and v_ij = v_i - v_j of the neighbours `idx` (at most CHUNK) into
/// lanes, for both passes' gathers: whole groups of four as vectors where AVX2 is at hand
/// (`gather_avx2::differences`, the same values), the rest one by one.
///
/// # Safety
/// Every index of `idx` is below the length of `x` and `v`; `largest` is the largest.
#[inline(always)]
pub(super) unsafe fn differences<const D: usize>(
    xi: [f64; D],
    vi: [f64; D],
    x: &[[f64; D]],
    v: &[[f64; D]],
    idx: &[u32],
    largest: usize,
    out: (&mut [[f64; CHUNK]; D], &mut [[f64; CHUNK]; D]),
) {
    let (dx, dv) = out;
    let len = idx.len().min(CHUNK);
    #[cfg(target_arch = "x86_64")]
    let moved = if len > 0 && crate::simd::isa::isa() != crate::simd::isa::Isa::Baseline {
        // SAFETY: AVX2 (the instruction set in use has it); the caller's bounds.
        crate::simd::gather_avx2::differences::<D>(
            idx,
            largest,
            &xi,
            &vi,
            x,
            v,
            (&mut *dx, &mut *dv),
        )
    } else {
        0
    };
    #[cfg(not(target_arch = "x86_64"))]
    let moved = {
        let _ = largest;
        0
    };
    for q in moved..len {
        let j = *idx.get_unchecked(q) as usize;
        let (xj, vj) = (x.get_unchecked(j), v.get_unchecked(j));
        for a in 0..D {
            dx[a][q] = xi[a] - xj[a];
            dv[a][q] = vi[a] - vj[a];
        }
    }
}

/// What pass 1 needs of particle i itself.
pub(super) struct Own<const D: usize> {
    pub x: [f64; D],
    pub v: [f64; D],
    pub h: f64,
    pub rho: f64,
    pub material: u16,
}

/// The particle arrays pass 1 reads of the neighbours.
pub(super) struct Src<'a, const D: usize> {
    pub x: &'a [[f64; D]],
    pub v: &'a [[f64; D]],
    pub h: &'a [f64],
    pub m: &'a [f64],
    pub rho: &'a [f64],
    /// Every particle's material, with density diffusion only (not in `bound`: read checked).
    pub material: Option<&'a [u16]>,
    /// [h, c, rho, m] of every particle side by side (`Rates::neighbour_scalars`), or
    /// empty where the gather reads the arrays above.
    pub rec: &'a [[f64; 4]],
    /// The shortest of the slices above.
    pub bound: usize,
}

/// One chunk of neighbours in lanes: x_ij, v_ij, h_ij, m_j and rho_j gathered, then W_ij,
/// the gradient factor f = (dW/dr)/r and V_j f with V_j = m_j / rho_j.
struct Lanes<const D: usize> {
    x: [[f64; CHUNK]; D],
    v: [[f64; CHUNK]; D],
    h: [f64; CHUNK],
    m: [f64; CHUNK],
    rho: [f64; CHUNK],
    /// 1/h_ij, 1/r, 1/rho_j and 1/rhobar_ij (the last only with the kernel sums).
    inv_h: [f64; CHUNK],
    inv_r: [f64; CHUNK],
    inv_rho: [f64; CHUNK],
    inv_rho_bar: [f64; CHUNK],
    r: [f64; CHUNK],
    w: [f64; CHUNK],
    f: [f64; CHUNK],
    vf: [f64; CHUNK],
    /// Partial sums of A = sum V v_ij (x) g and of M = -sum V x_ij (x) g (M symmetric: the
    /// upper triangle), lane by lane.
    sa: [[[f64; W]; D]; D],
    sm: [[[f64; W]; D]; D],
    /// Partial sums of sum m_j W_ij and of -sum m_j / rhobar_ij W_ij v_ij (summation
    /// density and XSPH), lane by lane.
    ss: [f64; W],
    sx: [[f64; W]; D],
    /// Density diffusion: V_j (rho_i - rho_j) f over the pairs of one material (0 for the
    /// others), and its partial sums.
    dd: [f64; CHUNK],
    sd: [f64; W],
}

/// The partial sums, lane by lane (see `LANES`).
const W: usize = LANES;

impl<const D: usize> Lanes<D> {
    fn new() -> Box<Self> {
        let z = [0.0; CHUNK];
        Box::new(Lanes {
            x: [z; D],
            v: [z; D],
            h: z,
            m: z,
            rho: z,
            inv_h: z,
            inv_r: z,
            inv_rho: z,
            inv_rho_bar: z,
            r: z,
            w: z,
            f: z,
            vf: z,
            sa: [[[0.0; W]; D]; D],
            sm: [[[0.0; W]; D]; D],
            ss: [0.0; W],
            sx: [[0.0; W]; D],
            dd: z,
            sd: [0.0; W],
        })
    }
}

/// Gather the neighbours `idx` of particle `o` (the first CHUNK), then the kernel of their
/// pairs and the pairs' share of A and M (and, with WS, of the kernel sums), branch-free
/// over contiguous lanes (vectorised).
#[inline(always)]
fn kernel_lanes<const D: usize, const GC: bool, const WS: bool>(
    ln: &mut Lanes<D>,
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    k: &Kernel,
) {
    let len = idx.len().min(CHUNK);
    let idx = &idx[..len];
    let largest = idx.iter().copied().max().unwrap_or(0) as usize;
    assert!(
        len == 0 || largest < src.bound,
        "neighbour index out of range"
    );
    // SAFETY: every index below src.bound (checked above), the length of x and v.
    unsafe { differences(o.x, o.v, src.x, src.v, idx, largest, (&mut ln.x, &mut ln.v)) };
    // h, m and rho of whole groups of four from the packed records where they are built
    // (AVX2: `gather_avx2::scalars_pass1`, the same values), the rest one by one.
    #[cfg(target_arch = "x86_64")]
    let packed = if src.rec.is_empty() {
        0
    } else {
        // SAFETY: AVX2 (the records are built only then); indices below src.bound, which
        // is the records' length.
        unsafe {
            let out = (&mut ln.h, &mut ln.m, &mut ln.rho);
            crate::simd::gather_avx2::scalars_pass1(idx, src.rec, o.h, out)
        }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let packed = 0;
    for (q, &j) in idx.iter().enumerate().skip(packed) {
        let j = j as usize;
        // SAFETY: j <= largest < src.bound, the length of every slice read here.
        unsafe {
            ln.h[q] = 0.5 * (o.h + *src.h.get_unchecked(j));
            ln.m[q] = *src.m.get_unchecked(j);
            ln.rho[q] = *src.rho.get_unchecked(j);
        }
    }
    for q in 0..len {
        let mut r2 = 0.0;
        for a in 0..D {
            r2 += ln.x[a][q] * ln.x[a][q];
        }
        let r = r2.sqrt();
        ln.r[q] = r;
        // 1/h_ij, 1/r, 1/rho_j (and, with WS, 1/rhobar) from one division.
        let [inv_h, inv_r, inv_rho, inv_rho_bar] =
            super::pair::pass1_reciprocals::<f64, WS>(r, ln.h[q], o.rho, ln.rho[q]);
        ln.inv_h[q] = inv_h;
        ln.inv_r[q] = inv_r;
        ln.inv_rho[q] = inv_rho;
        ln.inv_rho_bar[q] = inv_rho_bar;
    }
    k.w_and_grad_over_r_lanes(
        &ln.r[..len],
        &ln.inv_h[..len],
        &ln.inv_r[..len],
        &mut ln.w[..len],
        &mut ln.f[..len],
        crate::kernel::GradOrder::Pass1,
    );
    for q in 0..len {
        ln.vf[q] = ln.m[q] * ln.inv_rho[q] * ln.f[q];
    }
    // Pad to whole lanes with pairs that add nothing.
    let end = len.div_ceil(W) * W;
    if let Some(mat) = src.material {
        for (q, &j) in idx.iter().enumerate() {
            let same = mat.get(j as usize) == Some(&o.material);
            ln.dd[q] = if same {
                ln.vf[q] * (o.rho - ln.rho[q])
            } else {
                0.0
            };
        }
        ln.dd[len..end].fill(0.0);
        let mut sd = ln.sd;
        for blk in (0..end).step_by(W) {
            for l in 0..W {
                sd[l] += ln.dd[blk + l];
            }
        }
        ln.sd = sd;
    }
    if WS {
        // Reuse r for m_j W and f for m_j / rhobar W.
        for q in 0..len {
            let mw = ln.m[q] * ln.w[q];
            ln.r[q] = mw;
            ln.f[q] = ln.m[q] * ln.inv_rho_bar[q] * ln.w[q];
        }
    }
    for q in len..end {
        ln.vf[q] = 0.0;
        ln.r[q] = 0.0;
        ln.f[q] = 0.0;
        for a in 0..D {
            ln.x[a][q] = 0.0;
            ln.v[a][q] = 0.0;
        }
    }
    if WS {
        let (mut ss, mut sx) = (ln.ss, ln.sx);
        for blk in (0..end).step_by(W) {
            for l in 0..W {
                let q = blk + l;
                ss[l] += ln.r[q];
                for a in 0..D {
                    sx[a][l] -= ln.f[q] * ln.v[a][q];
                }
            }
        }
        (ln.ss, ln.sx) = (ss, sx);
    }
    super::pair::pass1_sums::<f64, D, W, CHUNK, GC>(
        &mut ln.sa, &mut ln.sm, &ln.vf, &ln.x, &ln.v, end,
    );
}

lane_dispatch! {
    fn kernel_lanes_isa<const D: usize, const GC: bool, const WS: bool>(
        ln: &mut Lanes<D>,
        o: &Own<D>,
        src: &Src<D>,
        idx: &[u32],
        k: &Kernel,
    ) => kernel_lanes
}

/// The first n entries of `v` one by one, or n times None when `v` is empty (an option
/// that is off keeps no buffer).
pub(super) fn optional<T: Send>(
    v: &mut [T],
    n: usize,
) -> impl IndexedParallelIterator<Item = Option<&mut T>> {
    if v.len() >= n {
        Either::Left(v[..n].par_iter_mut().map(Some))
    } else {
        Either::Right(rayon::iter::repeat_n((), n).map(|_| None))
    }
}
