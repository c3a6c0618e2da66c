//! Issue 18 at the CLI: the vehicle presets and files in every command that takes them, the
//! refusals of those that do not (exit 2, naming why), the track coherence and the wheelbase FRF.
mod common;
use common::{check, json, ride, rows, scratch};

#[test]
fn vehicle_presets_and_their_files_work_in_spectral_modes_and_check_model() {
    for p in ["half-car-driver", "full-car-driver"] {
        let file = format!("data/{p}.toml");
        let a = json(&["spectral", "--preset", p, "--format", "json"]);
        let b = json(&["spectral", "--model", &file, "--format", "json"]);
        assert_eq!(
            a["rms_acceleration_m_s2"], b["rms_acceleration_m_s2"],
            "{p}"
        );
        assert_eq!(a["converged"], true);
        assert!(a["seat"].as_f64().unwrap() > 0.0 && a["stht"].as_f64().unwrap() > 0.0);
        let modes = json(&["modes", "--preset", p, "--format", "json"]);
        let motions: Vec<&str> = modes["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["motion"].as_str().unwrap())
            .collect();
        assert!(
            motions.contains(&"car heave") && motions.contains(&"car pitch"),
            "{motions:?}"
        );
        assert_eq!(motions.contains(&"car roll"), p == "full-car-driver");
        check(&["check-model", &file]);
    }
}

#[test]
fn track_coherence_orders_the_roll_and_is_checked() {
    let roll = |c: &str| {
        json(&[
            "spectral",
            "--preset",
            "full-car-driver",
            "--track-coherence",
            c,
            "--format",
            "json",
        ])["rms_acceleration_m_s2"]["car.roll"]
            .as_f64()
            .unwrap()
    };
    let dir = scratch("coherence");
    let half = dir.join("half.csv");
    std::fs::write(&half, "n_cycles_per_m,coherence\n0.01,0.5\n10,0.5\n").unwrap();
    let (same, apart, mid) = (
        roll("identical"),
        roll("independent"),
        roll(half.to_str().unwrap()),
    );
    // The roll comes from the tracks' difference: the less coherent, the more roll.
    assert!(same < mid && mid < apart, "{same} {mid} {apart}");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "n_cycles_per_m,coherence\n0.1,1.5\n").unwrap();
    let r = ride(&[
        "spectral",
        "--preset",
        "full-car-driver",
        "--track-coherence",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr
            .contains("line 2: coherence 1.5: must be in [0, 1]"),
        "{}",
        r.stderr
    );
}

#[test]
fn single_input_commands_refuse_several_contacts_naming_why() {
    for args in [
        vec!["gradient", "--preset", "half-car-driver", "--band", "full"],
        vec!["frf", "--preset", "half-car-driver"],
        vec!["spectral", "--preset", "half-car-driver", "--band", "full"],
        vec!["frf", "--preset", "paper-8dof", "--speed-kmh", "80"],
    ] {
        let r = ride(&args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stdout.is_empty(), "{args:?}");
        let first = r.stderr.lines().next().unwrap_or("");
        assert!(
            first.contains("road contacts")
                || first.contains("road input")
                || first.contains("--speed-kmh"),
            "{args:?}: {first}"
        );
    }
}

/// `ride gradient` of a vehicle against central differences of `ride spectral --set` (the CLI is
/// the oracle: the multi-input quadrature at `--tol 1e-12`, steps of 1e-4 of the parameter): the
/// elasticities agree within 1e-6, for the body's mass and inertias, a tire, a suspension damper
/// and the seat, on identical and on partly coherent tracks.
#[test]
fn gradient_of_a_vehicle_is_the_central_difference_of_spectral() {
    let dir = scratch("vehicle-gradient");
    let table = dir.join("coherence.csv");
    std::fs::write(
        &table,
        "n_cycles_per_m,coherence\n0.05,0.9\n0.5,0.4\n5,0.05\n",
    )
    .unwrap();
    let table = table.to_str().unwrap();
    for (preset, coherence, params) in [
        (
            "half-car-driver",
            "identical",
            &["m_car", "I_pitch_car", "c_s_r", "k_cf"][..],
        ),
        (
            "full-car-driver",
            table,
            &["I_roll_car", "k_u_fl", "c_st"][..],
        ),
    ] {
        let common = ["--preset", preset, "--weighting", "wk", "--speed-kmh", "60"];
        let coh = ["--track-coherence", coherence, "--format", "json"];
        let g = json(&[&["gradient"][..], &common, &coh].concat());
        let rms = |set: &str| {
            let mut args = [&["spectral"][..], &common, &coh, &["--tol", "1e-12"]].concat();
            args.extend(["--set", set]);
            json(&args)["rms_acceleration_m_s2"].clone()
        };
        for p in params {
            let gp = &g["parameters"][p];
            let v = gp["value"].as_f64().unwrap();
            let h = 1e-4 * v;
            let (up, down) = (
                rms(&format!("{p}={}", v + h)),
                rms(&format!("{p}={}", v - h)),
            );
            for (dof, j) in g["rms_acceleration_m_s2"].as_object().unwrap() {
                let j = j.as_f64().unwrap();
                let fd = (up[dof].as_f64().unwrap() - down[dof].as_f64().unwrap()) / (2.0 * h);
                let d = gp[format!("d_rms_{dof}")].as_f64().unwrap();
                let e = (d - fd).abs() * v / j;
                assert!(e <= 1e-6, "{preset} {p} {dof}: {d:e} vs {fd:e}: {e:e}");
            }
        }
    }
}

/// The FRF at speed: the single-track transmissibility is the sum of the contacts' own ones with
/// their delays, `T = Σ H_i·e^{jωx_i/v}` (front at +1.35 m, rear at −1.35 m).
#[test]
fn frf_at_speed_is_the_delayed_sum_of_the_per_input_columns() {
    let out = check(&[
        "frf",
        "--preset",
        "half-car-driver",
        "--speed-kmh",
        "60",
        "--per-input",
        "--fmin",
        "0.5",
        "--fmax",
        "30",
        "--points",
        "40",
    ]);
    let header: Vec<&str> = out.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let v = 60.0 / 3.6;
    for row in rows(&out) {
        let w = 2.0 * std::f64::consts::PI * row[0];
        for dof in ["h", "car.z", "car.pitch"] {
            let c = |suffix: &str| {
                let (m, p) = (
                    row[col(&format!("{dof}{suffix}_mag"))],
                    row[col(&format!("{dof}{suffix}_phase_deg"))],
                );
                num_complex::Complex64::from_polar(m, p.to_radians())
            };
            let sum = c("_in1") * num_complex::Complex64::from_polar(1.0, w * 1.35 / v)
                + c("_in2") * num_complex::Complex64::from_polar(1.0, -w * 1.35 / v);
            assert!(
                (sum - c("")).norm() <= 1e-9 * c("").norm().max(1e-12),
                "{dof} at {} Hz",
                row[0]
            );
        }
    }
}

/// Issue 18 point 4 at the CLI: simulate and crosscheck take the vehicles; what they cannot do
/// with several inputs is refused naming the flag (exit 2).
#[test]
fn simulate_takes_vehicles_and_refuses_what_needs_one_input() {
    for p in ["half-car-driver", "full-car-driver"] {
        let j = json(&[
            "simulate",
            "--preset",
            p,
            "--excitation",
            "bump",
            "--format",
            "json",
        ]);
        let contacts = j["contacts"].as_array().unwrap();
        assert_eq!(contacts.len(), if p == "half-car-driver" { 2 } else { 4 });
        // The rear contacts meet the bump (2.7 m at 30 km/h) 0.324 s after the front ones.
        let lags: Vec<f64> = contacts
            .iter()
            .map(|c| c["lag_s"].as_f64().unwrap())
            .collect();
        assert!(
            lags.iter().any(|l| (l - 2.7 / (30.0 / 3.6)).abs() < 1e-12),
            "{lags:?}"
        );
        assert!(lags.contains(&0.0));
    }
    let refused = |args: &[&str], flag: &str| {
        let r = ride(args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stdout.is_empty());
        assert!(r.stderr.contains(flag), "{args:?}: {}", r.stderr);
    };
    let dir = scratch("vehicles-time");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("coherence.csv");
    std::fs::write(&bad, "n_cycles_per_m,coherence\n0.1,-0.5\n").unwrap();
    let profile = dir.join("profile.csv");
    std::fs::write(
        &profile,
        "distance_m,left_m,right_m\n0,0,0\n10,0.01,0.02\n20,0,0\n",
    )
    .unwrap();
    let prof = profile.to_str().unwrap();
    let base = ["simulate", "--preset", "full-car-driver"];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    for (extra, flag) in [
        (
            vec![
                "--excitation",
                "bump",
                "--speed-kmh",
                "1",
                "--duration",
                "5",
            ],
            "--speed-kmh",
        ),
        (
            vec![
                "--excitation",
                "profile",
                "--profile",
                prof,
                "--height-column",
                "left_m",
            ],
            "--height-column",
        ),
        (
            vec![
                "--excitation",
                "road",
                "--road-class",
                "E",
                "--duration",
                "20",
                "--track-coherence",
                bad.to_str().unwrap(),
            ],
            "must be in [0, 1]",
        ),
        (
            vec!["--excitation", "bump", "--response", "rel:u_fl:road"],
            "road contacts",
        ),
        (vec!["--excitation", "bump", "--peaks", "exact"], "--peaks"),
    ] {
        let args = with(&extra);
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        refused(&args, flag);
    }
    // A profile on two tracks, one column each.
    let j = json(&[
        "simulate",
        "--preset",
        "full-car-driver",
        "--excitation",
        "profile",
        "--profile",
        prof,
        "--height-column",
        "left_m,right_m",
        "--format",
        "json",
    ]);
    assert!(
        j["metrics"].is_object() || j["max_acceleration_m_s2"].is_object(),
        "{j}"
    );
}

/// The acceptance of issue 18 point 4 through the CLI: the time RMS of every DOF within 2 % of
/// the multi-input spectral RMS (the Rust test `vehicles_time` holds the same in the library).
#[test]
fn crosscheck_takes_vehicles_with_the_track_coherence() {
    for (p, c) in [
        ("half-car-driver", "identical"),
        ("full-car-driver", "independent"),
    ] {
        let j = json(&[
            "crosscheck",
            "--preset",
            p,
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--duration",
            "600",
            "--track-coherence",
            c,
            "--format",
            "json",
        ]);
        let worst = j["max_abs_relative_difference"].as_f64().unwrap();
        assert!(worst < 0.02, "{p}: {worst}");
        assert_eq!(j["track_coherence"], c);
    }
}

/// `rel:A:road@X[,Y]` names a road contact of a vehicle (issue 18): the tire deflection of the
/// front wheel is its tire force over the tire stiffness (the tire damper is 0), in one spectral
/// run within 1e-12; an unknown contact and a bare `road` are refused naming the contacts.
#[test]
fn relative_displacement_to_a_named_road_contact() {
    let j = json(&[
        "spectral",
        "--preset",
        "half-car-driver",
        "--response",
        "rel:u_f:road@1.35",
        "--response",
        "force:k_u_f",
        "--format",
        "json",
    ]);
    let r = &j["responses"];
    let rel = r["rel_u_f_road_1.35"]["rms"].as_f64().unwrap();
    let force = r["force_k_u_f"]["rms"].as_f64().unwrap();
    assert!(
        (rel - force / 160000.0).abs() <= 1e-12 * rel,
        "{rel} vs {force}"
    );
    for spec in ["rel:u_f:road@1.3", "rel:u_f:road"] {
        let run = ride(&[
            "spectral",
            "--preset",
            "half-car-driver",
            "--response",
            spec,
        ]);
        assert_eq!(run.code, 2, "{spec}");
        assert!(
            run.stderr.contains("road@1.35,0, road@-1.35,0"),
            "{spec}: {}",
            run.stderr
        );
    }
}

/// Issue 18 point 5: a study's simulate analysis of a vehicle is `ride simulate --set` of the
/// same model (the contacts' delays, the responses, the weighting), row for row to 1e-12.
#[test]
fn a_vehicle_sweep_row_is_ride_simulate_with_the_set() {
    let flags = [
        "--preset",
        "half-car-driver",
        "--excitation",
        "bump",
        "--weighting",
        "wk",
        "--response",
        "force:k_u_r",
        "--response",
        "rel:car.z:u_f",
    ];
    let mut args = vec![
        "sweep", "--param", "k_s_f", "--from", "20000", "--to", "30000", "--steps", "2", "--quiet",
        "simulate",
    ];
    args.extend(flags);
    let csv = check(&args);
    let header: Vec<String> = csv
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(String::from)
        .collect();
    let r = rows(&csv);
    let mut direct = vec!["simulate", "--format", "json", "--set", "k_s_f=30000"];
    direct.extend(flags);
    let v = json(&direct);
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs(),
            "{what}: sweep {a}, simulate {b}"
        );
    };
    for d in ["h", "st", "car.z", "car.pitch", "u_r"] {
        let want = v["rms_acceleration_m_s2"][d].as_f64().unwrap();
        close(r[1][col(&format!("rms_{d}"))], want, d);
        let want = v["weighted_rms_m_s2"][d].as_f64().unwrap();
        close(r[1][col(&format!("weighted_rms_{d}"))], want, d);
    }
    close(r[1][col("seat")], v["seat"].as_f64().unwrap(), "seat");
    for label in ["force_k_u_r", "rel_car.z_u_f"] {
        let want = v["responses"][label]["rms"].as_f64().unwrap();
        close(r[1][col(&format!("rms_{label}"))], want, label);
    }
    // The other row differs: the sweep varies the front suspension.
    assert_ne!(r[0][col("rms_h")], r[1][col("rms_h")]);
}

