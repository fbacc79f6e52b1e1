//! Dimension in one place: small fixed-size vector and matrix helpers over `[f64; D]`.

use rayon::iter::ParallelIterator;

/// A D-vector (position, velocity, acceleration).
pub type Vector<const D: usize> = [f64; D];
/// A DxD matrix, row-major: `m[a][b]`.
pub type Matrix<const D: usize> = [[f64; D]; D];

#[inline(always)]
pub fn zero<const D: usize>() -> Vector<D> {
    [0.0; D]
}

#[inline(always)]
pub fn sub<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
    let mut r = [0.0; D];
    for k in 0..D {
        r[k] = a[k] - b[k];
    }
    r
}

#[inline(always)]
pub fn dot<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        s += a[k] * b[k];
    }
    s
}

#[inline(always)]
pub fn norm2<const D: usize>(a: &Vector<D>) -> f64 {
    dot(a, a)
}

/// The lowest and the highest component along each axis of the vectors (infinite and
/// empty for none; NaN components are skipped, as `f64::min` and `f64::max` skip them).
/// In parallel.
pub fn bounds<const D: usize>(
    items: impl ParallelIterator<Item = Vector<D>>,
) -> (Vector<D>, Vector<D>) {
    let none = || ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    let merge = |a: ([f64; D], [f64; D]), b: ([f64; D], [f64; D])| {
        (
            std::array::from_fn(|k| a.0[k].min(b.0[k])),
            std::array::from_fn(|k| a.1[k].max(b.1[k])),
        )
    };
    items
        .fold(none, |a, u| merge(a, (u, u)))
        .reduce(none, merge)
}

/// The largest of the values and 0 (NaN skipped, as `f64::max` skips it). In parallel.
pub fn largest(v: &[f64]) -> f64 {
    use rayon::prelude::*;
    v.par_iter()
        .with_min_len(crate::parallel::LIGHT)
        .cloned()
        .reduce(|| 0.0, f64::max)
}

