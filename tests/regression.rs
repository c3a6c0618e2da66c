//! Regression tests named after the issue they guard.

mod common;

use common::{json, output as ride};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn issue_11_spectral_of_a_lightly_damped_quarter_car_is_right() {
    // Was 1.97e7 "converged" with an error estimate of 5e-9; mpmath: 1.2099517330719e8.
    let v = json(&[
        "spectral",
        "--preset",
        "quarter-car",
        "--set",
        "c_s=1e-12",
        "--format",
        "json",
    ]);
    let rms = v["rms_acceleration_m_s2"]["s"].as_f64().unwrap();
    assert!(
        rel(rms, 1.463_983_196_363_73e16_f64.sqrt()) < 1e-12,
        "{rms}"
    );
    assert_eq!(v["converged"], true);
    // Was 0.0; mpmath: 1.2099517330719e152.
    let v = json(&[
        "spectral",
        "--preset",
        "quarter-car",
        "--set",
        "c_s=1e-300",
        "--band",
        "full",
        "--format",
        "json",
    ]);
    let rms = v["rms_acceleration_m_s2"]["s"].as_f64().unwrap();
    assert!(rel(rms, 1.209_951_733_071_9e152) < 1e-12, "{rms}");
}

#[test]
fn issue_11_check_model_notes_lightly_damped_modes_and_spectral_refuses_subnormal_damping() {
    let args = [
        "check-model",
        "--preset",
        "quarter-car",
        "--set",
        "c_s=1e-320",
    ];
    let out = ride(&args);
    assert!(out.status.success());
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("note: mode 1 (1.290644 Hz) has damping ratio 0.0e0 < 1e-6 (lightly damped"),
        "{table}"
    );
    assert!(table.contains("below the normal range of f64"), "{table}");
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json"]);
    let v = json(&with_json);
    assert_eq!(v["stable"], true);
    let notes: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w.as_str())
        .filter(|w| w.contains("lightly damped"))
        .collect();
    assert_eq!(notes.len(), 2, "{notes:?}");
    // A damping ratio that is small but normal: the note says what spectral does with it.
    let v = json(&[
        "check-model",
        "--preset",
        "quarter-car",
        "--set",
        "c_s=1e-12",
        "--format",
        "json",
    ]);
    let w = v["warnings"][0].as_str().unwrap();
    assert!(
        w.starts_with("mode 1 (1.290644 Hz) has damping ratio 1.8e-16"),
        "{w}"
    );
    assert!(w.contains("resolves it from the pole or refuses"), "{w}");
    // The default models have no such note.
    for p in [
        "paper-8dof",
        "quarter-car",
        "seat-quarter-car",
        "driver-rigid-seat",
    ] {
        let v = json(&["check-model", "--preset", p, "--format", "json"]);
        let text = v["warnings"].to_string();
        assert!(!text.contains("lightly damped"), "{p}: {text}");
    }
    // spectral refuses the subnormal damper, naming the mode, instead of a number.
    for band in ["0.5,80", "full"] {
        let out = ride(&[
            "spectral",
            "--preset",
            "quarter-car",
            "--set",
            "c_s=1e-320",
            "--band",
            band,
        ]);
        assert!(!out.status.success());
        assert!(out.stdout.is_empty());
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains("is lightly damped") && err.contains("below the normal range of f64"),
            "{err}"
        );
    }
}

#[test]
fn issue_11_gradient_of_a_lightly_damped_quarter_car_is_exact_or_refused() {
    // Full band: the exact closed form's elasticity −0.5 (to 1e-12).
    let v = json(&[
        "gradient",
        "--preset",
        "quarter-car",
        "--set",
        "c_s=1e-12",
        "--band",
        "full",
    ]);
    let e = v["parameters"]["c_s"]["elasticity_rms_s"].as_f64().unwrap();
    assert!((e + 0.5).abs() < 1e-12, "{e}");
    // Band: was −2.6e-17; now refused, naming the parameter and the mode.
    let out = ride(&["gradient", "--preset", "quarter-car", "--set", "c_s=1e-12"]);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("cannot be resolved in f64") && err.contains("1.290644 Hz"),
        "{err}"
    );
    // With damping ratio 3.6e-9 the band gradient is resolved: −0.5 to 1e-6.
    let v = json(&["gradient", "--preset", "quarter-car", "--set", "c_s=2e-5"]);
    let e = v["parameters"]["c_s"]["elasticity_rms_s"].as_f64().unwrap();
    assert!((e + 0.5).abs() < 1e-6, "{e}");
}

