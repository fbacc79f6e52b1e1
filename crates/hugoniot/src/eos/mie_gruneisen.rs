//! Mie-Gruneisen EOS with a linear Us-up Hugoniot as reference curve, in the
//! Hugoniot-consistent form of docs/theory.md section 5:
//!
//! ```text
//! mu    = rho/rho0 - 1,   eta = 1 - rho0/rho = mu/(1 + mu)
//! p_H   = rho0 c0^2 mu (1 + mu) / (1 - (s - 1) mu)^2      mu > 0
//!       = rho0 c0^2 mu                                    mu <= 0
//! gamma = gamma0 + a mu
//! p     = (1 - gamma eta/2) p_H + gamma rho0 e
//! ```
//!
//! With `a = 0` this is seed 001's `p = (1 - Gamma chi/2) p_H + Gamma rho e` with
//! `Gamma rho = gamma0 rho0`, and (for mu > 0) exactly LS-DYNA's *EOS_GRUNEISEN,
//! `p = rho0 C^2 mu [1 + (1 - gamma0/2) mu - a/2 mu^2] / [1 - (S1 - 1) mu]^2 + (gamma0 + a mu) E`,
//! because `(1 + mu)(1 - (gamma0 + a mu) eta/2) = 1 + (1 - gamma0/2) mu - a/2 mu^2`.
//! So `a` is LS-DYNA's first-order volume correction to gamma0, applied the same way here.
//! In tension (mu <= 0) we keep the factor `(1 - gamma eta/2)` on `rho0 c0^2 mu` (as
//! docs/theory.md and shared/tools/reference.py do); LS-DYNA drops it there. The two differ by
//! `gamma eta/2 * rho0 c0^2 mu`, second order in mu.
//!
//! Because of the factor `(1 - gamma eta/2)`, on the shocked state `e = e_H = p_H eta/(2 rho0)`
//! the EOS returns `p = p_H` exactly, for every gamma0 and a.
//!
//! Units: rho, rho0 in kg/m^3, c0 in m/s, e in J/kg, p in Pa. Compression positive.

/// The singular compression of the linear Us-up Hugoniot, `mu_max = 1/(s - 1)` (where
/// `1 - (s - 1) mu = 0`, i.e. `rho/rho0 = s/(s - 1)`, the limiting shock compression);
/// `None` for `s <= 1`, where the denominator never vanishes in compression.
#[inline]
pub fn singular_compression(s: f64) -> Option<f64> {
    (s > 1.0).then(|| 1.0 / (s - 1.0))
}

/// The compression is clamped at this fraction of [`singular_compression`]: there the
/// denominator `1 - (s - 1) mu` is 0.01 and `p_H` is about 1e4 times `rho0 c0^2 mu (1 + mu)`,
/// huge but finite. Beyond it the pressure stops rising with density and the sound speed
/// keeps its value at the clamp, so the EOS never returns NaN or infinity. A particle
/// that gets there has left any regime the linear Hugoniot fits (for Al 2024, rho/rho0 = 3.9).
pub const COMPRESSION_CLAMP_FRACTION: f64 = 0.99;

/// The compression actually used: `mu` clamped at `COMPRESSION_CLAMP_FRACTION * mu_max`.
#[inline]
pub fn clamped_compression(s: f64, mu: f64) -> f64 {
    match singular_compression(s) {
        Some(mu_max) => mu.min(COMPRESSION_CLAMP_FRACTION * mu_max),
        None => mu,
    }
}

/// Hugoniot (reference) pressure `p_H(mu)` of a linear Us-up Hugoniot, Pa
/// (docs/theory.md section 5; seed 000 eq. 9-11): `rho0 c0^2 mu (1 + mu)/(1 - (s - 1) mu)^2`
/// for mu > 0, `rho0 c0^2 mu` for mu <= 0. On the Hugoniot state of particle velocity up
/// this equals `rho0 (c0 + s up) up`. `mu` must already be clamped (see [`clamped_compression`]).
#[inline]
pub fn hugoniot_pressure(rho0: f64, c0: f64, s: f64, mu: f64) -> f64 {
    let k = rho0 * c0 * c0;
    if mu > 0.0 {
        let d = 1.0 - (s - 1.0) * mu;
        k * mu * (1.0 + mu) / (d * d)
    } else {
        k * mu
    }
}

