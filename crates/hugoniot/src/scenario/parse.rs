//! TOML text -> validated `Scenario` (docs/scenario.md is the contract).
//!
//! The document is parsed with `toml::de::DeTable`, which keeps the byte span of every
//! key and value, and walked by hand: each table first rejects unknown keys (with a
//! "did you mean" suggestion), then reads its keys one by one, so every error names the
//! key path (`bodies[1].spacing`) and points at its line and column. Material models are
//! read `model` key first, then the model's own keys (no serde tagged enums), so a
//! missing or wrong constant points at its own line too.
//!
//! Physics that is parsed and validated but not yet implemented by the solver is refused
//! by [`check_supported`], driven by the [`UNSUPPORTED`] list.

// `ScenarioError` is the shared error type (its fields are the interface) and errors are
// the cold path: boxing it would change the API for no measurable gain.
#![allow(clippy::result_large_err)]

use super::error::SpanMap;
use super::model::*;
use super::{Loaded, ScenarioError};
use crate::eos::Eos;
use crate::geometry::Shape;
use crate::material::{library, Failure, Material, Strength};
use std::collections::HashSet;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

type R<T> = Result<T, ScenarioError>;
type Val<'i> = Spanned<DeValue<'i>>;

/// Parse and validate scenario text. `file` names the source in messages; it also sets
/// the default output directory `out/<file stem>`.
///
/// Refuses, after full validation, physics the solver does not implement yet (see
/// [`check_supported`]).
pub fn parse(text: &str, file: Option<&Path>) -> Result<Loaded, ScenarioError> {
    let loaded = parse_unchecked(text, file)?;
    check_supported(&loaded)?;
    Ok(loaded)
}

/// Parse and validate scenario text like [`parse`], but without refusing physics that
/// is not implemented yet (walls, strength, ...). For tools that only read scenarios
/// (echo, listing); a run must go through [`parse`].
pub fn parse_unchecked(text: &str, file: Option<&Path>) -> Result<Loaded, ScenarioError> {
    let mut ctx = Ctx::new(text, file);
    let doc = DeTable::parse(text).map_err(|e| ctx.toml_error(&e))?;
    let root = Tab {
        path: String::new(),
        table: doc.get_ref(),
        loc: (1, 1),
    };
    let scenario = read_scenario(&mut ctx, &root, file)?;
    Ok(Loaded {
        scenario,
        spans: ctx.spans,
        source: text.to_string(),
    })
}

/// Read and parse a scenario file.
pub fn load(path: &Path) -> Result<Loaded, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        key: String::new(),
        message: format!("cannot read {}: {e}", path.display()),
        help: None,
        line: None,
        column: None,
        file: Some(path.display().to_string()),
    })?;
    parse(&text, Some(path))
}

// ---------------------------------------------------------------------------------------
// Unsupported physics
// ---------------------------------------------------------------------------------------

/// Features that are parsed and validated but that the solver does not implement yet.
/// Each entry is the feature's name as [`check_supported`] reports it: a strength or
/// failure model as `strength.MODEL` / `failure.MODEL`, and `walls`, `symmetry_planes`,
/// `sph.artificial_stress`. When a feature lands, delete its entry: nothing else changes.
pub const UNSUPPORTED: &[&str] = &[];

/// Refuse a validated scenario that uses a feature listed in [`UNSUPPORTED`]. The error
/// points at the key that asks for the feature.
pub fn check_supported(loaded: &Loaded) -> Result<(), ScenarioError> {
    let s = &loaded.scenario;
    let spans = &loaded.spans;
    let refuse = |feature: &str, key: &str, what: String, alt: &str| -> R<()> {
        if UNSUPPORTED.contains(&feature) {
            return Err(spans.error(
                key,
                format!("{what} is parsed but not supported yet: it comes in a later version"),
                Some(format!("to run with this version, {alt}")),
            ));
        }
        Ok(())
    };
    for (mi, m) in s.materials.iter().enumerate() {
        // Point at the [materials.X] key when the file has it, else at the first body
        // that uses the (library) material.
        let body_key = s
            .bodies
            .iter()
            .position(|b| b.material == mi)
            .map(|i| format!("bodies[{i}].material"))
            .unwrap_or_default();
        let at = |sub: &str| {
            let k = format!("materials.{}.{sub}", m.name);
            if spans.entries.contains_key(&k) {
                format!("{k}.model")
            } else {
                body_key.clone()
            }
        };
        if m.strength != Strength::None {
            let model = m.strength.model_name();
            refuse(
                &format!("strength.{model}"),
                &at("strength"),
                format!("strength model `{model}` (material `{}`)", m.name),
                "use `strength = { model = \"none\" }` (hydrodynamic)",
            )?;
        }
        if m.failure != Failure::None {
            let model = m.failure.model_name();
            refuse(
                &format!("failure.{model}"),
                &at("failure"),
                format!("failure model `{model}` (material `{}`)", m.name),
                "use `failure = { model = \"none\" }`",
            )?;
        }
    }
    if s.sph.artificial_stress.is_some() {
        refuse(
            "sph.artificial_stress",
            "sph.artificial_stress",
            "`sph.artificial_stress`".into(),
            "set `artificial_stress = false` or remove it",
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Context: positions, spans, errors
// ---------------------------------------------------------------------------------------

struct Ctx<'s> {
    text: &'s str,
    /// Byte offset of the start of each line, and (for non-ASCII text; empty for ASCII)
    /// the number of characters before every `MARK`-th byte, so that [`Ctx::pos`] neither
    /// rescans the text for every key nor counts a long line from its start (either is
    /// quadratic in the size of the file).
    line_starts: Vec<usize>,
    char_marks: Vec<usize>,
    spans: SpanMap,
    /// The scenario file's directory, against which relative file keys (`bodies.mesh`)
    /// resolve; empty (the working directory) without a file.
    base: PathBuf,
}

/// Spacing of `Ctx::char_marks`, bytes.
const MARK: usize = 64;

fn is_char_start(b: u8) -> bool {
    (b & 0xC0) != 0x80
}

impl<'s> Ctx<'s> {
    fn new(text: &'s str, file: Option<&Path>) -> Self {
        let bytes = text.as_bytes();
        let line_starts = std::iter::once(0)
            .chain(
                bytes
                    .iter()
                    .enumerate()
                    .filter(|&(_, &b)| b == b'\n')
                    .map(|(i, _)| i + 1),
            )
            .collect();
        let char_marks = if text.is_ascii() {
            Vec::new()
        } else {
            std::iter::once(0)
                .chain(bytes.chunks(MARK).scan(0, |n, c| {
                    *n += c.iter().filter(|&&b| is_char_start(b)).count();
                    Some(*n)
                }))
                .collect()
        };
        Ctx {
            text,
            line_starts,
            char_marks,
            spans: SpanMap {
                entries: Default::default(),
                file: file.map(|f| f.display().to_string()),
            },
            base: file
                .and_then(Path::parent)
                .map(Path::to_path_buf)
                .unwrap_or_default(),
        }
    }

    /// Characters before byte `off` (<= the text's length).
    fn chars_before(&self, off: usize) -> usize {
        if self.char_marks.is_empty() {
            return off;
        }
        let k = off / MARK;
        let rest = &self.text.as_bytes()[k * MARK..off];
        self.char_marks[k] + rest.iter().filter(|&&b| is_char_start(b)).count()
    }

    /// 1-based line and column (in characters) of a byte offset.
    fn pos(&self, off: usize) -> (usize, usize) {
        let off = off.min(self.text.len());
        // The 1-based line: how many lines start at or before `off`.
        let line = self.line_starts.partition_point(|&s| s <= off);
        let start = self.line_starts[line - 1];
        (line, self.chars_before(off) - self.chars_before(start) + 1)
    }

    fn record(&mut self, path: &str, span: &Range<usize>) {
        let p = self.pos(span.start);
        self.spans.entries.entry(path.to_string()).or_insert(p);
    }

    fn err_at(
        &self,
        key: &str,
        loc: (usize, usize),
        message: impl Into<String>,
        help: Option<String>,
    ) -> ScenarioError {
        ScenarioError {
            key: key.to_string(),
            message: message.into(),
            help,
            line: Some(loc.0),
            column: Some(loc.1),
            file: self.spans.file.clone(),
        }
    }

    fn err_span(
        &self,
        key: &str,
        span: &Range<usize>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> ScenarioError {
        self.err_at(key, self.pos(span.start), message, help)
    }

    fn toml_error(&self, e: &toml::de::Error) -> ScenarioError {
        let loc = e.span().map(|s| self.pos(s.start));
        // Quote the text the parser stopped at (the duplicated key, the stray token), so the
        // message names it even where the toml crate's does not.
        let snippet = e
            .span()
            .and_then(|s| self.text.get(s.start..s.end.min(s.start + 40)))
            .map(|t| t.lines().next().unwrap_or("").trim())
            .filter(|t| !t.is_empty());
        let at = snippet.map_or(String::new(), |t| format!(" (at `{t}`)"));
        ScenarioError {
            key: snippet
                .filter(|_| e.message().contains("duplicate key"))
                .map_or(String::new(), |t| t.to_string()),
            message: format!("malformed TOML: {}{at}", e.message().trim()),
            help: None,
            line: loc.map(|l| l.0),
            column: loc.map(|l| l.1),
            file: self.spans.file.clone(),
        }
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// "did you mean `x`?" for the closest candidate, if one is close enough.
fn suggest(word: &str, candidates: &[&str]) -> Option<String> {
    candidates
        .iter()
        .map(|c| (strsim::jaro_winkler(word, c), *c))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| format!("did you mean `{c}`?"))
}

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

fn fmt_vec(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

// ---------------------------------------------------------------------------------------
// Values
// ---------------------------------------------------------------------------------------

fn wrong_type(ctx: &Ctx, path: &str, v: &Val, expected: &str) -> ScenarioError {
    ctx.err_span(
        path,
        &v.span(),
        format!("expected {expected}, found {}", type_name(v.get_ref())),
        None,
    )
}

fn int_of(ctx: &Ctx, path: &str, v: &Val) -> R<i64> {
    match v.get_ref() {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .map_err(|_| ctx.err_span(path, &v.span(), "integer out of range", None)),
        _ => Err(wrong_type(ctx, path, v, "an integer")),
    }
}

fn num_of(ctx: &Ctx, path: &str, v: &Val) -> R<f64> {
    let x = match v.get_ref() {
        DeValue::Integer(_) => int_of(ctx, path, v)? as f64,
        DeValue::Float(f) => f
            .as_str()
            .parse::<f64>()
            .map_err(|_| ctx.err_span(path, &v.span(), "invalid float", None))?,
        _ => return Err(wrong_type(ctx, path, v, "a number")),
    };
    if !x.is_finite() {
        return Err(ctx.err_span(path, &v.span(), "must be a finite number", None));
    }
    Ok(x)
}

fn str_of<'a>(ctx: &Ctx, path: &str, v: &'a Val) -> R<&'a str> {
    v.get_ref()
        .as_str()
        .ok_or_else(|| wrong_type(ctx, path, v, "a string"))
}

fn array_of<'a, 'i>(ctx: &mut Ctx, path: &str, v: &'a Val<'i>) -> R<&'a [Val<'i>]> {
    match v.get_ref() {
        DeValue::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                ctx.record(&format!("{path}[{i}]"), &e.span());
            }
            Ok(a)
        }
        _ => Err(wrong_type(ctx, path, v, "an array")),
    }
}

