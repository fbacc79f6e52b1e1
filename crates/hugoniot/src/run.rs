//! A whole run: setup, the time loop, diagnostics and every output of SCENARIO.md
//! "What a run writes". The CLI is a thin layer over `run`.

use crate::checkpoint::{self, Codec, Decoder, Encoder, Refusal};
use crate::diagnostics::{self, plateau::longest_plateau, sampling};
use crate::math::to3;
use crate::neighbors::CellGrid;
use crate::output::{self, CsvWriter, VtuData, VtuField};
use crate::scenario::{Field, Follow, Loaded, ScenarioError};
use crate::simulation::{Instability, Simulation};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// What can stop a run.
#[derive(Debug)]
pub enum RunError {
    /// The scenario is wrong (exit code 2).
    Scenario(ScenarioError),
    /// The run was refused before it started: a checkpoint that cannot be resumed from, or
    /// an output directory of another scenario (exit code 2, bad input).
    Refused(String),
    /// The state became non-finite or unphysical (exit code 3).
    Unstable {
        step: u64,
        time: f64,
        body: String,
        detail: Instability,
        /// The step at whose start the last good state was taken (at most
        /// `GOOD_EVERY` steps before the failing one).
        good_step: u64,
        /// Where the last good state was written: its snapshot and its checkpoint.
        last_good: Option<(PathBuf, PathBuf)>,
    },
    /// An output could not be written (exit code 4).
    Io(std::io::Error),
    /// SIGINT or SIGTERM: a checkpoint was written (exit code 128 + signal).
    Interrupted {
        signal: i32,
        checkpoint: PathBuf,
        output: PathBuf,
    },
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Scenario(e) => write!(f, "{e}"),
            RunError::Refused(s) => write!(f, "{s}"),
            RunError::Unstable {
                step,
                time,
                body,
                detail,
                good_step,
                last_good,
            } => {
                write!(
                    f,
                    "the run became unstable at step {step}, t = {time:.6e} s: particle {} of body `{body}` at {:?} m has {} = {:e} ({} neighbours)",
                    detail.particle, detail.position, detail.quantity, detail.value, detail.neighbours
                )?;
                if let Some((snap, ckpt)) = last_good {
                    write!(
                        f,
                        "\n  the last good state (the start of step {good_step}) is in {} and {}",
                        snap.display(),
                        ckpt.display()
                    )?;
                }
                write!(f, "\n  help: a smaller `time.cfl`, a finer `spacing` or more artificial viscosity usually cures this")
            }
            RunError::Io(e) => write!(f, "output failed: {e}"),
            RunError::Interrupted {
                signal,
                checkpoint,
                output,
            } => write!(
                f,
                "interrupted by {}: the state is saved in {}; run the same scenario with --output {} --resume to continue",
                signal_name(*signal),
                checkpoint.display(),
                output.display()
            ),
        }
    }
}

fn signal_name(signal: i32) -> String {
    match signal {
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

impl std::error::Error for RunError {}

impl RunError {
    /// Process exit code: 2 bad input (scenario, refused checkpoint or output directory),
    /// 3 unstable run, 4 I/O failure, 128 + the signal's number when interrupted.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Scenario(_) | RunError::Refused(_) => 2,
            RunError::Unstable { .. } => 3,
            RunError::Io(_) => 4,
            RunError::Interrupted { signal, .. } => 128 + signal,
        }
    }
}

impl From<ScenarioError> for RunError {
    fn from(e: ScenarioError) -> Self {
        RunError::Scenario(e)
    }
}

impl From<std::io::Error> for RunError {
    fn from(e: std::io::Error) -> Self {
        RunError::Io(e)
    }
}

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

/// A probe resolved against the particles.
struct ProbeState<const D: usize> {
    follow: Follow,
    /// The followed particle (follow = particle).
    particle: usize,
    /// The fixed point (follow = point).
    point: [f64; D],
    fields: Vec<Field>,
}

