//! Stiffened gas (Harlow & Amsden 1971; Menikoff & Plohr 1989, Rev. Mod. Phys. 61, eq. 3.3):
//! `p = (gamma - 1) rho e - gamma p_inf`, `c^2 = gamma (p + p_inf)/rho`.
//! Units: rho kg/m^3, e J/kg, p and p_inf Pa. The state p = 0 has
//! `e = gamma p_inf/((gamma - 1) rho)`; at e = 0 the gas is in tension (p = -gamma p_inf) and
//! c^2 = gamma (1 - gamma) p_inf/rho < 0, which the floor in `Eos::evaluate` catches.

use super::{short_number, EosModel};
use crate::material::model::{ensure, required, Model, Param, ParamError};

/// Pressure (Pa) and unfloored squared sound speed (m^2/s^2):
/// `dp/drho|_e = (gamma - 1) e`, `dp/de|_rho = (gamma - 1) rho`, which sums to
/// `c^2 = gamma (p + p_inf)/rho`.
pub fn pressure_and_sound_speed_sq(gamma: f64, p_inf: f64, rho: f64, e: f64) -> (f64, f64) {
    let pressure = (gamma - 1.0) * rho * e - gamma * p_inf;
    (pressure, gamma * (pressure + p_inf) / rho)
}

/// The constants of the stiffened gas: `eos = { model = "stiffened_gas", gamma, p_inf }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffenedGas {
    /// Ratio of specific heats, > 1.
    pub gamma: f64,
    /// Stiffening pressure, Pa, >= 0.
    pub p_inf: f64,
}

impl Model for StiffenedGas {
    const NAME: &'static str = "stiffened_gas";
    const PARAMS: &'static [Param] = &[
        required("gamma", "", "ratio of specific heats, > 1"),
        required("p_inf", "Pa", "stiffening pressure, >= 0"),
    ];
    fn from_values(v: &[f64]) -> Self {
        StiffenedGas {
            gamma: v[0],
            p_inf: v[1],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.gamma, self.p_inf]
    }
    fn check(&self) -> Result<(), ParamError> {
        super::ideal_gas::check_gamma(self.gamma)?;
        let p_inf = self.p_inf;
        ensure(p_inf >= 0.0, "p_inf", || {
            format!("must be >= 0 (Pa), got {p_inf:?}")
        })
    }
}

impl EosModel for StiffenedGas {
    #[inline]
    fn pressure_and_sound_speed_sq(&self, _rho0: f64, rho: f64, e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(self.gamma, self.p_inf, rho, e)
    }
    /// At e = 0 c^2 < 0, so the state p = 0 instead: `sqrt(gamma p_inf/rho0)` (0 for
    /// p_inf = 0).
    fn reference_sound_speed(&self, rho0: f64) -> f64 {
        (self.gamma * self.p_inf / rho0).max(0.0).sqrt()
    }
    fn describe(&self) -> String {
        format!(
            "gamma = {}, p_inf = {} Pa",
            self.gamma,
            short_number(self.p_inf)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_values() {
        // Water-like: gamma 4.4, p_inf 6e8 Pa, rho 1000, e = 1e6 J/kg:
        // p = 3.4e9 - 2.64e9 = 7.6e8 Pa, c^2 = 4.4 * 1.36e9/1000 = 5.984e6.
        let (p, c2) = pressure_and_sound_speed_sq(4.4, 6e8, 1000.0, 1e6);
        assert!((p - 7.6e8).abs() < 1e-3);
        assert!((c2 - 5.984e6).abs() < 1e-6);
        let pr = |r: f64, e: f64| pressure_and_sound_speed_sq(4.4, 6e8, r, e).0;
        let fd = (pr(1000.0 + 1e-3, 1e6) - pr(1000.0 - 1e-3, 1e6)) / 2e-3
            + p / 1e6 * (pr(1000.0, 1e6 + 1.0) - pr(1000.0, 1e6 - 1.0)) / 2.0;
        assert!((c2 / fd - 1.0).abs() < 1e-6);
    }
}
