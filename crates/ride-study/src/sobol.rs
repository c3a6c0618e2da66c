//! Variance-based global sensitivity indices (Sobol), with a shardable design.
//!
//! **Design** (Saltelli 2010): two `N × k` matrices `A` and `B` from one Owen-scrambled Sobol
//! sequence in `2k` dimensions (`sobol_burley`, seeded; `A` takes dimensions `0..k`, `B` `k..2k`),
//! mapped through each parameter's quantile function; `AB_i` is `A` with column `i` from `B`. Row `j`
//! of the design needs `k + 2` evaluations: `A_j`, `B_j`, `AB_1,j … AB_k,j`.
//!
//! **Estimators.** Over the `N` rows of the sample being estimated (the design, or one bootstrap
//! resample of its rows), with `y_A`, `y_B`, `y_ABi` one metric at a row's points, `μ` the mean and
//! `V` the variance (divisor `2N`) of the pooled `y_A` and `y_B`:
//!
//! - first order (Saltelli 2010, on centred outputs): `S_i = (1/N) Σ_j (y_B − μ)(y_ABi − y_A) / V`;
//! - total effect (Jansen 1999): `S_Ti = (1/2N) Σ_j (y_A − y_ABi)² / V`.
//!
//! Both are exactly invariant under `y → y + c`. Saltelli's first-order estimator is usually written
//! with `y_B` uncentred; that form is unbiased too, but its variance grows with `μ²/V` (`μ`
//! contributes `μ (1/N) Σ (y_ABi − y_A)`, zero only on average), which made the intervals of
//! metrics with a large mean useless (issue 15). A metric that is constant over the sample
//! (`V = 0`) has all indices 0. Estimates are reported as computed: a small first-order index can
//! come out negative, and `S_i ≤ S_Ti` or `Σ S_i ≤ 1` need not hold exactly.
//!
//! **Computation.** Each estimate is a function of sums over rows of per-row terms. With `m` the mean
//! of the pooled `y_A`, `y_B` over the whole design (a fixed shift, so that no sum cancels),
//! `a = y_A − m`, `b = y_B − m`, `d_i = y_ABi − y_A`, and `Σ` a sum over the sample's rows:
//! `μ' = (Σa + Σb)/2N`, `V = Σ(a² + b²)/2N − μ'²`, `S_i = (Σ b d_i − μ' Σ d_i)/(N V)`,
//! `S_Ti = Σ d_i²/(2N V)`. The `3 + 3k` terms of every row are tabulated once per metric; a bootstrap
//! resample is then `N` vector additions of table rows.
//!
//! **Confidence intervals**: percentile bootstrap over rows, 95 % by default. Resample `r` draws `N`
//! rows with replacement from a Xoshiro256++ generator seeded by (design seed, `r`); its sums run
//! over the drawn rows in ascending order, a row drawn `w` times counting `w` times. The bootstrap
//! treats the rows as independent, but they are points of a scrambled Sobol net: usually the
//! estimators vary less from seed to seed than the interval says (it is conservative), but for some
//! (function, parameter) pairs the net integrates worse than independent points and the interval is
//! too narrow (Sobol G with 8 parameters: `S_6` and `S_T7`, see `tests/coverage.rs`).
//!
//! **Determinism.** Each sum is taken in an order fixed by the data alone (rows in ascending order,
//! two interleaved partial sums, additions only); parallelism (rayon) and the SIMD level only decide
//! where a sum runs. Results are bit-identical whatever the thread count, and merged shards give
//! the same indices as one run.
//!
//! **Shards**: rows `[start, end)` can be evaluated anywhere ([`SobolDesign::run`]) and the
//! [`Partial`] results merged ([`merge`]). Partials may come from files: [`merge`] and [`indices`]
//! check every partial's shape first ([`Partial::validate`]) and refuse non-finite outputs.
use std::ops::Range;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::{Distribution, DistributionError};

mod estimator;

/// Largest base sample count (the Sobol generator's sequence length).
pub const MAX_SAMPLES: usize = 1 << 16;

