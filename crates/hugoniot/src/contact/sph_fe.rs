//! Penalty contact between the particles of an SPH body and the exterior faces of a
//! finite-element body (docs/theory.md section 15.4): node-to-surface, the particles as
//! the secondary nodes (as OpenRadioss' TYPE7 interface takes SPH particles).
//!
//! Each step, every particle within the gap g of an exterior face, on its outer side or
//! less than half the element's thickness behind it, whose projection on the face's plane
//! falls inside the face, is in contact with it; a particle that sees several faces takes
//! the nearest. The penetration delta = g - d is measured from the point of the face's
//! bilinear surface nearest the particle, along the surface's normal there
//! (`fe_faces::surface_point`); it gives the force k delta along that normal on the
//! particle, and minus that force on the face's four nodes, shared by the shape functions
//! at that point (so that the forces sum to zero, and the spring has a potential however
//! the face warps). The faces are those of the elements still there: they are found again
//! when an element erodes. Depth that geometry makes (an initial penetration, an entry
//! round an edge, a change of face at a fold or an erosion) is kept as an offset the
//! spring does not push back (`SphFeContact::apply`).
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
//!
//! With `friction` mu > 0, Coulomb friction on the slip (the particle's velocity minus the
//! face's at the projection point, its tangential part), capped so that one step never
//! reverses the slip (`fe_faces::PenaltyLaw::pair`); its work is counted in
//! `friction_work`.

use super::fe_faces::{surface_point, ExteriorFaces, FaceGrid, PenaltyLaw};
use crate::fe::hex::dot as hex_dot;

use crate::fe::FeBody;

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
    /// The Coulomb friction coefficient mu (>= 0).
    pub friction: f64,
    /// The FE body's exterior faces.
    faces: ExteriorFaces,
    /// The force the particles exert on the FE body at the last evaluation, N.
    pub force_on_fe: [f64; 3],
    /// The particles in contact at the last evaluation.
    pub active: usize,
    /// The energy stored in the penalty springs at the last evaluation, J.
    pub spring_energy: f64,
    /// The work friction dissipated since t = 0, J.
    pub friction_work: f64,
    /// The time of the springs' mass-scaled stiffness: the first step, s (infinite
    /// before it).
    pub spring_time: f64,
    /// Per particle: the part of its penetration that came from jumps in geometry (an
    /// initial penetration, an edge, a fold, an erosion), which the spring does not push
    /// back, m, and its penetration at the last evaluation (0 out of contact), m.
    pub offset: Vec<f64>,
    pub last: Vec<f64>,
    /// The face (`ExteriorFaces::key`) each particle pressed on at the last evaluation.
    pub face: Vec<u32>,
}

impl SphFeContact {
    pub fn new(sph_body: u16, fe_body: usize, stiffness: f64, gap: f64) -> Self {
        SphFeContact {
            sph_body,
            fe_body,
            stiffness,
            gap,
            friction: 0.0,
            faces: ExteriorFaces::default(),
            force_on_fe: [0.0; 3],
            active: 0,
            spring_energy: 0.0,
            friction_work: 0.0,
            spring_time: f64::INFINITY,
            offset: Vec::new(),
            last: Vec::new(),
            face: Vec::new(),
        }
    }

