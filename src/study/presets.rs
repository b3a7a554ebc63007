//! The paper's twelve cases (docs/MODEL.md §11), and `all`: its eight
//! uncertain quantities at once.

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

/// `all`: the eight paper quantities at once (δ = 0.5, α = β = 1 as every
/// preset). Apart from [`PRESETS`], which lists the paper's own cases: its
/// paper design would be 990 runs, so it is meant for the adaptive study,
/// which starts it from a smaller design and fits it sparsely.
pub const ALL: (&str, &[&str]) = (
    "all",
    &[
        "marr",
        "a_over_b",
        "a",
        "b",
        "lateral",
        "track_stiffness",
        "track_damping",
        "sleeper_distance",
    ],
);

/// The uncertain ids of a preset, if the name is one.
pub fn preset(name: &str) -> Option<&'static [&'static str]> {
    PRESETS
        .iter()
        .chain(std::iter::once(&ALL))
        .find(|(n, _)| *n == name)
        .map(|(_, ids)| *ids)
}
