//! Several road inputs (issue 18) against independent oracles: the wheelbase filter's closed-form
//! nulls and peaks, the equivalent quarter car at infinite speed, the lateral symmetry of a full
//! car, and the single-input quadrature for a split tire.
use num_complex::Complex64 as C64;
use ride_freq::inputs::{Coherence, InputsPlan};
use ride_freq::{Band, DirectSolver, SpectralOptions, SpectralPlan};
use ride_iso::RoadPsd;
use ride_model::{presets, Model};
use std::f64::consts::PI;

/// A symmetric rigid body (heave, pitch) on two equal wheels `a` ahead and behind.
fn symmetric_beam(a: f64) -> Model {
    let mut b = Model::builder("beam")
        .dof("u_f", "", "m_u_f", 30.0)
        .dof("u_r", "", "m_u_r", 30.0)
        .body("car", "", 600.0, Some(900.0), None);
    for (w, x) in [("f", a), ("r", -a)] {
        b = b
            .spring(
                &format!("k_s_{w}"),
                &format!("car@{x}"),
                &format!("u_{w}"),
                2e4,
            )
            .damper(
                &format!("c_s_{w}"),
                &format!("car@{x}"),
                &format!("u_{w}"),
                1500.0,
            )
            .spring(
                &format!("k_u_{w}"),
                &format!("u_{w}"),
                &format!("road@{x}"),
                1.6e5,
            );
    }
    b.build().unwrap()
}

/// `H` of every DOF to each right-hand side (rows) at ω.
fn solve(plan: &InputsPlan, omega: f64, weights: &[Vec<C64>]) -> Vec<C64> {
    let mut out = vec![C64::new(0.0, 0.0); weights.len() * plan.dofs()];
    assert!(plan.solve(omega, weights, &mut out, &mut plan.scratch()));
    out
}

#[test]
fn the_wheelbase_filter_has_its_nulls_and_peaks_where_the_delay_puts_them() {
    let (a, v) = (1.3, 20.0);
    let l = 2.0 * a;
    let m = symmetric_beam(a);
    let plan = InputsPlan::new(&m, &[]).unwrap();
    let (z, th) = (
        m.dof_index("car.z").unwrap(),
        m.dof_index("car.pitch").unwrap(),
    );
    let n = plan.dofs();
    for k in 0..4 {
        for (f, heave_null) in [
            ((2 * k + 1) as f64 * v / (2.0 * l), true),
            ((k + 1) as f64 * v / l, false),
        ] {
            let w = 2.0 * PI * f;
            let one = solve(&plan, w, &plan.track_weights(w, v));
            let each = solve(&plan, w, &plan.contact_weights());
            // Symmetry: the front contact's heave equals the rear's, its pitch is the opposite.
            let (hz, hth) = (each[z], each[th]);
            assert!((each[n + z] - hz).norm() <= 1e-12 * hz.norm());
            assert!((each[n + th] + hth).norm() <= 1e-12 * hth.norm());
            let (tz, tth) = (one[z], one[th]);
            if heave_null {
                assert!(tz.norm() <= 1e-9 * hz.norm(), "f {f}: heave {tz} vs {hz}");
                assert!(
                    (tth.norm() - 2.0 * hth.norm()).abs() <= 1e-9 * hth.norm(),
                    "f {f}: pitch peak"
                );
            } else {
                assert!(
                    tth.norm() <= 1e-9 * hth.norm(),
                    "f {f}: pitch {tth} vs {hth}"
                );
                assert!(
                    (tz.norm() - 2.0 * hz.norm()).abs() <= 1e-9 * hz.norm(),
                    "f {f}: heave peak"
                );
            }
        }
    }
    // In phase (v = ∞) the pitch is not excited at all.
    let w = 2.0 * PI * 3.0;
    let one = solve(&plan, w, &plan.track_weights(w, f64::INFINITY));
    assert!(one[th].norm() <= 1e-13 * one[z].norm());
}

