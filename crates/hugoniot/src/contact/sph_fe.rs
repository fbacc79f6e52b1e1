//! Penalty contact between the particles of an SPH body and the exterior faces of a
//! finite-element body (docs/theory.md section 15.4): node-to-surface, the particles as
//! the secondary nodes (as OpenRadioss' TYPE7 interface takes SPH particles).
//!
//! Each step, every particle within the gap g of an exterior face, on its outer side or
//! less than half the element's thickness behind it, is projected onto the face's plane;
//! where the projection falls inside the face, the penetration delta = g - d (d the
//! signed distance from the face, outward positive) gives the force k delta along the
//! face's outward normal on the particle, and minus that force on the face's four nodes,
//! shared by the bilinear shape functions at the projection point (so that the forces sum
//! to zero and the moments about the projection point too). A particle that sees several
//! faces takes the nearest. The faces are those of the elements still there: they are
//! found again when an element erodes.
//!
//! The stiffness is k = s max(K A^2 / V, mu / dt^2), s the scenario's `stiffness` (0.1 by
//! default, seed 002's penalty factor), K = rho c^2 the bulk modulus of the face's element,
//! A the face's area, V the element's volume (LS-DYNA's segment stiffness for solids,
//! SOFT = 0), and mu / dt^2 with the step and the reduced mass mu = m_p m_f / (m_p + m_f)
//! of the particle and the face at the projection point, m_f = 1 / sum_c w_c^2 / m_c over
//! its nodes (LS-DYNA's soft-constraint stiffness, SOFT = 1, on the masses of the secondary
//! node and the segment; Hallquist, LS-DYNA Theory Manual, "Contact-impact algorithm"):
//! the larger of the two, so that neither a light particle against a stiff face nor a
//! heavy one against a soft face penetrates far. The reduced mass matters where a particle
//! outweighs the face's nodes (water at the shell's spacing weighs several times a
//! node of a 4 mm ABS wall): the particle's own mass there would make the spring too stiff
//! for the nodes' step, and the shell's elements invert. With s <= 1 the pair's
//! oscillator stays within the explicit step's stability (k dt^2 / mu <= 1 < 4).

use crate::fe::hex::{self, cross, dot, sub, FACES};
use crate::fe::FeBody;
use std::collections::HashMap;

/// One `[[contacts]]` entry between an SPH body and an FE body.
#[derive(Debug, Clone)]
pub struct SphFeContact {
    /// The SPH body's index (`Particles::body`).
    pub sph_body: u16,
    /// The FE body's index in `Simulation::fe`.
    pub fe_body: usize,
    /// The penalty factor s (dimensionless).
    pub stiffness: f64,
    /// The contact distance g, m.
    pub gap: f64,
    /// The exterior faces (element, local face) and how many elements had failed when
    /// they were found.
    faces: Vec<(u32, u8)>,
    failed_seen: usize,
    /// The force the particles exert on the FE body at the last evaluation, N.
    pub force_on_fe: [f64; 3],
    /// The particles in contact at the last evaluation.
    pub active: usize,
    /// The energy stored in the penalty springs at the last evaluation, J.
    pub spring_energy: f64,
}

/// A face at the current configuration.
struct Face {
    nodes: [u32; 4],
    p: [[f64; 3]; 4],
    centre: [f64; 3],
    normal: [f64; 3],
    /// K A^2 / V of its element, N/m.
    segment_stiffness: f64,
    /// Half the element's thickness normal to the face, m.
    half_depth: f64,
}

impl SphFeContact {
    pub fn new(sph_body: u16, fe_body: usize, stiffness: f64, gap: f64) -> Self {
        SphFeContact {
            sph_body,
            fe_body,
            stiffness,
            gap,
            faces: Vec::new(),
            failed_seen: usize::MAX,
            force_on_fe: [0.0; 3],
            active: 0,
            spring_energy: 0.0,
        }
    }

