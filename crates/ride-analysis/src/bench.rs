//! `bench`: throughput of the numerical kernels, per unit of work (ns per frequency point, µs per
//! spectral or exact evaluation, sets/s, ns per time step). Sizes live here, in one place. Each
//! measurement is handed to the caller as one line of text as soon as it is made.
use std::hint::black_box;
use std::time::Instant;

use num_complex::Complex64 as C64;
use ride_freq::{Band, DirectSolver, ModalForm, SpectralOptions, SpectralPlan};
use ride_iso::{RoadClass, RoadPsd, TemporalRoadPsd};
use ride_model::Model;

use crate::error::AnalysisError;

/// Frequency-grid sizes of the FRF kernels.
pub const FRF_POINTS: [usize; 3] = [1_000, 10_000, 100_000];
/// Repeats per measurement (best and median are reported).
pub const REPEATS: usize = 7;

fn time<F: FnMut()>(repeats: usize, mut f: F) -> (f64, f64) {
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[0], t[t.len() / 2])
}

/// Times the kernels on `model` (`quick`: fewer repeats and sizes), handing every result line to
/// `emit` as it is measured.
pub fn run<E: From<AnalysisError>>(
    model: &Model,
    quick: bool,
    mut emit: impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let repeats = if quick { 2 } else { REPEATS };
    emit(&format!(
        "ride bench: model {} ({} DOFs), one thread, best / median of {repeats}",
        model.name(),
        model.len()
    ))?;
    if model.contacts().len() > 1 {
        // The single-input kernels do not take it: the multi-input evaluation alone.
        return vehicle(model, repeats, &mut emit);
    }
    frequency_response(model, repeats, quick, &mut emit)?;
    spectral(model, repeats, quick, &mut emit)?;
    time_domain(model, repeats, quick, &mut emit)?;
    planning(model, repeats, quick, &mut emit)?;
    fit_and_optimise(repeats, &mut emit)?;
    vehicle(&ride_model::presets::full_car_driver(), repeats, &mut emit)?;
    vehicle(
        &ride_model::presets::full_car_two_occupants(),
        repeats,
        &mut emit,
    )
}

/// Issue 18: the multi-input spectral evaluation (dense LU per frequency, one right-hand side per
/// track, quadrature) of a model with several road contacts (`full-car-driver` unless the model
/// benchmarked has several contacts itself): class E, 80 km/h, 0.5–80 Hz.
fn vehicle<E: From<AnalysisError>>(
    model: &Model,
    repeats: usize,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let fail = |e: String| AnalysisError::failed(e);
    let road = RoadPsd::from_class(RoadClass::E, 2.0)
        .and_then(|r| r.at_speed(80.0 / 3.6))
        .map_err(|e| fail(e.to_string()))?;
    let plan = ride_freq::InputsPlan::new(model, &[]).map_err(|e| fail(e.to_string()))?;
    for (label, tol) in [("1e-6", 1e-6), ("1e-8", 1e-8)] {
        for (cname, coherence) in [
            ("identical", ride_freq::Coherence::Identical),
            ("independent", ride_freq::Coherence::Independent),
        ] {
            let options = SpectralOptions {
                band: Band::DEFAULT,
                rel_tol: tol,
                ..SpectralOptions::default()
            };
            let evals = plan
                .evaluate(&road, &coherence, &options)
                .map(|r| r.evaluations)
                .unwrap_or(0);
            let (b, m) = time(repeats.max(20), || {
                black_box(plan.evaluate(black_box(&road), &coherence, &options).ok());
            });
            emit(&format!(
                "{:<44} {:>10.2} {:>10.2} µs/eval ({evals} points)",
                format!(
                    "{} ({} DOFs, {} inputs) {cname}, tol {label}",
                    model.name(),
                    model.len(),
                    model.contacts().len()
                ),
                b * 1e6,
                m * 1e6
            ))?;
        }
    }
    Ok(())
}

/// Points of the benchmark fit.
pub const FIT_POINTS: usize = 200;
/// Repeats of the benchmark optimisation (best and median reported), quick or not.
pub const OPTIMISE_REPEATS: usize = 50;

