//! `simulate`: the time response of a model to a bump, pothole, half-sine, sine, ISO 8608 road or
//! measured profile, by exact ZOH/FOH discretisation (ride-time), with the seed paper's metrics
//! and, with a weighting, the ISO 2631-1 evaluation.
//!
//! [`SimulateConfig`] is what a user asks; [`Simulation::new`] validates it against a model,
//! discretises the model once and collects the [`Warning`]s (a profile record that dilutes its
//! metrics, a weighting above Nyquist, a simulation rate that does not resolve the model or the
//! obstacle: [`crate::resolution`]); [`Simulation::run`] streams the record through a [`SeriesSink`] into a
//! [`SimulateReport`], whose JSON is what `ride simulate --format json` prints.
//! [`SimulateRequest`] is the same analysis as the studies evaluate it, once per parameter set.
pub mod contacts;
mod describe;
mod excitation;
mod record;
mod report;
mod request;

use ride_iso::WeightingCurve;
use ride_model::Model;
use ride_time::{Excitation, Hold, InputsSimulation, SimulationOptions, WeightedSimulation};
use serde::{Deserialize, Serialize};

pub use describe::{
    ExcitationReport, HalfSineReport, ProfileReport, RoadExcitationReport, SineReport,
    TrapezoidReport,
};
pub(crate) use excitation::synthesis_band;
pub use excitation::{
    build as build_excitation, check_passage, BuiltExcitation, ExcitationConfig, Passing,
    ProfileFormat, ProfileSource, SineFrequency, BUMP_HEIGHT_M, BUMP_LENGTH_M, MAX_HEIGHT_M,
    MAX_LENGTH_M, OBSTACLE_DURATION_S, POTHOLE_DEPTH_M, PROFILE_TAIL_S, RAMP_M, ROAD_DURATION_S,
    SINE_AMPLITUDE_M, SINE_DURATION_S, SINE_FREQUENCY_HZ,
};
pub use record::{series_columns, SeriesSample, SeriesSink};
pub use report::{ExactPeaksReport, MtvvIntegration, SimulateReport, WeightedReport};
pub use request::SimulateRequest;

use crate::error::{AnalysisError, Result};
use crate::message::{Phrase, Warning};
use crate::resolution::Resolution;
use crate::road::{non_negative, positive, weighting_serde};
use crate::sampling::{
    check_steps, check_stored, hold_serde, nyquist_remedy, samples, sampling_rate, Oversample,
    WeightingChoice, WeightingMethod,
};
use crate::tracks::TrackCoherence;
use record::{replay_fft, Recorder};

/// What `ride simulate` computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateConfig {
    /// The road input.
    pub excitation: ExcitationConfig,
    /// Vehicle speed, km/h (`None`: 30 for obstacles and profiles, 80 for the sine and the road).
    #[serde(default)]
    pub speed_kmh: Option<f64>,
    /// When the tire meets an obstacle's (or profile's) start, s.
    #[serde(default = "default_delay")]
    pub delay_s: f64,
    /// Record length, s (`None`: 5 for obstacles, 30 for the sine, 600 for the road, the profile's
    /// passage + 3 s).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Output sampling rate, Hz.
    #[serde(default = "default_fs")]
    pub fs_hz: f64,
    /// The road between samples.
    #[serde(with = "hold_serde", default = "hold_serde::default")]
    pub hold: Hold,
    /// The metrics exclude `t < settle_s`, s.
    #[serde(default)]
    pub settle_s: f64,
    /// ISO 2631-1 weighting of every DOF's acceleration.
    #[serde(with = "weighting_serde", default)]
    pub weighting: Option<WeightingCurve>,
    /// How the weighting is applied (default: filter).
    #[serde(default)]
    pub weighting_method: Option<WeightingMethod>,
    /// Simulate at `K·fs` and hand out every `K`-th sample.
    #[serde(default)]
    pub oversample: Oversample,
    /// Responses besides the accelerations ([`crate::responses`]): a series column and max, min
    /// and RMS each, unweighted (the weighting applies to the accelerations' own metrics).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub responses: Vec<String>,
    /// Coherence of a vehicle's two tracks (a model with contacts at two lateral offsets) for a
    /// synthesised road; left out of the config when `identical`.
    #[serde(default, skip_serializing_if = "TrackCoherence::is_identical")]
    pub track_coherence: TrackCoherence,
}

