//! Contact: what couples a system to the rigid walls (and, next, systems to each other).
//!
//! - `walls`: the rigid walls, their contact models (penalty, repulsive, mirror), friction
//!   and pressure gauges;
//! - `record`: what the walls write during a run (`walls/*.csv`, the steady-state metrics);
//! - [`Contact`]: the walls with their bookkeeping over a run (the last samples, the
//!   impulse and the work they did, the per-particle contact accelerations and stiffness).
//!
//! In one step (`Simulation::advance`): `begin_step` keeps the samples and the contact
//! accelerations of the step's start, the rate evaluation calls `apply` after the pair
//! passes (mirror walls have added their ghosts before, through [`MirrorWalls`], a
//! `GhostSource`), and `end_step` adds the step's impulse and work with the trapezoidal rule
//! over the two half-kicks. `limit_dt` cuts the stable step for stiff penalty walls.

pub(crate) mod fe_faces;
pub mod fe_fe;
pub mod fe_walls;
pub mod record;
pub mod sph_fe;
pub mod walls;

use crate::ghosts::symmetry::{Plane, Symmetry};
use crate::ghosts::{GhostRange, GhostSource};
use crate::math::Vector;
use crate::particles::Particles;
use crate::scenario::ContactModel;
use walls::{ContactParams, Wall, WallSample, WallScratch};

/// The rigid walls of a run and what they did to the particles.
pub struct Contact<const D: usize> {
    pub walls: Vec<Wall<D>>,
    /// What each wall did at the last evaluation (the state at `Simulation::time`).
    pub samples: Vec<WallSample>,
    /// Within a step: the samples at its start (swapped with `samples`, so that the next
    /// evaluation writes into the older buffers).
    samples_before: Vec<WallSample>,
    /// The buffers `apply` reuses.
    scratch: WallScratch<D>,
    /// Impulse each wall gave the modelled particles since t = 0, N s (vector).
    pub impulse: Vec<Vec<f64>>,
    /// Energy the particles gave to the walls since t = 0, J (stored in penalty springs,
    /// lost to friction): the total energy KE + IE + this is conserved.
    pub work: f64,
    /// Per owned particle: the acceleration the walls add beyond the SPH sums, at the last
    /// evaluation and at the one before.
    acc: Vec<Vector<D>>,
    acc_prev: Vec<Vector<D>>,
    /// Per owned particle: the largest stiffness of a wall it touches (0 if none).
    stiffness: Vec<f64>,
    /// Each particle's sound speed at t = 0: the penalty stiffness uses it (with h0), so a
    /// contact spring keeps its stiffness while the particle compresses and gives back
    /// exactly the energy it took.
    speed: Vec<f64>,
}

