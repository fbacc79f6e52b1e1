//! Every kernel, summation density and XSPH on V1 at a coarse resolution: each reaches the
//! Rankine-Hugoniot plateau and conserves momentum.

use crate::common::*;
use hugoniot::kernel::SUPPORT;
use hugoniot::simulation::Simulation;

const P_REF: f64 = 8.3508e9;

fn run(edit: impl Fn(String) -> String, tol: f64) -> f64 {
    let dx = 5e-5;
    let text = edit(v1_text(dx, 1e-6));
    let mut sim = Simulation::<1>::new(&load(&text)).unwrap();
    let p0 = hugoniot::diagnostics::momentum(&sim.sph.particles)[0];
    advance_to(&mut sim, 1e-6);
    let p1 = hugoniot::diagnostics::momentum(&sim.sph.particles)[0];
    assert!(
        (p1 - p0).abs() < 1e-12 * p0.abs(),
        "momentum drift {}",
        (p1 - p0) / p0
    );
    let s = shock_in_body(&sim, 1, f64::INFINITY, 12.0 * dx, 1e-3);
    let err = s.pressure / P_REF - 1.0;
    assert!(err.abs() < tol, "plateau off by {:+.3}%", err * 100.0);
    err
}

#[test]
fn every_kernel_reaches_the_plateau() {
    for kernel in ["cubic_spline", "wendland_c2", "wendland_c4"] {
        // Wendland kernels are wider at the same h: h = 1.2 dx is too few neighbours for
        // them, so they run at the h they are usually paired with.
        let hf = if kernel == "cubic_spline" { 1.2 } else { 1.6 };
        let err = run(
            |t| {
                t.replace(
                    "kernel = \"cubic_spline\"",
                    &format!("kernel = \"{kernel}\""),
                )
                .replace("h_factor = 1.2", &format!("h_factor = {hf}"))
            },
            2e-3,
        );
        println!("{kernel} (h = {hf} dx): plateau {:+.4}%", err * 100.0);
    }
}

#[test]
fn summation_density_reaches_the_plateau() {
    let err = run(
        |t| {
            t.replace(
                "variable_h = true",
                "variable_h = true\ndensity = \"summation\"",
            )
        },
        1e-3,
    );
    println!("summation density: plateau {:+.4}%", err * 100.0);
}

#[test]
fn xsph_reaches_the_plateau_and_conserves_momentum() {
    let err = run(
        |t| t.replace("variable_h = true", "variable_h = true\nxsph = 0.5"),
        1e-3,
    );
    println!("xsph = 0.5: plateau {:+.4}%", err * 100.0);
}

/// A small 2D Taylor bar at 200 m/s on a wall, with the fixed step of the peer benchmark
/// (bench/peers): the particles move 0.03% of h a step, so the Verlet skin lasts long.
pub(crate) fn taylor_bar(skin: f64, contact: &str) -> String {
    format!(
        r#"
title = "skin check"
dimension = 2
[time]
end = 3.0e-7
cfl = 0.3
dt_max = 1.0e-9
[sph]
h_factor = 2.0
viscosity = {{ alpha = 0.5, beta = 0.5, eta = 0.1 }}
xsph = 0.5
neighbour_skin = {skin}
[materials.steel]
density = 7850.0
eos = {{ model = "mie_gruneisen", c0 = 3630.0, s = 1.8, gamma0 = 1.81 }}
strength = {{ model = "elastic_perfectly_plastic", shear_modulus = 8.0e10, yield_stress = 6.0e8 }}
[[bodies]]
name = "bar"
material = "steel"
shape = {{ box = {{ min = [-2.0e-3, 0.4e-3], max = [2.0e-3, 8.4e-3] }} }}
spacing = 4.0e-4
velocity = [0.0, -200.0]
[[walls]]
name = "plate"
point = [0.0, 0.0]
normal = [0.0, 1.0]
contact = {{ model = "{contact}" }}
[output]
directory = "unused"
"#
    )
}