/// Runs `ride args…`; returns (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let o = ride(args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Issue 16 point 4: the human tables say what each DOF is, carry units, name the two SEATs
/// apart, and hold no JSON, no `-0.000` and no empty column.
#[test]
fn issue_16_tables_name_dofs_units_and_the_two_seats() {
    let (code, spectral, _) = run(&["spectral"]);
    assert_eq!(code, 0);
    assert!(spectral.contains("(class E), w = 2"), "{spectral}");
    let header = spectral.lines().nth(1).unwrap();
    assert!(
        header.contains("name")
            && header.contains("RMS acc [m/s2]")
            && header.contains("rel. error [-]"),
        "{header}"
    );
    assert!(!header.contains("weighting none"), "{header}");
    assert!(spectral.contains("   h head and neck "), "{spectral}");
    assert!(spectral.contains("SEAT ratio (paper, unweighted: RMS st / RMS cf) = 0.92"));
    assert!(
        spectral.contains("SEAT% (ISO 10326-1, Griffin; wk-weighted a_w st / a_w cf) = 60.72 %")
    );
    let (_, wk, _) = run(&["spectral", "--weighting", "wk"]);
    assert!(
        wk.lines()
            .nth(1)
            .unwrap()
            .contains("wk-weighted RMS [m/s2]"),
        "{wk}"
    );
    let (_, modes, _) = run(&["modes"]);
    assert!(
        modes.contains("DOFs: h = head and neck, ut = chest and upper torso"),
        "{modes}"
    );
    assert!(modes.contains("zeta [-]"));
    let (_, sim, _) = run(&["simulate", "--excitation", "bump", "--speed-kmh", "30"]);
    let first = sim.lines().next().unwrap();
    assert!(
        !first.contains('{') && !first.contains('"'),
        "JSON in the table: {first}"
    );
    assert!(
        first.contains("excitation bump (trapezoid): speed 30 km/h, length 0.5 m, height 0.01 m"),
        "{first}"
    );
    for out in [&spectral, &modes, &sim] {
        assert!(!out.contains("-0.000"), "{out}");
    }
}

/// A vehicle's spectral table: the DOF column as wide as its longest name (`car.pitch`), every row's
/// RMS ending in one column, and a unit column saying the rotations' RMS is in rad/s².
#[test]
fn vehicle_spectral_table_aligns_and_gives_rotations_their_unit() {
    let (code, table, _) = run(&["spectral", "--preset", "half-car-driver"]);
    assert_eq!(code, 0, "{table}");
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[1].contains("RMS acc unit"), "{table}");
    let rows: Vec<&str> = lines[2..]
        .iter()
        .copied()
        .take_while(|l| !l.starts_with("SEAT"))
        .collect();
    assert_eq!(rows.len(), 10, "{table}");
    let value_end = |l: &str| {
        let unit = l.find(" m/s2").or_else(|| l.find(" rad/s2")).unwrap();
        l[..unit].chars().count()
    };
    let first = value_end(rows[0]);
    for row in &rows {
        assert_eq!(value_end(row), first, "misaligned: {table}");
        assert_eq!(row.chars().count(), rows[0].chars().count(), "{table}");
    }
    let pitch = rows.iter().find(|r| r.starts_with("car.pitch")).unwrap();
    assert!(pitch.contains(" rad/s2 "), "{pitch}");
    assert!(rows
        .iter()
        .all(|r| r.contains(" m/s2 ") != r.contains(" rad/s2 ")));
    // A model without rotations keeps the header's unit and has no unit column.
    let (_, paper, _) = run(&["spectral"]);
    assert!(paper.lines().nth(1).unwrap().contains("RMS acc [m/s2]"));
    assert!(!paper.contains("rad/s2"));
}

/// The most significant digits of any number in `line` (a human table shows six at most).
fn longest_digits(line: &str) -> usize {
    line.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-' || c == '+'))
        .filter(|w| w.parse::<f64>().is_ok())
        .map(|w| {
            let mantissa = w.split('e').next().unwrap();
            mantissa
                .chars()
                .filter(char::is_ascii_digit)
                .collect::<String>()
                .trim_start_matches('0')
                .len()
        })
        .max()
        .unwrap_or(0)
}

