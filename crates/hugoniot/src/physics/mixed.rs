//! Both pair passes in single precision: `[sph] precision = "mixed"`.
//!
//! Every pair's arithmetic (distance, reciprocals, kernel gradient, correction, stress,
//! viscosity) runs in f32, eight pairs to an AVX2 register where the f64 passes fit four;
//! everything else stays in f64: the particle state, the integration, the constitutive
//! update, the differences x_i - x_j and v_i - v_j (formed in f64, then rounded, so that
//! a pair's offset keeps its precision wherever the bodies sit), and the last additions of
//! a particle's sums (pair q of its list goes into the f32 partial sum q mod W, which
//! holds an eighth of its pairs, and the W partial sums are added in f64).
//!
//! What a neighbour contributes to pass 2 sits in one 64-byte row of 16 f32 (`Row`): the
//! stress sigma_j (or p_j without strength), L_j / 2, h_j, c_j, rho_j and m_j (x_j and
//! v_j read from the particles); pass 1 reads one 64-byte line (`Line`: x_j and v_j in
//! f64, h_j, c_j, rho_j, m_j in f32). Both are packed before their pass into the passes'
//! shared scratch buffer (`Rates::neighbour_scalars`, which the f64 passes use for their
//! records). On AVX2 eight neighbours' rows (four lines) are read as whole vectors and
//! transposed into lanes (`transpose_rows`, `transpose_lines`): a sixth of the loads and
//! stores of a gather value by value, which is what bounds the f64 passes (see
//! docs/performance.md and docs/decisions.md). The lane loops run over whole vectors
//! (`padded`).
//!
//! The pair force is still exactly antisymmetric: x_ij, v_ij and every pair factor
//! ((h_i + h_j)/2, rho_i rho_j, sigma_i + sigma_j, L_i/2 + L_j/2) round the same way for
//! (i, j) and (j, i), so momentum is conserved to the round-off of the f32 partial sums.
//! The results differ from the f64 passes' by that round-off (a few 1e-7 of a pair force);
//! the bits do not depend on the thread count or the instruction set (IEEE f32 arithmetic
//! element by element, no fused multiply-add, fixed-order sums, and denormals flushed to
//! zero on every thread alike: `FlushDenormals`).
//!
//! Left to the f64 passes (the scenario parser refuses them with `precision = "mixed"`):
//! kernels other than the cubic spline, summation density, XSPH, the artificial stress,
//! density diffusion and the viscosity switch.

use super::momentum_energy::{stress_block, CHUNK};
use super::{pair, Rates, SphParams};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use crate::simd::denormals::FlushDenormals;
use crate::simd::isa::lane_dispatch;
use crate::simd::scratch::Pooled;
use rayon::prelude::*;

type T = f32;

/// A neighbour's row: sigma_j as [xx, yy, zz, xy, yz, zx] (p_j in entry 0 without
/// strength), L_j / 2 in the same layout, then h_j, c_j, rho_j and m_j.
type Row = [T; 16];
const SIG: usize = 0;
const COR: usize = 6;
const H: usize = 12;
const C: usize = 13;
const RHO: usize = 14;
const M: usize = 15;

/// What pass 1 reads of a neighbour, in one 64-byte cache line: x_j and v_j in f64 (slots
/// 0..D and D..2D), then h_j and c_j as a pair of f32 in slot 2D, rho_j and m_j in slot
/// 2D + 1 (`pair`; the rest unused). Read from one line where x, v and the scalars took
/// three (and the 24-byte x and v split a cache line every third load), pass 1's gather
/// took a fifth of the time it took.
type Line = [f64; 8];

/// The lanes of the fixed-order partial sums: pair q of a chunk goes into sum q mod W.
/// 8 f32 fill one AVX2 register. (16, two registers, was 10% slower on impact-3d: twice
/// the partial sums to clear and add a particle, and a chunk padded to a multiple of 16.)
const W: usize = 8;

const _: () = assert!(CHUNK.is_multiple_of(W) && W == 8);

/// `len` lanes rounded up to whole vectors (W). The lane loops run over all of them: a
/// scalar loop for the last len mod 8 pairs took 13% of the pair terms' time. The lanes
/// past `len` hold what earlier chunks left there (finite, or zero at first), and what the
/// loops make of them (maybe inf or NaN) is cleared before anything is summed.
#[inline(always)]
fn padded(len: usize) -> usize {
    (len + W - 1) & !(W - 1)
}

/// One value's lanes of a chunk of neighbours.
type Lane = [T; CHUNK];

/// Why `precision = "mixed"` cannot run with these settings: the `[sph]` key that asks for
/// what the single-precision passes do not have, and what to do, or None.
pub fn unsupported(sph: &crate::scenario::SphConfig) -> Option<(&'static str, &'static str)> {
    use crate::scenario::KernelKind;
    use crate::scenario::{DensityMethod, ViscositySwitch};
    if sph.kernel != KernelKind::CubicSpline {
        Some((
            "kernel",
            "the single-precision passes have the cubic spline only",
        ))
    } else if sph.density != DensityMethod::Continuity {
        Some((
            "density",
            "the single-precision passes integrate the continuity equation only",
        ))
    } else if sph.xsph != 0.0 {
        Some(("xsph", "the single-precision passes have no XSPH"))
    } else if sph.artificial_stress.is_some() {
        Some((
            "artificial_stress",
            "the single-precision passes have no artificial stress",
        ))
    } else if sph.density_diffusion != 0.0 {
        Some((
            "density_diffusion",
            "the single-precision passes have no density diffusion",
        ))
    } else if sph.viscosity.switch != ViscositySwitch::None {
        Some((
            "viscosity.switch",
            "the single-precision passes have a constant alpha only",
        ))
    } else {
        None
    }
}

