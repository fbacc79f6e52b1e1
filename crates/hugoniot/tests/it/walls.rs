//! Rigid walls, penalty contact and symmetry planes (docs/theory.md sections 9 and 12).
#![allow(clippy::result_large_err)]

use crate::common::*;
use hugoniot::run::{run, RunOptions, RunSummary};

/// A gelatine bar (seed 003's material) at 100 m/s on a rigid wall, in 1D: behind the
/// shock the state is the Hugoniot at u = 100 m/s, p_H = rho0 (c0 + s u) u = 181.688 MPa.
fn bar_1d(spacing: f64, end: f64) -> String {
    format!(
        r#"
title = "1D gelatine bar on a rigid wall"
dimension = 1
[time]
end = {end:e}
cfl = 0.3
output_every = {end:e}
[sph]
kernel = "cubic_spline"
h_factor = 1.2
variable_h = true
viscosity = {{ alpha = 1.0, beta = 1.0, eta = 0.1 }}
gradient_correction = true
[[bodies]]
name = "bar"
material = "gelatine"
shape = {{ box = {{ min = [0.0], max = [20.0e-3] }} }}
spacing = {spacing:e}
velocity = [-100.0]
[[walls]]
name = "wall"
point = [0.0]
normal = [1.0]
[[probes]]
name = "at_5mm"
at = [5.0e-3]
fields = ["pressure", "velocity"]
[output]
directory = "unused"
"#
    )
}

fn run_in(text: &str, dir: &std::path::Path) -> RunSummary {
    let loaded = load(text);
    let opts = RunOptions {
        output: Some(dir.to_path_buf()),
        ..Default::default()
    };
    run(&loaded, &opts, &mut |_| {}).unwrap()
}

