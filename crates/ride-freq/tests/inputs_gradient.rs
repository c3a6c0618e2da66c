//! The band gradient with several road inputs (issue 18) against independent oracles: central
//! differences of the multi-input quadrature for every parameter, metric and response of the
//! vehicle presets; the half car at infinite speed against the equivalent quarter car's
//! single-input gradient; a split tire on identical tracks against the quarter car's.
mod common;

use common::rel;
use ride_freq::gradient::{band_gradient_with_responses, BandGradient};
use ride_freq::inputs::{gradient::band_gradient, Coherence, InputsPlan};
use ride_freq::{Band, FreqError, SpectralOptions};
use ride_iso::{RoadPsd, TemporalRoadPsd, WeightingCurve};
use ride_model::{presets, Model, Response};

fn class_e(speed_m_s: f64) -> TemporalRoadPsd {
    RoadPsd::from_gd0(4096e-6, 2.0)
        .unwrap()
        .at_speed(speed_m_s)
        .unwrap()
}

fn options(weighting: Option<WeightingCurve>, rel_tol: f64) -> SpectralOptions {
    SpectralOptions {
        band: Band::Hz {
            f1_hz: 0.5,
            f2_hz: 80.0,
        },
        weighting,
        rel_tol,
        ..SpectralOptions::default()
    }
}

/// Every metric of the multi-input quadrature: the DOFs' RMS, then the responses'.
fn metrics(
    m: &Model,
    rs: &[Response],
    road: &TemporalRoadPsd,
    c: &Coherence,
    o: &SpectralOptions,
) -> Vec<f64> {
    let r = InputsPlan::new(m, rs)
        .unwrap()
        .evaluate(road, c, o)
        .unwrap();
    assert!(r.converged);
    r.rms_m_s2.iter().chain(&r.response_rms).copied().collect()
}

/// Holds every derivative of `g` to central differences of the quadrature (tolerance 1e-4 of
/// the parameter, quadrature at 1e-13): the difference of the elasticities `(p/J)·∂J/∂p` at most
/// `tol` (at a zero parameter, a one-sided second-order difference with `p_ref` for `p`).
fn check_against_differences(
    model: &Model,
    rs: &[Response],
    road: &TemporalRoadPsd,
    c: &Coherence,
    w: Option<WeightingCurve>,
    tol: f64,
) {
    let g = band_gradient(model, rs, road, c, &options(w, 1e-10)).unwrap();
    let o = options(w, 1e-13);
    let j0 = metrics(model, rs, road, c, &o);
    let mut worst = (0.0f64, String::new());
    for (p, param) in model.parameters().iter().enumerate() {
        let at = |v: f64| {
            let mut m = model.clone();
            m.set_index(p, v).unwrap();
            metrics(&m, rs, road, c, &o)
        };
        let (fd, scale): (Vec<f64>, f64) = if param.value > 0.0 {
            let h = 1e-4 * param.value;
            let (a, b) = (at(param.value + h), at(param.value - h));
            (
                a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect(),
                param.value,
            )
        } else {
            let h = 1e-2;
            let (a, b) = (at(h), at(2.0 * h));
            (
                j0.iter()
                    .zip(a.iter().zip(&b))
                    .map(|(z, (a, b))| (4.0 * a - 3.0 * z - b) / (2.0 * h))
                    .collect(),
                100.0,
            )
        };
        let adj: Vec<f64> = g.d_rms[p]
            .iter()
            .chain(&g.d_response_rms[p])
            .copied()
            .collect();
        for (k, (a, d)) in adj.iter().zip(&fd).enumerate() {
            let e = (a - d).abs() * scale / j0[k];
            if e > worst.0 {
                worst = (
                    e,
                    format!(
                        "{} metric {k}: adjoint {a:e}, differences {d:e}",
                        param.name
                    ),
                );
            }
        }
    }
    eprintln!(
        "{}: largest elasticity difference {:e} ({})",
        model.name(),
        worst.0,
        worst.1
    );
    assert!(
        worst.0 <= tol,
        "{}: elasticity off by {:e}: {}",
        model.name(),
        worst.0,
        worst.1
    );
}

