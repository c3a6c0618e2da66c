//! Issue 8: the parsers' fuzz checks (`fuzz/src/checks.rs`, the same file the cargo-fuzz targets
//! run) on stable, over proptest inputs: mutations of the shipped model files and profiles
//! (bytes replaced, inserted, deleted; lines duplicated, dropped, swapped), text assembled from the
//! formats' own tokens, and arbitrary strings. `PROPTEST_CASES` raises the case count (tests/fuzz.sh
//! does, when cargo-fuzz cannot run); the default keeps the suite fast.
#[path = "../fuzz/src/checks.rs"]
mod checks;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;

const MODELS: [&str; 4] = [
    include_str!("../data/paper-8dof.toml"),
    include_str!("../data/quarter-car.toml"),
    include_str!("../data/seat-quarter-car.toml"),
    include_str!("../data/driver-rigid-seat.toml"),
];

const PROFILE: &str = "# a bump\ndistance_m,height_mm\n0,0\n0.1,10\n0.4,10\n0.5,0\n";

/// Fixed unless `PROPTEST_SEED` is given (tests/fuzz.sh gives a fresh one).
fn seed() -> RngSeed {
    RngSeed::Fixed(
        std::env::var("PROPTEST_SEED")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(8),
    )
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, String),
    Insert(usize, String),
    Delete(usize, usize),
    DuplicateLine(usize),
    DropLine(usize),
    SwapLines(usize, usize),
}

fn token(tokens: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(tokens).prop_map(str::to_string),
        "[ -~]{0,6}",
        any::<char>().prop_map(|c| c.to_string()),
    ]
}

fn edit(tokens: &'static [&'static str]) -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), token(tokens)).prop_map(|(i, t)| Edit::Replace(i, t)),
        (any::<usize>(), token(tokens)).prop_map(|(i, t)| Edit::Insert(i, t)),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Edit::Delete(i, n)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        any::<usize>().prop_map(Edit::DropLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
    ]
}

/// The char boundary at or before `i % (len + 1)`.
fn boundary(s: &str, i: usize) -> usize {
    let mut i = i % (s.len() + 1);
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut s = text.to_string();
    for e in edits {
        match e {
            Edit::Replace(i, t) => {
                let a = boundary(&s, *i);
                let b = boundary(&s, a + t.len().max(1)).max(a);
                s.replace_range(a..b, t);
            }
            Edit::Insert(i, t) => {
                let a = boundary(&s, *i);
                s.insert_str(a, t);
            }
            Edit::Delete(i, n) => {
                let a = boundary(&s, *i);
                let b = boundary(&s, a + n).max(a);
                s.replace_range(a..b, "");
            }
            Edit::DuplicateLine(i) | Edit::DropLine(i) => {
                let mut lines: Vec<String> = s.split('\n').map(str::to_string).collect();
                let i = i % lines.len();
                if matches!(e, Edit::DropLine(_)) {
                    lines.remove(i);
                } else {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
                s = lines.join("\n");
            }
            Edit::SwapLines(a, b) => {
                let mut lines: Vec<String> = s.split('\n').map(str::to_string).collect();
                let n = lines.len();
                lines.swap(a % n, b % n);
                s = lines.join("\n");
            }
        }
    }
    s
}

const TOML_TOKENS: &[&str] = &[
    "[[dof]]",
    "[[spring]]",
    "[[damper]]",
    "[roles]",
    "name",
    "mass_kg",
    "mass_name",
    "between",
    "stiffness_n_m",
    "damping_n_s_m",
    "head",
    "seat_surface",
    "seat_base",
    "\"road\"",
    "=",
    "\"",
    "[",
    "]",
    ",",
    "\n",
    "nan",
    "inf",
    "-inf",
    "-1.0",
    "0",
    "1e308",
    "1e-308",
    "0x10",
    "'''",
    "\"\"\"",
    "#",
    "{",
    "}",
    "true",
    "\"h\"",
    "\"u\"",
    "mas_kg",
    "1979-05-27",
    "\u{feff}",
];

const CSV_TOKENS: &[&str] = &[
    "distance_m",
    "distance_mm",
    "height_m",
    "height_mm",
    "height_cm",
    ",",
    ";",
    "\n",
    "\r\n",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "+1",
    ".5",
    "1.",
    "#",
    "\"",
    " ",
    "\t",
    "\u{feff}",
    "1e400",
    "abc",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, rng_seed: seed(), ..ProptestConfig::default() })]

    #[test]
    fn mutated_model_files(which in 0usize..4, edits in prop::collection::vec(edit(TOML_TOKENS), 1..6)) {
        checks::model_file(&apply(MODELS[which], &edits));
    }

    #[test]
    fn model_files_from_tokens(parts in prop::collection::vec(token(TOML_TOKENS), 0..60)) {
        checks::model_file(&parts.concat());
    }

    #[test]
    fn arbitrary_model_text(text in any::<String>()) {
        checks::model_file(&text);
    }

    #[test]
    fn mutated_profiles(edits in prop::collection::vec(edit(CSV_TOKENS), 1..6)) {
        checks::profile_csv(&apply(PROFILE, &edits));
    }

    #[test]
    fn profiles_from_tokens(parts in prop::collection::vec(token(CSV_TOKENS), 0..60)) {
        checks::profile_csv(&parts.concat());
    }

    #[test]
    fn arbitrary_profile_text(text in any::<String>()) {
        checks::profile_csv(&text);
    }
}

#[test]
fn the_seeds_pass_the_checks() {
    for m in MODELS {
        checks::model_file(m);
        assert!(ride_model::file::from_toml_str(m).is_ok());
    }
    checks::profile_csv(PROFILE);
    checks::profile_csv(include_str!("../data/profiles/sample-road.csv"));
    // Inputs that once needed care.
    for text in [
        "",
        "\u{feff}distance_m,height_m\n0,0\n1,1\n",
        "distance_m,height_m\n-1e308,0\n1e308,1\n",
        "distance_mm,height_mm\n0,1e308\n1,0\n",
    ] {
        checks::profile_csv(text);
    }
    for text in ["", "name = 1", "name = \"x\"\n[[dof]]\nname = \"a\"\nmass_kg = 1e308\n[[spring]]\nname = \"k\"\nbetween = [\"a\", \"road\"]\nstiffness_n_m = 1e308\n"] {
        checks::model_file(text);
    }
}