fn default_delay() -> f64 {
    0.5
}

fn default_fs() -> f64 {
    200.0
}

impl SimulateConfig {
    /// The seed paper's simulation of `excitation` (200 Hz, FOH, every other field at its
    /// default).
    pub fn new(excitation: ExcitationConfig) -> Self {
        SimulateConfig {
            excitation,
            speed_kmh: None,
            delay_s: default_delay(),
            duration_s: None,
            fs_hz: default_fs(),
            hold: Hold::Foh,
            settle_s: 0.0,
            weighting: None,
            weighting_method: None,
            oversample: Oversample::Auto,
            responses: Vec::new(),
            track_coherence: TrackCoherence::Identical,
        }
    }
}

/// A validated simulate config: the excitation built, the record and the metrics window.
#[derive(Debug, Clone)]
pub(crate) struct Setup {
    pub options: SimulationOptions,
    pub choice: WeightingChoice,
    pub excitation: Excitation,
    pub report: ExcitationReport,
    pub duration_s: f64,
    pub samples: usize,
    pub settle_s: f64,
    pub start: usize,
    pub warnings: Vec<Warning>,
}

/// Who validates: `simulate` (which may store the record of an FFT weighting of `dofs` DOFs) or a
/// study (which refuses the FFT weighting).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Purpose {
    Run { dofs: usize },
    Study,
}

impl Setup {
    pub fn new(config: &SimulateConfig, purpose: Purpose) -> Result<Self> {
        Setup::with_spread(config, purpose, 0.0)
    }

    /// As [`Setup::new`] for contacts `spread_m` apart (`x_front − x_rear`, m): a profile's
    /// default record lasts until the rear-most contact has left it, and an obstacle or profile
    /// the rear-most contact meets after the record ends is refused.
    pub fn with_spread(config: &SimulateConfig, purpose: Purpose, spread_m: f64) -> Result<Self> {
        let fs = sampling_rate(config.fs_hz)?;
        let choice = WeightingChoice::new(
            config.weighting,
            config.weighting_method,
            config.oversample,
            fs,
        )?;
        if purpose == Purpose::Study && choice.fft_curve().is_some() {
            return Err(AnalysisError::rule(
                "weighting_method",
                "fft",
                Phrase::text("studies weight with the discretised filters; use ")
                    .and("weighting_method")
                    .then(" filter"),
            ));
        }
        let k = choice.oversample;
        let built = build_excitation(
            &config.excitation,
            &Passing {
                speed_kmh: config.speed_kmh,
                delay_s: config.delay_s,
                duration_s: config.duration_s,
                fs_hz: fs,
                oversample: k,
            },
        )?;
        let speed_kmh = config
            .speed_kmh
            .unwrap_or_else(|| config.excitation.default_speed_kmh());
        let lag_s = spread_m / crate::road::speed_m_s(speed_kmh)?;
        let default_duration = match built.report {
            ExcitationReport::Profile(_) => built.default_duration_s + lag_s,
            _ => built.default_duration_s,
        };
        let duration = positive(
            "duration_s",
            config.duration_s.unwrap_or(default_duration),
            "s",
        )?;
        let n = samples(duration, fs)?;
        check_steps(k, duration, fs, n)?;
        if let (Purpose::Run { dofs }, Some(_)) = (purpose, choice.fft_curve()) {
            check_stored(
                duration,
                fs,
                n,
                2 * dofs,
                "the record of --weighting-method fft (every DOF, unweighted and weighted)",
            )?;
        }
        // Several contacts: the rear-most must meet the input, and the record's flat tail counts
        // from when it leaves the input.
        if let (true, Some((delay, _))) = (spread_m > 0.0, built.report.passage()) {
            contacts::check_rear(delay, lag_s, duration, speed_kmh)?;
        }
        let warnings = check_passage(&built.report, duration - lag_s)?;
        let settle = non_negative("settle_s", config.settle_s, "s")?;
        let start = (settle * fs).ceil() as usize;
        if start >= n {
            return Err(AnalysisError::rule(
                "settle_s",
                settle.to_string(),
                Phrase::text("must be less than ")
                    .and("duration_s")
                    .then(format!(
                        " {duration} s, or no sample is left for the metrics"
                    )),
            ));
        }
        Ok(Setup {
            options: SimulationOptions {
                fs_hz: fs,
                hold: config.hold,
                oversample: k,
                weighting: choice.curve,
            },
            choice,
            excitation: built.excitation,
            report: built.report,
            duration_s: duration,
            samples: n,
            settle_s: settle,
            start,
            warnings,
        })
    }

