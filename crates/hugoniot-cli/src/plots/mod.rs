//! PNG plots of a run's output, drawn with `plotters` on its bitmap backend.
//!
//! Text is drawn with DejaVu Sans, embedded in the binary (`assets/DejaVuSans.ttf`,
//! Bitstream Vera license, see `assets/DejaVuSans.LICENSE`) and registered with plotters
//! at first use, so plotting needs no fontconfig or system fonts.
//!
//! Every axis is in engineering units ([`unit_for`]): GPa or MPa, mm, us or ms, m/s,
//! kg/m^3, J. The chart functions take values already in the units their labels name,
//! except [`particle_map`] and [`xt_diagram`], which take SI values and convert them.
//!
//! 1D particle maps are drawn as a line plot of the field against x (more readable than a
//! one-pixel coloured strip); 2D and 3D maps (x, y only) as coloured dots with a colour bar.

mod colormap;
mod run;
#[cfg(test)]
mod tests;
mod view;

use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

pub use colormap::ColorMap;
pub use run::radial_analytic_series;

/// A named line of a chart: points `(x[i], y[i])` in the chart's units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl Series {
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            label: label.into(),
            x,
            y,
        }
    }

    /// The points with both coordinates finite.
    fn points(&self) -> Vec<(f64, f64)> {
        self.x
            .iter()
            .zip(&self.y)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(&x, &y)| (x, y))
            .collect()
    }
}

const FONT: &str = "sans-serif";

/// Equal scales on x and y for a map with a colour bar (the plot area of `WIDTH` x `HEIGHT`
/// less its margins, label areas and bar): the shorter range widened about its middle to
/// the area's aspect ratio. Returns the area's width, pixels.
fn equal_scales(x0: &mut f64, x1: &mut f64, y0: &mut f64, y1: &mut f64) -> f64 {
    let (pw, ph) = (
        (WIDTH - 190 - 20 - 100) as f64,
        (HEIGHT - 60 - 60 - 20) as f64,
    );
    let (w, h) = (*x1 - *x0, *y1 - *y0);
    if w / h > pw / ph {
        let grow = 0.5 * (w * ph / pw - h);
        *y0 -= grow;
        *y1 += grow;
    } else {
        let grow = 0.5 * (h * pw / ph - w);
        *x0 -= grow;
        *x1 += grow;
    }
    pw
}
static FONT_ONCE: Once = Once::new();
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font with plotters (once per process).
fn ensure_font() {
    FONT_ONCE.call_once(|| {
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            // The bytes are a valid TTF, checked by the unit tests.
            let _ = plotters::style::register_font(FONT, style, DEJAVU_SANS);
        }
    });
}

fn perr<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plotting: {e}")
}

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 800;

/// Whether a field (or `probe.field` column, or `field_xx` component) is a pressure or
/// stress, in Pa.
pub fn is_pressure_like(field: &str) -> bool {
    let f = base_field(field);
    f.contains("pressure") || f.contains("stress") || f == "von_mises" || f == "sigma"
}

/// The field part of a column name: `probe.stress_xx` -> `stress_xx`.
fn base_field(field: &str) -> &str {
    field.rsplit('.').next().unwrap_or(field)
}

/// The field without a vector or tensor component suffix: `velocity_x` -> `velocity`.
fn strip_component(field: &str) -> &str {
    for suffix in [
        "_xx",
        "_yy",
        "_zz",
        "_xy",
        "_yz",
        "_zx",
        "_xz",
        "_yx",
        "_zy",
        "_x",
        "_y",
        "_z",
        "_magnitude",
    ] {
        if let Some(s) = field.strip_suffix(suffix) {
            if !s.is_empty() {
                return s;
            }
        }
    }
    field
}

