//! A finite-element body's snapshot: its hexahedra with the nodes' velocity and
//! displacement and the elements' pressure, von Mises stress, plastic strain, density and
//! failure time (`output::vtu::write_hex_vtu`; ParaView opens it beside the particles').

use super::FeBody;
use crate::output::vtu::{write_hex_vtu, VtuData, VtuField};
use std::path::Path;

/// Writes `body` at `time` (s) to `path`, atomically, with the particle snapshots' field
/// names and SI units: `velocity` (m/s) and `displacement` (m) on the nodes; `pressure`
/// and `von_mises` (Pa), `plastic_strain`, `density` (kg/m^3) and `failed_at` (s, -1 for
/// an element still there) on the elements.
pub fn write_snapshot(path: &Path, body: &FeBody, time: f64) -> std::io::Result<()> {
    let velocity: Vec<f64> = body.v.iter().flatten().copied().collect();
    let displacement: Vec<f64> = body
        .x
        .iter()
        .zip(&body.mesh.nodes)
        .flat_map(|(x, x0)| [x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]])
        .collect();
    let els = &body.elements;
    let pressure: Vec<f64> = els.iter().map(|e| e.p).collect();
    let von_mises: Vec<f64> = els.iter().map(|e| e.von_mises()).collect();
    let plastic: Vec<f64> = els.iter().map(|e| e.strength.plastic_strain).collect();
    let density: Vec<f64> = els.iter().map(|e| e.rho).collect();
    let failed: Vec<f64> = els
        .iter()
        .map(|e| if e.alive() { -1.0 } else { e.failed_at })
        .collect();
    let point = [
        VtuField {
            name: "velocity",
            components: 3,
            data: VtuData::F64(&velocity),
        },
        VtuField {
            name: "displacement",
            components: 3,
            data: VtuData::F64(&displacement),
        },
    ];
    let cell = [
        VtuField {
            name: "pressure",
            components: 1,
            data: VtuData::F64(&pressure),
        },
        VtuField {
            name: "von_mises",
            components: 1,
            data: VtuData::F64(&von_mises),
        },
        VtuField {
            name: "plastic_strain",
            components: 1,
            data: VtuData::F64(&plastic),
        },
        VtuField {
            name: "density",
            components: 1,
            data: VtuData::F64(&density),
        },
        VtuField {
            name: "failed_at",
            components: 1,
            data: VtuData::F64(&failed),
        },
    ];
    write_hex_vtu(path, &body.x, &body.mesh.elements, &point, &cell, time)
}
