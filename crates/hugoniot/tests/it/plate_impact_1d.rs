//! V1 (seed 000 section 3.1) at a coarse resolution: the plateau, the particle velocity
//! and the shock front against the Rankine-Hugoniot state; conservation.

use crate::common::*;
use hugoniot::analytic::hugoniot::LinearHugoniot;
use hugoniot::analytic::impedance::impedance_match;
use hugoniot::simulation::Simulation;

const P_REF: f64 = 8.3508e9;

#[test]
fn v1_plateau_velocity_and_front_at_coarse_resolution() {
    // 50 um spacing (4x coarser than the paper): 100 + 1000 particles.
    check_v1(5e-5);
}

/// The paper's resolution (400 + 4000 particles, 12.5 um), about 20 s:
/// `cargo test --release --test plate_impact_1d -- --ignored --nocapture`.
#[test]
#[ignore = "paper resolution, ~20 s: run with --ignored"]
fn v1_at_the_paper_resolution() {
    check_v1(1.25e-5);
}

fn check_v1(dx: f64) {
    let h = 1.2 * dx;
    let loaded = load(&v1_text(dx, 8e-6));
    // The reference comes from the analytic module, not from a constant.
    let al = LinearHugoniot {
        rho0: 2785.0,
        c0: 5328.0,
        s: 1.338,
    };
    let m = impedance_match(&al, &al, 1000.0);
    assert!(
        (m.pressure / P_REF - 1.0).abs() < 1e-4,
        "analytic {}",
        m.pressure
    );
    let mut sim = Simulation::<1>::new(&loaded).unwrap();
    for (t, front_ref) in [(1e-6, 5.997e-3), (5e-6, 29.985e-3), (8e-6, 47.976e-3)] {
        advance_to(&mut sim, t);
        let s = shock_in_body(&sim, 1, f64::INFINITY, 10.0 * h, 1e-3);
        let ep = s.pressure / m.pressure - 1.0;
        let eu = s.velocity / m.interface_velocity - 1.0;
        println!(
            "t = {:.0} us: plateau {:.5} GPa ({:+.4}%), u {:.3} m/s ({:+.4}%), front {:.4} mm (ref {:.4}, {:+.2} h)",
            t * 1e6,
            s.pressure / 1e9,
            ep * 100.0,
            s.velocity,
            eu * 100.0,
            s.front * 1e3,
            front_ref * 1e3,
            (s.front - front_ref) / h
        );
        assert!(ep.abs() < 1e-3, "plateau off by {:.4}% at {t}", ep * 100.0);
        assert!(
            eu.abs() < 1e-3,
            "particle velocity off by {:.4}% at {t}",
            eu * 100.0
        );
        assert!(
            (s.front - front_ref).abs() < 2.0 * h,
            "front at {} vs {front_ref}",
            s.front
        );
    }
}

#[test]
fn v1_conserves_momentum_and_energy() {
    let loaded = load(&v1_text(5e-5, 8e-6));
    let mut sim = Simulation::<1>::new(&loaded).unwrap();
    let p0 = hugoniot::diagnostics::momentum(&sim.sph.particles)[0];
    let e0 = hugoniot::diagnostics::energies(&sim.sph.particles, &sim.sph.materials);
    advance_to(&mut sim, 8e-6);
    let p1 = hugoniot::diagnostics::momentum(&sim.sph.particles)[0];
    let e1 = hugoniot::diagnostics::energies(&sim.sph.particles, &sim.sph.materials);
    let dp = (p1 - p0).abs() / p0.abs();
    let de = (e1.total() - e0.total()) / e0.kinetic;
    println!(
        "momentum drift {dp:.3e} (relative), energy drift {de:.3e} of the initial kinetic energy"
    );
    assert!(dp < 1e-12, "momentum drift {dp:e}");
    assert!(de.abs() < 1e-4, "energy drift {de:e}");
    // Most of the kinetic energy went into internal energy, and it all adds up.
    assert!(e1.internal > 0.2 * e0.kinetic);
}

#[test]
fn plain_kernel_without_correction_shows_the_lattice_bias() {
    // docs/theory.md section 2: without the correction the cubic spline at h = 1.2 dx runs the
    // wave about 2% fast in 1D and puts the plateau high. The test pins that the correction
    // is what removes the wave-speed bias (both runs otherwise identical).
    let dx = 5e-5;
    let text = v1_text(dx, 1e-6);
    let mut front_err = Vec::new();
    let mut plateau_err = Vec::new();
    for corr in [false, true] {
        let t = text.replace(
            "gradient_correction = true",
            &format!("gradient_correction = {corr}"),
        );
        let mut sim = Simulation::<1>::new(&load(&t)).unwrap();
        advance_to(&mut sim, 1e-6);
        let s = shock_in_body(&sim, 1, f64::INFINITY, 12.0 * dx, 1e-3);
        let ef = s.front / 5.997e-3 - 1.0;
        let ep = s.pressure / P_REF - 1.0;
        println!("gradient_correction = {corr}: plateau {:+.4}%, front {:+.1} um ({:+.2}% of the distance run)", ep * 100.0, (s.front - 5.997e-3) * 1e6, ef * 100.0);
        front_err.push(ef);
        plateau_err.push(ep);
    }
    assert!(
        front_err[0] > 0.01,
        "the plain kernel's wave should run fast: {:+e}",
        front_err[0]
    );
    assert!(
        plateau_err[0] > 5e-4,
        "the plain kernel's plateau should be high: {:+e}",
        plateau_err[0]
    );
    assert!(
        front_err[1].abs() < 0.005,
        "with the correction the front should be on time: {:+e}",
        front_err[1]
    );
}
