//! ISO 2631-1 evaluation of recordings against closed forms: steady sines (a_w, VDV, MTVV, crest
//! factor, ratios, MSDV), a recording in g against the same in m/s², a three-axis vector sum, the
//! daily exposure against hand computation, a seat pair with a known ratio and through a known
//! filter (H1, coherence), both weighting methods against each other, and the refusals.
mod common;

use std::f64::consts::{PI, SQRT_2};

use common::assert_close;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use ride_iso::{Weighting, WeightingCurve};
use ride_time::evaluate::{
    Dose, Insufficiency, EAV_A8_M_S2, EAV_VDV_M_S1_75, ELV_A8_M_S2, ELV_VDV_M_S1_75,
    MAX_STORED_SAMPLES,
};
use ride_time::recording::{RecordingErrorKind, STANDARD_GRAVITY_M_S2};
use ride_time::{
    evaluate_recording, evaluate_series, Axis, ChannelSpec, EvaluateError, Evaluation,
    EvaluationConfig, Evaluator, Exposure, ExposureBasis, Hold, Purpose, ReadOptions,
    RecordingReader, SeatPair, TimeWarning, WeightingFilter, WeightingMethod,
};
use rustfft::num_complex::Complex64 as C64;

/// `A sin(2πf t_k + φ)`, `t_k = k/fs`.
fn sine(a: f64, f: f64, phase: f64, fs: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a * (2.0 * PI * f * k as f64 / fs + phase).sin())
        .collect()
}

/// Uniform in [0, 1) from the top 53 bits.
fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn z_channel(name: &str) -> ChannelSpec {
    ChannelSpec::new(name, Axis::Z)
}

fn config(channels: Vec<ChannelSpec>, method: WeightingMethod, settle_s: f64) -> EvaluationConfig {
    EvaluationConfig {
        method,
        settle_s,
        ..EvaluationConfig::new(channels)
    }
}

/// A CSV recording: `time_s` (round-trip digits of `k/fs`) and one column per `(header, series)`,
/// each value divided by `scale` (9.80665 for a column in g).
fn csv_text(fs: f64, columns: &[(&str, &[f64], f64)]) -> String {
    let n = columns.iter().map(|c| c.1.len()).min().unwrap();
    let mut s = String::from("time_s");
    for (h, _, _) in columns {
        s.push(',');
        s.push_str(h);
    }
    s.push('\n');
    for k in 0..n {
        s.push_str(&format!("{}", k as f64 / fs));
        for (_, x, scale) in columns {
            s.push_str(&format!(",{}", x[k] / scale));
        }
        s.push('\n');
    }
    s
}

#[test]
fn steady_sines_give_the_closed_forms_with_both_methods() {
    // z, Wk, 1 kHz, 20 s of settling then T = 60 s; whole periods in the record and in every 1 s
    // window, so the closed forms hold to rounding once the filter has settled.
    let fs = 1000.0;
    let (settle_s, t) = (20.0, 60.0);
    let n = ((settle_s + t) * fs) as usize;
    let wk = Weighting::new(WeightingCurve::Wk);
    let filter = WeightingFilter::new(WeightingCurve::Wk, fs, Hold::Foh).unwrap();
    for f in [1.0, 4.0, 8.0, 16.0] {
        let a = 1.3;
        let x = sine(a, f, 0.3, fs, n);
        for method in [WeightingMethod::Filter, WeightingMethod::Fft] {
            let e = evaluate_series(
                &[&x],
                fs,
                &config(vec![z_channel("seat")], method, settle_s),
            )
            .unwrap();
            assert_eq!(e.samples, (t * fs) as usize);
            assert!(e.warnings.is_empty(), "1 kHz > 2·f2: no warning");
            let c = &e.channels[0];
            assert_eq!((c.weighting, c.k), (WeightingCurve::Wk, 1.0));
            let w = wk.magnitude(f);
            // The target: |W(f)|·A/√2 within 1 %.
            let target = w * a / SQRT_2;
            assert_close("a_w vs |W|A/√2", c.a_w_m_s2, target, 0.01, target);
            // Exactly: the filter scales by its discrete response (the FOH's sinc²), fft by |W|.
            let gain = match method {
                WeightingMethod::Filter => filter.discrete_response(f).norm(),
                WeightingMethod::Fft => w,
            };
            let tol = match method {
                WeightingMethod::Filter => 1e-9,
                WeightingMethod::Fft => 2e-6,
            };
            let a_w = gain * a / SQRT_2;
            assert_close("a_w", c.a_w_m_s2, a_w, tol, a_w);
            let vdv = gain * a * (3.0 * t / 8.0).powf(0.25);
            assert_close("VDV = |W|A(3T/8)^¼", c.vdv_m_s1_75, vdv, tol, vdv);
            assert_close("MTVV = a_w", c.mtvv_m_s2, a_w, tol, a_w);
            assert_close("MTVV ratio", c.mtvv_ratio, 1.0, tol, 1.0);
            // A sampled peak is within 1 − cos(πf/fs) of the true one.
            assert_close("crest √2", c.crest_factor, SQRT_2, 2e-3, SQRT_2);
            assert_close("peak", c.peak_m_s2, gain * a, 2e-3, gain * a);
            // VDV/(a_w T^¼) = √2 (3/8)^¼ for a sine.
            let ratio = SQRT_2 * 0.375f64.powf(0.25);
            assert_close("VDV ratio", c.vdv_ratio, ratio, tol, ratio);
            assert!(c.basic_method_sufficient && c.insufficiency.is_empty());
            assert_eq!(c.msdv_m_s1_5, None);
        }
    }
}

