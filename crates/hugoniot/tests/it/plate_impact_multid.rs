//! V1's physics as a wide, thin slab in 2D (plane strain) and 3D: along the axis, away
//! from the edges, the state at 1 us is the 1D one at the same spacing.

use crate::common::*;
use hugoniot::simulation::Simulation;

/// A hydrodynamic Al 2024 slab impact: flyer 3 mm thick, target 7 mm, `half` m half-width.
fn slab(dim: usize, dx: f64, half: f64) -> String {
    let lat = |a: f64, b: f64| -> String {
        let mut v = vec![format!("{a:e}")];
        for _ in 1..dim {
            v.push(format!("{:e}", if a < b { -half } else { half }));
        }
        let _ = b;
        format!("[{}]", v.join(", "))
    };
    let vel = {
        let mut v = vec!["1000.0".to_string()];
        for _ in 1..dim {
            v.push("0.0".into());
        }
        format!("[{}]", v.join(", "))
    };
    format!(
        r#"
title = "slab {dim}D"
dimension = {dim}
[time]
end = 1.0e-6
[sph]
variable_h = true
gradient_correction = true
[materials.al]
density = 2785.0
eos = {{ model = "mie_gruneisen", c0 = 5328.0, s = 1.338, gamma0 = 2.0 }}
[[bodies]]
name = "flyer"
material = "al"
shape = {{ box = {{ min = {fmin}, max = {fmax} }} }}
spacing = {dx:e}
velocity = {vel}
[[bodies]]
name = "target"
material = "al"
shape = {{ box = {{ min = {tmin}, max = {tmax} }} }}
spacing = {dx:e}
"#,
        fmin = lat(-3e-3, 1.0),
        fmax = lat(0.0, -1.0),
        tmin = lat(0.0, 1.0),
        tmax = lat(7.2e-3, -1.0),
    )
}

fn axis_state<const D: usize>(dx: f64, half: f64) -> (f64, f64, f64, usize) {
    let text = slab(D, dx, half);
    let mut sim = Simulation::<D>::new(&load(&text)).unwrap();
    advance_to(&mut sim, 1e-6);
    let s = shock_in_body(&sim, 1, 0.5e-3, 1.5e-3, 2e-3);
    // The plateau between the release from the flyer's rear face and the shock, at fixed
    // material positions (initial x in [1.5, 3.5] mm) on the axis, the same set in every
    // dimension: the comparison does not depend on how the front is smeared.
    let p = &sim.sph.particles;
    let sel: Vec<usize> = (0..p.len())
        .filter(|&i| {
            p.body[i] == 1
                && (1..D).all(|k| p.x[i][k].abs() < 0.5e-3)
                && p.x_initial[i][0] > 1.5e-3
                && p.x_initial[i][0] < 3.5e-3
        })
        .collect();
    let n = sel.len() as f64;
    let pm = sel.iter().map(|&i| p.pressure[i]).sum::<f64>() / n;
    let um = sel.iter().map(|&i| p.v[i][0]).sum::<f64>() / n;
    (pm, um, s.front, sim.len())
}

#[test]
fn slab_2d_matches_1d() {
    let dx = 1e-4;
    let (p1, u1, f1, _) = axis_state::<1>(dx, 0.0);
    let (p2, u2, f2, n) = axis_state::<2>(dx, 7.5e-3);
    let err = p2 / p1 - 1.0;
    println!("2D slab ({n} particles): axis pressure {:.5} GPa vs 1D {:.5} GPa ({:+.3}%), u {u2:.2} vs {u1:.2} m/s, front {:.3} vs {:.3} mm", p2 / 1e9, p1 / 1e9, err * 100.0, f2 * 1e3, f1 * 1e3);
    assert!(
        err.abs() < 0.01,
        "2D axis pressure off the 1D value by {:.3}%",
        err * 100.0
    );
}

#[test]
fn slab_3d_matches_1d() {
    let dx = 3e-4;
    let half = 7.5e-3;
    let (p1, u1, f1, _) = axis_state::<1>(dx, 0.0);
    let (p3, u3, f3, n) = axis_state::<3>(dx, half);
    let err = p3 / p1 - 1.0;
    println!("3D slab ({n} particles): axis pressure {:.5} GPa vs 1D {:.5} GPa ({:+.3}%), u {u3:.2} vs {u1:.2} m/s, front {:.3} vs {:.3} mm", p3 / 1e9, p1 / 1e9, err * 100.0, f3 * 1e3, f1 * 1e3);
    assert!(
        err.abs() < 0.01,
        "3D axis pressure off the 1D value by {:.3}%",
        err * 100.0
    );
}
