//! Rigid walls (docs/scenario.md `[[walls]]`, docs/theory.md section 9): penalty or repulsive
//! contact, Coulomb friction, and the contact-pressure gauge.
//!
//! A particle i feels a wall when its signed distance d = (x - P) . n is below the contact
//! radius r_c = dp/2 (half its initial spacing; a body filled against the wall starts with
//! its first layer exactly at r_c) and, for a finite plate, its foot lies on the plate.
//!
//! - `penalty`: f = k (r_c - d) n with k = stiffness * m_i / t_i^2, t_i = cfl h0_i / c_i the
//!   particle's own CFL step at t = 0 (k is fixed per particle, so the spring is conservative). The contact oscillator then has omega * dt_CFL = sqrt(stiffness)
//!   and never lowers the stable step for stiffness <= 1 (the default 0.1 gives 0.32; the
//!   gelatine front layer at the 182 MPa of a 100 m/s bird strike sinks about 0.09 dp). For
//!   stiffness > 1 the step is cut to dt_CFL / sqrt(stiffness) for particles in contact.
//! - `repulsive`: Monaghan's (1994) boundary force per unit mass
//!   a = stiffness c_i^2 / d [(r_c/d)^12 - (r_c/d)^4] for d < r_c (d floored at r_c/2), with
//!   the acceleration step criterion keeping it stable.
//! - `mirror` (an addition to docs/scenario.md's models): the particles within the kernel support
//!   of the wall (over the plate) are mirrored across it as ghosts, as for a symmetry plane,
//!   so a particle at the wall has a complete neighbourhood and the wall force is the SPH
//!   pressure (and viscous) force of the ghosts: a free-slip rigid wall with no contact
//!   stiffness to choose. Like a symmetry plane it holds tension: material in tension at
//!   the wall stays on it (the gauge then reads a negative pressure) until it fails, so give
//!   the material a tensile limit (gelatine: seed 003's 1 MPa `pressure_cutoff`) to let it
//!   separate. Dropping the pull instead (tried) breaks the balance between the momentum and
//!   the energy equations and puts energy in; ghosts for the compressed particles only
//!   (tried) break the pair symmetry and a splashing bird blows up. In 1D it puts the particle at
//!   the wall on the Hugoniot state, where penalty contact leaves it 2.6% (plain kernel) to
//!   45% (gradient correction) low.
//! - friction: a tangential force opposing the sliding velocity, at most mu |f_n| and at most
//!   what stops the sliding within one step.
//!
//! The gauge: the normal forces of the particles over each square cell of the wall
//! (centred on `point`), divided by the cell area (seed 003 Fig. 7). With symmetry planes
//! every contact force is also deposited at its mirror images, so the cells read what the
//! full model's wall would.
//!
//! Beside the cells, the gauge reads the centre *node* as seed 003 reads its plate (section
//! 5.5): there the wall is a finite-element mesh of square elements of the cell's edge, each
//! element hands its contact forces to its corner nodes with the bilinear shape functions,
//! and the centre node's force is divided by one element's area. So the node reads the
//! normal forces within one cell edge of the wall point, each weighted by the tent
//! (1 - |u|/cell)(1 - |w|/cell), over the cell area: a weighted mean over twice the cell's
//! edge, where the centre cell is a plain mean over the cell.

use crate::ghosts::symmetry::Symmetry;
use crate::math::{dot, Vector};
use crate::particles::Particles;
use crate::scenario::{ContactModel, Wall as WallSpec};
use rayon::prelude::*;

/// The most gauge cells along one side of a wall.
const MAX_CELLS_PER_SIDE: usize = 401;

/// A wall and its gauge, ready for the time loop.
#[derive(Debug, Clone)]
pub struct Wall<const D: usize> {
    pub name: String,
    pub point: Vector<D>,
    pub normal: Vector<D>,
    /// Orthonormal in-plane axes (D - 1 of them).
    pub tangents: Vec<Vector<D>>,
    /// Half the plate's sides along the tangents (None: an infinite plane).
    pub half_extent: Option<Vec<f64>>,
    pub model: ContactModel,
    pub stiffness: f64,
    pub friction: f64,
    pub gauge: Gauge,
}

