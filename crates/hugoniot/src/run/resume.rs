//! What a checkpoint of a run holds, and resuming from one: the payload is the
//! simulation's state, then the run's counters, then the walls' records (in this order,
//! see `encode_state`). Also the last good state an instability leaves behind.

use super::outputs::write_snapshot;
use super::RunError;
use crate::checkpoint::{self, Codec, Decoder, Encoder, Refusal};
use crate::contact::record::WallRecorder;
use crate::output;
use crate::scenario::Scenario;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};

/// The run's bookkeeping beyond the simulation state (checkpointed with it).
#[derive(Debug, Default)]
pub(super) struct Counters {
    pub output_index: u64,
    pub next_output: f64,
    pub next_history: f64,
    /// (max pressure, its time, min pressure, its time).
    pub extremes: [f64; 4],
    pub energy_error: f64,
    /// Time of each snapshot written; snapshot k is `snapshots/{k:06}.vtu`.
    pub snapshot_times: Vec<f64>,
    pub profile_rows: Vec<Vec<Vec<f64>>>,
    pub probe_series: Vec<Vec<f64>>,
}

impl Counters {
    /// The counters at t = 0, with `probe_columns` columns of probe series.
    pub fn new(sc: &Scenario, probe_columns: usize) -> Self {
        Counters {
            output_index: 1,
            next_output: sc.time.output_every,
            next_history: sc.time.history_every.unwrap_or(0.0),
            extremes: [f64::NEG_INFINITY, 0.0, f64::INFINITY, 0.0],
            energy_error: 0.0,
            snapshot_times: Vec::new(),
            profile_rows: vec![Vec::new(); sc.profiles.len()],
            probe_series: vec![Vec::new(); probe_columns],
        }
    }

    pub fn transfer(&mut self, c: &mut impl Codec) {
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

    /// Whether a history row is due at `time` (every step without `history_every`); moves
    /// `next_history` past `time` when it is.
    pub fn history_due(&mut self, time: f64, every: Option<f64>, tiny: f64) -> bool {
        match every {
            None => true,
            Some(h) => {
                if time >= self.next_history - tiny {
                    while self.next_history <= time + tiny {
                        self.next_history += h;
                    }
                    true
                } else {
                    false
                }
            }
        }
    }

    /// After the snapshot at `time`: the next snapshot time, an exact multiple of
    /// `out_every` past `time`.
    pub fn advance_output(&mut self, time: f64, out_every: f64, tiny: f64) {
        while self.next_output <= time + tiny {
            self.output_index += 1;
            self.next_output = self.output_index as f64 * out_every;
        }
    }
}

/// The payload of a checkpoint: the simulation, then the run's counters, then the walls'
/// accumulators.
pub(super) fn encode_state<const D: usize>(
    enc: &mut Encoder,
    sim: &mut Simulation<D>,
    ctr: &mut Counters,
    walls: &mut WallRecorder,
) {
    enc.buf.clear();
    sim.transfer(enc);
    ctr.transfer(enc);
    walls.transfer(enc);
}

pub(super) fn header_of<const D: usize>(sim: &Simulation<D>, hash: [u8; 32]) -> checkpoint::Header {
    checkpoint::Header {
        format_version: checkpoint::FORMAT_VERSION,
        program_version: env!("CARGO_PKG_VERSION").into(),
        dimension: D as u32,
        scenario_hash: hash,
        step: sim.steps,
        time: sim.time,
    }
}

/// Restore the newest valid checkpoint of `dir` into `sim`, `ctr` and `walls`. A corrupt
/// newest one falls back to the one before (with a warning on stderr); another version or
/// another scenario is refused.
pub(super) fn restore<const D: usize>(
    dir: &Path,
    hash: &[u8; 32],
    sim: &mut Simulation<D>,
    ctr: &mut Counters,
    walls: &mut WallRecorder,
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

/// Steps between two copies of the last good state (see `LastGood`).
const GOOD_EVERY: u64 = 10;

/// A good state, kept so that an instability can write it: the simulation, the run's
/// counters and the walls' records at the start of a step, taken every `GOOD_EVERY` steps
/// (a copy of the whole state each step cost 5% of a 3D run). One buffer, reused.
pub(super) struct LastGood {
    good: Encoder,
    /// The step at whose start the state was taken.
    pub step: u64,
}

impl LastGood {
    pub fn new<const D: usize>(sim: &Simulation<D>) -> Self {
        LastGood {
            good: Encoder::default(),
            step: sim.steps + 1,
        }
    }

    /// Before the step taken after `steps_here` steps of this invocation: keep the state
    /// when it is due.
    pub fn keep<const D: usize>(
        &mut self,
        steps_here: u64,
        sim: &mut Simulation<D>,
        ctr: &mut Counters,
        walls: &mut WallRecorder,
    ) {
        if steps_here.is_multiple_of(GOOD_EVERY) {
            encode_state(&mut self.good, sim, ctr, walls);
            // The state after `steps` steps is the start of the next one.
            self.step = sim.steps + 1;
            let buf = &mut self.good.buf;
            if buf.capacity() > buf.len() + buf.len() / 16 {
                // The buffer grew by doubling: give back the slack (up to half of it), which
                // would otherwise cost as much memory per particle as the copy itself.
                buf.shrink_to_fit();
            }
        }
    }

    /// Keep the evidence: the last good state as a snapshot and a checkpoint, in
    /// `unstable/` (not in the series, and not a checkpoint --resume would pick). `sim` is
    /// overwritten with the good state. None if the kept state cannot be read back.
    pub fn write<const D: usize>(
        &self,
        dir: &Path,
        sim: &mut Simulation<D>,
        sc: &Scenario,
        hash: [u8; 32],
    ) -> std::io::Result<Option<(PathBuf, PathBuf)>> {
        let mut dec = Decoder::new(&self.good.buf);
        sim.transfer(&mut dec);
        if dec.error.is_some() {
            return Ok(None);
        }
        let folder = dir.join("unstable");
        std::fs::create_dir_all(&folder).map_err(|e| output::with_path(&folder, e))?;
        let snap = folder.join("last_good.vtu");
        write_snapshot(&snap, sim, &sc.output.snapshot_fields)?;
        // The buffer holds the counters and the walls' records after the simulation: it is
        // the payload of a checkpoint as it stands.
        let ckpt = folder.join("last_good.ckpt");
        output::write_atomic(
            &ckpt,
            &checkpoint::encode_file(&header_of(sim, hash), &self.good.buf),
        )?;
        Ok(Some((snap, ckpt)))
    }
}