/// The engineering unit of a field and the factor from SI to it: value_in_unit = SI * scale.
/// `max_abs` is the largest magnitude to show, in SI (it picks MPa over GPa, ms over us).
pub fn unit_for(field: &str, max_abs: f64) -> (&'static str, f64) {
    let f = strip_component(base_field(field));
    if is_pressure_like(f) {
        if max_abs.is_finite() && max_abs < 0.1e9 {
            return ("MPa", 1e-6);
        }
        return ("GPa", 1e-9);
    }
    match f {
        "time" | "t" => {
            if max_abs > 1e-3 {
                ("ms", 1e3)
            } else {
                ("us", 1e6)
            }
        }
        "x" | "y" | "z" | "s" | "position" | "smoothing_length" | "displacement" | "h" => {
            ("mm", 1e3)
        }
        "velocity" | "speed" | "v" => ("m/s", 1.0),
        "density" | "rho" => ("kg/m^3", 1.0),
        "plastic_strain" | "damage" | "energy_error" => ("", 1.0),
        "temperature" => ("K", 1.0),
        "sound_speed" => ("m/s", 1.0),
        _ if f.contains("energy") || f.contains("work") => {
            if max_abs >= 1e6 {
                ("MJ", 1e-6)
            } else if max_abs >= 1e3 {
                ("kJ", 1e-3)
            } else {
                ("J", 1.0)
            }
        }
        _ => ("", 1.0),
    }
}

/// A readable name for a field: `internal_energy` -> `internal energy`.
fn pretty(field: &str) -> String {
    field.replace('_', " ")
}

/// An axis label: `pressure (GPa)`, or the bare name for dimensionless quantities.
fn axis_label(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        pretty(name)
    } else {
        format!("{} ({unit})", pretty(name))
    }
}

/// Tick labels with as many decimals as the tick spacing needs, never in exponent form.
fn tick_formatter(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let step = ((hi - lo).abs() / 10.0).max(1e-300);
    let decimals = (-step.log10().floor()).clamp(0.0, 9.0) as usize;
    move |v: &f64| {
        let mut s = format!("{:.*}", decimals + 1, v);
        if s.contains('.') {
            s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        }
        // "-0" -> "0"
        if s == "-0" {
            s = "0".to_string();
        }
        s
    }
}

/// A number with `sig` significant digits, never in exponent form: 8.351, 425.7, 1000.
pub(crate) fn fmt_sig(v: f64, sig: i32) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let decimals = (sig - 1 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let mut s = format!("{:.*}", decimals, v);
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    s
}

/// The [lo, hi] range of the values, padded by a fraction on each side and never empty.
fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * hi.abs().max(lo.abs()) || span == 0.0 {
        let d = if hi.abs() > 0.0 { 0.05 * hi.abs() } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

/// A line chart. x and y are in the units named in the labels (the caller converts).
/// `hlines` are horizontal reference lines (label, y in the chart's unit), drawn dashed.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    hlines: &[(String, f64)],
) -> Result<()> {
    ensure_font();
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(perr)?;
    draw_line_chart(&root, title, x_label, y_label, series, hlines)?;
    root.present().map_err(perr)?;
    Ok(())
}

