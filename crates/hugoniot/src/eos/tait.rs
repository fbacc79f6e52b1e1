//! Tait (Cole 1948, "Underwater Explosions"; the weakly compressible SPH form of
//! Monaghan 1994, J. Comput. Phys. 110, eq. 3.1): barotropic, no energy dependence,
//!
//! ```text
//! p = B [(rho/rho0)^gamma - 1] + p0,   B = rho0 c0^2 / gamma
//! c^2 = dp/drho = c0^2 (rho/rho0)^(gamma - 1)
//! ```
//!
//! Units: rho, rho0 kg/m^3, c0 m/s, p and p0 Pa. Compression positive.

use super::{short_number, EosModel};
use crate::material::model::{ensure, optional, required, Model, Param, ParamError};

/// Pressure (Pa) and squared sound speed (m^2/s^2) of the Tait EOS (module doc).
pub fn pressure_and_sound_speed_sq(
    c0: f64,
    gamma: f64,
    p0: f64,
    rho0: f64,
    rho: f64,
) -> (f64, f64) {
    let ratio = rho / rho0;
    let b = rho0 * c0 * c0 / gamma;
    let pressure = b * (ratio.powf(gamma) - 1.0) + p0;
    (pressure, c0 * c0 * ratio.powf(gamma - 1.0))
}

/// The constants of the Tait EOS (module doc): `eos = { model = "tait", c0, gamma, p0 }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    /// Reference sound speed, m/s.
    pub c0: f64,
    /// Tait exponent.
    pub gamma: f64,
    /// Background pressure, Pa.
    pub p0: f64,
}

impl Model for Tait {
    const NAME: &'static str = "tait";
    const PARAMS: &'static [Param] = &[
        required("c0", "m/s", "reference sound speed"),
        optional("gamma", "", 7.0, "Tait exponent"),
        optional("p0", "Pa", 0.0, "background pressure"),
    ];
    fn from_values(v: &[f64]) -> Self {
        Tait {
            c0: v[0],
            gamma: v[1],
            p0: v[2],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.c0, self.gamma, self.p0]
    }
    fn check(&self) -> Result<(), ParamError> {
        let (c0, gamma) = (self.c0, self.gamma);
        ensure(c0 > 0.0, "c0", || {
            format!("the reference sound speed (m/s) must be > 0, got {c0:?}")
        })?;
        ensure(gamma > 0.0, "gamma", || {
            format!("the Tait exponent must be > 0, got {gamma:?}")
        })
    }
}

impl EosModel for Tait {
    #[inline]
    fn pressure_and_sound_speed_sq(&self, rho0: f64, rho: f64, _e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(self.c0, self.gamma, self.p0, rho0, rho)
    }
    /// c0.
    fn reference_sound_speed(&self, _rho0: f64) -> f64 {
        self.c0
    }
    fn describe(&self) -> String {
        let Tait { c0, gamma, p0 } = *self;
        format!(
            "c0 = {c0} m/s, gamma = {gamma}, p0 = {} Pa",
            short_number(p0)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_values() {
        // Water, c0 1500, gamma 7: B = 1000*1500^2/7 = 3.214285714e8 Pa.
        // rho = 1010: 1.01^7 = 1.072135352107, p = B * 0.072135352107 = 2.31863632e7 Pa.
        let (p, c2) = pressure_and_sound_speed_sq(1500.0, 7.0, 0.0, 1000.0, 1010.0);
        assert!((p / (3.214_285_714_285_714e8 * 0.072_135_352_107_01) - 1.0).abs() < 1e-10);
        assert!((c2 / (2.25e6 * 1.01f64.powi(6)) - 1.0).abs() < 1e-14);
        let (p, c2) = pressure_and_sound_speed_sq(1500.0, 7.0, 1e5, 1000.0, 1000.0);
        assert_eq!(p, 1e5);
        assert_eq!(c2, 2.25e6);
    }

    #[test]
    fn sound_speed_matches_finite_differences() {
        for rho in [950.0, 1000.0, 1100.0] {
            let p = |r: f64| pressure_and_sound_speed_sq(1500.0, 7.15, 0.0, 1000.0, r).0;
            let dr = 1e-4;
            let fd = (p(rho + dr) - p(rho - dr)) / (2.0 * dr);
            let c2 = pressure_and_sound_speed_sq(1500.0, 7.15, 0.0, 1000.0, rho).1;
            assert!((c2 / fd - 1.0).abs() < 1e-6);
        }
    }
}
