#![allow(clippy::result_large_err)]
//! Fuzzing the scenario parser and validator (issue 7, item 6): arbitrary text, TOML built
//! from a grammar of the keys of docs/scenario.md with values of every TOML type, and
//! mutations of the shipped examples (examples/*.toml). The property: `parse` and
//! `parse_unchecked` return Ok or Err and never panic, an error renders a non-empty
//! message, what parses echoes back through `to_toml` to the same scenario, and every
//! case is fast (parsing builds no particles). The cargo-fuzz target in `fuzz/` runs the
//! same property for longer.

use hugoniot::scenario::{self, parse, parse_unchecked, to_toml, ScenarioError};
use proptest::prelude::*;
use proptest::sample::{select, Index};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

// ---------------------------------------------------------------------------------------
// The property
// ---------------------------------------------------------------------------------------

/// The slowest a single parse may be. Real files parse in well under a millisecond; this
/// catches a parser that does the lattice fill's work, or anything quadratic in the input.
const SLOW: Duration = Duration::from_millis(500);

/// Run both entry points on `text`; fail (with the input) on a panic, an empty error
/// message, an echo that does not parse back to the same scenario, or a slow parse.
fn check(text: &str) -> Result<(), TestCaseError> {
    let input = preview(text);
    for (name, f) in [
        (
            "parse",
            parse as fn(&str, Option<&Path>) -> Result<scenario::Loaded, ScenarioError>,
        ),
        ("parse_unchecked", parse_unchecked),
    ] {
        let t0 = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(|| f(text, None)));
        let dt = t0.elapsed();
        let r = match r {
            Ok(r) => r,
            Err(p) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                return Err(TestCaseError::fail(format!(
                    "{name} panicked ({msg}) on:\n{input}"
                )));
            }
        };
        prop_assert!(dt < SLOW, "{name} took {dt:?} on:\n{input}");
        match r {
            Err(e) => {
                let shown = e.to_string();
                prop_assert!(
                    !shown.trim().is_empty() && !e.message.trim().is_empty(),
                    "{name}: empty error message {e:?} on:\n{input}"
                );
            }
            Ok(l) if name == "parse_unchecked" => {
                let echo = catch_unwind(AssertUnwindSafe(|| to_toml(&l.scenario)));
                let echo = match echo {
                    Ok(e) => e,
                    Err(_) => {
                        return Err(TestCaseError::fail(format!(
                            "to_toml panicked on the scenario of:\n{input}"
                        )))
                    }
                };
                let back = parse_unchecked(&echo, None);
                prop_assert!(
                    back.as_ref().map(|b| &b.scenario).ok() == Some(&l.scenario),
                    "echo does not parse back to the same scenario ({:?}):\n{input}\n--- echo:\n{}",
                    back.err().map(|e| e.to_string()),
                    preview(&echo)
                );
            }
            Ok(_) => {}
        }
    }
    Ok(())
}

/// The start of a failing input, for the message (a large input is cut).
fn preview(text: &str) -> String {
    const MAX: usize = 2000;
    if text.len() <= MAX {
        return text.to_string();
    }
    let mut cut = MAX;
    while !text.is_char_boundary(cut) {
        cut -= 1;
    }
    format!("{}\n[... {} bytes in all]", &text[..cut], text.len())
}

fn check_ok(text: &str) {
    if let Err(e) = check(text) {
        panic!("{e}");
    }
}

// ---------------------------------------------------------------------------------------
// The grammar: docs/scenario.md's tables, keys and enumerated values
// ---------------------------------------------------------------------------------------

/// Table headers: `[x]` for plain tables, `[[x]]` for arrays of tables.
const TABLES: &[&str] = &[
    "[time]",
    "[sph]",
    "[output]",
    "[materials.al2024]",
    "[materials.water]",
    "[materials.m]",
    "[materials.m.eos]",
    "[materials.m.strength]",
    "[materials.m.failure]",
    "[sph.viscosity]",
    "[sph.artificial_stress]",
    "[[bodies]]",
    "[[walls]]",
    "[[symmetry_planes]]",
    "[[probes]]",
    "[[profiles]]",
    "[bodies]",
    "[materials]",
    "[[time]]",
];