fn draw_line_chart(
    area: &DrawingArea<BitMapBackend, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    hlines: &[(String, f64)],
) -> Result<()> {
    let pts: Vec<(String, Vec<(f64, f64)>)> = series
        .iter()
        .map(|s| (s.label.clone(), s.points()))
        .filter(|(_, p)| !p.is_empty())
        .collect();
    let hl: Vec<&(String, f64)> = hlines.iter().filter(|h| h.1.is_finite()).collect();
    let (x0, x1) = padded_range(pts.iter().flat_map(|(_, p)| p.iter().map(|q| q.0)), 0.0);
    let (y0, mut y1) = padded_range(
        pts.iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.1))
            .chain(hl.iter().map(|h| h.1)),
        0.06,
    );
    // The legend goes in the corner where it hides no data, or failing that upper right
    // with head room made for it.
    let entries = pts.iter().filter(|(l, _)| !l.is_empty()).count()
        + hl.iter().filter(|h| !h.0.is_empty()).count();
    let longest = pts
        .iter()
        .map(|(l, _)| l.chars().count())
        .chain(hl.iter().map(|h| h.0.chars().count()))
        .max()
        .unwrap_or(0);
    let wf = ((10 * longest + 60) as f64 / (WIDTH - 140) as f64).min(0.9);
    let hf = ((23 * entries + 20) as f64 / (HEIGHT - 150) as f64).min(0.6);
    let mut legend_pos = SeriesLabelPosition::UpperRight;
    if entries > 0 {
        let corners = [
            (SeriesLabelPosition::UpperRight, true, true),
            (SeriesLabelPosition::UpperLeft, false, true),
            (SeriesLabelPosition::LowerRight, true, false),
            (SeriesLabelPosition::LowerLeft, false, false),
        ];
        let hidden = |right: bool, upper: bool| -> usize {
            let xs = if right {
                x1 - wf * (x1 - x0)
            } else {
                x0 + wf * (x1 - x0)
            };
            let ys = if upper {
                y1 - hf * (y1 - y0)
            } else {
                y0 + hf * (y1 - y0)
            };
            let in_x = |x: f64| if right { x >= xs } else { x <= xs };
            let in_y = |y: f64| if upper { y >= ys } else { y <= ys };
            pts.iter()
                .flat_map(|(_, p)| p.iter())
                .filter(|q| in_x(q.0) && in_y(q.1))
                .count()
                + hl.iter().filter(|h| in_y(h.1)).count()
        };
        match corners.iter().find(|c| hidden(c.1, c.2) == 0) {
            Some(c) => legend_pos = c.0.clone(),
            None => y1 += hf * (y1 - y0) / (1.0 - hf),
        }
    }
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(perr)?;
    let xf = tick_formatter(x0, x1);
    let yf = tick_formatter(y0, y1);
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
        .draw()
        .map_err(perr)?;
    if pts.is_empty() {
        area.draw(&Text::new(
            "no data",
            (WIDTH as i32 / 2 - 40, HEIGHT as i32 / 2),
            (FONT, 30),
        ))
        .map_err(perr)?;
    }
    let many = pts.len() > 8;
    for (k, (label, p)) in pts.iter().enumerate() {
        let color = if many {
            colormap::sequence_color(k, pts.len())
        } else {
            colormap::palette(k)
        };
        let style = color.stroke_width(2);
        let drawn = chart
            .draw_series(LineSeries::new(p.iter().copied(), style))
            .map_err(perr)?;
        if !label.is_empty() {
            drawn.label(label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
            });
        }
    }
    for (k, (label, y)) in hl.iter().enumerate() {
        let color = if label.is_empty() {
            RGBColor(150, 150, 150)
        } else if k == 0 {
            RGBColor(40, 40, 40)
        } else {
            colormap::palette(k + 3)
        };
        let style = ShapeStyle {
            color: color.to_rgba(),
            filled: false,
            stroke_width: if label.is_empty() { 1 } else { 2 },
        };
        let drawn = chart
            .draw_series(DashedLineSeries::new(
                vec![(x0, *y), (x1, *y)],
                10,
                6,
                style,
            ))
            .map_err(perr)?;
        if !label.is_empty() {
            drawn.label(label.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (9, 0)], style.stroke_width(3))
                    + PathElement::new(vec![(15, 0), (24, 0)], style.stroke_width(3))
            });
        }
    }
    let labelled = pts.iter().any(|(l, _)| !l.is_empty()) || hl.iter().any(|h| !h.0.is_empty());
    if labelled {
        chart
            .configure_series_labels()
            .position(legend_pos)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 18))
            .draw()
            .map_err(perr)?;
    }
    Ok(())
}

/// A vertical colour bar for `map`, labelled `label`, drawn in `area`.
fn draw_colorbar(
    area: &DrawingArea<BitMapBackend, Shift>,
    map: &ColorMap,
    label: &str,
    top: u32,
    bottom: u32,
) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_right(10)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..1.0, map.lo..map.hi)
        .map_err(perr)?;
    let yf = tick_formatter(map.lo, map.hi);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_desc(label)
        .y_label_formatter(&yf)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .draw()
        .map_err(perr)?;
    let n = 256;
    let dv = (map.hi - map.lo) / n as f64;
    chart
        .draw_series((0..n).map(|k| {
            let v0 = map.lo + k as f64 * dv;
            Rectangle::new(
                [(0.0, v0), (1.0, v0 + dv)],
                map.color(v0 + 0.5 * dv).filled(),
            )
        }))
        .map_err(perr)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0, map.lo), (1.0, map.hi)],
            BLACK.stroke_width(1),
        )))
        .map_err(perr)?;
    Ok(())
}