#[test]
fn the_verlet_skin_changes_only_round_off() {
    // "repulsive": no ghosts; "mirror": ghosts, searched every step beside the skin.
    for contact in ["repulsive", "mirror"] {
        let mut sims: Vec<Simulation<2>> = [0.0, 0.1]
            .iter()
            .map(|&s| Simulation::<2>::new(&load(&taylor_bar(s, contact))).unwrap())
            .collect();
        for sim in sims.iter_mut() {
            advance_to(sim, 3.0e-7);
        }
        let (a, b) = (&sims[0], &sims[1]);
        assert_eq!(a.steps, b.steps);
        let (updates, searches) = b.sph.neighbors.update_counts();
        assert_eq!(updates, a.sph.neighbors.update_counts().0);
        assert_eq!(
            a.sph.neighbors.update_counts().1,
            updates,
            "no skin: a search each time"
        );
        assert!(
            searches * 10 < updates,
            "{contact}: {searches} searches in {updates} updates with the skin"
        );
        // Without ghosts the lists keep a margin beyond the support and serve for many
        // steps; with ghosts they are exact, filtered at each update.
        let filters = b.sph.neighbors.filter_count();
        if contact == "repulsive" {
            assert!(
                filters * 10 < updates,
                "{filters} filters in {updates} updates"
            );
        } else {
            // (An update without the skin searches instead.)
            assert!(
                filters + searches >= updates,
                "mirror: {filters} filters, {searches} searches in {updates} updates"
            );
        }
        // The same neighbours within the support (in another order; the skin's lists may
        // hold more, beyond it, which add nothing), so the same state to round-off.
        let p = &b.sph.particles;
        // (A ghost of the last evaluation, removed since, is past the particles.)
        let within = |i: usize, j: u32| {
            let j = j as usize;
            if j >= p.x.len() {
                return true;
            }
            let s = SUPPORT * 0.5 * (p.h[i] + p.h[j]);
            let d: f64 = (0..2).map(|k| (p.x[i][k] - p.x[j][k]).powi(2)).sum();
            d < s * s
        };
        let mut beyond = 0;
        for i in 0..a.sph.particles.len() {
            let mut la = a.sph.neighbors.of(i).to_vec();
            let mut lb = b.sph.neighbors.of(i).to_vec();
            la.sort_unstable();
            lb.sort_unstable();
            let listed = lb.len();
            lb.retain(|&j| within(i, j));
            beyond += listed - lb.len();
            assert_eq!(la, lb, "{contact}: particle {i}");
            for k in 0..2 {
                let (xa, xb) = (a.sph.particles.x[i][k], b.sph.particles.x[i][k]);
                assert!((xa - xb).abs() < 1e-12, "{contact}: x of {i}: {xa} {xb}");
                let (va, vb) = (a.sph.particles.v[i][k], b.sph.particles.v[i][k]);
                assert!((va - vb).abs() < 1e-6, "{contact}: v of {i}: {va} {vb}");
            }
        }
        assert_eq!(
            beyond > 0,
            contact == "repulsive",
            "{contact}: {beyond} pairs beyond"
        );
    }
}

/// A 2D block of water at rest, 24 x 24 spacings, with density diffusion; and, with `two`,
/// a second fluid beside it (x > 0).
fn still_water(two: bool) -> String {
    let other = if two {
        r#"
[materials.heavy]
density = 2000.0
eos = { model = "mie_gruneisen", c0 = 2000.0, s = 1.5, gamma0 = 0.0 }

[[bodies]]
name = "right"
material = "heavy"
shape = { box = { min = [0.0, -12.0e-3], max = [12.0e-3, 12.0e-3] } }
spacing = 1.0e-3
"#
    } else {
        ""
    };
    format!(
        r#"
title = "density diffusion check"
dimension = 2
[time]
end = 1.0e-6
[sph]
h_factor = 1.2
viscosity = {{ alpha = 0.5, beta = 1.0 }}
density_diffusion = 0.1

[materials.water]

[[bodies]]
name = "left"
material = "water"
shape = {{ box = {{ min = [{}, -12.0e-3], max = [0.0, 12.0e-3] }} }}
spacing = 1.0e-3
{other}"#,
        if two { -12.0e-3 } else { -24.0e-3 }
    )
}

