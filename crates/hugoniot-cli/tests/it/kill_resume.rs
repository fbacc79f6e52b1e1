//! A run killed mid-way (SIGKILL: no chance to clean up; SIGTERM: a checkpoint and a clean
//! exit) and resumed with `--resume` ends with the same bytes as a run that never stopped.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_hugoniot");

/// V1 at 25 um to 4 us, a snapshot (and so a checkpoint) every 0.25 us: a few seconds.
fn scenario() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/plate_impact_1d.toml");
    let t = std::fs::read_to_string(path).unwrap();
    assert!(t.contains("spacing = 1.25e-5") && t.contains("end = 8.0e-6"));
    t.replace("spacing = 1.25e-5", "spacing = 2.5e-5")
        .replace("end = 8.0e-6", "end = 4.0e-6")
}

/// Every output file by relative path, without the checkpoints and summary.json (timings).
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

fn checkpoints(out: &Path) -> Vec<String> {
    match std::fs::read_dir(out.join("checkpoint")) {
        Ok(rd) => rd
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".ckpt"))
            .collect(),
        Err(_) => Vec::new(),
    }
}

fn run_to_end(dir: &Path, out: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "v1.toml", "--output", out, "--quiet"];
    args.extend_from_slice(extra);
    Command::new(BIN)
        .args(&args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Start a run, wait until it has written a checkpoint past t = 0, send `signal`, resume,
/// and compare with an uninterrupted run.
fn kill_and_resume(signal: &str) -> std::process::Output {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("v1.toml"), scenario()).unwrap();
    let o = run_to_end(dir.path(), "full", &[]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");

    let mut child = Command::new(BIN)
        .args(["run", "v1.toml", "--output", "part", "--quiet"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let part = dir.path().join("part");
    let start = Instant::now();
    // A checkpoint past the first (t = 0) one: the run is under way.
    while checkpoints(&part)
        .iter()
        .filter(|n| *n != "step_000000000000.ckpt")
        .count()
        < 1
    {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no checkpoint after 2 minutes"
        );
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before it could be killed");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let k = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let killed = child.wait_with_output().unwrap();
    assert!(
        !part.join("summary.json").exists(),
        "the run finished before the signal: the test proves nothing"
    );
    let o = run_to_end(dir.path(), "part", &["--resume"]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("resuming from"));
    let (a, b) = (outputs(&dir.path().join("full")), outputs(&part));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    let differ: Vec<&String> = a.keys().filter(|k| a[*k] != b[*k]).collect();
    assert!(differ.is_empty(), "the resumed run differs in {differ:?}");
    for f in [
        "history.csv",
        "probes.csv",
        "profiles/axis.csv",
        "snapshots.pvd",
    ] {
        assert!(a.contains_key(f), "no {f}");
    }
    killed
}

#[test]
fn sigkill_then_resume_gives_the_uninterrupted_bytes() {
    let killed = kill_and_resume("-KILL");
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(killed.status.signal(), Some(9), "{killed:?}");
}

#[test]
fn sigterm_writes_a_checkpoint_and_says_how_to_resume() {
    let killed = kill_and_resume("-TERM");
    assert_eq!(killed.status.code(), Some(143), "{killed:?}");
    let err = String::from_utf8_lossy(&killed.stderr);
    assert!(
        err.contains("SIGTERM") && err.contains("--resume"),
        "stderr: {err}"
    );
}
