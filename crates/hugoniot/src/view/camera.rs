//! Where a view looks from (docs/scenario.md `output.views`).
//!
//! With `n` the first wall's unit normal (+z without walls): `top` looks along -n; `side`
//! looks along `s`, the axis in the wall's plane perpendicular to the plane of incidence —
//! a symmetry plane's normal when one lies in the wall's plane, else n x (the first
//! moving body's velocity along the wall), else the coordinate axis least along n made
//! perpendicular to it. `s` is turned so that the motion along the wall goes to the right
//! in both pictures: `side` has up = n, `top` has up = s, and right = t = s x n in both.

use super::{cross, dot, unit};
use crate::scenario::{Scenario, ViewFrom};

/// Unit vectors of a view: into the screen, up, and right (= direction x up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub direction: [f64; 3],
    pub up: [f64; 3],
    pub right: [f64; 3],
}

fn v3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// `a` less its part along the unit vector `n`.
fn across(a: &[f64; 3], n: &[f64; 3]) -> [f64; 3] {
    let k = dot(a, n);
    [a[0] - k * n[0], a[1] - k * n[1], a[2] - k * n[2]]
}

/// The wall's normal n and the side axis s (unit, s perpendicular to n).
fn wall_axes(sc: &Scenario) -> ([f64; 3], [f64; 3]) {
    let n = sc
        .walls
        .first()
        .and_then(|w| unit(&v3(&w.normal)))
        .unwrap_or([0.0, 0.0, 1.0]);
    // The motion along the wall: the first body's velocity with a part along it.
    let t_motion = sc
        .bodies
        .iter()
        .find_map(|b| unit(&across(&v3(&b.velocity), &n)));
    let from_plane = sc
        .symmetry_planes
        .iter()
        .filter_map(|p| unit(&v3(&p.normal)))
        .find(|m| dot(m, &n).abs() < 1e-6);
    let mut s = from_plane
        .or_else(|| t_motion.map(|t| cross(&n, &t)))
        .unwrap_or_else(|| {
            let k = (0..3)
                .min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
                .unwrap_or(0);
            let mut e = [0.0; 3];
            e[k] = 1.0;
            // Not zero: e is the axis least along n.
            cross(&n, &unit(&across(&e, &n)).unwrap_or([1.0, 0.0, 0.0]))
        });
    if let Some(t) = t_motion {
        if dot(&cross(&s, &n), &t) < 0.0 {
            s = s.map(|x| -x);
        }
    }
    (n, s)
}

/// The camera of a view of `sc` (a 3D scenario).
pub fn camera(sc: &Scenario, from: &ViewFrom) -> Camera {
    let (n, s) = wall_axes(sc);
    let make = |d: [f64; 3], u: [f64; 3]| Camera {
        direction: d,
        up: u,
        right: cross(&d, &u),
    };
    match from {
        ViewFrom::Top => make(n.map(|x| -x), s),
        ViewFrom::Side => make(s, n),
        ViewFrom::Direction { direction, up } => {
            let d = unit(&v3(direction)).unwrap_or([0.0, 0.0, -1.0]);
            // The given up, else the wall normal, else s, made perpendicular to d.
            let u = up
                .iter()
                .map(|u| v3(u))
                .chain([n, s])
                .find_map(|u| unit(&across(&u, &d)))
                .unwrap_or(s);
            make(d, u)
        }
    }
}
