//! Failure models (docs/theory.md section 7): rules that limit what a particle carries once
//! it has failed. One file per model behind [`FailureModel`], one registry line each; the
//! time step calls the hooks through [`Failure`] and knows no model by name.
//!
//! The damage of a particle is 0 (intact) or 1 (failed); a model sets it.

use crate::material::model::Model;

/// The hooks of a failure model. The defaults are those of an intact material that never
/// fails (the `none` model).
pub trait FailureModel: Model {
    /// The pressure a particle of damage `damage` carries when the EOS gives `pressure`
    /// (Pa); may mark the particle failed (`*damage = 1`).
    #[inline]
    fn limit_pressure(&self, pressure: f64, _damage: &mut f64) -> f64 {
        pressure
    }
    /// Whether a particle of damage `damage` still carries deviatoric stress (and with it
    /// a shear modulus in its signal speed).
    #[inline]
    fn carries_shear(&self, _damage: f64) -> bool {
        true
    }
    /// Whether the model checks the full stress after the strength update
    /// ([`FailureModel::check_stress`]); then the EOS is evaluated again, as the check may
    /// change what it reads (the damage).
    fn checks_stress(&self) -> bool {
        false
    }
    /// The check on the full stress sigma = -p I + S and the equivalent plastic strain
    /// `plastic_strain` after the strength update: may mark the particle failed and clear
    /// its deviatoric stress `stress_dev`.
    #[inline]
    fn check_stress(
        &self,
        _pressure: f64,
        _stress_dev: &mut [f64; 6],
        _plastic_strain: f64,
        _damage: &mut f64,
    ) {
    }
    /// The constants as text, for `hugoniot materials`.
    fn describe(&self) -> String;
}

/// The failure registry: one line per model, `Variant => file::Struct` (the file is
/// `failure/file.rs`, the struct its constants, implementing [`Model`] and
/// [`FailureModel`]). `none` is built in.
macro_rules! failure_registry {
    ($( $Variant:ident => $module:ident :: $Model:ident ),* $(,)?) => {
        crate::model_enum! {
            /// A failure model (docs/theory.md section 7, docs/scenario.md `failure.model`).
            enum Failure { @none None, $( $Variant => $module :: $Model ),* }
        }

        impl Failure {
            /// See [`FailureModel::limit_pressure`].
            #[inline]
            pub fn limit_pressure(&self, pressure: f64, damage: &mut f64) -> f64 {
                match self {
                    Failure::None => pressure,
                    $( Failure::$Variant(m) => m.limit_pressure(pressure, damage), )*
                }
            }
            /// See [`FailureModel::carries_shear`].
            #[inline]
            pub fn carries_shear(&self, damage: f64) -> bool {
                match self {
                    Failure::None => true,
                    $( Failure::$Variant(m) => m.carries_shear(damage), )*
                }
            }
            /// See [`FailureModel::checks_stress`].
            pub fn checks_stress(&self) -> bool {
                match self {
                    Failure::None => false,
                    $( Failure::$Variant(m) => m.checks_stress(), )*
                }
            }
            /// See [`FailureModel::check_stress`].
            #[inline]
            pub fn check_stress(
                &self,
                pressure: f64,
                stress_dev: &mut [f64; 6],
                plastic_strain: f64,
                damage: &mut f64,
            ) {
                match self {
                    Failure::None => {}
                    $( Failure::$Variant(m) => {
                        m.check_stress(pressure, stress_dev, plastic_strain, damage)
                    } )*
                }
            }
            /// The constants as text (empty for `none`).
            pub fn describe(&self) -> String {
                match self {
                    Failure::None => String::new(),
                    $( Failure::$Variant(m) => m.describe(), )*
                }
            }
        }
    };
}

failure_registry! {
    PressureCutoff => pressure_cutoff::PressureCutoff,
    MaxPrincipalStress => max_principal_stress::MaxPrincipalStress,
    PlasticStrain => plastic_strain::PlasticStrain,
}
