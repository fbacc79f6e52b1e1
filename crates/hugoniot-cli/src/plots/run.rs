//! `plot_run`: reads what a run wrote (snapshots, history, probes, profiles) and draws it.

use std::io;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use rayon::prelude::*;

use super::{axis_label, is_pressure_like, line_chart, particle_map, pretty, unit_for, xt_diagram};
use super::{base_field, fmt_sig, strip_component, Series};

/// A CSV file with a header line: column names and rows of numbers (unparsable -> NaN).
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
    fn column(&self, k: usize) -> Vec<f64> {
        self.rows
            .iter()
            .map(|r| r.get(k).copied().unwrap_or(f64::NAN))
            .collect()
    }
}

/// Reads a CSV file; Ok(None) when it does not exist.
fn read_csv(path: &Path) -> Result<Option<Csv>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = match lines.next() {
        Some(h) => h.split(',').map(|s| s.trim().to_string()).collect(),
        None => return Ok(None),
    };
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|s| s.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok(Some(Csv { header, rows }))
}

/// The (time, file) entries of a `.pvd` collection; empty when it does not exist.
fn read_pvd(path: &Path) -> Result<Vec<(f64, String)>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    let mut out = Vec::new();
    for tag in text.split("<DataSet").skip(1) {
        let tag = tag.split("/>").next().unwrap_or("");
        let t = attr(tag, "timestep").and_then(|s| s.parse::<f64>().ok());
        let f = attr(tag, "file").map(xml_unescape);
        if let (Some(t), Some(f)) = (t, f) {
            out.push((t, f));
        }
    }
    Ok(out)
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