/// A particle map: points (SI metres, only x, y used) coloured by values (SI), `field` the
/// field name (e.g. "pressure"), which picks the unit and the colour map: diverging (blue
/// negative, white zero, red positive) for pressure and stress, viridis-like otherwise.
/// A 1D run (every y equal) is drawn as a line plot of the field against x instead.
/// Axes in mm; the title (with the time) is the caller's.
pub fn particle_map(
    path: &Path,
    title: &str,
    points: &[[f64; 3]],
    values: &[f64],
    field: &str,
) -> Result<()> {
    ensure_font();
    let mut data: Vec<([f64; 3], f64)> = points
        .iter()
        .zip(values)
        .filter(|(p, v)| v.is_finite() && p[0].is_finite() && p[1].is_finite())
        .map(|(p, &v)| (*p, v))
        .collect();
    let max_abs = data.iter().map(|d| d.1.abs()).fold(0.0, f64::max);
    let (unit, scale) = particle_unit(field, max_abs);
    let y_first = data.first().map(|d| d.0[1]).unwrap_or(0.0);
    let one_d = data.iter().all(|d| d.0[1] == y_first);
    if one_d {
        data.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]));
        let s = Series::new(
            "",
            data.iter().map(|d| d.0[0] * 1e3).collect(),
            data.iter().map(|d| d.1 * scale).collect(),
        );
        return line_chart(path, title, "x (mm)", &axis_label(field, unit), &[s], &[]);
    }

    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(perr)?;
    let (main, bar) = root.split_horizontally(WIDTH - 190);
    let scaled: Vec<f64> = data.iter().map(|d| d.1 * scale).collect();
    let map = ColorMap::for_values(&scaled, colormap::is_diverging(field));

    // Equal scales on x and y: widen the shorter range to the plot area's aspect ratio.
    let (mut x0, mut x1) = padded_range(data.iter().map(|d| d.0[0] * 1e3), 0.03);
    let (mut y0, mut y1) = padded_range(data.iter().map(|d| d.0[1] * 1e3), 0.03);
    let pw = equal_scales(&mut x0, &mut x1, &mut y0, &mut y1);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, (FONT, 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(perr)?;
    let xf = tick_formatter(x0, x1);
    let yf = tick_formatter(y0, y1);
    chart
        .configure_mesh()
        .x_desc("x (mm)")
        .y_desc("y (mm)")
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(perr)?;
    // A dot about the particle spacing across: the area per particle of the bounding box.
    let spacing_mm = typical_spacing(&data) * 1e3;
    let px_per_mm = pw / (x1 - x0);
    let radius = (0.5 * spacing_mm * px_per_mm).clamp(1.0, 12.0).ceil() as i32;
    // Draw the strongest values last, so a thin front is not hidden by its neighbours.
    let mut order: Vec<usize> = (0..data.len()).collect();
    if map.diverging {
        order.sort_by(|&a, &b| scaled[a].abs().total_cmp(&scaled[b].abs()));
    }
    chart
        .draw_series(order.iter().map(|&i| {
            let d = &data[i];
            Circle::new(
                (d.0[0] * 1e3, d.0[1] * 1e3),
                radius,
                map.color(scaled[i]).filled(),
            )
        }))
        .map_err(perr)?;
    draw_colorbar(&bar, &map, &axis_label(field, unit), 68, 80)?;
    root.present().map_err(perr)?;
    Ok(())
}

/// The median nearest-neighbour distance (m) of a sample of the points, in x-y.
fn typical_spacing(data: &[([f64; 3], f64)]) -> f64 {
    let n = data.len();
    if n < 2 {
        return 1e-3;
    }
    let stride = (n / 200).max(1);
    let mut d: Vec<f64> = (0..n)
        .step_by(stride)
        .map(|i| {
            let p = data[i].0;
            data.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| (q.0[0] - p[0]).powi(2) + (q.0[1] - p[1]).powi(2))
                .filter(|&r2| r2 > 0.0)
                .fold(f64::INFINITY, f64::min)
        })
        .filter(|r2| r2.is_finite())
        .collect();
    if d.is_empty() {
        return 1e-3;
    }
    d.sort_by(|a, b| a.total_cmp(b));
    d[d.len() / 2].sqrt()
}

/// The unit of a snapshot field: as [`unit_for`], except that a particle's internal energy
/// is per unit mass (kJ/kg).
fn particle_unit(field: &str, max_abs: f64) -> (&'static str, f64) {
    match strip_component(field) {
        "internal_energy" | "specific_internal_energy" => ("kJ/kg", 1e-3),
        _ => unit_for(field, max_abs),
    }
}

