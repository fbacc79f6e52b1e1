//! The shipped example scenarios, compiled in so `hugoniot example NAME` works anywhere.

macro_rules! example {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!("../../../examples/", $name, ".toml")),
        )
    };
}

/// (name, scenario text), in the order `hugoniot example` lists them.
pub const ALL: &[(&str, &str)] = &[
    example!("plate_impact_1d"),
    example!("flyer_plate_wsa"),
    example!("flyer_plate_wsa_rate"),
    example!("plate_impact_2d"),
    example!("plate_impact_2d_hole"),
    example!("rubber_rings"),
    example!("bird_prism_shock"),
    example!("bird_prism_tilt"),
    example!("bird_hemispherical"),
    example!("bird_flat_cylinder"),
    example!("bird_steady_state"),
    example!("capsule_25"),
    example!("capsule_25_spin"),
    example!("capsule_100"),
    example!("bench_impact_3d"),
];
