//! End-to-end tests of the `hugoniot` binary: what a user sees on the terminal and on disk.
//!
//! Every real run uses a tiny version of the V1 example (20 + 200 particles, 0.5 us) so
//! each test takes seconds.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_hugoniot");

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The V1 example as shipped.
fn v1_text() -> String {
    let path = examples_dir().join("plate_impact_1d.toml");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Replace every occurrence of `from` (which must occur) with `to`.
fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "the scenario text has no `{from}` to replace"
    );
    text.replace(from, to)
}

/// Replace the first occurrence of `from` (which must occur) with `to`.
fn replace_first(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "the scenario text has no `{from}` to replace"
    );
    text.replacen(from, to, 1)
}

/// The V1 example, coarse and short: 20 + 200 particles, 0.5 us.
fn tiny() -> String {
    let t = replace(&v1_text(), "spacing = 1.25e-5", "spacing = 2.5e-4");
    replace(&t, "end = 8.0e-6", "end = 5.0e-7")
}

/// 1-based number of the first line of `text` that contains `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no line contains `{needle}`"))
        + 1
}

fn hugoniot(args: &[&str], dir: &Path) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("cannot start the hugoniot binary")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn describe(o: &Output) -> String {
    format!(
        "exit status {:?}\n--- stdout ---\n{}\n--- stderr ---\n{}",
        o.status.code(),
        text(&o.stdout),
        text(&o.stderr)
    )
}

/// Run `hugoniot run scenario.toml --output out` in a fresh directory holding `scenario`.
/// Returns the output, the directory and the output path.
fn run_scenario(scenario: &str, extra: &[&str]) -> (Output, tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scenario.toml"), scenario).unwrap();
    let out = dir.path().join("out");
    let mut args = vec!["run", "scenario.toml", "--output", "out"];
    args.extend_from_slice(extra);
    let o = hugoniot(&args, dir.path());
    (o, dir, out)
}

/// A scenario that must be refused: exit code 2, one message on stderr naming `key` and
/// `file:LINE:`, no panic, and nothing written (neither `--output` nor the scenario's own
/// `output.directory`). Returns stderr for further checks.
fn refused(scenario: &str, key: Option<&str>, line: usize) -> String {
    let (o, dir, out) = run_scenario(scenario, &[]);
    let err = text(&o.stderr);
    let all = describe(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "expected exit code 2 (bad input)\n{all}"
    );
    assert!(!err.contains("panicked"), "the binary panicked\n{all}");
    assert!(err.contains("error"), "stderr does not say `error`\n{all}");
    if let Some(key) = key {
        assert!(
            err.contains(key),
            "stderr does not name the key `{key}`\n{all}"
        );
    }
    assert!(
        err.contains(&format!("scenario.toml:{line}:")),
        "stderr does not point at `scenario.toml:{line}:`\n{all}"
    );
    assert!(
        !out.exists(),
        "the output directory was created for a refused scenario\n{all}"
    );
    assert!(
        !dir.path().join("out/plate_impact_1d").exists(),
        "the scenario's output.directory was created for a refused scenario\n{all}"
    );
    assert!(
        o.stdout.is_empty(),
        "stdout is not empty for a refused scenario\n{all}"
    );
    let errors = err.lines().filter(|l| l.starts_with("error:")).count();
    assert_eq!(errors, 1, "expected one error message\n{all}");
    err
}

// ---------------------------------------------------------------------------------------
// 1. Bad input, one class per test.
// ---------------------------------------------------------------------------------------

#[test]
fn tiny_scenario_has_the_expected_text() {
    // Guards the string surgery the other tests rely on.
    let t = tiny();
    assert_eq!(t.matches("spacing = 2.5e-4").count(), 2);
    assert_eq!(t.matches("end = 5.0e-7").count(), 1);
}

#[test]
fn unknown_key_is_refused_with_a_suggestion() {
    let s = replace_first(&tiny(), "spacing = 2.5e-4", "spacng = 2.5e-4");
    let err = refused(&s, Some("spacng"), line_of(&s, "spacng"));
    assert!(
        err.contains("bodies[0]"),
        "stderr does not name the table `bodies[0]`:\n{err}"
    );
    assert!(
        err.contains("did you mean `spacing`"),
        "no `did you mean` suggestion:\n{err}"
    );
}

#[test]
fn unknown_key_column_is_reported() {
    // `file:line:col:` with the column of the key (indented by two spaces here).
    let s = replace_first(&tiny(), "spacing = 2.5e-4", "  spacng = 2.5e-4");
    let line = line_of(&s, "spacng");
    let err = refused(&s, Some("spacng"), line);
    assert!(
        err.contains(&format!("scenario.toml:{line}:3:")),
        "column of the key is not 3:\n{err}"
    );
}

#[test]
fn wrong_type_is_refused() {
    let s = replace_first(&tiny(), "spacing = 2.5e-4", "spacing = \"fine\"");
    let err = refused(&s, Some("bodies[0].spacing"), line_of(&s, "\"fine\""));
    assert!(
        err.contains("number") || err.contains("float"),
        "does not say a number is expected:\n{err}"
    );
}

#[test]
fn missing_required_key_is_refused() {
    let t = tiny();
    let s = replace(&t, "end = 5.0e-7             # s\n", "");
    assert!(!s.contains("end = "));
    let err = refused(&s, Some("time.end"), line_of(&s, "[time]"));
    assert!(
        err.contains("missing") || err.contains("required"),
        "does not say the key is missing:\n{err}"
    );
}

#[test]
fn non_positive_density_is_refused() {
    for bad in ["-2785.0", "0.0"] {
        let s = replace(&tiny(), "density = 2785.0", &format!("density = {bad}"));
        refused(
            &s,
            Some("materials.al2024_hydro.density"),
            line_of(&s, &format!("density = {bad}")),
        );
    }
}

#[test]
fn non_positive_spacing_is_refused() {
    for bad in ["0.0", "-2.5e-4"] {
        // The target's spacing: the second occurrence.
        let t = tiny();
        let i = t.rfind("spacing = 2.5e-4").unwrap();
        let s = format!(
            "{}spacing = {bad}{}",
            &t[..i],
            &t[i + "spacing = 2.5e-4".len()..]
        );
        refused(
            &s,
            Some("bodies[1].spacing"),
            line_of(&s, &format!("spacing = {bad}")),
        );
    }
}

