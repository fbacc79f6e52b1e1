//! Strength in 1D (uniaxial strain): elastic waves at C_L, and the flyer-plate free surface.

use crate::common::*;
use hugoniot::diagnostics::shock::measure_right_running;
use hugoniot::simulation::Simulation;

/// Al 2024 with `strength`, a symmetric 1D impact at `v`.
fn impact(strength: &str, v: f64, dx: f64, end: f64) -> String {
    format!(
        r#"
title = "1D impact with strength"
dimension = 1
[time]
end = {end:e}
[sph]
variable_h = true
gradient_correction = true
[materials.al]
density = 2785.0
eos = {{ model = "mie_gruneisen", c0 = 5328.0, s = 1.338, gamma0 = 2.0 }}
strength = {strength}
[[bodies]]
name = "flyer"
material = "al"
shape = {{ box = {{ min = [-5.0e-3], max = [0.0] }} }}
spacing = {dx:e}
velocity = [{v:e}]
[[bodies]]
name = "target"
material = "al"
shape = {{ box = {{ min = [0.0], max = [20.0e-3] }} }}
spacing = {dx:e}
"#
    )
}

/// (x, -sigma_xx, v) of the target's particles: compression positive.
fn longitudinal<const D: usize>(sim: &Simulation<D>, body: u16) -> Vec<(f64, f64, f64)> {
    let p = &sim.sph.particles;
    (0..p.len())
        .filter(|&i| p.body[i] == body)
        .map(|i| (p.x[i][0], p.pressure[i] - p.stress_dev[i][0], p.v[i][0]))
        .collect()
}

#[test]
fn elastic_wave_carries_rho_c_l_u_at_c_l() {
    let (g, rho0, c0): (f64, f64, f64) = (27.6e9, 2785.0, 5328.0);
    let c_l = ((rho0 * c0 * c0 + 4.0 / 3.0 * g) / rho0).sqrt();
    let dx = 2.5e-5;
    let end = 2e-6;
    let text = impact(
        &format!("{{ model = \"elastic\", shear_modulus = {g:e} }}"),
        10.0,
        dx,
        end,
    );
    let mut sim = Simulation::<1>::new(&load(&text)).unwrap();
    advance_to(&mut sim, end);
    // An elastic wave does not steepen into a shock: its front spreads (about 1.5 mm after
    // 13 mm of travel here), so the plateau is read 1.5 mm behind the front.
    let s = measure_right_running(&longitudinal(&sim, 1), 1.5e-3, 3e-3).unwrap();
    let sigma_ref = rho0 * c_l * 5.0;
    let es = s.pressure / sigma_ref - 1.0;
    let ec = s.front / (c_l * end) - 1.0;
    println!(
        "elastic 10 m/s: sigma_xx {:.4} MPa vs rho0 C_L u = {:.4} MPa ({:+.3}%), front at {:.1} m/s vs C_L = {:.1} ({:+.3}%), u = {:.4} m/s",
        s.pressure / 1e6,
        sigma_ref / 1e6,
        es * 100.0,
        s.front / end,
        c_l,
        ec * 100.0,
        s.velocity
    );
    assert!(
        es.abs() < 5e-3,
        "longitudinal stress off by {:+.3}%",
        es * 100.0
    );
    assert!(ec.abs() < 1e-2, "wave speed off by {:+.3}%", ec * 100.0);
}

/// V4 (seed 001): the shipped example as it is. The free-surface trace gives the HEL
/// (sigma_HEL = rho0 C_L v_HEL / 2) within 2% of Y (K + 4G/3)/(2G), and the late plateau
/// within 1% of the analytic free-surface velocity after an elastic-plastic release.
#[test]
fn v4_free_surface_gives_the_hel_and_the_release_plateau() {
    use hugoniot::analytic::elastic_plastic::{impedance_match_elastic_plastic, ElasticPlastic};
    use hugoniot::material::library::lookup;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/flyer_plate_wsa.toml"
    );
    let loaded = hugoniot::scenario::load(std::path::Path::new(path)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = hugoniot::run::RunOptions {
        output: Some(dir.path().to_path_buf()),
        ..Default::default()
    };
    let s = hugoniot::run::run(&loaded, &opts, &mut |_| {}).unwrap();
    let wsa = ElasticPlastic::from_material(&lookup("wsa").unwrap()).unwrap();
    let steel = ElasticPlastic::from_material(&lookup("steel_v4").unwrap()).unwrap();
    let m = impedance_match_elastic_plastic(&steel, &wsa, 565.0);
    let v_fs_ref = wsa.free_surface_velocity_after_release(m.interface_velocity);
    let hel = s.metrics["probe.free_surface.hel"];
    let v_fs = s.metrics["probe.free_surface.velocity_x.plateau"];
    let e_hel = hel / wsa.hel() - 1.0;
    let e_fs = v_fs / v_fs_ref - 1.0;
    println!(
        "V4: HEL {:.4} GPa vs {:.4} ({:+.2}%); free-surface plateau {:.2} m/s vs {:.2} ({:+.2}%), {:.2}% below 2u = {:.2} m/s (analytic {:.2}% below); energy error {:.1e}",
        hel / 1e9,
        wsa.hel() / 1e9,
        e_hel * 100.0,
        v_fs,
        v_fs_ref,
        e_fs * 100.0,
        (1.0 - v_fs / (2.0 * m.interface_velocity)) * 100.0,
        2.0 * m.interface_velocity,
        (1.0 - v_fs_ref / (2.0 * m.interface_velocity)) * 100.0,
        s.energy_error
    );
    assert!(e_hel.abs() < 0.02, "HEL off by {:+.2}%", e_hel * 100.0);
    assert!(
        e_fs.abs() < 0.01,
        "free-surface plateau off by {:+.2}%",
        e_fs * 100.0
    );
    assert!(
        s.energy_error.abs() < 1e-3,
        "energy error {:e}",
        s.energy_error
    );
}

