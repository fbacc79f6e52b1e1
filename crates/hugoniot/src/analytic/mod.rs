//! Analytic references (docs/theory.md section 12): linear Us-up Hugoniots, the planar
//! impedance match, Wilbeck's bird strike on a rigid wall, and the text reports the CLI prints
//! from them.

pub mod elastic_plastic;
pub mod hugoniot;
pub mod impedance;
pub mod report;
pub mod spall;
pub mod wilbeck;

pub use elastic_plastic::{
    format_elastic_plastic_report, impedance_match_elastic_plastic, ElasticPlastic,
    ElasticPlasticMatch, TwoWaveState,
};
pub use hugoniot::LinearHugoniot;
pub use impedance::{impedance_match, ImpedanceMatch};
pub use report::{format_material_table, format_shock_report};
pub use wilbeck::{
    elastic_energy_flat_cylinder, elastic_energy_peak_flat_cylinder, format_wilbeck_report,
    WilbeckImpact,
};
