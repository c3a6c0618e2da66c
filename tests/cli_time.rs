//! End-to-end tests of `ride simulate` and `ride crosscheck`: issue 3's CLI contract and issue 4's
//! ISO 2631-1 evaluation in the time domain.
use std::f64::consts::SQRT_2;
use std::path::PathBuf;

use serde_json::Value;

mod common;

use common::{json, output as ride};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ride-cli-time-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Runs `args`, expects exit code 2 and a first stderr line naming every string in `names`.
fn check_refused(args: &[&str], names: &[&str]) {
    let out = ride(args);
    assert_eq!(out.status.code(), Some(2), "ride {args:?}: {out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let first = stderr.lines().next().unwrap_or("");
    for n in names {
        assert!(
            first.contains(n),
            "ride {args:?}: first line {first:?} lacks {n:?}"
        );
    }
}

const DOFS: [&str; 8] = ["h", "ut", "lt", "tp", "st", "cf", "s", "u"];

#[test]
fn simulate_json_summary_has_the_contract_keys() {
    for exc in ["bump", "pothole", "halfsine", "sine"] {
        let v = json(&["simulate", "--excitation", exc, "--format", "json"]);
        let n = if exc == "sine" { 30 * 200 } else { 5 * 200 };
        assert_eq!(v["samples"], n, "{exc}");
        for key in [
            "max_acceleration_m_s2",
            "min_acceleration_m_s2",
            "rms_acceleration_m_s2",
        ] {
            for d in DOFS {
                assert!(v[key][d].is_f64(), "{exc}: {key}.{d}");
            }
        }
        assert!(v["seat"].is_f64() && v["stht"].is_f64(), "{exc}");
        assert_eq!(v["hold"], "foh");
    }
    // The pothole is the bump upside down, four times deeper: a linear system.
    let b = json(&["simulate", "--excitation", "bump", "--format", "json"]);
    let p = json(&["simulate", "--excitation", "pothole", "--format", "json"]);
    for d in DOFS {
        let (bmax, pmin) = (
            b["max_acceleration_m_s2"][d].as_f64().unwrap(),
            p["min_acceleration_m_s2"][d].as_f64().unwrap(),
        );
        assert!(
            (pmin + 4.0 * bmax).abs() <= 1e-12 * bmax,
            "{d}: {pmin} vs {bmax}"
        );
    }
    assert_eq!(b["excitation"]["flat_top_m"], 0.3);
}

#[test]
fn simulate_time_csv_has_the_contract_header_and_one_row_per_sample() {
    let path = scratch("bump.csv");
    let out = ride(&[
        "simulate",
        "--excitation",
        "bump",
        "--duration",
        "2",
        "--fs",
        "100",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,road_m,acc_h_m_s2,acc_ut_m_s2,acc_lt_m_s2,acc_tp_m_s2,acc_st_m_s2,acc_cf_m_s2,acc_s_m_s2,acc_u_m_s2"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 200);
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[199][0] - 1.99).abs() < 1e-12);
    assert!(rows
        .iter()
        .all(|r| r.len() == 10 && r.iter().all(|v| v.is_finite())));
    // At rest until the tire meets the bump at 0.5 s.
    assert!(rows[..50].iter().all(|r| r[1..].iter().all(|&v| v == 0.0)));
    let max_road = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!((max_road - 0.01).abs() < 1e-15);
}

#[test]
fn simulate_road_and_profile_and_settle() {
    let v = json(&[
        "simulate",
        "--excitation",
        "road",
        "--road-class",
        "C",
        "--duration",
        "60",
        "--seed",
        "3",
        "--settle",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(v["samples"], 12000);
    assert_eq!(v["window_samples"], 11000);
    assert_eq!(v["excitation"]["seed"], 3);
    let again = json(&[
        "simulate",
        "--excitation",
        "road",
        "--road-class",
        "C",
        "--duration",
        "60",
        "--seed",
        "3",
        "--settle",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(v, again, "same seed, same result");
    let profile = scratch("profile.csv");
    std::fs::write(
        &profile,
        "distance_m,height_mm\n0,0\n0.1,10\n0.4,10\n0.5,0\n",
    )
    .unwrap();
    let p = json(&[
        "simulate",
        "--excitation",
        "profile",
        "--profile",
        profile.to_str().unwrap(),
        "--duration",
        "5",
        "--format",
        "json",
    ]);
    let b = json(&["simulate", "--excitation", "bump", "--format", "json"]);
    for d in DOFS {
        let (x, y) = (
            p["max_acceleration_m_s2"][d].as_f64().unwrap(),
            b["max_acceleration_m_s2"][d].as_f64().unwrap(),
        );
        assert!(
            (x - y).abs() <= 1e-9 * y,
            "profile of the bump: {d} {x} vs {y}"
        );
    }
    // The same profile with semicolons and extra columns, its height column chosen by name.
    let other = scratch("profile-columns.csv");
    std::fs::write(
        &other,
        "x_m;left_mm;right_mm\n0;0;1\n0.1;10;1\n0.4;10;1\n0.5;0;1\n",
    )
    .unwrap();
    let q = json(&[
        "simulate",
        "--excitation",
        "profile",
        "--profile",
        other.to_str().unwrap(),
        "--delimiter",
        ";",
        "--distance-column",
        "x_m",
        "--height-column",
        "left_mm",
        "--duration",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(q["max_acceleration_m_s2"], p["max_acceleration_m_s2"]);
    check_refused(
        &[
            "simulate",
            "--excitation",
            "profile",
            "--profile",
            other.to_str().unwrap(),
            "--height-column",
            "centre_mm",
        ],
        &["no column \"centre_mm\"", "x_m, left_mm, right_mm"],
    );
    check_refused(
        &["simulate", "--excitation", "bump", "--delimiter", ";"],
        &["--delimiter"],
    );
}

#[test]
fn simulate_refuses_bad_input_naming_the_flag() {
    let s = "simulate";
    check_refused(
        &[s, "--excitation", "bump", "--speed-kmh", "-5"],
        &["--speed-kmh", "-5"],
    );
    check_refused(&[s, "--excitation", "bump", "--fs", "0"], &["--fs", "0"]);
    check_refused(&[s, "--excitation", "bump", "--fs", "-200"], &["--fs"]);
    check_refused(
        &[s, "--excitation", "bump", "--duration", "0"],
        &["--duration", "0"],
    );
    check_refused(
        &[s, "--excitation", "bump", "--duration", "-1"],
        &["--duration"],
    );
    check_refused(
        &[s, "--excitation", "bump", "--ramp", "0.3"],
        &["--ramp", "0.3", "--length"],
    );
    check_refused(
        &[s, "--excitation", "road", "--road-class", "Q"],
        &["--road-class", "Q", "A, B"],
    );
    check_refused(
        &[
            s,
            "--excitation",
            "road",
            "--road-class",
            "E",
            "--gd0",
            "1e-3",
        ],
        &["--road-class", "--gd0"],
    );
    check_refused(&[s, "--excitation", "road"], &["--road-class"]);
    check_refused(
        &[
            s,
            "--excitation",
            "profile",
            "--profile",
            "/nonexistent/road.csv",
        ],
        &["--profile", "/nonexistent/road.csv"],
    );
    check_refused(&[s, "--excitation", "profile"], &["--profile"]);
    check_refused(
        &[s, "--excitation", "bump", "--settle", "10"],
        &["--settle", "10"],
    );
    check_refused(
        &[s, "--excitation", "bump", "--depth", "0.04"],
        &["--depth", "bump"],
    );
    check_refused(
        &[s, "--excitation", "sine", "--frequency-hz", "150"],
        &["--frequency-hz", "150"],
    );
    check_refused(&[s, "--excitation", "bump", "--hold", "cubic"], &["cubic"]);
    let bad = scratch("bad.csv");
    std::fs::write(&bad, "distance_m,height_m\n0,0\n1,x\n").unwrap();
    check_refused(
        &[
            s,
            "--excitation",
            "profile",
            "--profile",
            bad.to_str().unwrap(),
        ],
        &["--profile", "bad.csv", "line 3", "column 2"],
    );
}

#[test]
fn crosscheck_contract_and_agreement_on_a_short_record() {
    // 120 s of class E at 80 km/h: every DOF within 2 % of the spectral RMS, and the time RMS
    // equal to the prediction from H at the record's harmonics for the upper body.
    let psd = scratch("psd.csv");
    let v = json(&[
        "crosscheck",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--duration",
        "120",
        "--seed",
        "5",
        "--format",
        "json",
        "--psd-out",
        psd.to_str().unwrap(),
    ]);
    for d in DOFS {
        let e = &v["dofs"][d];
        let (s, t, r) = (
            e["spectral_rms"].as_f64().unwrap(),
            e["time_rms"].as_f64().unwrap(),
            e["relative_difference"].as_f64().unwrap(),
        );
        assert!((r - (t - s) / s).abs() < 1e-12);
        assert!(r.abs() < 0.02, "{d}: {r}");
    }
    for d in ["h", "ut", "lt", "tp", "st"] {
        let p = v["dofs"][d]["relative_difference_to_prediction"]
            .as_f64()
            .unwrap();
        assert!(p.abs() < 1e-6, "{d}: {p}");
    }
    for k in ["seat", "stht"] {
        assert!(v[k]["spectral"].is_f64() && v[k]["time"].is_f64());
    }
    assert!(v["band_matching"].as_str().unwrap().contains("cycles/m"));
    let text = std::fs::read_to_string(&psd).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("frequency_hz,in_band,welch_road_m2_hz,analytic_road_m2_hz,welch_h_m2_s4_hz,analytic_h_m2_s4_hz"));
    assert_eq!(header.split(',').count(), 4 + 16);
    assert_eq!(text.lines().count(), 1 + 2048);
    check_refused(
        &["crosscheck", "--gd0", "-1", "--speed-kmh", "80"],
        &["--gd0", "-1"],
    );
    check_refused(
        &["crosscheck", "--road-class", "E", "--speed-kmh", "0"],
        &["--speed-kmh", "0"],
    );
    check_refused(
        &[
            "crosscheck",
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--band",
            "0.5,120",
        ],
        &["--band"],
    );
    check_refused(
        &[
            "crosscheck",
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--duration",
            "1",
        ],
        &["--duration"],
    );
}

/// Runs `args` and returns (JSON on stdout, stderr).
fn json_and_stderr(args: &[&str]) -> (Value, String) {
    let out = ride(args);
    assert!(
        out.status.success(),
        "ride {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        serde_json::from_slice(&out.stdout).expect("JSON on stdout"),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn simulate_weighted_json_has_the_iso_keys_and_the_sine_values() {
    // Issue 4: a 2 Hz road sine, 10 s of settling, then 20 s (40 periods, 2 per MTVV window).
    let args = [
        "simulate",
        "--excitation",
        "sine",
        "--frequency-hz",
        "2",
        "--settle",
        "10",
        "--duration",
        "30",
        "--weighting",
        "wk",
        "--format",
        "json",
    ];
    let (v, stderr) = json_and_stderr(&args);
    assert!(
        stderr.is_empty(),
        "auto oversampling leaves no warning: {stderr}"
    );
    assert_eq!(v["weighting"], "wk");
    assert_eq!(v["weighting_method"], "filter");
    assert_eq!(v["oversample"], 4);
    assert_eq!(v["simulation_fs_hz"], 800.0);
    assert_eq!(v["samples"], 6000);
    assert_eq!(v["mtvv_integration"]["window"], "linear");
    assert_eq!(v["mtvv_integration"]["samples"], 200);
    // |Wk(2 Hz)| from the weighting command.
    let csv = ride(&["weighting", "--curve", "wk", "--frequencies", "2"]);
    let text = String::from_utf8(csv.stdout).unwrap();
    let wk2: f64 = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let t = 20.0;
    for d in DOFS {
        let rms = f(&v["rms_acceleration_m_s2"][d]);
        let aw = f(&v["weighted_rms_m_s2"][d]);
        // Weighted RMS of a steady sine = |W(f)|·RMS; the filter's hold at 800 Hz and its images
        // cost < 1e-4 (the unsprung mass's acceleration also carries the road's images: 1e-3).
        let tol = if d == "u" || d == "s" || d == "cf" {
            1e-3
        } else {
            1e-4
        };
        assert!(
            (aw / (wk2 * rms) - 1.0).abs() < tol,
            "{d}: {aw} vs {}",
            wk2 * rms
        );
        // VDV of a sine of amplitude √2·a_w over T: √2·a_w·(3T/8)^¼.
        let vdv = f(&v["vdv_m_s1_75"][d]);
        let want = SQRT_2 * aw * (3.0 * t / 8.0f64).powf(0.25);
        assert!((vdv / want - 1.0).abs() < 1e-3, "{d} VDV {vdv} vs {want}");
        // Crest factor √2 (200 Hz samples of a 2 Hz sine miss the crest by < 1 − cos(π/100)).
        let cf = f(&v["crest_factor"][d]);
        assert!((cf - SQRT_2).abs() < 2e-3, "{d} crest {cf}");
        // MTVV of a stationary sine (whole periods per window) = its RMS.
        let mtvv = f(&v["mtvv_m_s2"][d]);
        assert!((mtvv / aw - 1.0).abs() < 1e-6, "{d} MTVV {mtvv} vs {aw}");
        assert!(v["crest_factor_unweighted"][d].is_f64());
        assert!(v["weighted_peak_m_s2"][d].is_f64());
    }
    let c = &v["comfort"];
    assert_eq!(c["dof"], "st");
    assert_eq!(c["weighting"], "wk");
    let value = f(&c["value_m_s2"]);
    assert_eq!(value, f(&v["weighted_rms_m_s2"]["st"]));
    assert_eq!(c["label"], ride_iso::comfort_label(value).as_str());
    let labels: Vec<&str> = c["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    assert_eq!(labels, ride_iso::comfort_labels(value));
    let seat = f(&v["seat_percent"]);
    let want = 100.0 * f(&v["weighted_rms_m_s2"]["st"]) / f(&v["weighted_rms_m_s2"]["cf"]);
    assert!((seat - want).abs() < 1e-12 * want);
    // The unweighted keys stay as they were.
    let plain = json(&[
        "simulate",
        "--excitation",
        "sine",
        "--frequency-hz",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(plain["weighting"], "none");
    assert_eq!(plain["oversample"], 1);
    assert!(plain["comfort"].is_null() && plain["seat_percent"].is_null());
    assert!(plain.get("weighted_rms_m_s2").is_none());
    assert_eq!(plain["crest_factor"], plain["crest_factor_unweighted"]);
}

#[test]
fn simulate_weighting_at_nyquist_warns_and_both_remedies_agree() {
    let base = [
        "simulate",
        "--excitation",
        "sine",
        "--frequency-hz",
        "6",
        "--settle",
        "10",
        "--duration",
        "20",
        "--weighting",
        "wk",
        "--format",
        "json",
    ];
    let with = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        json_and_stderr(&a)
    };
    let (plain, stderr) = with(&["--oversample", "1"]);
    let first = stderr.lines().next().unwrap_or("");
    for word in [
        "warning",
        "wk",
        "100 Hz",
        "--oversample",
        "--weighting-method fft",
    ] {
        assert!(first.contains(word), "{first:?} lacks {word:?}");
    }
    assert_eq!(plain["warnings"].as_array().unwrap().len(), 1);
    let (over, e1) = with(&[]);
    let (fft, e2) = with(&["--weighting-method", "fft"]);
    assert!(e1.is_empty() && e2.is_empty(), "{e1} {e2}");
    assert_eq!(fft["weighting_method"], "fft");
    assert_eq!(fft["oversample"], 1);
    assert!(over["warnings"].as_array().unwrap().is_empty());
    // |Wk(6 Hz)| from the weighting command.
    let csv = ride(&["weighting", "--curve", "wk", "--frequencies", "6"]);
    let text = String::from_utf8(csv.stdout).unwrap();
    let wk6: f64 = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let sinc2 = |x: f64| ((std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x)).powi(2);
    for d in ["h", "ut", "lt", "tp", "st"] {
        let ratio = |v: &Value| f(&v["weighted_rms_m_s2"][d]) / f(&v["rms_acceleration_m_s2"][d]);
        // The filter's FOH costs sinc²(f/fs) at the rate it runs at (0.3 % at 6 Hz and 200 Hz,
        // 0.02 % at 800 Hz) and, through its images at fs ± f, 2e-5 more at 200 Hz; FFT weighting
        // applies W exactly.
        for (v, want) in [
            (&plain, wk6 * sinc2(6.0 / 200.0)),
            (&over, wk6 * sinc2(6.0 / 800.0)),
            (&fft, wk6),
        ] {
            assert!(
                (ratio(v) / want - 1.0).abs() < 5e-5,
                "{d}: {} vs {want}",
                ratio(v)
            );
        }
        // Without a remedy the weighted RMS is short by both holds at 200 Hz (the model's and the
        // filter's, ≈ 0.6 %); oversampling removes both, FFT weighting the filter's.
        let (a, b, c) = (
            f(&plain["weighted_rms_m_s2"][d]),
            f(&over["weighted_rms_m_s2"][d]),
            f(&fft["weighted_rms_m_s2"][d]),
        );
        assert!(a / b - 1.0 < -4e-3, "{d}: {a} vs {b}");
        assert!(
            (c / b - 1.0) < -1e-3 && (c / b - 1.0) > -4e-3,
            "{d}: {c} vs {b}"
        );
    }
}

#[test]
fn simulate_weighted_csv_has_the_weighted_columns() {
    let path = scratch("weighted.csv");
    let out = ride(&[
        "simulate",
        "--excitation",
        "bump",
        "--duration",
        "2",
        "--weighting",
        "wd",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("wd-weighted"), "{table}");
    assert!(table.contains("comfort (ISO 2631-1 Annex C"), "{table}");
    assert!(table.contains("SEAT% (Griffin, wd-weighted)"), "{table}");
    let text = std::fs::read_to_string(&path).unwrap();
    let header = text.lines().next().unwrap();
    let want: Vec<String> = ["time_s", "road_m"]
        .iter()
        .map(|s| s.to_string())
        .chain(DOFS.iter().map(|d| format!("acc_{d}_m_s2")))
        .chain(DOFS.iter().map(|d| format!("acc_w_{d}_m_s2")))
        .collect();
    assert_eq!(header, want.join(","));
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 400);
    // At rest until the bump at 0.5 s, weighted too; then the weighted head moves.
    assert!(rows[..100].iter().all(|r| r[2..].iter().all(|&v| v == 0.0)));
    assert!(rows.iter().any(|r| r[10].abs() > 1e-3));
}

#[test]
fn weighting_flags_refuse_bad_values_naming_the_flag() {
    let s = "simulate";
    check_refused(
        &[s, "--excitation", "bump", "--weighting", "wz"],
        &["--weighting", "wz", "none, wb, wc, wd, we, wf, wj, wk"],
    );
    check_refused(
        &[s, "--excitation", "bump", "--oversample", "0"],
        &["--oversample", "0", "auto", "64"],
    );
    check_refused(
        &[s, "--excitation", "bump", "--oversample", "two"],
        &["--oversample", "two"],
    );
    check_refused(
        &[s, "--excitation", "bump", "--weighting-method", "fft"],
        &["--weighting-method", "fft", "--weighting"],
    );
    check_refused(
        &[
            s,
            "--excitation",
            "bump",
            "--weighting",
            "wk",
            "--weighting-method",
            "iir",
        ],
        &["iir"],
    );
    check_refused(
        &[
            "crosscheck",
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--weighting",
            "iso",
        ],
        &["--weighting", "iso", "wk"],
    );
}

#[test]
fn weighted_crosscheck_on_the_600_s_class_e_road_within_3_percent() {
    // Issue 4: the weighted time-domain RMS of a 600 s class E road at 80 km/h within 3 % of the
    // weighted spectral RMS for every DOF, with either remedy of the 200 Hz Nyquist problem.
    let base = [
        "crosscheck",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--duration",
        "600",
        "--weighting",
        "wk",
        "--format",
        "json",
    ];
    let spectral = json(&[
        "spectral",
        "--road-class",
        "E",
        "--weighting",
        "wk",
        "--format",
        "json",
    ]);
    for (extra, bound) in [(&[][..], 0.005), (&["--weighting-method", "fft"][..], 0.02)] {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        let (v, stderr) = json_and_stderr(&a);
        assert!(stderr.is_empty(), "{stderr}");
        assert_eq!(v["weighting"], "wk");
        for d in DOFS {
            let e = &v["dofs"][d];
            let (s, t, r) = (
                f(&e["spectral_rms"]),
                f(&e["time_rms"]),
                f(&e["relative_difference"]),
            );
            // The same weighted spectral RMS as `ride spectral --weighting wk`.
            let sp = f(&spectral["rms_acceleration_m_s2"][d]);
            assert!((s / sp - 1.0).abs() < 1e-7, "{d}: {s} vs spectral {sp}");
            assert!((r - (t - s) / s).abs() < 1e-12);
            assert!(r.abs() < 0.03 && r.abs() < bound, "{extra:?} {d}: {r}");
        }
        // Above the seat base the time RMS is the prediction from H, W and the holds.
        for d in ["h", "ut", "lt", "tp", "st"] {
            let p = f(&v["dofs"][d]["relative_difference_to_prediction"]);
            assert!(p.abs() < 1e-6, "{extra:?} {d}: {p}");
        }
        let sp = &v["seat_percent"];
        assert!((f(&sp["time"]) / f(&sp["spectral"]) - 1.0).abs() < 0.02);
        assert_eq!(v["comfort"]["time"]["label"], "extremely uncomfortable");
        assert_eq!(
            v["comfort"]["spectral"]["label"],
            spectral["comfort"]["label"]
        );
    }
    // Without a remedy the filter at 200 Hz warns and loses > 3 % on the unsprung mass.
    let mut a = base.to_vec();
    a.extend_from_slice(&["--oversample", "1"]);
    let (v, stderr) = json_and_stderr(&a);
    assert!(stderr.starts_with("warning: weighting wk"), "{stderr}");
    assert!(f(&v["dofs"]["u"]["relative_difference"]) < -0.03);
}

// Issue 11: the time domain warns when the sampling rate does not resolve the model or the
// obstacle, says which rate would, and the cross-check reports it.

/// Runs `args` (JSON output) and checks that the JSON `warnings` are the `warning:` lines of
/// stderr; returns the JSON and the resolution warnings.
fn warned(args: &[&str]) -> (Value, Vec<String>) {
    let (v, stderr) = json_and_stderr(args);
    let json: Vec<String> = v["warnings"]
        .as_array()
        .expect("a warnings array")
        .iter()
        .map(|w| w.as_str().expect("text").to_string())
        .collect();
    let said: Vec<String> = stderr
        .lines()
        .map(|l| l.strip_prefix("warning: ").expect("a warning").to_string())
        .collect();
    assert_eq!(json, said, "ride {args:?}");
    let resolution = json
        .into_iter()
        .filter(|w| w.starts_with("resolution: "))
        .collect();
    (v, resolution)
}

/// The flags a resolution warning suggests: `--fs N` and, beyond 10⁶ Hz, `--oversample K`.
fn suggested(warning: &str) -> Vec<String> {
    let use_at = warning.rfind("use --fs ").expect("a suggested --fs") + 4;
    let words: Vec<&str> = warning[use_at..].split_whitespace().collect();
    let mut v = vec!["--fs".to_string(), words[1].to_string()];
    if words.get(2) == Some(&"with") {
        v.extend(["--oversample".to_string(), words[4].to_string()]);
    }
    v
}

/// The suggestion of the warning that needs the highest rate.
fn strictest(warnings: &[String]) -> Vec<String> {
    let rate = |s: &[String]| {
        let fs: f64 = s[1].parse().unwrap();
        fs * s.get(3).map_or(1.0, |k| k.parse::<f64>().unwrap())
    };
    warnings
        .iter()
        .map(|w| suggested(w))
        .max_by(|a, b| rate(a).total_cmp(&rate(b)))
        .expect("a warning")
}

fn with(base: &[&str], extra: &[String]) -> Vec<String> {
    base.iter()
        .map(|s| s.to_string())
        .chain(extra.iter().cloned())
        .collect()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn issue_11_a_road_damper_the_rate_does_not_resolve_warns_and_the_suggested_rate_agrees() {
    // c_u = 1000 (c/m = 37 1/s) is -21 % at 200 Hz; c_u = 1e6 gives 68 times the spectral RMS.
    for (c_u, duration, below) in [("c_u=1000", "120", -0.15), ("c_u=1e6", "20", 10.0)] {
        let base = [
            "crosscheck",
            "--preset",
            "quarter-car",
            "--set",
            c_u,
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--duration",
            duration,
            "--format",
            "json",
        ];
        let (v, warnings) = warned(&base);
        let u = f(&v["dofs"]["u"]["relative_difference"]);
        assert!(
            if below < 0.0 { u < below } else { u > below },
            "{c_u}: {u}"
        );
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with("resolution: u: its road damper feeds c/m = ")),
            "{c_u}: {warnings:?}"
        );
        let r = &v["resolution"];
        assert!(r["findings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["kind"] == "velocity_feed_through" && f["dof"] == "u"));
        // The sampled prediction explains the difference: the time domain computes its samples
        // exactly; what it misses is the sampling.
        let s = &r["sampled"]["u"];
        assert!((f(&s["sampling_error"]) - u).abs() < 1e-3 * u.abs().max(1.0));
        assert!(f(&s["time_vs_prediction"]).abs() < 1e-9, "{s}");
        // At the suggested rate nothing is left to warn about, and both domains agree.
        let again = with(&base, &strictest(&warnings));
        let (v, warnings) = warned(&strs(&again));
        assert!(warnings.is_empty(), "{again:?}: {warnings:?}");
        assert_eq!(v["resolution"]["findings"], serde_json::json!([]));
        for d in ["s", "u"] {
            let r = f(&v["dofs"][d]["relative_difference"]);
            assert!(r.abs() < 0.02, "{again:?} {d}: {r}");
        }
    }
}

#[test]
fn issue_11_simulate_warns_for_a_fast_road_damper_and_converges_at_the_suggested_rate() {
    // The bump's kinks off the sample grid, so that the simulation rate matters at 1 MHz too.
    let base = [
        "simulate",
        "--preset",
        "quarter-car",
        "--set",
        "c_u=1e6",
        "--excitation",
        "bump",
        "--delay",
        "0.50000037",
        "--format",
        "json",
    ];
    let (at_200, warnings) = warned(&base);
    assert!(
        warnings.iter().any(|w| w.contains("c/m = 37037 1/s")),
        "{warnings:?}"
    );
    let fix = strictest(&warnings);
    assert_eq!(fix, ["--fs", "1000000", "--oversample", "2"]);
    let (v, warnings) = warned(&strs(&with(&base, &fix)));
    assert!(warnings.is_empty(), "{warnings:?}");
    let reference = json(&strs(&with(
        &base,
        &["--fs", "1000000", "--oversample", "16"].map(String::from),
    )));
    let rms = |v: &Value| f(&v["rms_acceleration_m_s2"]["u"]);
    assert!(rms(&at_200) > 5.0 * rms(&reference), "{}", rms(&at_200));
    assert!(
        (rms(&v) / rms(&reference) - 1.0).abs() < 0.02,
        "{} vs {}",
        rms(&v),
        rms(&reference)
    );
}

#[test]
fn issue_11_a_light_mass_on_a_1e10_road_damper_cannot_be_resolved_in_the_time_domain() {
    for command in [
        &[
            "crosscheck",
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--duration",
            "20",
        ][..],
        &["simulate", "--excitation", "bump"][..],
    ] {
        let mut a = command.to_vec();
        a.extend([
            "--preset",
            "quarter-car",
            "--set",
            "m_u=1",
            "--set",
            "c_u=1e10",
            "--format",
            "json",
        ]);
        let (_, warnings) = warned(&a);
        assert!(
            warnings
                .iter()
                .any(|w| w.contains("the time domain cannot resolve this model")),
            "{a:?}: {warnings:?}"
        );
    }
}

#[test]
fn issue_11_an_obstacle_shorter_than_a_sample_warns_and_the_suggested_rate_makes_it_independent_of_the_delay(
) {
    let at = |delay: &str, fs: &[String]| {
        let a = with(
            &[
                "simulate",
                "--excitation",
                "bump",
                "--length",
                "0.001",
                "--ramp",
                "0",
                "--duration",
                "2",
                "--delay",
                delay,
                "--format",
                "json",
            ],
            fs,
        );
        let (v, warnings) = warned(&strs(&a));
        (f(&v["max_acceleration_m_s2"]["h"]), warnings)
    };
    // At 200 Hz the 0.12 ms bump falls between samples or on one: 0 or 0.10.
    let (a, warnings) = at("0.5", &[]);
    let (b, _) = at("0.5025", &[]);
    assert!(a > 0.05 && b == 0.0, "{a} {b}");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("0.0240 samples"), "{}", warnings[0]);
    let fix = suggested(&warnings[0]);
    assert_eq!(fix, ["--fs", "16667"]);
    let (a, warnings) = at("0.5", &fix);
    assert!(warnings.is_empty(), "{warnings:?}");
    let (b, _) = at("0.5025", &fix);
    let (fine, _) = at("0.5025", &["--fs", "200000"].map(String::from));
    assert!((a / b - 1.0).abs() < 1e-6, "{a} {b}");
    assert!((a / fine - 1.0).abs() < 0.01, "{a} {fine}");
}

#[test]
fn issue_11_the_paper_model_at_200_hz_does_not_warn() {
    for exc in [
        &["--excitation", "bump"][..],
        &["--excitation", "pothole"][..],
        &["--excitation", "halfsine"][..],
        &["--excitation", "sine", "--duration", "5"][..],
        &[
            "--excitation",
            "road",
            "--road-class",
            "E",
            "--duration",
            "30",
        ][..],
    ] {
        let mut a = vec!["simulate", "--format", "json"];
        a.extend_from_slice(exc);
        let (v, stderr) = json_and_stderr(&a);
        assert!(stderr.is_empty(), "{a:?}: {stderr}");
        assert_eq!(v["warnings"], serde_json::json!([]));
    }
    let (v, stderr) = json_and_stderr(&[
        "crosscheck",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--duration",
        "120",
        "--format",
        "json",
    ]);
    assert!(stderr.is_empty(), "{stderr}");
    assert_eq!(v["warnings"], serde_json::json!([]));
    let r = &v["resolution"];
    assert_eq!(r["findings"], serde_json::json!([]));
    assert_eq!(r["required_fs_hz"], Value::Null);
    assert_eq!(f(&r["fs_within_tolerance_hz"]), 200.0);
    for d in DOFS {
        let s = &r["sampled"][d];
        // The prediction with the hold's images is exact, u included (the hold-only prediction
        // of "dofs" misses u by 3.8 %).
        assert!(f(&s["time_vs_prediction"]).abs() < 1e-10, "{d}: {s}");
        let diff = f(&v["dofs"][d]["relative_difference"]);
        assert!((f(&s["sampling_error"]) - diff).abs() < 1e-4, "{d}");
    }
}

#[test]
fn simulate_peaks_exact_reports_the_peaks_between_samples_beside_the_sampled_ones() {
    // The bump at 200 Hz: every exact maximum is at least the sampled one (up to rounding), every
    // exact minimum at most; the shortfall is 100·(1 − sampled peak |a| / exact peak |a|); the
    // head's time lies inside the record. Without --peaks exact the key is absent.
    let base = ["simulate", "--excitation", "bump", "--format", "json"];
    let sampled = json(&base);
    assert!(sampled.get("peaks_between_samples").is_none());
    let mut args = base.to_vec();
    args.extend(["--peaks", "exact"]);
    let v = json(&args);
    let p = &v["peaks_between_samples"];
    assert!(p["refined_segments"].as_u64().unwrap() > 0);
    for dof in ["h", "ut", "lt", "tp", "st", "cf", "s", "u"] {
        let f = |o: &Value, k: &str| o[k][dof].as_f64().unwrap();
        let (smax, smin) = (
            f(&v, "max_acceleration_m_s2"),
            f(&v, "min_acceleration_m_s2"),
        );
        let (emax, emin) = (f(p, "max_acceleration_m_s2"), f(p, "min_acceleration_m_s2"));
        let scale = emax.abs().max(emin.abs());
        assert!(
            emax >= smax - 1e-12 * scale && emin <= smin + 1e-12 * scale,
            "{dof}"
        );
        let short = 100.0 * (1.0 - smax.abs().max(smin.abs()) / scale);
        assert!(
            (f(p, "sampled_peak_shortfall_percent") - short).abs() < 1e-12,
            "{dof}"
        );
        let t = f(p, "time_of_max_s");
        assert!((0.0..=5.0).contains(&t), "{dof}: {t}");
        assert_eq!(
            f(&sampled, "max_acceleration_m_s2"),
            smax,
            "{dof}: the sampled max unchanged"
        );
    }
    let h = p["max_acceleration_m_s2"]["h"].as_f64().unwrap();
    assert!(h > v["max_acceleration_m_s2"]["h"].as_f64().unwrap() * 1.001);
    check_refused(
        &[
            "sobol",
            "--params",
            "m_h",
            "--spread",
            "0.1",
            "--samples",
            "8",
            "--quiet",
            "simulate",
            "--excitation",
            "bump",
            "--peaks",
            "exact",
        ],
        &["--peaks exact", "sampled"],
    );
}

/// Issue 16 point 3: a comfort label carries its validity. A steady sine (30 whole periods after
/// 20 s of settling) has the closed-form crest factor √2, MTVV/a_w = 1 and VDV/(a_w·T^¼) =
/// (3/8)^¼·√2 (∫sin⁴ = 3T/8), so the basic method suffices; the bump's MTVV/a_w and VDV ratio
/// exceed 1.5 and 1.75, so its label is flagged in the JSON and the table.
#[test]
fn comfort_labels_carry_their_validity() {
    let sine = json(&[
        "simulate",
        "--excitation",
        "sine",
        "--amplitude",
        "0.005",
        "--frequency-hz",
        "1.5",
        "--speed-kmh",
        "80",
        "--duration",
        "40",
        "--settle",
        "20",
        "--weighting",
        "wk",
        "--format",
        "json",
    ]);
    let c = &sine["comfort"];
    let get = |k: &str| c[k].as_f64().unwrap_or_else(|| panic!("{k}: {c}"));
    assert!((get("crest_factor") / SQRT_2 - 1.0).abs() < 1e-4, "{c}");
    assert!((get("mtvv_ratio") - 1.0).abs() < 1e-9, "{c}");
    let vdv = 0.375f64.powf(0.25) * SQRT_2;
    assert!((get("vdv_ratio") / vdv - 1.0).abs() < 1e-6, "{c}");
    assert_eq!(c["basic_method_sufficient"], true);
    assert!(c.get("insufficiency").is_none(), "{c}");

    let args = [
        "simulate",
        "--excitation",
        "bump",
        "--speed-kmh",
        "30",
        "--weighting",
        "wk",
    ];
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json"]);
    let bump = json(&with_json);
    let c = &bump["comfort"];
    assert_eq!(c["basic_method_sufficient"], false, "{c}");
    // The ratios from the report's own weighted metrics at st.
    let a_w = bump["weighted_rms_m_s2"]["st"].as_f64().unwrap();
    let mtvv = bump["mtvv_m_s2"]["st"].as_f64().unwrap();
    assert!((c["mtvv_ratio"].as_f64().unwrap() - mtvv / a_w).abs() < 1e-12);
    let reasons: Vec<&str> = c["insufficiency"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(
        reasons.iter().any(|r| r.starts_with("MTVV/a_w")),
        "{reasons:?}"
    );
    let table = common::check(&args);
    let line = table.lines().find(|l| l.starts_with("comfort")).unwrap();
    assert!(
        line.contains("not uncomfortable [basic method not sufficient: use VDV/MTVV: MTVV/a_w"),
        "{line}"
    );
    let spectral = common::check(&["spectral"]);
    assert!(
        spectral
            .contains("(from a PSD: a stationary Gaussian road, where the basic method suffices)"),
        "{spectral}"
    );
}

/// Issue 16 point 3: the cross-check's time-side comfort carries the validity ratios of the
/// weighted record, as `ride simulate`'s does. Measured from rest (`--settle 0`) the cross-check's
/// period is `simulate`'s record of the same road, so both labels agree bit for bit.
#[test]
fn crosscheck_time_comfort_is_simulates_comfort_of_the_same_record() {
    let road = ["--road-class", "D", "--speed-kmh", "60", "--duration", "30"];
    let tail = ["--weighting", "wk", "--format", "json"];
    let mut a = vec!["crosscheck", "--settle", "0"];
    a.extend(road.iter().chain(&tail));
    let mut b = vec!["simulate", "--excitation", "road"];
    b.extend(road.iter().chain(&tail));
    let (xc, sim) = (json(&a), json(&b));
    let (t, s) = (&xc["comfort"]["time"], &sim["comfort"]);
    for key in ["value_m_s2", "crest_factor", "mtvv_ratio", "vdv_ratio"] {
        assert!(t[key].is_f64(), "{key}: {t}");
        assert_eq!(t[key], s[key], "{key}");
    }
    // The start from rest rings the seat: MTVV/a_w 1.65 > 1.5, and both say so.
    assert_eq!(t["basic_method_sufficient"], false);
    assert_eq!(t["insufficiency"], s["insufficiency"]);
    // The spectral side is a stationary Gaussian road: no ratios.
    assert!(xc["comfort"]["spectral"].get("crest_factor").is_none());
    // The table flags the label as simulate's does.
    a.truncate(a.len() - 2);
    let table = common::check(&a);
    assert!(
        table.contains("comfort, time (ISO 2631-1 Annex C, wk-weighted RMS at st")
            && table.contains("[basic method not sufficient: use VDV/MTVV: MTVV/a_w 1.655 > 1.5]"),
        "{table}"
    );
}

/// The ratios of a sine: a road band holding one harmonic (2 Hz, 10 s) makes the weighted
/// steady state a pure sine, whose crest factor is √2 (the samples at 200 Hz reach the peak to
/// within `1 − cos(π·2/200)` = 4.9e-4), MTVV/a_w 1 (the 1 s window holds whole periods) and
/// VDV/(a_w·T^¼) = (3/8)^¼·√2 (the samples' mean of sin⁴ over whole periods is exactly 3/8).
#[test]
fn crosscheck_comfort_ratios_of_a_single_harmonic_are_a_sines() {
    let v = json(&[
        "crosscheck",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--duration",
        "10",
        "--band",
        "1.97,2.03",
        "--weighting",
        "wk",
        "--format",
        "json",
    ]);
    assert_eq!(v["harmonics"], 1);
    let t = &v["comfort"]["time"];
    let crest = f(&t["crest_factor"]);
    let sampled = (std::f64::consts::PI * 2.0 / 200.0).cos();
    assert!(
        crest <= SQRT_2 * (1.0 + 1e-9) && crest >= SQRT_2 * sampled,
        "{crest}"
    );
    // The transient from rest is below 1e-9 of its size after the warm-up.
    assert!((f(&t["mtvv_ratio"]) - 1.0).abs() < 1e-8, "{t}");
    let vdv = (3.0f64 / 8.0).powf(0.25) * SQRT_2;
    assert!((f(&t["vdv_ratio"]) / vdv - 1.0).abs() < 1e-8, "{t}");
    assert_eq!(t["basic_method_sufficient"], true);
    assert!(t.get("insufficiency").is_none());
}