/// `d p_H / d mu`, Pa: `rho0 c0^2 (1 + (s + 1) mu)/(1 - (s - 1) mu)^3` for mu > 0,
/// `rho0 c0^2` for mu <= 0 (continuous at mu = 0).
#[inline]
pub fn hugoniot_pressure_slope(rho0: f64, c0: f64, s: f64, mu: f64) -> f64 {
    let k = rho0 * c0 * c0;
    if mu > 0.0 {
        let d = 1.0 - (s - 1.0) * mu;
        k * (1.0 + (s + 1.0) * mu) / (d * d * d)
    } else {
        k
    }
}

/// Pressure (Pa) and unfloored squared sound speed (m^2/s^2) of the Mie-Gruneisen EOS
/// (module doc). `c^2 = dp/drho|_e + (p/rho^2) dp/de|_rho` with
/// `dp/drho|_e = [f' p_H + f p_H' + a rho0 e]/rho0`, `f = 1 - gamma eta/2`,
/// `f' = -(a eta + gamma/(1 + mu)^2)/2`, and `dp/de|_rho = gamma rho0`.
/// Requires rho > 0.
#[inline]
pub fn pressure_and_sound_speed_sq(
    c0: f64,
    s: f64,
    gamma0: f64,
    a: f64,
    rho0: f64,
    rho: f64,
    e: f64,
) -> (f64, f64) {
    let mu = clamped_compression(s, rho / rho0 - 1.0);
    let eta = mu / (1.0 + mu);
    let gamma = gamma0 + a * mu;
    let f = 1.0 - 0.5 * gamma * eta;
    let p_h = hugoniot_pressure(rho0, c0, s, mu);
    let pressure = f * p_h + gamma * rho0 * e;
    let df_dmu = -0.5 * (a * eta + gamma / ((1.0 + mu) * (1.0 + mu)));
    let dp_dmu = df_dmu * p_h + f * hugoniot_pressure_slope(rho0, c0, s, mu) + a * rho0 * e;
    let dp_drho = dp_dmu / rho0;
    let dp_de = gamma * rho0;
    (pressure, dp_drho + pressure / (rho * rho) * dp_de)
}

use super::{EosModel, LANES};
use crate::material::model::{ensure, optional, required, Model, Param, ParamError};

/// [`pressure_and_sound_speed_sq`] of `LANES` particles of one material at once:
/// `out[0]` the pressures, `out[1]` the squared sound speeds. The same expression lane by
/// lane, whose branches the compiler turns into selects, so the same bits as one by one on
/// every instruction set (`isa::lane_dispatch`); as vectors its divisions overlap, where one
/// particle at a time waits for each (a chain of four).
#[inline(always)]
fn lanes_body(param: [f64; 5], rho: &[f64; LANES], e: &[f64; LANES], out: &mut [[f64; LANES]; 2]) {
    let [c0, s, gamma0, a, rho0] = param;
    for l in 0..LANES {
        let (p, c2) = pressure_and_sound_speed_sq(c0, s, gamma0, a, rho0, rho[l], e[l]);
        out[0][l] = p;
        out[1][l] = c2;
    }
}

crate::physics::isa::lane_dispatch! {
    fn lanes_isa<>(
        param: [f64; 5],
        rho: &[f64; LANES],
        e: &[f64; LANES],
        out: &mut [[f64; LANES]; 2],
    ) => lanes_body
}

/// [`pressure_and_sound_speed_sq`] of `LANES` particles of one material (parameters
/// `c0, s, gamma0, a, rho0`), as vectors where the CPU has them: `out[0]` the pressures,
/// `out[1]` the unfloored squared sound speeds.
pub fn lanes(param: [f64; 5], rho: &[f64; LANES], e: &[f64; LANES], out: &mut [[f64; LANES]; 2]) {
    lanes_isa(param, rho, e, out);
}

/// The constants of the Mie-Gruneisen EOS (module doc): `eos = { model = "mie_gruneisen",
/// c0, s, gamma0, a }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MieGruneisen {
    /// Bulk sound speed of the Us-up fit, m/s.
    pub c0: f64,
    /// Slope of the Us-up fit.
    pub s: f64,
    /// Gruneisen coefficient at the reference density.
    pub gamma0: f64,
    /// First-order volume correction to gamma0.
    pub a: f64,
}

