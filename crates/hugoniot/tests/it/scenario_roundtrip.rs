//! Scenario echo round trip (`parse(to_toml(s)) == s`) and a no-panic property test.

use hugoniot::scenario::{self, parse, parse_unchecked, to_toml};
use proptest::prelude::*;

/// A 3D scenario touching most keys, with non-default values.
const FULL_3D: &str = r#"title = "everything \"quoted\""
dimension = 3

[time]
end = 2.5e-5
cfl = 0.25
dt_max = 1.0e-7
history_every = 3.3e-9

[sph]
kernel = "wendland_c2"
h_factor = 1.3
variable_h = true
h_limits = [0.5, 1.5]
density = "summation"
viscosity = { alpha = 1.5, beta = 2.0 }
xsph = 0.1
gradient_correction = true

[materials.steel]
density = 7850
specific_heat = 477.0
viscosity = 0.0
eos = { model = "linear_polynomial", c1 = 1.6e11, c2 = 2e11 }

[materials.water]
density = 998.2
eos = { model = "tait", c0 = 1480.0 }
failure = { model = "none" }  # the library water cavitates; this version runs no failure model

[materials.gas]
density = 1.2
eos = { model = "stiffened_gas", gamma = 1.4, p_inf = 0 }

[[bodies]]
name = "ball"
material = "steel"
shape = { sphere = { center = [0.0, 0.0, 0.01], radius = 0.005 } }
spacing = 5.0e-4
velocity = [0.0, 0.0, -300.0]
angular_velocity = [0.0, 10.0, 0.0]
rotate = { axis = [0.0, 1.0, 0.0], degrees = 3.0 }
translate = [1e-3, 0.0, 0.0]
temperature = 300
internal_energy = 12.5
lattice_origin = [0.0, 0.0, 0.0]

[[bodies]]
name = "pool"
material = "water"
shape = { difference = [ { box = { min = [-0.1, -0.1, -0.1], max = [0.1, 0.1, 0.0] } }, { union = [ { cylinder = { base = [0.0, 0.0, -0.05], axis = [0.0, 0.0, 1.0], radius = 0.01, length = 0.02 } }, { capsule = { base = [0.0, 0.0, -0.09], axis = [1.0, 0.0, 0.0], radius = 0.002, length = 0.01 } }, { shell = { center = [0.05, 0.05, -0.05], outer_radius = 0.01, thickness = 0.002 } } ] } ] }
spacing = 1.0e-3

[[bodies]]
name = "air"
material = "gas"
shape = { box = { min = [-0.1, -0.1, 0.0], max = [0.1, 0.1, 0.05] } }
spacing = 2.0e-3
internal_energy = 2.5e5

[[probes]]
name = "p1"
at = [0.0, 0.0, -0.01]
follow = "point"
fields = ["pressure", "velocity_z", "stress"]

[[probes]]
name = "p2"
at = [0.0, 0.0, 0.01]

[[profiles]]
name = "axis"
from = [0.0, 0.0, -0.1]
to = [0.0, 0.0, 0.05]
points = 301

[output]
directory = "runs/full 3d"
snapshot_fields = ["pressure", "body", "smoothing_length"]
plots = false
"#;

fn roundtrip(text: &str, checked: bool) {
    let a = if checked {
        parse(text, None)
    } else {
        parse_unchecked(text, None)
    }
    .unwrap_or_else(|e| panic!("{e}"))
    .scenario;
    let echoed = to_toml(&a);
    let b = parse_unchecked(&echoed, None)
        .unwrap_or_else(|e| panic!("echo does not parse: {e}\n{echoed}"))
        .scenario;
    assert_eq!(a, b, "echo:\n{echoed}");
    // The echo is a fixed point.
    assert_eq!(to_toml(&b), echoed);
}

#[test]
fn full_3d_roundtrips() {
    roundtrip(FULL_3D, true);
    let s = parse(FULL_3D, None).unwrap().scenario;
    // Only used materials, in first-use order.
    let names: Vec<_> = s.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["steel", "water", "gas"]);
    assert_eq!(s.time.output_every, 2.5e-6);
    assert_eq!(s.sph.viscosity.eta, 0.1);
}

#[test]
fn walls_symmetry_strength_and_failure_roundtrip() {
    let text = format!(
        "{}\n[[walls]]\nname = \"floor\"\npoint = [0.0, 0.0, -0.1]\nnormal = [0.0, 0.0, 1.0]\n\
         extent = [0.2, 0.2]\ncontact = {{ model = \"repulsive\" }}\nfriction = 0.2\ngauge_cell = 1e-3\n\
         [[symmetry_planes]]\npoint = [0.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\n",
        FULL_3D.replace(
            "failure = { model = \"none\" }  # the library water cavitates; this version runs no failure model",
            "\
             strength = { model = \"johnson_cook\", shear_modulus = 1e9, a = 1, b = 2, n = 0.3, c = 0.01, m = 1, melt_temperature = 1700 }\n\
             failure = { model = \"pressure_cutoff\", min_pressure = -1e6 }",
        )
        .replace("gradient_correction = true", "gradient_correction = true\nartificial_stress = true")
    );
    // Every feature here runs now.
    assert!(parse(&text, None).is_ok());
    roundtrip(&text, false);
}

#[test]
fn library_merge_roundtrips() {
    if hugoniot::material::library::lookup("al2024").is_none() {
        return;
    }
    let text =
        "dimension = 1\n[time]\nend = 1e-6\n[[bodies]]\nname = \"a\"\nmaterial = \"al2024\"\n\
                shape = { box = { min = [0.0], max = [1e-3] } }\nspacing = 1e-5\n";
    roundtrip(text, false);
}

const BASE: &str = r#"title = "t"
dimension = 2
[time]
end = 1e-5
[sph]
h_limits = [0.2, 2.0]
artificial_stress = false
[materials.m]
density = 1000
eos = { model = "mie_gruneisen", c0 = 1, s = 1, gamma0 = 1 }
[[bodies]]
name = "b"
material = "m"
shape = { union = [ { box = { min = [0, 0], max = [1, 1] } }, { sphere = { center = [0, 0], radius = 1 } } ] }
spacing = 0.1
angular_velocity = [1.0]
[[probes]]
name = "p"
at = [0.5, 0.5]
[[profiles]]
name = "q"
from = [0, 0]
to = [1, 1]
points = 10
"#;

#[test]
fn base_is_valid() {
    roundtrip(BASE, true);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Mutations of a valid scenario (delete, insert, replace a span) never panic.
    #[test]
    fn mutated_text_never_panics(
        start in 0usize..BASE.len(),
        len in 0usize..12,
        insert in "[ -~\n]{0,8}",
    ) {
        let bytes = BASE.as_bytes();
        let end = (start + len).min(bytes.len());
        let mut t = Vec::from(&bytes[..start]);
        t.extend_from_slice(insert.as_bytes());
        t.extend_from_slice(&bytes[end..]);
        let text = String::from_utf8_lossy(&t);
        let _ = scenario::parse(&text, None);
        if let Ok(l) = scenario::parse_unchecked(&text, None) {
            // Whatever parses echoes back to the same scenario.
            let back = parse_unchecked(&to_toml(&l.scenario), None);
            prop_assert_eq!(back.map(|b| b.scenario).ok(), Some(l.scenario));
        }
    }

    /// Arbitrary text never panics.
    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        let _ = scenario::parse(&text, None);
    }
}
