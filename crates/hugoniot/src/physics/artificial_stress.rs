//! Monaghan (2000) / Gray, Monaghan & Swift (2001) artificial stress against the tensile
//! instability (docs/theory.md section 8).
//!
//! For particle i, in the principal frame of its stress sigma_i (tension positive), each
//! positive principal stress sigma'_aa gives R'_aa = -epsilon sigma'_aa / rho_i^2 (negative
//! ones give nothing); R_i is R' rotated back. The momentum sum gains
//!
//! ```text
//!     d v_i/dt += sum_j m_j (R_i + R_j) f_ij^n grad_i W_ij,   f_ij = W(r_ij) / W(dp)
//! ```
//!
//! with dp the particle spacing (here h_ij / h_factor, which follows the compression when h
//! varies): a short-range repulsion between particles in tension that stops them from
//! clumping. The pair term is symmetric times grad W, so momentum stays conserved; like the
//! paper, the energy equation does not carry it (it does a little work, reported in the
//! energy balance).

use crate::math::Matrix;
use crate::particles::Particles;
use rayon::prelude::*;

/// Eigen-decomposition of a symmetric D x D matrix by cyclic Jacobi rotations:
/// returns (eigenvalues, eigenvectors as columns).
pub fn sym_eigen<const D: usize>(m: &Matrix<D>) -> ([f64; D], Matrix<D>) {
    let mut a = *m;
    let mut v = crate::math::identity::<D>();
    for _sweep in 0..30 {
        let mut off = 0.0;
        for p in 0..D {
            for q in p + 1..D {
                off += a[p][q] * a[p][q];
            }
        }
        let scale: f64 = (0..D).map(|k| a[k][k] * a[k][k]).sum::<f64>() + off;
        if off <= 1e-30 * scale || off == 0.0 {
            break;
        }
        for p in 0..D {
            for q in p + 1..D {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..D {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..D {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for k in 0..D {
                    let (vkp, vkq) = (v[k][p], v[k][q]);
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    (std::array::from_fn(|k| a[k][k]), v)
}

/// R_i for every owned particle (see the module doc), from the in-plane block of
/// sigma = -p I + S, into `out` (its first n entries; the buffer is kept between steps).
pub fn artificial_stress<const D: usize>(
    p: &Particles<D>,
    n: usize,
    epsilon: f64,
    out: &mut Vec<Matrix<D>>,
) {
    out.clear();
    out.par_extend((0..n).into_par_iter().map(|i| {
        let sigma = super::momentum_energy::stress_block::<D>(p.pressure[i], &p.stress_dev[i]);
        let (lambda, vecs) = sym_eigen(&sigma);
        let rho2 = p.rho[i] * p.rho[i];
        let mut r = [[0.0; D]; D];
        for k in 0..D {
            if lambda[k] > 0.0 {
                let rk = -epsilon * lambda[k] / rho2;
                for a in 0..D {
                    for b in 0..D {
                        r[a][b] += rk * vecs[a][k] * vecs[b][k];
                    }
                }
            }
        }
        r
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises_symmetric_matrices() {
        let m: Matrix<3> = [[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, -1.0]];
        let (l, v) = sym_eigen(&m);
        for k in 0..3 {
            for a in 0..3 {
                let mv: f64 = (0..3).map(|b| m[a][b] * v[b][k]).sum();
                assert!((mv - l[k] * v[a][k]).abs() < 1e-12, "eigenpair {k}");
            }
        }
        let mut e = l;
        e.sort_by(|a, b| b.total_cmp(a));
        let closed = crate::math::sym_eigenvalues3(&m);
        for k in 0..3 {
            assert!((e[k] - closed[k]).abs() < 1e-12);
        }
    }
}