#[test]
fn filter_and_fft_agree_on_steady_sines_to_the_hold_attenuation() {
    let fs = 1000.0;
    let n = (70.0 * fs) as usize;
    for (curve, axis) in [(WeightingCurve::Wk, Axis::Z), (WeightingCurve::Wd, Axis::X)] {
        let filter = WeightingFilter::new(curve, fs, Hold::Foh).unwrap();
        let w = Weighting::new(curve);
        for f in [0.5, 2.0, 6.0, 12.5, 25.0, 50.0] {
            let x = sine(1.0, f, 1.0, fs, n);
            let spec = ChannelSpec::new("c", axis);
            let by = |m| {
                evaluate_series(&[&x], fs, &config(vec![spec.clone()], m, 20.0))
                    .unwrap()
                    .channels[0]
                    .clone()
            };
            let (fl, ff) = (by(WeightingMethod::Filter), by(WeightingMethod::Fft));
            assert_eq!(fl.weighting, curve);
            // Within 1 % up to 50 Hz at 1 kHz (sinc²(0.05) = 0.9918) ...
            assert_close("filter vs fft", fl.a_w_m_s2, ff.a_w_m_s2, 0.01, ff.a_w_m_s2);
            // ... and exactly by the ratio of the filter's discrete response to W.
            let ratio = filter.discrete_response(f).norm() / w.magnitude(f);
            assert_close(
                "filter/fft = |H_d|/|W|",
                fl.a_w_m_s2 / ff.a_w_m_s2,
                ratio,
                3e-6,
                1.0,
            );
            assert_close(
                "VDV ratio",
                fl.vdv_m_s1_75 / ff.vdv_m_s1_75,
                ratio,
                1e-4,
                1.0,
            );
        }
    }
}

#[test]
fn motion_sickness_dose_of_a_sine_through_wf() {
    // Wf's slowest pole decays by 1e-12 in ~78 s: settle 100 s, then T = 200 s (40 periods).
    let fs = 20.0;
    let (settle_s, t, f, a) = (100.0, 200.0, 0.2, 0.8);
    let x = sine(a, f, 0.0, fs, ((settle_s + t) * fs) as usize);
    let spec = ChannelSpec {
        weighting: Some(WeightingCurve::Wf),
        ..ChannelSpec::new("cabin", Axis::Z)
    };
    for method in [WeightingMethod::Filter, WeightingMethod::Fft] {
        let e = evaluate_series(&[&x], fs, &config(vec![spec.clone()], method, settle_s)).unwrap();
        let c = &e.channels[0];
        assert_eq!(c.weighting, WeightingCurve::Wf);
        let w = Weighting::new(WeightingCurve::Wf).magnitude(f);
        let msdv = w * a * (t / 2.0).sqrt();
        // FOH at 20 Hz: sinc²(0.01) = 0.99967.
        assert_close(
            "MSDV = |Wf| A √(T/2)",
            c.msdv_m_s1_5.unwrap(),
            msdv,
            1e-3,
            msdv,
        );
        assert!(
            e.warnings.is_empty(),
            "Wf's f2 = 0.63 Hz is far below Nyquist"
        );
    }
}

