//! What a run writes for each rigid wall (docs/scenario.md "What a run writes"):
//!
//! - `walls/NAME.csv`, one row per time step: the normal force on the modelled particles and
//!   with the mirror images (the full model's wall), the impulse, and the contact pressure
//!   of the centre gauge cell;
//! - `walls/NAME_map.csv`: every gauge cell's pressure at each snapshot time;
//! - `walls/NAME_radial.csv`: the steady-state pressure of each cell, averaged over
//!   [T/3, 2T/3] (T = projectile length / speed), against the cell's distance from the
//!   wall point, when the run reaches 2T/3;
//! - summary metrics `wall.NAME.*` (see `finish`).

use crate::analytic::hugoniot::LinearHugoniot;
use crate::analytic::wilbeck::WilbeckImpact;
use crate::diagnostics::wall_gauge;
use crate::output::{self, CsvWriter};
use crate::simulation::Simulation;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The projectile a wall sees: the body that starts closest to it.
#[derive(Debug, Clone)]
struct Projectile {
    /// Initial speed towards the wall, m/s.
    speed: f64,
    /// Extent along the wall normal, m.
    length: f64,
    /// Largest distance from the wall point's normal line, m (plus half a spacing).
    radius: f64,
    /// The half-width of the footprint: the smallest, over the in-plane axes, of the
    /// largest |coordinate| (a box's half edge, a cylinder's radius), m.
    half_width: f64,
    /// Wilbeck's release wave speed (linear Us-up materials), m/s.
    release_speed: Option<f64>,
    /// Reference density of its material, kg/m^3.
    density: f64,
    /// Wilbeck's Hugoniot pressure rho0 (c0 + s v) v (linear Us-up materials), Pa.
    p_h: Option<f64>,
}

struct WallRecord {
    name: String,
    csv: CsvWriter,
    map_path: PathBuf,
    map_rows: Vec<Vec<f64>>,
    t: Vec<f64>,
    centre: Vec<f64>,
    /// The artificial-viscosity part of `centre`, Pa.
    centre_viscous: Vec<f64>,
    /// The centre node's pressure (seed 003's reading, `walls`), and its viscous part, Pa.
    node: Vec<f64>,
    node_viscous: Vec<f64>,
    projectile: Option<Projectile>,
    /// [T/3, 2T/3].
    window: Option<(f64, f64)>,
    /// Time integral of each cell's pressure over the window, and the time covered.
    window_sum: Vec<f64>,
    window_time: f64,
    last: Option<(f64, Vec<f64>)>,
    /// The largest pressure any gauge cell has read, Pa, when, s, and in which cell.
    peak: (f64, f64, usize),
}

/// A wall's steady-state radial distribution: (radius m, mean pressure Pa) per gauge cell,
/// sorted by radius.
pub type Radial = Vec<(f64, f64)>;

/// All walls of a run.
pub struct WallRecorder {
    walls: Vec<WallRecord>,
    dir: PathBuf,
}

impl WallRecorder {
    /// Open `walls/*.csv` under `dir` (nothing when the scenario has no walls).
    pub fn new<const D: usize>(dir: &Path, sim: &Simulation<D>) -> std::io::Result<Self> {
        Self::open(dir, sim, false)
    }

    /// As `new`, or for a resumed run (`append`) continuing the per-step files. `sim` must
    /// be the run's state at t = 0 (it sizes the projectile); `transfer` then restores the
    /// accumulators and `truncate_after` drops the rows written after the checkpoint.
    pub fn open<const D: usize>(
        dir: &Path,
        sim: &Simulation<D>,
        append: bool,
    ) -> std::io::Result<Self> {
        let mut walls = Vec::new();
        if !sim.contact.walls.is_empty() {
            std::fs::create_dir_all(dir.join("walls"))?;
        }
        for wall in &sim.contact.walls {
            let header: Vec<String> = [
                "time_s",
                "force_normal_N",
                "force_normal_full_N",
                "impulse_normal_Ns",
                "centre_pressure_Pa",
                "contacts",
                "centre_viscous_pressure_Pa",
                "centre_node_pressure_Pa",
                "centre_node_viscous_pressure_Pa",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            let path = dir.join(format!("walls/{}.csv", wall.name));
            let csv = if append {
                CsvWriter::append(&path, &header)?
            } else {
                CsvWriter::create(&path, &header)?
            };
            let projectile = projectile(sim, wall);
            let window = projectile
                .as_ref()
                .filter(|p| p.speed > 0.0)
                .map(|p| (p.length / p.speed / 3.0, 2.0 * p.length / p.speed / 3.0));
            walls.push(WallRecord {
                name: wall.name.clone(),
                csv,
                map_path: dir.join(format!("walls/{}_map.csv", wall.name)),
                map_rows: Vec::new(),
                t: Vec::new(),
                centre: Vec::new(),
                centre_viscous: Vec::new(),
                node: Vec::new(),
                node_viscous: Vec::new(),
                projectile,
                window,
                window_sum: vec![0.0; wall.gauge.len()],
                window_time: 0.0,
                last: None,
                peak: (0.0, 0.0, 0),
            });
        }
        Ok(WallRecorder {
            walls,
            dir: dir.to_path_buf(),
        })
    }

    /// Write or read the accumulators (checkpoints).
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        for rec in &mut self.walls {
            c.nested(&mut rec.map_rows);
            c.vec(&mut rec.t);
            c.vec(&mut rec.centre);
            c.vec(&mut rec.centre_viscous);
            c.vec(&mut rec.node);
            c.vec(&mut rec.node_viscous);
            c.vec(&mut rec.window_sum);
            c.val(&mut rec.window_time);
            let mut has = rec.last.is_some() as u8;
            c.val(&mut has);
            let (mut t, mut cells) = rec.last.take().unwrap_or((0.0, Vec::new()));
            c.val(&mut t);
            c.vec(&mut cells);
            rec.last = (has != 0).then_some((t, cells));
            c.val(&mut rec.peak.0);
            c.val(&mut rec.peak.1);
            c.usize(&mut rec.peak.2);
        }
    }