fn xml_unescape(s: &str) -> String {
    s.replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

/// The point-data arrays of a VTU file: (name, number of components), from its XML header.
fn vtu_fields(path: &Path) -> Result<Vec<(String, usize)>> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let end = find(&bytes, b"<AppendedData").unwrap_or(bytes.len());
    let xml = String::from_utf8_lossy(&bytes[..end]);
    let (a, b) = match (xml.find("<PointData"), xml.find("</PointData>")) {
        (Some(a), Some(b)) if a < b => (a, b),
        _ => return Ok(Vec::new()),
    };
    let mut out = Vec::new();
    for tag in xml[a..b].split("<DataArray").skip(1) {
        let tag = tag.split('>').next().unwrap_or("");
        let ty = attr(tag, "type").unwrap_or("");
        if !ty.starts_with("Float") {
            continue; // the Int32 body id
        }
        if let Some(name) = attr(tag, "Name") {
            let comps = attr(tag, "NumberOfComponents")
                .and_then(|c| c.parse().ok())
                .unwrap_or(1);
            out.push((name.to_string(), comps));
        }
    }
    Ok(out)
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// A time in the run's time unit, for titles: "2.000 us".
fn time_text(t: f64, t_end: f64) -> String {
    let (u, s) = unit_for("time", t_end);
    let mut v = format!("{:.3}", t * s);
    if v.contains('.') {
        v = v.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    format!("{v} {u}")
}

/// Every snapshot's particle maps: `plots/<field>_NNNNNN.png` per scalar field (and
/// `velocity_x` in 1D, `speed` in 2D/3D, from the velocity vector; tensors are skipped).
fn plot_snapshots(dir: &Path, plots: &Path) -> Result<Vec<PathBuf>> {
    let entries = read_pvd(&dir.join("snapshots.pvd"))?;
    let t_end = entries.iter().map(|e| e.0).fold(0.0, f64::max);
    let results: Vec<Result<Vec<PathBuf>>> = entries
        .par_iter()
        .enumerate()
        .map(|(k, (t, rel))| -> Result<Vec<PathBuf>> {
            let vtu = dir.join(rel);
            if !vtu.exists() {
                return Ok(Vec::new());
            }
            let stem = vtu
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| format!("{k:06}"));
            let mut written = Vec::new();
            for (name, comps) in vtu_fields(&vtu)? {
                let (points, raw) = hugoniot::output::read_vtu_points_and_field(&vtu, &name)
                    .with_context(|| format!("reading `{name}` from {}", vtu.display()))?;
                let n = points.len();
                let one_d = points.iter().all(|p| p[1] == 0.0 && p[2] == 0.0);
                let (field, values): (String, Vec<f64>) = match comps {
                    1 if raw.len() == n => (name.clone(), raw),
                    3 if raw.len() == 3 * n => {
                        if one_d {
                            (
                                format!("{name}_x"),
                                raw.chunks_exact(3).map(|c| c[0]).collect(),
                            )
                        } else if name == "velocity" {
                            (
                                "speed".to_string(),
                                raw.chunks_exact(3)
                                    .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
                                    .collect(),
                            )
                        } else {
                            (
                                format!("{name}_magnitude"),
                                raw.chunks_exact(3)
                                    .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
                                    .collect(),
                            )
                        }
                    }
                    _ => continue,
                };
                if values.iter().all(|v| !v.is_finite()) {
                    continue;
                }
                let path = plots.join(format!("{field}_{stem}.png"));
                let title = format!("{}, t = {}", pretty(&field), time_text(*t, t_end));
                particle_map(&path, &title, &points, &values, &field)?;
                written.push(path);
            }
            Ok(written)
        })
        .collect();
    let mut out = Vec::new();
    for r in results {
        out.extend(r?);
    }
    Ok(out)
}

/// A column of the history as a series in the given y scale, with time in `ts`.
fn series_of(csv: &Csv, t: &[f64], ts: f64, col: &str, label: &str, scale: f64) -> Option<Series> {
    let k = csv.col(col)?;
    let y: Vec<f64> = csv.column(k).iter().map(|v| v * scale).collect();
    if y.iter().all(|v| !v.is_finite()) {
        return None;
    }
    Some(Series::new(label, t.iter().map(|v| v * ts).collect(), y))
}

fn max_abs_of<'a>(cols: impl Iterator<Item = &'a f64>) -> f64 {
    cols.filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// `energy.png`, `energy_error.png`, `pressure_extremes.png` from `history.csv`.
fn plot_history(dir: &Path, plots: &Path) -> Result<Vec<PathBuf>> {
    let Some(csv) = read_csv(&dir.join("history.csv"))? else {
        return Ok(Vec::new());
    };
    let Some(tk) = csv.col("time") else {
        return Ok(Vec::new());
    };
    let t = csv.column(tk);
    let t_end = max_abs_of(t.iter());
    let (tu, ts) = unit_for("time", t_end);
    let x_label = format!("time ({tu})");
    let mut out = Vec::new();

    let mut energy = Vec::new();
    for (col, label) in [
        ("kinetic_energy", "kinetic"),
        ("internal_energy", "internal"),
        ("elastic_energy", "elastic"),
        ("contact_work", "contact work"),
        ("total_energy", "total"),
    ] {
        let Some(s) = series_of(&csv, &t, ts, col, label, 1.0) else {
            continue;
        };
        // Terms that stay zero (no strength, no walls) only clutter the legend.
        let optional = matches!(col, "elastic_energy" | "contact_work");
        if optional && s.y.iter().all(|v| *v == 0.0 || !v.is_finite()) {
            continue;
        }
        energy.push(s);
    }
    if !energy.is_empty() {
        let max_abs = energy
            .iter()
            .map(|s| max_abs_of(s.y.iter()))
            .fold(0.0, f64::max);
        let (eu, es) = unit_for("energy", max_abs);
        for s in &mut energy {
            s.y.iter_mut().for_each(|v| *v *= es);
        }
        let path = plots.join("energy.png");
        line_chart(
            &path,
            "Energy",
            &x_label,
            &format!("energy ({eu})"),
            &energy,
            &[],
        )?;
        out.push(path);
    }
    if let Some(s) = series_of(&csv, &t, ts, "energy_error", "", 100.0) {
        let path = plots.join("energy_error.png");
        line_chart(
            &path,
            "Energy drift: (total - initial total) / initial kinetic",
            &x_label,
            "energy error (%)",
            &[s],
            &[],
        )?;
        out.push(path);
    }
    let max_abs = ["max_pressure", "min_pressure"]
        .iter()
        .filter_map(|c| csv.col(c))
        .map(|k| max_abs_of(csv.column(k).iter()))
        .fold(0.0, f64::max);
    let (pu, ps) = unit_for("pressure", max_abs);
    let ext: Vec<Series> = [
        ("max_pressure", "max pressure (compression)"),
        ("min_pressure", "min pressure (tension)"),
    ]
    .iter()
    .filter_map(|(c, l)| series_of(&csv, &t, ts, c, l, ps))
    .collect();
    if !ext.is_empty() {
        let path = plots.join("pressure_extremes.png");
        line_chart(
            &path,
            "Pressure extremes over all particles",
            &x_label,
            &format!("pressure ({pu})"),
            &ext,
            &[("".to_string(), 0.0)],
        )?;
        out.push(path);
    }
    Ok(out)
}

/// The group a probe column is plotted in: pressure-like, or the field without components.
fn unit_group(field: &str) -> String {
    if is_pressure_like(field) {
        "pressure".to_string()
    } else {
        strip_component(field).to_string()
    }
}

/// A group of a probe's columns plotted together: (group name, column indices).
type ColumnGroup = (String, Vec<usize>);

/// `probe_<name>.png` per probe (pressure and stress), `probe_<name>_<group>.png` for its
/// other quantities (velocity, plastic strain, ...) when it has pressure columns too.
fn plot_probes(dir: &Path, plots: &Path, analytic: &[(String, f64)]) -> Result<Vec<PathBuf>> {
    let Some(csv) = read_csv(&dir.join("probes.csv"))? else {
        return Ok(Vec::new());
    };
    let Some(tk) = csv.col("time") else {
        return Ok(Vec::new());
    };
    let t = csv.column(tk);
    let (tu, ts) = unit_for("time", max_abs_of(t.iter()));
    let x_label = format!("time ({tu})");
    // probe -> group -> columns, in header order.
    let mut probes: Vec<(String, Vec<ColumnGroup>)> = Vec::new();
    for (k, h) in csv.header.iter().enumerate() {
        let Some((probe, field)) = h.split_once('.') else {
            continue;
        };
        let group = unit_group(field);
        let pi = match probes.iter().position(|p| p.0 == probe) {
            Some(i) => i,
            None => {
                probes.push((probe.to_string(), Vec::new()));
                probes.len() - 1
            }
        };
        let groups = &mut probes[pi].1;
        match groups.iter_mut().find(|g| g.0 == group) {
            Some(g) => g.1.push(k),
            None => groups.push((group, vec![k])),
        }
    }
    let mut out = Vec::new();
    for (probe, mut groups) in probes {
        // The pressure chart first: it is `probe_<name>.png`.
        groups.sort_by_key(|g| g.0 != "pressure");
        let several = groups.len() > 1;
        for (gi, (group, cols)) in groups.iter().enumerate() {
            let columns: Vec<(&str, Vec<f64>)> = cols
                .iter()
                .map(|&k| (csv.header[k].as_str(), csv.column(k)))
                .filter(|(_, v)| v.iter().any(|x| x.is_finite()))
                .collect();
            // Columns that stay zero (a 1D run's shear stress) only clutter the chart,
            // unless every column does.
            let nonzero: Vec<&(&str, Vec<f64>)> = columns
                .iter()
                .filter(|(_, v)| v.iter().any(|x| x.is_finite() && *x != 0.0))
                .collect();
            let shown: Vec<&(&str, Vec<f64>)> = if nonzero.is_empty() {
                columns.iter().collect()
            } else {
                nonzero
            };
            if shown.is_empty() {
                continue;
            }
            let lines: Vec<(&str, f64)> = analytic
                .iter()
                .filter_map(|(name, v)| {
                    let col = name.split(':').next().unwrap_or("").trim();
                    cols.iter()
                        .any(|&k| csv.header[k] == col)
                        .then_some((name.as_str(), *v))
                })
                .collect();
            let max_abs = shown
                .iter()
                .map(|(_, v)| max_abs_of(v.iter()))
                .chain(lines.iter().map(|l| l.1.abs()))
                .fold(0.0, f64::max);
            let (unit, scale) = unit_for(group, max_abs);
            let series: Vec<Series> = shown
                .iter()
                .map(|(name, v)| {
                    Series::new(
                        pretty(base_field(name)),
                        t.iter().map(|x| x * ts).collect(),
                        v.iter().map(|x| x * scale).collect(),
                    )
                })
                .collect();
            let hlines: Vec<(String, f64)> = lines
                .iter()
                .map(|(name, v)| {
                    let label = match name.split_once(':') {
                        Some((_, l)) if !l.trim().is_empty() => l.trim().to_string(),
                        _ => name.to_string(),
                    };
                    let u = if unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {unit}")
                    };
                    (format!("{label} ({}{u})", fmt_sig(v * scale, 4)), v * scale)
                })
                .collect();
            let file = if gi == 0 || !several {
                format!("probe_{probe}.png")
            } else {
                format!("probe_{probe}_{group}.png")
            };
            let path = plots.join(file);
            let y_name = if group == "pressure" && shown.len() > 1 {
                "stress"
            } else if shown.len() == 1 {
                base_field(shown[0].0)
            } else {
                group.as_str()
            };
            line_chart(
                &path,
                &format!("Probe {probe}"),
                &x_label,
                &axis_label(y_name, unit),
                &series,
                &hlines,
            )?;
            out.push(path);
        }
    }
    Ok(out)
}

