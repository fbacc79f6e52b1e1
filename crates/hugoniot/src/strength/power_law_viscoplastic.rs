//! Power-law viscoplasticity (docs/theory.md section 6; seed 001 eq. 1-2):
//!
//! epsdot_p = epsdot0 (sigma_eq / g(eps_p))^(1/m),
//! g(eps_p) = sigma0 (1 - alpha (T - T0)) (1 + eps_p / eps0)^n.
//!
//! Implicit (backward Euler) integration per step: with the trial (elastic) equivalent stress
//! sigma_trial after the Jaumann update, find the plastic increment deps >= 0 such that
//!
//! f(deps) = sigma_trial - 3 G deps - g(eps_p + deps) (deps / (dt epsdot0))^m = 0,
//!
//! i.e. the returned stress sigma_trial - 3G deps equals the flow stress at the step's plastic
//! rate deps/dt. The root lies in [0, sigma_trial/(3G)]. It is solved in the variable
//! u = ln(deps / (dt epsdot0)), in which f is smooth and (for n >= 0) monotone, by Newton's
//! method safeguarded by bisection on a bracket; this resolves the nearly rate-independent
//! case m = 0.01 for any dt, including roots far below the rounding of sigma_trial.
//! S is then scaled by (sigma_trial - 3G deps)/sigma_trial.
//! Units: sigma0, G in Pa; epsdot0 in 1/s; alpha in 1/K; T, T0 in K; eps0, n, m dimensionless.

use super::{
    check_shear_modulus, nonnegative, positive, von_mises, StrengthContext, StrengthModel,
    StrengthState,
};
use crate::material::model::{required, Model, Param, ParamError};

/// Parameters of the power-law viscoplastic model (seed 001 eq. 2):
/// `strength = { model = "power_law_viscoplastic", shear_modulus, sigma0, eps0, n, m,
/// reference_strain_rate, alpha, reference_temperature }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    pub shear_modulus: f64,
    pub sigma0: f64,
    pub eps0: f64,
    pub n: f64,
    pub m: f64,
    pub reference_strain_rate: f64,
    pub alpha: f64,
    pub reference_temperature: f64,
}

impl Model for PowerLaw {
    const NAME: &'static str = "power_law_viscoplastic";
    const PARAMS: &'static [Param] = &[
        required("shear_modulus", "Pa", "shear modulus G"),
        required("sigma0", "Pa", "reference flow stress sigma0"),
        required("eps0", "", "reference plastic strain eps0"),
        required("n", "", "hardening exponent n"),
        required("m", "", "rate-sensitivity exponent m"),
        required("reference_strain_rate", "1/s", "reference plastic strain rate epsdot0"),
        required("alpha", "1/K", "thermal-softening coefficient alpha"),
        required("reference_temperature", "K", "reference temperature T0"),
    ];
    fn from_values(v: &[f64]) -> Self {
        PowerLaw {
            shear_modulus: v[0],
            sigma0: v[1],
            eps0: v[2],
            n: v[3],
            m: v[4],
            reference_strain_rate: v[5],
            alpha: v[6],
            reference_temperature: v[7],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![
            self.shear_modulus,
            self.sigma0,
            self.eps0,
            self.n,
            self.m,
            self.reference_strain_rate,
            self.alpha,
            self.reference_temperature,
        ]
    }
    fn check(&self) -> Result<(), ParamError> {
        check_shear_modulus("shear_modulus", self.shear_modulus)?;
        nonnegative("sigma0", self.sigma0)?;
        positive("eps0", self.eps0)?;
        positive("reference_strain_rate", self.reference_strain_rate)?;
        positive("reference_temperature", self.reference_temperature)
    }
}

