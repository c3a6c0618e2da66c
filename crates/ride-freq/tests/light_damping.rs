//! Issue 11, "numbers that are right or refused": lightly damped models (damping ratios from 1e-1
//! down to 1e-16 and a subnormal damper) against mpmath references
//! (`tests/data/make_light_damping.py`), the closed forms, and central finite differences.
//!
//! The contract tested here, for every case of the reference files:
//! - band quadrature: either refused with a typed error, or converged with the result within the
//!   requested tolerance **and** a reported relative error estimate at least the true relative error;
//! - closed forms (pole–residue, chain polynomials): within 1e-12 of mpmath (chain: within its own
//!   accepted bound, 1e-8), or refused with a typed error; never 0, NaN or infinity;
//! - gradients: elasticities within 1e-6 of mpmath's central differences, or refused.
mod common;

use common::{assert_rel, crate_reference, rel};
use num_complex::Complex64 as C64;
use ride_freq::closed::{ChainEvaluator, CHAIN_MAX_REL_ERROR};
use ride_freq::gradient::band_gradient;
use ride_freq::{
    exact, Band, DampingLimit, FreqError, Integration, ModalForm, SpectralOptions, SpectralPlan,
    LIGHT_DAMPING_RATIO,
};
use ride_iso::{RoadPsd, TemporalRoadPsd, WeightingCurve};
use ride_model::{file::from_toml_str, presets, Model};

/// The road of every reference: class E (Gd(n0) = 4096e-6 m³) at 80 km/h.
fn road(waviness: f64) -> TemporalRoadPsd {
    RoadPsd::from_gd0(4096e-6, waviness)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap()
}

fn sdof(c: f64) -> Model {
    from_toml_str(&format!(
        "name = \"sdof\"\n[[dof]]\nname = \"x\"\nmass_kg = 80.0\n\
         [[spring]]\nname = \"k\"\nbetween = [\"x\", \"road\"]\nstiffness_n_m = 60000.0\n\
         [[damper]]\nname = \"c\"\nbetween = [\"road\", \"x\"]\ndamping_n_s_m = {c:?}\n"
    ))
    .unwrap()
}

fn quarter_car(c_s: f64) -> Model {
    let mut m = presets::quarter_car();
    m.set("c_s", c_s).unwrap();
    m
}

/// A light top mass on a heavy, well-damped base: the top mode's damping ratio is ~4e-10 even
/// with `c_a = 0`, the others' 0.05–0.15 (a partly lightly damped chain).
fn light_top(c_a: f64) -> Model {
    Model::builder("light-top")
        .dof("a", "top", "m_a", 1.0)
        .dof("b", "base", "m_b", 1e7)
        .dof("c", "wheel", "m_c", 1e5)
        .spring("k_a", "a", "b", 1e4)
        .spring("k_b", "b", "c", 1e9)
        .spring("k_c", "c", "road", 1e10)
        .damper("c_a", "a", "b", c_a)
        .damper("c_b", "b", "c", 1e7)
        .build()
        .unwrap()
}

fn paper(c_s: f64) -> Model {
    let mut m = presets::paper_8dof();
    m.set("c_s", c_s).unwrap();
    m
}

fn model(id: f64, value: f64) -> Model {
    match id as i32 {
        1 => sdof(value),
        2 => quarter_car(value),
        3 => light_top(value),
        4 => paper(value),
        other => panic!("unknown model {other}"),
    }
}

fn band(f1: f64, f2: f64) -> Band {
    if f2.is_infinite() {
        Band::Full
    } else {
        Band::Hz {
            f1_hz: f1,
            f2_hz: f2,
        }
    }
}

/// One reference case: (model, value, f1, f2, waviness, weighted) and the mean squares per DOF.
type Case = ((f64, f64, f64, f64, f64, bool), Vec<f64>);