fn resolve_probes<const D: usize>(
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

fn interpolation_grid<const D: usize>(sim: &Simulation<D>) -> CellGrid<D> {
    let h_max = sim.sph.particles.h.iter().cloned().fold(0.0, f64::max);
    CellGrid::new(
        &sim.sph.particles.x,
        (crate::kernel::SUPPORT * h_max).max(f64::MIN_POSITIVE),
    )
}

fn sample_probes<const D: usize>(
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

fn write_snapshot<const D: usize>(
    path: &Path,
    sim: &Simulation<D>,
    fields: &[Field],
) -> std::io::Result<()> {
    let p = &sim.sph.particles;
    let n = p.len();
    let points: Vec<[f64; 3]> = p.x.iter().map(to3).collect();
    let mut columns: Vec<(String, usize, Vec<f64>)> = Vec::new();
    let mut scratch = Vec::new();
    for &f in fields {
        if f == Field::Body || f == Field::Position {
            continue; // body is always written as Int32; position is the points
        }
        let (name, comps) = match f {
            Field::Velocity => ("velocity".to_string(), 3),
            Field::Stress => ("stress".to_string(), 9),
            _ => (f.name(), 1),
        };
        let mut data = Vec::with_capacity(n * comps);
        for i in 0..n {
            scratch.clear();
            sampling::particle_field(p, i, f, &mut scratch);
            match f {
                // ParaView wants 3-component vectors whatever the dimension.
                Field::Velocity => data.extend_from_slice(&to3(&p.v[i])),
                Field::Stress => {
                    let s = &scratch;
                    data.extend_from_slice(&[s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2]]);
                }
                _ => data.push(scratch[0]),
            }
        }
        columns.push((name, comps, data));
    }
    let body: Vec<i32> = p.body.iter().map(|&b| b as i32).collect();
    let mut vf: Vec<VtuField> = columns
        .iter()
        .map(|(name, comps, data)| VtuField {
            name,
            components: *comps,
            data: VtuData::F64(data),
        })
        .collect();
    vf.push(VtuField {
        name: "body",
        components: 1,
        data: VtuData::I32(&body),
    });
    output::write_vtu(path, &points, &vf, sim.time)
}

/// The run's bookkeeping beyond the simulation state (checkpointed with it).
#[derive(Debug, Default)]
struct Counters {
    output_index: u64,
    next_output: f64,
    next_history: f64,
    /// (max pressure, its time, min pressure, its time).
    extremes: [f64; 4],
    energy_error: f64,
    /// Time of each snapshot written; snapshot k is `snapshots/{k:06}.vtu`.
    snapshot_times: Vec<f64>,
    profile_rows: Vec<Vec<Vec<f64>>>,
    probe_series: Vec<Vec<f64>>,
}

impl Counters {
    fn transfer(&mut self, c: &mut impl Codec) {
        c.val(&mut self.output_index);
        c.val(&mut self.next_output);
        c.val(&mut self.next_history);
        c.val(&mut self.extremes);
        c.val(&mut self.energy_error);
        c.vec(&mut self.snapshot_times);
        let mut n = self.profile_rows.len();
        c.len(&mut n);
        self.profile_rows.resize_with(n, Vec::new);
        for rows in &mut self.profile_rows {
            c.nested(rows);
        }
        c.nested(&mut self.probe_series);
    }

    fn snapshots(&self) -> Vec<(f64, String)> {
        self.snapshot_times
            .iter()
            .enumerate()
            .map(|(k, &t)| (t, snapshot_name(k)))
            .collect()
    }
}

fn snapshot_name(index: usize) -> String {
    format!("snapshots/{index:06}.vtu")
}

/// The payload of a checkpoint: the simulation, then the run's counters, then the walls'
/// accumulators.
fn encode_state<const D: usize>(
    enc: &mut Encoder,
    sim: &mut Simulation<D>,
    ctr: &mut Counters,
    walls: &mut crate::contact::record::WallRecorder,
) {
    enc.buf.clear();
    sim.transfer(enc);
    ctr.transfer(enc);
    walls.transfer(enc);
}

/// Steps between two copies of the last good state (see `run`).
const GOOD_EVERY: u64 = 10;

fn header_of<const D: usize>(sim: &Simulation<D>, hash: [u8; 32]) -> checkpoint::Header {
    checkpoint::Header {
        format_version: checkpoint::FORMAT_VERSION,
        program_version: env!("CARGO_PKG_VERSION").into(),
        dimension: D as u32,
        scenario_hash: hash,
        step: sim.steps,
        time: sim.time,
    }
}

/// Remove the `NNNNNN.vtu` snapshots from index `keep` on (all of them with 0), so the
/// folder holds only this run's series (other files are left alone).
fn remove_snapshots_from(dir: &Path, keep: usize) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(stem) = name.strip_suffix(".vtu") {
            if stem.len() == 6 && stem.bytes().all(|b| b.is_ascii_digit()) {
                let k: usize = stem.parse().unwrap_or(0);
                if k >= keep {
                    std::fs::remove_file(&path)?;
                }
            }
        }
    }
    Ok(())
}

