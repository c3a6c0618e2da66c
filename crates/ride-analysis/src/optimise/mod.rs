//! `ride optimise`: the parameters that minimise a spectral metric (or a response's RMS) under
//! bounds and constraints on other metrics, from analytic gradients; and the trade-off curve of
//! the objective against one constraint metric (`--pareto`).
//!
//! ## The problem as solved
//! Variables `u_k = ln(p_k/p_k⁰)` (scaled by the model's values, positive) in the box of the
//! bounds (default `[p⁰/10, 10 p⁰]`); objective `f/f(p⁰)`; constraints `m_i/limit_i − 1 ≤ 0`.
//! [`ride_optim::auglag`] minimises it (augmented Lagrangian over projected BFGS) with the
//! gradients of [`metric::Source`] (`∂/∂u = p ∂/∂p`), from the model's values and from `starts`
//! Sobol points in the box ([`ride_optim::starts`]); the best feasible result is reported.
//!
//! ## What is reported
//! `multiplier` is the constraint's Lagrange multiplier `μ ≥ 0` in the problem's own units
//! (objective units per metric unit: `λ_scaled·f(p⁰)/limit`): raising the limit by `δ` lowers the
//! optimum by `μ δ` to first order (`∂f*/∂limit = −μ`), zero for an inactive
//! constraint; `kkt_residual` is [`ride_optim::auglag::kkt_residual`] of the scaled problem
//! (dimensionless: relative objective, `ln p`); `active` means a positive multiplier or the
//! constraint within 1e-6 of its limit.
use ride_model::Model;
use ride_optim::auglag::{self, AlOptions, AlResult, Evaluation};
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::fit::{Bound, ByName};
use crate::gradient::GradientConfig;
use crate::number::{fixed, show, significant};
use crate::plot::{Axis, Plot, Series};

pub mod metric;

/// Largest scaled violation `metric/limit − 1` of a constraint counted as met.
const FEASIBLE: f64 = 1e-6;

pub use metric::{Metric, Source};

/// Most starts.
pub const MAX_STARTS: usize = 1024;

/// Most Pareto points.
pub const MAX_PARETO_POINTS: usize = 1000;

/// KKT residual the search aims at.
pub const KKT_TOLERANCE: f64 = 1e-8;

/// `METRIC <= VALUE`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    /// The metric's name.
    pub metric: String,
    /// Its upper limit, in its unit (positive).
    pub limit: f64,
}

/// What `ride optimise` solves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimiseConfig {
    /// The parameters to vary.
    pub params: Vec<String>,
    /// Their boxes (default `[p⁰/10, 10 p⁰]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bounds: Vec<Bound>,
    /// The metric to minimise.
    pub objective: String,
    /// Upper limits on other metrics.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<Constraint>,
    /// The spectral analysis (road, speed, band, weighting, responses).
    #[serde(default)]
    pub analysis: GradientConfig,
    /// Sobol starts besides the model's values.
    #[serde(default)]
    pub starts: usize,
    /// The Sobol sequence's seed.
    #[serde(default)]
    pub seed: u32,
}

/// The objective's values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectiveReport {
    /// Its name.
    pub metric: String,
    /// At the model's values.
    pub initial: f64,
    /// At the optimum.
    pub value: f64,
}

/// A constraint at the optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    /// Its name.
    pub metric: String,
    /// The limit.
    pub limit: f64,
    /// The metric at the optimum.
    pub value: f64,
    /// True when it binds.
    pub active: bool,
    /// True when the metric is within its limit (to 1e-6 relative); false when no start found a
    /// point of the box that meets it (the least violation found is reported).
    pub satisfied: bool,
    /// `μ = −∂f*/∂limit` (module documentation).
    pub multiplier: f64,
}

/// A parameter at the optimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParameterReport {
    /// The model's value.
    pub initial: f64,
    /// The optimum.
    pub value: f64,
    /// True on a bound.
    pub at_bound: bool,
}

/// The result of `ride optimise` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimiseReport {
    /// The objective.
    pub objective: ObjectiveReport,
    /// The constraints.
    pub constraints: Vec<ConstraintReport>,
    /// The parameters.
    pub parameters: ByName<ParameterReport>,
    /// KKT residual at the optimum (module documentation).
    pub kkt_residual: f64,
    /// BFGS iterations over all starts.
    pub iterations: usize,
    /// Metric evaluations over all starts.
    pub evaluations: usize,
    /// True when the best start met the KKT tolerance.
    pub converged: bool,
}