    /// The simulation options with the filters the method runs (none for FFT weighting).
    pub fn filter_options(&self) -> SimulationOptions {
        SimulationOptions {
            weighting: self.choice.filter_curve(),
            ..self.options
        }
    }
}

/// A simulation planned for one model: validated, discretised once, with its warnings.
#[derive(Debug)]
pub struct Simulation<'m> {
    model: &'m Model,
    setup: Setup,
    sim: WeightedSimulation,
    resolution: Resolution,
    warnings: Vec<Warning>,
    responses: Vec<ride_model::Response>,
    exact_peaks: bool,
    inputs: Option<Inputs>,
}

/// The several-input side of a simulation of a vehicle: the discretisation with one input per
/// contact and the contacts' roads.
#[derive(Debug)]
struct Inputs {
    sim: InputsSimulation,
    roads: contacts::ContactRoads,
    reports: Vec<contacts::ContactReport>,
    outputs: ride_time::InputsResponseOutputs,
}

impl<'m> Simulation<'m> {
    /// Validates `config` for `model` and discretises the model (and the weighting filters).
    pub fn new(model: &'m Model, config: &SimulateConfig) -> Result<Self> {
        let several = model.contacts().len() > 1;
        let (config, second) = if several {
            several_inputs(model, config)?
        } else {
            (config.clone(), None)
        };
        let config = &config;
        let purpose = Purpose::Run { dofs: model.len() };
        let setup = match several {
            true => Setup::with_spread(config, purpose, contacts::spread_m(model))?,
            false => Setup::new(config, purpose)?,
        };
        let responses = crate::responses::resolve(model, &config.responses)?;
        let sim = WeightedSimulation::new(model, &setup.filter_options()).map_err(|e| {
            AnalysisError::failed(format!(
                "discretisation of model {}: {e}",
                crate::sanitize(model.name())
            ))
        })?;
        let mut warnings = setup.warnings.clone();
        warnings.extend(sim.warnings().iter().map(|w| Warning(nyquist_remedy(w))));
        // Without poles (a model whose modes cannot be computed) only the feed-through and the
        // obstacle are checked.
        let modal = ride_freq::ModalForm::new(model).ok();
        let resolution = Resolution::new(model, modal.as_ref(), sim.simulation_fs_hz())
            .with_excitation(&setup.report);
        let band_limited = matches!(
            setup.report,
            ExcitationReport::Sine(_) | ExcitationReport::Road(_)
        );
        warnings.extend(resolution.warnings(
            setup.options.fs_hz,
            setup.choice.oversample,
            band_limited,
        ));
        let inputs = match several {
            true => Some(Inputs::new(
                model,
                config,
                &setup,
                second.as_ref(),
                &responses,
            )?),
            false => None,
        };
        Ok(Simulation {
            model,
            setup,
            sim,
            resolution,
            warnings,
            responses,
            exact_peaks: false,
            inputs,
        })
    }

    /// Also finds the exact peaks of the held-road solution between the samples
    /// ([`ride_time::exact_peaks`]), reported beside the sampled extremes
    /// ([`SimulateReport::peaks_between_samples`]): one more stepping pass at the simulation rate
    /// and a root search in the few segments that could hold a new extreme.
    pub fn with_exact_peaks(mut self, exact: bool) -> Self {
        self.exact_peaks = exact;
        self
    }

    /// What the user should know about the results before they are computed.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// What the simulation rate resolves of the model and the excitation (its findings are among
    /// the warnings).
    pub fn resolution(&self) -> &Resolution {
        &self.resolution
    }

