//! End-to-end tests of `ride simulate` and `ride crosscheck` (issue 3's CLI contract).
use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn ride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ride"))
        .args(args)
        .output()
        .expect("run ride")
}

fn json(args: &[&str]) -> Value {
    let out = ride(args);
    assert!(
        out.status.success(),
        "ride {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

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
        "time_s,road_m,acc_h,acc_ut,acc_lt,acc_tp,acc_st,acc_cf,acc_s,acc_u"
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