/// A planned problem: the source, the metrics, the box.
pub struct Problem {
    source: Source,
    params: Vec<String>,
    p0: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    objective: (String, Metric),
    constraints: Vec<(Constraint, Metric)>,
    f0: f64,
}

impl Problem {
    /// Validates `config` on `model` and plans the evaluations.
    pub fn new(model: &Model, config: &OptimiseConfig) -> Result<Self> {
        if config.params.is_empty() {
            return Err(AnalysisError::missing(
                "params",
                "name at least one parameter to vary",
            ));
        }
        if config.starts > MAX_STARTS {
            return Err(AnalysisError::invalid(
                "starts",
                config.starts.to_string(),
                format!("at most {MAX_STARTS}"),
            ));
        }
        if config.params.len() > ride_optim::starts::MAX_DIMENSIONS {
            return Err(AnalysisError::invalid(
                "params",
                format!("{} parameters", config.params.len()),
                format!("at most {}", ride_optim::starts::MAX_DIMENSIONS),
            ));
        }
        let mut analysis = config.analysis.clone();
        let objective = metric::resolve(
            model,
            &mut analysis,
            "objective",
            std::slice::from_ref(&config.objective),
        )?[0];
        let names: Vec<String> = config
            .constraints
            .iter()
            .map(|c| c.metric.clone())
            .collect();
        let cm = metric::resolve(model, &mut analysis, "constraints", &names)?;
        for c in &config.constraints {
            if !(c.limit > 0.0 && c.limit.is_finite()) {
                return Err(AnalysisError::invalid(
                    "constraints",
                    format!("{}<={}", crate::sanitize(&c.metric), show(c.limit)),
                    "expected METRIC<=VALUE with a positive finite VALUE",
                ));
            }
        }
        let mut source = Source::new(model, &analysis, &config.params)?;
        let p0: Vec<f64> = config
            .params
            .iter()
            .map(|p| model.get(p).expect("resolved"))
            .collect();
        let n = p0.len();
        let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..n {
            if p0[k] <= 0.0 {
                return Err(AnalysisError::invalid(
                    "params",
                    crate::sanitize(&config.params[k]),
                    format!("is {}: a varied parameter is scaled by its value and kept positive; give it a positive value (--set)", show(p0[k])),
                ));
            }
            lo[k] = -std::f64::consts::LN_10;
            hi[k] = std::f64::consts::LN_10;
        }
        let params = config.params.clone();
        for b in &config.bounds {
            let Some(k) = params.iter().position(|p| *p == b.name) else {
                return Err(AnalysisError::invalid(
                    "bounds",
                    crate::sanitize(&b.name),
                    format!(
                        "is not varied; the varied parameters are {}",
                        params.join(", ")
                    ),
                ));
            };
            let shown = format!("{}={},{}", crate::sanitize(&b.name), show(b.lo), show(b.hi));
            if !(b.lo > 0.0 && b.lo < b.hi && b.hi.is_finite()) {
                return Err(AnalysisError::invalid(
                    "bounds",
                    shown,
                    "expected NAME=LO,HI with 0 < LO < HI < inf (the starts fill the box)",
                ));
            }
            if !(b.lo <= p0[k] && p0[k] <= b.hi) {
                return Err(AnalysisError::invalid(
                    "bounds",
                    shown,
                    format!(
                        "excludes the start {} = {}: the bounds must contain the model's value",
                        b.name,
                        show(p0[k])
                    ),
                ));
            }
            let (kmin, kmax) = model.parameters()
                [model.parameter_index(&b.name).expect("resolved")]
            .kind
            .range();
            if b.lo < kmin || b.hi > kmax {
                return Err(AnalysisError::invalid(
                    "bounds",
                    shown,
                    format!(
                        "outside the parameter's allowed range [{}, {}]",
                        show(kmin),
                        show(kmax)
                    ),
                ));
            }
            lo[k] = (b.lo / p0[k]).ln();
            hi[k] = (b.hi / p0[k]).ln();
        }
        let all: Vec<Metric> = std::iter::once(objective)
            .chain(cm.iter().copied())
            .collect();
        let (v, _) = source.evaluate(&p0, &all)?;
        if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
            let name = if i == 0 {
                &config.objective
            } else {
                &config.constraints[i - 1].metric
            };
            return Err(AnalysisError::invalid(
                if i == 0 { "objective" } else { "constraints" },
                crate::sanitize(name),
                format!("is {} at the model's values: an objective or constraint must be positive and finite", v[i]),
            ));
        }
        Ok(Problem {
            source,
            p0,
            lo,
            hi,
            objective: (config.objective.clone(), objective),
            constraints: config.constraints.iter().cloned().zip(cm).collect(),
            f0: v[0],
            params,
        })
    }

    fn metrics(&self) -> Vec<Metric> {
        std::iter::once(self.objective.1)
            .chain(self.constraints.iter().map(|c| c.1))
            .collect()
    }

    /// The scaled problem at `u`.
    fn evaluate(&mut self, u: &[f64]) -> Result<Evaluation> {
        let p: Vec<f64> = u.iter().zip(&self.p0).map(|(u, p0)| p0 * u.exp()).collect();
        let metrics = self.metrics();
        let (v, d) = self.source.evaluate(&p, &metrics)?;
        let scaled = |i: usize| -> (f64, Vec<f64>) {
            let s = if i == 0 {
                self.f0
            } else {
                self.constraints[i - 1].0.limit
            };
            (
                v[i] / s,
                d[i].iter().zip(&p).map(|(d, p)| d * p / s).collect(),
            )
        };
        let (f, grad) = scaled(0);
        let (mut g, mut g_grad) = (Vec::new(), Vec::new());
        for i in 1..metrics.len() {
            let (gi, dg) = scaled(i);
            g.push(gi - 1.0);
            g_grad.push(dg);
        }
        Ok(Evaluation { f, grad, g, g_grad })
    }

    /// Solves from `u0` (scaled variables).
    fn solve_from(&mut self, u0: &[f64]) -> Result<AlResult> {
        let (lo, hi) = (self.lo.clone(), self.hi.clone());
        let options = AlOptions {
            tol: KKT_TOLERANCE,
            ..AlOptions::default()
        };
        auglag::minimise(u0, &lo, &hi, &options, |u| self.evaluate(u)).map_err(|e| match e {
            auglag::AlError::Problem(e) => e,
            other => AnalysisError::failed(format!("the optimisation could not start: {other:?}")),
        })
    }

    /// The best of the model's values and `starts` Sobol points (the best feasible, then the
    /// least infeasible).
    pub fn solve(&mut self, starts: usize, seed: u32) -> Result<OptimiseReport> {
        let mut points = vec![vec![0.0; self.p0.len()]];
        points.extend(ride_optim::starts::sobol_points(
            starts, &self.lo, &self.hi, seed,
        ));
        self.solve_points(&points)
    }

    fn solve_points(&mut self, points: &[Vec<f64>]) -> Result<OptimiseReport> {
        let mut best: Option<AlResult> = None;
        let (mut iterations, mut evaluations) = (0, 0);
        let violation = |r: &AlResult| r.at.g.iter().fold(0.0f64, |s, g| s.max(*g));
        let feasible = |v: f64| v <= FEASIBLE;
        for u0 in points {
            let r = self.solve_from(u0)?;
            iterations += r.iterations;
            evaluations += r.evaluations;
            let better = match &best {
                None => true,
                Some(b) => {
                    let (vr, vb) = (violation(&r), violation(b));
                    match (feasible(vr), feasible(vb)) {
                        (true, false) => true,
                        (false, true) => false,
                        (true, true) => r.at.f < b.at.f - 1e-12 * b.at.f.abs(),
                        (false, false) => vr < vb,
                    }
                }
            };
            if better {
                best = Some(r);
            }
        }
        let r = best.expect("at least one start");
        Ok(self.report(&r, iterations, evaluations))
    }

    fn report(&self, r: &AlResult, iterations: usize, evaluations: usize) -> OptimiseReport {
        let p: Vec<f64> =
            r.x.iter()
                .zip(&self.p0)
                .map(|(u, p0)| p0 * u.exp())
                .collect();
        OptimiseReport {
            objective: ObjectiveReport {
                metric: self.objective.0.clone(),
                initial: self.f0,
                value: r.at.f * self.f0,
            },
            constraints: self
                .constraints
                .iter()
                .enumerate()
                .map(|(i, (c, _))| ConstraintReport {
                    metric: c.metric.clone(),
                    limit: c.limit,
                    value: (r.at.g[i] + 1.0) * c.limit,
                    active: r.multipliers[i] > 0.0 || r.at.g[i].abs() <= 1e-6,
                    satisfied: r.at.g[i] <= FEASIBLE,
                    multiplier: r.multipliers[i] * self.f0 / c.limit,
                })
                .collect(),
            parameters: ByName(
                (0..p.len())
                    .map(|k| {
                        (
                            self.params[k].clone(),
                            ParameterReport {
                                initial: self.p0[k],
                                value: p[k],
                                at_bound: r.x[k] <= self.lo[k] || r.x[k] >= self.hi[k],
                            },
                        )
                    })
                    .collect(),
            ),
            kkt_residual: r.kkt_residual,
            iterations,
            evaluations,
            converged: r.converged,
        }
    }
}