    /// Output samples of the record.
    pub fn samples(&self) -> usize {
        self.setup.samples
    }

    /// True when the series carries weighted accelerations.
    pub fn weighted(&self) -> bool {
        self.setup.choice.curve.is_some()
    }

    /// The series' column names ([`series_columns`]), then the label of every response.
    pub fn columns(&self) -> Vec<String> {
        let mut v = series_columns(self.model, self.weighted());
        v.extend(self.responses.iter().map(|r| r.label().to_string()));
        v
    }

    /// Simulates the record, hands every output sample to `sink` and returns the report.
    pub fn run<S: SeriesSink + ?Sized>(self, sink: &mut S) -> Result<SimulateReport> {
        if self.exact_peaks && self.inputs.is_some() {
            return Err(AnalysisError::invalid(
                "peaks",
                "exact",
                "the exact peaks between samples take one road input; this model has several \
                 road contacts (use the sampled peaks)",
            ));
        }
        let (summary, weighted, response_summary) = self.record(sink)?;
        let Simulation {
            model,
            setup,
            sim,
            warnings,
            responses,
            exact_peaks,
            inputs,
            ..
        } = self;
        let n = setup.samples;
        report::check_summary(&summary)?;
        if let Some(w) = &weighted {
            report::check_weighted(w)?;
        }
        let mut report = SimulateReport::new(
            model,
            &setup,
            sim.simulation_fs_hz(),
            warnings,
            &summary,
            weighted.as_ref(),
        );
        if let Some(rs) = &response_summary {
            report.responses = Some(report::response_report(&responses, rs)?);
        }
        report.contacts = inputs.map(|i| i.reports);
        if exact_peaks {
            let k = sim.oversample();
            let road = setup
                .excitation
                .samples(sim.simulation_fs_hz(), sim.simulation_samples(n));
            let peaks = ride_time::exact_peaks(
                &model.state_space(),
                sim.simulation_fs_hz(),
                setup.options.hold,
                road,
                setup.start * k,
            )
            .map_err(AnalysisError::Time)?
            .ok_or_else(|| {
                AnalysisError::failed(
                    "the exact peaks need two samples in the metrics window (lower --settle)",
                )
            })?;
            report.peaks_between_samples = Some(report::peaks_report(model, &peaks, &summary)?);
        }
        Ok(report)
    }

    /// Simulates the record into `sink` and returns the summaries of the metrics window: the
    /// unweighted, the weighted (with a weighting) and the responses' (with responses). A study's
    /// evaluation of a vehicle is this ([`SimulateRequest`]).
    pub(crate) fn record<S: SeriesSink + ?Sized>(&self, sink: &mut S) -> Result<Recorded> {
        let (model, setup, sim) = (self.model, &self.setup, &self.sim);
        let n = setup.samples;
        let mut rec = Recorder::new(
            setup.options.fs_hz,
            model.len(),
            setup.start,
            setup.choice.curve.is_some(),
            sink,
        )
        .with_responses(
            (!self.responses.is_empty())
                .then(|| record::Responses::new(model, &self.responses, setup.start)),
        );
        let road = setup
            .excitation
            .samples(sim.simulation_fs_hz(), sim.simulation_samples(n));
        match (&self.inputs, setup.choice.fft_curve()) {
            (Some(i), _) => {
                let fine_fs = i.sim.simulation_fs_hz();
                i.sim.simulate_contacts(
                    i.sim.simulation_samples(n),
                    |k, y| i.roads.fill(k, fine_fs, y),
                    |s, w, c| {
                        if let Some(r) = rec.responses.as_mut() {
                            i.outputs.evaluate(&s, &c, &mut r.values);
                        }
                        rec.record_values(&s, w)
                    },
                );
            }
            (None, Some(curve)) => replay_fft(sim, road, n, curve, &mut rec)?,
            (None, None) => {
                // The unweighted metrics are accumulated inside the stepping kernel.
                let mut metrics =
                    std::mem::replace(&mut rec.metrics, ride_time::Metrics::new(0, 0));
                if rec.sink.discards() && rec.responses.is_none() && rec.weighted.is_none() {
                    // Nothing else wants the samples: the kernel calls nothing per step.
                    sim.simulate_metrics(road, &mut metrics, |_, _| {});
                } else {
                    sim.simulate_metrics(road, &mut metrics, |s, w| rec.record_observed(&s, w));
                }
                rec.metrics = metrics;
            }
        }
        let (summary, weighted) = rec.summaries(model, "ride simulate")?;
        Ok((summary, weighted, rec.response_summary()))
    }
}

