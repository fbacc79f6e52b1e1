//! `hugoniot validate`: run every validation case the code can run (docs/validation.md V1-V6)
//! and compare with the analytic references; seed results (another code's numbers) are
//! shown beside them, never judged.

mod v6;

use anyhow::{anyhow, Context, Result};
use hugoniot::analytic::elastic_plastic::{impedance_match_elastic_plastic, ElasticPlastic};
use hugoniot::analytic::hugoniot::LinearHugoniot;
use hugoniot::analytic::impedance::impedance_match;
use hugoniot::diagnostics::shock::measure_right_running;
use hugoniot::material::library::lookup;
use hugoniot::run::{run, RunOptions, RunSummary};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How a row is judged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Check {
    /// |computed / reference - 1| <= tol.
    Relative(f64),
    /// |computed - reference| <= tol (in the row's unit).
    Absolute(f64),
    /// computed > reference.
    Greater,
    /// computed <= reference (1 + tol): a bound.
    AtMost(f64),
    /// Shown, not judged (seed results and figures without a reference).
    Info,
}

/// One line of the table. Values are in the row's display unit.
#[derive(Debug, Clone)]
pub struct Row {
    pub case: &'static str,
    pub quantity: String,
    pub unit: &'static str,
    pub computed: f64,
    pub reference: Option<f64>,
    pub check: Check,
    /// Seed 000/001's number, side by side.
    pub seed: Option<f64>,
}

impl Row {
    pub fn passed(&self) -> Option<bool> {
        let r = self.reference?;
        let c = self.computed;
        Some(match self.check {
            Check::Relative(t) => c.is_finite() && (c / r - 1.0).abs() <= t,
            Check::Absolute(t) => c.is_finite() && (c - r).abs() <= t,
            Check::Greater => c > r,
            Check::AtMost(t) => c.is_finite() && c <= r * (1.0 + t),
            Check::Info => return None,
        })
    }

    fn error(&self) -> String {
        match (self.reference, self.check) {
            (Some(r), Check::Relative(_)) => format!("{:+.3}%", (self.computed / r - 1.0) * 100.0),
            (Some(r), Check::Absolute(_)) => {
                let d = self.computed - r;
                let num = if d != 0.0 && d.abs() < 1e-3 {
                    format!("{d:+.2e}")
                } else {
                    format!("{d:+.4}")
                };
                format!("{num} {}", self.unit).trim().to_string()
            }
            (Some(r), Check::Greater) => format!("{:+.4} {}", self.computed - r, self.unit),
            (Some(r), Check::AtMost(_)) => format!("{:+.3}%", (self.computed / r - 1.0) * 100.0),
            _ => String::new(),
        }
    }

    fn tolerance(&self) -> String {
        match self.check {
            Check::Relative(t) => format!("{}%", t * 100.0),
            Check::Absolute(t) => format!("{t:.4} {}", self.unit).trim().to_string(),
            Check::Greater => "> reference".into(),
            Check::AtMost(t) if t > 0.0 => format!("<= reference + {}%", t * 100.0),
            Check::AtMost(_) => "<= reference".into(),
            Check::Info => String::new(),
        }
    }
}

/// V1's example writes a snapshot every 0.25 us (for a readable x-t diagram).
const SNAPSHOTS_PER_US: usize = 4;

/// The validation cases, in order.
pub const CASES: &[&str] = &["V1", "V2", "V3", "V4", "V5", "V6"];

fn example(name: &str) -> Result<&'static str> {
    crate::examples::ALL
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| anyhow!("no shipped example `{name}`"))
}

/// How the cases run: the resolution (`--full`) and the pair passes' precision
/// (`--precision`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Settings {
    /// The papers' resolutions.
    pub full: bool,
    /// Every case with `[sph] precision = "mixed"` (`--precision mixed`).
    pub mixed: bool,
}

fn run_case(text: &str, dir: &Path, set: Settings) -> Result<RunSummary> {
    let mut loaded = hugoniot::scenario::parse(text, None).map_err(|e| anyhow!("{e}"))?;
    if set.mixed {
        let sph = &mut loaded.scenario.sph;
        if let Some((key, why)) = hugoniot::physics::mixed::unsupported(sph) {
            return Err(anyhow!(
                "{}: cannot run with --precision mixed: its `sph.{key}`: {why}",
                dir.display()
            ));
        }
        sph.precision = hugoniot::scenario::Precision::Mixed;
    }
    let opts = RunOptions {
        output: Some(dir.to_path_buf()),
        // validate owns its case folders: a rerun with other options replaces them.
        force: true,
        ..Default::default()
    };
    run(&loaded, &opts, &mut |_| {}).map_err(|e| anyhow!("{e}"))
}

/// Column `name` of a CSV file with a header line.
fn csv_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let text = std::fs::read_to_string(path).with_context(|| path.display().to_string())?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .ok_or_else(|| anyhow!("{}: no column `{n}`", path.display()))
        })
        .collect::<Result<_>>()?;
    let mut cols = vec![Vec::new(); names.len()];
    for l in lines {
        let v: Vec<&str> = l.split(',').collect();
        for (c, &i) in idx.iter().enumerate() {
            cols[c].push(v.get(i).and_then(|s| s.parse().ok()).unwrap_or(f64::NAN));
        }
    }
    Ok(cols)
}

