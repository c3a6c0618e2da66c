//! Road synthesis, excitations, profiles, Welch and metrics.
mod common;

use common::assert_close;
use ride_iso::{RoadClass, RoadPsd};
use ride_time::{
    welch, Amplitudes, Discretised, Excitation, ExcitationError, HalfSine, Hold, Metrics, Passage,
    Profile, ProfileErrorKind, RandomRoad, RoadError, RoadSpec, Sine, Trapezoid,
};
use std::f64::consts::PI;

fn class_e(seed: u64, amplitudes: Amplitudes) -> RoadSpec {
    RoadSpec {
        psd: RoadPsd::from_class(RoadClass::E, 2.0).unwrap(),
        speed_m_s: 80.0 / 3.6,
        band_hz: (0.5, 80.0),
        seed,
        amplitudes,
    }
}

#[test]
fn road_rms_equals_the_band_integral_and_samples_equal_the_harmonic_sum() {
    let spec = class_e(7, Amplitudes::Deterministic);
    let (fs, n) = (200.0, 200 * 120);
    let road = RandomRoad::synthesise(&spec, fs, n).unwrap();
    // ∫ Gd dn over [f1/v, f2/v] = Gd(n0) n0² (v/f1 − v/f2) for w = 2.
    let v = spec.speed_m_s;
    let want = 4096e-6 * 0.01 * (v / 0.5 - v / 80.0);
    assert_close(
        "band mean square",
        road.band_mean_square_m2(),
        want,
        1e-13,
        want,
    );
    let ms = road.samples().iter().map(|y| y * y).sum::<f64>() / n as f64;
    assert_close("record mean square (Parseval)", ms, want, 1e-12, want);
    let sum_a2: f64 = road
        .harmonics()
        .iter()
        .map(|h| h.amplitude_m.powi(2) / 2.0)
        .sum();
    assert_close("Σ A²/2", sum_a2, want, 1e-13, want);
    // Harmonics at k/T inside the band, the IFFT equals the direct sum of cosines.
    let h = road.harmonics();
    assert!((h[0].frequency_hz - 0.5).abs() <= 0.5 / 120.0 + 1e-12);
    assert!(h.last().unwrap().frequency_hz <= 80.0 + 0.5 / 120.0);
    for j in [0, 1, 777, 12345, n - 1] {
        let t = j as f64 / fs;
        let direct: f64 = h
            .iter()
            .map(|h| h.amplitude_m * (2.0 * PI * h.frequency_hz * t + h.phase_rad).cos())
            .sum();
        assert_close(
            &format!("sample {j}"),
            road.samples()[j],
            direct,
            1e-11,
            want.sqrt(),
        );
    }
    assert_eq!(road.sample(n + 5), road.samples()[5], "periodic extension");
}

/// The deterministic road keeps no list of harmonics: `harmonics()` draws it again from the
/// seed. It must be the list the Rayleigh synthesis keeps (same phases, bit for bit, same bins),
/// with the amplitudes of the band integral, and as long as `harmonic_count()`.
#[test]
fn harmonics_drawn_again_equal_the_synthesised_ones() {
    let (fs, n) = (200.0, 200 * 90);
    let det = RandomRoad::synthesise(&class_e(5, Amplitudes::Deterministic), fs, n).unwrap();
    let ray = RandomRoad::synthesise(&class_e(5, Amplitudes::Rayleigh), fs, n).unwrap();
    assert_eq!(det.harmonic_count(), det.harmonics().len());
    assert_eq!(ray.harmonic_count(), ray.harmonics().len());
    assert_eq!(det.harmonics().len(), ray.harmonics().len());
    for (d, r) in det.harmonics().iter().zip(ray.harmonics()) {
        assert_eq!(d.phase_rad.to_bits(), r.phase_rad.to_bits());
        assert_eq!(d.frequency_hz.to_bits(), r.frequency_hz.to_bits());
    }
    // A clone compares equal before and after its list is drawn.
    let copy = det.clone();
    assert_eq!(copy, det);
    let v = class_e(5, Amplitudes::Deterministic).speed_m_s;
    let want = 4096e-6 * 0.01 * (v / 0.5 - v / 80.0);
    let sum_a2: f64 = det
        .harmonics()
        .iter()
        .map(|h| h.amplitude_m.powi(2) / 2.0)
        .sum();
    assert_close("Σ A²/2 of the list drawn again", sum_a2, want, 1e-13, want);
}