/// Why a study cannot be designed, merged or estimated.
///
/// Each variant carries the offending values; the messages of the design errors name the CLI flag
/// (`--params`, `--samples`, `--levels`, `--trajectories`) they come from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// No parameter, or not one distribution per parameter.
    #[error(
        "--params: {parameters} parameters for {distributions} distributions; give at least one parameter"
    )]
    ParameterCount {
        /// Parameters given.
        parameters: usize,
        /// Distributions given.
        distributions: usize,
    },
    /// More parameters than the Sobol generator has dimension pairs.
    #[error("--params: {given} parameters; at most {max} are supported")]
    TooManyParameters {
        /// Parameters given.
        given: usize,
        /// The largest supported count.
        max: usize,
    },
    /// A base sample count outside `2..=max`.
    #[error("--samples {samples}: must be between 2 and {max}")]
    SamplesOutOfRange {
        /// The count given.
        samples: usize,
        /// [`MAX_SAMPLES`].
        max: usize,
    },
    /// A parameter's distribution is invalid (a design read from a file).
    #[error("parameter {parameter}: {source}")]
    InvalidDistribution {
        /// The parameter.
        parameter: String,
        /// What is wrong with its distribution.
        source: DistributionError,
    },
    /// Morris grid levels that are odd or below 2.
    #[error("--levels {levels}: must be an even number >= 2")]
    LevelsNotEven {
        /// The levels given.
        levels: usize,
    },
    /// Fewer than two Morris trajectories.
    #[error("--trajectories {trajectories}: must be >= 2")]
    TooFewTrajectories {
        /// The count given.
        trajectories: usize,
    },
    /// A confidence level outside `(0, 1)`.
    #[error("confidence {confidence}: must be in (0, 1)")]
    Confidence {
        /// The level given.
        confidence: f64,
    },
    /// [`merge`] of nothing.
    #[error("no partial files given")]
    NoShards,
    /// Shards of different designs, metric sets or analyses.
    #[error("rows {rows:?}: a different design, metric set or analysis than rows {other_rows:?}")]
    ShardMismatch {
        /// The rows of the shard that differs.
        rows: Range<usize>,
        /// The rows of the first shard, which it was compared with.
        other_rows: Range<usize>,
    },
    /// Shards that overlap or leave a gap.
    #[error("rows {rows:?} follow rows ending at {expected}: shards overlap or one is missing")]
    ShardGap {
        /// The rows of the shard.
        rows: Range<usize>,
        /// The row it should have started at.
        expected: usize,
    },
    /// Shards that do not reach the end of the design.
    #[error("the shards cover rows 0..{end} of {samples}: some are missing")]
    Incomplete {
        /// One past the last row covered.
        end: usize,
        /// The design's row count.
        samples: usize,
    },
    /// Indices asked of a shard.
    #[error("rows {rows:?} of {samples}: merge every shard first")]
    NotMerged {
        /// The shard's rows.
        rows: Range<usize>,
        /// The design's row count.
        samples: usize,
    },
    /// A shard whose rows are not within the design's.
    #[error("rows {rows:?}: not within the design's rows 0..{samples}")]
    RowsOutOfRange {
        /// The shard's rows.
        rows: Range<usize>,
        /// The design's row count.
        samples: usize,
    },
    /// A shard with a different number of output rows than its row range.
    #[error("rows {rows:?}: {len} rows of outputs, expected {}", rows.len())]
    RowCount {
        /// The shard's rows.
        rows: Range<usize>,
        /// Rows of outputs it holds.
        len: usize,
    },
    /// An output row of the wrong length.
    #[error(
        "row {row}: {len} output values, expected {expected} ({points} points A, B, AB_i times {metrics} metrics)"
    )]
    RowLength {
        /// The design row.
        row: usize,
        /// Values it holds.
        len: usize,
        /// Values it should hold: `points × metrics`.
        expected: usize,
        /// Points per row, `k + 2`.
        points: usize,
        /// Metrics per point.
        metrics: usize,
    },
    /// A NaN or infinite output (they are refused: no index can be estimated from them).
    #[error("row {row}, point {}, metric {metric}: {value} is not finite", point_name(*.point))]
    NonFinite {
        /// The design row.
        row: usize,
        /// The point within the row: 0 for `A`, 1 for `B`, `2 + i` for `AB_i`.
        point: usize,
        /// The metric's name.
        metric: String,
        /// The value.
        value: f64,
    },
    /// A study without output metrics.
    #[error("no output metrics")]
    NoMetrics,
    /// A metric with an empty name.
    #[error("metric {index}: empty name")]
    EmptyMetricName {
        /// Its position in the metric list.
        index: usize,
    },
    /// A metric name given twice.
    #[error("metric {name:?} appears more than once")]
    DuplicateMetric {
        /// The name.
        name: String,
    },
}