/// max_pressure and -min_pressure (largest compression and tension) at the history row
/// nearest `t`.
fn extremes_at(dir: &Path, t: f64) -> Result<(f64, f64)> {
    let c = csv_columns(
        &dir.join("history.csv"),
        &["time", "max_pressure", "min_pressure"],
    )?;
    let k = (0..c[0].len())
        .min_by(|&a, &b| (c[0][a] - t).abs().total_cmp(&(c[0][b] - t).abs()))
        .ok_or_else(|| anyhow!("empty history"))?;
    Ok((c[1][k], -c[2][k]))
}

/// (x, p, v_x) of the particles of body `body` with |y| < core in snapshot `index`.
fn snapshot_axis(dir: &Path, index: usize, body: f64, core: f64) -> Result<Vec<(f64, f64, f64)>> {
    let path = dir.join(format!("snapshots/{index:06}.vtu"));
    let (pts, p) = hugoniot::output::read_vtu_points_and_field(&path, "pressure")?;
    let (_, v) = hugoniot::output::read_vtu_points_and_field(&path, "velocity")?;
    let (_, b) = hugoniot::output::read_vtu_points_and_field(&path, "body")?;
    Ok((0..pts.len())
        .filter(|&i| b[i] == body && pts[i][1].abs() < core)
        .map(|i| (pts[i][0], p[i], v[3 * i]))
        .collect())
}

fn v1(set: Settings, dir: &Path, rows: &mut Vec<Row>) -> Result<()> {
    let dx = if set.full { 1.25e-5 } else { 2.5e-5 };
    let text =
        example("plate_impact_1d")?.replace("spacing = 1.25e-5", &format!("spacing = {dx:e}"));
    run_case(&text, dir, set)?;
    let al = LinearHugoniot {
        rho0: 2785.0,
        c0: 5328.0,
        s: 1.338,
    };
    let m = impedance_match(&al, &al, 1000.0);
    let h = 1.2 * dx;
    // Analytic wave paths for the x-t diagram (mm, us): the target's shock, the contact,
    // the flyer's shock to its rear face and the head of the release from there.
    let t1 = 5e-3 / m.flyer_shock_speed;
    let eos = hugoniot::eos::Eos::MieGruneisen(hugoniot::eos::MieGruneisen {
        c0: 5328.0,
        s: 1.338,
        gamma0: 2.0,
        a: 0.0,
    });
    let c_s = eos
        .evaluate(2785.0, m.target_density, al.energy(m.interface_velocity))
        .sound_speed_sq
        .sqrt();
    let x1 = (1000.0 - m.flyer_shock_speed) * t1;
    let t_end = 8e-6;
    let path = |label: &str, pts: &[(f64, f64)]| crate::plots::Series {
        label: label.into(),
        x: pts.iter().map(|p| p.0 * 1e3).collect(),
        y: pts.iter().map(|p| p.1 * 1e6).collect(),
    };
    let paths = [
        path(
            "shock (Us = 5997 m/s)",
            &[(0.0, 0.0), (m.target_shock_speed * t_end, t_end)],
        ),
        path(
            "contact (u = 500 m/s)",
            &[(0.0, 0.0), (m.interface_velocity * t_end, t_end)],
        ),
        path("flyer shock", &[(0.0, 0.0), (x1, t1)]),
        path(
            "release head (u + c)",
            &[
                (x1, t1),
                (x1 + (m.interface_velocity + c_s) * (t_end - t1), t_end),
            ],
        ),
    ];
    crate::plots::plot_run_with_paths(
        dir,
        &[
            ("target_10mm.pressure: Rankine-Hugoniot".into(), m.pressure),
            ("target_10mm.velocity_x: u".into(), m.interface_velocity),
        ],
        &paths,
    )?;
    for (k, seed) in [(1usize, 8.3389), (5, 8.3369), (8, 8.3369)] {
        let s = measure_right_running(
            &snapshot_axis(dir, k * SNAPSHOTS_PER_US, 1.0, f64::INFINITY)?,
            10.0 * h,
            1e-3,
        )
        .ok_or_else(|| anyhow!("V1: no shock at {k} us"))?;
        let front_ref = m.target_shock_speed * k as f64 * 1e-6;
        rows.push(Row {
            case: "V1",
            quantity: format!("plateau pressure at {k} us"),
            unit: "GPa",
            computed: s.pressure / 1e9,
            reference: Some(m.pressure / 1e9),
            check: Check::Relative(1e-3),
            seed: Some(seed),
        });
        rows.push(Row {
            case: "V1",
            quantity: format!("particle velocity at {k} us"),
            unit: "m/s",
            computed: s.velocity,
            reference: Some(m.interface_velocity),
            check: Check::Relative(1e-3),
            seed: None,
        });
        rows.push(Row {
            case: "V1",
            quantity: format!("shock front at {k} us (tol. 2 h)"),
            unit: "mm",
            computed: s.front * 1e3,
            reference: Some(front_ref * 1e3),
            check: Check::Absolute(2.0 * h * 1e3),
            seed: None,
        });
    }
    Ok(())
}

