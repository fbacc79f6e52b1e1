//! A finite-element body: the nodes of a hexahedral mesh with lumped masses, and its
//! elements, each with one integration point that carries the material's state
//! (docs/theory.md section 15).
//!
//! One step, kick-drift-kick like the SPH particles (`integrate`):
//!
//! ```text
//!   kick(dt)      v_half = v_n + dt/2 f_n / m           (nodes; fixed components stay 0)
//!   drift(dt)     x_{n+1} = x_n + dt v_half
//!   update(dt)    every element: the velocity gradient from v_half at the mid-step
//!                 geometry, the strength update (Jaumann rate, the model's return), the
//!                 energy and the EOS, the bulk viscosity, the failure check (erosion),
//!                 then its nodal forces at x_{n+1}: stress and hourglass
//!   (contact adds its forces to `force`)
//!   kick(dt)      v_{n+1} = v_half + dt/2 f_{n+1} / m
//! ```
//!
//! The velocity gradient at the mid-step geometry makes a rigid rotation strain-free to
//! round-off: for an orthogonal increment F the mid-point strain increment
//! (F - I)(F + I)^-1 is skew (a Cayley transform).

use super::hex::{self, Nodes};
use super::mesh::{HexMesh, MeshError};
use crate::material::Material;
use crate::strength::{self, StrengthContext, StrengthState};
use rayon::prelude::*;

/// The hourglass control of Flanagan & Belytschko (1981).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HourglassModel {
    /// Forces against the hourglass velocity modes, f = -c_v q gamma with
    /// c_v = kappa rho c V^(2/3) / 4 (the scaling of LS-DYNA's viscous forms).
    Viscous,
    /// Forces against the accumulated hourglass modes, Q += dt k q, f = -Q gamma, with
    /// k = kappa (lambda + 2 mu) V b_jJ b_jJ / 3 (the element's dilatational stiffness,
    /// as Flanagan & Belytschko scale it).
    Stiffness,
}

/// `hourglass = { model, coefficient }` of an FE body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hourglass {
    pub model: HourglassModel,
    /// kappa (dimensionless; 0.05 by default, 0 turns it off).
    pub coefficient: f64,
}

impl Default for Hourglass {
    fn default() -> Self {
        Hourglass {
            model: HourglassModel::Stiffness,
            coefficient: 0.05,
        }
    }
}

/// The bulk viscosity of the elements, q = rho l (c2 l tr(D)^2 - c1 c tr(D)) in
/// compression (tr D < 0), else 0 (von Neumann & Richtmyer's quadratic term with a linear
/// one, as hydrocodes use them; LS-DYNA's defaults c2 = 1.5, c1 = 0.06).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BulkViscosity {
    pub linear: f64,
    pub quadratic: f64,
}

impl Default for BulkViscosity {
    fn default() -> Self {
        BulkViscosity {
            linear: 0.06,
            quadratic: 1.5,
        }
    }
}

/// The state of one element (its one integration point), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// Mass, kg (constant).
    pub mass: f64,
    /// Volume, m^3.
    pub volume: f64,
    /// Density, kg/m^3.
    pub rho: f64,
    /// Specific internal energy, J/kg.
    pub e: f64,
    /// Pressure (compression positive), Pa.
    pub p: f64,
    /// Bulk viscosity, Pa.
    pub q: f64,
    /// The EOS's sound speed, m/s.
    pub c: f64,
    /// The characteristic length for the step, m.
    pub length: f64,
    /// Deviatoric stress, plastic strain, temperature.
    pub strength: StrengthState,
    /// 0 intact, 1 failed.
    pub damage: f64,
    /// When the element failed and was eroded, s (infinite while it is there).
    pub failed_at: f64,
    /// The accumulated hourglass forces Q_ai (stiffness form), N.
    pub hourglass: [[f64; 3]; 4],
    /// The work done against the hourglass forces over the last step, J.
    pub hourglass_work: f64,
    /// The nodal forces of the element, N.
    pub force: Nodes,
}

/// The values of an element's state (`Element::values`).
const ELEMENT_VALUES: usize = 8 + 9 + 2 + 12 + 1 + 24;