/// `ride fit` and `ride optimise` end to end (planning included), on fixed problems whatever the
/// model: a 4-parameter fit of `paper-8dof`'s apparent mass (k_tp, c_tp, m_ut, c_ut from
/// 1.3, 0.7, 0.8, 1.25 times their values) to its exact curve at [`FIT_POINTS`] log-spaced
/// frequencies 0.5–20 Hz; the 2-parameter (c_s, k_s) minimisation of `quarter-car`'s body RMS
/// acceleration over the full band (class C, 72 km/h) under a suspension-travel limit (the
/// travel at c_s = 1.5 c_s*), one start. `bench/python/bench_fit.py` runs both in scipy.
fn fit_and_optimise<E: From<AnalysisError>>(
    repeats: usize,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    use crate::fit::{self, FitMode, Quantity, QuantityModel, TargetPoint};
    use crate::optimise::{self, Constraint, OptimiseConfig};
    let truth = ride_model::presets::by_name("paper-8dof").expect("preset");
    let names: Vec<String> = ["k_tp", "c_tp", "m_ut", "c_ut"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let qm = QuantityModel::new(&truth, &Quantity::ApparentMass, &[])?;
    let mut s = qm.scratch();
    let target: Vec<TargetPoint> = (0..FIT_POINTS)
        .map(|i| {
            let f = 0.5 * 40f64.powf(i as f64 / (FIT_POINTS - 1) as f64);
            let q = qm.evaluate(&[], f, &mut [], &mut s).expect("damped");
            TargetPoint {
                frequency_hz: f,
                magnitude: q.norm(),
                phase_deg: None,
                std: None,
            }
        })
        .collect();
    let mut start = truth.clone();
    for (n, f) in names.iter().zip([1.3, 0.7, 0.8, 1.25]) {
        let v = start.get(n).expect("preset parameter");
        start.set(n, v * f).expect("in range");
    }
    let w = vec![1.0; FIT_POINTS];
    let mut iterations = 0;
    let (best, median) = time(repeats, || {
        let r = fit::fit(
            &start,
            &Quantity::ApparentMass,
            &names,
            &[],
            &target,
            &w,
            FitMode::Magnitude,
        )
        .expect("the benchmark fit runs");
        iterations = r.iterations;
        black_box(r);
    });
    emit(&format!(
        "fit: 4 parameters, apparent mass, {FIT_POINTS} frequencies ({iterations} LM iterations): {:.3} / {:.3} ms",
        best * 1e3,
        median * 1e3
    ))?;
    let qc = ride_model::presets::by_name("quarter-car").expect("preset");
    let analysis = crate::gradient::GradientConfig {
        road: crate::road::RoadConfig {
            level: Some(crate::road::RoadLevel::Class(RoadClass::C)),
            waviness: 2.0,
        },
        speed_kmh: 72.0,
        band: Band::Full,
        ..Default::default()
    };
    let road = analysis.road.at_speed_or_class_e(analysis.speed_kmh)?;
    let s0 = road.white_velocity_level().expect("waviness 2");
    let (ms, mu, ks, kt): (f64, f64, f64, f64) = (270.0, 27.0, 20_000.0, 160_000.0);
    let cs = 1.5 * ks * ((ms + mu) / kt).sqrt();
    let limit = (s0 * (ms + mu) / (4.0 * cs)).sqrt();
    let config = OptimiseConfig {
        params: vec!["c_s".into(), "k_s".into()],
        bounds: vec![],
        objective: "rms_s".into(),
        constraints: vec![Constraint {
            metric: "rms_suspension_travel".into(),
            limit,
        }],
        analysis,
        starts: 0,
        seed: 0,
    };
    let mut evaluations = 0;
    // A fraction of a millisecond: many repeats, so that the best is the machine's and not the
    // load's (bench/python/bench_fit.py takes SLSQP's best of 50 likewise).
    let (best, median) = time(OPTIMISE_REPEATS, || {
        let r = optimise::run(&qc, &config).expect("the benchmark optimisation runs");
        evaluations = r.evaluations;
        black_box(r);
    });
    emit(&format!(
        "optimise: 2 parameters, 1 constraint, full band closed form, 1 start ({evaluations} evaluations), best / median of {OPTIMISE_REPEATS}: {:.3} / {:.3} ms",
        best * 1e3,
        median * 1e3
    ))?;
    optimiser_evaluation(&qc, &road, emit)
}

/// Evaluations per timed sample of [`optimiser_evaluation`].
const EVALUATION_BATCH: usize = 100;

/// One evaluation of the benchmark optimisation at its start: the objective's and the
/// constraint's values and derivatives with respect to (c_s, k_s) from the selected-output
/// gradient it uses, against the all-outputs reverse-mode gradient.
fn optimiser_evaluation<E: From<AnalysisError>>(
    qc: &Model,
    road: &ride_iso::TemporalRoadPsd,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    use ride_freq::closed::{ChainEvaluator, ChainOutput, SelectedGradient};
    let fail = |e: String| AnalysisError::failed(e);
    let rs = qc
        .responses(&["suspension_travel"])
        .map_err(|e| fail(e.to_string()))?;
    let ev = ChainEvaluator::with_responses(qc, None, &rs).map_err(|e| fail(e.to_string()))?;
    let index: Vec<usize> = ["c_s", "k_s"]
        .iter()
        .map(|n| qc.parameter_index(n).map_err(|e| fail(e.to_string())))
        .collect::<std::result::Result<_, _>>()?;
    let s = qc
        .dof_index("s")
        .ok_or_else(|| fail("quarter-car has no DOF s".into()))?;
    let outputs = [ChainOutput::Rms(s), ChainOutput::Response(0)];
    let plan = SelectedGradient::new(&ev, &outputs, &index).map_err(|e| fail(e.to_string()))?;
    let mut scratch = plan.scratch();
    let p = ev.nominal().to_vec();
    let (sel, _) = time(REPEATS.max(20), || {
        for _ in 0..EVALUATION_BATCH {
            black_box(plan.evaluate(black_box(&p), road, &mut scratch).ok());
        }
    });
    let (all, _) = time(REPEATS.max(20), || {
        for _ in 0..EVALUATION_BATCH {
            black_box(ev.gradient(black_box(&p), road).ok());
        }
    });
    let per = |t: f64| t / EVALUATION_BATCH as f64 * 1e6;
    emit(&format!(
        "optimise evaluation (rms_s, travel; d/d c_s, k_s): selected-output gradient {:.3} µs, all-outputs gradient {:.3} µs (best of 20 batches of {EVALUATION_BATCH})",
        per(sel),
        per(all)
    ))
}

/// The modal form and the FRF kernels (direct and modal, one at a time and batched).
fn frequency_response<E: From<AnalysisError>>(
    model: &Model,
    repeats: usize,
    quick: bool,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let fail = |e: String| AnalysisError::failed(e);
    let n = model.len();
    let sizes: &[usize] = if quick { &FRF_POINTS[..1] } else { &FRF_POINTS };
    let solver = DirectSolver::new(&model.assemble());
    let modal = ModalForm::new(model).map_err(|e| fail(e.to_string()))?;
    let (b, m) = time(repeats.max(20), || {
        black_box(ModalForm::new(black_box(model)).ok());
    });
    emit(&format!(
        "{:<44} {:>10.2} {:>10.2} µs",
        "modal form: eigen + refinement (once)",
        b * 1e6,
        m * 1e6
    ))?;
    for &points in sizes {
        let omegas: Vec<f64> = (0..points)
            .map(|i| {
                2.0 * std::f64::consts::PI * 0.1 * 1000f64.powf(i as f64 / (points - 1) as f64)
            })
            .collect();
        let mut out = vec![C64::new(0.0, 0.0); n * points];
        let mut scratch = solver.scratch();
        let label = if solver.is_chain() {
            "chain recursion"
        } else {
            "dense LU"
        };
        let (b, m) = time(repeats, || {
            for (i, &w) in omegas.iter().enumerate() {
                solver.solve_with(w, &mut out[i * n..(i + 1) * n], &mut scratch);
            }
            black_box(&out);
        });
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} ns/point",
            format!("FRF direct ({label}), one at a time, {points}"),
            b / points as f64 * 1e9,
            m / points as f64 * 1e9
        ))?;
        let (b, m) = time(repeats, || {
            solver.solve_batch(&omegas, &mut out, &mut scratch);
            black_box(&out);
        });
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} ns/point",
            format!("FRF direct ({label}), batched, {points}"),
            b / points as f64 * 1e9,
            m / points as f64 * 1e9
        ))?;
        let mut inv = vec![C64::new(0.0, 0.0); modal.poles().len()];
        let (b, m) = time(repeats, || {
            for (i, &w) in omegas.iter().enumerate() {
                modal.evaluate_with(w, &mut out[i * n..(i + 1) * n], &mut inv);
            }
            black_box(&out);
        });
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} ns/point",
            format!("FRF modal, one at a time, {points}"),
            b / points as f64 * 1e9,
            m / points as f64 * 1e9
        ))?;
        let mut ms = modal.scratch();
        let (b, m) = time(repeats, || {
            modal.evaluate_batch(&omegas, &mut out, &mut ms);
            black_box(&out);
        });
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} ns/point",
            format!("FRF modal, batched, {points}"),
            b / points as f64 * 1e9,
            m / points as f64 * 1e9
        ))?;
    }
    Ok(())
}