fn last_row(csv: &str) -> Vec<f64> {
    csv.lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn bar_on_a_rigid_wall_reaches_the_hugoniot_state() {
    let dir = tempfile::tempdir().unwrap();
    let s = run_in(&bar_1d(4e-5, 8e-6), dir.path());
    let p_h = 1040.0 * (1570.0 + 1.77 * 100.0) * 100.0;
    let m = &s.metrics;
    let plateau = m["probe.at_5mm.pressure.plateau"];
    let u = m["probe.at_5mm.velocity_x.plateau"];
    let wall = last_row(&std::fs::read_to_string(dir.path().join("walls/wall.csv")).unwrap());
    println!(
        "p_H {:.3} MPa: plateau {:.3} MPa ({:+.3}%), wall force {:.3} MPa ({:+.3}%), u {u:.4} m/s, energy error {:.2e}",
        p_h / 1e6,
        plateau / 1e6,
        100.0 * (plateau / p_h - 1.0),
        wall[1] / 1e6,
        100.0 * (wall[1] / p_h - 1.0),
        s.energy_error
    );
    assert!((m["wall.wall.p_h"] / p_h - 1.0).abs() < 1e-12);
    assert!((plateau / p_h - 1.0).abs() < 1e-3, "plateau {plateau}");
    // The longest velocity plateau is the bar still in flight ahead of the shock.
    assert!((u + 100.0).abs() < 0.1, "{u}");
    // The wall carries the whole Hugoniot pressure (1D: force per unit area).
    assert!((wall[1] / p_h - 1.0).abs() < 1e-3, "wall force {}", wall[1]);
    assert!((wall[4] - wall[1]).abs() < 1e-6 * p_h, "1D gauge = force");
    // Energy is conserved with the energy given to the wall counted.
    assert!(
        s.energy_error.abs() < 1e-3,
        "energy error {}",
        s.energy_error
    );
}

#[test]
fn mirror_wall_puts_the_particle_at_the_wall_on_the_hugoniot() {
    // Penalty contact leaves the particle touching the wall with a one-sided kernel: with
    // the gradient correction its pressure sits far below p_H. A mirror wall completes its
    // neighbourhood.
    let p_h = 1040.0 * (1570.0 + 1.77 * 100.0) * 100.0;
    let with = |model: &str| {
        let dir = tempfile::tempdir().unwrap();
        let text = bar_1d(4e-5, 6e-6)
            .replace("normal = [1.0]\n", &format!("normal = [1.0]\ncontact = {{ model = \"{model}\" }}\n"))
            .replace(
                "[[probes]]\nname = \"at_5mm\"",
                "[[probes]]\nname = \"front\"\nat = [2.0e-5]\nfields = [\"pressure\"]\n\n[[probes]]\nname = \"at_5mm\"",
            );
        let s = run_in(&text, dir.path());
        let wall = last_row(&std::fs::read_to_string(dir.path().join("walls/wall.csv")).unwrap());
        (
            s.metrics["probe.front.pressure.plateau"],
            wall[1],
            s.energy_error,
        )
    };
    let (front_m, wall_m, err_m) = with("mirror");
    let (front_p, _, _) = with("penalty");
    println!(
        "particle at the wall: mirror {:+.3}%, penalty {:+.3}% of p_H; mirror wall force {:+.4}%, energy error {err_m:.1e}",
        100.0 * (front_m / p_h - 1.0),
        100.0 * (front_p / p_h - 1.0),
        100.0 * (wall_m / p_h - 1.0)
    );
    assert!((front_m / p_h - 1.0).abs() < 5e-3, "mirror front {front_m}");
    assert!(
        (front_p / p_h - 1.0).abs() > 0.1,
        "penalty front {front_p}: the test's premise"
    );
    assert!(
        (wall_m / p_h - 1.0).abs() < 1e-3,
        "mirror wall force {wall_m}"
    );
    assert!(err_m.abs() < 1e-4, "energy error {err_m}");
}

#[test]
fn repulsive_wall_stops_the_bar_on_the_hugoniot_state() {
    let dir = tempfile::tempdir().unwrap();
    let text = bar_1d(4e-5, 6e-6).replace(
        "normal = [1.0]\n",
        "normal = [1.0]\ncontact = { model = \"repulsive\", stiffness = 0.1 }\n",
    );
    let s = run_in(&text, dir.path());
    let p_h = 1040.0 * (1570.0 + 1.77 * 100.0) * 100.0;
    let plateau = s.metrics["probe.at_5mm.pressure.plateau"];
    let wall = last_row(&std::fs::read_to_string(dir.path().join("walls/wall.csv")).unwrap());
    println!(
        "repulsive: plateau {:+.3}%, wall force {:+.3}% of p_H, energy error {:.1e}",
        100.0 * (plateau / p_h - 1.0),
        100.0 * (wall[1] / p_h - 1.0),
        s.energy_error
    );
    assert!((plateau / p_h - 1.0).abs() < 2e-3, "plateau {plateau}");
    assert!((wall[1] / p_h - 1.0).abs() < 2e-3, "wall force {}", wall[1]);
    assert!(
        s.energy_error.abs() < 1e-3,
        "energy error {}",
        s.energy_error
    );
}

#[test]
fn wall_impulse_equals_the_bar_momentum_change() {
    let dir = tempfile::tempdir().unwrap();
    run_in(&bar_1d(1e-4, 6e-6), dir.path());
    let hist = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    let header: Vec<&str> = hist.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "momentum_x").unwrap();
    let first: Vec<f64> = hist
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let last = last_row(&hist);
    let dmom = last[col] - first[col];
    let wall = last_row(&std::fs::read_to_string(dir.path().join("walls/wall.csv")).unwrap());
    println!(
        "momentum change {dmom:.6} N s/m^2, wall impulse {:.6}",
        wall[3]
    );
    assert!(dmom > 0.0);
    assert!(
        (wall[3] / dmom - 1.0).abs() < 1e-6,
        "impulse {} vs {dmom}",
        wall[3]
    );
}

