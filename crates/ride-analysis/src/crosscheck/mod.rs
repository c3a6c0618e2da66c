//! `crosscheck`: the time domain (ride-time) against the frequency domain (ride-freq) on the same
//! ISO 8608 road, DOF by DOF.
//!
//! Band matching: the road is synthesised over the spatial band `[f1/v, f2/v]`, which at speed `v`
//! is exactly the temporal band `[f1, f2]` over which ride-freq integrates the PSD. The record is
//! periodic with its length `T = N/fs` (harmonics at `k/T`), so the simulation first runs a warm-up
//! on the same periodic road (the start-up transient from rest decays below 1e-9 of its initial
//! size, [`warmup_samples`]) and then measures exactly one period: the time RMS is that of the
//! periodic steady state. What remains between the two sides is (1) the hold: FOH joins the
//! samples by straight lines, which attenuates a harmonic at `f` by `sinc²(f/fs)` (ZOH:
//! `sinc(f/fs)`) and adds images near `m·fs ± f`; (2) the discrete harmonics `k/T` against the
//! continuous integral. The report also gives the prediction of the time RMS from the analytic
//! `H` at the record's own harmonics with the hold's attenuation, which accounts for both.
//!
//! [`Crosscheck::new`] validates a [`CrosscheckConfig`] for a model, synthesises the road and
//! discretises the model (its [`Crosscheck::warnings`] are known then); [`Crosscheck::run`]
//! simulates and integrates into a [`CrosscheckReport`] and, when a Welch segment was asked for,
//! the Welch estimates beside the analytic PSDs ([`PsdComparison`]).
mod inputs;
mod predict;
mod report;

use ride_freq::{Band, SpectralOptions, SpectralPlan};
use ride_iso::{TemporalRoadPsd, Weighting, WeightingCurve};
use ride_model::Model;
use ride_model::{Node, Response};
use ride_time::{
    weight_fft, Amplitudes, ContactSample, Extension, Hold, InputsSimulation, Metrics, Psd,
    RandomRoad, ResponseOutputs, RoadSpec, Sample, SimulationOptions, WeightedMetrics,
    WeightedSimulation, Welch,
};
use serde::{Deserialize, Serialize};

pub use predict::warmup_samples;
pub use report::{
    CrosscheckReport, CrosscheckResolution, DofComparison, PsdComparison, ResponseComparison,
    SampledDof, SpectralTime,
};

use crate::error::{AnalysisError, Result};
use crate::input::require_stable;
use crate::message::{Phrase, Warning};
use crate::metrics::RecordShape;
use crate::resolution::{remedy, Resolution, SAMPLING_TOLERANCE};
use crate::road::{band_serde, positive, speed_m_s, weighting_serde, RoadConfig};
use crate::sampling::{
    amplitudes_serde, check_stored, hold_serde, nyquist_remedy, samples, sampling_rate, Oversample,
    WeightingChoice, WeightingMethod, MAX_STEPS,
};
use crate::simulate::synthesis_band;
use crate::tracks::TrackCoherence;
use inputs::CrossInputs;
use predict::{Predictor, SampledRms, TimeWeighting};

/// Longest Welch segment: every DOF keeps a few segments in memory, and the PSD table has one row
/// per bin (half a segment).
pub const MAX_WELCH_SEGMENT: usize = 1 << 20;

/// What `ride crosscheck` compares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrosscheckConfig {
    /// The road; a level is required.
    #[serde(default)]
    pub road: RoadConfig,
    /// Vehicle speed, km/h.
    pub speed_kmh: f64,
    /// Record length (one period of the synthesised road), s.
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Seed of the road's random phases.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The band `[f1, f2]`, Hz: spectral RMS over it, road generated over `[f1/v, f2/v]`.
    #[serde(with = "band_serde", default = "default_band")]
    pub band: Band,
    /// Sampling rate, Hz.
    #[serde(default = "default_fs")]
    pub fs_hz: f64,
    /// The road between samples.
    #[serde(with = "hold_serde", default = "hold_serde::default")]
    pub hold: Hold,
    /// Harmonic amplitudes of the road.
    #[serde(with = "amplitudes_serde", default = "amplitudes_serde::default")]
    pub amplitudes: Amplitudes,
    /// ISO 2631-1 weighting of both sides.
    #[serde(with = "weighting_serde", default)]
    pub weighting: Option<WeightingCurve>,
    /// How the time side is weighted (default: filter; fft weights the measured period).
    #[serde(default)]
    pub weighting_method: Option<WeightingMethod>,
    /// Simulate at `K·fs` and measure every `K`-th sample.
    #[serde(default)]
    pub oversample: Oversample,
    /// Warm-up before the measured period, s (`None`: until the transient from rest is < 1e-9).
    #[serde(default)]
    pub settle_s: Option<f64>,
    /// Welch segment length in samples (even) of the PSD estimates; `None`: no estimate.
    #[serde(default)]
    pub welch_segment: Option<usize>,
    /// Responses besides the accelerations ([`crate::responses`]), compared as the accelerations
    /// are; the weighting applies to acceleration responses only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub responses: Vec<String>,
    /// Coherence of a vehicle's two tracks on both sides; left out of the config when
    /// `identical`.
    #[serde(default, skip_serializing_if = "TrackCoherence::is_identical")]
    pub track_coherence: TrackCoherence,
}