/// Solves `config` on `model`.
pub fn run(model: &Model, config: &OptimiseConfig) -> Result<OptimiseReport> {
    Problem::new(model, config)?.solve(config.starts, config.seed)
}

/// One point of a trade-off curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoPoint {
    /// The limit on the traded metric.
    pub limit: f64,
    /// The optimum there.
    pub report: OptimiseReport,
}

/// The trade-off curve: the objective minimised with the traded metric `≤ limit`, for `points`
/// limits evenly spaced from the traded metric's own minimum to its value at the objective's
/// (unconstrained by it) optimum; the other constraints hold throughout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pareto {
    /// The traded metric.
    pub metric: String,
    /// The objective.
    pub objective: String,
    /// The points, limits ascending.
    pub points: Vec<ParetoPoint>,
}

/// Traces the trade-off of `config`'s objective against `metric` (see [`Pareto`]).
pub fn pareto(
    model: &Model,
    config: &OptimiseConfig,
    metric: &str,
    points: usize,
) -> Result<Pareto> {
    if !(2..=MAX_PARETO_POINTS).contains(&points) {
        return Err(AnalysisError::invalid(
            "points",
            points.to_string(),
            format!("must be between 2 and {MAX_PARETO_POINTS}"),
        ));
    }
    if metric == config.objective {
        return Err(AnalysisError::conflict(
            "pareto",
            crate::sanitize(metric),
            "trade the objective against another metric",
            "objective",
            crate::sanitize(&config.objective),
        ));
    }
    let free = Problem::new(model, config)?.solve(config.starts, config.seed)?;
    let alone = OptimiseConfig {
        objective: metric.to_string(),
        ..config.clone()
    };
    let least = Problem::new(model, &alone)?.solve(config.starts, config.seed)?;
    // The traded metric at the free optimum.
    let mut probe = config.clone();
    probe.constraints.push(Constraint {
        metric: metric.to_string(),
        limit: 1.0,
    });
    let mut at_free = Problem::new(model, &probe)?;
    let u: Vec<f64> = free
        .parameters
        .0
        .iter()
        .zip(&at_free.p0)
        .map(|((_, p), p0)| (p.value / p0).ln())
        .collect();
    let e = at_free.evaluate(&u)?;
    let hi = e.g[e.g.len() - 1] + 1.0;
    let lo = least.objective.value;
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        return Err(AnalysisError::failed(format!(
            "no trade-off: {metric} is as low ({}) at the objective's optimum as it can be ({})",
            show(hi),
            show(lo)
        )));
    }
    let mut out = Vec::with_capacity(points);
    let mut start_u: Vec<f64> = vec![0.0; config.params.len()];
    for i in 0..points {
        let limit = lo + (hi - lo) * i as f64 / (points - 1) as f64;
        let mut c = config.clone();
        c.constraints.push(Constraint {
            metric: metric.to_string(),
            limit: if i == 0 { lo * (1.0 + 1e-9) } else { limit },
        });
        let mut problem = Problem::new(model, &c)?;
        let u0: Vec<f64> = start_u
            .iter()
            .zip(problem.lo.iter().zip(&problem.hi))
            .map(|(u, (l, h))| u.clamp(*l, *h))
            .collect();
        let report = problem.solve_points(&[vec![0.0; u0.len()], u0])?;
        start_u = report
            .parameters
            .0
            .iter()
            .zip(&problem.p0)
            .map(|((_, p), p0)| (p.value / p0).ln())
            .collect();
        out.push(ParetoPoint { limit, report });
    }
    Ok(Pareto {
        metric: metric.to_string(),
        objective: config.objective.clone(),
        points: out,
    })
}

