//! `simulate` as a study evaluates it: the config validated once ([`SimulateRequest`]), then any
//! model simulated into the metrics of [`SimulateRequest::metric_names`].
use ride_model::Model;
use ride_time::{
    Excitation, Metrics, ResponseMetrics, ResponseOutputs, ResponseSummary, Sample,
    SimulationOptions, Summary, WeightedMetrics, WeightedSimulation, WeightedSummary,
};

use super::{Purpose, Setup, SimulateConfig};
use crate::error::{AnalysisError, Result};
use crate::metrics::{has_seat, has_stht};

/// The excitation and sampling of a simulate config, built once for a whole study.
#[derive(Debug)]
pub struct SimulateRequest {
    options: SimulationOptions,
    excitation: Excitation,
    samples: usize,
    start: usize,
    responses: Vec<String>,
    /// The config itself: a vehicle (several road contacts) is evaluated as `ride simulate` runs
    /// it ([`super::Simulation`]), its contacts' roads placed on the model at hand.
    config: SimulateConfig,
}

/// What the recorded series (one road input) names when it refuses a vehicle.
const STUDY_SIMULATION: &str = "the recorded series of a study's time-domain simulation";

impl SimulateRequest {
    /// Validates `config` exactly as [`super::Simulation::new`] does; the FFT weighting is refused
    /// (studies weight with the discretised filters).
    pub fn new(config: &SimulateConfig) -> Result<Self> {
        let setup = Setup::new(config, Purpose::Study)?;
        Ok(SimulateRequest {
            options: setup.filter_options(),
            excitation: setup.excitation,
            samples: setup.samples,
            start: setup.start,
            responses: config.responses.clone(),
            config: config.clone(),
        })
    }

    /// `max_<dof>`, `rms_<dof>` for every DOF, then `seat`, `stht`; with a weighting also
    /// `weighted_rms_<dof>` and `seat_percent`; then `max_<label>`, `rms_<label>` of every
    /// response (unweighted).
    pub fn metric_names(&self, model: &Model) -> Vec<String> {
        let dofs = model.dof_names();
        let mut v: Vec<String> = dofs.iter().map(|d| format!("max_{d}")).collect();
        v.extend(dofs.iter().map(|d| format!("rms_{d}")));
        let r = model.roles();
        if has_seat(r) {
            v.push("seat".into());
        }
        if has_stht(r) {
            v.push("stht".into());
        }
        if self.options.weighting.is_some() {
            v.extend(dofs.iter().map(|d| format!("weighted_rms_{d}")));
            if has_seat(r) {
                v.push("seat_percent".into());
            }
        }
        let labels: Vec<String> = self
            .responses
            .iter()
            .map(|q| match model.response(q) {
                Ok(r) => r.label().to_string(),
                Err(_) => ride_model::response::default_label(q),
            })
            .collect();
        v.extend(labels.iter().map(|l| format!("max_{l}")));
        v.extend(labels.iter().map(|l| format!("rms_{l}")));
        v
    }

    /// The output sampling rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.options.fs_hz
    }

    /// The recorded series of `model`: road displacement (m) and every DOF's acceleration (m/s²,
    /// DOF-major), at the output rate.
    pub fn series(&self, model: &Model) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let mut road = Vec::with_capacity(self.samples);
        let mut acc = vec![Vec::with_capacity(self.samples); model.len()];
        self.simulate(model, |s, _| {
            road.push(s.road_m);
            for (d, a) in s.acceleration_m_s2.iter().enumerate() {
                acc[d].push(*a);
            }
        })?;
        Ok((road, acc))
    }

    /// Discretises `model` and hands every output sample (and its weighted accelerations) to `sink`.
    fn simulate(&self, model: &Model, sink: impl FnMut(Sample<'_>, Option<&[f64]>)) -> Result<()> {
        crate::input::single_input(model, STUDY_SIMULATION)?;
        let sim = WeightedSimulation::new(model, &self.options).map_err(AnalysisError::Time)?;
        let road = self
            .excitation
            .samples(sim.simulation_fs_hz(), sim.simulation_samples(self.samples));
        sim.simulate(road, sink);
        Ok(())
    }

    /// The unweighted and (with a weighting) weighted summaries of `model`'s response.
    pub fn summaries(&self, model: &Model) -> Result<(Summary, Option<WeightedSummary>)> {
        let (s, w, _) = self.summaries_with_responses(model)?;
        Ok((s, w))
    }

    /// [`SimulateRequest::summaries`] and the responses' summary (with responses).
    fn summaries_with_responses(
        &self,
        model: &Model,
    ) -> Result<(Summary, Option<WeightedSummary>, Option<ResponseSummary>)> {
        if model.contacts().len() > 1 {
            return super::Simulation::new(model, &self.config)?.record(&mut ());
        }
        let rs = crate::responses::resolve(model, &self.responses)?;
        let outputs = ResponseOutputs::new(model, &rs);
        let mut values = vec![0.0; rs.len()];
        let mut rmetrics = ResponseMetrics::new(rs.len(), self.start);
        let dofs = model.len();
        let fs = self.options.fs_hz;
        let mut metrics = Metrics::new(dofs, self.start);
        let mut weighted = self
            .options
            .weighting
            .map(|_| WeightedMetrics::new(dofs, self.start, fs).map_err(AnalysisError::Time))
            .transpose()?;
        let sim = WeightedSimulation::new(model, &self.options).map_err(AnalysisError::Time)?;
        let road = self
            .excitation
            .samples(sim.simulation_fs_hz(), sim.simulation_samples(self.samples));
        sim.simulate_metrics(road, &mut metrics, |s, w| {
            if let (Some(m), Some(w)) = (weighted.as_mut(), w) {
                m.observe(s.index, w);
            }
            if !values.is_empty() {
                outputs.evaluate(&s, &mut values);
                rmetrics.observe(s.index, &values);
            }
        });
        let roles = model.roles();
        let empty = || AnalysisError::failed("empty metrics window");
        let s = metrics.summary(fs, roles).ok_or_else(empty)?;
        let w = match &weighted {
            Some(m) => Some(m.summary(roles).ok_or_else(empty)?),
            None => None,
        };
        let r = if rs.is_empty() {
            None
        } else {
            Some(rmetrics.summary().ok_or_else(empty)?)
        };
        Ok((s, w, r))
    }

    /// Simulates `model` and returns the metrics named by [`SimulateRequest::metric_names`].
    pub fn metrics(&self, model: &Model) -> Result<Vec<f64>> {
        let (s, w, r) = self.summaries_with_responses(model)?;
        let roles = model.roles();
        let undefined = |what: &str| AnalysisError::failed(what);
        let mut v = s.max_m_s2.clone();
        v.extend(&s.rms_m_s2);
        if has_seat(roles) {
            v.push(
                s.seat
                    .ok_or_else(|| undefined("SEAT undefined: the seat base does not move"))?,
            );
        }
        if has_stht(roles) {
            v.push(
                s.stht
                    .ok_or_else(|| undefined("STHT undefined: the seat surface does not move"))?,
            );
        }
        if let Some(w) = &w {
            v.extend(&w.rms_m_s2);
            if has_seat(roles) {
                v.push(
                    w.seat_percent
                        .ok_or_else(|| undefined("SEAT% undefined: the seat base does not move"))?,
                );
            }
        }
        if let Some(r) = &r {
            v.extend(&r.max);
            v.extend(&r.rms);
        }
        if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
            return Err(AnalysisError::failed(format!(
                "a metric is not finite ({bad}) for model {}",
                model.name()
            )));
        }
        Ok(v)
    }
}
