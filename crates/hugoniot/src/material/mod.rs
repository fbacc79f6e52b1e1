//! A material is data: an equation of state, a strength model and a failure model,
//! plus the reference density. The built-in library lives in `library.rs`.

pub mod library;
pub mod model;

use crate::eos::Eos;
pub use crate::failure::Failure;
pub use crate::strength::Strength;

/// A complete material definition (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: String,
    /// Reference density rho0, kg/m^3.
    pub density: f64,
    /// Specific heat at constant volume, J/(kg K); needed only where temperature is used.
    pub specific_heat: Option<f64>,
    pub eos: Eos,
    pub strength: Strength,
    pub failure: Failure,
    /// Dynamic viscosity, Pa s (fluids; default 0).
    pub viscosity: f64,
    /// Where the constants come from (a citation); empty for user-defined materials.
    pub source: String,
}
