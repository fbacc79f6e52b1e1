//! The SPH system: every SPH body of a run, with its rates, neighbour lists and ghosts.
//!
//! A rate evaluation (`Simulation::evaluate`) is `prepare_evaluation` (smoothing lengths,
//! the ghost range from the ghost sources, the neighbour lists), `pair_passes` (pass 1, the
//! EOS, pass 2; or both passes in one loop), the contact of the walls, and
//! `finish_evaluation` (the ghosts are dropped). The constitutive updates (EOS, strength,
//! failure) are in `simulation.rs`, next to the models' hooks.

use super::System;
use crate::checkpoint::Codec;
use crate::ghosts::symmetry::{Plane, Symmetry};
use crate::ghosts::{GhostRange, GhostSource};
use crate::integrate::{self, HalfStep};
use crate::kernel::Kernel;
use crate::material::{Material, Strength};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use crate::physics::{kinematics::kinematics, momentum_energy::momentum_energy, Rates, SphParams};
use crate::scenario::{DensityMethod, Loaded, ScenarioError, ViscositySwitch};
use crate::simulation::{Instability, Saved};
use crate::timing::{Lap, StageTimes};
use rayon::prelude::*;

/// The margin of lists searched again particle by particle (`NeighborList::refresh`), as
/// a share of the Verlet skin: with the default skin of 0.1, 0.005 of the support, so the
/// lists hold 1.5% more pairs in 3D. On impact-3d a smaller margin makes more lists stale
/// each step (2.9% of them at 0.005, 21% at 1e-9 of the support), a larger one longer
/// lists.
const REFRESH_MARGIN: f64 = 0.05;

/// The particles of every SPH body and what their rate evaluation needs.
pub struct SphSystem<const D: usize> {
    pub particles: Particles<D>,
    pub rates: Rates<D>,
    pub params: SphParams,
    pub materials: Vec<Material>,
    pub neighbors: NeighborList,
    pub(crate) variable_h: bool,
    pub(crate) h_limits: [f64; 2],
    pub(crate) half: HalfStep<D>,
    /// Summation density only: rho0 / (kernel sum at t = 0) per particle (see
    /// `separate_passes`).
    pub(crate) density_scale: Vec<f64>,
    /// The strength state at the start of a step, and the velocity gradient there.
    pub(crate) saved: Vec<Saved<D>>,
    /// Number of EOS evaluations that hit the sound-speed floor (logged once).
    pub sound_speed_floor_hits: u64,
    /// Symmetry planes: the first ghost source.
    pub symmetry: Symmetry<D>,
    /// The ghosts of the current evaluation.
    pub ghosts: GhostRange<D>,
    /// The Verlet skin of the neighbour search, as a fraction of the largest support (0: a
    /// new search every evaluation).
    pub neighbour_skin: f64,
    /// Pass 1 and pass 2 in one loop over the neighbours (`momentum_energy::fused_passes`),
    /// where pass 2 reads nothing pass 1 writes; see `set_fused_passes`.
    fused: bool,
}

impl<const D: usize> SphSystem<D> {
    /// Fill the bodies (no rates yet: `Simulation::new` evaluates them).
    pub fn new(loaded: &Loaded) -> Result<Self, ScenarioError> {
        let sc = &loaded.scenario;
        debug_assert_eq!(sc.dimension, D);
        let particles = crate::setup::build_particles::<D>(loaded)?;
        let n = particles.len();
        let planes: Vec<Plane<D>> = sc
            .symmetry_planes
            .iter()
            .map(|sp| Plane::new(&sp.point, &sp.normal))
            .collect();
        let params = SphParams {
            kernel: Kernel::new(sc.sph.kernel, D),
            viscosity: sc.sph.viscosity,
            xsph: sc.sph.xsph,
            gradient_correction: sc.sph.gradient_correction,
            summation_density: sc.sph.density == DensityMethod::Summation,
            strength: sc.materials.iter().any(|m| m.strength != Strength::None),
            artificial_stress: sc.sph.artificial_stress.map(|a| (a.epsilon, a.n)),
            h_factor: sc.sph.h_factor,
            density_diffusion: sc.sph.density_diffusion,
            mixed: sc.sph.precision == crate::scenario::Precision::Mixed,
        };
        let rates = Rates::new(n, &params);
        let mut sph = SphSystem {
            particles,
            rates,
            params,
            materials: sc.materials.clone(),
            neighbors: NeighborList::default(),
            variable_h: sc.sph.variable_h,
            h_limits: sc.sph.h_limits,
            half: HalfStep::default(),
            density_scale: Vec::new(),
            saved: Vec::new(),
            sound_speed_floor_hits: 0,
            symmetry: Symmetry::new(planes),
            ghosts: GhostRange::default(),
            neighbour_skin: sc.sph.neighbour_skin,
            fused: false,
        };
        sph.fused = crate::physics::momentum_energy::can_fuse(&sph.params);
        if let ViscositySwitch::MorrisMonaghan { .. } = sph.params.viscosity.switch {
            // Start at the full alpha: the first contact is damped as without the switch.
            sph.particles.av_alpha = vec![sph.params.viscosity.alpha; n];
        }
        Ok(sph)
    }