/// Square cells on the wall, centred on the wall point: cell (a, b) covers
/// u in [(a - ca - 1/2) g, (a - ca + 1/2) g) along the first tangent (likewise b along the
/// second), with (ca, cb) the centre cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Gauge {
    /// Cell edge, m (1D: unused).
    pub cell: f64,
    /// Cell area: g^2 in 3D, g (per unit depth) in 2D, 1 (per unit area) in 1D.
    pub area: f64,
    /// Cells along each tangent (1 where the dimension has none).
    pub counts: [usize; 2],
}

impl Gauge {
    pub fn len(&self) -> usize {
        self.counts[0] * self.counts[1]
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The centre cell's index (the one on the wall point).
    pub fn centre(&self) -> usize {
        (self.counts[1] / 2) * self.counts[0] + self.counts[0] / 2
    }

    /// The cell holding in-plane coordinates (u, w), if on the gauge.
    pub fn cell_of(&self, u: f64, w: f64) -> Option<usize> {
        let idx = |x: f64, n: usize| -> Option<usize> {
            if n == 1 && self.cell == 0.0 {
                return Some(0);
            }
            let k = (x / self.cell).round() as i64 + (n / 2) as i64;
            (k >= 0 && (k as usize) < n).then_some(k as usize)
        };
        Some(idx(w, self.counts[1])? * self.counts[0] + idx(u, self.counts[0])?)
    }

    /// The weight of a force at in-plane coordinates (u, w) in the centre node's reading:
    /// the bilinear tent (1 - |u|/cell)(1 - |w|/cell), 0 beyond one cell edge (in 2D only
    /// u; in 1D 1).
    pub fn node_weight(&self, u: f64, w: f64, dim: usize) -> f64 {
        if dim == 1 || self.cell == 0.0 {
            return 1.0;
        }
        let hat = |x: f64| (1.0 - x.abs() / self.cell).max(0.0);
        if dim == 2 {
            hat(u)
        } else {
            hat(u) * hat(w)
        }
    }

    /// In-plane coordinates of a cell's centre.
    pub fn cell_centre(&self, c: usize) -> (f64, f64) {
        let (a, b) = (c % self.counts[0], c / self.counts[0]);
        (
            (a as f64 - (self.counts[0] / 2) as f64) * self.cell,
            (b as f64 - (self.counts[1] / 2) as f64) * self.cell,
        )
    }
}

/// What the walls did at one rate evaluation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WallSample {
    /// Total contact force on the modelled particles, N (the force the wall exerts).
    pub force: Vec<f64>,
    /// Its normal component, N.
    pub force_normal: f64,
    /// The normal force with every mirror image (the full model's wall), N.
    pub force_normal_full: f64,
    /// Contact pressure per gauge cell, Pa.
    pub cells: Vec<f64>,
    /// Particles in contact.
    pub contacts: usize,
    /// The part of the centre cell's pressure that is the artificial viscosity between
    /// the particles and their mirror images, Pa (mirror walls; 0 for the others).
    pub centre_viscous: f64,
    /// The centre node's pressure, as seed 003's plate mesh reads it (module notes), Pa.
    pub centre_node: f64,
    /// Its artificial-viscosity part, Pa (mirror walls; 0 for the others).
    pub centre_node_viscous: f64,
}

