//! The summary figures of the probe series: the plateaus of every column and, for a
//! free-surface (VISAR) velocity trace, the elastic precursor and the Hugoniot elastic
//! limit it implies.

use super::plateau::{first_plateau, longest_plateau};
use super::probes::ProbeState;
use super::sampling;
use crate::scenario::{Field, Follow, Probe};
use crate::simulation::Simulation;
use std::collections::BTreeMap;

/// The plateaus of every probe column (`series[0]` the times, then one series per column
/// of `header`): "probe.NAME.COLUMN.plateau" with its start and end.
pub fn plateau_metrics(
    header: &[String],
    series: &[Vec<f64>],
    metrics: &mut BTreeMap<String, f64>,
) {
    let times = &series[0];
    for (c, name) in header.iter().enumerate().skip(1) {
        if let Some(pl) = longest_plateau(times, &series[c], 0.005, 5) {
            metrics.insert(format!("probe.{name}.plateau"), pl.value);
            metrics.insert(format!("probe.{name}.plateau_start"), pl.start);
            metrics.insert(format!("probe.{name}.plateau_end"), pl.end);
        }
    }
}

/// Free-surface (VISAR) figures: the first plateau of a velocity trace (the elastic
/// precursor) and, for a particle of a material with strength, the HEL from it as seed 001
/// computes it: sigma_HEL = rho0 C_L v_HEL / 2, C_L^2 = c0^2 + (4/3) G / rho0.
pub fn hel_metrics<const D: usize>(
    sim: &Simulation<D>,
    probes: &[ProbeState<D>],
    specs: &[Probe],
    series: &[Vec<f64>],
    metrics: &mut BTreeMap<String, f64>,
) {
    let times = &series[0];
    let mut col = 1;
    for (pr, spec) in probes.iter().zip(specs) {
        for &f in &pr.fields {
            let names = sampling::column_names(&format!("{}.", spec.name), f, D);
            for (k, name) in names.iter().enumerate() {
                let is_vx =
                    matches!(f, Field::Velocity if k == 0) || f == Field::VelocityComponent(0);
                if is_vx {
                    let main = longest_plateau(times, &series[col + k], 0.005, 5);
                    let first = first_plateau(times, &series[col + k], 0.01, 30);
                    if let (Some(first), Some(main)) = (first, main) {
                        if first.value.abs() < 0.95 * main.value.abs() {
                            metrics.insert(format!("probe.{name}.first_plateau"), first.value);
                            metrics
                                .insert(format!("probe.{name}.first_plateau_start"), first.start);
                            metrics.insert(format!("probe.{name}.first_plateau_end"), first.end);
                            let sph = &sim.sph;
                            let mat = &sph.materials[sph.particles.material[pr.particle] as usize];
                            let g = mat.strength.shear_modulus();
                            if pr.follow == Follow::Particle && g > 0.0 {
                                let c0 = mat.eos.reference_sound_speed(mat.density);
                                let c_l = (c0 * c0 + 4.0 * g / (3.0 * mat.density)).sqrt();
                                metrics.insert(
                                    format!("probe.{}.hel", spec.name),
                                    0.5 * mat.density * c_l * first.value.abs(),
                                );
                            }
                        }
                    }
                }
            }
            col += names.len();
        }
    }
}
