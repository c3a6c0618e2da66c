//! `ride paper`: the whole study in one command. The tables are checked against the individual
//! commands (an independent path through the CLI), the files against the contract.
mod common;

use std::path::PathBuf;

fn ride(args: &[&str]) -> (i32, String, String) {
    let r = common::ride(args);
    (r.code, r.stdout, r.stderr)
}

fn csv(path: &PathBuf) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    (
        header,
        lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect(),
    )
}

#[test]
fn paper_writes_the_whole_report_and_its_tables_match_the_commands() {
    let dir = std::env::temp_dir().join(format!("ride-paper-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (code, _, err) = ride(&[
        "paper",
        "--out",
        d,
        "--quiet",
        "--crosscheck-duration",
        "120",
        "--sobol-samples",
        "64",
    ]);
    assert_eq!(code, 0, "{err}");
    for t in ["table3", "table4", "table6", "table7"] {
        let (h, rows) = csv(&dir.join(format!("{t}.csv")));
        for col in [
            "excitation",
            "metric",
            "parameter",
            "paper",
            "ride",
            "relative_difference",
        ] {
            assert!(h.contains(&col.to_string()), "{t}: {col}");
        }
        assert!(!rows.is_empty());
        for r in &rows {
            for cell in r {
                assert!(
                    !cell.eq_ignore_ascii_case("nan") && !cell.contains("inf"),
                    "{t}: {r:?}"
                );
            }
        }
    }
    // Table 3 against the individual commands.
    let (_, t3) = csv(&dir.join("table3.csv"));
    let ride_value =
        |exc: &str| -> f64 { t3.iter().find(|r| r[0] == exc).unwrap()[4].parse().unwrap() };
    let (_, bump, _) = ride(&[
        "simulate",
        "--excitation",
        "bump",
        "--speed-kmh",
        "30",
        "--ramp",
        "0.1",
        "--duration",
        "5",
        "--format",
        "json",
    ]);
    let bump: serde_json::Value = serde_json::from_str(&bump).unwrap();
    assert_eq!(
        ride_value("bump"),
        bump["max_acceleration_m_s2"]["h"].as_f64().unwrap()
    );
    let (_, spec, _) = ride(&[
        "spectral",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--format",
        "json",
    ]);
    let spec: serde_json::Value = serde_json::from_str(&spec).unwrap();
    assert_eq!(
        ride_value("grade_e"),
        spec["rms_acceleration_m_s2"]["h"].as_f64().unwrap()
    );
    // Table 7 ranges are max - min of the sweep files.
    let (_, sweep) = csv(&dir.join("sweeps/pothole_k_tp.csv"));
    assert_eq!(sweep.len(), 21);
    let (h, _) = csv(&dir.join("sweeps/pothole_k_tp.csv"));
    let col = h.iter().position(|c| c == "max_h").unwrap();
    let ys: Vec<f64> = sweep.iter().map(|r| r[col].parse().unwrap()).collect();
    let range = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - ys.iter().copied().fold(f64::INFINITY, f64::min);
    let (_, t7) = csv(&dir.join("table7.csv"));
    let row = t7
        .iter()
        .find(|r| r[0] == "pothole" && r[2] == "k_tp")
        .unwrap();
    assert!((row[4].parse::<f64>().unwrap() - range).abs() <= 1e-15 * range.max(1.0));
    // 12 sweeps for each of the four excitations, plots, and the report in both forms.
    for exc in ["bump", "pothole", "periodic", "grade_e"] {
        for p in [
            "m_h", "m_ut", "m_lt", "m_tp", "k_h", "k_ut", "k_lt", "k_tp", "c_h", "c_ut", "c_lt",
            "c_tp",
        ] {
            assert!(
                dir.join(format!("sweeps/{exc}_{p}.csv")).exists(),
                "{exc} {p}"
            );
        }
    }
    for plot in [
        "transmissibility",
        "road_psd",
        "bump_time",
        "pothole_time",
        "fig14_ratios_single",
        "fig15_ratios_periodic",
        "sobol",
        "crosscheck",
        "crosscheck_psd",
        "seat_stht_region",
        "ramp",
    ] {
        let s = std::fs::read_to_string(dir.join(format!("plots/{plot}.svg"))).unwrap();
        assert!(
            s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
            "{plot}"
        );
    }
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for section in [
        "Eq. (4) erratum",
        "sine frequency",
        "ramp",
        "damping sweep",
        "masses outside",
        "Grade E",
        "SEAT and STHT: what any input could give",
        "Sobol",
        "ISO 2631-1",
        "The suspension design triangle",
        "apparent mass and seat-to-head transmissibility",
        "The model against a recording",
    ] {
        assert!(report.contains(section), "report lacks {section}");
    }
    // Issue 14: the example recording against the model. It was made from this model on this
    // road: the same-road prediction agrees to the recording's four decimals; the PSD's to the
    // spread of one 55 s record.
    let csv = std::fs::read_to_string(dir.join("recording.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "quantity,recording,model_same_road,model_psd"
    );
    let mut quantities = Vec::new();
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let (measured, same): (f64, f64) = (cells[1].parse().unwrap(), cells[2].parse().unwrap());
        assert!((same - measured).abs() <= 1e-6 * measured, "{line}");
        if let Ok(psd) = cells[3].parse::<f64>() {
            assert!((psd - measured).abs() <= 0.05 * measured, "{line}");
        }
        quantities.push(cells[0].to_string());
    }
    assert_eq!(
        quantities,
        [
            "a_w_seat_m_s2",
            "a_w_floor_m_s2",
            "seat_percent",
            "vdv_seat_m_s1_75",
            "mtvv_seat_m_s2"
        ]
    );
    assert!(
        report.contains("agrees to the logger's rounding"),
        "the same-road agreement is not stated"
    );
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("<svg") && !html.contains("[missing figure"));
    design_triangle_matches_the_commands(&dir, &report);
    assert!(html.contains("The model against a recording"));
    assert!(html.contains("recording.csv"));
    identify_matches_the_commands(&dir, &report);
    vehicle_section_matches_spectral(&dir, &report);
    // A second run replaces the directory and leaves no temporary directory behind.
    let (code, _, err) = ride(&[
        "paper",
        "--out",
        d,
        "--quiet",
        "--crosscheck-duration",
        "60",
        "--sobol-samples",
        "32",
    ]);
    assert_eq!(code, 0, "{err}");
    let parent = dir.parent().unwrap();
    let stray = std::fs::read_dir(parent)
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| {
            let n = e.file_name().to_string_lossy().to_string();
            n.starts_with(&format!(".{}.", dir.file_name().unwrap().to_string_lossy()))
        });
    assert!(!stray, "temporary directories left behind");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn paper_refuses_bad_defaults() {
    for (args, want) in [
        (vec!["paper", "--ramp", "0.3"], "--ramp 0.3"),
        (
            vec!["paper", "--sine-frequency-hz", "0"],
            "--sine-frequency-hz 0",
        ),
        (vec!["paper", "--road-band", "5,1"], "--band 5,1"),
        (
            vec!["paper", "--preset", "quarter-car"],
            "--preset quarter-car",
        ),
    ] {
        let (code, _, err) = ride(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.lines().next().unwrap_or("").contains(want),
            "{args:?}: {err}"
        );
    }
}