impl<const D: usize> Wall<D> {
    /// `initial`: the particles at t = 0 (they size a gauge on an infinite plane);
    /// `default_cell`: the cell edge when the scenario sets none.
    pub fn new(spec: &WallSpec, initial: &[Vector<D>], default_cell: f64) -> Self {
        let len = spec.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
        let normal: Vector<D> = std::array::from_fn(|k| spec.normal[k] / len);
        let point: Vector<D> = std::array::from_fn(|k| spec.point[k]);
        let tangents = tangents(&normal);
        let cell = if D == 1 {
            0.0
        } else {
            spec.gauge_cell.unwrap_or(default_cell)
        };
        let half_extent = spec
            .gauge_extent
            .as_ref()
            .or(spec.extent.as_ref())
            .map(|e| e.iter().map(|x| 0.5 * x).collect::<Vec<_>>());
        let mut counts = [1usize, 1usize];
        for (t, axis) in tangents.iter().enumerate() {
            let half = match &half_extent {
                Some(h) => h[t],
                None => {
                    // An infinite plane: cover the bodies' footprint with a margin.
                    let reach = initial
                        .iter()
                        .map(|x| {
                            let d: Vector<D> = std::array::from_fn(|k| x[k] - point[k]);
                            dot(&d, axis).abs()
                        })
                        .fold(0.0, f64::max);
                    1.5 * reach + cell
                }
            };
            let m = ((half / cell - 0.5).max(0.0)).ceil() as usize;
            counts[t] = (2 * m + 1).min(MAX_CELLS_PER_SIDE | 1);
        }
        let area = match D {
            1 => 1.0,
            2 => cell,
            _ => cell * cell,
        };
        Wall {
            name: spec.name.clone(),
            point,
            normal,
            tangents,
            half_extent,
            model: spec.contact,
            stiffness: spec.stiffness,
            friction: spec.friction,
            gauge: Gauge { cell, area, counts },
        }
    }

    /// In-plane coordinates of a point.
    pub(crate) fn in_plane(&self, x: &Vector<D>) -> (f64, f64) {
        let d: Vector<D> = std::array::from_fn(|k| x[k] - self.point[k]);
        let u = self.tangents.first().map_or(0.0, |t| dot(&d, t));
        let w = self.tangents.get(1).map_or(0.0, |t| dot(&d, t));
        (u, w)
    }

    /// Signed distance of a point from the wall plane (positive on the particles' side).
    pub fn distance(&self, x: &Vector<D>) -> f64 {
        let d: Vector<D> = std::array::from_fn(|k| x[k] - self.point[k]);
        dot(&d, &self.normal)
    }

    /// Whether the foot of `x` lies on the plate (always, for an infinite plane).
    pub fn covers(&self, x: &Vector<D>) -> bool {
        match &self.half_extent {
            None => true,
            Some(h) => {
                let (u, w) = self.in_plane(x);
                u.abs() <= h[0] && h.get(1).is_none_or(|hw| w.abs() <= *hw)
            }
        }
    }
}

/// Orthonormal in-plane axes for a unit normal: for a normal along a coordinate axis the
/// other coordinate axes in order (so a wall at z = 0 has gauge axes x and y), otherwise
/// Gram-Schmidt from the coordinate axes least aligned with the normal.
fn tangents<const D: usize>(n: &Vector<D>) -> Vec<Vector<D>> {
    let mut out: Vec<Vector<D>> = Vec::new();
    let mut axes: Vec<usize> = (0..D).collect();
    axes.sort_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()));
    let mut chosen: Vec<usize> = axes[..D - 1].to_vec();
    chosen.sort();
    for a in chosen {
        let mut t = [0.0; D];
        t[a] = 1.0;
        let tn = dot(&t, n);
        for k in 0..D {
            t[k] -= tn * n[k];
        }
        for prev in &out {
            let tp = dot(&t, prev);
            for k in 0..D {
                t[k] -= tp * prev[k];
            }
        }
        let len = dot(&t, &t).sqrt();
        for x in t.iter_mut() {
            *x /= len;
        }
        out.push(t);
    }
    out
}

/// Settings of the contact pass that come from the scenario.
#[derive(Debug, Clone, Copy)]
pub struct ContactParams {
    pub cfl: f64,
    /// h0 / spacing.
    pub h_factor: f64,
    /// The current stable step, s (caps the friction force).
    pub dt: f64,
}