/// `ride fit` of the seated body's driving-point functions on a vehicle: the apparent mass is the
/// body's alone (driven at the seat surface), so the fit on `half-car-driver` is the fit on
/// `paper-8dof`'s same driver, bit for bit; the road-driven quantities stay refused with several
/// contacts, naming the road input.
#[test]
fn a_vehicles_seated_body_is_fitted_like_the_quarter_cars() {
    let root = common::root();
    let target = root.join("tests/data/fit/apparent_mass_noisy.csv");
    let fit = |preset: &str, quantity: &str| {
        ride(&[
            "fit",
            "--params",
            "k_tp,c_tp,m_ut",
            "--target",
            target.to_str().unwrap(),
            "--quantity",
            quantity,
            "--preset",
            preset,
            "--format",
            "json",
        ])
    };
    for q in ["apparent-mass", "stht"] {
        let (a, b) = (fit("paper-8dof", q), fit("half-car-driver", q));
        assert_eq!(a.code, 0, "{}", a.stderr);
        assert_eq!(b.code, 0, "{}", b.stderr);
        assert_eq!(a.stdout, b.stdout, "{q}");
    }
    let seat = fit("half-car-driver", "seat");
    assert_eq!(seat.code, 2);
    assert!(seat.stderr.contains("2 road contacts"), "{}", seat.stderr);
}

