//! The solver for one dimension D: setup, rate evaluation and the time step.

use crate::boundary::symmetry::{Plane, Symmetry};
use crate::boundary::walls::{self, ContactParams, Wall, WallSample, WallScratch};
use crate::integrate::{self, HalfStep};
use crate::kernel::Kernel;
use crate::material::{Material, Strength};
use crate::neighbors::NeighborList;
use crate::particles::Particles;
use crate::physics::{kinematics::kinematics, momentum_energy::momentum_energy, Rates, SphParams};
use crate::scenario::{ContactModel, ViscositySwitch};
use crate::scenario::{DensityMethod, Loaded, ScenarioError};
use crate::strength::{self, StrengthContext, StrengthState};
use crate::timing::{Lap, StageTimes};
use rayon::prelude::*;

/// The margin of lists searched again particle by particle (`NeighborList::refresh`), as
/// a share of the Verlet skin: with the default skin of 0.1, 0.005 of the support, so the
/// lists hold 1.5% more pairs in 3D. On impact-3d a smaller margin makes more lists stale
/// each step (2.9% of them at 0.005, 21% at 1e-9 of the support), a larger one longer
/// lists.
const REFRESH_MARGIN: f64 = 0.05;

/// A particle whose state stopped being finite or physical.
#[derive(Debug, Clone, PartialEq)]
pub struct Instability {
    pub particle: usize,
    pub body: usize,
    pub quantity: &'static str,
    pub value: f64,
    pub position: Vec<f64>,
    pub neighbours: usize,
}

/// The state of a run in dimension D.
pub struct Simulation<const D: usize> {
    pub particles: Particles<D>,
    pub rates: Rates<D>,
    pub params: SphParams,
    pub materials: Vec<Material>,
    pub neighbors: NeighborList,
    /// Simulated time, s.
    pub time: f64,
    pub steps: u64,
    /// The step the last `stable_dt` allowed, s.
    pub dt_stable: f64,
    pub cfl: f64,
    pub dt_max: Option<f64>,
    variable_h: bool,
    h_limits: [f64; 2],
    half: HalfStep<D>,
    /// Summation density only: rho0 / (kernel sum at t = 0) per particle (see `evaluate`).
    density_scale: Vec<f64>,
    /// The strength state at the start of a step, and the velocity gradient there.
    saved: Vec<Saved<D>>,
    /// Number of EOS evaluations that hit the sound-speed floor (logged once).
    pub sound_speed_floor_hits: u64,
    /// Symmetry planes and the ghosts of the current evaluation.
    pub symmetry: Symmetry<D>,
    /// Rigid walls.
    pub walls: Vec<Wall<D>>,
    /// What each wall did at the last evaluation (the state at `time`).
    pub wall_samples: Vec<WallSample>,
    /// Within `advance`: the samples at the start of the step (swapped with
    /// `wall_samples`, so that the next evaluation writes into the older buffers).
    wall_samples_before: Vec<WallSample>,
    /// The buffers `apply_walls` reuses.
    wall_scratch: WallScratch<D>,
    /// Impulse each wall gave the modelled particles since t = 0, N s (vector).
    pub wall_impulse: Vec<Vec<f64>>,
    /// Energy the particles gave to the walls since t = 0, J (stored in penalty springs,
    /// lost to friction): the total energy KE + IE + this is conserved.
    pub contact_work: f64,
    contact_acc: Vec<[f64; D]>,
    contact_acc_prev: Vec<[f64; D]>,
    contact_stiffness: Vec<f64>,
    /// Each particle's sound speed at t = 0: the penalty stiffness uses it (with h0), so a
    /// contact spring keeps its stiffness while the particle compresses and gives back
    /// exactly the energy it took.
    contact_speed: Vec<f64>,
    /// The Verlet skin of the neighbour search, as a fraction of the largest support (0: a
    /// new search every evaluation).
    pub neighbour_skin: f64,
    /// Pass 1 and pass 2 in one loop over the neighbours (`momentum_energy::fused_passes`),
    /// where pass 2 reads nothing pass 1 writes; see `set_fused_passes`.
    fused: bool,
    /// The step `advance` is taking (0 outside it): the skin is used only when the
    /// particles' relative speeds let it last a few steps of this size.
    step_dt: f64,
    /// Wall-clock seconds per stage of `evaluate` and `advance` since `new` (the output
    /// stage stays 0 here: `run::run` adds it). Timing only; reset it freely.
    pub stage_times: StageTimes,
}

