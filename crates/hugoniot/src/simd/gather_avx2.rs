//! The gathers of the pair loops on AVX2: each neighbour's values read as whole vectors
//! where they lie side by side in memory, and four neighbours' turned into four lanes of
//! each value by a transpose. The scalar gathers load every value of every neighbour on
//! its own and store it into its lane (the CPU's gather instructions, tried for h, c, rho,
//! p and m, made pass 2 9% slower on Zen 3).
//!
//! - `stress_and_correction` (pass 2): the 6 stress components and the 6 of L_j / 2,
//!   4 loads a neighbour in 3D instead of 12;
//! - `differences` (both passes): x_ij and v_ij, one load each of x_j and v_j;
//! - `scalars`, `scalars_pass1`: h, c, rho and m from the records that
//!   `physics::pack_scalars` builds, one load instead of four.
//!
//! The values, and so the bits, are those of the scalar gathers. AVX-512 CPUs take these
//! too where the passes run in lanes.

use std::arch::x86_64::*;

/// One value's lanes of a chunk of neighbours.
type Lane = [f64; super::CHUNK];

/// Columns r0..r3 (four neighbours' rows of four) turned into rows: out[m] holds
/// component m of the four, in the order of the neighbours.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(crate) unsafe fn transpose4(r: [__m256d; 4]) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r[0], r[1]);
    let t1 = _mm256_unpackhi_pd(r[0], r[1]);
    let t2 = _mm256_unpacklo_pd(r[2], r[3]);
    let t3 = _mm256_unpackhi_pd(r[2], r[3]);
    [
        _mm256_permute2f128_pd::<0x20>(t0, t2),
        _mm256_permute2f128_pd::<0x20>(t1, t3),
        _mm256_permute2f128_pd::<0x31>(t0, t2),
        _mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

/// The first `4 * (idx.len() / 4)` neighbours `idx` of the gather, in whole groups of
/// four: `s[c][q] = s_j[c] - p_j` for the D normal components and s_j[c] for the shear
/// ones (`STR`), and `l[c][q]` = component c of L_j / 2's upper triangle (`GC`, in the same
/// layout), as `momentum_energy::gather` writes them. Returns how many neighbours it did
/// (the caller does the rest).
///
/// # Safety
/// The CPU has AVX2; D is 2 or 3; every index of `idx` is below the length of `s`, `p` and
/// `l` where the flags read them.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(crate) unsafe fn stress_and_correction<const D: usize, const GC: bool, const STR: bool>(
    idx: &[u32],
    s: &[[f64; 6]],
    p: &[f64],
    l: &[[f64; 6]],
    ls: &mut [Lane; 6],
    ll: &mut [Lane; 9],
) -> usize {
    debug_assert!(D == 2 || D == 3);
    let whole = idx.len().min(super::CHUNK) / 4 * 4;
    for q in (0..whole).step_by(4) {
        let j: [usize; 4] = std::array::from_fn(|k| *idx.get_unchecked(q + k) as usize);
        if STR {
            let sp: [*const f64; 4] = std::array::from_fn(|k| s.as_ptr().add(j[k]) as *const f64);
            let lo = transpose4(std::array::from_fn(|k| _mm256_loadu_pd(sp[k])));
            let pj = _mm256_set_pd(
                *p.get_unchecked(j[3]),
                *p.get_unchecked(j[2]),
                *p.get_unchecked(j[1]),
                *p.get_unchecked(j[0]),
            );
            for c in 0..D {
                _mm256_storeu_pd(ls[c].as_mut_ptr().add(q), _mm256_sub_pd(lo[c], pj));
            }
            _mm256_storeu_pd(ls[3].as_mut_ptr().add(q), lo[3]);
            if D == 3 {
                // [yz, zx] of each neighbour, two by two.
                let t: [__m128d; 4] = std::array::from_fn(|k| _mm_loadu_pd(sp[k].add(4)));
                let yz = _mm256_set_m128d(_mm_unpacklo_pd(t[2], t[3]), _mm_unpacklo_pd(t[0], t[1]));
                let zx = _mm256_set_m128d(_mm_unpackhi_pd(t[2], t[3]), _mm_unpackhi_pd(t[0], t[1]));
                _mm256_storeu_pd(ls[4].as_mut_ptr().add(q), yz);
                _mm256_storeu_pd(ls[5].as_mut_ptr().add(q), zx);
            }
        }
        if GC {
            // L_j / 2's upper triangle, stored in the lanes' layout [xx, yy, zz, xy, yz, zx].
            let lp: [*const f64; 4] = std::array::from_fn(|k| l.as_ptr().add(j[k]) as *const f64);
            let lo = transpose4(std::array::from_fn(|k| _mm256_loadu_pd(lp[k])));
            for (c, v) in lo.iter().enumerate() {
                _mm256_storeu_pd(ll[c].as_mut_ptr().add(q), *v);
            }
            if D == 3 {
                let t: [__m128d; 4] = std::array::from_fn(|k| _mm_loadu_pd(lp[k].add(4)));
                let yz = _mm256_set_m128d(_mm_unpacklo_pd(t[2], t[3]), _mm_unpacklo_pd(t[0], t[1]));
                let zx = _mm256_set_m128d(_mm_unpackhi_pd(t[2], t[3]), _mm_unpackhi_pd(t[0], t[1]));
                _mm256_storeu_pd(ll[4].as_mut_ptr().add(q), yz);
                _mm256_storeu_pd(ll[5].as_mut_ptr().add(q), zx);
            }
        }
    }
    whole
}

