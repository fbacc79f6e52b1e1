//! Jaumann (co-rotational) rate update of the deviatoric stress (docs/theory.md section 6;
//! seed 000 section 2.2; seed 001 eq. 1 with the plastic term handled by the return).
//!
//! dS^ab/dt = 2G (edot^ab - delta^ab edot^cc / 3) + S^ac omega^bc + omega^ac S^cb,
//!
//! i.e. dS/dt = 2G dev(edot) + S omega^T + omega S = 2G dev(edot) + omega S - S omega,
//! with edot = (L + L^T)/2, omega = (L - L^T)/2 and L^ab = d v^a / d x^b (1/s).
//! Units: S and G in Pa, dt in s. Sign convention: tension positive, S deviatoric.

/// One explicit (forward Euler) Jaumann step of `s` over `dt` with shear modulus `g`, from
/// the velocity gradient `l` (`l[a][b] = d v^a / d x^b`): its strain rate and spin, each
/// by its independent components.
#[inline]
pub fn jaumann_step(g: f64, l: &[[f64; 3]; 3], dt: f64, s: &mut [f64; 6]) {
    // The symmetric part, [xx, yy, zz, xy, yz, zx].
    let edot = super::from_mat(l);
    let spin = [
        0.5 * (l[0][1] - l[1][0]),
        0.5 * (l[1][2] - l[2][1]),
        0.5 * (l[2][0] - l[0][2]),
    ];
    step(g, &edot, &spin, dt, s);
}

/// The step on the six independent components of S and edot, [xx, yy, zz, xy, yz, zx],
/// and the three of the spin, [omega_xy, omega_yz, omega_zx].
///
/// The rotation term omega S - S omega is Q + Q^T with Q = omega S (S omega = -Q^T for a
/// symmetric S and an antisymmetric omega): symmetric and traceless, so only its six
/// independent components are formed, term by term (a third of the products of the 3 x 3
/// form). The trace of the result is removed explicitly so that round-off cannot build up
/// a spherical part.
#[inline]
fn step(g: f64, e: &[f64; 6], w: &[f64; 3], dt: f64, s: &mut [f64; 6]) {
    let [s00, s11, s22, s01, s12, s20] = *s;
    let [w01, w12, w20] = *w;
    let rot = [
        2.0 * (w01 * s01 - w20 * s20),
        2.0 * (w12 * s12 - w01 * s01),
        2.0 * (w20 * s20 - w12 * s12),
        w01 * (s11 - s00) + w12 * s20 - w20 * s12,
        w12 * (s22 - s11) + w20 * s01 - w01 * s20,
        w20 * (s00 - s22) + w01 * s12 - w12 * s01,
    ];
    // A third as a product (a division is a dozen cycles on the particle's critical path).
    const THIRD: f64 = 1.0 / 3.0;
    let tr = (e[0] + e[1] + e[2]) * THIRD;
    let g2 = 2.0 * g;
    let mut n = [0.0; 6];
    for c in 0..6 {
        let dev = if c < 3 { e[c] - tr } else { e[c] };
        n[c] = s[c] + dt * (g2 * dev + rot[c]);
    }
    let t = (n[0] + n[1] + n[2]) * THIRD;
    *s = [n[0] - t, n[1] - t, n[2] - t, n[3], n[4], n[5]];
}

#[cfg(test)]
mod tests {
    use super::super::{split, von_mises, StrainRate};
    use super::*;

    #[test]
    fn uniaxial_strain_elastic_loading() {
        let g = 4.0e10;
        let edot = 1.0e4;
        let dt = 1.0e-9;
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -edot;
        let mut s = [0.0; 6];
        let steps = 1000;
        for _ in 0..steps {
            jaumann_step(g, &grad_v, dt, &mut s);
        }
        let eps = edot * dt * steps as f64;
        let tol = 1e-9 * g * eps;
        assert!((s[0] + 4.0 / 3.0 * g * eps).abs() < tol, "{s:?}");
        assert!((s[1] - 2.0 / 3.0 * g * eps).abs() < tol);
        assert!((s[2] - 2.0 / 3.0 * g * eps).abs() < tol);
        assert!((s[0] + s[1] + s[2]).abs() < tol);
        assert_eq!(&s[3..], &[0.0; 3]);
        assert!((von_mises(&s) - 2.0 * g * eps).abs() < tol);
    }

    #[test]
    fn pure_rotation_rotates_and_preserves_von_mises() {
        // Rigid rotation at rate w about z: v = (-w y, w x, 0).
        let w = 1.0e3;
        let dt = 1.0e-7;
        let sv = 1.0e8;
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][1] = -w;
        grad_v[1][0] = w;
        let rate = split(&grad_v);
        assert_eq!(rate.edot, [[0.0; 3]; 3]);
        let mut s = [sv, -sv, 0.0, 0.0, 0.0, 0.0];
        let vm0 = von_mises(&s);
        jaumann_step(1.0e10, &grad_v, dt, &mut s);
        // R S R^T with angle theta = w dt: S_xy = 2 s sin(theta) cos(theta) ~ 2 s theta.
        let theta = w * dt;
        assert!((s[3] - 2.0 * sv * theta).abs() < 1e-12 * sv, "{s:?}");
        assert!((s[0] - sv).abs() < 1e-12 * sv);
        assert!((s[1] + sv).abs() < 1e-12 * sv);
        assert!(s[2].abs() < 1e-12 * sv && s[4] == 0.0 && s[5] == 0.0);
        let rel = (von_mises(&s) - vm0).abs() / vm0;
        assert!(rel < 10.0 * theta * theta, "relative change {rel}");

