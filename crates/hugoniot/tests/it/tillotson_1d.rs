//! The Tillotson EOS (Tillotson 1962; Melosh 1989, Appendix II) in a 1D plate impact:
//! the plateau against the Rankine-Hugoniot state of the same EOS, and that Hugoniot
//! against the Mie-Gruneisen (linear Us-up) Hugoniot of aluminium near the reference state.

use crate::common::*;
use hugoniot::analytic::hugoniot::LinearHugoniot;
use hugoniot::eos::Eos;
use hugoniot::material::library::lookup;
use hugoniot::simulation::Simulation;

/// The shocked state of a material at rest (rho0, e = 0, p = 0) driven at particle
/// velocity `up`: (rho, p). From mass and momentum, Us = up rho/(rho - rho0) and
/// p = rho0 Us up; from energy, e - 0 = p/2 (1/rho0 - 1/rho) = up^2/2. The density solves
/// p_EOS(rho, up^2/2) = rho0 up^2 rho/(rho - rho0), by bisection on (rho0, 2 rho0) (the
/// left side rises and the right side falls with rho there).
fn rankine_hugoniot(eos: &Eos, rho0: f64, up: f64) -> (f64, f64) {
    let e = 0.5 * up * up;
    let momentum = |rho: f64| rho0 * up * up * rho / (rho - rho0);
    let f = |rho: f64| eos.pressure(rho0, rho, e) - momentum(rho);
    let (mut lo, mut hi) = (rho0 * (1.0 + 1e-12), 2.0 * rho0);
    assert!(f(lo) < 0.0 && f(hi) > 0.0, "no bracket");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let rho = 0.5 * (lo + hi);
    // Both sides agree at the root.
    let p = momentum(rho);
    assert!((eos.pressure(rho0, rho, e) / p - 1.0).abs() < 1e-9);
    (rho, p)
}

/// The Tillotson aluminium of the library, as a V1-like symmetric impact at `v`.
fn impact(v: f64, dx: f64, end: f64) -> String {
    format!(
        r#"
title = "1D Tillotson aluminium on Tillotson aluminium"
dimension = 1
[time]
end = {end:e}
[sph]
variable_h = true
gradient_correction = true
[[bodies]]
name = "flyer"
material = "aluminium_tillotson"
shape = {{ box = {{ min = [-5.0e-3], max = [0.0] }} }}
spacing = {dx:e}
velocity = [{v:e}]
[[bodies]]
name = "target"
material = "aluminium_tillotson"
shape = {{ box = {{ min = [0.0], max = [20.0e-3] }} }}
spacing = {dx:e}
"#
    )
}

#[test]
fn tillotson_plate_impact_plateau_is_its_rankine_hugoniot_state() {
    let al = lookup("aluminium_tillotson").unwrap();
    assert!(matches!(al.eos, Eos::Tillotson(_)));
    let v = 1000.0;
    let (rho_h, p_h) = rankine_hugoniot(&al.eos, al.density, 0.5 * v);
    let dx = 5e-5;
    let h = 1.2 * dx;
    let mut sim = Simulation::<1>::new(&load(&impact(v, dx, 2e-6))).unwrap();
    for t in [1e-6, 2e-6] {
        advance_to(&mut sim, t);
        let s = shock_in_body(&sim, 1, f64::INFINITY, 10.0 * h, 1e-3);
        let ep = s.pressure / p_h - 1.0;
        let eu = s.velocity / (0.5 * v) - 1.0;
        let us = 0.5 * v * rho_h / (rho_h - al.density);
        println!(
            "Tillotson Al at {v} m/s, t = {:.0} us: plateau {:.5} GPa vs Rankine-Hugoniot {:.5} GPa ({:+.4}%), u {:.3} m/s ({:+.4}%), front {:.4} mm vs Us t = {:.4} mm",
            t * 1e6,
            s.pressure / 1e9,
            p_h / 1e9,
            ep * 100.0,
            s.velocity,
            eu * 100.0,
            s.front * 1e3,
            us * t * 1e3
        );
        assert!(ep.abs() < 5e-3, "plateau off by {:+.4}% at {t}", ep * 100.0);
        assert!(
            eu.abs() < 5e-3,
            "particle velocity off by {:+.4}%",
            eu * 100.0
        );
        assert!((s.front - us * t).abs() < 2.0 * h, "front at {}", s.front);
    }
}

