//! A whole run: setup, the time loop, diagnostics and every output of docs/scenario.md
//! "What a run writes". The CLI is a thin layer over `run`.
//!
//! - `outputs`: the output folder, `history.csv`, `probes.csv`, snapshots, profiles and
//!   checkpoints (`Outputs`);
//! - `resume`: the checkpoint payload, resuming from it, and the last good state an
//!   instability leaves behind;
//! - `summary`: `RunSummary` and `summary.json`, with the diagnostics' figures
//!   (`diagnostics::hel`, `contact::record`);
//! - `error`: `RunError` and the exit codes.
//!
//! `run_dim` is the time loop: choose the step (landing on snapshot times), advance the
//! simulation, record, snapshot and checkpoint when due.

mod error;
mod outputs;
mod resume;
mod summary;

pub use error::RunError;
pub use summary::RunSummary;

use crate::checkpoint;
use crate::diagnostics::probes;
use crate::scenario::Loaded;
use crate::simulation::Simulation;
use outputs::{Outputs, Reference};
use resume::{Counters, LastGood};
use std::path::PathBuf;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Options of a run that are not in the scenario.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Overrides `output.directory`.
    pub output: Option<PathBuf>,
    /// Continue from the newest valid checkpoint in `DIR/checkpoint`.
    pub resume: bool,
    /// Overwrite an output directory that holds another scenario's run.
    pub force: bool,
    /// Wall-clock seconds between checkpoints (besides the one at every snapshot);
    /// default 600.
    pub checkpoint_every: Option<f64>,
    /// Set to a signal number (SIGINT 2, SIGTERM 15) by a signal handler: the run writes
    /// a checkpoint at the end of the step and stops with `RunError::Interrupted`.
    pub interrupt: Option<Arc<AtomicI32>>,
    /// Stop with the interrupt error after this many steps of this invocation (tests).
    pub stop_after_steps: Option<u64>,
}

/// Progress of a run, reported after every step.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    pub time: f64,
    pub end: f64,
    pub step: u64,
    pub dt: f64,
    pub particles: usize,
    pub wall_seconds: f64,
}

