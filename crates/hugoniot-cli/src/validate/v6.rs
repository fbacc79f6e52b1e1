//! V6: seed 002's water-filled ABS capsule on a rigid wall at 45 degrees (docs/validation.md,
//! V6). The three shipped examples (`capsule_25`, `capsule_25_spin`, `capsule_100`, half
//! models) at the seed's resolution with `--full`; without it, the same cases with the water
//! at twice the spacing, to the first peaks, and the 25 m/s case as a full model beside its
//! half, which is what shows that the half model gives the full model's answer.
//!
//! The judged figures are the code's own bounds and balances: the largest wall pressure
//! against the shock-corrected water hammer rho (c + s v_n) v_n of the water (s from the
//! water's Tait EOS, (n + 1) / 4) and the elastic impact of the shell itself,
//! rho_s c_L v_n (the shell meets the wall first); the energy balance within 1% of the
//! initial kinetic energy; the hourglass work below 10% of the shell's internal energy;
//! failure at 100 m/s. Seed 002's figures (LS-DYNA) are shown beside them, not judged.

use super::{example, run_case, Check, Row, Settings};
use anyhow::{anyhow, Result};
use hugoniot::eos::Eos;
use hugoniot::material::library::lookup;
use hugoniot::run::RunSummary;
use std::path::Path;

/// One V6 case: the example, its speed (m/s) and seed 002's figures (largest wall pressure,
/// Pa; largest von Mises stress, Pa), as its Table 2 gives them: 1.24e8 Pa and 246 MPa at
/// 100 m/s, 1.725e7 Pa and 50.2 MPa spinning at 25 m/s, 1.96e7 Pa and 40.57 MPa at 25 m/s.
struct Case {
    example: &'static str,
    label: &'static str,
    speed: f64,
    seed_wall: f64,
    seed_von_mises: f64,
}

const CASES: [Case; 3] = [
    Case {
        example: "capsule_25",
        label: "25 m/s",
        speed: 25.0,
        seed_wall: 1.96e7,
        seed_von_mises: 40.57e6,
    },
    Case {
        example: "capsule_25_spin",
        label: "25 m/s, 5 rpm",
        speed: 25.0,
        seed_wall: 1.725e7,
        seed_von_mises: 50.2e6,
    },
    Case {
        example: "capsule_100",
        label: "100 m/s",
        speed: 100.0,
        seed_wall: 1.24e8,
        seed_von_mises: 246e6,
    },
];

/// The end of the reduced runs, s: past the first wall peak and the water's slam on the
/// shell at 25 m/s, past the first failure at 100 m/s.
const REDUCED_END: f64 = 4.0e-3;

/// The water's and the shell's bounds on the wall pressure at normal speed `vn`, Pa: the
/// shock-corrected water hammer and the shell's elastic impact.
pub fn wall_bounds(vn: f64) -> Result<(f64, f64)> {
    let water = lookup("water").ok_or_else(|| anyhow!("no water in the library"))?;
    let Eos::Tait(t) = &water.eos else {
        return Err(anyhow!("V6: the library's water is no longer a Tait fluid"));
    };
    let s = 0.25 * (t.gamma + 1.0);
    let hammer = water.density * (t.c0 + s * vn) * vn;
    let abs = lookup("abs").ok_or_else(|| anyhow!("no abs in the library"))?;
    let c = abs.eos.reference_sound_speed(abs.density);
    let g = abs.strength.shear_modulus();
    let c_l = (c * c + 4.0 / 3.0 * g / abs.density).sqrt();
    Ok((hammer, abs.density * c_l * vn))
}

/// The example `name` at the reduced resolution (the water at 8 mm; the shell as shipped:
/// a coarser shell of 8 mm faces over its 2 mm layers inverts its elements under the
/// water's slam), to `end`.
fn reduced(name: &str, end: f64, full_model: bool) -> Result<String> {
    let text = example(name)?;
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        // The full model: the symmetry plane's table left out.
        if full_model && line.starts_with("[[symmetry_planes]]") {
            skip = true;
            continue;
        }
        if skip {
            if line.starts_with('[') {
                skip = false;
            } else {
                continue;
            }
        }
        let l = if line.starts_with("end = ") {
            format!("end = {end:e}")
        } else if line.starts_with("spacing = 4.0e-3") {
            "spacing = 8.0e-3".to_string()
        } else if line.starts_with("output_every = ") {
            format!("output_every = {:e}", end / 4.0)
        } else if line.starts_with("views = [") {
            // The views of the reduced runs: at its end only.
            skip_views(&mut out, end);
            continue;
        } else if line.starts_with("  { time = ") || line == "]" {
            continue;
        } else {
            line.to_string()
        };
        out.push_str(&l);
        out.push('\n');
    }
    for key in ["spacing = 8.0e-3", "end = "] {
        if !out.contains(key) {
            return Err(anyhow!("V6: the example {name} no longer holds `{key}`"));
        }
    }
    Ok(out)
}