fn default_duration() -> f64 {
    600.0
}
fn default_seed() -> u64 {
    1
}
fn default_band() -> Band {
    Band::DEFAULT
}
fn default_fs() -> f64 {
    200.0
}

impl CrosscheckConfig {
    /// The cross-check of `road` at `speed_kmh` with every other field at its default.
    pub fn new(road: RoadConfig, speed_kmh: f64) -> Self {
        CrosscheckConfig {
            road,
            speed_kmh,
            duration_s: default_duration(),
            seed: default_seed(),
            band: default_band(),
            fs_hz: default_fs(),
            hold: Hold::Foh,
            amplitudes: Amplitudes::Deterministic,
            weighting: None,
            weighting_method: None,
            oversample: Oversample::Auto,
            settle_s: None,
            welch_segment: None,
            responses: Vec::new(),
            track_coherence: TrackCoherence::Identical,
        }
    }
}

/// A cross-check planned for one model: the road synthesised, the model discretised.
#[derive(Debug)]
pub struct Crosscheck<'m> {
    model: &'m Model,
    config: CrosscheckConfig,
    temporal: TemporalRoadPsd,
    band: (f64, f64),
    choice: WeightingChoice,
    samples: usize,
    road: RandomRoad,
    sim: WeightedSimulation,
    warmup: usize,
    resolution: Resolved,
    warnings: Vec<Warning>,
    responses: Vec<Response>,
    inputs: Option<CrossInputs>,
}

/// The outcome of [`Crosscheck::run`].
#[derive(Debug)]
pub struct CrosscheckResult {
    /// The comparison.
    pub report: CrosscheckReport,
    /// With a Welch segment: the Welch PSD of the road and of every DOF (weighted as the time
    /// side is) over the measured period, beside the analytic PSDs.
    pub psd: Option<PsdComparison>,
}

