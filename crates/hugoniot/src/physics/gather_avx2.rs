//! Pass 2's gather of the neighbours' stress and correction matrix on AVX2: each
//! neighbour's row of the particle array read as whole vectors (its 6 stress components
//! and its 9 entries of L lie side by side), and four neighbours' rows turned into four
//! lanes of each component by a 4 x 4 transpose. The scalar gather loads every component
//! of every neighbour on its own (15 loads a neighbour in 3D, each merged into a vector);
//! this loads 5. The values, and so the bits, are the same. AVX-512 CPUs take it too
//! where pass 2 runs in lanes.

use std::arch::x86_64::*;

/// Columns r0..r3 (four neighbours' rows of four) turned into rows: out[m] holds
/// component m of the four, in the order of the neighbours.
#[inline]
#[target_feature(enable = "avx2,avx")]
unsafe fn transpose4(r: [__m256d; 4]) -> [__m256d; 4] {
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
/// ones (`STR`), and `l[k][q] = L_j` entry k (`GC`), as `momentum_energy::gather` writes
/// them. Returns how many neighbours it did (the caller does the rest).
///
/// # Safety
/// The CPU has AVX2; D is 2 or 3; every index of `idx` is below the length of `s`, `p` and
/// `l` where the flags read them.
#[inline]
#[target_feature(enable = "avx2,avx")]
pub(super) unsafe fn stress_and_correction<const D: usize, const GC: bool, const STR: bool>(
    idx: &[u32],
    s: &[[f64; 6]],
    p: &[f64],
    l: &[[[f64; D]; D]],
    ls: &mut [[f64; super::momentum_energy::CHUNK]; 6],
    ll: &mut [[f64; super::momentum_energy::CHUNK]; 9],
) -> usize {
    debug_assert!(D == 2 || D == 3);
    let whole = idx.len().min(super::momentum_energy::CHUNK) / 4 * 4;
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
            let lp: [*const f64; 4] = std::array::from_fn(|k| l.as_ptr().add(j[k]) as *const f64);
            let a = transpose4(std::array::from_fn(|k| _mm256_loadu_pd(lp[k])));
            for (m, v) in a.iter().enumerate() {
                _mm256_storeu_pd(ll[m].as_mut_ptr().add(q), *v);
            }
            if D == 3 {
                let b = transpose4(std::array::from_fn(|k| _mm256_loadu_pd(lp[k].add(4))));
                for (m, v) in b.iter().enumerate() {
                    _mm256_storeu_pd(ll[4 + m].as_mut_ptr().add(q), *v);
                }
                let last =
                    _mm256_set_pd(*lp[3].add(8), *lp[2].add(8), *lp[1].add(8), *lp[0].add(8));
                _mm256_storeu_pd(ll[8].as_mut_ptr().add(q), last);
            }
        }
    }
    whole
}
