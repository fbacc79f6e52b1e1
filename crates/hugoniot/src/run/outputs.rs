//! The files a run writes (docs/scenario.md "What a run writes"): the output folder and its
//! scenario echo, `history.csv`, `probes.csv`, the snapshots and their `snapshots.pvd`, the
//! profiles, the walls' records (`contact::record`) and the checkpoints.

use super::resume::{encode_state, header_of, Counters};
use super::{RunError, RunOptions};
use crate::checkpoint::{self, Encoder};
use crate::contact::record::WallRecorder;
use crate::diagnostics::probes::{self, ProbeState};
use crate::diagnostics::{self, sampling};
use crate::math::to3;
use crate::output::{self, with_path, CsvWriter, VtuData, VtuField};
use crate::scenario::{Field, Follow, Scenario};
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};

/// Make the output folder ready (everything is validated by now): refuse a folder that
/// holds another scenario's run (unless forced or resuming), create `snapshots/` (and
/// `profiles/`), and for a fresh run clear the earlier snapshots and checkpoints and write
/// the scenario echo.
pub(super) fn prepare_folder(dir: &Path, sc: &Scenario, opts: &RunOptions) -> Result<(), RunError> {
    let echo = crate::scenario::to_toml(sc);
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
    std::fs::create_dir_all(dir.join("snapshots")).map_err(|e| with_path(dir, e))?;
    if !sc.profiles.is_empty() {
        std::fs::create_dir_all(dir.join("profiles")).map_err(|e| with_path(dir, e))?;
    }
    let views = dir.join("views");
    if !sc.output.views.is_empty() {
        std::fs::create_dir_all(&views).map_err(|e| with_path(dir, e))?;
    }
    if !opts.resume {
        // A fresh run's views replace an earlier run's.
        if let Ok(entries) = std::fs::read_dir(&views) {
            for path in entries.flatten().map(|e| e.path()) {
                if path.extension().is_some_and(|x| x == "json") {
                    std::fs::remove_file(&path).map_err(|e| with_path(&path, e))?;
                }
            }
        }
        remove_snapshots_from(&dir.join("snapshots"), 0)
            .map_err(|e| with_path(&dir.join("snapshots"), e))?;
        // A fresh run's checkpoints must not mix with an earlier run's.
        for old in checkpoint::list(dir)? {
            std::fs::remove_file(&old).map_err(|e| with_path(&old, e))?;
        }
        output::write_atomic(&echo_path, echo.as_bytes())?;
    }
    Ok(())
}

