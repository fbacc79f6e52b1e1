//! What a finished run reports: `RunSummary`, its metrics and `summary.json`.

use super::outputs::Outputs;
use super::resume::Counters;
use crate::diagnostics::hel;
use crate::simulation::Simulation;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a finished run reports (also written as summary.json).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub output_directory: PathBuf,
    pub particles: usize,
    pub steps: u64,
    pub threads: usize,
    pub wall_seconds: f64,
    pub particle_steps_per_second: f64,
    pub mean_neighbours: f64,
    pub pair_interactions_per_second: f64,
    /// Neighbour searches of the cells in this process (the other steps filtered the
    /// candidates of the Verlet skin), with the one at t = 0 or at the resume.
    pub neighbour_searches: u64,
    /// Lists searched again one by one, where the material deformed, on the steps without
    /// a search of every list (`NeighborList::refresh`).
    pub neighbour_lists_refreshed: u64,
    /// Pass 1 and pass 2 ran in one loop over the neighbours (`Simulation::fused_passes`):
    /// the stage times then hold both in pass 2.
    pub fused_passes: bool,
    /// (E_total(end) - E_total(0)) / E_kinetic(0).
    pub energy_error: f64,
    pub max_pressure: f64,
    pub max_pressure_time: f64,
    pub min_pressure: f64,
    pub min_pressure_time: f64,
    /// Per-case figures: probe plateaus ("probe.NAME.COLUMN.plateau" and its start, end).
    pub metrics: BTreeMap<String, f64>,
    /// Per wall that reached its steady window: (radius m, mean pressure Pa) per gauge cell.
    pub wall_radial: BTreeMap<String, crate::contact::record::Radial>,
    /// Wall-clock seconds per stage of the time loop (setup excluded; output measured
    /// here, the solver stages by `Simulation`).
    pub stage_seconds: crate::timing::StageTimes,
    /// Hexahedra of the finite-element bodies (0 without any) and their element-steps per
    /// second of the time loop.
    pub elements: usize,
    pub element_steps_per_second: f64,
}

