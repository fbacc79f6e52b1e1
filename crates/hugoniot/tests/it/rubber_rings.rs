//! The tensile instability: the colliding rubber rings of Gray, Monaghan & Swift (2001),
//! 2D. Without artificial stress the tension in the rebounding rings clumps particles
//! and the rings break apart; with it they bounce and stay whole.

use crate::common::*;
use hugoniot::neighbors::CellGrid;
use hugoniot::simulation::Simulation;

/// Two rings (inner radius 3 cm, outer 4 cm) of a rubber-like elastic solid (E = 1e7 Pa,
/// nu = 0.3975: K = 16.26 MPa, G = 3.578 MPa; rho0 = 1200 kg/m^3, so c0 = 116.4 m/s), each
/// moving at 0.059 c0 towards the other (the paper's set-up, in SI units).
pub fn rings(dx: f64, end: f64, artificial_stress: bool, corr: bool) -> String {
    let v = 0.059 * 116.4;
    format!(
        r#"
title = "colliding rubber rings (Gray, Monaghan & Swift 2001)"
dimension = 2
[time]
end = {end:e}
[sph]
h_factor = 1.3
gradient_correction = {corr}
artificial_stress = {artificial_stress}
viscosity = {{ alpha = 1.0, beta = 1.0, eta = 0.1 }}
[materials.rubber]
density = 1200.0
eos = {{ model = "linear_polynomial", c1 = 16.26e6 }}
strength = {{ model = "elastic", shear_modulus = 3.578e6 }}
[[bodies]]
name = "left"
material = "rubber"
shape = {{ shell = {{ center = [-0.0415, 0.0], outer_radius = 0.04, thickness = 0.01 }} }}
spacing = {dx:e}
velocity = [{v:e}, 0.0]
[[bodies]]
name = "right"
material = "rubber"
shape = {{ shell = {{ center = [0.0415, 0.0], outer_radius = 0.04, thickness = 0.01 }} }}
spacing = {dx:e}
velocity = [{mv:e}, 0.0]
"#,
        mv = -v
    )
}

/// Connected pieces of each body: particles closer than `link` belong together.
pub fn pieces<const D: usize>(sim: &Simulation<D>, link: f64) -> Vec<usize> {
    let p = &sim.sph.particles;
    let n = p.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let grid = CellGrid::new(&p.x, link);
    for i in 0..n {
        let mut near = Vec::new();
        grid.for_each_candidate(&p.x[i], |j| {
            let d2: f64 = (0..D).map(|k| (p.x[i][k] - p.x[j][k]).powi(2)).sum();
            if j != i && p.body[j] == p.body[i] && d2 < link * link {
                near.push(j);
            }
        });
        for j in near {
            let (a, b) = (find(&mut parent, i), find(&mut parent, j));
            parent[a] = b;
        }
    }
    let bodies = p.body.iter().map(|&b| b as usize).max().unwrap_or(0) + 1;
    let mut roots: Vec<std::collections::BTreeSet<usize>> = vec![Default::default(); bodies];
    for i in 0..n {
        let r = find(&mut parent, i);
        roots[p.body[i] as usize].insert(r);
    }
    roots.iter().map(|s| s.len()).collect()
}

/// Mean x velocity of a body, m/s.
fn body_velocity(sim: &Simulation<2>, body: u16) -> f64 {
    let p = &sim.sph.particles;
    let ids: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == body).collect();
    ids.iter().map(|&i| p.v[i][0]).sum::<f64>() / ids.len() as f64
}

#[test]
fn without_artificial_stress_the_rings_break_apart() {
    let dx = 1e-3;
    let mut sim = Simulation::<2>::new(&load(&rings(dx, 5e-3, false, false))).unwrap();
    advance_to(&mut sim, 5e-3);
    let pieces = pieces(&sim, 1.5 * dx);
    println!(
        "no artificial stress, 5 ms: pieces per ring {pieces:?}, left ring moving at {:+.3} m/s",
        body_velocity(&sim, 0)
    );
    assert!(
        pieces.iter().all(|&n| n > 1),
        "the rings should have broken apart: {pieces:?}"
    );
}

#[test]
fn with_artificial_stress_the_rings_bounce_and_stay_whole() {
    let dx = 1e-3;
    let mut sim = Simulation::<2>::new(&load(&rings(dx, 8e-3, true, false))).unwrap();
    let v0 = body_velocity(&sim, 0);
    advance_to(&mut sim, 8e-3);
    let pieces = pieces(&sim, 1.5 * dx);
    let v = body_velocity(&sim, 0);
    println!("artificial stress, 8 ms: pieces per ring {pieces:?}, left ring moving at {v:+.3} m/s (started at {v0:+.3})");
    assert_eq!(pieces, vec![1, 1], "the rings should stay whole");
    assert!(v < -0.3 * v0, "the left ring should bounce back: {v} m/s");
}

/// The artificial stress together with the gradient correction: without it the corrected
/// scheme is unstable in the rebound (the run stops with a diagnosis) or breaks apart; with
/// it the rings stay whole and bounce.
#[test]
fn artificial_stress_works_with_the_gradient_correction() {
    let dx = 1e-3;
    let mut bare = Simulation::<2>::new(&load(&rings(dx, 5e-3, false, true))).unwrap();
    let mut failed = false;
    while bare.time < 5e-3 * (1.0 - 1e-12) {
        let dt = bare.dt_stable.min(5e-3 - bare.time);
        if bare.advance(dt).is_err() {
            failed = true;
            break;
        }
    }
    let broken = failed || pieces(&bare, 1.5 * dx).iter().any(|&n| n > 1);
    println!(
        "gradient correction, no artificial stress: {}",
        if failed { "unstable" } else { "ran" }
    );
    assert!(
        broken,
        "without artificial stress the corrected rings should not survive the rebound"
    );
    let mut sim = Simulation::<2>::new(&load(&rings(dx, 8e-3, true, true))).unwrap();
    advance_to(&mut sim, 8e-3);
    let pieces = pieces(&sim, 1.5 * dx);
    let v = body_velocity(&sim, 0);
    println!("gradient correction + artificial stress, 8 ms: pieces {pieces:?}, left ring at {v:+.3} m/s");
    assert_eq!(pieces, vec![1, 1]);
    assert!(v < 0.0, "the left ring should be moving back: {v}");
}
