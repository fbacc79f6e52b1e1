//! Deviatoric strength models (docs/theory.md section 6): pure per-particle update functions.
//!
//! Sign convention: tension positive; the Cauchy stress is sigma = -p I + S with S the
//! deviatoric (traceless, symmetric) part, stored as [xx, yy, zz, xy, yz, zx] like
//! `Particles::stress_dev`. Units SI: Pa, 1/s, s, K, kg/m^3, J/(kg K).
//!
//! [`update`] is the hook a time step calls for one particle, with a [`StrengthContext`]
//! (density, reference density, pressure, specific energy, velocity gradient, dt):
//! 1. Jaumann update of S with the velocity gradient and the shear modulus at the state
//!    ([`jaumann`]);
//! 2. the model's plastic correction: von Mises radial return to Y for
//!    elastic-perfectly-plastic and Johnson-Cook ([`radial_return`], [`johnson_cook`]), the
//!    implicit viscoplastic return for the power-law model ([`power_law_viscoplastic`]);
//! 3. plastic-work heating dT = sigma_flow deps_p / (rho c_v) when c_v is given.
//!
//! Velocity gradient: `grad_v[a][b] = d v^a / d x^b` (1/s), rows/columns beyond the
//! dimension zero: 1D gives uniaxial strain, 2D plane strain.

pub mod jaumann;
pub mod radial_return;

use crate::material::model::{ensure, Model, ParamError};

/// What a constitutive model is given for one particle over one step (SI units).
/// The temperature is the state's ([`StrengthState::temperature`], the body's initial
/// temperature plus plastic-work heating), which the hook also receives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrengthContext {
    /// Density rho, kg/m^3.
    pub density: f64,
    /// Reference density rho0 of the material, kg/m^3.
    pub reference_density: f64,
    /// Pressure p (compression positive), Pa.
    pub pressure: f64,
    /// Specific internal energy e, J/kg.
    pub specific_energy: f64,
    /// Specific heat at constant volume, J/(kg K); without it the temperature stays.
    pub specific_heat: Option<f64>,
    /// Velocity gradient `grad_v[a][b] = d v^a / d x^b`, 1/s (rows and columns beyond the
    /// dimension zero).
    pub grad_v: [[f64; 3]; 3],
    /// Time step, s.
    pub dt: f64,
}

impl StrengthContext {
    /// A particle at its reference density and zero pressure and energy (tests, tables).
    pub fn at_rest(
        specific_heat: Option<f64>,
        density: f64,
        grad_v: &[[f64; 3]; 3],
        dt: f64,
    ) -> Self {
        StrengthContext {
            density,
            reference_density: density,
            pressure: 0.0,
            specific_energy: 0.0,
            specific_heat,
            grad_v: *grad_v,
            dt,
        }
    }
}

/// A deviatoric strength model (docs/theory.md section 6). The hook [`update`] calls, per
/// particle: the shear modulus at the state, the Jaumann step with it, then the model's
/// plastic correction of the trial stress.
pub trait StrengthModel: Model {
    /// The shear modulus at the reference state, Pa (the constants' G).
    fn shear_modulus(&self) -> f64;
    /// The shear modulus at the particle's state (reference density and density in
    /// kg/m^3, pressure in Pa, temperature in K), Pa: the Jaumann step and the
    /// longitudinal signal speed use it. The reference G unless the model says otherwise.
    #[inline]
    fn shear_modulus_at(
        &self,
        _reference_density: f64,
        _density: f64,
        _pressure: f64,
        _temperature: f64,
    ) -> f64 {
        self.shear_modulus()
    }
    /// The current yield (flow) stress, Pa.
    fn yield_stress(&self, state: &StrengthState, ctx: &StrengthContext) -> f64;
    /// Returns the trial deviator `s` (after the Jaumann step with shear modulus `g`) to
    /// the model's flow surface: `Some((plastic strain increment, flow stress))`, or `None`
    /// for a model that never flows (then no plastic state is updated).
    fn plastic_correction(
        &self,
        s: &mut [f64; 6],
        g: f64,
        state: &StrengthState,
        ctx: &StrengthContext,
    ) -> Option<(f64, f64)>;
    /// The constants as text, for `hugoniot materials`.
    fn describe(&self) -> String;
}