/// Restore the newest valid checkpoint of `dir` into `sim`, `ctr` and `walls`. A corrupt
/// newest one falls back to the one before (with a warning on stderr); another version or
/// another scenario is refused.
fn restore<const D: usize>(
    dir: &Path,
    hash: &[u8; 32],
    sim: &mut Simulation<D>,
    ctr: &mut Counters,
    walls: &mut crate::contact::record::WallRecorder,
) -> Result<(PathBuf, f64), RunError> {
    let list = checkpoint::list(dir)?;
    if list.is_empty() {
        return Err(RunError::Refused(format!(
            "cannot resume: {} holds no checkpoint; run without --resume to start from t = 0",
            checkpoint::folder(dir).display()
        )));
    }
    let mut corrupt = Vec::new();
    for path in &list {
        let bytes = std::fs::read(path).map_err(|e| crate::output::with_path(path, e))?;
        match checkpoint::decode_file(&bytes, D as u32, hash) {
            Ok((header, payload)) => {
                if !corrupt.is_empty() {
                    eprintln!(
                        "warning: resuming from the checkpoint before, {} (step {}, t = {:.6e} s)",
                        path.display(),
                        header.step,
                        header.time
                    );
                }
                let n = sim.len();
                let mut dec = Decoder::new(payload);
                sim.transfer(&mut dec);
                ctr.transfer(&mut dec);
                walls.transfer(&mut dec);
                let problem = match (&dec.error, dec.remaining()) {
                    (Some(e), _) => Some(e.clone()),
                    (None, r) if r > 0 => Some(format!("{r} bytes are left over")),
                    _ if sim.len() != n || sim.sph.rates.acc.len() != n => Some(format!(
                        "it holds {} particles, the scenario makes {n}",
                        sim.len()
                    )),
                    _ => None,
                };
                if let Some(p) = problem {
                    return Err(RunError::Refused(format!(
                        "cannot resume from {}: its checksum is right but its contents do not fit this program ({p})",
                        path.display()
                    )));
                }
                return Ok((path.clone(), header.time));
            }
            Err(Refusal::Corrupt(why)) => {
                eprintln!(
                    "warning: checkpoint {} is corrupt ({why}); trying the one before",
                    path.display()
                );
                corrupt.push(format!("{}: {why}", path.display()));
            }
            Err(other) => {
                return Err(RunError::Refused(format!(
                    "cannot resume from {}: it is a checkpoint {other}",
                    path.display()
                )))
            }
        }
    }
    Err(RunError::Refused(format!(
        "cannot resume: every checkpoint is corrupt ({})",
        corrupt.join("; ")
    )))
}

