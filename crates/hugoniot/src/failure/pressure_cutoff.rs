//! Pressure cutoff (docs/theory.md section 7): cavitation or tensile failure of a fluid or a
//! brittle solid. The pressure cannot fall below `min_pressure` (<= 0); a particle where
//! the cutoff acts is marked failed (damage = 1), for the output.

use super::FailureModel;
use crate::eos::short_number;
use crate::material::model::{ensure, required, Model, Param, ParamError};

/// `failure = { model = "pressure_cutoff", min_pressure }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureCutoff {
    /// The lowest pressure, Pa (negative or zero).
    pub min_pressure: f64,
}

impl Model for PressureCutoff {
    const NAME: &'static str = "pressure_cutoff";
    const PARAMS: &'static [Param] = &[required(
        "min_pressure",
        "Pa",
        "the lowest pressure (negative or zero)",
    )];
    fn from_values(v: &[f64]) -> Self {
        PressureCutoff { min_pressure: v[0] }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.min_pressure]
    }
    fn check(&self) -> Result<(), ParamError> {
        let min_pressure = self.min_pressure;
        ensure(min_pressure <= 0.0, "min_pressure", || {
            format!("must be negative or zero (Pa), got {min_pressure:?}")
        })
    }
}

impl FailureModel for PressureCutoff {
    #[inline]
    fn limit_pressure(&self, pressure: f64, damage: &mut f64) -> f64 {
        if pressure < self.min_pressure {
            *damage = 1.0;
            self.min_pressure
        } else {
            pressure
        }
    }
    fn describe(&self) -> String {
        format!("p_min = {} Pa", short_number(self.min_pressure))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_and_marks() {
        let m = PressureCutoff { min_pressure: -100.0 };
        let mut d = 0.0;
        assert_eq!(m.limit_pressure(-50.0, &mut d), -50.0);
        assert_eq!(d, 0.0);
        assert_eq!(m.limit_pressure(-150.0, &mut d), -100.0);
        assert_eq!(d, 1.0);
        // A failed particle still carries compression and shear.
        assert_eq!(m.limit_pressure(1e6, &mut d), 1e6);
        assert!(m.carries_shear(1.0));
    }
}
