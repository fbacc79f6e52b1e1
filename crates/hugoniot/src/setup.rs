//! Scenario -> particles: the lattice fill of every body, its transforms and its initial
//! state, with the checks that need the particles (a body with no particles, bodies
//! that overlap).

use crate::geometry;
use crate::math::{from3, Vector};
use crate::neighbors::CellGrid;
use crate::particles::Particles;
use crate::scenario::{Loaded, ScenarioError};

/// The most particles a run may have (about 30 GB of state).
pub const MAX_PARTICLES: f64 = 1.0e8;

/// Fill every body of the scenario with particles (owned particles, body by body).
pub fn build_particles<const D: usize>(loaded: &Loaded) -> Result<Particles<D>, ScenarioError> {
    let sc = &loaded.scenario;
    let mut p = Particles::<D>::default();
    let mut spacing_of = Vec::new();
    let mut estimate = 0.0;
    let sph_body = |body: &crate::scenario::Body| {
        matches!(body.discretization, crate::scenario::Discretization::Sph)
    };
    if !sc.bodies.iter().any(sph_body) {
        return Err(loaded.spans.error(
            "bodies",
            "every body is a finite-element body: a scenario needs at least one SPH body",
            Some("finite-element bodies run coupled to SPH bodies ([[contacts]])".into()),
        ));
    }
    for (b, body) in sc.bodies.iter().enumerate() {
        if !sph_body(body) {
            continue;
        }
        // Refuse before allocating: a lattice of this many sites would not fit in memory.
        let (lo, hi) = body.shape.bounding_box(D);
        let sites: f64 = (0..D)
            .map(|k| ((hi[k] - lo[k]) / body.spacing).max(0.0) + 1.0)
            .product();
        estimate += sites;
        if estimate.is_nan() || estimate > MAX_PARTICLES {
            return Err(loaded.spans.error(
                &format!("bodies[{b}].spacing"),
                format!(
                    "spacing {:.4e} m would fill body `{}` with about {:.2e} particles (the bodies so far: {:.2e}), more than the {:.0e} this build accepts",
                    body.spacing, body.name, sites, estimate, MAX_PARTICLES
                ),
                Some("use a coarser spacing (the particle count grows as spacing^-dimension)".into()),
            ));
        }
    }
    for (b, body) in sc.bodies.iter().enumerate() {
        if !sph_body(body) {
            continue;
        }
        let mat = &sc.materials[body.material];
        let mut pts =
            geometry::lattice_fill(&body.shape, body.spacing, body.lattice_origin.as_deref(), D);
        if pts.is_empty() {
            return Err(loaded.spans.error(
                &format!("bodies[{b}].shape"),
                format!(
                    "body `{}` has no particles: no lattice site at spacing {} m falls inside its shape",
                    body.name, body.spacing
                ),
                Some("make the shape larger than the spacing, or the spacing smaller".into()),
            ));
        }
        if D == 3 {
            // Neighbours near in memory (see `block_order`).
            geometry::block_order(&mut pts, geometry::BLOCK_SPACINGS * body.spacing);
        }
        let rotate = body.rotate.as_ref().map(|r| (r.axis.as_slice(), r.degrees));
        geometry::transform_points(&mut pts, rotate, &body.translate, D);
        // The whole body's centroid (the spin is about it), before the symmetry cut.
        let centre = geometry::centroid(&pts);
        // Symmetry planes: the sites on the far side are the mirrored half (docs/scenario.md).
        for sp in &sc.symmetry_planes {
            let len = sp.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
            pts.retain(|q| {
                (0..D)
                    .map(|k| (q[k] - sp.point[k]) * sp.normal[k] / len)
                    .sum::<f64>()
                    > 0.0
            });
        }
        if pts.is_empty() {
            return Err(loaded.spans.error(
                &format!("bodies[{b}].shape"),
                format!(
                    "body `{}` lies entirely on the mirrored side of the symmetry planes",
                    body.name
                ),
                Some(
                    "check the symmetry planes' normals: they point into the modelled half".into(),
                ),
            ));
        }
        // A body must start on the particles' side of every wall it could touch.
        for (w, wall) in sc.walls.iter().enumerate() {
            let len = wall.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
            let behind = pts.iter().find(|q| {
                let d: f64 = (0..D)
                    .map(|k| (q[k] - wall.point[k]) * wall.normal[k] / len)
                    .sum();
                d < 0.0 && d > -2.0 * body.spacing
            });
            if let Some(q) = behind {
                return Err(loaded.spans.error(
                    &format!("walls[{w}].point"),
                    format!(
                        "body `{}` starts behind wall `{}`: a particle at {:?} m is on the far side of the plane",
                        body.name, wall.name, &q[..D]
                    ),
                    Some("move the body (`translate`) to the side the wall's `normal` points to, or flip the normal".into()),
                ));
            }
        }
        let h0 = sc.sph.h_factor * body.spacing;
        let mass = mat.density * body.spacing.powi(D as i32);
        for q in &pts {
            let w = geometry::rigid_velocity(q, &centre, &body.angular_velocity, D);
            let mut v: Vector<D> = [0.0; D];
            for k in 0..D {
                v[k] = body.velocity[k] + w[k];
            }
            let x: Vector<D> = from3(q);
            p.x.push(x);
            p.x_initial.push(x);
            p.v.push(v);
            p.mass.push(mass);
            p.rho.push(mat.density);
            p.e.push(body.internal_energy);
            p.h.push(h0);
            p.h0.push(h0);
            p.pressure.push(0.0);
            p.sound_speed.push(0.0);
            p.stress_dev.push([0.0; 6]);
            p.temperature.push(body.temperature);
            p.plastic_strain.push(0.0);
            p.plastic_strain_rate.push(0.0);
            p.damage.push(0.0);
            p.material.push(body.material as u16);
            p.body.push(b as u16);
            spacing_of.push(body.spacing);
        }
    }
    check_overlap(loaded, &p, &spacing_of)?;
    Ok(p)
}

/// Two bodies overlap when a particle of one lies closer than half a spacing to a
/// particle of another.
fn check_overlap<const D: usize>(
    loaded: &Loaded,
    p: &Particles<D>,
    spacing: &[f64],
) -> Result<(), ScenarioError> {
    if loaded.scenario.bodies.len() < 2 {
        return Ok(());
    }
    let s_max = spacing.iter().cloned().fold(0.0, f64::max);
    let grid = CellGrid::new(&p.x, s_max);
    for i in 0..p.len() {
        let mut hit = None;
        grid.for_each_candidate(&p.x[i], |j| {
            if hit.is_none() && p.body[j] > p.body[i] {
                let lim = 0.5 * spacing[i].min(spacing[j]);
                let d2: f64 = (0..D).map(|k| (p.x[i][k] - p.x[j][k]).powi(2)).sum();
                if d2 < lim * lim {
                    hit = Some(j);
                }
            }
        });
        if let Some(j) = hit {
            let bodies = &loaded.scenario.bodies;
            let (a, b) = (p.body[i] as usize, p.body[j] as usize);
            return Err(loaded.spans.error(
                &format!("bodies[{b}].shape"),
                format!(
                    "bodies `{}` and `{}` overlap: particles at {:?} and {:?} m are closer than half a spacing",
                    bodies[a].name, bodies[b].name, &p.x[i][..], &p.x[j][..]
                ),
                Some("move one body (`translate`) or change the shapes so that they only touch".into()),
            ));
        }
    }
    Ok(())
}