/// Band and full-band spectral evaluations, the chain closed form, its gradients and batches.
fn spectral<E: From<AnalysisError>>(
    model: &Model,
    repeats: usize,
    quick: bool,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let fail = |e: String| AnalysisError::failed(e);
    let road = RoadPsd::from_class(RoadClass::E, 2.0)
        .and_then(|r| r.at_speed(80.0 / 3.6))
        .map_err(|e| fail(e.to_string()))?;
    let mut plan = SpectralPlan::new(model).map_err(|e| fail(e.to_string()))?;
    band_rows(
        &mut plan,
        &road,
        "spectral 0.5-80 Hz, class E,",
        repeats,
        emit,
    )?;
    // Issue 13: the same evaluations with five responses besides the accelerations.
    let responses = model
        .responses(&five_responses(model))
        .map_err(|e| fail(e.to_string()))?;
    let mut with =
        SpectralPlan::with_responses(model, &responses).map_err(|e| fail(e.to_string()))?;
    band_rows(&mut with, &road, "spectral + 5 responses,", repeats, emit)?;
    let options = SpectralOptions {
        band: Band::Full,
        ..SpectralOptions::default()
    };
    for (plan, what) in [
        (
            &mut plan,
            "spectral full band (SpectralPlan: chain closed form)",
        ),
        (&mut with, "spectral full band + 5 responses"),
    ] {
        let (b, m) = time(repeats.max(50), || {
            black_box(plan.evaluate(black_box(&road), &options).ok());
        });
        emit(&format!(
            "{what:<44} {:>10.2} {:>10.2} µs/eval",
            b * 1e6,
            m * 1e6
        ))?;
    }
    if let Ok(ev) = ride_freq::closed::ChainEvaluator::new(model, None) {
        closed_form(&ev, &road, repeats, quick, emit)?;
    }
    Ok(())
}

