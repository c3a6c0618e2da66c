//! The paper's twelve one-at-a-time sweeps (Table 5) for each excitation, their trend fits, and
//! Tables 6 and 7 against the paper.
use std::collections::BTreeMap;

use ride_model::Model;
use ride_study::oat::{linspace, polyfit, summary, sweep, Fit, Summary, PAPER_STEPS, PAPER_TABLE5};

use super::data::PaperData;
use super::excitations::PaperExcitation;
use crate::error::{AnalysisError, Result};

/// One parameter's sweep for one excitation.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The swept parameter.
    pub param: &'static str,
    /// Its values.
    pub values: Vec<f64>,
    /// Every metric at every value.
    pub metrics: Vec<BTreeMap<String, f64>>,
}

impl SweepResult {
    /// The series of `metric` over the sweep.
    pub fn series(&self, metric: &str) -> Vec<f64> {
        self.metrics.iter().map(|m| m[metric]).collect()
    }
}

/// The sweeps of every excitation, keyed by excitation, in Table 5 order; and the metric names
/// of each excitation (the order of the sweep CSVs' columns).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sweeps {
    /// By excitation key.
    pub by_excitation: BTreeMap<&'static str, Vec<SweepResult>>,
    /// Metric names by excitation key.
    pub names: BTreeMap<&'static str, Vec<String>>,
}

impl Sweeps {
    /// Runs the twelve sweeps of every excitation on `model`.
    pub fn run(model: &Model, excitations: &[PaperExcitation]) -> Result<Self> {
        let mut out = Sweeps::default();
        for e in excitations {
            let mut list = Vec::new();
            for s in PAPER_TABLE5 {
                let idx =
                    model
                        .parameter_index(s.parameter)
                        .map_err(|source| AnalysisError::Model {
                            field: "model",
                            value: model.name().to_string(),
                            source,
                        })?;
                let values = linspace(s.from, s.to, PAPER_STEPS);
                let rows = sweep(&values, |v| {
                    let mut m = model.clone();
                    m.set_index(idx, v)
                        .map_err(|er| AnalysisError::failed(er.to_string()))?;
                    e.eval(&m)
                })
                .map_err(|m| {
                    AnalysisError::failed(format!("sweep {} {}: {m}", e.key, s.parameter))
                })?;
                list.push(SweepResult {
                    param: s.parameter,
                    values,
                    metrics: rows,
                });
            }
            out.by_excitation.insert(e.key, list);
            out.names.insert(e.key, e.names(model));
        }
        Ok(out)
    }

    /// The sweep of `param` for excitation `exc`.
    pub fn get(&self, exc: &str, param: &str) -> &SweepResult {
        self.by_excitation[exc]
            .iter()
            .find(|r| r.param == param)
            .expect("swept")
    }

    /// The summary of `metric` over the sweep of `param` for `exc`.
    pub fn summary(&self, exc: &str, param: &str, metric: &str) -> Summary {
        summary(&self.get(exc, param).series(metric))
    }
}

/// Linear and quadratic fits and the summary of one metric over one sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrendFit {
    /// Least-squares line.
    pub linear: Fit,
    /// Least-squares parabola.
    pub quadratic: Fit,
    /// The summary.
    pub summary: Summary,
}

/// The fits of `x → y`.
pub fn trend(x: &[f64], y: &[f64]) -> TrendFit {
    TrendFit {
        linear: polyfit(x, y, 1),
        quadratic: polyfit(x, y, 2),
        summary: summary(y),
    }
}

/// A row of Table 6 (min or max) or Table 7 (range) against the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct SweptRow {
    /// The excitation.
    pub excitation: String,
    /// The metric.
    pub metric: String,
    /// The swept parameter.
    pub parameter: String,
    /// `min` or `max` (Table 6), `None` (Table 7).
    pub statistic: Option<String>,
    /// The paper's value.
    pub paper: f64,
    /// ride's.
    pub ride: f64,
}

/// Tables 6 and 7 of `sweeps` beside the paper's values.
pub fn tables_6_7(data: &PaperData, sweeps: &Sweeps) -> (Vec<SweptRow>, Vec<SweptRow>) {
    let row = |r: &super::data::PaperValue, ride: f64| SweptRow {
        excitation: r.excitation.clone(),
        metric: r.metric.clone(),
        parameter: r.parameter.clone().unwrap_or_default(),
        statistic: r.statistic.clone(),
        paper: r.value,
        ride,
    };
    let t6 = data
        .table6
        .0
        .iter()
        .map(|r| {
            let s = sweeps.summary(
                &r.excitation,
                r.parameter.as_deref().unwrap_or(""),
                &r.metric,
            );
            row(
                r,
                if r.statistic.as_deref() == Some("min") {
                    s.min
                } else {
                    s.max
                },
            )
        })
        .collect();
    let t7 = data
        .table7
        .0
        .iter()
        .map(|r| {
            let s = sweeps.summary(
                &r.excitation,
                r.parameter.as_deref().unwrap_or(""),
                &r.metric,
            );
            row(r, s.range)
        })
        .collect();
    (t6, t7)
}
