//! Uniaxial-strain shock states of an elastic-perfectly-plastic solid with a Mie-Gruneisen
//! EOS (docs/theory.md section 12; docs/validation.md V2 and V4; e.g. Meyers, "Dynamic Behavior of
//! Materials", 1994, sections 2.3 and 5.2; Davison, "Fundamentals of Shock Wave Propagation
//! in Solids", 2008, ch. 8). Compression positive, SI units, lab frame with the material at
//! rest ahead of the waves.
//!
//! ```text
//! K        = rho0 c0^2                          bulk modulus
//! C_L      = sqrt((K + 4G/3)/rho0)              longitudinal (elastic) wave speed
//! sigma_HEL = Y (K + 4G/3)/(2G)                 Hugoniot elastic limit (sigma_x at yield)
//! u_HEL    = sigma_HEL/(rho0 C_L)               particle velocity behind the precursor
//! ```
//!
//! Two-wave structure (the same equations as shared/tools/reference.py `epp_two_wave`):
//! the elastic precursor is a first-order (linear) jump at C_L to the HEL state
//! `(sigma_HEL, u_HEL, rho1 = rho0 C_L/(C_L - u_HEL), e1 = sigma_HEL (1/rho0 - 1/rho1)/2)`.
//! The plastic shock of lab speed U then takes the HEL state to particle velocity `up`:
//!
//! ```text
//! rho2  = rho1 (U - u1)/(U - up)                           mass
//! sig2  = sigma_HEL + rho1 (U - u1)(up - u1)               momentum
//! e2    = e1 + (sigma_HEL + sig2)(1/rho1 - 1/rho2)/2       energy
//! sig2  = p_MG(rho2, e2) + 2Y/3                            on the yield surface
//! ```
//!
//! with `p_MG` the Hugoniot-consistent Mie-Gruneisen pressure of docs/theory.md section 5
//! ([`crate::eos::mie_gruneisen`]); U is found by bisection on the last line.

use super::hugoniot::LinearHugoniot;
use crate::eos::mie_gruneisen::{
    clamped_compression, hugoniot_pressure, pressure_and_sound_speed_sq, singular_compression,
};
use crate::eos::{Eos, MieGruneisen};
use crate::material::{Material, Strength};
use crate::strength::{Elastic, ElasticPerfectlyPlastic};
use std::fmt::Write;

/// An elastic-perfectly-plastic solid with a Mie-Gruneisen EOS (gamma = gamma0, i.e. `a = 0`).
/// `yield_stress = f64::INFINITY` describes a purely elastic solid (see [`Self::from_material`]
/// and [`Self::two_wave_state`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticPlastic {
    /// Reference density, kg/m^3.
    pub rho0: f64,
    /// Bulk sound speed of the linear Us-up Hugoniot, m/s.
    pub c0: f64,
    /// Slope of the linear Us-up Hugoniot.
    pub s: f64,
    /// Gruneisen coefficient gamma0.
    pub gamma0: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Yield stress Y (von Mises), Pa; infinite for a purely elastic solid.
    pub yield_stress: f64,
}

/// The state behind a uniaxial-strain compression wave (elastic precursor + plastic shock),
/// SI units, lab frame, compression positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoWaveState {
    /// Particle velocity behind the wave(s), m/s.
    pub particle_velocity: f64,
    /// Longitudinal wave speed C_L, m/s (precursor speed).
    pub longitudinal_speed: f64,
    /// Hugoniot elastic limit sigma_HEL, Pa (infinite for an elastic solid).
    pub sigma_hel: f64,
    /// Particle velocity behind the precursor, u_HEL = sigma_HEL/(rho0 C_L), m/s.
    pub u_hel: f64,
    /// Free-surface velocity of the HEL step, 2 u_HEL, m/s.
    pub v_fs_hel: f64,
    /// Plastic shock speed U in the lab frame, m/s. With `elastic_only` this is the speed of
    /// the single elastic wave (C_L on the first-order branch).
    pub plastic_shock_speed: f64,
    /// Longitudinal stress sigma_xx, Pa.
    pub sigma_xx: f64,
    /// Pressure (mean stress), Pa.
    pub pressure: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Specific internal energy (from the energy jump conditions), J/kg.
    pub energy: f64,
    /// `up <= u_HEL`: a single elastic wave, no plastic shock.
    pub elastic_only: bool,
    /// The plastic shock would be at least as fast as the precursor (U >= C_L): the two-wave
    /// solution is not valid any more (a single overdriven shock forms). Not reached in V2/V4.
    pub overdriven: bool,
}

