//! What the penalty contacts with finite-element faces share (docs/theory.md section
//! 15.4): a body's exterior faces at the current configuration (found again when an
//! element erodes), a grid over them, the nearest face whose plane projection holds a
//! point, the bilinear shape functions at the projection, and the force law of one
//! secondary point (an SPH particle or an FE node) against one face: the penalty along the
//! face's normal with LS-DYNA's stiffness scaling, and Coulomb friction on the tangential
//! slip, regularised so that one step never reverses the slip.

use crate::fe::hex::{self, cross, dot, sub, FACES};
use crate::fe::FeBody;
use std::collections::HashMap;

/// A face at the current configuration.
pub(crate) struct Face {
    pub nodes: [u32; 4],
    pub p: [[f64; 3]; 4],
    pub centre: [f64; 3],
    pub normal: [f64; 3],
    /// K A^2 / V of its element, N/m.
    pub segment_stiffness: f64,
    /// Half the element's thickness normal to the face, m.
    pub half_depth: f64,
}

/// A body's exterior faces (element, local face), kept until an element erodes; those on
/// a symmetry plane left out.
#[derive(Debug, Clone)]
pub(crate) struct ExteriorFaces {
    faces: Vec<(u32, u8)>,
    /// The position in `faces` of each face by its `key`.
    index: HashMap<u32, u32>,
    failed_seen: usize,
}

impl Default for ExteriorFaces {
    fn default() -> Self {
        ExteriorFaces {
            faces: Vec::new(),
            index: HashMap::new(),
            failed_seen: usize::MAX,
        }
    }
}

impl ExteriorFaces {
    /// A name of face `fi` of the last `current` that stays the same while the face is
    /// there: its element and local face.
    pub fn key(&self, fi: u32) -> u32 {
        let (e, f) = self.faces[fi as usize];
        e * 8 + f as u32
    }

    /// The face of the last `current` named `key`, if it is still there.
    pub fn find(&self, key: u32) -> Option<u32> {
        self.index.get(&key).copied()
    }

    /// The faces of the elements still there, at the body's current positions.
    pub fn current(&mut self, fe: &FeBody) -> Vec<Face> {
        let failed = fe.failed();
        if failed != self.failed_seen {
            let alive: Vec<bool> = fe.elements.iter().map(|e| e.alive()).collect();
            // (The faces on a symmetry plane are the cut, not a surface.)
            self.faces = fe.mesh.exterior_faces(&alive);
            self.faces.retain(|&(e, f)| {
                let c = &fe.mesh.elements[e as usize];
                !FACES[f as usize]
                    .iter()
                    .all(|&l| fe.on_symmetry_plane[c[l] as usize])
            });
            self.index = (self.faces.iter().enumerate())
                .map(|(i, &(e, f))| (e * 8 + f as u32, i as u32))
                .collect();
            self.failed_seen = failed;
        }
        self.faces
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
            .collect()
    }
}

/// The faces in a grid of cells of the largest face's extent plus the gap.
pub(crate) struct FaceGrid {
    cell: f64,
    gap: f64,
    grid: HashMap<[i64; 3], Vec<u32>>,
}

impl FaceGrid {
    pub fn new(faces: &[Face], gap: f64) -> Self {
        let mut cell = gap;
        for f in faces {
            for k in 0..4 {
                cell = cell.max(hex::norm(sub(f.p[k], f.centre)) * 2.0);
            }
        }
        let mut g = FaceGrid {
            cell,
            gap,
            grid: HashMap::new(),
        };
        for (i, f) in faces.iter().enumerate() {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for q in &f.p {
                for k in 0..3 {
                    lo[k] = lo[k].min(q[k] - gap);
                    hi[k] = hi[k].max(q[k] + gap);
                }
            }
            let (a, b) = (g.key(lo), g.key(hi));
            for cx in a[0]..=b[0] {
                for cy in a[1]..=b[1] {
                    for cz in a[2]..=b[2] {
                        g.grid.entry([cx, cy, cz]).or_default().push(i as u32);
                    }
                }
            }
        }
        g
    }

    fn key(&self, p: [f64; 3]) -> [i64; 3] {
        p.map(|v| (v / self.cell).floor() as i64)
    }

