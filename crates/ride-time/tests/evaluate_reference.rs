//! The evaluation of a recording against an independent numpy/scipy implementation
//! (`tests/data/evaluate/make_reference.py`: the ISO 2631-1 weightings written from Annex A,
//! `scipy.signal.lsim` with linear interpolation for the filter method, numpy's FFT for the fft
//! method, `scipy.signal.csd`/`welch` for H1 and the coherence). The recording is read from the
//! committed CSV (one channel in g) through the reader, as a user's file would be.
use std::collections::HashMap;
use std::path::PathBuf;

use ride_time::{
    evaluate_recording, Axis, ChannelSpec, Evaluation, EvaluationConfig, ReadOptions,
    RecordingReader, SeatPair, WeightingMethod,
};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/evaluate")
        .join(name)
}

/// `(method, channel, quantity) → value` from `reference.csv`.
fn reference() -> HashMap<(String, String, String), f64> {
    let text = std::fs::read_to_string(data("reference.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                (f[0].to_string(), f[1].to_string(), f[2].to_string()),
                f[3].parse().unwrap(),
            )
        })
        .collect()
}

fn evaluate(method: WeightingMethod) -> Evaluation {
    let config = EvaluationConfig {
        method,
        seat: Some(SeatPair {
            surface: "seat_z".into(),
            base: "floor_z".into(),
            segment_samples: Some(256),
        }),
        ..EvaluationConfig::new(vec![
            ChannelSpec::new("seat_x", Axis::X),
            ChannelSpec::new("seat_y", Axis::Y),
            ChannelSpec::new("seat_z", Axis::Z),
            ChannelSpec::new("floor_z", Axis::Z),
        ])
    };
    let reader = RecordingReader::open(&data("recording.csv"), &ReadOptions::default()).unwrap();
    evaluate_recording(reader, &config).unwrap()
}

#[test]
fn both_methods_match_numpy_and_scipy() {
    let want = reference();
    for (method, tol) in [
        (WeightingMethod::Filter, 1e-9),
        (WeightingMethod::Fft, 1e-9),
    ] {
        let e = evaluate(method);
        assert_eq!((e.samples, e.fs_hz.round()), (4000, 400.0));
        let info = e.recording.unwrap();
        assert!(info.max_step_deviation.unwrap() < 1e-9, "{info:?}");
        let mut worst: f64 = 0.0;
        for c in &e.channels {
            for (q, got) in [
                ("a_w", c.a_w_m_s2),
                ("vdv", c.vdv_m_s1_75),
                ("mtvv", c.mtvv_m_s2),
                ("peak", c.peak_m_s2),
                ("crest", c.crest_factor),
            ] {
                let key = (method.name().to_string(), c.name.clone(), q.to_string());
                let w = want[&key];
                let dev = (got - w).abs() / w;
                worst = worst.max(dev);
                assert!(
                    dev < tol,
                    "{key:?}: ride {got:e}, numpy/scipy {w:e}, rel. {dev:e}"
                );
            }
        }
        let seat = e.seat.as_ref().unwrap();
        let key = (method.name().into(), "seat_z".into(), "seat_percent".into());
        let (got, w) = (seat.seat_percent.unwrap(), want[&key]);
        assert!((got - w).abs() < tol * w, "SEAT% {got} vs {w}");
        // The shock on the seat: the basic method does not suffice there.
        let z = &e.channels[2];
        assert!(!z.basic_method_sufficient && z.crest_factor > 9.0);
        eprintln!(
            "{} method: worst relative deviation from numpy/scipy {worst:.1e}",
            method.name()
        );
    }
}

#[test]
fn transmissibility_matches_scipy_csd_and_coherence() {
    let text = std::fs::read_to_string(data("transmissibility.csv")).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let e = evaluate(WeightingMethod::Filter);
    let h = &e.seat.unwrap().transmissibility;
    assert_eq!(h.frequency_hz.len(), rows.len());
    assert_eq!(h.segments, (4000 - 256) / 128 + 1);
    let (mut worst_h, mut worst_phase, mut worst_coh): (f64, f64, f64) = (0.0, 0.0, 0.0);
    // Bins where the floor has no power (its low-pass zero at Nyquist) carry only rounding: H1 is
    // a ratio of rounding errors there.
    let gxx_max = rows.iter().map(|r| r[4]).fold(0.0, f64::max);
    let mut compared = 0;
    for (k, r) in rows.iter().enumerate() {
        assert!((h.frequency_hz[k] - r[0]).abs() < 1e-12);
        if r[4] < 1e-12 * gxx_max {
            continue;
        }
        compared += 1;
        let dh = (h.magnitude[k] - r[1]).abs() / r[1];
        let dp = ((h.phase_deg[k] - r[2] + 540.0).rem_euclid(360.0) - 180.0).abs();
        let dc = (h.coherence[k] - r[3]).abs();
        assert!(
            dh < 1e-10,
            "{} Hz: |H1| {} vs {}",
            r[0],
            h.magnitude[k],
            r[1]
        );
        assert!(
            dp < 1e-8,
            "{} Hz: phase {} vs {}",
            r[0],
            h.phase_deg[k],
            r[2]
        );
        assert!(
            dc < 1e-10,
            "{} Hz: coherence {} vs {}",
            r[0],
            h.coherence[k],
            r[3]
        );
        worst_h = worst_h.max(dh);
        worst_phase = worst_phase.max(dp);
        worst_coh = worst_coh.max(dc);
    }
    assert!(compared >= 120, "{compared} of {} bins", rows.len());
    eprintln!(
        "H1 vs scipy ({compared} of {} bins): |H1| {worst_h:.1e} relative, phase {worst_phase:.1e}°, coherence {worst_coh:.1e}",
        rows.len()
    );
}