/// V2 and V3 share their runs; V3 is judged against V2's computed figures.
fn v2_v3(
    set: Settings,
    dirs: (&Path, &Path),
    cases: (bool, bool),
    rows: &mut Vec<Row>,
) -> Result<()> {
    let ep = ElasticPlastic::from_material(&lookup("al2024").ok_or_else(|| anyhow!("no al2024"))?)
        .ok_or_else(|| anyhow!("al2024 has no elastic-plastic Hugoniot"))?;
    let st = ep.two_wave_state(500.0);
    run_case(example("plate_impact_2d")?, dirs.0, set)?;
    crate::plots::plot_run(
        dirs.0,
        &[("axis_10mm.pressure: 1D two-wave state".into(), st.pressure)],
    )?;
    let seeds2 = [
        (1, 8.5855, None),
        (5, 7.3769, Some(2.4343)),
        (10, 6.0416, Some(2.2091)),
        (15, 4.9634, Some(2.9267)),
    ];
    if cases.0 {
        let s = measure_right_running(&snapshot_axis(dirs.0, 1, 1.0, 1e-3)?, 2.5e-3, 4e-3)
            .ok_or_else(|| anyhow!("V2: no shock at 1 us"))?;
        rows.push(Row {
            case: "V2",
            quantity: "axis pressure plateau at 1 us".into(),
            unit: "GPa",
            computed: s.pressure / 1e9,
            reference: Some(st.pressure / 1e9),
            check: Check::Relative(1e-2),
            seed: Some(8.2051),
        });
        for (t, comp, ten) in seeds2 {
            let (c, te) = extremes_at(dirs.0, t as f64 * 1e-6)?;
            rows.push(Row {
                case: "V2",
                quantity: format!("max compression at {t} us"),
                unit: "GPa",
                computed: c / 1e9,
                reference: None,
                check: Check::Info,
                seed: Some(comp),
            });
            rows.push(Row {
                case: "V2",
                quantity: format!("max tension at {t} us"),
                unit: "GPa",
                computed: te / 1e9,
                reference: None,
                check: Check::Info,
                seed: ten,
            });
        }
    }
    if cases.1 {
        run_case(example("plate_impact_2d_hole")?, dirs.1, set)?;
        crate::plots::plot_run(
            dirs.1,
            &[("axis_10mm.pressure: 1D two-wave state".into(), st.pressure)],
        )?;
        // Seed 000 Fig. 10: the largest compression and tension over time, V2 and V3.
        let mut series = Vec::new();
        for (name, d) in [("V2", dirs.0), ("V3", dirs.1)] {
            let c = csv_columns(
                &d.join("history.csv"),
                &["time", "max_pressure", "min_pressure"],
            )?;
            let t: Vec<f64> = c[0].iter().map(|t| t * 1e6).collect();
            series.push(crate::plots::Series {
                label: format!("{name} max compression"),
                x: t.clone(),
                y: c[1].iter().map(|p| p / 1e9).collect(),
            });
            series.push(crate::plots::Series {
                label: format!("{name} max tension"),
                x: t,
                y: c[2].iter().map(|p| -p / 1e9).collect(),
            });
        }
        let out = dirs.0.parent().unwrap_or(dirs.0).join("v2_v3_extremes.png");
        crate::plots::line_chart(
            &out,
            "Largest compression and tension: V2 (no hole) and V3 (hole)",
            "time [us]",
            "pressure [GPa]",
            &series,
            &[],
        )?;
        for t in [1, 5] {
            let (c2, _) = extremes_at(dirs.0, t as f64 * 1e-6)?;
            let (c3, _) = extremes_at(dirs.1, t as f64 * 1e-6)?;
            rows.push(Row {
                case: "V3",
                quantity: format!("max compression at {t} us (reference: V2)"),
                unit: "GPa",
                computed: c3 / 1e9,
                reference: Some(c2 / 1e9),
                check: Check::Relative(1e-3),
                seed: None,
            });
        }
        let (_, t2) = extremes_at(dirs.0, 10e-6)?;
        let (_, t3) = extremes_at(dirs.1, 10e-6)?;
        rows.push(Row {
            case: "V3",
            quantity: "max tension at 10 us exceeds V2's".into(),
            unit: "GPa",
            computed: t3 / 1e9,
            reference: Some(t2 / 1e9),
            check: Check::Greater,
            seed: Some(5.6671),
        });
        for (t, comp, ten) in [(10, 3.1179, 5.6671), (15, 3.1392, 3.1455)] {
            let (c, te) = extremes_at(dirs.1, t as f64 * 1e-6)?;
            rows.push(Row {
                case: "V3",
                quantity: format!("max compression at {t} us"),
                unit: "GPa",
                computed: c / 1e9,
                reference: None,
                check: Check::Info,
                seed: Some(comp),
            });
            rows.push(Row {
                case: "V3",
                quantity: format!("max tension at {t} us"),
                unit: "GPa",
                computed: te / 1e9,
                reference: None,
                check: Check::Info,
                seed: Some(ten),
            });
        }
    }
    Ok(())
}

