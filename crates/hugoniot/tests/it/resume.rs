//! Checkpoints and resume (issue 7): a run stopped mid-way and resumed writes the same
//! bytes as a run that never stopped; a checkpoint of another scenario or version, or a
//! corrupt one, is refused and says which; an unstable run stops with a diagnosis and the
//! last good state. The kill tests of the binary (SIGKILL, SIGTERM) are in the CLI crate.
#![allow(clippy::result_large_err)]

use crate::common::*;
use hugoniot::run::{run, RunError, RunOptions};
use std::collections::BTreeMap;
use std::path::Path;

fn example(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../examples/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "no `{from}` in the scenario");
    text.replace(from, to)
}

/// V1 (1D, probes, profiles, variable h, gradient correction) at 100 um with the viscosity
/// switch on (its per-particle alpha is state, too), to 2 us.
fn plate_1d() -> String {
    let t = v1_text(1.0e-4, 2.0e-6);
    replace(
        &t,
        "viscosity = { alpha = 1.0, beta = 1.0, eta = 0.1 }",
        "viscosity = { alpha = 1.0, beta = 1.0, eta = 0.1, switch = \"morris_monaghan\" }",
    )
}

/// V4's flyer plate (strength: the deviatoric stress, plastic strain, the strength
/// predictor-corrector) at 50 um.
fn flyer_plate() -> String {
    replace(
        &example("flyer_plate_wsa"),
        "spacing = 1.0e-5",
        "spacing = 5.0e-5",
    )
}

/// The bird prism (3D, a mirror wall with its gauge and impulse, two symmetry planes, the
/// pressure cutoff) at 1 mm, to 4 us.
fn prism() -> String {
    let t = replace(
        &example("bird_prism_shock"),
        "spacing = 2.5e-4",
        "spacing = 1.0e-3",
    );
    let t = replace(&t, "end = 1.0e-5", "end = 4.0e-6");
    let t = replace(
        &t,
        "at = [1.25e-4, 1.25e-4, 1.25e-4]",
        "at = [5.0e-4, 5.0e-4, 5.0e-4]",
    );
    replace(
        &t,
        "at = [1.25e-4, 1.25e-4, 3.75e-4]",
        "at = [5.0e-4, 5.0e-4, 1.5e-3]",
    )
}

fn opts(dir: &Path) -> RunOptions {
    RunOptions {
        output: Some(dir.to_path_buf()),
        ..Default::default()
    }
}

/// Every file under `root` by relative path, without the checkpoints and summary.json
/// (which holds wall-clock timings).
fn outputs(root: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                if rel != "checkpoint" {
                    walk(root, &p, out);
                }
            } else if rel != "summary.json" {
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(root, root, &mut out);
    out
}

fn assert_same_outputs(a: &Path, b: &Path) {
    let (x, y) = (outputs(a), outputs(b));
    assert_eq!(
        x.keys().collect::<Vec<_>>(),
        y.keys().collect::<Vec<_>>(),
        "different files"
    );
    let differ: Vec<&String> = x.keys().filter(|k| x[*k] != y[*k]).collect();
    assert!(differ.is_empty(), "the resumed run differs in {differ:?}");
    assert!(x.contains_key("history.csv") && x.contains_key("snapshots.pvd"));
}