impl<'m> Crosscheck<'m> {
    /// Validates `config` for `model`, synthesises the road and discretises the model.
    pub fn new(model: &'m Model, config: &CrosscheckConfig) -> Result<Self> {
        let several = model.contacts().len() > 1;
        if several {
            refuse_single_input_options(config)?;
        }
        let psd = config.road.require()?;
        let v = speed_m_s(config.speed_kmh)?;
        let temporal = psd.at_speed(v).map_err(|e| {
            AnalysisError::invalid("speed_kmh", config.speed_kmh.to_string(), e.to_string())
        })?;
        let fs = sampling_rate(config.fs_hz)?;
        let duration = positive("duration_s", config.duration_s, "s")?;
        let choice = WeightingChoice::new(
            config.weighting,
            config.weighting_method,
            config.oversample,
            fs,
        )?;
        let k = choice.oversample;
        let (f1, f2) = synthesis_band(config.band, fs, "the cross-check")?;
        let n = samples(duration, fs)?;
        if let Some(segment) = config.welch_segment {
            if !(segment >= 4 && segment % 2 == 0 && segment <= n.min(MAX_WELCH_SEGMENT)) {
                return Err(AnalysisError::invalid(
                    "welch_segment",
                    segment.to_string(),
                    format!("must be even, >= 4 and at most the record's {n} samples and {MAX_WELCH_SEGMENT}"),
                ));
            }
        }
        check_stored(duration, fs, n * k, 1, "the synthesised road (one period)")?;
        if choice.fft_curve().is_some() {
            check_stored(duration, fs, n, model.len(), "the FFT weighting's record")?;
        }
        let modal = require_stable(model)?;
        let responses = crate::responses::resolve(model, &config.responses)?;
        let spec = RoadSpec {
            psd,
            speed_m_s: v,
            band_hz: (f1, f2),
            seed: config.seed,
            amplitudes: config.amplitudes,
        };
        let road = RandomRoad::synthesise(&spec, fs * k as f64, n * k).map_err(|e| {
            AnalysisError::Rule {
                field: "band",
                message: Phrase::field("band")
                    .then(format!(" {f1},{f2} / "))
                    .and("duration_s")
                    .then(format!(" {duration} / "))
                    .and("fs_hz")
                    .then(format!(" {fs}: {e}")),
            }
        })?;
        let sim = WeightedSimulation::new(
            model,
            &SimulationOptions {
                fs_hz: fs,
                hold: config.hold,
                oversample: k,
                weighting: choice.filter_curve(),
            },
        )
        .map_err(|e| {
            AnalysisError::failed(format!(
                "discretisation of model {}: {e}",
                crate::sanitize(model.name())
            ))
        })?;
        let mut warnings: Vec<Warning> = sim
            .warnings()
            .iter()
            .map(|w| Warning(nyquist_remedy(w)))
            .collect();
        let warmup = warmup(config.settle_s, &sim, duration, n, k)?;
        let inputs = match several {
            true => Some(cross_inputs(model, config, &road, choice, k, &responses)?),
            false => None,
        };
        let resolution = match &inputs {
            Some(i) => resolve_inputs(model, &modal, i, &sim, config, choice),
            None => resolve(model, &modal, &road, &sim, config, choice),
        };
        warnings.extend(resolution.warnings(fs, k));
        Ok(Crosscheck {
            model,
            config: config.clone(),
            temporal,
            band: (f1, f2),
            choice,
            samples: n,
            road,
            sim,
            warmup,
            resolution,
            warnings,
            responses,
            inputs,
        })
    }

    /// What the user should know about the comparison before it is made.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Simulates the warm-up and one period, integrates the spectral side over the band, and
    /// compares them.
    pub fn run(self) -> Result<CrosscheckResult> {
        let time = self.simulate()?;
        let model = self.model;
        if self.inputs.is_some() {
            return self.run_inputs(&time);
        }
        let mut plan = SpectralPlan::with_responses(model, &self.responses)
            .map_err(|e| AnalysisError::freq(model.name(), e))?;
        let (f1, f2) = self.band;
        let options = SpectralOptions {
            band: Band::Hz {
                f1_hz: f1,
                f2_hz: f2,
            },
            rel_tol: 1e-10,
            weighting: self.choice.curve,
            ..SpectralOptions::default()
        };
        let spectral = plan
            .evaluate(&self.temporal, &options)
            .map_err(|e| AnalysisError::freq(model.name(), e))?;
        let continuous = self.choice.curve.map(Weighting::new);
        let predicted = predict::predicted_rms(&mut plan, &self, continuous.clone());
        let mut report = CrosscheckReport::new(&self, &time, &spectral.clone().into(), &predicted)?;
        if !self.responses.is_empty() {
            report.responses = Some(report::response_comparison(
                &self.responses,
                self.choice.curve,
                &spectral.response_rms,
                &time.response_rms,
            )?);
        }
        let psd = match time.welch {
            Some(welch) => Some(PsdComparison::new(
                model,
                self.temporal,
                self.band,
                continuous,
                welch,
            )?),
            None => None,
        };
        Ok(CrosscheckResult { report, psd })
    }

    /// [`Crosscheck::run`] of a vehicle: the multi-input spectral RMS with the same coherence,
    /// the prediction from the contacts' own harmonics.
    fn run_inputs(self, time: &TimeSide) -> Result<CrosscheckResult> {
        let model = self.model;
        let i = self.inputs.as_ref().expect("several inputs");
        let (f1, f2) = self.band;
        let options = SpectralOptions {
            band: Band::Hz {
                f1_hz: f1,
                f2_hz: f2,
            },
            rel_tol: 1e-10,
            weighting: self.choice.curve,
            ..SpectralOptions::default()
        };
        let spectral = i
            .plan
            .evaluate(&self.temporal, &i.coherence, &options)
            .map_err(|e| AnalysisError::freq(model.name(), e))?;
        let predicted = self.resolution.sampled.time.clone();
        let mut report = CrosscheckReport::new(&self, time, &spectral.clone().into(), &predicted)?;
        if !self.responses.is_empty() {
            report.responses = Some(report::response_comparison(
                &self.responses,
                self.choice.curve,
                &spectral.response_rms,
                &time.response_rms,
            )?);
        }
        report.contacts = Some(i.reports.clone());
        report.track_coherence = Some(self.config.track_coherence.name());
        let psd = match time.welch.clone() {
            Some(welch) => Some(PsdComparison::inputs(
                model,
                self.temporal,
                self.band,
                self.choice.curve.map(Weighting::new),
                welch,
                i.coherence.clone(),
            )?),
            None => None,
        };
        Ok(CrosscheckResult { report, psd })
    }

