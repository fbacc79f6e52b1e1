//! Scenario parser: a valid full example, and one test per error class, each checking
//! the key path and the line of the error.

use hugoniot::eos::Eos;
use hugoniot::geometry::Shape;
use hugoniot::material::{Failure, Strength};
use hugoniot::scenario::{self, Field, Follow, ScenarioError};
use std::path::{Path, PathBuf};

/// The 1D Al 2024 plate impact (seed 000), material defined inline.
const PLATE: &str = r#"title = "Al 2024 plate impact, 1 km/s, hydrodynamic"
dimension = 1

[time]
end = 8.0e-6

[materials.al2024_inline]
density = 2785.0
eos = { model = "mie_gruneisen", c0 = 5328.0, s = 1.338, gamma0 = 2.0 }

[[bodies]]
name = "flyer"
material = "al2024_inline"
shape = { box = { min = [-5.0e-3], max = [0.0] } }
spacing = 1.25e-5
velocity = [1000.0]

[[bodies]]
name = "target"
material = "al2024_inline"
shape = { box = { min = [0.0], max = [50.0e-3] } }
spacing = 1.25e-5

[[probes]]
name = "free_surface"
at = [50.0e-3]
fields = ["velocity", "pressure"]

[[profiles]]
name = "axis"
from = [-5.0e-3]
to = [50.0e-3]
points = 2000
fields = ["pressure", "density"]
"#;

fn err(text: &str) -> ScenarioError {
    match scenario::parse(text, None) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

/// PLATE with `from` replaced by `to` (exactly once).
fn plate_with(from: &str, to: &str) -> String {
    assert_eq!(PLATE.matches(from).count(), 1, "`{from}` must occur once");
    PLATE.replacen(from, to, 1)
}

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let off = text.find(needle).expect("needle in text");
    text[..off].matches('\n').count() + 1
}