/// Every key of docs/scenario.md (top level, tables, models, shapes), and a few near misses.
const KEYS: &[&str] = &[
    // top level
    "title",
    "dimension",
    "time",
    "sph",
    "materials",
    "bodies",
    "walls",
    "symmetry_planes",
    "probes",
    "profiles",
    "output",
    // [time]
    "end",
    "cfl",
    "dt_max",
    "output_every",
    "history_every",
    // [sph]
    "kernel",
    "h_factor",
    "variable_h",
    "h_limits",
    "density",
    "viscosity",
    "xsph",
    "artificial_stress",
    "gradient_correction",
    "alpha",
    "beta",
    "eta",
    "switch",
    "alpha_min",
    "decay",
    "epsilon",
    "n",
    // materials
    "specific_heat",
    "eos",
    "strength",
    "failure",
    "model",
    "c0",
    "c1",
    "c2",
    "c3",
    "c4",
    "c5",
    "c6",
    "s",
    "gamma0",
    "a",
    "gamma",
    "p0",
    "p_inf",
    "shear_modulus",
    "yield_stress",
    "b",
    "c",
    "m",
    "reference_strain_rate",
    "room_temperature",
    "melt_temperature",
    "sigma0",
    "eps0",
    "reference_temperature",
    "min_pressure",
    "tensile_strength",
    "failure_strain",
    // bodies and shapes
    "name",
    "material",
    "shape",
    "spacing",
    "velocity",
    "angular_velocity",
    "rotate",
    "axis",
    "degrees",
    "translate",
    "temperature",
    "internal_energy",
    "lattice_origin",
    "box",
    "sphere",
    "cylinder",
    "capsule",
    "shell",
    "union",
    "difference",
    "min",
    "max",
    "center",
    "radius",
    "base",
    "length",
    "outer_radius",
    "thickness",
    // walls, planes, probes, profiles, output
    "point",
    "normal",
    "extent",
    "contact",
    "stiffness",
    "friction",
    "gauge_cell",
    "at",
    "follow",
    "fields",
    "from",
    "to",
    "points",
    "directory",
    "snapshot_fields",
    "plots",
    // near misses and oddities
    "spacng",
    "Dimension",
    "\"quoted key\"",
    "'literal'",
    "\"\"",
    "bodies.name",
    "materials.x.density",
    "shape.box.min",
    "sph.viscosity.alpha",
];

/// Enumerated string values, material and field names.
const WORDS: &[&str] = &[
    "cubic_spline",
    "wendland_c2",
    "wendland_c4",
    "continuity",
    "summation",
    "morris_monaghan",
    "none",
    "mie_gruneisen",
    "linear_polynomial",
    "tait",
    "ideal_gas",
    "stiffened_gas",
    "elastic",
    "elastic_perfectly_plastic",
    "johnson_cook",
    "power_law_viscoplastic",
    "pressure_cutoff",
    "max_principal_stress",
    "plastic_strain",
    "penalty",
    "repulsive",
    "mirror",
    "particle",
    "point",
    "al2024",
    "water",
    "gelatine",
    "steel_v4",
    "wsa",
    "m",
    "flyer",
    "target",
    "pressure",
    "density",
    "position",
    "velocity",
    "velocity_x",
    "velocity_z",
    "internal_energy",
    "temperature",
    "von_mises",
    "plastic_strain",
    "stress",
    "smoothing_length",
    "damage",
    "body",
    "out/x",
    "",
    " ",
    "\u{e9}\u{1F600}",
];

/// Number literals as TOML writes them, the awkward ones first.
const NUMBERS: &[&str] = &[
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "0",
    "-0",
    "0.0",
    "-0.0",
    "1",
    "-1",
    "2",
    "3",
    "4",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-308",
    "5e-324",
    "1e-30",
    "-1e-30",
    "1e30",
    "1e-300",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "99999999999999999999999",
    "0x7fffffffffffffff",
    "0xffffffffffffffff",
    "0o777",
    "0b1010",
    "1_000",
    "1.0e-5",
    "2.5e-4",
    "0.3",
    "1.2",
    "1000.0",
    "293.0",
    "1e400",
    "1e-400",
];

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => select(NUMBERS).prop_map(str::to_string),
        1 => any::<i64>().prop_map(|i| i.to_string()),
        1 => any::<f64>().prop_map(|x| if x.is_finite() { format!("{x:?}") } else { "nan".into() }),
        1 => (-400i32..400, -9.9f64..9.9).prop_map(|(e, m)| format!("{m:.3}e{e}")),
    ]
}

