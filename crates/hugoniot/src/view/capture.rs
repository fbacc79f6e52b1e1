//! A `View` of a simulation: particles, FE exterior faces and walls, mirrored across the
//! symmetry planes.

use super::{camera, dot, View, ViewWall};
use crate::fe::hex::FACES;
use crate::math::to3;
use crate::scenario::{Discretization, Scenario, ViewSpec};
use crate::simulation::Simulation;

/// A plane as (point, unit normal).
type Mirror = ([f64; 3], [f64; 3]);

fn reflect(x: &[f64; 3], (p, n): &Mirror) -> [f64; 3] {
    let d = 2.0 * ((x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2]);
    [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]]
}

/// Append the mirror image of every item across each plane in turn (2^planes copies).
fn mirror_all<T: Clone>(items: &mut Vec<T>, planes: &[Mirror], image: impl Fn(&T, &Mirror) -> T) {
    for m in planes {
        let copies: Vec<T> = items.iter().map(|x| image(x, m)).collect();
        items.extend(copies);
    }
}

fn mirrors(sc: &Scenario) -> Vec<Mirror> {
    sc.symmetry_planes
        .iter()
        .filter_map(|p| {
            let n = super::unit(&[p.normal[0], p.normal[1], p.normal[2]])?;
            Some(([p.point[0], p.point[1], p.point[2]], n))
        })
        .collect()
}

fn f32s(x: &[f64; 3]) -> [f32; 3] {
    x.map(|c| c as f32)
}

/// The view `spec` of `sim` now (3D; `sc` its scenario).
pub fn capture<const D: usize>(sim: &Simulation<D>, sc: &Scenario, spec: &ViewSpec) -> View {
    let cam = camera(sc, &spec.from);
    let planes = mirrors(sc);
    let p = &sim.sph.particles;
    let mut parts: Vec<([f64; 3], f32)> =
        p.x.iter()
            .zip(&p.v)
            .map(|(x, v)| {
                let v = to3(v);
                (to3(x), dot(&v, &v).sqrt() as f32)
            })
            .collect();
    mirror_all(&mut parts, &planes, |(x, s), m| (reflect(x, m), *s));

    // The exterior faces of the live elements, less those on a symmetry plane (inside
    // the whole body).
    let mut faces: Vec<[[f64; 3]; 4]> = Vec::new();
    for body in &sim.fe {
        let alive: Vec<bool> = body.elements.iter().map(|e| e.alive()).collect();
        let size = body.elements.iter().map(|e| e.length).fold(0.0, f64::max);
        for (e, f) in body.mesh.exterior_faces(&alive) {
            let nodes = &body.mesh.elements[e as usize];
            let quad = FACES[f as usize].map(|l| body.x[nodes[l] as usize]);
            let on_plane = planes.iter().any(|(pp, n)| {
                quad.iter().all(|c| {
                    let d = [c[0] - pp[0], c[1] - pp[1], c[2] - pp[2]];
                    dot(&d, n).abs() <= 1e-6 * size.max(1e-12)
                })
            });
            if !on_plane {
                faces.push(quad);
            }
        }
    }
    mirror_all(&mut faces, &planes, |q, m| q.map(|c| reflect(&c, m)));

    let walls = sim
        .contact
        .walls
        .iter()
        .map(|w| wall_rectangle(w, &parts, &faces))
        .collect();
    let spacing = sc
        .bodies
        .iter()
        .filter(|b| b.discretization == Discretization::Sph)
        .map(|b| b.spacing)
        .fold(f64::INFINITY, f64::min);
    View {
        name: spec.name.clone(),
        time: sim.time,
        direction: cam.direction,
        up: cam.up,
        right: cam.right,
        mirrored: planes.len(),
        spacing: if spacing.is_finite() { spacing } else { 0.0 },
        points: parts.iter().map(|(x, _)| f32s(x)).collect(),
        speeds: parts.iter().map(|(_, s)| *s).collect(),
        faces: faces.iter().map(|q| q.map(|c| f32s(&c))).collect(),
        walls,
    }
}

/// A wall's rectangle: its extent, or for an infinite wall the scene's extent along its
/// tangents (10 % wider).
fn wall_rectangle<const D: usize>(
    w: &crate::contact::walls::Wall<D>,
    parts: &[([f64; 3], f32)],
    faces: &[[[f64; 3]; 4]],
) -> ViewWall {
    let o = to3(&w.point);
    let t: Vec<[f64; 3]> = w.tangents.iter().map(to3).collect();
    let (t1, t2) = (t[0], t.get(1).copied().unwrap_or([0.0; 3]));
    let (lo, hi) = match &w.half_extent {
        Some(h) => (
            [-h[0], -h.get(1).copied().unwrap_or(0.0)],
            [h[0], h.get(1).copied().unwrap_or(0.0)],
        ),
        None => {
            let mut lo = [f64::INFINITY; 2];
            let mut hi = [f64::NEG_INFINITY; 2];
            let all = parts
                .iter()
                .map(|p| p.0)
                .chain(faces.iter().flatten().copied());
            for x in all {
                let d = [x[0] - o[0], x[1] - o[1], x[2] - o[2]];
                for (k, tk) in [t1, t2].iter().enumerate() {
                    let u = dot(&d, tk);
                    lo[k] = lo[k].min(u);
                    hi[k] = hi[k].max(u);
                }
            }
            if lo[0] > hi[0] {
                ([-1.0; 2], [1.0; 2])
            } else {
                let pad = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
                ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad])
            }
        }
    };
    let at = |a: f64, b: f64| [0, 1, 2].map(|k| o[k] + a * t1[k] + b * t2[k]);
    ViewWall {
        name: w.name.clone(),
        corners: [
            at(lo[0], lo[1]),
            at(hi[0], lo[1]),
            at(hi[0], hi[1]),
            at(lo[0], hi[1]),
        ],
        bounded: w.half_extent.is_some(),
    }
}
