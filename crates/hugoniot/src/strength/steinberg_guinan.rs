//! Steinberg-Guinan strength (D. J. Steinberg, S. G. Cochran and M. W. Guinan, "A
//! constitutive model for metals applicable at high-strain rate", J. Appl. Phys. 51 (1980)
//! 1498, eq. 1-4 and 7): the shear modulus and the yield stress scale with pressure and
//! temperature, the yield stress work-hardens up to Y_max, and both vanish at melt.
//!
//! ```text
//! eta = rho/rho0
//! f   = 1 + (G'_p/G0) p eta^(-1/3) + (G'_T/G0)(T - 300 K)            (clamped at 0)
//! G   = G0 f
//! Y   = min(Y0 [1 + beta (eps_p + eps_i)]^n, Y_max) f
//! T_m = T_m0 exp(2 a (1 - 1/eta)) eta^(2 (gamma0 - a - 1/3))          (Lindemann law)
//! G = Y = 0 for T >= T_m
//! ```
//!
//! Steinberg et al. (1980) take the yield stress to scale like the shear modulus
//! (Y'_p/Y0 = G'_p/G0, Y'_T/Y0 = G'_T/G0, their eq. 2): the model has one factor f, and
//! the Y'_p of Steinberg (1996) follows from it (Y'_p = Y0 G'_p/G0). The model is rate
//! independent (valid above about 1e5 1/s). The temperature is the particle's (the body's
//! initial temperature plus plastic-work heating, as for Johnson-Cook); the pressure is
//! the EOS pressure at the start of the step. The plastic correction is the von Mises
//! radial return to Y ([`super::radial_return`]).
//!
//! Units: G0, Y0, Y_max, G and Y in Pa; G'_p (`dG_dp`) dimensionless; G'_T (`dG_dT`) in
//! Pa/K; T, T_m0 in K; beta, n, eps_i, a, gamma0 dimensionless.

use super::{
    check_shear_modulus, nonnegative, positive, radial_return, StrengthContext, StrengthModel,
    StrengthState,
};
use crate::material::model::{ensure, optional, required, Model, Param, ParamError};

/// The reference temperature of the temperature terms, K (Steinberg et al. 1980).
pub const REFERENCE_TEMPERATURE: f64 = 300.0;

/// `strength = { model = "steinberg_guinan", G0, Y0, Y_max, beta, n, eps_i, dG_dp, dG_dT,
/// T_m0, a, gamma0 }` (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteinbergGuinan {
    /// G0, Pa.
    pub g0: f64,
    /// Y0, Pa.
    pub y0: f64,
    /// Y_max, Pa.
    pub y_max: f64,
    pub beta: f64,
    pub n: f64,
    /// Initial equivalent plastic strain eps_i.
    pub eps_i: f64,
    /// G'_p = dG/dp (dimensionless).
    pub dg_dp: f64,
    /// G'_T = dG/dT, Pa/K.
    pub dg_dt: f64,
    /// T_m0, K.
    pub t_m0: f64,
    /// a, the coefficient of the volume dependence of gamma in the melt law.
    pub a: f64,
    /// gamma0, the Gruneisen coefficient at rho0.
    pub gamma0: f64,
}