#[test]
fn a_recording_in_g_equals_the_same_in_m_s2() {
    let fs = 500.0;
    let n = (12.0 * fs) as usize;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(14);
    let z: Vec<f64> = (0..n).map(|_| uniform(&mut rng) - 0.5).collect();
    let x: Vec<f64> = (0..n).map(|_| 0.3 * (uniform(&mut rng) - 0.5)).collect();
    let cfg = EvaluationConfig {
        seat: Some(SeatPair {
            surface: "seat_z".into(),
            base: "seat_x".into(),
            segment_samples: Some(512),
        }),
        ..EvaluationConfig::new(vec![
            ChannelSpec::new("seat_z", Axis::Z),
            ChannelSpec::new("seat_x", Axis::X),
        ])
    };
    let g = STANDARD_GRAVITY_M_S2;
    let in_g = csv_text(fs, &[("seat_z_g", &z, g), ("seat_x_g", &x, g)]);
    let in_si = csv_text(fs, &[("seat_z_m_s2", &z, 1.0), ("seat_x_m_s2", &x, 1.0)]);
    let eval = |text: &str| {
        let r = RecordingReader::new(text.as_bytes(), "rec.csv", &ReadOptions::default()).unwrap();
        evaluate_recording(r, &cfg).unwrap()
    };
    let (a, b) = (eval(&in_g), eval(&in_si));
    assert_eq!(a.samples, n);
    let close = |what: &str, p: f64, q: f64| assert_close(what, p, q, 1e-12, q.abs().max(1e-300));
    for (p, q) in a.channels.iter().zip(&b.channels) {
        close("a_w", p.a_w_m_s2, q.a_w_m_s2);
        close("VDV", p.vdv_m_s1_75, q.vdv_m_s1_75);
        close("MTVV", p.mtvv_m_s2, q.mtvv_m_s2);
        close("peak", p.peak_m_s2, q.peak_m_s2);
    }
    close("a_v", a.vector_sum.a_m_s2, b.vector_sum.a_m_s2);
    let (sa, sb) = (a.seat.unwrap(), b.seat.unwrap());
    close("SEAT%", sa.seat_percent.unwrap(), sb.seat_percent.unwrap());
    for k in 1..sa.transmissibility.magnitude.len() {
        close(
            "|H1|",
            sa.transmissibility.magnitude[k],
            sb.transmissibility.magnitude[k],
        );
    }
    // And the g file is g: its a_w is 9.80665 times that of the numbers read as m/s².
    let as_si = csv_text(fs, &[("seat_z_m_s2", &z, g), ("seat_x_m_s2", &x, g)]);
    let c = eval(&as_si);
    close(
        "g scale",
        a.channels[0].a_w_m_s2,
        g * c.channels[0].a_w_m_s2,
    );
}

