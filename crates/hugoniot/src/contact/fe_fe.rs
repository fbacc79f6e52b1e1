//! Penalty contact between two finite-element bodies (docs/theory.md section 15.4):
//! symmetric node-to-surface, each body's exterior nodes the secondary points against the
//! other's exterior faces (LS-DYNA's two-pass `*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE`,
//! OpenRadioss' TYPE7 with each side once secondary), with the projection, the stiffness
//! k = s max(K A^2 / V, m / dt^2) and the friction law of the SPH-FE contact
//! (`fe_faces`). The faces and nodes are those of the elements still there.

use super::fe_faces::{surface_point, ExteriorFaces, FaceGrid, PenaltyLaw};
use crate::fe::FeBody;

/// One `[[contacts]]` entry between two FE bodies.
#[derive(Debug, Clone)]
pub struct FeFeContact {
    /// The two bodies' indices in `Simulation::fe` (different).
    pub bodies: [usize; 2],
    /// The penalty factor s (dimensionless).
    pub stiffness: f64,
    /// The contact distance g, m.
    pub gap: f64,
    /// The Coulomb friction coefficient mu (>= 0).
    pub friction: f64,
    faces: [ExteriorFaces; 2],
    /// The force the second body exerts on the first at the last evaluation, N.
    pub force_on_first: [f64; 3],
    /// The nodes in contact at the last evaluation (both passes).
    pub active: usize,
    /// The energy stored in the penalty springs at the last evaluation, J.
    pub spring_energy: f64,
    /// The work friction dissipated since t = 0, J.
    pub friction_work: f64,
    /// The time of the springs' mass-scaled stiffness: the first step, s (infinite
    /// before it).
    pub spring_time: f64,
}

impl FeFeContact {
    pub fn new(bodies: [usize; 2], stiffness: f64, gap: f64, friction: f64) -> Self {
        assert!(bodies[0] != bodies[1], "an FE-FE contact needs two bodies");
        FeFeContact {
            bodies,
            stiffness,
            gap,
            friction,
            faces: Default::default(),
            force_on_first: [0.0; 3],
            active: 0,
            spring_energy: 0.0,
            friction_work: 0.0,
            spring_time: f64::INFINITY,
        }
    }

    /// The contact forces at the current positions and (half-step) velocities, added to
    /// the nodal forces of the two bodies (`fe` all the run's FE bodies). `dt` is the
    /// step (infinite before the first).
    pub fn apply(&mut self, fe: &mut [FeBody], dt: f64) {
        let [i, j] = self.bodies;
        let (a, b) = if i < j {
            let (lo, hi) = fe.split_at_mut(j);
            (&mut lo[i], &mut hi[0])
        } else {
            let (lo, hi) = fe.split_at_mut(i);
            (&mut hi[0], &mut lo[j])
        };
        let law = PenaltyLaw::for_step(
            self.stiffness,
            self.gap,
            self.friction,
            &mut self.spring_time,
            dt,
            false,
        );
        let fa = self.faces[0].current(a);
        let fb = self.faces[1].current(b);
        let nodes = |faces: &[super::fe_faces::Face], len: usize| {
            let mut on = vec![false; len];
            for f in faces {
                for &n in &f.nodes {
                    on[n as usize] = true;
                }
            }
            on
        };
        let (na, nb) = (nodes(&fa, a.len()), nodes(&fb, b.len()));
        let mut out = Pass::default();
        pass(&law, a, &na, b, &fb, dt, &mut out, 1.0);
        pass(&law, b, &nb, a, &fa, dt, &mut out, -1.0);
        self.force_on_first = out.force_on_first;
        self.active = out.active;
        self.spring_energy = out.energy;
        if dt.is_finite() {
            self.friction_work += out.dissipated;
        }
    }
}

#[derive(Default)]
struct Pass {
    force_on_first: [f64; 3],
    active: usize,
    energy: f64,
    dissipated: f64,
}

/// One pass: the nodes of `s` flagged in `on` against the faces `faces` of `m`; `sign`
/// is +1 when `s` is the first body.
#[allow(clippy::too_many_arguments)]
fn pass(
    law: &PenaltyLaw,
    s: &mut FeBody,
    on: &[bool],
    m: &mut FeBody,
    faces: &[super::fe_faces::Face],
    dt: f64,
    out: &mut Pass,
    sign: f64,
) {
    let grid = FaceGrid::new(faces, law.gap);
    for n in 0..s.len() {
        if !on[n] || s.mass[n] <= 0.0 {
            continue;
        }
        let xi = s.x[n];
        // (Found by its distance from the face's plane; the spring takes it from the
        // face's surface.)
        let Some((_, fi)) = grid.nearest(faces, xi, |_| false) else {
            continue;
        };
        let f = &faces[fi as usize];
        let sp = surface_point(f, xi);
        if sp.d >= law.gap {
            continue;
        }
        let r = law.pair(f, &sp, sp.d, s.mass[n], s.v[n], &m.v, &m.mass, dt);
        out.energy += r.spring_energy;
        out.dissipated += r.dissipated;
        out.active += 1;
        for a in 0..3 {
            s.force[n][a] += r.force[a];
            out.force_on_first[a] += sign * r.force[a];
        }
        for (c, &node) in f.nodes.iter().enumerate() {
            for a in 0..3 {
                m.force[node as usize][a] -= r.w[c] * r.force[a];
            }
        }
    }
}
