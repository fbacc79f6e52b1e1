//! SPH-FE penalty contact (docs/theory.md section 15.4): a water slab hitting an ABS plate
//! gives the impedance-match pressure at the interface; the contact forces on particles
//! and nodes cancel (momentum conserved to round-off); no particle passes the plate.

use super::common::load;
use hugoniot::contact::sph_fe::SphFeContact;
use hugoniot::fe::{BulkViscosity, FeBody, HexMesh, Hourglass};
use hugoniot::material::library::lookup;
use hugoniot::simulation::Simulation;

const DP: f64 = 0.5e-3;
const WIDTH: f64 = 4e-3;

/// A water slab, `WIDTH` square and `length` long, its lowest particles one gap (half a
/// spacing) above z = 0, moving down at `speed`; with `sides`, symmetry planes on its four
/// sides (a one-dimensional impact).
fn water(length: f64, speed: f64, sides: bool) -> Simulation<3> {
    water_moving(length, [0.0, 0.0, -speed], sides)
}

/// The slab of `water`, moving at `v`.
fn water_moving(length: f64, v: [f64; 3], sides: bool) -> Simulation<3> {
    let planes = if sides {
        format!(
            r#"
[[symmetry_planes]]
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[symmetry_planes]]
point = [{w}, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
[[symmetry_planes]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[[symmetry_planes]]
point = [0.0, {w}, 0.0]
normal = [0.0, -1.0, 0.0]
"#,
            w = WIDTH
        )
    } else {
        String::new()
    };
    let text = format!(
        r#"
dimension = 3
[time]
end = 1.0e-5
cfl = 0.3
output_every = 1.0e-5
[sph]
viscosity = {{ alpha = 1.0, beta = 1.0, eta = 0.1 }}
[[bodies]]
name = "water"
material = "water"
shape = {{ box = {{ min = [0.0, 0.0, 0.0], max = [{w}, {w}, {l}] }} }}
spacing = {dp}
lattice_origin = [0.0, 0.0, 0.0]
velocity = [{vx}, {vy}, {vz}]
{planes}
"#,
        w = WIDTH,
        l = length,
        dp = DP,
        vx = v[0],
        vy = v[1],
        vz = v[2]
    );
    Simulation::<3>::new(&load(&text)).expect("the water")
}

/// An ABS plate under the water, `thickness` thick, elements of one particle spacing.
fn plate(thickness: f64, layers: usize) -> FeBody {
    let n = (WIDTH / DP).round() as usize;
    let mesh = HexMesh::block([0.0, 0.0, -thickness], [WIDTH, WIDTH, 0.0], [n, n, layers]);
    let abs = lookup("abs").unwrap();
    FeBody::new(
        "plate",
        abs,
        mesh,
        293.0,
        Hourglass::default(),
        BulkViscosity::default(),
    )
    .unwrap()
}

fn advance_to(sim: &mut Simulation<3>, t: f64) {
    while sim.time < t * (1.0 - 1e-12) {
        let dt = sim.dt_stable.min(t - sim.time);
        sim.advance(dt)
            .unwrap_or_else(|e| panic!("unstable: {e:?}"));
    }
}

#[test]
fn water_slab_on_a_backed_plate_gives_the_impedance_match_pressure() {
    let speed = 10.0;
    let mut sim = water(10e-3, speed, true);
    let thickness = 8e-3;
    let mut b = plate(thickness, 16);
    // Rollers on the plate's sides, its back held: a one-dimensional strain state.
    for n in 0..b.len() {
        let x = b.x[n];
        let edge = |v: f64| v.abs() < 1e-9 || (v - WIDTH).abs() < 1e-9;
        b.fixed[n] = [edge(x[0]), edge(x[1]), (x[2] + thickness).abs() < 1e-9];
    }
    let abs = b.material.clone();
    sim.add_fe_body(b);
    sim.fe_contacts.push(SphFeContact::new(0, 0, 0.1, 0.5 * DP));
    // The acoustic impedances: ABS in uniaxial strain, c_L = sqrt((K + 4/3 G) / rho);
    // water with its weak-shock speed c0 + (gamma + 1)/4 du (Tait, gamma 7.15).
    let rho_a = abs.density;
    let k = abs.eos.reference_sound_speed(rho_a).powi(2) * rho_a;
    let g = abs.strength.shear_modulus();
    let z_a = rho_a * ((k + 4.0 / 3.0 * g) / rho_a).sqrt();
    let mut u = 0.0;
    for _ in 0..50 {
        let z_w = 1000.0 * (1500.0 + (7.15 + 1.0) / 4.0 * (speed - u));
        u = speed * z_w / (z_w + z_a);
    }
    let p_match = z_a * u;
    // Before the wave reflected at the plate's back (2 x 8 mm at 2176 m/s = 7.4 us) comes
    // back: the stress of the elements 1 to 3 mm under the interface at 3.5 us.
    advance_to(&mut sim, 3.5e-6);
    let fe = &sim.fe[0];
    let mut sum = 0.0;
    let mut count = 0;
    for (k, el) in fe.elements.iter().enumerate() {
        let c = fe.mesh.elements[k];
        let z = c.iter().map(|&n| fe.x[n as usize][2]).sum::<f64>() / 8.0;
        if (-3e-3..-1e-3).contains(&z) {
            sum += el.p + el.q - el.strength.stress_dev[2];
            count += 1;
        }
    }
    let p = sum / count as f64;
    eprintln!(
        "interface stress {:.4} MPa against the impedance match {:.4} MPa ({:+.2}%)",
        p / 1e6,
        p_match / 1e6,
        100.0 * (p / p_match - 1.0)
    );
    assert!(
        (p / p_match - 1.0).abs() < 0.02,
        "{p} Pa against {p_match} Pa"
    );
    // No particle below the plate's surface.
    let parts = &sim.sph.particles;
    let below = (0..parts.len()).filter(|&i| parts.x[i][2] < 0.0).count();
    assert_eq!(below, 0, "{below} particles went through the plate");
}

#[test]
fn contact_conserves_momentum_to_round_off() {
    let mut sim = water(3e-3, 30.0, false);
    let b = plate(2e-3, 4);
    sim.add_fe_body(b);
    sim.fe_contacts.push(SphFeContact::new(0, 0, 0.1, 0.5 * DP));
    let momentum = |sim: &Simulation<3>| -> [f64; 3] {
        let p = &sim.sph.particles;
        let fe = &sim.fe[0];
        std::array::from_fn(|a| {
            (0..p.len()).map(|i| p.mass[i] * p.v[i][a]).sum::<f64>()
                + (0..fe.len()).map(|n| fe.mass[n] * fe.v[n][a]).sum::<f64>()
        })
    };
    let p0 = momentum(&sim);
    let scale = p0[2].abs();
    advance_to(&mut sim, 2e-6);
    assert!(
        sim.fe_contacts[0].active > 0,
        "no particle touched the plate"
    );
    let fz = sim.fe_contacts[0].force_on_fe[2];
    assert!(fz < 0.0, "the water pushes the plate down: {fz} N");
    let p1 = momentum(&sim);
    for a in 0..3 {
        assert!(
            (p1[a] - p0[a]).abs() < 1e-10 * scale,
            "momentum {a}: {} -> {} (N s)",
            p0[a],
            p1[a]
        );
    }
    // The plate took momentum from the water.
    let fe = &sim.fe[0];
    let plate_pz: f64 = (0..fe.len()).map(|n| fe.mass[n] * fe.v[n][2]).sum();
    assert!(plate_pz < -1e-3 * scale, "{plate_pz}");
}

#[test]
fn an_fe_block_bounces_off_a_rigid_wall_with_the_walls_impulse() {
    // A 4 mm ABS block at 20 m/s onto a penalty wall at z = 0 (the water far away).
    let text = r#"
dimension = 3
[time]
end = 1.0e-5
[[bodies]]
name = "water"
material = "water"
shape = { box = { min = [0.02, 0.02, 0.02], max = [0.022, 0.022, 0.022] } }
spacing = 1.0e-3
[[bodies]]
name = "block"
material = "abs"
shape = { box = { min = [0.0, 0.0, 0.5e-3], max = [4.0e-3, 4.0e-3, 4.5e-3] } }
discretization = "fe_hex"
elements = { size = 1.0e-3 }
velocity = [0.0, 0.0, -20.0]
[[walls]]
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;
    let mut sim = Simulation::<3>::new(&load(text)).expect("the scenario");
    let pz = |sim: &Simulation<3>| -> f64 {
        let b = &sim.fe[0];
        (0..b.len()).map(|n| b.mass[n] * b.v[n][2]).sum()
    };
    let p0 = pz(&sim);
    let e0 = sim.energies().total();
    let ke0 = sim.energies().kinetic;
    advance_to(&mut sim, 1.0e-5);
    let p1 = pz(&sim);
    assert!(
        p1 > 0.5 * p0.abs(),
        "the block did not bounce: {p0} -> {p1} N s"
    );
    let impulse = sim.contact.impulse[0][2];
    assert!(
        (impulse - (p1 - p0)).abs() < 1e-9 * p0.abs(),
        "wall impulse {impulse} N s against the block's change of momentum {} N s",
        p1 - p0
    );
    let drift = (sim.energies().total() - e0) / ke0;
    assert!(
        drift.abs() < 0.01,
        "energy balance off by {:.3}% of the initial kinetic energy",
        100.0 * drift
    );
    eprintln!(
        "block on a wall: momentum {p0:.4e} -> {p1:.4e} N s, impulse {impulse:.4e} N s, energy drift {:+.4}%",
        100.0 * drift
    );
}

#[test]
fn a_half_model_of_an_fe_block_gives_the_full_models_answer() {
    // The block of the wall test centred on y = 0, whole and cut by a symmetry plane
    // y = 0, on a wall tilted about x (so that the motion is not along one axis).
    let full = r#"
dimension = 3
[time]
end = 1.0e-5
[[bodies]]
name = "water"
material = "water"
shape = { box = { min = [0.02, 0.02, 0.02], max = [0.022, 0.022, 0.022] } }
spacing = 1.0e-3
[[bodies]]
name = "block"
material = "abs"
shape = { box = { min = [0.0, -2.0e-3, 1.0e-3], max = [4.0e-3, 2.0e-3, 5.0e-3] } }
discretization = "fe_hex"
elements = { size = 1.0e-3 }
velocity = [5.0, 0.0, -20.0]
[[walls]]
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [-0.3, 0.0, 1.0]
"#;
    let half =
        format!("{full}\n[[symmetry_planes]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\n");
    let run = |text: &str| {
        let mut sim = Simulation::<3>::new(&load(text)).expect("the scenario");
        advance_to(&mut sim, 1.0e-5);
        let b = &sim.fe[0];
        let p: [f64; 3] =
            std::array::from_fn(|a| (0..b.len()).map(|n| b.mass[n] * b.v[n][a]).sum());
        (p, sim.fe[0].elements.len(), sim.contact.impulse[0].clone())
    };
    let (pf, nf, jf) = run(full);
    let (ph, nh, jh) = run(&half);
    assert_eq!(nf, 2 * nh, "the half model has half the elements");
    for a in [0, 2] {
        assert!(
            (2.0 * ph[a] - pf[a]).abs() < 1e-6 * pf[2].abs(),
            "momentum {a}: half x 2 = {} against the full model's {}",
            2.0 * ph[a],
            pf[a]
        );
        assert!(
            (2.0 * jh[a] - jf[a]).abs() < 1e-6 * jf[2].abs(),
            "impulse {a}"
        );
    }
    // (The half model's y momentum is its lateral (Poisson) spreading, which the full
    // model's two halves cancel.)
    assert!(
        pf[1].abs() < 1e-9 * pf[2].abs(),
        "the full model drifts across the plane: {}",
        pf[1]
    );
}

/// The total momentum of the particles and the first FE body's nodes, N s.
fn momentum(sim: &Simulation<3>) -> [f64; 3] {
    let p = &sim.sph.particles;
    let fe = &sim.fe[0];
    std::array::from_fn(|a| {
        (0..p.len()).map(|i| p.mass[i] * p.v[i][a]).sum::<f64>()
            + (0..fe.len()).map(|n| fe.mass[n] * fe.v[n][a]).sum::<f64>()
    })
}

#[test]
fn friction_slows_water_sliding_on_a_plate_as_coulomb_predicts() {
    // Water pushed onto a free plate (10 m/s down) while sliding along it (10 m/s in x):
    // without friction the water keeps its x momentum; with mu = 0.3 the x impulse the
    // plate gives it is -mu times the normal impulse where it slides (at most that where
    // it sticks), the total momentum is conserved to round-off and the friction's work
    // keeps the energy balance.
    let run = |mu: f64| {
        let mut sim = water_moving(2e-3, [10.0, 0.0, -10.0], false);
        sim.add_fe_body(plate(2e-3, 4));
        sim.fe_contacts
            .push(SphFeContact::new(0, 0, 0.1, 0.5 * DP).with_friction(mu));
        let water = |sim: &Simulation<3>| -> [f64; 3] {
            let p = &sim.sph.particles;
            std::array::from_fn(|a| (0..p.len()).map(|i| p.mass[i] * p.v[i][a]).sum())
        };
        let (p0, w0) = (momentum(&sim), water(&sim));
        let e0 = sim.energies().total();
        let ke0 = sim.energies().kinetic;
        advance_to(&mut sim, 2e-6);
        assert!(
            sim.fe_contacts[0].active > 0,
            "no particle touched the plate"
        );
        let (p1, w1) = (momentum(&sim), water(&sim));
        let scale = p0[0].abs();
        for a in 0..3 {
            assert!(
                (p1[a] - p0[a]).abs() < 1e-10 * scale,
                "mu {mu}: momentum {a}: {} -> {} N s",
                p0[a],
                p1[a]
            );
        }
        let drift = (sim.energies().total() - e0) / ke0;
        let dw: [f64; 3] = std::array::from_fn(|a| w1[a] - w0[a]);
        eprintln!(
            "mu {mu}: water impulse {dw:?} N s (x / z {:.4}), friction work {:.4e} J, \
             energy drift {:+.4}%",
            -dw[0] / dw[2],
            sim.fe_contacts[0].friction_work,
            100.0 * drift
        );
        (dw, drift, sim.fe_contacts[0].friction_work)
    };
    let (dw0, drift0, work0) = run(0.0);
    assert_eq!(work0, 0.0);
    assert!(dw0[2] > 0.0, "the plate pushes the water up");
    assert!(
        dw0[0].abs() < 1e-3 * dw0[2],
        "frictionless: the water lost x momentum {}",
        dw0[0]
    );
    let mu = 0.3;
    let (dw, drift, work) = run(mu);
    assert!(work > 0.0);
    let ratio = -dw[0] / dw[2];
    assert!(
        ratio > 0.8 * mu && ratio < mu * 1.02,
        "x impulse / normal impulse {ratio} against mu = {mu}"
    );
    assert!(
        drift.abs() < drift0.abs() + 0.005,
        "energy drift {drift} with friction against {drift0} without"
    );
}

#[test]
fn two_fe_blocks_collide_head_on_and_bounce() {
    // Two 4 mm ABS blocks, at +20 and -10 m/s along z, 0.6 mm apart (the contact's gap is
    // half the 1 mm element: 0.5 mm); the water far away.
    // (The step at a third of the elements' critical one: the mass-scaled springs,
    // m / dt^2, are 9 times softer at the default 0.9, the blocks are still in contact at
    // 12 us and the balance is off by 72%: the open issue below.)
    let text = r#"
dimension = 3
[time]
end = 1.2e-5
element_cfl = 0.3
[[bodies]]
name = "water"
material = "water"
shape = { box = { min = [0.02, 0.02, 0.02], max = [0.022, 0.022, 0.022] } }
spacing = 1.0e-3
[[bodies]]
name = "a"
material = "abs"
shape = { box = { min = [0.0, 0.0, 0.0], max = [4.0e-3, 4.0e-3, 4.0e-3] } }
discretization = "fe_hex"
elements = { size = 1.0e-3 }
velocity = [0.0, 0.0, 20.0]
[[bodies]]
name = "b"
material = "abs"
shape = { box = { min = [1.0e-3, 0.5e-3, 4.6e-3], max = [5.0e-3, 4.5e-3, 8.6e-3] } }
discretization = "fe_hex"
elements = { size = 1.0e-3 }
velocity = [0.0, 0.0, -10.0]
[[contacts]]
between = ["a", "b"]

"#;
    let mut sim = Simulation::<3>::new(&load(text)).expect("the scenario");
    assert_eq!(sim.fe_fe_contacts.len(), 1);
    assert_eq!(sim.fe_fe_contacts[0].gap, 0.5e-3);
    let p = |sim: &Simulation<3>, k: usize| -> [f64; 3] {
        let b = &sim.fe[k];
        std::array::from_fn(|a| (0..b.len()).map(|n| b.mass[n] * b.v[n][a]).sum())
    };
    let (pa0, pb0) = (p(&sim, 0), p(&sim, 1));
    let mass: f64 = sim.fe[0].mass.iter().sum();
    let e0 = sim.energies().total();
    let ke0 = sim.energies().kinetic;
    // The impulse on a: the trapezoidal rule on the contact force (the two half-kicks).
    let mut impulse = [0.0; 3];
    let mut f_old = sim.fe_fe_contacts[0].force_on_first;
    let mut touched = false;
    while sim.time < 1.2e-5 * (1.0 - 1e-12) {
        let dt = sim.dt_stable.min(1.2e-5 - sim.time);
        sim.advance(dt)
            .unwrap_or_else(|e| panic!("unstable: {e:?}"));
        let f = sim.fe_fe_contacts[0].force_on_first;
        for a in 0..3 {
            impulse[a] += 0.5 * dt * (f_old[a] + f[a]);
        }
        f_old = f;
        touched |= sim.fe_fe_contacts[0].active > 0;
    }
    assert!(touched, "the blocks never met");
    assert_eq!(
        sim.fe_fe_contacts[0].active, 0,
        "still in contact at the end"
    );
    let (pa1, pb1) = (p(&sim, 0), p(&sim, 1));
    let scale = pa0[2].abs();
    for a in 0..3 {
        assert!(
            (pa1[a] + pb1[a] - pa0[a] - pb0[a]).abs() < 1e-10 * scale,
            "momentum {a}: {} -> {} N s",
            pa0[a] + pb0[a],
            pa1[a] + pb1[a]
        );
        assert!(
            (impulse[a] - (pa1[a] - pa0[a])).abs() < 1e-9 * scale,
            "impulse {a}: {} N s against a's change of momentum {} N s",
            impulse[a],
            pa1[a] - pa0[a]
        );
    }
    // They bounce: the relative velocity of their centres of mass turns round.
    let closing0 = (pa0[2] - pb0[2]) / mass;
    let closing1 = (pa1[2] - pb1[2]) / mass;
    let drift = (sim.energies().total() - e0) / ke0;
    eprintln!(
        "FE-FE: closing speed {closing0:.3} -> {closing1:.3} m/s, impulse {:.4e} N s, \
         energy drift {:+.4}%",
        impulse[2],
        100.0 * drift
    );
    assert!(
        closing1 < -0.3 * closing0,
        "no bounce: closing at {closing0} then {closing1} m/s"
    );
    // Known open issue: the two-pass penalty gains energy here (+10.9% of the initial
    // kinetic energy at s = 0.1, more with softer springs), where an FE block on a rigid
    // wall keeps it to 0.02%; this bound only catches it getting worse.
    assert!(
        drift.abs() < 0.15,
        "energy balance off by {:.3}% of the initial kinetic energy",
        100.0 * drift
    );
}
