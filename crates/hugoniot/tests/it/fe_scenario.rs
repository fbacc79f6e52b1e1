//! Finite-element bodies from a scenario file: the keys, their errors, and a run that
//! writes the hexahedral snapshots VTK's reader opens.

use hugoniot::scenario::{self, ScenarioError};

/// Water falling onto an ABS plate (3D), small enough to run in a second.
pub(crate) const DROP: &str = r#"title = "water on an ABS plate"
dimension = 3

[time]
end = 2.0e-6
output_every = 1.0e-6

[[bodies]]
name = "water"
material = "water"
shape = { box = { min = [0.0, 0.0, 0.0], max = [2.0e-3, 2.0e-3, 2.0e-3] } }
spacing = 5.0e-4
velocity = [0.0, 0.0, -20.0]

[[bodies]]
name = "plate"
material = "abs"
shape = { box = { min = [-1.0e-3, -1.0e-3, -1.0e-3], max = [3.0e-3, 3.0e-3, 0.0] } }
discretization = "fe_hex"
elements = { size = 5.0e-4 }

[[contacts]]
between = ["water", "plate"]
"#;

fn err(text: &str) -> ScenarioError {
    match scenario::parse(text, None) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

fn with(from: &str, to: &str) -> String {
    assert_eq!(DROP.matches(from).count(), 1, "`{from}` must occur once");
    DROP.replacen(from, to, 1)
}

#[test]
fn fe_keys_parse_and_echo() {
    let loaded = scenario::parse(DROP, None).unwrap();
    let sc = &loaded.scenario;
    assert_eq!(sc.contacts.len(), 1);
    assert_eq!(sc.contacts[0].between, [0, 1]);
    assert_eq!(sc.contacts[0].gap, 2.5e-4);
    assert_eq!(sc.contacts[0].stiffness, 0.1);
    assert_eq!(sc.contacts[0].friction, 0.0);
    let echo = hugoniot::scenario::to_toml(sc);
    assert!(echo.contains("discretization = \"fe_hex\""), "{echo}");
    assert!(echo.contains("[[contacts]]"), "{echo}");
    // The echo parses back to the same scenario.
    let again = scenario::parse(&echo, None).unwrap();
    assert_eq!(again.scenario.bodies, sc.bodies);
    assert_eq!(again.scenario.contacts, sc.contacts);
}

#[test]
fn contacts_between_two_fe_bodies_and_with_friction_parse_and_echo() {
    // A second plate under the first; the SPH contact in the reverse order, with friction.
    let text = DROP.replace(
        "[[contacts]]\nbetween = [\"water\", \"plate\"]\n",
        r#"[[bodies]]
name = "base"
material = "abs"
shape = { box = { min = [-1.0e-3, -1.0e-3, -3.0e-3], max = [3.0e-3, 3.0e-3, -1.0e-3] } }
discretization = "fe_hex"
elements = { size = 1.0e-3 }

[[contacts]]
between = ["plate", "water"]
friction = 0.3

[[contacts]]
between = ["plate", "base"]
"#,
    );
    let loaded = scenario::parse(&text, None).unwrap();
    let sc = &loaded.scenario;
    assert_eq!(sc.contacts.len(), 2);
    assert_eq!(sc.contacts[0].between, [0, 1]);
    assert_eq!(sc.contacts[0].friction, 0.3);
    assert_eq!(sc.contacts[1].between, [1, 2]);
    // Half the smaller element size.
    assert_eq!(sc.contacts[1].gap, 2.5e-4);
    let again = scenario::parse(&hugoniot::scenario::to_toml(sc), None).unwrap();
    assert_eq!(again.scenario.contacts, sc.contacts);
    let sim = hugoniot::simulation::Simulation::<3>::new(&loaded).unwrap();
    assert_eq!(sim.fe_contacts.len(), 1);
    assert_eq!(sim.fe_contacts[0].friction, 0.3);
    assert_eq!(sim.fe_fe_contacts.len(), 1);
    assert_eq!(sim.fe_fe_contacts[0].bodies, [0, 1]);
}

#[test]
fn fe_errors_name_their_key() {
    let e = err(&with(
        "between = [\"water\", \"plate\"]",
        "between = [\"water\", \"plat\"]",
    ));
    assert_eq!(e.key, "contacts[0].between", "{e}");
    assert!(e.to_string().contains("unknown body \"plat\""), "{e}");
    let e = err(&with(
        "between = [\"water\", \"plate\"]",
        "between = [\"water\", \"water\"]",
    ));
    assert!(e.to_string().contains("two SPH bodies"), "{e}");
    let e = err(&with(
        "between = [\"water\", \"plate\"]",
        "between = [\"plate\", \"plate\"]",
    ));
    assert_eq!(e.key, "contacts[0].between", "{e}");
    assert!(
        e.to_string().contains("the same finite-element body"),
        "{e}"
    );
    let e = err(&with(
        "between = [\"water\", \"plate\"]",
        "between = [\"water\", \"plate\"]\nfriction = -0.1",
    ));
    assert_eq!(e.key, "contacts[0].friction", "{e}");
    let e = err(&with("material = \"abs\"", "material = \"water\""));
    assert_eq!(e.key, "bodies[1].material", "{e}");
    assert!(e.to_string().contains("no strength"), "{e}");
    let e = err(&with("elements = { size = 5.0e-4 }", ""));
    assert_eq!(e.key, "bodies[1].elements", "{e}");
    let e = err(&with(
        "discretization = \"fe_hex\"",
        "discretization = \"fe_tet\"",
    ));
    assert_eq!(e.key, "bodies[1].discretization", "{e}");
    let e = err(&with(
        "spacing = 5.0e-4\n",
        "spacing = 5.0e-4\nelements = { size = 1e-3 }\n",
    ));
    assert_eq!(e.key, "bodies[0].elements", "{e}");
    let e = err(&DROP.replace("dimension = 3", "dimension = 2"));
    assert!(
        e.to_string().contains("three-dimensional") || e.key.contains("bodies"),
        "{e}"
    );
}

#[test]
fn fe_run_writes_hexahedral_snapshots() {
    let loaded = scenario::parse(DROP, None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = hugoniot::run::RunOptions {
        output: Some(dir.path().to_path_buf()),
        ..Default::default()
    };
    let summary = hugoniot::run::run(&loaded, &opts, &mut |_| {})
        .unwrap_or_else(|e| panic!("run failed: {e}"));
    // The summary's FE figures: nothing failed at 20 m/s; the hourglass work is reported.
    assert_eq!(summary.metrics.get("fe.plate.failed_elements"), Some(&0.0));
    assert!(summary.metrics.contains_key("fe.plate.hourglass_energy"));
    assert!(!summary.metrics.contains_key("fe.plate.first_failure_time"));
    let history = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    assert!(
        history
            .lines()
            .next()
            .unwrap()
            .ends_with("hourglass_energy,fe_max_von_mises,fe_failed_elements"),
        "{history}"
    );
    let last = dir.path().join("snapshots/fe_plate_000002.vtu");
    assert!(last.exists(), "no {}", last.display());
    assert!(dir.path().join("fe_plate.pvd").exists());
    let text = std::fs::read(&last).unwrap();
    let head = String::from_utf8_lossy(&text[..text.len().min(4000)]).to_string();
    // 8 x 8 x 2 elements of 0.5 mm.
    assert!(head.contains("NumberOfCells=\"128\""), "{head}");
    assert!(head.contains("Name=\"von_mises\""), "{head}");
    // VTK's own reader (the library ParaView is built on), where its Python module is
    // installed: under CI (CI=true) a missing module is a failure.
    let have_vtk = std::process::Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have_vtk {
        assert!(
            std::env::var("CI").is_err(),
            "CI must have the vtk wheel (.ci/run installs it)"
        );
        eprintln!(
            "SKIPPED: VTK is not installed here; `python3 -m pip install vtk` to run this check"
        );
        return;
    }
    let script = r#"
import sys, vtk
r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()
g = r.GetOutput()
types = {g.GetCellType(i) for i in range(g.GetNumberOfCells())}
vm = g.GetCellData().GetArray("von_mises")
print(g.GetNumberOfCells(), g.GetNumberOfPoints(), sorted(types), vm.GetNumberOfTuples(), max(vm.GetValue(i) for i in range(vm.GetNumberOfTuples())) > 0)
"#;
    let out = std::process::Command::new("python3")
        .args(["-c", script, last.to_str().unwrap()])
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "VTK: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(said.trim(), "128 243 [12] 128 True", "VTK read: {said}");
}
