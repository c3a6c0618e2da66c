//! Issue 11: the sampled response of a model (the frequency domain's poles with the hold and its
//! images in closed form) against ride-time's stepping of a sampled sine, and the criterion that
//! says when a sampling rate does not resolve a model.
use num_complex::Complex64 as C64;
use ride_analysis::resolution::{remedy, Finding, Resolution, SampledResponse};
use ride_analysis::simulate::{self, ExcitationConfig, SimulateConfig};
use ride_freq::ModalForm;
use ride_model::{presets, Model};
use ride_time::{Discretised, Hold};

fn quarter_car(set: &[(&str, f64)]) -> Model {
    let mut m = presets::quarter_car();
    for (k, v) in set {
        m.set(k, *v).unwrap();
    }
    m
}

/// The steady-state phasor of every DOF's sampled acceleration for the road `sin(2πft)` at `fs`,
/// fitted by least squares over the last 4000 of 40000 stepped samples.
fn stepped(model: &Model, fs: f64, hold: Hold, f: f64) -> Vec<C64> {
    let plan = Discretised::new(model, fs, hold).unwrap();
    let n = 40_000;
    let w = 2.0 * std::f64::consts::PI * f / fs;
    let road = (0..n).map(|k| (w * k as f64).sin());
    let dofs = model.len();
    // Normal equations of a·cos + b·sin per DOF.
    let (mut cc, mut ss, mut cs) = (0.0, 0.0, 0.0);
    let mut yc = vec![0.0; dofs];
    let mut ys = vec![0.0; dofs];
    plan.simulate(road, |s| {
        // The last sample's road slope is one-sided: leave it out.
        if s.index < n - 4000 || s.index == n - 1 {
            return;
        }
        let (c, sn) = ((w * s.index as f64).cos(), (w * s.index as f64).sin());
        cc += c * c;
        ss += sn * sn;
        cs += c * sn;
        for d in 0..dofs {
            yc[d] += s.acceleration_m_s2[d] * c;
            ys[d] += s.acceleration_m_s2[d] * sn;
        }
    });
    let det = cc * ss - cs * cs;
    (0..dofs)
        .map(|d| {
            let a = (yc[d] * ss - ys[d] * cs) / det;
            let b = (ys[d] * cc - yc[d] * cs) / det;
            // a cos + b sin = Re[(b + j a)·e^{jωt}·(−j)]…: the response to sin = Im[P e^{jωt}],
            // i.e. P = b + j a.
            C64::new(b, a)
        })
        .collect()
}