/// The settings the single-precision passes have (`unsupported` refuses the others in the
/// scenario; a caller that builds `SphParams` itself gets this panic, not a run that
/// silently leaves out, say, its summation density).
fn check_supported(prm: &SphParams) {
    assert!(
        prm.kernel.kind == crate::scenario::KernelKind::CubicSpline
            && !prm.summation_density
            && prm.xsph == 0.0
            && prm.artificial_stress.is_none()
            && prm.density_diffusion == 0.0,
        "the single-precision passes run the cubic spline with continuity density, without \
         XSPH, artificial stress or density diffusion (see `mixed::unsupported`)"
    );
}

/// The rows of the first `n` particles in `buf`, 64-byte aligned (a row is one cache line).
fn rows_of(buf: &mut Vec<f64>, n: usize) -> &mut [Row] {
    const F64S: usize = std::mem::size_of::<Row>() / 8;
    buf.resize(F64S * (n + 1), 0.0);
    let skip = buf.as_ptr().align_offset(64).min(F64S);
    bytemuck::cast_slice_mut(&mut buf[skip..skip + F64S * n])
}

/// The lines of the first `n` particles in `buf` (in the rows' space).
fn lines_of(buf: &mut Vec<f64>, n: usize) -> &mut [Line] {
    bytemuck::cast_slice_mut(rows_of(buf, n))
}

/// h, c, rho and m of particle j (a row's entries H..M).
#[inline(always)]
fn scalars_of<const D: usize>(p: &Particles<D>, j: usize) -> [T; 4] {
    [
        p.h[j] as T,
        p.sound_speed[j] as T,
        p.rho[j] as T,
        p.mass[j] as T,
    ]
}

/// Two f32 in one f64 slot, a first (the low half), b second: their bits, never used as
/// an f64 value.
#[inline(always)]
fn pair(a: T, b: T) -> f64 {
    f64::from_bits(a.to_bits() as u64 | (b.to_bits() as u64) << 32)
}

/// The two f32 of a `pair`.
#[inline(always)]
fn unpair(x: f64) -> [T; 2] {
    let u = x.to_bits();
    [T::from_bits(u as u32), T::from_bits((u >> 32) as u32)]
}

/// Every particle's line (what pass 1 reads).
fn pack_lines<const D: usize>(p: &Particles<D>, lines: &mut [Line]) {
    assert!(2 * D + 2 <= 8);
    lines
        .par_iter_mut()
        .with_min_len(4096)
        .enumerate()
        .for_each(|(j, l)| {
            l[..D].copy_from_slice(&p.x[j]);
            l[D..2 * D].copy_from_slice(&p.v[j]);
            let [h, c, rho, m] = scalars_of(p, j);
            l[2 * D] = pair(h, c);
            l[2 * D + 1] = pair(rho, m);
        });
}

/// Every entry of every row (what pass 2 reads), in one sweep: the scalars, the stress
/// with STR (else p_j), L_j / 2 with GC (else left as it is: not read).
fn pack_rows<const D: usize, const GC: bool, const STR: bool>(
    p: &Particles<D>,
    half_correction: &[crate::math::Sym],
    rows: &mut [Row],
) {
    let n = rows.len();
    let pr = &p.pressure[..n];
    let s = if STR { &p.stress_dev[..n] } else { &[] };
    let l = if GC { &half_correction[..n] } else { &[] };
    rows.par_iter_mut()
        .with_min_len(4096)
        .enumerate()
        .for_each(|(j, r)| {
            r[H..].copy_from_slice(&scalars_of(p, j));
            if STR {
                for c in 0..6 {
                    r[SIG + c] = (if c < 3 { s[j][c] - pr[j] } else { s[j][c] }) as T;
                }
            } else {
                r[SIG] = pr[j] as T;
            }
            if GC {
                for c in 0..6 {
                    r[COR + c] = l[j][c] as T;
                }
            }
        });
}

/// Eight neighbours' rows at a time turned into lanes: `out[c][q]` = entry c of the row of
/// neighbour `idx[q]`, for every neighbour of `idx` (at most CHUNK): the last group of
/// eight is filled up with the last neighbour's row (lanes the caller discards; a scalar
/// loop for the rest took 4% of pass 2). Returns how many it did.
///
/// # Safety
/// The CPU has AVX2; every index of `idx` is below `rows.len()`. (The loads do not need
/// the rows' alignment; `rows_of` aligns them to a cache line for speed.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn transpose_rows(idx: &[u32], rows: &[Row], out: &mut [Lane; 16]) -> usize {
    use std::arch::x86_64::*;
    const { assert!(CHUNK.is_multiple_of(8)) };
    let n = idx.len().min(CHUNK);
    let base = rows.as_ptr() as *const T;
    for q in (0..n.div_ceil(8) * 8).step_by(8) {
        for half in 0..2 {
            let r: [__m256; 8] = std::array::from_fn(|k| {
                let j = *idx.get_unchecked((q + k).min(n - 1)) as usize;
                _mm256_loadu_ps(base.add(16 * j + 8 * half))
            });
            // The 8 x 8 transpose: pairs, then quads, then the two 128-bit halves.
            let t: [__m256; 8] = std::array::from_fn(|k| {
                let (a, b) = (r[2 * (k / 2)], r[2 * (k / 2) + 1]);
                if k % 2 == 0 {
                    _mm256_unpacklo_ps(a, b)
                } else {
                    _mm256_unpackhi_ps(a, b)
                }
            });
            let u = [
                _mm256_shuffle_ps::<0x44>(t[0], t[2]),
                _mm256_shuffle_ps::<0xEE>(t[0], t[2]),
                _mm256_shuffle_ps::<0x44>(t[1], t[3]),
                _mm256_shuffle_ps::<0xEE>(t[1], t[3]),
                _mm256_shuffle_ps::<0x44>(t[4], t[6]),
                _mm256_shuffle_ps::<0xEE>(t[4], t[6]),
                _mm256_shuffle_ps::<0x44>(t[5], t[7]),
                _mm256_shuffle_ps::<0xEE>(t[5], t[7]),
            ];
            for c in 0..4 {
                let lo = _mm256_permute2f128_ps::<0x20>(u[c], u[c + 4]);
                let hi = _mm256_permute2f128_ps::<0x31>(u[c], u[c + 4]);
                _mm256_storeu_ps(out[8 * half + c].as_mut_ptr().add(q), lo);
                _mm256_storeu_ps(out[8 * half + c + 4].as_mut_ptr().add(q), hi);
            }
        }
    }
    n
}

