//! The library's integration tests, as one test binary: each module is one subject (a
//! validation case, an option, the parser, checkpoints). One binary links and optimises
//! the library once, where a binary per file did it fifteen times (the release profile's
//! fat LTO): `cargo test --release` from a clean clone compiled in about half the time.

mod common;

mod allocation;
mod docs_keys;
mod fe_capsule;
mod fe_contact;
mod fe_element;
mod fe_meshes;
mod fe_scenario;
mod fused_passes;
mod impedance_mismatch;
mod mixed_precision;
mod plate_impact_1d;
mod plate_impact_multid;
mod reference_passes;
mod resume;
mod rubber_rings;
mod run_outputs;
mod scenario_errors;
mod scenario_fuzz;
mod scenario_roundtrip;
mod spall_1d;
mod sph_options;
mod steinberg_guinan_1d;
mod strength_1d;
mod tillotson_1d;
mod vector_paths;
mod vtk_reader;
mod walls;
