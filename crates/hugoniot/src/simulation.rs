//! A run's state in dimension D: its systems, their coupling, and the time step.
//!
//! `Simulation` holds the SPH system (`system::sph::SphSystem`, every body's particles)
//! and the walls' contact (`contact::Contact`), and advances them with the kick-drift-kick
//! step whose data flow `system` describes. It names no model: the constitutive updates
//! (EOS, strength, failure) are the SPH system's, and are at the end of this file.

use crate::contact::{
    fe_fe::FeFeContact, fe_walls::FeWallContact, sph_fe::SphFeContact, walls::ContactParams,
    Contact,
};
use crate::fe::{ElementFailure, FeBody};
use crate::scenario::{Loaded, ScenarioError};
use crate::strength::{self, StrengthContext, StrengthState};
use crate::system::{sph::SphSystem, System};
use crate::timing::{Lap, StageTimes};
use rayon::prelude::*;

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
    /// The SPH bodies.
    pub sph: SphSystem<D>,
    /// The rigid walls and what they did.
    pub contact: Contact<D>,
    /// The finite-element bodies (3D only; docs/theory.md section 15).
    pub fe: Vec<FeBody>,
    /// The penalty contacts between SPH and FE bodies.
    pub fe_contacts: Vec<SphFeContact>,
    /// The penalty contacts between two FE bodies.
    pub fe_fe_contacts: Vec<FeFeContact>,
    /// The rigid walls' contact with each FE body's nodes.
    pub fe_walls: Vec<FeWallContact>,
    /// Each FE body's element dilatation rates tr(D) of the last update, 1/s (the step's
    /// bulk-viscosity share).
    fe_div: Vec<Vec<f64>>,
    /// An FE element that inverted during the last evaluation.
    fe_failure: Option<(usize, ElementFailure)>,
    /// Simulated time, s.
    pub time: f64,
    pub steps: u64,
    /// The step the last `stable_dt` allowed, s.
    pub dt_stable: f64,
    pub cfl: f64,
    /// The finite elements' factor on their critical step.
    pub element_cfl: f64,
    pub dt_max: Option<f64>,
    /// The step `advance` is taking (0 outside it): the neighbour search uses a Verlet
    /// skin only when the particles' relative speeds let it last a few steps of this size.
    step_dt: f64,
    /// Wall-clock seconds per stage of `evaluate` and `advance` since `new` (the output
    /// stage stays 0 here: `run::run` adds it). Timing only; reset it freely.
    pub stage_times: StageTimes,
}

impl<const D: usize> Simulation<D> {
    /// Fill the bodies and evaluate the rates at t = 0.
    pub fn new(loaded: &Loaded) -> Result<Self, ScenarioError> {
        let sc = &loaded.scenario;
        let sph = SphSystem::<D>::new(loaded)?;
        let min_spacing = sc
            .bodies
            .iter()
            .map(|b| b.spacing)
            .fold(f64::INFINITY, f64::min);
        // Default gauge cell: four of the finest spacings.
        let contact = Contact::new(&sc.walls, &sph.particles.x, 4.0 * min_spacing);
        let mut sim = Simulation {
            sph,
            contact,
            fe: Vec::new(),
            fe_contacts: Vec::new(),
            fe_fe_contacts: Vec::new(),
            fe_walls: Vec::new(),
            fe_div: Vec::new(),
            fe_failure: None,
            time: 0.0,
            steps: 0,
            dt_stable: 0.0,
            cfl: sc.time.cfl,
            element_cfl: sc.time.element_cfl,
            dt_max: sc.time.dt_max,
            step_dt: 0.0,
            stage_times: StageTimes::default(),
        };
        sim.add_scenario_fe_bodies(loaded)?;
        sim.sph.update_eos();
        sim.contact
            .set_reference_speeds(&sim.sph.particles.sound_speed);
        sim.evaluate();
        sim.sph.update_eos();
        sim.dt_stable = sim.stable_dt();
        Ok(sim)
    }

    pub fn len(&self) -> usize {
        self.sph.len()
    }