impl Model for MieGruneisen {
    const NAME: &'static str = "mie_gruneisen";
    const PARAMS: &'static [Param] = &[
        required("c0", "m/s", "bulk sound speed of the linear Us-up fit Us = c0 + s up"),
        required("s", "", "slope of the Us-up fit"),
        required("gamma0", "", "Gruneisen coefficient at rho0"),
        optional("a", "", 0.0, "first-order volume correction, gamma = gamma0 + a mu"),
    ];
    fn from_values(v: &[f64]) -> Self {
        MieGruneisen {
            c0: v[0],
            s: v[1],
            gamma0: v[2],
            a: v[3],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.c0, self.s, self.gamma0, self.a]
    }
    fn check(&self) -> Result<(), ParamError> {
        let (c0, s) = (self.c0, self.s);
        ensure(c0 > 0.0, "c0", || {
            format!("the bulk sound speed (m/s) must be > 0, got {c0:?}")
        })?;
        ensure(s >= 0.0, "s", || {
            format!("the Us-up slope must be >= 0, got {s:?}")
        })
    }
}

impl EosModel for MieGruneisen {
    #[inline]
    fn pressure_and_sound_speed_sq(&self, rho0: f64, rho: f64, e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(self.c0, self.s, self.gamma0, self.a, rho0, rho, e)
    }
    /// c0, for any gamma0 and a (p = 0 there).
    fn reference_sound_speed(&self, _rho0: f64) -> f64 {
        self.c0
    }
    fn describe(&self) -> String {
        let MieGruneisen { c0, s, gamma0, a } = *self;
        format!("c0 = {c0} m/s, s = {s}, gamma0 = {gamma0}, a = {a}")
    }
    /// As vectors where the CPU has them ([`lanes`]): the same bits.
    #[inline]
    fn unfloored_lanes(
        &self,
        rho0: f64,
        rho: &[f64; LANES],
        e: &[f64; LANES],
        out: &mut [[f64; LANES]; 2],
    ) {
        lanes([self.c0, self.s, self.gamma0, self.a, rho0], rho, e, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes give the bits of one particle at a time on every instruction set the CPU
    /// has: in tension and compression, at and beyond the clamp, with a volume correction,
    /// and for a NaN density.
    #[test]
    fn lanes_are_the_scalar_bits_on_every_instruction_set() {
        use crate::physics::isa::{force_isa, Isa};
        let mut rho = Vec::new();
        let mut e = Vec::new();
        for k in 0..200 {
            // 0.3 rho0 to 4.2 rho0 (Al 2024's clamp is at 3.9), energies of both signs.
            rho.push(RHO0 * (0.3 + 0.0195 * k as f64));
            e.push(1e5 * ((k as f64) * 0.37).sin() * (k % 7) as f64);
        }
        rho.extend([RHO0, f64::NAN, RHO0 * (1.0 + 1e-300), RHO0 * S / (S - 1.0)]);
        e.extend([0.0, 1e3, -0.0, 5e5]);
        while !rho.len().is_multiple_of(LANES) {
            rho.push(RHO0 * 1.1);
            e.push(2e4);
        }
        for a in [0.0, 0.48] {
            let param = [C0, S, G0, a, RHO0];
            for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                force_isa(Some(isa));
                for (rc, ec) in rho.chunks(LANES).zip(e.chunks(LANES)) {
                    let mut out = [[0.0; LANES]; 2];
                    lanes(
                        param,
                        rc.try_into().unwrap(),
                        ec.try_into().unwrap(),
                        &mut out,
                    );
                    for l in 0..LANES {
                        let (p, c2) = pressure_and_sound_speed_sq(C0, S, G0, a, RHO0, rc[l], ec[l]);
                        assert_eq!(
                            (out[0][l].to_bits(), out[1][l].to_bits()),
                            (p.to_bits(), c2.to_bits()),
                            "{isa:?} rho {} e {}",
                            rc[l],
                            ec[l]
                        );
                    }
                }
            }
            force_isa(None);
        }
    }

    // Al 2024, seed 000 Table 1.
    const RHO0: f64 = 2785.0;
    const C0: f64 = 5328.0;
    const S: f64 = 1.338;
    const G0: f64 = 2.0;

    fn shocked_state(up: f64) -> (f64, f64, f64) {
        let us = C0 + S * up;
        let rho = RHO0 * us / (us - up);
        (rho, RHO0 * us * up, 0.5 * up * up)
    }

    #[test]
    fn hugoniot_pressure_equals_rankine_hugoniot() {
        for up in [1.0, 100.0, 500.0, 2000.0] {
            let (rho, p_rh, _) = shocked_state(up);
            let p_h = hugoniot_pressure(RHO0, C0, S, rho / RHO0 - 1.0);
            assert!((p_h / p_rh - 1.0).abs() < 1e-12, "{up}: {p_h} vs {p_rh}");
        }
    }

    /// The key test of docs/theory.md section 5: on the shocked state (rho_H, e_H = p_H eta/(2 rho0))
    /// the EOS returns p_H. V1: u = 500 m/s, p_H = rho0 Us up = 8.35082... GPa.
    #[test]
    fn eos_is_consistent_with_its_hugoniot() {
        for a in [0.0, 0.48] {
            for up in [10.0, 500.0, 1500.0] {
                let (rho, p_h, e_h) = shocked_state(up);
                let eta = 1.0 - RHO0 / rho;
                assert!((e_h / (p_h * eta / (2.0 * RHO0)) - 1.0).abs() < 1e-12);
                let (p, _) = pressure_and_sound_speed_sq(C0, S, G0, a, RHO0, rho, e_h);
                assert!((p / p_h - 1.0).abs() < 1e-12, "a {a} up {up}: {p} vs {p_h}");
            }
        }
        let (rho, p_h, e_h) = shocked_state(500.0);
        assert!((p_h / 8.350_822_2e9 - 1.0).abs() < 1e-7);
        // The look-alike (1 - gamma0 mu/2) p_H + gamma0 rho0 e (NOT implemented) differs from
        // p_H by -(gamma0/2) mu eta p_H. For V1 mu = 500/5497 = 0.090959, eta = 500/5997 =
        // 0.083375, so it is 0.758% low: 8.2875 GPa instead of 8.3508 GPa.
        // docs/theory.md quotes 0.37%; that is half of this (the number for gamma0 = 1).
        let mu = rho / RHO0 - 1.0;
        let look_alike = (1.0 - G0 * mu / 2.0) * p_h + G0 * RHO0 * e_h;
        let deficit = 1.0 - look_alike / p_h;
        assert!((deficit - 0.007_583_68).abs() < 1e-7, "{deficit}");
        assert!((look_alike / 1e9 - 8.287_49).abs() < 1e-4, "{look_alike}");
    }

    #[test]
    fn hand_computed_values() {
        // mu = 0.1, e = 1e5 J/kg, a = 0: K = 2785 * 5328^2 = 7.905_942_144e10 Pa,
        // D = 1 - 0.338*0.1 = 0.9662, p_H = K*0.1*1.1/0.9662^2 = 9.315_630_426e9,
        // eta = 0.1/1.1, f = 1 - eta = 0.909_09..., p = f p_H + 2*2785*1e5.
        let k = RHO0 * C0 * C0;
        assert!((k - 7.905_942_144e10).abs() < 1.0);
        let rho = 1.1 * RHO0;
        let p_h = k * 0.11 / (0.9662f64 * 0.9662);
        let expected = (1.0 - 0.1 / 1.1) * p_h + 2.0 * RHO0 * 1e5;
        let (p, c2) = pressure_and_sound_speed_sq(C0, S, G0, 0.0, RHO0, rho, 1e5);
        assert!((p / expected - 1.0).abs() < 1e-13);
        // c^2 = [-(1/1.21) p_H + f K (1 + 2.338*0.1)/D^3]/rho0 + p/rho^2 * 2 rho0.
        let d = 0.9662f64;
        let dp_dmu = -p_h / 1.21 + (1.0 - 0.1 / 1.1) * k * 1.2338 / (d * d * d);
        let c2_expected = dp_dmu / RHO0 + expected / (rho * rho) * 2.0 * RHO0;
        assert!((c2 / c2_expected - 1.0).abs() < 1e-13);
        // Reference state: p = 0 and c = c0.
        let (p0, c20) = pressure_and_sound_speed_sq(C0, S, G0, 0.3, RHO0, RHO0, 0.0);
        assert_eq!(p0, 0.0);
        assert!((c20.sqrt() / C0 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn gamma0_zero_is_seed_003_eq_7() {
        // Gelatine: p = rho0 c0^2 eta/(1 - s eta)^2.
        let (rho0, c0, s): (f64, f64, f64) = (1040.0, 1570.0, 1.77);
        for ratio in [1.01, 1.1, 1.3] {
            let rho = ratio * rho0;
            let eta = 1.0 - rho0 / rho;
            let expected = rho0 * c0 * c0 * eta / (1.0 - s * eta).powi(2);
            let (p, _) = pressure_and_sound_speed_sq(c0, s, 0.0, 0.0, rho0, rho, 123.0);
            assert!((p / expected - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn sound_speed_matches_finite_differences() {
        let pressure =
            |a: f64, rho: f64, e: f64| pressure_and_sound_speed_sq(C0, S, G0, a, RHO0, rho, e).0;
        for a in [0.0, 0.48] {
            for (ratio, e) in [(1.2, 3e5), (1.05, 1e4), (0.9, 0.0), (0.95, 5e4)] {
                let rho = ratio * RHO0;
                let (p, c2) = pressure_and_sound_speed_sq(C0, S, G0, a, RHO0, rho, e);
                let dr = rho * 1e-6;
                let de = 1.0;
                let dp_drho = (pressure(a, rho + dr, e) - pressure(a, rho - dr, e)) / (2.0 * dr);
                let dp_de = (pressure(a, rho, e + de) - pressure(a, rho, e - de)) / (2.0 * de);
                let c2_fd = dp_drho + p / (rho * rho) * dp_de;
                assert!(
                    (c2 / c2_fd - 1.0).abs() < 1e-6,
                    "{ratio} {e}: {c2} vs {c2_fd}"
                );
            }
        }
    }

    #[test]
    fn singular_compression_is_clamped_and_finite() {
        let mu_max = singular_compression(S).unwrap();
        for factor in [0.999, 1.0, 1.5, 10.0] {
            let rho = RHO0 * (1.0 + factor * mu_max);
            let (p, c2) = pressure_and_sound_speed_sq(C0, S, G0, 0.0, RHO0, rho, 1e6);
            assert!(p.is_finite() && p > 1e15, "{p}");
            assert!(c2.is_finite() && c2 > 0.0, "{c2}");
        }
        assert_eq!(singular_compression(1.0), None);
    }

    proptest::proptest! {
        /// Hugoniot consistency for any material, gamma and particle velocity up to c0/2.
        #[test]
        fn consistent_with_hugoniot_for_any_material(
            rho0 in 500.0..20_000.0f64, c0 in 500.0..8_000.0f64, s in 1.0..2.5f64,
            gamma0 in 0.0..3.0f64, a in 0.0..1.0f64, up_over_c0 in 0.0..0.5f64,
        ) {
            // Compressions up to mu = 0.5 (rho/rho0 = 1.5), beyond any metal shock data.
            let up = up_over_c0 * c0;
            let us = c0 + s * up;
            let rho = rho0 * us / (us - up);
            let p_h = rho0 * us * up;
            let (p, c2) = pressure_and_sound_speed_sq(c0, s, gamma0, a, rho0, rho, 0.5 * up * up);
            // rho itself carries one rounding (relative 1.1e-16), which moves mu = rho/rho0 - 1
            // by 1.1e-16 (1 + mu) and p by that over mu: the bound adds this conditioning, which
            // matters only for weak shocks (up/c0 below 1e-4).
            let mu = rho / rho0 - 1.0;
            let tol = (1e-12 + 4.0 * f64::EPSILON * (1.0 + mu) / mu.max(f64::MIN_POSITIVE)) * p_h.max(1.0);
            proptest::prop_assert!((p - p_h).abs() <= tol, "{} vs {}", p, p_h);
            proptest::prop_assert!(c2 > 0.0);
        }
    }
}
