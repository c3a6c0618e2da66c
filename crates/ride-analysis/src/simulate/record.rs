//! What a simulation does with every output sample: the metrics, the weighted metrics, and the
//! time series handed to a [`SeriesSink`] (the CLI writes it as CSV, streamed, in constant
//! memory); and the replay of a recorded series through the FFT weighting.
use ride_iso::{Weighting, WeightingCurve};
use ride_model::Model;
use ride_time::{
    weight_fft, Extension, Metrics, ResponseMetrics, ResponseOutputs, ResponseSummary, Sample,
    Summary, WeightedMetrics, WeightedSimulation, WeightedSummary,
};

use crate::error::{AnalysisError, Result};

/// One output sample of the time series.
#[derive(Debug, Clone, Copy)]
pub struct SeriesSample<'a> {
    /// Sample index `k`.
    pub index: usize,
    /// `t_k = k/fs`, s.
    pub time_s: f64,
    /// Road displacement `y_k`, m.
    pub road_m: f64,
    /// Absolute acceleration of every DOF, m/s², DOF order.
    pub acceleration_m_s2: &'a [f64],
    /// The weighted accelerations, with a weighting.
    pub weighted_m_s2: Option<&'a [f64]>,
    /// The responses asked for (unweighted, each in its unit), in the order asked.
    pub responses: &'a [f64],
}

/// Where the time series goes, sample by sample in time order. A sink that fails keeps its
/// error and ignores what follows; the simulation runs on to its metrics.
pub trait SeriesSink {
    /// One sample.
    fn sample(&mut self, sample: &SeriesSample<'_>);

    /// True when the sink ignores every sample, so that a simulation without a weighting or
    /// responses need not build them (its stepping kernel then calls nothing per sample).
    fn discards(&self) -> bool {
        false
    }
}

/// No series is kept.
impl SeriesSink for () {
    fn sample(&mut self, _: &SeriesSample<'_>) {}

    fn discards(&self) -> bool {
        true
    }
}

impl<F: FnMut(&SeriesSample<'_>)> SeriesSink for F {
    fn sample(&mut self, sample: &SeriesSample<'_>) {
        self(sample)
    }
}

/// The series' column names: `time_s,road_m,acc_<dof>_m_s2…`, with a weighting also
/// `acc_w_<dof>_m_s2…`. Every column carries its unit, as a recording's do
/// (`ride_time::recording`): the file reads back into `ride evaluate` as it is, its accelerations
/// as the channels `acc_<dof>` (and `acc_w_<dof>`), the road displacement read past.
pub fn series_columns(model: &Model, weighted: bool) -> Vec<String> {
    let names = model.dof_names();
    let mut v = vec!["time_s".to_string(), "road_m".to_string()];
    v.extend(names.iter().map(|d| format!("acc_{d}_m_s2")));
    if weighted {
        v.extend(names.iter().map(|d| format!("acc_w_{d}_m_s2")));
    }
    v
}

/// The responses of a run: their output rows, the values of the current sample and the metrics.
pub(crate) struct Responses {
    pub outputs: ResponseOutputs,
    pub values: Vec<f64>,
    pub metrics: ResponseMetrics,
}

impl Responses {
    pub fn new(model: &Model, responses: &[ride_model::Response], start: usize) -> Self {
        Responses {
            outputs: ResponseOutputs::new(model, responses),
            values: vec![0.0; responses.len()],
            metrics: ResponseMetrics::new(responses.len(), start),
        }
    }
}

/// Metrics and the series sink over the samples of one run.
pub(crate) struct Recorder<'s, S: SeriesSink + ?Sized> {
    pub fs: f64,
    pub metrics: Metrics,
    pub weighted: Option<WeightedMetrics>,
    pub responses: Option<Responses>,
    pub sink: &'s mut S,
}

impl<S: SeriesSink + ?Sized> Recorder<'_, S> {
    /// Metrics over the samples with index ≥ `start`, weighted ones with a weighting.
    pub fn new(
        fs: f64,
        dofs: usize,
        start: usize,
        weighted: bool,
        sink: &mut S,
    ) -> Recorder<'_, S> {
        Recorder {
            fs,
            metrics: Metrics::new(dofs, start),
            weighted: weighted
                .then(|| WeightedMetrics::new(dofs, start, fs).expect("fs checked > 0")),
            responses: None,
            sink,
        }
    }

    /// Records the responses too (their values from each sample's state).
    pub fn with_responses(mut self, responses: Option<Responses>) -> Self {
        self.responses = responses;
        self
    }

    /// Records a sample whose unweighted metrics were observed already (by the stepping kernel,
    /// [`ride_time::WeightedSimulation::simulate_metrics`]): the responses' values from its state,
    /// the weighted metrics, the responses' metrics and the series.
    pub fn record_observed(&mut self, sample: &Sample<'_>, weighted: Option<&[f64]>) {
        if let Some(r) = self.responses.as_mut() {
            r.outputs.evaluate(sample, &mut r.values);
        }
        self.record_series(sample, weighted);
    }

    /// Records a sample with the responses' values already in `self.responses`.
    pub fn record_values(&mut self, sample: &Sample<'_>, weighted: Option<&[f64]>) {
        self.metrics.observe(sample);
        self.record_series(sample, weighted);
    }

    /// The weighted metrics, the responses' metrics (their values already in `self.responses`)
    /// and the series of one sample.
    fn record_series(&mut self, sample: &Sample<'_>, weighted: Option<&[f64]>) {
        if let (Some(m), Some(w)) = (self.weighted.as_mut(), weighted) {
            m.observe(sample.index, w);
        }
        let values: &[f64] = match self.responses.as_mut() {
            Some(r) => {
                r.metrics.observe(sample.index, &r.values);
                &r.values
            }
            None => &[],
        };
        self.sink.sample(&SeriesSample {
            index: sample.index,
            time_s: sample.index as f64 / self.fs,
            road_m: sample.road_m,
            acceleration_m_s2: sample.acceleration_m_s2,
            weighted_m_s2: weighted,
            responses: values,
        });
    }

    /// The responses' summary, with responses.
    pub fn response_summary(&self) -> Option<ResponseSummary> {
        self.responses.as_ref().and_then(|r| r.metrics.summary())
    }

    /// The summaries of the window (`what` names the analysis in errors).
    pub fn summaries(
        &self,
        model: &Model,
        what: &str,
    ) -> Result<(Summary, Option<WeightedSummary>)> {
        let empty = || AnalysisError::failed(format!("{what}: empty metrics window"));
        let summary = self
            .metrics
            .summary(self.fs, model.roles())
            .ok_or_else(empty)?;
        let weighted = match &self.weighted {
            Some(m) => Some(m.summary(model.roles()).ok_or_else(empty)?),
            None => None,
        };
        Ok((summary, weighted))
    }
}