    /// Drop the per-step rows after `time` (a resumed run writes them again).
    pub fn truncate_after(&mut self, time: f64) -> std::io::Result<()> {
        for rec in &mut self.walls {
            rec.csv.truncate_after(time)?;
        }
        Ok(())
    }

    /// Force the per-step rows onto the disk (before a checkpoint).
    pub fn sync(&mut self) -> std::io::Result<()> {
        for rec in &mut self.walls {
            rec.csv.sync()?;
        }
        Ok(())
    }

    /// One row per wall at the simulation's current time.
    pub fn step<const D: usize>(&mut self, sim: &Simulation<D>) -> std::io::Result<()> {
        for (w, rec) in self.walls.iter_mut().enumerate() {
            let Some(s) = sim.contact.samples.get(w) else {
                continue;
            };
            let wall = &sim.contact.walls[w];
            let centre = s.cells.get(wall.gauge.centre()).copied().unwrap_or(0.0);
            let impulse = normal_impulse(sim, w);
            rec.csv.row(&[
                sim.time,
                s.force_normal,
                s.force_normal_full,
                impulse,
                centre,
                s.contacts as f64,
                s.centre_viscous,
                s.centre_node,
                s.centre_node_viscous,
            ])?;
            rec.t.push(sim.time);
            rec.centre.push(centre);
            rec.centre_viscous.push(s.centre_viscous);
            rec.node.push(s.centre_node);
            rec.node_viscous.push(s.centre_node_viscous);
            for (c, &p) in s.cells.iter().enumerate() {
                if p > rec.peak.0 {
                    rec.peak = (p, sim.time, c);
                }
            }
            if let (Some((a, b)), Some((t0, c0))) = (rec.window, rec.last.as_ref()) {
                // The part of [t0, t] inside the window, with the trapezoid of the two ends.
                let (lo, hi) = (t0.max(a), sim.time.min(b));
                if hi > lo {
                    let dt = hi - lo;
                    for (acc, (p0, p1)) in rec.window_sum.iter_mut().zip(c0.iter().zip(&s.cells)) {
                        *acc += 0.5 * (p0 + p1) * dt;
                    }
                    rec.window_time += dt;
                }
            }
            // The cells of this row, in the buffer of the last (no allocation a step).
            let (t_last, cells) = rec.last.get_or_insert_with(|| (sim.time, Vec::new()));
            *t_last = sim.time;
            cells.clear();
            cells.extend_from_slice(&s.cells);
        }
        Ok(())
    }

    /// The gauge map at a snapshot time (rewrites `walls/NAME_map.csv` atomically).
    pub fn snapshot<const D: usize>(&mut self, sim: &Simulation<D>) -> std::io::Result<()> {
        for (w, rec) in self.walls.iter_mut().enumerate() {
            let Some(s) = sim.contact.samples.get(w) else {
                continue;
            };
            let g = &sim.contact.walls[w].gauge;
            for (c, &p) in s.cells.iter().enumerate() {
                let (u, v) = g.cell_centre(c);
                rec.map_rows
                    .push(vec![sim.time, u, v, (u * u + v * v).sqrt(), p]);
            }
            rec.csv.flush()?;
            output::write_csv_atomic(&rec.map_path, &map_header(), rec.map_rows.iter().cloned())?;
        }
        Ok(())
    }