fn skip_views(out: &mut String, end: f64) {
    out.push_str(&format!(
        "views = [{{ time = {end:e}, from = \"top\" }}, {{ time = {end:e}, from = \"side\" }}]\n"
    ));
}

fn metric(s: &RunSummary, k: &str) -> Result<f64> {
    s.metrics
        .get(k)
        .copied()
        .ok_or_else(|| anyhow!("V6: the run reports no `{k}`"))
}

/// The rows of one run of `case`.
fn case_rows(case: &Case, s: &RunSummary, dir: &Path, rows: &mut Vec<Row>) -> Result<()> {
    let vn = case.speed * std::f64::consts::FRAC_1_SQRT_2;
    let (hammer, shell) = wall_bounds(vn)?;
    let label = case.label;
    let peak = metric(s, "wall.wall.peak_pressure").unwrap_or(0.0);
    rows.push(Row {
        case: "V6",
        quantity: format!(
            "{label}: largest wall pressure (8 mm cell) against the shell's impact rho_s c_L v_n (water hammer {:.1} MPa)",
            hammer / 1e6
        ),
        unit: "MPa",
        computed: peak / 1e6,
        reference: Some(shell.max(hammer) / 1e6),
        check: Check::AtMost(0.0),
        seed: Some(case.seed_wall / 1e6),
    });
    rows.push(Row {
        case: "V6",
        quantity: format!("{label}: largest von Mises stress in the shell"),
        unit: "MPa",
        computed: metric(s, "fe.capsule.max_von_mises").unwrap_or(0.0) / 1e6,
        reference: None,
        check: Check::Info,
        seed: Some(case.seed_von_mises / 1e6),
    });
    rows.push(Row {
        case: "V6",
        quantity: format!("{label}: energy error / initial kinetic energy"),
        unit: "",
        computed: s.energy_error,
        reference: Some(0.0),
        check: Check::Absolute(0.01),
        seed: None,
    });
    let hg = metric(s, "fe.capsule.hourglass_share").unwrap_or(0.0);
    rows.push(Row {
        case: "V6",
        quantity: format!("{label}: hourglass work / shell internal energy"),
        unit: "",
        computed: hg,
        reference: Some(0.1),
        check: Check::AtMost(0.0),
        seed: None,
    });
    let failed = metric(s, "fe.capsule.failed_elements")?;
    rows.push(Row {
        case: "V6",
        quantity: format!("{label}: eroded shell elements"),
        unit: "",
        computed: failed,
        reference: (case.speed > 50.0).then_some(0.0),
        check: if case.speed > 50.0 {
            Check::Greater
        } else {
            Check::Info
        },
        seed: None,
    });
    if let Ok(t) = metric(s, "fe.capsule.first_failure_time") {
        let at = ["x", "y", "z"]
            .map(|a| metric(s, &format!("fe.capsule.first_failure_{a}")).unwrap_or(f64::NAN));
        rows.push(Row {
            case: "V6",
            quantity: format!(
                "{label}: first failure at ({:.0}, {:.0}, {:.0}) mm",
                at[0] * 1e3,
                at[1] * 1e3,
                at[2] * 1e3
            ),
            unit: "ms",
            computed: t * 1e3,
            reference: None,
            check: Check::Info,
            seed: None,
        });
    }
    crate::plots::plot_run(dir, &[])?;
    Ok(())
}