#[test]
fn vector_sum_of_three_axes_with_known_parts() {
    let fs = 500.0;
    let (settle_s, t) = (20.0, 60.0);
    let n = ((settle_s + t) * fs) as usize;
    let parts = [
        ("x", Axis::X, 0.3, 2.0),
        ("y", Axis::Y, 0.2, 3.0),
        ("z", Axis::Z, 0.5, 5.0),
    ];
    let series: Vec<Vec<f64>> = parts
        .iter()
        .map(|&(_, _, a, f)| sine(a, f, 0.0, fs, n))
        .collect();
    let refs: Vec<&[f64]> = series.iter().map(|s| s.as_slice()).collect();
    let specs: Vec<ChannelSpec> = parts
        .iter()
        .map(|&(name, axis, _, _)| ChannelSpec::new(name, axis))
        .collect();
    for purpose in [Purpose::Health, Purpose::Comfort] {
        let cfg = EvaluationConfig {
            purpose,
            ..config(specs.clone(), WeightingMethod::Filter, settle_s)
        };
        let e = evaluate_series(&refs, fs, &cfg).unwrap();
        let kxy = if purpose == Purpose::Health { 1.4 } else { 1.0 };
        let mut sum2 = 0.0;
        let mut sum4 = 0.0;
        for (c, &(name, axis, a, f)) in e.channels.iter().zip(&parts) {
            let curve = if axis == Axis::Z {
                WeightingCurve::Wk
            } else {
                WeightingCurve::Wd
            };
            let k = if axis == Axis::Z { 1.0 } else { kxy };
            assert_eq!((c.name.as_str(), c.weighting, c.k), (name, curve, k));
            let a_w = Weighting::new(curve).magnitude(f) * a / SQRT_2;
            assert_close("a_w", c.a_w_m_s2, a_w, 1e-3, a_w);
            sum2 += (k * a_w).powi(2);
            sum4 += (k * c.vdv_m_s1_75).powi(4);
        }
        let a_v = sum2.sqrt();
        let vs = &e.vector_sum;
        assert_eq!(vs.basis, ExposureBasis::VectorSum);
        assert_close("a_v = √Σ(k a_w)²", vs.a_m_s2, a_v, 1e-3, a_v);
        assert_close(
            "VDV_v = (Σ(k VDV)⁴)^¼",
            vs.vdv_m_s1_75,
            sum4.powf(0.25),
            1e-14,
            1.0,
        );
        // Exactly from the parts reported.
        let exact: f64 = e
            .channels
            .iter()
            .map(|c| (c.k * c.a_w_m_s2).powi(2))
            .sum::<f64>()
            .sqrt();
        assert_close("a_v from parts", vs.a_m_s2, exact, 1e-15, exact);
        let highest = e
            .channels
            .iter()
            .map(|c| c.k * c.a_w_m_s2)
            .fold(0.0, f64::max);
        assert_eq!(e.highest_axis.a_m_s2, highest);
        assert!(vs.a_m_s2 >= e.highest_axis.a_m_s2);
        // The exposure defaults to the evaluated duration: VDV unscaled, A(8) = a √(T/8 h).
        assert_eq!(vs.exposure_s, t);
        assert_close(
            "VDV_exp",
            vs.vdv_exposure_m_s1_75,
            vs.vdv_m_s1_75,
            1e-15,
            1.0,
        );
        let a8 = vs.a_m_s2 * (t / 28800.0).sqrt();
        assert_close("A(8)", vs.a8_m_s2, a8, 1e-15, 1.0);
    }
    // A named subset.
    let cfg = EvaluationConfig {
        vector_sum: Some(vec!["z".into(), "x".into()]),
        ..config(specs, WeightingMethod::Filter, settle_s)
    };
    let e = evaluate_series(&refs, fs, &cfg).unwrap();
    assert_eq!(
        e.vector_sum.channels,
        vec!["z".to_string(), "x".to_string()]
    );
    let (x, z) = (&e.channels[0], &e.channels[2]);
    let a_v = ((1.4 * x.a_w_m_s2).powi(2) + z.a_w_m_s2.powi(2)).sqrt();
    assert_close("a_v of z and x", e.vector_sum.a_m_s2, a_v, 1e-15, a_v);
}

