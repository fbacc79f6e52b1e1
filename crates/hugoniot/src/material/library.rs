//! The built-in material library, each entry with its source.
//!
//! Choice about strength: every entry carries its *real* strength and failure model (the
//! one its source gives), so a scenario naming `al2024` gets Al 2024 with its
//! elastic-perfectly-plastic strength. The core solver is hydrodynamic until the strength
//! issue lands and the scenario layer refuses strength models it cannot run; a
//! hydrodynamic copy is one call away with [`hydrodynamic`] (or, in a scenario, by
//! overriding `strength = { model = "none" }`). We do not ship `*_hydro` duplicates.
//!
//! All constants SI: density kg/m^3, speeds m/s, moduli and stresses Pa, specific heat
//! J/(kg K) (at constant volume; for the liquids cp ~ cv), viscosity Pa s, temperatures K.
//!
//! Sources:
//! - Seed 000 (Al 2024 shock parameters, Table 1), seed 001 / docs/validation.md V4 (steel, WSA),
//!   seed 002 (ABS, water), seed 003 (gelatine: Allaeys et al., citing their ref. 31).
//! - D. J. Steinberg, "Equation of state and strength properties of selected materials",
//!   LLNL report UCRL-MA-106439 (1991, rev. 1996): c0, s, gamma0, G0 of the metals, and the
//!   whole Mie-Gruneisen and Steinberg-Guinan sets of the `*_sg` entries.
//! - J. H. Tillotson, "Metallic equations of state for hypervelocity impact", General
//!   Atomic GA-3216 (1962), as tabulated by H. J. Melosh, "Impact Cratering" (1989), Table
//!   AII.3: the Tillotson constants of aluminium and granite.
//! - G. R. Johnson and W. H. Cook, 7th Int. Symp. Ballistics (1983) 541-547, and
//!   Eng. Fract. Mech. 21 (1985) 31-48: Johnson-Cook constants of OFHC copper and 4340 steel;
//!   6061-T6 from G. R. Johnson and T. J. Holmquist, LA-11463-MS (1989).

use super::{Failure, Material, Strength};
use crate::eos::{Eos, IdealGas, LinearPolynomial, MieGruneisen, Tait, Tillotson};
use crate::failure::{MaxPrincipalStress, PressureCutoff};
use crate::strength::{Elastic, ElasticPerfectlyPlastic, JohnsonCook, SteinbergGuinan};

fn mie_gruneisen(c0: f64, s: f64, gamma0: f64) -> Eos {
    Eos::MieGruneisen(MieGruneisen {
        c0,
        s,
        gamma0,
        a: 0.0,
    })
}

fn johnson_cook(shear_modulus: f64, a: f64, b: f64, n: f64, c: f64, m: f64, melt: f64) -> Strength {
    Strength::JohnsonCook(JohnsonCook {
        shear_modulus,
        a,
        b,
        n,
        c,
        m,
        reference_strain_rate: 1.0,
        room_temperature: 293.0,
        melt_temperature: melt,
    })
}

/// A Steinberg-Guinan model from the constants as Steinberg (1996) tabulates them: G0, Y0
/// and Y_max in Pa, beta, n, G'_p/G0 in 1/Mbar, G'_T/G0 in 1/K (its magnitude), T_m0 in K,
/// gamma0 and a. The scenario keys take G'_p = dG/dp (dimensionless) and G'_T = dG/dT
/// (Pa/K): G'_p = (G'_p/G0) G0 / (1e11 Pa/Mbar), G'_T = -(G'_T/G0) G0.
#[allow(clippy::too_many_arguments)]
fn steinberg_guinan(
    g0: f64,
    y0: f64,
    y_max: f64,
    beta: f64,
    n: f64,
    gp_over_g0_per_mbar: f64,
    gt_over_g0: f64,
    t_m0: f64,
    gamma0: f64,
    a: f64,
) -> Strength {
    Strength::SteinbergGuinan(SteinbergGuinan {
        g0,
        y0,
        y_max,
        beta,
        n,
        eps_i: 0.0,
        dg_dp: gp_over_g0_per_mbar * g0 / 1e11,
        dg_dt: -gt_over_g0 * g0,
        t_m0,
        a,
        gamma0,
    })
}