/// What [`Simulation::record`] returns: the unweighted, weighted and responses' summaries.
pub(crate) type Recorded = (
    ride_time::Summary,
    Option<ride_time::WeightedSummary>,
    Option<ride_time::ResponseSummary>,
);

/// A config for a model with several road contacts: the FFT weighting refused (it takes one
/// road input), a measured profile on two tracks split into its two height columns
/// (`LEFT,RIGHT`; the second returned apart).
fn several_inputs(
    model: &Model,
    config: &SimulateConfig,
) -> Result<(SimulateConfig, Option<ride_time::Profile>)> {
    let what = "; this model has several road contacts (a vehicle)";
    if config.weighting_method == Some(WeightingMethod::Fft) {
        return Err(AnalysisError::invalid(
            "weighting_method",
            "fft",
            format!("the FFT weighting of a simulation takes one road input{what}; use filter"),
        ));
    }
    let ExcitationConfig::Profile { profile, format } = &config.excitation else {
        return Ok((config.clone(), None));
    };
    let two = contacts::tracks(model).contains(&1);
    let columns = format.height_column.as_deref().map(|c| c.split_once(','));
    match (two, columns) {
        (false, Some(Some(_))) => Err(AnalysisError::invalid(
            "height_column",
            format.height_column.clone().unwrap_or_default(),
            "two height columns need a model whose contacts lie on two tracks; this one has one",
        )),
        (false, _) => Ok((config.clone(), None)),
        (true, Some(Some((left, right)))) => {
            let with = |column: &str| ExcitationConfig::Profile {
                profile: profile.clone(),
                format: ProfileFormat {
                    height_column: Some(column.trim().to_string()),
                    ..format.clone()
                },
            };
            let mut first = config.clone();
            first.excitation = with(left);
            let right = build_excitation(
                &with(right),
                &Passing {
                    speed_kmh: config.speed_kmh,
                    delay_s: config.delay_s,
                    duration_s: config.duration_s,
                    fs_hz: config.fs_hz,
                    oversample: 1,
                },
            )?;
            let Excitation::Profile(p, _) = right.excitation else {
                unreachable!("a profile config builds a profile")
            };
            Ok((first, Some(p)))
        }
        (true, _) => Err(AnalysisError::invalid(
            "height_column",
            format
                .height_column
                .clone()
                .unwrap_or_else(|| "height_m".into()),
            "the model's contacts lie on two tracks: give one height column per track, \
             LEFT,RIGHT (the left track has the larger Y)",
        )),
    }
}

impl Inputs {
    fn new(
        model: &Model,
        config: &SimulateConfig,
        setup: &Setup,
        second: Option<&ride_time::Profile>,
        responses: &[ride_model::Response],
    ) -> Result<Self> {
        let sim = InputsSimulation::new(model, &setup.filter_options()).map_err(|e| {
            AnalysisError::failed(format!(
                "discretisation of model {}: {e}",
                crate::sanitize(model.name())
            ))
        })?;
        let speed_kmh = config
            .speed_kmh
            .unwrap_or_else(|| config.excitation.default_speed_kmh());
        let v = crate::road::speed_m_s(speed_kmh)?;
        let coherence = config.track_coherence.coherence()?;
        let roads = contacts::ContactRoads::new(model, &setup.excitation, v, &coherence, second)?;
        Ok(Inputs {
            sim,
            roads,
            reports: contacts::contact_reports(model, v),
            outputs: ride_time::InputsResponseOutputs::new(model, responses),
        })
    }
}

/// Simulates `model` as `config` asks, keeping no series.
pub fn run(model: &Model, config: &SimulateConfig) -> Result<SimulateReport> {
    Simulation::new(model, config)?.run(&mut ())
}
