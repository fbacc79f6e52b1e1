//! A small water-filled ABS capsule (seed 002's construction at a quarter of its radius):
//! at rest it stays at rest, and hitting a rigid wall no particle crosses its intact shell.

use super::common::load;
use hugoniot::fe::hex::{self, FACES};
use hugoniot::simulation::Simulation;

/// Outer radius and wall, m; the capsule's centre height, m.
const R: f64 = 0.05;
const WALL: f64 = 4.0e-3;
const ZC: f64 = 0.053;

/// The capsule (an octant with `planes` = 3, a quarter with 2, whole with 0; on a wall unless an octant), moving
/// down at `speed`, to `end`. The water fills a sphere 4 mm inside the shell's inner
/// surface (seed 002's gap), at 4 mm; the shell is two layers of 2 mm; `failure` is the
/// ABS's failure table.
fn capsule(speed: f64, planes: usize, failure: &str) -> Simulation<3> {
    let normals = ["[1.0, 0.0, 0.0]", "[0.0, 1.0, 0.0]", "[0.0, 0.0, 1.0]"];
    let mut sym = String::new();
    for n in &normals[..planes] {
        sym += &format!("[[symmetry_planes]]\npoint = [0.0, 0.0, {ZC}]\nnormal = {n}\n");
    }
    let wall = if planes < 3 {
        "[[walls]]\nname = \"wall\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n\
         contact = { model = \"penalty\" }\n"
    } else {
        ""
    };
    let text = format!(
        r#"
dimension = 3
[time]
end = 1.0e-2
output_every = 1.0e-2
[sph]
viscosity = {{ alpha = 0.2, beta = 0.2, eta = 0.1 }}
[materials.abs]
failure = {failure}
[[bodies]]
name = "water"
material = "water"
shape = {{ sphere = {{ center = [0.0, 0.0, {ZC}], radius = {rw} }} }}
lattice_origin = [0.0, 0.0, {ZC}]
spacing = 4.0e-3
velocity = [0.0, 0.0, {v}]
[[bodies]]
name = "capsule"
material = "abs"
shape = {{ shell = {{ center = [0.0, 0.0, {ZC}], outer_radius = {R}, thickness = {WALL} }} }}
discretization = "fe_hex"
elements = {{ layers = 2, size = 4.0e-3 }}
velocity = [0.0, 0.0, {v}]
[[contacts]]
between = ["water", "capsule"]
{wall}
{sym}
"#,
        rw = R - WALL - 4.0e-3,
        v = -speed,
    );
    Simulation::<3>::new(&load(&text)).expect("the capsule")
}

fn advance_to(sim: &mut Simulation<3>, t: f64, mut each: impl FnMut(&Simulation<3>)) {
    while sim.time < t * (1.0 - 1e-12) {
        let dt = sim.dt_stable.min(t - sim.time);
        sim.advance(dt)
            .unwrap_or_else(|e| panic!("unstable at t = {}: {e:?}", sim.time));
        each(sim);
    }
}