#[test]
fn the_half_car_gradient_matches_central_differences() {
    let m = presets::half_car_driver();
    let rs = m
        .responses(&[
            "force:k_s_f+c_s_f",
            "force:k_u_r",
            "rel:st:cf",
            "vel:car.pitch",
            "disp:car.z",
        ])
        .unwrap();
    let road = class_e(60.0 / 3.6);
    check_against_differences(
        &m,
        &rs,
        &road,
        &Coherence::Identical,
        Some(WeightingCurve::Wk),
        1e-6,
    );
}

#[test]
fn the_full_car_gradient_matches_central_differences_with_partly_coherent_tracks() {
    let m = presets::full_car_driver();
    let rs = m
        .responses(&["force:k_u_fl", "acc:car.roll", "rel:tp:st"])
        .unwrap();
    let road = class_e(80.0 / 3.6);
    let c = Coherence::Table {
        n_cycles_per_m: vec![0.05, 0.5, 5.0],
        coherence: vec![0.9, 0.4, 0.05],
    };
    check_against_differences(&m, &rs, &road, &c, None, 1e-6);
    check_against_differences(
        &m,
        &[],
        &road,
        &Coherence::Independent,
        Some(WeightingCurve::Wk),
        1e-6,
    );
}

/// The half car with the seat at the centre of mass: at `v → ∞` both axles are in phase, pitch is
/// not excited, and the body is the quarter car's sprung mass on two half suspensions.
fn centred_half_car() -> Model {
    let text = std::fs::read_to_string(format!(
        "{}/../../data/half-car-driver.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace("\"car@-0.3\"", "\"car\"");
    ride_model::file::from_toml_str(&text).unwrap()
}

/// The quarter car equivalent to the centred half car in phase.
fn equivalent_quarter_car() -> Model {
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
    q
}

fn quarter(g: &BandGradient, q: &Model, name: &str) -> Vec<f64> {
    g.d_rms[q.parameter_index(name).unwrap()].clone()
}

#[test]
fn the_half_car_at_infinite_speed_has_the_equivalent_quarter_cars_gradient() {
    let (h, q) = (centred_half_car(), equivalent_quarter_car());
    // 1e12 m/s: the delays ωx/v are below 1e-9 rad in the band, their effect O((ωx/v)²).
    let road = class_e(1e12);
    let o = options(Some(WeightingCurve::Wk), 1e-10);
    let gh = band_gradient(&h, &[], &road, &Coherence::Identical, &o).unwrap();
    let gq = band_gradient_with_responses(&q, &road, &o, &[]).unwrap();
    // The half car's parameters and the quarter car's. A front/rear pair (k_s_f, k_s_r) sums to
    // the quarter car's: J_half(k/2, k/2) = J_q(k), so ∂_f J + ∂_r J = 2·dJ_q/dk for every DOF
    // (u_f and u_r are the quarter car's u); the antisymmetric change leaves the symmetric DOFs
    // (driver, seat, car.z) unchanged to first order, so there ∂_f = ∂_r = dJ_q/dk.
    let mut pairs: Vec<(Vec<&str>, &str)> = [
        ("m_u", "m_u_f", "m_u_r"),
        ("k_s", "k_s_f", "k_s_r"),
        ("c_s", "c_s_f", "c_s_r"),
        ("k_u", "k_u_f", "k_u_r"),
    ]
    .into_iter()
    .map(|(q, f, r)| (vec![f, r], q))
    .collect();
    pairs.push((vec!["m_car"], "m_s"));
    for p in [
        "m_h", "m_ut", "m_lt", "m_tp", "m_st", "m_cf", "k_h", "k_ut", "k_lt", "k_tp", "k_st",
        "k_cf", "c_h", "c_ut", "c_lt", "c_tp", "c_st", "c_cf",
    ] {
        pairs.push((vec![p], p));
    }
    let dof = |m: &Model, name: &str| m.dof_index(name).unwrap();
    let symmetric: Vec<(usize, usize)> = ["h", "ut", "lt", "tp", "st", "cf", "car.z"]
        .iter()
        .zip(["h", "ut", "lt", "tp", "st", "cf", "s"])
        .map(|(a, b)| (dof(&h, a), dof(&q, b)))
        .collect();
    let wheels = [
        (dof(&h, "u_f"), dof(&q, "u")),
        (dof(&h, "u_r"), dof(&q, "u")),
    ];
    let mut worst = 0.0f64;
    for (ph, pq) in &pairs {
        let dq = quarter(&gq, &q, pq);
        // Elasticities, in the quarter car's terms.
        let scale = |b: usize| q.get(pq).unwrap() / gq.result.rms_m_s2[b];
        let dh: Vec<&Vec<f64>> = ph
            .iter()
            .map(|p| &gh.d_rms[h.parameter_index(p).unwrap()])
            .collect();
        for &(a, b) in symmetric.iter().chain(&wheels) {
            let sum: f64 = dh.iter().map(|d| d[a]).sum();
            worst = worst.max((sum - dh.len() as f64 * dq[b]).abs() * scale(b));
        }
        for &(a, b) in &symmetric {
            for d in &dh {
                worst = worst.max((d[a] - dq[b]).abs() * scale(b));
            }
        }
    }
    eprintln!("half car at v = 1e12 m/s vs quarter car: largest elasticity difference {worst:e}");
    assert!(worst <= 1e-8, "largest elasticity difference {worst:e}");
    // The pitch inertia does not matter when nothing pitches.
    let dp = &gh.d_rms[h.parameter_index("I_pitch_car").unwrap()];
    for &(a, b) in symmetric.iter().chain(&wheels) {
        assert!(dp[a].abs() * 984.15 <= 1e-8 * gq.result.rms_m_s2[b]);
    }
}

#[test]
fn a_split_tire_on_identical_tracks_has_the_quarter_cars_gradient() {
    let split = Model::builder("split")
        .dof("s", "", "m_s", 270.0)
        .dof("u", "", "m_u", 27.0)
        .spring("k_s", "s", "u", 2e4)
        .damper("c_s", "s", "u", 2000.0)
        .spring("k_l", "u", "road@0,0.5", 8e4)
        .spring("k_r", "u", "road@0,-0.5", 8e4)
        .damper("c_l", "u", "road@0,0.5", 50.0)
        .damper("c_r", "u", "road@0,-0.5", 50.0)
        .build()
        .unwrap();
    let mut quarter = presets::quarter_car();
    quarter.set("c_u", 100.0).unwrap();
    let road = class_e(80.0 / 3.6);
    let o = options(None, 1e-10);
    let gs = band_gradient(&split, &[], &road, &Coherence::Identical, &o).unwrap();
    let gq = band_gradient_with_responses(&quarter, &road, &o, &[]).unwrap();
    // Each half of the tire has the whole tire's derivative (as the half car's axles, above).
    for (ps, pq) in [
        ("m_s", "m_s"),
        ("m_u", "m_u"),
        ("k_s", "k_s"),
        ("c_s", "c_s"),
        ("k_l", "k_u"),
        ("k_r", "k_u"),
        ("c_l", "c_u"),
        ("c_r", "c_u"),
    ] {
        let (i, j) = (
            split.parameter_index(ps).unwrap(),
            quarter.parameter_index(pq).unwrap(),
        );
        for d in 0..2 {
            let r = rel(gs.d_rms[i][d], gq.d_rms[j][d]);
            assert!(r <= 1e-8, "{ps} dof {d}: {r:e}");
        }
    }
}

#[test]
fn the_full_band_gradient_is_refused_with_several_inputs() {
    let m = presets::half_car_driver();
    let o = SpectralOptions {
        band: Band::Full,
        ..SpectralOptions::default()
    };
    let e = band_gradient(&m, &[], &class_e(20.0), &Coherence::Identical, &o).unwrap_err();
    assert!(matches!(e, FreqError::VehicleModel { .. }));
    assert!(e.to_string().contains("non-rational"), "{e}");
}
