//! Failure: a 1D spall. A thin flyer on a thicker target of the same material; the releases
//! from the flyer's rear face and from the target's free surface meet inside the target and
//! put it into tension; with `max_principal_stress` the damage appears where they meet.

use crate::common::*;
use hugoniot::analytic::hugoniot::LinearHugoniot;
use hugoniot::analytic::spall::release_meeting_point;
use hugoniot::eos::Eos;
use hugoniot::simulation::Simulation;

#[test]
fn spall_appears_where_the_releases_meet() {
    let (a, b, v, dx) = (2.0e-3, 6.0e-3, 200.0, 1.0e-5);
    let (rho0, c0, s, gamma0) = (2785.0, 5328.0, 1.338, 2.0);
    let text = format!(
        r#"
title = "1D spall"
dimension = 1
[time]
end = 2.0e-6
[sph]
variable_h = true
gradient_correction = true
[materials.al]
density = {rho0:e}
eos = {{ model = "mie_gruneisen", c0 = {c0:e}, s = {s:e}, gamma0 = {gamma0:e} }}
failure = {{ model = "max_principal_stress", tensile_strength = 0.5e9 }}
[[bodies]]
name = "flyer"
material = "al"
shape = {{ box = {{ min = [{fa:e}], max = [0.0] }} }}
spacing = {dx:e}
velocity = [{v:e}]
[[bodies]]
name = "target"
material = "al"
shape = {{ box = {{ min = [0.0], max = [{b:e}] }} }}
spacing = {dx:e}
"#,
        fa = -a
    );
    // Analytic: the shocked state (symmetric impact, u = v/2) and the Lagrangian speed of
    // the release head there, (rho_s/rho0) c(rho_s, e_s), from the same EOS.
    let hug = LinearHugoniot { rho0, c0, s };
    let u = 0.5 * v;
    let us = hug.shock_speed(u);
    let rho_s = hug.density(u);
    let eos = Eos::MieGruneisen(hugoniot::eos::MieGruneisen {
        c0,
        s,
        gamma0,
        a: 0.0,
    });
    let c_s = eos
        .evaluate(rho0, rho_s, hug.energy(u))
        .sound_speed_sq
        .sqrt();
    let c_r = rho_s / rho0 * c_s;
    let (x_ref, t_ref) = release_meeting_point(a, b, us, c_r);

    let mut sim = Simulation::<1>::new(&load(&text)).unwrap();
    let mut first: Option<(f64, f64)> = None;
    while sim.time < 2.0e-6 && first.is_none() {
        let dt = sim.dt_stable;
        sim.advance(dt).unwrap();
        let p = &sim.sph.particles;
        let failed: Vec<usize> = (0..p.len()).filter(|&i| p.damage[i] >= 1.0).collect();
        if !failed.is_empty() {
            let x = failed.iter().map(|&i| p.x_initial[i][0]).sum::<f64>() / failed.len() as f64;
            first = Some((x, sim.time));
        }
    }
    let (x, t) = first.expect("the target should spall");
    // Let the spall open, and check the damage stays where it started.
    advance_to(&mut sim, 2.0e-6);
    let p = &sim.sph.particles;
    let failed: Vec<f64> = (0..p.len())
        .filter(|&i| p.damage[i] >= 1.0)
        .map(|i| p.x_initial[i][0])
        .collect();
    let spread = failed
        .iter()
        .map(|&q| (q - x_ref).abs())
        .fold(0.0, f64::max);
    println!(
        "spall: first damage at X = {:.4} mm, t = {:.4} us; analytic meeting point X = {:.4} mm, t = {:.4} us; {} particles failed by 2 us, all within {:.3} mm of it",
        x * 1e3,
        t * 1e6,
        x_ref * 1e3,
        t_ref * 1e6,
        failed.len(),
        spread * 1e3
    );
    let h = 1.2 * dx;
    assert!((x - x_ref).abs() < 4.0 * h, "damage at {x} vs {x_ref}");
    assert!(
        (t - t_ref).abs() < 0.05 * t_ref,
        "damage at t = {t} vs {t_ref}"
    );
    // The damage is a layer, not spread through the target.
    assert!(
        spread < 0.5e-3,
        "damage spreads {spread} m from the spall plane"
    );
}