/// The rows of the neighbours `idx` (at most CHUNK) into lanes `out[c]`: by transposes
/// where AVX2 is at hand, else one by one.
///
/// # Safety
/// Every index of `idx` is below `rows.len()`.
#[inline(always)]
unsafe fn row_lanes(idx: &[u32], rows: &[Row], out: &mut [Lane; 16]) {
    let len = idx.len().min(CHUNK);
    #[cfg(target_arch = "x86_64")]
    let done = if crate::simd::isa::isa() == crate::simd::isa::Isa::Baseline {
        0
    } else {
        // SAFETY: AVX2 (the instruction set in use has it); the caller's bounds.
        transpose_rows(idx, rows, out)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let done = 0;
    for q in done..len {
        let row = rows.get_unchecked(*idx.get_unchecked(q) as usize);
        for c in 0..16 {
            out[c][q] = row[c];
        }
    }
}

/// Pass 1's lanes of the neighbours `idx` (at most CHUNK) from their lines: x_ij and v_ij
/// (formed in f64 and rounded) into `dx` and `dv`, h, c, rho and m into `out[H..]`, after
/// one check of the largest index; returns how many. By 4 x 4 transposes of the lines'
/// two halves where AVX2 is at hand (the same values), else one by one.
#[inline(always)]
fn line_lanes<const D: usize>(
    o: &Own<D>,
    lines: &[Line],
    idx: &[u32],
    out: (&mut [Lane; D], &mut [Lane; D], &mut [Lane; 16]),
) -> usize {
    let (idx, _) = checked_chunk(idx, lines.len(), "pass 1");
    let len = idx.len();
    let (dx, dv, s) = out;
    #[cfg(target_arch = "x86_64")]
    // SAFETY: AVX2 (the instruction set in use has it); every index below lines.len().
    let done = if crate::simd::isa::isa() == crate::simd::isa::Isa::Baseline {
        0
    } else {
        unsafe { transpose_lines::<D>(idx, lines, o, (&mut *dx, &mut *dv, &mut *s)) }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let done = 0;
    for q in done..len {
        // SAFETY: every index below lines.len() (checked above).
        let l = unsafe { lines.get_unchecked(*idx.get_unchecked(q) as usize) };
        for a in 0..D {
            dx[a][q] = (o.x[a] - l[a]) as T;
            dv[a][q] = (o.v[a] - l[D + a]) as T;
        }
        [s[H][q], s[C][q]] = unpair(l[2 * D]);
        [s[RHO][q], s[M][q]] = unpair(l[2 * D + 1]);
    }
    len
}

/// `line_lanes` on AVX2, four neighbours at a time: each line's halves (slots 0..4 and
/// 4..8) as two vectors, transposed 4 x 4 into slot lanes; for every neighbour of `idx`
/// (the last group filled up as in `transpose_rows`). Returns how many.
///
/// # Safety
/// The CPU has AVX2; every index of `idx` is below `lines.len()`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn transpose_lines<const D: usize>(
    idx: &[u32],
    lines: &[Line],
    o: &Own<D>,
    out: (&mut [Lane; D], &mut [Lane; D], &mut [Lane; 16]),
) -> usize {
    use crate::simd::gather_avx2::transpose4;
    use std::arch::x86_64::*;
    let (dx, dv, s) = out;
    let n = idx.len().min(CHUNK);
    let base = lines.as_ptr() as *const f64;
    let ox: [__m256d; D] = std::array::from_fn(|a| _mm256_set1_pd(o.x[a]));
    let ov: [__m256d; D] = std::array::from_fn(|a| _mm256_set1_pd(o.v[a]));
    // The f32 pairs' first halves into the low 128 bits, the second into the high.
    let evens_odds = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
    for q in (0..n.div_ceil(4) * 4).step_by(4) {
        let j: [usize; 4] =
            std::array::from_fn(|k| *idx.get_unchecked((q + k).min(n - 1)) as usize * 8);
        let lo = transpose4(std::array::from_fn(|k| _mm256_loadu_pd(base.add(j[k]))));
        let hi = if 2 * D + 2 > 4 {
            transpose4(std::array::from_fn(|k| _mm256_loadu_pd(base.add(j[k] + 4))))
        } else {
            [_mm256_setzero_pd(); 4]
        };
        let slot = |c: usize| if c < 4 { lo[c] } else { hi[c - 4] };
        for a in 0..D {
            let x = _mm256_cvtpd_ps(_mm256_sub_pd(ox[a], slot(a)));
            let v = _mm256_cvtpd_ps(_mm256_sub_pd(ov[a], slot(D + a)));
            _mm_storeu_ps(dx[a].as_mut_ptr().add(q), x);
            _mm_storeu_ps(dv[a].as_mut_ptr().add(q), v);
        }
        for (c, first) in [(2 * D, H), (2 * D + 1, RHO)] {
            let t = _mm256_permutevar8x32_ps(_mm256_castpd_ps(slot(c)), evens_odds);
            _mm_storeu_ps(s[first].as_mut_ptr().add(q), _mm256_castps256_ps128(t));
            _mm_storeu_ps(
                s[first + 1].as_mut_ptr().add(q),
                _mm256_extractf128_ps::<1>(t),
            );
        }
    }
    n
}

/// x_ij and v_ij of the neighbours `idx` (at most CHUNK), formed in f64 and rounded into
/// f32 lanes: whole groups of four by `gather_avx2::differences_f32` where AVX2 is at hand
/// (the same values), the rest one by one.
///
/// # Safety
/// Every index of `idx` is below the length of `x` and `v`; `largest` is the largest.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn differences<const D: usize>(
    xi: [f64; D],
    vi: [f64; D],
    x: &[[f64; D]],
    v: &[[f64; D]],
    idx: &[u32],
    largest: usize,
    out: (&mut [Lane; D], &mut [Lane; D]),
) {
    let (dx, dv) = out;
    let len = idx.len().min(CHUNK);
    #[cfg(target_arch = "x86_64")]
    let done = if len > 0 && crate::simd::isa::isa() != crate::simd::isa::Isa::Baseline {
        // SAFETY: AVX2 (the instruction set in use has it); the caller's bounds.
        crate::simd::gather_avx2::differences_f32::<D>(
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
    let done = {
        let _ = largest;
        0
    };
    for q in done..len {
        let j = *idx.get_unchecked(q) as usize;
        let (xj, vj) = (x.get_unchecked(j), v.get_unchecked(j));
        for a in 0..D {
            dx[a][q] = (xi[a] - xj[a]) as T;
            dv[a][q] = (vi[a] - vj[a]) as T;
        }
    }
}

/// The first CHUNK neighbours of `idx` and the largest of them, checked (once) to be
/// below `bound`, the length of the arrays the pass reads.
#[inline(always)]
fn checked_chunk<'a>(idx: &'a [u32], bound: usize, pass: &str) -> (&'a [u32], usize) {
    let idx = &idx[..idx.len().min(CHUNK)];
    let largest = idx.iter().fold(0u32, |m, &j| m.max(j)) as usize;
    assert!(
        idx.is_empty() || largest < bound,
        "{pass}: neighbour index {largest} beyond the particle arrays ({bound})"
    );
    (idx, largest)
}

/// Pass 2's lanes: x_ij, v_ij and the rows of the neighbours `idx` (at most CHUNK), after
/// one check of the largest index; returns how many.
#[inline(always)]
fn gather<const D: usize>(
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    out: (&mut [Lane; D], &mut [Lane; D], &mut [Lane; 16]),
) -> usize {
    let (idx, largest) = checked_chunk(idx, src.bound, "pass 2");
    let len = idx.len();
    // SAFETY: every index below src.bound, the length of x, v and the rows.
    unsafe {
        differences(o.x, o.v, src.x, src.v, idx, largest, (out.0, out.1));
        row_lanes(idx, src.rows, out.2);
    }
    len
}

/// The cubic spline's (dW/dr)/r = sigma h^-(D+1) f'(q) / r from r, 1/h and 1/r (0 at
/// r = 0), in f32 (`Kernel::grad_over_r_lanes`'s shape, branch-free).
#[inline(always)]
fn cubic_grad_over_r<const D: usize>(sigma: T, r: T, ih: T, ir: T) -> T {
    let q = r * ih;
    let t = (2.0 - q).max(0.0);
    let u = (1.0 - q).max(0.0);
    let ds = -0.75 * t * t + 3.0 * u * u;
    let ih2 = ih * ih;
    let norm = match D {
        1 => sigma * ih2,
        2 => sigma * ih2 * ih,
        _ => sigma * ih2 * ih2,
    };
    let g = norm * ds * ir;
    if r > 0.0 {
        g
    } else {
        0.0
    }
}

/// The sum of the W f32 lanes, in a fixed order and as a tree (a chain of W
/// dependent additions costs more than the pairs): lanes q and q + W/2 in f32 (two partial
/// sums of a few pairs each), then in f64.
#[inline(always)]
fn wide_sum(l: &[T; W]) -> f64 {
    let mut h = [0.0 as T; W / 2];
    for j in 0..W / 2 {
        h[j] = l[j] + l[j + W / 2];
    }
    let mut s = [0.0f64; W / 4];
    for j in 0..W / 4 {
        s[j] = h[j] as f64 + h[j + W / 4] as f64;
    }
    s[0] + s[1]
}

/// Pass 1's lanes of one chunk.
struct Lanes1<const D: usize> {
    x: [Lane; D],
    v: [Lane; D],
    row: [Lane; 16],
    /// r, 1/h_ij, 1/r and 1/rho_j.
    r: Lane,
    inv_h: Lane,
    inv_r: Lane,
    inv_rho: Lane,
    vf: Lane,
    /// Partial sums of A = sum V_j v_ij (x) g and of M = -sum V_j x_ij (x) g (upper
    /// triangle), lane by lane.
    sa: [[[T; W]; D]; D],
    sm: [[[T; W]; D]; D],
}

impl<const D: usize> Lanes1<D> {
    fn new() -> Box<Self> {
        Box::new(Lanes1 {
            x: [[0.0; CHUNK]; D],
            v: [[0.0; CHUNK]; D],
            row: [[0.0; CHUNK]; 16],
            r: [0.0; CHUNK],
            inv_h: [0.0; CHUNK],
            inv_r: [0.0; CHUNK],
            inv_rho: [0.0; CHUNK],
            vf: [0.0; CHUNK],
            sa: [[[0.0; W]; D]; D],
            sm: [[[0.0; W]; D]; D],
        })
    }
}

/// What both passes read of particle i itself.
struct Own<const D: usize> {
    x: [f64; D],
    v: [f64; D],
    h: T,
    c: T,
    rho: T,
    /// sigma_i (or p_i I without strength), and L_i / 2 (with the correction).
    sig: [[T; D]; D],
    p: T,
    l: [[T; D]; D],
}

/// The arrays pass 2 reads of the neighbours.
struct Src<'a, const D: usize> {
    x: &'a [[f64; D]],
    v: &'a [[f64; D]],
    rows: &'a [Row],
    /// The shortest of the three.
    bound: usize,
}

