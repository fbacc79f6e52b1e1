//! Deviatoric strength models (PHYSICS.md section 6): pure per-particle update functions.
//!
//! Sign convention: tension positive; the Cauchy stress is sigma = -p I + S with S the
//! deviatoric (traceless, symmetric) part, stored as [xx, yy, zz, xy, yz, zx] like
//! `Particles::stress_dev`. Units SI: Pa, 1/s, s, K, kg/m^3, J/(kg K).
//!
//! [`update`] is the hook a time step calls for one particle:
//! 1. Jaumann update of S with the velocity gradient ([`jaumann`]);
//! 2. the model's plastic correction: von Mises radial return to Y for
//!    elastic-perfectly-plastic and Johnson-Cook ([`radial_return`], [`johnson_cook`]), the
//!    implicit viscoplastic return for the power-law model ([`power_law_viscoplastic`]);
//! 3. plastic-work heating dT = sigma_flow deps_p / (rho c_v) when c_v is given.
//!
//! Velocity gradient: `grad_v[a][b] = d v^a / d x^b` (1/s), rows/columns beyond the
//! dimension zero: 1D gives uniaxial strain, 2D plane strain.

pub mod jaumann;
pub mod johnson_cook;
pub mod power_law_viscoplastic;
pub mod radial_return;

use crate::material::Strength;
use johnson_cook::johnson_cook_yield;
use power_law_viscoplastic::PowerLaw;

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

/// Shear modulus G, Pa (0 for `None`).
pub fn shear_modulus(model: &Strength) -> f64 {
    model.shear_modulus()
}

fn power_law(model: &Strength) -> Option<PowerLaw> {
    match *model {
        Strength::PowerLawViscoplastic {
            shear_modulus,
            sigma0,
            eps0,
            n,
            m,
            reference_strain_rate,
            alpha,
            reference_temperature,
        } => Some(PowerLaw {
            shear_modulus,
            sigma0,
            eps0,
            n,
            m,
            reference_strain_rate,
            alpha,
            reference_temperature,
        }),
        _ => None,
    }
}

/// Current yield (flow) stress, Pa: 0 for `None`, infinity for `Elastic`, Y for
/// elastic-perfectly-plastic, the Johnson-Cook Y at the state's plastic strain, plastic
/// strain rate and temperature, and for the power-law model the reference flow stress
/// g(eps_p, T) of seed 001 eq. 2 (the rate-independent limit m -> 0; the actual flow stress
/// at rate epsdot_p is g (epsdot_p/epsdot0)^m).
pub fn yield_stress(model: &Strength, state: &StrengthState) -> f64 {
    match *model {
        Strength::None => 0.0,
        Strength::Elastic { .. } => f64::INFINITY,
        Strength::ElasticPerfectlyPlastic { yield_stress, .. } => yield_stress,
        Strength::JohnsonCook {
            a,
            b,
            n,
            c,
            m,
            reference_strain_rate,
            room_temperature,
            melt_temperature,
            ..
        } => johnson_cook_yield(
            a,
            b,
            n,
            c,
            m,
            reference_strain_rate,
            room_temperature,
            melt_temperature,
            state.plastic_strain,
            state.plastic_strain_rate,
            state.temperature,
        ),
        Strength::PowerLawViscoplastic { .. } => power_law(model)
            .unwrap()
            .g(state.plastic_strain, state.temperature),
    }
}

/// Advances one particle's strength state over `dt` (s) with velocity gradient `grad_v`
/// (1/s), density `density` (kg/m^3) and specific heat `specific_heat` (J/(kg K); without it
/// the temperature is left unchanged).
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
/// to 29% of the step.) Johnson-Cook's yield stress reads a copy of the state of its own.
#[inline(always)]
pub fn update(
    model: &Strength,
    specific_heat: Option<f64>,
    density: f64,
    grad_v: &[[f64; 3]; 3],
    dt: f64,
    state: &mut StrengthState,
) {
    if matches!(model, Strength::None) {
        state.stress_dev = [0.0; 6];
        state.plastic_strain_rate = 0.0;
        return;
    }
    let g = shear_modulus(model);
    let mut s = state.stress_dev;
    jaumann::jaumann_step(g, grad_v, dt, &mut s);
    let (deps, flow) = match *model {
        Strength::None | Strength::Elastic { .. } => {
            state.stress_dev = s;
            return;
        }
        Strength::ElasticPerfectlyPlastic { yield_stress, .. } => (
            radial_return::radial_return(&mut s, yield_stress, g),
            yield_stress,
        ),
        Strength::JohnsonCook { .. } => {
            let copy = *state;
            let y = yield_stress(model, &copy);
            (radial_return::radial_return(&mut s, y, g), y)
        }
        Strength::PowerLawViscoplastic { .. } => {
            let p = power_law(model).unwrap();
            let trial = von_mises(&s);
            let r = p.solve(trial, state.plastic_strain, state.temperature, dt);
            if r.deps > 0.0 && trial > 0.0 {
                let f = r.sigma / trial;
                for v in s.iter_mut() {
                    *v *= f;
                }
            }
            (r.deps, r.sigma)
        }
    };
    state.stress_dev = s;
    state.plastic_strain += deps;
    state.plastic_strain_rate = if dt > 0.0 { deps / dt } else { 0.0 };
    if let Some(cv) = specific_heat {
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
        update(&Strength::None, Some(1.0), 1.0, &grad_v, 1e-6, &mut st);
        assert_eq!(st.stress_dev, [0.0; 6]);
        let el = Strength::Elastic {
            shear_modulus: 1e10,
        };
        for _ in 0..100 {
            update(&el, Some(1.0), 1.0, &grad_v, 1e-6, &mut st);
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