    /// The time side: the warm-up, then one period, weighted as asked.
    fn simulate(&self) -> Result<TimeSide> {
        let fs = self.config.fs_hz;
        let mut m = Measurement::new(
            self.model,
            &self.responses,
            self.choice.curve,
            (self.warmup, self.warmup + self.samples),
            fs,
            self.config.welch_segment,
        );
        match self.choice.fft_curve() {
            Some(curve) => self.simulate_fft_weighted(curve, &mut m)?,
            None => self.simulate_filtered(&mut m),
        }
        m.finish(fs, self.model.roles())
    }

    /// The road at the simulation's rate, one sample past the period: simulated but not measured,
    /// so that the period's last sample has the centred road slope of every other (a damper to the
    /// road feeds it in).
    fn fine_road(&self, end: usize) -> impl Iterator<Item = f64> + '_ {
        (0..self.sim.simulation_samples(end + 1)).map(|j| self.road.sample(j))
    }

    /// Weights exactly one period of the steady state, circularly, by FFT: the period's
    /// accelerations and responses stored, then measured.
    fn simulate_fft_weighted(&self, curve: WeightingCurve, m: &mut Measurement) -> Result<()> {
        let (dofs, n, fs) = (self.model.len(), self.samples, self.config.fs_hz);
        let (warmup, end) = (m.warmup, m.end);
        let outputs = ResponseOutputs::new(self.model, &self.responses);
        let nr = self.responses.len();
        let mut values = vec![0.0; nr];
        let mut stored: Vec<Vec<f64>> = vec![Vec::new(); nr];
        let mut road_m = Vec::with_capacity(n);
        let mut acc: Vec<Vec<f64>> = vec![Vec::with_capacity(n); dofs];
        self.sim.simulate(self.fine_road(end), |s, _| {
            if s.index >= end {
                return;
            }
            m.metrics.observe(&s);
            if s.index >= warmup {
                road_m.push(s.road_m);
                for (d, &a) in s.acceleration_m_s2.iter().enumerate() {
                    acc[d].push(a);
                }
                if nr > 0 {
                    outputs.evaluate(&s, &mut values);
                    for (st, v) in stored.iter_mut().zip(&values) {
                        st.push(*v);
                    }
                }
            }
        });
        let w = Weighting::new(curve);
        let series: Vec<Vec<f64>> = acc
            .iter()
            .map(|series| weight_fft(series, fs, &w, Extension::Periodic))
            .collect::<std::result::Result<_, _>>()
            .map_err(AnalysisError::Time)?;
        let mut aw = vec![0.0; dofs];
        for (i, &y) in road_m.iter().enumerate() {
            for d in 0..dofs {
                aw[d] = series[d][i];
            }
            m.weighted(warmup + i, y, &aw);
            if nr > 0 {
                m.responses(|r| stored[r][i], &aw);
            }
        }
        Ok(())
    }

    /// Steps through the warm-up and the period with the weighting filters (if any) in the loop,
    /// measuring every sample as it comes; a vehicle through its contacts.
    fn simulate_filtered(&self, m: &mut Measurement) {
        let (warmup, end) = (m.warmup, m.end);
        let outputs = ResponseOutputs::new(self.model, &self.responses);
        let nr = self.responses.len();
        let mut values = vec![0.0; nr];
        let inputs_outputs = self.inputs.as_ref().map(|i| &i.outputs);
        let mut on_sample = |s: Sample<'_>, w: Option<&[f64]>, c: Option<ContactSample>| {
            if s.index < end {
                m.metrics.observe(&s);
            }
            let acc = w.unwrap_or(s.acceleration_m_s2);
            m.weighted(s.index, s.road_m, acc);
            if nr > 0 && s.index >= warmup && s.index < end {
                match (inputs_outputs, c) {
                    (Some(o), Some(c)) => o.evaluate(&s, &c, &mut values),
                    _ => outputs.evaluate(&s, &mut values),
                }
                m.responses(|r| values[r], acc);
            }
        };
        match &self.inputs {
            Some(i) => {
                let steps = i.sim.simulation_samples(end + 1);
                i.sim.simulate_contacts(
                    steps,
                    |k, y| i.fill(k, y),
                    |s, w, c| on_sample(s, w, Some(c)),
                );
            }
            None => {
                self.sim
                    .simulate(self.fine_road(end), |s, w| on_sample(s, w, None));
            }
        }
    }
}