impl Pareto {
    /// The CSV: `limit,<metric>,<objective>,<param>...,kkt_residual,converged` (numbers as
    /// [`crate::number::Num`] writes them, through the `csv` crate).
    pub fn csv(&self) -> String {
        let mut csv = crate::number::CsvWriter::string();
        let put = |w: std::io::Result<()>| w.expect("writing CSV into memory");
        let mut header = vec![
            "limit".to_string(),
            self.metric.to_string(),
            self.objective.to_string(),
        ];
        if let Some(p) = self.points.first() {
            header.extend(p.report.parameters.0.iter().map(|(n, _)| n.clone()));
        }
        header.extend(["kkt_residual".to_string(), "converged".to_string()]);
        put(csv.text_row(&header));
        for p in &self.points {
            let traded = p.report.constraints.last().map_or(f64::NAN, |c| c.value);
            put(csv.numbers(&[p.limit, traded, p.report.objective.value]));
            for (_, v) in &p.report.parameters.0 {
                put(csv.number(v.value));
            }
            put(csv.number(p.report.kkt_residual));
            put(csv.text(p.report.converged.to_string()));
            put(csv.end_row());
        }
        csv.finish_string()
    }

    /// The objective against the traded metric, as SVG.
    pub fn svg(&self) -> String {
        let x: Vec<f64> = self
            .points
            .iter()
            .map(|p| p.report.constraints.last().map_or(f64::NAN, |c| c.value))
            .collect();
        let y: Vec<f64> = self
            .points
            .iter()
            .map(|p| p.report.objective.value)
            .collect();
        Plot {
            title: format!(
                "Trade-off: minimum {} against {}",
                self.objective, self.metric
            ),
            x: Axis::new(&self.metric, false),
            y: Axis::new(&self.objective, false),
            series: vec![Series::line("optimum", &x, &y)],
        }
        .to_svg()
    }
}