/// Pass 1 of one chunk: x_ij, v_ij, h, rho and m gathered, the kernel gradient, and the
/// chunk's share of A and M (the latter with GC) into the partial sums.
#[inline(always)]
fn pass1_lanes<const D: usize, const GC: bool>(
    ln: &mut Lanes1<D>,
    o: &Own<D>,
    lines: &[Line],
    idx: &[u32],
    sigma: T,
) {
    let len = line_lanes::<D>(o, lines, idx, (&mut ln.x, &mut ln.v, &mut ln.row));
    let end = padded(len);
    for q in 0..end {
        let mut r2 = 0.0;
        for a in 0..D {
            r2 += ln.x[a][q] * ln.x[a][q];
        }
        let r = r2.sqrt();
        // 1/h_ij, 1/r and 1/rho_j from one division.
        let h = 0.5 * (o.h + ln.row[H][q]);
        let [inv_h, inv_r, inv_rho, _] =
            pair::pass1_reciprocals::<T, false>(r, h, o.rho, ln.row[RHO][q]);
        ln.r[q] = r;
        ln.inv_h[q] = inv_h;
        ln.inv_r[q] = inv_r;
        ln.inv_rho[q] = inv_rho;
    }
    for q in 0..end {
        let f = cubic_grad_over_r::<D>(sigma, ln.r[q], ln.inv_h[q], ln.inv_r[q]);
        ln.vf[q] = ln.row[M][q] * ln.inv_rho[q] * f;
    }
    // (Lanes len..end computed from stale lanes above, now cleared: see `padded`.)
    for q in len..end {
        ln.vf[q] = 0.0;
        for a in 0..D {
            ln.x[a][q] = 0.0;
            ln.v[a][q] = 0.0;
        }
    }
    pair::pass1_sums::<T, D, W, CHUNK, GC>(&mut ln.sa, &mut ln.sm, &ln.vf, &ln.x, &ln.v, end);
}