/// The diagonal of the box that bounds the vectors (0 for none; NaN components are
/// skipped). In parallel.
pub fn spread<const D: usize>(items: impl ParallelIterator<Item = Vector<D>>) -> f64 {
    let (lo, hi) = bounds(items);
    (0..D)
        .map(|k| (hi[k] - lo[k]).max(0.0).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// A symmetric tensor by its upper triangle, as [xx, yy, zz, xy, yz, zx] (the stress's
/// layout; in 1D and 2D the components beyond D are unused).
pub type Sym = [f64; 6];

/// The identity as a `Sym`.
pub const SYM_IDENTITY: Sym = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];

/// Where entry (a, b) of a symmetric tensor sits in a `Sym`.
#[inline(always)]
pub const fn sym_index(a: usize, b: usize) -> usize {
    if a == b {
        a
    } else {
        match a + b {
            1 => 3,
            3 => 4,
            _ => 5,
        }
    }
}

/// The upper triangle of `m` (its lower triangle is not read).
#[inline(always)]
pub fn sym_of<const D: usize>(m: &Matrix<D>) -> Sym {
    let mut s = [0.0; 6];
    for a in 0..D {
        for b in a..D {
            s[sym_index(a, b)] = m[a][b];
        }
    }
    s
}

/// The D x D symmetric matrix of `s`.
#[inline(always)]
pub fn sym_matrix<const D: usize>(s: &Sym) -> Matrix<D> {
    let mut m = [[0.0; D]; D];
    for a in 0..D {
        for b in 0..D {
            m[a][b] = s[sym_index(a, b)];
        }
    }
    m
}

#[inline(always)]
pub fn identity<const D: usize>() -> Matrix<D> {
    let mut m = [[0.0; D]; D];
    for (k, row) in m.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    m
}

#[inline(always)]
pub fn mat_vec<const D: usize>(m: &Matrix<D>, v: &Vector<D>) -> Vector<D> {
    let mut r = [0.0; D];
    for a in 0..D {
        let mut s = 0.0;
        for b in 0..D {
            s += m[a][b] * v[b];
        }
        r[a] = s;
    }
    r
}

/// Inverse of a small matrix (D = 1, 2, 3) by the adjugate; None when it is singular
/// relative to its own scale (|det| <= 1e-12 * max|m|^D).
pub fn invert<const D: usize>(m: &Matrix<D>) -> Option<Matrix<D>> {
    let scale = m.iter().flatten().fold(0.0f64, |a, &b| a.max(b.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    let mut r = [[0.0; D]; D];
    let det;
    match D {
        1 => {
            det = m[0][0];
            r[0][0] = 1.0 / det;
        }
        2 => {
            det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            r[0][0] = m[1][1] / det;
            r[0][1] = -m[0][1] / det;
            r[1][0] = -m[1][0] / det;
            r[1][1] = m[0][0] / det;
        }
        3 => {
            let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
            let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
            let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
            det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
            r[0][0] = c00 / det;
            r[1][0] = c01 / det;
            r[2][0] = c02 / det;
            r[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
            r[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
            r[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
            r[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
            r[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
            r[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
        }
        _ => return None,
    }
    if !det.is_finite() || det.abs() <= 1e-12 * scale.powi(D as i32) {
        return None;
    }
    Some(r)
}

/// Pad a D-vector to three components (zeros beyond D), for output and geometry.
#[inline]
pub fn to3<const D: usize>(a: &Vector<D>) -> [f64; 3] {
    let mut r = [0.0; 3];
    r[..D].copy_from_slice(a);
    r
}

/// The first D components of a 3-vector.
#[inline]
pub fn from3<const D: usize>(a: &[f64; 3]) -> Vector<D> {
    let mut r = [0.0; D];
    r.copy_from_slice(&a[..D]);
    r
}

/// Pseudo-random numbers in [0, 1) for tests (xorshift64; the same sequence on every run).
#[cfg(test)]
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let m: Matrix<3> = [[2.0, 0.5, 0.1], [0.3, 1.5, -0.2], [0.0, 0.4, 3.0]];
        let r = invert(&m).unwrap();
        for a in 0..3 {
            for b in 0..3 {
                let s: f64 = (0..3).map(|c| m[a][c] * r[c][b]).sum();
                assert!((s - if a == b { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        let m2: Matrix<2> = [[1.0, 2.0], [2.0, 4.0]];
        assert!(invert(&m2).is_none());
    }

    /// The gradient correction is kept as its upper triangle (`Rates::half_correction`),
    /// and pass 2 reads L[b][a] as L[a][b]: that needs the inverse of a symmetric matrix to
    /// be symmetric bit for bit, not only to round-off.
    #[test]
    fn the_inverse_of_a_symmetric_matrix_is_symmetric_bit_for_bit() {
        let mut u = uniform(0x2545_f491_4f6c_dd1d);
        let mut next = || u() - 0.5;
        fn symmetric_bits<const D: usize>(r: &Matrix<D>) -> bool {
            (0..D).all(|a| (0..D).all(|b| r[a][b].to_bits() == r[b][a].to_bits()))
        }
        for _ in 0..1000 {
            let mut m3 = [[0.0; 3]; 3];
            let mut m2 = [[0.0; 2]; 2];
            for a in 0..3 {
                m3[a][a] = 1.0 + next();
                for b in a + 1..3 {
                    m3[a][b] = 0.3 * next();
                    m3[b][a] = m3[a][b];
                }
            }
            for a in 0..2 {
                for b in 0..2 {
                    m2[a][b] = m3[a.min(b)][a.max(b)];
                }
            }
            let (r3, r2) = (invert(&m3).unwrap(), invert(&m2).unwrap());
            assert!(symmetric_bits(&r3), "{m3:?} -> {r3:?}");
            assert!(symmetric_bits(&r2), "{m2:?} -> {r2:?}");
            // The upper triangle gives the matrix back.
            assert_eq!(sym_matrix::<3>(&sym_of(&r3)), r3);
            assert_eq!(sym_matrix::<2>(&sym_of(&r2)), r2);
        }
    }
}

/// Eigenvalues of a symmetric 3x3 matrix, descending (closed form, Smith 1961: the
/// trigonometric solution of the characteristic cubic).
pub fn sym_eigenvalues3(m: &[[f64; 3]; 3]) -> [f64; 3] {
    let p1 = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    let q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    if p1 == 0.0 {
        let mut e = [m[0][0], m[1][1], m[2][2]];
        e.sort_by(|a, b| b.total_cmp(a));
        return e;
    }
    let p2 = (m[0][0] - q).powi(2) + (m[1][1] - q).powi(2) + (m[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let mut b = [[0.0; 3]; 3];
    for a in 0..3 {
        for c in 0..3 {
            b[a][c] = (m[a][c] - if a == c { q } else { 0.0 }) / p;
        }
    }
    let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
        - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let e2 = 3.0 * q - e1 - e3;
    [e1, e2, e3]
}

#[cfg(test)]
mod eigen_tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_matrix() {
        // R diag(3, -1, 0.5) R^T with R a rotation about z by 0.3 rad.
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let m = [
            [3.0 * c * c - s * s, (3.0 + 1.0) * c * s, 0.0],
            [(3.0 + 1.0) * c * s, 3.0 * s * s - c * c, 0.0],
            [0.0, 0.0, 0.5],
        ];
        let e = sym_eigenvalues3(&m);
        for (a, b) in e.iter().zip([3.0, 0.5, -1.0]) {
            assert!((a - b).abs() < 1e-12, "{e:?}");
        }
        assert_eq!(
            sym_eigenvalues3(&[[2.0, 0.0, 0.0], [0.0, -3.0, 0.0], [0.0, 0.0, 1.0]]),
            [2.0, 1.0, -3.0]
        );
    }
}