/// Run a scenario to its end time, writing every output.
pub fn run(
    loaded: &Loaded,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunSummary, RunError> {
    match loaded.scenario.dimension {
        1 => run_dim::<1>(loaded, opts, progress),
        2 => run_dim::<2>(loaded, opts, progress),
        3 => run_dim::<3>(loaded, opts, progress),
        d => Err(loaded
            .spans
            .error(
                "dimension",
                format!("dimension must be 1, 2 or 3, not {d}"),
                None,
            )
            .into()),
    }
}

/// The step to take from `time` with the stable step `dt`, to land exactly on `target`
/// (the next snapshot time or the end), and whether it lands there.
fn next_step(time: f64, dt: f64, target: f64, tiny: f64) -> (f64, bool) {
    if time + dt > target - tiny {
        (target - time, true)
    } else if time + 2.0 * dt > target {
        // Split the remainder into two equal steps rather than a tiny last one.
        (0.5 * (target - time), false)
    } else {
        (dt, false)
    }
}

/// The round-off allowance on times of a run ending at `end`.
fn tiny_of(end: f64) -> f64 {
    1e-12 * end
}

/// The first view time after `time` (infinity when none is left).
fn next_view(views: &[crate::scenario::ViewSpec], time: f64, tiny: f64) -> f64 {
    views
        .iter()
        .map(|v| v.time)
        .filter(|&t| t > time + tiny)
        .fold(f64::INFINITY, f64::min)
}

/// Record the views due at `time` (the run lands on each view time).
fn write_views<const D: usize>(
    dir: &std::path::Path,
    sim: &Simulation<D>,
    sc: &crate::scenario::Scenario,
    time: f64,
    tiny: f64,
) -> Result<(), RunError> {
    for spec in sc
        .output
        .views
        .iter()
        .filter(|v| (v.time - time).abs() <= tiny)
    {
        let view = crate::view::capture(sim, sc, spec);
        view.write(&view.path_in(dir))?;
    }
    Ok(())
}

fn run_dim<const D: usize>(
    loaded: &Loaded,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunSummary, RunError> {
    let sc = &loaded.scenario;
    let mut sim = Simulation::<D>::new(loaded)?;
    let probes = probes::resolve(loaded, &sim)?;
    // Everything is validated: only now touch the output directory.
    let dir = opts
        .output
        .clone()
        .unwrap_or_else(|| sc.output.directory.clone());
    let hash = checkpoint::scenario_hash(sc);
    outputs::prepare_folder(&dir, sc, opts)?;
    let probe_header = probes::header(loaded, &probes);
    // The reference energies are those of t = 0, also for a resumed run.
    let reference = Reference::of(&sim);
    let dt0 = sim.dt_stable;
    let (end, out_every) = (sc.time.end, sc.time.output_every);
    let mut ctr = Counters::new(sc, probe_header.len());
    let mut walls = crate::contact::record::WallRecorder::open(&dir, &sim, opts.resume)?;
    let resumed = if opts.resume {
        Some(resume::restore(
            &dir, &hash, &mut sim, &mut ctr, &mut walls,
        )?)
    } else {
        None
    };
    let from = resumed.as_ref().map(|(_, t)| (*t, &ctr));
    let mut out = Outputs::open(&dir, sc, hash, reference, probes, probe_header, walls, from)?;
    if let Some((from, _)) = &resumed {
        eprintln!(
            "resuming from {} at step {}, t = {:.6e} s",
            from.display(),
            sim.steps,
            sim.time
        );
    }

    // The stage clocks count the time loop only, as `wall_seconds` does.
    sim.stage_times = crate::timing::StageTimes::default();
    let start = Instant::now();
    let mut out_clock = crate::timing::Lap::start();
    if resumed.is_none() {
        out.record(&sim, 0.0, &mut ctr)?;
        out.snapshot(&sim, &mut ctr)?;
        out.walls.step(&sim)?;
        out.walls.snapshot(&sim)?;
        out.checkpoint(&mut sim, &mut ctr)?;
        write_views(&dir, &sim, sc, 0.0, tiny_of(end))?;
    }
    sim.stage_times.output += out_clock.lap();

    let checkpoint_every = opts.checkpoint_every.unwrap_or(600.0);
    let mut last_checkpoint = Instant::now();
    let mut good = LastGood::new(&sim);
    let mut steps_here = 0u64;
    let tiny = tiny_of(end);
    while sim.time < end - tiny {
        // Land exactly on snapshot times, view times and the end time.
        let target = ctr
            .next_output
            .min(end)
            .min(next_view(&sc.output.views, sim.time, tiny));
        let (dt, lands) = next_step(sim.time, sim.dt_stable, target, tiny);
        good.keep(steps_here, &mut sim, &mut ctr, &mut out.walls);
        let mut failure = sim.advance(dt).err();
        if failure.is_none() && sim.dt_stable < 1e-6 * dt0 {
            // The time step collapsed: name the particle that sets it.
            let (_, i) = sim.limiting_particle();
            failure = Some(sim.instability_at(
                i,
                "time step (below 1e-6 of the initial step)",
                sim.dt_stable,
            ));
        }
        if let Some(detail) = failure {
            let (step, time) = (sim.steps, sim.time);
            out.flush_history()?;
            let last_good = good.write(&dir, &mut sim, sc, hash)?;
            return Err(RunError::Unstable {
                step,
                time,
                body: match sc.bodies.get(detail.body) {
                    Some(b) => b.name.clone(),
                    // (An FE element: `body` is usize::MAX minus the FE body's index.)
                    None => sim
                        .fe
                        .get(usize::MAX - detail.body)
                        .map_or_else(|| "?".to_string(), |b| format!("{} (element)", b.name)),
                },
                detail,
                good_step: good.step,
                last_good,
            });
        }
        steps_here += 1;
        if lands {
            // Snapshot times are exact multiples of output_every, without round-off.
            sim.time = target;
        }
        out_clock.lap();
        write_views(&dir, &sim, sc, sim.time, tiny)?;
        out.walls.step(&sim)?;
        let at_output = sim.time >= ctr.next_output - tiny || sim.time >= end - tiny;
        let due_history = ctr.history_due(sim.time, sc.time.history_every, tiny);
        if due_history || at_output {
            ctr.energy_error = out.record(&sim, dt, &mut ctr)?;
        }
        if at_output {
            out.snapshot(&sim, &mut ctr)?;
            out.walls.snapshot(&sim)?;
            ctr.advance_output(sim.time, out_every, tiny);
        }
        let signal = opts
            .interrupt
            .as_ref()
            .map_or(0, |s| s.load(Ordering::SeqCst));
        let stop = signal != 0 || opts.stop_after_steps == Some(steps_here);
        if at_output || stop || last_checkpoint.elapsed().as_secs_f64() >= checkpoint_every {
            let path = out.checkpoint(&mut sim, &mut ctr)?;
            last_checkpoint = Instant::now();
            if stop && sim.time < end - tiny {
                return Err(RunError::Interrupted {
                    signal: if signal != 0 { signal } else { 15 },
                    checkpoint: path,
                    output: dir.clone(),
                });
            }
        }
        sim.stage_times.output += out_clock.lap();
        progress(&Progress {
            time: sim.time,
            end,
            step: sim.steps,
            dt,
            particles: sim.len(),
            wall_seconds: start.elapsed().as_secs_f64(),
        });
    }
    out_clock.lap();
    out.flush()?;
    sim.stage_times.output += out_clock.lap();
    let wall = start.elapsed().as_secs_f64();
    Ok(summary::finish(&dir, sc, &sim, &ctr, &mut out, wall)?)
}