/// The first `4 * (idx.len() / 4)` neighbours `idx` in whole groups of four, as the scalar
/// gathers of both passes write them into `out` = (dx, dv): `dx[a][q] = ox[a] - x_j[a]` and
/// `dv[a][q] = ov[a] - v_j[a]`. Each neighbour's position and velocity are read as one
/// vector each (in 3D a 256-bit load that takes the next particle's first component along,
/// unused; in 2D a 128-bit one) and four neighbours' rows turned into lanes. The same
/// subtractions, so the same bits. Returns how many neighbours it did: 0 (all left to the
/// caller) where D is not 2 or 3, or, in 3D, where a neighbour is the last particle of `x`
/// or `v` (its load would reach past the end).
///
/// # Safety
/// The CPU has AVX2; `largest` is the largest index of `idx` (the callers have it from
/// their bound check), and below the length of `x` and `v`.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(crate) unsafe fn differences<const D: usize>(
    idx: &[u32],
    largest: usize,
    ox: &[f64; D],
    ov: &[f64; D],
    x: &[[f64; D]],
    v: &[[f64; D]],
    out: (&mut [Lane; D], &mut [Lane; D]),
) -> usize {
    let (dx, dv) = out;
    let idx = &idx[..idx.len().min(super::CHUNK)];
    let whole = whole_groups::<D>(idx, largest, x.len().min(v.len()));
    if whole == 0 {
        return 0;
    }
    let (xp, vp) = (x.as_ptr() as *const f64, v.as_ptr() as *const f64);
    let oxv: [__m256d; D] = std::array::from_fn(|a| _mm256_set1_pd(ox[a]));
    let ovv: [__m256d; D] = std::array::from_fn(|a| _mm256_set1_pd(ov[a]));
    for q in (0..whole).step_by(4) {
        let j: [usize; 4] = std::array::from_fn(|k| *idx.get_unchecked(q + k) as usize * D);
        let xl = component_lanes::<D>(xp, &j);
        let vl = component_lanes::<D>(vp, &j);
        for a in 0..D {
            _mm256_storeu_pd(dx[a].as_mut_ptr().add(q), _mm256_sub_pd(oxv[a], xl[a]));
            _mm256_storeu_pd(dv[a].as_mut_ptr().add(q), _mm256_sub_pd(ovv[a], vl[a]));
        }
    }
    whole
}

/// How many of the neighbours `idx` the vector differences take, in whole groups of four:
/// none where D is not 2 or 3, or, in 3D, where one is the last of the `len` particles
/// (its 256-bit load would reach past the end).
#[inline(always)]
fn whole_groups<const D: usize>(idx: &[u32], largest: usize, len: usize) -> usize {
    if vector_loads_fit::<D>(largest, len) {
        idx.len() / 4 * 4
    } else {
        0
    }
}