/// A 12 x 12 x 20 mm gelatine prism on a rigid plate at 100 m/s, coarse (1 mm).
fn prism(quarter: bool) -> String {
    let planes = if quarter {
        "[[symmetry_planes]]\npoint = [0.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\n\n[[symmetry_planes]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\n"
    } else {
        ""
    };
    format!(
        r#"
title = "prism"
dimension = 3
[time]
end = 6.0e-6
cfl = 0.3
output_every = 2.0e-6
[sph]
kernel = "cubic_spline"
h_factor = 1.2
variable_h = true
viscosity = {{ alpha = 0.2, beta = 0.2, eta = 0.1 }}
[[bodies]]
name = "bird"
material = "gelatine"
shape = {{ box = {{ min = [-6.0e-3, -6.0e-3, 0.0], max = [6.0e-3, 6.0e-3, 20.0e-3] }} }}
spacing = 1.0e-3
velocity = [0.0, 0.0, -100.0]
[[walls]]
name = "plate"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
extent = [16.0e-3, 16.0e-3]
gauge_cell = 2.0e-3
{planes}
[[probes]]
name = "front"
at = [5.0e-4, 5.0e-4, 5.0e-4]
fields = ["pressure"]
[output]
directory = "unused"
"#
    )
}

/// The gauge reports the part of a mirror wall's contact pressure that is the artificial
/// viscosity of the particle-image pairs: at first contact the particles are stopped by it
/// as much as by their pressure; once the shocked bar rests on the wall it is gone.
#[test]
fn the_gauge_separates_the_viscous_part_of_a_mirror_wall() {
    let p_h = 1040.0 * (1570.0 + 1.77 * 100.0) * 100.0;
    let dir = tempfile::tempdir().unwrap();
    let text = bar_1d(4e-5, 6e-6).replace(
        "normal = [1.0]\n",
        "normal = [1.0]\ncontact = { model = \"mirror\" }\n",
    );
    run_in(&text, dir.path());
    let csv = std::fs::read_to_string(dir.path().join("walls/wall.csv")).unwrap();
    let total = column(&csv, "centre_pressure_Pa");
    let viscous = column(&csv, "centre_viscous_pressure_Pa");
    let first = total.iter().position(|p| *p > 0.0).unwrap();
    println!(
        "first contact: {:.3e} Pa of which viscous {:.3e}; end: {:.4e} of which viscous {:.2e}",
        total[first],
        viscous[first],
        total.last().unwrap(),
        viscous.last().unwrap()
    );
    assert!(
        viscous[first] > 0.1 * total[first] && viscous[first] <= total[first],
        "first contact: {} of {}",
        viscous[first],
        total[first]
    );
    assert!(
        (total.last().unwrap() / p_h - 1.0).abs() < 2e-3,
        "wall {}",
        total.last().unwrap()
    );
    assert!(
        viscous.last().unwrap().abs() < 1e-3 * p_h,
        "viscous part at rest {}",
        viscous.last().unwrap()
    );
    // In 1D the wall is a point: the centre node reads what the centre cell reads.
    let node = column(&csv, "centre_node_pressure_Pa");
    let node_viscous = column(&csv, "centre_node_viscous_pressure_Pa");
    assert_eq!(node, total);
    assert_eq!(node_viscous, viscous);
}

