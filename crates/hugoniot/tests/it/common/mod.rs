//! Helpers shared by the physics integration tests.
#![allow(dead_code)]

use hugoniot::diagnostics::shock::{measure_right_running, ShockState};
use hugoniot::scenario::{parse, Loaded};
use hugoniot::simulation::Simulation;

/// The shipped V1 example with its resolution and end time changed.
pub fn v1_text(spacing: f64, end: f64) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/plate_impact_1d.toml"
    ))
    .unwrap();
    text.replace("spacing = 1.25e-5", &format!("spacing = {spacing:e}"))
        .replace("end = 8.0e-6", &format!("end = {end:e}"))
}

pub fn load(text: &str) -> Loaded {
    match parse(text, None) {
        Ok(l) => l,
        Err(e) => panic!("scenario does not parse: {e}"),
    }
}

/// Advance to exactly `t` (the last step shortened to land on it).
pub fn advance_to<const D: usize>(sim: &mut Simulation<D>, t: f64) {
    while sim.time < t * (1.0 - 1e-12) {
        let dt = sim.dt_stable.min(t - sim.time);
        sim.advance(dt)
            .unwrap_or_else(|e| panic!("unstable: {e:?}"));
    }
}

/// The shock state in body `body` from the particles with |transverse| < `core`
/// (all of them in 1D): front, and the mean behind it over [front - skip - width, front - skip].
pub fn shock_in_body<const D: usize>(
    sim: &Simulation<D>,
    body: u16,
    core: f64,
    skip: f64,
    width: f64,
) -> ShockState {
    let p = &sim.sph.particles;
    let pts: Vec<(f64, f64, f64)> = (0..p.len())
        .filter(|&i| p.body[i] == body && (1..D).all(|k| p.x[i][k].abs() < core))
        .map(|i| (p.x[i][0], p.pressure[i], p.v[i][0]))
        .collect();
    measure_right_running(&pts, skip, width).expect("a shock in the body")
}
