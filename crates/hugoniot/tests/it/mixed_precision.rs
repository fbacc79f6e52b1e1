//! `[sph] precision = "mixed"` (`physics::mixed`): the pair passes in single precision.
//! V1 against the Rankine-Hugoniot state with the double-precision test's tolerances; the
//! rates against the f64 passes' from the same state; the bits across thread counts and
//! instruction sets; momentum; and the options it refuses, by key.

use crate::common::*;
use hugoniot::analytic::hugoniot::LinearHugoniot;
use hugoniot::analytic::impedance::impedance_match;
use hugoniot::simulation::Simulation;

fn mixed(text: &str) -> String {
    let out = text.replacen("[sph]\n", "[sph]\nprecision = \"mixed\"\n", 1);
    assert_ne!(out, text, "no [sph] table to set the precision in");
    out
}

/// Two bars with strength and the gradient correction, one into the other (2D; the
/// repulsive-wall Taylor bar of `sph_options` without its XSPH, which the single-precision
/// passes do not have).
fn bars() -> String {
    let t = crate::resume::skin_bars().replace("xsph = 0.5\n", "");
    assert!(!t.contains("xsph"), "the bars still set xsph");
    t.replace("[sph]\n", "[sph]\ngradient_correction = true\n")
}

fn flat<const N: usize>(v: &[[f64; N]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

/// The largest difference of x and y over the largest |x|.
fn worst(x: &[f64], y: &[f64]) -> f64 {
    assert_eq!(x.len(), y.len());
    let s = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(s > 0.0, "all zero");
    x.iter()
        .zip(y)
        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()))
        / s
}

/// V1 at the coarse resolution of `plate_impact_1d`: the plateau pressure and particle
/// velocity within 0.1% of the impedance match, as the f64 passes are held to.
#[test]
fn v1_in_mixed_precision_keeps_the_rankine_hugoniot_state() {
    let dx = 5e-5;
    let h = 1.2 * dx;
    let loaded = load(&mixed(&v1_text(dx, 8e-6)));
    let al = LinearHugoniot {
        rho0: 2785.0,
        c0: 5328.0,
        s: 1.338,
    };
    let m = impedance_match(&al, &al, 1000.0);
    let mut sim = Simulation::<1>::new(&loaded).unwrap();
    let p0 = hugoniot::diagnostics::momentum(&sim.sph.particles)[0];
    for t in [1e-6, 5e-6, 8e-6] {
        advance_to(&mut sim, t);
        let s = shock_in_body(&sim, 1, f64::INFINITY, 10.0 * h, 1e-3);
        let ep = s.pressure / m.pressure - 1.0;
        let eu = s.velocity / m.interface_velocity - 1.0;
        println!(
            "mixed, t = {:.0} us: plateau {:.5} GPa ({:+.4}%), u {:.3} m/s ({:+.4}%)",
            t * 1e6,
            s.pressure / 1e9,
            ep * 100.0,
            s.velocity,
            eu * 100.0
        );
        assert!(ep.abs() < 1e-3, "plateau off by {:.4}% at {t}", ep * 100.0);
        assert!(eu.abs() < 1e-3, "velocity off by {:.4}% at {t}", eu * 100.0);
    }
    // Momentum to the round-off of the f32 pair sums (the f64 passes: 1e-12).
    let p1 = hugoniot::diagnostics::momentum(&sim.sph.particles)[0];
    let dp = (p1 - p0).abs() / p0.abs();
    println!("mixed: momentum drift {dp:.2e}");
    assert!(dp < 1e-6, "momentum drift {dp:e}");
}

/// The Taylor bar of `sph_options` on a mirror wall (its ghosts in the lists, the wall's
/// contact force from pass 2), without its XSPH.
fn bar_on_mirror() -> String {
    let t = crate::sph_options::taylor_bar(0.0, "mirror").replace("xsph = 0.5\n", "");
    assert!(!t.contains("xsph"), "the bar still sets xsph");
    t.replace("[sph]\n", "[sph]\ngradient_correction = true\n")
}

/// From one state mid-impact, the rates of the single-precision passes against the f64
/// passes': single-precision round-off, not another computation. Two bars, and a bar on a
/// mirror wall (the wall's share of the acceleration too).
#[test]
fn mixed_rates_are_the_double_ones_to_single_precision_round_off() {
    rates_against_double(&bars(), false);
    rates_against_double(&bar_on_mirror(), true);
}

fn rates_against_double(text: &str, mirror: bool) {
    let text = text.to_string();
    // Two runs of the f64 passes to the same state (the same bits), the second then
    // evaluated by the single-precision passes.
    let make = || {
        let mut s = Simulation::<2>::new(&load(&text)).unwrap();
        advance_to(&mut s, 1.5e-7);
        s
    };
    let (mut double, mut single) = (make(), make());
    assert_eq!(double.sph.particles.x, single.sph.particles.x);
    single.sph.params.mixed = true;
    double.evaluate();
    single.evaluate();
    let (a, b) = (&double.sph.rates, &single.sph.rates);
    let cases = [
        ("acc", worst(&flat(&a.acc), &flat(&b.acc))),
        ("de", worst(&a.de, &b.de)),
        ("drho", worst(&a.drho, &b.drho)),
        (
            "grad v",
            worst(
                &a.grad_v
                    .iter()
                    .flatten()
                    .flatten()
                    .copied()
                    .collect::<Vec<_>>(),
                &b.grad_v
                    .iter()
                    .flatten()
                    .flatten()
                    .copied()
                    .collect::<Vec<_>>(),
            ),
        ),
        (
            "correction",
            worst(&flat(&a.half_correction), &flat(&b.half_correction)),
        ),
        ("max mu", worst(&a.max_mu, &b.max_mu)),
    ];
    let mut cases = cases.to_vec();
    if mirror {
        cases.push(("wall acc", worst(&flat(&a.acc_wall), &flat(&b.acc_wall))));
        cases.push((
            "wall acc (viscous)",
            worst(&flat(&a.acc_wall_av), &flat(&b.acc_wall_av)),
        ));
    }
    for (what, w) in cases {
        println!("mixed against double, {what}: {w:.2e} of its largest value");
        assert!(w > 0.0, "{what}: the same bits, not single precision");
        assert!(w < 1e-4, "{what}: differs by {w:.2e} of its largest value");
    }
}

