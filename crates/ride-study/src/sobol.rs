//! Variance-based global sensitivity indices (Sobol), with a shardable design.
//!
//! **Design** (Saltelli 2010): two `N × k` matrices `A` and `B` from one Owen-scrambled Sobol
//! sequence in `2k` dimensions (`sobol_burley`, seeded; `A` takes dimensions `0..k`, `B` `k..2k`),
//! mapped through each parameter's quantile function; `AB_i` is `A` with column `i` from `B`. Row `j`
//! of the design needs `k + 2` evaluations: `A_j`, `B_j`, `AB_1,j … AB_k,j`.
//!
//! **Estimators**, with `V` the variance of the pooled `f(A)` and `f(B)` values:
//! first order `S_i = (1/N) Σ_j f(B)_j (f(AB_i)_j − f(A)_j) / V` (Saltelli 2010) and total effect
//! `S_Ti = (1/2N) Σ_j (f(A)_j − f(AB_i)_j)² / V` (Jansen 1999). Confidence intervals: percentile
//! bootstrap over rows (seeded Xoshiro256++), 95 % by default.
//!
//! **Shards**: rows `[start, end)` can be evaluated anywhere ([`SobolDesign::run`]) and the
//! [`Partial`] results merged ([`merge`]); reductions run in row order, so merged shards give
//! bit-identical indices to one run.
use std::fmt;
use std::ops::Range;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::Distribution;

/// Largest base sample count (the Sobol generator's sequence length).
pub const MAX_SAMPLES: usize = 1 << 16;

/// Why a study cannot be run or merged.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyError {
    /// A design argument out of range (the message names it).
    Design(String),
    /// Partial files that do not belong together or do not cover the design.
    Merge(String),
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StudyError::Design(m) | StudyError::Merge(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for StudyError {}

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
        if parameters.is_empty() || parameters.len() != distributions.len() {
            return Err(StudyError::Design(format!(
                "--params: {} parameters for {} distributions; give at least one parameter",
                parameters.len(),
                distributions.len()
            )));
        }
        if 2 * parameters.len() > sobol_burley::NUM_DIMENSIONS as usize {
            return Err(StudyError::Design(format!(
                "--params: {} parameters; at most {} are supported",
                parameters.len(),
                sobol_burley::NUM_DIMENSIONS / 2
            )));
        }
        if !(2..=MAX_SAMPLES).contains(&samples) {
            return Err(StudyError::Design(format!(
                "--samples {samples}: must be between 2 and {MAX_SAMPLES}"
            )));
        }
        Ok(SobolDesign {
            parameters,
            distributions,
            samples,
            seed,
        })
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
        let k = self.k();
        let unit = |dim: usize| sobol_burley::sample(row as u32, dim as u32, self.seed) as f64;
        let a: Vec<f64> = (0..k)
            .map(|i| self.distributions[i].quantile(unit(i)))
            .collect();
        let b: Vec<f64> = (0..k)
            .map(|i| self.distributions[i].quantile(unit(k + i)))
            .collect();
        let mut out = vec![a.clone(), b.clone()];
        for i in 0..k {
            let mut ab = a.clone();
            ab[i] = b[i];
            out.push(ab);
        }
        out
    }

    /// Evaluates rows `rows` of the design with `f` (parallel; results in row order). `tick` is called
    /// once per finished row (for progress bars).
    pub fn run<E: Send>(
        &self,
        rows: Range<usize>,
        metrics: Vec<String>,
        signature: String,
        f: impl Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
        tick: impl Fn() + Sync,
    ) -> Result<Partial, E> {
        let outputs: Result<Vec<Vec<f64>>, E> = rows
            .clone()
            .into_par_iter()
            .map(|row| {
                let mut all = Vec::new();
                for x in self.row_points(row) {
                    all.extend(f(&x)?);
                }
                tick();
                Ok(all)
            })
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
}

/// Rows `[i·N/count, (i+1)·N/count)` of a design of `N` rows: shard `i` (0-based) of `count`.
pub fn shard_rows(samples: usize, index: usize, count: usize) -> Range<usize> {
    (index * samples / count)..((index + 1) * samples / count)
}

/// Joins partial results of one design into a complete one.
pub fn merge(mut parts: Vec<Partial>) -> Result<Partial, StudyError> {
    if parts.is_empty() {
        return Err(StudyError::Merge("no partial files given".into()));
    }
    parts.sort_by_key(|p| p.start);
    let first = parts[0].clone();
    let mut out = Partial {
        outputs: Vec::new(),
        start: 0,
        end: 0,
        ..first.clone()
    };
    for p in parts {
        if p.design != first.design || p.metrics != first.metrics || p.signature != first.signature
        {
            return Err(StudyError::Merge(format!(
                "rows {}..{}: a different design, metric set or analysis than rows {}..{}",
                p.start, p.end, first.start, first.end
            )));
        }
        if p.start != out.end {
            return Err(StudyError::Merge(format!(
                "rows {}..{} follow rows ending at {}: shards overlap or one is missing",
                p.start, p.end, out.end
            )));
        }
        if p.outputs.len() != p.end - p.start {
            return Err(StudyError::Merge(format!(
                "rows {}..{}: {} rows of outputs",
                p.start,
                p.end,
                p.outputs.len()
            )));
        }
        out.end = p.end;
        out.outputs.extend(p.outputs);
    }
    if !out.is_complete() {
        return Err(StudyError::Merge(format!(
            "the shards cover rows 0..{} of {}: some are missing",
            out.end, out.design.samples
        )));
    }
    Ok(out)
}

