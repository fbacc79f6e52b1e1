//! Equations of state: given density and specific internal energy, return pressure and
//! the squared sound speed. One file per model; `Eos` dispatches by enum match.

use crate::material::model::Model;

/// Particles of one material side by side in [`EosModel::unfloored_lanes`] (the chunk of
/// `Simulation::update_eos`).
pub const LANES: usize = 8;

/// An equation of state (docs/theory.md section 5): given the reference density rho0, the
/// density rho and the specific internal energy e, the pressure and the squared sound
/// speed, before the floor of [`Eos::evaluate`].
pub trait EosModel: Model {
    /// Pressure (Pa, compression positive) and unfloored squared sound speed
    /// `c^2 = dp/drho|_e + (p/rho^2) dp/de|_rho` (m^2/s^2) at `rho` (kg/m^3, > 0) and `e`
    /// (J/kg) of a material of reference density `rho0` (kg/m^3).
    fn pressure_and_sound_speed_sq(&self, rho0: f64, rho: f64, e: f64) -> (f64, f64);
    /// Bulk sound speed at the reference state rho = rho0, e = 0 (or the model's state of
    /// zero pressure), m/s, unfloored; it sets the floor of c^2.
    fn reference_sound_speed(&self, rho0: f64) -> f64;
    /// The constants as `key = value unit` text, for `hugoniot materials`.
    fn describe(&self) -> String;
    /// [`EosModel::pressure_and_sound_speed_sq`] of `LANES` particles of this material:
    /// `out[0]` the pressures, `out[1]` the unfloored c^2. A model may evaluate them as
    /// vectors; it must give the bits of one particle at a time.
    #[inline]
    fn unfloored_lanes(
        &self,
        rho0: f64,
        rho: &[f64; LANES],
        e: &[f64; LANES],
        out: &mut [[f64; LANES]; 2],
    ) {
        for l in 0..LANES {
            (out[0][l], out[1][l]) = self.pressure_and_sound_speed_sq(rho0, rho[l], e[l]);
        }
    }
}

/// The EOS registry: one line per model, `Variant => file::Struct` (the file is
/// `eos/file.rs`, the struct its constants, implementing [`Model`] and [`EosModel`]).
macro_rules! eos_registry {
    ($( $Variant:ident => $module:ident :: $Model:ident ),* $(,)?) => {
        crate::model_enum! {
            /// An equation of state (docs/theory.md section 5, docs/scenario.md `eos.model`): one
            /// variant per registered model, holding its constants.
            enum Eos { $( $Variant => $module :: $Model ),* }
        }

        impl Eos {
            /// The model's pressure (Pa) and squared sound speed (m^2/s^2) before the floor
            /// (see [`Eos::evaluate`]).
            #[inline]
            pub fn unfloored(&self, rho0: f64, rho: f64, e: f64) -> (f64, f64) {
                match self {
                    $( Eos::$Variant(m) => m.pressure_and_sound_speed_sq(rho0, rho, e), )*
                }
            }

            /// [`Eos::unfloored`] of `LANES` particles of this material (the same bits).
            #[inline]
            pub fn unfloored_lanes(
                &self,
                rho0: f64,
                rho: &[f64; LANES],
                e: &[f64; LANES],
                out: &mut [[f64; LANES]; 2],
            ) {
                match self {
                    $( Eos::$Variant(m) => m.unfloored_lanes(rho0, rho, e, out), )*
                }
            }

            /// Bulk sound speed at the reference state, m/s (unfloored; each model's
            /// `reference_sound_speed` says which state).
            pub fn reference_sound_speed(&self, rho0: f64) -> f64 {
                match self {
                    $( Eos::$Variant(m) => m.reference_sound_speed(rho0), )*
                }
            }

            /// The model's parameters as `key = value unit` text, for `hugoniot materials`.
            pub fn describe(&self) -> String {
                match self {
                    $( Eos::$Variant(m) => m.describe(), )*
                }
            }
        }
    };
}