fn run_dim<const D: usize>(
    loaded: &Loaded,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunSummary, RunError> {
    let sc = &loaded.scenario;
    let mut sim = Simulation::<D>::new(loaded)?;
    let probes = resolve_probes(loaded, &sim)?;
    // Everything is validated: only now touch the output directory.
    let dir = opts
        .output
        .clone()
        .unwrap_or_else(|| sc.output.directory.clone());
    let io_ctx = |e: std::io::Error, what: &Path| {
        std::io::Error::new(e.kind(), format!("{}: {e}", what.display()))
    };
    let echo = crate::scenario::to_toml(sc);
    let hash = checkpoint::scenario_hash(sc);
    let echo_path = dir.join("scenario.toml");
    if !opts.resume && !opts.force {
        if let Ok(old) = std::fs::read_to_string(&echo_path) {
            if old != echo {
                return Err(RunError::Refused(format!(
                    "{} holds the outputs of another scenario (its scenario.toml differs from this one's); \
                     pass --force to overwrite them, --resume to continue that run, or choose another --output",
                    dir.display()
                )));
            }
        }
    }
    std::fs::create_dir_all(dir.join("snapshots")).map_err(|e| io_ctx(e, &dir))?;
    if !sc.profiles.is_empty() {
        std::fs::create_dir_all(dir.join("profiles")).map_err(|e| io_ctx(e, &dir))?;
    }
    if !opts.resume {
        remove_snapshots_from(&dir.join("snapshots"), 0)
            .map_err(|e| io_ctx(e, &dir.join("snapshots")))?;
        // A fresh run's checkpoints must not mix with an earlier run's.
        for old in checkpoint::list(&dir)? {
            std::fs::remove_file(&old).map_err(|e| io_ctx(e, &old))?;
        }
        output::write_atomic(&echo_path, echo.as_bytes())?;
    }

    let any_point_probe = probes.iter().any(|p| p.follow == Follow::Point);
    let mut history_header: Vec<String> = [
        "time",
        "dt",
        "kinetic_energy",
        "internal_energy",
        "elastic_energy",
        "contact_work",
        "total_energy",
        "energy_error",
        "max_pressure",
        "min_pressure",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for k in ["x", "y", "z"].iter().take(D) {
        history_header.push(format!("momentum_{k}"));
    }
    let mut probe_header = vec!["time".to_string()];
    for (pr, spec) in probes.iter().zip(&sc.probes) {
        for &f in &pr.fields {
            probe_header.extend(sampling::column_names(&format!("{}.", spec.name), f, D));
        }
    }

    // The reference energies are those of t = 0, also for a resumed run.
    let e0 = sim.energies();
    let total0 = e0.total();
    let ke0 = if e0.kinetic > 0.0 { e0.kinetic } else { 1.0 };
    let dt0 = sim.dt_stable;
    let end = sc.time.end;
    let out_every = sc.time.output_every;
    let mut ctr = Counters {
        output_index: 1,
        next_output: out_every,
        next_history: sc.time.history_every.unwrap_or(0.0),
        extremes: [f64::NEG_INFINITY, 0.0, f64::INFINITY, 0.0],
        energy_error: 0.0,
        snapshot_times: Vec::new(),
        profile_rows: vec![Vec::new(); sc.profiles.len()],
        probe_series: vec![Vec::new(); probe_header.len()],
    };

    let mut walls_rec = crate::contact::record::WallRecorder::open(&dir, &sim, opts.resume)?;
    let (mut history, mut probe_csv, resumed_from) = if opts.resume {
        let (from, t) = restore(&dir, &hash, &mut sim, &mut ctr, &mut walls_rec)?;
        walls_rec.truncate_after(t)?;
        let mut history = CsvWriter::append(&dir.join("history.csv"), &history_header)?;
        history.truncate_after(t)?;
        let probe_csv = if probes.is_empty() {
            None
        } else {
            let mut c = CsvWriter::append(&dir.join("probes.csv"), &probe_header)?;
            c.truncate_after(t)?;
            Some(c)
        };
        remove_snapshots_from(&dir.join("snapshots"), ctr.snapshot_times.len())
            .map_err(|e| io_ctx(e, &dir.join("snapshots")))?;
        (history, probe_csv, Some(from))
    } else {
        (
            CsvWriter::create(&dir.join("history.csv"), &history_header)?,
            if probes.is_empty() {
                None
            } else {
                Some(CsvWriter::create(&dir.join("probes.csv"), &probe_header)?)
            },
            None,
        )
    };
    if let Some(from) = &resumed_from {
        eprintln!(
            "resuming from {} at step {}, t = {:.6e} s",
            from.display(),
            sim.steps,
            sim.time
        );
    }

    // Records a history row (and probe row) at the current state.
    let record = |sim: &Simulation<D>,
                  dt: f64,
                  ctr: &mut Counters,
                  history: &mut CsvWriter,
                  probe_csv: &mut Option<CsvWriter>|
     -> std::io::Result<f64> {
        let en = sim.energies();
        let (pmax, _, pmin, _) = diagnostics::pressure_extremes(&sim.sph.particles);
        if pmax > ctr.extremes[0] {
            ctr.extremes[0] = pmax;
            ctr.extremes[1] = sim.time;
        }
        if pmin < ctr.extremes[2] {
            ctr.extremes[2] = pmin;
            ctr.extremes[3] = sim.time;
        }
        let err = (en.total() - total0) / ke0;
        let mut row = vec![
            sim.time,
            dt,
            en.kinetic,
            en.internal,
            en.elastic,
            en.contact_work,
            en.total(),
            err,
            pmax,
            pmin,
        ];
        row.extend_from_slice(&diagnostics::momentum(&sim.sph.particles));
        history.row(&row)?;
        if let Some(csv) = probe_csv {
            let grid = if any_point_probe {
                Some(interpolation_grid(sim))
            } else {
                None
            };
            let mut prow = vec![sim.time];
            sample_probes(sim, &probes, grid.as_ref(), &mut prow);
            csv.row(&prow)?;
            for (s, v) in ctr.probe_series.iter_mut().zip(prow) {
                s.push(v);
            }
        }
        Ok(err)
    };

    let snapshot_and_profiles = |sim: &Simulation<D>, ctr: &mut Counters| -> std::io::Result<()> {
        let index = ctr.snapshot_times.len();
        write_snapshot(
            &dir.join(snapshot_name(index)),
            sim,
            &sc.output.snapshot_fields,
        )?;
        ctr.snapshot_times.push(sim.time);
        output::write_pvd(&dir.join("snapshots.pvd"), &ctr.snapshots())?;
        if sc.profiles.is_empty() {
            return Ok(());
        }
        let grid = interpolation_grid(sim);
        for (k, prof) in sc.profiles.iter().enumerate() {
            let from: [f64; D] = std::array::from_fn(|d| prof.from[d]);
            let to: [f64; D] = std::array::from_fn(|d| prof.to[d]);
            let len = (0..D)
                .map(|d| (to[d] - from[d]).powi(2))
                .sum::<f64>()
                .sqrt();
            for q in 0..prof.points {
                let f = q as f64 / (prof.points - 1) as f64;
                let x: [f64; D] = std::array::from_fn(|d| from[d] + f * (to[d] - from[d]));
                let mut row = vec![sim.time, f * len];
                row.extend_from_slice(&x);
                sampling::interpolate(
                    &sim.sph.particles,
                    &grid,
                    &sim.sph.params.kernel,
                    &x,
                    &prof.fields,
                    &mut row,
                );
                ctr.profile_rows[k].push(row);
            }
            let mut header = vec!["time".to_string(), "s".to_string()];
            header.extend(["x", "y", "z"].iter().take(D).map(|s| s.to_string()));
            for &f in &prof.fields {
                header.extend(sampling::column_names("", f, D));
            }
            output::write_csv_atomic(
                &dir.join(format!("profiles/{}.csv", prof.name)),
                &header,
                ctr.profile_rows[k].iter().cloned(),
            )?;
        }
        Ok(())
    };

    // A checkpoint of the current state: the per-step files are synced first, so what
    // the checkpoint says was written is on the disk.
    let mut enc = Encoder::default();
    let mut save = |sim: &mut Simulation<D>,
                    ctr: &mut Counters,
                    walls_rec: &mut crate::contact::record::WallRecorder,
                    history: &mut CsvWriter,
                    probe_csv: &mut Option<CsvWriter>|
     -> std::io::Result<PathBuf> {
        history.sync()?;
        if let Some(c) = probe_csv.as_mut() {
            c.sync()?;
        }
        walls_rec.sync()?;
        encode_state(&mut enc, sim, ctr, walls_rec);
        checkpoint::write(&dir, &header_of(sim, hash), &enc.buf)
    };

    // The stage clocks count the time loop only, as `wall_seconds` does.
    sim.stage_times = crate::timing::StageTimes::default();
    let start = Instant::now();
    let mut out_clock = crate::timing::Lap::start();
    if resumed_from.is_none() {
        record(&sim, 0.0, &mut ctr, &mut history, &mut probe_csv)?;
        snapshot_and_profiles(&sim, &mut ctr)?;
        walls_rec.step(&sim)?;
        walls_rec.snapshot(&sim)?;
        save(
            &mut sim,
            &mut ctr,
            &mut walls_rec,
            &mut history,
            &mut probe_csv,
        )?;
    }
    sim.stage_times.output += out_clock.lap();

    let checkpoint_every = opts.checkpoint_every.unwrap_or(600.0);
    let mut last_checkpoint = Instant::now();
    // A good state, kept so that an instability can write it: the simulation, the run's
    // counters and the walls' records at the start of a step, taken every GOOD_EVERY steps
    // (a copy of the whole state each step cost 5% of a 3D run). One buffer, reused.
    let mut good = Encoder::default();
    let mut good_step = sim.steps + 1;
    let mut steps_here = 0u64;
    let tiny = 1e-12 * end;
    while sim.time < end - tiny {
        let mut dt = sim.dt_stable;
        // Land exactly on snapshot times and on the end time.
        let target = ctr.next_output.min(end);
        let mut lands = false;
        if sim.time + dt > target - tiny {
            dt = target - sim.time;
            lands = true;
        } else if sim.time + 2.0 * dt > target {
            // Split the remainder into two equal steps rather than a tiny last one.
            dt = 0.5 * (target - sim.time);
        }
        if steps_here.is_multiple_of(GOOD_EVERY) {
            encode_state(&mut good, &mut sim, &mut ctr, &mut walls_rec);
            // The state after `steps` steps is the start of the next one.
            good_step = sim.steps + 1;
            if good.buf.capacity() > good.buf.len() + good.buf.len() / 16 {
                // The buffer grew by doubling: give back the slack (up to half of it), which
                // would otherwise cost as much memory per particle as the copy itself.
                good.buf.shrink_to_fit();
            }
        }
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
            let body = sc.bodies[detail.body].name.clone();
            let step = sim.steps;
            let time = sim.time;
            history.flush()?;
            // Keep the evidence: the last good state as a snapshot and a checkpoint, in
            // `unstable/` (not in the series, and not a checkpoint --resume would pick).
            let mut dec = Decoder::new(&good.buf);
            sim.transfer(&mut dec);
            let last_good = if dec.error.is_none() {
                let folder = dir.join("unstable");
                std::fs::create_dir_all(&folder).map_err(|e| io_ctx(e, &folder))?;
                let snap = folder.join("last_good.vtu");
                write_snapshot(&snap, &sim, &sc.output.snapshot_fields)?;
                // The buffer holds the counters and the walls' records after the
                // simulation: it is the payload of a checkpoint as it stands.
                let ckpt = folder.join("last_good.ckpt");
                output::write_atomic(
                    &ckpt,
                    &checkpoint::encode_file(&header_of(&sim, hash), &good.buf),
                )?;
                Some((snap, ckpt))
            } else {
                None
            };
            return Err(RunError::Unstable {
                step,
                time,
                body,
                detail,
                good_step,
                last_good,
            });
        }
        steps_here += 1;
        if lands {
            // Snapshot times are exact multiples of output_every, without round-off.
            sim.time = target;
        }
        out_clock.lap();
        walls_rec.step(&sim)?;
        let at_output = sim.time >= ctr.next_output - tiny || sim.time >= end - tiny;
        let due_history = match sc.time.history_every {
            None => true,
            Some(h) => {
                if sim.time >= ctr.next_history - tiny {
                    while ctr.next_history <= sim.time + tiny {
                        ctr.next_history += h;
                    }
                    true
                } else {
                    false
                }
            }
        };
        if due_history || at_output {
            ctr.energy_error = record(&sim, dt, &mut ctr, &mut history, &mut probe_csv)?;
        }
        if at_output {
            snapshot_and_profiles(&sim, &mut ctr)?;
            walls_rec.snapshot(&sim)?;
            while ctr.next_output <= sim.time + tiny {
                ctr.output_index += 1;
                ctr.next_output = ctr.output_index as f64 * out_every;
            }
        }
        let signal = opts
            .interrupt
            .as_ref()
            .map_or(0, |s| s.load(Ordering::SeqCst));
        let stop = signal != 0 || opts.stop_after_steps == Some(steps_here);
        if at_output || stop || last_checkpoint.elapsed().as_secs_f64() >= checkpoint_every {
            let path = save(
                &mut sim,
                &mut ctr,
                &mut walls_rec,
                &mut history,
                &mut probe_csv,
            )?;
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
    history.flush()?;
    if let Some(c) = probe_csv.as_mut() {
        c.flush()?;
    }
    sim.stage_times.output += out_clock.lap();
    let wall = start.elapsed().as_secs_f64();
    let n = sim.len();
    let pss = if wall > 0.0 {
        n as f64 * sim.steps as f64 / wall
    } else {
        0.0
    };
    let mean_nb = sim.sph.mean_neighbours();
    let mut metrics = BTreeMap::new();
    // Plateaus of every probe column (pressure, velocity components, ...).
    let times = &ctr.probe_series[0];
    for (c, name) in probe_header.iter().enumerate().skip(1) {
        if let Some(pl) = longest_plateau(times, &ctr.probe_series[c], 0.005, 5) {
            metrics.insert(format!("probe.{name}.plateau"), pl.value);
            metrics.insert(format!("probe.{name}.plateau_start"), pl.start);
            metrics.insert(format!("probe.{name}.plateau_end"), pl.end);
        }
    }
    // Free-surface (VISAR) figures: the first plateau of a velocity trace (the elastic
    // precursor) and, for a particle of a material with strength, the HEL from it as seed
    // 001 computes it: sigma_HEL = rho0 C_L v_HEL / 2, C_L^2 = c0^2 + (4/3) G / rho0.
    let mut col = 1;
    for (pr, spec) in probes.iter().zip(&sc.probes) {
        for &f in &pr.fields {
            let names = sampling::column_names(&format!("{}.", spec.name), f, D);
            for (k, name) in names.iter().enumerate() {
                let is_vx =
                    matches!(f, Field::Velocity if k == 0) || f == Field::VelocityComponent(0);
                if is_vx {
                    let main = longest_plateau(times, &ctr.probe_series[col + k], 0.005, 5);
                    let first = diagnostics::plateau::first_plateau(
                        times,
                        &ctr.probe_series[col + k],
                        0.01,
                        30,
                    );
                    if let (Some(first), Some(main)) = (first, main) {
                        if first.value.abs() < 0.95 * main.value.abs() {
                            metrics.insert(format!("probe.{name}.first_plateau"), first.value);
                            metrics
                                .insert(format!("probe.{name}.first_plateau_start"), first.start);
                            metrics.insert(format!("probe.{name}.first_plateau_end"), first.end);
                            let mat = &sim.sph.materials[sim.sph.particles.material[pr.particle] as usize];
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
    let mut wall_radial = BTreeMap::new();
    walls_rec.finish(&sim, &mut metrics, &mut wall_radial)?;
    if sim.sph.sound_speed_floor_hits > 0 {
        metrics.insert(
            "sound_speed_floor_hits".into(),
            sim.sph.sound_speed_floor_hits as f64,
        );
    }
    let summary = RunSummary {
        output_directory: dir.clone(),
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
    };
    output::write_json_atomic(&dir.join("summary.json"), &summary_json(sc, &summary))?;
    Ok(summary)
}

fn summary_json(sc: &crate::scenario::Scenario, s: &RunSummary) -> serde_json::Value {
    let metrics: serde_json::Map<String, serde_json::Value> = s
        .metrics
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::json!(v)))
        .collect();
    serde_json::json!({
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
    })
}