impl StrengthModel for PowerLaw {
    fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
    /// The reference flow stress g(eps_p, T) (the rate-independent limit).
    fn yield_stress(&self, state: &StrengthState, _ctx: &StrengthContext) -> f64 {
        self.g(state.plastic_strain, state.temperature)
    }
    /// The implicit viscoplastic return (module doc).
    #[inline]
    fn plastic_correction(
        &self,
        s: &mut [f64; 6],
        _g: f64,
        state: &StrengthState,
        ctx: &StrengthContext,
    ) -> Option<(f64, f64)> {
        let trial = von_mises(s);
        let r = self.solve(trial, state.plastic_strain, state.temperature, ctx.dt);
        if r.deps > 0.0 && trial > 0.0 {
            let f = r.sigma / trial;
            for v in s.iter_mut() {
                *v *= f;
            }
        }
        Some((r.deps, r.sigma))
    }
    fn describe(&self) -> String {
        let PowerLaw {
            shear_modulus,
            sigma0,
            eps0,
            n,
            m,
            reference_strain_rate,
            alpha,
            reference_temperature,
        } = *self;
        format!(
            "G = {} GPa, sigma0 = {} MPa, eps0 = {eps0}, n = {n}, \
             m = {m}, eps_dot0 = {reference_strain_rate} 1/s, alpha = {alpha} 1/K, \
             T_ref = {reference_temperature} K",
            shear_modulus / 1e9,
            sigma0 / 1e6
        )
    }
}

/// Result of the implicit plastic solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticStep {
    /// Equivalent plastic strain increment over the step (>= 0).
    pub deps: f64,
    /// Returned equivalent stress sigma_trial - 3G deps, Pa.
    pub sigma: f64,
    /// |f(deps)| / sigma_trial at the solution (0 when no flow).
    pub residual: f64,
}

impl PowerLaw {
    /// Thermal factor 1 - alpha (T - T0), clamped at 0.
    fn thermal(&self, t: f64) -> f64 {
        (1.0 - self.alpha * (t - self.reference_temperature)).max(0.0)
    }

    /// Reference flow stress g(eps_p, T), Pa (seed 001 eq. 2).
    pub fn g(&self, eps_p: f64, t: f64) -> f64 {
        self.sigma0 * self.thermal(t) * (1.0 + eps_p.max(0.0) / self.eps0).powf(self.n)
    }

    /// Flow stress at plastic rate `epsdot_p`: g (epsdot_p / epsdot0)^m, Pa.
    pub fn flow_stress(&self, eps_p: f64, epsdot_p: f64, t: f64) -> f64 {
        self.g(eps_p, t) * (epsdot_p.max(0.0) / self.reference_strain_rate).powf(self.m)
    }