/// Whether the vector loads of D-vectors up to index `largest` stay within `len` of them
/// (see `whole_groups`).
#[inline(always)]
fn vector_loads_fit<const D: usize>(largest: usize, len: usize) -> bool {
    match D {
        2 => true,
        3 => largest + 1 < len,
        _ => false,
    }
}

/// `differences` for the single-precision passes (`physics::mixed`): the same f64
/// subtractions, each rounded to f32 into `out` = (dx, dv), for every neighbour of `idx`:
/// the last group of four is filled up with the last neighbour's (lanes the caller
/// discards), so no neighbour is left to a scalar loop. Returns how many it did: all of
/// them, or none where `whole_groups`' conditions fail.
///
/// # Safety
/// As `differences`.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(crate) unsafe fn differences_f32<const D: usize>(
    idx: &[u32],
    largest: usize,
    ox: &[f64; D],
    ov: &[f64; D],
    x: &[[f64; D]],
    v: &[[f64; D]],
    out: (&mut [[f32; super::CHUNK]; D], &mut [[f32; super::CHUNK]; D]),
) -> usize {
    const { assert!(super::CHUNK.is_multiple_of(4)) };
    let (dx, dv) = out;
    let idx = &idx[..idx.len().min(super::CHUNK)];
    let n = idx.len();
    if n == 0 || !vector_loads_fit::<D>(largest, x.len().min(v.len())) {
        return 0;
    }
    let (xp, vp) = (x.as_ptr() as *const f64, v.as_ptr() as *const f64);
    let oxv: [__m256d; D] = std::array::from_fn(|a| _mm256_set1_pd(ox[a]));
    let ovv: [__m256d; D] = std::array::from_fn(|a| _mm256_set1_pd(ov[a]));
    for q in (0..n.div_ceil(4) * 4).step_by(4) {
        let j: [usize; 4] =
            std::array::from_fn(|k| *idx.get_unchecked((q + k).min(n - 1)) as usize * D);
        let xl = component_lanes::<D>(xp, &j);
        let vl = component_lanes::<D>(vp, &j);
        for a in 0..D {
            let sx = _mm256_cvtpd_ps(_mm256_sub_pd(oxv[a], xl[a]));
            let sv = _mm256_cvtpd_ps(_mm256_sub_pd(ovv[a], vl[a]));
            _mm_storeu_ps(dx[a].as_mut_ptr().add(q), sx);
            _mm_storeu_ps(dv[a].as_mut_ptr().add(q), sv);
        }
    }
    n
}

/// Component a (a < D) of the four D-vectors at `base + j[k]` in lane k of vector a (D = 2:
/// the third vector is 0).
///
/// # Safety
/// AVX2; D is 2 or 3; `base + j[k]` is readable for D values, and in 3D for one more.
#[inline]
#[target_feature(enable = "avx2,avx")]
unsafe fn component_lanes<const D: usize>(base: *const f64, j: &[usize; 4]) -> [__m256d; 3] {
    if D == 3 {
        let t = transpose4(std::array::from_fn(|k| _mm256_loadu_pd(base.add(j[k]))));
        [t[0], t[1], t[2]]
    } else {
        let r: [__m128d; 4] = std::array::from_fn(|k| _mm_loadu_pd(base.add(j[k])));
        let lo = _mm256_set_m128d(r[2], r[0]);
        let hi = _mm256_set_m128d(r[3], r[1]);
        [
            _mm256_unpacklo_pd(lo, hi),
            _mm256_unpackhi_pd(lo, hi),
            _mm256_setzero_pd(),
        ]
    }
}