/// The largest |a_k - b_k|.
fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(c).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn quarter_model_gives_the_full_model_answer() {
    let (dq, df) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let q = run_in(&prism(true), dq.path());
    let f = run_in(&prism(false), df.path());
    assert_eq!(4 * q.particles, f.particles);
    let read =
        |d: &tempfile::TempDir| std::fs::read_to_string(d.path().join("walls/plate.csv")).unwrap();
    let (wq, wf) = (read(&dq), read(&df));
    let (cq, cf) = (
        column(&wq, "centre_pressure_Pa"),
        column(&wf, "centre_pressure_Pa"),
    );
    let (tq, tf) = (column(&wq, "time_s"), column(&wf, "time_s"));
    assert_eq!(tq.len(), tf.len(), "both take the same steps");
    let p_h = 181.688e6;
    let worst = largest_difference(&cq, &cf);
    let (fq, ff) = (
        column(&wq, "force_normal_full_N"),
        column(&wf, "force_normal_N"),
    );
    let worst_force = largest_difference(&fq, &ff);
    let peak_force = ff.iter().cloned().fold(0.0, f64::max);
    println!(
        "centre cell: largest difference {:.4} MPa ({:.4}% of p_H); full force: {:.4}% of its peak",
        worst / 1e6,
        100.0 * worst / p_h,
        100.0 * worst_force / peak_force
    );
    assert!(
        cf.iter().cloned().fold(0.0, f64::max) > 0.5 * p_h,
        "the wall sees the shock"
    );
    assert!(worst < 0.01 * p_h);
    assert!(worst_force < 0.01 * peak_force);
    // The centre node (seed 003's reading) likewise, from the images across both planes.
    let (nq, nf) = (
        column(&wq, "centre_node_pressure_Pa"),
        column(&wf, "centre_node_pressure_Pa"),
    );
    let worst_node = largest_difference(&nq, &nf);
    assert!(
        nf.iter().cloned().fold(0.0, f64::max) > 0.5 * p_h,
        "the node sees the shock"
    );
    assert!(
        worst_node < 0.01 * p_h,
        "centre node: {worst_node} Pa apart"
    );
    let (pq, pf) = (
        column(
            &std::fs::read_to_string(dq.path().join("probes.csv")).unwrap(),
            "front.pressure",
        ),
        column(
            &std::fs::read_to_string(df.path().join("probes.csv")).unwrap(),
            "front.pressure",
        ),
    );
    let worst_probe = largest_difference(&pq, &pf);
    println!(
        "front particle: largest difference {:.4}% of p_H",
        100.0 * worst_probe / p_h
    );
    assert!(worst_probe < 0.01 * p_h);
}

#[test]
fn a_body_behind_a_wall_is_refused() {
    let text = bar_1d(1e-4, 1e-6).replace("point = [0.0]", "point = [5.0e-3]");
    let err = hugoniot::scenario::parse(&text, None)
        .and_then(|l| hugoniot::simulation::Simulation::<1>::new(&l).map(|_| ()))
        .unwrap_err();
    assert_eq!(err.key, "walls[0].point");
    assert!(
        err.message.contains("behind wall `wall`"),
        "{}",
        err.message
    );
}

/// A quarter model of a hemispherical-ended gelatine bird (radius and length in m) at
/// 100 m/s on a mirror wall at z = 0, with the symmetry planes x = 0 and y = 0. `materials`
/// is TOML put before the body (a `[materials.gelatine]` override, or nothing).
fn quarter_bird(
    title: &str,
    end: f64,
    output_every: f64,
    materials: &str,
    (radius, length, spacing): (f64, f64, f64),
    gauge_cell: f64,
) -> String {
    format!(
        r#"
title = "{title}"
dimension = 3
[time]
end = {end:e}
cfl = 0.3
output_every = {output_every:e}
[sph]
kernel = "cubic_spline"
h_factor = 1.2
variable_h = true
viscosity = {{ alpha = 0.5, beta = 1.0, eta = 0.1 }}
{materials}
[[bodies]]
name = "bird"
material = "gelatine"
shape = {{ capsule = {{ base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = {radius:e}, length = {length:e} }} }}
lattice_origin = [0.0, 0.0, 0.0]
spacing = {spacing:e}
velocity = [0.0, 0.0, -100.0]
[[walls]]
name = "wall"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
contact = {{ model = "mirror" }}
gauge_cell = {gauge_cell:e}
[[symmetry_planes]]
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[symmetry_planes]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[output]
directory = "unused"
"#
    )
}