fn v4(set: Settings, dir: &Path, rows: &mut Vec<Row>) -> Result<()> {
    let s = run_case(example("flyer_plate_wsa")?, dir, set)?;
    let wsa = ElasticPlastic::from_material(&lookup("wsa").ok_or_else(|| anyhow!("no wsa"))?)
        .ok_or_else(|| anyhow!("wsa"))?;
    let steel =
        ElasticPlastic::from_material(&lookup("steel_v4").ok_or_else(|| anyhow!("no steel_v4"))?)
            .ok_or_else(|| anyhow!("steel_v4"))?;
    let m = impedance_match_elastic_plastic(&steel, &wsa, 565.0);
    crate::plots::plot_run(
        dir,
        &[
            (
                "free_surface.velocity_x: elastic-plastic release".into(),
                wsa.free_surface_velocity_after_release(m.interface_velocity),
            ),
            (
                "free_surface.velocity_x: HEL step 2 u_HEL".into(),
                2.0 * wsa.hel_particle_velocity(),
            ),
        ],
    )?;
    let get = |k: &str| {
        s.metrics
            .get(k)
            .copied()
            .ok_or_else(|| anyhow!("V4: the run reports no `{k}`"))
    };
    rows.push(Row {
        case: "V4",
        quantity: "HEL from v_fs (rho0 C_L v_HEL / 2)".into(),
        unit: "GPa",
        computed: get("probe.free_surface.hel")? / 1e9,
        reference: Some(wsa.hel() / 1e9),
        check: Check::Relative(0.02),
        seed: Some(3.01),
    });
    rows.push(Row {
        case: "V4",
        quantity: "free-surface plateau".into(),
        unit: "m/s",
        computed: get("probe.free_surface.velocity_x.plateau")?,
        reference: Some(wsa.free_surface_velocity_after_release(m.interface_velocity)),
        check: Check::Relative(0.01),
        seed: None,
    });
    rows.push(Row {
        case: "V4",
        quantity: "energy error / initial kinetic energy".into(),
        unit: "",
        computed: s.energy_error,
        reference: Some(0.0),
        check: Check::Absolute(1e-3),
        seed: None,
    });
    Ok(())
}

/// The bird prism of V5 at `dx` and `speed`, with its front-centre probe on the first particle.
fn bird_prism(dx: f64, speed: f64) -> Result<String> {
    let text = example("bird_prism_shock")?;
    let h = dx / 2.0;
    Ok(text
        .replace("spacing = 2.5e-4", &format!("spacing = {dx:e}"))
        .replace(
            "at = [1.25e-4, 1.25e-4, 1.25e-4]",
            &format!("at = [{h:e}, {h:e}, {h:e}]"),
        )
        .replace(
            "at = [1.25e-4, 1.25e-4, 3.75e-4]",
            &format!("at = [{h:e}, {h:e}, {:e}]", 3.0 * h),
        )
        .replace(
            "velocity = [0.0, 0.0, -100.0]",
            &format!("velocity = [0.0, 0.0, {:e}]", -speed),
        ))
}

/// The tilted prism of V5 (half model) at `dx`, tilted `deg` about y, its lowest corner on
/// the plate.
fn bird_tilt(dx: f64, deg: f64) -> Result<String> {
    let th = deg.to_radians();
    let lift = 6.0e-3 * th.sin() + 10.0e-3 * (1.0 - th.cos());
    Ok(example("bird_prism_tilt")?
        .replace("spacing = 2.5e-4", &format!("spacing = {dx:e}"))
        .replace("degrees = 3.0", &format!("degrees = {deg:?}"))
        .replace(
            "translate = [0.0, 0.0, 3.277e-4]",
            &format!("translate = [0.0, 0.0, {lift:e}]"),
        )
        // The example's probe sits in the 3 deg front corner; at 15 deg that is outside.
        .replace(
            "at = [1.25e-4, 1.25e-4, 6.0e-4]",
            "at = [0.0, 1.25e-4, 1.0e-2]",
        )
        // The plate centre is reached 6 mm tan(angle) / v after the first contact: 16 us
        // at 15 deg.
        .replace("end = 1.0e-5 ", "end = 3.0e-5 "))
}

/// The front-centre particle's pressure averaged over the wall's shock window
/// [t0 + t_r/4, t0 + t_r] (t_r = a/v_r), the wall's own figures beside it.
fn bird_front_mean(dir: &Path, s: &RunSummary) -> Result<f64> {
    let get = |k: &str| {
        s.metrics
            .get(k)
            .copied()
            .ok_or_else(|| anyhow!("V5: the run reports no `{k}`"))
    };
    let (t0, tr) = (
        get("wall.plate.shock_start")?,
        get("wall.plate.release_time")?,
    );
    let c = csv_columns(&dir.join("probes.csv"), &["time", "front_centre.pressure"])?;
    hugoniot::diagnostics::wall_gauge::window_mean(&c[0], &c[1], t0 + 0.25 * tr, t0 + tr)
        .ok_or_else(|| anyhow!("V5: the run ends before the shock window"))
}

