//! Every kernel, summation density and XSPH on V1 at a coarse resolution: each reaches the
//! Rankine-Hugoniot plateau and conserves momentum.

mod common;
use common::*;
use hugoniot::simulation::Simulation;

const P_REF: f64 = 8.3508e9;

fn run(edit: impl Fn(String) -> String, tol: f64) -> f64 {
    let dx = 5e-5;
    let text = edit(v1_text(dx, 1e-6));
    let mut sim = Simulation::<1>::new(&load(&text)).unwrap();
    let p0 = hugoniot::diagnostics::momentum(&sim.particles)[0];
    advance_to(&mut sim, 1e-6);
    let p1 = hugoniot::diagnostics::momentum(&sim.particles)[0];
    assert!(
        (p1 - p0).abs() < 1e-12 * p0.abs(),
        "momentum drift {}",
        (p1 - p0) / p0
    );
    let s = shock_in_body(&sim, 1, f64::INFINITY, 12.0 * dx, 1e-3);
    let err = s.pressure / P_REF - 1.0;
    assert!(err.abs() < tol, "plateau off by {:+.3}%", err * 100.0);
    err
}

#[test]
fn every_kernel_reaches_the_plateau() {
    for kernel in ["cubic_spline", "wendland_c2", "wendland_c4"] {
        // Wendland kernels are wider at the same h: h = 1.2 dx is too few neighbours for
        // them, so they run at the h they are usually paired with.
        let hf = if kernel == "cubic_spline" { 1.2 } else { 1.6 };
        let err = run(
            |t| {
                t.replace(
                    "kernel = \"cubic_spline\"",
                    &format!("kernel = \"{kernel}\""),
                )
                .replace("h_factor = 1.2", &format!("h_factor = {hf}"))
            },
            2e-3,
        );
        println!("{kernel} (h = {hf} dx): plateau {:+.4}%", err * 100.0);
    }
}

#[test]
fn summation_density_reaches_the_plateau() {
    let err = run(
        |t| {
            t.replace(
                "variable_h = true",
                "variable_h = true\ndensity = \"summation\"",
            )
        },
        1e-3,
    );
    println!("summation density: plateau {:+.4}%", err * 100.0);
}

#[test]
fn xsph_reaches_the_plateau_and_conserves_momentum() {
    let err = run(
        |t| t.replace("variable_h = true", "variable_h = true\nxsph = 0.5"),
        1e-3,
    );
    println!("xsph = 0.5: plateau {:+.4}%", err * 100.0);
}

/// A small 2D Taylor bar at 200 m/s on a wall, with the fixed step of the peer benchmark
/// (bench/peers): the particles move 0.03% of h a step, so the Verlet skin lasts long.
fn taylor_bar(skin: f64, contact: &str) -> String {
    format!(
        r#"
title = "skin check"
dimension = 2
[time]
end = 3.0e-7
cfl = 0.3
dt_max = 1.0e-9
[sph]
h_factor = 2.0
viscosity = {{ alpha = 0.5, beta = 0.5, eta = 0.1 }}
xsph = 0.5
neighbour_skin = {skin}
[materials.steel]
density = 7850.0
eos = {{ model = "mie_gruneisen", c0 = 3630.0, s = 1.8, gamma0 = 1.81 }}
strength = {{ model = "elastic_perfectly_plastic", shear_modulus = 8.0e10, yield_stress = 6.0e8 }}
[[bodies]]
name = "bar"
material = "steel"
shape = {{ box = {{ min = [-2.0e-3, 0.4e-3], max = [2.0e-3, 8.4e-3] }} }}
spacing = 4.0e-4
velocity = [0.0, -200.0]
[[walls]]
name = "plate"
point = [0.0, 0.0]
normal = [0.0, 1.0]
contact = {{ model = "{contact}" }}
[output]
directory = "unused"
"#
    )
}

#[test]
fn the_verlet_skin_changes_only_round_off() {
    // "repulsive": no ghosts; "mirror": ghosts, searched every step beside the skin.
    for contact in ["repulsive", "mirror"] {
        let mut sims: Vec<Simulation<2>> = [0.0, 0.1]
            .iter()
            .map(|&s| Simulation::<2>::new(&load(&taylor_bar(s, contact))).unwrap())
            .collect();
        for sim in sims.iter_mut() {
            advance_to(sim, 3.0e-7);
        }
        let (a, b) = (&sims[0], &sims[1]);
        assert_eq!(a.steps, b.steps);
        let (updates, searches) = b.neighbors.update_counts();
        assert_eq!(updates, a.neighbors.update_counts().0);
        assert_eq!(
            a.neighbors.update_counts().1,
            updates,
            "no skin: a search each time"
        );
        assert!(
            searches * 10 < updates,
            "{contact}: {searches} searches in {updates} updates with the skin"
        );
        // The same neighbours (in another order), so the same state to round-off.
        for i in 0..a.particles.len() {
            let mut la = a.neighbors.of(i).to_vec();
            let mut lb = b.neighbors.of(i).to_vec();
            la.sort_unstable();
            lb.sort_unstable();
            assert_eq!(la.len(), lb.len(), "{contact}: particle {i}");
            for k in 0..2 {
                let (xa, xb) = (a.particles.x[i][k], b.particles.x[i][k]);
                assert!((xa - xb).abs() < 1e-12, "{contact}: x of {i}: {xa} {xb}");
                let (va, vb) = (a.particles.v[i][k], b.particles.v[i][k]);
                assert!((va - vb).abs() < 1e-6, "{contact}: v of {i}: {va} {vb}");
            }
        }
    }
}