        // Many small steps follow the exact rotation to first order in dt.
        let mut s = [sv, -sv, 0.0, 0.0, 0.0, 0.0];
        let n = 1000;
        for _ in 0..n {
            jaumann_step(1.0e10, &grad_v, dt, &mut s);
        }
        let th = w * dt * n as f64;
        assert!((s[0] - sv * (2.0 * th).cos()).abs() < 1e-3 * sv);
        assert!((s[3] - sv * (2.0 * th).sin()).abs() < 1e-3 * sv);
    }

    /// The 3 x 3 form of the step, dS^ab/dt = 2G dev(edot)^ab + S^ac omega^bc +
    /// omega^ac S^cb summed over c, then symmetrised: the oracle of the six-component form.
    fn matrix_step(g: f64, rate: &StrainRate, dt: f64, s: &mut [f64; 6]) {
        let sm = crate::strength::to_mat(s);
        let (e, w) = (&rate.edot, &rate.omega);
        let tr = (e[0][0] + e[1][1] + e[2][2]) / 3.0;
        let mut new = sm;
        for a in 0..3 {
            for b in 0..3 {
                let mut v = 2.0 * g * (e[a][b] - if a == b { tr } else { 0.0 });
                for c in 0..3 {
                    v += sm[a][c] * w[b][c] + w[a][c] * sm[c][b];
                }
                new[a][b] += dt * v;
            }
        }
        *s = crate::strength::from_mat(&new);
        let t = (s[0] + s[1] + s[2]) / 3.0;
        for v in &mut s[..3] {
            *v -= t;
        }
    }

    #[test]
    fn six_components_match_the_matrix_form() {
        // Pseudo-random velocity gradients and deviatoric states: the six-component step
        // and the 3 x 3 one agree to round-off.
        let mut u = crate::math::uniform(0x2545_f491_4f6c_dd1d);
        let mut next = || u() * 2.0 - 1.0;
        for _ in 0..1000 {
            let l: [[f64; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| 1e5 * next()));
            let mut s0: [f64; 6] = std::array::from_fn(|_| 1e8 * next());
            let t = (s0[0] + s0[1] + s0[2]) / 3.0;
            for v in &mut s0[..3] {
                *v -= t;
            }
            let (g, dt) = (3e10, 1e-8 * (1.5 + next()));
            let mut want = s0;
            matrix_step(g, &split(&l), dt, &mut want);
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mut from_grad = s0;
            jaumann_step(g, &l, dt, &mut from_grad);
            for c in 0..6 {
                assert!(
                    (from_grad[c] - want[c]).abs() <= 1e-14 * scale,
                    "{from_grad:?} {want:?}"
                );
            }
            assert!((from_grad[0] + from_grad[1] + from_grad[2]).abs() <= 1e-15 * scale);
        }
    }

    /// Invariants of a deviatoric tensor: J2 = S:S/2 and J3 = det S.
    fn invariants(s: &[f64; 6]) -> (f64, f64) {
        let m = crate::strength::to_mat(s);
        let j2 = 0.5 * m.iter().flatten().map(|v| v * v).sum::<f64>();
        let j3 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        (j2, j3)
    }

    #[test]
    fn rigid_rotation_leaves_the_invariants_unchanged() {
        // A general deviatoric state spun by a rigid rotation about an oblique axis (a
        // quarter turn): no strain rate, so J2 and J3 must not change. Explicit steps change
        // them by O(dt) in all; the change must shrink tenfold with a tenfold smaller step.
        let s0 = [2.0e8, -0.5e8, -1.5e8, 0.7e8, -0.3e8, 0.4e8];
        let (j2, j3) = invariants(&s0);
        let w = [0.3, -0.5, 0.8]; // angular velocity, rad/s
        let spin = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
        let turn = std::f64::consts::FRAC_PI_2 / (w.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let errors: Vec<(f64, f64)> = [20_000, 200_000]
            .iter()
            .map(|&n| {
                let mut s = s0;
                for _ in 0..n {
                    jaumann_step(27.6e9, &spin, turn / n as f64, &mut s);
                }
                assert!((s[0] - s0[0]).abs() > 1e7, "the state did not rotate");
                let (k2, k3) = invariants(&s);
                ((k2 / j2 - 1.0).abs(), (k3 / j3 - 1.0).abs())
            })
            .collect();
        assert!(errors[1].0 < 1e-4 && errors[1].1 < 1e-4, "{errors:?}");
        assert!(
            errors[1].0 < errors[0].0 / 5.0 && errors[1].1 < errors[0].1 / 5.0,
            "{errors:?}"
        );
    }

    #[test]
    fn simple_shear_matches_the_analytic_elastic_solution() {
        // v_x = gamma_dot y. For a hypoelastic solid with the Jaumann rate the exact
        // solution is S_xy = G sin(gamma), S_xx = -S_yy = G (1 - cos(gamma)), gamma =
        // gamma_dot t (Dienes 1979), the oscillation that objective-rate studies quote.
        let g = 1.0e9;
        let gamma_dot = 1.0e4;
        let grad = [[0.0, gamma_dot, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        let mut s = [0.0; 6];
        let t_end = 2.0 / gamma_dot; // gamma = 2
        let n = 200_000;
        for _ in 0..n {
            jaumann_step(g, &grad, t_end / n as f64, &mut s);
        }
        let gamma: f64 = 2.0;
        let (sxy, sxx) = (g * gamma.sin(), g * (1.0 - gamma.cos()));
        assert!((s[3] - sxy).abs() < 1e-4 * g, "S_xy {} vs {sxy}", s[3]);
        assert!((s[0] - sxx).abs() < 1e-4 * g, "S_xx {} vs {sxx}", s[0]);
        assert!((s[1] + sxx).abs() < 1e-4 * g, "S_yy {} vs {}", s[1], -sxx);
        assert!(s[2].abs() < 1e-9 * g);
    }
}
