//! The paper's four excitations as analyses over models: the bump and the pothole at 30 km/h, the
//! sinusoid at 80 km/h (time domain, 200 Hz) and the class E road at 80 km/h (from the PSD), each
//! with the command line that reproduces it.
use std::collections::BTreeMap;

use ride_iso::RoadClass;
use ride_model::Model;

use super::data::{OBSTACLE_SPEED_KMH, ROAD_SPEED_KMH, SINE_AMPLITUDE_M};
use super::PaperConfig;
use crate::error::{AnalysisError, Result};
use crate::road::{RoadConfig, RoadLevel};
use crate::simulate::{
    ExcitationConfig, SimulateConfig, SineFrequency, BUMP_HEIGHT_M, BUMP_LENGTH_M, POTHOLE_DEPTH_M,
};
use crate::spectral::SpectralConfig;
use crate::study::{Prepared, StudyAnalysis};

/// One of the paper's excitations.
#[derive(Debug)]
pub struct PaperExcitation {
    /// `bump`, `pothole`, `periodic` or `grade_e`.
    pub key: &'static str,
    /// Its title in the report.
    pub title: &'static str,
    /// The paper's head metric: `max_h` (single disturbances) or `rms_h`.
    pub metric: &'static str,
    /// The command that computes the same numbers.
    pub command: String,
    /// The analysis.
    pub analysis: StudyAnalysis,
    /// The analysis, validated.
    pub prepared: Prepared,
}

impl PaperExcitation {
    /// Names of the metrics of `model`.
    pub fn names(&self, model: &Model) -> Vec<String> {
        self.prepared.names(model)
    }

    /// The metrics of `model` by name.
    pub fn eval(&self, model: &Model) -> Result<BTreeMap<String, f64>> {
        let v = self.prepared.metrics(model)?;
        Ok(self.names(model).into_iter().zip(v).collect())
    }
}

/// The bump or the pothole with `ramp_m`, simulated for `duration_s`.
pub fn obstacle(kind: &str, ramp_m: f64, duration_s: f64) -> SimulateConfig {
    let excitation = if kind == "bump" {
        ExcitationConfig::Bump {
            length_m: BUMP_LENGTH_M,
            height_m: BUMP_HEIGHT_M,
            ramp_m,
        }
    } else {
        ExcitationConfig::Pothole {
            length_m: BUMP_LENGTH_M,
            depth_m: POTHOLE_DEPTH_M,
            ramp_m,
        }
    };
    SimulateConfig {
        speed_kmh: Some(OBSTACLE_SPEED_KMH),
        duration_s: Some(duration_s),
        ..SimulateConfig::new(excitation)
    }
}

/// The command line of [`obstacle`].
pub fn obstacle_args(kind: &str, ramp_m: f64, duration_s: f64) -> String {
    format!(
        "--excitation {kind} --speed-kmh {OBSTACLE_SPEED_KMH} --ramp {ramp_m} --duration {duration_s}"
    )
}

/// The sinusoid at `frequency_hz`: 30 s, metrics after 10 s (the steady state).
pub fn sine(frequency_hz: f64) -> SimulateConfig {
    SimulateConfig {
        speed_kmh: Some(ROAD_SPEED_KMH),
        duration_s: Some(30.0),
        settle_s: 10.0,
        ..SimulateConfig::new(ExcitationConfig::Sine {
            amplitude_m: SINE_AMPLITUDE_M,
            frequency: SineFrequency::Hz(frequency_hz),
        })
    }
}

/// The command line of [`sine`].
pub fn sine_args(frequency_hz: f64) -> String {
    format!(
        "--excitation sine --amplitude {SINE_AMPLITUDE_M} --frequency-hz {frequency_hz} --speed-kmh {ROAD_SPEED_KMH} --duration 30 --settle 10"
    )
}

/// The class E road at 80 km/h over `config.road_band`, from the PSD.
pub fn grade_e(config: &PaperConfig) -> SpectralConfig {
    SpectralConfig {
        road: RoadConfig {
            level: Some(RoadLevel::Class(RoadClass::E)),
            waviness: 2.0,
        },
        speed_kmh: ROAD_SPEED_KMH,
        band: config.road_band,
        ..SpectralConfig::default()
    }
}

/// The four excitations of `config`.
pub fn excitations(config: &PaperConfig) -> Result<Vec<PaperExcitation>> {
    let (ramp, dur) = (config.ramp_m, config.obstacle_duration_s);
    let make = |key, title, metric, command: String, analysis: StudyAnalysis| {
        Ok::<_, AnalysisError>(PaperExcitation {
            key,
            title,
            metric,
            command,
            prepared: Prepared::new(&analysis)?,
            analysis,
        })
    };
    let band = match config.road_band {
        ride_freq::Band::Full => "full".to_string(),
        ride_freq::Band::Hz { f1_hz, f2_hz } => format!("{f1_hz},{f2_hz}"),
    };
    Ok(vec![
        make(
            "bump",
            "Speed bump",
            "max_h",
            format!("ride simulate {}", obstacle_args("bump", ramp, dur)),
            StudyAnalysis::Simulate(obstacle("bump", ramp, dur)),
        )?,
        make(
            "pothole",
            "Pothole",
            "max_h",
            format!("ride simulate {}", obstacle_args("pothole", ramp, dur)),
            StudyAnalysis::Simulate(obstacle("pothole", ramp, dur)),
        )?,
        make(
            "periodic",
            "Periodic (sine)",
            "rms_h",
            format!("ride simulate {}", sine_args(config.sine_frequency_hz)),
            StudyAnalysis::Simulate(sine(config.sine_frequency_hz)),
        )?,
        make(
            "grade_e",
            "Grade E road",
            "rms_h",
            format!("ride spectral --road-class E --speed-kmh {ROAD_SPEED_KMH} --band {band}"),
            StudyAnalysis::Spectral(grade_e(config)),
        )?,
    ])
}
