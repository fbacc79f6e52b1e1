//! An impedance-mismatched 1D impact (two different library materials, hydrodynamic):
//! both plates reach the `hugoniot shock` state; the interface defect is measured.

use crate::common::*;
use hugoniot::analytic::hugoniot::LinearHugoniot;
use hugoniot::analytic::impedance::impedance_match;
use hugoniot::diagnostics::shock::measure_right_running;
use hugoniot::material::library;
use hugoniot::simulation::Simulation;

fn scenario(flyer: &str, target: &str, dx: f64, end: f64) -> String {
    format!(
        r#"
title = "{flyer} on {target} at 1000 m/s"
dimension = 1
[time]
end = {end:e}
[sph]
variable_h = true
gradient_correction = true
# Library materials, hydrodynamic: the strength model is switched off here.
[materials.{flyer}]
strength = {{ model = "none" }}
[materials.{target}]
strength = {{ model = "none" }}
[[bodies]]
name = "flyer"
material = "{flyer}"
shape = {{ box = {{ min = [-5.0e-3], max = [0.0] }} }}
spacing = {dx:e}
velocity = [1000.0]
[[bodies]]
name = "target"
material = "{target}"
shape = {{ box = {{ min = [0.0], max = [20.0e-3] }} }}
spacing = {dx:e}
"#
    )
}

fn check_pair(flyer: &str, target: &str) {
    let dx = 2.5e-5;
    let h = 1.2 * dx;
    let end = 0.8e-6;
    let hf = LinearHugoniot::from_material(&library::lookup(flyer).unwrap()).unwrap();
    let ht = LinearHugoniot::from_material(&library::lookup(target).unwrap()).unwrap();
    let m = impedance_match(&hf, &ht, 1000.0);
    let mut sim = Simulation::<1>::new(&load(&scenario(flyer, target, dx, end))).unwrap();
    advance_to(&mut sim, end);
    let p = &sim.sph.particles;
    // Target: a right-running shock. Flyer: mirror it (x -> -x, v -> V - v) so that its
    // left-running shock is right-running, with the velocity jump V - u.
    let tgt: Vec<_> = (0..p.len())
        .filter(|&i| p.body[i] == 1)
        .map(|i| (p.x[i][0], p.pressure[i], p.v[i][0]))
        .collect();
    let fly: Vec<_> = (0..p.len())
        .filter(|&i| p.body[i] == 0)
        .map(|i| (-p.x[i][0], p.pressure[i], 1000.0 - p.v[i][0]))
        .collect();
    let st = measure_right_running(&tgt, 10.0 * h, 1e-3).unwrap();
    let sf = measure_right_running(&fly, 10.0 * h, 1e-3).unwrap();
    let et = st.pressure / m.pressure - 1.0;
    let ef = sf.pressure / m.pressure - 1.0;
    let eu = st.velocity / m.interface_velocity - 1.0;
    // The interface defect: the worst pressure error of the particles within 3 spacings
    // of the contact surface.
    let xc = (0..p.len())
        .filter(|&i| p.body[i] == 0)
        .map(|i| p.x[i][0])
        .fold(f64::NEG_INFINITY, f64::max);
    let worst = (0..p.len())
        .filter(|&i| (p.x[i][0] - xc).abs() < 3.5 * dx)
        .map(|i| p.pressure[i] / m.pressure - 1.0)
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    println!(
        "{flyer} on {target}: analytic p = {:.4} GPa, u = {:.2} m/s; target plateau {:+.3}%, flyer plateau {:+.3}%, u {:+.3}%; worst interface particle {:+.1}%",
        m.pressure / 1e9,
        m.interface_velocity,
        et * 100.0,
        ef * 100.0,
        eu * 100.0,
        worst * 100.0
    );
    assert!(et.abs() < 5e-3, "target plateau off by {:.3}%", et * 100.0);
    assert!(ef.abs() < 5e-3, "flyer plateau off by {:.3}%", ef * 100.0);
    assert!(
        eu.abs() < 5e-3,
        "interface velocity off by {:.3}%",
        eu * 100.0
    );
}

#[test]
fn copper_on_aluminium_reaches_the_impedance_match_state() {
    check_pair("copper_ofhc", "al2024");
}

#[test]
fn aluminium_on_tungsten_alloy_reaches_the_impedance_match_state() {
    check_pair("al2024", "wsa");
}
