//! ISO 2631-1 weighting in the time domain: the discretised filter against the continuous
//! weighting, analytic sine cases for the metrics, the running RMS against a naive oracle,
//! oversampling, FFT weighting and the Nyquist warning. Nothing here uses ride-freq: the model's
//! transmissibility comes from the dense solve in `common`.
mod common;

use std::f64::consts::{PI, SQRT_2};

use common::{assert_close, sinc, transmissibility};
use ride_iso::{Weighting, WeightingCurve};
use ride_model::{presets, Roles};
use ride_time::{
    weight_fft, Discretised, Excitation, Extension, Hold, RunningRms, SimulationOptions, Sine,
    TimeError, TimeWarning, WeightedMetrics, WeightedSimulation, WeightingFilter,
};
use rustfft::num_complex::Complex64 as C64;

/// `Σ_m K(f/fs + m)·W(f + m·fs)` over `|m| ≤ 4000`: the hold's images summed, from the continuous
/// weighting only (independent of the discretisation).
fn image_sum(w: &Weighting, f: f64, fs: f64, hold: Hold) -> C64 {
    let x = f / fs;
    (-4000i32..=4000)
        .map(|m| {
            let xm = x + m as f64;
            let k = match hold {
                Hold::Foh => C64::new(sinc(xm) * sinc(xm), 0.0),
                Hold::Zoh => C64::from_polar(sinc(xm), -PI * xm),
            };
            k * w.response(f + m as f64 * fs)
        })
        .sum()
}

/// A sampled sine `A sin(2πf t_k + φ)`.
fn sine(a: f64, f: f64, phase: f64, fs: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a * (2.0 * PI * f * k as f64 / fs + phase).sin())
        .collect()
}

/// Runs `input` through one filter instance, returning the weighted series.
fn filtered(filter: &WeightingFilter, input: &[f64]) -> Vec<f64> {
    let mut bank = filter.bank(1);
    let mut out = [0.0];
    input
        .iter()
        .map(|&a| {
            bank.process(&[a], &mut out);
            out[0]
        })
        .collect()
}

