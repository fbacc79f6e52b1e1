//! Linear elastic (Hooke's law in the Jaumann rate form, docs/theory.md section 6): the
//! deviatoric stress follows dS/dt = 2G dev(edot) + rotation and never yields.

use super::{check_shear_modulus, StrengthContext, StrengthModel, StrengthState};
use crate::material::model::{required, Model, Param, ParamError};

/// `strength = { model = "elastic", shear_modulus }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
}

impl Model for Elastic {
    const NAME: &'static str = "elastic";
    const PARAMS: &'static [Param] = &[required("shear_modulus", "Pa", "shear modulus G")];
    fn from_values(v: &[f64]) -> Self {
        Elastic {
            shear_modulus: v[0],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.shear_modulus]
    }
    fn check(&self) -> Result<(), ParamError> {
        check_shear_modulus("shear_modulus", self.shear_modulus)
    }
}

impl StrengthModel for Elastic {
    fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
    /// Infinite: it never yields.
    fn yield_stress(&self, _state: &StrengthState, _ctx: &StrengthContext) -> f64 {
        f64::INFINITY
    }
    #[inline]
    fn plastic_correction(
        &self,
        _s: &mut [f64; 6],
        _g: f64,
        _state: &StrengthState,
        _ctx: &StrengthContext,
    ) -> Option<(f64, f64)> {
        None
    }
    fn describe(&self) -> String {
        format!("G = {} GPa", self.shear_modulus / 1e9)
    }
}