    /// Write or read the evolving state (checkpoints).
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        c.val(&mut self.force_on_fe);
        c.usize(&mut self.active);
        c.val(&mut self.spring_energy);
        c.val(&mut self.friction_work);
        c.val(&mut self.spring_time);
        c.vec(&mut self.offset);
        c.vec(&mut self.last);
        c.vec(&mut self.face);
    }

    /// With Coulomb friction of coefficient `mu`.
    pub fn with_friction(mut self, mu: f64) -> Self {
        self.friction = mu;
        self
    }

    /// The contact forces at the current positions: added to the accelerations `acc` of
    /// the first `n` particles (positions `x`, velocities `v` (the half-step ones within a
    /// step), masses `mass`, bodies `body`) and to the FE body's nodal forces. `dt` is the
    /// step (infinite before the first).
    #[allow(clippy::too_many_arguments)]
    pub fn apply<const D: usize>(
        &mut self,
        x: &[[f64; D]],
        v: &[[f64; D]],
        mass: &[f64],
        body: &[u16],
        n: usize,
        fe: &mut FeBody,
        dt: f64,
        acc: &mut [[f64; D]],
    ) {
        assert!(D == 3, "SPH-FE contact is three-dimensional");
        let faces = self.faces.current(fe);
        let grid = FaceGrid::new(&faces, self.gap);
        let law = PenaltyLaw::for_step(
            self.stiffness,
            self.gap,
            self.friction,
            &mut self.spring_time,
            dt,
            true,
        );
        self.offset.resize(n, 0.0);
        self.last.resize(n, 0.0);
        self.face.resize(n, u32::MAX);
        let stepping = dt.is_finite() && dt > 0.0;
        let mut total = [0.0; 3];
        let mut active = 0;
        let mut energy = 0.0;
        let mut dissipated = 0.0;
        for i in 0..n {
            if body[i] != self.sph_body {
                continue;
            }
            let xi = [x[i][0], x[i][1], x[i][2]];
            // The face is found by the distance from its plane; the depth is taken from
            // its surface (`surface_point`).
            let found = grid.nearest(&faces, xi, |_| false).and_then(|(_, fi)| {
                let sp = surface_point(&faces[fi as usize], xi);
                (sp.d < self.gap).then_some((sp, fi))
            });
            let Some((sp, fi)) = found else {
                self.offset[i] = 0.0;
                self.last[i] = 0.0;
                self.face[i] = u32::MAX;
                continue;
            };
            let delta = self.gap - sp.d;
            let f = &faces[fi as usize];
            let vi = [v[i][0], v[i][1], v[i][2]];
            // Where the face changed, the depth's jump is geometry, not motion: the
            // particle came round an edge, changed to a face of a fold, or found faces an
            // erosion exposed. That jump (the depth under the new face less that under
            // the old one's plane now, or, where the old face eroded, less what the
            // particle's approach to the new one made) goes into the offset, which the
            // spring does not push back (LS-DYNA's IGNORE = 1 for initial penetrations),
            // and a jump down takes it out again first: the spring's compression is
            // continuous, and a particle sliding over facets does not ratchet its offset
            // up. Before the first step everything found is an initial penetration.
            let key = self.faces.key(fi);
            let approach = || {
                let mut vr = vi;
                for &node in &f.nodes {
                    for a in 0..3 {
                        vr[a] -= 0.25 * fe.v[node as usize][a];
                    }
                }
                -hex_dot(vr, sp.normal) * dt
            };
            if !stepping {
                self.offset[i] = delta;
            } else if self.last[i] <= 0.0 {
                // Entering contact: from in front, the depth is what the approach made.
                self.offset[i] = (delta - approach().max(0.0)).max(0.0);
            } else if key != self.face[i] {
                let before = match self.faces.find(self.face[i]) {
                    Some(o) => self.gap - surface_point(&faces[o as usize], xi).d,
                    None => self.last[i] + approach(),
                };
                self.offset[i] = (self.offset[i] + delta - before).max(0.0);
            }
            self.face[i] = key;
            self.last[i] = delta;
            if delta <= self.offset[i] {
                // Out of the pushed-back depth: the offset follows the particle out.
                self.offset[i] = delta.max(0.0);
                continue;
            }
            let m = mass[i];
            let r = law.pair(f, &sp, sp.d + self.offset[i], m, vi, &fe.v, &fe.mass, dt);
            energy += r.spring_energy;
            dissipated += r.dissipated;
            active += 1;
            for a in 0..3 {
                acc[i][a] += r.force[a] / m;
            }
            for (c, &node) in f.nodes.iter().enumerate() {
                for a in 0..3 {
                    let fa = r.w[c] * r.force[a];
                    fe.force[node as usize][a] -= fa;
                    total[a] -= fa;
                }
            }
        }
        self.force_on_fe = total;
        self.active = active;
        self.spring_energy = energy;
        if dt.is_finite() {
            self.friction_work += dissipated;
        }
    }
}
