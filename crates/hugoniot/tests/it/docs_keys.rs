//! Every key the scenario parser accepts is documented in docs/scenario.md.
//!
//! The keys come from the parser's own lists (`hugoniot::scenario::known_keys`, the lists
//! that its "unknown key, did you mean" errors check against), so a key added to the
//! parser without a line in the reference fails here.
//!
//! The reference's format, which this test reads: each table has a section whose heading
//! names it in backticks (`[time]`, `[[bodies]]`, `bodies.shape.box`; brackets are
//! ignored), a material model's section is headed `EOS: MODEL`, `Strength: MODEL` or
//! `Failure: MODEL`, the top level's `Top level`; each key is a table row of that section
//! whose first cell is the key in backticks: "| `end` | s | required | > 0 | ... |".

use std::collections::{HashMap, HashSet};
use std::path::Path;

/// The section names a heading answers to: every backticked span with its brackets
/// stripped, and the heading's text lowercased with "kind: model" read as "kind.model".
fn heading_names(heading: &str) -> Vec<String> {
    let text = heading.trim_start_matches('#').trim();
    let mut names: Vec<String> = text
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|s| s.trim_matches(['[', ']']).to_string())
        .collect();
    let lower = text.to_lowercase();
    names.push(lower.replace(": ", "."));
    if lower.starts_with("top level") {
        names.push(String::new());
    }
    names
}

/// Section name -> the keys its table rows document.
fn documented(md: &str) -> HashMap<String, HashSet<String>> {
    let mut out: HashMap<String, HashSet<String>> = HashMap::new();
    let mut current: Vec<String> = Vec::new();
    let mut in_code = false;
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        if line.starts_with('#') {
            current = heading_names(line);
            for n in &current {
                out.entry(n.clone()).or_default();
            }
        } else if let Some(rest) = line.trim_start().strip_prefix("| `") {
            if let Some(key) = rest.split('`').next() {
                for n in &current {
                    out.entry(n.clone()).or_default().insert(key.to_string());
                }
            }
        }
    }
    out
}

/// The heading a table's section needs, for the failure message.
fn expected_heading(table: &str) -> String {
    let model = |kind: &str| table.strip_prefix(kind).and_then(|m| m.strip_prefix('.'));
    if let Some(m) = model("eos") {
        format!("\"EOS: {m}\"")
    } else if let Some(m) = model("strength") {
        format!("\"Strength: {m}\"")
    } else if let Some(m) = model("failure") {
        format!("\"Failure: {m}\"")
    } else {
        format!("naming `{table}`")
    }
}

#[test]
fn every_parser_key_is_in_the_scenario_reference() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario.md");
    let md = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let docs = documented(&md);
    let keys = hugoniot::scenario::known_keys();
    assert!(keys.len() > 50, "the parser lists only {} keys", keys.len());
    let mut missing = Vec::new();
    for (table, key) in &keys {
        let shown = if table.is_empty() {
            "the top level".to_string()
        } else {
            format!("`{table}`")
        };
        match docs.get(table) {
            None => missing.push(format!(
                "{shown}: no section (a heading {}) for key `{key}`",
                expected_heading(table)
            )),
            Some(rows) if !rows.contains(*key) => missing.push(format!(
                "{shown}: key `{key}` has no row \"| `{key}` | ...\""
            )),
            Some(_) => {}
        }
    }
    assert!(
        missing.is_empty(),
        "{} of {} parser keys are not documented in docs/scenario.md:\n  {}",
        missing.len(),
        keys.len(),
        missing.join("\n  ")
    );
}

#[test]
fn the_reference_reader_finds_rows_under_their_heading() {
    let md = "## Top level\n| `title` | - |\n## `[time]`\n| `end` | s |\n```\n| `cfl` |\n```\n\
              ### EOS: tait\n| `c0` | m/s |\n";
    let d = documented(md);
    assert!(d[""].contains("title"));
    assert!(d["time"].contains("end"));
    assert!(
        !d["time"].contains("cfl"),
        "a row inside a code block is not a row"
    );
    assert!(d["eos.tait"].contains("c0"));
    assert!(!d["time"].contains("c0"));
}
