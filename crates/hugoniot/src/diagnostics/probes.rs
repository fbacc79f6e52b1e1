//! Probes (docs/scenario.md `[[probes]]`): fields at a followed particle or at a fixed point,
//! one row of `probes.csv` per history row.

use super::sampling;
use crate::neighbors::CellGrid;
use crate::scenario::{Field, Follow, Loaded, ScenarioError};
use crate::simulation::Simulation;

/// A probe resolved against the particles.
pub struct ProbeState<const D: usize> {
    pub follow: Follow,
    /// The followed particle (follow = particle).
    pub particle: usize,
    /// The fixed point (follow = point).
    pub point: [f64; D],
    pub fields: Vec<Field>,
}

/// Each probe of the scenario at its nearest particle (which must be within one spacing).
pub fn resolve<const D: usize>(
    loaded: &Loaded,
    sim: &Simulation<D>,
) -> Result<Vec<ProbeState<D>>, ScenarioError> {
    let sc = &loaded.scenario;
    let p = &sim.sph.particles;
    let mut out = Vec::new();
    for (k, probe) in sc.probes.iter().enumerate() {
        let at: [f64; D] = std::array::from_fn(|d| probe.at[d]);
        let mut best = (f64::INFINITY, 0usize);
        for i in 0..p.len() {
            let d2: f64 = (0..D).map(|d| (p.x_initial[i][d] - at[d]).powi(2)).sum();
            if d2 < best.0 {
                best = (d2, i);
            }
        }
        let spacing = sc.bodies[p.body[best.1] as usize].spacing;
        if best.0.sqrt() > spacing {
            return Err(loaded.spans.error(
                &format!("probes[{k}].at"),
                format!(
                    "probe `{}` at {:?} m lies outside every body (the nearest particle is {:.3e} m away)",
                    probe.name,
                    probe.at,
                    best.0.sqrt()
                ),
                Some("put the probe inside a body, at most one spacing from a particle".into()),
            ));
        }
        out.push(ProbeState {
            follow: probe.follow,
            particle: best.1,
            point: at,
            fields: probe.fields.clone(),
        });
    }
    Ok(out)
}

/// The columns of `probes.csv`: time, then each probe's fields.
pub fn header<const D: usize>(loaded: &Loaded, probes: &[ProbeState<D>]) -> Vec<String> {
    let mut header = vec!["time".to_string()];
    for (pr, spec) in probes.iter().zip(&loaded.scenario.probes) {
        for &f in &pr.fields {
            header.extend(sampling::column_names(&format!("{}.", spec.name), f, D));
        }
    }
    header
}

/// The cell grid that point probes and profiles interpolate on.
pub fn interpolation_grid<const D: usize>(sim: &Simulation<D>) -> CellGrid<D> {
    let h_max = sim.sph.particles.h.iter().cloned().fold(0.0, f64::max);
    CellGrid::new(
        &sim.sph.particles.x,
        (crate::kernel::SUPPORT * h_max).max(f64::MIN_POSITIVE),
    )
}

/// Append every probe's fields at the current state to `row`.
pub fn sample<const D: usize>(
    sim: &Simulation<D>,
    probes: &[ProbeState<D>],
    grid: Option<&CellGrid<D>>,
    row: &mut Vec<f64>,
) {
    for pr in probes {
        match pr.follow {
            Follow::Particle => {
                for &f in &pr.fields {
                    sampling::particle_field(&sim.sph.particles, pr.particle, f, row);
                }
            }
            Follow::Point => {
                let g = grid.expect("grid for point probes");
                sampling::interpolate(
                    &sim.sph.particles,
                    g,
                    &sim.sph.params.kernel,
                    &pr.point,
                    &pr.fields,
                    row,
                );
            }
        }
    }
}