/// The band evaluation of `plan` at tolerances 1e-6 and 1e-8, one row each.
fn band_rows<E: From<AnalysisError>>(
    plan: &mut SpectralPlan,
    road: &TemporalRoadPsd,
    what: &str,
    repeats: usize,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    for (label, tol) in [("1e-6", 1e-6), ("1e-8", 1e-8)] {
        let options = SpectralOptions {
            band: Band::DEFAULT,
            rel_tol: tol,
            ..SpectralOptions::default()
        };
        let evals = plan
            .evaluate(road, &options)
            .map(|r| r.evaluations)
            .unwrap_or(0);
        let (b, m) = time(repeats.max(50), || {
            black_box(plan.evaluate(black_box(road), &options).ok());
        });
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} µs/eval ({evals} points)",
            format!("{what} tol {label}"),
            b * 1e6,
            m * 1e6
        ))?;
    }
    Ok(())
}

/// Five responses of `model`: its named ones where it has five, else velocities of its DOFs.
fn five_responses(model: &Model) -> Vec<String> {
    if model.named_responses().len() >= 5 {
        return model.named_responses()[..5]
            .iter()
            .map(|r| r.name.clone())
            .collect();
    }
    let names = model.dof_names();
    (0..5)
        .map(|i| format!("r{i}=vel:{}", names[i % names.len()]))
        .collect()
}

/// The chain closed form: one evaluation, its reverse- and forward-mode gradients, and batches
/// of parameter sets (±20 % around nominal, a fixed pattern) on one thread and on all.
fn closed_form<E: From<AnalysisError>>(
    ev: &ride_freq::closed::ChainEvaluator,
    road: &TemporalRoadPsd,
    repeats: usize,
    quick: bool,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let p = ev.nominal().to_vec();
    let (b, m) = time(repeats.max(200), || {
        black_box(ev.evaluate(black_box(&p), road).ok());
    });
    emit(&format!(
        "{:<44} {:>10.2} {:>10.2} µs/eval",
        "exact full band, chain polynomials + Hurwitz",
        b * 1e6,
        m * 1e6
    ))?;
    let (b, m) = time(repeats.max(20), || {
        black_box(ev.gradient(black_box(&p), road).ok());
    });
    emit(&format!(
        "{:<44} {:>10.2} {:>10.2} µs/gradient ({} parameters)",
        "exact full-band gradient, reverse mode",
        b * 1e6,
        m * 1e6,
        p.len()
    ))?;
    let (b, m) = time(repeats.max(10), || {
        black_box(ev.gradient_forward(black_box(&p), road).ok());
    });
    emit(&format!(
        "{:<44} {:>10.2} {:>10.2} µs/gradient (the oracle)",
        "exact full-band gradient, forward mode",
        b * 1e6,
        m * 1e6
    ))?;
    let sets_n = if quick { 10_000 } else { 100_000 };
    let mut state = 12345u64;
    let mut sets = Vec::with_capacity(sets_n * p.len());
    for _ in 0..sets_n {
        for &v in &p {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            sets.push(v * (0.8 + 0.4 * u));
        }
    }
    for threads in [1, rayon::current_num_threads()] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        let (b, m) = time(3, || {
            black_box(pool.install(|| ev.evaluate_many(black_box(&sets), road)));
        });
        emit(&format!(
            "{:<44} {:>10.0} {:>10.0} sets/s ({sets_n} sets, {threads} thread{})",
            "exact evaluations, batch",
            sets_n as f64 / b,
            sets_n as f64 / m,
            if threads == 1 { "" } else { "s" }
        ))?;
    }
    Ok(())
}