fn v5(set: Settings, dir: &Path, rows: &mut Vec<Row>) -> Result<()> {
    let full = set.full;
    // The plateau criteria (3% at 100 m/s, 5% at the other speeds) are the issue's, at
    // 0.25 mm; at the default 0.5 mm the flat impact's start-up ringing still fills the
    // window (-5.7% there), so the reduced run shows those rows without judging them.
    // (A gauge cell should be tiled by whole particles: 1 mm cells, 0.5 or 0.25 mm.)
    let dx = if full { 2.5e-4 } else { 5.0e-4 };
    let judge = |tol: f64| {
        if full {
            Check::Relative(tol)
        } else {
            Check::Info
        }
    };
    let gel =
        LinearHugoniot::from_material(&lookup("gelatine").ok_or_else(|| anyhow!("gelatine"))?)
            .ok_or_else(|| anyhow!("gelatine"))?;
    let main = dir.join("prism_100");
    let s = run_case(&bird_prism(dx, 100.0)?, &main, set)?;
    crate::plots::plot_run(&main, &[])?;
    // The case's own plots (the table's plots section lists V5/plots).
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).with_context(|| plots.display().to_string())?;
    for f in [
        "wall_plate_centre.png",
        "probe_front_centre.png",
        "wall_plate_map.png",
    ] {
        let from = main.join("plots").join(f);
        if from.exists() {
            std::fs::copy(&from, plots.join(format!("prism_100_{f}")))
                .with_context(|| from.display().to_string())?;
        }
    }
    let get = |k: &str| {
        s.metrics
            .get(k)
            .copied()
            .ok_or_else(|| anyhow!("V5: the run reports no `{k}`"))
    };
    let p_h = gel.pressure(100.0);
    rows.push(Row {
        case: "V5",
        quantity: format!(
            "prism 100 m/s: front-centre particle pressure (dx {:.2} mm)",
            dx * 1e3
        ),
        unit: "MPa",
        computed: bird_front_mean(&main, &s)? / 1e6,
        reference: Some(p_h / 1e6),
        check: judge(0.03),
        seed: None,
    });
    rows.push(Row {
        case: "V5",
        quantity: "prism 100 m/s: centre gauge cell (1 mm), same window".into(),
        unit: "MPa",
        computed: get("wall.plate.centre_shock_mean")? / 1e6,
        reference: Some(p_h / 1e6),
        check: Check::Info,
        seed: None,
    });
    rows.push(Row {
        case: "V5",
        quantity: "prism 100 m/s: shock duration (1 MHz centre cell > p_H/2), 3.29-4.26 us".into(),
        unit: "us",
        computed: get("wall.plate.shock_duration")? * 1e6,
        reference: Some(0.5 * (3.29 + 4.26)),
        check: Check::Absolute(0.5 * (4.26 - 3.29)),
        seed: Some(3.5),
    });
    rows.push(Row {
        case: "V5",
        quantity: "prism 100 m/s: 1 MHz centre-cell peak / p_H".into(),
        unit: "",
        computed: get("wall.plate.centre_peak_1mhz")? / p_h,
        reference: None,
        check: Check::Info,
        seed: None,
    });
    let mom = csv_columns(&main.join("history.csv"), &["momentum_z"])?;
    let dmom = mom[0].last().copied().unwrap_or(f64::NAN) - mom[0][0];
    rows.push(Row {
        case: "V5",
        quantity: "prism 100 m/s: wall impulse / projectile momentum change".into(),
        unit: "",
        computed: get("wall.plate.impulse_normal")? / dmom,
        reference: Some(1.0),
        check: Check::Relative(0.01),
        seed: None,
    });
    rows.push(Row {
        case: "V5",
        quantity: "prism 100 m/s: energy error / initial kinetic energy".into(),
        unit: "",
        computed: s.energy_error,
        reference: Some(0.0),
        check: Check::Absolute(5e-3),
        seed: None,
    });
    // Tilt (seed 003 section 5.2, Fig. 9): the 1 MHz peak of the centre contact pressure.
    let mut tilt = Vec::new();
    for deg in [0.0, 2.0, 3.0, 4.0, 6.0, 8.0, 15.0] {
        let d = dir.join(format!("tilt_{deg}"));
        let st = run_case(&bird_tilt(dx, deg)?, &d, set)?;
        let peak = st
            .metrics
            .get("wall.plate.centre_peak_1mhz")
            .copied()
            .ok_or_else(|| anyhow!("V5 tilt {deg}: no centre_peak_1mhz"))?;
        tilt.push((deg, peak / p_h));
        rows.push(Row {
            case: "V5",
            quantity: format!("prism tilted {deg} deg: 1 MHz centre contact peak / p_H"),
            unit: "",
            computed: peak / p_h,
            reference: None,
            check: Check::Info,
            seed: if (3.0..=4.0).contains(&deg) {
                Some(1.9)
            } else {
                None
            },
        });
    }
    crate::plots::line_chart(
        &dir.join("plots/tilt_peak.png"),
        "V5: peak centre contact pressure (1 MHz low-pass) against tilt",
        "tilt [deg]",
        "peak / p_H",
        &[crate::plots::Series::new(
            format!("Hugoniot, dx {:.2} mm", dx * 1e3),
            tilt.iter().map(|t| t.0).collect(),
            tilt.iter().map(|t| t.1).collect(),
        )],
        &[
            ("p_H (Wilbeck)".into(), 1.0),
            ("seed 003 at 3-4 deg".into(), 1.9),
        ],
    )?;
    // Elastic (shock) energy, flat against hemispherical ends (seed 003 Fig. 16a): the
    // history's elastic_energy of the quarter models, times 4.
    let mut energy_series = Vec::new();
    for (name, label) in [
        ("bird_flat_cylinder", "flat cylinder r 6 mm, l 24 mm"),
        ("bird_hemispherical", "hemispherical ends d 12 mm, l 24 mm"),
    ] {
        let d = dir.join(name);
        let text = example(name)?
            .replace("spacing = 2.5e-4", &format!("spacing = {dx:e}"))
            .replace(
                "at = [1.25e-4, 1.25e-4, 1.25e-4]",
                &format!("at = [{h:e}, {h:e}, {h:e}]", h = dx / 2.0),
            )
            .replace(
                "at = [1.25e-4, 1.25e-4, 3.75e-4]",
                &format!("at = [{h:e}, {h:e}, {:e}]", 1.5 * dx, h = dx / 2.0),
            );
        run_case(&text, &d, set)?;
        let c = csv_columns(
            &d.join("history.csv"),
            &["time", "elastic_energy", "kinetic_energy"],
        )?;
        let (peak, t_peak) =
            c[1].iter().zip(&c[0]).fold(
                (0.0f64, 0.0),
                |b, (&e, &t)| if e > b.0 { (e, t) } else { b },
            );
        let ke0 = 4.0 * c[2][0];
        rows.push(Row {
            case: "V5",
            quantity: format!("{label}: peak elastic energy (at {:.2} us)", t_peak * 1e6),
            unit: "J",
            computed: 4.0 * peak,
            reference: None,
            check: Check::Info,
            seed: None,
        });
        rows.push(Row {
            case: "V5",
            quantity: format!("{label}: peak elastic / initial kinetic energy ({ke0:.2} J)"),
            unit: "",
            computed: 4.0 * peak / ke0,
            reference: None,
            check: Check::Info,
            seed: if name == "bird_flat_cylinder" {
                Some(0.10)
            } else {
                None
            },
        });
        energy_series.push(crate::plots::Series::new(
            format!("{label} (dx {:.2} mm)", dx * 1e3),
            c[0].iter().map(|t| t * 1e6).collect(),
            c[1].iter().map(|e| 4.0 * e).collect(),
        ));
    }
    let (e_peak, t_epeak) =
        hugoniot::analytic::wilbeck::elastic_energy_peak_flat_cylinder(&gel, 100.0, 6.0e-3);
    rows.push(Row {
        case: "V5",
        quantity: format!(
            "flat cylinder: analytic peak elastic energy, seed 003 eq. 8-12 (at {:.2} us)",
            t_epeak * 1e6
        ),
        unit: "J",
        computed: e_peak,
        reference: None,
        check: Check::Info,
        seed: None,
    });
    let ts: Vec<f64> = (0..=400).map(|k| 10e-6 * k as f64 / 400.0).collect();
    energy_series.push(crate::plots::Series::new(
        "flat cylinder, analytic (seed 003 eq. 8-12)",
        ts.iter().map(|t| t * 1e6).collect(),
        ts.iter()
            .map(|&t| {
                hugoniot::analytic::wilbeck::elastic_energy_flat_cylinder(&gel, 100.0, 6.0e-3, t)
            })
            .collect(),
    ));
    crate::plots::line_chart(
        &dir.join("plots/elastic_energy.png"),
        "V5: elastic (shock) energy at 100 m/s, flat against hemispherical ends",
        "time [us]",
        "elastic energy [J] (whole bird)",
        &energy_series,
        &[],
    )?;
    // Steady state (seed 003 section 5.5): d 50 mm, l 100 mm at 0.8 mm, 80 000 particles,
    // at 100, 150 and 200 m/s (about 7, 5 and 4 minutes on 2 cores of a Zen 3): --full only.
    if full {
        v5_steady(set, dir, rows)?;
    } else {
        eprintln!(
            "V5: the steady-state cases (80 000 particles at 100, 150 and 200 m/s, about 16 minutes on 2 cores) run with --full"
        );
    }
    for v in [75.0, 150.0, 200.0, 250.0] {
        let d = dir.join(format!("prism_{v}"));
        let sv = run_case(&bird_prism(dx, v)?, &d, set)?;
        rows.push(Row {
            case: "V5",
            quantity: format!("prism {v} m/s: front-centre particle pressure"),
            unit: "MPa",
            computed: bird_front_mean(&d, &sv)? / 1e6,
            reference: Some(gel.pressure(v) / 1e6),
            check: judge(0.05),
            seed: None,
        });
    }
    Ok(())
}