/// Run `text` to the end in `full`; in `part`, stop after `stop` steps (an interrupt),
/// then resume; the outputs must be the same bytes.
fn stop_and_resume_matches(text: &str, stop: u64) -> hugoniot::run::RunSummary {
    let loaded = load(text);
    let full = tempfile::tempdir().unwrap();
    let part = tempfile::tempdir().unwrap();
    let done = run(&loaded, &opts(full.path()), &mut |_| {}).unwrap();
    assert!(done.steps > stop, "the run has only {} steps", done.steps);
    let stopped = run(
        &loaded,
        &RunOptions {
            stop_after_steps: Some(stop),
            ..opts(part.path())
        },
        &mut |_| {},
    );
    match stopped {
        Err(RunError::Interrupted { checkpoint, .. }) => {
            assert!(checkpoint.is_file(), "{}", checkpoint.display())
        }
        other => panic!("expected an interruption, got {other:?}"),
    }
    assert!(!part.path().join("summary.json").exists());
    let resumed = run(
        &loaded,
        &RunOptions {
            resume: true,
            ..opts(part.path())
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(resumed.steps, done.steps);
    assert_eq!(resumed.energy_error.to_bits(), done.energy_error.to_bits());
    assert_eq!(resumed.metrics, done.metrics);
    assert_same_outputs(full.path(), part.path());
    done
}

#[test]
fn resumed_1d_plate_impact_is_bitwise_identical() {
    stop_and_resume_matches(&plate_1d(), 137);
}

#[test]
fn resumed_flyer_plate_with_strength_is_bitwise_identical() {
    stop_and_resume_matches(&flyer_plate(), 211);
}

/// Two 2D steel bars, one at 200 m/s onto the other, with the fixed step of the peer bars
/// (bench/peers) and a Verlet skin of 0.12: its lists (without ghosts they keep pairs
/// beyond the support, `NeighborList::update`) are found at the first step and serve until
/// step 238 of 300, while the impact compresses the bars by a few per cent. (The wall of
/// `taylor_bar` stays untouched.)
pub(crate) fn skin_bars() -> String {
    let t = crate::sph_options::taylor_bar(0.12, "repulsive");
    let t = replace(
        &t,
        "dt_max = 1.0e-9",
        "dt_max = 1.0e-9\noutput_every = 1.5e-7",
    );
    replace(
        &t,
        "shape = { box = { min = [-2.0e-3, 0.4e-3], max = [2.0e-3, 8.4e-3] } }
spacing = 4.0e-4
velocity = [0.0, -200.0]",
        "shape = { box = { min = [-2.0e-3, 4.2e-3], max = [2.0e-3, 8.2e-3] } }
spacing = 4.0e-4
velocity = [0.0, -200.0]
[[bodies]]
name = \"target\"
material = \"steel\"
shape = { box = { min = [-2.0e-3, 0.2e-3], max = [2.0e-3, 4.2e-3] } }
spacing = 4.0e-4",
    )
}

/// Which pairs beyond the support the lists hold sets where each pair falls in the
/// fixed-order sums, so a checkpoint keeps the lists' reference: stopped at step 200, lists
/// found anew there would hold other pairs (and the run with them would differ in the last
/// bits).
#[test]
fn resumed_impact_with_skin_lists_is_bitwise_identical() {
    stop_and_resume_matches(&skin_bars(), 200);
}

/// The bench's 3D impact (a sphere at 1 km/s on a plate) at 1 mm, 72 steps: its velocities
/// are too spread for a skin of the whole body, so the lists are searched again only where
/// the material deforms (`NeighborList::refresh`), and each depends on the positions at its
/// own search. A checkpoint keeps the lists themselves: stopped at step 30, lists searched
/// anew there would hold other pairs beyond the support.
#[test]
fn resumed_3d_impact_with_refreshed_lists_is_bitwise_identical() {
    let t = replace(
        &example("bench_impact_3d"),
        "spacing = 2.5e-4",
        "spacing = 1.0e-3",
    );
    let t = replace(&t, "end = 5.0e-6", "end = 4.0e-6");
    let done = stop_and_resume_matches(&t, 30);
    assert!(
        done.neighbour_searches * 4 < done.steps,
        "{} searches of every list in {} steps",
        done.neighbour_searches,
        done.steps
    );
}

#[test]
fn resumed_bird_on_a_mirror_wall_with_symmetry_is_bitwise_identical() {
    stop_and_resume_matches(&prism(), 13);
}

/// A run of V1 stopped after 150 steps; returns its directory.
fn stopped_run(text: &str) -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let r = run(
        &load(text),
        &RunOptions {
            stop_after_steps: Some(150),
            ..opts(d.path())
        },
        &mut |_| {},
    );
    assert!(matches!(r, Err(RunError::Interrupted { .. })), "{r:?}");
    d
}

fn resume(text: &str, dir: &Path) -> Result<hugoniot::run::RunSummary, RunError> {
    run(
        &load(text),
        &RunOptions {
            resume: true,
            ..opts(dir)
        },
        &mut |_| {},
    )
}

fn newest_checkpoint(dir: &Path) -> std::path::PathBuf {
    hugoniot::checkpoint::list(dir).unwrap()[0].clone()
}

#[test]
fn a_changed_scenario_is_refused() {
    let d = stopped_run(&plate_1d());
    let changed = replace(&plate_1d(), "cfl = 0.3", "cfl = 0.25");
    let e = resume(&changed, d.path()).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    let msg = e.to_string();
    assert!(
        msg.contains("another scenario") && msg.contains("changed"),
        "{msg}"
    );
    // A comment or layout change is not a change of scenario.
    let commented = format!("# a comment\n{}", plate_1d());
    resume(&commented, d.path()).unwrap();
}

#[test]
fn a_checkpoint_of_another_version_is_refused() {
    let d = stopped_run(&plate_1d());
    let p = newest_checkpoint(d.path());
    let mut bytes = std::fs::read(&p).unwrap();
    // The format version follows the 16-byte marker.
    bytes[16..20].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(&p, bytes).unwrap();
    let e = resume(&plate_1d(), d.path()).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("another version"), "{e}");
    assert!(e.to_string().contains("format 99"), "{e}");
}