#[test]
fn the_sampled_response_is_what_ride_time_computes_at_its_samples() {
    let models = [
        ("paper", presets::paper_8dof()),
        ("c_u=1e4", quarter_car(&[("c_u", 1e4)])),
        ("c_u=1e6", quarter_car(&[("c_u", 1e6)])),
        ("k_u=1e10", quarter_car(&[("k_u", 1e10)])),
    ];
    for (name, model) in &models {
        let modal = ModalForm::new(model).unwrap();
        let ss = model.state_space();
        for hold in [Hold::Foh, Hold::Zoh] {
            for (fs, f) in [(200.0, 7.3), (200.0, 61.7), (1000.0, 23.9)] {
                let p = SampledResponse::new(&modal, &ss, fs, hold).evaluate(f);
                let t = stepped(model, fs, hold, f);
                let scale = t.iter().map(|c| c.norm()).fold(0.0, f64::max);
                for (d, (p, t)) in p.iter().zip(&t).enumerate() {
                    assert!(
                        (p - t).norm() <= 1e-7 * scale.max(p.norm()),
                        "{name} {hold:?} fs {fs} f {f} dof {d}: predicted {p}, stepped {t}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_sampled_response_tends_to_the_continuous_one_and_departs_from_it_as_the_criterion_says() {
    let model = quarter_car(&[("k_u", 1e10)]);
    let modal = ModalForm::new(&model).unwrap();
    let ss = model.state_space();
    let f = 5.0;
    let omega = 2.0 * std::f64::consts::PI * f;
    let g: Vec<C64> = modal
        .evaluate(omega)
        .iter()
        .map(|h| -omega * omega * h)
        .collect();
    let at = |fs: f64| SampledResponse::new(&modal, &ss, fs, Hold::Foh).evaluate(f);
    let fine = at(1e8);
    for (p, g) in fine.iter().zip(&g) {
        assert!((p - g).norm() <= 1e-6 * g.norm(), "{p} vs {g}");
    }
    // u follows the stiff tire: the hold errs by about D/(12 F²) of its acceleration.
    let d = ss.acc_d[1];
    for fs in [2e4, 4e4, 1e5] {
        let rel = at(fs)[1].norm() / g[1].norm() - 1.0;
        let expected = -d / (12.0 * fs * fs);
        assert!(
            (rel - expected).abs() <= 0.1 * expected.abs(),
            "fs {fs}: {rel} vs {expected}"
        );
    }
}

#[test]
fn the_criterion_finds_nothing_in_the_paper_model_at_its_rate_and_names_each_issue_case() {
    let paper = presets::paper_8dof();
    let modal = ModalForm::new(&paper).unwrap();
    // Real poles down to −2404 1/s decay within a step at 200 Hz; no damper to the road.
    assert!(Resolution::new(&paper, Some(&modal), 200.0).is_resolved());
    for kind in [
        ExcitationConfig::Bump {
            length_m: 0.5,
            height_m: 0.01,
            ramp_m: 0.1,
        },
        ExcitationConfig::Pothole {
            length_m: 0.5,
            depth_m: 0.04,
            ramp_m: 0.1,
        },
        ExcitationConfig::HalfSine {
            length_m: 0.5,
            height_m: 0.01,
        },
    ] {
        let r = simulate::run(&paper, &SimulateConfig::new(kind)).unwrap();
        assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    }

    let fast = quarter_car(&[("c_u", 1e6)]);
    let r = Resolution::new(&fast, ModalForm::new(&fast).ok().as_ref(), 200.0);
    let e = 1e6 / 27.0;
    assert!(r.findings.iter().any(|f| matches!(f,
        Finding::VelocityFeedThrough { dof, rate_per_s, required_fs_hz }
            if dof == "u" && (rate_per_s - e).abs() < 1e-6 * e && *required_fs_hz == 40.0 * rate_per_s)));
    let required = r.required_fs_hz.unwrap();
    assert!((required / (40.0 * e) - 1.0).abs() < 1e-12, "{required}");
    assert!(Resolution::new(&fast, None, 2e6).is_resolved());

    let stiff = quarter_car(&[("k_u", 1e10)]);
    let r = Resolution::new(&stiff, ModalForm::new(&stiff).ok().as_ref(), 200.0);
    assert!(r.findings.iter().any(
        |f| matches!(f, Finding::Mode { frequency_hz, .. } if (frequency_hz - 3063.0).abs() < 1.0)
    ));

    let short = simulate::run(
        &paper,
        &SimulateConfig::new(ExcitationConfig::Bump {
            length_m: 0.001,
            height_m: 0.01,
            ramp_m: 0.0,
        }),
    )
    .unwrap();
    assert_eq!(short.warnings.len(), 1, "{:?}", short.warnings);
    let text = short.warnings[0].to_string();
    assert!(
        text.contains("lasts 1.20e-4 s") && text.contains("use fs_hz 16667"),
        "{text}"
    );
}

#[test]
fn the_remedy_is_the_rate_then_the_oversampling_then_nothing() {
    let key = |k: &'static str| k.to_string();
    // A road or a sine: oversampling keeps the output rate.
    assert_eq!(
        remedy(741.0, 200.0, 1, true).render(&key),
        "use fs_hz 741 or oversample 4 (the output stays at 200 Hz)"
    );
    // An obstacle needs the output rate itself.
    assert_eq!(remedy(741.0, 200.0, 1, false).render(&key), "use fs_hz 741");
    assert_eq!(
        remedy(16666.7, 200.0, 1, true).render(&key),
        "use fs_hz 16667"
    );
    assert_eq!(
        remedy(1.48e6, 200.0, 1, false).render(&key),
        "use fs_hz 1000000 with oversample 2"
    );
    assert!(remedy(2e11, 200.0, 1, false)
        .render(&key)
        .contains("the time domain cannot resolve this model"));
}
