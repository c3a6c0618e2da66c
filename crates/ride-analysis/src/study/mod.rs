//! Studies bound to a model: one-at-a-time sweeps ([`sweep`]), Sobol indices with shards and
//! merge ([`sobol`]) and Morris elementary effects ([`morris`]) of every metric of an analysis
//! ([`StudyAnalysis`]: spectral or simulate) over named parameters.
//!
//! ride-study is model-free (it sees closures); this module binds it to models: [`Study`] holds
//! the base model and the prepared analysis, [`Evaluator`] evaluates it for parameter vectors
//! (for a full-band spectral analysis of a chain with waviness 2, on the chain evaluator directly,
//! without rebuilding the model; the same bits as `ride spectral`, which plans the same
//! evaluator). [`Study::record`] is what the outputs print as `"analysis"` and [`Study::signature`]
//! what shards compare before they merge: the analysis's config as canonical JSON and a digest of
//! the model's contents (not its path), so equivalent shards merge and a changed model does not.
pub mod morris;
pub mod sobol;
pub mod space;
pub mod sweep;

use ride_freq::closed::{ChainEvaluator, ChainScratch};
use ride_freq::Band;
use ride_iso::TemporalRoadPsd;
use ride_model::{Model, ParameterKind};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::{AnalysisError, Result};
use crate::input::model_digest;
use crate::simulate::{ExcitationConfig, ProfileSource, SimulateConfig, SimulateRequest};
use crate::spectral::{SpectralConfig, SpectralRequest};

/// The analysis a study runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyAnalysis {
    /// Spectral metrics (RMS per DOF, SEAT, STHT) on an ISO 8608 road.
    Spectral(SpectralConfig),
    /// Time-domain metrics (max, RMS per DOF, SEAT, STHT) of a simulated excitation.
    Simulate(SimulateConfig),
}

impl StudyAnalysis {
    /// `spectral` or `simulate`.
    pub fn kind(&self) -> &'static str {
        match self {
            StudyAnalysis::Spectral(_) => "spectral",
            StudyAnalysis::Simulate(_) => "simulate",
        }
    }
}

/// An analysis ready to evaluate models.
#[derive(Debug)]
pub enum Prepared {
    /// A spectral request.
    Spectral(SpectralRequest),
    /// A time-domain request.
    Simulate(Box<SimulateRequest>),
}

impl Prepared {
    /// Validates `analysis`.
    pub fn new(analysis: &StudyAnalysis) -> Result<Self> {
        Ok(match analysis {
            StudyAnalysis::Spectral(c) => Prepared::Spectral(c.request()?),
            StudyAnalysis::Simulate(c) => Prepared::Simulate(Box::new(SimulateRequest::new(c)?)),
        })
    }

    /// Names of the metrics of `model`.
    pub fn names(&self, model: &Model) -> Vec<String> {
        match self {
            Prepared::Spectral(r) => r.metric_names(model),
            Prepared::Simulate(r) => r.metric_names(model),
        }
    }

    /// The metrics of `model`.
    pub fn metrics(&self, model: &Model) -> Result<Vec<f64>> {
        match self {
            Prepared::Spectral(r) => r.metrics(model),
            Prepared::Simulate(r) => r.metrics(model),
        }
    }
}

/// What a study's outputs print as `"analysis"`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisRecord {
    /// `spectral` or `simulate`.
    pub kind: &'static str,
    /// The analysis's config, every field given (defaults filled in).
    pub config: serde_json::Value,
    /// The base model's name.
    pub model: String,
    /// [`model_digest`] of the base model (its values after every override).
    pub model_sha256: String,
}

/// A study's base model and analysis.
#[derive(Debug)]
pub struct Study {
    base: Model,
    analysis: StudyAnalysis,
    prepared: Prepared,
}

impl Study {
    /// Validates `analysis` for `base` (a spectral analysis needs a stable model).
    pub fn new(base: Model, analysis: StudyAnalysis) -> Result<Self> {
        let prepared = Prepared::new(&analysis)?;
        if matches!(analysis, StudyAnalysis::Spectral(_)) {
            crate::input::require_stable(&base)?;
        }
        Ok(Study {
            base,
            analysis,
            prepared,
        })
    }

    /// The base model.
    pub fn base(&self) -> &Model {
        &self.base
    }

    /// The analysis.
    pub fn analysis(&self) -> &StudyAnalysis {
        &self.analysis
    }

    /// The prepared analysis.
    pub fn prepared(&self) -> &Prepared {
        &self.prepared
    }

    /// Names of the metrics every evaluation returns.
    pub fn metric_names(&self) -> Vec<String> {
        self.prepared.names(&self.base)
    }