fn vec_of(ctx: &mut Ctx, path: &str, v: &Val) -> R<Vec<f64>> {
    let a = array_of(ctx, path, v)?;
    a.iter()
        .enumerate()
        .map(|(i, e)| num_of(ctx, &format!("{path}[{i}]"), e))
        .collect()
}

/// A table as it is walked: its key path and where it starts (for missing-key errors).
struct Tab<'a, 'i> {
    path: String,
    table: &'a DeTable<'i>,
    loc: (usize, usize),
}

impl<'a, 'i> Tab<'a, 'i> {
    /// Wrap a table value, recording the position of each of its keys.
    fn of(ctx: &mut Ctx, path: &str, v: &'a Val<'i>) -> R<Self> {
        let table = v
            .get_ref()
            .as_table()
            .ok_or_else(|| wrong_type(ctx, path, v, "a table"))?;
        ctx.record(path, &v.span());
        for (k, val) in table.iter() {
            ctx.record(&join(path, k.get_ref()), &k.span());
            let _ = val;
        }
        let loc = ctx
            .spans
            .entries
            .get(path)
            .copied()
            .unwrap_or_else(|| ctx.pos(v.span().start));
        Ok(Tab {
            path: path.to_string(),
            table,
            loc,
        })
    }

    fn key(&self, k: &str) -> String {
        join(&self.path, k)
    }

    fn get(&self, k: &str) -> Option<&'a Val<'i>> {
        self.table.get(k)
    }

    /// The table's name in messages.
    fn describe(&self) -> String {
        if self.path.is_empty() {
            "the top level".into()
        } else {
            format!("table `{}`", self.path)
        }
    }

