//! Linear Us-up shock Hugoniot and the Rankine-Hugoniot jump conditions
//! (seed 000 eq. 9-11; docs/theory.md sections 5 and 12). The unshocked state is at rest at
//! zero pressure, density rho0 and zero internal energy.
//!
//! ```text
//! Us  = c0 + s up                        (shock speed relative to the unshocked material)
//! p_H = rho0 Us up                       (momentum)
//! rho = rho0 Us/(Us - up)                (mass)
//! e_H = p_H (V0 - V)/2 = up^2/2          (energy)
//! ```
//!
//! SI units; up >= 0 is the particle-velocity jump across the shock (compression).

use crate::eos::{Eos, MieGruneisen};
use crate::material::Material;

/// A linear Us-up Hugoniot: reference density rho0 (kg/m^3), bulk sound speed c0 (m/s),
/// slope s (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearHugoniot {
    pub rho0: f64,
    pub c0: f64,
    pub s: f64,
}

impl LinearHugoniot {
    pub fn new(rho0: f64, c0: f64, s: f64) -> Self {
        Self { rho0, c0, s }
    }

    /// The Hugoniot of a Mie-Gruneisen material (its reference curve: c0, s, density).
    /// `None` for every other EOS: those have no linear Us-up reference, and a numeric
    /// Hugoniot (solving `p(rho, e_H(rho)) = p_H`) is not built here.
    pub fn from_material(material: &Material) -> Option<Self> {
        match material.eos {
            Eos::MieGruneisen(MieGruneisen { c0, s, .. }) => {
                Some(Self::new(material.density, c0, s))
            }
            _ => None,
        }
    }

    /// Shock speed `Us = c0 + s up`, m/s, relative to the unshocked material.
    pub fn shock_speed(&self, up: f64) -> f64 {
        self.c0 + self.s * up
    }

    /// Shock pressure `p_H = rho0 (c0 + s up) up`, Pa (seed 000 eq. 10).
    pub fn pressure(&self, up: f64) -> f64 {
        self.rho0 * self.shock_speed(up) * up
    }

    /// Shocked density `rho = rho0 Us/(Us - up)`, kg/m^3 (mass jump condition). Physical
    /// only while Us > up, i.e. always for s >= 1 and for up < c0/(1 - s) when s < 1.
    pub fn density(&self, up: f64) -> f64 {
        let us = self.shock_speed(up);
        self.rho0 * us / (us - up)
    }

    /// Specific internal energy jump `e_H = p_H (1/rho0 - 1/rho)/2 = up^2/2`, J/kg
    /// (energy jump condition, seed 000 eq. 11).
    pub fn energy(&self, up: f64) -> f64 {
        0.5 * up * up
    }

    /// The particle velocity whose shock pressure is `p` (Pa, >= 0): the positive root of
    /// `rho0 s up^2 + rho0 c0 up - p = 0`, in the cancellation-free form
    /// `up = 2 p/(rho0 c0 + sqrt((rho0 c0)^2 + 4 rho0 s p))`, m/s.
    pub fn particle_velocity(&self, p: f64) -> f64 {
        let b = self.rho0 * self.c0;
        2.0 * p / (b + (b * b + 4.0 * self.rho0 * self.s * p).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Failure, Strength};

    #[test]
    fn v1_state() {
        let h = LinearHugoniot::new(2785.0, 5328.0, 1.338);
        assert!((h.shock_speed(500.0) - 5997.0).abs() < 1e-9);
        assert!((h.pressure(500.0) - 8.350_822_5e9).abs() < 1e-3);
        assert!((h.density(500.0) - 3038.320).abs() < 1e-3);
        assert_eq!(h.energy(500.0), 125_000.0);
        // e_H = p_H (V0 - V)/2.
        let e = 0.5 * h.pressure(500.0) * (1.0 / 2785.0 - 1.0 / h.density(500.0));
        assert!((e / h.energy(500.0) - 1.0).abs() < 1e-12);
        assert!((h.particle_velocity(h.pressure(500.0)) / 500.0 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn wilbeck_gelatine_pressures() {
        // docs/validation.md V5: p_H at 75, 100, 150, 200, 250 m/s.
        let h = LinearHugoniot::new(1040.0, 1570.0, 1.77);
        for (v, p_mpa) in [
            (75.0, 132.81),
            (100.0, 181.69),
            (150.0, 286.34),
            (200.0, 400.19),
            (250.0, 523.25),
        ] {
            assert!((h.pressure(v) / 1e6 - p_mpa).abs() < 0.006, "{v}");
        }
    }

    #[test]
    fn from_material_only_for_mie_gruneisen() {
        let mut m = Material {
            name: "x".into(),
            density: 1000.0,
            specific_heat: None,
            eos: Eos::MieGruneisen(MieGruneisen {
                c0: 1.0,
                s: 2.0,
                gamma0: 0.0,
                a: 0.0,
            }),
            strength: Strength::None,
            failure: Failure::None,
            viscosity: 0.0,
            source: String::new(),
        };
        assert_eq!(
            LinearHugoniot::from_material(&m),
            Some(LinearHugoniot::new(1000.0, 1.0, 2.0))
        );
        m.eos = Eos::IdealGas(crate::eos::IdealGas { gamma: 1.4 });
        assert_eq!(LinearHugoniot::from_material(&m), None);
    }
}