    /// The nearest face whose plane projection holds `xi`, with `xi` less than the gap in
    /// front of it and less than half its element's depth behind it: (signed distance,
    /// face). `skip` leaves out faces (those that hold the point itself as a node).
    pub fn nearest(
        &self,
        faces: &[Face],
        xi: [f64; 3],
        skip: impl Fn(&Face) -> bool,
    ) -> Option<(f64, u32)> {
        let list = self.grid.get(&self.key(xi))?;
        let mut best: Option<(f64, u32)> = None;
        for &fi in list {
            let f = &faces[fi as usize];
            let d = dot(sub(xi, f.centre), f.normal);
            if d >= self.gap || d <= -f.half_depth || skip(f) {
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
        best
    }
}

/// The penalty law's constants: the factor s, the gap g (m) and the Coulomb coefficient.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PenaltyLaw {
    pub stiffness: f64,
    pub gap: f64,
    pub friction: f64,
    /// The time t of the mass-scaled stiffness m / t^2, s: the contact's first step, kept
    /// for the run (infinite before it), so that k does not change with the step and the
    /// springs' energy is a potential.
    pub spring_time: f64,
    /// Scale the stiffness on the pair's reduced mass (SPH particles, which can outweigh
    /// the face's nodes several times) or on the secondary point's own mass (FE nodes).
    pub reduced_mass: bool,
}

/// What one secondary point against one face gives.
pub(crate) struct PairForce {
    /// The force on the secondary point, N (minus it goes to the face's nodes with `w`).
    pub force: [f64; 3],
    /// The face's shape functions at the projection point.
    pub w: [f64; 4],
    /// The penalty spring's energy, J.
    pub spring_energy: f64,
    /// The work the friction force dissipates over the step, J (>= 0).
    pub dissipated: f64,
}

impl PenaltyLaw {
    /// The law of a contact with these constants at a step `dt` (infinite outside a
    /// step): the springs' time `spring_time` is the first step's, set then and kept.
    pub fn for_step(
        stiffness: f64,
        gap: f64,
        friction: f64,
        spring_time: &mut f64,
        dt: f64,
        reduced_mass: bool,
    ) -> Self {
        if !spring_time.is_finite() && dt.is_finite() && dt > 0.0 {
            *spring_time = dt;
        }
        PenaltyLaw {
            stiffness,
            gap,
            friction,
            spring_time: *spring_time,
            reduced_mass,
        }
    }