/// The `bird_steady_state` example at `v` m/s, ending at 0.7 T (T = l/v, l = 100 mm).
fn steady_state_at(v: f64) -> Result<String> {
    const SPEED: &str = "velocity = [0.0, 0.0, -100.0]";
    const END: &str = "end = 1.2e-3 ";
    const LENGTH: f64 = 0.1;
    let base = example("bird_steady_state")?;
    if !base.contains(SPEED) || !base.contains(END) {
        return Err(anyhow!(
            "V5 steady state: the bird_steady_state example no longer holds `{SPEED}` and `{END}`"
        ));
    }
    Ok(base
        .replace(END, &format!("end = {:e} ", 0.7 * LENGTH / v))
        .replace(SPEED, &format!("velocity = [0.0, 0.0, {:.1}]", -v)))
}

/// V5's steady state (seed 003 section 5.5, Fig. 18): the `bird_steady_state` example
/// (d 50 mm, l 100 mm at 0.8 mm, 8 mm gauge cells) at 100, 150 and 200 m/s, each run to 0.7 T
/// (T = l/v) so that it covers the averaging window [T/3, 2T/3]. The centre cell at 100 m/s
/// is judged against Wilbeck's rho0 v^2 / 2 (5%); the other speeds and readings are shown.
/// `plots/steady_radial.png` holds the three radial distributions with the two analytic
/// curves at each speed (seed Fig. 18b).
fn v5_steady(set: Settings, dir: &Path, rows: &mut Vec<Row>) -> Result<()> {
    // The example's gelatine density, kg/m^3.
    const RHO0: f64 = 1040.0;
    let mut runs = Vec::new();
    for v in [100.0f64, 150.0, 200.0] {
        let d = dir.join(format!("steady_{v:.0}"));
        let ss = run_case(&steady_state_at(v)?, &d, set)?;
        crate::plots::plot_run(&d, &[])?;
        let metric = |k: &str| {
            ss.metrics
                .get(&format!("wall.wall.{k}"))
                .copied()
                .ok_or_else(|| anyhow!("V5 steady state {v} m/s: no wall.wall.{k} in the summary"))
        };
        let steady = metric("steady_pressure")?;
        // Wilbeck's steady pressure, MPa.
        let wilbeck = 0.5 * RHO0 * v * v / 1e6;
        rows.push(Row {
            case: "V5",
            quantity: format!("steady state {v} m/s: centre cell (8 mm) over [T/3, 2T/3]"),
            unit: "MPa",
            computed: steady / 1e6,
            reference: Some(wilbeck),
            check: if v == 100.0 {
                Check::Relative(0.05)
            } else {
                Check::Info
            },
            seed: (v == 100.0).then_some(5.1),
        });
        // How steady the centre cell is over that window (docs/validation.md, V5: at 100 m/s the window
        // lies in the nose's transient and the tail's release).
        rows.push(Row {
            case: "V5",
            quantity: format!(
                "steady state {v} m/s: centre cell drift over the window (last third - first third) / mean"
            ),
            unit: "%",
            computed: 100.0 * metric("steady_drift")?,
            reference: None,
            check: Check::Info,
            seed: None,
        });
        if v == 100.0 {
            // The part of that reading that is the artificial viscosity between the
            // particles and their wall images (numerical, O(h)), and what is left: the
            // pressure force.
            let visc = metric("steady_pressure_viscous")?;
            rows.push(Row {
                case: "V5",
                quantity: "steady state: of which artificial viscosity of the wall pairs".into(),
                unit: "MPa",
                computed: visc / 1e6,
                reference: None,
                check: Check::Info,
                seed: None,
            });
            rows.push(Row {
                case: "V5",
                quantity: "steady state: centre cell less that viscous part".into(),
                unit: "MPa",
                computed: (steady - visc) / 1e6,
                reference: Some(wilbeck),
                check: Check::Info,
                seed: Some(5.1),
            });
        }
        // The centre node as seed 003 reads its plate (8 mm elements, the node force over
        // 64 mm^2; docs/validation.md, V5), which is how the seed's 5.1 MPa was read.
        rows.push(Row {
            case: "V5",
            quantity: format!("steady state {v} m/s: centre node (seed 003's plate reading)"),
            unit: "MPa",
            computed: metric("steady_pressure_node")? / 1e6,
            reference: Some(wilbeck),
            check: Check::Info,
            seed: (v == 100.0).then_some(5.1),
        });
        runs.push((v, d));
    }
    steady_radial_plot(
        &dir.join("plots/steady_radial.png"),
        &runs
            .iter()
            .map(|(v, d)| (*v, d.as_path()))
            .collect::<Vec<_>>(),
    )
}