/// A and M (symmetric; with GC) from pass 1's partial sums (`wide_sum`, vectorised: 240
/// conversions and additions a particle in 3D, which cost 7% of the step compiled for
/// SSE2).
#[inline(always)]
fn pass1_sums<const D: usize, const GC: bool>(
    ln: &Lanes1<D>,
    out: &mut ([[f64; D]; D], [[f64; D]; D]),
) {
    let (a_sum, m) = out;
    for a in 0..D {
        for b in 0..D {
            a_sum[a][b] = wide_sum(&ln.sa[a][b]);
            if GC && b >= a {
                m[a][b] = wide_sum(&ln.sm[a][b]);
                m[b][a] = m[a][b];
            }
        }
    }
}

lane_dispatch! {
    fn pass1_sums_isa<const D: usize, const GC: bool>(
        ln: &Lanes1<D>,
        out: &mut ([[f64; D]; D], [[f64; D]; D]),
    ) => pass1_sums
}

lane_dispatch! {
    fn pass1_lanes_isa<const D: usize, const GC: bool>(
        ln: &mut Lanes1<D>,
        o: &Own<D>,
        lines: &[Line],
        idx: &[u32],
        sigma: T,
    ) => pass1_lanes
}

/// Pass 1 (`kinematics::kinematics`) in single precision: the correction L_i (with
/// `gradient_correction`), d rho/dt and grad v.
pub fn kinematics<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    check_supported(prm);
    if prm.gradient_correction {
        kinematics_run::<D, true>(p, nl, prm, rates)
    } else {
        kinematics_run::<D, false>(p, nl, prm, rates)
    }
}

fn kinematics_run<const D: usize, const GC: bool>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    let n = rates.drho.len();
    let np = p.x.len();
    let mut buffer = std::mem::take(&mut rates.neighbour_scalars);
    let lines = lines_of(&mut buffer, np);
    pack_lines(p, lines);
    let lines: &[Line] = lines;
    let sigma = prm.kernel.sigma() as T;
    let one = |ln: &mut Lanes1<D>, i: usize| {
        let [h, c] = unpair(lines[i][2 * D]);
        let own = Own {
            x: p.x[i],
            v: p.v[i],
            h,
            c,
            rho: unpair(lines[i][2 * D + 1])[0],
            sig: [[0.0; D]; D],
            p: 0.0,
            l: [[0.0; D]; D],
        };
        ln.sa = [[[0.0; W]; D]; D];
        ln.sm = [[[0.0; W]; D]; D];
        let mut sums = ([[0.0; D]; D], [[0.0; D]; D]);
        for chunk in nl.of(i).chunks(CHUNK) {
            pass1_lanes_isa::<D, GC>(ln, &own, lines, chunk, sigma);
        }
        pass1_sums_isa::<D, GC>(ln, &mut sums);
        let (a_sum, m) = sums;
        super::kinematics::finish(&a_sum, GC.then_some(&m), p.rho[i])
    };
    rates.drho[..n]
        .par_iter_mut()
        .zip(rates.grad_v[..n].par_iter_mut())
        .zip(super::kinematics::optional(&mut rates.half_correction, n))
        .enumerate()
        .for_each_init(
            || (FlushDenormals::on(), Pooled::take(Lanes1::<D>::new)),
            |(_, ln), (i, ((d, g), c))| {
                let (l, grad_v, drho) = one(ln, i);
                (*d, *g) = (drho, grad_v);
                if let Some(c) = c {
                    // (Halved exactly: see `Rates::half_correction`.)
                    *c = crate::math::sym_of(&l).map(|x| 0.5 * x);
                }
            },
        );
    rates.neighbour_scalars = buffer;
}