/// Pass 2's h_ij, c_ij, rhobar_ij, rho_j and m_j (`out`, in that order) of the neighbours
/// `idx`, for whole groups of four, from the records [h, c, rho, m] of `rec`
/// (`Rates::neighbour_scalars`) and particle i's own [h, c, rho]: each record one
/// vector, four turned into lanes by a transpose. The same sums and products as
/// `momentum_energy::gather`, so the same bits. Returns how many neighbours it did.
///
/// # Safety
/// AVX2; every index of `idx` below `rec.len()`.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(crate) unsafe fn scalars(
    idx: &[u32],
    rec: &[[f64; 4]],
    own: [f64; 3],
    out: (&mut Lane, &mut Lane, &mut Lane, &mut Lane, &mut Lane),
) -> usize {
    let (h, c, rho_bar, rho, m) = out;
    let idx = &idx[..idx.len().min(super::CHUNK)];
    let whole = idx.len() / 4 * 4;
    let half = _mm256_set1_pd(0.5);
    let (oh, oc, orho) = (
        _mm256_set1_pd(own[0]),
        _mm256_set1_pd(own[1]),
        _mm256_set1_pd(own[2]),
    );
    for q in (0..whole).step_by(4) {
        let t = record_lanes(rec, idx, q);
        let hm = _mm256_mul_pd(half, _mm256_add_pd(oh, t[0]));
        let cm = _mm256_mul_pd(half, _mm256_add_pd(oc, t[1]));
        let rm = _mm256_mul_pd(half, _mm256_add_pd(orho, t[2]));
        _mm256_storeu_pd(h.as_mut_ptr().add(q), hm);
        _mm256_storeu_pd(c.as_mut_ptr().add(q), cm);
        _mm256_storeu_pd(rho_bar.as_mut_ptr().add(q), rm);
        _mm256_storeu_pd(rho.as_mut_ptr().add(q), t[2]);
        _mm256_storeu_pd(m.as_mut_ptr().add(q), t[3]);
    }
    whole
}

/// The records of neighbours `idx[q..q + 4]` as lanes: h, c, rho and m of the four.
///
/// # Safety
/// AVX2; `q + 4 <= idx.len()`, and those indices below `rec.len()`.
#[inline]
#[target_feature(enable = "avx2,avx")]
unsafe fn record_lanes(rec: &[[f64; 4]], idx: &[u32], q: usize) -> [__m256d; 4] {
    let rp = rec.as_ptr() as *const f64;
    transpose4(std::array::from_fn(|k| {
        _mm256_loadu_pd(rp.add(4 * *idx.get_unchecked(q + k) as usize))
    }))
}

