//! Hugoniot: an SPH hydrocode for high-velocity impact and shock waves in solids and fluids.
//!
//! Data flow: `scenario` (TOML -> validated `Scenario`) -> `setup` (lattice fill into
//! `particles`) -> `simulation` (time steps of its `system`s and their `contact`: `ghosts`,
//! `neighbors`, `physics`, `eos`, `integrate`) -> `diagnostics` and `output`; `run` drives
//! a whole run. The data flow of one step is described in `system`.

// Scenario errors carry the key, message, help and location by value: they are rare and
// cheap next to a time step, and their fields are the API the CLI renders.
#![allow(clippy::result_large_err)]
// The physics loops over the D components of a vector index several arrays at once.
#![allow(clippy::needless_range_loop)]

pub mod analytic;
pub mod boundary;
pub mod checkpoint;
pub mod contact;
pub mod diagnostics;
pub mod eos;
pub mod failure;
pub mod fe;
pub mod geometry;
pub mod ghosts;
pub mod integrate;
pub mod kernel;
pub mod material;
pub mod math;
pub mod neighbors;
pub mod output;
pub mod parallel;
pub mod particles;
pub mod physics;
pub mod run;
pub mod scenario;
pub mod setup;
pub mod simd;
pub mod simulation;
pub mod strength;
pub mod system;
pub mod timing;
pub mod view;
