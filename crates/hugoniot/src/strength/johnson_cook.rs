//! Johnson-Cook flow stress (docs/theory.md section 6; G. R. Johnson and W. H. Cook, 7th Int.
//! Symp. Ballistics, 1983, eq. 1):
//!
//! Y = (A + B eps_p^n) (1 + C ln epsdot*) (1 - T*^m),
//! epsdot* = max(epsdot_p / epsdot0, 1),  T* = clamp((T - T_room)/(T_melt - T_room), 0, 1).
//!
//! The normalised rate is clamped below at 1 (the quasi-static limit used by most codes,
//! e.g. LS-DYNA MAT_015): ln epsdot* >= 0, so the rate factor never drops below 1 and
//! ln(0) at a particle that has not yet flowed cannot occur. T* is clamped to [0, 1]:
//! no hardening below room temperature, zero strength at and above melt.
//! Units: A, B, Y in Pa; epsdot in 1/s; T in K; n, C, m dimensionless.

use super::{
    check_shear_modulus, nonnegative, positive, radial_return, StrengthContext, StrengthModel,
    StrengthState,
};
use crate::material::model::{ensure, optional, required, Model, Param, ParamError};

/// Johnson-Cook flow stress, Pa, at plastic strain `eps_p`, plastic strain rate `epsdot_p`
/// (1/s) and temperature `t` (K). Never negative.
#[allow(clippy::too_many_arguments)]
pub fn johnson_cook_yield(
    a: f64,
    b: f64,
    n: f64,
    c: f64,
    m: f64,
    reference_strain_rate: f64,
    room_temperature: f64,
    melt_temperature: f64,
    eps_p: f64,
    epsdot_p: f64,
    t: f64,
) -> f64 {
    let hard = a + b * eps_p.max(0.0).powf(n);
    let rstar = if reference_strain_rate > 0.0 {
        (epsdot_p / reference_strain_rate).max(1.0)
    } else {
        1.0
    };
    let rate = 1.0 + c * rstar.ln();
    let span = melt_temperature - room_temperature;
    let tstar = if span > 0.0 {
        ((t - room_temperature) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let therm = if tstar > 0.0 {
        1.0 - tstar.powf(m)
    } else {
        1.0
    };
    (hard * rate * therm).max(0.0)
}

/// `strength = { model = "johnson_cook", shear_modulus, a, b, n, c, m,
/// reference_strain_rate, room_temperature, melt_temperature }` (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JohnsonCook {
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// A, Pa.
    pub a: f64,
    /// B, Pa.
    pub b: f64,
    pub n: f64,
    pub c: f64,
    pub m: f64,
    /// epsdot0, 1/s.
    pub reference_strain_rate: f64,
    /// T_room, K.
    pub room_temperature: f64,
    /// T_melt, K.
    pub melt_temperature: f64,
}

impl Model for JohnsonCook {
    const NAME: &'static str = "johnson_cook";
    const PARAMS: &'static [Param] = &[
        required("shear_modulus", "Pa", "shear modulus G"),
        required("a", "Pa", "yield stress A at zero plastic strain"),
        required("b", "Pa", "hardening modulus B"),
        required("n", "", "hardening exponent n"),
        required("c", "", "strain-rate coefficient C"),
        required("m", "", "thermal-softening exponent m"),
        optional("reference_strain_rate", "1/s", 1.0, "reference plastic strain rate epsdot0"),
        optional("room_temperature", "K", 293.0, "room temperature T_room"),
        required("melt_temperature", "K", "melt temperature T_melt"),
    ];
    fn from_values(v: &[f64]) -> Self {
        JohnsonCook {
            shear_modulus: v[0],
            a: v[1],
            b: v[2],
            n: v[3],
            c: v[4],
            m: v[5],
            reference_strain_rate: v[6],
            room_temperature: v[7],
            melt_temperature: v[8],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![
            self.shear_modulus,
            self.a,
            self.b,
            self.n,
            self.c,
            self.m,
            self.reference_strain_rate,
            self.room_temperature,
            self.melt_temperature,
        ]
    }
    fn check(&self) -> Result<(), ParamError> {
        check_shear_modulus("shear_modulus", self.shear_modulus)?;
        nonnegative("a", self.a)?;
        nonnegative("b", self.b)?;
        positive("reference_strain_rate", self.reference_strain_rate)?;
        positive("room_temperature", self.room_temperature)?;
        let (room, melt) = (self.room_temperature, self.melt_temperature);
        ensure(melt > room, "melt_temperature", || {
            format!("must exceed room_temperature ({room:?} K), got {melt:?}")
        })
    }
}

impl StrengthModel for JohnsonCook {
    fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
    /// The Johnson-Cook Y at the state's plastic strain, plastic strain rate and
    /// temperature.
    #[inline]
    fn yield_stress(&self, state: &StrengthState, _ctx: &StrengthContext) -> f64 {
        johnson_cook_yield(
            self.a,
            self.b,
            self.n,
            self.c,
            self.m,
            self.reference_strain_rate,
            self.room_temperature,
            self.melt_temperature,
            state.plastic_strain,
            state.plastic_strain_rate,
            state.temperature,
        )
    }
    #[inline]
    fn plastic_correction(
        &self,
        s: &mut [f64; 6],
        g: f64,
        state: &StrengthState,
        ctx: &StrengthContext,
    ) -> Option<(f64, f64)> {
        let y = self.yield_stress(state, ctx);
        Some((radial_return::radial_return(s, y, g), y))
    }
    fn describe(&self) -> String {
        let JohnsonCook {
            shear_modulus,
            a,
            b,
            n,
            c,
            m,
            reference_strain_rate,
            room_temperature,
            melt_temperature,
        } = *self;
        format!(
            "G = {} GPa, A = {} MPa, B = {} MPa, n = {n}, C = {c}, m = {m}, \
             eps_dot0 = {reference_strain_rate} 1/s, T_room = {room_temperature} K, \
             T_melt = {melt_temperature} K",
            shear_modulus / 1e9,
            a / 1e6,
            b / 1e6
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::{update, yield_stress, StrengthContext, StrengthState};
    use super::*;
    use crate::material::Strength;

    fn steel() -> Strength {
        // 4340 steel (Johnson & Cook 1983, table 1).
        Strength::JohnsonCook(JohnsonCook {
            shear_modulus: 77.5e9,
            a: 792e6,
            b: 510e6,
            n: 0.26,
            c: 0.014,
            m: 1.03,
            reference_strain_rate: 1.0,
            room_temperature: 294.0,
            melt_temperature: 1793.0,
        })
    }

    #[test]
    fn reference_state_gives_a() {
        let st = StrengthState {
            plastic_strain: 0.0,
            plastic_strain_rate: 1.0,
            temperature: 294.0,
            ..Default::default()
        };
        assert!((yield_stress(&steel(), &st) - 792e6).abs() < 1e-6);
        // Below the reference rate (and at rate 0) the rate factor is clamped to 1.
        let st0 = StrengthState {
            plastic_strain_rate: 0.0,
            ..st
        };
        assert!((yield_stress(&steel(), &st0) - 792e6).abs() < 1e-6);
        // Below room temperature: no extra hardening.
        let cold = StrengthState {
            temperature: 100.0,
            ..st
        };
        assert!((yield_stress(&steel(), &cold) - 792e6).abs() < 1e-6);
    }

    #[test]
    fn hardening_and_rate() {
        let y = johnson_cook_yield(
            1.0, 2.0, 0.5, 0.1, 1.0, 1.0, 300.0, 1000.0, 0.25, 100.0, 300.0,
        );
        let expected = (1.0 + 2.0 * 0.5) * (1.0 + 0.1 * 100f64.ln());
        assert!((y - expected).abs() < 1e-12);
        // Half way to melt with m = 1: factor 1/2.
        let y = johnson_cook_yield(1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 300.0, 1000.0, 0.0, 0.0, 650.0);
        assert!((y - 0.5).abs() < 1e-12);
    }

    #[test]
    fn melt_gives_zero_strength() {
        let st = StrengthState {
            temperature: 1793.0,
            ..Default::default()
        };
        assert_eq!(yield_stress(&steel(), &st), 0.0);
        let hot = StrengthState {
            temperature: 3000.0,
            ..Default::default()
        };
        assert_eq!(yield_stress(&steel(), &hot), 0.0);
        // A molten particle keeps no deviatoric stress.
        let mut st = StrengthState {
            stress_dev: [1e8, -5e7, -5e7, 1e7, 0.0, 0.0],
            temperature: 1800.0,
            ..Default::default()
        };
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -1e3;
        update(
            &steel(),
            &StrengthContext::at_rest(Some(477.0), 7830.0, &grad_v, 1e-9),
            &mut st,
        );
        assert!(st.stress_dev.iter().all(|v| *v == 0.0));
    }

    #[test]
    fn plastic_flow_saturates_at_jc_yield() {
        let model = steel();
        let mut grad_v = [[0.0; 3]; 3];
        let edot = 1.0e5;
        grad_v[0][0] = -edot;
        let mut st = StrengthState {
            temperature: 294.0,
            ..Default::default()
        };
        let dt = 1e-8;
        for _ in 0..20000 {
            update(
                &model,
                &StrengthContext::at_rest(Some(477.0), 7830.0, &grad_v, dt),
                &mut st,
            );
        }
        assert!(st.plastic_strain > 0.0);
        // Hardening takes a small part of the increment: rate slightly below 2/3 edot.
        assert!((st.plastic_strain_rate - 2.0 / 3.0 * edot).abs() < 1e-2 * edot);
        let seq = super::super::von_mises(&st.stress_dev);
        // The return uses the rate of the previous step; at steady flow they agree.
        let y = yield_stress(&model, &st);
        assert!((seq - y).abs() < 2e-3 * y, "{seq} {y}");
        assert!(st.temperature > 294.0);
    }
}