    /// The force on a secondary point at `sp` on face `f` (mass `m`, velocity `v`), `d`
    /// in front of it (its nodes' velocities and masses in `fv`, `fm`), with the step `dt`
    /// (infinite before the first: then no friction).
    ///
    /// Normal: k (g - d) n, n the surface's normal at `sp`, k = s max(K A^2 / V, m_c / t^2), m_c the reduced mass of the
    /// point and the face at its centre, t the law's `spring_time`. Tangential: the slip
    /// v_t = (v - sum w_c v_c) minus its normal part meets F_t = -min(mu |F_n|, m_r |v_t| /
    /// dt) v_t / |v_t|, m_r the reduced mass of the point and the face at the projection
    /// (1 / m_r = 1 / m + sum w_c^2 / m_c): the cap is the force that stops the slip in one
    /// step (the two half-kicks), so that friction never reverses it. The work is that over
    /// the kicks the force acts in, dt |F_t| (|v_t| - dt |F_t| / (2 m_r)).
    #[allow(clippy::too_many_arguments)]
    pub fn pair(
        &self,
        f: &Face,
        sp: &SurfacePoint,
        d: f64,
        m: f64,
        v: [f64; 3],
        fv: &[[f64; 3]],
        fm: &[f64],
        dt: f64,
    ) -> PairForce {
        let stepping = dt.is_finite() && dt > 0.0;
        let w = sp.w;
        // The pair's reduced mass: the secondary node's and the face's at the projection
        // point (a force there moves the face as a mass 1 / sum_c w_c^2 / m_c would), for
        // the friction's cap; the stiffness takes it at the face's centre (w_c = 1/4), so
        // that k is the same wherever on the face the point is (a spring whose k changed
        // as the point slid would not conserve energy). At a corner the face is 4 times
        // lighter than at its centre: k t^2 / m_r <= 4 s, within the step's stability.
        let mut inv_mr = 1.0 / m;
        let mut inv_centre = 1.0 / m;
        for (c, &node) in f.nodes.iter().enumerate() {
            let n = node as usize;
            if fm[n] > 0.0 {
                inv_mr += w[c] * w[c] / fm[n];
                inv_centre += 1.0 / (16.0 * fm[n]);
            }
        }
        let t = self.spring_time;
        let m_k = if self.reduced_mass {
            1.0 / inv_centre
        } else {
            m
        };
        let mut k = self.stiffness
            * f.segment_stiffness.max(if t.is_finite() && t > 0.0 {
                m_k / (t * t)
            } else {
                0.0
            });
        // The stability cap: a crushed element's K A^2 / V grows without bound as its
        // volume goes, and a spring with k dt^2 / m_r > 4 is unstable in the explicit
        // step; k <= m_r / (2 dt^2) keeps the pair's oscillation at omega dt <= 0.71.
        if stepping {
            k = k.min(0.5 / (inv_mr * dt * dt));
        }
        let delta = self.gap - d;
        let fn_ = k * delta;
        let mut force = sp.normal.map(|n| fn_ * n);
        let mut dissipated = 0.0;
        if self.friction > 0.0 && stepping {
            let mut vr = v;
            for (c, &node) in f.nodes.iter().enumerate() {
                let n = node as usize;
                for a in 0..3 {
                    vr[a] -= w[c] * fv[n][a];
                }
            }
            let vn = dot(vr, sp.normal);
            let vt: [f64; 3] = std::array::from_fn(|a| vr[a] - vn * sp.normal[a]);
            let slip = hex::norm(vt);
            if slip > 0.0 {
                let ft = (self.friction * fn_.abs()).min(slip / (inv_mr * dt));
                for a in 0..3 {
                    force[a] -= ft * vt[a] / slip;
                }
                dissipated = dt * ft * (slip - 0.5 * dt * ft * inv_mr);
            }
        }
        PairForce {
            force,
            w,
            spring_energy: 0.5 * k * delta * delta,
            dissipated,
        }
    }
}

/// The point of a face's bilinear surface nearest a secondary point, where its forces act.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SurfacePoint {
    /// The shape functions there.
    pub w: [f64; 4],
    /// The surface's unit normal there (on the face's outward side).
    pub normal: [f64; 3],
    /// The secondary point's signed distance from it along the normal, m.
    pub d: f64,
}

/// The point of face `f`'s bilinear surface nearest `xi`, its normal and the distance.
/// Measured so, the penetration's rate is the relative velocity of the point and the
/// surface point along the normal (the surface's own tangents and the normal's turning
/// give nothing to first order), which is what the shape-function forces on the nodes
/// and the force on the point do work at: the springs then conserve energy however the
/// face warps, where a distance from the face's mean plane would not (a corner node
/// driven along the normal moves that plane by three quarters of its motion there).
pub(crate) fn surface_point(f: &Face, xi: [f64; 3]) -> SurfacePoint {
    let (st, ds, dt) = bilinear_nearest(&f.p, xi);
    let w = bilinear_shape(st[0], st[1]);
    let xs: [f64; 3] = std::array::from_fn(|a| (0..4).map(|k| w[k] * f.p[k][a]).sum());
    let mut n = cross(ds, dt);
    let len = hex::norm(n);
    if len > 0.0 && dot(n, f.normal) > 0.0 {
        n = n.map(|v| v / len);
    } else if len > 0.0 {
        n = n.map(|v| -v / len);
    } else {
        n = f.normal;
    }
    SurfacePoint {
        w,
        normal: n,
        d: dot(sub(xi, xs), n),
    }
}

const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

fn bilinear_shape(s: f64, t: f64) -> [f64; 4] {
    CORNERS.map(|c| 0.25 * (1.0 + c[0] * s) * (1.0 + c[1] * t))
}