/// Contact accelerations of the owned particles from every wall, added into `acc`; the
/// per-particle acceleration the walls add beyond the SPH sums is also written to
/// `contact_acc` (for the contact work) and the largest stiffness of a wall each particle touches to `contact_stiffness`
/// (for the time step). One sample per wall goes to `samples`, in the buffers of the
/// samples there (their `force` and `cells`), so a step allocates nothing here.
///
/// `mirror_acc`: for `mirror` walls, the acceleration the mirror ghosts gave each owned
/// particle in pass 2 (already in `acc`); it is attributed to the nearest mirror wall over
/// the particle, and friction is added on top.
#[allow(clippy::too_many_arguments)]
pub fn apply_walls<const D: usize>(
    walls: &[Wall<D>],
    p: &Particles<D>,
    n: usize,
    prm: ContactParams,
    symmetry: &Symmetry<D>,
    contact_speed: &[f64],
    mirror_acc: &[Vector<D>],
    mirror_acc_av: &[Vector<D>],
    acc: &mut [Vector<D>],
    contact_acc: &mut Vec<Vector<D>>,
    contact_stiffness: &mut Vec<f64>,
    samples: &mut Vec<WallSample>,
    scratch: &mut WallScratch<D>,
) {
    contact_acc.clear();
    contact_acc.resize(n, [0.0; D]);
    contact_stiffness.clear();
    contact_stiffness.resize(n, 0.0);
    samples.resize_with(walls.len(), WallSample::default);
    let WallScratch { forces, images } = scratch;
    for (wall, s) in walls.iter().zip(samples.iter_mut()) {
        // Per particle: (force vector, normal force) for those in contact.
        forces.clear();
        forces.par_extend(
            (0..n)
                .into_par_iter()
                .with_min_len(crate::parallel::light(n))
                .map(|i| match wall.model {
                    ContactModel::Mirror => mirror_force(walls, wall, p, i, prm, mirror_acc),
                    _ => contact_force(wall, p, i, prm, contact_speed[i]),
                }),
        );
        // This step's sample, in the buffers of the one it replaces.
        let (mut force, mut cells) = (std::mem::take(&mut s.force), std::mem::take(&mut s.cells));
        force.clear();
        force.resize(D, 0.0);
        cells.clear();
        cells.resize(wall.gauge.len(), 0.0);
        *s = WallSample {
            force,
            cells,
            ..Default::default()
        };
        for (i, f) in forces.iter().enumerate() {
            let Some((f, fn_)) = f else { continue };
            s.contacts += 1;
            // A mirror wall's ghost force is already in acc: only what was changed here
            // (friction, the pull removed) is added.
            let already = if wall.model == ContactModel::Mirror {
                mirror_acc[i]
            } else {
                [0.0; D]
            };
            for k in 0..D {
                acc[i][k] += f[k] / p.mass[i] - already[k];
                contact_acc[i][k] += f[k] / p.mass[i] - already[k];
                s.force[k] += f[k];
            }
            contact_stiffness[i] = contact_stiffness[i].max(wall.stiffness);
            s.force_normal += fn_;
            let fn_av = match mirror_acc_av.get(i) {
                Some(a) if wall.model == ContactModel::Mirror => p.mass[i] * dot(a, &wall.normal),
                _ => 0.0,
            };
            symmetry.images_into(&p.x[i], images);
            for x in images.iter() {
                s.force_normal_full += fn_;
                let (u, w) = wall.in_plane(x);
                let nw = wall.gauge.node_weight(u, w, D);
                s.centre_node += nw * fn_;
                s.centre_node_viscous += nw * fn_av;
                if let Some(c) = wall.gauge.cell_of(u, w) {
                    s.cells[c] += fn_;
                    if c == wall.gauge.centre() {
                        s.centre_viscous += fn_av;
                    }
                }
            }
        }
        for c in s.cells.iter_mut() {
            *c /= wall.gauge.area;
        }
        s.centre_viscous /= wall.gauge.area;
        s.centre_node /= wall.gauge.area;
        s.centre_node_viscous /= wall.gauge.area;
    }
}

