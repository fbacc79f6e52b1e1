//! `Scenario` -> TOML text with every default filled in (the `scenario.toml` a run
//! writes). The text parses back to an equal `Scenario`: floats are written in Rust's
//! shortest round-trip form, and each resolved material is written as a full
//! `[materials.NAME]` table.

use super::model::*;
use super::parse::{eos_params, failure_params, strength_params, ModelSpec};
use crate::eos::Eos;
use crate::geometry::Shape;
use crate::material::{Failure, Strength};
use std::fmt::Write;

/// Write `s` as a scenario file, every default filled in.
pub fn to_toml(s: &Scenario) -> String {
    let mut o = String::new();
    let w = &mut o;
    line(w, "title", &string(&s.title));
    line(w, "dimension", &s.dimension.to_string());

    let t = &s.time;
    w.push_str("\n[time]\n");
    line(w, "end", &num(t.end));
    line(w, "cfl", &num(t.cfl));
    // Only where it acts, so that a scenario of particles echoes as it always did.
    if s.bodies
        .iter()
        .any(|b| !matches!(b.discretization, crate::scenario::Discretization::Sph))
    {
        line(w, "element_cfl", &num(t.element_cfl));
    }
    if let Some(x) = t.dt_max {
        line(w, "dt_max", &num(x));
    }
    line(w, "output_every", &num(t.output_every));
    if let Some(x) = t.history_every {
        line(w, "history_every", &num(x));
    }

    let p = &s.sph;
    w.push_str("\n[sph]\n");
    line(w, "kernel", &string(p.kernel.name()));
    line(w, "h_factor", &num(p.h_factor));
    line(w, "variable_h", &p.variable_h.to_string());
    line(w, "h_limits", &vector(&p.h_limits));
    let density = match p.density {
        DensityMethod::Continuity => "continuity",
        DensityMethod::Summation => "summation",
    };
    line(w, "density", &string(density));
    let v = &p.viscosity;
    line(
        w,
        "viscosity",
        &match v.switch {
            ViscositySwitch::None => format!(
                "{{ alpha = {}, beta = {}, eta = {} }}",
                num(v.alpha),
                num(v.beta),
                num(v.eta)
            ),
            ViscositySwitch::MorrisMonaghan { alpha_min, decay } => format!(
                "{{ alpha = {}, beta = {}, eta = {}, switch = \"morris_monaghan\", alpha_min = {}, decay = {} }}",
                num(v.alpha),
                num(v.beta),
                num(v.eta),
                num(alpha_min),
                num(decay)
            ),
        },
    );
    line(w, "xsph", &num(p.xsph));
    match p.artificial_stress {
        Some(a) => line(
            w,
            "artificial_stress",
            &format!("{{ epsilon = {}, n = {} }}", num(a.epsilon), num(a.n)),
        ),
        None => line(w, "artificial_stress", "false"),
    }
    line(w, "gradient_correction", &p.gradient_correction.to_string());
    line(w, "neighbour_skin", &num(p.neighbour_skin));
    line(w, "density_diffusion", &num(p.density_diffusion));
    let precision = match p.precision {
        Precision::Double => "\"double\"",
        Precision::Mixed => "\"mixed\"",
    };
    line(w, "precision", precision);

    for m in &s.materials {
        let _ = writeln!(w, "\n[materials.{}]", key(&m.name));
        if !m.source.is_empty() {
            let _ = writeln!(w, "# source: {}", m.source.replace('\n', " "));
        }
        line(w, "density", &num(m.density));
        if let Some(c) = m.specific_heat {
            line(w, "specific_heat", &num(c));
        }
        line(w, "viscosity", &num(m.viscosity));
        let (name, vals) = eos_params(&m.eos);
        line(w, "eos", &model(Eos::SPECS, name, &vals));
        let (name, vals) = strength_params(&m.strength);
        line(w, "strength", &model(Strength::SPECS, name, &vals));
        let (name, vals) = failure_params(&m.failure);
        line(w, "failure", &model(Failure::SPECS, name, &vals));
    }

    for b in &s.bodies {
        w.push_str("\n[[bodies]]\n");
        line(w, "name", &string(&b.name));
        let mat = s.materials.get(b.material).map_or("", |m| m.name.as_str());
        line(w, "material", &string(mat));
        // A body meshed from a file has the file instead of a shape (its parsed shape is
        // the mesh's bounding box).
        let file = match &b.discretization {
            Discretization::FeHex(f) => f.mesh.as_ref(),
            Discretization::Sph => None,
        };
        match file {
            Some(m) => line(w, "mesh", &string(&m.path.to_string_lossy())),
            None => line(w, "shape", &shape(&b.shape)),
        }
        line(w, "spacing", &num(b.spacing));
        line(w, "velocity", &vector(&b.velocity));
        if !b.angular_velocity.is_empty() {
            line(w, "angular_velocity", &vector(&b.angular_velocity));
        }
        if let Some(r) = &b.rotate {
            line(
                w,
                "rotate",
                &format!(
                    "{{ axis = {}, degrees = {} }}",
                    vector(&r.axis),
                    num(r.degrees)
                ),
            );
        }
        line(w, "translate", &vector(&b.translate));
        line(w, "temperature", &num(b.temperature));
        line(w, "internal_energy", &num(b.internal_energy));
        if let Some(o) = &b.lattice_origin {
            line(w, "lattice_origin", &vector(o));
        }
        if let Discretization::FeHex(f) = &b.discretization {
            line(w, "discretization", &string("fe_hex"));
            if f.mesh.is_none() {
                line(
                    w,
                    "elements",
                    &format!("{{ layers = {}, size = {} }}", f.layers, num(f.size)),
                );
            }
            let model = match f.hourglass.model {
                crate::fe::HourglassModel::Stiffness => "stiffness",
                crate::fe::HourglassModel::Viscous => "viscous",
            };
            line(
                w,
                "hourglass",
                &format!(
                    "{{ model = {}, coefficient = {} }}",
                    string(model),
                    num(f.hourglass.coefficient)
                ),
            );
            if f.erode_inverted {
                line(w, "erode_inverted", "true");
            }
        }
    }

    for c in &s.contacts {
        w.push_str("\n[[contacts]]\n");
        let name = |i: usize| string(&s.bodies[i].name);
        let [a, b] = c.between;
        line(w, "between", &format!("[{}, {}]", name(a), name(b)));
        line(w, "model", &string("penalty"));
        line(w, "stiffness", &num(c.stiffness));
        line(w, "gap", &num(c.gap));
        line(w, "friction", &num(c.friction));
    }

    for wall in &s.walls {
        w.push_str("\n[[walls]]\n");
        line(w, "name", &string(&wall.name));
        line(w, "point", &vector(&wall.point));
        line(w, "normal", &vector(&wall.normal));
        if let Some(e) = &wall.extent {
            line(w, "extent", &vector(e));
        }
        let contact = match wall.contact {
            ContactModel::Penalty => "penalty",
            ContactModel::Repulsive => "repulsive",
            ContactModel::Mirror => "mirror",
        };
        line(
            w,
            "contact",
            &format!(
                "{{ model = {}, stiffness = {} }}",
                string(contact),
                num(wall.stiffness)
            ),
        );
        line(w, "friction", &num(wall.friction));
        if let Some(g) = wall.gauge_cell {
            line(w, "gauge_cell", &num(g));
        }
        if let Some(e) = &wall.gauge_extent {
            line(w, "gauge_extent", &vector(e));
        }
    }

    for sp in &s.symmetry_planes {
        w.push_str("\n[[symmetry_planes]]\n");
        line(w, "point", &vector(&sp.point));
        line(w, "normal", &vector(&sp.normal));
    }

    for pr in &s.probes {
        w.push_str("\n[[probes]]\n");
        line(w, "name", &string(&pr.name));
        line(w, "at", &vector(&pr.at));
        let follow = match pr.follow {
            Follow::Particle => "particle",
            Follow::Point => "point",
        };
        line(w, "follow", &string(follow));
        line(w, "fields", &fields(&pr.fields));
    }

    for pf in &s.profiles {
        w.push_str("\n[[profiles]]\n");
        line(w, "name", &string(&pf.name));
        line(w, "from", &vector(&pf.from));
        line(w, "to", &vector(&pf.to));
        line(w, "points", &pf.points.to_string());
        line(w, "fields", &fields(&pf.fields));
    }

    let out = &s.output;
    w.push_str("\n[output]\n");
    line(w, "directory", &string(&out.directory.to_string_lossy()));
    line(w, "snapshot_fields", &fields(&out.snapshot_fields));
    line(w, "plots", &out.plots.to_string());
    if !out.views.is_empty() {
        let items: Vec<String> = out.views.iter().map(view).collect();
        let _ = writeln!(w, "views = [\n  {},\n]", items.join(",\n  "));
    }
    o
}