#[test]
fn a_corrupt_newest_checkpoint_falls_back_to_the_one_before() {
    let full = tempfile::tempdir().unwrap();
    run(&load(&plate_1d()), &opts(full.path()), &mut |_| {}).unwrap();
    let d = stopped_run(&plate_1d());
    let list = hugoniot::checkpoint::list(d.path()).unwrap();
    assert_eq!(list.len(), 2, "two checkpoints are kept: {list:?}");
    let mut bytes = std::fs::read(&list[0]).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x40;
    std::fs::write(&list[0], bytes).unwrap();
    resume(&plate_1d(), d.path()).unwrap();
    assert_same_outputs(full.path(), d.path());
}

#[test]
fn only_corrupt_or_no_checkpoints_are_refused() {
    let d = stopped_run(&plate_1d());
    for p in hugoniot::checkpoint::list(d.path()).unwrap() {
        let n = std::fs::metadata(&p).unwrap().len();
        std::fs::OpenOptions::new()
            .write(true)
            .open(&p)
            .unwrap()
            .set_len(n / 3)
            .unwrap();
    }
    let e = resume(&plate_1d(), d.path()).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("every checkpoint is corrupt"), "{e}");
    let empty = tempfile::tempdir().unwrap();
    let e = resume(&plate_1d(), empty.path()).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("no checkpoint"), "{e}");
}

#[test]
fn another_scenarios_output_directory_needs_force() {
    let d = tempfile::tempdir().unwrap();
    let short = v1_text(2.5e-4, 5.0e-7);
    run(&load(&short), &opts(d.path()), &mut |_| {}).unwrap();
    let before = outputs(d.path());
    let other = replace(&short, "cfl = 0.3", "cfl = 0.2");
    let e = run(&load(&other), &opts(d.path()), &mut |_| {}).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("--force"), "{e}");
    assert_eq!(
        outputs(d.path()),
        before,
        "the refused run touched the outputs"
    );
    // The same scenario again is fine; another one with force replaces the outputs.
    run(&load(&short), &opts(d.path()), &mut |_| {}).unwrap();
    run(
        &load(&other),
        &RunOptions {
            force: true,
            ..opts(d.path())
        },
        &mut |_| {},
    )
    .unwrap();
    let echo = std::fs::read_to_string(d.path().join("scenario.toml")).unwrap();
    assert!(echo.contains("cfl = 0.2"), "{echo}");
}

/// Absurd settings (no viscosity, CFL 1, 20 km/s) make the state blow up within a few
/// hundred steps: the run stops with the diagnosis, no snapshot holds a non-finite value,
/// and the last good state is written for inspection.
#[test]
fn an_unstable_run_stops_with_a_diagnosis_and_the_last_good_state() {
    let t = v1_text(2.5e-4, 2.0e-6);
    let t = replace(&t, "cfl = 0.3", "cfl = 1.0");
    let t = replace(
        &t,
        "viscosity = { alpha = 1.0, beta = 1.0, eta = 0.1 }",
        "viscosity = { alpha = 0.0, beta = 0.0, eta = 0.1 }",
    );
    let t = replace(&t, "velocity = [1000.0]", "velocity = [20000.0]");
    let t = replace(
        &t,
        "gradient_correction = true",
        "gradient_correction = false",
    );
    let d = tempfile::tempdir().unwrap();
    let e = run(&load(&t), &opts(d.path()), &mut |_| {}).unwrap_err();
    assert_eq!(e.exit_code(), 3, "{e}");
    let RunError::Unstable {
        step,
        detail,
        last_good,
        ..
    } = &e
    else {
        panic!("expected an instability, got {e}");
    };
    let msg = e.to_string();
    for needle in [
        "step",
        "particle",
        "body `",
        "neighbours",
        "last good state",
    ] {
        assert!(msg.contains(needle), "no `{needle}` in: {msg}");
    }
    assert!(*step > 0 && detail.position.len() == 1);
    // The last good state is the start of a step at most 10 before the failing one, and
    // the message says which.
    let RunError::Unstable { good_step, .. } = &e else {
        unreachable!()
    };
    assert!(
        *good_step <= *step && *good_step + 10 > *step,
        "good step {good_step}, failing step {step}"
    );
    assert!(
        msg.contains(&format!("the start of step {good_step})")),
        "{msg}"
    );
    // Every snapshot in the series and the last good one hold finite numbers only.
    let (snap, ckpt) = last_good.clone().expect("the last good state is written");
    assert!(ckpt.is_file());
    let mut files: Vec<_> = std::fs::read_dir(d.path().join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.push(snap);
    for f in files {
        let (points, pressure) =
            hugoniot::output::read_vtu_points_and_field(&f, "pressure").unwrap();
        assert!(
            points
                .iter()
                .flatten()
                .chain(&pressure)
                .all(|v| v.is_finite()),
            "{} holds a non-finite value",
            f.display()
        );
    }
}

#[test]
fn resumed_water_on_a_finite_element_plate_is_bitwise_identical() {
    // The FE body's nodes, elements (stress, hourglass forces) and contact in the checkpoint.
    stop_and_resume_matches(crate::fe_scenario::DROP, 10);
}
