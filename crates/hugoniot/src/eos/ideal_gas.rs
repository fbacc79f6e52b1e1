//! Ideal (calorically perfect) gas: `p = (gamma - 1) rho e`, `c^2 = gamma p/rho =
//! gamma (gamma - 1) e` (e.g. Toro, "Riemann Solvers and Numerical Methods for Fluid
//! Dynamics", 3rd ed., eq. 1.22 and 3.6). Units: rho kg/m^3, e J/kg, p Pa.
//! At e = 0 both p and c vanish: a gas body needs its internal energy set
//! (`internal_energy = p/((gamma - 1) rho)`, e.g. 206 786 J/kg for air at 101 325 Pa).

use super::EosModel;
use crate::material::model::{ensure, required, Model, Param, ParamError};

/// Pressure (Pa) and unfloored squared sound speed (m^2/s^2):
/// `dp/drho|_e = (gamma - 1) e`, `dp/de|_rho = (gamma - 1) rho`, so
/// `c^2 = (gamma - 1) e + p (gamma - 1)/rho = gamma (gamma - 1) e`.
pub fn pressure_and_sound_speed_sq(gamma: f64, rho: f64, e: f64) -> (f64, f64) {
    let pressure = (gamma - 1.0) * rho * e;
    (pressure, gamma * (gamma - 1.0) * e)
}

/// The constant of the ideal gas: `eos = { model = "ideal_gas", gamma }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    /// Ratio of specific heats, > 1.
    pub gamma: f64,
}

/// The ratio of specific heats of a gas must exceed 1 (shared with the stiffened gas).
pub(super) fn check_gamma(gamma: f64) -> Result<(), ParamError> {
    ensure(gamma > 1.0, "gamma", || {
        format!("the ratio of specific heats must be > 1, got {gamma:?}")
    })
}

impl Model for IdealGas {
    const NAME: &'static str = "ideal_gas";
    const PARAMS: &'static [Param] = &[required("gamma", "", "ratio of specific heats, > 1")];
    fn from_values(v: &[f64]) -> Self {
        IdealGas { gamma: v[0] }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.gamma]
    }
    fn check(&self) -> Result<(), ParamError> {
        check_gamma(self.gamma)
    }
}

impl EosModel for IdealGas {
    #[inline]
    fn pressure_and_sound_speed_sq(&self, _rho0: f64, rho: f64, e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(self.gamma, rho, e)
    }
    /// 0: p = 0 at e = 0 (the actual c = sqrt(gamma (gamma - 1) e) needs e).
    fn reference_sound_speed(&self, _rho0: f64) -> f64 {
        0.0
    }
    fn describe(&self) -> String {
        format!("gamma = {}", self.gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_values() {
        // Air at 1 atm: e = 101325/(0.4*1.225) = 206785.714 J/kg, c = sqrt(1.4*101325/1.225) = 340.29 m/s.
        let e = 101_325.0 / (0.4 * 1.225);
        let (p, c2) = pressure_and_sound_speed_sq(1.4, 1.225, e);
        assert!((p - 101_325.0).abs() < 1e-8);
        assert!((c2.sqrt() - 340.294).abs() < 1e-3);
        // Finite differences.
        let pr = |r: f64, e: f64| pressure_and_sound_speed_sq(1.4, r, e).0;
        let fd = (pr(1.225 + 1e-6, e) - pr(1.225 - 1e-6, e)) / 2e-6
            + p / (1.225 * 1.225) * (pr(1.225, e + 1.0) - pr(1.225, e - 1.0)) / 2.0;
        assert!((c2 / fd - 1.0).abs() < 1e-6);
    }
}