/// One profile: its snapshot blocks, by time.
struct Profile {
    csv: Csv,
    /// (time, first row, end row) per block.
    blocks: Vec<(f64, usize, usize)>,
}

fn profile_blocks(csv: Csv) -> Option<Profile> {
    let tk = csv.col("time")?;
    let mut blocks: Vec<(f64, usize, usize)> = Vec::new();
    for (i, r) in csv.rows.iter().enumerate() {
        let t = r.get(tk).copied().unwrap_or(f64::NAN);
        match blocks.last_mut() {
            Some(b) if b.0 == t || (b.0.is_nan() && t.is_nan()) => b.2 = i + 1,
            _ => blocks.push((t, i, i + 1)),
        }
    }
    Some(Profile { csv, blocks })
}

/// `profile_<NAME>_<field>.png` per field of each `profiles/NAME.csv` (one line per
/// snapshot time), and in 1D `xt_<NAME>.png`, the x-t diagram of its pressure.
fn plot_profiles(dir: &Path, plots: &Path, xt_lines: &[super::Series]) -> Result<Vec<PathBuf>> {
    let pdir = dir.join("profiles");
    let mut files: Vec<PathBuf> = match std::fs::read_dir(&pdir) {
        Ok(rd) => rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "csv"))
            .collect(),
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", pdir.display())),
    };
    files.sort();
    let mut out = Vec::new();
    for file in files {
        let name = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let Some(csv) = read_csv(&file)? else {
            continue;
        };
        let Some(prof) = profile_blocks(csv) else {
            continue;
        };
        let csv = &prof.csv;
        let Some(sk) = csv.col("s") else {
            continue;
        };
        let t_end = prof.blocks.iter().map(|b| b.0).fold(0.0, f64::max);
        let coords = ["time", "s", "x", "y", "z"];
        for (fk, field) in csv.header.iter().enumerate() {
            if coords.contains(&field.as_str()) {
                continue;
            }
            let col = csv.column(fk);
            let (unit, scale) = unit_for(field, max_abs_of(col.iter()));
            let s_col = csv.column(sk);
            let series: Vec<Series> = prof
                .blocks
                .iter()
                .map(|&(t, a, b)| {
                    Series::new(
                        format!("t = {}", time_text(t, t_end)),
                        s_col[a..b].iter().map(|v| v * 1e3).collect(),
                        col[a..b].iter().map(|v| v * scale).collect(),
                    )
                })
                .filter(|s| s.y.iter().any(|v| v.is_finite()))
                .collect();
            if series.is_empty() {
                continue;
            }
            let path = plots.join(format!("profile_{name}_{field}.png"));
            line_chart(
                &path,
                &format!("Profile {name}: {}", pretty(field)),
                "distance along the profile (mm)",
                &axis_label(field, unit),
                &series,
                &[],
            )?;
            out.push(path);
        }
        // The x-t diagram of a 1D profile (no y column), with enough snapshots to show.
        let (Some(xk), Some(pk)) = (csv.col("x"), csv.col("pressure")) else {
            continue;
        };
        if csv.col("y").is_some() || prof.blocks.len() < 2 {
            continue;
        }
        let xcol = csv.column(xk);
        let pcol = csv.column(pk);
        let (_, a0, b0) = prof.blocks[0];
        let x: Vec<f64> = xcol[a0..b0].to_vec();
        let t: Vec<f64> = prof.blocks.iter().map(|b| b.0).collect();
        let values: Vec<Vec<f64>> = prof
            .blocks
            .iter()
            .map(|&(_, a, b)| {
                let mut row = pcol[a..b].to_vec();
                row.resize(x.len(), f64::NAN);
                row
            })
            .collect();
        let path = plots.join(format!("xt_{name}.png"));
        xt_diagram(
            &path,
            &format!("Pressure along {name} (x-t diagram)"),
            &x,
            &t,
            &values,
            "pressure",
            xt_lines,
        )?;
        out.push(path);
    }
    Ok(out)
}