    /// What the outputs print as `"analysis"`.
    pub fn record(&self) -> AnalysisRecord {
        AnalysisRecord {
            kind: self.analysis.kind(),
            config: match &self.analysis {
                StudyAnalysis::Spectral(c) => serde_json::to_value(c),
                StudyAnalysis::Simulate(c) => serde_json::to_value(c),
            }
            .expect("plain JSON"),
            model: self.base.name().to_string(),
            model_sha256: model_digest(&self.base),
        }
    }

    /// The canonical JSON of the analysis (a profile file by the digest of its contents, not its
    /// path) and the model's digest: equal for studies that evaluate the same thing.
    pub fn signature(&self) -> Result<String> {
        let mut record = self.record();
        if let StudyAnalysis::Simulate(SimulateConfig {
            excitation:
                ExcitationConfig::Profile {
                    profile: ProfileSource::File(path),
                    ..
                },
            ..
        }) = &self.analysis
        {
            let text = crate::input::read_text(
                "profile",
                path,
                ride_time::profile::MAX_PROFILE_BYTES,
                "profile",
            )?;
            let sha: String = Sha256::digest(text.as_bytes())
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            record.config["excitation"]["profile"] = serde_json::json!({ "sha256": sha });
        }
        Ok(serde_json::to_string(&serde_json::json!({
            "kind": record.kind,
            "config": record.config,
            "model_sha256": record.model_sha256,
        }))
        .expect("plain JSON"))
    }

    /// An evaluator over the parameters `params` (names of the base model's parameters); a name
    /// that is not one is refused naming `field`.
    pub fn evaluator(&self, params: &[String], field: &'static str) -> Result<Evaluator<'_>> {
        let params = params
            .iter()
            .map(|p| {
                self.base
                    .parameter_index(p)
                    .map_err(|source| AnalysisError::Model {
                        field,
                        value: p.clone(),
                        source,
                    })
            })
            .collect::<Result<Vec<usize>>>()?;
        let fast = match &self.prepared {
            Prepared::Spectral(r)
                if r.options.band == Band::Full && r.road.white_velocity_level().is_some() =>
            {
                // The responses resolved on the base model (a parameter vector keeps them).
                let rs = crate::responses::resolve(&self.base, &r.responses)?;
                ChainEvaluator::with_responses(&self.base, r.options.weighting, &rs)
                    .ok()
                    .map(|ev| (ev, r.road))
            }
            _ => None,
        };
        Ok(Evaluator {
            study: self,
            params,
            fast,
        })
    }
}

/// The buffers of [`Evaluator`]'s fast path: the parameter vector, the chain evaluator's scratch
/// and the RMS values.
struct FastScratch {
    p: Vec<f64>,
    chain: ChainScratch<f64>,
    rms: Vec<f64>,
}

/// The reusable buffers of [`Evaluator::eval_in`] (empty when the analysis has no fast path).
pub struct EvalScratch(Option<FastScratch>);

/// Evaluates a study's analysis for parameter vectors (values of its parameters, in order).
pub struct Evaluator<'a> {
    study: &'a Study,
    params: Vec<usize>,
    /// For a full-band spectral analysis of a chain with waviness 2: the exact evaluator, used
    /// directly on parameter vectors (no model rebuilt per evaluation).
    fast: Option<(ChainEvaluator, TemporalRoadPsd)>,
}