    /// Whether pass 1 and pass 2 share one loop over the neighbours (then the stage times
    /// hold the shared loop in pass 2, and pass 1's stage is 0).
    pub fn fused_passes(&self) -> bool {
        self.fused
    }

    /// Run the two passes in one loop (where `momentum_energy::can_fuse` allows it, the
    /// default there) or apart. The choice changes pass 1's results by round-off only.
    /// Returns the choice made.
    pub fn set_fused_passes(&mut self, on: bool) -> bool {
        self.fused = on && crate::physics::momentum_energy::can_fuse(&self.params);
        self.fused
    }

    /// Smoothing lengths from the density (seed 002 eq. 7), clamped to h_limits * h0.
    fn update_h(&mut self) {
        if !self.variable_h {
            return;
        }
        let mats = &self.materials;
        let [lo, hi] = self.h_limits;
        let p = &mut self.particles;
        // (rho0/rho)^(1/D) by sqrt and cbrt rather than the costlier powf.
        let root = |x: f64| match D {
            1 => x,
            2 => x.sqrt(),
            _ => x.cbrt(),
        };
        let piece = crate::parallel::light(p.h.len());
        p.h.par_iter_mut()
            .zip(p.h0.par_iter())
            .zip(p.rho.par_iter())
            .zip(p.material.par_iter())
            .with_min_len(piece)
            .for_each(|(((h, &h0), &rho), &m)| {
                let ratio = root(mats[m as usize].density / rho);
                *h = h0 * ratio.clamp(lo, hi);
            });
    }

    /// The first part of a rate evaluation: the smoothing lengths, the ghost range (the
    /// symmetry planes, then `wall_ghosts`, in this fixed order: the bits depend on it) and
    /// the neighbour lists. `step_dt`: the step being taken (0 outside one). Returns the
    /// number of owned particles.
    pub fn prepare_evaluation(&mut self, wall_ghosts: &dyn GhostSource<D>, step_dt: f64) -> usize {
        self.update_h();
        let n = self.particles.len();
        let h_max = crate::math::largest(&self.particles.h);
        let range = crate::kernel::SUPPORT * h_max;
        let [_, wall_start] = crate::ghosts::fill(
            [&self.symmetry, wall_ghosts],
            &mut self.particles,
            n,
            range,
            &mut self.ghosts,
        );
        self.rates.wall_ghost_start = wall_start;
        let skin = self.skin_this_step(n, h_max, step_dt);
        // The search's scratch and the passes' neighbour records share one buffer.
        let records = std::mem::take(&mut self.rates.neighbour_scalars);
        self.neighbors.return_scratch(records);
        if skin == 0.0 && self.neighbour_skin > 0.0 && self.particles.len() == n {
            // No skin of the whole body lasts (its velocities are too spread), and there
            // are no ghosts: the lists are searched again only where the material deforms.
            let margin = REFRESH_MARGIN * self.neighbour_skin * range;
            self.neighbors
                .refresh(&self.particles.x[..n], &self.particles.h[..n], margin);
        } else {
            self.neighbors
                .update(&self.particles.x, &self.particles.h, n, skin);
        }
        self.rates.neighbour_scalars = self.neighbors.lend_scratch();
        n
    }

    /// The pair passes of a rate evaluation (`n` owned particles): with the fused passes
    /// the EOS, then passes 1 and 2 in one loop; else `separate_passes`.
    pub fn pair_passes(&mut self, n: usize, times: &mut StageTimes, clock: &mut Lap) {
        if self.fused {
            self.update_eos();
            times.constitutive += clock.lap();
            crate::physics::momentum_energy::fused_passes(
                &self.particles,
                &self.neighbors,
                &self.params,
                &mut self.rates,
            );
        } else {
            self.separate_passes(n, times, clock);
        }
    }

