//! Sobol indices of every metric of a study: a Saltelli design over a [`ParameterSpace`], run
//! whole or as a shard (`i/N`) into a [`PartialFile`], merged, and reduced to indices with
//! bootstrap intervals ([`SobolReport`]).
use ride_study::sobol::{indices, merge, shard_rows, Partial, SobolDesign, SobolIndex};
use ride_study::Distribution;
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};

use super::space::ParameterSpace;
use super::Study;
use std::fmt::Write as _;

use crate::error::{AnalysisError, Result};
use crate::number::CsvWriter;

/// Most bootstrap resamples.
pub const MAX_BOOTSTRAP: usize = 100_000;

/// The format tag of a partial file.
pub const PARTIAL_FORMAT: &str = "ride-sobol-partial-1";

/// Confidence level of the intervals.
pub const CONFIDENCE: f64 = 0.95;

/// Shard `index` (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `i/N` (1-based `i`).
    pub fn parse(text: &str) -> Result<Self> {
        let bad =
            || AnalysisError::invalid("shard", text, "expected i/N with 1 <= i <= N, e.g. 3/8");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (i, n): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if i == 0 || i > n {
            return Err(bad());
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }
}

/// What `ride sobol` computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SobolConfig {
    /// The parameters and their distributions.
    pub space: ParameterSpace,
    /// Base samples `N` (the design evaluates `N (k + 2)` models).
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Seed of the scrambled Sobol sequence.
    #[serde(default = "default_seed")]
    pub seed: u32,
    /// Bootstrap resamples of the intervals.
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    /// Evaluate only this shard.
    #[serde(default)]
    pub shard: Option<Shard>,
}

fn default_samples() -> usize {
    1024
}
fn default_seed() -> u32 {
    1
}
fn default_bootstrap() -> usize {
    200
}

/// What a shard writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartialFile {
    /// [`PARTIAL_FORMAT`].
    pub format: String,
    /// Bootstrap resamples the indices will use.
    pub bootstrap: usize,
    /// The evaluated rows.
    pub partial: Partial,
}

/// The design of `config` for `study` and the rows to evaluate.
pub fn design(
    study: &Study,
    config: &SobolConfig,
) -> Result<(SobolDesign, std::ops::Range<usize>)> {
    let (names, dists) = config.space.resolve(study.base())?;
    let design = SobolDesign::new(names, dists, config.samples, config.seed)?;
    if config.bootstrap > MAX_BOOTSTRAP {
        return Err(AnalysisError::invalid(
            "bootstrap",
            config.bootstrap.to_string(),
            format!("at most {MAX_BOOTSTRAP}"),
        ));
    }
    let rows = match config.shard {
        Some(s) => {
            if s.count > design.samples {
                return Err(AnalysisError::conflict(
                    "shard",
                    format!("{}/{}", s.index + 1, s.count),
                    "more shards than samples",
                    "samples",
                    design.samples.to_string(),
                ));
            }
            shard_rows(design.samples, s.index, s.count)
        }
        None => 0..design.samples,
    };
    Ok((design, rows))
}

/// Evaluates the design's rows of `config` over `study` (parallel; `tick` after every row).
pub fn run(study: &Study, config: &SobolConfig, tick: &(dyn Fn() + Sync)) -> Result<Partial> {
    let (design, rows) = design(study, config)?;
    let ev = study.evaluator(&design.parameters, "params")?;
    design
        .run_into(
            rows,
            ev.names(),
            study.signature()?,
            || ev.scratch(),
            |s, x, out| ev.eval_into(s, x, out),
            tick,
        )
        .map_err(|e| AnalysisError::failed(format!("sobol evaluation: {e}")))
}

/// Reads partial files (`(name, text)`, name for messages) into one complete partial and the
/// bootstrap count they agree on.
pub fn merge_partials(files: &[(String, String)]) -> Result<(Partial, usize)> {
    let mut parts = Vec::new();
    let mut bootstrap = None;
    for (name, text) in files {
        let f: PartialFile = serde_json::from_str(text).map_err(|e| {
            AnalysisError::invalid(
                "partial",
                name.clone(),
                format!("not a ride sobol partial file: {e}"),
            )
        })?;
        if f.format != PARTIAL_FORMAT {
            return Err(AnalysisError::invalid(
                "partial",
                name.clone(),
                format!("format {:?}, expected {PARTIAL_FORMAT}", f.format),
            ));
        }
        if *bootstrap.get_or_insert(f.bootstrap) != f.bootstrap {
            return Err(AnalysisError::invalid(
                "partial",
                name.clone(),
                format!("--bootstrap {} differs from the other shards", f.bootstrap),
            ));
        }
        parts.push(f.partial);
    }
    let whole = merge(parts).map_err(|e| AnalysisError::failed(format!("ride merge: {e}")))?;
    Ok((whole, bootstrap.unwrap_or(0)))
}

/// The indices of every parameter for one metric, keyed by parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricIndices {
    /// Parameter names.
    pub parameters: Vec<String>,
    /// Their indices.
    pub indices: Vec<SobolIndex>,
}

impl Serialize for MetricIndices {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.parameters.len()))?;
        for (p, x) in self.parameters.iter().zip(&self.indices) {
            m.serialize_entry(
                p,
                &serde_json::json!({"first_order": x.first_order, "first_order_ci": x.first_order_ci, "total": x.total, "total_ci": x.total_ci}),
            )?;
        }
        m.end()
    }
}

