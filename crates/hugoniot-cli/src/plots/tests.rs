use super::*;

fn big_png(path: &Path) {
    let len = std::fs::metadata(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .len();
    assert!(len > 10_000, "{}: only {len} bytes", path.display());
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn embedded_font_is_a_valid_ttf() {
    assert!(
        plotters::style::register_font("hugoniot-test", FontStyle::Normal, DEJAVU_SANS).is_ok()
    );
}

#[test]
fn units_are_engineering() {
    assert_eq!(unit_for("pressure", 8.0e9), ("GPa", 1e-9));
    assert_eq!(unit_for("target.pressure", 5.0e7), ("MPa", 1e-6));
    assert_eq!(unit_for("stress_xx", 2.0e9).0, "GPa");
    assert_eq!(unit_for("von_mises", 2.0e9).0, "GPa");
    assert_eq!(unit_for("max_pressure", 2.0e9).0, "GPa");
    assert_eq!(unit_for("time", 8e-6), ("us", 1e6));
    assert_eq!(unit_for("time", 2e-3), ("ms", 1e3));
    assert_eq!(unit_for("x", 0.05), ("mm", 1e3));
    assert_eq!(unit_for("free_surface.velocity_x", 500.0).0, "m/s");
    assert_eq!(unit_for("density", 3000.0).0, "kg/m^3");
    assert_eq!(unit_for("kinetic_energy", 100.0).0, "J");
    assert_eq!(unit_for("kinetic_energy", 7e6).0, "MJ");
    assert_eq!(unit_for("plastic_strain", 0.1).0, "");
    assert_eq!(unit_for("temperature", 300.0).0, "K");
    assert_eq!(fmt_sig(8.3508, 4), "8.351");
    assert_eq!(fmt_sig(1000.0, 4), "1000");
    assert_eq!(fmt_sig(425.71, 4), "425.7");
    let f = tick_formatter(0.0, 8.0);
    assert_eq!(f(&2.0), "2");
    let f = tick_formatter(-1e-4, 1e-4);
    assert!(!f(&5e-5).contains('e'));
}

#[test]
fn draws_every_chart_type() {
    let dir = tempfile::tempdir().unwrap();
    // PLOTS_KEEP=DIR keeps the PNGs there to look at.
    let keep = std::env::var("PLOTS_KEEP").ok().map(PathBuf::from);
    let d = keep.as_deref().unwrap_or(dir.path());
    std::fs::create_dir_all(d).unwrap();

    let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    let s1 = Series::new("sin", t.clone(), t.iter().map(|x| x.sin()).collect());
    let mut y2: Vec<f64> = t.iter().map(|x| 0.5 * x.cos()).collect();
    y2[10] = f64::NAN;
    let s2 = Series::new("cos / 2", t.clone(), y2);
    let p = d.join("line.png");
    line_chart(
        &p,
        "Line chart",
        "time (us)",
        "pressure (GPa)",
        &[s1, s2, Series::default()],
        &[("analytic".into(), 0.8)],
    )
    .unwrap();
    big_png(&p);

    // 2D particle map: a disc with a signed field, and a sequential one.
    let mut pts = Vec::new();
    let mut vals = Vec::new();
    for i in -40..=40 {
        for j in -40..=40 {
            let (x, y) = (i as f64 * 1e-4, j as f64 * 1e-4);
            if x * x + y * y < 4e-3 * 4e-3 {
                pts.push([x + 0.01, y, 0.0]);
                vals.push(2e9 * (x * 800.0).sin());
            }
        }
    }
    let p = d.join("map.png");
    particle_map(&p, "pressure, t = 1.000 us", &pts, &vals, "pressure").unwrap();
    big_png(&p);
    let dens: Vec<f64> = vals.iter().map(|v| 2700.0 + v * 1e-7).collect();
    let p = d.join("map_density.png");
    particle_map(&p, "density, t = 1.000 us", &pts, &dens, "density").unwrap();
    big_png(&p);

    // 1D particle map: a line plot.
    let pts1: Vec<[f64; 3]> = (0..500).map(|i| [i as f64 * 1e-4, 0.0, 0.0]).collect();
    let v1: Vec<f64> = (0..500).map(|i| if i < 200 { 8e9 } else { 0.0 }).collect();
    let p = d.join("map1d.png");
    particle_map(&p, "pressure, t = 2.000 us", &pts1, &v1, "pressure").unwrap();
    big_png(&p);

    // x-t diagram of a right-running shock and a reflected tension.
    let x: Vec<f64> = (0..300).map(|i| i as f64 * 1e-4).collect();
    let tt: Vec<f64> = (0..40).map(|k| k as f64 * 1e-7).collect();
    let vals: Vec<Vec<f64>> = tt
        .iter()
        .map(|&t| {
            x.iter()
                .map(|&x| {
                    if x < 6000.0 * t {
                        8e9
                    } else if x > 0.03 - 3000.0 * t {
                        -2e9
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let shock = Series::new("Us = 6 km/s", vec![0.0, 24.0], vec![0.0, 4.0]);
    let p = d.join("xt.png");
    xt_diagram(&p, "x-t", &x, &tt, &vals, "pressure", &[shock]).unwrap();
    big_png(&p);
}

#[test]
fn plot_run_skips_missing_files_and_reads_csvs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    assert!(plot_run(d, &[]).unwrap().is_empty());

    let mut h = String::from(
        "time,dt,kinetic_energy,internal_energy,elastic_energy,contact_work,total_energy,energy_error,max_pressure,min_pressure,momentum_x\n",
    );
    let mut pr = String::from("time,a.pressure,a.velocity_x\n");
    for i in 0..100 {
        let t = i as f64 * 1e-8;
        let ke = 1e6 - 1e3 * i as f64;
        let ie = 1e3 * i as f64;
        h.push_str(&format!(
            "{t},1e-9,{ke},{ie},0,0,{},{},{},{},1\n",
            ke + ie,
            1e-6 * i as f64,
            8e9,
            -1e9 * (i as f64 / 100.0)
        ));
        pr.push_str(&format!("{t},{},{}\n", 8e9 * (i > 20) as u8 as f64, 500.0));
    }
    std::fs::write(d.join("history.csv"), h).unwrap();
    std::fs::write(d.join("probes.csv"), pr).unwrap();
    std::fs::create_dir_all(d.join("profiles")).unwrap();
    let mut prof = String::from("time,s,x,pressure\n");
    for k in 0..5 {
        for i in 0..50 {
            let x = i as f64 * 1e-4;
            let p = if x < 1e-3 * k as f64 { 8e9 } else { 0.0 };
            prof.push_str(&format!("{},{x},{x},{p}\n", k as f64 * 1e-6));
        }
    }
    std::fs::write(d.join("profiles/axis.csv"), prof).unwrap();

    let files = plot_run(d, &[("a.pressure: Rankine-Hugoniot".into(), 8.35e9)]).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "energy.png",
        "energy_error.png",
        "pressure_extremes.png",
        "probe_a.png",
        "probe_a_velocity.png",
        "profile_axis_pressure.png",
        "xt_axis.png",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {names:?}"
        );
    }
    for f in &files {
        big_png(f);
    }
}

/// Visual check on a real run: `DIR=/tmp/out cargo test -p hugoniot-cli plots -- --ignored`.
#[test]
#[ignore]
fn plot_run_on_dir() {
    let Ok(dir) = std::env::var("DIR") else {
        return;
    };
    let analytic = vec![
        (
            "target_10mm.pressure: Rankine-Hugoniot".to_string(),
            8.3508e9,
        ),
        ("free_surface.velocity_x: v_fs = 2 u".to_string(), 1000.0),
    ];
    let files = plot_run(Path::new(&dir), &analytic).unwrap();
    for f in &files {
        println!("{}", f.display());
    }
}

/// A wall whose run reached its steady window gets the steady phase on its own chart, with
/// the window's mean and the means of its first and last thirds; a wall that did not (no
/// window in the summary) gets only the full history.
#[test]
fn a_wall_with_a_steady_window_gets_the_steady_chart() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("walls")).unwrap();
    let mut csv = String::from("time_s,centre_pressure_Pa,centre_node_pressure_Pa\n");
    for i in 0..=700 {
        let t = i as f64 * 1e-6;
        // A shock, then a pressure falling through the window.
        let p = if i < 5 { 180e6 } else { 6e6 - 2e6 * t / 0.7e-3 };
        csv.push_str(&format!("{t},{p},{}\n", 0.95 * p));
    }
    std::fs::write(d.join("walls/plate.csv"), &csv).unwrap();
    let names = |files: Vec<PathBuf>| -> Vec<String> {
        files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect()
    };
    let before = names(plot_run(d, &[]).unwrap());
    assert!(
        before.contains(&"wall_plate_centre.png".to_string()),
        "{before:?}"
    );
    assert!(
        !before.iter().any(|n| n.ends_with("_steady.png")),
        "{before:?}"
    );
    let summary = r#"{"metrics": {
        "wall.plate.steady_pressure": 5.05e6,
        "wall.plate.steady_window_start": 3.333e-4,
        "wall.plate.steady_window_end": 6.667e-4,
        "wall.plate.steady_pressure_wilbeck": 5.2e6,
        "wall.plate.steady_first_third": 5.7e6,
        "wall.plate.steady_last_third": 4.4e6,
        "wall.plate.steady_drift": -0.25}}"#;
    std::fs::write(d.join("summary.json"), summary).unwrap();
    let files = plot_run(d, &[]).unwrap();
    let after = names(files.clone());
    assert!(
        after.contains(&"wall_plate_steady.png".to_string()),
        "{after:?}"
    );
    for f in &files {
        big_png(f);
    }
}