#[test]
fn plate_impact_parses_with_defaults() {
    let l = scenario::parse(PLATE, Some(Path::new("cases/plate_impact_1d.toml"))).unwrap();
    let s = &l.scenario;
    assert_eq!(s.title, "Al 2024 plate impact, 1 km/s, hydrodynamic");
    assert_eq!(s.dimension, 1);
    assert_eq!(s.time.end, 8.0e-6);
    assert_eq!(s.time.cfl, 0.3);
    assert_eq!(s.time.output_every, 8.0e-6 / 10.0);
    assert_eq!(s.time.dt_max, None);
    assert_eq!(s.time.history_every, None);
    assert_eq!(s.sph.kernel, scenario::KernelKind::CubicSpline);
    assert_eq!(s.sph.h_factor, 1.2);
    assert_eq!(s.sph.h_limits, [0.2, 2.0]);
    assert_eq!(s.sph.density, scenario::DensityMethod::Continuity);
    assert_eq!(
        s.sph.viscosity,
        scenario::Viscosity {
            alpha: 1.0,
            beta: 1.0,
            eta: 0.1,
            switch: scenario::ViscositySwitch::None,
        }
    );
    assert_eq!(s.sph.xsph, 0.0);
    assert!(s.sph.artificial_stress.is_none());
    assert!(!s.sph.variable_h && !s.sph.gradient_correction);

    assert_eq!(s.materials.len(), 1);
    let m = &s.materials[0];
    assert_eq!(m.name, "al2024_inline");
    assert_eq!(m.density, 2785.0);
    assert_eq!(
        m.eos,
        Eos::MieGruneisen(hugoniot::eos::MieGruneisen {
            c0: 5328.0,
            s: 1.338,
            gamma0: 2.0,
            a: 0.0
        })
    );
    assert_eq!(m.strength, Strength::None);
    assert_eq!(m.failure, Failure::None);
    assert_eq!(m.viscosity, 0.0);

    assert_eq!(s.bodies.len(), 2);
    let (f, t) = (&s.bodies[0], &s.bodies[1]);
    assert_eq!(f.name, "flyer");
    assert_eq!(f.material, 0);
    assert_eq!(t.material, 0);
    assert_eq!(
        f.shape,
        Shape::Box {
            min: vec![-5.0e-3],
            max: vec![0.0]
        }
    );
    assert_eq!(
        t.shape,
        Shape::Box {
            min: vec![0.0],
            max: vec![50.0e-3]
        }
    );
    assert_eq!(f.spacing, 1.25e-5);
    assert_eq!(f.velocity, vec![1000.0]);
    assert_eq!(t.velocity, vec![0.0]);
    assert!(f.angular_velocity.is_empty());
    assert_eq!(f.translate, vec![0.0]);
    assert_eq!(f.temperature, 293.0);
    assert_eq!(f.internal_energy, 0.0);
    assert_eq!(f.lattice_origin, None);
    assert!(f.rotate.is_none());

    assert_eq!(s.probes.len(), 1);
    assert_eq!(s.probes[0].name, "free_surface");
    assert_eq!(s.probes[0].at, vec![50.0e-3]);
    assert_eq!(s.probes[0].follow, Follow::Particle);
    assert_eq!(s.probes[0].fields, vec![Field::Velocity, Field::Pressure]);
    assert_eq!(s.profiles.len(), 1);
    assert_eq!(s.profiles[0].points, 2000);
    assert_eq!(s.profiles[0].from, vec![-5.0e-3]);
    assert_eq!(s.profiles[0].to, vec![50.0e-3]);
    assert_eq!(s.profiles[0].fields, vec![Field::Pressure, Field::Density]);

    assert_eq!(s.output.directory, PathBuf::from("out/plate_impact_1d"));
    assert_eq!(
        s.output.snapshot_fields,
        vec![Field::Pressure, Field::Density, Field::Velocity]
    );
    assert!(s.output.plots);
    assert!(s.walls.is_empty() && s.symmetry_planes.is_empty());

    // Spans of nested keys.
    let sp = &l.spans.entries;
    assert_eq!(sp["time.end"], (line_of(PLATE, "end ="), 1));
    assert_eq!(sp["bodies[0].spacing"].0, line_of(PLATE, "spacing"));
    assert!(sp.contains_key("bodies[1].shape.box.max"));
    assert!(sp.contains_key("materials.al2024_inline.eos.c0"));
    assert!(sp.contains_key("probes[0].at"));
    assert_eq!(sp["profiles[0].points"].0, line_of(PLATE, "points"));
}

#[test]
fn default_output_directory_without_a_file() {
    let s = scenario::parse(PLATE, None).unwrap().scenario;
    assert_eq!(s.output.directory, PathBuf::from("out/scenario"));
}