/// Issue 16 point 4 for `ride fit`'s table: six significant digits (the JSON keeps all), the
/// interval named, the correlation matrix with its column names.
#[test]
fn issue_16_fit_table_reads_at_a_glance() {
    let root = common::root();
    let target = root.join("tests/data/fit/apparent_mass_noisy.csv");
    let (code, table, err) = run(&[
        "fit",
        "--params",
        "k_tp,c_tp,m_ut",
        "--target",
        target.to_str().unwrap(),
        "--quantity",
        "apparent-mass",
    ]);
    assert_eq!(code, 0, "{err}");
    for line in table.lines() {
        assert!(longest_digits(line) <= 6, "more than six digits: {line}");
        assert!(!line.contains("-0.000"), "{line}");
    }
    assert!(table.contains("95 % interval"), "{table}");
    let corr = table.lines().position(|l| l == "correlation:").unwrap();
    let head = table.lines().nth(corr + 1).unwrap();
    assert!(
        head.contains("k_tp") && head.contains("c_tp") && head.contains("m_ut"),
        "{head}"
    );
    // The value shown is the JSON's value to six digits.
    let (_, json, _) = run(&[
        "fit",
        "--params",
        "k_tp,c_tp,m_ut",
        "--target",
        target.to_str().unwrap(),
        "--quantity",
        "apparent-mass",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let k = v["parameters"]["k_tp"]["value"].as_f64().unwrap();
    let row = table.lines().find(|l| l.starts_with("k_tp ")).unwrap();
    let shown: f64 = row.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!(rel(shown, k) <= 5e-6, "{shown} vs {k}");
}

/// Issue 16 point 4 for `ride optimise`'s table: six significant digits, the objective's change
/// in per cent, and the shown optimum the JSON's to six digits.
#[test]
fn issue_16_optimise_table_reads_at_a_glance() {
    let args = [
        "optimise",
        "--params",
        "k_cf,c_cf",
        "--objective",
        "rms_st",
        "--weighting",
        "wk",
        "--constraint",
        "rms_rel_cf_s<=0.011",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--band",
        "full",
        "--starts",
        "1",
    ];
    let (code, table, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    for line in table.lines() {
        assert!(longest_digits(line) <= 6, "more than six digits: {line}");
    }
    let (_, json, _) = run(&[&args[..], &["--format", "json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let (a, b) = (
        v["objective"]["initial"].as_f64().unwrap(),
        v["objective"]["value"].as_f64().unwrap(),
    );
    let first = table.lines().next().unwrap();
    assert!(
        first.contains(&format!("({:+.2} %)", 100.0 * (b / a - 1.0))),
        "{first}"
    );
    let row = table.lines().find(|l| l.starts_with("c_cf ")).unwrap();
    let shown: f64 = row.split_whitespace().nth(2).unwrap().parse().unwrap();
    let c = v["parameters"]["c_cf"]["value"].as_f64().unwrap();
    assert!(rel(shown, c) <= 5e-6, "{shown} vs {c}");
}

/// Issue 16 point 4: defaults in plain notation, help written per command.
#[test]
fn issue_16_help_texts() {
    let (_, spectral, _) = run(&["spectral", "--help"]);
    assert!(spectral.contains("[default: 1e-8]"), "{spectral}");
    assert!(!spectral.contains("0.00000001"));
    for cmd in ["gradient", "simulate", "crosscheck"] {
        let (_, help, _) = run(&[cmd, "--help"]);
        assert!(
            !help.contains("ride spectral defaults to E"),
            "{cmd}: {help}"
        );
        assert!(help.contains("--road-class"), "{cmd}");
    }
    let (_, crosscheck, _) = run(&["crosscheck", "--help"]);
    assert!(crosscheck.contains("a level (--road-class, --gd0 or --phi0) is required"));
}

/// Issue 16 point 4: every missing required flag of `crosscheck` named at once; a study's own
/// flag given after the analysis subcommand gets a hint; `--set` suggests the closest name.
#[test]
fn issue_16_messages() {
    let (code, _, err) = run(&["crosscheck"]);
    assert_eq!(code, 2);
    assert!(
        err.contains(
            "--speed-kmh <V>; a road level: --road-class <A..H>, --gd0 <M3> or --phi0 <M3>"
        ),
        "{err}"
    );
    let (code, _, err) = run(&["crosscheck", "--speed-kmh", "80"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("a road level") && !err.contains("--speed-kmh <V>"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "sobol",
        "--params",
        "k_tp,c_tp",
        "--samples",
        "16",
        "--spread",
        "0.1",
        "spectral",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("hint: --format after `spectral` belongs to the analysis; give the study's --format before it"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "sobol",
        "--params",
        "k_tp,c_tp",
        "--samples",
        "16",
        "--spread",
        "0.1",
        "--quiet",
        "spectral",
        "--format",
        "json",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("give the study's --format before the analysis subcommand"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "sweep", "--param", "k_tp", "--from", "1e4", "--to", "2e4", "--steps", "2", "spectral",
        "--out", "x.csv",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("hint: --out after `spectral`"), "{err}");
    let (code, _, err) = run(&["spectral", "--set", "k_tpp=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean \"k_tp\"?"), "{err}");
}

/// `ride optimise` of the paper's seat (issue 19): the seat's Wk RMS over `k_cf, c_cf` in 0.5×–2×
/// the paper's values (31 000 N/m, 830 N·s/m), class E at 80 km/h, the RMS travel `rel:cf:s` at
/// most `limit`; `c_cf` ends on its upper bound with the travel limit binding.
fn issue_19_seat(band: &str, limit: f64) -> serde_json::Value {
    let constraint = format!("rms_rel_cf_s<={limit}");
    json(&[
        "optimise",
        "--params",
        "k_cf,c_cf",
        "--objective",
        "rms_st",
        "--weighting",
        "wk",
        "--constraint",
        &constraint,
        "--bounds",
        "k_cf=15500,62000",
        "--bounds",
        "c_cf=415,1660",
        "--band",
        band,
        "--starts",
        "0",
        "--format",
        "json",
    ])
}

#[test]
fn issue_19_seat_optimum_with_a_bound_and_the_travel_limit_active_converges() {
    // Over the full band this stopped after 14 911 evaluations with a KKT residual of 0.15 and
    // a multiplier of 0 while the limit bound (the multiplier had collapsed under ρ = 1e12).
    let limit = 0.010937;
    let value = |v: &serde_json::Value| v["objective"]["value"].as_f64().unwrap();
    let full = issue_19_seat("full", limit);
    assert_eq!(full["converged"], true, "{full}");
    assert!(full["kkt_residual"].as_f64().unwrap() <= 1e-8, "{full}");
    assert_eq!(full["parameters"]["c_cf"]["at_bound"], true);
    assert_eq!(
        full["parameters"]["c_cf"]["value"].as_f64().unwrap(),
        1660.0
    );
    let con = &full["constraints"][0];
    assert_eq!(con["active"], true);
    let mu = con["multiplier"].as_f64().unwrap();
    assert!(mu > 0.0, "{full}");
    // μ = −∂f*/∂limit by central differences over ±0.1 % of the limit: the truncation is
    // O(h²) ≈ 1e-6 relative, the optimum values' error (KKT 1e-8 of the scaled problem, ≈ 1e-8
    // of f*) over their difference (≈ 2hμ = 1.7e-3 m/s²) ≈ 1e-5.
    let h = 1e-3 * limit;
    let slope = (value(&issue_19_seat("full", limit + h))
        - value(&issue_19_seat("full", limit - h)))
        / (2.0 * h);
    assert!(rel(mu, -slope) < 1e-4, "{mu} vs {}", -slope);
    // The band's optimum, moved to the full band by first-order perturbation: the objective's
    // truncation δf at the band's optimum plus μ times the travel's δm (the full band's travel
    // exceeds the limit by δm there, as a limit lowered by δm would). Observed: the prediction
    // explains 99.4 % of f*_full − f*_band (4.5e-3 m/s²; δm/limit = 3.3e-3); the rest is second
    // order.
    let band = issue_19_seat("0.5,80", limit);
    assert_eq!(band["converged"], true, "{band}");
    let param = |v: &serde_json::Value, n: &str| v["parameters"][n]["value"].as_f64().unwrap();
    let (k, c) = (param(&band, "k_cf"), param(&band, "c_cf"));
    let at = json(&[
        "spectral",
        "--set",
        &format!("k_cf={k:?}"),
        "--set",
        &format!("c_cf={c:?}"),
        "--band",
        "full",
        "--weighting",
        "wk",
        "--response",
        "rel:cf:s",
        "--format",
        "json",
    ]);
    let band_con = &band["constraints"][0];
    let df = at["rms_acceleration_m_s2"]["st"].as_f64().unwrap() - value(&band);
    let dm =
        at["responses"]["rel_cf_s"]["rms"].as_f64().unwrap() - band_con["value"].as_f64().unwrap();
    let predicted = value(&band) + df + band_con["multiplier"].as_f64().unwrap() * dm;
    let moved = value(&full) - value(&band);
    assert!(
        (value(&full) - predicted).abs() <= 0.02 * moved.abs(),
        "full {} band {} predicted {predicted}",
        value(&full),
        value(&band)
    );
    // The multipliers differ by what the band leaves out (observed 0.9 %).
    let mu_band = band_con["multiplier"].as_f64().unwrap();
    assert!(rel(mu_band, mu) < 0.02, "{mu_band} vs {mu}");
}