/// First-order and total indices of one parameter for one metric, with confidence intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SobolIndex {
    /// `S_i`.
    pub first_order: f64,
    /// Bootstrap percentile interval of `S_i`.
    pub first_order_ci: [f64; 2],
    /// `S_Ti`.
    pub total: f64,
    /// Bootstrap percentile interval of `S_Ti`.
    pub total_ci: [f64; 2],
}

/// The values of one metric, row-major `N × (k + 2)` (`A`, `B`, `AB_1 … AB_k` per row).
fn metric_table(part: &Partial, metric: usize) -> Vec<f64> {
    let m = part.metrics.len();
    let points = part.design.k() + 2;
    part.outputs
        .iter()
        .flat_map(|row| (0..points).map(move |p| row[p * m + metric]))
        .collect()
}

fn estimate(table: &[f64], k: usize, rows: &[usize]) -> Vec<(f64, f64)> {
    let stride = k + 2;
    let n = rows.len() as f64;
    let (mut sum, mut sum2) = (0.0, 0.0);
    for &r in rows {
        for v in &table[r * stride..r * stride + 2] {
            sum += v;
            sum2 += v * v;
        }
    }
    let mean = sum / (2.0 * n);
    let var = sum2 / (2.0 * n) - mean * mean;
    let mut s1 = vec![0.0; k];
    let mut st = vec![0.0; k];
    for &r in rows {
        let row = &table[r * stride..(r + 1) * stride];
        let (fa, fb) = (row[0], row[1]);
        for i in 0..k {
            let fab = row[2 + i];
            s1[i] += fb * (fab - fa);
            st[i] += (fa - fab) * (fa - fab);
        }
    }
    (0..k)
        .map(|i| {
            if var > 0.0 {
                (s1[i] / n / var, st[i] / (2.0 * n) / var)
            } else {
                (0.0, 0.0)
            }
        })
        .collect()
}

/// Indices of every parameter for every metric (`result[metric][parameter]`) from a complete design,
/// with `bootstrap` resamples for the intervals at `confidence` (e.g. 0.95).
pub fn indices(
    part: &Partial,
    bootstrap: usize,
    confidence: f64,
) -> Result<Vec<Vec<SobolIndex>>, StudyError> {
    if !part.is_complete() {
        return Err(StudyError::Merge(format!(
            "rows {}..{} of {}: merge every shard first",
            part.start, part.end, part.design.samples
        )));
    }
    let n = part.design.samples;
    let k = part.design.k();
    let all: Vec<usize> = (0..n).collect();
    // The resampled row sets, shared by every metric.
    let mut rng =
        Xoshiro256PlusPlus::seed_from_u64(0x5eed_0000_0000_0000 ^ part.design.seed as u64);
    let resamples: Vec<Vec<usize>> = (0..bootstrap)
        .map(|_| {
            (0..n)
                .map(|_| (rng.next_u64() % n as u64) as usize)
                .collect()
        })
        .collect();
    let lo = (1.0 - confidence) / 2.0;
    let pct = |v: &mut Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        let pos = q * (v.len() - 1) as f64;
        let (i, f) = (pos.floor() as usize, pos - pos.floor());
        if i + 1 < v.len() {
            v[i] * (1.0 - f) + v[i + 1] * f
        } else {
            v[i]
        }
    };
    // Metrics and resamples in parallel; each estimate is a sequential sum, so the result does not
    // depend on the thread count.
    Ok((0..part.metrics.len())
        .into_par_iter()
        .map(|metric| {
            let table = metric_table(part, metric);
            let point = estimate(&table, k, &all);
            let boots: Vec<Vec<(f64, f64)>> = resamples
                .par_iter()
                .map(|rows| estimate(&table, k, rows))
                .collect();
            (0..k)
                .map(|i| {
                    let (mut s1, mut st): (Vec<f64>, Vec<f64>) = boots.iter().map(|b| b[i]).unzip();
                    let ci = |v: &mut Vec<f64>| {
                        if v.is_empty() {
                            [f64::NAN; 2]
                        } else {
                            [pct(v, lo), pct(v, 1.0 - lo)]
                        }
                    };
                    SobolIndex {
                        first_order: point[i].0,
                        first_order_ci: ci(&mut s1),
                        total: point[i].1,
                        total_ci: ci(&mut st),
                    }
                })
                .collect()
        })
        .collect())
}