/// A TOML basic string holding `s`, escaped.
fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out += "\\\"",
            '\\' => out += "\\\\",
            c if c.is_control() => out += &format!("\\u{:04X}", c as u32 & 0xFFFF),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn toml_string() -> impl Strategy<Value = String> {
    prop_oneof![
        12 => select(WORDS).prop_map(quoted),
        3 => "[a-z_]{0,12}".prop_map(|w| format!("'{w}'")),
        3 => "\\PC{0,16}".prop_map(|w| quoted(&w)),
        1 => Just("\"\"\"multi\nline\"\"\"".to_string()),
        // malformed
        1 => select(&["\"unterminated", "'x", "\"\\u{e9}\"", "\"\\q\"", "bare"][..]).prop_map(str::to_string),
    ]
}

fn scalar() -> impl Strategy<Value = String> {
    prop_oneof![
        12 => number(),
        8 => toml_string(),
        2 => select(&["true", "false"][..]).prop_map(str::to_string),
        1 => select(&["1979-05-27T07:32:00Z", "1979-05-27", "07:32:00", "1979-05-27 07:32:00.999"][..])
            .prop_map(str::to_string),
        // malformed
        1 => select(&["True", "yes", "NaN", "1e", "--1", "1__0", "0x", "[", "{", "}", ""][..])
            .prop_map(str::to_string),
    ]
}

/// A TOML value: scalars, arrays of any length (vectors of the wrong length), inline
/// tables with grammar keys (shapes, models), nested a few levels.
fn value() -> impl Strategy<Value = String> {
    scalar().prop_recursive(4, 32, 6, |inner| {
        prop_oneof![
            // vectors of numbers, of every length 0..=5
            prop::collection::vec(number(), 0..6).prop_map(|v| format!("[{}]", v.join(", "))),
            // mixed arrays
            prop::collection::vec(inner.clone(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
            // inline tables
            prop::collection::vec((select(KEYS), inner.clone()), 0..4).prop_map(|kv| {
                let items: Vec<String> = kv.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{{ {} }}", items.join(", "))
            }),
            // a shape of each kind, with random members
            (
                select(&["box", "sphere", "cylinder", "capsule", "shell"][..]),
                prop::collection::vec((select(KEYS), inner.clone()), 0..4)
            )
                .prop_map(|(s, kv)| {
                    let items: Vec<String> = kv.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                    format!("{{ {s} = {{ {} }} }}", items.join(", "))
                }),
            (
                select(&["union", "difference"][..]),
                prop::collection::vec(inner.clone(), 0..3)
            )
                .prop_map(|(s, v)| format!("{{ {s} = [{}] }}", v.join(", "))),
            // a model table
            (
                select(WORDS),
                prop::collection::vec((select(KEYS), inner), 0..4)
            )
                .prop_map(|(m, kv)| {
                    let mut items = vec![format!("model = \"{m}\"")];
                    items.extend(kv.iter().map(|(k, v)| format!("{k} = {v}")));
                    format!("{{ {} }}", items.join(", "))
                }),
        ]
    })
}

/// One line of a TOML-looking document.
fn line() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => select(TABLES).prop_map(str::to_string),
        16 => (select(KEYS), value()).prop_map(|(k, v)| format!("{k} = {v}")),
        2 => (select(KEYS), select(KEYS), value()).prop_map(|(a, b, v)| format!("{a}.{b} = {v}")),
        1 => "[ -~]{0,20}",
        2 => Just(String::new()),
        2 => Just("# comment".to_string()),
    ]
}

/// A document that starts like a scenario (so validation gets past the first checks),
/// followed by random lines.
fn document() -> impl Strategy<Value = String> {
    (
        prop::option::of(number()),
        prop::option::of(number()),
        prop::collection::vec(line(), 0..24),
    )
        .prop_map(|(dim, end, lines)| {
            let mut s = String::new();
            if let Some(d) = dim {
                s += &format!("dimension = {d}\n");
            }
            if let Some(e) = end {
                s += &format!("[time]\nend = {e}\n");
            }
            for l in lines {
                s += &l;
                s.push('\n');
            }
            s
        })
}