/// The bench's 3D impact (a sphere into a plate, strength and the correction) at 1 mm
/// spacing (5 000 particles), mid-impact: the 3D paths (the AVX2 differences of 3-vectors,
/// the 3D kernel factor) against the f64 passes from one state.
#[test]
fn mixed_rates_in_3d_are_the_double_ones_to_single_precision_round_off() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/bench_impact_3d.toml"
    ))
    .unwrap();
    let coarse = text.replace("spacing = 2.5e-4", "spacing = 1.0e-3");
    assert_eq!(
        coarse.matches("spacing = 1.0e-3").count(),
        2,
        "both bodies coarser"
    );
    let make = || {
        let mut s = Simulation::<3>::new(&load(&coarse)).unwrap();
        advance_to(&mut s, 1.0e-6);
        s
    };
    let (mut double, mut single) = (make(), make());
    single.sph.params.mixed = true;
    double.evaluate();
    single.evaluate();
    let (a, b) = (&double.sph.rates, &single.sph.rates);
    for (what, w) in [
        ("acc", worst(&flat(&a.acc), &flat(&b.acc))),
        ("de", worst(&a.de, &b.de)),
        ("drho", worst(&a.drho, &b.drho)),
        (
            "correction",
            worst(&flat(&a.half_correction), &flat(&b.half_correction)),
        ),
    ] {
        println!("3D, mixed against double, {what}: {w:.2e} of its largest value");
        assert!(w > 0.0, "{what}: the same bits, not single precision");
        assert!(w < 1e-4, "{what}: differs by {w:.2e} of its largest value");
    }
}

/// A whole impact (300 steps) in mixed precision: the same bits on 1 and 2 threads and on
/// every instruction set, and the state of the f64 run to a small fraction.
#[test]
fn mixed_runs_keep_their_bits_across_threads_and_instruction_sets() {
    use hugoniot::physics::isa::{force_isa, Isa};
    let run = |threads: usize, text: &str| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = Simulation::<2>::new(&load(text)).unwrap();
            advance_to(&mut s, 3.0e-7);
            s
        })
    };
    let text = mixed(&bars());
    let (one, two) = (run(1, &text), run(2, &text));
    force_isa(Some(Isa::Baseline));
    let base = run(2, &text);
    force_isa(None);
    for (what, other) in [("2 threads", &two), ("baseline", &base)] {
        assert_eq!(
            one.sph.particles.x, other.sph.particles.x,
            "{what}: positions"
        );
        assert_eq!(
            one.sph.particles.v, other.sph.particles.v,
            "{what}: velocities"
        );
        assert_eq!(
            one.sph.particles.e, other.sph.particles.e,
            "{what}: energies"
        );
        assert_eq!(
            one.sph.particles.stress_dev, other.sph.particles.stress_dev,
            "{what}: stress"
        );
    }
    let double = run(2, &bars());
    let dv = worst(&flat(&double.sph.particles.v), &flat(&one.sph.particles.v));
    let ds = worst(
        &flat(&double.sph.particles.stress_dev),
        &flat(&one.sph.particles.stress_dev),
    );
    println!(
        "mixed against double after {} steps: v {dv:.1e}, S {ds:.1e}",
        one.steps
    );
    assert!(dv > 0.0, "the same bits: not single precision");
    assert!(dv < 1e-3 && ds < 1e-3, "v {dv:.1e}, S {ds:.1e}");
}

/// What the single-precision passes lack is refused by name, with what to do.
#[test]
fn mixed_precision_refuses_the_options_it_lacks_by_key() {
    let base = mixed(&v1_text(5e-5, 1e-6));
    for (edit, key) in [
        ("kernel = \"cubic_spline\"", "kernel = \"wendland_c2\""),
        ("variable_h = true", "variable_h = true\nxsph = 0.5"),
        (
            "variable_h = true",
            "variable_h = true\ndensity = \"summation\"",
        ),
        (
            "variable_h = true",
            "variable_h = true\nartificial_stress = true",
        ),
    ]
    .map(|(from, to)| (base.replace(from, to), to))
    {
        assert_ne!(edit, base, "{key}: not edited");
        let e = match hugoniot::scenario::parse(&edit, None) {
            Ok(_) => panic!("{key}: accepted with precision = \"mixed\""),
            Err(e) => e.to_string(),
        };
        assert!(e.contains("sph.precision"), "{key}: {e}");
        let option = key.lines().last().unwrap().split(' ').next().unwrap();
        assert!(
            e.contains(&format!("`{option}`")),
            "{key}: names not the option: {e}"
        );
    }
    // And as set it parses.
    assert!(hugoniot::scenario::parse(&base, None).is_ok());
}
