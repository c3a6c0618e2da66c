//! The selected-output gradient (`SelectedGradient`, the optimiser's) against the all-outputs
//! reverse-mode gradient (bit for bit: the same arithmetic) and the forward-mode dual numbers
//! (to rounding), on reused scratch, for several presets, outputs, parameters and weightings.
use ride_freq::closed::{ChainEvaluator, ChainOutput, ExactGradient, SelectedGradient};
use ride_freq::FreqError;
use ride_iso::{RoadClass, RoadPsd, TemporalRoadPsd, WeightingCurve};
use ride_model::{presets, Model};

fn class_e() -> TemporalRoadPsd {
    RoadPsd::from_class(RoadClass::E, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap()
}

/// An output's value and its derivative with respect to model parameter `j` in the all-outputs
/// gradient.
fn entry(g: &ExactGradient, o: ChainOutput, j: usize) -> (f64, f64) {
    let m = &g.metrics;
    match o {
        ChainOutput::Rms(d) => (m.rms_m_s2[d], g.d_rms[j][d]),
        ChainOutput::Seat => (m.seat.unwrap(), g.d_seat.as_ref().unwrap()[j]),
        ChainOutput::Stht => (m.stht.unwrap(), g.d_stht.as_ref().unwrap()[j]),
        ChainOutput::Response(r) => (m.response_rms[r], g.d_response_rms[j][r]),
    }
}

/// Equal bits, or both NaN.
#[track_caller]
fn assert_same(what: &str, a: f64, b: f64) {
    assert!(
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
        "{what}: selected {a:e} vs full {b:e}"
    );
}

/// Every output a model's evaluator has: the DOFs, SEAT and STHT where the roles exist, the
/// responses.
fn all_outputs(m: &Model, ev: &ChainEvaluator) -> Vec<ChainOutput> {
    let r = m.roles();
    let mut out: Vec<ChainOutput> = (0..m.len()).map(ChainOutput::Rms).collect();
    if r.seat_surface.is_some() && r.seat_base.is_some() {
        out.push(ChainOutput::Seat);
    }
    if r.head.is_some() && r.seat_surface.is_some() {
        out.push(ChainOutput::Stht);
    }
    out.extend((0..ev.response_count()).map(ChainOutput::Response));
    out
}

/// Parameter values set on a model.
type Point = Vec<(&'static str, f64)>;

/// The models, each with responses and parameter points (the nominal one, then perturbations).
fn cases() -> Vec<(Model, Vec<&'static str>, Vec<Point>)> {
    let paper = presets::paper_8dof();
    let qc = presets::quarter_car();
    vec![
        (
            paper,
            vec![
                "suspension_travel",
                "tire_force",
                "seat_travel",
                "cushion_deflection",
                "acc:h",
            ],
            vec![
                vec![],
                vec![("c_u", 50.0)],
                vec![("k_tp", 40000.0), ("m_ut", 31.0), ("c_cf", 900.0)],
            ],
        ),
        (
            qc,
            vec!["rel:s:u", "tire_force", "acc:u", "vel:s", "rel:u:road"],
            vec![
                vec![],
                vec![("c_u", 250.0)],
                vec![("k_s", 2000.0), ("c_s", 1300.0)],
            ],
        ),
        (presets::seat_quarter_car(), vec![], vec![vec![]]),
        (presets::driver_rigid_seat(), vec!["acc:h"], vec![vec![]]),
    ]
}

/// The plans of one evaluator: each output alone over all parameters, all outputs over a few
/// parameters in a shuffled order, and outputs repeated and out of order.
fn plans(m: &Model, ev: &ChainEvaluator) -> Vec<(Vec<ChainOutput>, Vec<usize>)> {
    let outs = all_outputs(m, ev);
    let np = m.parameters().len();
    let every: Vec<usize> = (0..np).collect();
    let mut plans: Vec<(Vec<ChainOutput>, Vec<usize>)> =
        outs.iter().map(|&o| (vec![o], every.clone())).collect();
    plans.push((outs.clone(), vec![np - 1, 0, np / 2]));
    let mut mixed: Vec<ChainOutput> = outs.iter().rev().copied().collect();
    mixed.push(outs[0]);
    plans.push((mixed, vec![1, 1, np - 2]));
    plans
}

#[test]
fn selected_outputs_equal_the_full_gradient_bit_for_bit() {
    let road = class_e();
    let mut checked = 0;
    for (model, specs, points) in cases() {
        let rs = model.responses(&specs).unwrap();
        for weighting in [None, Some(WeightingCurve::Wk), Some(WeightingCurve::Wd)] {
            let ev = ChainEvaluator::with_responses(&model, weighting, &rs).unwrap();
            for (outputs, params) in plans(&model, &ev) {
                let plan = SelectedGradient::new(&ev, &outputs, &params).unwrap();
                // One scratch across the points: nothing of a previous point may remain.
                let mut s = plan.scratch();
                for point in &points {
                    let mut m = model.clone();
                    for (name, v) in point {
                        m.set(name, *v).unwrap();
                    }
                    let p: Vec<f64> = m.parameters().iter().map(|q| q.value).collect();
                    let full = ev.gradient(&p, &road).unwrap();
                    plan.evaluate(&p, &road, &mut s).unwrap();
                    for (i, &o) in outputs.iter().enumerate() {
                        let what = format!("{} {weighting:?} {point:?} {o:?}", model.name());
                        assert_same(&what, s.values()[i], entry(&full, o, 0).0);
                        for (k, &j) in params.iter().enumerate() {
                            let name = &ev.parameter_names()[j];
                            let d = s.derivatives(i)[k];
                            assert_same(&format!("{what} d/d{name}"), d, entry(&full, o, j).1);
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 5000, "{checked} entries compared");
}

#[test]
fn selected_outputs_equal_forward_mode_to_rounding() {
    // The dual-number passes are an independent differentiation of the same closed form: the
    // tolerance of the reverse-mode gradient's own test (1e-9 of the output's scale).
    let road = class_e();
    for (model, specs, points) in cases() {
        let rs = model.responses(&specs).unwrap();
        for weighting in [None, Some(WeightingCurve::Wk)] {
            let ev = ChainEvaluator::with_responses(&model, weighting, &rs).unwrap();
            let outputs = all_outputs(&model, &ev);
            let params: Vec<usize> = (0..model.parameters().len()).collect();
            let plan = SelectedGradient::new(&ev, &outputs, &params).unwrap();
            let mut s = plan.scratch();
            for point in &points {
                let mut m = model.clone();
                for (name, v) in point {
                    m.set(name, *v).unwrap();
                }
                let p: Vec<f64> = m.parameters().iter().map(|q| q.value).collect();
                let fwd = ev.gradient_forward(&p, &road).unwrap();
                plan.evaluate(&p, &road, &mut s).unwrap();
                for (i, &o) in outputs.iter().enumerate() {
                    let (v, _) = entry(&fwd, o, 0);
                    assert_eq!(s.values()[i].to_bits(), v.to_bits(), "{o:?}");
                    for &j in &params {
                        let (a, b) = (s.derivatives(i)[j], entry(&fwd, o, j).1);
                        let what = format!(
                            "{} {weighting:?} {point:?} {o:?} d/d{}",
                            model.name(),
                            ev.parameter_names()[j]
                        );
                        if !a.is_finite() || !b.is_finite() {
                            assert!(a.is_nan() && b.is_nan() || a == b, "{what}: {a} vs {b}");
                            continue;
                        }
                        let scale = v.abs() / p[j].abs().max(1e-3);
                        assert!(
                            (a - b).abs() <= 1e-9 * scale.max(b.abs()),
                            "{what}: selected {a:e} forward {b:e}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_selection_outside_the_evaluator_is_refused_naming_it() {
    use ride_freq::closed::SelectionError as E;
    let qc = presets::quarter_car();
    let rs = qc.responses(&["rel:s:u"]).unwrap();
    let ev = ChainEvaluator::with_responses(&qc, None, &rs).unwrap();
    let np = qc.parameters().len();
    for (outputs, params, want) in [
        (
            vec![ChainOutput::Rms(2)],
            vec![0],
            E::Dof { index: 2, dofs: 2 },
        ),
        (
            vec![ChainOutput::Response(1)],
            vec![0],
            E::Response {
                index: 1,
                responses: 1,
            },
        ),
        (
            vec![ChainOutput::Rms(0)],
            vec![np],
            E::Parameter {
                index: np,
                parameters: np,
            },
        ),
        (
            vec![ChainOutput::Seat],
            vec![0],
            E::Roles { output: "seat" },
        ),
        (
            vec![ChainOutput::Stht],
            vec![0],
            E::Roles { output: "stht" },
        ),
    ] {
        let e = SelectedGradient::new(&ev, &outputs, &params).unwrap_err();
        assert_eq!(e, want);
        assert!(!e.to_string().is_empty());
    }
}

#[test]
fn the_evaluation_refuses_what_the_full_gradient_refuses() {
    let qc = presets::quarter_car();
    let ev = ChainEvaluator::new(&qc, None).unwrap();
    let plan = SelectedGradient::new(&ev, &[ChainOutput::Rms(0)], &[0]).unwrap();
    let mut s = plan.scratch();
    let road = class_e();
    let short = &ev.nominal()[1..];
    assert_eq!(
        plan.evaluate(short, &road, &mut s).unwrap_err(),
        ev.gradient(short, &road).unwrap_err()
    );
    let mut negative = ev.nominal().to_vec();
    negative[0] = -1.0;
    let e = plan.evaluate(&negative, &road, &mut s).unwrap_err();
    assert_eq!(e, ev.gradient(&negative, &road).unwrap_err());
    assert!(matches!(e, FreqError::Parameter(_)), "{e:?}");
    let rough = RoadPsd::from_class(RoadClass::E, 2.5)
        .unwrap()
        .at_speed(20.0)
        .unwrap();
    assert_eq!(
        plan.evaluate(ev.nominal(), &rough, &mut s).unwrap_err(),
        FreqError::NotWhite { waviness: 2.5 }
    );
}
