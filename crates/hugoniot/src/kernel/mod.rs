//! Smoothing kernels with support radius 2h (docs/theory.md section 3).
//!
//! Each kernel is W(r, h) = sigma_d / h^d * f(q), q = r/h, with f vanishing at q = 2.
//! `grad_i W_ij = dW/dr (r_ij, h_ij) * x_ij / r_ij` with x_ij = x_i - x_j, so the gradient
//! is exactly antisymmetric in i, j: negating x_ij negates every component bit for bit.

use crate::scenario::KernelKind;
use std::f64::consts::PI;

/// A smoothing kernel of one kind in dimension `dim`.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    pub kind: KernelKind,
    /// Normalisation sigma_d (the kernel is sigma_d / h^d * f(q)).
    sigma: f64,
    dim: i32,
}

/// The support radius in units of h.
pub const SUPPORT: f64 = 2.0;

/// `$run(kind, dim, args...)` with the kernel's kind and dimension as constants, matched
/// here once, so that `shape_of` is straight arithmetic inside the loop `$run` holds.
macro_rules! by_shape {
    ($k:expr, $run:ident($($arg:expr),*)) => {
        match ($k.kind, $k.dim) {
            (KernelKind::CubicSpline, 1) => $run(KernelKind::CubicSpline, 1, $($arg),*),
            (KernelKind::CubicSpline, 2) => $run(KernelKind::CubicSpline, 2, $($arg),*),
            (KernelKind::CubicSpline, _) => $run(KernelKind::CubicSpline, 3, $($arg),*),
            (KernelKind::WendlandC2, 1) => $run(KernelKind::WendlandC2, 1, $($arg),*),
            (KernelKind::WendlandC2, 2) => $run(KernelKind::WendlandC2, 2, $($arg),*),
            (KernelKind::WendlandC2, _) => $run(KernelKind::WendlandC2, 3, $($arg),*),
            (KernelKind::WendlandC4, 1) => $run(KernelKind::WendlandC4, 1, $($arg),*),
            (KernelKind::WendlandC4, 2) => $run(KernelKind::WendlandC4, 2, $($arg),*),
            (KernelKind::WendlandC4, _) => $run(KernelKind::WendlandC4, 3, $($arg),*),
        }
    };
}

/// The order of the products of a pair loop's gradient factor, which sets its bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GradOrder {
    /// sigma h^-d times h^-1 W' / r: pass 1's (which its AVX-512 register loop repeats).
    Pass1,
    /// sigma h^-(d+1) W' / r, that of `grad_over_r_lanes`: pass 2's, also in the fused
    /// passes, whose gradient factor must be pass 2's.
    Pass2,
}

impl Kernel {
    /// The normalisation sigma_d (for pair loops that evaluate the shape themselves).
    pub(crate) fn sigma(&self) -> f64 {
        self.sigma
    }

    pub fn new(kind: KernelKind, dim: usize) -> Kernel {
        let sigma = match (kind, dim) {
            // Monaghan & Lattanzio (1985); seed 000, seed 002 eq. 6.
            (KernelKind::CubicSpline, 1) => 2.0 / 3.0,
            (KernelKind::CubicSpline, 2) => 10.0 / (7.0 * PI),
            (KernelKind::CubicSpline, 3) => 1.0 / PI,
            // Wendland (1995), normalisations from Dehnen & Aly (2012) Table 1, with their
            // support H = 2h: C2 1D 5/(4H), 2D 7/(pi H^2), 3D 21/(2 pi H^3).
            (KernelKind::WendlandC2, 1) => 5.0 / 8.0,
            (KernelKind::WendlandC2, 2) => 7.0 / (4.0 * PI),
            (KernelKind::WendlandC2, 3) => 21.0 / (16.0 * PI),
            // C4: 1D 3/(2H), 2D 9/(pi H^2), 3D 495/(32 pi H^3).
            (KernelKind::WendlandC4, 1) => 3.0 / 4.0,
            (KernelKind::WendlandC4, 2) => 9.0 / (4.0 * PI),
            (KernelKind::WendlandC4, 3) => 495.0 / (256.0 * PI),
            _ => panic!("kernel dimension must be 1, 2 or 3"),
        };
        Kernel {
            kind,
            sigma,
            dim: dim as i32,
        }
    }