    /// Write or read the whole evolving state (checkpoints): the clock, the systems, then
    /// the contact. What is not listed is either fixed by the scenario (materials, walls,
    /// parameters) or rebuilt at every evaluation.
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        c.val(&mut self.time);
        c.val(&mut self.steps);
        c.val(&mut self.dt_stable);
        self.sph.transfer(c);
        self.contact.transfer(c);
        // The FE bodies and their contacts, only where the scenario has them (so that an
        // SPH-only checkpoint is what it always was).
        if !self.fe.is_empty() {
            for b in &mut self.fe {
                b.transfer(c);
            }
            c.nested(&mut self.fe_div);
            for w in &mut self.fe_walls {
                c.vec(&mut w.force);
                c.vec(&mut w.force_prev);
            }
            for k in &mut self.fe_contacts {
                k.transfer(c);
            }
            for k in &mut self.fe_fe_contacts {
                c.val(&mut k.force_on_first);
                c.usize(&mut k.active);
                c.val(&mut k.spring_energy);
                c.val(&mut k.friction_work);
                c.val(&mut k.spring_time);
            }
        }
    }

    pub fn is_empty(&self) -> bool {
        self.sph.is_empty()
    }
}

impl<const D: usize> SphSystem<D> {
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
}

impl<const D: usize> Simulation<D> {
    /// All rates at the current state: the SPH system's h, ghosts, neighbour lists and
    /// pair passes, then the walls' contact; the ghosts are removed again at the end.
    pub fn evaluate(&mut self) {
        let mut clock = Lap::start();
        let sph = &mut self.sph;
        let n = sph.prepare_evaluation(&self.contact.mirror_walls(), self.step_dt);
        self.stage_times.neighbours += clock.lap();
        sph.pair_passes(n, &mut self.stage_times, &mut clock);
        let prm = ContactParams {
            cfl: self.cfl,
            h_factor: sph.params.h_factor,
            dt: if self.dt_stable > 0.0 {
                self.dt_stable
            } else {
                f64::INFINITY
            },
        };
        self.contact.apply(
            &sph.particles,
            n,
            prm,
            &sph.symmetry,
            &sph.rates.acc_wall,
            &sph.rates.acc_wall_av,
            &mut sph.rates.acc,
        );
        let fe = !self.fe.is_empty();
        if fe {
            self.stage_times.pass2 += clock.lap();
        }
        // The FE bodies' element update over the step (their nodes drifted with the
        // particles), then the contact between particles and faces.
        if self.step_dt > 0.0 {
            for (k, b) in self.fe.iter_mut().enumerate() {
                match b.update(self.step_dt) {
                    Ok(div) => self.fe_div[k] = div,
                    Err(e) => self.fe_failure = Some((k, e)),
                }
            }
        }
        if fe {
            self.stage_times.fe_elements += clock.lap();
        }
        // The step these positions end (infinite outside a step): the contacts tell motion
        // from geometry with it.
        let step = if self.step_dt > 0.0 {
            self.step_dt
        } else {
            f64::INFINITY
        };
        for c in &mut self.fe_contacts {
            let p = &sph.particles;
            // The half-step velocities within a step (the FE nodes' are), else the state's.
            let v = if sph.half.v.len() >= n {
                &sph.half.v
            } else {
                &p.v
            };
            c.apply(
                &p.x,
                v,
                &p.mass,
                &p.body,
                n,
                &mut self.fe[c.fe_body],
                step,
                &mut sph.rates.acc,
            );
        }
        for c in &mut self.fe_fe_contacts {
            c.apply(&mut self.fe, prm.dt);
        }
        if self.step_dt > 0.0 && !self.contact.walls.is_empty() {
            for (b, w) in self.fe.iter_mut().zip(&mut self.fe_walls) {
                w.apply(
                    &self.contact.walls,
                    &mut self.contact.samples,
                    &sph.symmetry,
                    b,
                );
            }
        }
        if fe {
            self.stage_times.fe_contact += clock.lap();
        }
        sph.finish_evaluation(n);
        self.stage_times.pass2 += clock.lap();
    }

    /// Energies of the particles and the FE bodies, with the energy given to the walls,
    /// the hourglass work, the energy held by the FE contacts' penalty springs and the
    /// work their friction dissipated.
    pub fn energies(&self) -> crate::diagnostics::Energies {
        let mut e = self.sph.energies();
        e.contact_work = self.contact.work;
        for b in &self.fe {
            e.kinetic += b.kinetic_energy();
            e.internal += b.internal_energy();
            e.hourglass += b.hourglass_energy;
        }
        e.contact_work += self
            .fe_contacts
            .iter()
            .map(|c| c.spring_energy + c.friction_work)
            .sum::<f64>();
        e.contact_work += self
            .fe_fe_contacts
            .iter()
            .map(|c| c.spring_energy + c.friction_work)
            .sum::<f64>();
        e
    }