impl Element {
    /// The evolving state as numbers, in a fixed order (checkpoints).
    fn values(&self) -> Vec<f64> {
        let st = &self.strength;
        let mut v = vec![
            self.mass,
            self.volume,
            self.rho,
            self.e,
            self.p,
            self.q,
            self.c,
            self.length,
        ];
        v.extend_from_slice(&st.stress_dev);
        v.extend([st.plastic_strain, st.plastic_strain_rate, st.temperature]);
        v.extend([self.damage, self.failed_at]);
        v.extend(self.hourglass.iter().flatten());
        v.push(self.hourglass_work);
        v.extend(self.force.iter().flatten());
        debug_assert_eq!(v.len(), ELEMENT_VALUES);
        v
    }

    /// The inverse of `values`.
    fn set_values(&mut self, v: &[f64]) {
        let mut it = v.iter().copied();
        let mut next = || it.next().unwrap_or(0.0);
        self.mass = next();
        self.volume = next();
        self.rho = next();
        self.e = next();
        self.p = next();
        self.q = next();
        self.c = next();
        self.length = next();
        for k in 0..6 {
            self.strength.stress_dev[k] = next();
        }
        self.strength.plastic_strain = next();
        self.strength.plastic_strain_rate = next();
        self.strength.temperature = next();
        self.damage = next();
        self.failed_at = next();
        for row in self.hourglass.iter_mut() {
            for x in row.iter_mut() {
                *x = next();
            }
        }
        self.hourglass_work = next();
        for row in self.force.iter_mut() {
            for x in row.iter_mut() {
                *x = next();
            }
        }
    }

    /// Whether the element is still in the mesh.
    #[inline]
    pub fn alive(&self) -> bool {
        self.failed_at.is_infinite()
    }

    /// The von Mises stress, Pa.
    pub fn von_mises(&self) -> f64 {
        strength::von_mises(&self.strength.stress_dev)
    }
}

/// An element that turned inside out (or got a non-finite state) during the run.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementFailure {
    pub element: usize,
    pub quantity: &'static str,
    pub value: f64,
}

impl std::fmt::Display for ElementFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "element {} has {} = {:e}: the mesh inverted there (a smaller step, more \
             hourglass control or a finer mesh)",
            self.element, self.quantity, self.value
        )
    }
}

/// The largest value of an element quantity over the run: the value, the time and the
/// element.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Peak {
    pub value: f64,
    pub time: f64,
    pub element: usize,
}

/// A finite-element body.
#[derive(Debug, Clone)]
pub struct FeBody {
    pub name: String,
    pub material: Material,
    /// The mesh in its reference configuration.
    pub mesh: HexMesh,
    /// Node positions, m, velocities, m/s, lumped masses, kg, forces, N.
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub mass: Vec<f64>,
    pub force: Vec<[f64; 3]>,
    /// Velocity components held at zero (clamps, symmetry planes).
    pub fixed: Vec<[bool; 3]>,
    /// The nodes on a symmetry plane: a face of four of them is the cut, not a surface of
    /// the body (no contact acts on it).
    pub on_symmetry_plane: Vec<bool>,
    pub elements: Vec<Element>,
    pub hourglass: Hourglass,
    pub bulk: BulkViscosity,
    /// The work done against the hourglass forces since the start, J.
    pub hourglass_energy: f64,
    /// Simulated time, s (the failure times).
    pub time: f64,
    /// The largest von Mises stress any element has carried since the start, Pa, when and
    /// in which element (the summary's `fe.BODY.max_von_mises*`).
    pub peak_von_mises: Peak,
    /// Erode an element that inverts instead of stopping the run (`erode_inverted`), and
    /// how many have been eroded so (they count among the failed elements too).
    pub erode_inverted: bool,
    pub inverted: usize,
    /// The first element to erode: (time s, element, its centre then m).
    pub first_failure: Option<(f64, usize, [f64; 3])>,
    /// For node n, its (element, local node) pairs: `adjacency[start[n]..start[n + 1]]`.
    adjacency: Vec<(u32, u8)>,
    start: Vec<u32>,
}

