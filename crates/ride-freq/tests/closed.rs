//! The exact full-band closed forms against each other, quadrature and references; gradients against
//! central finite differences.
mod common;

use common::{assert_rel, reference};
use ride_freq::closed::ChainEvaluator;
use ride_freq::{spectral, Band, SpectralOptions};
use ride_iso::{RoadPsd, WeightingCurve};
use ride_model::presets;

#[test]
fn polynomial_closed_form_matches_mpmath_full_band() {
    let (_, rows) = reference("paper8_fullband_rms.csv");
    let model = presets::paper_8dof();
    let ev = ChainEvaluator::new(&model, None).unwrap();
    for row in &rows {
        let road = RoadPsd::from_gd0(row[0], row[1])
            .unwrap()
            .at_speed(row[2])
            .unwrap();
        let m = ev.evaluate(ev.nominal(), &road).unwrap();
        for d in 0..8 {
            assert_rel(&format!("dof {d}"), m.rms_m_s2[d], row[3 + d], 1e-10);
        }
    }
}

#[test]
fn polynomial_and_pole_residue_closed_forms_agree_for_perturbed_models() {
    let model = presets::paper_8dof();
    let road = RoadPsd::from_gd0(1e-3, 2.0)
        .unwrap()
        .at_speed(20.0)
        .unwrap();
    let ev = ChainEvaluator::new(&model, None).unwrap();
    for (k, factor) in [(0, 1.0), (3, 1.3), (9, 0.6), (19, 2.0), (12, 0.8)] {
        let mut m = model.clone();
        let name = &model.parameters()[k].name;
        m.set(name, model.parameters()[k].value * factor).unwrap();
        let p: Vec<f64> = m.parameters().iter().map(|p| p.value).collect();
        let a = ev.evaluate(&p, &road).unwrap();
        let b = spectral(
            &m,
            &road,
            &SpectralOptions {
                band: Band::Full,
                ..Default::default()
            },
        )
        .unwrap();
        for d in 0..8 {
            assert_rel(
                &format!("{name}×{factor} dof {d}"),
                a.rms_m_s2[d],
                b.rms_m_s2[d],
                1e-10,
            );
        }
        assert_rel("seat", a.seat.unwrap(), b.seat.unwrap(), 1e-10);
        assert_rel("stht", a.stht.unwrap(), b.stht.unwrap(), 1e-10);
    }
}