/// Pass 2's lanes of one chunk.
struct Lanes2<const D: usize> {
    x: [Lane; D],
    v: [Lane; D],
    row: [Lane; 16],
    r: Lane,
    inv_h: Lane,
    inv_r: Lane,
    inv_den: Lane,
    inv_rho_bar: Lane,
    inv_rr: Lane,
    /// The kernel factor (dW/dr)/r.
    f: Lane,
    acc: [Lane; D],
    de: Lane,
    mu: Lane,
    /// m_j Pi_ij G_ij (the viscosity's share of the pair force; with walls).
    av: [Lane; D],
    sacc: [[T; W]; D],
    sde: [T; W],
    mu_max: T,
}

impl<const D: usize> Lanes2<D> {
    fn new() -> Box<Self> {
        let z = [0.0; CHUNK];
        Box::new(Lanes2 {
            x: [z; D],
            v: [z; D],
            row: [z; 16],
            r: z,
            inv_h: z,
            inv_r: z,
            inv_den: z,
            inv_rho_bar: z,
            inv_rr: z,
            f: z,
            acc: [z; D],
            de: z,
            mu: z,
            av: [z; D],
            sacc: [[0.0; W]; D],
            sde: [0.0; W],
            mu_max: 0.0,
        })
    }
}

/// The viscosity's constants in f32.
#[derive(Clone, Copy)]
struct Visc {
    sigma: T,
    eta2: T,
    alpha: T,
    beta: T,
}

/// Pass 2 of one chunk (`momentum_energy::lane_arithmetic` in f32): the pair accelerations
/// and energy rates, their partial sums, and the chunk's largest -mu; with WL the
/// viscosity's share of each pair force too.
#[inline(always)]
fn pass2_lanes<const D: usize, const GC: bool, const STR: bool, const WL: bool>(
    ln: &mut Lanes2<D>,
    o: &Own<D>,
    src: &Src<D>,
    idx: &[u32],
    k: Visc,
) {
    let len = gather::<D>(o, src, idx, (&mut ln.x, &mut ln.v, &mut ln.row));
    let end = padded(len);
    for q in 0..end {
        let mut r2 = 0.0;
        for a in 0..D {
            r2 += ln.x[a][q] * ln.x[a][q];
        }
        let r = r2.sqrt();
        ln.r[q] = r;
        // Every reciprocal of the pair from one division, as in the f64 pass.
        let h = 0.5 * (o.h + ln.row[H][q]);
        let rho_bar = 0.5 * (o.rho + ln.row[RHO][q]);
        let rc = pair::pass2_reciprocals(r2, r, h, k.eta2, o.rho, ln.row[RHO][q], rho_bar);
        ln.inv_rr[q] = rc.inv_rr;
        ln.inv_h[q] = rc.inv_h;
        ln.inv_r[q] = rc.inv_r;
        ln.inv_den[q] = rc.inv_den;
        ln.inv_rho_bar[q] = rc.inv_rho_bar;
    }
    // (The kernel in a loop of its own: inside the next one it keeps that from vectorising.)
    for q in 0..end {
        ln.f[q] = cubic_grad_over_r::<D>(k.sigma, ln.r[q], ln.inv_h[q], ln.inv_r[q]);
    }
    pair_terms_isa::<D, GC, STR, WL>(ln, o, end, k);
    // (Lanes len..end hold what stale lanes gave, maybe NaN: cleared before the sums.)
    for q in len..end {
        for a in 0..D {
            ln.acc[a][q] = 0.0;
        }
        ln.de[q] = 0.0;
        ln.mu[q] = 0.0;
    }
    let (mut sacc, mut sde) = (ln.sacc, ln.sde);
    let mut top = [0.0 as T; W];
    for blk in (0..end).step_by(W) {
        for l in 0..W {
            for a in 0..D {
                sacc[a][l] += ln.acc[a][blk + l];
            }
            sde[l] += ln.de[blk + l];
            let x = -ln.mu[blk + l];
            // (A comparison that skips NaN, as f32::max does, where max would not vectorise.)
            top[l] = if x > top[l] { x } else { top[l] };
        }
    }
    (ln.sacc, ln.sde) = (sacc, sde);
    ln.mu_max = top.iter().fold(0.0, |m, &x| if x > m { x } else { m });
}

/// The pair terms of lanes 0..len (after the gather, the reciprocals and the kernel): the
/// accelerations, the energy rates, mu and, with WL, the viscosity's share of the force.
#[inline(always)]
fn pair_terms<const D: usize, const GC: bool, const STR: bool, const WL: bool>(
    ln: &mut Lanes2<D>,
    o: &Own<D>,
    len: usize,
    k: Visc,
) {
    let len = len.min(CHUNK);
    for q in 0..len {
        let (g, pi) = pair::pass2_pair!(
            T, D, GC, STR;
            own: o, lane: q;
            x: ln.x, v: ln.v;
            f: ln.f[q], m: ln.row[M][q], h: 0.5 * (o.h + ln.row[H][q]),
            c_bar: 0.5 * (o.c + ln.row[C][q]),
            inv_den: ln.inv_den[q], inv_rho_bar: ln.inv_rho_bar[q], inv_rr: ln.inv_rr[q],
            alpha: k.alpha, beta: k.beta;
            l_j: (ln.row, COR), s_j: (ln.row, SIG), p_j: ln.row[SIG][q];
            acc: ln.acc, de: ln.de, mu: ln.mu,
        );
        if WL {
            let m = ln.row[M][q];
            for a in 0..D {
                ln.av[a][q] = m * pi * g[a];
            }
        }
    }
}

lane_dispatch! {
    fn pair_terms_isa<const D: usize, const GC: bool, const STR: bool, const WL: bool>(
        ln: &mut Lanes2<D>,
        o: &Own<D>,
        len: usize,
        k: Visc,
    ) => pair_terms
}

lane_dispatch! {
    fn pass2_lanes_isa<const D: usize, const GC: bool, const STR: bool, const WL: bool>(
        ln: &mut Lanes2<D>,
        o: &Own<D>,
        src: &Src<D>,
        idx: &[u32],
        k: Visc,
    ) => pass2_lanes
}