impl ElasticPlastic {
    /// From a material library entry: a Mie-Gruneisen EOS with `a = 0` and
    /// `elastic_perfectly_plastic` strength; `elastic` strength gives `yield_stress =
    /// f64::INFINITY` (a purely elastic solid; [`Self::two_wave_state`] then uses the
    /// nonlinear elastic Hugoniot). `None` for any other EOS or strength, or `a != 0`
    /// (the two-wave equations here, like reference.py, use gamma = gamma0).
    pub fn from_material(material: &Material) -> Option<Self> {
        let Eos::MieGruneisen(MieGruneisen { c0, s, gamma0, a }) = material.eos else {
            return None;
        };
        if a != 0.0 {
            return None;
        }
        let (shear_modulus, yield_stress) = match material.strength {
            Strength::Elastic(Elastic { shear_modulus }) => (shear_modulus, f64::INFINITY),
            Strength::ElasticPerfectlyPlastic(ElasticPerfectlyPlastic {
                shear_modulus,
                yield_stress,
            }) => (shear_modulus, yield_stress),
            _ => return None,
        };
        Some(Self {
            rho0: material.density,
            c0,
            s,
            gamma0,
            shear_modulus,
            yield_stress,
        })
    }

    /// Bulk modulus `K = rho0 c0^2`, Pa.
    pub fn bulk_modulus(&self) -> f64 {
        self.rho0 * self.c0 * self.c0
    }

    /// Longitudinal modulus `K + 4G/3`, Pa.
    fn longitudinal_modulus(&self) -> f64 {
        self.bulk_modulus() + 4.0 * self.shear_modulus / 3.0
    }

    /// Longitudinal wave speed `C_L = sqrt((K + 4G/3)/rho0)`, m/s.
    pub fn longitudinal_speed(&self) -> f64 {
        (self.longitudinal_modulus() / self.rho0).sqrt()
    }

    /// Hugoniot elastic limit `sigma_HEL = Y (K + 4G/3)/(2G) = Y (1 - nu)/(1 - 2 nu)`, Pa.
    pub fn hel(&self) -> f64 {
        self.yield_stress * self.longitudinal_modulus() / (2.0 * self.shear_modulus)
    }

    /// Particle velocity at the HEL, `sigma_HEL/(rho0 C_L)`, m/s.
    pub fn hel_particle_velocity(&self) -> f64 {
        self.hel() / (self.rho0 * self.longitudinal_speed())
    }

    /// The linear Us-up (hydrodynamic) Hugoniot of the same EOS.
    pub fn hydrodynamic(&self) -> LinearHugoniot {
        LinearHugoniot::new(self.rho0, self.c0, self.s)
    }

    /// Mie-Gruneisen pressure (Pa) and squared bulk sound speed at (rho, e).
    fn eos(&self, rho: f64, e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(self.c0, self.s, self.gamma0, 0.0, self.rho0, rho, e)
    }