/// `A`, `B` or `AB_i` (1-based `i`, as in the formulas) for point `p` of a row.
fn point_name(p: usize) -> String {
    match p {
        0 => "A".into(),
        1 => "B".into(),
        p => format!("AB_{}", p - 1),
    }
}

/// A Saltelli design over named parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolDesign {
    /// Parameter names, in column order.
    pub parameters: Vec<String>,
    /// Their distributions.
    pub distributions: Vec<Distribution>,
    /// Base sample count `N`.
    pub samples: usize,
    /// Scrambling seed.
    pub seed: u32,
}

impl SobolDesign {
    /// Validates a design.
    pub fn new(
        parameters: Vec<String>,
        distributions: Vec<Distribution>,
        samples: usize,
        seed: u32,
    ) -> Result<Self, StudyError> {
        let design = SobolDesign {
            parameters,
            distributions,
            samples,
            seed,
        };
        design.validate()?;
        Ok(design)
    }

    /// Checks what [`SobolDesign::new`] checks, for a design read from a file: at least one
    /// parameter, one valid distribution each, at most `NUM_DIMENSIONS / 2` of them, `2 ≤ N ≤`
    /// [`MAX_SAMPLES`].
    pub fn validate(&self) -> Result<(), StudyError> {
        let k = self.parameters.len();
        if k == 0 || k != self.distributions.len() {
            return Err(StudyError::ParameterCount {
                parameters: k,
                distributions: self.distributions.len(),
            });
        }
        let max = sobol_burley::NUM_DIMENSIONS as usize / 2;
        if k > max {
            return Err(StudyError::TooManyParameters { given: k, max });
        }
        if !(2..=MAX_SAMPLES).contains(&self.samples) {
            return Err(StudyError::SamplesOutOfRange {
                samples: self.samples,
                max: MAX_SAMPLES,
            });
        }
        for (name, d) in self.parameters.iter().zip(&self.distributions) {
            d.validated()
                .map_err(|source| StudyError::InvalidDistribution {
                    parameter: name.clone(),
                    source,
                })?;
        }
        Ok(())
    }

    /// Number of parameters `k`.
    pub fn k(&self) -> usize {
        self.parameters.len()
    }

    /// Total model evaluations `N (k + 2)`.
    pub fn evaluations(&self) -> usize {
        self.samples * (self.k() + 2)
    }

    /// The `k + 2` points of row `row`: `A`, `B`, then `AB_i` for each parameter.
    pub fn row_points(&self, row: usize) -> Vec<Vec<f64>> {
        let mut flat = Vec::new();
        self.row_points_into(row, &mut flat);
        flat.chunks_exact(self.k()).map(<[f64]>::to_vec).collect()
    }

    /// [`SobolDesign::row_points`] one after another into `out` (cleared first, `(k + 2) k`
    /// values), into a buffer reused from row to row.
    pub fn row_points_into(&self, row: usize, out: &mut Vec<f64>) {
        let k = self.k();
        let unit = |dim: usize| sobol_burley::sample(row as u32, dim as u32, self.seed) as f64;
        out.clear();
        out.extend((0..k).map(|i| self.distributions[i].quantile(unit(i))));
        out.extend((0..k).map(|i| self.distributions[i].quantile(unit(k + i))));
        for i in 0..k {
            out.extend_from_within(..k);
            out[(2 + i) * k + i] = out[k + i];
        }
    }