/// The columns of `history.csv` (with `fe`, the finite-element bodies' own columns after
/// the momentum, which then includes their nodes').
fn history_header(dimension: usize, fe: bool) -> Vec<String> {
    let mut header: Vec<String> = [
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
    for k in ["x", "y", "z"].iter().take(dimension) {
        header.push(format!("momentum_{k}"));
    }
    if fe {
        for c in [
            "fe_kinetic_energy",
            "fe_internal_energy",
            "hourglass_energy",
            "fe_max_von_mises",
            "fe_failed_elements",
        ] {
            header.push(c.to_string());
        }
    }
    header
}

/// Remove the `NNNNNN.vtu` snapshots from index `keep` on (all of them with 0), so the
/// folder holds only this run's series (other files are left alone).
fn remove_snapshots_from(dir: &Path, keep: usize) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(stem) = name.strip_suffix(".vtu") {
            // (A finite-element body's `fe_BODY_NNNNNN.vtu` too.)
            let stem = if stem.starts_with("fe_") {
                stem.rsplit('_').next().unwrap_or("")
            } else {
                stem
            };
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

fn snapshot_name(index: usize) -> String {
    format!("snapshots/{index:06}.vtu")
}

/// A VTU snapshot of the particles with `fields`.
pub(super) fn write_snapshot<const D: usize>(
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

/// The energies every history row is measured against: those of t = 0, also for a
/// resumed run.
#[derive(Debug, Clone, Copy)]
pub(super) struct Reference {
    total: f64,
    /// The kinetic energy at t = 0 (1 if there is none).
    kinetic: f64,
}

impl Reference {
    pub fn of<const D: usize>(sim: &Simulation<D>) -> Self {
        let e0 = sim.energies();
        Reference {
            total: e0.total(),
            kinetic: if e0.kinetic > 0.0 { e0.kinetic } else { 1.0 },
        }
    }
}

/// The open per-step files of a run and what they need.
pub(super) struct Outputs<'a, const D: usize> {
    dir: PathBuf,
    sc: &'a Scenario,
    hash: [u8; 32],
    reference: Reference,
    pub probes: Vec<ProbeState<D>>,
    pub probe_header: Vec<String>,
    history: CsvWriter,
    probe_csv: Option<CsvWriter>,
    pub walls: WallRecorder,
    /// The checkpoint buffer, reused.
    enc: Encoder,
}

impl<'a, const D: usize> Outputs<'a, D> {
    /// Open the files of a fresh run, or (`resumed`: the time of the checkpoint resumed
    /// from) continue those of the run resumed, dropping what was written after the
    /// checkpoint. `walls` is open already (`restore` fills it).
    #[allow(clippy::too_many_arguments)]
    pub fn open(
        dir: &Path,
        sc: &'a Scenario,
        hash: [u8; 32],
        reference: Reference,
        probes: Vec<ProbeState<D>>,
        probe_header: Vec<String>,
        mut walls: WallRecorder,
        resumed: Option<(f64, &Counters)>,
    ) -> Result<Self, RunError> {
        let fe = sc
            .bodies
            .iter()
            .any(|b| matches!(b.discretization, crate::scenario::Discretization::FeHex(_)));
        let history_header = history_header(D, fe);
        let (history, probe_csv) = if let Some((t, ctr)) = resumed {
            walls.truncate_after(t)?;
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
                .map_err(|e| with_path(&dir.join("snapshots"), e))?;
            (history, probe_csv)
        } else {
            (
                CsvWriter::create(&dir.join("history.csv"), &history_header)?,
                if probes.is_empty() {
                    None
                } else {
                    Some(CsvWriter::create(&dir.join("probes.csv"), &probe_header)?)
                },
            )
        };
        Ok(Outputs {
            dir: dir.to_path_buf(),
            sc,
            hash,
            reference,
            probes,
            probe_header,
            history,
            probe_csv,
            walls,
            enc: Encoder::default(),
        })
    }

    /// A history row (and a probe row) at the current state, the step `dt` that led to
    /// it; returns the energy error.
    pub fn record(
        &mut self,
        sim: &Simulation<D>,
        dt: f64,
        ctr: &mut Counters,
    ) -> std::io::Result<f64> {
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
        let err = (en.total() - self.reference.total) / self.reference.kinetic;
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
        let mut momentum = diagnostics::momentum(&sim.sph.particles);
        if !sim.fe.is_empty() {
            for b in &sim.fe {
                for (v, m) in b.v.iter().zip(&b.mass) {
                    for (k, p) in momentum.iter_mut().enumerate() {
                        *p += m * v[k];
                    }
                }
            }
        }
        row.extend_from_slice(&momentum);
        if !sim.fe.is_empty() {
            let fe = &sim.fe;
            row.push(fe.iter().map(|b| b.kinetic_energy()).sum());
            row.push(fe.iter().map(|b| b.internal_energy()).sum());
            row.push(fe.iter().map(|b| b.hourglass_energy).sum());
            row.push(
                fe.iter()
                    .flat_map(|b| {
                        b.elements
                            .iter()
                            .filter(|e| e.alive())
                            .map(|e| e.von_mises())
                    })
                    .fold(0.0, f64::max),
            );
            row.push(fe.iter().map(|b| b.failed() as f64).sum());
        }
        self.history.row(&row)?;
        if let Some(csv) = &mut self.probe_csv {
            let grid = if self.probes.iter().any(|p| p.follow == Follow::Point) {
                Some(probes::interpolation_grid(sim))
            } else {
                None
            };
            let mut prow = vec![sim.time];
            probes::sample(sim, &self.probes, grid.as_ref(), &mut prow);
            csv.row(&prow)?;
            for (s, v) in ctr.probe_series.iter_mut().zip(prow) {
                s.push(v);
            }
        }
        Ok(err)
    }

    /// The next snapshot (and `snapshots.pvd`) and the profiles along their lines.
    pub fn snapshot(&mut self, sim: &Simulation<D>, ctr: &mut Counters) -> std::io::Result<()> {
        let (sc, dir) = (self.sc, &self.dir);
        let index = ctr.snapshot_times.len();
        write_snapshot(
            &dir.join(snapshot_name(index)),
            sim,
            &sc.output.snapshot_fields,
        )?;
        ctr.snapshot_times.push(sim.time);
        let series: Vec<(f64, String)> = ctr
            .snapshot_times
            .iter()
            .enumerate()
            .map(|(k, &t)| (t, snapshot_name(k)))
            .collect();
        output::write_pvd(&dir.join("snapshots.pvd"), &series)?;
        for b in &sim.fe {
            let name = |k: usize| format!("snapshots/fe_{}_{k:06}.vtu", b.name);
            crate::fe::output::write_snapshot(&dir.join(name(index)), b, sim.time)?;
            let series: Vec<(f64, String)> = ctr
                .snapshot_times
                .iter()
                .enumerate()
                .map(|(k, &t)| (t, name(k)))
                .collect();
            output::write_pvd(&dir.join(format!("fe_{}.pvd", b.name)), &series)?;
        }
        if sc.profiles.is_empty() {
            return Ok(());
        }
        let grid = probes::interpolation_grid(sim);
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
    }

    /// A checkpoint of the current state: the per-step files are synced first, so what
    /// the checkpoint says was written is on the disk.
    pub fn checkpoint(
        &mut self,
        sim: &mut Simulation<D>,
        ctr: &mut Counters,
    ) -> std::io::Result<PathBuf> {
        self.history.sync()?;
        if let Some(c) = self.probe_csv.as_mut() {
            c.sync()?;
        }
        self.walls.sync()?;
        encode_state(&mut self.enc, sim, ctr, &mut self.walls);
        checkpoint::write(&self.dir, &header_of(sim, self.hash), &self.enc.buf)
    }

    /// Flush `history.csv` (before an unstable run stops).
    pub fn flush_history(&mut self) -> std::io::Result<()> {
        self.history.flush()
    }

    /// Flush the per-step files at the end of the run.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.history.flush()?;
        if let Some(c) = self.probe_csv.as_mut() {
            c.flush()?;
        }
        Ok(())
    }
}