/// A number, mostly a plausible one.
fn plausible() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => select(&["1e-6", "0.5", "1", "2", "1000", "1.4", "0.1", "5e-3", "-1"][..]).prop_map(str::to_string),
        1 => number(),
    ]
}

/// A vector of 1 to 3 numbers (a right or a wrong length), or any value.
fn vector() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::collection::vec(plausible(), 1..4).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => value(),
    ]
}

/// `key = value` pairs of an inline table, most keys from `keys`, some from the grammar.
fn members(keys: &'static [&'static str], max: usize) -> impl Strategy<Value = Vec<String>> {
    prop::collection::vec(
        prop_oneof![
            8 => (
                select(keys),
                prop_oneof![
                    8 => plausible(),
                    4 => vector(),
                    2 => select(WORDS).prop_map(quoted),
                    1 => select(&["true", "false"][..]).prop_map(str::to_string),
                    1 => value(),
                ]
            ),
            1 => (select(KEYS), value()),
        ],
        0..=max,
    )
    .prop_map(|kv| {
        let mut seen = Vec::new();
        kv.into_iter()
            .filter(|(k, _)| {
                let new = !seen.contains(k);
                seen.push(*k);
                new
            })
            .map(|(k, v)| format!("{k} = {v}"))
            .collect()
    })
}

/// A shape: one of the kinds with mostly its own keys, or a union/difference of them.
fn shape() -> impl Strategy<Value = String> {
    const SHAPE_KEYS: &[&str] = &[
        "min",
        "max",
        "center",
        "radius",
        "base",
        "axis",
        "length",
        "outer_radius",
        "thickness",
    ];
    let leaf = (
        select(&["box", "sphere", "cylinder", "capsule", "shell"][..]),
        members(SHAPE_KEYS, 4),
    )
        .prop_map(|(k, m)| format!("{{ {k} = {{ {} }} }}", m.join(", ")));
    let template = (
        select(
            &[
                "{ box = { min = {v}, max = {w} } }",
                "{ sphere = { center = {v}, radius = {x} } }",
                "{ shell = { center = {v}, outer_radius = 1, thickness = {x} } }",
                "{ cylinder = { base = {v}, axis = {w}, radius = 1, length = {x} } }",
                "{ capsule = { base = {v}, axis = {w}, radius = 0.5, length = {x} } }",
            ][..],
        ),
        vector(),
        vector(),
        plausible(),
    )
        .prop_map(|(t, v, w, x)| t.replace("{v}", &v).replace("{w}", &w).replace("{x}", &x));
    let leaf = prop_oneof![2 => template, 1 => leaf];
    leaf.prop_recursive(3, 8, 3, |inner| {
        (
            select(&["union", "difference"][..]),
            prop::collection::vec(inner, 0..3),
        )
            .prop_map(|(k, v)| format!("{{ {k} = [{}] }}", v.join(", ")))
    })
}

/// A model table (`eos`, `strength`, `failure`): a model name and mostly model keys.
fn model(names: &'static [&'static str]) -> impl Strategy<Value = String> {
    const MODEL_KEYS: &[&str] = &[
        "c0",
        "c1",
        "c2",
        "s",
        "gamma0",
        "a",
        "gamma",
        "p0",
        "p_inf",
        "shear_modulus",
        "yield_stress",
        "b",
        "c",
        "n",
        "m",
        "reference_strain_rate",
        "room_temperature",
        "melt_temperature",
        "sigma0",
        "eps0",
        "alpha",
        "reference_temperature",
        "min_pressure",
        "tensile_strength",
        "failure_strain",
    ];
    let name = prop_oneof![6 => select(names), 1 => select(WORDS)];
    (name, members(MODEL_KEYS, 5)).prop_map(|(m, kv)| {
        let mut items = vec![format!("model = \"{m}\"")];
        items.extend(kv);
        format!("{{ {} }}", items.join(", "))
    })
}