/// Simulates the whole record, weights every DOF's series in the frequency domain (the record
/// starts from rest: zero-padded) and hands the samples to `rec`.
pub(crate) fn replay_fft<S: SeriesSink + ?Sized>(
    sim: &WeightedSimulation,
    road: impl Iterator<Item = f64>,
    n: usize,
    curve: WeightingCurve,
    rec: &mut Recorder<'_, S>,
) -> Result<()> {
    let dofs = sim.plan().dofs();
    let mut road_m = Vec::with_capacity(n);
    let mut acc: Vec<Vec<f64>> = vec![Vec::with_capacity(n); dofs];
    // The responses are unweighted: kept from the first pass, where the state is known.
    let nr = rec.responses.as_ref().map_or(0, |r| r.values.len());
    let mut resp: Vec<Vec<f64>> = vec![Vec::with_capacity(n); nr];
    sim.simulate(road, |s, _| {
        road_m.push(s.road_m);
        for (d, &a) in s.acceleration_m_s2.iter().enumerate() {
            acc[d].push(a);
        }
        if let Some(r) = rec.responses.as_mut() {
            r.outputs.evaluate(&s, &mut r.values);
            for (series, v) in resp.iter_mut().zip(&r.values) {
                series.push(*v);
            }
        }
    });
    let w = Weighting::new(curve);
    let weighted: Vec<Vec<f64>> = acc
        .iter()
        .map(|series| weight_fft(series, rec.fs, &w, Extension::ZeroPadded))
        .collect::<std::result::Result<_, _>>()
        .map_err(AnalysisError::Time)?;
    let (mut a, mut aw) = (vec![0.0; dofs], vec![0.0; dofs]);
    for (i, &y) in road_m.iter().enumerate() {
        for d in 0..dofs {
            a[d] = acc[d][i];
            aw[d] = weighted[d][i];
        }
        let sample = Sample {
            index: i,
            road_m: y,
            road_velocity_m_s: 0.0,
            acceleration_m_s2: &a,
            state: &[],
        };
        if let Some(r) = rec.responses.as_mut() {
            for (v, series) in r.values.iter_mut().zip(&resp) {
                *v = series[i];
            }
        }
        rec.record_values(&sample, Some(&aw));
    }
    Ok(())
}