#[test]
fn unknown_key_names_key_table_line_column_and_suggestion() {
    let text = plate_with("spacing = 1.25e-5\nvelocity", "spacng = 1.25e-5\nvelocity");
    let e = err(&text);
    assert_eq!(e.key, "bodies[0].spacng");
    assert_eq!(e.line, Some(line_of(&text, "spacng")));
    assert_eq!(e.column, Some(1));
    assert!(
        e.message.contains("spacng") && e.message.contains("bodies[0]"),
        "{e}"
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `spacing`?"));
    let shown = e.to_string();
    assert!(
        shown.contains(&format!("scenario:{}:1:", e.line.unwrap())),
        "{shown}"
    );
}

#[test]
fn unknown_key_far_from_everything_lists_accepted_keys() {
    let text = plate_with("end = 8.0e-6", "end = 8.0e-6\nzzzzz = 1");
    let e = err(&text);
    assert_eq!(e.key, "time.zzzzz");
    assert_eq!(e.line, Some(line_of(&text, "zzzzz")));
    let help = e.help.unwrap();
    assert!(
        help.contains("`cfl`") && help.contains("`output_every`"),
        "{help}"
    );
}

#[test]
fn unknown_key_in_nested_inline_table() {
    let text = plate_with("c0 = 5328.0, s", "c00 = 5328.0, s");
    let e = err(&text);
    assert_eq!(e.key, "materials.al2024_inline.eos.c00");
    assert_eq!(e.line, Some(line_of(&text, "c00")));
    assert_eq!(e.help.as_deref(), Some("did you mean `c0`?"));
}

#[test]
fn wrong_type_names_key_and_expected_type() {
    let text = plate_with("end = 8.0e-6", "end = \"8 us\"");
    let e = err(&text);
    assert_eq!(e.key, "time.end");
    assert_eq!(e.line, Some(line_of(&text, "end =")));
    assert!(
        e.message.contains("number") && e.message.contains("string"),
        "{e}"
    );
    // An integer is accepted where a float is expected.
    let ok = plate_with("end = 8.0e-6", "end = 1");
    assert_eq!(scenario::parse(&ok, None).unwrap().scenario.time.end, 1.0);
}

#[test]
fn missing_required_key_points_at_the_table() {
    let text = plate_with("end = 8.0e-6\n", "cfl = 0.5\n");
    let e = err(&text);
    assert_eq!(e.key, "time.end");
    assert_eq!(e.line, Some(line_of(&text, "[time]")));
    assert!(e.message.contains("missing"), "{e}");

    let text = plate_with(", gamma0 = 2.0", "");
    let e = err(&text);
    assert_eq!(e.key, "materials.al2024_inline.eos.gamma0");
    assert_eq!(e.line, Some(line_of(&text, "eos =")));

    let text = plate_with("dimension = 1\n", "");
    let e = err(&text);
    assert_eq!(e.key, "dimension");
    assert_eq!(e.line, Some(1));
}

#[test]
fn non_positive_density_spacing_and_end_time() {
    let text = plate_with("density = 2785.0", "density = -2785.0");
    let e = err(&text);
    assert_eq!(e.key, "materials.al2024_inline.density");
    assert_eq!(e.line, Some(line_of(&text, "density =")));
    assert!(e.message.contains("> 0"), "{e}");

    let text = plate_with("spacing = 1.25e-5\nvelocity", "spacing = 0.0\nvelocity");
    let e = err(&text);
    assert_eq!(e.key, "bodies[0].spacing");
    assert_eq!(e.line, Some(line_of(&text, "spacing = 0.0")));

    let text = plate_with("end = 8.0e-6", "end = 0");
    let e = err(&text);
    assert_eq!(e.key, "time.end");
    assert_eq!(e.line, Some(line_of(&text, "end = 0")));
}

#[test]
fn unknown_material_suggests_and_mentions_the_library() {
    let text = plate_with(
        "material = \"al2024_inline\"\nshape = { box = { min = [-5",
        "material = \"al2024_inlin\"\nshape = { box = { min = [-5",
    );
    let e = err(&text);
    assert_eq!(e.key, "bodies[0].material");
    assert_eq!(e.line, Some(line_of(&text, "al2024_inlin\"")));
    assert!(e.message.contains("al2024_inlin"), "{e}");
    let help = e.help.unwrap();
    assert!(help.contains("did you mean `al2024_inline`?"), "{help}");
    assert!(help.contains("hugoniot materials"), "{help}");
}

#[test]
fn vector_of_wrong_length_for_the_dimension() {
    let text = plate_with("velocity = [1000.0]", "velocity = [1000.0, 0.0]");
    let e = err(&text);
    assert_eq!(e.key, "bodies[0].velocity");
    assert_eq!(e.line, Some(line_of(&text, "velocity =")));
    assert!(e.message.contains("expected 1 component"), "{e}");

    let text = plate_with("at = [50.0e-3]", "at = [50.0e-3, 1.0, 2.0]");
    let e = err(&text);
    assert_eq!(e.key, "probes[0].at");
    assert_eq!(e.line, Some(line_of(&text, "at =")));
}

#[test]
fn cylinder_needs_3d() {
    let text = plate_with(
        "{ box = { min = [0.0], max = [50.0e-3] } }",
        "{ cylinder = { base = [0.0], axis = [1.0], radius = 1.0, length = 1.0 } }",
    );
    let e = err(&text);
    assert_eq!(e.key, "bodies[1].shape.cylinder");
    assert_eq!(e.line, Some(line_of(&text, "cylinder")));
    assert!(e.message.contains("dimension = 3"), "{e}");
}

#[test]
fn box_min_must_be_below_max() {
    let text = plate_with("max = [50.0e-3]", "max = [-1.0]");
    let e = err(&text);
    assert_eq!(e.key, "bodies[1].shape.box.max");
    assert_eq!(e.line, Some(line_of(&text, "max = [-1.0]")));
}

#[test]
fn unknown_field_and_bad_dimension() {
    let text = plate_with("\"velocity\", \"pressure\"", "\"velocty\"");
    let e = err(&text);
    assert_eq!(e.key, "probes[0].fields[0]");
    assert!(e.help.unwrap().contains("did you mean `velocity`?"));

    let text = plate_with("dimension = 1", "dimension = 4");
    let e = err(&text);
    assert_eq!(e.key, "dimension");
    assert_eq!(e.line, Some(2));
}

#[test]
fn duplicate_body_name() {
    let text = plate_with("name = \"target\"", "name = \"flyer\"");
    let e = err(&text);
    assert_eq!(e.key, "bodies[1].name");
    assert_eq!(e.line, Some(line_of(&text, "[[bodies]]\nname = \"flyer\"\nmaterial = \"al2024_inline\"\nshape = { box = { min = [0.0]") + 1));
}

#[test]
fn malformed_toml_has_line_and_column() {
    let text = plate_with(
        "spacing = 1.25e-5\nvelocity",
        "spacing = = 1.25e-5\nvelocity",
    );
    let e = err(&text);
    assert_eq!(e.key, "");
    assert_eq!(e.line, Some(line_of(&text, "spacing = =")));
    assert!(e.column.is_some());
    assert!(e.message.contains("TOML"), "{e}");
}

#[test]
fn strength_is_parsed_and_validated_in_full() {
    let text = plate_with(
        "gamma0 = 2.0 }",
        "gamma0 = 2.0 }\nstrength = { model = \"elastic_perfectly_plastic\", shear_modulus = 27.6e9, yield_stress = 0.3e9 }",
    );
    let l = scenario::parse(&text, None).unwrap();
    assert_eq!(
        l.scenario.materials[0].strength,
        Strength::ElasticPerfectlyPlastic(hugoniot::strength::ElasticPerfectlyPlastic {
            shear_modulus: 27.6e9,
            yield_stress: 0.3e9
        })
    );
    // A missing constant is an error at its key.
    let text = text.replace(", yield_stress = 0.3e9", "");
    let e = err(&text);
    assert_eq!(e.key, "materials.al2024_inline.strength.yield_stress");
}

#[test]
fn walls_and_symmetry_planes_parse_with_defaults_and_checks() {
    // Walls and symmetry planes run now: parsed with their defaults filled in.
    let text = format!("{PLATE}\n[[walls]]\nname = \"w\"\npoint = [0.0]\nnormal = [1.0]\n");
    let w = &scenario::parse(&text, None).unwrap().scenario.walls[0];
    assert_eq!(w.stiffness, 0.1);
    assert_eq!(w.contact, scenario::ContactModel::Penalty);
    assert_eq!(w.friction, 0.0);
    let text = format!(
        "{PLATE}\n[[walls]]\nname = \"w\"\npoint = [0.0]\nnormal = [1.0]\ncontact = {{ model = \"mirror\" }}\n"
    );
    let w = &scenario::parse(&text, None).unwrap().scenario.walls[0];
    assert_eq!(w.contact, scenario::ContactModel::Mirror);
    let text = format!(
        "{PLATE}\n[[walls]]\nname = \"w\"\npoint = [0.0]\nnormal = [1.0]\ncontact = {{ model = \"glue\" }}\n"
    );
    let e = err(&text);
    assert!(e.key.contains("contact.model"), "{}", e.key);
    let text = format!("{PLATE}\n[[symmetry_planes]]\npoint = [0.0]\nnormal = [0.0]\n");
    let e = err(&text);
    assert_eq!(e.key, "symmetry_planes[0].normal");

    let text = plate_with(
        "end = 8.0e-6",
        "end = 8.0e-6\n[sph]\nartificial_stress = { n = 6 }",
    );
    // Artificial stress runs now: parsed with its defaults filled in.
    let a = scenario::parse(&text, None)
        .unwrap()
        .scenario
        .sph
        .artificial_stress;
    assert_eq!(
        a,
        Some(scenario::ArtificialStress {
            epsilon: 0.3,
            n: 6.0
        })
    );
}

#[test]
fn library_material_merge() {
    let Some(lib) = hugoniot::material::library::lookup("al2024") else {
        return; // library not filled in yet
    };
    let text = PLATE
        .replace(
            "[materials.al2024_inline]\ndensity = 2785.0\n",
            "[materials.al2024]\ndensity = 2800.0\n",
        )
        .replace(
            "eos = { model = \"mie_gruneisen\", c0 = 5328.0, s = 1.338, gamma0 = 2.0 }\n",
            "",
        )
        .replace("\"al2024_inline\"", "\"al2024\"");
    let l = scenario::parse_unchecked(&text, None).unwrap();
    let m = &l.scenario.materials[0];
    assert_eq!(m.density, 2800.0);
    assert_eq!(m.eos, lib.eos);
    assert_eq!(m.strength, lib.strength);
    assert_eq!(m.source, lib.source);
}

#[test]
fn viscosity_switch_parses_echoes_and_is_checked() {
    let text = plate_with(
        "[time]\nend = 8.0e-6\n",
        "[time]\nend = 8.0e-6\n\n[sph]\nviscosity = { alpha = 1.5, beta = 3.0, switch = \"morris_monaghan\", alpha_min = 0.1 }\n",
    );
    let l = scenario::parse(&text, None).unwrap();
    assert_eq!(
        l.scenario.sph.viscosity.switch,
        scenario::ViscositySwitch::MorrisMonaghan {
            alpha_min: 0.1,
            decay: 0.2
        }
    );
    // The echo parses back to the same switch.
    let echo = scenario::to_toml(&l.scenario);
    let again = scenario::parse(&echo, None).unwrap();
    assert_eq!(again.scenario.sph.viscosity, l.scenario.sph.viscosity);
    // alpha_min above alpha, a switch parameter without the switch, an unknown switch.
    let e = err(&text.replace("alpha_min = 0.1", "alpha_min = 2.0"));
    assert!(e.to_string().contains("alpha_min"), "{e}");
    let e = err(&text.replace("switch = \"morris_monaghan\", ", ""));
    assert!(e.to_string().contains("alpha_min"), "{e}");
    assert!(e.to_string().contains("morris_monaghan"), "{e}");
    let e = err(&text.replace("morris_monaghan", "balsara"));
    assert!(e.to_string().contains("switch"), "{e}");
}

#[test]
fn density_diffusion_is_read_echoed_and_checked() {
    let text = plate_with(
        "[time]\nend = 8.0e-6\n",
        "[time]\nend = 8.0e-6\n\n[sph]\ndensity_diffusion = 0.1\n",
    );
    let l = scenario::parse(&text, None).unwrap();
    assert_eq!(l.scenario.sph.density_diffusion, 0.1);
    // Off unless asked.
    assert_eq!(
        scenario::parse(PLATE, None)
            .unwrap()
            .scenario
            .sph
            .density_diffusion,
        0.0
    );
    // The echo parses back to the same delta.
    let again = scenario::parse(&scenario::to_toml(&l.scenario), None).unwrap();
    assert_eq!(again.scenario.sph.density_diffusion, 0.1);
    // Out of range, and with summation density (which has no density rate to diffuse).
    let e = err(&text.replace("density_diffusion = 0.1", "density_diffusion = -0.1"));
    assert!(e.to_string().contains("sph.density_diffusion"), "{e}");
    assert!(e.to_string().contains("[0, 1]"), "{e}");
    let e = err(&text.replace(
        "density_diffusion = 0.1",
        "density_diffusion = 0.1\ndensity = \"summation\"",
    ));
    assert!(e.to_string().contains("sph.density_diffusion"), "{e}");
    assert!(e.to_string().contains("summation"), "{e}");
}