/// Near the reference state the Tillotson aluminium (Tillotson 1962) and the Steinberg
/// (1996) Mie-Gruneisen aluminium 6061-T6 (c0 = 5240 m/s, s = 1.40) are two fits of the
/// same shock data: their Hugoniot pressures at the same particle velocity agree within
/// a few per cent up to 6% compression.
#[test]
fn tillotson_aluminium_hugoniot_matches_mie_gruneisen_near_the_reference_state() {
    let til = lookup("aluminium_tillotson").unwrap();
    let mg = LinearHugoniot::from_material(&lookup("al6061_t6").unwrap()).unwrap();
    for up in [25.0, 50.0, 100.0, 200.0, 300.0] {
        let (rho, p_t) = rankine_hugoniot(&til.eos, til.density, up);
        let p_mg = mg.pressure(up);
        let d = p_t / p_mg - 1.0;
        println!(
            "up = {up} m/s: mu = {:.4}, Tillotson p_H = {:.4} GPa, Mie-Gruneisen {:.4} GPa ({:+.2}%)",
            rho / til.density - 1.0,
            p_t / 1e9,
            p_mg / 1e9,
            d * 100.0
        );
        assert!(d.abs() < 0.02, "up {up}: {:+.2}%", d * 100.0);
    }
}

/// A scenario's Tillotson table: the keys are case-sensitive, a missing constant is an
/// error at its key, a bad one names it, and a misspelt model name gets a suggestion.
#[test]
fn tillotson_scenario_keys_and_errors() {
    let text = |eos: &str| {
        format!(
            "dimension = 1\n[time]\nend = 1e-6\n[materials.rock]\ndensity = 2680\neos = {eos}\n\
             [[bodies]]\nname = \"b\"\nmaterial = \"rock\"\nshape = {{ box = {{ min = [0.0], max = [1e-3] }} }}\n\
             spacing = 1e-4\n"
        )
    };
    let full = "{ model = \"tillotson\", a = 0.5, b = 1.3, A = 18e9, B = 18e9, alpha = 5, \
                beta = 5, e0 = 16e6, e_iv = 3.5e6, e_cv = 18e6 }";
    let l = hugoniot::scenario::parse(&text(full), None).unwrap();
    assert_eq!(
        l.scenario.materials[0].eos,
        lookup("granite_tillotson").unwrap().eos
    );
    // The echo writes every constant under its own key and parses back to the same EOS.
    let echo = hugoniot::scenario::to_toml(&l.scenario);
    assert!(
        echo.contains("a = 0.5, b = 1.3, A = 18000000000.0, B = 18000000000.0"),
        "{echo}"
    );
    let again = hugoniot::scenario::parse(&echo, None).unwrap();
    assert_eq!(again.scenario.materials, l.scenario.materials);
    let err = |eos: &str| hugoniot::scenario::parse(&text(eos), None).unwrap_err();
    let e = err(&full.replace("A = 18e9, ", ""));
    assert_eq!(e.key, "materials.rock.eos.A");
    assert!(e.message.contains("missing"), "{}", e.message);
    let e = err(&full.replace("A = 18e9", "A = -18e9"));
    assert_eq!(e.key, "materials.rock.eos.A");
    let e = err(&full.replace("e_cv = 18e6", "e_cv = 1e6"));
    assert_eq!(e.key, "materials.rock.eos.e_cv");
    let e = err(&full.replace("tillotson", "tilotson"));
    assert_eq!(e.key, "materials.rock.eos.model");
    assert!(
        e.help
            .as_deref()
            .unwrap_or("")
            .contains("did you mean `tillotson`?"),
        "{e:?}"
    );
    // `a` and `A` are different keys: a lower-case `alpha` typo is not taken for `A`.
    let e = err(&full.replace("alpha = 5", "Alpha = 5"));
    assert_eq!(e.key, "materials.rock.eos.Alpha");
}