    /// The scenario's finite-element bodies (meshed, placed and set moving as the SPH
    /// bodies are) and their contacts with SPH bodies.
    fn add_scenario_fe_bodies(&mut self, loaded: &Loaded) -> Result<(), ScenarioError> {
        use crate::scenario::Discretization;
        let sc = &loaded.scenario;
        let mut index = vec![usize::MAX; sc.bodies.len()];
        for (bi, b) in sc.bodies.iter().enumerate() {
            let Discretization::FeHex(f) = &b.discretization else {
                continue;
            };
            let mesh = match &f.mesh {
                Some(file) => Some(file.mesh.clone()),
                None => crate::fe::mesh::HexMesh::of_shape(&b.shape, f.layers, f.size),
            };
            let mut mesh = mesh.ok_or_else(|| {
                loaded.spans.error(
                    &format!("bodies[{bi}].shape"),
                    "an fe_hex body meshes a `box`, a `shell` or a `cylinder`",
                    None,
                )
            })?;
            let rotate = b.rotate.as_ref().map(|r| (r.axis.as_slice(), r.degrees));
            crate::geometry::transform_points(&mut mesh.nodes, rotate, &b.translate, 3);
            mesh.orient();
            // The whole body's centroid (the spin is about it), before the symmetry cut.
            let centre = crate::geometry::centroid(&mesh.nodes);
            // Symmetry planes: the elements on the far side are the mirrored half; the
            // nodes on a plane keep zero velocity normal to it (axis-aligned planes).
            let mut on_plane: Vec<([f64; 3], [f64; 3], usize)> = Vec::new();
            for (k, sp) in sc.symmetry_planes.iter().enumerate() {
                let len = sp.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
                let nrm: [f64; 3] = std::array::from_fn(|a| sp.normal[a] / len);
                let Some(axis) = (0..3).find(|&a| nrm[a].abs() == 1.0) else {
                    return Err(loaded.spans.error(
                        &format!("symmetry_planes[{k}].normal"),
                        format!(
                            "finite-element body `{}` needs axis-aligned symmetry planes",
                            b.name
                        ),
                        None,
                    ));
                };
                let point = [sp.point[0], sp.point[1], sp.point[2]];
                mesh.cut(point, nrm);
                on_plane.push((point, nrm, axis));
            }
            let mat = sc.materials[b.material].clone();
            let mut body = FeBody::new(
                &b.name,
                mat,
                mesh,
                b.temperature,
                f.hourglass,
                Default::default(),
            )
            .map(|mut body| {
                body.erode_inverted = f.erode_inverted;
                body
            })
            .map_err(|e| {
                let key = if f.mesh.is_some() { "mesh" } else { "shape" };
                loaded.spans.error(
                    &format!("bodies[{bi}].{key}"),
                    format!("body `{}`: {e}", b.name),
                    None,
                )
            })?;
            let tol = 1e-9 * f.size;
            for n in 0..body.len() {
                for (point, nrm, axis) in &on_plane {
                    let d: f64 = (0..3).map(|a| (body.x[n][a] - point[a]) * nrm[a]).sum();
                    if d.abs() < tol {
                        body.fixed[n][*axis] = true;
                        body.on_symmetry_plane[n] = true;
                    }
                }
            }
            for n in 0..body.len() {
                let w =
                    crate::geometry::rigid_velocity(&body.x[n], &centre, &b.angular_velocity, 3);
                body.v[n] = std::array::from_fn(|a| {
                    if body.fixed[n][a] {
                        0.0
                    } else {
                        b.velocity[a] + w[a]
                    }
                });
            }
            for el in &mut body.elements {
                el.e = b.internal_energy;
            }
            index[bi] = self.add_fe_body(body);
        }
        for c in &sc.contacts {
            let [a, b] = c.between;
            if index[a] != usize::MAX {
                self.fe_fe_contacts.push(FeFeContact::new(
                    [index[a], index[b]],
                    c.stiffness,
                    c.gap,
                    c.friction,
                ));
            } else {
                self.fe_contacts.push(
                    SphFeContact::new(a as u16, index[b], c.stiffness, c.gap)
                        .with_friction(c.friction),
                );
            }
        }
        Ok(())
    }