pub(super) fn plot_run(
    dir: &Path,
    analytic: &[(String, f64)],
    xt_lines: &[super::Series],
) -> Result<Vec<PathBuf>> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).with_context(|| format!("creating {}", plots.display()))?;
    let mut out = Vec::new();
    out.extend(plot_history(dir, &plots)?);
    out.extend(plot_probes(dir, &plots, analytic)?);
    out.extend(plot_profiles(dir, &plots, xt_lines)?);
    out.extend(plot_snapshots(dir, &plots)?);
    out.extend(plot_walls(dir, &plots)?);
    out.extend(super::view::plot_views(dir, &plots)?);
    Ok(out)
}

/// Seed 003's two radial steady-pressure curves (docs/theory.md section 12) for the steady
/// pressure `ps` (Pa) and projectile radius `a` (m), from the centre to `r_max` (m): radius in
/// mm, pressure in MPa, each label led by `prefix`.
pub fn radial_analytic_series(prefix: &str, ps: f64, a: f64, r_max: f64) -> [Series; 2] {
    use hugoniot::analytic::wilbeck::{
        radial_steady_pressure_cubic, radial_steady_pressure_gaussian,
    };
    let grid: Vec<f64> = (0..=200).map(|k| r_max * k as f64 / 200.0).collect();
    let mm: Vec<f64> = grid.iter().map(|r| r * 1e3).collect();
    let curve = |f: fn(f64, f64, f64) -> f64| grid.iter().map(|&r| f(ps, r, a) / 1e6).collect();
    [
        Series::new(
            format!("{prefix}p_s exp(-0.5 (r/a)^2), p_s = rho v^2 / 2"),
            mm.clone(),
            curve(radial_steady_pressure_gaussian),
        ),
        Series::new(
            format!("{prefix}p_s (1 - 3 x^2 + x^3), x = r/(2.58 a)"),
            mm,
            curve(radial_steady_pressure_cubic),
        ),
    ]
}