/// A complete model table from `templates` with one constant (`{x}`) from `plausible`,
/// or a random model table of `names`.
fn model_or_template(
    names: &'static [&'static str],
    templates: &'static [&'static str],
) -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (select(templates), plausible()).prop_map(|(t, x)| t.replace("{x}", &x)),
        1 => model(names),
    ]
}

/// A structured scenario: every required key present, each value mostly plausible, so
/// the validator's deeper checks (shapes, models, vectors per dimension, walls, probes)
/// are reached.
fn structured() -> impl Strategy<Value = String> {
    const BODY_KEYS: &[&str] = &[
        "velocity",
        "angular_velocity",
        "translate",
        "temperature",
        "internal_energy",
        "lattice_origin",
    ];
    const SPH_KEYS: &[&str] = &[
        "h_factor",
        "h_limits",
        "xsph",
        "variable_h",
        "kernel",
        "density",
        "gradient_correction",
        "artificial_stress",
    ];
    const WALL_KEYS: &[&str] = &["extent", "friction", "gauge_cell"];
    const PROFILE_KEYS: &[&str] = &["fields", "follow"];
    let dim =
        prop_oneof![16 => select(&["1", "2", "3"][..]).prop_map(str::to_string), 1 => number()];
    (
        dim,
        prop_oneof![4 => Just("1e-6".to_string()), 1 => number()],
        prop_oneof![2 => Just(Vec::new()), 1 => members(SPH_KEYS, 2)],
        (
            model_or_template(
                &["mie_gruneisen", "linear_polynomial", "tait", "ideal_gas", "stiffened_gas"],
                &[
                    "{ model = \"ideal_gas\", gamma = {x} }",
                    "{ model = \"tait\", c0 = {x} }",
                    "{ model = \"mie_gruneisen\", c0 = 5000, s = {x}, gamma0 = 2 }",
                    "{ model = \"stiffened_gas\", gamma = 4.4, p_inf = {x} }",
                    "{ model = \"linear_polynomial\", c1 = {x} }",
                ],
            ),
            prop::option::weighted(0.3, model_or_template(
                &[
                    "none",
                    "elastic",
                    "elastic_perfectly_plastic",
                    "johnson_cook",
                    "power_law_viscoplastic",
                ],
                &[
                    "{ model = \"elastic\", shear_modulus = {x} }",
                    "{ model = \"elastic_perfectly_plastic\", shear_modulus = 1e9, yield_stress = {x} }",
                    "{ model = \"johnson_cook\", shear_modulus = 1e9, a = 1, b = 2, n = 0.5, c = 0.01, m = 1, melt_temperature = {x} }",
                    "{ model = \"power_law_viscoplastic\", shear_modulus = 1e9, sigma0 = 1e9, eps0 = {x}, n = 0, m = 0.05, reference_strain_rate = 1e3, alpha = 0, reference_temperature = 293 }",
                ],
            )),
            prop::option::weighted(0.3, model_or_template(
                &["none", "pressure_cutoff", "max_principal_stress", "plastic_strain"],
                &[
                    "{ model = \"pressure_cutoff\", min_pressure = {x} }",
                    "{ model = \"max_principal_stress\", tensile_strength = {x} }",
                    "{ model = \"plastic_strain\", failure_strain = {x} }",
                ],
            )),
        ),
        (shape(), plausible(), members(BODY_KEYS, 2)),
        prop::option::of((vector(), vector(), members(WALL_KEYS, 2), prop::option::of(model(&["penalty", "repulsive", "mirror"])))),
        (vector(), vector(), members(PROFILE_KEYS, 1)),
        prop::option::weighted(0.2, line()),
    )
        .prop_map(|(dim, end, sph, (eos, strength, failure), (shape, spacing, body), wall, (at, to, prof), extra)| {
            let mut s = format!("dimension = {dim}\n[time]\nend = {end}\n");
            if !sph.is_empty() {
                s += &format!("[sph]\n{}\n", sph.join("\n"));
            }
            s += &format!("[materials.m]\ndensity = 1000\neos = {eos}\n");
            if let Some(m) = strength {
                s += &format!("strength = {m}\n");
            }
            if let Some(m) = failure {
                s += &format!("failure = {m}\n");
            }
            s += &format!("[[bodies]]\nname = \"b\"\nmaterial = \"m\"\nshape = {shape}\nspacing = {spacing}\n");
            if !body.is_empty() {
                s += &format!("rotate = {{ axis = [0, 0, 1], degrees = 3 }}\n{}\n", body.join("\n"));
            }
            if let Some((point, normal, w, contact)) = wall {
                s += &format!("[[walls]]\nname = \"w\"\npoint = {point}\nnormal = {normal}\n");
                if !w.is_empty() {
                    s += &format!("{}\n", w.join("\n"));
                }
                if let Some(c) = contact {
                    s += &format!("contact = {c}\n");
                }
                s += &format!("[[symmetry_planes]]\npoint = {point}\nnormal = {normal}\n");
            }
            s += &format!("[[probes]]\nname = \"p\"\nat = {at}\n");
            s += &format!("[[profiles]]\nname = \"q\"\nfrom = {at}\nto = {to}\npoints = 3\n");
            if !prof.is_empty() {
                s += &format!("{}\n", prof.join("\n"));
            }
            if let Some(l) = extra {
                s += &l;
                s.push('\n');
            }
            s
        })
}