impl Model for SteinbergGuinan {
    const NAME: &'static str = "steinberg_guinan";
    const PARAMS: &'static [Param] = &[
        required("G0", "Pa", "shear modulus at the reference state (rho0, p = 0, 300 K)"),
        required("Y0", "Pa", "yield stress at the reference state and zero plastic strain"),
        required("Y_max", "Pa", "work-hardening limit of Y0 [1 + beta (eps_p + eps_i)]^n"),
        required("beta", "", "work-hardening coefficient"),
        required("n", "", "work-hardening exponent"),
        optional("eps_i", "", 0.0, "initial equivalent plastic strain"),
        required("dG_dp", "", "G'_p, the pressure derivative of G"),
        required("dG_dT", "Pa/K", "G'_T, the temperature derivative of G (negative)"),
        required("T_m0", "K", "melt temperature at rho0"),
        required("a", "", "volume coefficient of gamma in the melt law"),
        required("gamma0", "", "Gruneisen coefficient at rho0 (melt law)"),
    ];
    fn from_values(v: &[f64]) -> Self {
        SteinbergGuinan {
            g0: v[0],
            y0: v[1],
            y_max: v[2],
            beta: v[3],
            n: v[4],
            eps_i: v[5],
            dg_dp: v[6],
            dg_dt: v[7],
            t_m0: v[8],
            a: v[9],
            gamma0: v[10],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![
            self.g0,
            self.y0,
            self.y_max,
            self.beta,
            self.n,
            self.eps_i,
            self.dg_dp,
            self.dg_dt,
            self.t_m0,
            self.a,
            self.gamma0,
        ]
    }
    fn check(&self) -> Result<(), ParamError> {
        check_shear_modulus("G0", self.g0)?;
        nonnegative("Y0", self.y0)?;
        let (y0, y_max) = (self.y0, self.y_max);
        ensure(y_max >= y0, "Y_max", || {
            format!("must be >= Y0 ({y0:?} Pa), got {y_max:?}")
        })?;
        nonnegative("beta", self.beta)?;
        nonnegative("n", self.n)?;
        nonnegative("eps_i", self.eps_i)?;
        nonnegative("dG_dp", self.dg_dp)?;
        let dg_dt = self.dg_dt;
        ensure(dg_dt <= 0.0, "dG_dT", || {
            format!("must be <= 0 (Pa/K: the shear modulus falls with temperature), got {dg_dt:?}")
        })?;
        positive("T_m0", self.t_m0)
    }
}

impl SteinbergGuinan {
    /// Melt temperature at `eta = rho/rho0`, K (module doc; Steinberg et al. 1980 eq. 7).
    pub fn melt_temperature(&self, eta: f64) -> f64 {
        self.t_m0
            * (2.0 * self.a * (1.0 - 1.0 / eta)).exp()
            * eta.powf(2.0 * (self.gamma0 - self.a - 1.0 / 3.0))
    }

    /// The pressure and temperature factor f (module doc) at `eta`, pressure `p` (Pa) and
    /// temperature `t` (K), clamped at 0; 0 at and above melt.
    pub fn factor(&self, eta: f64, p: f64, t: f64) -> f64 {
        if eta.is_nan() || eta <= 0.0 || t >= self.melt_temperature(eta) {
            return 0.0;
        }
        let f = 1.0
            + self.dg_dp / self.g0 * p * eta.powf(-1.0 / 3.0)
            + self.dg_dt / self.g0 * (t - REFERENCE_TEMPERATURE);
        f.max(0.0)
    }

    /// The work-hardened yield stress before the pressure and temperature factor, Pa:
    /// `min(Y0 [1 + beta (eps_p + eps_i)]^n, Y_max)`.
    pub fn hardened_yield(&self, eps_p: f64) -> f64 {
        (self.y0 * (1.0 + self.beta * (eps_p.max(0.0) + self.eps_i)).powf(self.n)).min(self.y_max)
    }

    /// G at (eta, p, T), Pa.
    pub fn shear_modulus_of(&self, eta: f64, p: f64, t: f64) -> f64 {
        self.g0 * self.factor(eta, p, t)
    }

    /// Y at (eta, p, T) and plastic strain `eps_p`, Pa.
    pub fn yield_of(&self, eta: f64, p: f64, t: f64, eps_p: f64) -> f64 {
        self.hardened_yield(eps_p) * self.factor(eta, p, t)
    }
}

