//! Maximum principal stress failure (docs/theory.md section 7): a particle whose largest
//! principal stress of sigma = -p I + S (tension positive) exceeds the tensile strength is
//! marked failed (damage = 1) and from then on carries no deviatoric stress and no
//! tension (its pressure is kept >= 0).

use super::FailureModel;
use crate::material::model::{ensure, required, Model, Param, ParamError};

/// `failure = { model = "max_principal_stress", tensile_strength }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxPrincipalStress {
    /// Tensile strength, Pa (> 0).
    pub tensile_strength: f64,
}

impl Model for MaxPrincipalStress {
    const NAME: &'static str = "max_principal_stress";
    const PARAMS: &'static [Param] = &[required(
        "tensile_strength",
        "Pa",
        "the largest principal stress an intact particle carries",
    )];
    fn from_values(v: &[f64]) -> Self {
        MaxPrincipalStress {
            tensile_strength: v[0],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.tensile_strength]
    }
    fn check(&self) -> Result<(), ParamError> {
        let t = self.tensile_strength;
        ensure(t > 0.0, "tensile_strength", || {
            format!("must be > 0 (Pa), got {t:?}")
        })
    }
}

impl FailureModel for MaxPrincipalStress {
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
    fn check_stress(&self, pressure: f64, s: &mut [f64; 6], _plastic_strain: f64, damage: &mut f64) {
        if *damage < 1.0 {
            let sigma = [
                [s[0] - pressure, s[3], s[5]],
                [s[3], s[1] - pressure, s[4]],
                [s[5], s[4], s[2] - pressure],
            ];
            if crate::math::sym_eigenvalues3(&sigma)[0] > self.tensile_strength {
                *damage = 1.0;
            }
        }
        if *damage >= 1.0 {
            *s = [0.0; 6];
        }
    }
    fn describe(&self) -> String {
        format!("sigma_t = {} MPa", self.tensile_strength / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fails_in_tension_only() {
        let m = MaxPrincipalStress {
            tensile_strength: 50e6,
        };
        // Uniaxial tension sigma_xx = 60 MPa: p = -20 MPa, S = (40, -20, -20) MPa.
        let mut s = [40e6, -20e6, -20e6, 0.0, 0.0, 0.0];
        let mut d = 0.0;
        m.check_stress(-20e6, &mut s, 0.0, &mut d);
        assert_eq!(d, 1.0);
        assert_eq!(s, [0.0; 6]);
        assert!(!m.carries_shear(d));
        let mut d2 = 0.0;
        assert_eq!(m.limit_pressure(-1e6, &mut d2), -1e6);
        assert_eq!(m.limit_pressure(-1e6, &mut d), 0.0);
        // 40 MPa tension: intact.
        let mut s = [80e6 / 3.0, -40e6 / 3.0, -40e6 / 3.0, 0.0, 0.0, 0.0];
        let mut d = 0.0;
        m.check_stress(-40e6 / 3.0, &mut s, 0.0, &mut d);
        assert_eq!(d, 0.0);
        assert!(s[0] > 0.0);
    }
}
