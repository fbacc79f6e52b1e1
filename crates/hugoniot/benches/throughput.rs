//! Throughput benchmark: particle-steps per second of the full step (neighbour search,
//! both SPH passes, EOS, integrator), with 1 and 2 threads side by side in one run.
//!
//!     cargo bench -p hugoniot --bench throughput
//!
//! Cases: V1 (1D, 4400 particles, the shipped example) and a 3D hydrodynamic Al cube
//! impact of 97 336 particles (flyer 46 x 46 x 10, target 46 x 46 x 36 lattice sites).

use hugoniot::scenario::parse;
use hugoniot::simulation::Simulation;
use std::time::Instant;

fn v1() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/plate_impact_1d.toml"
    ))
    .unwrap()
}

fn cube_3d() -> String {
    let dx = 1.0e-4;
    let w = 46.0 * dx / 2.0;
    format!(
        r#"
title = "3D Al slab impact, ~1e5 particles"
dimension = 3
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
shape = {{ box = {{ min = [{f0:e}, {m:e}, {m:e}], max = [0.0, {w:e}, {w:e}] }} }}
spacing = {dx:e}
velocity = [1000.0, 0.0, 0.0]
[[bodies]]
name = "target"
material = "al"
shape = {{ box = {{ min = [0.0, {m:e}, {m:e}], max = [{t1:e}, {w:e}, {w:e}] }} }}
spacing = {dx:e}
"#,
        f0 = -10.0 * dx,
        t1 = 36.0 * dx,
        m = -w,
    )
}

fn measure<const D: usize>(text: &str, steps: u64, threads: usize) -> (usize, f64, f64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let loaded = parse(text, None).unwrap();
        let mut sim = Simulation::<D>::new(&loaded).unwrap();
        // Warm up (caches, allocator), then time.
        for _ in 0..3 {
            let dt = sim.dt_stable;
            sim.advance(dt).unwrap();
        }
        let t0 = Instant::now();
        for _ in 0..steps {
            let dt = sim.dt_stable;
            sim.advance(dt).unwrap();
        }
        let wall = t0.elapsed().as_secs_f64();
        let pss = sim.len() as f64 * steps as f64 / wall;
        (sim.len(), pss, pss * sim.sph.mean_neighbours())
    })
}

fn main() {
    // `cargo bench` passes --bench; a filter argument selects a case.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    type Case = Box<dyn Fn(usize) -> (usize, f64, f64)>;
    let cases: Vec<(&str, Case)> = vec![
        ("plate-1d (V1)", Box::new(|t| measure::<1>(&v1(), 2000, t))),
        ("slab-3d", Box::new(|t| measure::<3>(&cube_3d(), 20, t))),
    ];
    println!(
        "{:<16} {:>10} {:>8} {:>22} {:>26}",
        "case", "particles", "threads", "particle-steps/s", "pair interactions/s"
    );
    for (name, f) in &cases {
        if filter.as_deref().is_some_and(|s| !name.contains(s)) {
            continue;
        }
        let mut base = 0.0;
        for threads in [1, 2] {
            let (n, pss, pairs) = f(threads);
            if threads == 1 {
                base = pss;
            }
            println!(
                "{name:<16} {n:>10} {threads:>8} {pss:>22.3e} {pairs:>26.3e}   (x{:.2})",
                pss / base
            );
        }
    }
}