/// The natural coordinates of the point of the bilinear surface over `p` nearest `x`
/// (Gauss-Newton, clamped to the face) and the surface's tangents there.
fn bilinear_nearest(p: &[[f64; 3]; 4], x: [f64; 3]) -> ([f64; 2], [f64; 3], [f64; 3]) {
    let (mut s, mut t) = (0.0f64, 0.0f64);
    let tangents = |s: f64, t: f64| {
        let mut ds = [0.0; 3];
        let mut dt = [0.0; 3];
        for k in 0..4 {
            let c = CORNERS[k];
            for a in 0..3 {
                ds[a] += 0.25 * c[0] * (1.0 + c[1] * t) * p[k][a];
                dt[a] += 0.25 * c[1] * (1.0 + c[0] * s) * p[k][a];
            }
        }
        (ds, dt)
    };
    for _ in 0..4 {
        let n = bilinear_shape(s, t);
        let (ds, dt) = tangents(s, t);
        let r: [f64; 3] =
            std::array::from_fn(|a| (0..4).map(|k| n[k] * p[k][a]).sum::<f64>() - x[a]);
        let (a11, a12, a22) = (dot(ds, ds), dot(ds, dt), dot(dt, dt));
        let (b1, b2) = (-dot(ds, r), -dot(dt, r));
        let det = a11 * a22 - a12 * a12;
        if det.abs() < f64::MIN_POSITIVE {
            break;
        }
        let (s1, t1) = (
            (s + (a22 * b1 - a12 * b2) / det).clamp(-1.0, 1.0),
            (t + (a11 * b2 - a12 * b1) / det).clamp(-1.0, 1.0),
        );
        let step = (s1 - s).abs() + (t1 - t).abs();
        (s, t) = (s1, t1);
        if step < 1e-13 {
            break;
        }
    }
    let (ds, dt) = tangents(s, t);
    ([s, t], ds, dt)
}

/// The bilinear shape functions of a quadrilateral face (corners in `FACES` order,
/// natural coordinates (-1,-1), (1,-1), (1,1), (-1,1)) at the point of its surface
/// nearest `xp`: Gauss-Newton on the bilinear map, clamped to the face.
#[cfg(test)]
pub(crate) fn bilinear_weights(p: &[[f64; 3]; 4], xp: [f64; 3]) -> [f64; 4] {
    let (st, _, _) = bilinear_nearest(p, xp);
    bilinear_shape(st[0], st[1])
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

    #[test]
    fn friction_opposes_the_slip_and_never_reverses_it() {
        let face = Face {
            nodes: [0, 1, 2, 3],
            p: [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            centre: [0.5, 0.5, 0.0],
            normal: [0.0, 0.0, 1.0],
            segment_stiffness: 100.0,
            half_depth: 0.5,
        };
        let fv = [[0.0; 3]; 4];
        let fm = [1e30; 4];
        let law = PenaltyLaw {
            stiffness: 1.0,
            gap: 0.1,
            friction: 0.5,
            spring_time: 1.0,
            reduced_mass: true,
        };
        // (t = 1 s: the segment stiffness 100 N/m is above m / t^2; the step dt = 0.05 s
        // keeps k dt^2 / m = 0.25 under the stability cap.) Sliding fast:
        // |F_t| = mu F_n, against the slip.
        let sp = surface_point(&face, [0.5, 0.5, 0.05]);
        assert!((sp.d - 0.05).abs() < 1e-15 && sp.normal == [0.0, 0.0, 1.0]);
        let r = law.pair(&face, &sp, 0.05, 1.0, [10.0, 0.0, 0.0], &fv, &fm, 0.05);
        let fn_ = r.force[2];
        assert!((fn_ - 100.0 * 0.05).abs() < 1e-9, "{fn_}");
        assert!((r.force[0] + 0.5 * fn_).abs() < 1e-12, "{:?}", r.force);
        assert!(r.dissipated > 0.0);
        // Slow: the cap m |v_t| / dt stops the slip in one step, no more; the work is the
        // kinetic energy of the slip.
        let sp = surface_point(&face, [0.5, 0.5, 0.05]);
        assert!((sp.d - 0.05).abs() < 1e-15 && sp.normal == [0.0, 0.0, 1.0]);
        let r = law.pair(&face, &sp, 0.05, 1.0, [1e-4, 0.0, 0.0], &fv, &fm, 0.05);
        assert!((r.force[0] + 1e-4 / 0.05).abs() < 1e-12, "{:?}", r.force);
        assert!(
            (r.dissipated - 0.5 * 1e-8).abs() < 1e-20,
            "{}",
            r.dissipated
        );
        // No friction before the first step.
        let sp = surface_point(&face, [0.5, 0.5, 0.05]);
        assert!((sp.d - 0.05).abs() < 1e-15 && sp.normal == [0.0, 0.0, 1.0]);
        let r = law.pair(
            &face,
            &sp,
            0.05,
            1.0,
            [10.0, 0.0, 0.0],
            &fv,
            &fm,
            f64::INFINITY,
        );
        assert_eq!((r.force[0], r.dissipated), (0.0, 0.0));
    }
}