/// Seed 003 Fig. 18b from steady-state runs at the speeds given (m/s, run directory): each
/// run's gauge cells along one radius (the plate's u axis, `walls/wall_radial.csv`, the
/// mean over [T/3, 2T/3]) with the two analytic curves at its speed (p_s = rho0 v^2 / 2 and
/// the run's projectile radius a), in one PNG at `path`.
pub fn steady_radial_plot(path: &Path, runs: &[(f64, &Path)]) -> Result<()> {
    let mut series = Vec::new();
    let mut analytic = Vec::new();
    for &(v, d) in runs {
        let summary = d.join("summary.json");
        let text =
            std::fs::read_to_string(&summary).with_context(|| summary.display().to_string())?;
        let json: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{}: not JSON", summary.display()))?;
        let metric = |k: &str| {
            json["metrics"][format!("wall.wall.{k}")]
                .as_f64()
                .ok_or_else(|| anyhow!("{}: no metric wall.wall.{k}", summary.display()))
        };
        let a = metric("projectile_radius")?;
        let ps = metric("steady_pressure_wilbeck")?;
        let c = csv_columns(
            &d.join("walls/wall_radial.csv"),
            &["cell_u_m", "cell_w_m", "steady_pressure_Pa"],
        )?;
        let mut line: Vec<(f64, f64)> = (0..c[0].len())
            .filter(|&k| c[1][k] == 0.0 && c[0][k] >= 0.0)
            .map(|k| (c[0][k] * 1e3, c[2][k] / 1e6))
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        let r_max = line.last().map_or(4.0 * a, |p| p.0 * 1e-3);
        analytic.extend(crate::plots::radial_analytic_series(
            &format!("{v} m/s: "),
            ps,
            a,
            r_max,
        ));
        series.push(crate::plots::Series::new(
            format!("Hugoniot {v} m/s, 8 mm cells along a radius"),
            line.iter().map(|p| p.0).collect(),
            line.iter().map(|p| p.1).collect(),
        ));
    }
    series.extend(analytic);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).with_context(|| parent.display().to_string())?;
    }
    crate::plots::line_chart(
        path,
        "V5: steady pressure along the radius, mean over [T/3, 2T/3] (seed 003 Fig. 18b)",
        "radial position [mm]",
        "steady pressure [MPa]",
        &series,
        &[],
    )?;
    Ok(())
}