#[test]
fn non_positive_end_time_is_refused() {
    for bad in ["0.0", "-5.0e-7"] {
        let s = replace(&tiny(), "end = 5.0e-7", &format!("end = {bad}"));
        refused(&s, Some("time.end"), line_of(&s, &format!("end = {bad}")));
    }
}

#[test]
fn unknown_material_is_refused() {
    let t = tiny();
    let i = t.rfind("material = \"al2024_hydro\"").unwrap();
    let s = format!(
        "{}material = \"unobtainium\"{}",
        &t[..i],
        &t[i + "material = \"al2024_hydro\"".len()..]
    );
    let err = refused(&s, Some("bodies[1].material"), line_of(&s, "unobtainium"));
    assert!(
        err.contains("unobtainium"),
        "stderr does not repeat the unknown name:\n{err}"
    );
}

#[test]
fn body_with_no_particles_is_refused() {
    // The flyer is a segment one nanometre long: far less than half a spacing.
    let s = replace(&tiny(), "max = [0.0]", "max = [-4.999999e-3]");
    let err = refused(&s, Some("bodies[0]"), line_of(&s, "max = [-4.999999e-3]"));
    assert!(
        err.contains("no particles"),
        "stderr does not say `no particles`:\n{err}"
    );
}

#[test]
fn vector_of_the_wrong_length_is_refused() {
    let s = replace(&tiny(), "velocity = [1000.0]", "velocity = [1000.0, 0.0]");
    let err = refused(
        &s,
        Some("bodies[0].velocity"),
        line_of(&s, "velocity = [1000.0, 0.0]"),
    );
    assert!(
        err.contains('1'),
        "stderr does not say how many components are expected:\n{err}"
    );
}

#[test]
fn malformed_toml_is_refused() {
    let s = replace(&tiny(), "[time]", "[time");
    refused(&s, None, line_of(&s, "[time"));
}

#[test]
fn malformed_toml_inline_table_is_refused() {
    // An unclosed bracket inside an inline table.
    let s = replace(&tiny(), "min = [-5.0e-3], max", "min = [-5.0e-3, max");
    let err = refused(&s, None, line_of(&s, "min = [-5.0e-3, max"));
    assert!(!err.is_empty());
}

#[test]
fn probe_outside_every_body_is_refused() {
    let s = replace(&tiny(), "at = [50.0e-3]", "at = [1.0]");
    let err = refused(&s, Some("probes[1].at"), line_of(&s, "at = [1.0]"));
    assert!(
        err.contains("free_surface") || err.contains("outside"),
        "stderr does not say what is wrong:\n{err}"
    );
}

#[test]
fn overlapping_bodies_are_refused() {
    let s = replace(
        &tiny(),
        "min = [0.0], max = [50.0e-3]",
        "min = [-1.0e-3], max = [50.0e-3]",
    );
    let err = refused(&s, Some("bodies[1]"), line_of(&s, "min = [-1.0e-3]"));
    assert!(
        err.contains("overlap"),
        "stderr does not say `overlap`:\n{err}"
    );
    assert!(
        err.contains("flyer"),
        "stderr does not name the other body:\n{err}"
    );
}

#[test]
fn a_body_behind_a_wall_is_refused_and_a_wall_run_writes_its_gauge() {
    // The target spans 0-50 mm; a wall at 25 mm facing -x has half of it behind.
    let s = format!(
        "{}\n[[walls]]\nname = \"w\"\npoint = [25.0e-3]\nnormal = [-1.0]\n",
        tiny()
    );
    let err = refused(&s, Some("walls[0].point"), line_of(&s, "point = [25.0e-3]"));
    assert!(err.contains("behind wall `w`"), "{err}");
    // At the free surface it runs and writes walls/w.csv with units in the header.
    let s = format!(
        "{}\n[[walls]]\nname = \"w\"\npoint = [50.0e-3]\nnormal = [-1.0]\n",
        tiny()
    );
    let (o, _tmp, out) = run_scenario(&s, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let csv = std::fs::read_to_string(out.join("walls/w.csv")).unwrap();
    assert!(csv.starts_with("time_s,force_normal_N,"), "{csv}");
}

#[test]
fn library_material_with_strength_runs() {
    // The library's al2024 carries elastic_perfectly_plastic strength.
    let s = replace(
        &tiny(),
        "material = \"al2024_hydro\"",
        "material = \"al2024\"",
    );
    let (out, _tmp, _dir) = run_scenario(&s, &[]);
    assert!(out.status.success(), "{}", describe(&out));
}

#[test]
fn duplicate_key_is_refused_naming_the_key() {
    let s = replace(&tiny(), "dimension = 1\n", "dimension = 1\ndimension = 1\n");
    let line = s.lines().position(|l| l == "dimension = 1").unwrap() + 2;
    let err = refused(&s, None, line);
    assert!(
        err.contains("dimension"),
        "stderr does not name the duplicated key:\n{err}"
    );
}

/// An absurd spacing (1e-300 m: ~5e297 particles) must be refused before anything is
/// allocated. Run under `ulimit -v` so that a failure cannot take the machine's memory.
#[cfg(unix)]
#[test]
fn absurd_spacing_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let s = replace(&tiny(), "spacing = 2.5e-4", "spacing = 1e-300");
    std::fs::write(dir.path().join("scenario.toml"), s).unwrap();
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 4000000; exec '{BIN}' run scenario.toml --output out --quiet"
        ))
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(
        err.contains("bodies[0].spacing") || err.contains("particles"),
        "{}",
        describe(&o)
    );
    assert!(!dir.path().join("out").exists());
}

#[test]
fn missing_scenario_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(
        &["run", "no_such_scenario.toml", "--output", "out"],
        dir.path(),
    );
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(
        err.contains("no_such_scenario.toml"),
        "stderr does not name the path:\n{}",
        describe(&o)
    );
    assert!(!err.contains("panicked"), "{}", describe(&o));
    assert!(!dir.path().join("out").exists());
}