#[test]
fn weighted_closed_form_matches_weighted_quadrature() {
    let model = presets::paper_8dof();
    let road = RoadPsd::from_class(ride_iso::RoadClass::E, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    for curve in [WeightingCurve::Wk, WeightingCurve::Wd, WeightingCurve::Wf] {
        let ev = ChainEvaluator::new(&model, Some(curve)).unwrap();
        let a = ev.evaluate(ev.nominal(), &road).unwrap();
        // Quadrature over 1e-3..1e4 Hz: the weighting's band limits make both tails < 1e-12 relative.
        let band = Band::Hz {
            f1_hz: 1e-3,
            f2_hz: 1e4,
        };
        let options = SpectralOptions {
            band,
            weighting: Some(curve),
            rel_tol: 1e-11,
            ..Default::default()
        };
        let q = spectral(&model, &road, &options).unwrap();
        for d in 0..8 {
            assert_rel(
                &format!("{curve} dof {d}"),
                a.rms_m_s2[d],
                q.rms_m_s2[d],
                1e-8,
            );
        }
        // `Band::Full` routes weighted white-velocity requests on a chain to this closed form.
        let full = SpectralOptions {
            band: Band::Full,
            weighting: Some(curve),
            ..Default::default()
        };
        let f = spectral(&model, &road, &full).unwrap();
        // The plan runs the chain evaluator itself: the same bits.
        assert_eq!(f.integration, ride_freq::Integration::ChainPolynomial);
        assert_eq!(f.rms_m_s2, a.rms_m_s2);
    }
}

#[test]
fn gradients_match_central_finite_differences() {
    let model = presets::paper_8dof();
    let road = RoadPsd::from_class(ride_iso::RoadClass::C, 2.0)
        .unwrap()
        .at_speed(15.0)
        .unwrap();
    let mut damped = model.clone();
    damped.set("c_u", 50.0).unwrap();
    for (weighting, model) in [
        (None, &model),
        (Some(WeightingCurve::Wk), &model),
        (Some(WeightingCurve::Wk), &damped),
        (None, &damped),
    ] {
        let ev = ChainEvaluator::new(model, weighting).unwrap();
        let p0 = ev.nominal().to_vec();
        let g = ev.gradient(&p0, &road).unwrap();
        for j in 0..p0.len() {
            let name = &ev.parameter_names()[j];
            if p0[j] == 0.0 {
                // c_u at its bound 0: unweighted, the unsprung mass's full-band RMS has an infinite
                // slope (any tire damping makes its acceleration ∝ road velocity at high frequency).
                // The finite-difference check of c_u is done at c_u = 50 below.
                if weighting.is_none() {
                    assert!(g.d_rms[j][7].is_infinite(), "{name}");
                }
                continue;
            }
            let h = 1e-4 * p0[j];
            let (mut up, mut dn) = (p0.clone(), p0.clone());
            up[j] += h;
            dn[j] -= h;
            let (a, b) = (
                ev.evaluate(&up, &road).unwrap(),
                ev.evaluate(&dn, &road).unwrap(),
            );
            for d in 0..8 {
                if !g.metrics.rms_m_s2[d].is_finite() {
                    continue;
                }
                let fd = (a.rms_m_s2[d] - b.rms_m_s2[d]) / (2.0 * h);
                let an = g.d_rms[j][d];
                // Relative to the metric's elasticity scale, so that near-zero slopes are meaningful.
                let scale = (g.metrics.rms_m_s2[d] / p0[j]).abs();
                assert!(
                    (an - fd).abs() <= 1e-6 * scale.max(an.abs()),
                    "{name} dof {d}: {an:e} vs FD {fd:e}"
                );
            }
            for (an, num) in [
                (
                    g.d_seat.as_ref().unwrap()[j],
                    (a.seat.unwrap() - b.seat.unwrap()) / (2.0 * h),
                ),
                (
                    g.d_stht.as_ref().unwrap()[j],
                    (a.stht.unwrap() - b.stht.unwrap()) / (2.0 * h),
                ),
            ] {
                let scale = 1.0 / p0[j].abs();
                assert!(
                    (an - num).abs() <= 1e-6 * scale.max(an.abs()),
                    "{name} ratio: {an:e} vs {num:e}"
                );
            }
        }
    }
}

#[test]
fn band_gradients_match_central_finite_differences() {
    use ride_freq::gradient::band_gradient;
    let model = presets::paper_8dof();
    let road = RoadPsd::from_gd0(4096e-6, 2.5)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    for weighting in [None, Some(WeightingCurve::Wk)] {
        let options = SpectralOptions {
            band: Band::Hz {
                f1_hz: 0.5,
                f2_hz: 80.0,
            },
            weighting,
            rel_tol: 1e-11,
            ..Default::default()
        };
        let g = band_gradient(&model, &road, &options).unwrap();
        for (j, p) in model.parameters().iter().enumerate() {
            let h = if p.value == 0.0 { 1e-3 } else { 1e-4 * p.value };
            let at = |x: f64| {
                let mut m = model.clone();
                m.set(&p.name, x).unwrap();
                spectral(&m, &road, &options).unwrap()
            };
            let (a, b) = if p.value == 0.0 {
                (at(h), at(0.0))
            } else {
                (at(p.value + h), at(p.value - h))
            };
            let step = if p.value == 0.0 { h } else { 2.0 * h };
            for d in 0..8 {
                let fd = (a.rms_m_s2[d] - b.rms_m_s2[d]) / step;
                let an = g.d_rms[j][d];
                let scale = g.result.rms_m_s2[d] / p.value.max(1.0);
                // One-sided for c_u at 0: first-order, so looser there.
                let tol = if p.value == 0.0 { 1e-3 } else { 1e-6 };
                assert!(
                    (an - fd).abs() <= tol * scale.max(an.abs()),
                    "{} dof {d}: {an:e} vs FD {fd:e}",
                    p.name
                );
            }
        }
    }
}

#[test]
fn lyapunov_polynomial_and_pole_residue_agree() {
    // Three independent routes to the full-band mean square: a Lyapunov solve of the state space,
    // the pole–residue double sum, and the chain polynomials with a Hurwitz solve.
    let model = presets::paper_8dof();
    let road = RoadPsd::from_class(ride_iso::RoadClass::E, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    let lyap = ride_freq::lyapunov::mean_squares(&model, &road, None).unwrap();
    let pr = spectral(
        &model,
        &road,
        &SpectralOptions {
            band: Band::Full,
            ..Default::default()
        },
    )
    .unwrap();
    let ev = ChainEvaluator::new(&model, None).unwrap();
    let poly = ev.evaluate(ev.nominal(), &road).unwrap();
    for d in 0..8 {
        assert_rel(
            &format!("lyapunov vs pole-residue dof {d}"),
            lyap[d].sqrt(),
            pr.rms_m_s2[d],
            1e-10,
        );
        assert_rel(
            &format!("lyapunov vs polynomial dof {d}"),
            lyap[d].sqrt(),
            poly.rms_m_s2[d],
            1e-10,
        );
    }
    let wl = ride_freq::lyapunov::mean_squares(&model, &road, Some(WeightingCurve::Wk)).unwrap();
    let wev = ChainEvaluator::new(&model, Some(WeightingCurve::Wk)).unwrap();
    let wp = wev.evaluate(wev.nominal(), &road).unwrap();
    for d in 0..8 {
        assert_rel(
            &format!("weighted lyapunov vs polynomial dof {d}"),
            wl[d].sqrt(),
            wp.rms_m_s2[d],
            1e-10,
        );
    }
}

#[test]
fn sdof_full_band_diverges_unweighted_and_routes_agree_weighted() {
    // SDOF with its damper to the road: |jωH|² → c²/m² at high frequency, so the unweighted full band
    // diverges (every route says so); a hand check of a finite case uses the quarter car instead.
    let text = "name = \"sdof\"\n[[dof]]\nname = \"x\"\nmass_kg = 80.0\n[[spring]]\nname = \"k\"\nbetween = [\"x\", \"road\"]\nstiffness_n_m = 60000.0\n[[damper]]\nname = \"c\"\nbetween = [\"x\", \"road\"]\ndamping_n_s_m = 1500.0\n";
    let model = ride_model::file::from_toml_str(text).unwrap();
    let road = RoadPsd::from_gd0(1e-4, 2.0)
        .unwrap()
        .at_speed(10.0)
        .unwrap();
    let ev = ChainEvaluator::new(&model, None).unwrap();
    assert!(ev.evaluate(ev.nominal(), &road).unwrap().rms_m_s2[0].is_infinite());
    assert!(ride_freq::lyapunov::mean_squares(&model, &road, None).unwrap()[0].is_infinite());
    // Weighted, it is finite, and the two routes agree.
    let wev = ChainEvaluator::new(&model, Some(WeightingCurve::Wk)).unwrap();
    let a = wev.evaluate(wev.nominal(), &road).unwrap().rms_m_s2[0];
    let b = ride_freq::lyapunov::mean_squares(&model, &road, Some(WeightingCurve::Wk)).unwrap()[0]
        .sqrt();
    assert_rel("weighted sdof", a, b, 1e-10);
}

#[test]
fn parallel_batch_equals_one_at_a_time_whatever_the_thread_count() {
    let model = presets::paper_8dof();
    let road = RoadPsd::from_class(ride_iso::RoadClass::D, 2.0)
        .unwrap()
        .at_speed(20.0)
        .unwrap();
    let ev = ChainEvaluator::new(&model, Some(WeightingCurve::Wk)).unwrap();
    let np = ev.nominal().len();
    // ±20 % around the nominal values, a fixed pseudo-random pattern.
    let mut state = 12345u64;
    let mut sets = Vec::new();
    for _ in 0..200 {
        for &v in ev.nominal() {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            sets.push(v * (0.8 + 0.4 * u));
        }
    }
    let serial: Vec<_> = sets
        .chunks(np)
        .map(|p| ev.evaluate(p, &road).unwrap())
        .collect();
    for threads in [1, 2, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let par = pool.install(|| ev.evaluate_many(&sets, &road));
        for (a, b) in par.iter().zip(&serial) {
            assert_eq!(a.as_ref().unwrap(), b);
        }
    }
}

#[test]
fn reverse_mode_gradient_equals_forward_mode() {
    // The adjoint sweep against the dual-number passes (the oracle kept in the tree).
    let model = presets::paper_8dof();
    let mut damped = model.clone();
    damped.set("c_u", 50.0).unwrap();
    let mut perturbed = model.clone();
    perturbed.set("k_tp", 40000.0).unwrap();
    perturbed.set("m_ut", 31.0).unwrap();
    let road = RoadPsd::from_class(ride_iso::RoadClass::E, 2.0)
        .unwrap()
        .at_speed(22.0)
        .unwrap();
    for m in [&model, &damped, &perturbed] {
        for weighting in [None, Some(WeightingCurve::Wk), Some(WeightingCurve::Wd)] {
            let ev = ChainEvaluator::new(m, weighting).unwrap();
            let r = ev.gradient(ev.nominal(), &road).unwrap();
            let f = ev.gradient_forward(ev.nominal(), &road).unwrap();
            assert_eq!(r.metrics, f.metrics);
            for (j, name) in ev.parameter_names().iter().enumerate() {
                for d in 0..8 {
                    let (a, b) = (r.d_rms[j][d], f.d_rms[j][d]);
                    if !b.is_finite() || !a.is_finite() {
                        assert!(
                            !a.is_finite() && !b.is_finite(),
                            "{name} dof {d}: {a} vs {b}"
                        );
                        continue;
                    }
                    let scale = r.metrics.rms_m_s2[d] / ev.nominal()[j].max(1.0);
                    assert!(
                        (a - b).abs() <= 1e-9 * scale.max(b.abs()),
                        "{name} dof {d} {weighting:?}: {a:e} vs {b:e}"
                    );
                }
            }
        }
    }
}