impl<const D: usize> Contact<D> {
    /// The walls of the scenario; `initial`: the particles at t = 0 (they size a gauge on
    /// an infinite plane); `default_cell`: the gauge cell edge when the scenario sets none.
    pub fn new(specs: &[crate::scenario::Wall], initial: &[Vector<D>], default_cell: f64) -> Self {
        let walls: Vec<Wall<D>> = specs
            .iter()
            .map(|w| Wall::new(w, initial, default_cell))
            .collect();
        Contact {
            impulse: vec![vec![0.0; D]; walls.len()],
            walls,
            samples: Vec::new(),
            samples_before: Vec::new(),
            scratch: WallScratch::default(),
            work: 0.0,
            acc: Vec::new(),
            acc_prev: Vec::new(),
            stiffness: Vec::new(),
            speed: Vec::new(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }

    /// Fix the penalty springs: each particle's sound speed at t = 0.
    pub fn set_reference_speeds(&mut self, sound_speed: &[f64]) {
        self.speed = sound_speed.to_vec();
    }

    /// The mirror walls as a ghost source.
    pub fn mirror_walls(&self) -> MirrorWalls<'_, D> {
        MirrorWalls(&self.walls)
    }

    /// The walls' contact forces on the `n` owned particles of `p` (after pass 2), added to
    /// `acc`. `mirror_acc` and `mirror_acc_av`: what the mirror ghosts gave each particle
    /// in pass 2 (all of it, and the artificial viscosity's part).
    #[allow(clippy::too_many_arguments)]
    pub fn apply(
        &mut self,
        p: &Particles<D>,
        n: usize,
        prm: ContactParams,
        symmetry: &Symmetry<D>,
        mirror_acc: &[Vector<D>],
        mirror_acc_av: &[Vector<D>],
        acc: &mut [Vector<D>],
    ) {
        if !self.walls.is_empty() {
            walls::apply_walls(
                &self.walls,
                p,
                n,
                prm,
                symmetry,
                &self.speed,
                mirror_acc,
                mirror_acc_av,
                acc,
                &mut self.acc,
                &mut self.stiffness,
                &mut self.samples,
                &mut self.scratch,
            );
        }
    }

    /// The stable step `dt` of the particles, cut for those touching a stiff penalty wall
    /// (stiffness > 1) to dt_CFL / sqrt(stiffness) (see `walls`).
    pub fn limit_dt(&self, mut dt: f64, p: &Particles<D>, cfl: f64) -> f64 {
        for (i, &k) in self.stiffness.iter().enumerate() {
            if k > 1.0 {
                let c = p.sound_speed[i].max(1e-300);
                dt = dt.min(cfl * p.h[i] / c / k.sqrt());
            }
        }
        dt
    }

    /// At the start of a step (after the drift): keep the contact accelerations and the
    /// samples of the step's start; the evaluation writes the new ones into the buffers of
    /// the step before.
    pub fn begin_step(&mut self) {
        if !self.walls.is_empty() {
            std::mem::swap(&mut self.acc, &mut self.acc_prev);
            std::mem::swap(&mut self.samples, &mut self.samples_before);
        }
    }

    /// At the end of a step of `dt` (after the second half-kick), `v_half` the half-step
    /// velocities: the contact force acts as dt/2 (F_n + F_{n+1}) over the step (the two
    /// half-kicks); that is the impulse, and its work on the half-step velocity is the
    /// kinetic energy the walls gave. `acc` holds what the walls add beyond the SPH sums:
    /// for a mirror wall only friction (its ghost forces' work on the kinetic energy is
    /// matched by the pair terms of the energy equation, as across a symmetry plane).
    pub fn end_step(&mut self, dt: f64, v_half: &[Vector<D>], mass: &[f64]) {
        if self.walls.is_empty() {
            return;
        }
        let mut work = 0.0;
        for i in 0..self.acc.len() {
            let a0 = self.acc_prev.get(i).copied().unwrap_or([0.0; D]);
            let a1 = self.acc[i];
            if a0.iter().chain(a1.iter()).all(|x| *x == 0.0) {
                continue;
            }
            let mut s = 0.0;
            for k in 0..D {
                s += (a0[k] + a1[k]) * v_half[i][k];
            }
            work += 0.5 * dt * mass[i] * s;
        }
        self.work -= work;
        for (w, after) in self.samples.iter().enumerate() {
            let before = self.samples_before.get(w).map(|s| s.force.as_slice());
            for k in 0..D {
                let f0 = before.map_or(0.0, |f| f[k]);
                self.impulse[w][k] += 0.5 * dt * (f0 + after.force[k]);
            }
        }
    }

    /// Write or read the evolving state (checkpoints), after the systems'.
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        let mut n = self.samples.len();
        c.len(&mut n);
        self.samples.resize_with(n, WallSample::default);
        for s in &mut self.samples {
            c.vec(&mut s.force);
            c.val(&mut s.force_normal);
            c.val(&mut s.force_normal_full);
            c.vec(&mut s.cells);
            c.usize(&mut s.contacts);
            c.val(&mut s.centre_viscous);
            c.val(&mut s.centre_node);
            c.val(&mut s.centre_node_viscous);
        }
        c.nested(&mut self.impulse);
        c.val(&mut self.work);
        c.vec(&mut self.acc);
        c.vec(&mut self.acc_prev);
        c.vec(&mut self.stiffness);
        c.vec(&mut self.speed);
    }
}

/// The `mirror` walls of a run as a ghost source: the particles over a wall's plate within
/// the kernel support are mirrored across it (after the symmetry ghosts, so corners get
/// their images too). Every particle in range gets its ghost: a ghost set that is not the
/// exact mirror of the real one (say, only the compressed particles) breaks the pair
/// symmetry, and a splashing bird then gains energy without bound.
pub struct MirrorWalls<'a, const D: usize>(&'a [Wall<D>]);

impl<const D: usize> GhostSource<D> for MirrorWalls<'_, D> {
    fn is_active(&self) -> bool {
        self.0.iter().any(|w| w.model == ContactModel::Mirror)
    }

    /// Wall after wall: fold back what crossed the plate, then mirror what is in range
    /// over the plate (owned particles and the ghosts before).
    fn fill(&self, p: &mut Particles<D>, n_owned: usize, range: f64, ghosts: &mut GhostRange<D>) {
        for w in self.0.iter().filter(|w| w.model == ContactModel::Mirror) {
            let plane = Plane::new(&w.point, &w.normal);
            for i in 0..n_owned {
                if w.covers(&p.x[i]) {
                    plane.fold_back(p, i);
                }
            }
            ghosts.mirror_across(p, n_owned, range, &plane, |p, i| w.covers(&p.x[i]));
        }
    }
}