#[allow(clippy::too_many_arguments)]
fn material(
    name: &str,
    density: f64,
    specific_heat: Option<f64>,
    eos: Eos,
    strength: Strength,
    failure: Failure,
    viscosity: f64,
    source: &str,
) -> Material {
    Material {
        name: name.to_string(),
        density,
        specific_heat,
        eos,
        strength,
        failure,
        viscosity,
        source: source.to_string(),
    }
}

/// ABS bulk modulus from seed 002 Table 1 (E = 3.5 GPa, G = 1.287 GPa):
/// nu = E/(2G) - 1 = 0.3597, K = E/(3 (1 - 2 nu)) = E G/(3 (3G - E)) = 4.159 GPa.
const ABS_YOUNG: f64 = 3.5e9;
const ABS_SHEAR: f64 = 1.287e9;
const ABS_BULK: f64 = ABS_YOUNG * ABS_SHEAR / (3.0 * (3.0 * ABS_SHEAR - ABS_YOUNG));

/// Every library material, in the order `hugoniot materials` lists them.
pub fn all() -> Vec<Material> {
    vec![
        material(
            "al2024",
            2785.0,
            Some(875.0),
            mie_gruneisen(5328.0, 1.338, 2.0),
            Strength::ElasticPerfectlyPlastic(ElasticPerfectlyPlastic {
                shear_modulus: 27.6e9,
                yield_stress: 0.3e9,
            }),
            Failure::None,
            0.0,
            "EOS: seed 000 Table 1 (Al 2024 shock parameters); G = 27.6 GPa, Y = 0.3 GPa as \
             fixed in docs/validation.md V2 (the seed gives none); cv: Johnson & Cook (1983) 2024-T351",
        ),
        material(
            "al6061_t6",
            2703.0,
            Some(885.0),
            mie_gruneisen(5240.0, 1.40, 1.97),
            johnson_cook(27.6e9, 324e6, 114e6, 0.42, 0.002, 1.34, 925.0),
            Failure::None,
            0.0,
            "EOS and G0: Steinberg (1996) LLNL UCRL-MA-106439; Johnson-Cook: Johnson & \
             Holmquist (1989) LA-11463-MS",
        ),
        material(
            "copper_ofhc",
            8930.0,
            Some(383.0),
            mie_gruneisen(3940.0, 1.489, 2.02),
            johnson_cook(47.7e9, 90e6, 292e6, 0.31, 0.025, 1.09, 1356.0),
            Failure::None,
            0.0,
            "EOS and G0: Steinberg (1996) LLNL UCRL-MA-106439; Johnson-Cook and cv: Johnson & \
             Cook (1983, 1985)",
        ),
        material(
            "steel_4340",
            7830.0,
            Some(477.0),
            mie_gruneisen(4578.0, 1.33, 1.67),
            johnson_cook(81.8e9, 792e6, 510e6, 0.26, 0.014, 1.03, 1793.0),
            Failure::None,
            0.0,
            "EOS and G0: Steinberg (1996) LLNL UCRL-MA-106439; density, Johnson-Cook and cv: \
             Johnson & Cook (1983, 1985)",
        ),
        material(
            "steel_v4",
            7830.0,
            Some(477.0),
            mie_gruneisen(4578.0, 1.33, 1.67),
            Strength::Elastic(Elastic {
                shear_modulus: 81.8e9,
            }),
            Failure::None,
            0.0,
            "docs/validation.md V4 flyer steel (seed 001; constants as Steinberg 4340), elastic",
        ),
        material(
            "wsa",
            17600.0,
            Some(134.0),
            mie_gruneisen(4030.0, 1.24, 1.54),
            Strength::ElasticPerfectlyPlastic(ElasticPerfectlyPlastic {
                shear_modulus: 140e9,
                yield_stress: 1.8e9,
            }),
            Failure::None,
            0.0,
            "docs/validation.md V4 tungsten sintered alloy target (seed 001), elastic-perfectly-\
             plastic; cv: Johnson & Cook (1983) tungsten alloy",
        ),
        material(
            "gelatine",
            1040.0,
            None,
            mie_gruneisen(1570.0, 1.77, 0.0),
            Strength::None,
            Failure::None,
            0.0,
            "Seed 003 (Allaeys et al., bird strike; porcine gelatine from their ref. [31]); \
             the seed's optional 1 MPa tensile failure is left to the scenario",
        ),
        material(
            "water",
            1000.0,
            Some(4182.0),
            Eos::Tait(Tait {
                c0: 1500.0,
                gamma: 7.15,
                p0: 0.0,
            }),
            Strength::None,
            Failure::PressureCutoff(PressureCutoff {
                min_pressure: -100.0,
            }),
            1.0e-3,
            "Seed 002 (rho 1000, c 1500 m/s, viscosity 1e-3 Pa s, cavitation -100 Pa); Tait \
             exponent 7.15: Cole (1948) Underwater Explosions",
        ),
        material(
            "air",
            1.225,
            Some(717.6),
            Eos::IdealGas(IdealGas { gamma: 1.4 }),
            Strength::None,
            Failure::None,
            1.81e-5,
            "ISA sea level (ISO 2533:1975): rho 1.225, gamma 1.4, cv = R/(gamma - 1) with \
             R = 287.05 J/(kg K); set internal_energy = 206786 J/kg for 101325 Pa",
        ),
        material(
            "abs",
            1240.0,
            None,
            Eos::LinearPolynomial(LinearPolynomial {
                c: [0.0, ABS_BULK, 0.0, 0.0, 0.0, 0.0, 0.0],
            }),
            Strength::ElasticPerfectlyPlastic(ElasticPerfectlyPlastic {
                shear_modulus: ABS_SHEAR,
                yield_stress: 50e6,
            }),
            Failure::MaxPrincipalStress(MaxPrincipalStress {
                tensile_strength: 50e6,
            }),
            0.0,
            "Seed 002 Table 1 (rho 1240, E 3.5 GPa, G 1.287 GPa, tensile strength 50 MPa); \
             linear EOS p = K mu with K = E G/(3 (3G - E)) = 4.16 GPa; yield taken equal to \
             the tensile strength",
        ),
        material(
            "aluminium_tillotson",
            2700.0,
            None,
            Eos::Tillotson(Tillotson {
                a: 0.5,
                b: 1.63,
                big_a: 75.2e9,
                big_b: 65.0e9,
                alpha: 5.0,
                beta: 5.0,
                e0: 5.0e6,
                e_iv: 3.0e6,
                e_cv: 13.9e6,
            }),
            Strength::None,
            Failure::None,
            0.0,
            "Tillotson EOS: Tillotson (1962) GA-3216, as tabulated by Melosh (1989) Impact \
             Cratering, Table AII.3 (aluminium); hydrodynamic (the source gives no strength)",
        ),
        material(
            "granite_tillotson",
            2680.0,
            None,
            Eos::Tillotson(Tillotson {
                a: 0.5,
                b: 1.3,
                big_a: 18.0e9,
                big_b: 18.0e9,
                alpha: 5.0,
                beta: 5.0,
                e0: 16.0e6,
                e_iv: 3.5e6,
                e_cv: 18.0e6,
            }),
            Strength::None,
            Failure::None,
            0.0,
            "Tillotson EOS: Melosh (1989) Impact Cratering, Table AII.3 (granite, after \
             Tillotson 1962); hydrodynamic (the source gives no strength)",
        ),
        material(
            "copper_ofhc_sg",
            8930.0,
            Some(383.0),
            Eos::MieGruneisen(MieGruneisen {
                c0: 3940.0,
                s: 1.489,
                gamma0: 2.02,
                a: 0.47,
            }),
            steinberg_guinan(
                47.7e9, 0.12e9, 0.64e9, 36.0, 0.45, 2.83, 3.77e-4, 1790.0, 2.02, 1.5,
            ),
            Failure::None,
            0.0,
            "Steinberg (1996) LLNL UCRL-MA-106439 change 1, OFHC copper (1/2 hard): \
             Mie-Gruneisen EOS (b as the volume correction a) and Steinberg-Guinan strength; \
             cv: Steinberg (1996)",
        ),
        material(
            "al2024_t4_sg",
            2785.0,
            Some(863.0),
            Eos::MieGruneisen(MieGruneisen {
                c0: 5328.0,
                s: 1.338,
                gamma0: 2.0,
                a: 0.48,
            }),
            steinberg_guinan(
                28.6e9, 0.26e9, 0.76e9, 310.0, 0.185, 6.52, 6.16e-4, 1220.0, 2.0, 1.5,
            ),
            Failure::None,
            0.0,
            "Steinberg (1996) LLNL UCRL-MA-106439 change 1, Al 2024-T4: Mie-Gruneisen EOS \
             (b as the volume correction a) and Steinberg-Guinan strength; cv: Steinberg (1996)",
        ),
        material(
            "tantalum_sg",
            16690.0,
            Some(135.0),
            Eos::MieGruneisen(MieGruneisen {
                c0: 3410.0,
                s: 1.2,
                gamma0: 1.67,
                a: 0.42,
            }),
            steinberg_guinan(
                69.0e9, 0.77e9, 1.1e9, 22.0, 0.283, 1.45, 1.3e-4, 4340.0, 1.67, 1.3,
            ),
            Failure::None,
            0.0,
            "Steinberg (1996) LLNL UCRL-MA-106439 change 1, tantalum: Mie-Gruneisen EOS (b as \
             the volume correction a) and Steinberg-Guinan strength; cv: Steinberg (1996)",
        ),
    ]
}