/// The strength registry: one line per model, `Variant => file::Struct` (the file is
/// `strength/file.rs`, the struct its constants, implementing [`Model`] and
/// [`StrengthModel`]). `none` (hydrodynamic) is built in.
macro_rules! strength_registry {
    ($( $Variant:ident => $module:ident :: $Model:ident ),* $(,)?) => {
        crate::model_enum! {
            /// Deviatoric strength model (docs/theory.md section 6, docs/scenario.md
            /// `strength.model`); `None`: hydrodynamic, the deviatoric stress stays zero.
            enum Strength { @none None, $( $Variant => $module :: $Model ),* }
        }

        impl Strength {
            /// Shear modulus at the reference state, Pa (0 for `None`).
            pub fn shear_modulus(&self) -> f64 {
                match self {
                    Strength::None => 0.0,
                    $( Strength::$Variant(m) => m.shear_modulus(), )*
                }
            }
            /// Shear modulus at the particle's state, Pa (0 for `None`; see
            /// [`StrengthModel::shear_modulus_at`]).
            #[inline]
            pub fn shear_modulus_at(
                &self,
                reference_density: f64,
                density: f64,
                pressure: f64,
                temperature: f64,
            ) -> f64 {
                match self {
                    Strength::None => 0.0,
                    $( Strength::$Variant(m) => {
                        m.shear_modulus_at(reference_density, density, pressure, temperature)
                    } )*
                }
            }
            /// Current yield (flow) stress, Pa (0 for `None`).
            pub fn yield_stress(&self, state: &StrengthState, ctx: &StrengthContext) -> f64 {
                match self {
                    Strength::None => 0.0,
                    $( Strength::$Variant(m) => m.yield_stress(state, ctx), )*
                }
            }
            #[inline(always)]
            fn plastic_correction(
                &self,
                s: &mut [f64; 6],
                g: f64,
                state: &StrengthState,
                ctx: &StrengthContext,
            ) -> Option<(f64, f64)> {
                match self {
                    Strength::None => None,
                    $( Strength::$Variant(m) => m.plastic_correction(s, g, state, ctx), )*
                }
            }
            /// The constants as text (empty for `None`).
            pub fn describe(&self) -> String {
                match self {
                    Strength::None => String::new(),
                    $( Strength::$Variant(m) => m.describe(), )*
                }
            }
        }
    };
}

strength_registry! {
    Elastic => elastic::Elastic,
    ElasticPerfectlyPlastic => elastic_perfectly_plastic::ElasticPerfectlyPlastic,
    JohnsonCook => johnson_cook::JohnsonCook,
    PowerLawViscoplastic => power_law_viscoplastic::PowerLaw,
    SteinbergGuinan => steinberg_guinan::SteinbergGuinan,
}

/// The checks the strength models share: a key that must be > 0 or >= 0.
pub(crate) fn positive(key: &'static str, x: f64) -> Result<(), ParamError> {
    ensure(x > 0.0, key, || format!("must be > 0, got {x:?}"))
}

/// See [`positive`].
pub(crate) fn nonnegative(key: &'static str, x: f64) -> Result<(), ParamError> {
    ensure(x >= 0.0, key, || format!("must be >= 0, got {x:?}"))
}

/// The shear modulus every strength model has: > 0, Pa.
pub(crate) fn check_shear_modulus(key: &'static str, g: f64) -> Result<(), ParamError> {
    ensure(g > 0.0, key, || format!("must be > 0 (Pa), got {g:?}"))
}

/// Strain rate edot = (L + L^T)/2 and spin omega = (L - L^T)/2 of a velocity gradient L, 1/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrainRate {
    pub edot: [[f64; 3]; 3],
    pub omega: [[f64; 3]; 3],
}

/// Splits the velocity gradient `L[a][b] = d v^a / d x^b` into strain rate and spin.
pub fn split(grad_v: &[[f64; 3]; 3]) -> StrainRate {
    let mut r = StrainRate::default();
    for a in 0..3 {
        for b in 0..3 {
            r.edot[a][b] = 0.5 * (grad_v[a][b] + grad_v[b][a]);
            r.omega[a][b] = 0.5 * (grad_v[a][b] - grad_v[b][a]);
        }
    }
    r
}

/// Per-particle strength state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrengthState {
    /// Deviatoric stress S, Pa, [xx, yy, zz, xy, yz, zx].
    pub stress_dev: [f64; 6],
    /// Accumulated equivalent plastic strain (dimensionless).
    pub plastic_strain: f64,
    /// Equivalent plastic strain rate of the last step, 1/s.
    pub plastic_strain_rate: f64,
    /// Temperature, K.
    pub temperature: f64,
}

/// 6-component symmetric storage to a 3x3 matrix.
pub fn to_mat(s: &[f64; 6]) -> [[f64; 3]; 3] {
    crate::math::sym_matrix::<3>(s)
}

/// 3x3 matrix to 6-component storage, symmetrising the off-diagonal pairs.
pub fn from_mat(m: &[[f64; 3]; 3]) -> [f64; 6] {
    [
        m[0][0],
        m[1][1],
        m[2][2],
        0.5 * (m[0][1] + m[1][0]),
        0.5 * (m[1][2] + m[2][1]),
        0.5 * (m[2][0] + m[0][2]),
    ]
}