/// What the time side measures of each sample of the period `[warmup, end)`: the metrics of every
/// DOF, the weighted metrics and the Welch estimates when asked, and the responses' sums of
/// squares (unweighted from the state, except an acceleration with a weighting, which is its
/// DOF's weighted acceleration, as the spectral side weights it).
struct Measurement {
    metrics: Metrics,
    weighted: Option<WeightedMetrics>,
    welch: Option<Vec<Welch>>,
    /// Per response: the DOF whose weighted acceleration it is.
    weighted_dof: Vec<Option<usize>>,
    response_sum_sq: Vec<f64>,
    response_count: usize,
    warmup: usize,
    end: usize,
}

impl Measurement {
    fn new(
        model: &Model,
        responses: &[Response],
        curve: Option<WeightingCurve>,
        (warmup, end): (usize, usize),
        fs: f64,
        welch_segment: Option<usize>,
    ) -> Self {
        let dofs = model.len();
        let weighted_dof = responses
            .iter()
            .map(|r| match (r.terms(), curve) {
                ([t], Some(_)) if r.is_acceleration() && t.minus.is_none() => match t.plus {
                    Node::Dof(d) => Some(d),
                    Node::Point(_) | Node::Road(_) => None,
                },
                _ => None,
            })
            .collect();
        Measurement {
            metrics: Metrics::new(dofs, warmup),
            weighted: curve
                .map(|_| WeightedMetrics::new(dofs, warmup, fs).expect("fs checked > 0")),
            welch: welch_segment.map(|segment| {
                (0..=dofs)
                    .map(|_| Welch::new(fs, segment).expect("segment length checked"))
                    .collect()
            }),
            weighted_dof,
            response_sum_sq: vec![0.0; responses.len()],
            response_count: 0,
            warmup,
            end,
        }
    }

    /// A sample's accelerations (weighted with a weighting) into the weighted metrics and, inside
    /// the period, the Welch estimates (the road first).
    fn weighted(&mut self, index: usize, road_m: f64, values: &[f64]) {
        if index >= self.end {
            return;
        }
        if let Some(m) = self.weighted.as_mut() {
            m.observe(index, values);
        }
        if index >= self.warmup {
            if let Some(w) = self.welch.as_mut() {
                w[0].push(road_m);
                for (d, &a) in values.iter().enumerate() {
                    w[d + 1].push(a);
                }
            }
        }
    }

    /// The responses at a sample of the period: `value(r)` from the state, `acc` the accelerations
    /// as weighted.
    fn responses(&mut self, value: impl Fn(usize) -> f64, acc: &[f64]) {
        self.response_count += 1;
        for (r, sum) in self.response_sum_sq.iter_mut().enumerate() {
            let v = self.weighted_dof[r].map_or_else(|| value(r), |d| acc[d]);
            *sum += v * v;
        }
    }

    fn finish(self, fs: f64, roles: ride_model::Roles) -> Result<TimeSide> {
        let summary = self
            .metrics
            .summary(fs, roles)
            .ok_or_else(|| AnalysisError::failed("ride crosscheck: empty measurement window"))?;
        let weighted = self.weighted.as_ref().and_then(|m| m.summary(roles));
        let seat_shape = weighted
            .as_ref()
            .zip(roles.seat_surface)
            .map(|(w, st)| RecordShape {
                crest_factor: w.crest_factor[st],
                mtvv_m_s2: w.mtvv_m_s2.as_ref().map(|m| m[st]),
                vdv_m_s1_75: w.vdv_m_s175[st],
                duration_s: w.samples as f64 / fs,
            });
        let count = self.response_count.max(1) as f64;
        Ok(TimeSide {
            seat_shape,
            rms_m_s2: weighted.map_or(summary.rms_m_s2, |w| w.rms_m_s2),
            road_rms_m: summary.road_rms_m,
            welch: self.welch.map(|w| w.iter().map(Welch::finish).collect()),
            response_rms: self
                .response_sum_sq
                .iter()
                .map(|s| (s / count).sqrt())
                .collect(),
        })
    }
}