    /// The end of a rate evaluation: the ghosts are dropped.
    pub fn finish_evaluation(&mut self, n: usize) {
        if self.particles.len() > n {
            self.particles.truncate(n);
            self.rates.half_correction.truncate(n);
            self.rates.art_stress.truncate(n);
        }
    }

    /// Pass 1, what reads its results before pass 2 (the correction's mirror images,
    /// summation density), the EOS, the artificial stress and pass 2.
    fn separate_passes(&mut self, n: usize, times: &mut StageTimes, clock: &mut Lap) {
        let pass1 = if self.params.mixed {
            crate::physics::mixed::kinematics
        } else {
            kinematics
        };
        pass1(
            &self.particles,
            &self.neighbors,
            &self.params,
            &mut self.rates,
        );
        if !self.ghosts.is_empty() && self.params.gradient_correction {
            self.ghosts
                .mirror_symmetric(&mut self.rates.half_correction, n);
        }
        if self.params.summation_density {
            // The kernel sum of a lattice is not exactly rho0 (1.0018 rho0 for the cubic
            // spline at h = 1.2 dx in 1D: V1's plateau would be 2% high) and is short at free
            // surfaces. Each particle's sum is scaled by what it was in the initial, uniform
            // state, so that state is exact; under uniform compression with variable h the
            // lattice sum, and so the scale, is unchanged.
            if self.density_scale.is_empty() {
                self.density_scale = (0..n)
                    .map(|i| self.particles.rho[i] / self.rates.rho_sum[i])
                    .collect();
            }
            for i in 0..n {
                self.particles.rho[i] = self.density_scale[i] * self.rates.rho_sum[i];
            }
            self.ghosts.sync_scalars(&mut self.particles, n);
        }
        times.pass1 += clock.lap();
        self.update_eos();
        times.constitutive += clock.lap();
        if let Some((epsilon, _)) = self.params.artificial_stress {
            crate::physics::artificial_stress::artificial_stress(
                &self.particles,
                n,
                epsilon,
                &mut self.rates.art_stress,
            );
            if !self.ghosts.is_empty() {
                self.ghosts.mirror_matrices(&mut self.rates.art_stress, n);
            }
        }
        let pass2 = if self.params.mixed {
            crate::physics::mixed::momentum_energy
        } else {
            momentum_energy
        };
        pass2(
            &self.particles,
            &self.neighbors,
            &self.params,
            &mut self.rates,
        );
    }

    /// The skin for this evaluation's neighbour search: `neighbour_skin` when the spread of
    /// the particle velocities lets the skin (of the largest support, `h_max` the largest
    /// h) last at least `MIN_REUSE` steps of `step_dt`, else 0. A function of the state and
    /// the step only, so that a resumed run makes the same choices (and so gets the same
    /// lists).
    fn skin_this_step(&self, n: usize, h_max: f64, step_dt: f64) -> f64 {
        // Below this the wider search, the sort and the filters cost about what the
        // searches saved do (impact-3d: a search every 2.6 steps, no faster).
        const MIN_REUSE: f64 = 8.0;
        let skin = self.neighbour_skin;
        if !(skin > 0.0 && step_dt > 0.0) || n == 0 {
            return 0.0;
        }
        let spread = crate::math::spread(
            self.particles.v[..n]
                .par_iter()
                .with_min_len(crate::parallel::light(n))
                .copied(),
        );
        let reach = skin * crate::kernel::SUPPORT * h_max;
        if spread * step_dt * MIN_REUSE <= reach {
            skin
        } else {
            0.0
        }
    }

    /// The end of a step of `dt` beyond the constitutive update: the Morris-Monaghan
    /// switch, each alpha_i over the step with div v at its end.
    pub fn evolve_viscosity_switch(&mut self, dt: f64) {
        let ViscositySwitch::MorrisMonaghan { alpha_min, decay } = self.params.viscosity.switch
        else {
            return;
        };
        let alpha_max = self.params.viscosity.alpha;
        let p = &mut self.particles;
        let grad = &self.rates.grad_v;
        let n = grad.len();
        p.av_alpha[..n]
            .par_iter_mut()
            .zip(p.h[..n].par_iter())
            .zip(p.sound_speed[..n].par_iter())
            .zip(grad.par_iter())
            .with_min_len(crate::parallel::light(n))
            .for_each(|(((a, &h), &c), g)| {
                let div_v: f64 = (0..D).map(|k| g[k][k]).sum();
                *a = crate::physics::monaghan_viscosity::switch_alpha(
                    *a, alpha_min, alpha_max, decay, h, c, div_v, dt,
                );
            });
    }

