//! `plots/view_<name>_<time>.png`: each view a run recorded in `views/` (hugoniot::view),
//! drawn as a projection: the walls as outlined rectangles behind everything, then the FE
//! bodies' exterior faces (flat Lambert grey, lit from behind the viewer) and the particles (dots coloured by speed,
//! m/s) back to front (painter's algorithm).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use hugoniot::view::View;
use plotters::prelude::*;

use super::{
    draw_colorbar, ensure_font, equal_scales, padded_range, perr, tick_formatter, ColorMap,
};
use super::{FONT, HEIGHT, WIDTH};

#[cfg(test)]
mod tests;

/// Every `views/*.json` of the run in `dir`, drawn into `plots`.
pub(super) fn plot_views(dir: &Path, plots: &Path) -> Result<Vec<PathBuf>> {
    let Ok(entries) = std::fs::read_dir(dir.join("views")) else {
        return Ok(Vec::new());
    };
    let mut files: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let view = View::read(&f)?;
        let stem = f.file_stem().unwrap_or_default().to_string_lossy();
        let png = plots.join(format!("{stem}.png"));
        view_png(&png, &view).with_context(|| format!("drawing {}", png.display()))?;
        out.push(png);
    }
    Ok(out)
}

fn d3(a: &[f32; 3]) -> [f64; 3] {
    a.map(f64::from)
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// An axis's label: the coordinate it runs along (`x`, `-z`), else its direction.
fn axis_name(v: &[f64; 3]) -> String {
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        if v[k].abs() > 0.9999 {
            return if v[k] > 0.0 {
                name.to_string()
            } else {
                format!("-{name}")
            };
        }
    }
    format!("along ({:.2}, {:.2}, {:.2})", v[0], v[1], v[2])
}

/// A primitive to paint: a face (its grey) or a particle (its speed), at a depth.
enum Item {
    Face([(f64, f64); 4], u8),
    Dot((f64, f64), f64),
}

/// One view's picture.
pub fn view_png(path: &Path, view: &View) -> Result<()> {
    ensure_font();
    let (r, u, d) = (view.right, view.up, view.direction);
    let all = view
        .points
        .iter()
        .map(d3)
        .chain(view.faces.iter().flatten().map(d3))
        .chain(view.walls.iter().flat_map(|w| w.corners));
    let (mut x0, mut x1) = padded_range(all.clone().map(|p| dot(&p, &r)), 0.03);
    let (mut y0, mut y1) = padded_range(all.map(|p| dot(&p, &u)), 0.03);
    // mm, or m for a scene over 2 m.
    let (unit, s) = if (x1 - x0).max(y1 - y0) > 2.0 {
        ("m", 1.0)
    } else {
        ("mm", 1e3)
    };
    (x0, x1, y0, y1) = (x0 * s, x1 * s, y0 * s, y1 * s);
    let pw = equal_scales(&mut x0, &mut x1, &mut y0, &mut y1);
    let at = |p: &[f64; 3]| (dot(p, &r) * s, dot(p, &u) * s);

    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(perr)?;
    let (main, bar) = root.split_horizontally(WIDTH - 190);
    let mirrored = match view.mirrored {
        0 => String::new(),
        1 => ", mirrored across the symmetry plane".to_string(),
        k => format!(", mirrored across {k} symmetry planes"),
    };
    let title = format!(
        "View from {}, t = {} ms{mirrored}",
        view.name,
        super::fmt_sig(view.time * 1e3, 4)
    );
    let mut chart = ChartBuilder::on(&main)
        .caption(title, (FONT, 26))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(perr)?;
    let (xf, yf) = (tick_formatter(x0, x1), tick_formatter(y0, y1));
    chart
        .configure_mesh()
        .x_desc(format!("{} ({unit})", axis_name(&r)))
        .y_desc(format!("{} ({unit})", axis_name(&u)))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(perr)?;
    let area = chart.plotting_area();

    // The walls, behind everything.
    for wall in &view.walls {
        let c = wall.corners.map(|p| at(&p));
        area.draw(&Polygon::new(c.to_vec(), RGBColor(205, 215, 230).filled()))
            .map_err(perr)?;
        let mut ring = c.to_vec();
        ring.push(c[0]);
        area.draw(&PathElement::new(
            ring,
            RGBColor(60, 70, 110).stroke_width(3),
        ))
        .map_err(perr)?;
    }

    let speeds: Vec<f64> = view.speeds.iter().map(|&v| f64::from(v)).collect();
    let map = ColorMap::for_values(&speeds, false);
    // The light comes from behind the viewer, a little from the upper left, so that
    // faces at the same angle to the view differ (two-sided: |n . light|).
    let light = {
        let l = [0, 1, 2].map(|k| d[k] - 0.5 * u[k] + 0.3 * r[k]);
        let n = dot(&l, &l).sqrt();
        l.map(|x| x / n)
    };
    let mut items: Vec<(f64, Item)> = Vec::with_capacity(view.points.len() + view.faces.len());
    for q in &view.faces {
        let c = q.map(|p| d3(&p));
        let e1 = [0, 1, 2].map(|k| c[2][k] - c[0][k]);
        let e2 = [0, 1, 2].map(|k| c[3][k] - c[1][k]);
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let len = dot(&n, &n).sqrt();
        let lambert = if len > 0.0 {
            dot(&n, &light).abs() / len
        } else {
            0.0
        };
        let grey = (70.0 + 160.0 * lambert).round() as u8;
        let depth = c.iter().map(|p| dot(p, &d)).sum::<f64>() / 4.0;
        items.push((depth, Item::Face(c.map(|p| at(&p)), grey)));
    }
    for (p, v) in view.points.iter().zip(&speeds) {
        let p = d3(p);
        items.push((dot(&p, &d), Item::Dot(at(&p), *v)));
    }
    // Back to front: the farthest (largest depth along the view direction) first.
    items.sort_by(|a, b| b.0.total_cmp(&a.0));
    let radius = (0.5 * view.spacing * s * pw / (x1 - x0))
        .clamp(1.0, 12.0)
        .ceil() as i32;
    for (_, item) in &items {
        match item {
            Item::Face(c, g) => {
                let grey = RGBColor(*g, *g, *g);
                area.draw(&Polygon::new(c.to_vec(), grey.filled()))
                    .map_err(perr)?;
                let mut ring = c.to_vec();
                ring.push(c[0]);
                area.draw(&PathElement::new(
                    ring,
                    RGBColor(40, 40, 40).stroke_width(1),
                ))
                .map_err(perr)?;
            }
            Item::Dot(p, v) => {
                area.draw(&Circle::new(*p, radius, map.color(*v).filled()))
                    .map_err(perr)?;
            }
        }
    }
    draw_colorbar(&bar, &map, "speed (m/s)", 68, 80)?;
    root.present().map_err(perr)?;
    Ok(())
}