    /// f(q) and df/dq for q = r/h >= 0.
    /// (f(q), f'(q)) of the kernel shape, 0 beyond the support. Branch-free (clamped
    /// polynomials): the pair loops evaluate it for neighbours at random q, where an
    /// `if q < 1` is mispredicted often enough to cost more than the arithmetic.
    #[inline(always)]
    fn shape(&self, q: f64) -> (f64, f64) {
        Self::shape_of(self.kind, self.dim, q)
    }

    /// `shape` for a kind and dimension given apart, so that a loop over many pairs can
    /// match them once outside (see `grad_over_r_lanes`).
    #[inline(always)]
    fn shape_of(kind: KernelKind, dim: i32, q: f64) -> (f64, f64) {
        match kind {
            KernelKind::CubicSpline => {
                // 1 - 1.5 q^2 + 0.75 q^3 = (2 - q)^3 / 4 - (1 - q)^3 on [0, 1], (2 - q)^3 / 4
                // on [1, 2].
                let t = (2.0 - q).max(0.0);
                let u = (1.0 - q).max(0.0);
                let (t2, u2) = (t * t, u * u);
                (0.25 * t2 * t - u2 * u, -0.75 * t2 + 3.0 * u2)
            }
            KernelKind::WendlandC2 => {
                let t = (1.0 - 0.5 * q).max(0.0);
                if dim == 1 {
                    let t2 = t * t;
                    (
                        t2 * t * (1.0 + 1.5 * q),
                        -1.5 * t2 * (1.0 + 1.5 * q) + 1.5 * t2 * t,
                    )
                } else {
                    let t3 = t * t * t;
                    (t3 * t * (1.0 + 2.0 * q), -5.0 * q * t3)
                }
            }
            KernelKind::WendlandC4 => {
                let t = (1.0 - 0.5 * q).max(0.0);
                if dim == 1 {
                    let t4 = t * t * t * t;
                    let p = 1.0 + 2.5 * q + 2.0 * q * q;
                    (t4 * t * p, -2.5 * t4 * p + t4 * t * (2.5 + 4.0 * q))
                } else {
                    let t5 = t * t * t * t * t;
                    let p = 1.0 + 3.0 * q + 35.0 / 12.0 * q * q;
                    (t5 * t * p, -3.0 * t5 * p + t5 * t * (3.0 + 35.0 / 6.0 * q))
                }
            }
        }
    }

    #[inline(always)]
    fn pow(x: f64, n: i32) -> f64 {
        match n {
            1 => x,
            2 => x * x,
            3 => x * (x * x),
            4 => {
                let x2 = x * x;
                x2 * x2
            }
            _ => x.powi(n),
        }
    }

    /// W(r, h), in 1/m^d.
    #[inline(always)]
    pub fn w(&self, r: f64, h: f64) -> f64 {
        let norm = self.sigma / Self::pow(h, self.dim);
        norm * self.shape(r / h).0
    }

    /// dW/dr (r, h), in 1/m^(d+1); negative inside the support.
    #[inline(always)]
    pub fn dw_dr(&self, r: f64, h: f64) -> f64 {
        let norm = self.sigma / Self::pow(h, self.dim + 1);
        norm * self.shape(r / h).1
    }

    /// W and dW/dr together (one evaluation of the polynomial).
    #[inline(always)]
    pub fn w_and_dw(&self, r: f64, h: f64) -> (f64, f64) {
        let inv_h = 1.0 / h;
        let norm = self.sigma * Self::pow(inv_h, self.dim);
        let (f, df) = self.shape(r * inv_h);
        (norm * f, norm * inv_h * df)
    }

    /// grad_i W(x_i - x_j, h): dW/dr * x_ij / r (zero at r = 0).
    /// (dW/dr)/r at distance r with 1/h = `inv_h` (0 at r = 0): grad_i W = this x_ij. Two
    /// divisions fewer than `gradient` when 1/h is at hand.
    #[inline(always)]
    pub fn grad_over_r(&self, r: f64, inv_h: f64) -> f64 {
        if r > 0.0 {
            let norm = self.sigma * Self::pow(inv_h, self.dim + 1);
            norm * self.shape(r * inv_h).1 / r
        } else {
            0.0
        }
    }