    /// Adds a finite-element body (3D only) and returns its index in `fe`.
    pub fn add_fe_body(&mut self, body: FeBody) -> usize {
        assert!(D == 3, "finite-element bodies are three-dimensional");
        self.fe_div.push(vec![0.0; body.elements.len()]);
        self.fe_walls
            .push(FeWallContact::new(&body, self.element_cfl));
        self.fe.push(body);
        self.dt_stable = self.stable_dt();
        self.fe.len() - 1
    }

    /// The stable step at the current state (including dt_max).
    pub fn stable_dt(&self) -> f64 {
        let (mut dt, _) = self.limiting_particle();
        for (b, div) in self.fe.iter().zip(&self.fe_div) {
            dt = dt.min(b.stable_dt(self.element_cfl, div).0);
        }
        // Stiff penalty walls (stiffness > 1) cut the step of the particles in contact.
        let dt = self.contact.limit_dt(dt, &self.sph.particles, self.cfl);
        match self.dt_max {
            Some(m) => dt.min(m),
            None => dt,
        }
    }

    /// Advance by `dt` (at most the stable step), then check the state.
    pub fn advance(&mut self, dt: f64) -> Result<(), Instability> {
        let mut clock = Lap::start();
        self.sph.constitutive_start(dt);
        self.stage_times.constitutive += clock.lap();
        self.sph.kick_drift(dt);
        for b in &mut self.fe {
            b.kick(dt);
            b.drift(dt);
        }
        self.contact.begin_step();
        self.stage_times.integration += clock.lap();
        self.step_dt = dt;
        self.evaluate();
        self.step_dt = 0.0;
        clock.lap(); // evaluate timed its own stages
        self.sph.kick(dt);
        for (b, w) in self.fe.iter_mut().zip(&mut self.fe_walls) {
            // (The walls' work on the nodes with their half-step velocities, before the kick.)
            self.contact.work -= w.end_step(dt, &b.v);
            b.kick(dt);
        }
        self.contact
            .end_step(dt, &self.sph.half.v, &self.sph.particles.mass);
        self.stage_times.integration += clock.lap();
        self.sph.constitutive_end(dt);
        self.stage_times.constitutive += clock.lap();
        self.sph.evolve_viscosity_switch(dt);
        self.time += dt;
        self.steps += 1;
        self.sph.check_state()?;
        if let Some((k, e)) = self.fe_failure.take() {
            let centre = self.fe[k].element_centre(e.element).to_vec();
            return Err(Instability {
                particle: e.element,
                body: usize::MAX - k,
                quantity: e.quantity,
                value: e.value,
                position: centre,
                neighbours: 0,
            });
        }
        self.dt_stable = self.stable_dt();
        self.stage_times.integration += clock.lap();
        Ok(())
    }

    /// The particle whose CFL condition sets the stable step, and that step (s).
    pub fn limiting_particle(&self) -> (f64, usize) {
        self.sph.limiting(self.cfl)
    }

    /// The diagnosis of particle `i`: `quantity` went wrong with `value`.
    pub fn instability_at(&self, i: usize, quantity: &'static str, value: f64) -> Instability {
        self.sph.instability_at(i, quantity, value)
    }
}

impl<const D: usize> SphSystem<D> {
    /// The constitutive update at the start of a step: the strength predictor, S* from S_n
    /// with the velocity gradient at the start of the step.
    pub(crate) fn constitutive_start(&mut self, dt: f64) {
        if self.params.strength {
            self.strength_step(dt, Stage::Predictor);
        }
    }

    /// The constitutive update at the end of a step: the strength corrector, the EOS and
    /// the failure rules.
    pub(crate) fn constitutive_end(&mut self, dt: f64) {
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
            .zip(p.material.par_iter().zip(p.plastic_strain.par_iter()))
            .for_each(|(((damage, s), &pr), (&m, &eps))| {
                mats[m as usize].failure.check_stress(pr, s, eps, damage);
            });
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
pub(crate) struct Saved<const D: usize> {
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