    /// Evaluates rows `rows` of the design with `f` (parallel; results in row order). `tick` is called
    /// once per finished row (for progress bars). The outputs are not checked here: [`merge`] and
    /// [`indices`] refuse rows of the wrong length and non-finite values.
    pub fn run<E: Send>(
        &self,
        rows: Range<usize>,
        metrics: Vec<String>,
        signature: String,
        f: impl Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
        tick: impl Fn() + Sync,
    ) -> Result<Partial, E> {
        self.run_with(rows, metrics, signature, || (), |_, x| f(x), tick)
    }

    /// As [`SobolDesign::run`], with a state made by `init` once per rayon job (and reused by
    /// every row that job evaluates) handed to `f`: scratch buffers of a model evaluation. `f`
    /// must not let the state change its results (rows are shared between threads in no fixed
    /// way), so that they do not depend on the thread count.
    pub fn run_with<S, E: Send>(
        &self,
        rows: Range<usize>,
        metrics: Vec<String>,
        signature: String,
        init: impl Fn() -> S + Sync + Send,
        f: impl Fn(&mut S, &[f64]) -> Result<Vec<f64>, E> + Sync + Send,
        tick: impl Fn() + Sync,
    ) -> Result<Partial, E> {
        let append = |s: &mut S, x: &[f64], out: &mut Vec<f64>| {
            out.extend(f(s, x)?);
            Ok(())
        };
        self.run_into(rows, metrics, signature, init, append, tick)
    }

    /// As [`SobolDesign::run_with`], with `f` appending a point's metrics to the row's outputs
    /// (no vector per evaluation; the points of a row are made in a buffer of the job's).
    pub fn run_into<S, E: Send>(
        &self,
        rows: Range<usize>,
        metrics: Vec<String>,
        signature: String,
        init: impl Fn() -> S + Sync + Send,
        f: impl Fn(&mut S, &[f64], &mut Vec<f64>) -> Result<(), E> + Sync + Send,
        tick: impl Fn() + Sync,
    ) -> Result<Partial, E> {
        let (k, width) = (self.k(), (self.k() + 2) * metrics.len());
        let outputs: Result<Vec<Vec<f64>>, E> = rows
            .clone()
            .into_par_iter()
            .map_init(
                || (init(), Vec::new()),
                |(state, points), row| {
                    self.row_points_into(row, points);
                    let mut all = Vec::with_capacity(width);
                    for x in points.chunks_exact(k) {
                        f(state, x, &mut all)?;
                    }
                    tick();
                    Ok(all)
                },
            )
            .collect();
        Ok(Partial {
            design: self.clone(),
            metrics,
            signature,
            start: rows.start,
            end: rows.end,
            outputs: outputs?,
        })
    }
}

/// Evaluations of rows `[start, end)` of a design: one vector per row of `(k + 2) × metrics` values
/// (point-major).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Partial {
    /// The design.
    pub design: SobolDesign,
    /// Output metric names.
    pub metrics: Vec<String>,
    /// What was evaluated (analysis and its flags), so that only like shards merge.
    pub signature: String,
    /// First row.
    pub start: usize,
    /// One past the last row.
    pub end: usize,
    /// Per row, the metrics of `A`, `B`, `AB_1 … AB_k`.
    pub outputs: Vec<Vec<f64>>,
}

impl Partial {
    /// True when the rows cover the whole design.
    pub fn is_complete(&self) -> bool {
        self.start == 0
            && self.end == self.design.samples
            && self.outputs.len() == self.design.samples
    }