    /// The contact forces at the current positions: added to the accelerations `acc` of
    /// the first `n` particles (positions `x`, masses `mass`, bodies `body`) and to the FE
    /// body's nodal forces. `dt` is the step (infinite before the first).
    #[allow(clippy::too_many_arguments)]
    pub fn apply<const D: usize>(
        &mut self,
        x: &[[f64; D]],
        mass: &[f64],
        body: &[u16],
        n: usize,
        fe: &mut FeBody,
        dt: f64,
        acc: &mut [[f64; D]],
    ) {
        assert!(D == 3, "SPH-FE contact is three-dimensional");
        let failed = fe.failed();
        if failed != self.failed_seen {
            let alive: Vec<bool> = fe.elements.iter().map(|e| e.alive()).collect();
            self.faces = fe.mesh.exterior_faces(&alive);
            self.failed_seen = failed;
        }
        let faces: Vec<Face> = self
            .faces
            .iter()
            .map(|&(e, f)| {
                let c = fe.mesh.elements[e as usize];
                let nodes = FACES[f as usize].map(|l| c[l]);
                let p = nodes.map(|k| fe.x[k as usize]);
                let a = hex::face_area_vector(p);
                let area = hex::norm(a);
                let el = &fe.elements[e as usize];
                let k_bulk = el.rho * el.c * el.c;
                Face {
                    nodes,
                    p,
                    centre: std::array::from_fn(|k| 0.25 * (p[0][k] + p[1][k] + p[2][k] + p[3][k])),
                    normal: a.map(|v| v / area),
                    segment_stiffness: k_bulk * area * area / el.volume,
                    half_depth: 0.5 * el.volume / area,
                }
            })
            .collect();
        // The faces in a grid of cells of the largest face's extent plus the gap.
        let mut cell = self.gap;
        for f in &faces {
            for k in 0..4 {
                cell = cell.max(hex::norm(sub(f.p[k], f.centre)) * 2.0);
            }
        }
        let key = |p: [f64; 3]| p.map(|v| (v / cell).floor() as i64);
        let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for (i, f) in faces.iter().enumerate() {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for q in &f.p {
                for k in 0..3 {
                    lo[k] = lo[k].min(q[k] - self.gap);
                    hi[k] = hi[k].max(q[k] + self.gap);
                }
            }
            let (a, b) = (key(lo), key(hi));
            for cx in a[0]..=b[0] {
                for cy in a[1]..=b[1] {
                    for cz in a[2]..=b[2] {
                        grid.entry([cx, cy, cz]).or_default().push(i as u32);
                    }
                }
            }
        }
        let mut total = [0.0; 3];
        let mut active = 0;
        let mut energy = 0.0;
        for i in 0..n {
            if body[i] != self.sph_body {
                continue;
            }
            let xi = [x[i][0], x[i][1], x[i][2]];
            let Some(list) = grid.get(&key(xi)) else {
                continue;
            };
            // The nearest face whose plane projection holds the particle.
            let mut best: Option<(f64, u32)> = None;
            for &fi in list {
                let f = &faces[fi as usize];
                let d = dot(sub(xi, f.centre), f.normal);
                if d >= self.gap || d <= -f.half_depth {
                    continue;
                }
                let xp: [f64; 3] = std::array::from_fn(|k| xi[k] - d * f.normal[k]);
                let inside = (0..4).all(|k| {
                    let e = sub(f.p[(k + 1) % 4], f.p[k]);
                    dot(cross(e, sub(xp, f.p[k])), f.normal) >= -1e-12 * dot(e, e)
                });
                if inside && best.is_none_or(|(bd, _)| d.abs() < bd.abs()) {
                    best = Some((d, fi));
                }
            }
            let Some((d, fi)) = best else {
                continue;
            };
            let f = &faces[fi as usize];
            let m = mass[i];
            let xp: [f64; 3] = std::array::from_fn(|a| xi[a] - d * f.normal[a]);
            let w = bilinear_weights(&f.p, xp);
            // The face's inertia at the point (a force F there moves it as a mass
            // 1 / sum w_c^2 / m_c would), and the pair's reduced mass.
            let m_face = 1.0
                / w.iter()
                    .zip(&f.nodes)
                    .map(|(wc, &nd)| wc * wc / fe.mass[nd as usize].max(f64::MIN_POSITIVE))
                    .sum::<f64>();
            let mu = m * m_face / (m + m_face);
            let k = self.stiffness
                * f.segment_stiffness.max(if dt.is_finite() && dt > 0.0 {
                    mu / (dt * dt)
                } else {
                    0.0
                });
            let delta = self.gap - d;
            let force = k * delta;
            energy += 0.5 * k * delta * delta;
            active += 1;
            for a in 0..3 {
                acc[i][a] += force * f.normal[a] / m;
            }
            for (c, &node) in f.nodes.iter().enumerate() {
                for a in 0..3 {
                    let fa = w[c] * force * f.normal[a];
                    fe.force[node as usize][a] -= fa;
                    total[a] -= fa;
                }
            }
        }
        self.force_on_fe = total;
        self.active = active;
        self.spring_energy = energy;
    }
}

/// The bilinear shape functions of a quadrilateral face (corners in `FACES` order,
/// natural coordinates (-1,-1), (1,-1), (1,1), (-1,1)) at the point of its surface
/// nearest `xp`: Gauss-Newton on the bilinear map, clamped to the face.
fn bilinear_weights(p: &[[f64; 3]; 4], xp: [f64; 3]) -> [f64; 4] {
    const C: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    let shape = |s: f64, t: f64| C.map(|c| 0.25 * (1.0 + c[0] * s) * (1.0 + c[1] * t));
    let (mut s, mut t) = (0.0f64, 0.0f64);
    for _ in 0..4 {
        let n = shape(s, t);
        let mut r = [0.0; 3];
        let mut ds = [0.0; 3];
        let mut dt = [0.0; 3];
        for k in 0..4 {
            for a in 0..3 {
                r[a] += n[k] * p[k][a];
                ds[a] += 0.25 * C[k][0] * (1.0 + C[k][1] * t) * p[k][a];
                dt[a] += 0.25 * C[k][1] * (1.0 + C[k][0] * s) * p[k][a];
            }
        }
        let r = sub(r, xp);
        let (a11, a12, a22) = (dot(ds, ds), dot(ds, dt), dot(dt, dt));
        let (b1, b2) = (-dot(ds, r), -dot(dt, r));
        let det = a11 * a22 - a12 * a12;
        if det.abs() < f64::MIN_POSITIVE {
            break;
        }
        s = (s + (a22 * b1 - a12 * b2) / det).clamp(-1.0, 1.0);
        t = (t + (a11 * b2 - a12 * b1) / det).clamp(-1.0, 1.0);
    }
    shape(s, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_weights_reproduce_the_point_and_sum_to_one() {
        let p = [
            [0.0, 0.0, 0.0],
            [2.0, 0.1, 0.0],
            [2.2, 1.5, 0.1],
            [-0.1, 1.2, 0.0],
        ];
        let xp = [1.1, 0.7, 0.05];
        let w = bilinear_weights(&p, xp);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        let back: [f64; 3] = std::array::from_fn(|a| (0..4).map(|k| w[k] * p[k][a]).sum());
        // In the face's plane the point is reproduced (its normal offset is not).
        assert!(
            (back[0] - xp[0]).abs() < 1e-3 && (back[1] - xp[1]).abs() < 1e-3,
            "{back:?}"
        );
        assert!(w.iter().all(|&v| v > 0.0));
    }
}
