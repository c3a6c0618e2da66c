//! ride's frequency weightings against what did not come from ride:
//! - **the standard's tables**: ISO 8041-1:2017 Annex B, Tables B.1–B.9 (`tests/data/iso8041_annex_b.csv`,
//!   a public transcription named in its header), every band, magnitude within the printed rounding
//!   and phase within 0.1° (and within its printed rounding too);
//! - **an independent evaluation of the standard's formulas**: ISO 8041-1 Formula (5) with the
//!   Table 3 parameters in 30-digit mpmath (`tests/data/iso8041_formula.csv`, made by
//!   `make_iso8041_formula.py`), to 1e-12;
//! - **each other**: the product of sections, the expanded polynomials and the state-space
//!   realisation (`C (sI − A)⁻¹ B + D` by an independent complex elimination).
//!
//! Every route is held to the tables, so the gain `K` of Wb cannot go missing from one of them.
use std::collections::BTreeMap;
use std::f64::consts::PI;

use num_complex::Complex64 as C64;
use ride_iso::iso2631::WeightingStateSpace;
use ride_iso::{Weighting, WeightingCurve};

/// The ISO 8041-1 curves ride does not implement (hand-arm Wh, buildings Wm): their rows are skipped
/// by name, and only theirs.
const NOT_IN_RIDE: [&str; 2] = ["wh", "wm"];

/// The rows of a CSV in `tests/data/` (comment lines start with `#`), after checking its header.
fn rows(file: &str, header: &str) -> Vec<Vec<String>> {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some(header), "{path}: header");
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|e| panic!("{s:?}: {e}"))
}

/// The curve a CSV row names, or `None` for a curve ride does not have (which must be one of
/// [`NOT_IN_RIDE`]).
fn curve(name: &str) -> Option<WeightingCurve> {
    match name.parse() {
        Ok(c) => Some(c),
        Err(_) => {
            assert!(NOT_IN_RIDE.contains(&name), "unknown curve {name:?}");
            None
        }
    }
}

/// `W(j2πf)` by the three routes ride offers: the product of sections, the ratio of the expanded
/// polynomials, and the state-space realisation.
fn routes(w: &Weighting, f: f64) -> [(&'static str, C64); 3] {
    let s = C64::new(0.0, 2.0 * PI * f);
    let (num, den) = w.polynomials();
    let horner = |p: &[f64]| {
        p.iter()
            .rev()
            .fold(C64::new(0.0, 0.0), |acc, c| acc * s + c)
    };
    [
        ("response", w.response(f)),
        ("polynomials", horner(&num) / horner(&den)),
        ("state space", ss_response(&w.state_space(), s)),
    ]
}

/// `C (sI − A)⁻¹ B + D` by Gaussian elimination (independent of the cascade algebra).
fn ss_response(ss: &WeightingStateSpace, s: C64) -> C64 {
    let n = ss.states;
    let mut m: Vec<C64> = (0..n * n)
        .map(|k| {
            let (i, j) = (k / n, k % n);
            (if i == j { s } else { C64::new(0.0, 0.0) }) - ss.a[k]
        })
        .collect();
    let mut x: Vec<C64> = ss.b.iter().map(|&v| C64::new(v, 0.0)).collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&a, &b| m[a * n + k].norm().total_cmp(&m[b * n + k].norm()))
            .unwrap();
        for j in 0..n {
            m.swap(k * n + j, p * n + j);
        }
        x.swap(k, p);
        for i in k + 1..n {
            let f = m[i * n + k] / m[k * n + k];
            for j in k..n {
                let t = m[k * n + j];
                m[i * n + j] -= f * t;
            }
            let t = x[k];
            x[i] -= f * t;
        }
    }
    for k in (0..n).rev() {
        let mut v = x[k];
        for j in k + 1..n {
            v -= m[k * n + j] * x[j];
        }
        x[k] = v / m[k * n + k];
    }
    ss.c.iter().zip(&x).map(|(c, x)| c * x).sum::<C64>() + ss.d
}

/// Half a unit of the 4th significant figure of a printed value: its rounding.
fn half_unit(printed: f64) -> f64 {
    0.5 * 10f64.powi(printed.abs().log10().floor() as i32 - 3)
}

/// Within the printed rounding of `printed`, plus a few ulps of it.
fn within_print(diff: f64, printed: f64) -> bool {
    diff.abs() <= half_unit(printed) + 4.0 * f64::EPSILON * printed.abs()
}

/// `a − b` in degrees, wrapped into [−180, 180).
fn phase_diff_deg(a: f64, b: f64) -> f64 {
    (a - b + 180.0).rem_euclid(360.0) - 180.0
}

