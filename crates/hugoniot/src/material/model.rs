//! What every material model (an EOS, a strength model, a failure model) shares: its name,
//! its constants with their TOML keys, units and defaults, and the checks on them.
//!
//! A model is a struct of its constants in its own file (`eos/mie_gruneisen.rs`,
//! `strength/johnson_cook.rs`, `failure/pressure_cutoff.rs`, ...) implementing [`Model`]
//! and its family's trait (`eos::EosModel`, `strength::StrengthModel`,
//! `failure::FailureModel`). The family's registry (one line per model in `eos/mod.rs`,
//! `strength/mod.rs`, `failure/mod.rs`) makes the enum that the particle loops match on
//! (no trait objects per particle), and the scenario parser, the echo and
//! `hugoniot materials` read the model's [`Model::PARAMS`]: adding a model is its file
//! plus its registry line.

/// One constant of a model: its key in the model's TOML table (case-sensitive), its unit
/// (`""` for a pure number), its default (`None`: required) and what it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    pub key: &'static str,
    pub unit: &'static str,
    pub default: Option<f64>,
    pub meaning: &'static str,
}

/// A required constant.
pub const fn required(key: &'static str, unit: &'static str, meaning: &'static str) -> Param {
    Param {
        key,
        unit,
        default: None,
        meaning,
    }
}

/// A constant with a default.
pub const fn optional(
    key: &'static str,
    unit: &'static str,
    default: f64,
    meaning: &'static str,
) -> Param {
    Param {
        key,
        unit,
        default: Some(default),
        meaning,
    }
}

/// A constant that fails its model's check: the key and what is wrong with its value.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    pub key: &'static str,
    pub message: String,
}

/// `Err` naming `key` unless `ok`.
pub fn ensure(
    ok: bool,
    key: &'static str,
    message: impl FnOnce() -> String,
) -> Result<(), ParamError> {
    if ok {
        Ok(())
    } else {
        Err(ParamError {
            key,
            message: message(),
        })
    }
}

/// A model's name, constants and checks (see the module doc).
pub trait Model: Sized {
    /// The `model` key as a scenario writes it.
    const NAME: &'static str;
    /// The constants, in the order of [`Model::values`] (and of the echo).
    const PARAMS: &'static [Param];
    /// The model from its constants in [`Model::PARAMS`] order (`values.len()` is the
    /// number of parameters; the parser has filled in the defaults).
    fn from_values(values: &[f64]) -> Self;
    /// The constants in [`Model::PARAMS`] order.
    fn values(&self) -> Vec<f64>;
    /// Checks the constants; the error names the offending key.
    fn check(&self) -> Result<(), ParamError> {
        Ok(())
    }
}

/// A registered model as the parser and the echo see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    pub name: &'static str,
    pub params: &'static [Param],
}

/// The [`ModelSpec`] of model type `M`.
pub const fn spec_of<M: Model>() -> ModelSpec {
    ModelSpec {
        name: M::NAME,
        params: M::PARAMS,
    }
}

/// The registry plumbing shared by the three families: the enum of the registered models
/// (each variant wrapping its model struct, after an optional unit variant `None` named
/// `"none"`), `model_name`, `SPECS`, `values`, `build` and `check`, and the `pub mod` of
/// each model's file. Each family's own registry macro calls it and adds the dispatch of
/// its trait's methods.
#[macro_export]
#[doc(hidden)]
macro_rules! model_enum {
    (
        $(#[$meta:meta])*
        enum $Enum:ident { $( @none $none:ident, )? $( $Variant:ident => $module:ident :: $Model:ident ),* $(,)? }
    ) => {
        $( pub mod $module; )*
        $( pub use $module::$Model; )*

        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq)]
        pub enum $Enum {
            $( $none, )?
            $( $Variant($module::$Model), )*
        }

        impl $Enum {
            /// Every registered model, in registry order (`"none"` first where there is one).
            pub const SPECS: &'static [$crate::material::model::ModelSpec] = &[
                $( $crate::model_enum!(@none_spec $none), )?
                $( $crate::material::model::spec_of::<$module::$Model>(), )*
            ];

            /// The `model` key as a scenario writes it.
            pub fn model_name(&self) -> &'static str {
                use $crate::material::model::Model;
                match self {
                    $( $Enum::$none => "none", )?
                    $( $Enum::$Variant(_) => <$module::$Model as Model>::NAME, )*
                }
            }

            /// The constants in the order of the model's `PARAMS`.
            pub fn values(&self) -> Vec<f64> {
                use $crate::material::model::Model;
                match self {
                    $( $Enum::$none => Vec::new(), )?
                    $( $Enum::$Variant(m) => m.values(), )*
                }
            }

            /// The model named `name` from its constants in `PARAMS` order; `None` for a
            /// name that is not registered.
            pub fn build(name: &str, values: &[f64]) -> Option<Self> {
                use $crate::material::model::Model;
                $( if name == "none" { return Some($Enum::$none); } )?
                $(
                    if name == <$module::$Model as Model>::NAME {
                        return Some($Enum::$Variant(<$module::$Model>::from_values(values)));
                    }
                )*
                None
            }

            /// The model's checks on its constants.
            pub fn check(&self) -> Result<(), $crate::material::model::ParamError> {
                use $crate::material::model::Model;
                match self {
                    $( $Enum::$none => Ok(()), )?
                    $( $Enum::$Variant(m) => m.check(), )*
                }
            }
        }
    };
    (@none_spec $none:ident) => {
        $crate::material::model::ModelSpec { name: "none", params: &[] }
    };
}
