//! Field values of a particle, and SPH interpolants at a point (probes with
//! `follow = "point"` and profiles; docs/scenario.md: density as sum_j m_j W(x - x_j, h_j),
//! any other field f as sum_j (m_j/rho_j) f_j W(x - x_j, h_j), not Shepard-normalised).

use crate::kernel::{Kernel, SUPPORT};
use crate::neighbors::CellGrid;
use crate::particles::{von_mises, Particles};
use crate::scenario::Field;

const AXES: [&str; 3] = ["x", "y", "z"];
const TENSOR: [&str; 6] = ["xx", "yy", "zz", "xy", "yz", "zx"];

/// Column suffixes of a field: `["x", "y"]` for a 2D vector, `["xx", ...]` for the stress
/// tensor, `[""]` for a scalar.
pub fn components(field: Field, dim: usize) -> Vec<&'static str> {
    match field {
        Field::Position | Field::Velocity => AXES[..dim].to_vec(),
        Field::Stress => TENSOR.to_vec(),
        _ => vec![""],
    }
}

/// Column names `<prefix><field>[_<component>]`.
pub fn column_names(prefix: &str, field: Field, dim: usize) -> Vec<String> {
    components(field, dim)
        .into_iter()
        .map(|c| {
            if c.is_empty() {
                format!("{prefix}{}", field.name())
            } else {
                format!("{prefix}{}_{c}", field.name())
            }
        })
        .collect()
}

/// Push the value(s) of `field` at particle i onto `out` (as many as `components`).
pub fn particle_field<const D: usize>(
    p: &Particles<D>,
    i: usize,
    field: Field,
    out: &mut Vec<f64>,
) {
    match field {
        Field::Pressure => out.push(p.pressure[i]),
        Field::Density => out.push(p.rho[i]),
        Field::Position => out.extend_from_slice(&p.x[i]),
        Field::Velocity => out.extend_from_slice(&p.v[i]),
        Field::VelocityComponent(k) => out.push(if k < D { p.v[i][k] } else { 0.0 }),
        Field::PositionComponent(k) => out.push(if k < D { p.x[i][k] } else { 0.0 }),
        Field::InternalEnergy => out.push(p.e[i]),
        Field::Temperature => out.push(p.temperature[i]),
        Field::VonMises => out.push(von_mises(&p.stress_dev[i])),
        Field::PlasticStrain => out.push(p.plastic_strain[i]),
        Field::Stress => {
            let s = p.stress_dev[i];
            let q = p.pressure[i];
            out.extend_from_slice(&[s[0] - q, s[1] - q, s[2] - q, s[3], s[4], s[5]]);
        }
        Field::SmoothingLength => out.push(p.h[i]),
        Field::Damage => out.push(p.damage[i]),
        Field::Body => out.push(p.body[i] as f64),
    }
}

/// SPH interpolant of `fields` at point `x` (pushes every component onto `out`).
pub fn interpolate<const D: usize>(
    p: &Particles<D>,
    grid: &CellGrid<D>,
    kernel: &Kernel,
    x: &[f64; D],
    fields: &[Field],
    out: &mut Vec<f64>,
) {
    let start = out.len();
    let width: usize = fields.iter().map(|&f| components(f, D).len()).sum();
    out.resize(start + width, 0.0);
    let mut tmp = Vec::with_capacity(8);
    grid.for_each_candidate(x, |j| {
        let r2: f64 = (0..D).map(|k| (x[k] - p.x[j][k]).powi(2)).sum();
        let hj = p.h[j];
        if r2 >= (SUPPORT * hj).powi(2) {
            return;
        }
        let w = kernel.w(r2.sqrt(), hj);
        let mut col = start;
        for &f in fields {
            tmp.clear();
            if f == Field::Density {
                tmp.push(p.mass[j] * w);
            } else {
                particle_field(p, j, f, &mut tmp);
                let vol = p.mass[j] / p.rho[j] * w;
                for v in tmp.iter_mut() {
                    *v *= vol;
                }
            }
            for v in &tmp {
                out[col] += v;
                col += 1;
            }
        }
    });
}
