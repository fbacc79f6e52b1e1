//! LS-DYNA *EOS_LINEAR_POLYNOMIAL (LS-DYNA Keyword User's Manual, Vol. II, EOS type 1):
//!
//! ```text
//! mu = rho/rho0 - 1,   E = rho0 e   (internal energy per reference volume, Pa)
//! p  = c0 + c1 mu + c2 mu^2 + c3 mu^3 + (c4 + c5 mu + c6 mu^2) E
//! ```
//!
//! As in LS-DYNA, the mu^2 coefficients c2 and c6 are set to zero in expanded states
//! (mu < 0). Note LS-DYNA's E is per *reference* volume: E = rho0 e, not rho e.
//! Units: c0..c3 in Pa, c4..c6 dimensionless, p in Pa. Compression positive.

use super::{short_number, EosModel};
use crate::material::model::{optional, Model, Param};

/// Pressure (Pa) and unfloored squared sound speed (m^2/s^2), with
/// `dp/drho|_e = [c1 + 2 c2 mu + 3 c3 mu^2 + (c5 + 2 c6 mu) E]/rho0`,
/// `dp/de|_rho = (c4 + c5 mu + c6 mu^2) rho0`, `c^2 = dp/drho + p/rho^2 dp/de`.
pub fn pressure_and_sound_speed_sq(c: &[f64; 7], rho0: f64, rho: f64, e: f64) -> (f64, f64) {
    let mu = rho / rho0 - 1.0;
    let (c2, c6) = if mu < 0.0 { (0.0, 0.0) } else { (c[2], c[6]) };
    let energy = rho0 * e;
    let energy_coefficient = c[4] + c[5] * mu + c6 * mu * mu;
    let pressure =
        c[0] + c[1] * mu + c2 * mu * mu + c[3] * mu * mu * mu + energy_coefficient * energy;
    let dp_dmu = c[1] + 2.0 * c2 * mu + 3.0 * c[3] * mu * mu + (c[5] + 2.0 * c6 * mu) * energy;
    let dp_drho = dp_dmu / rho0;
    let dp_de = energy_coefficient * rho0;
    (pressure, dp_drho + pressure / (rho * rho) * dp_de)
}

/// The constants `c0 .. c6` of the linear polynomial EOS (module doc):
/// `eos = { model = "linear_polynomial", c0, ..., c6 }`, each default 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearPolynomial {
    pub c: [f64; 7],
}

impl Model for LinearPolynomial {
    const NAME: &'static str = "linear_polynomial";
    const PARAMS: &'static [Param] = &[
        optional("c0", "Pa", 0.0, "constant pressure"),
        optional("c1", "Pa", 0.0, "coefficient of mu"),
        optional("c2", "Pa", 0.0, "coefficient of mu^2 (compression only)"),
        optional("c3", "Pa", 0.0, "coefficient of mu^3"),
        optional("c4", "", 0.0, "coefficient of E = rho0 e"),
        optional("c5", "", 0.0, "coefficient of mu E"),
        optional("c6", "", 0.0, "coefficient of mu^2 E (compression only)"),
    ];
    fn from_values(v: &[f64]) -> Self {
        LinearPolynomial {
            c: [v[0], v[1], v[2], v[3], v[4], v[5], v[6]],
        }
    }
    fn values(&self) -> Vec<f64> {
        self.c.to_vec()
    }
}

impl EosModel for LinearPolynomial {
    #[inline]
    fn pressure_and_sound_speed_sq(&self, rho0: f64, rho: f64, e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(&self.c, rho0, rho, e)
    }
    /// `sqrt((c1 + c0 c4)/rho0)` (0 if negative).
    fn reference_sound_speed(&self, rho0: f64) -> f64 {
        let c = &self.c;
        ((c[1] + c[0] * c[4]) / rho0).max(0.0).sqrt()
    }
    fn describe(&self) -> String {
        let c = &self.c;
        format!(
            "c0 = {} Pa, c1 = {} Pa, c2 = {} Pa, c3 = {} Pa, c4 = {}, c5 = {}, c6 = {}",
            short_number(c[0]),
            short_number(c[1]),
            short_number(c[2]),
            short_number(c[3]),
            short_number(c[4]),
            short_number(c[5]),
            short_number(c[6])
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const C: [f64; 7] = [1e5, 2e10, 3e10, 4e10, 0.5, 0.6, 0.7];

    #[test]
    fn hand_computed_values() {
        let rho0 = 1000.0;
        // mu = 0.2, e = 100 J/kg -> E = 1e5 Pa.
        // p = 1e5 + 4e9 + 1.2e9 + 0.32e9 + (0.5 + 0.12 + 0.028) 1e5 = 5.5200648e9 + 1e5
        let (p, c2) = pressure_and_sound_speed_sq(&C, rho0, 1200.0, 100.0);
        let expected = 1e5 + 4e9 + 1.2e9 + 0.32e9 + 0.648e5;
        assert!((p / expected - 1.0).abs() < 1e-14);
        // dp/dmu = 2e10 + 1.2e10 + 0.48e10 + (0.6 + 0.28) 1e5
        let dp_drho = (3.68e10 + 0.88e5) / rho0;
        let c2_expected = dp_drho + expected / 1.44e6 * 0.648 * rho0;
        assert!((c2 / c2_expected - 1.0).abs() < 1e-14);
        // Expanded: mu = -0.1, c2 and c6 dropped.
        let (p, _) = pressure_and_sound_speed_sq(&C, rho0, 900.0, 100.0);
        let expected = 1e5 - 2e9 - 4e7 + (0.5 - 0.06) * 1e5;
        assert!((p / expected - 1.0).abs() < 1e-14);
    }

    #[test]
    fn sound_speed_matches_finite_differences() {
        let rho0 = 1000.0;
        for (rho, e) in [(1200.0, 100.0), (950.0, 3e3), (1010.0, 0.0)] {
            let pressure = |r: f64, e: f64| pressure_and_sound_speed_sq(&C, rho0, r, e).0;
            let (p, c2) = pressure_and_sound_speed_sq(&C, rho0, rho, e);
            let dr = rho * 1e-6;
            let dp_drho = (pressure(rho + dr, e) - pressure(rho - dr, e)) / (2.0 * dr);
            let dp_de = (pressure(rho, e + 1.0) - pressure(rho, e - 1.0)) / 2.0;
            let c2_fd = dp_drho + p / (rho * rho) * dp_de;
            assert!((c2 / c2_fd - 1.0).abs() < 1e-6, "{rho}: {c2} vs {c2_fd}");
        }
    }
}
