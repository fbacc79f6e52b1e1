//! The VTU snapshots open in VTK, the library ParaView is built on: VTK's own XML reader
//! (the `vtk` Python wheel, installed by .ci/run) loads a snapshot of a real run, and the
//! particle count, the positions and a field's values are the ones the run wrote.
//! Without the wheel the test says how to install it and passes, except under CI (CI=true),
//! where a missing wheel is a failure.

use crate::common::*;

fn vtk_available() -> bool {
    std::process::Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn snapshots_load_in_vtk_with_the_values_the_run_wrote() {
    if !vtk_available() {
        assert!(
            std::env::var("CI").is_err(),
            "CI must have the vtk wheel: `python3 -m pip install vtk` (.ci/run does this)"
        );
        eprintln!(
            "SKIPPED: VTK is not installed here; `python3 -m pip install vtk` to run this check"
        );
        return;
    }
    // A short 2D run with two bodies (V1's physics as a slab).
    let text = v1_text(2.5e-4, 4e-7)
        .replace("dimension = 1", "dimension = 2")
        .replace(
            "min = [-5.0e-3], max = [0.0]",
            "min = [-5.0e-3, -2.0e-3], max = [0.0, 2.0e-3]",
        )
        .replace(
            "min = [0.0], max = [50.0e-3]",
            "min = [0.0, -2.0e-3], max = [50.0e-3, 2.0e-3]",
        )
        .replace("velocity = [1000.0]", "velocity = [1000.0, 0.0]")
        .replace("at = [10.0e-3]", "at = [10.0e-3, 0.0]")
        .replace("at = [50.0e-3]", "at = [49.9e-3, 0.0]")
        .replace("from = [-5.0e-3]", "from = [-5.0e-3, 0.0]")
        .replace("to = [50.0e-3]", "to = [50.0e-3, 0.0]");
    let loaded = load(&text);
    let dir = tempfile::tempdir().unwrap();
    let opts = hugoniot::run::RunOptions {
        output: Some(dir.path().to_path_buf()),
        ..Default::default()
    };
    let summary = hugoniot::run::run(&loaded, &opts, &mut |_| {}).unwrap();
    let snapshot = dir.path().join("snapshots/000001.vtu");
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/it/vtk_check.py");
    for field in ["pressure", "velocity", "body"] {
        let out = std::process::Command::new("python3")
            .args([script, snapshot.to_str().unwrap(), field])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "VTK failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let (pts, ours) = hugoniot::output::read_vtu_points_and_field(&snapshot, field).unwrap();
        assert_eq!(v["points"].as_u64().unwrap() as usize, summary.particles);
        assert_eq!(v["cells"].as_u64().unwrap() as usize, summary.particles);
        let xyz: Vec<f64> = v["xyz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let flat: Vec<f64> = pts.iter().flatten().copied().collect();
        assert_eq!(xyz.len(), flat.len());
        if let Some(k) = (0..xyz.len()).find(|&k| xyz[k].to_bits() != flat[k].to_bits()) {
            panic!(
                "position component {k}: VTK read {}, the run wrote {}",
                xyz[k], flat[k]
            );
        }
        let vals: Vec<f64> = v["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(vals.len(), ours.len());
        if let Some(k) = (0..vals.len()).find(|&k| vals[k].to_bits() != ours[k].to_bits()) {
            panic!(
                "{field}[{k}]: VTK read {}, the run wrote {}",
                vals[k], ours[k]
            );
        }
        assert_eq!(
            v["time"].as_f64(),
            Some(hugoniot::output::read_vtu_time(&snapshot).unwrap())
        );
        assert_eq!(v["time"].as_f64(), Some(2.5e-7));
        if field == "pressure" {
            assert!(
                vals.iter().cloned().fold(0.0, f64::max) > 1e9,
                "the snapshot should hold the shock"
            );
        }
    }
}
