//! Issue 18 point 5 in the time domain: responses, Welch PSDs and studies of vehicles (several
//! road contacts), against independent oracles: the multi-input spectral RMS and PSD, the
//! accelerations' own outputs, the differences of displacements, and `ride simulate` itself.
use ride_analysis::crosscheck::{self, CrosscheckConfig};
use ride_analysis::road::{RoadConfig, RoadLevel};
use ride_analysis::simulate::{self, ExcitationConfig, SimulateConfig, SimulateRequest};
use ride_analysis::tracks::TrackCoherence;
use ride_iso::{RoadClass, WeightingCurve};
use ride_model::{presets, Model};

fn class_e() -> RoadConfig {
    RoadConfig {
        level: Some(RoadLevel::Class(RoadClass::E)),
        waviness: 2.0,
    }
}

/// Responses of every kind the vehicles resolve: between DOFs, of a point-mounted element, of
/// each axle's tire (its own contact), absolute velocity and displacement, and an acceleration.
fn responses(preset: &str) -> Vec<String> {
    let v: &[&str] = match preset {
        "half-car-driver" => &[
            "rel:car.z:u_f",
            "force:k_s_f+c_s_f",
            "force:k_u_f+c_u_f",
            "force:k_u_r",
            "vel:car.pitch",
            "disp:cf",
            "acc:h",
        ],
        _ => &[
            "rel:st:cf",
            "force:k_s_rr",
            "force:k_u_fl+c_u_fl",
            "force:k_u_rr",
            "vel:car.roll",
            "disp:car.z",
            "acc:h",
        ],
    };
    v.iter().map(|s| s.to_string()).collect()
}

/// The oracle of point 1: on the 600 s class E road at 80 km/h every response's time RMS is
/// within 2 % of the multi-input spectral RMS of the same response (the acceleration weighted by
/// Wk on both sides when asked).
fn responses_cross_check(preset: &str, coherence: TrackCoherence, weighting: bool) -> f64 {
    let model = presets::by_name(preset).unwrap();
    let config = CrosscheckConfig {
        track_coherence: coherence,
        responses: responses(preset),
        weighting: weighting.then_some(WeightingCurve::Wk),
        ..CrosscheckConfig::new(class_e(), 80.0)
    };
    let r = crosscheck::run(&model, &config).unwrap().report;
    let rs = r.responses.expect("the responses' comparison");
    assert_eq!(rs.0.len(), responses(preset).len());
    let mut worst = 0.0f64;
    for (label, c) in &rs.0 {
        assert!(c.spectral_rms > 0.0, "{preset} {label}");
        assert!(
            c.relative_difference.abs() <= 0.02,
            "{preset} {label}: time {} spectral {} ({})",
            c.time_rms,
            c.spectral_rms,
            c.relative_difference
        );
        eprintln!("{preset} {label}: {:+.5}", c.relative_difference);
        worst = worst.max(c.relative_difference.abs());
    }
    worst
}

#[test]
fn vehicle_responses_cross_check_within_two_percent_on_the_class_e_road() {
    let worst = [
        responses_cross_check("half-car-driver", TrackCoherence::Identical, false),
        responses_cross_check("full-car-driver", TrackCoherence::Independent, true),
    ];
    // Not trivially equal: the time side is its own arithmetic.
    assert!(worst.iter().all(|w| *w > 1e-5), "{worst:?}");
}

fn bump(preset: &str, responses: &[&str]) -> (Model, SimulateConfig) {
    let model = presets::by_name(preset).unwrap();
    let config = SimulateConfig {
        responses: responses.iter().map(|s| s.to_string()).collect(),
        speed_kmh: Some(30.0),
        ..SimulateConfig::new(ExcitationConfig::Bump {
            length_m: simulate::BUMP_LENGTH_M,
            height_m: simulate::BUMP_HEIGHT_M,
            ramp_m: simulate::RAMP_M,
        })
    };
    (model, config)
}

/// Sample by sample: an acceleration response is its DOF's acceleration (1e-12), and `rel:A:B`
/// is `disp:A − disp:B` (1e-12 of the largest displacement).
#[test]
fn vehicle_responses_are_the_accelerations_and_differences_of_displacements() {
    let (model, config) = bump(
        "full-car-driver",
        &["acc:h", "rel:car.z:u_rl", "disp:car.z", "disp:u_rl"],
    );
    let h = model.dof_index("h").unwrap();
    let sim = simulate::Simulation::new(&model, &config).unwrap();
    let (mut count, mut largest, mut worst_acc, mut worst_rel) = (0, 0.0f64, 0.0f64, 0.0f64);
    let mut sink = |s: &simulate::SeriesSample<'_>| {
        let r = s.responses;
        let a = s.acceleration_m_s2[h];
        worst_acc = worst_acc.max((r[0] - a).abs() / a.abs().max(1e-3));
        largest = largest.max(r[2].abs()).max(r[3].abs());
        worst_rel = worst_rel.max((r[1] - (r[2] - r[3])).abs());
        count += 1;
    };
    let report = sim.run(&mut sink).unwrap();
    assert_eq!(count, report.samples);
    assert!(largest > 1e-3, "the bump moves the body: {largest}");
    assert!(
        worst_acc <= 1e-12,
        "acc:h against the h column: {worst_acc:e}"
    );
    assert!(
        worst_rel <= 1e-12 * largest,
        "rel against disp − disp: {worst_rel:e}"
    );
    let rs = report.responses.unwrap();
    assert_eq!(rs.0.len(), 4);
}