    /// Checks the shape of a partial that may come from a file, so that nothing downstream indexes
    /// out of bounds: a valid design ([`SobolDesign::validate`]); at least one metric, with non-empty,
    /// unique names; `start ≤ end ≤ N`; one output row per design row, each of exactly
    /// `(k + 2) × metrics` values, all finite.
    pub fn validate(&self) -> Result<(), StudyError> {
        self.design.validate()?;
        if self.metrics.is_empty() {
            return Err(StudyError::NoMetrics);
        }
        for (index, name) in self.metrics.iter().enumerate() {
            if name.is_empty() {
                return Err(StudyError::EmptyMetricName { index });
            }
            if self.metrics[..index].contains(name) {
                return Err(StudyError::DuplicateMetric { name: name.clone() });
            }
        }
        let rows = self.start..self.end;
        if self.start > self.end || self.end > self.design.samples {
            return Err(StudyError::RowsOutOfRange {
                rows,
                samples: self.design.samples,
            });
        }
        if self.outputs.len() != rows.len() {
            return Err(StudyError::RowCount {
                rows,
                len: self.outputs.len(),
            });
        }
        let (points, metrics) = (self.design.k() + 2, self.metrics.len());
        for (row, values) in rows.zip(&self.outputs) {
            if values.len() != points * metrics {
                return Err(StudyError::RowLength {
                    row,
                    len: values.len(),
                    expected: points * metrics,
                    points,
                    metrics,
                });
            }
            if let Some(at) = values.iter().position(|v| !v.is_finite()) {
                return Err(StudyError::NonFinite {
                    row,
                    point: at / metrics,
                    metric: self.metrics[at % metrics].clone(),
                    value: values[at],
                });
            }
        }
        Ok(())
    }
}

/// Rows `[i·N/count, (i+1)·N/count)` of a design of `N` rows: shard `i` (0-based) of `count`.
pub fn shard_rows(samples: usize, index: usize, count: usize) -> Range<usize> {
    (index * samples / count)..((index + 1) * samples / count)
}

/// Joins partial results of one design into a complete one. Every partial is validated first
/// ([`Partial::validate`]); they must share design, metrics and signature and tile `0..N` without
/// gaps or overlaps (in any order).
pub fn merge(mut parts: Vec<Partial>) -> Result<Partial, StudyError> {
    if parts.is_empty() {
        return Err(StudyError::NoShards);
    }
    parts.sort_by_key(|p| p.start);
    for p in &parts {
        p.validate()?;
    }
    let first = &parts[0];
    let first_rows = first.start..first.end;
    let mut out = Partial {
        design: first.design.clone(),
        metrics: first.metrics.clone(),
        signature: first.signature.clone(),
        start: 0,
        end: 0,
        outputs: Vec::with_capacity(first.design.samples),
    };
    for p in parts {
        if p.design != out.design || p.metrics != out.metrics || p.signature != out.signature {
            return Err(StudyError::ShardMismatch {
                rows: p.start..p.end,
                other_rows: first_rows,
            });
        }
        if p.start != out.end {
            return Err(StudyError::ShardGap {
                rows: p.start..p.end,
                expected: out.end,
            });
        }
        out.end = p.end;
        out.outputs.extend(p.outputs);
    }
    if !out.is_complete() {
        return Err(StudyError::Incomplete {
            end: out.end,
            samples: out.design.samples,
        });
    }
    Ok(out)
}

/// First-order and total indices of one parameter for one metric, with confidence intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SobolIndex {
    /// `S_i`, as estimated: not clipped, so a small index can be negative.
    pub first_order: f64,
    /// Bootstrap percentile interval of `S_i`.
    pub first_order_ci: [f64; 2],
    /// `S_Ti`.
    pub total: f64,
    /// Bootstrap percentile interval of `S_Ti`.
    pub total_ci: [f64; 2],
}

/// Indices of every parameter for every metric (`result[metric][parameter]`) from a complete design,
/// with `bootstrap` resamples for the intervals at `confidence` (e.g. 0.95; with no resample the
/// intervals are NaN). The partial is validated first ([`Partial::validate`]).
pub fn indices(
    part: &Partial,
    bootstrap: usize,
    confidence: f64,
) -> Result<Vec<Vec<SobolIndex>>, StudyError> {
    part.validate()?;
    if !part.is_complete() {
        return Err(StudyError::NotMerged {
            rows: part.start..part.end,
            samples: part.design.samples,
        });
    }
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(StudyError::Confidence { confidence });
    }
    Ok(estimator::indices(part, bootstrap, confidence))
}