/// Pass 2 (`momentum_energy::momentum_energy`) in single precision: the acceleration, the
/// energy rate, the largest mu and, with mirror walls, the walls' share of the
/// acceleration.
pub fn momentum_energy<const D: usize>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    check_supported(prm);
    super::reference::offer(p, nl, prm, rates);
    let walls = rates.wall_ghost_start != usize::MAX;
    match (prm.gradient_correction, prm.strength, walls) {
        (false, false, false) => pass2_run::<D, false, false, false>(p, nl, prm, rates),
        (false, true, false) => pass2_run::<D, false, true, false>(p, nl, prm, rates),
        (true, false, false) => pass2_run::<D, true, false, false>(p, nl, prm, rates),
        (true, true, false) => pass2_run::<D, true, true, false>(p, nl, prm, rates),
        (false, false, true) => pass2_run::<D, false, false, true>(p, nl, prm, rates),
        (false, true, true) => pass2_run::<D, false, true, true>(p, nl, prm, rates),
        (true, false, true) => pass2_run::<D, true, false, true>(p, nl, prm, rates),
        (true, true, true) => pass2_run::<D, true, true, true>(p, nl, prm, rates),
    }
}

/// One particle's pass-2 results.
struct Sums<const D: usize> {
    acc: [f64; D],
    de: f64,
    mu: f64,
    acc_wall: [f64; D],
    acc_wall_av: [f64; D],
}

/// The acceleration and the energy rate from pass 2's partial sums (see `pass1_sums`).
#[inline(always)]
fn pass2_sums<const D: usize>(ln: &Lanes2<D>, s: &mut Sums<D>) {
    for a in 0..D {
        s.acc[a] = wide_sum(&ln.sacc[a]);
    }
    s.de = wide_sum(&ln.sde);
}

lane_dispatch! {
    fn pass2_sums_isa<const D: usize>(ln: &Lanes2<D>, s: &mut Sums<D>) => pass2_sums
}