impl FeBody {
    /// A body of `mesh` at rest in its reference state (density, zero pressure where the EOS
    /// gives it, `temperature` K).
    pub fn new(
        name: &str,
        material: Material,
        mesh: HexMesh,
        temperature: f64,
        hourglass: Hourglass,
        bulk: BulkViscosity,
    ) -> Result<FeBody, MeshError> {
        mesh.check()?;
        let rho0 = material.density;
        let n = mesh.nodes.len();
        let mut mass = vec![0.0; n];
        let mut elements = Vec::with_capacity(mesh.elements.len());
        for (k, c) in mesh.elements.iter().enumerate() {
            let xe = mesh.element_nodes(k);
            let g = hex::geometry(&xe);
            let m = rho0 * g.volume;
            for &node in c {
                mass[node as usize] += 0.125 * m;
            }
            let st = material.eos.evaluate(rho0, rho0, 0.0);
            elements.push(Element {
                mass: m,
                volume: g.volume,
                rho: rho0,
                e: 0.0,
                p: st.pressure,
                q: 0.0,
                c: st.sound_speed_sq.sqrt(),
                length: hex::characteristic_length(&xe, g.volume),
                strength: StrengthState {
                    temperature,
                    ..Default::default()
                },
                damage: 0.0,
                failed_at: f64::INFINITY,
                hourglass: [[0.0; 3]; 4],
                hourglass_work: 0.0,
                force: [[0.0; 3]; 8],
            });
        }
        let mut count = vec![0u32; n + 1];
        for c in &mesh.elements {
            for &node in c {
                count[node as usize + 1] += 1;
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut adjacency = vec![(0u32, 0u8); count[n] as usize];
        for (k, c) in mesh.elements.iter().enumerate() {
            for (l, &node) in c.iter().enumerate() {
                let slot = &mut fill[node as usize];
                adjacency[*slot as usize] = (k as u32, l as u8);
                *slot += 1;
            }
        }
        Ok(FeBody {
            name: name.to_string(),
            material,
            x: mesh.nodes.clone(),
            v: vec![[0.0; 3]; n],
            mass,
            force: vec![[0.0; 3]; n],
            fixed: vec![[false; 3]; n],
            on_symmetry_plane: vec![false; n],
            elements,
            hourglass,
            bulk,
            hourglass_energy: 0.0,
            time: 0.0,
            peak_von_mises: Peak::default(),
            erode_inverted: false,
            inverted: 0,
            first_failure: None,
            mesh,
            adjacency,
            start: count,
        })
    }

    /// Nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The signal speed of an element: the dilatational wave, sqrt(c^2 + 4 G / (3 rho)).
    pub fn wave_speed(&self, el: &Element) -> f64 {
        let g = if self.material.failure.carries_shear(el.damage) {
            self.material.strength.shear_modulus_at(
                self.material.density,
                el.rho,
                el.p,
                el.strength.temperature,
            )
        } else {
            0.0
        };
        (el.c * el.c + 4.0 * g / (3.0 * el.rho)).sqrt()
    }

    /// The stable step (CFL number `cfl`) and the element that sets it: the dilatational
    /// wave across the element's characteristic length, with the bulk viscosity's share,
    /// dt = cfl l / (Q + sqrt(Q^2 + c^2)), Q = c1 c + c2 l |tr D| (as LS-DYNA takes it).
    pub fn stable_dt(&self, cfl: f64, div: &[f64]) -> (f64, usize) {
        let mut best = (f64::INFINITY, 0);
        for (k, el) in self.elements.iter().enumerate() {
            if !el.alive() {
                continue;
            }
            let c = self.wave_speed(el);
            let d = div.get(k).copied().unwrap_or(0.0).min(0.0).abs();
            let qv = self.bulk.linear * c + self.bulk.quadratic * el.length * d;
            let dt = cfl * el.length / (qv + (qv * qv + c * c).sqrt());
            if dt < best.0 {
                best = (dt, k);
            }
        }
        best
    }

    /// Half a kick: v += dt/2 f / m; held components stay zero.
    pub fn kick(&mut self, dt: f64) {
        let h = 0.5 * dt;
        self.v
            .par_iter_mut()
            .zip(self.force.par_iter())
            .zip(self.mass.par_iter())
            .zip(self.fixed.par_iter())
            .for_each(|(((v, f), &m), fix)| {
                for a in 0..3 {
                    v[a] = if fix[a] || m <= 0.0 {
                        0.0
                    } else {
                        v[a] + h * f[a] / m
                    };
                }
            });
    }

    /// The drift x += dt v.
    pub fn drift(&mut self, dt: f64) {
        self.x
            .par_iter_mut()
            .zip(self.v.par_iter())
            .for_each(|(x, v)| {
                for a in 0..3 {
                    x[a] += dt * v[a];
                }
            });
    }

    /// The element update over the step `dt` that the drift just took (the velocities
    /// are the half-step ones), then the nodal forces at the new positions. Returns each
    /// element's tr(D) (for the step) or the first element that inverted.
    pub fn update(&mut self, dt: f64) -> Result<Vec<f64>, ElementFailure> {
        self.time += dt;
        let time = self.time;
        let (x, v, mesh) = (&self.x, &self.v, &self.mesh);
        let mat = &self.material;
        let (hg, bulk) = (self.hourglass, self.bulk);
        let erode_inverted = self.erode_inverted;
        let div: Vec<Result<f64, ElementFailure>> = self
            .elements
            .par_iter_mut()
            .enumerate()
            .map(|(k, el)| {
                if !el.alive() {
                    el.force = [[0.0; 3]; 8];
                    el.hourglass_work = 0.0;
                    return Ok(0.0);
                }
                let c = &mesh.elements[k];
                let xe: Nodes = std::array::from_fn(|l| x[c[l] as usize]);
                let ve: Nodes = std::array::from_fn(|l| v[c[l] as usize]);
                match update_element(el, k, &xe, &ve, dt, time, mat, hg, bulk) {
                    Err(e) if erode_inverted && e.quantity == INVERTED => {
                        erode(el, time);
                        Ok(f64::NAN)
                    }
                    r => r,
                }
            })
            .collect();
        let mut out = Vec::with_capacity(div.len());
        for d in div {
            let d = d?;
            // (NaN marks an element eroded for inverting this step.)
            if d.is_nan() {
                self.inverted += 1;
                out.push(0.0);
            } else {
                out.push(d);
            }
        }
        self.hourglass_energy += self.elements.iter().map(|e| e.hourglass_work).sum::<f64>();
        if self.first_failure.is_none() {
            // (The lowest-numbered of the step's, for any thread count.)
            if let Some(k) = self.elements.iter().position(|e| e.failed_at == time) {
                self.first_failure = Some((time, k, self.element_centre(k)));
            }
        }
        for (k, el) in self.elements.iter().enumerate() {
            let s = el.von_mises();
            if el.alive() && s > self.peak_von_mises.value {
                self.peak_von_mises = Peak {
                    value: s,
                    time,
                    element: k,
                };
            }
        }
        self.assemble();
        Ok(out)
    }

    /// The nodal forces from the elements' (in a fixed order: any thread count gives the
    /// same bits).
    pub fn assemble(&mut self) {
        let (adj, start, els) = (&self.adjacency, &self.start, &self.elements);
        self.force.par_iter_mut().enumerate().for_each(|(n, f)| {
            let mut s = [0.0; 3];
            for &(e, l) in &adj[start[n] as usize..start[n + 1] as usize] {
                let fe = els[e as usize].force[l as usize];
                for a in 0..3 {
                    s[a] += fe[a];
                }
            }
            *f = s;
        });
    }

    /// Kinetic energy of the nodes, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.v
            .iter()
            .zip(&self.mass)
            .map(|(v, &m)| 0.5 * m * hex::dot(*v, *v))
            .sum()
    }

    /// Internal energy of the elements (those still there and those eroded: the energy an
    /// eroded element held stays in the balance), J.
    pub fn internal_energy(&self) -> f64 {
        self.elements.iter().map(|e| e.mass * e.e).sum()
    }

    /// Write or read the evolving state (checkpoints): nodes, elements, the hourglass work
    /// and the clock, always in the same order. The mesh, masses and constraints come from
    /// the scenario.
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        c.vec(&mut self.x);
        c.vec(&mut self.v);
        c.vec(&mut self.force);
        let mut flat: Vec<f64> = self.elements.iter().flat_map(|e| e.values()).collect();
        c.vec(&mut flat);
        if c.reading() {
            for (e, chunk) in self
                .elements
                .iter_mut()
                .zip(flat.chunks_exact(ELEMENT_VALUES))
            {
                e.set_values(chunk);
            }
        }
        c.val(&mut self.hourglass_energy);
        c.val(&mut self.time);
        c.val(&mut self.peak_von_mises.value);
        c.val(&mut self.peak_von_mises.time);
        c.usize(&mut self.peak_von_mises.element);
        c.usize(&mut self.inverted);
        let mut has = self.first_failure.is_some() as u8;
        c.val(&mut has);
        let (mut t, mut k, mut x) = self.first_failure.unwrap_or((0.0, 0, [0.0; 3]));
        c.val(&mut t);
        c.usize(&mut k);
        c.val(&mut x);
        self.first_failure = (has != 0).then_some((t, k, x));
    }

