//! The paper's twelve cases (docs/MODEL.md §11).

/// Preset name (as the paper and the CLI write it) and its uncertain ids.
pub const PRESETS: &[(&str, &[&str])] = &[
    ("a_over_b", &["a_over_b"]),
    ("lateral", &["lateral"]),
    ("marr", &["marr"]),
    ("sleeper_distance", &["sleeper_distance"]),
    ("track_stiffness", &["track_stiffness"]),
    ("track_damping", &["track_damping"]),
    ("marr+lateral", &["marr", "lateral"]),
    ("a+b", &["a", "b"]),
    ("marr+sleeper_distance", &["marr", "sleeper_distance"]),
    (
        "track_stiffness+track_damping",
        &["track_stiffness", "track_damping"],
    ),
    ("a+b+lateral", &["a", "b", "lateral"]),
    (
        "marr+track_stiffness+sleeper_distance",
        &["marr", "track_stiffness", "sleeper_distance"],
    ),
];

/// The uncertain ids of a preset, if the name is one.
pub fn preset(name: &str) -> Option<&'static [&'static str]> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, ids)| *ids)
}