/// Pass 1's h_ij, m_j and rho_j (`out`, in that order) of the neighbours `idx`, for whole
/// groups of four, from the records of `rec` as `scalars` reads them, and particle i's
/// own h. The same values as `kinematics`' gather. Returns how many neighbours it did.
///
/// # Safety
/// AVX2; every index of `idx` below `rec.len()`.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(crate) unsafe fn scalars_pass1(
    idx: &[u32],
    rec: &[[f64; 4]],
    own_h: f64,
    out: (&mut Lane, &mut Lane, &mut Lane),
) -> usize {
    let (h, m, rho) = out;
    let idx = &idx[..idx.len().min(super::CHUNK)];
    let whole = idx.len() / 4 * 4;
    let half = _mm256_set1_pd(0.5);
    let oh = _mm256_set1_pd(own_h);
    for q in (0..whole).step_by(4) {
        let t = record_lanes(rec, idx, q);
        let hm = _mm256_mul_pd(half, _mm256_add_pd(oh, t[0]));
        _mm256_storeu_pd(h.as_mut_ptr().add(q), hm);
        _mm256_storeu_pd(m.as_mut_ptr().add(q), t[3]);
        _mm256_storeu_pd(rho.as_mut_ptr().add(q), t[2]);
    }
    whole
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::CHUNK;

    fn avx2() -> bool {
        std::arch::is_x86_feature_detected!("avx2")
    }

    /// Particles with distinct, irregular values; neighbours in a scattered order that
    /// ends with the last particle (whose 3D row load would reach past the end).
    fn scene<const D: usize>(n: usize) -> (Vec<[f64; D]>, Vec<[f64; D]>, Vec<u32>) {
        let f = |i: usize, a: usize, s: f64| ((i * 7 + a * 13) as f64 * s).sin() * 1e-3;
        let x = (0..n)
            .map(|i| std::array::from_fn(|a| f(i, a, 0.37)))
            .collect();
        let v = (0..n)
            .map(|i| std::array::from_fn(|a| f(i, a, 1.91) * 1e6))
            .collect();
        let idx = (0..n as u32).map(|k| (k * 11) % n as u32).collect();
        (x, v, idx)
    }

    fn differences_match<const D: usize>(n: usize, with_last: bool) -> usize {
        let (x, v, mut idx) = scene::<D>(n);
        idx.truncate(CHUNK.min(n) / 4 * 4 + 3);
        if !with_last {
            idx.retain(|&j| j as usize != n - 1);
        } else if !idx.contains(&(n as u32 - 1)) {
            idx[1] = n as u32 - 1;
        }
        let (ox, ov) = (x[3], v[5]);
        let (mut dx, mut dv) = ([[f64::NAN; CHUNK]; D], [[f64::NAN; CHUNK]; D]);
        // SAFETY: AVX2 checked by the caller; every index below n.
        let largest = *idx.iter().max().unwrap() as usize;
        let done = unsafe { differences::<D>(&idx, largest, &ox, &ov, &x, &v, (&mut dx, &mut dv)) };
        assert!(done <= idx.len() && done % 4 == 0);
        for (q, &j) in idx.iter().enumerate().take(done) {
            for a in 0..D {
                let (ex, ev) = (ox[a] - x[j as usize][a], ov[a] - v[j as usize][a]);
                assert_eq!(dx[a][q].to_bits(), ex.to_bits(), "x, lane {q}, axis {a}");
                assert_eq!(dv[a][q].to_bits(), ev.to_bits(), "v, lane {q}, axis {a}");
            }
        }
        done
    }

    #[test]
    fn row_loads_give_the_scalar_differences_and_stop_short_of_the_end() {
        if !avx2() {
            return;
        }
        // 3D: a whole chunk's groups of four, none where the last particle is a neighbour.
        assert_eq!(differences_match::<3>(200, false), CHUNK);
        assert_eq!(differences_match::<3>(200, true), 0);
        // 2D reads exactly its two values: the last particle is no exception.
        assert_eq!(differences_match::<2>(200, true), CHUNK);
        assert_eq!(differences_match::<2>(9, true), 8);
        // 1D is left to the scalar gather.
        assert_eq!(differences_match::<1>(200, false), 0);
    }

    #[test]
    fn packed_records_give_the_scalar_means() {
        if !avx2() {
            return;
        }
        let n = 157;
        let rec: Vec<[f64; 4]> = (0..n)
            .map(|i| {
                let t = i as f64;
                [
                    1e-4 * (1.0 + 0.3 * t.sin()),
                    5e3 + t.cos(),
                    2.7e3 + 3.0 * t.sin(),
                    1e-9 * t,
                ]
            })
            .collect();
        let idx: Vec<u32> = (0..CHUNK as u32 + 5).map(|k| (k * 29) % n as u32).collect();
        let own = [1.1e-4, 5.3e3, 2.8e3];
        let z = [f64::NAN; CHUNK];
        let (mut h, mut c, mut rb, mut rho, mut m) = (z, z, z, z, z);
        let out = (&mut h, &mut c, &mut rb, &mut rho, &mut m);
        // SAFETY: AVX2 checked above; every index below n.
        let done = unsafe { scalars(&idx, &rec, own, out) };
        assert_eq!(done, CHUNK);
        let (mut h1, mut m1, mut rho1) = (z, z, z);
        // SAFETY: as above.
        let done1 = unsafe { scalars_pass1(&idx, &rec, own[0], (&mut h1, &mut m1, &mut rho1)) };
        assert_eq!(done1, CHUNK);
        for (q, &j) in idx.iter().enumerate().take(done) {
            let r = rec[j as usize];
            let same = |a: f64, b: f64| assert_eq!(a.to_bits(), b.to_bits(), "lane {q}");
            same(h[q], 0.5 * (own[0] + r[0]));
            same(c[q], 0.5 * (own[1] + r[1]));
            same(rb[q], 0.5 * (own[2] + r[2]));
            same(rho[q], r[2]);
            same(m[q], r[3]);
            same(h1[q], h[q]);
            same(m1[q], r[3]);
            same(rho1[q], r[2]);
        }
    }
}