/// The design-triangle section (issue 13 point 4) against `ride spectral` with the three
/// responses (the nominal rows and the 0.5× and 2× rows of every parameter, re-evaluated with
/// `--set`), and the driver's curves against `ride biodynamics` (the CSV byte for byte, the peaks
/// in the report as its JSON gives them).
fn design_triangle_matches_the_commands(dir: &std::path::Path, report: &str) {
    let (h, rows) = csv(&dir.join("triangle/design_triangle.csv"));
    assert_eq!(
        h,
        [
            "parameter",
            "unit",
            "value",
            "relative_value",
            "seat_wk_rms_m_s2",
            "working_space_rms_m",
            "tire_load_rms_n"
        ]
    );
    assert_eq!(rows.len(), 4 * 21);
    let spectral = |set: Option<String>| -> [f64; 3] {
        let mut args = vec![
            "spectral",
            "--weighting",
            "wk",
            "--response",
            "acc:st",
            "--response",
            "rel:s:u",
            "--response",
            "force:k_u+c_u",
            "--format",
            "json",
        ];
        if let Some(s) = &set {
            args.extend(["--set", s.as_str()]);
        }
        let j = common::json(&args);
        let r = &j["responses"];
        ["acc_st", "rel_s_u", "force_k_u_c_u"].map(|k| r[k]["rms"].as_f64().unwrap())
    };
    let nominal = spectral(None);
    let mut checked = 0;
    for row in &rows {
        let relative: f64 = row[3].parse().unwrap();
        let got: Vec<f64> = row[4..7].iter().map(|c| c.parse().unwrap()).collect();
        let want = if relative == 1.0 {
            nominal
        } else if relative == 0.5 || relative == 2.0 {
            spectral(Some(format!("{}={}", row[0], row[2])))
        } else {
            continue;
        };
        for (g, w) in got.iter().zip(want) {
            assert!(((g - w) / w).abs() <= 1e-12, "{row:?}: {g} vs {w}");
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        4 * 3,
        "nominal, 0.5x and 2x rows of every parameter"
    );
    let bio = common::check(&["biodynamics"]);
    let written = std::fs::read_to_string(dir.join("driver/biodynamics.csv")).unwrap();
    assert_eq!(
        written, bio,
        "driver/biodynamics.csv is ride biodynamics' output"
    );
    let j = common::json(&["biodynamics", "--format", "json"]);
    let peak = &j["apparent_mass_peak"];
    let f = peak["frequency_hz"].as_f64().unwrap();
    let m = peak["magnitude_kg"].as_f64().unwrap();
    let line = format!("| apparent mass | {f:.4} | {m:.4} kg");
    assert!(report.contains(&line), "report lacks {line}");
    for svg in [
        "triangle_tradeoff",
        "triangle_k_s",
        "triangle_c_cf",
        "driver_biodynamics",
    ] {
        let text = std::fs::read_to_string(dir.join(format!("plots/{svg}.svg"))).unwrap();
        assert!(text.starts_with("<svg") && text.contains("</svg>"), "{svg}");
        assert!(
            report.contains(&format!("plots/{svg}.svg")),
            "{svg} not in the report"
        );
    }
}

/// With a model other than the one that made the example recording, the report does not claim
/// the same-road agreement: it names the difference as the model's.
#[test]
fn paper_on_another_model_says_the_recording_is_not_its_own() {
    let dir = std::env::temp_dir().join(format!("ride-paper-set-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (code, _, err) = ride(&[
        "paper",
        "--out",
        d,
        "--quiet",
        "--crosscheck-duration",
        "60",
        "--sobol-samples",
        "64",
        "--set",
        "k_s=40000",
    ]);
    assert_eq!(code, 0, "{err}");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(!report.contains("agrees to the logger's rounding"));
    assert!(
        report.contains("is not the one that made the recording"),
        "{}",
        &report[report.find("against a recording").unwrap_or(0)..]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The identifiability and seat-optimum section (issue 19 point 3) against `ride fit` on the
/// target CSVs the report writes (a one-parameter fit, a set on the noisy target, the set with the
/// second minimum on the exact one: estimates, intervals and cost to 1e-9 relative), and against
/// `ride spectral` (the paper seat, 1e-12) and `ride optimise` (the optimum and its multiplier,
/// 1e-9).
fn identify_matches_the_commands(dir: &std::path::Path, report: &str) {
    assert!(report.contains("### Identifiability of the driver from its apparent mass"));
    assert!(report.contains("plots/identify_apparent_mass.svg"));
    let close = |g: f64, w: f64, tol: f64, what: &str| {
        assert!(
            (g - w).abs() <= tol * w.abs().max(1e-300),
            "{what}: {g} vs {w}"
        );
    };
    let (h, rows) = csv(&dir.join("identify/fits.csv"));
    assert_eq!(
        h[..7],
        [
            "case",
            "target",
            "parameter",
            "unit",
            "truth",
            "initial",
            "estimate"
        ]
    );
    for case in ["k_tp", "tp", "tp_mut_cut", "tp_ut_from_away_exact"] {
        let mine: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == case).collect();
        assert!(!mine.is_empty(), "{case}");
        let target = dir.join(format!(
            "identify/apparent_mass_{}.csv",
            if mine[0][1] == "exact" {
                "exact"
            } else {
                "target"
            }
        ));
        let params: Vec<&str> = mine.iter().map(|r| r[2].as_str()).collect();
        let joined = params.join(",");
        let sets: Vec<String> = mine.iter().map(|r| format!("{}={}", r[2], r[5])).collect();
        let mut args = vec![
            "fit",
            "--params",
            &joined,
            "--target",
            target.to_str().unwrap(),
            "--quantity",
            "apparent-mass",
            "--format",
            "json",
        ];
        for s in &sets {
            args.extend(["--set", s.as_str()]);
        }
        let j = common::json(&args);
        for r in &mine {
            let p = &j["parameters"][r[2].as_str()];
            let num = |c: &str| c.parse::<f64>().unwrap();
            close(
                num(&r[6]),
                p["value"].as_f64().unwrap(),
                1e-9,
                &format!("{case} {}", r[2]),
            );
            let ci = p["ci95"].as_array().unwrap();
            close(num(&r[8]), ci[0].as_f64().unwrap(), 1e-9, "ci95 lo");
            close(num(&r[9]), ci[1].as_f64().unwrap(), 1e-9, "ci95 hi");
            close(num(&r[11]), j["cost"].as_f64().unwrap(), 1e-9, "cost");
        }
    }
    let (h, rows) = csv(&dir.join("identify/seat_optimum.csv"));
    let col = |name: &str| -> f64 {
        rows[0][h
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("{name}"))]
        .parse()
        .unwrap()
    };
    let j = common::json(&[
        "spectral",
        "--weighting",
        "wk",
        "--response",
        "rel:cf:s",
        "--band",
        "full",
        "--format",
        "json",
    ]);
    close(
        col("seat_wk_rms_paper_m_s2"),
        j["rms_acceleration_m_s2"]["st"].as_f64().unwrap(),
        1e-12,
        "paper Wk",
    );
    close(
        col("travel_rms_paper_m"),
        j["responses"]["rel_cf_s"]["rms"].as_f64().unwrap(),
        1e-12,
        "paper travel",
    );
    // The paper seat over ISO 2631-1's band, stated beside the full band's.
    let j = common::json(&[
        "spectral",
        "--weighting",
        "wk",
        "--response",
        "rel:cf:s",
        "--format",
        "json",
    ]);
    close(
        col("seat_wk_rms_paper_0.5_80hz_m_s2"),
        j["rms_acceleration_m_s2"]["st"].as_f64().unwrap(),
        1e-12,
        "paper Wk, 0.5-80 Hz",
    );
    close(
        col("travel_rms_paper_0.5_80hz_m"),
        j["responses"]["rel_cf_s"]["rms"].as_f64().unwrap(),
        1e-12,
        "paper travel, 0.5-80 Hz",
    );
    let (k, c) = (col("k_cf_paper_n_m"), col("c_cf_paper_n_s_m"));
    let limit = format!(
        "rms_rel_cf_s<={}",
        rows[0][h.iter().position(|c| c == "travel_limit_m").unwrap()]
    );
    let (bk, bc) = (
        format!("k_cf={},{}", 0.5 * k, 2.0 * k),
        format!("c_cf={},{}", 0.5 * c, 2.0 * c),
    );
    let j = common::json(&[
        "optimise",
        "--params",
        "k_cf,c_cf",
        "--bounds",
        &bk,
        "--bounds",
        &bc,
        "--objective",
        "rms_st",
        "--weighting",
        "wk",
        "--constraint",
        &limit,
        "--band",
        "full",
        "--starts",
        "0",
        "--format",
        "json",
    ]);
    close(
        col("seat_wk_rms_optimal_m_s2"),
        j["objective"]["value"].as_f64().unwrap(),
        1e-9,
        "optimal Wk",
    );
    close(
        col("k_cf_optimal_n_m"),
        j["parameters"]["k_cf"]["value"].as_f64().unwrap(),
        1e-9,
        "k_cf",
    );
    close(
        col("c_cf_optimal_n_s_m"),
        j["parameters"]["c_cf"]["value"].as_f64().unwrap(),
        1e-9,
        "c_cf",
    );
    let con = &j["constraints"][0];
    close(
        col("travel_rms_optimal_m"),
        con["value"].as_f64().unwrap(),
        1e-9,
        "optimal travel",
    );
    close(
        col("multiplier_m_s2_per_m"),
        con["multiplier"].as_f64().unwrap(),
        1e-9,
        "multiplier",
    );
    assert!(j["converged"].as_bool().unwrap());
}

/// The quarter-car vs half-car section (issue 18 point 5) against `ride spectral`: rows of
/// `vehicle/quarter_vs_half.csv` re-evaluated by the CLI (`--preset half-car-driver` for the half
/// car, the default model for the quarter car) at their speed, within 1e-12: head RMS, SEAT, STHT
/// and the seat's Wk RMS (the comfort value).
fn vehicle_section_matches_spectral(dir: &std::path::Path, report: &str) {
    let (h, rows) = csv(&dir.join("vehicle/quarter_vs_half.csv"));
    assert_eq!(
        h,
        [
            "model",
            "speed_kmh",
            "rms_h_m_s2",
            "seat",
            "stht",
            "seat_wk_rms_m_s2"
        ]
    );
    assert_eq!(rows.len(), 22);
    assert!(report.contains("### Quarter-car driver vs half-car driver at the same seat"));
    for file in ["plots/vehicle_speed.svg", "plots/vehicle_wheelbase_psd.svg"] {
        assert!(report.contains(file), "{file}");
        assert!(dir.join(file).is_file(), "{file}");
    }
    for r in rows
        .iter()
        .filter(|r| ["20", "60", "120"].contains(&r[1].as_str()))
    {
        let mut args = vec!["spectral", "--speed-kmh", &r[1], "--format", "json"];
        if r[0] == "half-car" {
            args.extend(["--preset", "half-car-driver"]);
        }
        let j = common::json(&args);
        let cli = [
            j["rms_acceleration_m_s2"]["h"].as_f64().unwrap(),
            j["seat"].as_f64().unwrap(),
            j["stht"].as_f64().unwrap(),
            j["comfort"]["value_m_s2"].as_f64().unwrap(),
        ];
        for (cell, c) in r[2..].iter().zip(cli) {
            let v: f64 = cell.parse().unwrap();
            assert!((v - c).abs() <= 1e-12 * c.abs(), "{r:?}: {v} vs {c}");
        }
    }
}