/// A bird (a hemispherical-ended gelatine cylinder, d 50 mm) splashing on a mirror wall
/// for 100 us, coarse (2 mm): the ghosts are the exact mirror of the particles near the
/// wall, so energy stays conserved through the splash. (With ghosts for the compressed
/// particles only, this case gained 70% of its kinetic energy by 120 us and blew up.)
#[test]
fn a_splashing_bird_on_a_mirror_wall_conserves_energy() {
    let text = quarter_bird(
        "splash",
        1.0e-4,
        5.0e-5,
        "",
        (25.0e-3, 100.0e-3, 2.0e-3),
        8.0e-3,
    );
    let dir = tempfile::tempdir().unwrap();
    let s = run_in(&text, dir.path());
    let hist = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    let errs = column(&hist, "energy_error");
    let worst = errs.iter().map(|e| e.abs()).fold(0.0, f64::max);
    println!(
        "{} particles, {} steps, worst energy error {worst:.2e}",
        s.particles, s.steps
    );
    assert!(worst < 1e-3, "energy error {worst}");
    assert!(s.max_pressure < 1e9, "max pressure {}", s.max_pressure);
}

/// A 2D gelatine block hitting a wall obliquely (100 m/s in, 20 m/s along it) with Coulomb
/// friction: the tangential impulse opposes the sliding and is at most mu times the normal
/// impulse, the block loses tangential momentum by exactly that impulse, and the energy the
/// friction takes is in `contact_work`: the energy balance with friction is the one without
/// (the SPH drift of this coarse 2D impact, about 2.5e-3 of the kinetic energy, is the same).
#[test]
fn coulomb_friction_opposes_sliding_and_the_energy_balance_holds() {
    for model in ["penalty", "mirror"] {
        let run = |mu: f64| {
            let text = format!(
                r#"
title = "oblique block"
dimension = 2
[time]
end = 3.0e-6
cfl = 0.3
output_every = 3.0e-6
[sph]
kernel = "cubic_spline"
h_factor = 1.2
variable_h = true
viscosity = {{ alpha = 1.0, beta = 1.0, eta = 0.1 }}
[[bodies]]
name = "block"
material = "gelatine"
shape = {{ box = {{ min = [-2.0e-3, 0.0], max = [2.0e-3, 2.0e-3] }} }}
spacing = 1.0e-4
velocity = [20.0, -100.0]
[[walls]]
name = "floor"
point = [0.0, 0.0]
normal = [0.0, 1.0]
contact = {{ model = "{model}" }}
friction = {mu:?}
[output]
directory = "unused"
"#
            );
            let loaded = load(&text);
            let mut sim = hugoniot::simulation::Simulation::<2>::new(&loaded).unwrap();
            let p0 = hugoniot::diagnostics::momentum(&sim.sph.particles);
            let e0 = sim.energies();
            advance_to(&mut sim, 3.0e-6);
            let p1 = hugoniot::diagnostics::momentum(&sim.sph.particles);
            let e1 = sim.energies();
            let err = (e1.total() - e0.total()) / e0.kinetic;
            (
                sim.contact.impulse[0].clone(),
                p0,
                p1,
                e1.contact_work / e0.kinetic,
                err,
            )
        };
        let (j, p0, p1, work, err) = run(0.3);
        let (_, _, _, work0, err0) = run(0.0);
        println!(
            "{model}: impulse (t, n) = ({:.4e}, {:.4e}), ratio {:.4}; tangential momentum {:.4e} -> {:.4e}; contact work / KE {work:.3e} (frictionless {work0:.1e}), energy error {err:.2e} (frictionless {err0:.2e})",
            j[0], j[1], -j[0] / j[1], p0[0], p1[0]
        );
        assert!(j[1] > 0.0, "the wall pushes");
        assert!(j[0] < 0.0, "friction opposes the sliding");
        assert!(-j[0] <= 0.3 * j[1] * (1.0 + 1e-9), "Coulomb bound");
        assert!(
            p1[0] < 0.95 * p0[0],
            "friction acts: {} -> {}",
            p0[0],
            p1[0]
        );
        assert!(
            ((p1[0] - p0[0]) / j[0] - 1.0).abs() < 1e-9,
            "momentum: {} vs {}",
            p1[0] - p0[0],
            j[0]
        );
        assert!(
            work > 10.0 * work0.abs(),
            "friction takes energy: {work} vs {work0}"
        );
        assert!(
            (err - err0).abs() < 0.05 * work,
            "friction energy not accounted: {err} vs {err0}"
        );
    }
}