/// Per metric, keyed by metric name.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs(pub Vec<(String, MetricIndices)>);

impl Serialize for Outputs {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// The result of `ride sobol` / `ride merge` (their JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolReport {
    /// Model evaluations of the design.
    pub evaluations: usize,
    /// Base samples.
    pub samples: usize,
    /// Scrambling seed.
    pub seed: u32,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// Confidence level of the intervals.
    pub confidence: f64,
    /// Parameters.
    pub parameters: Vec<String>,
    /// Their distributions.
    pub distributions: Vec<Distribution>,
    /// The estimators.
    pub estimators: &'static str,
    /// What was evaluated (the partial's signature, parsed back into JSON).
    pub analysis: serde_json::Value,
    /// Indices per metric and parameter.
    pub outputs: Outputs,
}

/// The indices of a complete design with `bootstrap` resamples.
pub fn report(part: &Partial, bootstrap: usize) -> Result<SobolReport> {
    let idx = indices(part, bootstrap, CONFIDENCE)?;
    let names = &part.design.parameters;
    Ok(SobolReport {
        evaluations: part.design.evaluations(),
        samples: part.design.samples,
        seed: part.design.seed,
        bootstrap,
        confidence: CONFIDENCE,
        parameters: names.clone(),
        distributions: part.design.distributions.clone(),
        estimators: "Saltelli 2010 (first order, outputs centred by the mean of f(A) and f(B)), Jansen 1999 (total); Owen-scrambled Sobol design",
        analysis: serde_json::from_str(&part.signature)
            .unwrap_or_else(|_| serde_json::Value::String(part.signature.clone())),
        outputs: Outputs(
            part.metrics
                .iter()
                .zip(idx)
                .map(|(m, indices)| {
                    (
                        m.clone(),
                        MetricIndices {
                            parameters: names.clone(),
                            indices,
                        },
                    )
                })
                .collect(),
        ),
    })
}

impl SobolReport {
    /// The CSV: one row per metric and parameter.
    pub fn csv(&self) -> String {
        csv(&self.outputs)
    }

    /// The human table ([`table`]) with the design's sizes in its heading.
    pub fn table(&self) -> String {
        let mut t = format!(
            "Sobol indices: {} parameters, N = {} base samples ({} evaluations), {} % bootstrap \
             intervals ({} resamples)\n\n",
            self.parameters.len(),
            self.samples,
            self.evaluations,
            self.confidence * 100.0,
            self.bootstrap
        );
        t.push_str(&table(&self.outputs));
        t
    }
}

/// An index with its interval as the tables print it: `0.730 [0.696, 0.763]`, three decimals,
/// negative values with their sign (never clipped).
pub fn with_interval(value: f64, ci: [f64; 2]) -> String {
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.3}")
        } else {
            "–".to_string()
        }
    };
    format!("{} [{}, {}]", f(value), f(ci[0]), f(ci[1]))
}

/// The note under a table of indices when some estimates are negative (empty otherwise).
pub fn negative_note(negative: usize) -> String {
    if negative == 0 {
        return String::new();
    }
    format!(
        "note: {negative} estimate(s) are negative and are printed as estimated, not clipped to 0: \
         an index near 0 is estimated with sampling error, and an interval that contains 0 says \
         the index cannot be told from 0 at this N\n"
    )
}

/// Sobol indices as a table: per metric, every parameter's first-order and total index with its
/// bootstrap interval; a note when some estimates are negative.
pub fn table(outputs: &Outputs) -> String {
    let mut t = String::new();
    let mut negative = 0;
    for (metric, m) in &outputs.0 {
        let width = m
            .parameters
            .iter()
            .map(String::len)
            .max()
            .unwrap_or(0)
            .max(9);
        let _ = writeln!(
            t,
            "{metric}\n  {:<width$}  {:<28}  total S_Ti [interval]",
            "parameter", "first order S_i [interval]"
        );
        for (p, x) in m.parameters.iter().zip(&m.indices) {
            negative += usize::from(x.first_order < 0.0) + usize::from(x.total < 0.0);
            let _ = writeln!(
                t,
                "  {p:<width$}  {:<28}  {}",
                with_interval(x.first_order, x.first_order_ci),
                with_interval(x.total, x.total_ci)
            );
        }
        t.push('\n');
    }
    t.push_str(&negative_note(negative));
    t
}

/// Sobol indices as CSV: `metric,parameter,first_order,first_order_ci_low,…,total_ci_high`.
pub fn csv(outputs: &Outputs) -> String {
    let mut csv = CsvWriter::string();
    let put = |w: std::io::Result<()>| w.expect("writing CSV into memory");
    put(csv.text_row([
        "metric",
        "parameter",
        "first_order",
        "first_order_ci_low",
        "first_order_ci_high",
        "total",
        "total_ci_low",
        "total_ci_high",
    ]));
    for (metric, m) in &outputs.0 {
        for (p, x) in m.parameters.iter().zip(&m.indices) {
            put(csv.text(metric));
            put(csv.text(p));
            put(csv.number_row(&[
                x.first_order,
                x.first_order_ci[0],
                x.first_order_ci[1],
                x.total,
                x.total_ci[0],
                x.total_ci[1],
            ]));
        }
    }
    csv.finish_string()
}