/// Seed 001 Fig. 2b: the free-surface traces for m = 0.01, 0.05 and 0.1 in one CSV
/// (written to the test's temporary directory and its path printed); as m shrinks the
/// trace approaches the elastic-perfectly-plastic one.
#[test]
fn rate_sensitivity_traces_approach_the_elastic_perfectly_plastic_one() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let rate_text = std::fs::read_to_string(format!("{root}flyer_plate_wsa_rate.toml")).unwrap();
    let epp_text = std::fs::read_to_string(format!("{root}flyer_plate_wsa.toml")).unwrap();
    let trace = |text: &str| -> Vec<(f64, f64)> {
        let loaded = load(text);
        let dir = tempfile::tempdir().unwrap();
        let opts = hugoniot::run::RunOptions {
            output: Some(dir.path().to_path_buf()),
            ..Default::default()
        };
        hugoniot::run::run(&loaded, &opts, &mut |_| {}).unwrap();
        let csv = std::fs::read_to_string(dir.path().join("probes.csv")).unwrap();
        let mut lines = csv.lines();
        let col = lines
            .next()
            .unwrap()
            .split(',')
            .position(|c| c == "free_surface.velocity_x")
            .unwrap();
        lines
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                (v[0], v[col])
            })
            .collect()
    };
    // On a common time grid (the runs' adaptive steps differ).
    let grid: Vec<f64> = (0..=500).map(|k| k as f64 * 2.0e-6 / 500.0).collect();
    let sample = |tr: &[(f64, f64)]| -> Vec<f64> {
        grid.iter()
            .map(|&t| {
                let k = tr.partition_point(|q| q.0 < t).clamp(1, tr.len() - 1);
                let (a, b) = (tr[k - 1], tr[k]);
                a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0).max(f64::MIN_POSITIVE)
            })
            .collect()
    };
    let epp = sample(&trace(&epp_text));
    let ms = [0.01, 0.05, 0.1];
    let traces: Vec<Vec<f64>> = ms
        .iter()
        .map(|m| {
            sample(&trace(&rate_text.replace(
                "m = 0.05, reference",
                &format!("m = {m}, reference"),
            )))
        })
        .collect();
    let mut csv = String::from("time,v_fs_epp,v_fs_m0.01,v_fs_m0.05,v_fs_m0.1\n");
    for (k, t) in grid.iter().enumerate() {
        csv += &format!(
            "{t:e},{},{},{},{}\n",
            epp[k], traces[0][k], traces[1][k], traces[2][k]
        );
    }
    let path =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("flyer_plate_wsa_rate_traces.csv");
    hugoniot::output::write_atomic(&path, csv.as_bytes()).unwrap();
    let dist: Vec<f64> = traces
        .iter()
        .map(|tr| {
            (tr.iter()
                .zip(&epp)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                / grid.len() as f64)
                .sqrt()
        })
        .collect();
    println!("free-surface traces in {}; RMS distance to the EPP trace: m = 0.01: {:.2} m/s, 0.05: {:.2} m/s, 0.1: {:.2} m/s", path.display(), dist[0], dist[1], dist[2]);
    assert!(dist[0] < dist[1] && dist[1] < dist[2], "{dist:?}");
    assert!(
        dist[0] < 0.3 * dist[2],
        "m = 0.01 should be much closer to EPP than m = 0.1: {dist:?}"
    );
}