/// The buffers `apply_walls` fills at every evaluation, kept between them: each particle's
/// contact force, and the mirror images of a point.
#[derive(Debug, Clone, Default)]
pub struct WallScratch<const D: usize> {
    forces: Vec<Option<(Vector<D>, f64)>>,
    images: Vec<Vector<D>>,
}

/// The mirror ghosts' force on particle i (N) and its normal part, with Coulomb friction, when `wall` is the nearest mirror wall over i within the ghost range.
fn mirror_force<const D: usize>(
    walls: &[Wall<D>],
    wall: &Wall<D>,
    p: &Particles<D>,
    i: usize,
    prm: ContactParams,
    mirror_acc: &[Vector<D>],
) -> Option<(Vector<D>, f64)> {
    let a = mirror_acc.get(i)?;
    if a.iter().all(|v| *v == 0.0) {
        return None;
    }
    let x = &p.x[i];
    let d = wall.distance(x);
    if d < 0.0 || !wall.covers(x) {
        return None;
    }
    let nearest = walls
        .iter()
        .filter(|w| w.model == ContactModel::Mirror && w.covers(x) && w.distance(x) >= 0.0)
        .map(|w| w.distance(x))
        .fold(f64::INFINITY, f64::min);
    if d > nearest {
        return None;
    }
    let m = p.mass[i];
    let mut f: Vector<D> = std::array::from_fn(|k| m * a[k]);
    let fn_ = dot(&f, &wall.normal);
    add_friction(wall, p, i, prm, fn_, &mut f);
    Some((f, fn_))
}

/// Coulomb friction on top of a normal force `fn_`: opposes the sliding velocity, at most
/// mu fn_ and at most what stops the sliding within one step.
fn add_friction<const D: usize>(
    wall: &Wall<D>,
    p: &Particles<D>,
    i: usize,
    prm: ContactParams,
    fn_: f64,
    f: &mut Vector<D>,
) {
    if wall.friction <= 0.0 || fn_ <= 0.0 {
        return;
    }
    let v = &p.v[i];
    let vn = dot(v, &wall.normal);
    let vt: Vector<D> = std::array::from_fn(|k| v[k] - vn * wall.normal[k]);
    let speed = dot(&vt, &vt).sqrt();
    if speed > 0.0 {
        let ft = (wall.friction * fn_).min(p.mass[i] * speed / prm.dt.max(1e-300));
        for k in 0..D {
            f[k] -= ft * vt[k] / speed;
        }
    }
}