#[test]
fn welch_psd_of_the_road_matches_iso_8608_within_statistical_bounds() {
    // 600 s, segments of 2048 samples (10.24 s): K = 116 half-overlapping segments. The relative
    // standard deviation of one Hann–Welch bin is about sqrt(11/(18K)) ≈ 7.3 %; averaging 20 bins
    // (correlated pairwise by the window) leaves ≈ 2.3 %. Bands must lie within 4σ ≈ 10 %, and the
    // mean ratio over the band within 1.5 % (≈ 400 bins, about 0.5 % σ).
    for amplitudes in [Amplitudes::Deterministic, Amplitudes::Rayleigh] {
        let spec = class_e(2024, amplitudes);
        let fs = 200.0;
        let road = RandomRoad::synthesise(&spec, fs, 200 * 600).unwrap();
        let psd = welch(road.samples(), fs, 2048).unwrap();
        assert_eq!(psd.segments, 116);
        let temporal = spec.psd.at_speed(spec.speed_m_s).unwrap();
        let ratios: Vec<f64> = psd
            .frequency_hz
            .iter()
            .zip(&psd.density)
            .filter(|(f, _)| **f >= 1.0 && **f <= 78.0)
            .map(|(f, p)| p / temporal.displacement_m2_hz(*f))
            .collect();
        for chunk in ratios.chunks_exact(20) {
            let mean = chunk.iter().sum::<f64>() / 20.0;
            assert!(
                (mean - 1.0).abs() < 0.10,
                "{amplitudes:?}: 20-bin mean ratio {mean}"
            );
        }
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        assert!(
            (mean - 1.0).abs() < 0.015,
            "{amplitudes:?}: mean ratio {mean}"
        );
        // Outside the band there is (almost) nothing: leakage of the Hann window only.
        let above: f64 = psd
            .frequency_hz
            .iter()
            .zip(&psd.density)
            .filter(|(f, _)| **f > 85.0)
            .map(|(_, p)| *p)
            .fold(0.0, f64::max);
        assert!(
            above < 1e-6 * temporal.displacement_m2_hz(80.0),
            "above band {above:e}"
        );
    }
}