/// The summary of a finished run of `wall` seconds (time loop only), with the metrics of
/// the probes (plateaus, HEL), the walls and the EOS floor, written to `summary.json`.
pub(super) fn finish<const D: usize>(
    dir: &Path,
    sc: &crate::scenario::Scenario,
    sim: &Simulation<D>,
    ctr: &Counters,
    out: &mut Outputs<'_, D>,
    wall: f64,
) -> std::io::Result<RunSummary> {
    let n = sim.len();
    let pss = if wall > 0.0 {
        n as f64 * sim.steps as f64 / wall
    } else {
        0.0
    };
    let mean_nb = sim.sph.mean_neighbours();
    let elements: usize = sim.fe.iter().map(|b| b.elements.len()).sum();
    let ess = if wall > 0.0 {
        elements as f64 * sim.steps as f64 / wall
    } else {
        0.0
    };
    let mut metrics = BTreeMap::new();
    hel::plateau_metrics(&out.probe_header, &ctr.probe_series, &mut metrics);
    hel::hel_metrics(
        sim,
        &out.probes,
        &sc.probes,
        &ctr.probe_series,
        &mut metrics,
    );
    let mut wall_radial = BTreeMap::new();
    out.walls.finish(sim, &mut metrics, &mut wall_radial)?;
    if sim.sph.sound_speed_floor_hits > 0 {
        metrics.insert(
            "sound_speed_floor_hits".into(),
            sim.sph.sound_speed_floor_hits as f64,
        );
    }
    // The finite-element bodies: the eroded elements, the first failure's time and place
    // (the element's centre at the end), the hourglass work.
    for b in &sim.fe {
        let key = |k: &str| format!("fe.{}.{k}", b.name);
        metrics.insert(key("failed_elements"), b.failed() as f64);
        if b.erode_inverted {
            metrics.insert(key("inverted_elements"), b.inverted as f64);
        }
        metrics.insert(key("hourglass_energy"), b.hourglass_energy);
        // Its share of the body's internal energy at the end (the hourglass work is
        // counted apart from it).
        let internal = b.internal_energy();
        if internal > 0.0 {
            metrics.insert(key("hourglass_share"), b.hourglass_energy / internal);
        }
        let peak = b.peak_von_mises;
        if peak.value > 0.0 {
            metrics.insert(key("max_von_mises"), peak.value);
            metrics.insert(key("max_von_mises_time"), peak.time);
            metrics.insert(key("max_von_mises_element"), peak.element as f64);
            let centre = b.element_centre(peak.element);
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                metrics.insert(key(&format!("max_von_mises_{axis}")), centre[a]);
            }
        }
        if let Some((t, k, centre)) = b.first_failure {
            metrics.insert(key("first_failure_time"), t);
            metrics.insert(key("first_failure_element"), k as f64);
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                metrics.insert(key(&format!("first_failure_{axis}")), centre[a]);
            }
        }
    }
    let summary = RunSummary {
        output_directory: dir.to_path_buf(),
        particles: n,
        steps: sim.steps,
        threads: rayon::current_num_threads(),
        wall_seconds: wall,
        particle_steps_per_second: pss,
        mean_neighbours: mean_nb,
        pair_interactions_per_second: pss * mean_nb,
        neighbour_searches: sim.sph.neighbors.update_counts().1,
        neighbour_lists_refreshed: sim.sph.neighbors.refreshed_count(),
        fused_passes: sim.sph.fused_passes(),
        energy_error: ctr.energy_error,
        max_pressure: ctr.extremes[0],
        max_pressure_time: ctr.extremes[1],
        min_pressure: ctr.extremes[2],
        min_pressure_time: ctr.extremes[3],
        metrics,
        wall_radial,
        stage_seconds: sim.stage_times,
        elements,
        element_steps_per_second: ess,
    };
    crate::output::write_json_atomic(&dir.join("summary.json"), &summary_json(sc, &summary))?;
    Ok(summary)
}

fn summary_json(sc: &crate::scenario::Scenario, s: &RunSummary) -> serde_json::Value {
    let metrics: serde_json::Map<String, serde_json::Value> = s
        .metrics
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::json!(v)))
        .collect();
    let mut out = serde_json::json!({
        "title": sc.title,
        "dimension": sc.dimension,
        "units": "SI (m, s, kg, Pa, J, K)",
        "particles": s.particles,
        "steps": s.steps,
        "threads": s.threads,
        "wall_seconds": s.wall_seconds,
        "particle_steps_per_second": s.particle_steps_per_second,
        "mean_neighbours": s.mean_neighbours,
        "pair_interactions_per_second": s.pair_interactions_per_second,
        "neighbour_searches": s.neighbour_searches,
        "neighbour_lists_refreshed": s.neighbour_lists_refreshed,
        "fused_passes": s.fused_passes,
        "energy_error": s.energy_error,
        "max_pressure": s.max_pressure,
        "max_pressure_time": s.max_pressure_time,
        "min_pressure": s.min_pressure,
        "min_pressure_time": s.min_pressure_time,
        "stage_seconds": s.stage_seconds.to_json(),
        "metrics": metrics,
        "wall_radial_steady_pressure": s
            .wall_radial
            .iter()
            .map(|(k, v)| {
                let rows: Vec<serde_json::Value> = v
                    .iter()
                    .map(|(r, p)| serde_json::json!({ "radius_m": r, "pressure_Pa": p }))
                    .collect();
                (k.clone(), serde_json::Value::Array(rows))
            })
            .collect::<serde_json::Map<String, serde_json::Value>>(),
    });
    if s.elements > 0 {
        out["elements"] = serde_json::json!(s.elements);
        out["element_steps_per_second"] = serde_json::json!(s.element_steps_per_second);
    }
    out
}