/// Run V6 (reduced, or the examples with `--full`) and add its rows.
pub fn v6(set: Settings, dir: &Path, rows: &mut Vec<Row>) -> Result<()> {
    let mut half_25 = None;
    for case in &CASES {
        let d = dir.join(case.example);
        let text = if set.full {
            let t = example(case.example)?.to_string();
            if case.example == "capsule_25" {
                // The 25 m/s case to 0.1 s (seed 002's whole record).
                t.replace("end = 2.0e-2 ", "end = 1.0e-1 ")
            } else {
                t
            }
        } else {
            reduced(case.example, REDUCED_END, false)?
        };
        eprintln!("V6: capsule at {} ...", case.label);
        let s = run_case(&text, &d, set)?;
        case_rows(case, &s, &d, rows)?;
        if case.example == "capsule_25" {
            half_25 = Some(s);
        }
    }
    if !set.full {
        // The half model against the full model, at the reduced resolution.
        let half = half_25.ok_or_else(|| anyhow!("V6: no 25 m/s run"))?;
        eprintln!("V6: the full (not halved) capsule at 25 m/s ...");
        let d = dir.join("capsule_25_full_model");
        let full = run_case(&reduced("capsule_25", REDUCED_END, true)?, &d, set)?;
        // Judged while the shell is whole: the wall impulse at the half model's first
        // failure. Once elements erode, the full model's two halves tear apart at
        // different steps (an element at the tensile strength erodes on one side a step
        // before its mirror image, from round-off), which a half model cannot show: the
        // figures at the end are given beside, not judged.
        let t_fail = metric(&half, "fe.capsule.first_failure_time").unwrap_or(REDUCED_END);
        let impulse_at = |run: &str| -> Result<f64> {
            let cols = super::csv_columns(
                &dir.join(run).join("walls/wall.csv"),
                &["time_s", "impulse_normal_Ns"],
            )?;
            interpolate(&cols[0], &cols[1], t_fail)
        };
        rows.push(Row {
            case: "V6",
            quantity: format!(
                "25 m/s: half model against the full model, normal wall impulse at the first failure ({:.2} ms)",
                t_fail * 1e3
            ),
            unit: "N s",
            computed: 2.0 * impulse_at("capsule_25")?,
            reference: Some(impulse_at("capsule_25_full_model")?),
            check: Check::Relative(0.02),
            seed: None,
        });
        for (k, what, unit, scale) in [
            (
                "wall.wall.impulse_normal",
                "normal wall impulse",
                "N s",
                1.0,
            ),
            (
                "wall.wall.peak_pressure",
                "largest wall pressure",
                "MPa",
                1e-6,
            ),
            (
                "fe.capsule.max_von_mises",
                "largest von Mises stress",
                "MPa",
                1e-6,
            ),
        ] {
            // The half model's impulse is half the full model's.
            let factor = if k.ends_with("impulse_normal") {
                2.0
            } else {
                1.0
            };
            let computed = factor * metric(&half, k)? * scale;
            let reference = metric(&full, k)? * scale;
            rows.push(Row {
                case: "V6",
                quantity: format!(
                    "25 m/s: half model against the full model at {:.0} ms, {what} (full model {reference:.4} {unit})",
                    REDUCED_END * 1e3
                ),
                unit,
                computed,
                reference: None,
                check: Check::Info,
                seed: None,
            });
        }
    }
    Ok(())
}

/// `y` at `t` on the series (`ts`, `y`), linear between samples.
fn interpolate(ts: &[f64], y: &[f64], t: f64) -> Result<f64> {
    let k = ts.partition_point(|&s| s < t);
    if ts.is_empty() || k >= ts.len() {
        return Err(anyhow!("V6: the wall record ends before {t} s"));
    }
    if k == 0 {
        return Ok(y[0]);
    }
    let w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
    Ok(y[k - 1] + w * (y[k] - y[k - 1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reduced cases are the shipped examples with the water at 8 mm, to the reduced
    /// end, and the full model lacks only the symmetry plane: a change to the examples
    /// that broke the substitution fails here, not in a validation run.
    #[test]
    fn the_reduced_cases_are_the_examples_coarsened() {
        for case in &CASES {
            let text = reduced(case.example, REDUCED_END, false).unwrap();
            let loaded = hugoniot::scenario::parse(&text, None).unwrap();
            let sc = &loaded.scenario;
            assert_eq!(sc.time.end, REDUCED_END);
            assert_eq!(sc.bodies[0].spacing, 8.0e-3);
            assert_eq!(sc.symmetry_planes.len(), 1);
            assert_eq!(sc.output.views.len(), 2);
            let full = reduced(case.example, REDUCED_END, true).unwrap();
            let loaded = hugoniot::scenario::parse(&full, None).unwrap();
            assert!(loaded.scenario.symmetry_planes.is_empty());
            assert_eq!(loaded.scenario.bodies.len(), 2);
        }
    }

    /// The bounds at 25 m/s (v_n = 17.68 m/s): the water hammer with s = (7.15 + 1) / 4,
    /// the shell's elastic impact with c_L = sqrt((K + 4G/3) / rho).
    #[test]
    fn the_wall_bounds_are_the_water_hammer_and_the_shells_impact() {
        let vn = 25.0 * std::f64::consts::FRAC_1_SQRT_2;
        let (hammer, shell) = wall_bounds(vn).unwrap();
        let expect = 1000.0 * (1500.0 + 0.25 * 8.15 * vn) * vn;
        assert!((hammer / expect - 1.0).abs() < 1e-12, "{hammer}");
        assert!((shell / 1e6 - 47.7).abs() < 0.5, "{shell}");
    }
}