/// One `output.views` entry as an inline table.
fn view(v: &ViewSpec) -> String {
    let look = match &v.from {
        ViewFrom::Direction { direction, up } => {
            let mut s = format!("direction = {}", vector(direction));
            if let Some(u) = up {
                let _ = write!(s, ", up = {}", vector(u));
            }
            s
        }
        f => format!("from = {}", string(f.name())),
    };
    format!(
        "{{ time = {}, {look}, name = {} }}",
        num(v.time),
        string(&v.name)
    )
}

fn line(w: &mut String, k: &str, v: &str) {
    let _ = writeln!(w, "{k} = {v}");
}

/// Shortest representation that parses back to the same f64, always a valid TOML float.
fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

fn vector(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// A TOML basic string.
fn string(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            '\t' => o.push_str("\\t"),
            '\r' => o.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(o, "\\u{:04X}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// A key: bare where TOML allows it, else quoted.
fn key(k: &str) -> String {
    if !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        k.to_string()
    } else {
        string(k)
    }
}

fn fields(f: &[Field]) -> String {
    let items: Vec<String> = f.iter().map(|f| string(&f.name())).collect();
    format!("[{}]", items.join(", "))
}

fn model(specs: &[ModelSpec], name: &str, vals: &[f64]) -> String {
    let mut o = format!("{{ model = {}", string(name));
    if let Some(spec) = specs.iter().find(|s| s.name == name) {
        for (param, v) in spec.params.iter().zip(vals) {
            let _ = write!(o, ", {} = {}", param.key, num(*v));
        }
    }
    o.push_str(" }");
    o
}

fn shape(s: &Shape) -> String {
    match s {
        Shape::Box { min, max } => {
            format!(
                "{{ box = {{ min = {}, max = {} }} }}",
                vector(min),
                vector(max)
            )
        }
        Shape::Sphere { center, radius } => format!(
            "{{ sphere = {{ center = {}, radius = {} }} }}",
            vector(center),
            num(*radius)
        ),
        Shape::Cylinder {
            base,
            axis,
            radius,
            length,
        } => format!(
            "{{ cylinder = {{ base = {}, axis = {}, radius = {}, length = {} }} }}",
            vector(base),
            vector(axis),
            num(*radius),
            num(*length)
        ),
        Shape::Capsule {
            base,
            axis,
            radius,
            length,
        } => format!(
            "{{ capsule = {{ base = {}, axis = {}, radius = {}, length = {} }} }}",
            vector(base),
            vector(axis),
            num(*radius),
            num(*length)
        ),
        Shape::Shell {
            center,
            outer_radius,
            thickness,
        } => format!(
            "{{ shell = {{ center = {}, outer_radius = {}, thickness = {} }} }}",
            vector(center),
            num(*outer_radius),
            num(*thickness)
        ),
        Shape::Union(v) | Shape::Difference(v) => {
            let kind = if matches!(s, Shape::Union(_)) {
                "union"
            } else {
                "difference"
            };
            let items: Vec<String> = v.iter().map(shape).collect();
            format!("{{ {kind} = [{}] }}", items.join(", "))
        }
    }
}