/// The contact force of `wall` on particle i (N) and its normal part, or None.
fn contact_force<const D: usize>(
    wall: &Wall<D>,
    p: &Particles<D>,
    i: usize,
    prm: ContactParams,
    c_ref: f64,
) -> Option<(Vector<D>, f64)> {
    let x = &p.x[i];
    let d = wall.distance(x);
    let dp = p.h0[i] / prm.h_factor;
    let rc = 0.5 * dp;
    // Not yet touching, or far behind the plate (passed around a finite plate's edge).
    if d >= rc || d < -2.0 * dp || !wall.covers(x) {
        return None;
    }
    let m = p.mass[i];
    let c = c_ref.max(p.sound_speed[i] * 1e-6).max(1e-300);
    let fn_ = match wall.model {
        ContactModel::Penalty => {
            // Fixed per particle (its initial signal speed and h0): a spring whose
            // stiffness changed under load would not give back the energy it stored.
            let t = prm.cfl * p.h0[i] / c;
            wall.stiffness * m / (t * t) * (rc - d)
        }
        ContactModel::Repulsive => {
            let r = d.max(0.5 * rc);
            let q = rc / r;
            let q4 = q * q * q * q;
            m * wall.stiffness * c * c / r * (q4 * q4 * q4 - q4)
        }
        ContactModel::Mirror => return None,
    };
    let mut f: Vector<D> = std::array::from_fn(|k| fn_ * wall.normal[k]);
    add_friction(wall, p, i, prm, fn_, &mut f);
    Some((f, fn_))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(normal: Vec<f64>, extent: Option<Vec<f64>>) -> WallSpec {
        WallSpec {
            name: "w".into(),
            point: vec![0.0; normal.len()],
            normal,
            extent,
            contact: ContactModel::Penalty,
            stiffness: 0.1,
            friction: 0.0,
            gauge_cell: Some(1e-3),
            gauge_extent: None,
        }
    }

    #[test]
    fn tangents_of_a_z_wall_are_x_and_y() {
        let t = tangents(&[0.0, 0.0, 1.0]);
        assert_eq!(t, vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        let t = tangents(&[0.0, 1.0]);
        assert_eq!(t, vec![[1.0, 0.0]]);
        let n = [0.6, 0.0, 0.8];
        for a in tangents(&n) {
            assert!(dot(&a, &n).abs() < 1e-15);
            assert!((dot(&a, &a) - 1.0).abs() < 1e-15);
        }
    }

    /// The centre node reads a uniform pressure exactly, and the mean of a linear one
    /// (the tent is symmetric and integrates to one cell area); nothing beyond one cell.
    #[test]
    fn the_centre_node_reads_a_uniform_and_a_linear_pressure() {
        let w = Wall::<3>::new(&spec(vec![0.0, 0.0, 1.0], None), &[[0.0; 3]], 1e-3);
        let g = &w.gauge;
        let cell = g.cell;
        assert_eq!(g.node_weight(0.0, 0.0, 3), 1.0);
        assert_eq!(g.node_weight(cell, 0.0, 3), 0.0);
        assert_eq!(g.node_weight(0.5 * cell, 0.5 * cell, 3), 0.25);
        assert_eq!(g.node_weight(0.5 * cell, 7.0, 2), 0.5);
        // Forces p dA on a lattice of 20 sites per cell edge over two cells each way.
        let n = 20;
        let dx = cell / n as f64;
        for (p0, slope) in [(5.2e6, 0.0), (5.2e6, 1.0e9)] {
            let mut sum = 0.0;
            for a in -2 * n..=2 * n {
                for b in -2 * n..=2 * n {
                    let (u, v) = (a as f64 * dx, b as f64 * dx);
                    let p = p0 + slope * (u + 0.5 * v);
                    sum += g.node_weight(u, v, 3) * p * dx * dx;
                }
            }
            let read = sum / g.area;
            assert!((read / p0 - 1.0).abs() < 1e-12, "{p0} + {slope} u: {read}");
        }
    }

    #[test]
    fn gauge_cells_are_centred_on_the_wall_point() {
        let w = Wall::<3>::new(
            &spec(vec![0.0, 0.0, 1.0], Some(vec![16e-3, 16e-3])),
            &[],
            1e-3,
        );
        // 16 mm plate, 1 mm cells centred on the point: -8.5..8.5 mm, 17 cells a side.
        assert_eq!(w.gauge.counts, [17, 17]);
        assert_eq!(w.gauge.cell_of(0.0, 0.0), Some(w.gauge.centre()));
        assert_eq!(w.gauge.cell_of(0.49e-3, -0.49e-3), Some(w.gauge.centre()));
        assert_ne!(w.gauge.cell_of(0.51e-3, 0.0), Some(w.gauge.centre()));
        assert_eq!(w.gauge.cell_centre(w.gauge.centre()), (0.0, 0.0));
        assert_eq!(w.gauge.cell_of(9.0e-3, 0.0), None);
        assert!((w.gauge.area - 1e-6).abs() < 1e-20);
        assert!(w.covers(&[7.9e-3, -7.9e-3, 0.0]));
        assert!(!w.covers(&[8.1e-3, 0.0, 0.0]));
    }
}