// ---------------------------------------------------------------------------------------
// Mutations of the shipped examples
// ---------------------------------------------------------------------------------------

fn examples() -> &'static [(String, String)] {
    static EX: OnceLock<Vec<(String, String)>> = OnceLock::new();
    EX.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| {
                let text = std::fs::read_to_string(&p).unwrap();
                (p.file_name().unwrap().to_string_lossy().into_owned(), text)
            })
            .collect();
        v.sort();
        assert!(
            v.len() >= 10,
            "expected the shipped examples in {}",
            dir.display()
        );
        v
    })
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize, usize),
    SwapLines(usize, usize),
    /// Replace the value of a `key = value` line (everything after the first `=`).
    ReplaceValue(usize, String),
    /// Replace one number (a run of digits, signs, dots, `e`) inside a line, to reach the
    /// members of inline tables and vectors.
    ReplaceNumber(usize, usize, String),
    /// Swap the keys of two `key = value` lines.
    SwapKeys(usize, usize),
    /// Rename the key of a line to another key of the grammar.
    RenameKey(usize, &'static str),
    /// Insert a line of the grammar.
    InsertLine(usize, String),
    /// Cut the text at a byte (moved back to a char boundary).
    Truncate(usize),
    /// Insert raw bytes (the text is then read as lossy UTF-8).
    InsertBytes(usize, Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    use Mutation::*;
    prop_oneof![
        1 => any::<usize>().prop_map(DeleteLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| DuplicateLine(a, b)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| SwapLines(a, b)),
        3 => (any::<usize>(), value()).prop_map(|(a, v)| ReplaceValue(a, v)),
        3 => (any::<usize>(), any::<usize>(), prop_oneof![3 => number(), 1 => value()])
            .prop_map(|(a, b, v)| ReplaceNumber(a, b, v)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| SwapKeys(a, b)),
        1 => (any::<usize>(), select(KEYS)).prop_map(|(a, k)| RenameKey(a, k)),
        1 => (any::<usize>(), line()).prop_map(|(a, l)| InsertLine(a, l)),
        1 => any::<usize>().prop_map(Truncate),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8)).prop_map(|(a, b)| InsertBytes(a, b)),
    ]
}

/// The lines of `text` that are `key = value` assignments.
fn assignments(lines: &[String]) -> Vec<usize> {
    lines
        .iter()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim_start();
            !t.starts_with('#') && !t.starts_with('[') && t.contains('=')
        })
        .map(|(i, _)| i)
        .collect()
}