    /// Reject any key not in `allowed`, with a suggestion.
    fn allow(&self, ctx: &Ctx, allowed: &[&str]) -> R<()> {
        let mut keys: Vec<_> = self.table.iter().map(|(k, _)| k).collect();
        keys.sort_by_key(|k| k.span().start);
        for k in keys {
            let name: &str = k.get_ref();
            if !allowed.contains(&name) {
                let help = suggest(name, allowed).unwrap_or_else(|| {
                    format!(
                        "accepted keys in {}: {}",
                        self.describe(),
                        allowed
                            .iter()
                            .map(|a| format!("`{a}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                });
                return Err(ctx.err_span(
                    &self.key(name),
                    &k.span(),
                    format!("unknown key `{name}` in {}", self.describe()),
                    Some(help),
                ));
            }
        }
        Ok(())
    }

    fn missing(&self, ctx: &Ctx, k: &str, what: &str) -> ScenarioError {
        ctx.err_at(
            &self.key(k),
            self.loc,
            format!("missing required key `{k}` in {}", self.describe()),
            Some(format!("add `{k} = ...` ({what})")),
        )
    }

    /// An error about the value of key `k` (at the value, or at the table if absent).
    fn bad(&self, ctx: &Ctx, k: &str, message: impl Into<String>) -> ScenarioError {
        match self.get(k) {
            Some(v) => ctx.err_span(&self.key(k), &v.span(), message, None),
            None => ctx.err_at(&self.key(k), self.loc, message, None),
        }
    }

    fn check(&self, ctx: &Ctx, k: &str, ok: bool, message: impl Into<String>) -> R<()> {
        if ok {
            Ok(())
        } else {
            Err(self.bad(ctx, k, message))
        }
    }

    fn num(&self, ctx: &Ctx, k: &str) -> R<Option<f64>> {
        self.get(k)
            .map(|v| num_of(ctx, &self.key(k), v))
            .transpose()
    }

    fn num_req(&self, ctx: &Ctx, k: &str, what: &str) -> R<f64> {
        self.num(ctx, k)?.ok_or_else(|| self.missing(ctx, k, what))
    }

    /// A number that must be > 0 if given.
    fn positive(&self, ctx: &Ctx, k: &str, unit: &str) -> R<Option<f64>> {
        let x = self.num(ctx, k)?;
        if let Some(x) = x {
            self.check(ctx, k, x > 0.0, format!("must be > 0 ({unit}), got {x:?}"))?;
        }
        Ok(x)
    }

    fn positive_req(&self, ctx: &Ctx, k: &str, unit: &str) -> R<f64> {
        self.positive(ctx, k, unit)?
            .ok_or_else(|| self.missing(ctx, k, &format!("a positive number, {unit}")))
    }

    fn int(&self, ctx: &Ctx, k: &str) -> R<Option<i64>> {
        self.get(k)
            .map(|v| int_of(ctx, &self.key(k), v))
            .transpose()
    }

    fn string(&self, ctx: &Ctx, k: &str) -> R<Option<&'a str>> {
        self.get(k)
            .map(|v| str_of(ctx, &self.key(k), v))
            .transpose()
    }

    fn string_req(&self, ctx: &Ctx, k: &str, what: &str) -> R<&'a str> {
        self.string(ctx, k)?
            .ok_or_else(|| self.missing(ctx, k, what))
    }

    fn boolean(&self, ctx: &Ctx, k: &str) -> R<Option<bool>> {
        self.get(k)
            .map(|v| {
                v.get_ref()
                    .as_bool()
                    .ok_or_else(|| wrong_type(ctx, &self.key(k), v, "a boolean (true or false)"))
            })
            .transpose()
    }

    /// A vector of numbers; `len` checks its length (`what` says why that length).
    fn vec(&self, ctx: &mut Ctx, k: &str, len: usize, what: &str) -> R<Option<Vec<f64>>> {
        let Some(v) = self.get(k) else {
            return Ok(None);
        };
        let x = vec_of(ctx, &self.key(k), v)?;
        if x.len() != len {
            return Err(ctx.err_span(
                &self.key(k),
                &v.span(),
                format!(
                    "expected {len} component{} ({what}), found {}",
                    if len == 1 { "" } else { "s" },
                    x.len()
                ),
                None,
            ));
        }
        Ok(Some(x))
    }

    fn vec_req(&self, ctx: &mut Ctx, k: &str, len: usize, what: &str) -> R<Vec<f64>> {
        self.vec(ctx, k, len, what)?
            .ok_or_else(|| self.missing(ctx, k, &format!("a vector of {len} numbers, {what}")))
    }

    fn sub(&self, ctx: &mut Ctx, k: &str) -> R<Option<Tab<'a, 'i>>> {
        self.get(k)
            .map(|v| Tab::of(ctx, &self.key(k), v))
            .transpose()
    }

    /// One of `choices` (an enumerated string).
    fn choice(&self, ctx: &Ctx, k: &str, choices: &[&str]) -> R<Option<&'a str>> {
        let Some(s) = self.string(ctx, k)? else {
            return Ok(None);
        };
        if !choices.contains(&s) {
            let list = choices
                .iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ");
            let help = match suggest(s, choices) {
                Some(d) => format!("{d} (accepted: {list})"),
                None => format!("accepted: {list}"),
            };
            let v = self.get(k).map(|v| v.span()).unwrap_or(0..0);
            return Err(ctx.err_span(
                &self.key(k),
                &v,
                format!("unknown value \"{s}\""),
                Some(help),
            ));
        }
        Ok(Some(s))
    }

    /// An array of tables (`[[bodies]]`), each wrapped.
    fn tables(&self, ctx: &mut Ctx, k: &str) -> R<Vec<Tab<'a, 'i>>> {
        let Some(v) = self.get(k) else {
            return Ok(Vec::new());
        };
        let path = self.key(k);
        let items = array_of(ctx, &path, v)?;
        items
            .iter()
            .enumerate()
            .map(|(i, e)| Tab::of(ctx, &format!("{path}[{i}]"), e))
            .collect()
    }

    /// A list of field names.
    fn fields(&self, ctx: &mut Ctx, k: &str) -> R<Option<Vec<Field>>> {
        let Some(v) = self.get(k) else {
            return Ok(None);
        };
        let path = self.key(k);
        let items = array_of(ctx, &path, v)?;
        let mut out = Vec::new();
        for (i, e) in items.iter().enumerate() {
            let p = format!("{path}[{i}]");
            let s = str_of(ctx, &p, e)?;
            let f = Field::parse(s).ok_or_else(|| {
                let d = suggest(s, Field::ALL_NAMES).map_or(String::new(), |d| format!("{d} "));
                ctx.err_span(
                    &p,
                    &e.span(),
                    format!("unknown field \"{s}\""),
                    Some(format!("{d}(fields: {})", Field::ALL_NAMES.join(", "))),
                )
            })?;
            if out.contains(&f) {
                return Err(ctx.err_span(
                    &p,
                    &e.span(),
                    format!("field \"{s}\" listed twice"),
                    None,
                ));
            }
            out.push(f);
        }
        if out.is_empty() {
            return Err(ctx.err_span(&path, &v.span(), "needs at least one field", None));
        }
        Ok(Some(out))
    }
}

// ---------------------------------------------------------------------------------------
// The document
// ---------------------------------------------------------------------------------------

const TOP_KEYS: &[&str] = &[
    "title",
    "dimension",
    "time",
    "sph",
    "materials",
    "bodies",
    "walls",
    "contacts",
    "symmetry_planes",
    "probes",
    "profiles",
    "output",
];

// The accepted keys of each table, as `Tab::allow` checks them (the material models'
// keys are in `EOS_MODELS`, `STRENGTH_MODELS` and `FAILURE_MODELS`).
const TIME_KEYS: &[&str] = &[
    "end",
    "cfl",
    "element_cfl",
    "dt_max",
    "output_every",
    "history_every",
];
const SPH_KEYS: &[&str] = &[
    "kernel",
    "h_factor",
    "variable_h",
    "h_limits",
    "density",
    "viscosity",
    "xsph",
    "artificial_stress",
    "gradient_correction",
    "neighbour_skin",
    "density_diffusion",
    "precision",
];
const VISCOSITY_KEYS: &[&str] = &["alpha", "beta", "eta", "switch", "alpha_min", "decay"];
const ARTIFICIAL_STRESS_KEYS: &[&str] = &["epsilon", "n"];
const MATERIAL_KEYS: &[&str] = &[
    "density",
    "specific_heat",
    "eos",
    "strength",
    "failure",
    "viscosity",
];
const BODY_KEYS: &[&str] = &[
    "name",
    "material",
    "shape",
    "spacing",
    "velocity",
    "angular_velocity",
    "rotate",
    "translate",
    "temperature",
    "internal_energy",
    "lattice_origin",
    "discretization",
    "elements",
    "hourglass",
    "mesh",
    "erode_inverted",
];
const ELEMENTS_KEYS: &[&str] = &["layers", "size"];
const HOURGLASS_KEYS: &[&str] = &["model", "coefficient"];
const BODY_CONTACT_KEYS: &[&str] = &["between", "model", "stiffness", "gap", "friction"];
const ROTATE_KEYS: &[&str] = &["axis", "degrees"];
const BOX_KEYS: &[&str] = &["min", "max"];
const SPHERE_KEYS: &[&str] = &["center", "radius"];
const SHELL_KEYS: &[&str] = &["center", "outer_radius", "thickness"];
const CYLINDER_KEYS: &[&str] = &["base", "axis", "radius", "length"];
const WALL_KEYS: &[&str] = &[
    "name",
    "point",
    "normal",
    "extent",
    "contact",
    "friction",
    "gauge_cell",
    "gauge_extent",
];
const CONTACT_KEYS: &[&str] = &["model", "stiffness"];
const SYMMETRY_PLANE_KEYS: &[&str] = &["point", "normal"];
const PROBE_KEYS: &[&str] = &["name", "at", "follow", "fields"];
const PROFILE_KEYS: &[&str] = &["name", "from", "to", "points", "fields"];
const OUTPUT_KEYS: &[&str] = &["directory", "snapshot_fields", "plots", "views"];
const VIEW_KEYS: &[&str] = &["time", "from", "direction", "up", "name"];

/// Every key the parser accepts, as (table, key), from the lists it checks keys against.
///
/// Tables are named as in error messages, without indices: `""` is the top level,
/// `materials.NAME` a material, `bodies` each `[[bodies]]` entry, `bodies.shape.box` a
/// shape's own keys. A material model's constants are under `eos.MODEL`,
/// `strength.MODEL` and `failure.MODEL` (beside `model` itself, under
/// `materials.NAME.eos` and so on). A test checks that docs/scenario.md documents each.
pub fn known_keys() -> Vec<(String, &'static str)> {
    let mut out = Vec::new();
    let mut add = |table: &str, keys: &[&'static str]| {
        out.extend(keys.iter().map(|k| (table.to_string(), *k)));
    };
    add("", TOP_KEYS);
    add("time", TIME_KEYS);
    add("sph", SPH_KEYS);
    add("sph.viscosity", VISCOSITY_KEYS);
    add("sph.artificial_stress", ARTIFICIAL_STRESS_KEYS);
    add("materials.NAME", MATERIAL_KEYS);
    for (kind, specs) in [
        ("eos", crate::eos::Eos::SPECS),
        ("strength", crate::strength::Strength::SPECS),
        ("failure", crate::failure::Failure::SPECS),
    ] {
        add(&format!("materials.NAME.{kind}"), &["model"]);
        for spec in specs {
            let keys: Vec<&'static str> = spec.params.iter().map(|p| p.key).collect();
            add(&format!("{kind}.{}", spec.name), &keys);
        }
    }
    add("bodies", BODY_KEYS);
    add("bodies.rotate", ROTATE_KEYS);
    add("bodies.elements", ELEMENTS_KEYS);
    add("bodies.hourglass", HOURGLASS_KEYS);
    add("contacts", BODY_CONTACT_KEYS);
    add("bodies.shape", SHAPES);
    add("bodies.shape.box", BOX_KEYS);
    add("bodies.shape.sphere", SPHERE_KEYS);
    add("bodies.shape.shell", SHELL_KEYS);
    add("bodies.shape.cylinder", CYLINDER_KEYS);
    add("bodies.shape.capsule", CYLINDER_KEYS);
    add("walls", WALL_KEYS);
    add("walls.contact", CONTACT_KEYS);
    add("symmetry_planes", SYMMETRY_PLANE_KEYS);
    add("probes", PROBE_KEYS);
    add("profiles", PROFILE_KEYS);
    add("output", OUTPUT_KEYS);
    add("output.views", VIEW_KEYS);
    out
}

/// The default fields of probes, profiles and snapshots.
const DEFAULT_FIELDS: [Field; 3] = [Field::Pressure, Field::Density, Field::Velocity];

/// The top level: `title` (free text, default ""), `dimension` (1, 2 or 3, required),
/// the tables below, and at least one `[[bodies]]`.
fn read_scenario(ctx: &mut Ctx, root: &Tab, file: Option<&Path>) -> R<Scenario> {
    for (k, _) in root.table.iter() {
        ctx.record(k.get_ref(), &k.span());
    }
    root.allow(ctx, TOP_KEYS)?;
    let title = root.string(ctx, "title")?.unwrap_or("").to_string();
    let dimension = match root.int(ctx, "dimension")? {
        None => return Err(root.missing(ctx, "dimension", "1, 2 or 3")),
        Some(d @ 1..=3) => d as usize,
        Some(d) => {
            return Err(root.bad(
                ctx,
                "dimension",
                format!("must be 1, 2 (plane strain) or 3, got {d}"),
            ))
        }
    };
    let time = match root.sub(ctx, "time")? {
        Some(t) => read_time(ctx, &t)?,
        None => return Err(root.missing(ctx, "time", "a [time] table with `end`")),
    };
    let empty = DeTable::new();
    let sph = match root.sub(ctx, "sph")? {
        Some(t) => read_sph(ctx, &t)?,
        None => read_sph(
            ctx,
            &Tab {
                path: "sph".into(),
                table: &empty,
                loc: (1, 1),
            },
        )?,
    };
    let defined = match root.sub(ctx, "materials")? {
        Some(t) => read_materials(ctx, &t)?,
        None => Vec::new(),
    };
    let mut materials: Vec<Material> = Vec::new();
    let mut bodies = Vec::new();
    let body_tabs = root.tables(ctx, "bodies")?;
    if body_tabs.is_empty() {
        return Err(ctx.err_at(
            "bodies",
            root.loc,
            "a scenario needs at least one [[bodies]] table",
            Some("add [[bodies]] with name, material, shape and spacing".into()),
        ));
    }
    let mut names = HashSet::new();
    for b in &body_tabs {
        let body = read_body(ctx, b, dimension, &defined, &mut materials)?;
        if !names.insert(body.name.clone()) {
            return Err(b.bad(
                ctx,
                "name",
                format!("duplicate body name \"{}\"", body.name),
            ));
        }
        bodies.push(body);
    }
    let mut walls = Vec::new();
    let mut names = HashSet::new();
    for w in &root.tables(ctx, "walls")? {
        let wall = read_wall(ctx, w, dimension)?;
        if !names.insert(wall.name.clone()) {
            return Err(w.bad(
                ctx,
                "name",
                format!("duplicate wall name \"{}\"", wall.name),
            ));
        }
        walls.push(wall);
    }
    let mut contacts = Vec::new();
    for c in &root.tables(ctx, "contacts")? {
        contacts.push(read_body_contact(ctx, c, &bodies)?);
    }
    let mut symmetry_planes = Vec::new();
    for p in &root.tables(ctx, "symmetry_planes")? {
        p.allow(ctx, SYMMETRY_PLANE_KEYS)?;
        let point = p.vec_req(ctx, "point", dimension, "one per dimension")?;
        let normal = p.vec_req(ctx, "normal", dimension, "one per dimension")?;
        nonzero(ctx, p, "normal", &normal)?;
        symmetry_planes.push(SymmetryPlane { point, normal });
    }
    let mut probes = Vec::new();
    let mut names = HashSet::new();
    for p in &root.tables(ctx, "probes")? {
        let probe = read_probe(ctx, p, dimension)?;
        if !names.insert(probe.name.clone()) {
            return Err(p.bad(
                ctx,
                "name",
                format!("duplicate probe name \"{}\"", probe.name),
            ));
        }
        probes.push(probe);
    }
    let mut profiles = Vec::new();
    let mut names = HashSet::new();
    for p in &root.tables(ctx, "profiles")? {
        let profile = read_profile(ctx, p, dimension)?;
        if !names.insert(profile.name.clone()) {
            return Err(p.bad(
                ctx,
                "name",
                format!("duplicate profile name \"{}\"", profile.name),
            ));
        }
        profiles.push(profile);
    }
    let output = read_output(ctx, root, file, dimension, time.end)?;
    Ok(Scenario {
        title,
        dimension,
        time,
        sph,
        materials,
        bodies,
        walls,
        contacts,
        symmetry_planes,
        probes,
        profiles,
        output,
    })
}

/// `[time]`: `end` (s, required, > 0), `cfl` (Courant number in (0, 1], default 0.3),
/// `element_cfl` (the finite elements' factor on their critical step, (0, 1], default 0.9),
/// `dt_max` (s, optional cap), `output_every` (s, default end/10), `history_every` (s,
/// default every step).
fn read_time(ctx: &mut Ctx, t: &Tab) -> R<TimeConfig> {
    t.allow(ctx, TIME_KEYS)?;
    let end = t.positive_req(ctx, "end", "s, the end time")?;
    let cfl = t.num(ctx, "cfl")?.unwrap_or(0.3);
    t.check(
        ctx,
        "cfl",
        cfl > 0.0 && cfl <= 1.0,
        format!("the Courant number must be in (0, 1], got {cfl:?}"),
    )?;
    // The elements' factor on their critical step (LS-DYNA's TSSFAC and OpenRadioss'
    // DTFAC default to 0.9): the SPH Courant number is on h, a looser bound.
    let element_cfl = t.num(ctx, "element_cfl")?.unwrap_or(0.9);
    t.check(
        ctx,
        "element_cfl",
        element_cfl > 0.0 && element_cfl <= 1.0,
        format!("the elements' step factor must be in (0, 1], got {element_cfl:?}"),
    )?;
    let dt_max = t.positive(ctx, "dt_max", "s")?;
    let output_every = t.positive(ctx, "output_every", "s")?.unwrap_or(end / 10.0);
    let history_every = t.positive(ctx, "history_every", "s")?;
    Ok(TimeConfig {
        end,
        cfl,
        element_cfl,
        dt_max,
        output_every,
        history_every,
    })
}

/// `[sph]` (optional): `kernel` (default "cubic_spline"), `h_factor` (h0 / spacing,
/// default 1.2), `variable_h` (default false), `h_limits` (clamp of h/h0, default
/// [0.2, 2.0], 0 < lo <= 1 <= hi), `density` ("continuity" default | "summation"),
/// `viscosity` ({ alpha, beta, eta }, defaults 1, 1, 0.1; optional `switch =
/// "morris_monaghan"` with `alpha_min` (default 0.05) and `decay` (default 0.2)), `xsph` (in [0, 1], default 0),
/// `artificial_stress` (false/absent = off; a table { epsilon = 0.3, n = 4 } or true = on),
/// `gradient_correction` (default false), `neighbour_skin` (the Verlet skin of the neighbour
/// search, a fraction of the support in [0, 1], default 0.1; 0 searches every step),
/// `density_diffusion` (delta of the delta-SPH density diffusion in [0, 1], default 0 = off;
/// only with `density = "continuity"`), `precision` ("double" default | "mixed": the pair
/// passes in single precision, see `physics::mixed`, which refuses the options it lacks).
fn read_sph(ctx: &mut Ctx, t: &Tab) -> R<SphConfig> {
    t.allow(ctx, SPH_KEYS)?;
    let kernel = match t.choice(
        ctx,
        "kernel",
        &["cubic_spline", "wendland_c2", "wendland_c4"],
    )? {
        Some("wendland_c2") => KernelKind::WendlandC2,
        Some("wendland_c4") => KernelKind::WendlandC4,
        _ => KernelKind::CubicSpline,
    };
    let h_factor = t.positive(ctx, "h_factor", "h0 / spacing")?.unwrap_or(1.2);
    let variable_h = t.boolean(ctx, "variable_h")?.unwrap_or(false);
    let h_limits = match t.vec(ctx, "h_limits", 2, "[lower, upper] clamp of h/h0")? {
        Some(v) => [v[0], v[1]],
        None => [0.2, 2.0],
    };
    t.check(
        ctx,
        "h_limits",
        h_limits[0] > 0.0 && h_limits[0] <= 1.0 && h_limits[1] >= 1.0,
        format!("needs 0 < lower <= 1 <= upper, got {}", fmt_vec(&h_limits)),
    )?;
    let density = match t.choice(ctx, "density", &["continuity", "summation"])? {
        Some("summation") => DensityMethod::Summation,
        _ => DensityMethod::Continuity,
    };
    let mut viscosity = Viscosity {
        alpha: 1.0,
        beta: 1.0,
        eta: 0.1,
        switch: ViscositySwitch::None,
    };
    if let Some(v) = t.sub(ctx, "viscosity")? {
        v.allow(ctx, VISCOSITY_KEYS)?;
        for (k, slot) in [
            ("alpha", &mut viscosity.alpha),
            ("beta", &mut viscosity.beta),
            ("eta", &mut viscosity.eta),
        ] {
            if let Some(x) = v.num(ctx, k)? {
                v.check(ctx, k, x >= 0.0, format!("must be >= 0, got {x:?}"))?;
                *slot = x;
            }
        }
        match v.choice(ctx, "switch", &["none", "morris_monaghan"])? {
            Some("morris_monaghan") => {
                let alpha_min = v.num(ctx, "alpha_min")?.unwrap_or(0.05);
                v.check(
                    ctx,
                    "alpha_min",
                    (0.0..=viscosity.alpha).contains(&alpha_min),
                    format!(
                        "must be in [0, alpha = {}], got {alpha_min:?}",
                        viscosity.alpha
                    ),
                )?;
                let decay = v
                    .positive(ctx, "decay", "tau = h / (decay c), dimensionless")?
                    .unwrap_or(0.2);
                viscosity.switch = ViscositySwitch::MorrisMonaghan { alpha_min, decay };
            }
            _ => {
                for k in ["alpha_min", "decay"] {
                    if v.get(k).is_some() {
                        v.check(
                            ctx,
                            k,
                            false,
                            "only used with `switch = \"morris_monaghan\"`".to_string(),
                        )?;
                    }
                }
            }
        }
    }
    let xsph = t.num(ctx, "xsph")?.unwrap_or(0.0);
    t.check(
        ctx,
        "xsph",
        (0.0..=1.0).contains(&xsph),
        format!("the XSPH factor must be in [0, 1], got {xsph:?}"),
    )?;
    let artificial_stress = match t.get("artificial_stress").map(|v| v.get_ref()) {
        None | Some(DeValue::Boolean(false)) => None,
        Some(DeValue::Boolean(true)) => Some(ArtificialStress {
            epsilon: 0.3,
            n: 4.0,
        }),
        Some(DeValue::Table(_)) => {
            let a = t.sub(ctx, "artificial_stress")?.expect("present");
            a.allow(ctx, ARTIFICIAL_STRESS_KEYS)?;
            Some(ArtificialStress {
                epsilon: a.positive(ctx, "epsilon", "dimensionless")?.unwrap_or(0.3),
                n: a.positive(ctx, "n", "exponent")?.unwrap_or(4.0),
            })
        }
        Some(_) => {
            let v = t.get("artificial_stress").expect("present");
            return Err(wrong_type(
                ctx,
                "sph.artificial_stress",
                v,
                "a table `{ epsilon, n }` or a boolean",
            ));
        }
    };
    let gradient_correction = t.boolean(ctx, "gradient_correction")?.unwrap_or(false);
    let neighbour_skin = t.num(ctx, "neighbour_skin")?.unwrap_or(0.1);
    t.check(
        ctx,
        "neighbour_skin",
        (0.0..=1.0).contains(&neighbour_skin),
        format!(
            "the Verlet skin is a fraction of the support in [0, 1] (0: search every step), got {neighbour_skin:?}"
        ),
    )?;
    let density_diffusion = t.num(ctx, "density_diffusion")?.unwrap_or(0.0);
    t.check(
        ctx,
        "density_diffusion",
        (0.0..=1.0).contains(&density_diffusion),
        format!(
            "delta of the density diffusion must be in [0, 1] (0.1 is usual, 0 is off), got {density_diffusion:?}"
        ),
    )?;
    t.check(
        ctx,
        "density_diffusion",
        density_diffusion == 0.0 || density == DensityMethod::Continuity,
        "diffuses the density rate of `density = \"continuity\"`; with `density = \"summation\"` leave it out".to_string(),
    )?;
    let precision = match t.choice(ctx, "precision", &["double", "mixed"])? {
        Some("mixed") => Precision::Mixed,
        _ => Precision::Double,
    };
    let sph = SphConfig {
        kernel,
        h_factor,
        variable_h,
        h_limits,
        density,
        viscosity,
        xsph,
        artificial_stress,
        gradient_correction,
        neighbour_skin,
        density_diffusion,
        precision,
    };
    if precision == Precision::Mixed {
        if let Some((key, why)) = crate::physics::mixed::unsupported(&sph) {
            t.check(
                ctx,
                "precision",
                false,
                format!("\"mixed\" cannot run with `{key}` as set: {why}; set `precision = \"double\"` or change `{key}`"),
            )?;
        }
    }
    Ok(sph)
}

fn nonzero(ctx: &Ctx, t: &Tab, k: &str, v: &[f64]) -> R<()> {
    t.check(
        ctx,
        k,
        v.iter().any(|x| *x != 0.0),
        "must not be the zero vector",
    )
}

// ---------------------------------------------------------------------------------------
// Materials
// ---------------------------------------------------------------------------------------

/// A registered model's name and constants (the registries in `eos/mod.rs`,
/// `strength/mod.rs` and `failure/mod.rs`).
pub(super) use crate::material::model::ModelSpec;

/// A model as (model, constants in its `PARAMS` order): what a library entry gives as the
/// base of a `[materials.X]` override, and what the echo writes.
pub(super) fn eos_params(e: &Eos) -> (&'static str, Vec<f64>) {
    (e.model_name(), e.values())
}

/// See [`eos_params`].
pub(super) fn strength_params(s: &Strength) -> (&'static str, Vec<f64>) {
    (s.model_name(), s.values())
}

/// See [`eos_params`].
pub(super) fn failure_params(f: &Failure) -> (&'static str, Vec<f64>) {
    (f.model_name(), f.values())
}

/// Builds a model from what [`read_model`] read and runs the model's checks on it; an
/// error names the offending key of table `t`. `build` is the family's registry
/// (`Eos::build`, ...), which knows every name `read_model` accepts.
fn build_model<M>(
    ctx: &Ctx,
    t: &Tab,
    (name, values): (&'static str, Vec<f64>),
    build: impl Fn(&str, &[f64]) -> Option<M>,
    check: impl Fn(&M) -> Result<(), crate::material::model::ParamError>,
) -> R<M> {
    let model = build(name, &values).ok_or_else(|| t.bad(ctx, "model", "unknown model"))?;
    check(&model).map_err(|e| t.bad(ctx, e.key, e.message))?;
    Ok(model)
}

/// Read a model table (`eos`, `strength`, `failure`): `model` first, then its keys. A
/// key the table omits comes from `base` (the library entry) when the base has the same
/// model, else from the key's default; a key with neither is missing.
fn read_model(
    ctx: &Ctx,
    t: &Tab,
    specs: &[ModelSpec],
    base: Option<(&'static str, Vec<f64>)>,
) -> R<(&'static str, Vec<f64>)> {
    let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
    let model = match t.choice(ctx, "model", &names)? {
        Some(m) => m,
        None => match &base {
            Some((m, _)) => m,
            None => return Err(t.missing(ctx, "model", &format!("one of {}", names.join(", ")))),
        },
    };
    let spec = specs
        .iter()
        .find(|s| s.name == model)
        .ok_or_else(|| t.bad(ctx, "model", "unknown model"))?;
    let mut allowed: Vec<&str> = vec!["model"];
    allowed.extend(spec.params.iter().map(|k| k.key));
    t.allow(ctx, &allowed)?;
    let base_vals = base.filter(|(m, _)| *m == spec.name).map(|(_, v)| v);
    let mut vals = Vec::with_capacity(spec.params.len());
    for (i, param) in spec.params.iter().enumerate() {
        let k = param.key;
        let from_base = base_vals.as_ref().and_then(|b| b.get(i).copied());
        let x = match t.num(ctx, k)?.or(from_base).or(param.default) {
            Some(x) => x,
            None => return Err(t.missing(ctx, k, &format!("a constant of the `{model}` model"))),
        };
        vals.push(x);
    }
    Ok((spec.name, vals))
}

/// Every `[materials.X]` table, resolved (library merge), in source order.
fn read_materials(ctx: &mut Ctx, t: &Tab) -> R<Vec<Material>> {
    let mut entries: Vec<_> = t.table.iter().collect();
    entries.sort_by_key(|(k, _)| k.span().start);
    let mut out = Vec::new();
    for (k, v) in entries {
        let name: &str = k.get_ref();
        let m = Tab::of(ctx, &t.key(name), v)?;
        out.push(read_material(ctx, &m, name)?);
    }
    Ok(out)
}

/// `[materials.NAME]`: `density` (kg/m^3, > 0), `specific_heat` (J/(kg K), optional),
/// `eos`, `strength` (default none), `failure` (default none), `viscosity` (Pa s,
/// default 0). A name that is a library entry starts from it; otherwise `density` and
/// `eos` are required.
fn read_material(ctx: &mut Ctx, t: &Tab, name: &str) -> R<Material> {
    t.allow(ctx, MATERIAL_KEYS)?;
    let base = library::lookup(name);
    let density = match (t.positive(ctx, "density", "kg/m^3")?, &base) {
        (Some(d), _) => d,
        (None, Some(b)) => b.density,
        (None, None) => {
            return Err(t.missing(
                ctx,
                "density",
                "reference density in kg/m^3; required for a material not in the library",
            ))
        }
    };
    let specific_heat = t
        .positive(ctx, "specific_heat", "J/(kg K)")?
        .or(base.as_ref().and_then(|b| b.specific_heat));
    let viscosity = t
        .num(ctx, "viscosity")?
        .or(base.as_ref().map(|b| b.viscosity))
        .unwrap_or(0.0);
    t.check(
        ctx,
        "viscosity",
        viscosity >= 0.0,
        format!("dynamic viscosity must be >= 0 (Pa s), got {viscosity:?}"),
    )?;
    let eos = match t.sub(ctx, "eos")? {
        Some(e) => {
            let read = read_model(ctx, &e, Eos::SPECS, base.as_ref().map(|b| eos_params(&b.eos)))?;
            build_model(ctx, &e, read, Eos::build, Eos::check)?
        }
        None => match &base {
            Some(b) => b.eos.clone(),
            None => {
                return Err(t.missing(
                    ctx,
                    "eos",
                    "an equation of state, e.g. eos = { model = \"mie_gruneisen\", c0 = ..., s = ..., gamma0 = ... }",
                ))
            }
        },
    };
    let strength = match t.sub(ctx, "strength")? {
        Some(s) => {
            let read = read_model(
                ctx,
                &s,
                Strength::SPECS,
                base.as_ref().map(|b| strength_params(&b.strength)),
            )?;
            build_model(ctx, &s, read, Strength::build, Strength::check)?
        }
        None => base.as_ref().map_or(Strength::None, |b| b.strength.clone()),
    };
    let failure = match t.sub(ctx, "failure")? {
        Some(f) => {
            let read = read_model(
                ctx,
                &f,
                Failure::SPECS,
                base.as_ref().map(|b| failure_params(&b.failure)),
            )?;
            build_model(ctx, &f, read, Failure::build, Failure::check)?
        }
        None => base.as_ref().map_or(Failure::None, |b| b.failure.clone()),
    };
    Ok(Material {
        name: name.to_string(),
        density,
        specific_heat,
        eos,
        strength,
        failure,
        viscosity,
        source: base.map(|b| b.source).unwrap_or_default(),
    })
}

// ---------------------------------------------------------------------------------------
// Bodies and shapes
// ---------------------------------------------------------------------------------------

/// `[[bodies]]`: `name` (unique), `material`, `shape`, `spacing` (m, > 0) required;
/// `velocity` (m/s, default 0), `angular_velocity` (rad/s; 2D one component, 3D three,
/// not in 1D; default 0), `rotate` ({ axis (3 components), degrees }), `translate` (m,
/// default 0), `temperature` (K, default 293), `internal_energy` (J/kg, default 0),
/// `lattice_origin` (m, default the shape's bounding-box minimum).
fn read_body(
    ctx: &mut Ctx,
    t: &Tab,
    dim: usize,
    defined: &[Material],
    used: &mut Vec<Material>,
) -> R<Body> {
    t.allow(ctx, BODY_KEYS)?;
    let name = t.string_req(ctx, "name", "a unique body name")?.to_string();
    t.check(ctx, "name", !name.is_empty(), "must not be empty")?;
    let mat_name = t.string_req(
        ctx,
        "material",
        "a [materials.X] table or a library material",
    )?;
    let material = match used.iter().position(|m| m.name == mat_name) {
        Some(i) => i,
        None => {
            let m = defined
                .iter()
                .find(|m| m.name == mat_name)
                .cloned()
                .or_else(|| library::lookup(mat_name));
            let Some(m) = m else {
                let lib = library::all();
                let mut names: Vec<&str> = defined.iter().map(|m| m.name.as_str()).collect();
                names.extend(lib.iter().map(|m| m.name.as_str()));
                let hint = suggest(mat_name, &names).map_or(String::new(), |d| format!("{d} "));
                return Err(t.bad(ctx, "material", format!("unknown material \"{mat_name}\"")).with_help(
                    format!(
                        "{hint}define it in a [materials.{mat_name}] table or name a library material \
                         (`hugoniot materials` lists the library)"
                    ),
                ));
            };
            used.push(m);
            used.len() - 1
        }
    };
    let shape = match t.get("shape") {
        Some(v) => Some(read_shape(ctx, &t.key("shape"), v, dim)?),
        // A finite-element body's mesh file (read_discretization).
        None if t.get("mesh").is_some() => None,
        None => {
            return Err(t.missing(
                ctx,
                "shape",
                "e.g. shape = { box = { min = [...], max = [...] } }",
            ))
        }
    };
    let discretization = read_discretization(ctx, t, dim, shape.as_ref(), &used[material])?;
    let shape = match (shape, &discretization) {
        (Some(s), _) => s,
        (None, Discretization::FeHex(FeHex { mesh: Some(m), .. })) => bounding_box(&m.mesh),
        (None, _) => unreachable!("a body without a shape has a mesh file"),
    };
    let spacing = match &discretization {
        Discretization::Sph => t.positive_req(ctx, "spacing", "m, the initial particle spacing")?,
        Discretization::FeHex(f) => t.positive(ctx, "spacing", "m")?.unwrap_or(f.size),
    };
    let per_dim = "one per dimension";
    let velocity = t
        .vec(ctx, "velocity", dim, per_dim)?
        .unwrap_or(vec![0.0; dim]);
    let angular_velocity = match dim {
        1 => {
            if t.get("angular_velocity").is_some() {
                return Err(t.bad(ctx, "angular_velocity", "not allowed in 1D"));
            }
            Vec::new()
        }
        2 => t
            .vec(ctx, "angular_velocity", 1, "2D: one component, about z")?
            .unwrap_or(vec![0.0]),
        _ => t
            .vec(ctx, "angular_velocity", 3, "3D: three components")?
            .unwrap_or(vec![0.0; 3]),
    };
    let rotate = match t.sub(ctx, "rotate")? {
        Some(r) => {
            if dim == 1 {
                return Err(t.bad(ctx, "rotate", "not allowed in 1D"));
            }
            r.allow(ctx, ROTATE_KEYS)?;
            let axis = r.vec_req(ctx, "axis", 3, "a rotation axis always has 3 components")?;
            nonzero(ctx, &r, "axis", &axis)?;
            let degrees = r.num_req(ctx, "degrees", "the rotation angle in degrees")?;
            Some(Rotation { axis, degrees })
        }
        None => None,
    };
    let translate = t
        .vec(ctx, "translate", dim, per_dim)?
        .unwrap_or(vec![0.0; dim]);
    let temperature = t.positive(ctx, "temperature", "K")?.unwrap_or(293.0);
    let internal_energy = t.num(ctx, "internal_energy")?.unwrap_or(0.0);
    let lattice_origin = t.vec(ctx, "lattice_origin", dim, per_dim)?;
    Ok(Body {
        name,
        material,
        shape,
        spacing,
        velocity,
        angular_velocity,
        rotate,
        translate,
        temperature,
        internal_energy,
        lattice_origin,
        discretization,
    })
}

/// `discretization` (`"sph"` or `"fe_hex"`) with, for `"fe_hex"`, `elements = { layers,
/// size }` (or a `mesh` file instead of the shape) and `hourglass = { model,
/// coefficient }`: 3D, a `box`, `shell` or `cylinder` shape, a material with strength.
/// `shape` is None only where the body has a `mesh` key.
fn read_discretization(
    ctx: &mut Ctx,
    t: &Tab,
    dim: usize,
    shape: Option<&Shape>,
    material: &Material,
) -> R<Discretization> {
    let kind = t
        .choice(ctx, "discretization", &["sph", "fe_hex"])?
        .unwrap_or("sph");
    if kind == "sph" {
        for k in ["elements", "hourglass", "mesh", "erode_inverted"] {
            if t.get(k).is_some() {
                return Err(t
                    .bad(ctx, k, format!("`{k}` is for finite-element bodies"))
                    .with_help("set discretization = \"fe_hex\" or remove it".into()));
            }
        }
        return Ok(Discretization::Sph);
    }
    if dim != 3 {
        return Err(t.bad(
            ctx,
            "discretization",
            "finite-element bodies are three-dimensional",
        ));
    }
    if shape.is_some() && t.get("mesh").is_some() {
        return Err(t
            .bad(
                ctx,
                "mesh",
                "a body has either a `shape` or a `mesh` file, not both",
            )
            .with_help("remove `shape` (the mesh file gives the body) or `mesh`".into()));
    }
    if let Some(shape) = shape {
        if !matches!(
            shape,
            Shape::Box { .. } | Shape::Shell { .. } | Shape::Cylinder { .. }
        ) {
            return Err(t
                .bad(
                    ctx,
                    "shape",
                    "an fe_hex body meshes a `box`, a `shell` or a `cylinder`",
                )
                .with_help(
                    "use shape = { box = ... }, { shell = ... } or { cylinder = ... }, or a \
                     mesh file (mesh = \"FILE.msh\")"
                        .into(),
                ));
        }
    }
    if material.strength == crate::material::Strength::None {
        return Err(t
            .bad(
                ctx,
                "material",
                format!(
                    "material `{}` has no strength: a finite-element body needs a solid \
                     (a strength model)",
                    material.name
                ),
            )
            .with_help(
                "give the material a `strength` table, or discretise the body as sph".into(),
            ));
    }
    let mesh = match t.get("mesh") {
        Some(_) => Some(read_mesh_file(ctx, t)?),
        None => None,
    };
    let (layers, size) = match &mesh {
        Some(m) => {
            if t.get("elements").is_some() {
                return Err(t
                    .bad(
                        ctx,
                        "elements",
                        "`elements` sizes the mesh of a shape: a mesh file gives its elements",
                    )
                    .with_help("remove `elements`".into()));
            }
            let volume = m.mesh.volume() / m.mesh.elements.len() as f64;
            (1, volume.cbrt())
        }
        None => {
            let Some(el) = t.sub(ctx, "elements")? else {
                return Err(t.missing(ctx, "elements", "elements = { layers = 1, size = 4e-3 }"));
            };
            el.allow(ctx, ELEMENTS_KEYS)?;
            let layers = el.int(ctx, "layers")?.unwrap_or(1);
            el.check(
                ctx,
                "layers",
                (1..=1000).contains(&layers),
                format!("must be 1 to 1000, got {layers}"),
            )?;
            let size = el.positive_req(ctx, "size", "m, the target element edge")?;
            (layers as usize, size)
        }
    };
    let mut hourglass = crate::fe::Hourglass::default();
    if let Some(h) = t.sub(ctx, "hourglass")? {
        h.allow(ctx, HOURGLASS_KEYS)?;
        if let Some(m) = h.choice(ctx, "model", &["stiffness", "viscous"])? {
            hourglass.model = if m == "viscous" {
                crate::fe::HourglassModel::Viscous
            } else {
                crate::fe::HourglassModel::Stiffness
            };
        }
        if let Some(c) = h.num(ctx, "coefficient")? {
            h.check(
                ctx,
                "coefficient",
                (0.0..=1.0).contains(&c),
                format!("must be in [0, 1], got {c:?}"),
            )?;
            hourglass.coefficient = c;
        }
    }
    let erode_inverted = t.boolean(ctx, "erode_inverted")?.unwrap_or(false);
    Ok(Discretization::FeHex(FeHex {
        layers,
        size,
        hourglass,
        mesh,
        erode_inverted,
    }))
}

/// `mesh = "FILE.msh"`: a Gmsh 4.1 file of hexahedra (`fe::gmsh`), a relative path taken
/// from the scenario file's directory (the working directory without a file).
fn read_mesh_file(ctx: &Ctx, t: &Tab) -> R<MeshFile> {
    let given = t.string_req(ctx, "mesh", "a Gmsh 4.1 file of hexahedra")?;
    t.check(ctx, "mesh", !given.is_empty(), "must not be empty")?;
    let path = ctx.base.join(given);
    let mesh = crate::fe::gmsh::read(&path).map_err(|e| {
        let help = match e {
            crate::fe::gmsh::GmshError::Io(_) if Path::new(given).is_relative() => Some(
                "a relative path is taken from the scenario file's directory (the working \
                 directory without a file)"
                    .to_string(),
            ),
            _ => None,
        };
        let mut err = t.bad(ctx, "mesh", format!("mesh file `{}`: {e}", path.display()));
        err.help = help;
        err
    })?;
    let path = std::path::absolute(&path).unwrap_or(path);
    Ok(MeshFile { path, mesh })
}

/// The box that bounds a mesh's nodes (the shape of a body given by a mesh file).
fn bounding_box(mesh: &crate::fe::HexMesh) -> Shape {
    let mut min = vec![f64::INFINITY; 3];
    let mut max = vec![f64::NEG_INFINITY; 3];
    for p in &mesh.nodes {
        for a in 0..3 {
            min[a] = min[a].min(p[a]);
            max[a] = max[a].max(p[a]);
        }
    }
    Shape::Box { min, max }
}

/// `[[contacts]]`: `between = [SPH body, FE body]` (either order) or two FE bodies,
/// `model = "penalty"`, `stiffness` (default 0.1), `gap` (m, default half the SPH body's
/// spacing, between FE bodies half the smaller element size), `friction` (>= 0, default 0).
fn read_body_contact(ctx: &mut Ctx, t: &Tab, bodies: &[Body]) -> R<BodyContact> {
    t.allow(ctx, BODY_CONTACT_KEYS)?;
    let Some(v) = t.get("between") else {
        return Err(t.missing(ctx, "between", "between = [\"water\", \"capsule\"]"));
    };
    let names = array_of(ctx, &t.key("between"), v)?;
    if names.len() != 2 {
        return Err(t.bad(
            ctx,
            "between",
            format!("two body names, got {}", names.len()),
        ));
    }
    let mut idx = [0usize; 2];
    for (k, n) in names.iter().enumerate() {
        let name = str_of(ctx, &t.key("between"), n)?;
        idx[k] = match bodies.iter().position(|b| b.name == name) {
            Some(i) => i,
            None => {
                let all: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                let hint = suggest(name, &all).unwrap_or_default();
                return Err(t
                    .bad(ctx, "between", format!("unknown body \"{name}\""))
                    .with_help(format!("{hint} (the bodies: {})", all.join(", "))));
            }
        };
    }
    let fe = |i: usize| match &bodies[i].discretization {
        Discretization::FeHex(f) => Some(f.size),
        _ => None,
    };
    let (between, default_gap) =
        match (fe(idx[0]), fe(idx[1])) {
            (None, Some(_)) => (idx, 0.5 * bodies[idx[0]].spacing),
            (Some(_), None) => ([idx[1], idx[0]], 0.5 * bodies[idx[1]].spacing),
            (None, None) => return Err(t
                .bad(
                    ctx,
                    "between",
                    "two SPH bodies: particles of different bodies already interact",
                )
                .with_help(
                    "a contact couples an SPH body with a finite-element (fe_hex) body, or two \
                     finite-element bodies"
                        .into(),
                )),
            (Some(a), Some(b)) => {
                if idx[0] == idx[1] {
                    return Err(t.bad(
                        ctx,
                        "between",
                        format!(
                            "the same finite-element body \"{}\" twice: a contact is between two \
                         bodies",
                            bodies[idx[0]].name
                        ),
                    ));
                }
                (idx, 0.5 * a.min(b))
            }
        };
    t.choice(ctx, "model", &["penalty"])?;
    let stiffness = t
        .positive(ctx, "stiffness", "dimensionless")?
        .unwrap_or(0.1);
    let gap = t.positive(ctx, "gap", "m")?.unwrap_or(default_gap);
    let friction = t.num(ctx, "friction")?.unwrap_or(0.0);
    t.check(
        ctx,
        "friction",
        friction >= 0.0 && friction.is_finite(),
        format!("the Coulomb coefficient must be >= 0, got {friction:?}"),
    )?;
    Ok(BodyContact {
        between,
        stiffness,
        gap,
        friction,
    })
}

trait WithHelp {
    fn with_help(self, help: String) -> Self;
}

impl WithHelp for ScenarioError {
    fn with_help(mut self, help: String) -> Self {
        self.help = Some(help);
        self
    }
}

const SHAPES: &[&str] = &[
    "box",
    "sphere",
    "cylinder",
    "capsule",
    "shell",
    "union",
    "difference",
];

/// A shape: a table with exactly one of `box { min, max }`, `sphere { center, radius }`,
/// `cylinder`/`capsule { base, axis, radius, length }` (3D only), `shell { center,
/// outer_radius, thickness }`, `union = [shapes]`, `difference = [shapes]`. Metres.
fn read_shape(ctx: &mut Ctx, path: &str, v: &Val, dim: usize) -> R<Shape> {
    let t = Tab::of(ctx, path, v)?;
    t.allow(ctx, SHAPES)?;
    let mut kinds = t.table.iter();
    let (k, inner) = match (kinds.next(), kinds.next()) {
        (Some(one), None) => one,
        _ => {
            return Err(ctx.err_at(
                path,
                t.loc,
                format!(
                    "a shape is a table with exactly one key, found {}",
                    t.table.len()
                ),
                Some(format!("one of {}", SHAPES.join(", "))),
            ))
        }
    };
    let kind: &str = k.get_ref();
    let kp = t.key(kind);
    let pd = "one per dimension";
    match kind {
        "union" | "difference" => {
            let items = array_of(ctx, &kp, inner)?;
            if items.is_empty() {
                return Err(ctx.err_span(&kp, &inner.span(), "needs at least one shape", None));
            }
            let shapes = items
                .iter()
                .enumerate()
                .map(|(i, e)| read_shape(ctx, &format!("{kp}[{i}]"), e, dim))
                .collect::<R<Vec<_>>>()?;
            Ok(if kind == "union" {
                Shape::Union(shapes)
            } else {
                Shape::Difference(shapes)
            })
        }
        _ => {
            let s = Tab::of(ctx, &kp, inner)?;
            match kind {
                "box" => {
                    s.allow(ctx, BOX_KEYS)?;
                    let min = s.vec_req(ctx, "min", dim, pd)?;
                    let max = s.vec_req(ctx, "max", dim, pd)?;
                    s.check(
                        ctx,
                        "max",
                        min.iter().zip(&max).all(|(a, b)| a < b),
                        format!(
                            "each component must exceed `min`: min = {}, max = {}",
                            fmt_vec(&min),
                            fmt_vec(&max)
                        ),
                    )?;
                    Ok(Shape::Box { min, max })
                }
                "sphere" => {
                    s.allow(ctx, SPHERE_KEYS)?;
                    let center = s.vec_req(ctx, "center", dim, pd)?;
                    let radius = s.positive_req(ctx, "radius", "m")?;
                    Ok(Shape::Sphere { center, radius })
                }
                "shell" => {
                    s.allow(ctx, SHELL_KEYS)?;
                    let center = s.vec_req(ctx, "center", dim, pd)?;
                    let outer_radius = s.positive_req(ctx, "outer_radius", "m")?;
                    let thickness = s.positive_req(ctx, "thickness", "m")?;
                    s.check(
                        ctx,
                        "thickness",
                        thickness < outer_radius,
                        format!("must be less than outer_radius ({outer_radius:?} m), got {thickness:?}"),
                    )?;
                    Ok(Shape::Shell {
                        center,
                        outer_radius,
                        thickness,
                    })
                }
                _ => {
                    // cylinder, capsule
                    if dim != 3 {
                        return Err(ctx.err_at(
                            &kp,
                            s.loc,
                            format!("a {kind} needs dimension = 3 (this scenario has {dim})"),
                            Some(if dim == 2 {
                                "in 2D use a box (a cylinder's section) or a sphere (a circle)"
                                    .into()
                            } else {
                                "in 1D use a box (a segment)".into()
                            }),
                        ));
                    }
                    s.allow(ctx, CYLINDER_KEYS)?;
                    let base = s.vec_req(ctx, "base", dim, pd)?;
                    let axis = s.vec_req(ctx, "axis", dim, pd)?;
                    nonzero(ctx, &s, "axis", &axis)?;
                    let radius = s.positive_req(ctx, "radius", "m")?;
                    let length = s.positive_req(ctx, "length", "m")?;
                    if kind == "capsule" {
                        s.check(
                            ctx,
                            "length",
                            length >= 2.0 * radius,
                            format!(
                                "a capsule's overall length must be at least 2 * radius ({:?} m), got {length:?}",
                                2.0 * radius
                            ),
                        )?;
                        Ok(Shape::Capsule {
                            base,
                            axis,
                            radius,
                            length,
                        })
                    } else {
                        Ok(Shape::Cylinder {
                            base,
                            axis,
                            radius,
                            length,
                        })
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Walls, probes, profiles, output
// ---------------------------------------------------------------------------------------

/// `[[walls]]`: `name`, `point`, `normal` (m) required; `extent` (m; 2D one length, 3D
/// two sides; optional), `contact` ({ model = "penalty" (default) | "repulsive" | "mirror",
/// stiffness = 0.1 }), `friction` (Coulomb, default 0), `gauge_cell` (m, optional),
/// `gauge_extent` (m, optional: the gauged region, default the extent).
fn read_wall(ctx: &mut Ctx, t: &Tab, dim: usize) -> R<Wall> {
    t.allow(ctx, WALL_KEYS)?;
    let name = t.string_req(ctx, "name", "a unique wall name")?.to_string();
    let point = t.vec_req(ctx, "point", dim, "one per dimension")?;
    let normal = t.vec_req(ctx, "normal", dim, "one per dimension")?;
    nonzero(ctx, t, "normal", &normal)?;
    let extent = match dim {
        1 => {
            if t.get("extent").is_some() {
                return Err(t.bad(ctx, "extent", "not allowed in 1D (a wall is a point)"));
            }
            None
        }
        2 => t.vec(ctx, "extent", 1, "2D: the plate's length")?,
        _ => t.vec(ctx, "extent", 2, "3D: the plate's two sides")?,
    };
    if let Some(e) = &extent {
        t.check(
            ctx,
            "extent",
            e.iter().all(|x| *x > 0.0),
            format!("each side must be > 0 (m), got {}", fmt_vec(e)),
        )?;
    }
    let (contact, stiffness) = match t.sub(ctx, "contact")? {
        Some(c) => {
            c.allow(ctx, CONTACT_KEYS)?;
            let model = match c.choice(ctx, "model", &["penalty", "repulsive", "mirror"])? {
                Some("repulsive") => ContactModel::Repulsive,
                Some("mirror") => ContactModel::Mirror,
                _ => ContactModel::Penalty,
            };
            (
                model,
                c.positive(ctx, "stiffness", "dimensionless")?
                    .unwrap_or(0.1),
            )
        }
        None => (ContactModel::Penalty, 0.1),
    };
    let friction = t.num(ctx, "friction")?.unwrap_or(0.0);
    t.check(
        ctx,
        "friction",
        friction >= 0.0,
        format!("the Coulomb coefficient must be >= 0, got {friction:?}"),
    )?;
    let gauge_cell = t.positive(ctx, "gauge_cell", "m")?;
    let gauge_extent = match dim {
        1 => None,
        2 => t.vec(ctx, "gauge_extent", 1, "2D: the gauged length")?,
        _ => t.vec(ctx, "gauge_extent", 2, "3D: the gauged region's two sides")?,
    };
    if let Some(e) = &gauge_extent {
        t.check(
            ctx,
            "gauge_extent",
            e.iter().all(|x| *x > 0.0),
            format!("each side must be > 0 (m), got {}", fmt_vec(e)),
        )?;
    }
    Ok(Wall {
        name,
        point,
        normal,
        extent,
        contact,
        stiffness,
        friction,
        gauge_cell,
        gauge_extent,
    })
}

/// `[[probes]]`: `name`, `at` (m) required; `follow` ("particle" default | "point"),
/// `fields` (default pressure, density, velocity).
fn read_probe(ctx: &mut Ctx, t: &Tab, dim: usize) -> R<Probe> {
    t.allow(ctx, PROBE_KEYS)?;
    let name = t
        .string_req(ctx, "name", "a unique probe name")?
        .to_string();
    let at = t.vec_req(ctx, "at", dim, "one per dimension")?;
    let follow = match t.choice(ctx, "follow", &["particle", "point"])? {
        Some("point") => Follow::Point,
        _ => Follow::Particle,
    };
    let fields = t.fields(ctx, "fields")?.unwrap_or(DEFAULT_FIELDS.to_vec());
    Ok(Probe {
        name,
        at,
        follow,
        fields,
    })
}

/// `[[profiles]]`: `name`, `from`, `to` (m), `points` (>= 2) required; `fields` (default
/// pressure, density, velocity).
fn read_profile(ctx: &mut Ctx, t: &Tab, dim: usize) -> R<Profile> {
    t.allow(ctx, PROFILE_KEYS)?;
    let name = t
        .string_req(ctx, "name", "a unique profile name")?
        .to_string();
    let from = t.vec_req(ctx, "from", dim, "one per dimension")?;
    let to = t.vec_req(ctx, "to", dim, "one per dimension")?;
    t.check(ctx, "to", from != to, "must differ from `from`")?;
    let points = match t.int(ctx, "points")? {
        Some(p) if p >= 2 => p as usize,
        Some(p) => return Err(t.bad(ctx, "points", format!("must be >= 2, got {p}"))),
        None => return Err(t.missing(ctx, "points", "the number of sample points, >= 2")),
    };
    let fields = t.fields(ctx, "fields")?.unwrap_or(DEFAULT_FIELDS.to_vec());
    Ok(Profile {
        name,
        from,
        to,
        points,
        fields,
    })
}

/// `[output]`: `directory` (default `out/<file stem>`, `out/scenario` without a file),
/// `snapshot_fields` (default pressure, density, velocity), `plots` (default true).
fn read_output(
    ctx: &mut Ctx,
    root: &Tab,
    file: Option<&Path>,
    dimension: usize,
    end: f64,
) -> R<OutputConfig> {
    let default_dir = || {
        let stem = file
            .and_then(|f| f.file_stem())
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into());
        Path::new("out").join(stem)
    };
    let Some(t) = root.sub(ctx, "output")? else {
        return Ok(OutputConfig {
            directory: default_dir(),
            snapshot_fields: DEFAULT_FIELDS.to_vec(),
            plots: true,
            views: Vec::new(),
        });
    };
    t.allow(ctx, OUTPUT_KEYS)?;
    let mut views = Vec::new();
    let view_tabs = t.tables(ctx, "views")?;
    if !view_tabs.is_empty() && dimension != 3 {
        return Err(t.bad(
            ctx,
            "views",
            format!("views need a 3D scene (dimension = 3, not {dimension})"),
        ));
    }
    for (i, v) in view_tabs.iter().enumerate() {
        let view = read_view(ctx, v, i, end)?;
        if views
            .iter()
            .any(|w: &ViewSpec| w.name == view.name && w.time == view.time)
        {
            return Err(v.bad(
                ctx,
                "name",
                format!(
                    "two views named \"{}\" at t = {:e} s would write the same file",
                    view.name, view.time
                ),
            ));
        }
        views.push(view);
    }
    let directory = match t.string(ctx, "directory")? {
        Some(d) => {
            t.check(ctx, "directory", !d.is_empty(), "must not be empty")?;
            PathBuf::from(d)
        }
        None => default_dir(),
    };
    Ok(OutputConfig {
        directory,
        snapshot_fields: t
            .fields(ctx, "snapshot_fields")?
            .unwrap_or(DEFAULT_FIELDS.to_vec()),
        plots: t.boolean(ctx, "plots")?.unwrap_or(true),
        views,
    })
}

/// `output.views[i]`: `time` (s, in [0, end], required), and either `from` ("top" |
/// "side") or `direction` (a 3-vector, with `up` optional, not along it); `name` (the
/// file label, default the `from` value or `view<i>`, letters, digits, `-` and `_`).
fn read_view(ctx: &mut Ctx, t: &Tab, i: usize, end: f64) -> R<ViewSpec> {
    t.allow(ctx, VIEW_KEYS)?;
    let time = t.num_req(ctx, "time", "s, when the picture is taken")?;
    t.check(
        ctx,
        "time",
        time >= 0.0,
        format!("must be >= 0 (s), got {time:e}"),
    )?;
    t.check(
        ctx,
        "time",
        time <= end,
        format!("t = {time:e} s is past the end of the run (time.end = {end:e} s)"),
    )?;
    let choice = t.choice(ctx, "from", &["top", "side"])?;
    let direction = t.vec(ctx, "direction", 3, "the viewing direction")?;
    let up = t.vec(ctx, "up", 3, "the screen's up direction")?;
    let from = match (choice, direction) {
        (Some(_), Some(_)) => {
            return Err(t.bad(
                ctx,
                "direction",
                "give either `from` or `direction`, not both",
            ))
        }
        (None, None) => {
            return Err(t.missing(
                ctx,
                "from",
                "\"top\" or \"side\", or a `direction = [dx, dy, dz]`",
            ))
        }
        (Some(c), None) => {
            if up.is_some() {
                return Err(t.bad(ctx, "up", "only with `direction` (`from` sets its own)"));
            }
            if c == "top" {
                ViewFrom::Top
            } else {
                ViewFrom::Side
            }
        }
        (None, Some(d)) => {
            nonzero(ctx, t, "direction", &d)?;
            if let Some(u) = &up {
                let c = crate::view::cross(&[d[0], d[1], d[2]], &[u[0], u[1], u[2]]);
                let n = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
                t.check(
                    ctx,
                    "up",
                    n(&c) > 1e-9 * n(&d) * n(u),
                    "must be non-zero and not along `direction`",
                )?;
            }
            ViewFrom::Direction { direction: d, up }
        }
    };
    let name = match t.string(ctx, "name")? {
        Some(s) => {
            t.check(
                ctx,
                "name",
                !s.is_empty()
                    && s.bytes()
                        .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_'),
                "a file label: letters, digits, `-` and `_`",
            )?;
            s.to_string()
        }
        None => match &from {
            ViewFrom::Direction { .. } => format!("view{i}"),
            f => f.name().to_string(),
        },
    };
    Ok(ViewSpec { time, from, name })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_ok(text: &str) -> Scenario {
        parse_unchecked(text, None)
            .unwrap_or_else(|e| panic!("{e}"))
            .scenario
    }

    const HEAD: &str = "dimension = 3\n[time]\nend = 1e-6\n";
    const BODY: &str = "[[bodies]]\nname = \"b\"\nmaterial = \"m\"\n\
                        shape = { sphere = { center = [0, 0, 0], radius = 1 } }\nspacing = 0.1\n";

    #[test]
    fn positions_are_one_based_and_count_characters() {
        let ctx = Ctx::new("ab\n\u{e9}\u{e9}x\r\nz", None);
        assert_eq!(ctx.pos(0), (1, 1));
        assert_eq!(ctx.pos(1), (1, 2));
        assert_eq!(ctx.pos(3), (2, 1));
        assert_eq!(ctx.pos(7), (2, 3)); // after two 2-byte characters
        assert_eq!(ctx.pos(10), (3, 1));
        assert_eq!(ctx.pos(1000), (3, 2));
        // Long non-ASCII lines, across the character marks: as counted from the start.
        let text: String = (0..500)
            .map(|i| match i % 7 {
                0 => "\u{e9}",
                3 => "\n",
                5 => "\u{1F600}",
                _ => "ab",
            })
            .collect();
        let ctx = Ctx::new(&text, None);
        for off in (0..=text.len()).filter(|&o| text.is_char_boundary(o)) {
            let before = &text[..off];
            let line = before.matches('\n').count() + 1;
            let col = before.rsplit('\n').next().unwrap().chars().count() + 1;
            assert_eq!(ctx.pos(off), (line, col), "{off}");
        }
    }

    #[test]
    fn suggestions() {
        let keys = ["name", "material", "shape", "spacing"];
        assert_eq!(
            suggest("spacng", &keys).as_deref(),
            Some("did you mean `spacing`?")
        );
        assert_eq!(
            suggest("matrial", &keys).as_deref(),
            Some("did you mean `material`?")
        );
        assert_eq!(suggest("zzz", &keys), None);
    }

    #[test]
    fn eos_defaults() {
        let mat = |eos: &str| {
            let s = parse_ok(&format!(
                "{HEAD}[materials.m]\ndensity = 1000\neos = {eos}\n{BODY}"
            ));
            s.materials[0].eos.clone()
        };
        assert_eq!(
            mat("{ model = \"tait\", c0 = 1500 }"),
            Eos::Tait(crate::eos::Tait {
                c0: 1500.0,
                gamma: 7.0,
                p0: 0.0
            })
        );
        assert_eq!(
            mat("{ model = \"linear_polynomial\", c1 = 2e9 }"),
            Eos::LinearPolynomial(crate::eos::LinearPolynomial {
                c: [0.0, 2e9, 0.0, 0.0, 0.0, 0.0, 0.0]
            })
        );
        assert_eq!(
            mat("{ model = \"ideal_gas\", gamma = 1.4 }"),
            Eos::IdealGas(crate::eos::IdealGas { gamma: 1.4 })
        );
    }

    #[test]
    fn johnson_cook_defaults() {
        let s = parse_ok(&format!(
            "{HEAD}[materials.m]\ndensity = 1000\neos = {{ model = \"ideal_gas\", gamma = 1.4 }}\n\
             strength = {{ model = \"johnson_cook\", shear_modulus = 1e9, a = 1, b = 2, n = 0.5, \
             c = 0.01, m = 1, melt_temperature = 1000 }}\n{BODY}"
        ));
        match s.materials[0].strength {
            Strength::JohnsonCook(crate::strength::JohnsonCook {
                reference_strain_rate,
                room_temperature,
                ..
            }) => assert_eq!((reference_strain_rate, room_temperature), (1.0, 293.0)),
            ref other => panic!("{other:?}"),
        }
    }

    #[test]
    fn model_errors_point_at_their_lines() {
        let text = format!(
            "{HEAD}[materials.m]\ndensity = 1000\n[materials.m.eos]\nmodel = \"ideal_gass\"\n{BODY}"
        );
        let e = parse_unchecked(&text, None).unwrap_err();
        assert_eq!(e.key, "materials.m.eos.model");
        assert_eq!(e.line, Some(7));
        assert!(e.help.unwrap().contains("did you mean `ideal_gas`?"));

        let text = format!(
            "{HEAD}[materials.m]\ndensity = 1000\n[materials.m.eos]\nmodel = \"ideal_gas\"\ngamma = 1.0\n{BODY}"
        );
        let e = parse_unchecked(&text, None).unwrap_err();
        assert_eq!(e.key, "materials.m.eos.gamma");
        assert_eq!(e.line, Some(8));

        let text = format!("{HEAD}[materials.m]\ndensity = 1000\n{BODY}");
        let e = parse_unchecked(&text, None).unwrap_err();
        assert_eq!(e.key, "materials.m.eos");
        assert_eq!(e.line, Some(4));
    }

    #[test]
    fn shapes_need_exactly_one_key_and_shell_thickness_below_radius() {
        let text = format!(
            "{HEAD}[materials.m]\ndensity = 1\neos = {{ model = \"ideal_gas\", gamma = 1.4 }}\n{}",
            BODY.replace(
                "{ sphere = { center = [0, 0, 0], radius = 1 } }",
                "{ sphere = { center = [0, 0, 0], radius = 1 }, box = { min = [0, 0, 0], max = [1, 1, 1] } }"
            )
        );
        let e = parse_unchecked(&text, None).unwrap_err();
        assert_eq!(e.key, "bodies[0].shape");
        assert!(e.message.contains("exactly one key"), "{e}");

        let text = format!(
            "{HEAD}[materials.m]\ndensity = 1\neos = {{ model = \"ideal_gas\", gamma = 1.4 }}\n{}",
            BODY.replace(
                "sphere = { center = [0, 0, 0], radius = 1 }",
                "shell = { center = [0, 0, 0], outer_radius = 1, thickness = 2 }"
            )
        );
        let e = parse_unchecked(&text, None).unwrap_err();
        assert_eq!(e.key, "bodies[0].shape.shell.thickness");
    }

    #[test]
    fn toml_number_forms() {
        let text = format!(
            "dimension = 3\n[time]\nend = 1_000.5\ncfl = 0x1\n[materials.m]\ndensity = 1e3\n\
             eos = {{ model = \"ideal_gas\", gamma = 1.4 }}\n{BODY}"
        );
        let s = parse_ok(&text);
        assert_eq!((s.time.end, s.time.cfl), (1000.5, 1.0));
        let e = parse_unchecked(&text.replace("1_000.5", "inf"), None).unwrap_err();
        assert_eq!(e.key, "time.end");
        assert!(e.message.contains("finite"), "{e}");
    }

    #[test]
    fn unsupported_list_drives_check_supported() {
        // Walls and symmetry planes run now.
        assert!(!UNSUPPORTED.contains(&"walls"));
        assert!(!UNSUPPORTED.contains(&"symmetry_planes"));
        for f in UNSUPPORTED {
            let ok = f.starts_with("strength.")
                || f.starts_with("failure.")
                || ["walls", "symmetry_planes"].contains(f);
            assert!(ok, "unknown feature name {f}");
        }
        let names = |specs: &[ModelSpec]| specs.iter().map(|s| s.name).collect::<Vec<_>>();
        // Every strength and failure model runs now.
        for m in names(Strength::SPECS) {
            assert!(!UNSUPPORTED.contains(&format!("strength.{m}").as_str()));
        }
        for m in names(Failure::SPECS) {
            assert!(!UNSUPPORTED.contains(&format!("failure.{m}").as_str()));
        }
    }
}