    /// `grad_over_r` of many pairs, with 1/r given too (the pair loops get every reciprocal
    /// of a pair from one division): `out[k] = sigma inv_h^(d+1) f'(r inv_h) inv_r`, 0 where
    /// r = 0 (inv_r is then ignored), over the shortest of the slices. The kind and
    /// dimension are matched once, outside the loop, so that the loop is straight
    /// arithmetic the compiler vectorises.
    #[inline(always)]
    pub fn grad_over_r_lanes(&self, r: &[f64], inv_h: &[f64], inv_r: &[f64], out: &mut [f64]) {
        #[inline(always)]
        fn run(
            kind: KernelKind,
            dim: i32,
            sigma: f64,
            r: &[f64],
            inv_h: &[f64],
            inv_r: &[f64],
            out: &mut [f64],
        ) {
            for (((o, &r), &ih), &ir) in out.iter_mut().zip(r).zip(inv_h).zip(inv_r) {
                let norm = sigma * Kernel::pow(ih, dim + 1);
                let g = norm * Kernel::shape_of(kind, dim, r * ih).1 * ir;
                *o = if r > 0.0 { g } else { 0.0 };
            }
        }
        let s = self.sigma;
        by_shape!(self, run(s, r, inv_h, inv_r, out))
    }

    /// W into `w` and (dW/dr)/r into `f` of many pairs from r, 1/h and 1/r (see
    /// `grad_over_r_lanes`; the gradient factor is 0 at r = 0), from one evaluation of the
    /// shape, over the shortest of the slices. The order of the factor's products sets its
    /// bits (`GradOrder`). A constant at every call: the branch folds away.
    #[inline(always)]
    pub fn w_and_grad_over_r_lanes(
        &self,
        r: &[f64],
        inv_h: &[f64],
        inv_r: &[f64],
        w: &mut [f64],
        f: &mut [f64],
        order: GradOrder,
    ) {
        let grad_order = order == GradOrder::Pass2;
        #[inline(always)]
        #[allow(clippy::too_many_arguments)]
        fn run(
            kind: KernelKind,
            dim: i32,
            sigma: f64,
            grad_order: bool,
            r: &[f64],
            inv_h: &[f64],
            inv_r: &[f64],
            w: &mut [f64],
            f: &mut [f64],
        ) {
            let pairs = w.iter_mut().zip(f.iter_mut()).zip(r).zip(inv_h).zip(inv_r);
            for ((((wo, fo), &r), &ih), &ir) in pairs {
                let norm = sigma * Kernel::pow(ih, dim);
                let (s, ds) = Kernel::shape_of(kind, dim, r * ih);
                *wo = norm * s;
                let g = if grad_order {
                    sigma * Kernel::pow(ih, dim + 1) * ds * ir
                } else {
                    norm * ih * ds * ir
                };
                *fo = if r > 0.0 { g } else { 0.0 };
            }
        }
        let s = self.sigma;
        by_shape!(self, run(s, grad_order, r, inv_h, inv_r, w, f))
    }