eos_registry! {
    MieGruneisen => mie_gruneisen::MieGruneisen,
    LinearPolynomial => linear_polynomial::LinearPolynomial,
    Tait => tait::Tait,
    IdealGas => ideal_gas::IdealGas,
    StiffenedGas => stiffened_gas::StiffenedGas,
    Tillotson => tillotson::Tillotson,
}

/// Pressure and squared sound speed returned by [`Eos::evaluate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EosState {
    /// Pressure, Pa (compression positive).
    pub pressure: f64,
    /// Squared sound speed `c^2 = dp/drho|_e + (p/rho^2) dp/de|_rho`, m^2/s^2, never below
    /// [`Eos::sound_speed_sq_floor`].
    pub sound_speed_sq: f64,
    /// True when the model's c^2 was below the floor (or not a number) and the floor was
    /// returned instead; the caller should count and log it (docs/theory.md section 5).
    pub floored: bool,
}

impl EosState {
    /// The state of pressure `pressure` and unfloored c^2 `c2`, with c^2 raised to `floor`
    /// where it is below it (or not a number).
    #[inline]
    pub fn floored_at(pressure: f64, c2: f64, floor: f64) -> EosState {
        // `!(c2 >= floor)` also catches a NaN c^2.
        if c2 >= floor {
            EosState {
                pressure,
                sound_speed_sq: c2,
                floored: false,
            }
        } else {
            EosState {
                pressure,
                sound_speed_sq: floor,
                floored: true,
            }
        }
    }
}

/// The sound-speed floor as a fraction of [`Eos::reference_sound_speed`]: c is kept at or
/// above 0.1% of the reference. No model here reaches it in a state its fit covers; it is
/// hit in deep tension (stiffened gas near e = 0, Mie-Gruneisen far beyond spall) and
/// guards the time step and the artificial viscosity against c^2 <= 0.
pub const SOUND_SPEED_FLOOR_FRACTION: f64 = 1e-3;

/// Absolute lower bound on the floored sound speed, m/s, for models whose reference sound
/// speed is zero (ideal gas, stiffened gas with p_inf = 0).
pub const MIN_SOUND_SPEED: f64 = 1e-3;

impl Eos {
    /// Pressure and squared sound speed at density `rho` (kg/m^3, > 0) and specific
    /// internal energy `e` (J/kg) of a material of reference density `rho0` (kg/m^3).
    /// Formulas: the model files (`mie_gruneisen.rs`, ...; docs/theory.md section 5). c^2 is
    /// computed analytically per model and floored at [`Eos::sound_speed_sq_floor`]
    /// (`floored` says when); the pressure is never altered here (a pressure cutoff is the
    /// failure model's business).
    pub fn evaluate(&self, rho0: f64, rho: f64, e: f64) -> EosState {
        let (pressure, c2) = self.unfloored(rho0, rho, e);
        EosState::floored_at(pressure, c2, self.sound_speed_sq_floor(rho0))
    }

    /// Pressure only, Pa (see [`Eos::evaluate`]).
    pub fn pressure(&self, rho0: f64, rho: f64, e: f64) -> f64 {
        self.evaluate(rho0, rho, e).pressure
    }

    /// The floor on c^2, m^2/s^2:
    /// `max((SOUND_SPEED_FLOOR_FRACTION c_ref)^2, MIN_SOUND_SPEED^2)`.
    pub fn sound_speed_sq_floor(&self, rho0: f64) -> f64 {
        let c =
            (SOUND_SPEED_FLOOR_FRACTION * self.reference_sound_speed(rho0)).max(MIN_SOUND_SPEED);
        c * c
    }
}