/// Von Mises equivalent stress sqrt(3/2 S:S) = sqrt(3 J2), Pa.
pub fn von_mises(s: &[f64; 6]) -> f64 {
    crate::particles::von_mises(s)
}

/// Shear modulus G at the reference state, Pa (0 for `None`).
pub fn shear_modulus(model: &Strength) -> f64 {
    model.shear_modulus()
}

/// Current yield (flow) stress, Pa, of a particle at rest (reference density, zero
/// pressure; see [`StrengthContext::at_rest`]): 0 for `None`, infinity for `Elastic`, Y
/// for elastic-perfectly-plastic, the Johnson-Cook Y at the state's plastic strain, plastic
/// strain rate and temperature, and for the power-law model the reference flow stress
/// g(eps_p, T) of seed 001 eq. 2 (the rate-independent limit m -> 0; the actual flow stress
/// at rate epsdot_p is g (epsdot_p/epsdot0)^m).
pub fn yield_stress(model: &Strength, state: &StrengthState) -> f64 {
    model.yield_stress(
        state,
        &StrengthContext::at_rest(None, 1.0, &[[0.0; 3]; 3], 0.0),
    )
}

/// Advances one particle's strength state over `ctx.dt` (s) with the velocity gradient
/// `ctx.grad_v` (1/s), at density `ctx.density` (kg/m^3) and pressure `ctx.pressure` (Pa),
/// with specific heat `ctx.specific_heat` (J/(kg K); without it the temperature is left
/// unchanged).
///
/// Johnson-Cook uses the plastic strain rate of the previous step in its rate term (explicit
/// lag); the power-law model is integrated implicitly. `plastic_strain_rate` is set to the
/// step's increment / dt for plastic models.
///
/// Inlined, and working on a copy of the stress: the state then stays in registers in the
/// particle loop that calls it. (A state behind a reference that escapes to a call is kept
/// in memory; the caller stored its copy in 16-byte pieces and the update loaded it in
/// pieces that straddled them, and each such load waited for the stores to retire. That
/// was a fifth of the update on the 1D plate; the constitutive stage there went from 36%
/// to 29% of the step.) The plastic correction reads a copy of the state of its own.
#[inline(always)]
pub fn update(model: &Strength, ctx: &StrengthContext, state: &mut StrengthState) {
    if matches!(model, Strength::None) {
        state.stress_dev = [0.0; 6];
        state.plastic_strain_rate = 0.0;
        return;
    }
    let dt = ctx.dt;
    let g = model.shear_modulus_at(
        ctx.reference_density,
        ctx.density,
        ctx.pressure,
        state.temperature,
    );
    let mut s = state.stress_dev;
    jaumann::jaumann_step(g, &ctx.grad_v, dt, &mut s);
    let copy = *state;
    let Some((deps, flow)) = model.plastic_correction(&mut s, g, &copy, ctx) else {
        state.stress_dev = s;
        return;
    };
    state.stress_dev = s;
    state.plastic_strain += deps;
    state.plastic_strain_rate = if dt > 0.0 { deps / dt } else { 0.0 };
    if let Some(cv) = ctx.specific_heat {
        let density = ctx.density;
        if cv > 0.0 && density > 0.0 {
            state.temperature += flow.max(0.0) * deps / (density * cv);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_is_sym_plus_antisym() {
        let l = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        let r = split(&l);
        for a in 0..3 {
            for b in 0..3 {
                assert_eq!(r.edot[a][b], r.edot[b][a]);
                assert_eq!(r.omega[a][b], -r.omega[b][a]);
                assert_eq!(r.edot[a][b] + r.omega[a][b], l[a][b]);
            }
        }
    }

    #[test]
    fn none_keeps_zero_and_elastic_never_yields() {
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -1e5;
        grad_v[0][1] = 3e4;
        let mut st = StrengthState::default();
        update(
            &Strength::None,
            &StrengthContext::at_rest(Some(1.0), 1.0, &grad_v, 1e-6),
            &mut st,
        );
        assert_eq!(st.stress_dev, [0.0; 6]);
        let el = Strength::Elastic(Elastic {
            shear_modulus: 1e10,
        });
        for _ in 0..100 {
            update(
                &el,
                &StrengthContext::at_rest(Some(1.0), 1.0, &grad_v, 1e-6),
                &mut st,
            );
        }
        assert!(von_mises(&st.stress_dev) > 1e10);
        assert_eq!(st.plastic_strain, 0.0);
        assert_eq!(st.temperature, 0.0);
        let s = st.stress_dev;
        assert!((s[0] + s[1] + s[2]).abs() < 1e-6 * von_mises(&s));
    }

    #[test]
    fn mat_roundtrip() {
        let s = [1.0, 2.0, -3.0, 4.0, 5.0, 6.0];
        assert_eq!(from_mat(&to_mat(&s)), s);
    }
}