fn pass2_run<const D: usize, const GC: bool, const STR: bool, const WL: bool>(
    p: &Particles<D>,
    nl: &NeighborList,
    prm: &SphParams,
    rates: &mut Rates<D>,
) {
    assert!(
        p.av_alpha.is_empty(),
        "the single-precision pass 2 has no viscosity switch"
    );
    let n = rates.acc.len();
    let np = p.x.len();
    let split = rates.wall_ghost_start;
    let mut buffer = std::mem::take(&mut rates.neighbour_scalars);
    let rows = rows_of(&mut buffer, np);
    pack_rows::<D, GC, STR>(p, &rates.half_correction, rows);
    let rows: &[Row] = rows;
    let src = Src {
        x: &p.x,
        v: &p.v,
        rows,
        bound: np.min(p.v.len()).min(rows.len()),
    };
    let visc = prm.viscosity;
    let k = Visc {
        sigma: prm.kernel.sigma() as T,
        eta2: (visc.eta * visc.eta) as T,
        alpha: visc.alpha as T,
        beta: visc.beta as T,
    };
    let corr = &rates.half_correction;
    let one = |ln: &mut Lanes2<D>, i: usize| -> Sums<D> {
        let r = &rows[i];
        let sig = if STR {
            stress_block::<D>(p.pressure[i], &p.stress_dev[i]).map(|row| row.map(|x| x as T))
        } else {
            [[0.0; D]; D]
        };
        let l = if GC {
            crate::math::sym_matrix::<D>(&corr[i]).map(|row| row.map(|x| x as T))
        } else {
            [[0.0; D]; D]
        };
        let own = Own {
            x: p.x[i],
            v: p.v[i],
            h: r[H],
            c: r[C],
            rho: r[RHO],
            sig,
            p: r[SIG],
            l,
        };
        let mut s = Sums {
            acc: [0.0; D],
            de: 0.0,
            mu: 0.0,
            acc_wall: [0.0; D],
            acc_wall_av: [0.0; D],
        };
        ln.sacc = [[0.0; W]; D];
        ln.sde = [0.0; W];
        for chunk in nl.of(i).chunks(CHUNK) {
            pass2_lanes_isa::<D, GC, STR, WL>(ln, &own, &src, chunk, k);
            s.mu = s.mu.max(ln.mu_max as f64);
            if WL {
                for (q, &j) in chunk.iter().enumerate() {
                    if j as usize >= split {
                        for a in 0..D {
                            s.acc_wall[a] += ln.acc[a][q] as f64;
                            s.acc_wall_av[a] -= ln.av[a][q] as f64;
                        }
                    }
                }
            }
        }
        pass2_sums_isa::<D>(ln, &mut s);
        s
    };
    let init = || (FlushDenormals::on(), Pooled::take(Lanes2::<D>::new));
    if WL {
        rates.acc_wall.resize(n, [0.0; D]);
        rates.acc_wall_av.resize(n, [0.0; D]);
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .zip(rates.acc_wall[..n].par_iter_mut())
            .zip(rates.acc_wall_av[..n].par_iter_mut())
            .enumerate()
            .for_each_init(init, |(_, ln), (i, ((((a, de), mu), aw), av))| {
                let r = one(ln, i);
                (*a, *de, *mu, *aw, *av) = (r.acc, r.de, r.mu, r.acc_wall, r.acc_wall_av);
            });
    } else {
        rates.acc[..n]
            .par_iter_mut()
            .zip(rates.de[..n].par_iter_mut())
            .zip(rates.max_mu[..n].par_iter_mut())
            .enumerate()
            .for_each_init(init, |(_, ln), (i, ((a, de), mu))| {
                let r = one(ln, i);
                (*a, *de, *mu) = (r.acc, r.de, r.mu);
            });
    }
    rates.neighbour_scalars = buffer;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Kernel;

    /// The transposes put every entry of every neighbour's row where the one-by-one gather
    /// does, for both halves and for pass 1's half, including a chunk that is not a whole
    /// number of groups of eight.
    #[test]
    fn transposed_rows_are_the_rows() {
        let n = 300;
        let mut buf = Vec::new();
        let rows = rows_of(&mut buf, n);
        assert_eq!(rows.as_ptr() as usize % 64, 0, "rows not aligned");
        for (j, r) in rows.iter_mut().enumerate() {
            for (c, x) in r.iter_mut().enumerate() {
                *x = (100 * j + c) as T;
            }
        }
        let idx: Vec<u32> = (0..61).map(|q| (q * 37 % n) as u32).collect();
        for isa in [crate::simd::isa::Isa::Baseline, crate::simd::isa::Isa::Avx2] {
            crate::simd::isa::force_isa(Some(isa));
            let mut out = Box::new([[-1.0; CHUNK]; 16]);
            // SAFETY: indices below n.
            unsafe { row_lanes(&idx, rows, &mut out) };
            for (q, &j) in idx.iter().enumerate() {
                for c in 0..16 {
                    let want = (100 * j as usize + c) as T;
                    assert_eq!(out[c][q], want, "{isa:?}: entry {c} of lane {q}");
                }
            }
        }
        crate::simd::isa::force_isa(None);
    }

    /// Pass 1's lines into lanes, in 1D, 2D and 3D: the differences rounded from f64, the
    /// scalars, on both instruction sets (and so the same on both).
    #[test]
    fn lines_give_differences_and_scalars() {
        fn check<const D: usize>() {
            let n = 300;
            let mut p = Particles::<D>::default();
            for j in 0..n {
                let f = j as f64;
                p.x.push(std::array::from_fn(|a| 1e-3 * (f + 0.37 * a as f64).sin()));
                p.v.push(std::array::from_fn(|a| 700.0 * (f * 0.3 + a as f64).cos()));
                p.h.push(3e-4 * (1.0 + 1e-3 * f));
                p.sound_speed.push(5000.0 + f);
                p.rho.push(2700.0 + 0.1 * f);
                p.mass.push(1e-8 * (1.0 + 1e-2 * f));
            }
            let mut buf = Vec::new();
            let lines = lines_of(&mut buf, n);
            pack_lines(&p, lines);
            let lines: &[Line] = lines;
            let i = 17;
            let own = Own::<D> {
                x: p.x[i],
                v: p.v[i],
                h: 0.0,
                c: 0.0,
                rho: 0.0,
                sig: [[0.0; D]; D],
                p: 0.0,
                l: [[0.0; D]; D],
            };
            let idx: Vec<u32> = (0..61).map(|q| (q * 37 % n) as u32).collect();
            for isa in [crate::simd::isa::Isa::Baseline, crate::simd::isa::Isa::Avx2] {
                crate::simd::isa::force_isa(Some(isa));
                let mut dx = Box::new([[-1.0; CHUNK]; D]);
                let mut dv = Box::new([[-1.0; CHUNK]; D]);
                let mut s = Box::new([[-1.0; CHUNK]; 16]);
                let len = line_lanes(&own, lines, &idx, (&mut dx, &mut dv, &mut s));
                assert_eq!(len, idx.len());
                for (q, &j) in idx.iter().enumerate() {
                    let j = j as usize;
                    for a in 0..D {
                        assert_eq!(dx[a][q], (p.x[i][a] - p.x[j][a]) as T, "{isa:?} {D}D x");
                        assert_eq!(dv[a][q], (p.v[i][a] - p.v[j][a]) as T, "{isa:?} {D}D v");
                    }
                    assert_eq!(
                        s[H..].iter().map(|l| l[q]).collect::<Vec<_>>(),
                        scalars_of(&p, j)
                    );
                    assert!(
                        s[..H].iter().all(|l| l[q] == -1.0),
                        "{isa:?}: wrote a row entry"
                    );
                }
            }
            crate::simd::isa::force_isa(None);
        }
        check::<1>();
        check::<2>();
        check::<3>();
    }

    /// The f32 kernel factor is the f64 one to single-precision round-off, across the
    /// support, and 0 at r = 0 and beyond 2h.
    #[test]
    fn denormals_are_flushed_only_while_held() {
        use std::hint::black_box;
        let tiny: T = 1e-20;
        let square = || black_box(tiny) * black_box(tiny);
        assert!(square() > 0.0, "1e-40 is a denormal f32, not zero");
        {
            let _flush = FlushDenormals::on();
            if cfg!(target_arch = "x86_64") {
                assert_eq!(square(), 0.0, "not flushed");
                assert_eq!(
                    black_box(1e-40 as T) + 0.0,
                    0.0,
                    "a denormal input not zero"
                );
            }
        }
        assert!(square() > 0.0, "the thread's setting not restored");
    }

    #[test]
    fn kernel_factor_is_the_cubic_splines() {
        for d in [1usize, 2, 3] {
            let k = Kernel::new(crate::scenario::KernelKind::CubicSpline, d);
            let h = 3.0e-4;
            for step in 0..=50 {
                let r = 2.2 * h * step as f64 / 50.0;
                let want = if r > 0.0 { k.dw_dr(r, h) / r } else { 0.0 };
                let (r32, ih, ir) = (
                    r as T,
                    (1.0 / h) as T,
                    if r > 0.0 { 1.0 / r } else { 1.0 } as T,
                );
                let sigma = k.sigma() as T;
                let got = match d {
                    1 => cubic_grad_over_r::<1>(sigma, r32, ih, ir),
                    2 => cubic_grad_over_r::<2>(sigma, r32, ih, ir),
                    _ => cubic_grad_over_r::<3>(sigma, r32, ih, ir),
                } as f64;
                let scale = k.dw_dr(h, h).abs() / h;
                assert!(
                    (got - want).abs() <= 1e-5 * scale,
                    "{d}D, r = {r:e}: {got:e} against {want:e}"
                );
            }
        }
    }
}