#[test]
fn daily_exposure_against_hand_computation() {
    assert_eq!(
        (EAV_A8_M_S2, ELV_A8_M_S2, EAV_VDV_M_S1_75, ELV_VDV_M_S1_75),
        (0.5, 1.15, 9.1, 21.0)
    );
    // z: k 1, a_w 0.6 m/s², VDV 5 m/s^1.75; x: k 1.4, a_w 0.3, VDV 3; measured 1 h, exposed 4 h.
    let doses = [
        Dose {
            k: 1.0,
            a_w_m_s2: 0.6,
            vdv_m_s1_75: 5.0,
        },
        Dose {
            k: 1.4,
            a_w_m_s2: 0.3,
            vdv_m_s1_75: 3.0,
        },
    ];
    let names = vec!["z".to_string(), "x".to_string()];
    let v = Exposure::new(
        ExposureBasis::VectorSum,
        names.clone(),
        &doses,
        3600.0,
        4.0 * 3600.0,
    );
    // a_v = √(0.6² + 0.42²) = √0.5364 = 0.732393…; A(8) = a_v·√(4/8) = √0.2682 = 0.517880…
    assert_close("a_v", v.a_m_s2, 0.536_4f64.sqrt(), 1e-15, 1.0);
    assert_close("A(8)", v.a8_m_s2, 0.268_2f64.sqrt(), 1e-15, 1.0);
    assert!(v.a8.exceeds_eav && !v.a8.exceeds_elv);
    // T at the EAV: 8 h·(0.5/a_v)² = 8·0.25/0.5364 = 3.728560776… h; at the ELV 8·1.3225/0.5364.
    assert_close(
        "h to EAV",
        v.a8.hours_to_eav.unwrap(),
        2.0 / 0.5364,
        1e-14,
        1.0,
    );
    assert_close(
        "h to ELV",
        v.a8.hours_to_elv.unwrap(),
        8.0 * 1.3225 / 0.5364,
        1e-14,
        1.0,
    );
    // VDV = (5⁴ + 4.2⁴)^¼ = 936.1696^¼ = 5.531437…; over 4 h: ×4^¼ = 7.822667…
    let vdv = 936.169_6f64.powf(0.25);
    assert_close("VDV", v.vdv_m_s1_75, vdv, 1e-15, 1.0);
    assert_close("VDV 4 h", v.vdv_exposure_m_s1_75, vdv * SQRT_2, 1e-14, 1.0);
    assert!(!v.vdv.exceeds_eav && !v.vdv.exceeds_elv);
    // T at 9.1: 1 h·9.1⁴/936.1696 = 6857.4961/936.1696 = 7.32506 h; at 21: 194481/936.1696 h.
    assert_close(
        "h to VDV EAV",
        v.vdv.hours_to_eav.unwrap(),
        6857.4961 / 936.1696,
        1e-13,
        1.0,
    );
    assert_close(
        "h to VDV ELV",
        v.vdv.hours_to_elv.unwrap(),
        194481.0 / 936.1696,
        1e-12,
        1.0,
    );
    // The Directive's highest axis: max(0.6, 1.4·0.3) = 0.6, A(8) = 0.6·√0.5 = 0.42426… (below).
    let h = Exposure::new(
        ExposureBasis::HighestAxis,
        names,
        &doses,
        3600.0,
        4.0 * 3600.0,
    );
    assert_eq!((h.a_m_s2, h.vdv_m_s1_75), (0.6, 5.0));
    assert_close("A(8) highest", h.a8_m_s2, 0.6 * 0.5f64.sqrt(), 1e-15, 1.0);
    assert!(!h.a8.exceeds_eav);
    assert_close(
        "h to EAV",
        h.a8.hours_to_eav.unwrap(),
        8.0 * 0.25 / 0.36,
        1e-14,
        1.0,
    );
    // No vibration: never reached.
    let quiet = Exposure::new(
        ExposureBasis::VectorSum,
        vec!["z".into()],
        &[Dose {
            k: 1.0,
            a_w_m_s2: 0.0,
            vdv_m_s1_75: 0.0,
        }],
        60.0,
        60.0,
    );
    assert_eq!(
        (quiet.a8.hours_to_eav, quiet.vdv.hours_to_elv),
        (None, None)
    );
    assert!(!quiet.a8.exceeds_eav);

    // Through the evaluator: a steady sine over an 8 h exposure has A(8) = a_w, and the VDV over
    // 8 h is the measured one times (8 h / T)^¼.
    let fs = 400.0;
    let x = sine(2.0, 4.0, 0.0, fs, (80.0 * fs) as usize);
    let cfg = EvaluationConfig {
        exposure_hours: Some(8.0),
        ..config(vec![z_channel("seat")], WeightingMethod::Filter, 20.0)
    };
    let e = evaluate_series(&[&x], fs, &cfg).unwrap();
    let c = &e.channels[0];
    assert_close("A(8) = a_w", e.vector_sum.a8_m_s2, c.a_w_m_s2, 1e-15, 1.0);
    let vdv8 = c.vdv_m_s1_75 * (28800.0f64 / 60.0).powf(0.25);
    assert_close(
        "VDV(8 h)",
        e.vector_sum.vdv_exposure_m_s1_75,
        vdv8,
        1e-14,
        vdv8,
    );
    assert!(e.vector_sum.a8.exceeds_eav && e.vector_sum.a8.exceeds_elv);
    assert_eq!(e.vector_sum.a8_m_s2, e.highest_axis.a8_m_s2);
}

#[test]
fn a_seat_pair_with_a_known_ratio() {
    let fs = 200.0;
    let n = (120.0 * fs) as usize;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let floor: Vec<f64> = (0..n).map(|_| uniform(&mut rng) - 0.5).collect();
    let r = 0.8;
    let seat: Vec<f64> = floor.iter().map(|x| r * x).collect();
    let cfg = EvaluationConfig {
        seat: Some(SeatPair {
            surface: "seat".into(),
            base: "floor".into(),
            segment_samples: Some(400),
        }),
        ..EvaluationConfig::new(vec![z_channel("seat"), z_channel("floor")])
    };
    let e = evaluate_series(&[&seat, &floor], fs, &cfg).unwrap();
    // At 200 Hz the Wk filters warn (f2 = 100 Hz at Nyquist), and say so once per curve.
    assert_eq!(e.warnings.len(), 1);
    assert!(matches!(
        e.warnings[0],
        TimeWarning::WeightingAboveNyquist {
            curve: WeightingCurve::Wk,
            ..
        }
    ));
    let s = e.seat.unwrap();
    assert_eq!((s.surface.as_str(), s.base.as_str()), ("seat", "floor"));
    assert_close("SEAT%", s.seat_percent.unwrap(), 100.0 * r, 1e-12, 100.0);
    let h = &s.transmissibility;
    assert_eq!(h.segment_samples, 400);
    assert_eq!(h.segments, (n - 400) / 200 + 1);
    assert_eq!(h.frequency_hz.len(), 201);
    assert_close("Δf", h.frequency_hz[1], 0.5, 1e-15, 1.0);
    for k in 1..h.frequency_hz.len() {
        assert_close("|H1| = ratio", h.magnitude[k], r, 1e-12, 1.0);
        assert_close("phase 0", h.phase_deg[k], 0.0, 1e-9, 1.0);
        assert_close("coherence 1", h.coherence[k], 1.0, 1e-12, 1.0);
    }
}