    /// The uniaxial-strain state behind the compression wave(s) with particle velocity
    /// `up >= 0` (module doc):
    ///
    /// - `up > u_HEL`: elastic precursor + plastic shock (reference.py `epp_two_wave`,
    ///   the same 200-step bisection on U in `(up + 1, 3 C_L)`);
    /// - `up <= u_HEL`, finite Y: the first-order elastic wave, `sigma_xx = rho0 C_L up`,
    ///   `rho = rho0 C_L/(C_L - up)`, `p = sigma_xx K/(K + 4G/3)`;
    /// - infinite Y (elastic solid): the nonlinear elastic Hugoniot
    ///   `sigma_xx = p_MG(rho, e) + (4/3) G ln(rho/rho0)` with `e = sigma_xx eta/(2 rho0)`,
    ///   `eta = 1 - rho0/rho`, i.e. `sigma_xx = p_H(mu) + (4/3) G ln(rho/rho0)/(1 - gamma0 eta/2)`,
    ///   and `up = sqrt(sigma_xx eta/rho0)`, `U = up/eta` (mass and momentum jumps); rho by
    ///   bisection on up(eta), which increases with eta.
    pub fn two_wave_state(&self, up: f64) -> TwoWaveState {
        let cl = self.longitudinal_speed();
        let s_hel = self.hel();
        let u1 = self.hel_particle_velocity();
        let mut st = TwoWaveState {
            particle_velocity: up,
            longitudinal_speed: cl,
            sigma_hel: s_hel,
            u_hel: u1,
            v_fs_hel: 2.0 * u1,
            plastic_shock_speed: cl,
            sigma_xx: 0.0,
            pressure: 0.0,
            density: self.rho0,
            energy: 0.0,
            elastic_only: true,
            overdriven: false,
        };
        if up <= 0.0 {
            return st;
        }
        if !self.yield_stress.is_finite() {
            return self.nonlinear_elastic(st);
        }
        if up <= u1 {
            st.sigma_xx = self.rho0 * cl * up;
            st.pressure = st.sigma_xx * self.bulk_modulus() / self.longitudinal_modulus();
            st.density = self.rho0 * cl / (cl - up);
            st.energy = 0.5 * up * up;
            return st;
        }
        let rho1 = self.rho0 * cl / (cl - u1);
        let e1 = 0.5 * s_hel * (1.0 / self.rho0 - 1.0 / rho1);
        let two_thirds_y = 2.0 * self.yield_stress / 3.0;
        let state = |u: f64| {
            let rho2 = rho1 * (u - u1) / (u - up);
            let sig2 = s_hel + rho1 * (u - u1) * (up - u1);
            let e2 = e1 + 0.5 * (s_hel + sig2) * (1.0 / rho1 - 1.0 / rho2);
            let p2 = self.eos(rho2, e2).0;
            (sig2 - (p2 + two_thirds_y), sig2, p2, rho2, e2)
        };
        let (mut lo, mut hi) = (up + 1.0, 3.0 * cl);
        let mut u = 0.5 * (lo + hi);
        for _ in 0..200 {
            u = 0.5 * (lo + hi);
            if state(u).0 > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
        }
        let (_, sig2, p2, rho2, e2) = state(u);
        st.plastic_shock_speed = u;
        st.sigma_xx = sig2;
        st.pressure = p2;
        st.density = rho2;
        st.energy = e2;
        st.elastic_only = false;
        st.overdriven = u >= cl;
        st
    }

    /// Nonlinear elastic Hugoniot (infinite Y), see [`Self::two_wave_state`].
    fn nonlinear_elastic(&self, mut st: TwoWaveState) -> TwoWaveState {
        let up = st.particle_velocity;
        let g43 = 4.0 * self.shear_modulus / 3.0;
        let sigma_of = |eta: f64| {
            let mu = clamped_compression(self.s, eta / (1.0 - eta));
            let p_h = hugoniot_pressure(self.rho0, self.c0, self.s, mu);
            p_h + g43 * (-(1.0 - eta).ln()) / (1.0 - 0.5 * self.gamma0 * eta)
        };
        let up_of = |eta: f64| (sigma_of(eta) * eta / self.rho0).sqrt();
        // Upper bracket: the clamp of the Mie-Gruneisen compression (or eta = 0.9 for s <= 1).
        let mu_max = singular_compression(self.s).map_or(9.0, |m| 0.98 * m);
        let (mut lo, mut hi) = (0.0, mu_max / (1.0 + mu_max));
        for _ in 0..200 {
            let eta = 0.5 * (lo + hi);
            if up_of(eta) > up {
                hi = eta;
            } else {
                lo = eta;
            }
        }
        let eta = 0.5 * (lo + hi);
        let sigma = sigma_of(eta);
        let rho = self.rho0 / (1.0 - eta);
        st.sigma_xx = sigma;
        st.pressure = sigma - g43 * (rho / self.rho0).ln();
        st.density = rho;
        st.energy = 0.5 * sigma * eta / self.rho0;
        st.plastic_shock_speed = up / eta;
        st
    }

