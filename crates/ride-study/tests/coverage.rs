//! Issue 15: the bootstrap intervals of the Sobol indices. Over 50 seeds at N = 1024 and 100
//! resamples, the 95 % interval of every first-order and total index of Ishigami and of Sobol G
//! (`a = [0, 1, 4.5, 9, 99, 99]`) covers the analytic value in at least 90 % of the runs, and is on
//! average no wider than twice SALib's at the same N (`tests/data/salib_reference.json`, made by
//! `tests/data/make_salib_reference.py`). The indices and their intervals do not change when a
//! constant is added to the function.
//!
//! A known limit, pinned by the 8-parameter G test (`a = [0, 1, 4.5, 9, 99, 99, 99, 99]`): the
//! bootstrap resamples rows as if they were independent, but the design is a scrambled Sobol net.
//! Usually that makes the intervals conservative (the estimators vary 2 to 6 times less from seed to
//! seed than the bootstrap says), but for a few (function, dimension) pairs the net integrates worse
//! than independent points would: at k = 8 the estimators of `S_6` and `S_T7` vary 2.0 and 1.2 times
//! more from seed to seed than their bootstrap standard deviation (measured over 400 seeds, also with
//! a plain Owen scramble instead of `sobol_burley`'s), so their intervals cover about 90 % and 87 %
//! of the time. SALib's own design shows the same for `S_6` (90 % over these 50 seeds).
use ride_study::sobol::{indices, SobolDesign, SobolIndex};
use ride_study::Distribution;
use serde_json::Value;
use std::f64::consts::PI;

const SAMPLES: usize = 1024;
const RESAMPLES: usize = 100;
const SEEDS: std::ops::RangeInclusive<u32> = 1..=50;
const G6_A: [f64; 6] = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
const G8_A: [f64; 8] = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];

fn ishigami(x: &[f64]) -> f64 {
    let (a, b) = (7.0, 0.1);
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

fn sobol_g(x: &[f64], a: &[f64]) -> f64 {
    x.iter()
        .zip(a)
        .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
        .product()
}

fn sobol_g6(x: &[f64]) -> f64 {
    sobol_g(x, &G6_A)
}

fn sobol_g8(x: &[f64]) -> f64 {
    sobol_g(x, &G8_A)
}

struct Case {
    name: &'static str,
    f: fn(&[f64]) -> f64,
    dist: Distribution,
    k: usize,
}

const ISHIGAMI: Case = Case {
    name: "ishigami",
    f: ishigami,
    dist: Distribution::Uniform { low: -PI, high: PI },
    k: 3,
};

const SOBOL_G6: Case = Case {
    name: "sobol_g6",
    f: sobol_g6,
    dist: Distribution::Uniform {
        low: 0.0,
        high: 1.0,
    },
    k: 6,
};

const SOBOL_G8: Case = Case {
    name: "sobol_g8",
    f: sobol_g8,
    k: 8,
    ..SOBOL_G6
};

/// The indices of `case` (plus `shift`) for one seed.
fn study(case: &Case, seed: u32, shift: f64) -> Vec<SobolIndex> {
    let d = SobolDesign::new(
        (0..case.k).map(|i| format!("x{}", i + 1)).collect(),
        vec![case.dist; case.k],
        SAMPLES,
        seed,
    )
    .unwrap();
    let f = case.f;
    let p = d
        .run(
            0..SAMPLES,
            vec!["y".into()],
            case.name.into(),
            |x| Ok::<_, ()>(vec![f(x) + shift]),
            || {},
        )
        .unwrap();
    indices(&p, RESAMPLES, 0.95).unwrap().remove(0)
}

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/salib_reference.json"
    );
    let text = std::fs::read_to_string(path).expect("salib_reference.json");
    serde_json::from_str(&text).expect("JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// Coverage at least 90 % (or the bound given in `exceptions` for the index named there, e.g.
/// `"ST7"`) and mean width at most twice SALib's, for every index.
fn check_coverage(case: &Case, exceptions: &[(&str, f64)]) {
    let reference = reference();
    assert_eq!(reference["samples"], SAMPLES);
    assert_eq!(reference["num_resamples"], RESAMPLES);
    let r = &reference["functions"][case.name];
    let truth = [floats(&r["first_order"]), floats(&r["total"])];
    let salib_half = [
        floats(&r["first_order_conf_mean"]),
        floats(&r["total_conf_mean"]),
    ];
    let runs: Vec<Vec<SobolIndex>> = SEEDS.map(|seed| study(case, seed, 0.0)).collect();
    let n = runs.len() as f64;
    let mut failures = Vec::new();
    println!(
        "{}: coverage over {n} seeds, mean width / SALib's",
        case.name
    );
    for (which, label) in ["S", "ST"].iter().enumerate() {
        for i in 0..case.k {
            let ci = |s: &SobolIndex| {
                if which == 0 {
                    s.first_order_ci
                } else {
                    s.total_ci
                }
            };
            let covered = runs
                .iter()
                .filter(|s| {
                    let [lo, hi] = ci(&s[i]);
                    lo <= truth[which][i] && truth[which][i] <= hi
                })
                .count() as f64
                / n;
            let width = runs
                .iter()
                .map(|s| ci(&s[i])[1] - ci(&s[i])[0])
                .sum::<f64>()
                / n;
            let ratio = width / (2.0 * salib_half[which][i]);
            println!(
                "  {label}{}: truth {:9.6}, coverage {covered:.2}, width {width:.5} = {ratio:.2} x SALib",
                i + 1,
                truth[which][i]
            );
            let name = format!("{label}{}", i + 1);
            let least = exceptions
                .iter()
                .find(|(n, _)| *n == name)
                .map_or(0.9, |e| e.1);
            if covered < least || ratio > 2.0 {
                failures.push(format!(
                    "{name}: coverage {covered} (at least {least}), width ratio {ratio}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}: {failures:?}", case.name);
}

#[test]
fn issue_15_ishigami_intervals_cover_and_are_as_narrow_as_salibs() {
    check_coverage(&ISHIGAMI, &[]);
}

#[test]
fn issue_15_sobol_g_intervals_cover_and_are_as_narrow_as_salibs() {
    check_coverage(&SOBOL_G6, &[]);
}

#[test]
fn issue_15_sobol_g8_two_intervals_undercover_where_the_net_does_worse_than_independent_points() {
    // See the module doc: S6 covers 0.94 and ST7 0.84 over these 50 seeds.
    check_coverage(&SOBOL_G8, &[("S6", 0.8), ("ST7", 0.8)]);
}

/// `|a − b| ≤ tol · max(1, |a|)`: indices are fractions of the variance, so 1 is their scale.
fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * a.abs().max(1.0),
        "{what}: {a} vs {b} (difference {:e})",
        (a - b).abs()
    );
}

#[test]
fn issue_15_indices_and_intervals_do_not_move_when_a_constant_is_added() {
    for case in [&ISHIGAMI, &SOBOL_G6] {
        let plain = study(case, 3, 0.0);
        let shifted = study(case, 3, 1e3);
        for (i, (a, b)) in plain.iter().zip(&shifted).enumerate() {
            let what = |s: &str| format!("{} {s}{}", case.name, i + 1);
            assert_close(a.first_order, b.first_order, 1e-12, &what("S"));
            assert_close(a.total, b.total, 1e-12, &what("ST"));
            for j in 0..2 {
                assert_close(
                    a.first_order_ci[j],
                    b.first_order_ci[j],
                    1e-12,
                    &what("S ci "),
                );
                assert_close(a.total_ci[j], b.total_ci[j], 1e-12, &what("ST ci "));
            }
        }
    }
}
