//! Elastic-perfectly-plastic (von Mises, docs/theory.md section 6; seed 000 section 2.2): the
//! Jaumann trial stress is returned radially to the constant yield stress Y
//! ([`super::radial_return`]).

use super::{
    check_shear_modulus, nonnegative, radial_return, StrengthContext, StrengthModel,
    StrengthState,
};
use crate::material::model::{required, Model, Param, ParamError};

/// `strength = { model = "elastic_perfectly_plastic", shear_modulus, yield_stress }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticPerfectlyPlastic {
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Yield stress Y (von Mises), Pa.
    pub yield_stress: f64,
}

impl Model for ElasticPerfectlyPlastic {
    const NAME: &'static str = "elastic_perfectly_plastic";
    const PARAMS: &'static [Param] = &[
        required("shear_modulus", "Pa", "shear modulus G"),
        required("yield_stress", "Pa", "von Mises yield stress Y"),
    ];
    fn from_values(v: &[f64]) -> Self {
        ElasticPerfectlyPlastic {
            shear_modulus: v[0],
            yield_stress: v[1],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.shear_modulus, self.yield_stress]
    }
    fn check(&self) -> Result<(), ParamError> {
        check_shear_modulus("shear_modulus", self.shear_modulus)?;
        nonnegative("yield_stress", self.yield_stress)
    }
}

impl StrengthModel for ElasticPerfectlyPlastic {
    fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
    fn yield_stress(&self, _state: &StrengthState, _ctx: &StrengthContext) -> f64 {
        self.yield_stress
    }
    #[inline]
    fn plastic_correction(
        &self,
        s: &mut [f64; 6],
        g: f64,
        _state: &StrengthState,
        _ctx: &StrengthContext,
    ) -> Option<(f64, f64)> {
        let y = self.yield_stress;
        Some((radial_return::radial_return(s, y, g), y))
    }
    fn describe(&self) -> String {
        format!(
            "G = {} GPa, Y = {} MPa",
            self.shear_modulus / 1e9,
            self.yield_stress / 1e6
        )
    }
}
