//! A whole run through `run::run`: probe plateaus in the summary, point probes against
//! particle probes, and the files a run writes.

use crate::common::*;
use hugoniot::run::{run, RunOptions};

#[test]
fn v1_run_reports_probe_plateaus_and_point_probes_agree() {
    let dir = tempfile::tempdir().unwrap();
    let text = v1_text(5e-5, 3e-6).replace(
        "[[probes]]\nname = \"free_surface\"",
        "[[probes]]\nname = \"fixed_10mm\"\nat = [10.0e-3]\nfollow = \"point\"\nfields = [\"pressure\", \"velocity\"]\n\n[[probes]]\nname = \"free_surface\"",
    );
    let loaded = load(&text);
    let opts = RunOptions {
        output: Some(dir.path().to_path_buf()),
        ..Default::default()
    };
    let s = run(&loaded, &opts, &mut |_| {}).unwrap();
    let m = &s.metrics;
    let p_particle = m["probe.target_10mm.pressure.plateau"];
    let p_point = m["probe.fixed_10mm.pressure.plateau"];
    let u_particle = m["probe.target_10mm.velocity_x.plateau"];
    println!(
        "plateaus at 10 mm: particle probe {:.5} GPa, point probe {:.5} GPa, u {:.3} m/s",
        p_particle / 1e9,
        p_point / 1e9,
        u_particle
    );
    // The probe's plateau is the Rankine-Hugoniot state (8.3508 GPa, 500 m/s).
    assert!((p_particle / 8.3508e9 - 1.0).abs() < 1e-3);
    assert!((u_particle / 500.0 - 1.0).abs() < 1e-3);
    // The point probe is the (not Shepard-normalised) interpolant: on the plateau it differs
    // from the particle value by at most the lattice sum of W (1.0018 in 1D at h = 1.2 dx).
    assert!(
        (p_point / p_particle - 1.0).abs() < 3e-3,
        "point {p_point} vs particle {p_particle}"
    );
    // The plateau starts when the shock (5997 m/s) reaches 10 mm: 1.667 us.
    let start = m["probe.target_10mm.pressure.plateau_start"];
    assert!(
        (start - 10e-3 / 5997.0).abs() < 0.1e-6,
        "plateau from {start}"
    );
    // Snapshots at 0, 0.25, ..., 3 us, listed in the PVD.
    let pvd = std::fs::read_to_string(dir.path().join("snapshots.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 13, "{pvd}");
    let (pts, pressure) = hugoniot::output::read_vtu_points_and_field(
        &dir.path().join("snapshots/000012.vtu"),
        "pressure",
    )
    .unwrap();
    assert_eq!(pts.len(), s.particles);
    assert!(pressure.iter().cloned().fold(0.0, f64::max) > 8e9);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["particles"].as_u64().unwrap() as usize, s.particles);
    assert!(summary["energy_error"].as_f64().unwrap().abs() < 1e-4);
}