impl<const D: usize> Simulation<D> {
    /// Fill the bodies and evaluate the rates at t = 0.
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
        let min_spacing = sc
            .bodies
            .iter()
            .map(|b| b.spacing)
            .fold(f64::INFINITY, f64::min);
        // Default gauge cell: four of the finest spacings.
        let walls: Vec<Wall<D>> = sc
            .walls
            .iter()
            .map(|w| Wall::new(w, &particles.x, 4.0 * min_spacing))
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
        let mut sim = Simulation {
            particles,
            rates,
            params,
            materials: sc.materials.clone(),
            neighbors: NeighborList::default(),
            time: 0.0,
            steps: 0,
            dt_stable: 0.0,
            cfl: sc.time.cfl,
            dt_max: sc.time.dt_max,
            variable_h: sc.sph.variable_h,
            h_limits: sc.sph.h_limits,
            half: HalfStep::default(),
            density_scale: Vec::new(),
            saved: Vec::new(),
            sound_speed_floor_hits: 0,
            symmetry: Symmetry::new(planes),
            wall_impulse: vec![vec![0.0; D]; walls.len()],
            walls,
            wall_samples: Vec::new(),
            wall_samples_before: Vec::new(),
            wall_scratch: WallScratch::default(),
            contact_work: 0.0,
            contact_acc: Vec::new(),
            contact_acc_prev: Vec::new(),
            contact_stiffness: Vec::new(),
            contact_speed: Vec::new(),
            stage_times: StageTimes::default(),
            neighbour_skin: sc.sph.neighbour_skin,
            fused: false,
            step_dt: 0.0,
        };
        sim.fused = crate::physics::momentum_energy::can_fuse(&sim.params);
        if let ViscositySwitch::MorrisMonaghan { .. } = sim.params.viscosity.switch {
            // Start at the full alpha: the first contact is damped as without the switch.
            sim.particles.av_alpha = vec![sim.params.viscosity.alpha; n];
        }
        sim.update_eos();
        sim.contact_speed = sim.particles.sound_speed.clone();
        sim.evaluate();
        sim.update_eos();
        sim.dt_stable = sim.stable_dt();
        Ok(sim)
    }

    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// Write or read the whole evolving state (checkpoints). What is not listed is either
    /// fixed by the scenario (materials, walls, parameters) or rebuilt at every evaluation
    /// (ghosts, the saved strength and half-step values). Of the neighbour lists only their
    /// reference is kept, from which the next evaluation finds the same lists again.
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        c.val(&mut self.time);
        c.val(&mut self.steps);
        c.val(&mut self.dt_stable);
        self.particles.transfer(c);
        self.rates.transfer(c);
        self.neighbors.transfer(c);
        c.vec(&mut self.density_scale);
        c.val(&mut self.sound_speed_floor_hits);
        let mut n = self.wall_samples.len();
        c.len(&mut n);
        self.wall_samples.resize_with(n, WallSample::default);
        for s in &mut self.wall_samples {
            c.vec(&mut s.force);
            c.val(&mut s.force_normal);
            c.val(&mut s.force_normal_full);
            c.vec(&mut s.cells);
            c.usize(&mut s.contacts);
            c.val(&mut s.centre_viscous);
            c.val(&mut s.centre_node);
            c.val(&mut s.centre_node_viscous);
        }
        c.nested(&mut self.wall_impulse);
        c.val(&mut self.contact_work);
        c.vec(&mut self.contact_acc);
        c.vec(&mut self.contact_acc_prev);
        c.vec(&mut self.contact_stiffness);
        c.vec(&mut self.contact_speed);
    }

    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// Pressure and sound speed from the EOS at each particle's (rho, e), with the
    /// material's failure rule on the pressure (`Failure::limit_pressure`).
    pub fn update_eos(&mut self) {
        use crate::eos::{EosState, LANES as L};
        let mats = &self.materials;
        let p = &mut self.particles;
        let hits: u64 = p
            .pressure
            .par_chunks_mut(L)
            .zip(p.sound_speed.par_chunks_mut(L))
            .zip(p.rho.par_chunks(L))
            .zip(p.e.par_chunks(L))
            .zip(p.material.par_chunks(L))
            .zip(p.damage.par_chunks_mut(L))
            .zip(p.temperature.par_chunks(L))
            .map(|((((((pr, c), rho), e), m), damage), temperature)| {
                // The chunk's pressures and c^2 before the floor: by the model's lanes where
                // its particles share one material (the same bits), else one by one.
                let mut raw = [[0.0; L]; 2];
                let first = &mats[m[0] as usize];
                let shared = m.iter().all(|&k| k == m[0]);
                match (<&[f64; L]>::try_from(rho), <&[f64; L]>::try_from(e)) {
                    (Ok(rho), Ok(e)) if shared => {
                        first.eos.unfloored_lanes(first.density, rho, e, &mut raw);
                    }
                    _ => {
                        for q in 0..m.len() {
                            let mat = &mats[m[q] as usize];
                            (raw[0][q], raw[1][q]) = mat.eos.unfloored(mat.density, rho[q], e[q]);
                        }
                    }
                }
                let mut hits = 0;
                for q in 0..m.len() {
                    let mat = &mats[m[q] as usize];
                    let floor = mat.eos.sound_speed_sq_floor(mat.density);
                    let s = EosState::floored_at(raw[0][q], raw[1][q], floor);
                    let damage = &mut damage[q];
                    let rho = rho[q];
                    pr[q] = mat.failure.limit_pressure(s.pressure, damage);
                    // With strength the signal is the longitudinal wave:
                    // c_L^2 = c^2 + (4/3) G / rho (the time step and the viscosity use it),
                    // with G at the particle's state.
                    let g = if mat.failure.carries_shear(*damage) {
                        mat.strength
                            .shear_modulus_at(mat.density, rho, pr[q], temperature[q])
                    } else {
                        0.0
                    };
                    c[q] = (s.sound_speed_sq + 4.0 * g / (3.0 * rho)).sqrt();
                    hits += s.floored as u64;
                }
                hits
            })
            .sum();
        self.sound_speed_floor_hits += hits;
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

    /// All rates at the current state: h, ghosts, neighbour lists, pass 1, EOS, pass 2,
    /// wall contact (with the fused passes: the EOS, then passes 1 and 2 in one loop). The
    /// ghosts are removed again at the end.
    pub fn evaluate(&mut self) {
        let mut clock = Lap::start();
        self.update_h();
        let n = self.particles.len();
        let h_max = crate::math::largest(&self.particles.h);
        let range = crate::kernel::SUPPORT * h_max;
        self.symmetry.clear();
        if !self.symmetry.is_empty() {
            self.symmetry.fold_back(&mut self.particles, n);
            self.symmetry.fill(&mut self.particles, n, range);
        }
        // Mirror walls: fold back what crossed, then ghosts of the particles over the plate
        // (after the symmetry ghosts, so corners get their images too). Every particle in
        // range gets its ghost: a ghost set that is not the exact mirror of the real one
        // (say, only the compressed particles) breaks the pair symmetry, and a splashing
        // bird then gains energy without bound.
        self.rates.wall_ghost_start = usize::MAX;
        if self.walls.iter().any(|w| w.model == ContactModel::Mirror) {
            let start = self.particles.len();
            for w in self
                .walls
                .iter()
                .filter(|w| w.model == ContactModel::Mirror)
            {
                let p = &mut self.particles;
                let plane = Plane::new(&w.point, &w.normal);
                for i in 0..n {
                    if w.covers(&p.x[i]) {
                        plane.fold_back(p, i);
                    }
                }
                self.symmetry
                    .mirror_across(p, n, range, &plane, |p, i| w.covers(&p.x[i]));
            }
            self.rates.wall_ghost_start = start;
        }
        let skin = self.skin_this_step(n, h_max);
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
        self.stage_times.neighbours += clock.lap();
        if self.fused {
            self.update_eos();
            self.stage_times.constitutive += clock.lap();
            crate::physics::momentum_energy::fused_passes(
                &self.particles,
                &self.neighbors,
                &self.params,
                &mut self.rates,
            );
        } else {
            self.separate_passes(n, &mut clock);
        }
        self.contact(n);
        if self.particles.len() > n {
            self.particles.truncate(n);
            self.rates.half_correction.truncate(n);
            self.rates.art_stress.truncate(n);
        }
        self.stage_times.pass2 += clock.lap();
    }

    /// Pass 1, what reads its results before pass 2 (the correction's mirror images,
    /// summation density), the EOS, the artificial stress and pass 2.
    fn separate_passes(&mut self, n: usize, clock: &mut Lap) {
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
        if self.symmetry.ghosts() > 0 && self.params.gradient_correction {
            self.symmetry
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
            self.symmetry.sync_scalars(&mut self.particles, n);
        }
        self.stage_times.pass1 += clock.lap();
        self.update_eos();
        self.stage_times.constitutive += clock.lap();
        if let Some((epsilon, _)) = self.params.artificial_stress {
            crate::physics::artificial_stress::artificial_stress(
                &self.particles,
                n,
                epsilon,
                &mut self.rates.art_stress,
            );
            if self.symmetry.ghosts() > 0 {
                self.symmetry.mirror_matrices(&mut self.rates.art_stress, n);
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

    /// The walls' contact forces on the n owned particles (after pass 2).
    fn contact(&mut self, n: usize) {
        if !self.walls.is_empty() {
            let prm = ContactParams {
                cfl: self.cfl,
                h_factor: self.params.h_factor,
                dt: if self.dt_stable > 0.0 {
                    self.dt_stable
                } else {
                    f64::INFINITY
                },
            };
            walls::apply_walls(
                &self.walls,
                &self.particles,
                n,
                prm,
                &self.symmetry,
                &self.contact_speed,
                &self.rates.acc_wall,
                &self.rates.acc_wall_av,
                &mut self.rates.acc,
                &mut self.contact_acc,
                &mut self.contact_stiffness,
                &mut self.wall_samples,
                &mut self.wall_scratch,
            );
        }
    }

    /// The skin for this evaluation's neighbour search: `neighbour_skin` when the spread of
    /// the particle velocities lets the skin (of the largest support, `h_max` the largest h)
    /// last at least `MIN_REUSE` steps of `step_dt`, else 0. A function of the state and the step only, so
    /// that a resumed run makes the same choices (and so gets the same lists).
    fn skin_this_step(&self, n: usize, h_max: f64) -> f64 {
        // Below this the wider search, the sort and the filters cost about what the
        // searches saved do (impact-3d: a search every 2.6 steps, no faster).
        const MIN_REUSE: f64 = 8.0;
        let skin = self.neighbour_skin;
        if !(skin > 0.0 && self.step_dt > 0.0) || n == 0 {
            return 0.0;
        }
        let spread = crate::math::spread(
            self.particles.v[..n]
                .par_iter()
                .with_min_len(crate::parallel::light(n))
                .copied(),
        );
        let reach = skin * crate::kernel::SUPPORT * h_max;
        if spread * self.step_dt * MIN_REUSE <= reach {
            skin
        } else {
            0.0
        }
    }

    /// Energies of the particles, with the energy given to the walls.
    pub fn energies(&self) -> crate::diagnostics::Energies {
        let mut e = crate::diagnostics::energies(&self.particles, &self.materials);
        e.contact_work = self.contact_work;
        e
    }

    /// The stable step at the current state (including dt_max).
    pub fn stable_dt(&self) -> f64 {
        let (dt, _) = self.limiting_particle();
        // Stiff penalty walls (stiffness > 1) cut the step of the particles in contact to
        // dt_CFL / sqrt(stiffness) (see boundary::walls).
        let mut dt = dt;
        for (i, &k) in self.contact_stiffness.iter().enumerate() {
            if k > 1.0 {
                let c = self.particles.sound_speed[i].max(1e-300);
                dt = dt.min(self.cfl * self.particles.h[i] / c / k.sqrt());
            }
        }
        match self.dt_max {
            Some(m) => dt.min(m),
            None => dt,
        }
    }

    /// Advance by `dt` (at most the stable step), then check the state.
    pub fn advance(&mut self, dt: f64) -> Result<(), Instability> {
        let sum = self.params.summation_density;
        let mut clock = Lap::start();
        if self.params.strength {
            // Predictor: S* from S_n with the velocity gradient at the start of the step.
            self.strength_step(dt, Stage::Predictor);
        }
        self.stage_times.constitutive += clock.lap();
        integrate::kick_drift(&mut self.particles, &self.rates, dt, sum, &mut self.half);
        if !self.walls.is_empty() {
            std::mem::swap(&mut self.contact_acc, &mut self.contact_acc_prev);
            // The samples at the start of the step (for the impulse); the evaluation below
            // writes the new ones into the buffers of the step before.
            std::mem::swap(&mut self.wall_samples, &mut self.wall_samples_before);
        }
        self.stage_times.integration += clock.lap();
        self.step_dt = dt;
        self.evaluate();
        self.step_dt = 0.0;
        clock.lap(); // evaluate timed its own stages
        integrate::kick(&mut self.particles, &self.rates, dt, sum, &self.half);
        if !self.walls.is_empty() {
            // The contact force acts as dt/2 (F_n + F_{n+1}) over the step (the two
            // half-kicks): that is the impulse, and its work on the half-step velocity is
            // the kinetic energy the walls gave.
            // `contact_acc` holds what the walls add beyond the SPH sums: for a mirror wall
            // only friction (its ghost forces' work on the kinetic energy is matched by the
            // pair terms of the energy equation, as across a symmetry plane).
            let mut work = 0.0;
            for i in 0..self.contact_acc.len() {
                let a0 = self.contact_acc_prev.get(i).copied().unwrap_or([0.0; D]);
                let a1 = self.contact_acc[i];
                if a0.iter().chain(a1.iter()).all(|x| *x == 0.0) {
                    continue;
                }
                let mut s = 0.0;
                for k in 0..D {
                    s += (a0[k] + a1[k]) * self.half.v[i][k];
                }
                work += 0.5 * dt * self.particles.mass[i] * s;
            }
            self.contact_work -= work;
            for (w, after) in self.wall_samples.iter().enumerate() {
                let before = self.wall_samples_before.get(w).map(|s| s.force.as_slice());
                for k in 0..D {
                    let f0 = before.map_or(0.0, |f| f[k]);
                    self.wall_impulse[w][k] += 0.5 * dt * (f0 + after.force[k]);
                }
            }
        }
        self.stage_times.integration += clock.lap();
        if self.params.strength {
            // Corrector: S_{n+1} from S_n with the mean of the start and end gradients.
            self.strength_step(dt, Stage::Corrector);
        }
        self.update_eos();
        // Only a failure model that checks the stress (`max_principal_stress`) can change
        // what the EOS reads (the damage):
        // without one the second evaluation repeated the first (a tenth of the constitutive
        // stage of the peer bars).
        if self.materials.iter().any(|m| m.failure.checks_stress()) {
            self.check_principal_stress_failure();
            self.update_eos();
        }
        self.stage_times.constitutive += clock.lap();
        self.evolve_viscosity_switch(dt);
        self.time += dt;
        self.steps += 1;
        self.check_state()?;
        self.dt_stable = self.stable_dt();
        self.stage_times.integration += clock.lap();
        Ok(())
    }

    /// The Morris-Monaghan switch: each alpha_i over the step, with div v at its end.
    fn evolve_viscosity_switch(&mut self, dt: f64) {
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

    /// Advance the deviatoric stress, plastic strain and temperature of every particle by
    /// `dt` from the state at the start of the step (the strength hook,
    /// `strength::update`, given the particle's density, pressure and energy in a
    /// `StrengthContext`). The predictor saves that state and the velocity gradient there
    /// (in the same loop) and steps with that gradient; the corrector steps from the saved
    /// state with the mean of the saved and the current gradient. Both write the particles,
    /// so the corrector needs no copy back of the saved state. A particle whose failure
    /// model says it carries no shear keeps no deviatoric stress.
    fn strength_step(&mut self, dt: f64, stage: Stage) {
        let mats = &self.materials;
        let p = &mut self.particles;
        let now = &self.rates.grad_v;
        let n = now.len();
        let saved = &mut self.saved;
        if stage == Stage::Predictor {
            saved.resize(n, Saved::default());
        }
        p.stress_dev[..n]
            .par_iter_mut()
            .zip(p.plastic_strain[..n].par_iter_mut())
            .zip(p.plastic_strain_rate[..n].par_iter_mut())
            .zip(p.temperature[..n].par_iter_mut())
            .zip(p.rho[..n].par_iter().zip(p.pressure[..n].par_iter()))
            .zip(p.e[..n].par_iter().zip(p.material[..n].par_iter()))
            .zip(p.damage[..n].par_iter())
            .zip(saved[..n].par_iter_mut().zip(now.par_iter()))
            .for_each(
                |(
                    ((((((s, eps), rate), temp), (&rho, &pressure)), (&e, &m)), &damage),
                    (sv, g_now),
                )| {
                    let mat = &mats[m as usize];
                    if stage == Stage::Predictor {
                        sv.state = StrengthState {
                            stress_dev: *s,
                            plastic_strain: *eps,
                            plastic_strain_rate: *rate,
                            temperature: *temp,
                        };
                        sv.grad_v = *g_now;
                    }
                    let mut st = sv.state;
                    if !mat.failure.carries_shear(damage) {
                        st.stress_dev = [0.0; 6];
                    } else {
                        let mut g = pad3(&sv.grad_v);
                        if stage == Stage::Corrector {
                            let new = pad3(g_now);
                            for a in 0..3 {
                                for b in 0..3 {
                                    g[a][b] = 0.5 * (g[a][b] + new[a][b]);
                                }
                            }
                        }
                        let ctx = StrengthContext {
                            density: rho,
                            reference_density: mat.density,
                            pressure,
                            specific_energy: e,
                            specific_heat: mat.specific_heat,
                            grad_v: g,
                            dt,
                        };
                        strength::update(&mat.strength, &ctx, &mut st);
                    }
                    *s = st.stress_dev;
                    *eps = st.plastic_strain;
                    *rate = st.plastic_strain_rate;
                    *temp = st.temperature;
                },
            );
    }

    /// The failure models' check on the full stress after the strength update
    /// (`Failure::check_stress`; `max_principal_stress`: a particle whose largest principal
    /// stress of sigma = -p I + S exceeds the tensile strength is marked failed and from
    /// then on carries no deviatoric stress and no tension).
    fn check_principal_stress_failure(&mut self) {
        let mats = &self.materials;
        let p = &mut self.particles;
        p.damage
            .par_iter_mut()
            .zip(p.stress_dev.par_iter_mut())
            .zip(p.pressure.par_iter())
            .zip(p.material.par_iter())
            .for_each(|(((damage, s), &pr), &m)| {
                mats[m as usize].failure.check_stress(pr, s, damage);
            });
    }

    /// The particle whose CFL condition sets the stable step, and that step (s).
    pub fn limiting_particle(&self) -> (f64, usize) {
        integrate::stable_dt(
            &self.particles,
            &self.rates,
            self.cfl,
            self.params.viscosity.beta,
        )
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

    /// The first particle (lowest index) whose state is not finite or not physical: a
    /// density that is not finite or not positive, a non-finite internal energy, pressure,
    /// stress, position or velocity, or a smoothing length outside its limits.
    pub fn check_state(&self) -> Result<(), Instability> {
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

    /// Mean neighbour count per particle.
    pub fn mean_neighbours(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            let p = &self.particles;
            self.neighbors.pairs_within(&p.x, &p.h) as f64 / self.len() as f64
        }
    }
}

/// Which half of the strength update's predictor-corrector step (see `advance`).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Stage {
    Predictor,
    Corrector,
}

/// A particle's strength state saved at the start of a step (the predictor and the
/// corrector both start from it) and its velocity gradient there.
#[derive(Debug, Clone, Copy)]
struct Saved<const D: usize> {
    state: StrengthState,
    grad_v: [[f64; D]; D],
}

impl<const D: usize> Default for Saved<D> {
    fn default() -> Self {
        Saved {
            state: StrengthState::default(),
            grad_v: [[0.0; D]; D],
        }
    }
}

/// A D x D velocity gradient as 3x3 (zero outside the first D rows and columns: uniaxial
/// strain in 1D, plane strain in 2D).
fn pad3<const D: usize>(g: &[[f64; D]; D]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for a in 0..D {
        for b in 0..D {
            m[a][b] = g[a][b];
        }
    }
    m
}