impl Evaluator<'_> {
    /// Names of the metrics [`Evaluator::eval`] returns.
    pub fn names(&self) -> Vec<String> {
        self.study.metric_names()
    }

    /// The metrics at `x`.
    pub fn eval(&self, x: &[f64]) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        match self.fast_scratch() {
            Some(mut s) => self.eval_with(x, &mut s, &mut out)?,
            None => return self.general(x),
        }
        Ok(out)
    }

    /// Buffers for [`Evaluator::eval_in`], made once per thread: what the fast path allocates
    /// (one evaluation costs a few µs, the allocation of its buffers ≈ a fifth of that).
    pub fn scratch(&self) -> EvalScratch {
        EvalScratch(self.fast_scratch())
    }

    /// [`Evaluator::eval`] with buffers from [`Evaluator::scratch`]: the same numbers.
    pub fn eval_in(&self, s: &mut EvalScratch, x: &[f64]) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        self.eval_into(s, x, &mut out)?;
        Ok(out)
    }

    /// [`Evaluator::eval_in`] appending the metrics to `out` (no vector per evaluation); on an
    /// error `out` is left as it was.
    pub fn eval_into(&self, s: &mut EvalScratch, x: &[f64], out: &mut Vec<f64>) -> Result<()> {
        match &mut s.0 {
            Some(s) => self.eval_with(x, s, out),
            None => {
                out.extend(self.general(x)?);
                Ok(())
            }
        }
    }

    /// The buffers of the fast path (one per thread), when there is one.
    fn fast_scratch(&self) -> Option<FastScratch> {
        self.fast.as_ref().map(|(ev, _)| FastScratch {
            p: ev.nominal().to_vec(),
            chain: ev.scratch(),
            rms: vec![0.0; self.study.base.len()],
        })
    }

    /// [`Evaluator::eval`] with the fast path's buffers, appended to `out`.
    fn eval_with(&self, x: &[f64], s: &mut FastScratch, out: &mut Vec<f64>) -> Result<()> {
        let base = &self.study.base;
        if let Some((ev, road)) = &self.fast {
            // The same numbers as the general path (`SpectralPlan` runs this evaluator too), without
            // cloning the model: only the parameters' ranges are checked here, so the general
            // path below also runs when a parameter would unground the model, and when the
            // closed form refuses (a mode far less damped than the others).
            s.p.copy_from_slice(ev.nominal());
            for (&i, &v) in self.params.iter().zip(x) {
                s.p[i] = v;
            }
            let grounded =
                self.params.iter().zip(x).all(|(&i, &v)| {
                    base.parameters()[i].kind != ParameterKind::Stiffness || v > 0.0
                });
            if grounded {
                if let Ok((seat, stht)) = ev.evaluate_with(&s.p, road, &mut s.chain, &mut s.rms) {
                    let responses = s.chain.response_mean_squares();
                    if s.rms.iter().all(|r| r.is_finite())
                        && responses.iter().all(|ms| ms.sqrt().is_finite())
                    {
                        // The RMS values, SEAT and STHT ([`crate::Metrics::vector`]), then the
                        // responses.
                        let start = out.len();
                        out.extend_from_slice(&s.rms);
                        out.extend(seat);
                        out.extend(stht);
                        if let Some(bad) = out[start..].iter().find(|v| !v.is_finite()) {
                            let e = AnalysisError::failed(format!(
                                "a metric is not finite ({bad}) for model {}",
                                base.name()
                            ));
                            out.truncate(start);
                            return Err(e);
                        }
                        out.extend(responses.iter().map(|ms| ms.sqrt()));
                        return Ok(());
                    }
                }
            }
        }
        out.extend(self.general(x)?);
        Ok(())
    }

    /// The metrics at `x` by the analysis on a copy of the base model with `x` set.
    fn general(&self, x: &[f64]) -> Result<Vec<f64>> {
        let mut m = self.study.base.clone();
        for (&i, &v) in self.params.iter().zip(x) {
            m.set_index(i, v).map_err(|e| self.at(x, e.to_string()))?;
        }
        self.study
            .prepared
            .metrics(&m)
            .map_err(|e| self.at(x, e.to_string()))
    }

    /// The metrics at every row of `values` (row-major, one value per parameter a row) into `out`
    /// (row-major, one metric per [`Evaluator::names`] a row), the rows shared between rayon's
    /// threads: each row is evaluated alone, so the numbers do not depend on the thread count; a
    /// failure is that of the lowest failing row.
    ///
    /// # Panics
    /// If `values` is not a whole number of rows, or `out` does not have one row per row of
    /// `values`.
    pub fn eval_batch(&self, values: &[f64], out: &mut [f64]) -> Result<()> {
        use rayon::prelude::*;
        let (k, m) = (self.params.len().max(1), self.names().len().max(1));
        assert_eq!(values.len() % k, 0, "whole rows");
        assert_eq!(out.len() / m, values.len() / k, "one output row per row");
        let failures: Vec<(usize, AnalysisError)> = values
            .par_chunks(k)
            .zip(out.par_chunks_mut(m))
            .enumerate()
            .map_init(
                || self.fast_scratch(),
                |s, (i, (x, o))| {
                    let r = match s {
                        Some(s) => {
                            let mut v = Vec::with_capacity(m);
                            self.eval_with(x, s, &mut v).map(|()| v)
                        }
                        None => self.general(x),
                    };
                    (i, o, r)
                },
            )
            .filter_map(|(i, o, r)| match r {
                Ok(v) => {
                    o.copy_from_slice(&v);
                    None
                }
                Err(e) => Some((i, e)),
            })
            .collect();
        match failures.into_iter().min_by_key(|(i, _)| *i) {
            Some((_, e)) => Err(e),
            None => Ok(()),
        }
    }

    /// An evaluation's failure with the parameter values it happened at.
    fn at(&self, x: &[f64], why: String) -> AnalysisError {
        let at: Vec<String> = self
            .params
            .iter()
            .zip(x)
            .map(|(&i, v)| format!("{} = {v}", self.study.base.parameters()[i].name))
            .collect();
        AnalysisError::failed(format!("at {}: {why}", at.join(", ")))
    }
}