#[test]
fn refused_scenario_leaves_an_earlier_run_alone() {
    // A good run, then a bad scenario into the same directory: the earlier outputs stay.
    let (o, dir, out) = run_scenario(&tiny(), &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let before = tree(&out);
    let bad = replace(&tiny(), "at = [50.0e-3]", "at = [1.0]");
    std::fs::write(dir.path().join("bad.toml"), bad).unwrap();
    let o = hugoniot(&["run", "bad.toml", "--output", "out"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert_eq!(
        tree(&out),
        before,
        "a refused scenario changed the earlier run's outputs"
    );
}

// ---------------------------------------------------------------------------------------
// 2. A good tiny run.
// ---------------------------------------------------------------------------------------

/// Every file under `root`, by relative path, with its bytes.
fn tree(root: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(root, root, &mut out);
    out
}

/// Every path (files and directories) under `root`, relative.
fn all_names(root: &Path) -> Vec<String> {
    let mut names = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            names.push(p.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    names
}

fn first_line(path: &Path) -> String {
    let t = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    t.lines().next().unwrap_or("").to_string()
}

#[test]
fn tiny_run_writes_every_output() {
    let (o, dir, out) = run_scenario(&tiny(), &[]);
    let all = describe(&o);
    assert_eq!(o.status.code(), Some(0), "{all}");
    assert!(!text(&o.stderr).contains("panicked"), "{all}");

    for f in [
        "scenario.toml",
        "snapshots/000000.vtu",
        "snapshots.pvd",
        "history.csv",
        "probes.csv",
        "profiles/axis.csv",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "the run did not write {f}\n{all}");
    }
    assert!(
        !dir.path().join("out/plate_impact_1d").exists(),
        "--output was given, yet output.directory was written too"
    );

    let h = first_line(&out.join("history.csv"));
    assert!(
        h.starts_with(
            "time,dt,kinetic_energy,internal_energy,elastic_energy,contact_work,total_energy"
        ),
        "history.csv header: {h}"
    );
    assert_eq!(
        first_line(&out.join("probes.csv")),
        "time,target_10mm.pressure,target_10mm.velocity_x,free_surface.velocity_x,free_surface.pressure"
    );
    assert_eq!(
        first_line(&out.join("profiles/axis.csv")),
        "time,s,x,pressure,density,velocity_x"
    );

    // Data rows: history and probes one per history time, profiles 2201 per snapshot.
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    assert!(history.lines().count() > 2, "history.csv has no rows");
    assert_eq!(
        history.lines().count(),
        probes.lines().count(),
        "history.csv and probes.csv row counts differ"
    );
    let profile_rows = std::fs::read_to_string(out.join("profiles/axis.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert!(
        profile_rows > 0 && profile_rows % 2201 == 0,
        "profiles/axis.csv has {profile_rows} rows"
    );
    for row in history.lines().skip(1) {
        for cell in row.split(',') {
            let v: f64 = cell
                .trim()
                .parse()
                .unwrap_or_else(|_| panic!("history.csv cell `{cell}` in `{row}`"));
            assert!(
                v.is_finite(),
                "history.csv has a non-finite value in `{row}`"
            );
        }
    }

    let pvd = std::fs::read_to_string(out.join("snapshots.pvd")).unwrap();
    assert!(
        pvd.contains("snapshots/000000.vtu"),
        "snapshots.pvd does not list 000000.vtu:\n{pvd}"
    );
    // The .vtu may hold raw appended binary data: look for the header as bytes.
    let vtu = std::fs::read(out.join("snapshots/000000.vtu")).unwrap();
    let needle = b"NumberOfPoints=\"220\"";
    assert!(
        vtu.windows(needle.len()).any(|w| w == needle),
        "000000.vtu does not hold 220 points"
    );

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
            .expect("summary.json is not JSON");
    for k in [
        "particles",
        "steps",
        "threads",
        "wall_seconds",
        "particle_steps_per_second",
        "mean_neighbours",
        "pair_interactions_per_second",
        "energy_error",
        "max_pressure",
        "max_pressure_time",
        "min_pressure",
        "min_pressure_time",
        "metrics",
    ] {
        assert!(
            summary.get(k).is_some(),
            "summary.json has no `{k}`:\n{summary}"
        );
    }
    assert_eq!(summary["particles"].as_u64(), Some(220), "{summary}");
    assert!(summary["steps"].as_u64().unwrap_or(0) > 0, "{summary}");
    assert!(summary["metrics"].is_object(), "{summary}");
    // V1 runs with the gradient correction, which pass 2 reads: the passes apart.
    assert_eq!(summary["fused_passes"].as_bool(), Some(false), "{summary}");
    assert!(
        summary["max_pressure"].as_f64().unwrap_or(0.0) > 1e9,
        "no shock in the tiny run: {summary}"
    );

    let leftovers: Vec<String> = all_names(&out)
        .into_iter()
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(
        leftovers.is_empty(),
        "temporary files left in the output directory: {leftovers:?}"
    );

    let stdout = text(&o.stdout);
    for word in ["particles", "steps", "particle-steps/s", "energy error"] {
        assert!(
            stdout.contains(word),
            "the summary on stdout lacks `{word}`\n{all}"
        );
    }
    assert!(
        stdout
            .lines()
            .any(|l| l.contains("particles") && l.trim_end().ends_with("220")),
        "stdout does not say 220 particles\n{all}"
    );

    // The echoed scenario is itself a valid scenario that runs.
    let o2 = hugoniot(
        &["run", "out/scenario.toml", "--output", "echo", "--quiet"],
        dir.path(),
    );
    assert_eq!(
        o2.status.code(),
        Some(0),
        "the echoed scenario.toml does not run:\n{}",
        describe(&o2)
    );
    let echoed = tree(&dir.path().join("echo"));
    let first = tree(&out);
    for f in [
        "history.csv",
        "probes.csv",
        "profiles/axis.csv",
        "snapshots/000000.vtu",
    ] {
        assert!(
            echoed.get(f) == first.get(f),
            "the echoed scenario gives a different {f}"
        );
    }
}

#[test]
fn output_that_is_a_file_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scenario.toml"), tiny()).unwrap();
    std::fs::write(dir.path().join("taken"), "not a directory").unwrap();
    for out in ["taken", "taken/sub"] {
        let o = hugoniot(
            &["run", "scenario.toml", "--output", out, "--quiet"],
            dir.path(),
        );
        let err = text(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(4),
            "--output {out}:\n{}",
            describe(&o)
        );
        assert!(
            err.contains("taken"),
            "stderr does not name the path:\n{}",
            describe(&o)
        );
        assert!(!err.contains("panicked"), "{}", describe(&o));
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("taken")).unwrap(),
        "not a directory"
    );
}

#[test]
fn rerun_into_the_same_directory_leaves_no_stale_snapshots() {
    let dir = tempfile::tempdir().unwrap();
    let many = replace(&tiny(), "output_every = 2.5e-7", "output_every = 1.0e-7");
    let few = replace(&tiny(), "output_every = 2.5e-7", "output_every = 5.0e-7");
    std::fs::write(dir.path().join("many.toml"), many).unwrap();
    std::fs::write(dir.path().join("few.toml"), few).unwrap();
    let o = hugoniot(
        &["run", "many.toml", "--output", "out", "--quiet"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    // Another scenario into the same folder is refused without --force.
    let o = hugoniot(
        &["run", "few.toml", "--output", "out", "--quiet"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--force"),
        "{}",
        describe(&o)
    );
    let o = hugoniot(
        &["run", "few.toml", "--output", "out", "--quiet", "--force"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = dir.path().join("out");
    let pvd = std::fs::read_to_string(out.join("snapshots.pvd")).unwrap();
    let mut on_disk: Vec<String> = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let stale: Vec<&String> = on_disk
        .iter()
        .filter(|n| !pvd.contains(&format!("snapshots/{n}")))
        .collect();
    assert!(
        stale.is_empty(),
        "snapshots not in snapshots.pvd (left from the earlier run): {stale:?}"
    );
}

#[test]
fn quiet_run_prints_nothing() {
    let (o, _dir, out) = run_scenario(&tiny(), &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    assert!(
        o.stdout.is_empty(),
        "--quiet printed on stdout:\n{}",
        describe(&o)
    );
    assert!(out.join("summary.json").is_file());
}

// ---------------------------------------------------------------------------------------
// 3. Thread count does not change the bits.
// ---------------------------------------------------------------------------------------

#[test]
fn one_and_two_threads_give_identical_outputs() {
    let (o1, _d1, out1) = run_scenario(&tiny(), &["--threads", "1", "--quiet"]);
    assert_eq!(o1.status.code(), Some(0), "{}", describe(&o1));
    let (o2, _d2, out2) = run_scenario(&tiny(), &["--threads", "2", "--quiet"]);
    assert_eq!(o2.status.code(), Some(0), "{}", describe(&o2));
    let (a, b) = (tree(&out1), tree(&out2));
    let names = |t: &BTreeMap<String, Vec<u8>>| t.keys().cloned().collect::<Vec<_>>();
    assert_eq!(
        names(&a),
        names(&b),
        "1 and 2 threads write different files"
    );
    for f in [
        "history.csv",
        "probes.csv",
        "profiles/axis.csv",
        "snapshots.pvd",
        "snapshots/000000.vtu",
    ] {
        assert!(a.contains_key(f), "no {f}");
    }
    let differ: Vec<&String> = a
        .keys()
        .filter(|k| k.as_str() != "summary.json" && a[*k] != b[*k])
        .collect();
    assert!(
        differ.is_empty(),
        "--threads 1 and --threads 2 give different bytes in {differ:?}"
    );
    let s1: serde_json::Value = serde_json::from_slice(&a["summary.json"]).unwrap();
    let s2: serde_json::Value = serde_json::from_slice(&b["summary.json"]).unwrap();
    assert_eq!(s1["threads"].as_u64(), Some(1), "{s1}");
    assert_eq!(s2["threads"].as_u64(), Some(2), "{s2}");
    assert_eq!(s1["steps"], s2["steps"]);
    assert_eq!(s1["energy_error"], s2["energy_error"]);
}

// ---------------------------------------------------------------------------------------
// 4. Examples.
// ---------------------------------------------------------------------------------------

#[test]
fn example_lists_plate_impact_1d() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(&["example"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = text(&o.stdout);
    assert!(
        out.lines()
            .any(|l| l.trim_start().starts_with("plate_impact_1d") && l.contains("V1")),
        "`hugoniot example` does not list plate_impact_1d with its title:\n{out}"
    );
}

#[test]
fn example_prints_the_shipped_file_which_runs() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(&["example", "plate_impact_1d"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let printed = text(&o.stdout);
    assert_eq!(
        printed,
        v1_text(),
        "`hugoniot example plate_impact_1d` differs from examples/plate_impact_1d.toml"
    );
    // What a user would do next: save it, coarsen it, run it.
    let t = replace(&printed, "spacing = 1.25e-5", "spacing = 2.5e-4");
    let t = replace(&t, "end = 8.0e-6", "end = 5.0e-7");
    std::fs::write(dir.path().join("plate_impact_1d.toml"), t).unwrap();
    let o = hugoniot(&["run", "plate_impact_1d.toml", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    // No --output: the scenario's own output.directory.
    assert!(
        dir.path()
            .join("out/plate_impact_1d/summary.json")
            .is_file(),
        "output.directory was not used"
    );
}

#[test]
fn unknown_example_is_refused_with_the_list() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(&["example", "nope"], dir.path());
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(err.contains("nope"), "{}", describe(&o));
    assert!(
        err.contains("plate_impact_1d"),
        "stderr does not name the available examples:\n{}",
        describe(&o)
    );
    assert!(o.stdout.is_empty());
}

// ---------------------------------------------------------------------------------------
// 5. Materials.
// ---------------------------------------------------------------------------------------

#[test]
fn materials_lists_the_library_with_sources() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(&["materials"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = text(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    for name in [
        "al2024",
        "al6061_t6",
        "copper_ofhc",
        "steel_4340",
        "wsa",
        "steel_v4",
        "gelatine",
        "water",
        "air",
        "abs",
    ] {
        // The block for `name`: a line that is just the name, then indented lines.
        let start = lines
            .iter()
            .position(|l| l.trim_end() == name)
            .unwrap_or_else(|| panic!("`hugoniot materials` has no block for {name}:\n{out}"));
        let block: Vec<&str> = lines[start + 1..]
            .iter()
            .take_while(|l| l.starts_with(' '))
            .copied()
            .collect();
        let source = block
            .iter()
            .find_map(|l| l.trim_start().strip_prefix("source"))
            .unwrap_or_else(|| panic!("{name} has no source line:\n{}", block.join("\n")));
        let source = source.trim();
        assert!(
            !source.is_empty() && source != "-",
            "{name} has an empty source"
        );
        // And a row in the summary table.
        assert!(
            lines[..start]
                .iter()
                .any(|l| l.split_whitespace().next() == Some(name)),
            "{name} is not in the table"
        );
    }
}

// ---------------------------------------------------------------------------------------
// 6. Shock.
// ---------------------------------------------------------------------------------------

/// The number on the report line whose label is exactly `label`.
fn report_value(out: &str, label: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| {
            l.trim_start().starts_with(label) && l.trim_start()[label.len()..].starts_with("  ")
        })
        .unwrap_or_else(|| panic!("no `{label}` line in:\n{out}"));
    let rest = line.trim_start()[label.len()..].trim();
    rest.split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("cannot parse the number in `{line}`"))
}

#[test]
fn shock_al2024_on_al2024_at_1000() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(
        &[
            "shock",
            "--flyer",
            "al2024",
            "--target",
            "al2024",
            "--velocity",
            "1000",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = text(&o.stdout);
    let p = report_value(&out, "pressure");
    assert!(
        out.lines()
            .any(|l| l.contains("pressure") && l.contains("GPa")),
        "pressure not in GPa:\n{out}"
    );
    assert!(
        ((p - 8.3508) / 8.3508).abs() < 1e-4,
        "pressure {p} GPa, expected 8.3508:\n{out}"
    );
    let u = report_value(&out, "interface particle velocity u");
    assert!((u - 500.0).abs() < 1e-6, "u = {u}, expected 500:\n{out}");
}

#[test]
fn shock_with_an_unknown_material_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        [
            "shock",
            "--flyer",
            "unobtainium",
            "--target",
            "al2024",
            "--velocity",
            "1000",
        ],
        [
            "shock",
            "--flyer",
            "al2024",
            "--target",
            "unobtainium",
            "--velocity",
            "1000",
        ],
    ] {
        let o = hugoniot(&args, dir.path());
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
        assert!(err.contains("unobtainium"), "{}", describe(&o));
        assert!(
            err.contains("hugoniot materials"),
            "stderr does not point at `hugoniot materials`:\n{}",
            describe(&o)
        );
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn shock_with_a_non_positive_velocity_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for v in ["-1000", "0", "nan", "inf"] {
        let arg = format!("--velocity={v}");
        let o = hugoniot(
            &["shock", "--flyer", "al2024", "--target", "al2024", &arg],
            dir.path(),
        );
        let err = text(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "--velocity {v}:\n{}",
            describe(&o)
        );
        assert!(err.contains("velocity"), "{}", describe(&o));
        assert!(!err.contains("panicked"), "{}", describe(&o));
    }
}

#[test]
fn shock_with_a_non_number_velocity_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(
        &[
            "shock",
            "--flyer",
            "al2024",
            "--target",
            "al2024",
            "--velocity",
            "fast",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", describe(&o));
    assert!(text(&o.stderr).contains("--velocity"), "{}", describe(&o));
}

/// `hugoniot shock --rigid-wall`: docs/validation.md V5 (seed 003) for gelatine at 100 m/s.
#[test]
fn shock_rigid_wall_gelatine_at_100() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(
        &[
            "shock",
            "--flyer",
            "gelatine",
            "--rigid-wall",
            "--velocity",
            "100",
            "--radius",
            "6e-3",
            "--length",
            "24e-3",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = text(&o.stdout);
    assert!(out.contains("181.69 MPa"), "{out}");
    let close = |label: &str, want: f64, tol: f64| {
        let got = report_value(&out, label);
        assert!(
            (got - want).abs() <= tol,
            "{label}: {got}, expected {want}:\n{out}"
        );
    };
    close("Hugoniot pressure p_H", 181.69, 0.005);
    close("shock speed Us (rel. unshocked)", 1747.0, 1e-9);
    close("release wave speed v_r", 1823.3, 0.05);
    close("critical tilt angle asin(v/Us)", 3.28, 0.005);
    close("steady pressure rho0 v^2/2", 5.2, 1e-9);
    close("shock duration a/v_r", 3.29, 0.005);
    close("impact duration T = L/v", 240.0, 1e-9);
    close("steady window from T/3", 80.0, 1e-9);
    close("steady window to 2T/3", 160.0, 1e-9);
    close("elastic energy peak (flat cyl.)", 0.561, 5e-4);
    close("kinetic energy (flat cyl.)", 14.11, 0.005);
    for unit in ["MPa", "m/s", "us", "deg", " J"] {
        assert!(out.contains(unit), "no {unit} in:\n{out}");
    }
    // The radial table: r/a = 0, 0.25, ..., 2.5; both curves start at p_s, the clamped
    // cubic is 0 from r/a = 1.75 on.
    let rows: Vec<Vec<f64>> = out
        .lines()
        .filter_map(|l| {
            let cells: Option<Vec<f64>> = l.split_whitespace().map(|c| c.parse().ok()).collect();
            cells.filter(|c| c.len() == 4)
        })
        .collect();
    assert_eq!(rows.len(), 11, "{out}");
    for (i, row) in rows.iter().enumerate() {
        assert!((row[0] - 0.25 * i as f64).abs() < 1e-12, "{out}");
        assert!((row[1] - 1.5 * i as f64).abs() < 1e-9, "r in mm:\n{out}");
    }
    assert_eq!((rows[0][2], rows[0][3]), (5.2, 5.2), "{out}");
    assert!((rows[4][2] - 5.2 * (-0.5f64).exp()).abs() < 1e-4, "{out}");
    assert!(
        rows[6][3] > 0.0 && rows[7][3] == 0.0 && rows[10][3] == 0.0,
        "{out}"
    );
}

#[test]
fn shock_rigid_wall_without_radius_or_length() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(
        &[
            "shock",
            "--rigid-wall",
            "--flyer",
            "gelatine",
            "--velocity",
            "250",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = text(&o.stdout);
    let p = report_value(&out, "Hugoniot pressure p_H");
    assert!((p - 523.25).abs() < 0.005, "{out}");
    assert!(
        !out.contains("shock duration") && !out.contains("r/a"),
        "{out}"
    );
    assert!(!out.contains("note:"), "gelatine has gamma0 = 0:\n{out}");
    // A material with gamma0 != 0 gets a note on the gamma0 = 0 curve.
    let o = hugoniot(
        &[
            "shock",
            "--rigid-wall",
            "--flyer",
            "al2024",
            "--velocity",
            "1000",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    assert!(
        text(&o.stdout).contains("note: `al2024` has gamma0 = 2"),
        "{}",
        describe(&o)
    );
}

#[test]
fn shock_rigid_wall_bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    for (extra, needle) in [
        (&["--velocity=100"][..], "--flyer"),
        (&["--flyer", "water", "--velocity=100"][..], "Mie-Gruneisen"),
        (
            &["--flyer", "unobtainium", "--velocity=100"][..],
            "hugoniot materials",
        ),
        (&["--flyer", "gelatine", "--velocity=-100"][..], "velocity"),
        (&["--flyer", "gelatine", "--velocity=0"][..], "velocity"),
        (&["--flyer", "gelatine", "--velocity=inf"][..], "velocity"),
        (
            &["--flyer", "gelatine", "--velocity=100", "--radius=-6e-3"][..],
            "--radius",
        ),
        (
            &["--flyer", "gelatine", "--velocity=100", "--radius=nan"][..],
            "--radius",
        ),
        (
            &["--flyer", "gelatine", "--velocity=100", "--length=0"][..],
            "--length",
        ),
        (
            &[
                "--flyer",
                "gelatine",
                "--target",
                "al2024",
                "--velocity=100",
            ][..],
            "--target",
        ),
    ] {
        let mut args = vec!["shock", "--rigid-wall"];
        args.extend_from_slice(extra);
        let o = hugoniot(&args, dir.path());
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}:\n{}", describe(&o));
        assert!(err.contains(needle), "{args:?}:\n{}", describe(&o));
        assert!(!err.contains("panicked"), "{}", describe(&o));
        assert!(o.stdout.is_empty(), "{}", describe(&o));
    }
}

/// --radius/--length without --rigid-wall are usage errors (exit 1), as before; without
/// --rigid-wall, --flyer and --target are still required.
#[test]
fn shock_rigid_wall_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &[
            "shock",
            "--flyer",
            "al2024",
            "--target",
            "al2024",
            "--velocity",
            "100",
            "--radius",
            "6e-3",
        ][..],
        &[
            "shock",
            "--flyer",
            "al2024",
            "--velocity",
            "100",
            "--length=1",
        ][..],
        &["shock", "--flyer", "al2024", "--velocity", "100"][..],
        &["shock", "--target", "al2024", "--velocity", "100"][..],
    ] {
        let o = hugoniot(args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{args:?}:\n{}", describe(&o));
        assert!(!text(&o.stderr).contains("panicked"));
    }
}

// ---------------------------------------------------------------------------------------
// 7. Arguments.
// ---------------------------------------------------------------------------------------

#[test]
fn zero_threads_is_refused() {
    let (o, _dir, out) = run_scenario(&tiny(), &["--threads", "0"]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(
        err.contains("--threads"),
        "stderr does not name --threads:\n{}",
        describe(&o)
    );
    assert!(!err.contains("panicked"));
    assert!(
        !out.exists(),
        "the output directory was created for --threads 0"
    );
}

#[test]
fn usage_errors_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["frobnicate"][..],
        &["run"][..],
        &["run", "x.toml", "--threads", "many"][..],
        &[][..],
    ] {
        let o = hugoniot(args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{args:?}:\n{}", describe(&o));
        assert!(!text(&o.stderr).contains("panicked"));
    }
}

#[test]
fn help_and_version_exit_0() {
    let dir = tempfile::tempdir().unwrap();
    for args in [["--help"], ["--version"]] {
        let o = hugoniot(&args, dir.path());
        assert_eq!(o.status.code(), Some(0), "{args:?}:\n{}", describe(&o));
        assert!(!o.stdout.is_empty());
    }
}

/// `hugoniot shock` with strength: docs/validation.md V2's uniaxial-strain state of Al 2024 at
/// u = 500 m/s (sigma_xx 8.4526 GPa, pressure 8.2526 GPa, HEL 0.6297 GPa, C_L 6450 m/s).
#[test]
fn shock_reports_the_elastic_plastic_state_of_v2() {
    let out = Command::new(env!("CARGO_BIN_EXE_hugoniot"))
        .args([
            "shock",
            "--flyer",
            "al2024",
            "--target",
            "al2024",
            "--velocity",
            "1000",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let value = |label: &str| -> f64 {
        let line = text
            .lines()
            .rev()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no `{label}` line in\n{text}"));
        line.split_whitespace()
            .rev()
            .nth(1)
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!((value("sigma_xx") / 8.4526 - 1.0).abs() < 1e-4, "{text}");
    assert!(
        (value("pressure (mean stress)") / 8.2526 - 1.0).abs() < 1e-4,
        "{text}"
    );
    assert!(
        (value("HEL sigma_HEL") / 0.6297 - 1.0).abs() < 1e-3,
        "{text}"
    );
    assert!(
        (value("longitudinal speed C_L") / 6450.0 - 1.0).abs() < 1e-3,
        "{text}"
    );
}

// ---------------------------------------------------------------------------------------
// 8. Speed: `hugoniot bench` and the stage clocks (no timed assertions).
// ---------------------------------------------------------------------------------------

/// `hugoniot bench` with `args` and `--json bench.json` in `dir`: its output, once it has
/// exited with 0, and the JSON it wrote.
fn bench_json(args: &[&str], dir: &Path) -> (Output, serde_json::Value) {
    let mut all = vec!["bench"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--json", "bench.json"]);
    let o = hugoniot(&all, dir);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let doc = serde_json::from_slice(&std::fs::read(dir.join("bench.json")).unwrap()).unwrap();
    (o, doc)
}

/// `bench --case plate-1d --threads 1 --steps 4 --json F`: one run of V1 (4400 particles,
/// with strength) for 4 steps, every figure present and sane.
#[test]
fn bench_plate_1d_writes_json() {
    let dir = tempfile::tempdir().unwrap();
    let (o, doc) = bench_json(
        &["--case", "plate-1d", "--threads", "1", "--steps", "4"],
        dir.path(),
    );
    let out = text(&o.stdout);
    assert!(
        out.lines().any(|l| l.starts_with("plate-1d")),
        "no plate-1d row:\n{}",
        describe(&o)
    );
    let runs = doc["runs"].as_array().expect("runs array");
    assert_eq!(runs.len(), 1, "{doc}");
    // The machine the figures are from: the CPU and the pair loops' instruction set.
    let isa = doc["vector_instructions"]
        .as_str()
        .expect("vector_instructions");
    assert!(["baseline", "avx2", "avx512"].contains(&isa), "{doc}");
    assert!(doc["cpu"].as_str().is_some_and(|c| !c.is_empty()), "{doc}");
    assert!(
        out.lines()
            .next()
            .is_some_and(|l| l.starts_with("machine: ") && l.contains(isa)),
        "no machine line first:\n{}",
        describe(&o)
    );
    let r = &runs[0];
    // The clock probe: one figure per worker thread, taken just before the run, a clock
    // a core can have (on x86-64; elsewhere none), and on the run's row and the machine
    // line.
    let clocks = r["clock_probe_ghz"]
        .as_array()
        .expect("clock_probe_ghz array");
    if cfg!(target_arch = "x86_64") {
        assert_eq!(clocks.len(), 1, "one probe per worker: {r}");
        let ghz = clocks[0].as_f64().expect("a number");
        assert!(ghz > 0.1 && ghz < 10.0, "clock probe {ghz} GHz: {r}");
        let row = out.lines().find(|l| l.starts_with("plate-1d")).unwrap();
        assert!(
            row.ends_with(&format!("clock {ghz:.2} GHz")),
            "no clock on the row: {row}"
        );
        assert!(
            out.lines().next().unwrap().contains("clock probe"),
            "no clock probe on the machine line:\n{out}"
        );
    } else {
        assert!(clocks.is_empty(), "{r}");
    }
    assert_eq!(r["case"], "plate-1d", "{r}");
    assert_eq!(r["dimension"].as_u64(), Some(1), "{r}");
    assert_eq!(r["threads"].as_u64(), Some(1), "{r}");
    assert_eq!(r["particles"].as_u64(), Some(4400), "{r}");
    assert_eq!(r["steps"].as_u64(), Some(4), "{r}");
    let num = |k: &str| {
        r[k].as_f64()
            .unwrap_or_else(|| panic!("`{k}` is not a number in {r}"))
    };
    let wall = num("wall_seconds");
    assert!(wall > 0.0 && wall.is_finite(), "{r}");
    let pss = num("particle_steps_per_second");
    assert!((pss * wall / (4400.0 * 4.0) - 1.0).abs() < 1e-9, "{r}");
    // 1D, h = 1.2 dx, support 2h, variable h: about 4-5 neighbours.
    let nb = num("mean_neighbours");
    assert!(nb > 3.0 && nb < 8.0, "mean neighbours {nb}: {r}");
    assert!(
        (num("pair_interactions_per_second") / (pss * nb) - 1.0).abs() < 1e-9,
        "{r}"
    );
    if cfg!(target_os = "linux") {
        let mem = num("memory_per_particle_bytes");
        assert!(mem > 100.0 && mem < 1e7, "memory per particle {mem} B: {r}");
        assert!(num("peak_rss_bytes") >= mem * 4400.0 * 0.999, "{r}");
    }
    let names = [
        "neighbour_search",
        "pass1_kinematics",
        "constitutive",
        "pass2_momentum_energy",
        "integration",
        "output",
    ];
    let mut share_sum = 0.0;
    let mut seconds_sum = 0.0;
    for k in names {
        let s = r["stage_seconds"][k]
            .as_f64()
            .unwrap_or_else(|| panic!("no stage_seconds.{k}: {r}"));
        let f = r["stage_share"][k]
            .as_f64()
            .unwrap_or_else(|| panic!("no stage_share.{k}: {r}"));
        assert!(s >= 0.0 && (0.0..=1.0).contains(&f), "{k}: {r}");
        seconds_sum += s;
        share_sum += f;
    }
    assert!(
        (share_sum - 1.0).abs() < 1e-9,
        "shares sum to {share_sum}: {r}"
    );
    // The stages are timed inside the timed steps: they cannot add up to more.
    assert!(
        seconds_sum > 0.0 && seconds_sum <= wall * 1.0001,
        "stages {seconds_sum} s, wall {wall} s: {r}"
    );
    // Fixed-step runs drive the solver directly: no output stage.
    assert_eq!(r["stage_seconds"]["output"].as_f64(), Some(0.0), "{r}");
}

#[test]
fn bench_unknown_case_is_refused_with_the_list() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(
        &["bench", "--case", "plate-4d", "--json", "b.json"],
        dir.path(),
    );
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(!err.contains("panicked"), "{}", describe(&o));
    for c in ["plate-4d", "plate-1d", "plate-2d", "impact-3d"] {
        assert!(
            err.contains(c),
            "stderr does not name `{c}`:\n{}",
            describe(&o)
        );
    }
    assert!(!dir.path().join("b.json").exists());
    let o = hugoniot(&["bench", "--threads", "0"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(text(&o.stderr).contains("--threads"), "{}", describe(&o));
    let o = hugoniot(&["bench", "--threads", "many"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", describe(&o));
    let o = hugoniot(&["bench", "--repeat", "0"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
    assert!(text(&o.stderr).contains("--repeat"), "{}", describe(&o));
}

/// `bench --repeat 3`: every repetition's wall time is kept, and the figures reported are
/// those of the fastest of them. On 2 threads, so the clock is probed on both workers.
#[test]
fn bench_repeat_reports_the_fastest_run() {
    let dir = tempfile::tempdir().unwrap();
    let (o, doc) = bench_json(
        &[
            "--case",
            "plate-1d",
            "--threads",
            "2",
            "--steps",
            "2",
            "--repeat",
            "3",
        ],
        dir.path(),
    );
    let runs = doc["runs"].as_array().expect("runs array");
    assert_eq!(runs.len(), 1, "one row per case and thread count: {doc}");
    let r = &runs[0];
    assert_eq!(r["repeats"].as_u64(), Some(3), "{r}");
    let walls: Vec<f64> = r["repeat_wall_seconds"]
        .as_array()
        .expect("repeat_wall_seconds")
        .iter()
        .map(|w| w.as_f64().unwrap())
        .collect();
    assert_eq!(walls.len(), 3, "{r}");
    let best = walls.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(r["wall_seconds"].as_f64(), Some(best), "{r}");
    let pss = r["particle_steps_per_second"].as_f64().unwrap();
    assert!((pss * best / (4400.0 * 2.0) - 1.0).abs() < 1e-9, "{r}");
    let row = text(&o.stdout)
        .lines()
        .find(|l| l.starts_with("plate-1d"))
        .map(str::to_string)
        .unwrap_or_default();
    assert!(row.contains("fastest of 3"), "{}", describe(&o));
    let clocks = r["clock_probe_ghz"].as_array().expect("clock_probe_ghz");
    let want = if cfg!(target_arch = "x86_64") { 2 } else { 0 };
    assert_eq!(clocks.len(), want, "a probe on each worker: {r}");
}

/// `bench` without `--threads` runs each case on 1 thread and on all cores; the run on all
/// cores then gets each stage's speed-up over the 1-thread run (the 1-thread seconds over
/// its own), in the JSON and on a line under its row.
#[test]
fn bench_on_all_cores_gives_each_stage_its_speed_up() {
    let dir = tempfile::tempdir().unwrap();
    let (o, doc) = bench_json(&["--case", "plate-1d", "--steps", "3"], dir.path());
    let runs = doc["runs"].as_array().expect("runs array");
    let all = doc["available_threads"]
        .as_u64()
        .expect("available_threads");
    let out = text(&o.stdout);
    let line = out.lines().find(|l| l.contains("by stage"));
    assert!(
        runs[0].get("stage_speed_up").is_none(),
        "the 1-thread run has none: {doc}"
    );
    if all < 2 {
        assert_eq!(runs.len(), 1, "{doc}");
        assert!(line.is_none(), "{}", describe(&o));
        return;
    }
    assert_eq!(runs.len(), 2, "1 thread and all cores: {doc}");
    let (one, many) = (&runs[0], &runs[1]);
    assert_eq!(one["threads"].as_u64(), Some(1));
    let ups = many["stage_speed_up"]
        .as_object()
        .expect("stage_speed_up on the run on all cores");
    // Every stage both runs timed (the passes and the neighbour search always are), each
    // the ratio of the two runs' seconds.
    for stage in ["neighbour_search", "pass2_momentum_energy", "integration"] {
        assert!(ups.contains_key(stage), "{stage} missing: {many}");
    }
    for (stage, x) in ups {
        let (a, b) = (
            one["stage_seconds"][stage].as_f64().unwrap(),
            many["stage_seconds"][stage].as_f64().unwrap(),
        );
        let x = x.as_f64().expect("a number");
        assert!(x.is_finite() && x > 0.0, "{stage}: {x}");
        assert!(
            (x * b / a - 1.0).abs() < 1e-12,
            "{stage}: {x} against {a} / {b}"
        );
    }
    let line = line.expect("a line of the stages' speed-ups");
    assert!(line.contains(" p2 x") && line.contains("nbr x"), "{line}");
    // The efficiency, as measured and at the 1-thread run's clock (the slowest workers').
    let pss = |r: &serde_json::Value| r["particle_steps_per_second"].as_f64().unwrap();
    let threads = many["threads"].as_f64().unwrap();
    let eff = many["efficiency_percent"]
        .as_f64()
        .expect("efficiency_percent");
    assert!(
        (eff - 100.0 * pss(many) / pss(one) / threads).abs() < 1e-9,
        "{eff}: {many}"
    );
    let slowest = |r: &serde_json::Value| {
        r["clock_probe_ghz"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|c| c.as_f64())
            .fold(f64::INFINITY, f64::min)
    };
    match many.get("efficiency_at_equal_clocks_percent") {
        Some(e) => {
            let e = e.as_f64().unwrap();
            let want = eff * slowest(one) / slowest(many);
            assert!((e - want).abs() < 1e-9 * want, "{e} against {want}");
        }
        None => {
            if cfg!(target_arch = "x86_64") {
                panic!("x86-64 probes the clock: {many}");
            }
        }
    }
}

/// `bench --clock-only --threads 2`: one clock per worker, in GHz, and nothing else run;
/// with a case it is refused.
#[test]
fn bench_clock_only_probes_every_worker() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(&["bench", "--clock-only", "--threads", "2"], dir.path());
    if !cfg!(target_arch = "x86_64") {
        assert_eq!(o.status.code(), Some(2), "{}", describe(&o));
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let out = text(&o.stdout);
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix("clock probe: "))
        .unwrap_or_else(|| panic!("no clock line:\n{}", describe(&o)));
    let (list, _) = line.split_once(" GHz").expect("GHz");
    let ghz: Vec<f64> = list
        .split_whitespace()
        .map(|g| g.parse().unwrap())
        .collect();
    assert_eq!(ghz.len(), 2, "{line}");
    assert!(ghz.iter().all(|&g| g > 0.1 && g < 10.0), "{line}");
    assert!(ghz[0] <= ghz[1], "slowest first: {line}");
    assert_eq!(out.lines().count(), 1, "only the clock:\n{out}");
    for (flag, value) in [("--case", "plate-2d"), ("--repeat", "3")] {
        let o = hugoniot(&["bench", "--clock-only", flag, value], dir.path());
        assert_ne!(o.status.code(), Some(0), "{}", describe(&o));
        assert!(text(&o.stderr).contains(flag), "{}", describe(&o));
    }
}

/// The impact-3d scenario ships as an example (and so parses: `example` prints it as is).
#[test]
fn bench_impact_3d_is_a_shipped_example() {
    let dir = tempfile::tempdir().unwrap();
    let o = hugoniot(&["example"], dir.path());
    assert!(
        text(&o.stdout).contains("bench_impact_3d"),
        "{}",
        describe(&o)
    );
    let o = hugoniot(&["example", "bench_impact_3d"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let shipped = std::fs::read_to_string(examples_dir().join("bench_impact_3d.toml")).unwrap();
    assert_eq!(text(&o.stdout), shipped);
}

/// summary.json of a run carries the seconds per stage; they add up to at most the wall
/// time of the time loop, and the output stage is timed.
#[test]
fn bench_stage_seconds_in_the_run_summary() {
    let (o, _dir, out) = run_scenario(&tiny(), &["--threads", "1", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let stages = s["stage_seconds"]
        .as_object()
        .unwrap_or_else(|| panic!("no stage_seconds in {s}"));
    // serde_json maps are sorted by key.
    let names: Vec<&str> = stages.keys().map(|k| k.as_str()).collect();
    assert_eq!(
        names,
        [
            "constitutive",
            "integration",
            "neighbour_search",
            "output",
            "pass1_kinematics",
            "pass2_momentum_energy",
        ],
        "{s}"
    );
    let sum: f64 = stages.values().map(|v| v.as_f64().unwrap()).sum();
    let wall = s["wall_seconds"].as_f64().unwrap();
    assert!(stages.values().all(|v| v.as_f64().unwrap() >= 0.0), "{s}");
    assert!(
        sum > 0.0 && sum <= wall * 1.0001,
        "stages {sum} s, wall {wall} s: {s}"
    );
    assert!(stages["output"].as_f64().unwrap() > 0.0, "{s}");
}
