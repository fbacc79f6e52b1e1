//! The pair loops run compiled for SSE2, AVX2 or AVX-512, whichever the CPU has
//! (`hugoniot::physics::isa`). Every path must give the same bits: a 3D impact with
//! strength and the gradient correction, and a bird on a mirror wall with symmetry planes,
//! each run on every path the CPU has, must write the same history and energy error.

use crate::common::load;
use hugoniot::physics::isa::{force_isa, missing_feature, Isa, ALL};
use hugoniot::run::{run, RunOptions};

/// The instruction sets this CPU runs, each once, in increasing width; prints which ran and
/// which could not (and why), so that a path the CPU lacks is never counted as tested.
/// `test` names the caller in what it prints.
pub(crate) fn paths(test: &str) -> Vec<Isa> {
    let mut ran = Vec::new();
    for isa in ALL {
        match missing_feature(isa) {
            None => {
                println!("{test}: {}: run", isa.name());
                ran.push(isa);
            }
            Some(f) => println!("{test}: {}: not run (CPU lacks {f})", isa.name()),
        }
    }
    assert_eq!(
        ran.first(),
        Some(&Isa::Baseline),
        "the baseline always runs"
    );
    ran
}

/// What `force_isa` gives must be what was asked for (a path asked for and silently
/// replaced by a narrower one would test that one twice).
fn force(isa: Isa) {
    force_isa(Some(isa));
    assert_eq!(
        hugoniot::physics::isa::isa(),
        isa,
        "{} not in force",
        isa.name()
    );
}

pub(crate) const IMPACT: &str = r#"
title = "sphere on plate"
dimension = 3
[time]
end = 6.0e-7
cfl = 0.3
output_every = 3.0e-7
history_every = 5.0e-8
[sph]
kernel = "cubic_spline"
h_factor = 1.2
variable_h = true
viscosity = { alpha = 1.0, beta = 1.0, eta = 0.1 }
gradient_correction = true
[[bodies]]
name = "sphere"
material = "al2024"
shape = { sphere = { center = [0.0, 0.0, 1.6e-3], radius = 1.5e-3 } }
spacing = 3.0e-4
velocity = [0.0, 0.0, -1000.0]
[[bodies]]
name = "plate"
material = "al2024"
shape = { box = { min = [-2.5e-3, -2.5e-3, -1.2e-3], max = [2.5e-3, 2.5e-3, 0.0] } }
spacing = 3.0e-4
[output]
directory = "unused"
"#;

/// Also the scenario of `allocation`.
pub(crate) const BIRD: &str = r#"
title = "bird on a mirror wall, quarter"
dimension = 3
[time]
end = 2.0e-6
cfl = 0.3
output_every = 1.0e-6
history_every = 2.0e-7
[sph]
kernel = "wendland_c2"
h_factor = 1.3
variable_h = true
viscosity = { alpha = 0.5, beta = 1.0, eta = 0.1 }
[[bodies]]
name = "bird"
material = "gelatine"
shape = { box = { min = [0.0, 0.0, 0.0], max = [4.0e-3, 4.0e-3, 6.0e-3] } }
spacing = 5.0e-4
velocity = [0.0, 0.0, -100.0]
[[walls]]
name = "wall"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
contact = { model = "mirror" }
gauge_cell = 2.0e-3
[[symmetry_planes]]
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[symmetry_planes]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[output]
directory = "unused"
"#;

fn run_on(text: &str, isa: Isa) -> (String, String, u64) {
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        output: Some(dir.path().to_path_buf()),
        ..Default::default()
    };
    force(isa);
    let s = run(&load(text), &opts, &mut |_| {}).unwrap();
    force_isa(None);
    let read = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap_or_default();
    (
        read("history.csv"),
        read("walls/wall.csv"),
        s.energy_error.to_bits(),
    )
}