/// Run the cases (all, or the one named) and return the rows.
pub fn validate(set: Settings, case: Option<&str>, out: &Path) -> Result<Vec<Row>> {
    if let Some(c) = case {
        if !CASES.contains(&c) {
            return Err(anyhow!(
                "no validation case `{c}`; the cases are {}",
                CASES.join(", ")
            ));
        }
    }
    // V6 (about ten minutes reduced, and failing its energy rows: docs/validation.md V6)
    // runs when named or with --full, not in the plain `validate`.
    let want = |c: &str| match case {
        Some(k) => k == c,
        None => c != "V6" || set.full,
    };
    std::fs::create_dir_all(out).with_context(|| out.display().to_string())?;
    let mut rows = Vec::new();
    let dir = |c: &str| -> PathBuf { out.join(c) };
    if want("V1") {
        eprintln!("V1: 1D plate impact ...");
        v1(set, &dir("V1"), &mut rows)?;
    }
    if want("V2") || want("V3") {
        eprintln!(
            "V2/V3: 2D plate impact without and with a hole (42 000 and 36 976 particles) ..."
        );
        v2_v3(
            set,
            (&dir("V2"), &dir("V3")),
            (want("V2"), want("V3")),
            &mut rows,
        )?;
    }
    if want("V4") {
        eprintln!("V4: flyer-plate free-surface velocity ...");
        v4(set, &dir("V4"), &mut rows)?;
    }
    if want("V5") {
        eprintln!("V5: bird strike, gelatine prism on a rigid plate at 75-250 m/s ...");
        v5(set, &dir("V5"), &mut rows)?;
    }
    if want("V6") {
        eprintln!("V6: water-filled ABS capsule on a rigid wall at 45 degrees ...");
        v6::v6(set, &dir("V6"), &mut rows)?;
    }
    Ok(rows)
}

/// The table as Markdown.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from("| case | quantity | computed | reference | error | tolerance | seed result | result |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for r in rows {
        let f = |v: f64| {
            let num = if v != 0.0 && v.abs() < 1e-3 {
                format!("{v:.2e}")
            } else {
                format!("{v:.4}")
            };
            format!("{num} {}", r.unit).trim().to_string()
        };
        let result = match r.passed() {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "",
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            r.case,
            r.quantity,
            f(r.computed),
            r.reference.map(f).unwrap_or_default(),
            r.error(),
            r.tolerance(),
            r.seed.map(f).unwrap_or_default(),
            result
        );
    }
    s
}

/// Links to the plots of each case (written by the plot step), as Markdown.
pub fn plots_section(out: &Path, rows: &[Row]) -> String {
    let mut s = String::from("\n## Plots\n\n");
    let mut cases: Vec<&str> = rows.iter().map(|r| r.case).collect();
    cases.dedup();
    for c in cases {
        let dir = out.join(c).join("plots");
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<String> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".png"))
            .collect();
        files.sort();
        let _ = writeln!(s, "### {c}\n");
        for f in files {
            let _ = writeln!(s, "![{c} {f}]({c}/plots/{f})");
        }
        s.push('\n');
    }
    if out.join("v2_v3_extremes.png").exists() {
        s += "### V2 against V3\n\n![largest compression and tension, V2 and V3](v2_v3_extremes.png)\n";
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seed Fig. 18b from run directories: a PNG in a folder that does not exist yet, and a
    /// clear error naming the file when a run lacks its radial table.
    #[test]
    fn the_radial_plot_draws_from_run_directories() {
        let tmp = tempfile::tempdir().unwrap();
        let mut runs = Vec::new();
        for v in [100.0f64, 150.0] {
            let d = tmp.path().join(format!("steady_{v}"));
            std::fs::create_dir_all(d.join("walls")).unwrap();
            let ps = 0.5 * 1040.0 * v * v;
            let doc = serde_json::json!({"metrics": {
                "wall.wall.projectile_radius": 0.025,
                "wall.wall.steady_pressure_wilbeck": ps,
            }});
            std::fs::write(d.join("summary.json"), doc.to_string()).unwrap();
            let mut csv = String::from("radius_m,cell_u_m,cell_w_m,steady_pressure_Pa\n");
            for k in 0..6 {
                let u = 0.008 * k as f64;
                let p = radial_pressure(ps, u);
                csv += &format!("{u},{u},0.0,{p}\n{u},0.0,{u},{p}\n");
            }
            std::fs::write(d.join("walls/wall_radial.csv"), csv).unwrap();
            runs.push((v, d));
        }
        let png = tmp.path().join("plots/steady_radial.png");
        let list: Vec<(f64, &Path)> = runs.iter().map(|(v, d)| (*v, d.as_path())).collect();
        steady_radial_plot(&png, &list).unwrap();
        assert!(std::fs::metadata(&png).unwrap().len() > 1000);
        std::fs::remove_file(runs[1].1.join("walls/wall_radial.csv")).unwrap();
        let e = steady_radial_plot(&png, &list).unwrap_err().to_string();
        assert!(e.contains("wall_radial.csv"), "{e}");
    }

    fn radial_pressure(ps: f64, r: f64) -> f64 {
        hugoniot::analytic::wilbeck::radial_steady_pressure_gaussian(ps, r, 0.025)
    }

    /// The steady-state cases of `validate --full` are the shipped example at the speed
    /// asked, run to 0.7 T: a change to the example that broke the substitution fails here,
    /// not after an hour of --full.
    #[test]
    fn the_steady_state_cases_take_their_speed_and_end() {
        for v in [100.0, 150.0, 200.0] {
            let loaded = hugoniot::scenario::parse(&steady_state_at(v).unwrap(), None).unwrap();
            let sc = &loaded.scenario;
            assert_eq!(sc.bodies.len(), 1);
            assert_eq!(sc.bodies[0].velocity, vec![0.0, 0.0, -v]);
            let t = 0.1 / v;
            assert!(
                (sc.time.end / (0.7 * t) - 1.0).abs() < 1e-12,
                "{}",
                sc.time.end
            );
        }
    }
}