    /// Solves f(deps) = 0 (module docs) for trial stress `sigma_trial` over `dt`.
    pub fn solve(&self, sigma_trial: f64, eps_p: f64, t: f64, dt: f64) -> PlasticStep {
        let g3 = 3.0 * self.shear_modulus;
        let none = PlasticStep {
            deps: 0.0,
            sigma: sigma_trial,
            residual: 0.0,
        };
        if sigma_trial <= 0.0 || dt <= 0.0 || g3 <= 0.0 {
            return none;
        }
        let dmax = sigma_trial / g3;
        let g0 = self.g(eps_p, t);
        if g0 <= 0.0 {
            // No strength left: full relaxation.
            return PlasticStep {
                deps: dmax,
                sigma: 0.0,
                residual: 0.0,
            };
        }
        let scale = dt * self.reference_strain_rate;
        let m = self.m;
        // f(u) and f'(u) with deps = scale e^u.
        let eval = |u: f64| -> (f64, f64) {
            let d = scale * u.exp();
            let eps = eps_p + d;
            let gg = self.g(eps, t);
            let dg = if self.n != 0.0 {
                self.n * gg / (self.eps0 + eps)
            } else {
                0.0
            };
            let r = (m * u).exp();
            let f = sigma_trial - g3 * d - gg * r;
            let fp = -g3 * d - dg * d * r - gg * m * r;
            (f, fp)
        };
        let u_hi0 = (dmax / scale).ln();
        let mut hi = u_hi0;
        let (f_hi, _) = eval(hi);
        if f_hi >= 0.0 {
            // Only possible through round-off: the whole trial stress relaxes.
            return PlasticStep {
                deps: dmax,
                sigma: 0.0,
                residual: f_hi.abs() / sigma_trial,
            };
        }
        // Lower bracket: the root has g0 e^(m u) <= sigma_trial, so start from there.
        let mut lo = ((sigma_trial / g0).ln() / m).min(hi) - 1.0;
        let mut step = 1.0;
        let mut tries = 0;
        while eval(lo).0 <= 0.0 {
            hi = lo;
            step *= 2.0;
            lo -= step;
            tries += 1;
            if tries > 200 {
                return none;
            }
        }
        let mut u = 0.5 * (lo + hi);
        let tol = 1e-13 * sigma_trial;
        let mut f = 0.0;
        for _ in 0..200 {
            let (fu, fp) = eval(u);
            f = fu;
            if f.abs() <= tol {
                break;
            }
            if f > 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            if hi - lo <= 1e-15 * (1.0 + u.abs()) {
                break;
            }
            let newton = if fp < 0.0 { u - f / fp } else { f64::NAN };
            u = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        let deps = (scale * u.exp()).min(dmax);
        PlasticStep {
            deps,
            sigma: (sigma_trial - g3 * deps).max(0.0),
            residual: f.abs() / sigma_trial,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{update, von_mises, StrengthContext, StrengthState};
    use super::*;
    use crate::material::Strength;

    fn model(m: f64, n: f64) -> PowerLaw {
        PowerLaw {
            shear_modulus: 4.0e10,
            sigma0: 1.0e9,
            eps0: 0.01,
            n,
            m,
            reference_strain_rate: 1.0e3,
            alpha: 0.0,
            reference_temperature: 300.0,
        }
    }

    fn strength(p: &PowerLaw) -> Strength {
        Strength::PowerLawViscoplastic(*p)
    }

    /// Steady uniaxial-strain flow at total rate edot: returns the final von Mises stress.
    fn steady_flow(p: &PowerLaw, edot: f64) -> (f64, StrengthState) {
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -edot;
        let mut st = StrengthState {
            temperature: 300.0,
            ..Default::default()
        };
        let dt = 1e-8;
        for _ in 0..2000 {
            update(
                &strength(p),
                &StrengthContext::at_rest(None, 7800.0, &grad_v, dt),
                &mut st,
            );
        }
        (von_mises(&st.stress_dev), st)
    }

    #[test]
    fn rate_independent_limit() {
        let edot = 1.0e4;
        let mut prev = f64::INFINITY;
        for &m in &[0.2, 0.1, 0.05, 0.01] {
            let p = model(m, 0.0);
            let (seq, st) = steady_flow(&p, edot);
            // Steady flow: the plastic rate is 2/3 edot and sigma = g (epsdot_p/epsdot0)^m.
            let epsdot_p = 2.0 / 3.0 * edot;
            assert!((st.plastic_strain_rate - epsdot_p).abs() < 1e-4 * epsdot_p);
            let expected = p.flow_stress(0.0, epsdot_p, 300.0);
            assert!(
                (seq - expected).abs() < 1e-4 * expected,
                "m {m}: {seq} {expected}"
            );
            let dev = (seq / p.sigma0 - 1.0).abs();
            assert!(dev < prev);
            prev = dev;
        }
        assert!(prev < 0.02, "m = 0.01 flow stress within 2% of g: {prev}");
    }

    #[test]
    fn large_step_small_m_converges() {
        for &n in &[0.0, 0.1] {
            let p = model(0.01, n);
            for &sig in &[2.0e9, 1.0e9, 0.99e9, 0.5e9, 1e3] {
                for &dt in &[1e-6, 1e-9, 1e-3] {
                    let r = p.solve(sig, 0.05, 300.0, dt);
                    assert!(r.deps.is_finite() && r.sigma.is_finite());
                    assert!(r.deps >= 0.0 && r.deps <= sig / (3.0 * p.shear_modulus));
                    assert!(r.residual < 1e-10, "sig {sig} dt {dt}: {r:?}");
                    if r.deps < 1e-300 {
                        continue; // deps underflows; the residual above is in log space.
                    }
                    // Check the residual independently.
                    let f = sig
                        - 3.0 * p.shear_modulus * r.deps
                        - p.g(0.05 + r.deps, 300.0)
                            * (r.deps / (dt * p.reference_strain_rate)).powf(p.m);
                    assert!(f.abs() < 1e-10 * sig, "{f}");
                }
            }
        }
        // dt = 1e-6, m = 0.01, trial 2 g: the returned stress is close to g (rate limit).
        let p = model(0.01, 0.0);
        let r = p.solve(2.0e9, 0.0, 300.0, 1e-6);
        assert!((r.sigma / 1.0e9 - 1.0).abs() < 0.05, "{r:?}");
    }

    #[test]
    fn thermal_softening_to_zero_relaxes() {
        let mut p = model(0.1, 0.0);
        p.alpha = 1e-3;
        let r = p.solve(1e9, 0.0, 1300.0, 1e-8);
        assert_eq!(r.sigma, 0.0);
        assert!((r.deps - 1e9 / (3.0 * p.shear_modulus)).abs() < 1e-15);
    }
}
