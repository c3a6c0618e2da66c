//! `simulate` and `crosscheck` through the library: configs from JSON with the paper's defaults,
//! errors that name the config field, the series handed to a sink, the study request, the
//! cross-check's agreement.
use ride_analysis::crosscheck::{self, Crosscheck, CrosscheckConfig};
use ride_analysis::road::{RoadConfig, RoadLevel};
use ride_analysis::simulate::{
    self, ExcitationConfig, SeriesSample, SimulateConfig, Simulation, SineFrequency,
};
use ride_analysis::{AnalysisError, SimulateRequest};
use ride_model::presets;

fn bump() -> SimulateConfig {
    SimulateConfig::new(ExcitationConfig::Bump {
        length_m: 0.5,
        height_m: 0.01,
        ramp_m: 0.1,
    })
}

#[test]
fn a_config_from_json_takes_the_papers_defaults_and_refuses_unknown_keys() {
    let c: SimulateConfig = serde_json::from_str(r#"{"excitation": {"kind": "bump"}}"#).unwrap();
    assert_eq!(c, bump());
    let c: SimulateConfig = serde_json::from_str(
        r#"{"excitation": {"kind": "sine", "frequency": {"wavelength_m": 10}}, "oversample": 4,
            "weighting": "wk", "hold": "zoh"}"#,
    )
    .unwrap();
    assert_eq!(
        c.excitation,
        ExcitationConfig::Sine {
            amplitude_m: 0.005,
            frequency: SineFrequency::Wavelength(10.0)
        }
    );
    let back: SimulateConfig = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
    assert_eq!(back, c);
    for bad in [
        r#"{"excitation": {"kind": "bump", "heigth_m": 0.02}}"#,
        r#"{"excitation": {"kind": "bump"}, "fs": 100}"#,
        r#"{"excitation": {"kind": "wave"}}"#,
        r#"{"excitation": {"kind": "bump"}, "oversample": "often"}"#,
    ] {
        assert!(
            serde_json::from_str::<SimulateConfig>(bad).is_err(),
            "{bad}"
        );
    }
    let x: CrosscheckConfig =
        serde_json::from_str(r#"{"road": {"level": {"class": "E"}}, "speed_kmh": 80}"#).unwrap();
    assert_eq!(
        x,
        CrosscheckConfig::new(
            RoadConfig {
                level: Some(RoadLevel::Class(ride_iso::RoadClass::E)),
                waviness: 2.0
            },
            80.0
        )
    );
}

#[test]
fn errors_name_the_config_field_and_the_other_fields_of_their_rule() {
    let model = presets::paper_8dof();
    let err = |c: SimulateConfig| simulate::run(&model, &c).unwrap_err();
    let e = err(SimulateConfig {
        fs_hz: 0.0,
        ..bump()
    });
    assert_eq!(e.field(), Some("fs_hz"));
    assert!(e.is_input());
    let e = err(SimulateConfig {
        settle_s: 10.0,
        ..bump()
    });
    assert_eq!(e.field(), Some("settle_s"));
    assert_eq!(
        e.to_string(),
        "settle_s 10: must be less than duration_s 5 s, or no sample is left for the metrics"
    );
    let flags = |k: &'static str| format!("--{}", k.replace('_', "-"));
    assert!(e
        .message(&flags)
        .starts_with("--settle-s 10: must be less than --duration-s 5 s"));
    let e = err(SimulateConfig::new(ExcitationConfig::Bump {
        length_m: 0.5,
        height_m: 0.01,
        ramp_m: 0.3,
    }));
    assert!(matches!(e, AnalysisError::RampTooLong { .. }), "{e:?}");
    let e = SimulateRequest::new(&SimulateConfig {
        weighting: Some(ride_iso::WeightingCurve::Wk),
        weighting_method: Some(ride_analysis::sampling::WeightingMethod::Fft),
        ..bump()
    })
    .unwrap_err();
    assert_eq!(e.field(), Some("weighting_method"));
}

#[test]
fn the_series_goes_to_the_sink_sample_by_sample_and_the_report_does_not_depend_on_it() {
    let model = presets::paper_8dof();
    let config = SimulateConfig {
        weighting: Some(ride_iso::WeightingCurve::Wk),
        ..bump()
    };
    let sim = Simulation::new(&model, &config).unwrap();
    assert_eq!(sim.columns().len(), 2 + 2 * model.len());
    let n = sim.samples();
    let mut rows = Vec::new();
    let mut sink = |s: &SeriesSample<'_>| {
        rows.push((
            s.index,
            s.time_s,
            s.road_m,
            s.acceleration_m_s2[0],
            s.weighted_m_s2.map(|w| w[0]),
        ))
    };
    let report = sim.run(&mut sink).unwrap();
    assert_eq!(rows.len(), n);
    assert!(rows
        .iter()
        .enumerate()
        .all(|(k, r)| r.0 == k && r.1 == k as f64 / 200.0 && r.4.is_some()));
    let max_h = rows.iter().map(|r| r.3).fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(report.max_acceleration_m_s2.get("h"), Some(&max_h));
    assert_eq!(simulate::run(&model, &config).unwrap(), report);
    // The study request evaluates the same simulation.
    let request = SimulateRequest::new(&config).unwrap();
    let metrics = request.metrics(&model).unwrap();
    assert_eq!(metrics[0], max_h);
    assert_eq!(
        request.metric_names(&model).len(),
        metrics.len(),
        "names and values"
    );
}

#[test]
fn the_pothole_is_the_bump_upside_down_four_times_deeper() {
    let model = presets::paper_8dof();
    let b = simulate::run(&model, &bump()).unwrap();
    let p = simulate::run(
        &model,
        &SimulateConfig::new(ExcitationConfig::Pothole {
            length_m: 0.5,
            depth_m: 0.04,
            ramp_m: 0.1,
        }),
    )
    .unwrap();
    for ((d, max), min) in b
        .max_acceleration_m_s2
        .0
        .iter()
        .zip(p.min_acceleration_m_s2.values())
    {
        assert!((min + 4.0 * max).abs() <= 1e-12 * max, "{d}");
    }
}

#[test]
fn the_crosscheck_agrees_within_two_percent_and_the_psd_rows_cover_the_band() {
    let model = presets::paper_8dof();
    let config = CrosscheckConfig {
        duration_s: 120.0,
        welch_segment: Some(1024),
        ..CrosscheckConfig::new(
            RoadConfig {
                level: Some(RoadLevel::Class(ride_iso::RoadClass::E)),
                waviness: 2.0,
            },
            80.0,
        )
    };
    let xc = Crosscheck::new(&model, &config).unwrap();
    assert!(xc.warnings().is_empty());
    let result = xc.run().unwrap();
    let r = &result.report;
    assert!(r.max_abs_relative_difference < 0.02, "{r:?}");
    let mut psd = result.psd.expect("asked for");
    assert_eq!(psd.len(), 512);
    assert_eq!(
        crosscheck::PsdComparison::header(&model).len(),
        psd.row(0).2.len() + 2
    );
    let in_band = (0..psd.len()).filter(|&i| psd.row(i).1).count();
    assert!(in_band > 300, "{in_band}");
}