    /// Longitudinal stress on the uniaxial-strain Hugoniot, sigma_x(up), Pa.
    pub fn stress(&self, up: f64) -> f64 {
        self.two_wave_state(up).sigma_xx
    }

    /// Free-surface velocity (m/s) after the shocked state of particle velocity `up` reaches a
    /// free surface and releases elastic-plastically (first-order model, Meyers 1994 sec. 7.3;
    /// Davison 2008 ch. 8):
    ///
    /// 1. elastic release at the shocked-state longitudinal speed
    ///    `C_L2 = sqrt(c_b^2 + 4G/(3 rho2))` (c_b the Mie-Gruneisen bulk sound speed at
    ///    (rho2, e2)) until the deviator reverses from +2Y/3 to -2Y/3: strain change Y/G, so
    ///    sigma_x drops by `(K + 4G/3) Y/G = 2 sigma_HEL` (not by 4Y/3, which is only the
    ///    deviator's share; the pressure drops by `K Y/G`), and
    ///    `du_e = 2 sigma_HEL/(rho2 C_L2)`;
    /// 2. plastic release from `p_b = p2 - K Y/G` to the free surface, where sigma_x = 0, i.e.
    ///    `p = 2Y/3` on the reverse yield surface. The release isentrope is approximated by the
    ///    hydrodynamic Hugoniot mirrored in the p-u plane: `du_p = u_H(p_b) - u_H(2Y/3)` with
    ///    `u_H(p)` the particle velocity of the linear Us-up Hugoniot at pressure p.
    ///
    /// `v_fs = up + du_e + du_p`. For Y = 0 this is exactly `2 up`; for a purely elastic
    /// state (`elastic_only`) the release mirrors the loading path, `v_fs = 2 up`.
    pub fn free_surface_velocity_after_release(&self, up: f64) -> f64 {
        let st = self.two_wave_state(up);
        if st.elastic_only {
            return 2.0 * up;
        }
        let (_, cb2) = self.eos(st.density, st.energy);
        let cl2 = (cb2.max(0.0) + 4.0 * self.shear_modulus / (3.0 * st.density)).sqrt();
        let du_e = 2.0 * st.sigma_hel / (st.density * cl2);
        let y = self.yield_stress;
        let p_b = st.pressure - self.bulk_modulus() * y / self.shear_modulus;
        let h = self.hydrodynamic();
        let p_end = 2.0 * y / 3.0;
        let du_p = if p_b > p_end {
            h.particle_velocity(p_b) - h.particle_velocity(p_end)
        } else {
            0.0
        };
        up + du_e + du_p
    }
}

/// The state after a planar impact of two elastic-perfectly-plastic solids.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticPlasticMatch {
    /// Impact velocity v, m/s.
    pub impact_velocity: f64,
    /// Interface particle velocity u (lab), m/s.
    pub interface_velocity: f64,
    /// Longitudinal stress at the interface, Pa.
    pub sigma_xx: f64,
    /// Target state at particle velocity u.
    pub target: TwoWaveState,
    /// Flyer state at particle-velocity jump v - u.
    pub flyer: TwoWaveState,
}

/// Impedance match in uniaxial strain: the interface velocity u where
/// `sigma_x,target(u) = sigma_x,flyer(v - u)`, each on its own uniaxial-strain Hugoniot
/// ([`ElasticPlastic::two_wave_state`]: elastic branch up to the HEL, then the two-wave
/// plastic branch). 200-step bisection on u in [0, v]; symmetric impact gives u = v/2.
pub fn impedance_match_elastic_plastic(
    flyer: &ElasticPlastic,
    target: &ElasticPlastic,
    v: f64,
) -> ElasticPlasticMatch {
    let (mut lo, mut hi) = (0.0, v);
    for _ in 0..200 {
        let u = 0.5 * (lo + hi);
        if target.stress(u) > flyer.stress(v - u) {
            hi = u;
        } else {
            lo = u;
        }
    }
    let u = 0.5 * (lo + hi);
    let t = target.two_wave_state(u);
    ElasticPlasticMatch {
        impact_velocity: v,
        interface_velocity: u,
        sigma_xx: t.sigma_xx,
        target: t,
        flyer: flyer.two_wave_state(v - u),
    }
}