fn ms_cases() -> Vec<Case> {
    let (_, rows) = crate_reference("light_damping_ms.csv");
    let mut out: Vec<Case> = Vec::new();
    for r in rows {
        let key = (r[0], r[1], r[2], r[3], r[4], r[5] == 1.0);
        match out.last_mut() {
            Some((k, v)) if *k == key => v.push(r[7]),
            _ => out.push((key, vec![r[7]])),
        }
    }
    out
}

#[test]
fn issue_11_band_quadrature_is_right_and_bounds_its_error_or_refuses() {
    // Tolerance: the requested 1e-8 on every mean square; the reported estimate must be at least
    // the true error in every case. One refusal is expected: the SDOF with damping ratio 1e-8 and
    // a band edge at its damped frequency (the edge sits on the pole to ~1e-16 of the frequency,
    // i.e. to ~1e-8 of the half-width: 2.5e-7 relative).
    let tol = 1e-8;
    let mut checked = 0;
    let mut refused = Vec::new();
    let mut worst_ratio: f64 = 0.0;
    for ((id, value, f1, f2, w, weighted), want) in ms_cases() {
        if f2.is_infinite() {
            continue;
        }
        let m = model(id, value);
        let options = SpectralOptions {
            band: band(f1, f2),
            rel_tol: tol,
            weighting: weighted.then_some(WeightingCurve::Wk),
            ..Default::default()
        };
        let what = format!("model {id} value {value:e} band {f1}-{f2} Hz w {w} Wk {weighted}");
        match SpectralPlan::new(&m).and_then(|mut p| p.evaluate(&road(w), &options)) {
            Ok(r) => {
                assert!(r.converged, "{what}: not converged");
                assert_eq!(r.integration, Integration::Quadrature);
                for (d, want) in want.iter().enumerate() {
                    let ms = r.rms_m_s2[d] * r.rms_m_s2[d];
                    let err = rel(ms, *want);
                    let estimate = 2.0 * r.rms_rel_error[d];
                    assert!(err <= tol, "{what} dof {d}: error {err:e} > tolerance");
                    assert!(
                        estimate >= err,
                        "{what} dof {d}: estimate {estimate:e} < true error {err:e}"
                    );
                    worst_ratio = worst_ratio.max(err / estimate);
                }
                checked += 1;
            }
            Err(FreqError::LightlyDamped {
                limit: DampingLimit::BandEdge { achievable, .. },
                damping_ratio,
                frequency_hz,
                ..
            }) => {
                assert!(achievable > tol, "{what}");
                assert!(rel(f2, frequency_hz) < 1e-12, "{what}: an edge on the pole");
                refused.push(damping_ratio);
            }
            Err(e) => panic!("{what}: {e}"),
        }
    }
    assert_eq!(checked, 83);
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert!((refused[0] - 1e-8).abs() < 1e-12);
    assert!(
        worst_ratio < 1e-2,
        "true error / estimate up to {worst_ratio:e}"
    );
}

#[test]
fn issue_11_quarter_car_with_c_s_1e_minus_12_is_right() {
    // The defect: rms_s 1.97e7 "converged" with an error estimate of 5e-9; the band integral is
    // 1.46398319636e16 m²/s⁴ (RMS 1.2099517e8).
    let r =
        ride_freq::spectral(&quarter_car(1e-12), &road(2.0), &SpectralOptions::default()).unwrap();
    assert!(r.converged);
    assert_rel(
        "rms_s",
        r.rms_m_s2[0],
        1.463_983_196_363_727e16_f64.sqrt(),
        1e-12,
    );
    assert!(r.rms_rel_error[0] < 1e-8);
}