#[test]
fn every_curve_matches_the_iso_8041_annex_b_tables_by_every_route() {
    let table = rows(
        "iso8041_annex_b.csv",
        "curve,band_n,frequency_hz,factor,phase_deg",
    );
    assert_eq!(table.len(), 318, "Tables B.1 to B.9 have 318 rows");
    // Per curve: bands tested, worst |Δ|W||/|W|, worst |Δφ| (degrees), and both in half-units of
    // the printed rounding.
    let mut worst: BTreeMap<String, (usize, f64, f64, f64, f64)> = BTreeMap::new();
    let mut skipped: BTreeMap<String, usize> = BTreeMap::new();
    for r in &table {
        let (name, n) = (r[0].as_str(), num(&r[1]) as i32);
        let (f, factor, phase) = (num(&r[2]), num(&r[3]), num(&r[4]));
        let exact = 10f64.powf(n as f64 / 10.0);
        assert!(
            (f - exact).abs() <= 2.0 * f64::EPSILON * exact,
            "{name} n = {n}: {f} Hz"
        );
        let Some(c) = curve(name) else {
            *skipped.entry(name.to_string()).or_default() += 1;
            continue;
        };
        let w = Weighting::new(c);
        for (route, z) in routes(&w, f) {
            let (dm, dp) = (
                z.norm() - factor,
                phase_diff_deg(z.arg().to_degrees(), phase),
            );
            assert!(
                within_print(dm, factor),
                "{name} {route} n = {n} ({f:.5} Hz): |W| = {} vs Annex B {factor}",
                z.norm()
            );
            assert!(
                dp.abs() <= 0.1 && within_print(dp, phase),
                "{name} {route} n = {n} ({f:.5} Hz): phase {}° vs Annex B {phase}°",
                z.arg().to_degrees()
            );
            let e = worst.entry(name.to_string()).or_default();
            e.1 = e.1.max(dm.abs() / factor);
            e.2 = e.2.max(dp.abs());
            e.3 = e.3.max(dm.abs() / half_unit(factor));
            e.4 = e.4.max(dp.abs() / half_unit(phase));
        }
        worst.get_mut(name).unwrap().0 += 1;
        // The public phase is the same angle in (−180, 180].
        let p = w.phase_deg(f);
        assert!(p > -180.0 && p <= 180.0 && phase_diff_deg(p, phase).abs() <= 0.1);
    }
    // Every ride curve is in the tables with all of its bands; only Wh and Wm are skipped.
    let names: Vec<&str> = WeightingCurve::ALL.iter().map(|c| c.name()).collect();
    assert_eq!(worst.keys().map(String::as_str).collect::<Vec<_>>(), names);
    for (name, bands) in [("wf", 21), ("wb", 37), ("wk", 37)] {
        assert_eq!(worst[name].0, bands, "{name}");
    }
    assert_eq!(
        skipped.keys().map(String::as_str).collect::<Vec<_>>(),
        NOT_IN_RIDE
    );
    for (name, (bands, mag, deg, mu, pu)) in &worst {
        eprintln!(
            "{name}: {bands} bands, |W| within {mag:.2e} relative ({mu:.3} of the rounding), \
             phase within {deg:.4}° ({pu:.3} of the rounding)"
        );
    }
}

#[test]
fn wb_carries_the_iso_8041_gain_k() {
    // ISO 8041-1 Table 3: K = 1.024 for Wb and 1 for every other curve. Without it Wb is 2.34 % low
    // at every frequency (Annex B, Table B.1: 0.3853 at 1 Hz, 1.054 at 6.31 Hz, 0.1154 at 100 Hz).
    for c in WeightingCurve::ALL {
        let k = c.parameters().gain_k;
        assert_eq!(k, if c == WeightingCurve::Wb { 1.024 } else { 1.0 }, "{c}");
    }
    let wb = Weighting::new(WeightingCurve::Wb);
    for (n, printed) in [(0, 0.3853), (8, 1.054), (20, 0.1154)] {
        let f = 10f64.powf(n as f64 / 10.0);
        for (route, z) in routes(&wb, f) {
            assert!(within_print(z.norm() - printed, printed), "{route} {f}");
            assert!(
                !within_print(z.norm() / 1.024 - printed, printed),
                "{route} {f}"
            );
        }
    }
}

#[test]
fn every_route_matches_an_independent_evaluation_of_the_formulas() {
    // A cross-check, not the standard: ISO 8041-1 Formula (5) with the Table 3 parameters, written
    // independently in Python and evaluated in mpmath, 0.001 Hz to 6.3 kHz.
    let reference = rows("iso8041_formula.csv", "curve,frequency_hz,re,im");
    let mut tested = 0;
    let mut worst: f64 = 0.0;
    for r in &reference {
        let Some(c) = curve(&r[0]) else { continue };
        let f = num(&r[1]);
        let want = C64::new(num(&r[2]), num(&r[3]));
        for (route, got) in routes(&Weighting::new(c), f) {
            let rel = (got - want).norm() / want.norm();
            assert!(
                rel <= 1e-12,
                "{c} {route} at {f} Hz: {got} vs {want} ({rel:e})"
            );
            worst = worst.max(rel);
        }
        tested += 1;
    }
    assert_eq!(tested, 7 * 137);
    eprintln!("formula cross-check: {tested} points, worst {worst:.1e} relative");
}

#[test]
fn three_evaluations_agree_far_outside_the_tables() {
    // Product of sections, ratio of expanded polynomials, and the state-space realisation.
    for curve in WeightingCurve::ALL {
        let w = Weighting::new(curve);
        for f in [1e-4, 0.01, 0.1, 0.5, 1.0, 3.0, 10.0, 50.0, 200.0, 1e4] {
            let [(_, a), (_, b), (_, c)] = routes(&w, f);
            assert!(
                (a - b).norm() <= 1e-9 * a.norm(),
                "{curve} poly at {f}: {a} vs {b}"
            );
            assert!(
                (a - c).norm() <= 1e-9 * a.norm(),
                "{curve} ss at {f}: {a} vs {c}"
            );
        }
    }
}