/// A biquad `H(z) = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)`: the bilinear transform of a
/// damped oscillator `ω0²/(s² + 2ζω0 s + ω0²)` (no pre-warping; the test uses the discrete `H`).
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    fn oscillator(f0: f64, zeta: f64, fs: f64) -> Self {
        let w0 = 2.0 * PI * f0;
        let c = 2.0 * fs;
        let d = c * c + 2.0 * zeta * w0 * c + w0 * w0;
        let g = w0 * w0 / d;
        Biquad {
            b: [g, 2.0 * g, g],
            a: [
                (2.0 * w0 * w0 - 2.0 * c * c) / d,
                (c * c - 2.0 * zeta * w0 * c + w0 * w0) / d,
            ],
        }
    }

    fn filter(&self, x: &[f64]) -> Vec<f64> {
        let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
        x.iter()
            .map(|&x0| {
                let y0 = self.b[0] * x0 + self.b[1] * x1 + self.b[2] * x2
                    - self.a[0] * y1
                    - self.a[1] * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect()
    }

    fn response(&self, f: f64, fs: f64) -> C64 {
        let z1 = C64::from_polar(1.0, -2.0 * PI * f / fs);
        let z2 = z1 * z1;
        (self.b[0] + self.b[1] * z1 + self.b[2] * z2) / (1.0 + self.a[0] * z1 + self.a[1] * z2)
    }
}

#[test]
fn transmissibility_through_a_known_filter() {
    // White floor noise at 200 Hz for 10 min; the seat is the floor through a 4 Hz, ζ = 0.3
    // oscillator (discrete, so its H is exact at the samples).
    let fs = 200.0;
    let n = (600.0 * fs) as usize;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2631);
    let floor: Vec<f64> = (0..n).map(|_| 2.0 * uniform(&mut rng) - 1.0).collect();
    let biquad = Biquad::oscillator(4.0, 0.3, fs);
    let seat = biquad.filter(&floor);
    let cfg = EvaluationConfig {
        seat: Some(SeatPair {
            surface: "seat".into(),
            base: "floor".into(),
            segment_samples: None,
        }),
        ..EvaluationConfig::new(vec![z_channel("seat"), z_channel("floor")])
    };
    let e = evaluate_series(&[&seat, &floor], fs, &cfg).unwrap();
    let h = &e.seat.unwrap().transmissibility;
    // The default segment: 4 s = 800 samples, 0.25 Hz.
    assert_eq!(h.segment_samples, 800);
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    for k in 1..h.frequency_hz.len() {
        let f = h.frequency_hz[k];
        if h.coherence[k] < 0.99 {
            continue;
        }
        let want = biquad.response(f, fs);
        let dev = (h.magnitude[k] - want.norm()) / want.norm();
        worst = worst.max(dev.abs());
        assert!(
            dev.abs() < 0.01,
            "{f} Hz: |H1| {} vs |H| {}",
            h.magnitude[k],
            want.norm()
        );
        let dphase = (h.phase_deg[k] - want.arg().to_degrees() + 540.0).rem_euclid(360.0) - 180.0;
        assert!(
            dphase.abs() < 1.0,
            "{f} Hz: phase {} vs {}",
            h.phase_deg[k],
            want.arg().to_degrees()
        );
        checked += 1;
    }
    // Coherent from DC to well above the resonance.
    assert!(
        checked > 200,
        "only {checked} coherent bins (worst {worst:e})"
    );
    eprintln!("H1 vs the biquad: {checked} bins with γ² ≥ 0.99, worst |H1| deviation {worst:.2e}");
}