/// What the time side measured over the period.
#[derive(Debug, Clone)]
struct TimeSide {
    /// RMS per DOF (weighted with a weighting), m/s².
    rms_m_s2: Vec<f64>,
    /// With a weighting, the weighted record at the seat surface (crest factor, MTVV, VDV) that
    /// the time side's comfort label is judged by.
    seat_shape: Option<RecordShape>,
    /// RMS of the road over the period, m.
    road_rms_m: f64,
    /// Welch PSDs, road first.
    welch: Option<Vec<Psd>>,
    /// RMS of every response over the period (acceleration responses weighted with a weighting).
    response_rms: Vec<f64>,
}

/// The warm-up in output samples: `settle_s` as given, or the model's transient from rest, then
/// the filter's own ([`warmup_samples`]).
fn warmup(
    settle_s: Option<f64>,
    sim: &WeightedSimulation,
    duration: f64,
    n: usize,
    k: usize,
) -> Result<usize> {
    let fs = sim.output_fs_hz();
    match settle_s {
        Some(s) => {
            if !(s.is_finite() && s >= 0.0) {
                return Err(AnalysisError::invalid(
                    "settle_s",
                    s.to_string(),
                    "must be a finite number >= 0 s",
                ));
            }
            let w = (s * fs).round();
            if (w + n as f64) * k as f64 > MAX_STEPS as f64 {
                return Err(AnalysisError::rule(
                    "settle_s",
                    crate::show(s),
                    Phrase::text("with ").and("duration_s").then(format!(
                        " {duration} s at {} Hz the run needs {:.3e} steps; at most {MAX_STEPS:.1e}",
                        fs * k as f64,
                        (w + n as f64) * k as f64
                    )),
                ));
            }
            Ok(w as usize)
        }
        None => {
            let cap = 16 * n * k;
            let fine = warmup_samples(sim.plan().phi(), cap)
                + sim.filter().map_or(0, |f| warmup_samples(f.phi(), cap));
            Ok(fine.div_ceil(k))
        }
    }
}

/// What the cross-check knows of the resolution before it runs: the criterion, the sampled
/// prediction over the record's harmonics, and the rate that keeps it within tolerance.
#[derive(Debug, Clone)]
struct Resolved {
    names: Vec<String>,
    criterion: Resolution,
    sampled: SampledRms,
    /// The lowest simulation rate keeping every DOF within [`SAMPLING_TOLERANCE`] (the current
    /// one when it does; `None` when no rate ride offers does).
    within_tolerance_hz: Option<f64>,
    /// How the prediction was made, in the warning's words.
    predicted_from: &'static str,
}

impl Resolved {
    /// The criterion's warnings, and one for the prediction when it needs a higher rate than
    /// the criterion does.
    fn warnings(&self, fs: f64, k: usize) -> Vec<Warning> {
        let mut v = self.criterion.warnings(fs, k, true);
        let fine_fs = self.criterion.simulation_fs_hz;
        let errors = self.sampled.errors();
        let Some((worst, err)) = errors
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        else {
            return v;
        };
        if err.abs() <= SAMPLING_TOLERANCE {
            return v;
        }
        let needed = self.within_tolerance_hz;
        let criterion = self.criterion.required_fs_hz.unwrap_or(0.0);
        if needed.is_some_and(|r| r <= criterion) {
            return v;
        }
        let head = Phrase::text(format!(
            "resolution: at the simulation rate {} Hz the samples move the time RMS of {} by {} % \
             from the continuous response on this road (predicted {}; the largest of every DOF); ",
            crate::show(fine_fs),
            self.names[worst],
            crate::show((1000.0 * err).round() / 10.0),
            self.predicted_from
        ));
        v.push(Warning(match needed {
            Some(rate) => head
                .then(format!(
                    "every DOF is within {} % from a rate of {} Hz: ",
                    100.0 * SAMPLING_TOLERANCE,
                    crate::show(rate.ceil())
                ))
                .append(remedy(rate, fs, k, true)),
            None => head.then(format!(
                "no rate up to {} Hz brings every DOF within {} %: the time domain cannot \
                 resolve this model on this road",
                crate::show(crate::resolution::max_simulation_fs_hz()),
                100.0 * SAMPLING_TOLERANCE
            )),
        }));
        v
    }
}