/// Seed 002's capsule at rest, filled (an octant): for 10 ms no particle or element
/// carries more than 1 kPa and nothing moves (no contact force, hourglass drift or
/// free-surface pressure starts anything).
#[test]
fn a_filled_shell_at_rest_stays_at_rest() {
    let mut sim = capsule(0.0, 3, r#"{ model = "max_principal_stress" }"#);
    assert!(sim.len() > 300, "{} particles", sim.len());
    let mut p_max = 0.0f64;
    let mut s_max = 0.0f64;
    advance_to(&mut sim, 1.0e-2, |s| {
        for &p in &s.sph.particles.pressure[..s.len()] {
            p_max = p_max.max(p.abs());
        }
        for el in &s.fe[0].elements {
            s_max = s_max.max(el.p.abs()).max(el.von_mises());
        }
    });
    assert!(sim.steps > 1000, "{} steps", sim.steps);
    assert!(p_max < 1.0e3, "water pressure reached {p_max} Pa");
    assert!(s_max < 1.0e3, "shell stress reached {s_max} Pa");
    let v_max = sim.fe[0]
        .v
        .iter()
        .chain(sim.sph.particles.v[..sim.len()].iter())
        .map(|v| hex::norm(*v))
        .fold(0.0, f64::max);
    assert!(v_max < 1.0e-6, "something moves at {v_max} m/s");
}

/// The capsule (the whole of it: a quarter model's cut of the cubed sphere leaves faces off
/// the symmetry planes near the poles, docs/validation.md V6; the shell without failure
/// so that it stays intact) hits the wall at 10 m/s; after the water has slammed into the flattened shell and rebounded
/// (3 ms), every particle is still inside: the nearest exterior face of the shell is an
/// inner face, and the particle is on its inner side.
#[test]
fn no_particle_crosses_an_intact_shell() {
    let mut sim = capsule(10.0, 0, r#"{ model = "none" }"#);
    let e0 = sim.energies().total();
    let ke0 = sim.energies().kinetic;
    let mut active = 0usize;
    advance_to(&mut sim, 3.0e-3, |s| {
        active = active.max(s.fe_contacts[0].active)
    });
    assert!(
        active > 20,
        "the water never pressed on the shell ({active} in contact)"
    );
    // The springs between the water and the bending, flattening shell have a potential
    // (the penetration is measured on the faces' surfaces, docs/theory.md section 15.4):
    // the balance of water, shell, springs and wall holds within V6's 1% (it measures
    // -0.35%, a loss whose cause is not yet found; the V6 reduced cases lose 0.04-0.09%).
    let drift = (sim.energies().total() - e0) / ke0;
    eprintln!("capsule at 10 m/s: energy drift {:+.4}%", 100.0 * drift);
    assert!(
        drift.abs() < 1.0e-2,
        "energy balance off by {:+.3}% of the initial kinetic energy",
        100.0 * drift
    );
    let b = &sim.fe[0];
    assert_eq!(b.failed(), 0);
    let alive = vec![true; b.elements.len()];
    let centre: [f64; 3] =
        std::array::from_fn(|a| b.x.iter().map(|p| p[a]).sum::<f64>() / b.x.len() as f64);
    // The exterior faces: centre, outward normal, whether on the inner surface.
    let faces: Vec<([f64; 3], [f64; 3], bool)> = b
        .mesh
        .exterior_faces(&alive)
        .into_iter()
        .map(|(e, f)| {
            let c = b.mesh.elements[e as usize];
            let p: [[f64; 3]; 4] = FACES[f as usize].map(|l| b.x[c[l] as usize]);
            let a = hex::face_area_vector(p);
            let n = a.map(|v| v / hex::norm(a));
            let fc: [f64; 3] = std::array::from_fn(|k| p.iter().map(|q| q[k]).sum::<f64>() / 4.0);
            let inner = hex::dot(n, hex::sub(fc, centre)) < 0.0;
            (fc, n, inner)
        })
        .collect();
    let mut crossed = 0;
    for x in &sim.sph.particles.x[..sim.len()] {
        let (fc, n, inner) = faces
            .iter()
            .min_by(|a, b| {
                let da = hex::norm(hex::sub(*x, a.0));
                let db = hex::norm(hex::sub(*x, b.0));
                da.total_cmp(&db)
            })
            .unwrap();
        if !*inner || hex::dot(hex::sub(*x, *fc), *n) < 0.0 {
            crossed += 1;
            if crossed < 6 {
                eprintln!(
                    "crossed: x {:?}, r {:.4}, face {:?} n {:?} inner {} d {:.5}",
                    x,
                    hex::norm(hex::sub(*x, centre)),
                    fc,
                    n,
                    inner,
                    hex::dot(hex::sub(*x, *fc), *n)
                );
            }
        }
    }
    assert_eq!(
        crossed,
        0,
        "{crossed} of {} particles crossed the shell",
        sim.len()
    );
}