/// A bare road end with several contacts stays refused, naming why (which road?) and the
/// contacts to choose from; a named contact, `road@X`, is the tire deflection over that road.
#[test]
fn rel_to_the_road_of_a_vehicle_is_refused_naming_why() {
    let (model, config) = bump("half-car-driver", &["rel:u_f:road"]);
    let e = simulate::Simulation::new(&model, &config).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("road contacts") && m.contains("road@1.35,0, road@-1.35,0"),
        "{m}"
    );
    let (model, config) = bump("half-car-driver", &["rel:u_f:road@1.35"]);
    assert!(simulate::Simulation::new(&model, &config).is_ok());
}

/// Point 2: a study's evaluation of a vehicle is `ride simulate` of the same model (identical
/// bits: the same path), with the contacts' delays (not every contact in phase).
#[test]
fn a_study_evaluates_a_vehicle_as_simulate_does() {
    let (mut model, mut config) = bump("half-car-driver", &["force:k_u_r"]);
    config.weighting = Some(WeightingCurve::Wk);
    model.set("k_s_f", 25000.0).unwrap();
    let request = SimulateRequest::new(&config).unwrap();
    let names = request.metric_names(&model);
    let metrics = request.metrics(&model).unwrap();
    let report = simulate::run(&model, &config).unwrap();
    let value = |name: &str| metrics[names.iter().position(|n| n == name).unwrap()];
    for (d, v) in &report.max_acceleration_m_s2.0 {
        assert_eq!(value(&format!("max_{d}")).to_bits(), v.to_bits(), "{d}");
    }
    for (d, v) in &report.rms_acceleration_m_s2.0 {
        assert_eq!(value(&format!("rms_{d}")).to_bits(), v.to_bits(), "{d}");
    }
    assert_eq!(value("seat").to_bits(), report.seat.unwrap().to_bits());
    let w = report.weighted.as_ref().unwrap();
    for (d, v) in &w.weighted_rms_m_s2.0 {
        assert_eq!(value(&format!("weighted_rms_{d}")).to_bits(), v.to_bits());
    }
    let r = &report.responses.as_ref().unwrap().0[0].1;
    assert_eq!(value("rms_force_k_u_r").to_bits(), r.rms.to_bits());
    assert_eq!(value("max_force_k_u_r").to_bits(), r.max.to_bits());
}

/// Point 3: the Welch PSDs of a vehicle's records beside the multi-input PSD. The analytic
/// column summed over the in-band bins is the spectral mean square of the report (the quadrature,
/// an independent route over the same band) within 1e-3 (observed 2.7e-4); the Welch column's band integral is the
/// analytic one within 2 % in RMS terms, the cross-check's own tolerance (the FOH's `sinc²`
/// attenuation of the wheel hop is in the time records, not in the analytic PSD).
#[test]
fn vehicle_welch_psds_match_the_multi_input_psd() {
    let model = presets::by_name("full-car-driver").unwrap();
    let segment = 4096;
    let config = CrosscheckConfig {
        welch_segment: Some(segment),
        track_coherence: TrackCoherence::Independent,
        ..CrosscheckConfig::new(class_e(), 80.0)
    };
    let result = crosscheck::run(&model, &config).unwrap();
    let mut psd = result.psd.unwrap();
    let df = config.fs_hz / segment as f64;
    let columns = 1 + model.len();
    let (mut welch, mut analytic) = (vec![0.0; columns], vec![0.0; columns]);
    for i in 0..psd.len() {
        let (_, in_band, row) = psd.row(i);
        if !in_band {
            continue;
        }
        for c in 0..columns {
            welch[c] += row[2 * c] * df;
            analytic[c] += row[2 * c + 1] * df;
        }
    }
    let spectral = &result.report.dofs.0;
    for c in 0..columns {
        assert!(analytic[c] > 0.0, "column {c}");
        let rms = (welch[c] / analytic[c]).sqrt() - 1.0;
        eprintln!("column {c}: welch vs analytic {rms:+.5}");
        assert!(rms.abs() <= 0.02, "column {c}: {rms}");
        if c > 0 {
            let (name, d) = &spectral[c - 1];
            let q = analytic[c] / d.spectral_rms.powi(2) - 1.0;
            eprintln!("  {name}: analytic bins vs quadrature {q:+.2e}");
            assert!(q.abs() <= 1e-3, "{name}: {q}");
        }
    }
}
