//! Plain-text reports for the CLI: `hugoniot shock` ([`format_shock_report`]) and
//! `hugoniot materials` ([`format_material_table`]).

use super::impedance::ImpedanceMatch;
use crate::eos::short_number;
use crate::material::{Failure, Material, Strength};
use std::fmt::Write;

/// What `hugoniot shock --flyer A --target B --velocity V` prints: the impedance-match
/// state (see [`super::impedance::impedance_match`]) as an aligned table with units.
pub fn format_shock_report(flyer_name: &str, target_name: &str, m: &ImpedanceMatch) -> String {
    let rows: [(&str, String, &str); 10] = [
        (
            "impact velocity",
            format!("{:.2}", m.impact_velocity),
            "m/s",
        ),
        (
            "interface particle velocity u",
            format!("{:.4}", m.interface_velocity),
            "m/s",
        ),
        (
            "flyer particle velocity jump v - u",
            format!("{:.4}", m.flyer_velocity_jump),
            "m/s",
        ),
        ("pressure", format!("{:.6}", m.pressure / 1e9), "GPa"),
        (
            "target shock speed (lab)",
            format!("{:.2}", m.target_shock_speed),
            "m/s",
        ),
        (
            "flyer shock speed (rel. flyer)",
            format!("{:.2}", m.flyer_shock_speed),
            "m/s",
        ),
        (
            "flyer shock velocity (lab, +x)",
            format!("{:.2}", m.flyer_shock_velocity_lab),
            "m/s",
        ),
        (
            "target compressed density",
            format!("{:.3}", m.target_density),
            "kg/m^3",
        ),
        (
            "flyer compressed density",
            format!("{:.3}", m.flyer_density),
            "kg/m^3",
        ),
        (
            "target free-surface velocity ~2u",
            format!("{:.4}", 2.0 * m.interface_velocity),
            "m/s",
        ),
    ];
    let mut out = format!(
        "Impedance match: flyer {flyer_name} at {:.2} m/s on target {target_name} at rest\n\
         (linear Us-up Hugoniots; lab frame, flyer moving in +x)\n\n",
        m.impact_velocity
    );
    let label_w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let value_w = rows.iter().map(|r| r.1.len()).max().unwrap_or(0);
    for (label, value, unit) in rows {
        let _ = writeln!(out, "  {label:<label_w$}  {value:>value_w$} {unit}");
    }
    out
}

fn strength_text(s: &Strength) -> String {
    match s {
        Strength::None => "none (hydrodynamic)".into(),
        _ => format!("{}: {}", s.model_name(), s.describe()),
    }
}

fn failure_text(f: &Failure) -> String {
    match f {
        Failure::None => "none".into(),
        _ => format!("{}: {}", f.model_name(), f.describe()),
    }
}

/// What `hugoniot materials` prints: a summary table (name, rho0, reference sound speed,
/// EOS, strength and failure models), then one block per material with every constant
/// (with units), the specific heat, the viscosity and the source.
pub fn format_material_table(materials: &[Material]) -> String {
    let header = [
        "name",
        "rho0 [kg/m^3]",
        "c_ref [m/s]",
        "eos",
        "strength",
        "failure",
    ];
    let rows: Vec<[String; 6]> = materials
        .iter()
        .map(|m| {
            [
                m.name.clone(),
                format!("{}", m.density),
                format!("{:.1}", m.eos.reference_sound_speed(m.density)),
                m.eos.model_name().to_string(),
                m.strength.model_name().to_string(),
                m.failure.model_name().to_string(),
            ]
        })
        .collect();
    let mut widths = header.map(str::len);
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.len());
        }
    }
    let mut out = String::new();
    let line = |out: &mut String, cells: &[&str]| {
        let mut text = String::new();
        for (i, (cell, w)) in cells.iter().zip(widths).enumerate() {
            // Numbers right-aligned, text left-aligned.
            if i == 1 || i == 2 {
                let _ = write!(text, "{cell:>w$}  ");
            } else {
                let _ = write!(text, "{cell:<w$}  ");
            }
        }
        let _ = writeln!(out, "{}", text.trim_end());
    };
    line(&mut out, &header);
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    line(
        &mut out,
        &rule.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    for row in &rows {
        line(
            &mut out,
            &row.iter().map(String::as_str).collect::<Vec<_>>(),
        );
    }
    for m in materials {
        let _ = writeln!(out, "\n{}", m.name);
        let mut field = |key: &str, value: String| {
            let _ = writeln!(out, "  {key:<14} {value}");
        };
        field("density", format!("{} kg/m^3", m.density));
        field(
            "eos",
            format!("{}: {}", m.eos.model_name(), m.eos.describe()),
        );
        field("strength", strength_text(&m.strength));
        field("failure", failure_text(&m.failure));
        field(
            "specific heat",
            m.specific_heat
                .map_or("-".into(), |cv| format!("{cv} J/(kg K)")),
        );
        if m.viscosity != 0.0 {
            field("viscosity", format!("{} Pa s", short_number(m.viscosity)));
        }
        field(
            "source",
            if m.source.is_empty() {
                "-".into()
            } else {
                m.source.clone()
            },
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::hugoniot::LinearHugoniot;
    use crate::analytic::impedance::impedance_match;
    use crate::material::library;

    #[test]
    fn shock_report_v1() {
        let h = LinearHugoniot::new(2785.0, 5328.0, 1.338);
        let text = format_shock_report("al2024", "al2024", &impedance_match(&h, &h, 1000.0));
        assert!(text.contains("8.350822 GPa"), "{text}");
        assert!(text.contains("500.0000 m/s"));
        assert!(text.contains("5997.00 m/s"));
        assert!(text.contains("3038.320 kg/m^3"));
        // Aligned: every value line has its unit column at the same offset... check the values end together.
        let ends: Vec<usize> = text
            .lines()
            .filter(|l| l.starts_with("  "))
            .map(|l| l.rfind(' ').unwrap())
            .collect();
        assert!(ends.windows(2).all(|w| w[0] == w[1]), "{text}");
    }

    #[test]
    fn material_table_lists_everything() {
        let all = library::all();
        let text = format_material_table(&all);
        for m in &all {
            assert!(text.contains(&format!("\n{}\n", m.name)), "{}", m.name);
            assert!(text.contains(&m.source));
        }
        assert!(text.contains("c0 = 5328 m/s, s = 1.338, gamma0 = 2, a = 0"));
    }
}