/// Per wall (`walls/NAME.csv`): `wall_NAME_centre.png` (the centre cell's contact pressure,
/// raw and low-passed at 1 MHz, with Wilbeck's p_H and the steady pressure of the run's
/// summary), `wall_NAME_map.png` (every gauge cell at the snapshot of largest total
/// pressure) and, when the run reached the steady window, `wall_NAME_steady.png` (the centre
/// cell and node from T/6 on, with the window's mean and the means of its first and last
/// thirds) and `wall_NAME_radial.png` (each
/// cell's steady pressure against its radius, with seed 003's two analytic curves).
fn plot_walls(dir: &Path, plots: &Path) -> Result<Vec<PathBuf>> {
    let walls = dir.join("walls");
    let Ok(entries) = std::fs::read_dir(&walls) else {
        return Ok(Vec::new());
    };
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv") && !n.ends_with("_map.csv") && !n.ends_with("_radial.csv"))
        .map(|n| n.trim_end_matches(".csv").to_string())
        .collect();
    names.sort();
    let metrics: serde_json::Value = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(serde_json::Value::Null);
    let metric = |name: &str, k: &str| metrics["metrics"][format!("wall.{name}.{k}")].as_f64();
    let mut out = Vec::new();
    for name in names {
        let Some(csv) = read_csv(&walls.join(format!("{name}.csv")))? else {
            continue;
        };
        let (Some(tc), Some(pc)) = (csv.col("time_s"), csv.col("centre_pressure_Pa")) else {
            continue;
        };
        let t = csv.column(tc);
        let p = csv.column(pc);
        let (tf, pf) = hugoniot::diagnostics::wall_gauge::low_pass(&t, &p, 1.0e6);
        let us = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<_>>();
        let mpa = |v: &[f64]| v.iter().map(|x| x / 1e6).collect::<Vec<_>>();
        let mut series = vec![
            Series::new("centre cell", us(&t), mpa(&p)),
            Series::new("centre cell, 1 MHz low-pass", us(&tf), mpa(&pf)),
        ];
        // The centre node (seed 003's plate reading), on a projectile long enough for a
        // steady state (older runs have no such column).
        if let (Some(nc), Some(_)) = (
            csv.col("centre_node_pressure_Pa"),
            metric(&name, "steady_pressure"),
        ) {
            series.push(Series::new(
                "centre node (seed 003's reading)",
                us(&t),
                mpa(&csv.column(nc)),
            ));
        }
        let mut hlines = Vec::new();
        if let Some(p_h) = metric(&name, "p_h") {
            hlines.push(("Wilbeck p_H".to_string(), p_h / 1e6));
        }
        if let Some(ps) = metric(&name, "steady_pressure") {
            hlines.push(("steady mean [T/3, 2T/3]".to_string(), ps / 1e6));
            if let Some(pn) = metric(&name, "steady_pressure_node") {
                hlines.push(("the node's steady mean".to_string(), pn / 1e6));
            }
            if let Some(pw) = metric(&name, "steady_pressure_wilbeck") {
                hlines.push(("Wilbeck rho v^2/2".to_string(), pw / 1e6));
            }
        }
        let path = plots.join(format!("wall_{name}_centre.png"));
        line_chart(
            &path,
            &format!("Wall `{name}`: contact pressure of the centre gauge cell"),
            "time [us]",
            "contact pressure [MPa]",
            &series,
            &hlines,
        )?;
        out.push(path);
        // The steady phase on its own scale (the shock peak dwarfs it above): from T/6 to
        // the end, with the window's mean and the means of its first and last thirds, over
        // those thirds (how far the window is from steady: `steady_drift`).
        if let (Some(a), Some(b), Some(ps)) = (
            metric(&name, "steady_window_start"),
            metric(&name, "steady_window_end"),
            metric(&name, "steady_pressure"),
        ) {
            // `series` is in us and MPa.
            let from = 0.5 * a * 1e6;
            let mut steady: Vec<Series> = series
                .iter()
                .map(|s| {
                    let (x, y) =
                        s.x.iter()
                            .zip(&s.y)
                            .filter(|(t, _)| **t >= from)
                            .map(|(t, v)| (*t, *v))
                            .unzip();
                    Series::new(s.label.clone(), x, y)
                })
                .collect();
            let third = (b - a) / 3.0;
            for (label, key, t0) in [
                ("mean of the window's first third", "steady_first_third", a),
                ("mean of its last third", "steady_last_third", b - third),
            ] {
                if let Some(m) = metric(&name, key) {
                    steady.push(Series::new(label, us(&[t0, t0 + third]), mpa(&[m, m])));
                }
            }
            let mut hl = vec![(
                format!("mean over [T/3, 2T/3]: {:.3} MPa", ps / 1e6),
                ps / 1e6,
            )];
            if let Some(pw) = metric(&name, "steady_pressure_wilbeck") {
                hl.push((format!("Wilbeck rho v^2/2: {:.3} MPa", pw / 1e6), pw / 1e6));
            }
            let drift = metric(&name, "steady_drift")
                .map(|d| format!(" (drift {:+.0}% over the window)", 100.0 * d))
                .unwrap_or_default();
            let path = plots.join(format!("wall_{name}_steady.png"));
            line_chart(
                &path,
                &format!("Wall `{name}`: the centre cell in the steady phase{drift}"),
                "time [us]",
                "contact pressure [MPa]",
                &steady,
                &hl,
            )?;
            out.push(path);
        }
        if let Some(map) = read_csv(&walls.join(format!("{name}_map.csv")))? {
            if let (Some(c_t), Some(c_u), Some(c_w), Some(c_p)) = (
                map.col("time_s"),
                map.col("cell_u_m"),
                map.col("cell_w_m"),
                map.col("pressure_Pa"),
            ) {
                // The snapshot with the largest summed pressure.
                let mut best: Option<(f64, f64)> = None;
                let mut sums: Vec<(f64, f64)> = Vec::new();
                for r in &map.rows {
                    match sums.last_mut() {
                        Some((tt, s)) if *tt == r[c_t] => *s += r[c_p],
                        _ => sums.push((r[c_t], r[c_p])),
                    }
                }
                for (tt, s) in sums {
                    if best.is_none_or(|(_, b)| s > b) {
                        best = Some((tt, s));
                    }
                }
                if let Some((tb, _)) = best {
                    let rows: Vec<&Vec<f64>> = map.rows.iter().filter(|r| r[c_t] == tb).collect();
                    let pts: Vec<[f64; 3]> = rows.iter().map(|r| [r[c_u], r[c_w], 0.0]).collect();
                    let vals: Vec<f64> = rows.iter().map(|r| r[c_p]).collect();
                    let path = plots.join(format!("wall_{name}_map.png"));
                    particle_map(
                        &path,
                        &format!(
                            "Wall `{name}`: contact pressure per gauge cell, t = {:.3} us",
                            tb * 1e6
                        ),
                        &pts,
                        &vals,
                        "pressure",
                    )?;
                    out.push(path);
                }
            }
        }
        if let (Some(radial), Some(ps), Some(a)) = (
            read_csv(&walls.join(format!("{name}_radial.csv")))?,
            metric(&name, "steady_pressure_wilbeck").or(metric(&name, "steady_pressure")),
            metric(&name, "projectile_radius"),
        ) {
            if let (Some(c_r), Some(c_p)) =
                (radial.col("radius_m"), radial.col("steady_pressure_Pa"))
            {
                let r = radial.column(c_r);
                let pr = radial.column(c_p);
                let rmax = r.iter().cloned().fold(0.0, f64::max);
                let mut series = vec![Series::new(
                    "gauge cells, mean over [T/3, 2T/3]",
                    r.iter().map(|x| x * 1e3).collect(),
                    mpa(&pr),
                )];
                series.extend(radial_analytic_series("", ps, a, rmax));
                let path = plots.join(format!("wall_{name}_radial.png"));
                line_chart(
                    &path,
                    &format!(
                        "Wall `{name}`: steady-state pressure against radius (a = {:.2} mm)",
                        a * 1e3
                    ),
                    "radius [mm]",
                    "steady pressure [MPa]",
                    &series,
                    &[],
                )?;
                out.push(path);
            }
        }
    }
    Ok(out)
}
