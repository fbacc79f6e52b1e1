//! Penalty contact between the particles of an SPH body and the exterior faces of a
//! finite-element body (docs/theory.md section 15.4): node-to-surface, the particles as
//! the secondary nodes (as OpenRadioss' TYPE7 interface takes SPH particles).
//!
//! Each step, every particle within the gap g of an exterior face, on its outer side or
//! less than half the element's thickness behind it, is projected onto the face's plane;
//! where the projection falls inside the face, the penetration delta = g - d (d the
//! signed distance from the face, outward positive) gives the force k delta along the
//! face's outward normal on the particle, and minus that force on the face's four nodes,
//! shared by the bilinear shape functions at the projection point (so that the forces sum
//! to zero and the moments about the projection point too). A particle that sees several
//! faces takes the nearest. The faces are those of the elements still there: they are
//! found again when an element erodes.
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

use super::fe_faces::{ExteriorFaces, FaceGrid, PenaltyLaw};

/// The deepest a particle entering contact is taken to be, as a fraction of the gap: what
/// is beyond it is an initial penetration, not pushed back.
const ENTRY_DEPTH: f64 = 0.25;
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
    /// Per particle: the penetration found when faces appeared under it (an element
    /// eroded), which the spring does not push back, m, and its penetration at the last
    /// evaluation, m.
    pub offset: Vec<f64>,
    pub last: Vec<f64>,
    /// The face (`ExteriorFaces::key`) each particle pressed on at the last evaluation.
    pub face: Vec<u32>,
    /// The FE body's eroded elements at the last evaluation (`u64::MAX` before the first).
    pub failed_seen: u64,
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
            failed_seen: u64::MAX,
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
        c.val(&mut self.failed_seen);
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
        if !self.spring_time.is_finite() && dt.is_finite() && dt > 0.0 {
            self.spring_time = dt;
        }
        let law = PenaltyLaw {
            stiffness: self.stiffness,
            gap: self.gap,
            friction: self.friction,
            spring_time: self.spring_time,
            reduced_mass: true,
        };
        // Faces that appeared (an element eroded) can find particles already deep in
        // their gap: that penetration is not pushed back (it would give the particle the
        // energy of a spring it never compressed), only what the particle adds to it, as
        // LS-DYNA's contacts treat initial penetrations (IGNORE = 1).
        let failed = fe.failed() as u64;
        let new_faces = self.failed_seen != u64::MAX && failed != self.failed_seen;
        self.failed_seen = failed;
        self.offset.resize(n, 0.0);
        self.last.resize(n, 0.0);
        self.face.resize(n, u32::MAX);
        let mut total = [0.0; 3];
        let mut active = 0;
        let mut energy = 0.0;
        let mut dissipated = 0.0;
        for i in 0..n {
            if body[i] != self.sph_body {
                continue;
            }
            let xi = [x[i][0], x[i][1], x[i][2]];
            let Some((d, fi)) = grid.nearest(&faces, xi, |_| false) else {
                self.offset[i] = 0.0;
                self.last[i] = 0.0;
                self.face[i] = u32::MAX;
                continue;
            };
            let delta = self.gap - d;
            let key = self.faces.key(fi);
            if self.last[i] <= 0.0 {
                // Entering contact: a particle that arrives from in front crosses the gap's
                // edge within a step (a fraction of a millimetre at these speeds); one
                // found deeper came round an edge or through a hole behind the face.
                self.offset[i] = (delta - ENTRY_DEPTH * self.gap).max(0.0);
            } else if new_faces && key != self.face[i] {
                // Under faces an erosion exposed: the spring keeps the compression it
                // had, the jump in depth is not pushed back. (Not on every change of face:
                // a particle sliding over a faceted surface would ratchet its offset up
                // and sink through.)
                let pressed = (self.last[i] - self.offset[i]).max(0.0);
                self.offset[i] = (delta - pressed).max(0.0);
            }
            self.face[i] = key;
            self.last[i] = delta;
            if delta <= self.offset[i] {
                // Out of the pushed-back depth: the offset follows the particle out.
                self.offset[i] = delta.max(0.0);
                continue;
            }
            let d = d + self.offset[i];
            let f = &faces[fi as usize];
            let m = mass[i];
            let vi = [v[i][0], v[i][1], v[i][2]];
            let r = law.pair(f, xi, d, m, vi, &fe.v, &fe.mass, dt);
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
