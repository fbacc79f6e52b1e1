//! Scenario files (docs/scenario.md): schema, defaults, validation with line and column.
//!
//! [`parse`] / [`load`] turn TOML text into a validated, fully defaulted [`Scenario`]
//! (refusing physics that is not implemented yet, see [`check_supported`]);
//! [`to_toml`] writes a scenario back with every default filled in.

mod echo;
mod error;
mod model;
mod parse;

pub use echo::to_toml;
pub use error::{ScenarioError, SpanMap};
pub use model::*;
pub use parse::{check_supported, known_keys, load, parse, parse_unchecked, UNSUPPORTED};

/// A parsed scenario with the source it came from and the position of every key.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub scenario: Scenario,
    pub spans: SpanMap,
    /// The scenario text as read.
    pub source: String,
}