#[test]
fn the_basic_method_is_insufficient_for_shocks() {
    // A quiet 1 Hz sine with one half-sine shock: crest factor, MTVV and VDV ratios all high.
    let fs = 500.0;
    let n = (60.0 * fs) as usize;
    let mut x = sine(0.1, 1.0, 0.0, fs, n);
    for (k, v) in x.iter_mut().enumerate().skip(30 * 500).take(50) {
        *v += 30.0 * (PI * (k - 15000) as f64 / 50.0).sin();
    }
    let e = evaluate_series(
        &[&x],
        fs,
        &config(vec![z_channel("seat")], WeightingMethod::Filter, 0.0),
    )
    .unwrap();
    let c = &e.channels[0];
    assert!(!c.basic_method_sufficient);
    assert!(
        c.crest_factor > 9.0 && c.mtvv_ratio > 1.5 && c.vdv_ratio > 1.75,
        "{c:?}"
    );
    assert!(matches!(
        c.insufficiency[..],
        [
            Insufficiency::CrestFactor { .. },
            Insufficiency::MtvvRatio { .. },
            Insufficiency::VdvRatio { .. }
        ]
    ));
    assert_eq!(c.mtvv_ratio, c.mtvv_m_s2 / c.a_w_m_s2);
    assert_eq!(c.crest_factor, c.peak_m_s2 / c.a_w_m_s2);
}

#[test]
fn streaming_rows_equal_the_series_evaluation() {
    let fs = 250.0;
    let n = (10.0 * fs) as usize;
    let x = sine(1.0, 3.0, 0.2, fs, n);
    let y = sine(0.5, 7.0, 0.1, fs, n);
    let cfg = config(
        vec![
            ChannelSpec::new("a", Axis::Z),
            ChannelSpec::new("b", Axis::Y),
        ],
        WeightingMethod::Filter,
        1.0,
    );
    let mut ev = Evaluator::new(fs, &cfg).unwrap();
    assert_eq!(ev.channel_names(), vec!["a", "b"]);
    for k in 0..n {
        ev.push(&[x[k], y[k]]).unwrap();
    }
    assert_eq!(ev.rows(), n);
    let a: Evaluation = ev.finish().unwrap();
    let b = evaluate_series(&[&x, &y], fs, &cfg).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.samples, n - 250);
}