/// A library material by name (case-sensitive, as listed).
pub fn lookup(name: &str) -> Option<Material> {
    all().into_iter().find(|m| m.name == name)
}

/// A hydrodynamic copy of `m`: same name, EOS, failure and source, with
/// `strength = Strength::None` (no deviatoric stress).
pub fn hydrodynamic(m: &Material) -> Material {
    Material {
        strength: Strength::None,
        ..m.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn entries_are_sane_and_unique() {
        let all = all();
        assert_eq!(all.len(), 15);
        let names: HashSet<_> = all.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names.len(), all.len());
        for m in &all {
            assert!(m.density > 0.0, "{}", m.name);
            let c = m.eos.reference_sound_speed(m.density);
            assert!(c.is_finite() && c >= 0.0, "{}", m.name);
            assert!(!m.source.is_empty(), "{}", m.name);
            assert!(m
                .name
                .chars()
                .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_'));
            let st = m.eos.evaluate(m.density, m.density, 0.0);
            assert!(
                st.pressure.is_finite() && st.sound_speed_sq > 0.0,
                "{}",
                m.name
            );
            assert_eq!(lookup(&m.name).as_ref(), Some(m));
        }
        // Only the ideal gas has c_ref = 0 (needs its internal energy set).
        assert_eq!(lookup("air").unwrap().eos.reference_sound_speed(1.225), 0.0);
        assert_eq!(lookup("nope"), None);
    }

    #[test]
    fn seed_values() {
        let al = lookup("al2024").unwrap();
        assert_eq!(
            al.eos,
            Eos::MieGruneisen(MieGruneisen {
                c0: 5328.0,
                s: 1.338,
                gamma0: 2.0,
                a: 0.0
            })
        );
        assert_eq!(al.density, 2785.0);
        let abs = lookup("abs").unwrap();
        let c = abs.eos.reference_sound_speed(abs.density);
        // K = 4.159 GPa, c = sqrt(K/rho) = 1831.5 m/s.
        assert!((ABS_BULK / 1e9 - 4.159).abs() < 1e-3);
        assert!((c - 1831.5).abs() < 0.5, "{c}");
        // E = 2 G (1 + nu) = 9 K G/(3K + G) recovered.
        assert!(
            (9.0 * ABS_BULK * ABS_SHEAR / (3.0 * ABS_BULK + ABS_SHEAR) / ABS_YOUNG - 1.0).abs()
                < 1e-12
        );
        let water = lookup("water").unwrap();
        assert_eq!(water.eos.reference_sound_speed(1000.0), 1500.0);
        let h = hydrodynamic(&lookup("wsa").unwrap());
        assert_eq!(h.strength, Strength::None);
        assert_eq!(h.name, "wsa");
    }
}