/// The mean of a sampled signal over [a, b] by trapezoids, the window's ends interpolated
/// (the test's own, to check the summary's).
fn trapezoid_mean(t: &[f64], y: &[f64], a: f64, b: f64) -> f64 {
    let at = |x: f64| {
        let k = t.iter().position(|&v| v >= x).unwrap().max(1);
        y[k - 1] + (x - t[k - 1]) / (t[k] - t[k - 1]) * (y[k] - y[k - 1])
    };
    let mut pts = vec![(a, at(a))];
    pts.extend(
        t.iter()
            .zip(y)
            .filter(|(&s, _)| s > a && s < b)
            .map(|(&s, &v)| (s, v)),
    );
    pts.push((b, at(b)));
    let area: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    area / (b - a)
}

/// A small hemispherical-ended bird (d 12 mm, l 24 mm, coarse) run past 2T/3: the summary
/// says how steady its centre cell is over [T/3, 2T/3] (the means of the window's first and
/// last thirds, and their difference over the window's mean), read from walls/wall.csv.
#[test]
fn the_summary_says_how_steady_the_window_is() {
    let text = quarter_bird(
        "small bird past its steady window",
        1.7e-4,
        1.7e-4,
        "[materials.gelatine]\nfailure = { model = \"pressure_cutoff\", min_pressure = -1.0e6 }",
        (6.0e-3, 24.0e-3, 1.0e-3),
        4.0e-3,
    );
    let dir = tempfile::tempdir().unwrap();
    let s = run_in(&text, dir.path());
    let m = &s.metrics;
    let (a, b) = (
        m["wall.wall.steady_window_start"],
        m["wall.wall.steady_window_end"],
    );
    // T = l / v = 0.24 ms.
    assert!(
        (a - 0.08e-3).abs() < 1e-12 && (b - 0.16e-3).abs() < 1e-12,
        "[{a}, {b}]"
    );
    let csv = std::fs::read_to_string(dir.path().join("walls/wall.csv")).unwrap();
    let (t, p) = (column(&csv, "time_s"), column(&csv, "centre_pressure_Pa"));
    let third = (b - a) / 3.0;
    let mean = trapezoid_mean(&t, &p, a, b);
    let first = trapezoid_mean(&t, &p, a, a + third);
    let last = trapezoid_mean(&t, &p, b - third, b);
    let drift = m["wall.wall.steady_drift"];
    println!(
        "{} particles, {} steps: window mean {:.3} MPa, thirds {:.3} and {:.3} MPa, drift {drift:+.3}",
        s.particles,
        s.steps,
        mean / 1e6,
        first / 1e6,
        last / 1e6
    );
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs().max(1.0);
    assert!(close(m["wall.wall.steady_pressure"], mean), "mean {mean}");
    assert!(
        close(m["wall.wall.steady_first_third"], first),
        "first {first}"
    );
    assert!(close(m["wall.wall.steady_last_third"], last), "last {last}");
    assert!(close(drift, (last - first) / mean), "drift {drift}");
    // The bird is in contact over the whole window, so each third reads a real pressure.
    assert!(
        first > 0.0 && last > 0.0 && mean > 1e6,
        "{first} {last} {mean}"
    );
}