    /// grad_i W(x_ij, h): `grad_over_r` times x_ij (0 at r = 0).
    #[inline(always)]
    pub fn gradient<const D: usize>(&self, x_ij: &[f64; D], r: f64, h: f64) -> [f64; D] {
        let f = self.grad_over_r(r, 1.0 / h);
        std::array::from_fn(|k| f * x_ij[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: [KernelKind; 3] = [
        KernelKind::CubicSpline,
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
    ];

    /// Integral of W over R^d by radial quadrature: int_0^2h W(r) S_d r^(d-1) dr, with
    /// S_d = 2, 2 pi, 4 pi (composite Simpson, 20000 intervals).
    fn radial_integral(k: &Kernel, dim: usize, h: f64) -> f64 {
        let n = 20000;
        let b = SUPPORT * h;
        let dr = b / n as f64;
        let surface = match dim {
            1 => 2.0,
            2 => 2.0 * PI,
            _ => 4.0 * PI,
        };
        let f = |r: f64| k.w(r, h) * surface * r.powi(dim as i32 - 1);
        let mut s = f(0.0) + f(b);
        for i in 1..n {
            let r = i as f64 * dr;
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(r);
        }
        s * dr / 3.0
    }

    #[test]
    fn kernels_integrate_to_one() {
        for kind in KINDS {
            for dim in 1..=3 {
                let k = Kernel::new(kind, dim);
                let i = radial_integral(&k, dim, 0.37);
                assert!((i - 1.0).abs() < 1e-6, "{kind:?} {dim}D integrates to {i}");
            }
        }
    }

    #[test]
    fn kernel_is_smooth_and_compact() {
        for kind in KINDS {
            for dim in 1..=3 {
                let k = Kernel::new(kind, dim);
                let h = 1.0;
                assert_eq!(k.w(2.0 * h, h), 0.0);
                assert_eq!(k.w(2.5 * h, h), 0.0);
                assert!(k.w(1.999 * h, h) >= 0.0);
                // The analytic derivative matches a finite difference everywhere.
                for i in 1..200 {
                    let r = i as f64 * 0.01;
                    let d = 1e-6;
                    let fd = (k.w(r + d, h) - k.w(r - d, h)) / (2.0 * d);
                    assert!((fd - k.dw_dr(r, h)).abs() < 1e-6, "{kind:?} {dim}D r={r}");
                    let (w, dw) = k.w_and_dw(r, h);
                    assert!((w - k.w(r, h)).abs() <= 1e-15 * w.abs().max(1.0));
                    assert!((dw - k.dw_dr(r, h)).abs() <= 1e-14 * dw.abs().max(1.0));
                }
            }
        }
    }

    #[test]
    fn pow_has_the_bits_of_powi() {
        for x in [0.1f64, 1.2e-5, 3.7, 1.0 / 3.0, 2.5e-4 * 1.2] {
            for n in 1..=4 {
                // black_box: a run-time exponent, as the kernel had (a constant one is expanded
                // by the compiler, not always in the same order).
                let p = x.powi(std::hint::black_box(n));
                assert_eq!(Kernel::pow(x, n).to_bits(), p.to_bits(), "{x}^{n}");
            }
        }
    }

    #[test]
    fn gradient_is_exactly_antisymmetric() {
        let k = Kernel::new(KernelKind::CubicSpline, 3);
        let xi = [0.1234567, -0.3, 0.77];
        let xj = [0.2, -0.1111, 0.6543];
        let xij: [f64; 3] = std::array::from_fn(|a| xi[a] - xj[a]);
        let xji: [f64; 3] = std::array::from_fn(|a| xj[a] - xi[a]);
        let r = xij.iter().map(|v| v * v).sum::<f64>().sqrt();
        let rj = xji.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert_eq!(r.to_bits(), rj.to_bits());
        let gi = k.gradient(&xij, r, 0.2);
        let gj = k.gradient(&xji, rj, 0.2);
        for a in 0..3 {
            assert_eq!(gi[a].to_bits(), (-gj[a]).to_bits());
        }
    }

    /// Lattice sums of W (should be 1) and of the gradient's first moment
    /// -sum_j V (x_j - x_i) dW/dx (should be 1 in each direction) on a regular lattice.
    /// Their departures from 1 are the lattice bias that makes waves run fast with the
    /// plain cubic spline at h = 1.2 dx, and that the gradient correction removes.
    #[test]
    fn lattice_sums_reported() {
        for kind in KINDS {
            for dim in 1..=3usize {
                for hf in [1.2, 2.0] {
                    let k = Kernel::new(kind, dim);
                    let dx = 1.0;
                    let h = hf * dx;
                    let n = 4i64;
                    let mut sum_w = 0.0;
                    let mut moment = 0.0;
                    let range = -n..=n;
                    let ys: Vec<i64> = if dim >= 2 {
                        range.clone().collect()
                    } else {
                        vec![0]
                    };
                    let zs: Vec<i64> = if dim >= 3 {
                        range.clone().collect()
                    } else {
                        vec![0]
                    };
                    for i in range.clone() {
                        for &j in &ys {
                            for &l in &zs {
                                let x = [i as f64 * dx, j as f64 * dx, l as f64 * dx];
                                let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                                sum_w += k.w(r, h) * dx.powi(dim as i32);
                                // With i at the origin and j at x, x_ij = -x, so the
                                // velocity gradient of v = x is
                                // -sum V x_ij (dW/dr x_ij / r) = -sum V dW/dr x^2 / r.
                                if r > 0.0 {
                                    moment -= dx.powi(dim as i32) * k.dw_dr(r, h) * x[0] * x[0] / r;
                                }
                            }
                        }
                    }
                    println!(
                        "lattice sums {:>12} {}D h = {:.1} dx: sum W V = {:.6}, first moment = {:.6}",
                        kind.name(),
                        dim,
                        hf,
                        sum_w,
                        moment
                    );
                    // The sums are close to one but not equal to it: that is the bias.
                    assert!(
                        (sum_w - 1.0).abs() < 0.05,
                        "{kind:?} {dim}D sum W = {sum_w}"
                    );
                    assert!(
                        (moment - 1.0).abs() < 0.1,
                        "{kind:?} {dim}D moment = {moment}"
                    );
                }
            }
        }
    }
}