/// The paper's seat and driver on a symmetric half car at the centre of mass.
fn centred_half_car() -> Model {
    let text = std::fs::read_to_string(format!(
        "{}/../../data/half-car-driver.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("\"car@-0.3\"", "\"car\"");
    ride_model::file::from_toml_str(&text).unwrap()
}

#[test]
fn a_half_car_with_its_inputs_in_phase_is_the_equivalent_quarter_car() {
    // The paper's chain with the body of the half car on both suspensions and both wheels.
    let mut q = presets::paper_8dof();
    for (p, v) in [
        ("m_s", 540.0),
        ("k_s", 40000.0),
        ("c_s", 4000.0),
        ("m_u", 54.0),
        ("k_u", 320000.0),
    ] {
        q.set(p, v).unwrap();
    }
    let h = centred_half_car();
    let plan = InputsPlan::new(&h, &[]).unwrap();
    let chain = DirectSolver::dense(&q.assemble());
    let map: Vec<(usize, usize)> = ["h", "ut", "lt", "tp", "st", "cf", "car.z", "u_f", "u_r"]
        .iter()
        .zip(["h", "ut", "lt", "tp", "st", "cf", "s", "u", "u"])
        .map(|(a, b)| (h.dof_index(a).unwrap(), q.dof_index(b).unwrap()))
        .collect();
    let mut worst: f64 = 0.0;
    for i in 0..60 {
        let f = 0.3 * 1.1f64.powi(i);
        let w = 2.0 * PI * f;
        let t = solve(&plan, w, &plan.track_weights(w, f64::INFINITY));
        let hq = chain.solve(w).unwrap();
        for &(a, b) in &map {
            worst = worst.max((t[a] - hq[b]).norm() / hq[b].norm());
        }
        assert!(t[h.dof_index("car.pitch").unwrap()].norm() <= 1e-12 * t[map[6].0].norm());
    }
    assert!(worst <= 1e-9, "largest relative difference {worst:e}");
}

/// The full car with its seat on the centre line (`y = 0`) or where the preset has it.
fn full_car(seat: &str) -> Model {
    let text = std::fs::read_to_string(format!(
        "{}/../../data/full-car-driver.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("\"car@-0.3,0.37\"", &format!("\"{seat}\""));
    ride_model::file::from_toml_str(&text).unwrap()
}

#[test]
fn a_symmetric_full_car_on_identical_tracks_does_not_roll() {
    let v = 22.0;
    for (seat, rolls) in [("car@-0.3,0", false), ("car@-0.3,0.37", true)] {
        let m = full_car(seat);
        let plan = InputsPlan::new(&m, &[]).unwrap();
        assert_eq!(plan.tracks(), 2);
        let (roll, z) = (
            m.dof_index("car.roll").unwrap(),
            m.dof_index("car.z").unwrap(),
        );
        let n = plan.dofs();
        for f in [0.7, 1.3, 4.0, 9.0, 25.0] {
            let w = 2.0 * PI * f;
            let t = solve(&plan, w, &plan.track_weights(w, v));
            // Identical tracks: the sum of the two tracks' responses.
            let (r, zz) = (t[roll] + t[n + roll], t[z] + t[n + z]);
            if rolls {
                assert!(r.norm() > 1e-6 * zz.norm(), "{seat} at {f} Hz: roll {r}");
            } else {
                assert!(r.norm() <= 1e-12 * zz.norm(), "{seat} at {f} Hz: roll {r}");
            }
        }
    }
}

/// A quarter car whose tire is split in two halves on two tracks at the same place: on identical
/// tracks it is the quarter car (the single-input quadrature, an independent route), on
/// independent tracks each half carries half the power.
#[test]
fn a_split_tire_on_identical_and_independent_tracks_matches_the_single_input_quadrature() {
    let split = Model::builder("split")
        .dof("s", "", "m_s", 270.0)
        .dof("u", "", "m_u", 27.0)
        .spring("k_s", "s", "u", 2e4)
        .damper("c_s", "s", "u", 2000.0)
        .spring("k_l", "u", "road@0,0.5", 8e4)
        .spring("k_r", "u", "road@0,-0.5", 8e4)
        .build()
        .unwrap();
    let quarter = presets::quarter_car();
    let road = RoadPsd::from_gd0(4096e-6, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    let options = SpectralOptions {
        band: Band::Hz {
            f1_hz: 0.5,
            f2_hz: 80.0,
        },
        rel_tol: 1e-10,
        ..SpectralOptions::default()
    };
    let plan = InputsPlan::new(&split, &[]).unwrap();
    let single = SpectralPlan::new(&quarter)
        .unwrap()
        .evaluate(&road, &options)
        .unwrap();
    let same = plan
        .evaluate(&road, &Coherence::Identical, &options)
        .unwrap();
    let apart = plan
        .evaluate(&road, &Coherence::Independent, &options)
        .unwrap();
    let half = plan
        .evaluate(
            &road,
            &Coherence::Table {
                n_cycles_per_m: vec![0.01, 100.0],
                coherence: vec![0.5, 0.5],
            },
            &options,
        )
        .unwrap();
    assert!(same.converged && apart.converged && half.converged);
    for d in 0..2 {
        let r = single.rms_m_s2[d];
        assert!(
            (same.rms_m_s2[d] - r).abs() <= 1e-8 * r,
            "{} vs {r}",
            same.rms_m_s2[d]
        );
        // |T_l|² + |T_r|² = 2·|H/2|²: half the mean square; c = 0.5: three quarters.
        assert!((apart.rms_m_s2[d] - r / 2f64.sqrt()).abs() <= 1e-8 * r);
        assert!((half.rms_m_s2[d] - r * 0.75f64.sqrt()).abs() <= 1e-8 * r);
    }
    // No closed form with several inputs.
    assert!(plan
        .evaluate(
            &road,
            &Coherence::Identical,
            &SpectralOptions {
                band: Band::Full,
                ..options
            }
        )
        .is_err());
}

/// `tests/data/half_car_driver_reference.csv`: an independent numpy/scipy build of the preset's
/// file (`tests/data/make_vehicle_reference.py`): the seat PSD at 20 frequencies and the band RMS
/// of every DOF, class E at 80 km/h, 0.5–80 Hz.
#[test]
fn half_car_driver_matches_the_numpy_reference() {
    let text = std::fs::read_to_string(format!(
        "{}/../../tests/data/half_car_driver_reference.csv",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let m = presets::half_car_driver();
    let road = RoadPsd::from_gd0(4096e-6, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    let plan = InputsPlan::new(&m, &[]).unwrap();
    let options = SpectralOptions {
        band: Band::Hz {
            f1_hz: 0.5,
            f2_hz: 80.0,
        },
        rel_tol: 1e-10,
        ..SpectralOptions::default()
    };
    let result = plan
        .evaluate(&road, &Coherence::Identical, &options)
        .unwrap();
    assert!(result.converged);
    let mut psd = vec![0.0; m.len()];
    let (mut psd_rows, mut rms_rows) = (0, 0);
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (name, freq, value): (&str, f64, f64) =
            (f[1], f[2].parse().unwrap(), f[3].parse().unwrap());
        let d = m.dof_index(name).unwrap();
        match f[0] {
            "psd" => {
                assert!(plan.psd(
                    freq,
                    &road,
                    &Coherence::Identical,
                    None,
                    &mut psd,
                    &mut plan.scratch()
                ));
                assert!(
                    (psd[d] - value).abs() <= 1e-9 * value,
                    "PSD {name} at {freq} Hz: {} vs {value}",
                    psd[d]
                );
                psd_rows += 1;
            }
            _ => {
                let r = result.rms_m_s2[d];
                assert!(
                    (r - value).abs() <= 1e-6 * value,
                    "RMS {name}: {r} vs {value}"
                );
                rms_rows += 1;
            }
        }
    }
    assert_eq!((psd_rows, rms_rows), (20, 10));
}

/// `full-car-two-occupants` (19 DOFs): the passenger is the driver's mirror image, so on identical
/// tracks the car does not roll (its mean square is rounding, which the quadrature must not try to
/// converge) and each passenger DOF has its driver DOF's RMS.
#[test]
fn two_mirrored_occupants_on_identical_tracks_do_not_roll_and_feel_the_same() {
    let m = presets::full_car_two_occupants();
    assert_eq!((m.len(), m.contacts().len()), (19, 4));
    let road = RoadPsd::from_gd0(4096e-6, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    let plan = InputsPlan::new(&m, &[]).unwrap();
    let r = plan
        .evaluate(&road, &Coherence::Identical, &SpectralOptions::default())
        .unwrap();
    assert!(r.converged, "{} intervals", r.intervals);
    let rms = |d: &str| r.rms_m_s2[m.dof_index(d).unwrap()];
    assert!(
        rms("car.roll") <= 1e-10 * rms("car.z"),
        "{}",
        rms("car.roll")
    );
    for d in ["h", "ut", "lt", "tp", "st", "cf"] {
        let (a, b) = (rms(d), rms(&format!("p_{d}")));
        assert!((a - b).abs() <= 1e-9 * a, "{d}: {a} vs {b}");
    }
    // On independent tracks the car rolls and the two seats still feel the same.
    let r = plan
        .evaluate(&road, &Coherence::Independent, &SpectralOptions::default())
        .unwrap();
    let rms = |d: &str| r.rms_m_s2[m.dof_index(d).unwrap()];
    assert!(rms("car.roll") > 1e-3 * rms("car.z"));
    let (a, b) = (rms("h"), rms("p_h"));
    assert!((a - b).abs() <= 1e-8 * a, "{a} vs {b}");
}