/// `ride optimise` on a vehicle (the multi-input band gradient): at its reported optimum the
/// free parameter's elasticity of the objective, by central differences of `ride spectral`, is
/// zero, and the parameter on its lower bound raises the objective when raised (KKT by an
/// independent route).
#[test]
fn a_vehicles_optimum_meets_kkt_by_central_differences_of_spectral() {
    let v = json(&[
        "optimise",
        "--preset",
        "half-car-driver",
        "--params",
        "k_cf,c_cf",
        "--objective",
        "rms_st",
        "--weighting",
        "wk",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--starts",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(v["converged"], true, "{v}");
    let k = v["parameters"]["k_cf"]["value"].as_f64().unwrap();
    let c = v["parameters"]["c_cf"]["value"].as_f64().unwrap();
    assert_eq!(v["parameters"]["k_cf"]["at_bound"], true, "{v}");
    let rms = |k: f64, c: f64| {
        json(&[
            "spectral",
            "--preset",
            "half-car-driver",
            "--weighting",
            "wk",
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--tol",
            "1e-12",
            "--set",
            &format!("k_cf={k:e}"),
            "--set",
            &format!("c_cf={c:e}"),
            "--format",
            "json",
        ])["rms_acceleration_m_s2"]["st"]
            .as_f64()
            .unwrap()
    };
    let h = 1e-3;
    let f0 = rms(k, c);
    assert!((f0 - v["objective"]["value"].as_f64().unwrap()).abs() <= 1e-9 * f0);
    let e_c = (rms(k, c * (1.0 + h)) - rms(k, c * (1.0 - h))) / (2.0 * h * f0);
    assert!(
        e_c.abs() <= 1e-4,
        "elasticity to c_cf at the optimum: {e_c}"
    );
    assert!(rms(k * (1.0 + h), c) > f0, "k_cf on its lower bound");
}