/// An x-t diagram: a 2D image of `values[k][i]` at times `t[k]` (s) and positions `x[i]` (m),
/// diverging colour map for pressure and stress (viridis otherwise), a colour bar, axes in
/// mm and us (ms when t ends after 1 ms), with `lines` drawn over it (x in mm, y in us).
pub fn xt_diagram(
    path: &Path,
    title: &str,
    x: &[f64],
    t: &[f64],
    values: &[Vec<f64>],
    field: &str,
    lines: &[Series],
) -> Result<()> {
    ensure_font();
    if x.is_empty() || t.is_empty() {
        return line_chart(path, title, "x (mm)", "time (us)", &[], &[]);
    }
    let t_end = t
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let (tu, ts) = unit_for("time", t_end);
    let max_abs = values
        .iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let (unit, scale) = unit_for(field, max_abs);
    let flat: Vec<f64> = values.iter().flatten().map(|v| v * scale).collect();
    let map = ColorMap::for_values(&flat, colormap::is_diverging(field));

    // Cell edges halfway between samples.
    let edges = |c: &[f64], s: f64| -> Vec<f64> {
        let c: Vec<f64> = c.iter().map(|v| v * s).collect();
        let n = c.len();
        let mut e = Vec::with_capacity(n + 1);
        if n == 1 {
            return vec![c[0] - 0.5, c[0] + 0.5];
        }
        e.push(c[0] - 0.5 * (c[1] - c[0]));
        for i in 0..n - 1 {
            e.push(0.5 * (c[i] + c[i + 1]));
        }
        e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
        e
    };
    let xe = edges(x, 1e3);
    let te = edges(t, ts);
    let (x0, x1) = (xe[0].min(xe[xe.len() - 1]), xe[0].max(xe[xe.len() - 1]));
    let (t0, t1) = (te[0].min(te[te.len() - 1]), te[0].max(te[te.len() - 1]));

    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(perr)?;
    let (main, bar) = root.split_horizontally(WIDTH - 190);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, (FONT, 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(x0..x1, t0..t1)
        .map_err(perr)?;
    let xf = tick_formatter(x0, x1);
    let yf = tick_formatter(t0, t1);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (mm)")
        .y_desc(format!("time ({tu})"))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .draw()
        .map_err(perr)?;
    let mut cells = Vec::new();
    for (k, row) in values.iter().enumerate().take(t.len()) {
        for (i, v) in row.iter().enumerate().take(x.len()) {
            if v.is_finite() {
                cells.push(Rectangle::new(
                    [(xe[i], te[k]), (xe[i + 1], te[k + 1])],
                    map.color(v * scale).filled(),
                ));
            }
        }
    }
    chart.draw_series(cells).map_err(perr)?;
    let us_to_chart = ts / 1e6;
    for (k, s) in lines.iter().enumerate() {
        let p: Vec<(f64, f64)> = s
            .points()
            .into_iter()
            .map(|(a, b)| (a, b * us_to_chart))
            .collect();
        if p.is_empty() {
            continue;
        }
        let color = if k == 0 { BLACK } else { colormap::palette(k) };
        let drawn = chart
            .draw_series(LineSeries::new(p, color.stroke_width(2)))
            .map_err(perr)?;
        if !s.label.is_empty() {
            drawn.label(s.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
            });
        }
    }
    if lines.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 18))
            .draw()
            .map_err(perr)?;
    }
    draw_colorbar(&bar, &map, &axis_label(field, unit), 68, 80)?;
    root.present().map_err(perr)?;
    Ok(())
}

/// Everything a finished run's output directory can show, written to DIR/plots/*.png;
/// returns the files written. `analytic` holds reference values, each named
/// `"<column>: <label>"` after a `probes.csv` column (e.g. `"free_surface.velocity_x: v_fs"`),
/// in SI; each is drawn as a dashed line on that column's probe chart. Missing files are
/// skipped; a file that cannot be read is reported as an error.
pub fn plot_run(dir: &Path, analytic: &[(String, f64)]) -> Result<Vec<PathBuf>> {
    run::plot_run(dir, analytic, &[])
}

/// [`plot_run`], with `xt_lines` (x in mm, t in us: analytic wave paths) drawn over the
/// x-t diagrams of 1D profiles.
pub fn plot_run_with_paths(
    dir: &Path,
    analytic: &[(String, f64)],
    xt_lines: &[Series],
) -> Result<Vec<PathBuf>> {
    run::plot_run(dir, analytic, xt_lines)
}