/// An hour at 200 Hz in the time domain (ride-time's own timing helper, shared with `cargo bench`).
fn time_domain<E: From<AnalysisError>>(
    model: &Model,
    repeats: usize,
    quick: bool,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let fail = |e: String| AnalysisError::failed(e);
    // Time domain: an hour at 200 Hz (ride-time's own timing helper, shared with `cargo bench`).
    let duration = if quick {
        60.0
    } else {
        ride_time::bench::DURATION_S
    };
    for (label, hold, consumer) in [
        (
            "time domain FOH, state update only",
            ride_time::Hold::Foh,
            ride_time::bench::Consumer::StateOnly,
        ),
        (
            "time domain FOH, kernel only",
            ride_time::Hold::Foh,
            ride_time::bench::Consumer::Minimal,
        ),
        (
            "time domain FOH, all outputs to metrics",
            ride_time::Hold::Foh,
            ride_time::bench::Consumer::Metrics,
        ),
        (
            "time domain FOH, metrics in the sink",
            ride_time::Hold::Foh,
            ride_time::bench::Consumer::MetricsInSink,
        ),
        (
            "time domain ZOH, all outputs to metrics",
            ride_time::Hold::Zoh,
            ride_time::bench::Consumer::Metrics,
        ),
    ] {
        let t = ride_time::bench::time_steps(
            model,
            ride_time::bench::FS_HZ,
            duration,
            hold,
            consumer,
            repeats.min(5),
        )
        .map_err(|e| fail(e.to_string()))?;
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} ns/step ({} steps: {:.1} ms best)",
            label,
            t.best_ns_per_step,
            t.median_ns_per_step,
            t.steps,
            t.best_s * 1e3
        ))?;
    }
    let road = ride_time::bench::time_road(ride_time::bench::FS_HZ, duration, repeats.min(5))
        .map_err(|e| fail(e.to_string()))?;
    emit(&format!(
        "{:<44} {:>10.2} {:>10.2} ms ({} samples; first {:.1} ms)",
        "road synthesis, class E at 80 km/h",
        road.best_s * 1e3,
        road.median_s * 1e3,
        road.samples,
        road.first_s * 1e3
    ))?;
    for (label, k) in [
        ("time domain FOH + 8 Wk filters, K = 1", 1),
        ("time domain FOH + 8 Wk filters, K = 4", 4),
    ] {
        let t = ride_time::bench::time_weighted_steps(
            model,
            ride_time::bench::FS_HZ,
            duration,
            k,
            Some(ride_iso::WeightingCurve::Wk),
            repeats.min(3),
        )
        .map_err(|e| fail(e.to_string()))?;
        emit(&format!(
            "{:<44} {:>10.2} {:>10.2} ns/simulation step ({:.1} ms best)",
            label,
            t.best_ns_per_step,
            t.median_ns_per_step,
            t.best_s * 1e3
        ))?;
    }
    Ok(())
}

/// A spectral evaluation including its planning (what a study pays per model it rebuilds).
fn planning<E: From<AnalysisError>>(
    model: &Model,
    repeats: usize,
    quick: bool,
    emit: &mut impl FnMut(&str) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let fail = |e: String| AnalysisError::failed(e);
    let _ = quick;
    let road = RoadPsd::from_class(RoadClass::E, 2.0)
        .and_then(|r| r.at_speed(80.0 / 3.6))
        .map_err(|e| fail(e.to_string()))?;
    let (b, m) = time(repeats.max(50), || {
        let mut p = SpectralPlan::new(black_box(model)).expect("valid model");
        black_box(
            p.evaluate(
                &road,
                &SpectralOptions {
                    rel_tol: 1e-6,
                    ..SpectralOptions::default()
                },
            )
            .ok(),
        );
    });
    emit(&format!(
        "{:<44} {:>10.2} {:>10.2} µs/eval",
        "spectral incl. planning, tol 1e-6",
        b * 1e6,
        m * 1e6
    ))?;
    Ok(())
}
