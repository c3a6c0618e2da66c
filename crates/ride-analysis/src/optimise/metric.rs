//! The metrics `ride optimise` minimises and bounds, with their analytic gradients with respect to
//! the chosen parameters: over the full band from the chain closed form planned once (reverse
//! mode), over a band from [`crate::gradient::gradients`] (the adjoint on the quadrature).
use ride_freq::closed::{ChainEvaluator, ChainOutput, SelectedGradient, SelectedScratch};
use ride_freq::Band;
use ride_iso::TemporalRoadPsd;
use ride_model::Model;

use crate::error::{AnalysisError, Result};
use crate::gradient::{self, GradientConfig};
use crate::metrics::{has_seat, has_stht};
use crate::responses;

/// A metric: an RMS of a DOF, SEAT, STHT or a response's RMS.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// `rms_<dof>`: RMS acceleration of a DOF (weighted as the analysis asks).
    Rms(usize),
    /// `seat`.
    Seat,
    /// `stht`.
    Stht,
    /// `rms_<label>`: a response's RMS (index into the analysis's responses).
    Response(usize),
}

/// Resolves metric names on `model` for `config`, adding to `config.responses` the response a
/// `rms_X` names when `X` is neither a DOF nor a response label already asked for: `X` as a request
/// (a name the model gives, `suspension_travel`) or with `_` read as `:` (`rms_rel_s_u` is
/// `rel:s:u`).
pub fn resolve(
    model: &Model,
    config: &mut GradientConfig,
    field: &'static str,
    names: &[String],
) -> Result<Vec<Metric>> {
    let mut out = Vec::with_capacity(names.len());
    for name in names {
        let unknown = || {
            let mut known: Vec<String> = crate::Metrics::names(model);
            known.push("rms_LABEL of a response (--response, or rms_rel_s_u for rel:s:u)".into());
            AnalysisError::invalid(
                field,
                crate::sanitize(name),
                format!("unknown metric; allowed: {}", known.join(", ")),
            )
        };
        let m = match name.as_str() {
            "seat" if has_seat(model.roles()) => Metric::Seat,
            "stht" if has_stht(model.roles()) => Metric::Stht,
            _ => {
                let Some(x) = name.strip_prefix("rms_") else {
                    return Err(unknown());
                };
                if let Some(d) = model.dof_index(x) {
                    Metric::Rms(d)
                } else {
                    let labels = |c: &GradientConfig| -> Result<Vec<String>> {
                        Ok(responses::resolve(model, &c.responses)?
                            .iter()
                            .map(|r| r.label().to_string())
                            .collect())
                    };
                    let have = labels(config)?;
                    if let Some(i) = have.iter().position(|l| l == x) {
                        Metric::Response(i)
                    } else {
                        let request = [x.to_string(), x.replace('_', ":")]
                            .into_iter()
                            .find(|q| model.response(q).is_ok())
                            .ok_or_else(unknown)?;
                        config.responses.push(format!("{x}={request}"));
                        Metric::Response(have.len())
                    }
                }
            }
        };
        out.push(m);
    }
    Ok(out)
}

/// Metric values and gradients at parameter vectors.
pub enum Source {
    /// The chain closed form, planned once.
    Chain {
        /// The evaluator.
        evaluator: Box<ChainEvaluator>,
        /// The road.
        road: TemporalRoadPsd,
        /// Indices of the optimised parameters in the evaluator's vector.
        index: Vec<usize>,
        /// The gradient of the metrics last asked for, planned at their first evaluation.
        plan: Option<Box<ChainPlan>>,
    },
    /// The band-limited adjoint on a copy of the model.
    Band {
        /// The model, parameters set before each evaluation.
        model: Box<Model>,
        /// The analysis.
        config: GradientConfig,
        /// Indices of the optimised parameters in the model.
        index: Vec<usize>,
    },
}

impl Source {
    /// Plans the evaluation of `config` on `model` for `params`.
    pub fn new(model: &Model, config: &GradientConfig, params: &[String]) -> Result<Self> {
        let index: Vec<usize> = params
            .iter()
            .map(|p| {
                model.parameter_index(p).map_err(|_| {
                    AnalysisError::invalid(
                        "params",
                        crate::sanitize(p),
                        format!(
                            "unknown parameter; the model's are {}",
                            model.parameter_names().join(", ")
                        ),
                    )
                })
            })
            .collect::<Result<_>>()?;
        if let Some((i, p)) = params
            .iter()
            .enumerate()
            .find(|(i, p)| params[..*i].contains(p))
        {
            let _ = i;
            return Err(AnalysisError::invalid(
                "params",
                crate::sanitize(p),
                "named twice; name each parameter once",
            ));
        }
        if config.band == Band::Full {
            // Validates the road, band, the model's stability and the responses once, as
            // `gradient::gradients` would, from the values alone.
            let (evaluator, road) = gradient::full_band_plan(model, config)?;
            Ok(Source::Chain {
                evaluator: Box::new(evaluator),
                road,
                index,
                plan: None,
            })
        } else {
            // Validates the road, band, the model's stability and the responses once.
            drop(gradient::gradients(model, config)?);
            Ok(Source::Band {
                model: Box::new(model.clone()),
                config: config.clone(),
                index,
            })
        }
    }