#[test]
fn same_seed_gives_bit_identical_roads_on_any_thread_and_other_seeds_differ() {
    let spec = class_e(42, Amplitudes::Rayleigh);
    let reference = RandomRoad::synthesise(&spec, 200.0, 30_000).unwrap();
    let handles: Vec<_> = (0..4)
        .map(|_| std::thread::spawn(move || RandomRoad::synthesise(&spec, 200.0, 30_000).unwrap()))
        .collect();
    for h in handles {
        let other = h.join().unwrap();
        assert!(other
            .samples()
            .iter()
            .zip(reference.samples())
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }
    // Portable random numbers: the phases of seed 42 are fixed by Xoshiro256++ and the 53-bit
    // mapping alone (no libm), so they are pinned bit for bit.
    let first: Vec<u64> = reference
        .harmonics()
        .iter()
        .take(3)
        .map(|h| h.phase_rad.to_bits())
        .collect();
    assert_eq!(
        first,
        [
            4607507318744772252,
            4613499103946104255,
            4596631714422838241
        ]
    );
    let det =
        RandomRoad::synthesise(&class_e(42, Amplitudes::Deterministic), 200.0, 30_000).unwrap();
    for (a, b) in det.harmonics().iter().zip(reference.harmonics()) {
        assert_eq!(
            a.phase_rad.to_bits(),
            b.phase_rad.to_bits(),
            "phases independent of amplitude option"
        );
    }
    let other = RandomRoad::synthesise(&class_e(43, Amplitudes::Rayleigh), 200.0, 30_000).unwrap();
    assert_ne!(other.samples(), reference.samples());
}

#[test]
fn road_synthesis_refuses_bad_bands_and_short_records() {
    let mut spec = class_e(1, Amplitudes::Deterministic);
    spec.band_hz = (0.5, 100.0);
    assert!(matches!(
        RandomRoad::synthesise(&spec, 200.0, 20_000),
        Err(RoadError::Band { .. })
    ));
    spec.band_hz = (0.5, 80.0);
    assert!(matches!(
        RandomRoad::synthesise(&spec, 200.0, 200),
        Err(RoadError::RecordTooShort { .. })
    ));
    spec.speed_m_s = -1.0;
    assert!(RandomRoad::synthesise(&spec, 200.0, 20_000).is_err());
}

#[test]
fn obstacle_shapes_and_their_refusals() {
    let t = Trapezoid::bump(0.5, 0.01, 0.1).unwrap();
    assert_eq!(t.at(-0.01), 0.0);
    assert_close("ramp middle", t.at(0.05), 0.005, 1e-15, 1.0);
    assert_eq!(t.at(0.25), 0.01);
    assert_close("down ramp", t.at(0.45), 0.005, 1e-15, 1.0);
    assert_eq!(t.at(0.51), 0.0);
    let p = Trapezoid::pothole(0.5, 0.04, 0.1).unwrap();
    assert_eq!(p.at(0.25), -0.04);
    assert_eq!(
        Trapezoid::bump(0.5, 0.01, 0.3),
        Err(ExcitationError::RampTooLong {
            ramp_m: 0.3,
            length_m: 0.5
        })
    );
    assert!(
        Trapezoid::bump(0.5, 0.01, 0.25).is_ok(),
        "a triangle is allowed"
    );
    assert!(Trapezoid::bump(-0.5, 0.01, 0.1).is_err());
    assert!(Trapezoid::pothole(0.5, 0.0, 0.1).is_err());
    assert!(Trapezoid::bump(0.5, 0.01, -0.1).is_err());
    let hs = HalfSine::new(0.5, 0.01).unwrap();
    assert_close("half-sine top", hs.at(0.25), 0.01, 1e-15, 1.0);
    let s = Sine::from_wavelength(0.005, 10.0, 20.0).unwrap();
    assert_eq!(s.frequency_hz(), 2.0);
    assert!(Sine::new(0.005, 0.0).is_err());
    assert!(Passage::new(0.0, 0.5).is_err());
    assert!(Passage::new(10.0, -0.1).is_err());
    // At 36 km/h with delay 0.5 s the bump's top is reached at 0.5 + 0.25/10 s.
    let e = Excitation::Trapezoid(t, Passage::new(10.0, 0.5).unwrap());
    assert_eq!(e.sample(105, 200.0), 0.01);
    assert_eq!(e.sample(99, 200.0), 0.0);
}

#[test]
fn profiles_take_any_delimiter_and_pick_their_columns_by_name() {
    use ride_time::ProfileOptions;
    let expect = |p: Profile| {
        assert_eq!(p.distance_m(), &[0.0, 1.0, 3.0]);
        assert_eq!(p.height_m(), &[0.0, 0.01, -0.01]);
    };
    // Semicolons, tabs and bars are found from the header; CRLF and quoted fields are CSV.
    for text in [
        "distance_m;height_mm\r\n0;0\r\n1;10\r\n3;-10\r\n",
        "# exported\ndistance_m\theight_mm\n0\t0\n1\t10\n3\t-10",
        "distance_m|height_mm\n0|0\n1|10\n3|-10\n",
        "\"distance_m\",\"height_mm\"\n\"0\",0\n1,\"10\"\n3,-10\n",
    ] {
        expect(Profile::from_csv_str(text, "x.csv").unwrap());
    }
    // Extra columns are ignored; columns are found by name in any order.
    let text = "time_s,height_mm,quality,distance_m\n0,0,good,0\n0.1,10,good,1\n0.3,-10,bad,3\n";
    expect(Profile::from_csv_str(text, "x.csv").unwrap());
    // Other columns by name, with their units; the delimiter given.
    let text = "x_m;left_mm;right_m\n0;0;5\n1;10;5\n3;-10;5\n";
    let options = ProfileOptions {
        delimiter: Some(';'),
        distance_column: Some("x_m".into()),
        height_column: Some("left_mm".into()),
    };
    expect(Profile::from_csv_with(text, "x.csv", &options).unwrap());
    // Errors keep the file's line and column, and say which role the column has.
    let text = "time_s,distance_m,height_m\n0,0,0\n1,1,abc\n";
    let e = Profile::from_csv_str(text, "x.csv").unwrap_err();
    assert_eq!((e.line, e.column), (3, 3));
    assert!(
        e.to_string()
            .starts_with("x.csv: line 3, column 3 (height)"),
        "{e}"
    );
    let e = Profile::from_csv_str("distance_m,height_m,q\n0,0,1\n1,1\n", "x.csv").unwrap_err();
    assert_eq!(e.line, 3);
    assert!(matches!(
        e.kind,
        ProfileErrorKind::FieldCount {
            found: 2,
            expected: 3
        }
    ));
    let e = Profile::from_csv_str("distance_m,height_m,height_mm\n0,0,0\n", "x.csv").unwrap_err();
    assert!(matches!(e.kind, ProfileErrorKind::AmbiguousColumn { .. }));
    let missing = ProfileOptions {
        height_column: Some("right_mm".into()),
        ..ProfileOptions::default()
    };
    let e =
        Profile::from_csv_with("distance_m,left_mm\n0,0\n1,1\n", "x.csv", &missing).unwrap_err();
    assert!(e.to_string().contains("no column \"right_mm\""), "{e}");
    let unitless = ProfileOptions {
        height_column: Some("left".into()),
        ..ProfileOptions::default()
    };
    let e = Profile::from_csv_with("distance_m,left\n0,0\n1,1\n", "x.csv", &unitless).unwrap_err();
    assert!(matches!(e.kind, ProfileErrorKind::ColumnUnit { .. }));
    // A semicolon file read with commas says what it was split at.
    let commas = ProfileOptions {
        delimiter: Some(','),
        ..ProfileOptions::default()
    };
    let e = Profile::from_csv_with("distance_m;height_m\n0;0\n", "x.csv", &commas).unwrap_err();
    assert!(e.to_string().contains("split at commas"), "{e}");
    assert!(e.to_string().contains("semicolons"), "{e}");
}

#[test]
fn profiles_parse_convert_interpolate_and_name_the_bad_place() {
    let text = "# measured\ndistance_m,height_mm\n0,0\n1.0,10\n\n3.0,-10\n";
    let p = Profile::from_csv_str(text, "road.csv").unwrap();
    assert_eq!(p.height_m(), &[0.0, 0.01, -0.01]);
    assert_close("interp", p.at(0.5), 0.005, 1e-15, 1.0);
    assert_close("interp 2", p.at(2.0), 0.0, 1e-15, 1.0);
    assert_eq!(p.at(-1.0), 0.0);
    assert_eq!(p.at(10.0), -0.01);
    assert_eq!(p.length_m(), 3.0);
    let e = Profile::from_csv_str("distance_m,height_m\n0,0\n1,abc\n", "x.csv").unwrap_err();
    assert_eq!((e.line, e.column), (3, 2));
    assert!(matches!(e.kind, ProfileErrorKind::NotANumber { .. }));
    let msg = e.to_string();
    assert!(msg.starts_with("x.csv: line 3, column 2 (height)"), "{msg}");
    let e = Profile::from_csv_str("distance_m,height_m\n0,0\n0,1\n", "x.csv").unwrap_err();
    assert_eq!((e.line, e.column), (3, 1));
    let e = Profile::from_csv_str("d,h\n0,0\n", "x.csv").unwrap_err();
    assert_eq!(e.line, 1);
    assert!(matches!(e.kind, ProfileErrorKind::Header { .. }));
    let e = Profile::from_csv_str("distance_m,height_m\n0,0,1\n", "x.csv").unwrap_err();
    assert!(matches!(
        e.kind,
        ProfileErrorKind::FieldCount { found: 3, .. }
    ));
    let e = Profile::from_csv_str("distance_m,height_m\n0,0\n", "x.csv").unwrap_err();
    assert!(matches!(
        e.kind,
        ProfileErrorKind::TooFewPoints { found: 1 }
    ));
}

#[test]
fn a_profile_of_the_bump_simulates_like_the_bump() {
    // The same trapezoid as points: identical road samples, identical accelerations.
    let t = Trapezoid::bump(0.5, 0.01, 0.1).unwrap();
    let p = Profile::new(
        vec![-1.0, 0.0, 0.1, 0.4, 0.5, 2.0],
        vec![0.0, 0.0, 0.01, 0.01, 0.0, 0.0],
        "pts",
    )
    .unwrap();
    let passage = Passage::new(30.0 / 3.6, 0.5).unwrap();
    // The profile's first point is at −1 m, so its "start" is 1 m before the bump's.
    let shifted = Passage::new(30.0 / 3.6, 0.5 - 1.0 / (30.0 / 3.6)).unwrap();
    let a = Excitation::Trapezoid(t, passage);
    let b = Excitation::Profile(p, shifted);
    for k in 0..400 {
        assert_close(
            &format!("sample {k}"),
            b.sample(k, 200.0),
            a.sample(k, 200.0),
            1e-12,
            0.01,
        );
    }
}

#[test]
fn welch_of_a_sine_and_metrics_of_a_known_signal() {
    // A bin-centred sine: the PSD integrates to A²/2 (Parseval of the Hann-windowed estimate).
    let (fs, l) = (200.0, 1024);
    let f0 = 25.0 * fs / l as f64;
    let x: Vec<f64> = (0..l * 40)
        .map(|k| 0.3 * (2.0 * PI * f0 * k as f64 / fs).sin())
        .collect();
    let psd = welch(&x, fs, l).unwrap();
    let df = fs / l as f64;
    let power: f64 = psd.density.iter().sum::<f64>() * df;
    assert_close("sine power", power, 0.09 / 2.0, 1e-10, 0.045);
    let peak = psd
        .density
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    assert_eq!(peak, 25);
    assert!(welch(&x, fs, 3).is_err());
    assert!(welch(&x, 0.0, 8).is_err());
    // Metrics of the same sine through a sample stream: RMS A/√2, max A, crest √2, SEAT/STHT.
    let model = ride_model::presets::paper_8dof();
    let plan = Discretised::new(&model, fs, Hold::Foh).unwrap();
    let mut m = Metrics::new(model.len(), 2000);
    let sine = Excitation::Sine(Sine::new(0.005, 2.0).unwrap());
    let mut rms_h = 0.0;
    let mut count = 0;
    plan.simulate(sine.samples(fs, 20_000), |s| {
        m.observe(&s);
        if s.index >= 2000 {
            rms_h += s.acceleration_m_s2[0].powi(2);
            count += 1;
        }
    });
    let summary = m.summary(fs, model.roles()).unwrap();
    assert_eq!(summary.samples, 18_000);
    assert_close(
        "rms h",
        summary.rms_m_s2[0],
        (rms_h / count as f64).sqrt(),
        1e-14,
        1.0,
    );
    assert_close(
        "road rms",
        summary.road_rms_m,
        0.005 / 2f64.sqrt(),
        1e-12,
        1.0,
    );
    let seat = summary.rms_m_s2[4] / summary.rms_m_s2[5];
    assert_eq!(summary.seat, Some(seat));
    assert_eq!(
        summary.stht,
        Some(summary.rms_m_s2[0] / summary.rms_m_s2[4])
    );
    assert!((summary.crest_factor[0] - 2f64.sqrt()).abs() < 1e-3);
    assert!(Metrics::new(8, 10).summary(fs, model.roles()).is_none());
}