/// A number for people: as written when it is short (`1500`, `0.25`), else with 6
/// significant digits in exponent form (`4.15928e9`).
pub fn short_number(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() <= 8 {
        return plain;
    }
    let sci = format!("{v:.5e}");
    let (mantissa, exponent) = sci.split_once('e').unwrap_or((&sci, "0"));
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    format!("{mantissa}e{exponent}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn al2024() -> Eos {
        Eos::MieGruneisen(MieGruneisen {
            c0: 5328.0,
            s: 1.338,
            gamma0: 2.0,
            a: 0.0,
        })
    }

    #[test]
    fn dispatch_matches_model_files() {
        let st = al2024().evaluate(2785.0, 3038.32, 125_000.0);
        let (p, c2) = mie_gruneisen::pressure_and_sound_speed_sq(
            5328.0, 1.338, 2.0, 0.0, 2785.0, 3038.32, 125_000.0,
        );
        assert_eq!((st.pressure, st.sound_speed_sq, st.floored), (p, c2, false));
        assert!((st.pressure / 8.3508e9 - 1.0).abs() < 1e-4);
    }

    #[test]
    fn reference_sound_speeds() {
        assert_eq!(al2024().reference_sound_speed(2785.0), 5328.0);
        let c = al2024().evaluate(2785.0, 2785.0, 0.0).sound_speed_sq.sqrt();
        assert!((c / 5328.0 - 1.0).abs() < 1e-14);
        let lp = Eos::LinearPolynomial(LinearPolynomial {
            c: [0.0, 2.25e9, 0.0, 0.0, 0.0, 0.0, 0.0],
        });
        assert!((lp.reference_sound_speed(1000.0) - 1500.0).abs() < 1e-9);
        assert_eq!(
            Eos::IdealGas(IdealGas { gamma: 1.4 }).reference_sound_speed(1.225),
            0.0
        );
        let sg = Eos::StiffenedGas(StiffenedGas {
            gamma: 4.4,
            p_inf: 6e8,
        });
        let c_ref = sg.reference_sound_speed(1000.0);
        let e0 = 4.4 * 6e8 / (3.4 * 1000.0);
        let st = sg.evaluate(1000.0, 1000.0, e0);
        assert!(st.pressure.abs() < 1e-3);
        assert!((st.sound_speed_sq.sqrt() / c_ref - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sound_speed_floor() {
        // Stiffened gas at e = 0 has c^2 < 0: floored at (1e-3 c_ref)^2.
        let sg = Eos::StiffenedGas(StiffenedGas {
            gamma: 4.4,
            p_inf: 6e8,
        });
        let st = sg.evaluate(1000.0, 1000.0, 0.0);
        assert!(st.floored);
        let c_ref = sg.reference_sound_speed(1000.0);
        assert!((st.sound_speed_sq / (1e-3 * c_ref).powi(2) - 1.0).abs() < 1e-12);
        assert_eq!(st.pressure, -4.4 * 6e8);
        // Ideal gas at e = 0: c = 0, floored at MIN_SOUND_SPEED.
        let st = Eos::IdealGas(IdealGas { gamma: 1.4 }).evaluate(1.225, 1.225, 0.0);
        assert!(st.floored);
        assert_eq!(st.sound_speed_sq, MIN_SOUND_SPEED * MIN_SOUND_SPEED);
        // A normal state is not floored.
        assert!(
            !Eos::IdealGas(IdealGas { gamma: 1.4 })
                .evaluate(1.225, 1.225, 2e5)
                .floored
        );
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short_number(1500.0), "1500");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(4_159_279_778.393_352), "4.15928e9");
        assert_eq!(short_number(1.81e-5), "1.81e-5");
        assert_eq!(short_number(-1.0e9), "-1e9");
    }

    #[test]
    fn never_nan_near_the_singular_compression() {
        let eos = al2024();
        for ratio in [3.0, 3.9, 3.96, 4.0, 10.0, 1e6] {
            let st = eos.evaluate(2785.0, ratio * 2785.0, 1e7);
            assert!(
                st.pressure.is_finite() && st.sound_speed_sq.is_finite(),
                "{ratio}: {st:?}"
            );
            assert!(st.sound_speed_sq > 0.0);
        }
    }
}