/// Byte ranges of the number-like tokens of a line.
fn numbers_in(line: &str) -> Vec<(usize, usize)> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let mut s = i;
            if s > 0 && (b[s - 1] == b'-' || b[s - 1] == b'+') {
                s -= 1;
            }
            let mut e = i;
            while e < b.len()
                && (b[e].is_ascii_digit()
                    || matches!(b[e], b'.' | b'e' | b'E' | b'_' | b'-' | b'+'))
            {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

/// Position `i` among `n` (`n` > 0).
fn pick(i: usize, n: usize) -> usize {
    i % n
}

fn apply(text: &str, m: &Mutation) -> String {
    use Mutation::*;
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let n = lines.len();
    match m {
        DeleteLine(i) => {
            lines.remove(pick(*i, n));
        }
        DuplicateLine(i, j) => {
            let l = lines[pick(*i, n)].clone();
            lines.insert(pick(*j, n + 1), l);
        }
        SwapLines(i, j) => lines.swap(pick(*i, n), pick(*j, n)),
        ReplaceValue(i, v) => {
            let a = assignments(&lines);
            if !a.is_empty() {
                let l = &mut lines[a[pick(*i, a.len())]];
                let eq = l.find('=').unwrap();
                *l = format!("{} {v}", &l[..=eq]);
            }
        }
        ReplaceNumber(i, j, v) => {
            let a = assignments(&lines);
            if !a.is_empty() {
                let l = &mut lines[a[pick(*i, a.len())]];
                let nums = numbers_in(l);
                if !nums.is_empty() {
                    let (s, e) = nums[pick(*j, nums.len())];
                    l.replace_range(s..e, v);
                }
            }
        }
        SwapKeys(i, j) => {
            let a = assignments(&lines);
            if !a.is_empty() {
                let (x, y) = (a[pick(*i, a.len())], a[pick(*j, a.len())]);
                let split = |l: &str| {
                    let eq = l.find('=').unwrap();
                    (l[..eq].to_string(), l[eq..].to_string())
                };
                let (kx, vx) = split(&lines[x]);
                let (ky, vy) = split(&lines[y]);
                lines[x] = format!("{ky}{vx}");
                lines[y] = format!("{kx}{vy}");
            }
        }
        RenameKey(i, k) => {
            let a = assignments(&lines);
            if !a.is_empty() {
                let l = &mut lines[a[pick(*i, a.len())]];
                let eq = l.find('=').unwrap();
                *l = format!("{k} {}", &l[eq..]);
            }
        }
        InsertLine(i, l) => lines.insert(pick(*i, n + 1), l.clone()),
        Truncate(i) => {
            let mut cut = pick(*i, text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            return text[..cut].to_string();
        }
        InsertBytes(i, b) => {
            let mut at = pick(*i, text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let mut bytes = text.as_bytes()[..at].to_vec();
            bytes.extend_from_slice(b);
            bytes.extend_from_slice(&text.as_bytes()[at..]);
            return String::from_utf8_lossy(&bytes).into_owned();
        }
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

fn mutated() -> impl Strategy<Value = String> {
    (any::<Index>(), prop::collection::vec(mutation(), 1..5)).prop_map(|(e, ms)| {
        let ex = examples();
        let mut text = ex[e.index(ex.len())].1.clone();
        for m in &ms {
            text = apply(&text, m);
        }
        text
    })
}

// ---------------------------------------------------------------------------------------
// The suites
// ---------------------------------------------------------------------------------------

/// Cases per suite: 1000, or `PROPTEST_CASES` for a longer run.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(1000)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), max_shrink_iters: 2000, ..ProptestConfig::default() })]

    /// Arbitrary printable text, with newlines.
    #[test]
    fn arbitrary_text(text in "(\\PC|\n){0,300}") {
        check(&text)?;
    }

    /// Arbitrary bytes, read as lossy UTF-8 (what the cargo-fuzz target does).
    #[test]
    fn arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    /// TOML-looking documents from the grammar of docs/scenario.md's keys.
    #[test]
    fn grammar_documents(text in document()) {
        check(&text)?;
    }

    /// Complete scenarios whose values come from the grammar.
    #[test]
    fn structured_scenarios(text in structured()) {
        check(&text)?;
    }

    /// The shipped examples, mutated one to four times.
    #[test]
    fn mutated_examples(text in mutated()) {
        check(&text)?;
    }
}

// ---------------------------------------------------------------------------------------
// Fixed cases and regressions
// ---------------------------------------------------------------------------------------

/// Every shipped example parses, fast, and echoes back.
#[test]
fn examples_parse() {
    for (name, text) in examples() {
        assert!(parse(text, None).is_ok(), "{name}");
        check_ok(text);
    }
}

/// Each mutation on its own, on every example and at several positions.
#[test]
fn each_mutation_on_each_example() {
    use Mutation::*;
    for (_, text) in examples() {
        for k in [
            0usize,
            1,
            7,
            13,
            29,
            usize::MAX / 3,
            usize::MAX / 2,
            usize::MAX,
        ] {
            for m in [
                DeleteLine(k),
                DuplicateLine(k, k / 2),
                SwapLines(k, k / 3),
                ReplaceValue(k, "nan".into()),
                ReplaceValue(k, "[]".into()),
                ReplaceValue(k, "{}".into()),
                ReplaceNumber(k, k / 2, "1e308".into()),
                ReplaceNumber(k, k / 5, "-0.0".into()),
                ReplaceNumber(k, k / 7, "1e-300".into()),
                ReplaceNumber(k, k, "\"x\"".into()),
                SwapKeys(k, k / 2),
                RenameKey(k, "spacing"),
                InsertLine(k, "[[bodies]]".into()),
                Truncate(k),
                InsertBytes(k, vec![0xff, b'\n', 0]),
            ] {
                check_ok(&apply(text, &m));
            }
        }
    }
}

/// A scenario with awkward but valid numbers parses without doing the lattice fill's work:
/// a spacing of 1e-300 in a 3D box of 1e300 m is accepted by the parser (the particle
/// count is refused later, in `setup::build_particles`, before any allocation).
#[test]
fn extreme_spacing_is_cheap_to_parse() {
    let text =
        "dimension = 3\n[time]\nend = 1e-6\n[[bodies]]\nname = \"b\"\nmaterial = \"al2024\"\n\
                shape = { box = { min = [-1e300, -1e300, -1e300], max = [1e300, 1e300, 1e300] } }\n\
                spacing = 5e-324\n";
    let t0 = Instant::now();
    let l = parse(text, None).unwrap_or_else(|e| panic!("{e}"));
    assert!(t0.elapsed() < SLOW);
    assert_eq!(l.scenario.bodies[0].spacing, 5e-324);
    check_ok(text);
}

/// Deep nesting (unions of unions, arrays of arrays) is refused by the TOML parser's depth
/// limit or read without overflowing the stack.
#[test]
fn deep_nesting() {
    for depth in [10usize, 50, 100, 1000, 10_000] {
        let mut shape = "{ sphere = { center = [0, 0, 0], radius = 1 } }".to_string();
        for _ in 0..depth {
            shape = format!("{{ union = [{shape}] }}");
        }
        check_ok(&format!(
            "dimension = 3\n[time]\nend = 1e-6\n[[bodies]]\nname = \"b\"\nmaterial = \"al2024\"\n\
             shape = {shape}\nspacing = 0.1\n"
        ));
        let arr = format!("{}1{}", "[".repeat(depth), "]".repeat(depth));
        check_ok(&format!("dimension = 3\n[time]\nend = {arr}\n"));
    }
}

/// Many keys: the parser stays fast. Regression: `Ctx::pos` counted the lines from the
/// start of the text for every key it recorded, so a 100 kB vector of 20 000 numbers took
/// 1.2 s to refuse (quadratic); it now looks the line up in a table of line starts.
#[test]
fn large_inputs_are_fast() {
    let base = &examples()[0].1;
    let many_probes: String = (0..2000)
        .map(|i| format!("[[probes]]\nname = \"p{i}\"\nat = [0.0, 0.0, 0.0]\n"))
        .collect();
    check_ok(&format!("{base}\n{many_probes}"));
    let long_vec = format!(
        "dimension = 1\n[time]\nend = 1e-6\n[[bodies]]\nname = \"b\"\nmaterial = \"al2024\"\n\
         shape = {{ box = {{ min = [0.0], max = [1.0] }} }}\nspacing = 0.1\nvelocity = [{}]\n",
        vec!["1.0"; 20_000].join(", ")
    );
    check_ok(&long_vec);
    // the same with a non-ASCII character (columns count characters, not bytes)
    check_ok(&format!("title = \"\u{e9}\"\n{long_vec}"));
    let t0 = Instant::now();
    let e = parse(&long_vec, None).unwrap_err();
    assert_eq!(e.key, "bodies[0].velocity");
    assert!(
        t0.elapsed() < Duration::from_millis(100),
        "{:?}",
        t0.elapsed()
    );
}
