//! Equivalent plastic strain failure (docs/theory.md section 7): a ductile fracture
//! criterion (LS-DYNA's FAIL on the plastic strain of MAT_PLASTIC_KINEMATIC, the erosion
//! of OpenRadioss' /FAIL/BIQUAD at its simplest): a particle or element whose equivalent
//! plastic strain reaches `failure_strain` is marked failed (damage = 1) and from then on
//! carries no deviatoric stress and no tension (its pressure is kept >= 0); an FE element
//! erodes.

use super::FailureModel;
use crate::material::model::{ensure, required, Model, Param, ParamError};

/// `failure = { model = "plastic_strain", failure_strain }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticStrain {
    /// The equivalent plastic strain at failure (> 0).
    pub failure_strain: f64,
}

impl Model for PlasticStrain {
    const NAME: &'static str = "plastic_strain";
    const PARAMS: &'static [Param] = &[required(
        "failure_strain",
        "-",
        "the equivalent plastic strain at which the material fails",
    )];
    fn from_values(v: &[f64]) -> Self {
        PlasticStrain {
            failure_strain: v[0],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.failure_strain]
    }
    fn check(&self) -> Result<(), ParamError> {
        let e = self.failure_strain;
        ensure(e > 0.0 && e.is_finite(), "failure_strain", || {
            format!("must be > 0, got {e:?}")
        })
    }
}

impl FailureModel for PlasticStrain {
    /// A failed particle carries no tension.
    #[inline]
    fn limit_pressure(&self, pressure: f64, damage: &mut f64) -> f64 {
        if *damage >= 1.0 {
            pressure.max(0.0)
        } else {
            pressure
        }
    }
    #[inline]
    fn carries_shear(&self, damage: f64) -> bool {
        damage < 1.0
    }
    fn checks_stress(&self) -> bool {
        true
    }
    #[inline]
    fn check_stress(&self, _pressure: f64, s: &mut [f64; 6], plastic_strain: f64, damage: &mut f64) {
        if *damage < 1.0 && plastic_strain >= self.failure_strain {
            *damage = 1.0;
        }
        if *damage >= 1.0 {
            *s = [0.0; 6];
        }
    }
    fn describe(&self) -> String {
        format!("eps_p,f = {}", self.failure_strain)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fails_at_the_plastic_strain_limit_only() {
        let m = PlasticStrain {
            failure_strain: 0.2,
        };
        let mut s = [40e6, -20e6, -20e6, 5e6, 0.0, 0.0];
        let mut d = 0.0;
        // Below the limit: intact, the stress kept, whatever the stress.
        m.check_stress(-1e9, &mut s, 0.199, &mut d);
        assert_eq!(d, 0.0);
        assert_eq!(s[0], 40e6);
        assert!(m.carries_shear(d));
        assert_eq!(m.limit_pressure(-1e6, &mut d), -1e6);
        // At the limit: failed, no deviatoric stress, no tension; compression kept.
        m.check_stress(0.0, &mut s, 0.2, &mut d);
        assert_eq!(d, 1.0);
        assert_eq!(s, [0.0; 6]);
        assert!(!m.carries_shear(d));
        assert_eq!(m.limit_pressure(-1e6, &mut d), 0.0);
        assert_eq!(m.limit_pressure(2e6, &mut d), 2e6);
        // Failure is for good: the strain does not matter any more.
        let mut s = [1.0; 6];
        m.check_stress(0.0, &mut s, 0.0, &mut d);
        assert_eq!((d, s), (1.0, [0.0; 6]));
        assert!(PlasticStrain { failure_strain: 0.0 }.check().is_err());
    }
}