/// The criterion at the simulation rate and the sampled prediction of this record.
fn resolve(
    model: &Model,
    modal: &ride_freq::ModalForm,
    road: &RandomRoad,
    sim: &WeightedSimulation,
    config: &CrosscheckConfig,
    choice: WeightingChoice,
) -> Resolved {
    let fine_fs = sim.simulation_fs_hz();
    let predictor = Predictor {
        modal,
        ss: model.state_space(),
        harmonics: road.harmonics(),
        hold: config.hold,
        weighting: match (choice.filter_curve(), choice.fft_curve()) {
            (Some(c), _) => TimeWeighting::Filter(c),
            (None, Some(c)) => TimeWeighting::Fft(Weighting::new(c)),
            (None, None) => TimeWeighting::None,
        },
        continuous: choice.curve.map(Weighting::new),
    };
    let sampled = predictor.at(fine_fs);
    let within_tolerance_hz = if sampled.max_abs_error() <= SAMPLING_TOLERANCE {
        Some(fine_fs)
    } else {
        predictor.rate_within(fine_fs, SAMPLING_TOLERANCE)
    };
    Resolved {
        names: model.dof_names().iter().map(|n| n.to_string()).collect(),
        criterion: Resolution::new(model, Some(modal), fine_fs),
        sampled,
        within_tolerance_hz,
        predicted_from: "from the model's poles with the hold and its images",
    }
}

/// Refuses what the cross-check of a vehicle does not offer: the FFT weighting (it takes one
/// road input).
fn refuse_single_input_options(config: &CrosscheckConfig) -> Result<()> {
    let what = "; this model has several road contacts (a vehicle)";
    if config.weighting_method == Some(WeightingMethod::Fft) {
        return Err(AnalysisError::invalid(
            "weighting_method",
            "fft",
            format!("the cross-check's FFT weighting takes one road input{what}; use filter"),
        ));
    }
    Ok(())
}

/// The several-input side: the discretisation with one input per contact and the contacts' roads.
fn cross_inputs(
    model: &Model,
    config: &CrosscheckConfig,
    road: &RandomRoad,
    choice: WeightingChoice,
    k: usize,
    responses: &[Response],
) -> Result<CrossInputs> {
    let sim = InputsSimulation::new(
        model,
        &SimulationOptions {
            fs_hz: config.fs_hz,
            hold: config.hold,
            oversample: k,
            weighting: choice.filter_curve(),
        },
    )
    .map_err(|e| {
        AnalysisError::failed(format!(
            "discretisation of model {}: {e}",
            crate::sanitize(model.name())
        ))
    })?;
    CrossInputs::new(
        model,
        road,
        sim,
        config.track_coherence.coherence()?,
        responses,
    )
}

/// [`resolve`] of a vehicle: the criterion, and the prediction from the contacts' harmonics.
fn resolve_inputs(
    model: &Model,
    modal: &ride_freq::ModalForm,
    inputs: &CrossInputs,
    sim: &WeightedSimulation,
    config: &CrosscheckConfig,
    choice: WeightingChoice,
) -> Resolved {
    let fine_fs = sim.simulation_fs_hz();
    let continuous = choice.curve.map(Weighting::new);
    let (sampled, within_tolerance_hz) = inputs.sampled(
        config.fs_hz,
        fine_fs,
        config.hold,
        sim.filter(),
        continuous.as_ref(),
        SAMPLING_TOLERANCE,
    );
    Resolved {
        names: model.dof_names().iter().map(|n| n.to_string()).collect(),
        criterion: Resolution::new(model, Some(modal), fine_fs),
        sampled,
        within_tolerance_hz,
        predicted_from: "from the contacts' harmonics with the hold's attenuation, its images \
                         left out",
    }
}

/// Cross-checks `model` as `config` asks ([`Crosscheck::new`], then [`Crosscheck::run`]).
pub fn run(model: &Model, config: &CrosscheckConfig) -> Result<CrosscheckResult> {
    Crosscheck::new(model, config)?.run()
}