#[test]
fn issue_11_full_band_closed_forms_are_right_or_refused() {
    // Pole-residue (unweighted) within 1e-12 of mpmath for every case, down to c_s = 1e-300
    // (RMS 1.21e152); chain polynomials within their accepted bound or refused; the weighted full
    // band (chain, or quadrature when the chain refuses) within 1e-8, with a bounding estimate.
    let mut chain_refused = Vec::new();
    for ((id, value, _, f2, w, weighted), want) in ms_cases() {
        if !f2.is_infinite() {
            continue;
        }
        let m = model(id, value);
        let rd = road(w);
        let what = format!("model {id} value {value:e} Wk {weighted}");
        let curve = weighted.then_some(WeightingCurve::Wk);
        if !weighted {
            let modal = ModalForm::new(&m).unwrap();
            let names = m.dof_names().to_vec();
            let ms = exact::mean_square_white_velocity(&modal, &rd, Band::Full, &names).unwrap();
            for (d, want) in want.iter().enumerate() {
                assert_rel(&format!("{what} pole-residue dof {d}"), ms[d], *want, 1e-12);
            }
        }
        let full = SpectralOptions {
            band: Band::Full,
            weighting: curve,
            ..Default::default()
        };
        let r = ride_freq::spectral(&m, &rd, &full).unwrap();
        for (d, want) in want.iter().enumerate() {
            let err = rel(r.rms_m_s2[d] * r.rms_m_s2[d], *want);
            assert!(err <= 1e-8, "{what} dof {d}: {err:e}");
            if r.integration == Integration::Quadrature {
                assert!(2.0 * r.rms_rel_error[d] >= err, "{what} dof {d}");
            }
        }
        let ev = ChainEvaluator::new(&m, curve).unwrap();
        match ev.evaluate(ev.nominal(), &rd) {
            Ok(c) => {
                for (d, want) in want.iter().enumerate() {
                    let err = rel(c.rms_m_s2[d] * c.rms_m_s2[d], *want);
                    assert!(err <= CHAIN_MAX_REL_ERROR, "{what} chain dof {d}: {err:e}");
                }
            }
            Err(e @ (FreqError::IllConditioned { .. } | FreqError::Overflow { .. })) => {
                chain_refused.push((id, value, weighted, e))
            }
            Err(e) => panic!("{what}: {e}"),
        }
    }
    // The chain refuses the weighted quarter car from c_s = 2e-3 down (the weighting's poles are
    // far better damped than the car's), the light top at c_a = 0 (4e-10 against 0.05), and
    // c_s = 1e-300, whose mean squares overflow on the way. Its bound is conservative: the paper
    // chain with c_s = 1e-12 (one mode at 2e-5) is refused at an estimated 5e-8 while its actual
    // error is 1.1e-10 (the pole-residue route, which `Band::Full` uses, is within 1e-12).
    let refused = |id: f64, v: f64, wt: bool| {
        chain_refused
            .iter()
            .any(|(a, b, c, _)| *a == id && *b == v && *c == wt)
    };
    assert!(refused(2.0, 2e-3, true) && refused(2.0, 1e-12, true));
    assert!(refused(2.0, 1e-300, false));
    assert!(refused(3.0, 0.0, false));
    assert!(!refused(2.0, 1e-12, false) && !refused(2.0, 1e-100, false));
    assert!(refused(4.0, 1e-12, false));
    assert!(!refused(2.0, 2000.0, true) && !refused(2.0, 0.2, true));
    assert_eq!(chain_refused.len(), 10, "{chain_refused:?}");
}