#[test]
fn discrete_response_equals_the_image_sum_of_the_continuous_weighting() {
    // Two independent formulas for the same thing: C(zI − Φ)⁻¹(Γ₀ + zΓ₁) from the exponential, and
    // the hold's kernel times W at every image. FOH images fall off as 1/m⁴ or faster, ZOH's as 1/m³
    // (Wj, without the transition, is the slowest): the truncated sum is good to ~1e-10 and ~1e-7.
    for curve in WeightingCurve::ALL {
        let w = Weighting::new(curve);
        let peak = (1..400)
            .map(|i| w.magnitude(0.01 * 1.03f64.powi(i)))
            .fold(0.0, f64::max);
        for fs in [200.0, 800.0, 4000.0] {
            for (hold, tol) in [(Hold::Foh, 1e-9), (Hold::Zoh, 2e-7)] {
                let filter = WeightingFilter::new(curve, fs, hold).unwrap();
                for f in [0.05, 0.3, 1.0, 2.5, 6.3, 16.0, 40.0, 80.0, 99.0] {
                    let got = filter.discrete_response(f);
                    let want = image_sum(&w, f, fs, hold);
                    assert!(
                        (got - want).norm() <= tol * peak,
                        "{curve} {hold:?} fs {fs} f {f}: {got} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn steady_state_sine_through_the_filter_is_the_discrete_response_and_w_times_the_hold() {
    // A sampled sine of amplitude A: after the transient, every sample equals
    // A·Im[H_d(f) e^{j(2πf t_k + φ)}], and the RMS over whole periods is |H_d|·A/√2. At f ≪ fs the
    // images vanish and |H_d| = |W(f)|·sinc²(f/fs) (FOH's known attenuation).
    let fs = 1000.0;
    let a = 0.7;
    for curve in [WeightingCurve::Wk, WeightingCurve::Wd, WeightingCurve::Wb] {
        let w = Weighting::new(curve);
        let filter = WeightingFilter::new(curve, fs, Hold::Foh).unwrap();
        for f in [0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 50.0] {
            let settle = 20_000; // 20 s: the slowest pole (0.4 Hz high-pass) decays below 1e-15.
            let n = settle + 4 * 1000; // then 4 s, a whole number of periods at every f above
            let phase = 0.3;
            let out = filtered(&filter, &sine(a, f, phase, fs, n));
            let hd = filter.discrete_response(f);
            let mut worst: f64 = 0.0;
            let mut ms = 0.0;
            for (k, y) in out.iter().enumerate().skip(settle) {
                let want = (hd * C64::from_polar(a, 2.0 * PI * f * k as f64 / fs + phase)).im;
                worst = worst.max((y - want).abs());
                ms += y * y;
            }
            assert!(worst <= 1e-10 * a, "{curve} {f} Hz: sample error {worst:e}");
            let rms = (ms / (n - settle) as f64).sqrt();
            assert_close(
                &format!("{curve} {f} Hz RMS vs |H_d| A/√2"),
                rms,
                hd.norm() * a / SQRT_2,
                1e-10,
                a,
            );
            let x = f / fs;
            assert_close(
                &format!("{curve} {f} Hz RMS vs |W| sinc² A/√2"),
                rms,
                w.magnitude(f) * sinc(x) * sinc(x) * a / SQRT_2,
                2e-7,
                a,
            );
        }
    }
}

#[test]
fn one_filter_instance_per_channel() {
    // A bank of three channels equals three single filters, bit for bit, and is linear.
    let filter = WeightingFilter::new(WeightingCurve::Wk, 200.0, Hold::Foh).unwrap();
    let inputs: Vec<Vec<f64>> = vec![
        sine(1.0, 3.0, 0.0, 200.0, 2000),
        sine(0.2, 11.0, 1.0, 200.0, 2000),
        sine(5.0, 0.7, 2.0, 200.0, 2000),
    ];
    let single: Vec<Vec<f64>> = inputs.iter().map(|x| filtered(&filter, x)).collect();
    let mut bank = filter.bank(3);
    assert_eq!(bank.channels(), 3);
    let mut out = [0.0; 3];
    for k in 0..2000 {
        bank.process(&[inputs[0][k], inputs[1][k], inputs[2][k]], &mut out);
        for c in 0..3 {
            assert_eq!(out[c], single[c][k], "channel {c} sample {k}");
        }
    }
    // Linearity: 2·x₀ − x₁ gives 2·y₀ − y₁ (to rounding).
    let combo: Vec<f64> = (0..2000)
        .map(|k| 2.0 * inputs[0][k] - inputs[1][k])
        .collect();
    for (k, y) in filtered(&filter, &combo).iter().enumerate() {
        assert_close(
            "linearity",
            *y,
            2.0 * single[0][k] - single[1][k],
            1e-12,
            3.0,
        );
    }
    // reset() starts again from rest.
    bank.reset();
    bank.process(&[inputs[0][0], inputs[1][0], inputs[2][0]], &mut out);
    assert_eq!(out, [single[0][0], single[1][0], single[2][0]]);
}

#[test]
fn vdv_crest_factor_and_mtvv_of_a_sine() {
    // A sine of amplitude A over T (whole periods, at least 5 samples per period): RMS A/√2,
    // VDV = A·(3T/8)^¼ (Σ sin⁴ over whole periods is exactly 3N/8), crest factor √2 when a
    // sample falls on the crest (f = fs/8), MTVV = RMS when the 1 s window holds whole periods.
    let fs = 200.0;
    let a = 1.7;
    let f = fs / 8.0; // 25 Hz: 25 periods per 1 s window
    let t = 12.0;
    let n = (t * fs) as usize;
    let series = sine(a, f, 0.0, fs, n);
    let mut m = WeightedMetrics::new(1, 0, fs).unwrap();
    for (k, v) in series.iter().enumerate() {
        m.observe(k, &[*v]);
    }
    let s = m.summary(Roles::default()).unwrap();
    assert_eq!(s.samples, n);
    assert_eq!(s.mtvv_window_samples, 200);
    assert_close("RMS", s.rms_m_s2[0], a / SQRT_2, 1e-13, a);
    assert_close(
        "VDV",
        s.vdv_m_s175[0],
        a * (3.0 * t / 8.0).powf(0.25),
        1e-13,
        a,
    );
    assert_close("crest factor", s.crest_factor[0], SQRT_2, 1e-13, 1.0);
    assert_close("peak", s.peak_m_s2[0], a, 1e-13, a);
    assert_close("MTVV", s.mtvv_m_s2.unwrap()[0], a / SQRT_2, 1e-13, a);

    // A sine whose period does not divide the window: MTVV is the largest 1 s mean square, a little
    // above the RMS; the exact value is max over t0 of 1/2 − sin(2πfτ)cos(2πf(2t0 − τ))/(4πfτ).
    let f = 1.3;
    let series = sine(1.0, f, 0.0, 10_000.0, 200_000);
    let mut m = WeightedMetrics::new(1, 0, 10_000.0).unwrap();
    for (k, v) in series.iter().enumerate() {
        m.observe(k, &[*v]);
    }
    let s = m.summary(Roles::default()).unwrap();
    let exact = (0.5 + (2.0 * PI * f).sin().abs() / (4.0 * PI * f)).sqrt();
    assert_close(
        "MTVV of a 1.3 Hz sine",
        s.mtvv_m_s2.as_ref().unwrap()[0],
        exact,
        1e-6,
        1.0,
    );
    assert!(s.mtvv_m_s2.as_ref().unwrap()[0] > s.rms_m_s2[0]);
}

#[test]
fn mtvv_of_a_burst_is_the_burst_rms() {
    // 2 s of rest, a 3 s burst of a 2 Hz sine, 2 s of rest: the 1 s running RMS peaks at the
    // burst's RMS A/√2 (windows inside the burst), while the record's RMS is A/√2·√(3/7).
    let fs = 400.0;
    let a = 2.5;
    let series: Vec<f64> = (0..(7.0 * fs) as usize)
        .map(|k| {
            let t = k as f64 / fs;
            if (2.0..5.0).contains(&t) {
                a * (2.0 * PI * 2.0 * t).sin()
            } else {
                0.0
            }
        })
        .collect();
    let mut m = WeightedMetrics::new(1, 0, fs).unwrap();
    for (k, v) in series.iter().enumerate() {
        m.observe(k, &[*v]);
    }
    let s = m.summary(Roles::default()).unwrap();
    assert_close("burst MTVV", s.mtvv_m_s2.unwrap()[0], a / SQRT_2, 1e-12, a);
    assert_close(
        "record RMS",
        s.rms_m_s2[0],
        a / SQRT_2 * (3.0f64 / 7.0).sqrt(),
        1e-12,
        a,
    );
    // An exponential-window running RMS would not reach the burst RMS this way; ride uses the
    // linear window of ISO 2631-1 eq. (2): a 1 s window that starts at the burst's start ends at
    // an MTVV equal to the burst RMS exactly (whole periods).
}

#[test]
fn running_rms_equals_the_naive_window_and_does_not_drift() {
    // Naive oracle: recompute the window's mean square at every sample (O(W) per sample).
    let window = 37;
    let mut state = 0x1234_5678_9abc_def0u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let series: Vec<f64> = (0..5000).map(|_| next()).collect();
    let mut run = RunningRms::new(window);
    let mut best: f64 = 0.0;
    for (k, &v) in series.iter().enumerate() {
        run.push(v);
        if k + 1 >= window {
            let naive = (series[k + 1 - window..=k]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                / window as f64)
                .sqrt();
            best = best.max(naive);
            assert_close("running RMS", run.current().unwrap(), naive, 1e-13, 1.0);
        } else {
            assert_eq!(run.current(), None);
            assert_eq!(run.max(), None);
        }
    }
    assert_close("MTVV", run.max().unwrap(), best, 1e-13, 1.0);

    // A long loud record followed by a quiet second: a running sum that only adds and subtracts
    // would carry the loud part's rounding (~1e6 · 1e-16 · 1e6) into the quiet window; the
    // re-summation at every wrap of the ring keeps the quiet RMS exact.
    let fs = 200;
    let mut run = RunningRms::new(fs);
    for k in 0..1_000_000 {
        run.push(1e3 * (0.1 * k as f64).sin());
    }
    for k in 0..fs {
        run.push(1e-3 * if k % 2 == 0 { 1.0 } else { -1.0 });
    }
    assert_close("quiet window", run.current().unwrap(), 1e-3, 1e-12, 1e-3);
}

#[test]
fn mtvv_is_none_when_the_window_is_shorter_than_the_integration_time() {
    let mut m = WeightedMetrics::new(2, 10, 100.0).unwrap();
    for k in 0..105 {
        m.observe(k, &[1.0, 2.0]);
    }
    let s = m.summary(Roles::default()).unwrap();
    assert_eq!(s.samples, 95);
    assert_eq!(s.mtvv_m_s2, None);
    assert_eq!(s.rms_m_s2, vec![1.0, 2.0]);
    assert!(WeightedMetrics::new(1, 0, 100.0)
        .unwrap()
        .summary(Roles::default())
        .is_none());
    assert!(matches!(
        WeightedMetrics::with_integration_time(1, 0, 100.0, f64::NAN),
        Err(TimeError::IntegrationTime(t)) if t.is_nan()
    ));
    assert_eq!(
        WeightedMetrics::with_integration_time(1, 0, 100.0, -1.0).unwrap_err(),
        TimeError::IntegrationTime(-1.0)
    );
    assert_eq!(
        WeightedMetrics::new(1, 0, 0.0).unwrap_err(),
        TimeError::SamplingRate(0.0)
    );
}

#[test]
fn seat_percent_is_griffins_ratio_of_weighted_rms() {
    let model = presets::paper_8dof();
    let roles = model.roles();
    let (st, cf) = (roles.seat_surface.unwrap(), roles.seat_base.unwrap());
    let mut m = WeightedMetrics::new(model.len(), 0, 100.0).unwrap();
    let mut row = vec![0.0; model.len()];
    for k in 0..300 {
        let s = if k % 2 == 0 { 1.0 } else { -1.0 };
        row[st] = 0.6 * s;
        row[cf] = 0.8 * s;
        m.observe(k, &row);
    }
    let s = m.summary(roles).unwrap();
    assert_close("SEAT%", s.seat_percent.unwrap(), 75.0, 1e-13, 100.0);
    assert_eq!(m.summary(Roles::default()).unwrap().seat_percent, None);
}

/// Weighted RMS of every DOF over the last `measure` output samples of a sine road.
fn weighted_sine_rms(
    options: &SimulationOptions,
    sine: &Sine,
    n: usize,
    measure: usize,
) -> (Vec<f64>, WeightedSimulation) {
    let model = presets::paper_8dof();
    let sim = WeightedSimulation::new(&model, options).unwrap();
    let exc = Excitation::Sine(*sine);
    let road = exc.samples(sim.simulation_fs_hz(), sim.simulation_samples(n));
    let mut m = WeightedMetrics::new(model.len(), n - measure, options.fs_hz).unwrap();
    let count = sim.simulate(road, |s, w| m.observe(s.index, w.unwrap()));
    assert_eq!(count, n);
    (m.summary(model.roles()).unwrap().rms_m_s2, sim)
}

#[test]
fn weighted_rms_of_a_sine_through_the_model() {
    // Road y = A sin(2πft): the steady acceleration of DOF d is |G_d(f)|·A with G = −ω²H (dense
    // solve in `common`), the model's FOH road kernel sinc²(f/fs'), and the weighting filter's
    // discrete response: a_w,rms = |H_d(f)|·|G_d(f)|·sinc²(f/fs')·A/√2 (fs' = K·fs). The model's
    // own images are negligible above the seat base, so the upper body is held to 1e-6.
    let model = presets::paper_8dof();
    let fs = 200.0;
    let a = 0.005;
    for (f, k) in [(1.0, 1usize), (4.0, 1), (4.0, 4), (8.0, 2)] {
        let sine = Sine::new(a, f).unwrap();
        let options = SimulationOptions {
            fs_hz: fs,
            hold: Hold::Foh,
            oversample: k,
            weighting: Some(WeightingCurve::Wk),
        };
        // 40 s of warm-up, then 10 s: whole periods at every f.
        let (rms, sim) = weighted_sine_rms(&options, &sine, 50 * 200, 10 * 200);
        let filter = sim.filter().unwrap();
        let omega = 2.0 * PI * f;
        let h = transmissibility(&model, omega);
        let x = f / sim.simulation_fs_hz();
        let w = Weighting::new(WeightingCurve::Wk);
        for d in 0..5 {
            let g = h[d].norm() * omega * omega;
            let want = filter.discrete_response(f).norm() * g * sinc(x) * sinc(x) * a / SQRT_2;
            assert_close(&format!("{f} Hz K {k} DOF {d}"), rms[d], want, 1e-6, want);
            // and, at f ≪ fs, simply |W(f)|·|G|·A/√2 up to the two holds' sinc⁴ and the filter's
            // images at fs ± f (≈ sin²(πf/fs)/π²·|W(fs − f)|/|W(f)| ≈ 1e-5 at 4 Hz, 200 Hz).
            let plain = w.magnitude(f) * g * a / SQRT_2;
            assert_close(
                &format!("{f} Hz K {k} DOF {d} vs |W||G|A/√2"),
                rms[d],
                plain * sinc(x).powi(4),
                3e-5,
                plain,
            );
        }
    }
}

#[test]
fn oversampling_hands_out_every_kth_sample_of_the_fine_simulation() {
    // K = 4 at 200 Hz is the 800 Hz simulation (and the 800 Hz filters) read at every 4th sample,
    // bit for bit.
    let model = presets::paper_8dof();
    let sine = Excitation::Sine(Sine::new(0.005, 3.0).unwrap());
    let sim = WeightedSimulation::new(
        &model,
        &SimulationOptions {
            fs_hz: 200.0,
            hold: Hold::Foh,
            oversample: 4,
            weighting: Some(WeightingCurve::Wd),
        },
    )
    .unwrap();
    assert_eq!(sim.oversample(), 4);
    assert_eq!(sim.output_fs_hz(), 200.0);
    assert_eq!(sim.simulation_fs_hz(), 800.0);
    assert_eq!(sim.simulation_samples(0), 0);
    assert_eq!(sim.simulation_samples(1), 1);
    assert_eq!(sim.simulation_samples(500), 1997);
    let mut coarse = Vec::new();
    let n = sim.simulate(sine.samples(800.0, sim.simulation_samples(500)), |s, w| {
        coarse.push((s.index, s.acceleration_m_s2.to_vec(), w.unwrap().to_vec()));
    });
    assert_eq!(n, 500);
    let fine = Discretised::new(&model, 800.0, Hold::Foh).unwrap();
    let filter = WeightingFilter::new(WeightingCurve::Wd, 800.0, Hold::Foh).unwrap();
    let mut bank = filter.bank(model.len());
    let mut w = vec![0.0; model.len()];
    let mut j = 0;
    fine.simulate(sine.samples(800.0, 1997), |s| {
        bank.process(s.acceleration_m_s2, &mut w);
        if s.index % 4 == 0 {
            let (k, acc, aw) = &coarse[j];
            assert_eq!(*k, j);
            assert_eq!(acc.as_slice(), s.acceleration_m_s2);
            assert_eq!(aw, &w);
            j += 1;
        }
    });
    assert_eq!(j, 500);
}

#[test]
fn the_nyquist_warning_is_data_and_names_the_remedy() {
    let at = WeightingFilter::new(WeightingCurve::Wk, 200.0, Hold::Foh).unwrap();
    assert_eq!(
        at.warnings(),
        &[TimeWarning::WeightingAboveNyquist {
            curve: WeightingCurve::Wk,
            f2_hz: 100.0,
            fs_hz: 200.0
        }]
    );
    let text = at.warnings()[0].to_string();
    for word in ["wk", "100 Hz", "200 Hz", "oversample", "frequency domain"] {
        assert!(text.contains(word), "{text:?} lacks {word:?}");
    }
    assert_eq!(
        WeightingFilter::new(WeightingCurve::Wd, 150.0, Hold::Foh)
            .unwrap()
            .warnings()
            .len(),
        1
    );
    assert!(WeightingFilter::new(WeightingCurve::Wk, 200.5, Hold::Foh)
        .unwrap()
        .warnings()
        .is_empty());
    // Wf's band limit is 0.63 Hz.
    assert!(WeightingFilter::new(WeightingCurve::Wf, 200.0, Hold::Foh)
        .unwrap()
        .warnings()
        .is_empty());
    // Oversampling is the remedy: at 2 × 200 Hz the filters run at 400 Hz > 2·f2.
    let model = presets::paper_8dof();
    let options = |k| SimulationOptions {
        fs_hz: 200.0,
        hold: Hold::Foh,
        oversample: k,
        weighting: Some(WeightingCurve::Wk),
    };
    assert_eq!(
        WeightedSimulation::new(&model, &options(1))
            .unwrap()
            .warnings()
            .len(),
        1
    );
    assert!(WeightedSimulation::new(&model, &options(2))
        .unwrap()
        .warnings()
        .is_empty());
}

#[test]
fn refusals_are_typed_and_carry_the_value() {
    let model = presets::paper_8dof();
    for (k, fs) in [(0, 200.0), (65, 200.0)] {
        let e = WeightedSimulation::new(
            &model,
            &SimulationOptions {
                fs_hz: fs,
                hold: Hold::Foh,
                oversample: k,
                weighting: None,
            },
        )
        .unwrap_err();
        assert_eq!(e, TimeError::Oversample(k));
        assert!(e.to_string().contains(&k.to_string()));
    }
    let e = WeightedSimulation::new(
        &model,
        &SimulationOptions {
            fs_hz: -1.0,
            hold: Hold::Foh,
            oversample: 1,
            weighting: None,
        },
    )
    .unwrap_err();
    assert_eq!(e, TimeError::SamplingRate(-1.0));
    assert_eq!(
        WeightingFilter::new(WeightingCurve::Wk, 0.0, Hold::Foh).unwrap_err(),
        TimeError::SamplingRate(0.0)
    );
    let w = Weighting::new(WeightingCurve::Wk);
    assert_eq!(
        weight_fft(&[1.0], f64::INFINITY, &w, Extension::Periodic).unwrap_err(),
        TimeError::SamplingRate(f64::INFINITY)
    );
    assert!(weight_fft(&[], 200.0, &w, Extension::ZeroPadded)
        .unwrap()
        .is_empty());
}

#[test]
fn fft_weighting_of_a_periodic_sine_is_exact() {
    // Whole periods in the record: each sample becomes |W(f)|·A·sin(2πft + φ + arg W(f)), no hold.
    let fs = 200.0;
    let n = 4000;
    for curve in [WeightingCurve::Wk, WeightingCurve::Wd, WeightingCurve::Wf] {
        let w = Weighting::new(curve);
        for f in [0.5, 2.0, 6.3, 31.5, 95.0] {
            let out = weight_fft(&sine(1.3, f, 0.4, fs, n), fs, &w, Extension::Periodic).unwrap();
            let r = w.response(f);
            for (k, y) in out.iter().enumerate() {
                let want = (r * C64::from_polar(1.3, 2.0 * PI * f * k as f64 / fs + 0.4)).im;
                assert_close(&format!("{curve} {f} Hz sample {k}"), *y, want, 1e-12, 1.3);
            }
        }
    }
}

#[test]
fn zero_padded_fft_weighting_of_a_transient_equals_the_causal_filter() {
    // A smooth pulse from rest (Gaussian, σ = 40 ms, centred at 1 s; negligible above 40 Hz) in a
    // 4 s record: FFT weighting at 200 Hz with zero padding against the causal filter run at
    // 20 kHz (hold error (πf/fs)²/3 < 1e-5) and read at the same instants. The pulse response
    // rings on past the record's end; the padding keeps it from wrapping onto the start.
    let pulse = |t: f64| (-0.5 * ((t - 1.0) / 0.04).powi(2)).exp();
    let w = Weighting::new(WeightingCurve::Wk);
    let coarse: Vec<f64> = (0..800).map(|k| pulse(k as f64 / 200.0)).collect();
    let fft = weight_fft(&coarse, 200.0, &w, Extension::ZeroPadded).unwrap();
    let filter = WeightingFilter::new(WeightingCurve::Wk, 20_000.0, Hold::Foh).unwrap();
    let fine: Vec<f64> = (0..80_000).map(|k| pulse(k as f64 / 20_000.0)).collect();
    let causal = filtered(&filter, &fine);
    let peak = causal.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for k in 0..800 {
        assert_close(&format!("sample {k}"), fft[k], causal[100 * k], 2e-5, peak);
    }
    // Circular weighting of the same record is wrong at the start (the tail wraps around).
    let circular = weight_fft(&coarse, 200.0, &w, Extension::Periodic).unwrap();
    let wrap = (0..100)
        .map(|k| (circular[k] - causal[100 * k]).abs())
        .fold(0.0, f64::max);
    assert!(wrap > 1e-4 * peak, "the wrap-around should show: {wrap:e}");
}

/// The rows of ISO 8041-1:2017 Annex B for ride's curves, `(curve, band n, f, factor, phase°)`,
/// from the transcription checked in beside ride-iso's tests (its header names the source). Rows of
/// curves ride does not have (Wh, Wm) are left out.
fn annex_b() -> Vec<(WeightingCurve, i32, f64, f64, f64)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../ride-iso/tests/data/iso8041_annex_b.csv"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(
        lines.next(),
        Some("curve,band_n,frequency_hz,factor,phase_deg")
    );
    let num = |s: &str| -> f64 { s.parse().unwrap() };
    lines
        .filter_map(|l| {
            let r: Vec<&str> = l.split(',').collect();
            let curve = r[0].parse().ok()?;
            Some((curve, num(r[1]) as i32, num(r[2]), num(r[3]), num(r[4])))
        })
        .collect()
}

/// `|got − printed|` within the table's rounding (half a unit of the 4th significant figure) plus
/// `extra` relative.
fn within_print(got: f64, printed: f64, extra: f64) -> bool {
    let half_unit = 0.5 * 10f64.powi(printed.abs().log10().floor() as i32 - 3);
    (got - printed).abs() <= half_unit + extra * printed.abs()
}

#[test]
fn filter_and_fft_weighting_match_the_iso_8041_annex_b_tables() {
    // The time domain's two ways of weighting, held to the standard's tables (ISO 8041-1 Annex B)
    // at every tabulated band of every ride curve, so that nothing of the continuous weighting
    // (Wb's gain K = 1.024 among it) is lost on the way:
    // - the exactly discretised FOH filter at 100 kHz: H_d(f) = Σ_m sinc²(f/fs + m)·W(f + m·fs),
    //   so H_d(f)/sinc²(f/fs) is W(f) up to images below 1e-9 relative (asserted separately);
    // - FFT weighting of a periodic cosine on an exact bin (N = 1024, bin 16, fs = 64·f): exact.
    let rows = annex_b();
    assert_eq!(rows.len(), 7 * 37 - 16, "Wf has 21 bands, the others 37");
    let fs_filter = 100_000.0;
    let (n_fft, bin) = (1024usize, 16usize);
    for curve in WeightingCurve::ALL {
        let w = Weighting::new(curve);
        let filter = WeightingFilter::new(curve, fs_filter, Hold::Foh).unwrap();
        let bands: Vec<_> = rows.iter().filter(|r| r.0 == curve).collect();
        assert!(bands.len() >= 21, "{curve}");
        for &&(_, n, f, factor, phase) in &bands {
            let x = f / fs_filter;
            let hold = filter.discrete_response(f) / (sinc(x) * sinc(x));
            let images = (hold - w.response(f)).norm() / w.magnitude(f);
            assert!(images <= 1e-9, "{curve} n = {n}: images {images:e}");

            let fs = 64.0 * f;
            let cosine: Vec<f64> = (0..n_fft)
                .map(|k| (2.0 * PI * (bin * k) as f64 / n_fft as f64).cos())
                .collect();
            let out = weight_fft(&cosine, fs, &w, Extension::Periodic).unwrap();
            let fft: C64 = out
                .iter()
                .enumerate()
                .map(|(k, y)| {
                    C64::from_polar(
                        2.0 * y / n_fft as f64,
                        -2.0 * PI * (bin * k) as f64 / n_fft as f64,
                    )
                })
                .sum();

            for (route, z) in [("FOH filter", hold), ("FFT weighting", fft)] {
                let deg = z.arg().to_degrees();
                let dp = (deg - phase + 180.0).rem_euclid(360.0) - 180.0;
                assert!(
                    within_print(z.norm(), factor, 1e-9),
                    "{curve} {route} n = {n} ({f:.5} Hz): |W| = {} vs Annex B {factor}",
                    z.norm()
                );
                assert!(
                    dp.abs() <= 0.1 && within_print(phase + dp, phase, 1e-9),
                    "{curve} {route} n = {n} ({f:.5} Hz): phase {deg}° vs Annex B {phase}°"
                );
            }
        }
    }
}

#[test]
fn a_mixed_bank_is_each_channel_s_own_bank_bit_for_bit() {
    // Five channels of four curves (two blocks, the second with one lane used) at 500 Hz.
    let fs = 500.0;
    let curves = [
        WeightingCurve::Wd,
        WeightingCurve::Wk,
        WeightingCurve::Wf,
        WeightingCurve::Wb,
        WeightingCurve::Wk,
    ];
    let filters: Vec<WeightingFilter> = curves
        .iter()
        .map(|&c| WeightingFilter::new(c, fs, Hold::Foh).unwrap())
        .collect();
    let refs: Vec<&WeightingFilter> = filters.iter().collect();
    let mut mixed = ride_time::MixedFilterBank::new(&refs);
    assert_eq!(mixed.channels(), 5);
    let mut own: Vec<_> = filters.iter().map(|f| f.bank(1)).collect();
    let inputs: Vec<Vec<f64>> = (0..5)
        .map(|c| {
            sine(
                1.0 + c as f64,
                0.7 + 3.1 * c as f64,
                0.2 * c as f64,
                fs,
                3000,
            )
        })
        .collect();
    for round in 0..2 {
        let mut out = vec![0.0; 5];
        for k in 0..3000 {
            let row: Vec<f64> = inputs.iter().map(|x| x[k]).collect();
            mixed.process(&row, &mut out);
            for c in 0..5 {
                let mut y = [0.0];
                own[c].process(&[row[c]], &mut y);
                assert_eq!(out[c].to_bits(), y[0].to_bits(), "channel {c}, sample {k}");
            }
        }
        if round == 0 {
            mixed.reset();
            own.iter_mut().for_each(|b| b.reset());
        }
    }
}