impl StrengthModel for SteinbergGuinan {
    fn shear_modulus(&self) -> f64 {
        self.g0
    }
    #[inline]
    fn shear_modulus_at(
        &self,
        reference_density: f64,
        density: f64,
        pressure: f64,
        temperature: f64,
    ) -> f64 {
        self.shear_modulus_of(density / reference_density, pressure, temperature)
    }
    fn yield_stress(&self, state: &StrengthState, ctx: &StrengthContext) -> f64 {
        self.yield_of(
            ctx.density / ctx.reference_density,
            ctx.pressure,
            state.temperature,
            state.plastic_strain,
        )
    }
    #[inline]
    fn plastic_correction(
        &self,
        s: &mut [f64; 6],
        g: f64,
        state: &StrengthState,
        ctx: &StrengthContext,
    ) -> Option<(f64, f64)> {
        let y = self.yield_stress(state, ctx);
        Some((radial_return::radial_return(s, y, g), y))
    }
    fn describe(&self) -> String {
        format!(
            "G0 = {} GPa, Y0 = {} MPa, Y_max = {} MPa, beta = {}, n = {}, eps_i = {}, \
             dG_dp = {}, dG_dT = {} MPa/K, T_m0 = {} K, a = {}, gamma0 = {}",
            self.g0 / 1e9,
            self.y0 / 1e6,
            self.y_max / 1e6,
            self.beta,
            self.n,
            self.eps_i,
            self.dg_dp,
            self.dg_dt / 1e6,
            self.t_m0,
            self.a,
            self.gamma0
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::{update, von_mises, Strength, StrengthContext, StrengthState};
    use super::*;

    /// OFHC copper, Steinberg (1996): G'_p/G0 = 2.83 /Mbar, G'_T/G0 = -3.77e-4 /K.
    fn copper() -> SteinbergGuinan {
        SteinbergGuinan {
            g0: 47.7e9,
            y0: 0.12e9,
            y_max: 0.64e9,
            beta: 36.0,
            n: 0.45,
            eps_i: 0.0,
            dg_dp: 2.83e-11 * 47.7e9,
            dg_dt: -3.77e-4 * 47.7e9,
            t_m0: 1790.0,
            a: 1.5,
            gamma0: 2.02,
        }
    }

    /// Hand values of G(p, T), Y and T_m. The expected numbers were computed once with a
    /// few lines of Python typing the formulas of Steinberg et al. (1980) eq. 1-4 and 7
    /// with the constants above (G = G0 [1 + 2.83e-11 p eta^(-1/3) - 3.77e-4 (T - 300)],
    /// Y = min(Y0 (1 + 36 eps_p)^0.45, Y_max) G/G0,
    /// T_m = 1790 exp(3 (1 - 1/eta)) eta^(2 (2.02 - 1.5 - 1/3))).
    #[test]
    fn hand_values_of_g_y_and_melt() {
        let cu = copper();
        for (eta, p, t, eps, t_m, g, y) in [
            (1.0, 0.0, 300.0, 0.0, 1790.0, 47.7e9, 0.12e9),
            (1.1, 20e9, 600.0, 0.1, 2436.409306399886, 68459077553.33846, 342243283.77258295),
            (1.05, 5e9, 300.0, 0.01, 2102.8377821248587, 54340667250.27577, 156993019.54615703),
            // Work-hardened past Y_max: Y = Y_max f.
            (1.2, 40e9, 1000.0, 2.0, 3159.0847020414008, 85924527829.87157, 1152865782.2037275),
        ] {
            let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
            assert!(close(cu.melt_temperature(eta), t_m), "T_m at {eta}");
            assert!(close(cu.shear_modulus_of(eta, p, t), g), "G at {eta} {p} {t}");
            assert!(close(cu.yield_of(eta, p, t, eps), y), "Y at {eta} {p} {t} {eps}");
            // Through the hook, with the state's temperature and plastic strain.
            let st = StrengthState {
                plastic_strain: eps,
                temperature: t,
                ..Default::default()
            };
            let ctx = StrengthContext {
                density: eta * 8930.0,
                reference_density: 8930.0,
                pressure: p,
                ..StrengthContext::at_rest(None, 8930.0, &[[0.0; 3]; 3], 0.0)
            };
            let m = Strength::SteinbergGuinan(cu);
            assert!(close(m.yield_stress(&st, &ctx), y));
            assert!(close(m.shear_modulus_at(8930.0, eta * 8930.0, p, t), g));
        }
        // The work-hardening cap: Y0 (1 + 36 * 2)^0.45 = 0.82 GPa > Y_max = 0.64 GPa.
        assert_eq!(cu.hardened_yield(2.0), 0.64e9);
        assert!((cu.hardened_yield(0.1) / (0.12e9 * 4.6f64.powf(0.45)) - 1.0).abs() < 1e-14);
    }

    /// At and above the melt temperature G = Y = 0, and a particle there keeps no
    /// deviatoric stress; just below it, it still has strength.
    #[test]
    fn melt_switches_strength_off() {
        let cu = copper();
        let eta = 1.1;
        let t_m = cu.melt_temperature(eta);
        assert!(cu.shear_modulus_of(eta, 20e9, t_m * (1.0 - 1e-9)) > 0.0);
        assert!(cu.yield_of(eta, 20e9, t_m * (1.0 - 1e-9), 0.0) > 0.0);
        assert_eq!(cu.shear_modulus_of(eta, 20e9, t_m), 0.0);
        assert_eq!(cu.yield_of(eta, 20e9, t_m + 1.0, 0.5), 0.0);
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -1e5;
        let ctx = StrengthContext {
            density: eta * 8930.0,
            reference_density: 8930.0,
            pressure: 20e9,
            ..StrengthContext::at_rest(Some(383.0), 8930.0, &grad_v, 1e-9)
        };
        let mut st = StrengthState {
            stress_dev: [2e8, -1e8, -1e8, 5e7, 0.0, 0.0],
            temperature: t_m + 10.0,
            ..Default::default()
        };
        update(&Strength::SteinbergGuinan(cu), &ctx, &mut st);
        assert!(st.stress_dev.iter().all(|v| *v == 0.0), "{:?}", st.stress_dev);
    }

    /// Uniaxial-strain flow at a fixed pressure returns S to the Y of that pressure, and
    /// plastic work heats the particle (softening it through G'_T).
    #[test]
    fn flows_at_the_pressure_hardened_yield() {
        let cu = copper();
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -1e5;
        for p in [0.0, 10e9] {
            let ctx = StrengthContext {
                pressure: p,
                ..StrengthContext::at_rest(Some(383.0), 8930.0, &grad_v, 1e-9)
            };
            let mut st = StrengthState {
                temperature: 300.0,
                ..Default::default()
            };
            for _ in 0..2000 {
                update(&Strength::SteinbergGuinan(cu), &ctx, &mut st);
            }
            let y = cu.yield_of(1.0, p, st.temperature, st.plastic_strain);
            let seq = von_mises(&st.stress_dev);
            assert!(st.plastic_strain > 0.0);
            assert!((seq / y - 1.0).abs() < 1e-3, "p {p}: {seq} vs {y}");
            assert!(st.temperature > 300.0);
        }
    }

    #[test]
    fn checks_name_the_key() {
        assert_eq!(copper().check(), Ok(()));
        let bad = SteinbergGuinan {
            g0: -1.0,
            ..copper()
        };
        assert_eq!(bad.check().unwrap_err().key, "G0");
        let bad = SteinbergGuinan {
            y_max: 0.1e9,
            ..copper()
        };
        assert_eq!(bad.check().unwrap_err().key, "Y_max");
        let bad = SteinbergGuinan {
            dg_dt: 1.0,
            ..copper()
        };
        assert_eq!(bad.check().unwrap_err().key, "dG_dT");
        assert_eq!(SteinbergGuinan::from_values(&copper().values()), copper());
    }
}