    /// Close the files and add the summary metrics:
    /// `wall.NAME.impulse_normal` (N s, modelled particles), `.peak_force_full` (N),
    /// `.peak_pressure` (Pa, the largest any gauge cell read at any step) with
    /// `.peak_pressure_time` (s) and the cell's centre `.peak_pressure_u`, `_w` (m, along the
    /// wall's tangents), `.centre_peak` (Pa) and `.centre_peak_time` (s), `.centre_peak_1mhz` (the centre
    /// pressure low-passed at 1 MHz), and, for a projectile of a linear Us-up material,
    /// `.p_h` (Wilbeck, Pa), `.shock_duration` (s the 1 MHz centre pressure stays above
    /// p_H / 2), `.steady_pressure` (Pa, mean over [T/3, 2T/3]) with `.steady_window_start`
    /// and `.steady_window_end`, `.steady_pressure_viscous` (its artificial-viscosity part),
    /// `.steady_pressure_node` (the centre node's mean, as seed 003 reads its plate) with
    /// `.steady_pressure_node_viscous`, and how steady the centre cell is over the window:
    /// `.steady_first_third` and `.steady_last_third` (Pa, the means of its first and last
    /// thirds) and `.steady_drift` (their difference over the window's mean).
    pub fn finish<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        metrics: &mut BTreeMap<String, f64>,
        radial: &mut BTreeMap<String, Radial>,
    ) -> std::io::Result<()> {
        for (w, rec) in self.walls.iter_mut().enumerate() {
            rec.csv.flush()?;
            let key = |k: &str| format!("wall.{}.{k}", rec.name);
            let wall = &sim.contact.walls[w];
            let impulse = normal_impulse(sim, w);
            metrics.insert(key("impulse_normal"), impulse);
            if let Some((p, t)) = wall_gauge::peak(&rec.t, &rec.centre) {
                metrics.insert(key("centre_peak"), p);
                metrics.insert(key("centre_peak_time"), t);
            }
            if rec.peak.0 > 0.0 {
                let (u, v) = wall.gauge.cell_centre(rec.peak.2);
                metrics.insert(key("peak_pressure"), rec.peak.0);
                metrics.insert(key("peak_pressure_time"), rec.peak.1);
                metrics.insert(key("peak_pressure_u"), u);
                metrics.insert(key("peak_pressure_w"), v);
            }
            let (tf, yf) = wall_gauge::low_pass(&rec.t, &rec.centre, 1.0e6);
            if let Some((p, t)) = wall_gauge::peak(&tf, &yf) {
                metrics.insert(key("centre_peak_1mhz"), p);
                metrics.insert(key("centre_peak_1mhz_time"), t);
            }
            if let Some(pr) = &rec.projectile {
                metrics.insert(key("projectile_speed"), pr.speed);
                metrics.insert(key("projectile_length"), pr.length);
                metrics.insert(key("projectile_radius"), pr.radius);
                metrics.insert(key("projectile_half_width"), pr.half_width);
                // Wilbeck's steady (stagnation) pressure rho0 v^2 / 2.
                metrics.insert(
                    key("steady_pressure_wilbeck"),
                    0.5 * pr.density * pr.speed * pr.speed,
                );
                if let Some(p_h) = pr.p_h {
                    metrics.insert(key("p_h"), p_h);
                    if let Some((a, b)) = wall_gauge::duration_above(&tf, &yf, 0.5 * p_h) {
                        metrics.insert(key("shock_duration"), b - a);
                        metrics.insert(key("shock_start"), a);
                        // The shock plateau: the raw centre pressure averaged from a quarter
                        // of the edge-release time a/v_r after the impact to a/v_r (the
                        // start-up ringing of a flat impact decays over the first part).
                        if let Some(vr) = pr.release_speed {
                            let t_r = pr.half_width / vr;
                            metrics.insert(key("release_time"), t_r);
                            if let Some(m) = wall_gauge::window_mean(
                                &rec.t,
                                &rec.centre,
                                a + 0.25 * t_r,
                                a + t_r,
                            ) {
                                metrics.insert(key("centre_shock_mean"), m);
                            }
                        }
                    }
                }
            }
            if let Some((a, b)) = rec.window {
                if let Some(mean) = wall_gauge::window_mean(&rec.t, &rec.centre, a, b) {
                    metrics.insert(key("steady_pressure"), mean);
                    // The same mean of how much of it is the artificial viscosity of the wall
                    // pairs, and of the centre node (as seed 003 reads its plate) and its part.
                    for (name, series) in [
                        ("steady_pressure_viscous", &rec.centre_viscous),
                        ("steady_pressure_node", &rec.node),
                        ("steady_pressure_node_viscous", &rec.node_viscous),
                    ] {
                        if let Some(v) = wall_gauge::window_mean(&rec.t, series, a, b) {
                            metrics.insert(key(name), v);
                        }
                    }
                    metrics.insert(key("steady_window_start"), a);
                    metrics.insert(key("steady_window_end"), b);
                    // Whether the centre cell is steady over the window: a mean over a
                    // signal that still falls (a nose's transient, the tail's release) is
                    // not a steady pressure.
                    if let Some(d) = wall_gauge::window_drift(&rec.t, &rec.centre, a, b) {
                        metrics.insert(key("steady_first_third"), d.first_third);
                        metrics.insert(key("steady_last_third"), d.last_third);
                        if let Some(r) = d.relative {
                            metrics.insert(key("steady_drift"), r);
                        }
                    }
                    if rec.window_time > 0.0 {
                        let g = &wall.gauge;
                        let mut rows: Vec<Vec<f64>> = rec
                            .window_sum
                            .iter()
                            .enumerate()
                            .map(|(c, s)| {
                                let (u, v) = g.cell_centre(c);
                                vec![(u * u + v * v).sqrt(), u, v, s / rec.window_time]
                            })
                            .collect();
                        rows.sort_by(|x, y| x[0].total_cmp(&y[0]));
                        radial.insert(
                            rec.name.clone(),
                            rows.iter().map(|r| (r[0], r[3])).collect(),
                        );
                        let header: Vec<String> =
                            ["radius_m", "cell_u_m", "cell_w_m", "steady_pressure_Pa"]
                                .iter()
                                .map(|s| s.to_string())
                                .collect();
                        output::write_csv_atomic(
                            &self.dir.join(format!("walls/{}_radial.csv", rec.name)),
                            &header,
                            rows,
                        )?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// The impulse wall `w` gave the modelled particles, along its normal, N s.
fn normal_impulse<const D: usize>(sim: &Simulation<D>, w: usize) -> f64 {
    sim.contact.impulse[w]
        .iter()
        .zip(&sim.contact.walls[w].normal)
        .map(|(a, b)| a * b)
        .sum()
}

fn map_header() -> Vec<String> {
    ["time_s", "cell_u_m", "cell_w_m", "radius_m", "pressure_Pa"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// The body that starts closest to the wall (over the plate), its speed towards the wall
/// and its length along the normal.
fn projectile<const D: usize>(
    sim: &Simulation<D>,
    wall: &crate::contact::walls::Wall<D>,
) -> Option<Projectile> {
    let p = &sim.sph.particles;
    let mut best: Option<(f64, u16)> = None;
    for i in 0..p.len() {
        if !wall.covers(&p.x[i]) {
            continue;
        }
        let d = wall.distance(&p.x[i]);
        if best.is_none_or(|(b, _)| d < b) {
            best = Some((d, p.body[i]));
        }
    }
    let (_, body) = best?;
    let (mut lo, mut hi, mut mom, mut mass) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0);
    let mut material = 0u16;
    let mut dp: f64 = 0.0;
    let mut radius: f64 = 0.0;
    let mut reach = vec![0.0f64; wall.tangents.len()];
    for i in (0..p.len()).filter(|&i| p.body[i] == body) {
        for (t, axis) in wall.tangents.iter().enumerate() {
            let u: f64 = (0..D).map(|k| (p.x[i][k] - wall.point[k]) * axis[k]).sum();
            reach[t] = reach[t].max(u.abs());
        }
        let d = wall.distance(&p.x[i]);
        let r2: f64 = (0..D)
            .map(|k| {
                let x = p.x[i][k] - wall.point[k] - d * wall.normal[k];
                x * x
            })
            .sum();
        radius = radius.max(r2.sqrt());
        lo = lo.min(d);
        hi = hi.max(d);
        let vn: f64 = (0..D).map(|k| p.v[i][k] * wall.normal[k]).sum();
        mom += p.mass[i] * vn;
        mass += p.mass[i];
        material = p.material[i];
        dp = p.h0[i] / sim.sph.params.h_factor;
    }
    let speed = -mom / mass;
    let mat = &sim.sph.materials[material as usize];
    let h = LinearHugoniot::from_material(mat);
    let p_h = h.map(|h| h.pressure(speed));
    let release_speed = h.map(|h| WilbeckImpact::new(&h, speed).release_speed);
    let half_width = reach.iter().cloned().fold(f64::INFINITY, f64::min);
    Some(Projectile {
        speed,
        length: hi - lo + dp,
        radius: radius + 0.5 * dp,
        half_width: if half_width.is_finite() {
            half_width + 0.5 * dp
        } else {
            0.0
        },
        release_speed,
        density: mat.density,
        p_h,
    })
}