    /// The diagnosis of particle `i`: `quantity` went wrong with `value`.
    pub fn instability_at(&self, i: usize, quantity: &'static str, value: f64) -> Instability {
        let p = &self.particles;
        let i = i.min(p.len().saturating_sub(1));
        Instability {
            particle: i,
            body: p.body.get(i).map_or(0, |&b| b as usize),
            quantity,
            value,
            position: p.x.get(i).map_or(Vec::new(), |x| x.to_vec()),
            neighbours: if i < self.neighbors.len() {
                self.neighbors.of(i).len()
            } else {
                0
            },
        }
    }

    /// Mean neighbour count per particle.
    pub fn mean_neighbours(&self) -> f64 {
        if self.particles.is_empty() {
            0.0
        } else {
            let p = &self.particles;
            self.neighbors.pairs_within(&p.x, &p.h) as f64 / p.len() as f64
        }
    }
}

impl<const D: usize> System for SphSystem<D> {
    fn len(&self) -> usize {
        self.particles.len()
    }

    /// The particle whose CFL condition sets the stable step, and that step (s).
    fn limiting(&self, cfl: f64) -> (f64, usize) {
        integrate::stable_dt(
            &self.particles,
            &self.rates,
            cfl,
            self.params.viscosity.beta,
        )
    }

    fn kick_drift(&mut self, dt: f64) {
        let sum = self.params.summation_density;
        integrate::kick_drift(&mut self.particles, &self.rates, dt, sum, &mut self.half);
    }

    fn kick(&mut self, dt: f64) {
        let sum = self.params.summation_density;
        integrate::kick(&mut self.particles, &self.rates, dt, sum, &self.half);
    }

    fn energies(&self) -> crate::diagnostics::Energies {
        crate::diagnostics::energies(&self.particles, &self.materials)
    }

    /// The first particle (lowest index) whose state is not finite or not physical: a
    /// density that is not finite or not positive, a non-finite internal energy, pressure,
    /// stress, position or velocity, or a smoothing length outside its limits.
    fn check_state(&self) -> Result<(), Instability> {
        let p = &self.particles;
        let [lo, hi] = self.h_limits;
        let h_ok = |i: usize| {
            let r = p.h[i] / p.h0[i];
            p.h[i].is_finite()
                && p.h[i] > 0.0
                && (!self.variable_h || (r >= lo * (1.0 - 1e-12) && r <= hi * (1.0 + 1e-12)))
        };
        let bad = (0..p.len())
            .into_par_iter()
            .with_min_len(crate::parallel::light(p.len()))
            .find_first(|&i| {
                let density_ok = p.rho[i] > 0.0 && p.rho[i].is_finite();
                !density_ok
                    || !p.e[i].is_finite()
                    || !p.pressure[i].is_finite()
                    || p.stress_dev[i].iter().any(|v| !v.is_finite())
                    || p.x[i].iter().chain(p.v[i].iter()).any(|v| !v.is_finite())
                    || !h_ok(i)
            });
        if let Some(i) = bad {
            let (quantity, value) = if !p.rho[i].is_finite() {
                ("density (not finite)", p.rho[i])
            } else if p.rho[i] <= 0.0 {
                ("density (not positive)", p.rho[i])
            } else if !p.e[i].is_finite() {
                ("internal_energy", p.e[i])
            } else if !p.pressure[i].is_finite() {
                ("pressure", p.pressure[i])
            } else if let Some(v) = p.stress_dev[i].iter().find(|v| !v.is_finite()) {
                ("deviatoric stress", *v)
            } else if p.x[i].iter().any(|v| !v.is_finite()) {
                ("position", f64::NAN)
            } else if p.v[i].iter().any(|v| !v.is_finite()) {
                ("velocity", f64::NAN)
            } else {
                ("smoothing length (outside h_limits times h0)", p.h[i])
            };
            return Err(self.instability_at(i, quantity, value));
        }
        Ok(())
    }

    /// The particles, the rates, the neighbour lists' reference (from which the next
    /// evaluation finds the same lists again), the summation-density scale and the floor
    /// count. The ghosts, the saved strength state and the half-step values are rebuilt in
    /// every step.
    fn transfer(&mut self, c: &mut impl Codec) {
        self.particles.transfer(c);
        self.rates.transfer(c);
        self.neighbors.transfer(c);
        c.vec(&mut self.density_scale);
        c.val(&mut self.sound_speed_floor_hits);
    }
}