#[test]
fn refusals() {
    let fs = 100.0;
    let x = vec![0.1; 300];
    let ok = |cfg: &EvaluationConfig| evaluate_series(&[&x], fs, cfg);
    let base = config(vec![z_channel("seat")], WeightingMethod::Filter, 0.0);
    assert!(ok(&base).is_ok());
    assert_eq!(
        Evaluator::new(0.0, &base).unwrap_err(),
        EvaluateError::SamplingRate { fs_hz: 0.0 }
    );
    let e = Evaluator::new(fs, &EvaluationConfig::new(vec![])).unwrap_err();
    assert_eq!(e, EvaluateError::NoChannel);
    let two = EvaluationConfig::new(vec![z_channel("a"), z_channel("a")]);
    assert!(matches!(
        Evaluator::new(fs, &two).unwrap_err(),
        EvaluateError::DuplicateChannel { .. }
    ));
    for k in [0.0, -1.0, f64::NAN] {
        let cfg = EvaluationConfig::new(vec![ChannelSpec {
            k: Some(k),
            ..z_channel("a")
        }]);
        assert!(matches!(
            Evaluator::new(fs, &cfg).unwrap_err(),
            EvaluateError::Multiplier { .. }
        ));
    }
    for settle_s in [-1.0, f64::INFINITY] {
        let cfg = EvaluationConfig {
            settle_s,
            ..base.clone()
        };
        assert!(matches!(
            ok(&cfg).unwrap_err(),
            EvaluateError::Settle { .. }
        ));
    }
    for hours in [0.0, f64::NAN] {
        let cfg = EvaluationConfig {
            exposure_hours: Some(hours),
            ..base.clone()
        };
        assert!(matches!(
            ok(&cfg).unwrap_err(),
            EvaluateError::ExposureHours { .. }
        ));
    }
    let cfg = EvaluationConfig {
        vector_sum: Some(vec![]),
        ..base.clone()
    };
    assert_eq!(ok(&cfg).unwrap_err(), EvaluateError::EmptyVectorSum);
    let cfg = EvaluationConfig {
        vector_sum: Some(vec!["nope".into()]),
        ..base.clone()
    };
    let e = ok(&cfg).unwrap_err();
    assert!(
        matches!(&e, EvaluateError::UnknownChannel { name, known, .. }
        if name == "nope" && known == &["seat".to_string()]),
        "{e}"
    );
    let pair = |surface: &str, base_name: &str, segment| EvaluationConfig {
        seat: Some(SeatPair {
            surface: surface.into(),
            base: base_name.into(),
            segment_samples: segment,
        }),
        ..EvaluationConfig::new(vec![z_channel("seat"), z_channel("floor")])
    };
    let xs = [&x[..], &x[..]];
    let e = evaluate_series(&xs, fs, &pair("seat", "seat", None)).unwrap_err();
    assert!(matches!(e, EvaluateError::SeatPairSameChannel { .. }));
    let e = evaluate_series(&xs, fs, &pair("seat", "cabin", None)).unwrap_err();
    assert!(
        matches!(
            e,
            EvaluateError::UnknownChannel {
                context: "seat base",
                ..
            }
        ),
        "{e}"
    );
    let e = evaluate_series(&xs, fs, &pair("seat", "floor", Some(7))).unwrap_err();
    assert_eq!(e, EvaluateError::SegmentLength { segment_samples: 7 });
    // 300 samples and a default 4 s (400-sample) segment.
    let e = evaluate_series(&xs, fs, &pair("seat", "floor", None)).unwrap_err();
    assert_eq!(
        e,
        EvaluateError::SegmentTooLong {
            segment_samples: 400,
            samples: 300
        }
    );
    // Fewer evaluated samples than one 1 s window (after the settle time).
    let cfg = EvaluationConfig {
        settle_s: 2.5,
        ..base.clone()
    };
    assert_eq!(
        ok(&cfg).unwrap_err(),
        EvaluateError::TooFewSamples {
            found: 50,
            needed: 100
        }
    );
    // The recording's channel names.
    let text = "time_s,seat_g\n".to_string()
        + &(0..200)
            .map(|k| format!("{},0.1\n", k as f64 / 100.0))
            .collect::<String>();
    let r = RecordingReader::new(text.as_bytes(), "rec.csv", &ReadOptions::default()).unwrap();
    let e = evaluate_recording(r, &EvaluationConfig::new(vec![z_channel("floor")])).unwrap_err();
    assert!(
        matches!(&e, EvaluateError::UnknownChannel { context: "channel", name, .. } if name == "floor"),
        "{e}"
    );
    // Recording errors come through with their place.
    let bad = text.replace("\n1.5,0.1\n", "\n1.5,x\n");
    let r = RecordingReader::new(bad.as_bytes(), "rec.csv", &ReadOptions::default()).unwrap();
    match evaluate_recording(r, &EvaluationConfig::new(vec![z_channel("seat")])).unwrap_err() {
        EvaluateError::Recording(e) => {
            assert_eq!((e.line, e.column), (152, 2));
            assert!(matches!(e.kind, RecordingErrorKind::NotANumber { .. }));
        }
        e => panic!("{e}"),
    }
    // The fft method's size limit (checked while pushing, before storing).
    let mut ev = Evaluator::new(
        fs,
        &config(
            vec![z_channel("seat"), z_channel("floor")],
            WeightingMethod::Fft,
            0.0,
        ),
    )
    .unwrap();
    let mut result = Ok(());
    for _ in 0..MAX_STORED_SAMPLES / 2 + 1 {
        result = ev.push(&[0.0, 0.0]);
        if result.is_err() {
            break;
        }
    }
    assert_eq!(
        result.unwrap_err(),
        EvaluateError::TooLarge {
            max_values: MAX_STORED_SAMPLES,
            channels: 2
        }
    );
}

#[test]
fn oversampling_a_recording_joined_by_straight_lines_changes_nothing() {
    // Why the filter method does not oversample a recording: the FOH filter at fs and the FOH
    // filter at 4·fs fed the same samples joined by straight lines are the exact response to one
    // piecewise-linear input, so they agree at the samples to rounding (and both carry sinc²).
    let fs = 200.0;
    let k = 4;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    let x: Vec<f64> = (0..4000).map(|_| uniform(&mut rng) - 0.5).collect();
    let mut coarse = WeightingFilter::new(WeightingCurve::Wk, fs, Hold::Foh)
        .unwrap()
        .bank(1);
    let mut fine = WeightingFilter::new(WeightingCurve::Wk, k as f64 * fs, Hold::Foh)
        .unwrap()
        .bank(1);
    let (mut yc, mut yf) = ([0.0], [0.0]);
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for i in 0..x.len() {
        coarse.process(&[x[i]], &mut yc);
        if i == 0 {
            fine.process(&[x[0]], &mut yf);
        } else {
            for j in 1..=k {
                let u = x[i - 1] + (x[i] - x[i - 1]) * j as f64 / k as f64;
                fine.process(&[u], &mut yf);
            }
        }
        worst = worst.max((yc[0] - yf[0]).abs());
        scale = scale.max(yc[0].abs());
    }
    assert!(worst <= 1e-11 * scale, "{worst:e} of {scale:e}");
}