/// The delta-SPH term is delta h c times the SPH (Brookshaw) Laplacian of rho: at rest, on
/// a density that is quadratic in x and y, every interior particle's d rho/dt is
/// delta h_i c_i rho0 eps lap(x^2 + y^2) / L^2 = 4 delta h_i c_i rho0 eps / L^2.
/// On the lattice (h = 1.2 dx) the operator's second moment is 0.9% short of the
/// continuum's; eps is small enough that the volumes V_j = m_j / rho_j stay uniform to
/// 0.1%, which would otherwise add its own error (3.5% at eps = 0.01).
#[test]
fn density_diffusion_is_delta_h_c_times_the_laplacian_of_rho() {
    let mut sim = Simulation::<2>::new(&load(&still_water(false))).unwrap();
    let (eps, l, rho0) = (1.0e-3, 10.0e-3, sim.sph.particles.rho[0]);
    let centre = [-12.0e-3, 0.0];
    for i in 0..sim.sph.particles.len() {
        let x = sim.sph.particles.x[i];
        let r2 = (x[0] - centre[0]).powi(2) + (x[1] - centre[1]).powi(2);
        sim.sph.particles.rho[i] = rho0 * (1.0 + eps * r2 / (l * l));
    }
    sim.sph.update_eos();
    sim.evaluate();
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    for i in 0..sim.sph.particles.len() {
        let x = sim.sph.particles.x[i];
        // Interior: the support (2.4 mm) within the block.
        if (x[0] - centre[0]).abs() > 8.0e-3 || (x[1] - centre[1]).abs() > 8.0e-3 {
            continue;
        }
        let p = &sim.sph.particles;
        let want = 4.0 * 0.1 * p.h[i] * p.sound_speed[i] * rho0 * eps / (l * l);
        let got = sim.sph.rates.drho[i];
        worst = worst.max((got / want - 1.0).abs());
        checked += 1;
    }
    assert!(checked > 200, "{checked} interior particles");
    assert!(
        worst < 0.015,
        "d rho/dt off the Laplacian by {:.2}%",
        worst * 100.0
    );
    println!(
        "density diffusion against delta h c lap rho: worst {:.3}%",
        worst * 100.0
    );
    // Off, the same state at rest has no density rate.
    let off = still_water(false).replace("density_diffusion = 0.1", "");
    let mut still = Simulation::<2>::new(&load(&off)).unwrap();
    still.sph.particles.rho.clone_from(&sim.sph.particles.rho);
    still.sph.update_eos();
    still.evaluate();
    assert!(still.sph.rates.drho.iter().all(|d| *d == 0.0));
}

/// Nothing diffuses between two materials: two fluids of different density side by side,
/// each uniform and at rest, keep every density rate at zero (the jump would otherwise
/// diffuse at the rate of its Laplacian).
#[test]
fn density_diffusion_stays_within_a_material() {
    let mut sim = Simulation::<2>::new(&load(&still_water(true))).unwrap();
    assert!(sim
        .sph
        .particles
        .material
        .iter()
        .any(|m| *m != sim.sph.particles.material[0]));
    sim.evaluate();
    let moving = sim.sph.rates.drho.iter().filter(|d| **d != 0.0).count();
    assert_eq!(moving, 0, "{moving} particles change density at rest");
}

/// A pair beyond the support adds exactly nothing to the rates (the kernel and its
/// gradient are 0 there, and the largest mu of the viscosity leaves it out), so the lists
/// of a Verlet skin may hold such pairs (`NeighborList::update`). Mid-impact (two bars,
/// 3.5 GPa), the rates from lists that also hold every pair within 1.3 supports equal
/// those from the exact lists to round-off, and the largest mu bit for bit.
#[test]
fn pairs_beyond_the_support_add_nothing() {
    use hugoniot::neighbors::NeighborList;
    use hugoniot::physics::{kinematics::kinematics, momentum_energy::momentum_energy};
    let mut sim = Simulation::<2>::new(&load(&crate::resume::skin_bars())).unwrap();
    advance_to(&mut sim, 1.5e-7);
    let p = &sim.sph.particles;
    let n = p.x.len();
    let exact = NeighborList::brute_force(&p.x, &p.h, n);
    // The brute-force lists of h scaled by 1.3: the pairs within 1.3 supports.
    let h_wide: Vec<f64> = p.h.iter().map(|h| 1.3 * h).collect();
    let wide = NeighborList::brute_force(&p.x, &h_wide, n);
    assert!(wide.total_pairs() > exact.total_pairs() * 3 / 2);
    let rates = |nl: &NeighborList| {
        let mut r = sim.sph.rates.clone();
        kinematics(p, nl, &sim.sph.params, &mut r);
        momentum_energy(p, nl, &sim.sph.params, &mut r);
        r
    };
    let (a, b) = (rates(&exact), rates(&wide));
    let scale = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let close = |what: &str, x: &[f64], y: &[f64]| {
        let s = scale(x);
        assert!(s > 0.0, "{what}: all zero");
        for (i, (u, v)) in x.iter().zip(y).enumerate() {
            assert!((u - v).abs() <= 1e-12 * s, "{what} of {i}: {u} {v}");
        }
    };
    let flat = |v: &[[f64; 2]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    close("acc", &flat(&a.acc), &flat(&b.acc));
    close("de", &a.de, &b.de);
    close("drho", &a.drho, &b.drho);
    let grad = |r: &hugoniot::physics::Rates<2>| -> Vec<f64> {
        r.grad_v.iter().flatten().flatten().copied().collect()
    };
    close("grad v", &grad(&a), &grad(&b));
    close("xsph", &flat(&a.xsph_dv), &flat(&b.xsph_dv));
    assert!(a.max_mu.iter().any(|&m| m > 0.0));
    assert_eq!(a.max_mu, b.max_mu, "the largest mu");
}