/// A text report (with units) of a two-wave state, for the CLI.
pub fn format_elastic_plastic_report(name: &str, m: &ElasticPlastic, st: &TwoWaveState) -> String {
    let gpa = |x: f64| format!("{:.4}", x / 1e9);
    let rows: Vec<(&str, String, &str)> = vec![
        ("bulk modulus K", gpa(m.bulk_modulus()), "GPa"),
        ("shear modulus G", gpa(m.shear_modulus), "GPa"),
        ("yield stress Y", gpa(m.yield_stress), "GPa"),
        (
            "longitudinal speed C_L",
            format!("{:.2}", st.longitudinal_speed),
            "m/s",
        ),
        ("HEL sigma_HEL", gpa(st.sigma_hel), "GPa"),
        ("u_HEL", format!("{:.4}", st.u_hel), "m/s"),
        (
            "free-surface HEL step 2 u_HEL",
            format!("{:.4}", st.v_fs_hel),
            "m/s",
        ),
        (
            "particle velocity up",
            format!("{:.4}", st.particle_velocity),
            "m/s",
        ),
        (
            if st.elastic_only {
                "elastic wave speed"
            } else {
                "plastic shock speed U (lab)"
            },
            format!("{:.2}", st.plastic_shock_speed),
            "m/s",
        ),
        ("sigma_xx", format!("{:.6}", st.sigma_xx / 1e9), "GPa"),
        (
            "pressure (mean stress)",
            format!("{:.6}", st.pressure / 1e9),
            "GPa",
        ),
        ("density", format!("{:.3}", st.density), "kg/m^3"),
        (
            "specific internal energy",
            format!("{:.2}", st.energy),
            "J/kg",
        ),
        (
            "free-surface velocity after release",
            format!(
                "{:.4}",
                m.free_surface_velocity_after_release(st.particle_velocity)
            ),
            "m/s",
        ),
    ];
    let mut out = format!(
        "Elastic-plastic uniaxial-strain state of {name} ({}{})\n\n",
        if st.elastic_only {
            "single elastic wave"
        } else {
            "elastic precursor + plastic shock"
        },
        if st.overdriven {
            "; OVERDRIVEN: U >= C_L, two-wave solution invalid"
        } else {
            ""
        }
    );
    let lw = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let vw = rows.iter().map(|r| r.1.len()).max().unwrap_or(0);
    for (label, value, unit) in rows {
        let _ = writeln!(out, "  {label:<lw$}  {value:>vw$} {unit}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::library::lookup;

    fn al2024() -> ElasticPlastic {
        ElasticPlastic {
            rho0: 2785.0,
            c0: 5328.0,
            s: 1.338,
            gamma0: 2.0,
            shear_modulus: 27.6e9,
            yield_stress: 0.3e9,
        }
    }
    fn wsa() -> ElasticPlastic {
        ElasticPlastic {
            rho0: 17600.0,
            c0: 4030.0,
            s: 1.24,
            gamma0: 1.54,
            shear_modulus: 140e9,
            yield_stress: 1.8e9,
        }
    }
    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    #[test]
    fn v2_al2024_two_wave() {
        let st = al2024().two_wave_state(500.0);
        assert!(!st.elastic_only && !st.overdriven);
        assert!((st.sigma_xx / 1e9 - 8.4526).abs() < 5e-5);
        assert!((st.pressure / 1e9 - 8.2526).abs() < 5e-5);
        assert!((st.sigma_hel / 1e9 - 0.6297).abs() < 5e-5);
        assert!((st.longitudinal_speed - 6450.0).abs() < 0.5);
        assert!(rel(st.sigma_xx - st.pressure, 0.2e9) < 1e-9);
    }

    /// reference.py numbers, from (in shared/tools)
    /// `python3 -c "import reference as r; print(r.epp_two_wave(2785,5328,1.338,2,27.6e9,0.3e9,500))"`:
    /// C_L 6449.901435234261, sigma_HEL 629670768.6956521, u_HEL 35.05381214801229,
    /// U_plastic 6043.701669629552, sigma_xx 8452635576.39572, pressure 8252635576.39573,
    /// density 3035.0708550528043; the same with up = 1500: U 7371.220463284191,
    /// sigma_xx 30723870092.54884, density 3498.909687575324; and for WSA
    /// `r.epp_two_wave(17600,4030,1.24,1.54,140e9,1.8e9,195.2)`: C_L 5181.405273288377,
    /// sigma_HEL 3037541828.5714283, u_HEL 33.309033899711, U 4318.766687180967,
    /// sigma_xx 15327018690.61868, pressure 14127018690.618622, density 18409.320513452916.
    /// (`python3 reference.py epp --material 2785,5328,1.338,2,27.6e9,0.3e9 --up 500` prints
    /// C_L = 6449.9, sigma_HEL = 6.29671e+08, u_HEL = 35.0538, v_fs_HEL = 70.1076,
    /// U_plastic = 6043.7, sigma_xx = 8.45264e+09, pressure = 8.25264e+09, density = 3035.07.)
    #[test]
    fn matches_reference_py() {
        let cases = [
            (
                al2024(),
                500.0,
                6043.701669629552,
                8452635576.39572,
                3035.0708550528043,
            ),
            (
                al2024(),
                1500.0,
                7371.220463284191,
                30723870092.54884,
                3498.909687575324,
            ),
            (
                wsa(),
                195.2,
                4318.766687180967,
                15327018690.61868,
                18409.320513452916,
            ),
        ];
        for (m, up, u_ref, sig_ref, rho_ref) in cases {
            let st = m.two_wave_state(up);
            assert!(rel(st.plastic_shock_speed, u_ref) < 1e-9, "{up}");
            assert!(rel(st.sigma_xx, sig_ref) < 1e-9, "{up}");
            assert!(rel(st.density, rho_ref) < 1e-9, "{up}");
        }
        let a = al2024().two_wave_state(500.0);
        assert!(rel(a.longitudinal_speed, 6449.901435234261) < 1e-14);
        assert!(rel(a.sigma_hel, 629670768.6956521) < 1e-14);
        assert!(rel(a.u_hel, 35.05381214801229) < 1e-13);
        assert!(rel(a.v_fs_hel, 70.10762429602458) < 1e-13);
        assert!(rel(a.pressure, 8252635576.39573) < 1e-9);
        let w = wsa().two_wave_state(195.2);
        assert!(rel(w.sigma_hel, 3037541828.5714283) < 1e-14);
        assert!(rel(w.pressure, 14127018690.618622) < 1e-9);
    }

    #[test]
    fn wsa_hel() {
        let w = wsa();
        // Y (K + 4G/3)/(2G) = 1.8e9 (17600 * 4030^2 + 4/3 * 140e9)/(280e9) = 3.0375 GPa.
        assert!((w.hel() / 1e9 - 3.0375).abs() < 5e-5);
        assert!((w.hel() / 1e9 - 3.04).abs() < 0.01);
    }

    #[test]
    fn elastic_branch_below_hel() {
        let m = al2024();
        let st = m.two_wave_state(20.0);
        assert!(st.elastic_only);
        assert!(rel(st.sigma_xx, m.rho0 * m.longitudinal_speed() * 20.0) < 1e-14);
        assert_eq!(m.free_surface_velocity_after_release(20.0), 40.0);
    }

    #[test]
    fn symmetric_al2024_impact() {
        let m = impedance_match_elastic_plastic(&al2024(), &al2024(), 1000.0);
        assert!((m.interface_velocity - 500.0).abs() < 1e-9);
        assert!((m.sigma_xx / 1e9 - 8.4526).abs() < 5e-5);
        assert!(rel(m.sigma_xx, m.flyer.sigma_xx) < 1e-9);
    }

    #[test]
    fn from_material_library() {
        let w = ElasticPlastic::from_material(&lookup("wsa").unwrap()).unwrap();
        assert_eq!(w, wsa());
        let s = ElasticPlastic::from_material(&lookup("steel_v4").unwrap()).unwrap();
        assert!(s.yield_stress.is_infinite());
        assert!(s.hel().is_infinite());
    }

    #[test]
    fn nonlinear_elastic_small_strain_limit() {
        // Infinite Y, small up: sigma_xx -> rho0 C_L up.
        let s = ElasticPlastic::from_material(&lookup("steel_v4").unwrap()).unwrap();
        let st = s.two_wave_state(0.1);
        assert!(st.elastic_only);
        assert!(rel(st.sigma_xx, s.rho0 * s.longitudinal_speed() * 0.1) < 1e-4);
        assert!(rel(st.plastic_shock_speed, s.longitudinal_speed()) < 1e-4);
        // Jump conditions.
        let st = s.two_wave_state(370.0);
        let eta = 1.0 - s.rho0 / st.density;
        assert!(rel(st.sigma_xx, s.rho0 * st.plastic_shock_speed * 370.0) < 1e-9);
        assert!(rel(370.0, st.plastic_shock_speed * eta) < 1e-9);
    }

    /// V4: elastic steel_v4 flyer (Y = infinity, nonlinear elastic Hugoniot) on WSA at 565 m/s.
    #[test]
    fn v4_steel_on_wsa() {
        let steel = ElasticPlastic::from_material(&lookup("steel_v4").unwrap()).unwrap();
        let m = impedance_match_elastic_plastic(&steel, &wsa(), 565.0);
        let u = m.interface_velocity;
        eprintln!(
            "V4 EPP: u = {u:.4} m/s, sigma_xx = {:.4} GPa, p_target = {:.4} GPa, U = {:.2}, \
             flyer U = {:.2}, v_fs = {:.4} (2u = {:.4}, {:.3}% below)",
            m.sigma_xx / 1e9,
            m.target.pressure / 1e9,
            m.target.plastic_shock_speed,
            m.flyer.plastic_shock_speed,
            wsa().free_surface_velocity_after_release(u),
            2.0 * u,
            100.0 * (1.0 - wsa().free_surface_velocity_after_release(u) / (2.0 * u))
        );
        assert!(rel(m.sigma_xx, m.flyer.sigma_xx) < 1e-9);
        assert!(!m.target.elastic_only && !m.target.overdriven);
        // The elastic flyer (no yield at 17 GPa) is much stiffer than its hydrodynamic
        // Hugoniot, so u rises from the hydrodynamic 195.2 m/s to 217.36 m/s and sigma_xx from
        // 14.68 GPa to 17.096 GPa.
        assert!((u - 217.3627).abs() < 5e-4, "{u}");
        assert!((m.sigma_xx / 1e9 - 17.0957).abs() < 5e-5);
        // A hydrodynamic flyer (Y -> 0) on the elastic-plastic WSA: strength of the target
        // alone lowers u below 195.2 m/s.
        let mut soft = steel;
        soft.yield_stress = 1e-6;
        let h = impedance_match_elastic_plastic(&soft, &wsa(), 565.0);
        eprintln!(
            "V4 hydro flyer on EPP WSA: u = {:.4} m/s, sigma_xx = {:.4} GPa",
            h.interface_velocity,
            h.sigma_xx / 1e9
        );
        // (seed 001 reports u1 = 190.32 m/s.)
        assert!((h.interface_velocity - 189.9305).abs() < 5e-4);
        assert!((h.sigma_xx / 1e9 - 14.9096).abs() < 5e-5);
        let vfs = wsa().free_surface_velocity_after_release(u);
        assert!(vfs < 2.0 * u && vfs > 0.9 * 2.0 * u);
    }

    #[test]
    fn release_without_strength_doubles() {
        let mut m = wsa();
        m.yield_stress = 1e-3;
        let up = 195.0;
        assert!(rel(m.free_surface_velocity_after_release(up), 2.0 * up) < 1e-6);
    }

    #[test]
    fn report_has_units() {
        let st = al2024().two_wave_state(500.0);
        let r = format_elastic_plastic_report("al2024", &al2024(), &st);
        assert!(r.contains("8.452636 GPa"), "{r}");
        assert!(r.contains("m/s") && r.contains("kg/m^3"));
    }
}