    /// The centre of element `k` (the mean of its nodes), m.
    pub fn element_centre(&self, k: usize) -> [f64; 3] {
        let c = &self.mesh.elements[k];
        std::array::from_fn(|a| c.iter().map(|&n| self.x[n as usize][a]).sum::<f64>() / 8.0)
    }

    /// Number of eroded elements.
    pub fn failed(&self) -> usize {
        self.elements.iter().filter(|e| !e.alive()).count()
    }
}

/// The quantity an inverted element reports.
const INVERTED: &str = "min det J / mean";

/// Erosion: the element leaves the mesh at `time`; its mass stays on its nodes.
fn erode(el: &mut Element, time: f64) {
    el.failed_at = time;
    el.force = [[0.0; 3]; 8];
    el.hourglass_work = 0.0;
    el.strength.stress_dev = [0.0; 6];
    el.q = 0.0;
    el.damage = el.damage.max(1.0);
}

/// One element over one step (see `FeBody::update`).
#[allow(clippy::too_many_arguments)]
fn update_element(
    el: &mut Element,
    k: usize,
    xe: &Nodes,
    ve: &Nodes,
    dt: f64,
    time: f64,
    mat: &Material,
    hg: Hourglass,
    bulk: BulkViscosity,
) -> Result<f64, ElementFailure> {
    let xm: Nodes =
        std::array::from_fn(|l| std::array::from_fn(|a| xe[l][a] - 0.5 * dt * ve[l][a]));
    let gm = hex::geometry(&xm);
    let l = hex::velocity_gradient(ve, &gm.b);
    let g = hex::geometry(xe);
    // (Written so that a NaN volume or ratio fails too.)
    let valid = g.volume > 0.0 && g.min_jacobian_ratio > 0.0;
    if !valid {
        return Err(ElementFailure {
            element: k,
            quantity: INVERTED,
            value: g.min_jacobian_ratio,
        });
    }
    let rho0 = mat.density;
    let rho_old = el.rho;
    let rho = el.mass / g.volume;
    let div = l[0][0] + l[1][1] + l[2][2];
    // The strength update (Jaumann rate with the spin of L, the model's return).
    let s_old = el.strength.stress_dev;
    let ctx = StrengthContext {
        density: rho,
        reference_density: rho0,
        pressure: el.p,
        specific_energy: el.e,
        specific_heat: mat.specific_heat,
        grad_v: l,
        dt,
    };
    if mat.failure.carries_shear(el.damage) {
        strength::update(&mat.strength, &ctx, &mut el.strength);
    } else {
        el.strength.stress_dev = [0.0; 6];
    }
    // The energy: the deviatoric work with the mean of the old and new S, the pressure
    // work with the mean of the old and new p (predictor-corrector on the EOS), the bulk
    // viscosity's with the old q.
    let s_new = el.strength.stress_dev;
    let d = [
        l[0][0],
        l[1][1],
        l[2][2],
        0.5 * (l[0][1] + l[1][0]),
        0.5 * (l[1][2] + l[2][1]),
        0.5 * (l[2][0] + l[0][2]),
    ];
    let mut sd = 0.0;
    for a in 0..6 {
        let w = if a < 3 { 1.0 } else { 2.0 };
        sd += w * 0.5 * (s_old[a] + s_new[a]) * d[a];
    }
    let rho_mid = 0.5 * (rho + rho_old);
    let dv = 1.0 / rho - 1.0 / rho_old;
    let e_dev = el.e + dt * sd / rho_mid - el.q * dv;
    let p_pred = mat.eos.evaluate(rho0, rho, e_dev - el.p * dv).pressure;
    let e = e_dev - 0.5 * (el.p + p_pred) * dv;
    let st = mat.eos.evaluate(rho0, rho, e);
    let mut p = mat.failure.limit_pressure(st.pressure, &mut el.damage);
    if mat.failure.checks_stress() {
        let eps = el.strength.plastic_strain;
        mat.failure
            .check_stress(p, &mut el.strength.stress_dev, eps, &mut el.damage);
        p = mat.failure.limit_pressure(st.pressure, &mut el.damage);
    }
    el.rho = rho;
    el.e = e;
    el.p = p;
    el.c = st.sound_speed_sq.sqrt();
    el.volume = g.volume;
    el.length = hex::characteristic_length(xe, g.volume);
    if !(e.is_finite() && p.is_finite()) {
        return Err(ElementFailure {
            element: k,
            quantity: if e.is_finite() {
                "pressure"
            } else {
                "specific energy"
            },
            value: if e.is_finite() { p } else { e },
        });
    }
    if el.damage >= 1.0 {
        erode(el, time);
        return Ok(div);
    }
    // The bulk viscosity in compression.
    let len = el.length;
    let cs = el.c;
    el.q = if div < 0.0 {
        rho * len * (bulk.quadratic * len * div * div - bulk.linear * cs * div)
    } else {
        0.0
    };
    // The nodal forces of the stress: f_I = -V sigma b_I, sigma = S - (p + q) I.
    let s = el.strength.stress_dev;
    let pq = el.p + el.q;
    let sigma = [
        [s[0] - pq, s[3], s[5]],
        [s[3], s[1] - pq, s[4]],
        [s[5], s[4], s[2] - pq],
    ];
    let mut force = [[0.0; 3]; 8];
    for n in 0..8 {
        for a in 0..3 {
            let mut t = 0.0;
            for c in 0..3 {
                t += sigma[a][c] * g.b[n][c];
            }
            force[n][a] = -g.volume * t;
        }
    }
    // Hourglass control.
    el.hourglass_work = 0.0;
    if hg.coefficient > 0.0 {
        let gamma = hex::hourglass_shapes(xe, &g.b);
        let mut rate = [[0.0; 3]; 4];
        for a in 0..4 {
            for n in 0..8 {
                for i in 0..3 {
                    rate[a][i] += gamma[a][n] * ve[n][i];
                }
            }
        }
        let mut q = [[0.0; 3]; 4];
        // The generalised forces' mean over the step, for the work done against them (the
        // stiffness form's are stored springs: the old and new forces' mean is the work's
        // trapezoid, as the deviatoric work takes the old and new S; the end force alone
        // would add dt^2 kh rate^2 / 2 a step, a creep of the energy balance).
        let mut q_mean = [[0.0; 3]; 4];
        match hg.model {
            HourglassModel::Viscous => {
                let cv = hg.coefficient * rho * cs.max(1e-30) * g.volume.powf(2.0 / 3.0) / 4.0;
                for a in 0..4 {
                    for i in 0..3 {
                        q[a][i] = cv * rate[a][i];
                        q_mean[a][i] = q[a][i];
                    }
                }
            }
            HourglassModel::Stiffness => {
                let gm = mat
                    .strength
                    .shear_modulus_at(rho0, rho, el.p, el.strength.temperature);
                // lambda + 2 mu = K + 4/3 G, K = rho c^2 of the EOS.
                let modulus = rho * cs * cs + 4.0 / 3.0 * gm;
                let bb: f64 = g.b.iter().map(|r| hex::dot(*r, *r)).sum();
                let kh = hg.coefficient * modulus * g.volume * bb / 3.0;
                for a in 0..4 {
                    for i in 0..3 {
                        let old = el.hourglass[a][i];
                        el.hourglass[a][i] += dt * kh * rate[a][i];
                        q[a][i] = el.hourglass[a][i];
                        q_mean[a][i] = 0.5 * (old + q[a][i]);
                    }
                }
            }
        }
        let mut work = 0.0;
        for a in 0..4 {
            for i in 0..3 {
                work += q_mean[a][i] * rate[a][i];
            }
        }
        el.hourglass_work = dt * work;
        for n in 0..8 {
            for i in 0..3 {
                let mut t = 0.0;
                for a in 0..4 {
                    t += q[a][i] * gamma[a][n];
                }
                force[n][i] -= t;
            }
        }
    }
    el.force = force;
    Ok(div)
}
