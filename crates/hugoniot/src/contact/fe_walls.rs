//! The rigid walls acting on the nodes of finite-element bodies (docs/theory.md section
//! 15.4): a penalty spring on each node closer to the plate than half the body's element
//! size, whatever the wall's model for particles (a mirror wall has no ghosts of nodes),
//! with the spring fixed per body as the particles' is: k = s m / t^2, t = cfl l / c_L the
//! body's smallest element step at t = 0, s the wall's `stiffness`. The forces go into the
//! wall's sample (total and normal force, contacts, gauge cells, with the symmetry planes'
//! images as for particles), so the gauges and the impulse count them; their work on the
//! nodes goes into the walls' work (the energy balance).

use super::walls::{Wall, WallSample};
use crate::fe::FeBody;
use crate::ghosts::symmetry::Symmetry;
use crate::math::Vector;

/// The walls' state for one FE body.
#[derive(Debug, Clone, Default)]
pub struct FeWallContact {
    /// The contact distance (half the element size), m, and the spring's time t, s.
    pub gap: f64,
    pub t: f64,
    /// Each node's wall force at the last evaluation and at the one before, N.
    pub force: Vec<[f64; 3]>,
    pub force_prev: Vec<[f64; 3]>,
}

impl FeWallContact {
    /// For `body` at t = 0 with the run's CFL number.
    pub fn new(body: &FeBody, cfl: f64) -> Self {
        let mut l_min = f64::INFINITY;
        let mut t = f64::INFINITY;
        for el in &body.elements {
            l_min = l_min.min(el.length);
            t = t.min(cfl * el.length / body.wave_speed(el).max(1e-300));
        }
        FeWallContact {
            gap: 0.5 * l_min,
            t,
            force: vec![[0.0; 3]; body.len()],
            force_prev: vec![[0.0; 3]; body.len()],
        }
    }

    /// The walls' forces on the nodes of `body` at its current positions, added to its
    /// nodal forces and to the walls' samples (after the particles' are in them).
    pub fn apply<const D: usize>(
        &mut self,
        walls: &[Wall<D>],
        samples: &mut [WallSample],
        symmetry: &Symmetry<D>,
        body: &mut FeBody,
    ) {
        assert!(D == 3, "finite-element bodies are three-dimensional");
        let rc = self.gap;
        let mut images = Vec::new();
        for f in self.force.iter_mut() {
            *f = [0.0; 3];
        }
        for (wall, s) in walls.iter().zip(samples.iter_mut()) {
            for n in 0..body.len() {
                let x: Vector<D> = std::array::from_fn(|k| body.x[n][k]);
                let d = wall.distance(&x);
                if d >= rc || d < -4.0 * rc || !wall.covers(&x) {
                    continue;
                }
                let m = body.mass[n];
                let fn_ = wall.stiffness * m / (self.t * self.t) * (rc - d);
                s.contacts += 1;
                s.force_normal += fn_;
                for k in 0..3 {
                    let f = fn_ * wall.normal[k];
                    body.force[n][k] += f;
                    self.force[n][k] += f;
                    s.force[k] += f;
                }
                symmetry.images_into(&x, &mut images);
                for xi in images.iter() {
                    s.force_normal_full += fn_;
                    let (u, w) = wall.in_plane(xi);
                    s.centre_node += wall.gauge.node_weight(u, w, D) * fn_ / wall.gauge.area;
                    if let Some(c) = wall.gauge.cell_of(u, w) {
                        s.cells[c] += fn_ / wall.gauge.area;
                    }
                }
            }
        }
    }

    /// The work the walls did on the nodes over a step of `dt` (trapezoidal over the two
    /// half-kicks, with the half-step velocities `v_half`), J; then the forces of this
    /// evaluation become the step's start for the next.
    pub fn end_step(&mut self, dt: f64, v_half: &[[f64; 3]]) -> f64 {
        let mut work = 0.0;
        for ((f0, f1), v) in self.force_prev.iter().zip(&self.force).zip(v_half) {
            for k in 0..3 {
                work += 0.5 * dt * (f0[k] + f1[k]) * v[k];
            }
        }
        self.force_prev.clone_from(&self.force);
        work
    }
}