/// A 2D steel bar on a mirror wall with XSPH and the gradient correction (the kernel sums
/// of pass 1, and pass 2's sums over the wall's ghosts).
pub(crate) const BAR_2D: &str = r#"
title = "2D bar on a mirror wall"
dimension = 2
[time]
end = 1.0e-6
cfl = 0.3
output_every = 5.0e-7
history_every = 1.0e-7
[sph]
kernel = "cubic_spline"
h_factor = 1.5
variable_h = true
viscosity = { alpha = 0.5, beta = 0.5, eta = 0.1 }
xsph = 0.5
gradient_correction = true
[materials.steel]
density = 7850.0
eos = { model = "mie_gruneisen", c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { model = "elastic_perfectly_plastic", shear_modulus = 8.0e10, yield_stress = 6.0e8 }
[[bodies]]
name = "bar"
material = "steel"
shape = { box = { min = [-2.0e-3, 2.0e-4], max = [2.0e-3, 8.2e-3] } }
spacing = 4.0e-4
velocity = [0.0, -300.0]
[[walls]]
name = "wall"
point = [0.0, 0.0]
normal = [0.0, 1.0]
contact = { model = "mirror" }
[output]
directory = "unused"
"#;

/// A 2D gelatine block (no strength) with the cubic spline on a mirror wall, without the
/// gradient correction: pass 2's pressure-only sums.
const FLUID_2D: &str = r#"
title = "2D gelatine block on a mirror wall"
dimension = 2
[time]
end = 1.0e-6
cfl = 0.3
output_every = 5.0e-7
history_every = 1.0e-7
[sph]
kernel = "cubic_spline"
h_factor = 1.3
variable_h = true
viscosity = { alpha = 1.0, beta = 1.0, eta = 0.1 }
[[bodies]]
name = "block"
material = "gelatine"
shape = { box = { min = [-2.0e-3, 1.0e-4], max = [2.0e-3, 6.1e-3] } }
spacing = 4.0e-4
velocity = [0.0, -200.0]
[[walls]]
name = "wall"
point = [0.0, 0.0]
normal = [0.0, 1.0]
contact = { model = "mirror" }
[output]
directory = "unused"
"#;

/// The bird, the fluid block and the bar without the correction run passes 1 and 2 in one
/// loop (`momentum_energy::fused_passes`) on every path, also where AVX-512 has register
/// loops for the cubic spline's two passes apart.
#[test]
fn every_vector_path_gives_the_same_bits() {
    let bar_fused = BAR_2D.replace("gradient_correction = true", "gradient_correction = false");
    let isas = paths("every_vector_path_gives_the_same_bits");
    for (name, text) in [
        ("impact", IMPACT),
        ("bird", BIRD),
        ("bar_2d", BAR_2D),
        ("fluid_2d", FLUID_2D),
        ("bar_2d without the correction", bar_fused.as_str()),
    ] {
        let base = run_on(text, Isa::Baseline);
        assert!(base.0.lines().count() > 3, "{name}: no history");
        for &isa in &isas[1..] {
            let other = run_on(text, isa);
            assert!(
                other.0 == base.0,
                "{name}: history differs on {}",
                isa.name()
            );
            assert!(
                other.1 == base.1,
                "{name}: wall gauge differs on {}",
                isa.name()
            );
            assert_eq!(
                other.2,
                base.2,
                "{name}: energy error differs on {}",
                isa.name()
            );
        }
    }
}

/// Three materials side by side, so that the EOS's chunks of eight (`Simulation::update_eos`)
/// come whole and of one Mie-Gruneisen material (as vectors), across two materials, of a
/// Tait material and short at the end (one by one).
const THREE_MATERIALS: &str = r#"
title = "three materials"
dimension = 1
[time]
end = 1.0e-7
[materials.al]
density = 2785.0
eos = { model = "mie_gruneisen", c0 = 5328.0, s = 1.338, gamma0 = 2.0 }
[materials.cu]
density = 8930.0
eos = { model = "mie_gruneisen", c0 = 3940.0, s = 1.489, gamma0 = 2.02, a = 0.47 }
[materials.fluid]
density = 1000.0
eos = { model = "tait", c0 = 1480.0, gamma = 7.0 }
[[bodies]]
name = "a"
material = "al"
shape = { box = { min = [0.0], max = [13.0e-3] } }
spacing = 1.0e-3
[[bodies]]
name = "b"
material = "cu"
shape = { box = { min = [13.0e-3], max = [24.0e-3] } }
spacing = 1.0e-3
[[bodies]]
name = "c"
material = "fluid"
shape = { box = { min = [24.0e-3], max = [31.0e-3] } }
spacing = 1.0e-3
"#;

/// Every particle gets its own material's EOS, bit for bit, on every instruction set:
/// where its chunk of eight is computed as vectors and where one by one.
#[test]
fn the_eos_of_each_particle_whatever_its_chunk() {
    use hugoniot::simulation::Simulation;
    let mut sim = Simulation::<1>::new(&load(THREE_MATERIALS)).unwrap();
    let n = sim.sph.particles.len();
    assert_eq!(n, 31, "13 + 11 + 7 particles");
    assert!(!n.is_multiple_of(8), "a short chunk at the end");
    // Densities from tension to strong compression, energies of both signs.
    for i in 0..n {
        let m = &sim.sph.materials[sim.sph.particles.material[i] as usize];
        let k = i as f64;
        sim.sph.particles.rho[i] = m.density * (0.8 + 0.6 * (0.37 * k).sin().abs());
        sim.sph.particles.e[i] = 2e5 * (0.71 * k).cos();
    }
    for isa in paths("the_eos_of_each_particle_whatever_its_chunk") {
        force(isa);
        sim.sph
            .particles
            .pressure
            .iter_mut()
            .for_each(|p| *p = f64::NAN);
        sim.sph.update_eos();
        for i in 0..n {
            let p = &sim.sph.particles;
            let m = &sim.sph.materials[p.material[i] as usize];
            let s = m.eos.evaluate(m.density, p.rho[i], p.e[i]);
            // No strength and no failure: c = sqrt(c^2 + 0).
            let c = (s.sound_speed_sq + 0.0 / (3.0 * p.rho[i])).sqrt();
            assert_eq!(
                (p.pressure[i].to_bits(), p.sound_speed[i].to_bits()),
                (s.pressure.to_bits(), c.to_bits()),
                "{isa:?}: particle {i} ({})",
                m.name
            );
        }
    }
    force_isa(None);
}