    /// The metrics at `p` (the optimised parameters, physical units) and `∂metric/∂p_k`.
    pub fn evaluate(&mut self, p: &[f64], metrics: &[Metric]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let (values, grads) = match self {
            Source::Chain {
                evaluator,
                road,
                index,
                plan,
            } => {
                let plan = match plan {
                    Some(plan) if plan.metrics == metrics => plan,
                    _ => plan.insert(Box::new(ChainPlan::new(evaluator, metrics, index)?)),
                };
                plan.evaluate(p, index, road)?
            }
            Source::Band {
                model,
                config,
                index,
            } => {
                for (k, &i) in index.iter().enumerate() {
                    model.set_index(i, p[k]).map_err(|e| {
                        AnalysisError::failed(format!(
                            "a parameter left its range during the search: {e}"
                        ))
                    })?;
                }
                let g = gradient::gradients(model, config)?;
                Sensitivities {
                    rms: &g.metrics.rms_m_s2,
                    response: &g.response_rms,
                    seat: g.metrics.seat,
                    stht: g.metrics.stht,
                    d_rms: &g.d_rms,
                    d_response: &g.d_response_rms,
                    d_seat: g.d_seat.as_deref(),
                    d_stht: g.d_stht.as_deref(),
                }
                .of(metrics, index)
            }
        };
        Ok((values, grads))
    }
}

/// The derivatives of a list of metrics with respect to the optimised parameters by the chain
/// closed form: only those metrics' adjoints, on a reused scratch (what every step of the
/// optimiser asks; [`ChainEvaluator::gradient`] would give every DOF's and response's).
pub struct ChainPlan {
    metrics: Vec<Metric>,
    gradient: SelectedGradient,
    scratch: SelectedScratch,
    /// The evaluator's parameter vector, the optimised entries set before each evaluation.
    full: Vec<f64>,
}

impl ChainPlan {
    fn new(evaluator: &ChainEvaluator, metrics: &[Metric], index: &[usize]) -> Result<Self> {
        let outputs: Vec<ChainOutput> = metrics
            .iter()
            .map(|m| match *m {
                Metric::Rms(d) => ChainOutput::Rms(d),
                Metric::Seat => ChainOutput::Seat,
                Metric::Stht => ChainOutput::Stht,
                Metric::Response(r) => ChainOutput::Response(r),
            })
            .collect();
        let gradient = SelectedGradient::new(evaluator, &outputs, index)
            .map_err(|e| AnalysisError::failed(format!("the closed form's plan failed: {e}")))?;
        Ok(ChainPlan {
            metrics: metrics.to_vec(),
            scratch: gradient.scratch(),
            gradient,
            full: evaluator.nominal().to_vec(),
        })
    }

    /// The metrics and their derivatives at `p` (the parameters `index`, physical units).
    fn evaluate(
        &mut self,
        p: &[f64],
        index: &[usize],
        road: &TemporalRoadPsd,
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        for (&i, &v) in index.iter().zip(p) {
            self.full[i] = v;
        }
        self.gradient
            .evaluate(&self.full, road, &mut self.scratch)
            .map_err(|e| AnalysisError::failed(format!("the closed form failed: {e}")))?;
        let s = &self.scratch;
        let derivatives = (0..self.metrics.len())
            .map(|i| s.derivatives(i).to_vec())
            .collect();
        Ok((s.values().to_vec(), derivatives))
    }
}

/// One evaluation's metrics and their derivatives with respect to every model parameter, as the
/// closed form and the band adjoint both give them.
struct Sensitivities<'a> {
    rms: &'a [f64],
    response: &'a [f64],
    seat: Option<f64>,
    stht: Option<f64>,
    d_rms: &'a [Vec<f64>],
    d_response: &'a [Vec<f64>],
    d_seat: Option<&'a [f64]>,
    d_stht: Option<&'a [f64]>,
}

impl Sensitivities<'_> {
    /// The values of `metrics` and their derivatives with respect to the parameters `index`
    /// (NaN for a SEAT or STHT the model has no roles for).
    fn of(&self, metrics: &[Metric], index: &[usize]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let pick =
            |m: Metric, rms: &[f64], resp: &[f64], seat: Option<f64>, stht: Option<f64>| match m {
                Metric::Rms(d) => rms[d],
                Metric::Response(r) => resp[r],
                Metric::Seat => seat.unwrap_or(f64::NAN),
                Metric::Stht => stht.unwrap_or(f64::NAN),
            };
        let values = metrics
            .iter()
            .map(|&m| pick(m, self.rms, self.response, self.seat, self.stht))
            .collect();
        let derivatives = metrics
            .iter()
            .map(|&m| {
                index
                    .iter()
                    .map(|&i| {
                        pick(
                            m,
                            &self.d_rms[i],
                            &self.d_response[i],
                            self.d_seat.map(|s| s[i]),
                            self.d_stht.map(|s| s[i]),
                        )
                    })
                    .collect()
            })
            .collect();
        (values, derivatives)
    }
}