impl OptimiseReport {
    /// The human table: six significant digits (the JSON keeps every digit).
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let g = |v: f64| significant(v, 6);
        let mut s = String::new();
        let change = if self.objective.initial != 0.0 {
            format!(
                " ({} %)",
                fixed(
                    100.0 * (self.objective.value / self.objective.initial - 1.0),
                    2,
                    true
                )
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "minimise {}: {} -> {}{change}",
            self.objective.metric,
            g(self.objective.initial),
            g(self.objective.value)
        );
        for c in &self.constraints {
            let state = match (c.satisfied, c.active) {
                (false, _) => format!(
                    "VIOLATED by {} %",
                    fixed(100.0 * (c.value / c.limit - 1.0), 2, false)
                ),
                (true, true) => "active".to_string(),
                (true, false) => "inactive".to_string(),
            };
            let _ = writeln!(
                s,
                "  subject to {} <= {}: {}  {state}  multiplier {}",
                c.metric,
                g(c.limit),
                g(c.value),
                g(c.multiplier)
            );
        }
        if self.constraints.iter().any(|c| !c.satisfied) {
            let _ = writeln!(
                s,
                "  no start found a point of the box meeting every constraint: the least violation \
                 found is shown (widen --bounds or relax the limit)"
            );
        }
        let _ = writeln!(
            s,
            "{:<12} {:>10} {:>10}  at bound",
            "parameter", "initial", "value"
        );
        for (n, p) in &self.parameters.0 {
            let _ = writeln!(
                s,
                "{:<12} {:>10} {:>10}  {}",
                n,
                g(p.initial),
                g(p.value),
                if p.at_bound { "yes" } else { "" }
            );
        }
        let _ = writeln!(
            s,
            "kkt residual {}  iterations {}  evaluations {}  {}",
            g(self.kkt_residual),
            self.iterations,
            self.evaluations,
            if self.converged {
                "converged"
            } else {
                "NOT converged"
            }
        );
        s
    }
}

#[cfg(test)]
mod tests;