#[test]
fn issue_11_closed_forms_at_c_s_1e_minus_12_100_300_against_the_quarter_car_references() {
    let rd = road(2.0);
    for (c_s, ms_s, ms_u) in [
        (1e-12, 1.463_983_196_363_73e16, 8.319_417_236_790_6e18),
        (1e-100, 1.463_983_196_363_73e104, 8.319_417_236_790_6e106),
        (1e-300, 1.463_983_196_363_73e304, 8.319_417_236_790_6e306),
    ] {
        let m = quarter_car(c_s);
        let modal = ModalForm::new(&m).unwrap();
        let ms = exact::mean_square_white_velocity(&modal, &rd, Band::Full, &["s", "u"]).unwrap();
        assert_rel(&format!("{c_s:e} s"), ms[0], ms_s, 1e-12);
        assert_rel(&format!("{c_s:e} u"), ms[1], ms_u, 1e-12);
        let ev = ChainEvaluator::new(&m, None).unwrap();
        match ev.evaluate(ev.nominal(), &rd) {
            Ok(r) => {
                assert_rel("chain s", r.rms_m_s2[0], ms_s.sqrt(), 1e-12);
                assert_rel("chain u", r.rms_m_s2[1], ms_u.sqrt(), 1e-12);
            }
            Err(FreqError::Overflow { .. }) => assert_eq!(c_s, 1e-300),
            Err(e) => panic!("{c_s:e}: {e}"),
        }
    }
    // Beyond the f64 range: c_s = 1e-303 makes the mean square of u 8e309.
    let modal = ModalForm::new(&quarter_car(1e-303)).unwrap();
    let e = exact::mean_square_white_velocity(&modal, &rd, Band::Full, &["s", "u"]).unwrap_err();
    assert!(
        matches!(
            e,
            FreqError::LightlyDamped {
                limit: DampingLimit::Overflow { .. },
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn issue_11_subnormal_damping_is_lightly_damped_stable_and_refused() {
    let m = quarter_car(1e-320);
    let modal = ModalForm::new(&m).unwrap();
    // Stable (Re λ is a negative subnormal), but both modes are lightly damped…
    assert!(modal.is_stable());
    let modes = modal.modes(&m).unwrap();
    let light = modes.lightly_damped(LIGHT_DAMPING_RATIO);
    assert_eq!(light.len(), 2);
    assert!(light.iter().all(|(_, x)| x.eigenvalue.re < 0.0));
    // …and every spectral result that involves them is refused, naming the mode.
    let subnormal = |e: FreqError| {
        assert!(
            matches!(
                e,
                FreqError::LightlyDamped {
                    limit: DampingLimit::Subnormal,
                    ..
                }
            ),
            "{e}"
        )
    };
    subnormal(ride_freq::spectral(&m, &road(2.0), &SpectralOptions::default()).unwrap_err());
    let full = SpectralOptions {
        band: Band::Full,
        ..Default::default()
    };
    subnormal(ride_freq::spectral(&m, &road(2.0), &full).unwrap_err());
    subnormal(ride_freq::spectral(&m, &road(2.5), &full).unwrap_err());
    // The default models have no lightly damped mode.
    for p in presets::NAMES {
        let m = presets::by_name(p).unwrap();
        let modes = ModalForm::new(&m).unwrap().modes(&m).unwrap();
        assert!(modes.lightly_damped(LIGHT_DAMPING_RATIO).is_empty(), "{p}");
    }
}

#[test]
fn poles_of_lightly_damped_models_match_mpmath() {
    // Re λ to 1e-12 relative down to damping ratios of 2e-304 (observed ≈ 1e-15): the refinement
    // on Z(λ) keeps the real part of φᵀZφ out of its imaginary part.
    let (_, rows) = crate_reference("light_damping_poles.csv");
    let mut last = (f64::NAN, f64::NAN);
    let mut poles: Vec<C64> = Vec::new();
    let mut index = 0;
    for r in rows {
        if (r[0], r[1]) != last {
            last = (r[0], r[1]);
            let m = model(r[0], r[1]);
            poles = ModalForm::new(&m)
                .unwrap()
                .poles()
                .iter()
                .copied()
                .filter(|p| p.im > 0.0)
                .collect();
            poles.sort_by(|a, b| a.im.total_cmp(&b.im));
            index = 0;
        }
        let p = poles[index];
        index += 1;
        let what = format!("model {} value {:e} pole {}", r[0], r[1], index);
        assert_rel(&format!("{what} Re"), p.re, r[2], 1e-12);
        assert_rel(&format!("{what} Im"), p.im, r[3], 1e-14);
    }
}

/// Elasticities (p/RMS_d)·∂RMS_d/∂p from the reference file, grouped by case.
type ElasticityCase = ((f64, f64, f64, f64), Vec<(usize, usize, f64)>);

fn elasticity_cases() -> Vec<ElasticityCase> {
    let (_, rows) = crate_reference("light_damping_elasticity.csv");
    let mut out: Vec<ElasticityCase> = Vec::new();
    for r in rows {
        let key = (r[0], r[1], r[2], r[3]);
        let entry = (r[4] as usize, r[5] as usize, r[6]);
        match out.last_mut() {
            Some((k, v)) if *k == key => v.push(entry),
            _ => out.push((key, vec![entry])),
        }
    }
    out
}

#[test]
fn issue_11_gradients_match_mpmath_elasticities_or_are_refused() {
    // Tolerance: 1e-6 on every elasticity (observed: full band ≈ 2e-15, band ≈ 4e-9). The band
    // gradient refuses below damping ratios of ~1e-9 (mass and stiffness derivatives cancel to
    // ε/ζ); the full band never needs to.
    let rd = road(2.0);
    let mut band_refused = Vec::new();
    for ((id, value, f1, f2), want) in elasticity_cases() {
        let m = model(id, value);
        let p: Vec<f64> = m.parameters().iter().map(|p| p.value).collect();
        let what = format!("model {id} value {value:e} band {f1}-{f2}");
        let (d_rms, rms) = if f2.is_infinite() {
            let ev = ChainEvaluator::new(&m, None).unwrap();
            let g = ev.gradient(ev.nominal(), &rd).unwrap();
            (g.d_rms, g.metrics.rms_m_s2)
        } else {
            let options = SpectralOptions {
                band: band(f1, f2),
                rel_tol: 1e-10,
                ..Default::default()
            };
            match band_gradient(&m, &rd, &options) {
                Ok(g) => (g.d_rms, g.result.rms_m_s2),
                Err(FreqError::UnresolvedDerivative { relative_error, .. }) => {
                    assert!(relative_error > 1e-6);
                    band_refused.push((id, value));
                    continue;
                }
                Err(e) => panic!("{what}: {e}"),
            }
        };
        for (k, d, e) in want {
            let got = p[k] / rms[d] * d_rms[k][d];
            assert!(
                (got - e).abs() <= 1e-6,
                "{what} parameter {k} dof {d}: {got} vs {e}"
            );
        }
    }
    // Resolved down to damping ratio 3.6e-9 (quarter car, c_s = 2e-5) and 1e-8 (SDOF); refused at
    // 3.6e-11, 1.8e-16 (quarter car) and 1e-12 (SDOF).
    let sdof_1e_12 = 2.0 * 1e-12 * (60000.0f64 * 80.0).sqrt();
    assert_eq!(band_refused.len(), 3, "{band_refused:?}");
    for (id, value) in [(2.0, 2e-7), (2.0, 1e-12), (1.0, sdof_1e_12)] {
        assert!(
            band_refused
                .iter()
                .any(|&(a, b)| a == id && rel(b, value) < 1e-12),
            "{band_refused:?}"
        );
    }
}

#[test]
fn issue_11_band_elasticity_of_rms_s_to_c_s_is_minus_one_half_and_matches_finite_differences() {
    // The defect: −2.6e-17 against the closed form's −0.5. With the resonance inside the band and
    // ζ → 0 the elasticity tends to −1/2; the central difference of the (now correct) band RMS
    // agrees to 1e-6.
    let rd = road(2.0);
    let tight = SpectralOptions {
        rel_tol: 1e-11,
        ..Default::default()
    };
    for c_s in [2e-3, 2e-5] {
        let m = quarter_car(c_s);
        let g = band_gradient(
            &m,
            &rd,
            &SpectralOptions {
                rel_tol: 1e-10,
                ..Default::default()
            },
        )
        .unwrap();
        let k = 4; // c_s
        let rms = g.result.rms_m_s2[0];
        let e = c_s / rms * g.d_rms[k][0];
        assert!((e + 0.5).abs() < 1e-6, "c_s {c_s:e}: {e}");
        let h = 1e-4 * c_s;
        let at = |c: f64| {
            ride_freq::spectral(&quarter_car(c), &rd, &tight)
                .unwrap()
                .rms_m_s2[0]
        };
        let fd = (at(c_s + h) - at(c_s - h)) / (2.0 * h) * c_s / rms;
        assert!((e - fd).abs() < 1e-6, "c_s {c_s:e}: {e} vs difference {fd}");
        // The full band's exact gradient says the same.
        let ev = ChainEvaluator::new(&m, None).unwrap();
        let full = ev.gradient(ev.nominal(), &rd).unwrap();
        let ef = c_s / full.metrics.rms_m_s2[0] * full.d_rms[k][0];
        assert!((ef + 0.5).abs() < 1e-6, "{ef}");
    }
    // At c_s = 1e-12 (ζ = 1.8e-16) the band gradient is refused; the full band's is −0.5 to 1e-12.
    let m = quarter_car(1e-12);
    let e = band_gradient(&m, &rd, &SpectralOptions::default()).unwrap_err();
    assert!(matches!(e, FreqError::UnresolvedDerivative { .. }), "{e}");
    let ev = ChainEvaluator::new(&m, None).unwrap();
    let full = ev.gradient(ev.nominal(), &rd).unwrap();
    let ef = 1e-12 / full.metrics.rms_m_s2[0] * full.d_rms[4][0];
    assert!((ef + 0.5).abs() < 1e-12, "{ef}");
}

#[test]
fn resonance_window_kernels_reconstruct_the_response_and_the_inverse() {
    // H·x and Z⁻¹·x of the modal form, divided by x, equal the direct solve and a dense inverse
    // where both are accurate (off the resonance): the oracles of the window kernels.
    let m = paper(1e-3);
    let modal = ModalForm::new(&m).unwrap();
    let mats = m.assemble();
    let n = m.len();
    let (k, pole) = modal
        .poles()
        .iter()
        .enumerate()
        .filter(|(_, p)| p.im > 0.0)
        .min_by(|a, b| (-a.1.re / a.1.norm()).total_cmp(&(-b.1.re / b.1.norm())))
        .map(|(k, p)| (k, *p))
        .unwrap();
    let mut out = vec![C64::new(0.0, 0.0); n];
    let mut zx = vec![C64::new(0.0, 0.0); n * n];
    let mut g = vec![C64::new(0.0, 0.0); 2 * n];
    for delta in [-3.0, -0.2, 0.5, 4.0] {
        let omega = pole.im + delta;
        let x = C64::new(0.0, omega) - pole;
        modal.evaluate_times_pole(omega, k, x, &mut out, &mut g);
        let h = modal.evaluate(omega);
        for d in 0..n {
            assert!(
                common::crel(out[d] / x, h[d]) < 1e-10,
                "H dof {d} at δ {delta}"
            );
        }
        modal.inverse_times_pole(omega, k, x, &mut zx, &mut g);
        // Z(jω)·(Z⁻¹·x)/x = I
        for i in 0..n {
            for j in 0..n {
                let mut acc = C64::new(0.0, 0.0);
                for l in 0..n {
                    let z = C64::new(
                        mats.stiffness[(i, l)]
                            - if i == l {
                                omega * omega * mats.mass[i]
                            } else {
                                0.0
                            },
                        omega * mats.damping[(i, l)],
                    );
                    acc += z * zx[l * n + j] / x;
                }
                let want = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (acc - C64::new(want, 0.0)).norm() < 1e-8,
                    "Z·Z⁻¹ ({i},{j}) at δ {delta}: {acc}"
                );
            }
        }
    }
}

#[test]
fn issue_11_tolerance_below_what_the_modal_form_resolves_is_refused() {
    // 1e-13 is tighter than the modal form's accuracy near a resonance (1e-12 of its share).
    let r = ride_freq::spectral(
        &quarter_car(1e-9),
        &road(2.0),
        &SpectralOptions {
            rel_tol: 1e-13,
            ..Default::default()
        },
    );
    match r {
        Err(FreqError::LightlyDamped {
            limit:
                DampingLimit::Tolerance {
                    achievable,
                    requested,
                },
            ..
        }) => {
            assert_eq!(requested, 1e-13);
            assert!(achievable > 1e-13);
        }
        other => panic!("{other:?}"),
    }
}
