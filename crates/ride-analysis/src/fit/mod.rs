//! `ride fit`: model parameters fitted to a measured frequency response (apparent mass,
//! impedance, STHT, seat transmissibility, a DOF's FRF or any response), with their confidence
//! intervals and correlations.
//!
//! ## The problem
//! The fitted parameters are `u_k = ln(p_k/p_k⁰)`: scaled by their starting values (the model's)
//! and positive whatever the step. The residuals are, per target point `i` with weight `w_i`,
//! `w_i (ln|Q(f_i)| − ln|target_i|)` and, with [`FitMode::Complex`], also
//! `w_i wrap(∠Q(f_i) − ∠target_i)` in radians (the real and imaginary parts of
//! `ln(Q/target)`); `w_i` is the [`Weights`] choice times `|target_i|/std_i` when the target gives
//! `std` (the standard deviation of `ln|target|` to first order). They are minimised by the bounded
//! Levenberg–Marquardt of [`ride_optim::lm`], with the analytic Jacobian
//! `∂ ln Q/∂u_k = p_k (∂Q/∂p_k)/Q` of [`quantity`] (no finite differences).
//!
//! ## The intervals
//! At the optimum, the covariance of the free `u` (not on a bound) is `s² (JᵀJ)⁻¹` with the
//! residual variance `s² = Σr²/(m − n)` ([`ride_optim::lm::covariance`]); `std_error` is
//! `p·σ_u` (first order) and `ci95` is `p·exp(±t σ_u)`, `t` Student's 0.975 quantile with `m − n`
//! degrees of freedom: the interval is the linearised one in `ln p`, so it stays positive. The
//! correlations are those of the `u` (equal to those of `p` to first order). A parameter on a
//! bound has no interval (`null`).
use std::path::PathBuf;

use num_complex::Complex64 as C64;
use ride_model::Model;
use ride_optim::lm::{self, LmError, LmOptions};
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};

use crate::error::{AnalysisError, Result};
use crate::input::read_text;
use crate::number::{fixed, show, significant};

pub mod quantity;
pub mod target;

use quantity::Scratch;
pub use quantity::{Quantity, QuantityModel};
pub use target::TargetPoint;

/// Largest target or weights file, bytes.
pub const MAX_FILE_BYTES: usize = 64 << 20;

/// Most target points.
pub const MAX_POINTS: usize = 1_000_000;

/// Values keyed by name, in a given order (a JSON object whose keys keep it).
#[derive(Debug, Clone, PartialEq)]
pub struct ByName<T>(pub Vec<(String, T)>);

impl<T> ByName<T> {
    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl<T: Serialize> Serialize for ByName<T> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// A box on one parameter, physical units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bound {
    /// The parameter.
    pub name: String,
    /// Lowest value (`> 0`).
    pub lo: f64,
    /// Highest value (may be `inf`).
    pub hi: f64,
}

/// How the residuals are weighted (besides the target's `std`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Weights {
    /// Every point alike (relative errors of the magnitude).
    #[default]
    Uniform,
    /// `1/|target|`, normalised to a geometric mean of 1: the low values (tails, antiresonances)
    /// count more.
    InverseMagnitude,
    /// A CSV `frequency_hz,weight` on the target's frequencies.
    File(PathBuf),
    /// One weight per target point.
    Values(Vec<f64>),
}

/// What the residuals compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FitMode {
    /// Log magnitude only.
    #[default]
    Magnitude,
    /// Log magnitude and phase (the target needs `phase_deg`).
    Complex,
}

/// Where the target comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TargetSource {
    /// A CSV file (the [`target`] module).
    File(PathBuf),
    /// The points themselves.
    Points(Vec<TargetPoint>),
}

/// What `ride fit` fits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitConfig {
    /// The parameters to fit, by name.
    pub params: Vec<String>,
    /// The measured curve.
    pub target: TargetSource,
    /// The quantity ([`Quantity::parse`]'s spelling).
    pub quantity: String,
    /// Boxes on some of the parameters (default: positive, up to the parameter kind's limit).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bounds: Vec<Bound>,
    /// Weighting.
    #[serde(default)]
    pub weights: Weights,
    /// Magnitude or complex.
    #[serde(default)]
    pub fit: FitMode,
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParameter {
    /// The start (the model's value).
    pub initial: f64,
    /// The estimate.
    pub value: f64,
    /// Its standard error, first order (`null` on a bound or when not identifiable).
    pub std_error: Option<f64>,
    /// The 95 % interval (module documentation).
    pub ci95: Option<[f64; 2]>,
    /// True when the estimate lies on a bound.
    pub at_bound: bool,
}

/// The model against the target at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FittedPoint {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// `|target|`.
    pub target: f64,
    /// `|Q|` of the fitted model.
    pub model: f64,
    /// `∠target`, degrees (a complex fit only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_phase_deg: Option<f64>,
    /// `∠Q`, degrees (a complex fit only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_phase_deg: Option<f64>,
}

/// The result of `ride fit` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitReport {
    /// The quantity fitted.
    pub quantity: String,
    /// Per parameter, in the order asked.
    pub parameters: ByName<FittedParameter>,
    /// Correlations of the estimates (`null` for a parameter without an interval).
    pub correlation: ByName<ByName<Option<f64>>>,
    /// `½ Σ r²` at the optimum.
    pub cost: f64,
    /// `√(mean (ln|Q| − ln|target|)²)` over the points, unweighted.
    pub rms_log_residual: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// True at a local minimum.
    pub converged: bool,
    /// Why it stopped (and why intervals are missing, if they are).
    pub message: String,
    /// The target and the fitted model at every target frequency.
    pub fitted: Vec<FittedPoint>,
}

fn wrap_rad(x: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let y = x - two_pi * (x / two_pi).round();
    if y <= -std::f64::consts::PI {
        y + two_pi
    } else {
        y
    }
}

/// Reads the target and weights files of `config` and fits.
pub fn run(model: &Model, config: &FitConfig) -> Result<FitReport> {
    let target = match &config.target {
        TargetSource::File(path) => {
            let text = read_text("target", path, MAX_FILE_BYTES, "target CSV")?;
            target::parse_target(&crate::sanitize(&path.display().to_string()), &text)?
        }
        TargetSource::Points(p) => p.clone(),
    };
    if target.len() > MAX_POINTS {
        return Err(AnalysisError::invalid(
            "target",
            format!("{} rows", target.len()),
            format!("at most {MAX_POINTS}"),
        ));
    }
    target::check_target(&target)?;
    let weights = match &config.weights {
        Weights::Uniform => vec![1.0; target.len()],
        Weights::InverseMagnitude => {
            let ln_gm = target.iter().map(|p| p.magnitude.ln()).sum::<f64>() / target.len() as f64;
            target
                .iter()
                .map(|p| (ln_gm - p.magnitude.ln()).exp())
                .collect()
        }
        Weights::File(path) => {
            let text = read_text("weights", path, MAX_FILE_BYTES, "weights CSV")?;
            target::parse_weights(
                &crate::sanitize(&path.display().to_string()),
                &text,
                &target,
            )?
        }
        Weights::Values(v) => {
            if v.len() != target.len() || v.iter().any(|w| !(*w > 0.0 && w.is_finite())) {
                return Err(AnalysisError::invalid(
                    "weights",
                    format!("{} values", v.len()),
                    format!(
                        "give {} positive finite weights, one per target point",
                        target.len()
                    ),
                ));
            }
            v.clone()
        }
    };
    let quantity = Quantity::parse(&config.quantity)?;
    fit(
        model,
        &quantity,
        &config.params,
        &config.bounds,
        &target,
        &weights,
        config.fit,
    )
}

/// Fits `params` of `model` so that `quantity` matches `target` (checked points) with `weights`
/// (one per point; the module documentation).
pub fn fit(
    model: &Model,
    quantity: &Quantity,
    params: &[String],
    bounds: &[Bound],
    target: &[TargetPoint],
    weights: &[f64],
    mode: FitMode,
) -> Result<FitReport> {
    check_request(params, target, mode)?;
    let qm = QuantityModel::new(model, quantity, params)?;
    let p0 = qm.initial();
    let n = params.len();
    let (lo, hi) = log_box(&qm, params, &p0, bounds)?;
    let complex = mode == FitMode::Complex;
    let per = if complex { 2 } else { 1 };
    let m = per * target.len();
    let w: Vec<f64> = target
        .iter()
        .zip(weights)
        .map(|(t, w)| w * t.std.map_or(1.0, |s| t.magnitude / s))
        .collect();
    let mut s = qm.scratch();
    let mut dq = vec![C64::new(0.0, 0.0); n];
    check_regular(&qm, quantity, &p0, target, &mut dq, &mut s)?;
    let residuals = |u: &[f64], r: &mut [f64], jac: &mut [f64]| -> std::result::Result<(), ()> {
        let p: Vec<f64> = u.iter().zip(&p0).map(|(u, p0)| p0 * u.exp()).collect();
        for (i, t) in target.iter().enumerate() {
            let Some(q) = qm.evaluate(&p, t.frequency_hz, &mut dq, &mut s) else {
                r.iter_mut().for_each(|v| *v = f64::NAN);
                return Ok(());
            };
            let lq = q.ln();
            let row = per * i;
            r[row] = w[i] * (lq.re - t.magnitude.ln());
            for k in 0..n {
                let d = dq[k] / q * p[k];
                jac[row * n + k] = w[i] * d.re;
                if complex {
                    jac[(row + 1) * n + k] = w[i] * d.im;
                }
            }
            if complex {
                let ph = t.phase_deg.unwrap_or(0.0).to_radians();
                r[row + 1] = w[i] * wrap_rad(lq.im - ph);
            }
        }
        Ok(())
    };
    let u0 = vec![0.0; n];
    let result =
        lm::minimise(m, &u0, &lo, &hi, &LmOptions::default(), residuals).map_err(|e| match e {
            LmError::StartOutsideBounds { index, .. } => AnalysisError::invalid(
                "bounds",
                crate::sanitize(&params[index]),
                "exclude the start (the model's value)",
            ),
            other => AnalysisError::failed(format!("the fit could not start: {other:?}")),
        })?;
    report(&qm, quantity, params, target, &p0, &result, complex)
}

/// At least one parameter, no fewer points than parameters, and a phase at every point for a
/// complex fit.
fn check_request(params: &[String], target: &[TargetPoint], mode: FitMode) -> Result<()> {
    if params.is_empty() {
        return Err(AnalysisError::missing(
            "params",
            "name at least one parameter to fit",
        ));
    }
    if target.len() < params.len() {
        return Err(AnalysisError::invalid(
            "target",
            format!("{} points", target.len()),
            format!(
                "fewer points than the {} parameters to fit: give at least {}",
                params.len(),
                params.len()
            ),
        ));
    }
    if mode == FitMode::Complex {
        if let Some(i) = target.iter().position(|p| p.phase_deg.is_none()) {
            return Err(AnalysisError::conflict(
                "fit",
                "complex",
                format!(
                    "needs a phase_deg column in the target (row {} has none)",
                    i + 1
                ),
                "target",
                "without phase_deg",
            ));
        }
    }
    Ok(())
}

/// The search box in the fitted coordinates u = ln(p/p0): each parameter kind's range, narrowed
/// by the `bounds` given (each of a fitted parameter, positive, and containing the start `p0`).
fn log_box(
    qm: &QuantityModel,
    params: &[String],
    p0: &[f64],
    bounds: &[Bound],
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = params.len();
    let (mut lo, mut hi) = (vec![f64::NEG_INFINITY; n], vec![0.0; n]);
    for k in 0..n {
        let par =
            &qm.model().parameters()[qm.model().parameter_index(&params[k]).expect("planned")];
        if p0[k] <= 0.0 {
            return Err(AnalysisError::invalid(
                "params",
                crate::sanitize(&params[k]),
                format!(
                    "starts at {}: a fitted parameter is scaled by its start and kept positive; give it a positive value (--set {}=...)",
                    show(p0[k]),
                    params[k]
                ),
            ));
        }
        let (kmin, kmax) = par.kind.range();
        lo[k] = if kmin > 0.0 {
            (kmin / p0[k]).ln()
        } else {
            f64::NEG_INFINITY
        };
        hi[k] = (kmax / p0[k]).ln();
    }
    for b in bounds {
        let Some(k) = params.iter().position(|p| *p == b.name) else {
            return Err(AnalysisError::invalid(
                "bounds",
                crate::sanitize(&b.name),
                format!(
                    "is not fitted; the fitted parameters are {}",
                    params.join(", ")
                ),
            ));
        };
        let shown = format!("{}={},{}", crate::sanitize(&b.name), show(b.lo), show(b.hi));
        if !(b.lo > 0.0 && b.lo < b.hi) || b.lo.is_infinite() || b.hi.is_nan() {
            return Err(AnalysisError::invalid(
                "bounds",
                shown,
                "expected NAME=LO,HI with 0 < LO < HI (HI may be inf): fitted parameters stay positive",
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
        lo[k] = lo[k].max((b.lo / p0[k]).ln());
        hi[k] = hi[k].min((b.hi / p0[k]).ln());
    }
    Ok((lo, hi))
}

/// Refuses a target frequency where the model's response is singular at the start, before the
/// search.
fn check_regular(
    qm: &QuantityModel,
    quantity: &Quantity,
    p0: &[f64],
    target: &[TargetPoint],
    dq: &mut [C64],
    s: &mut Scratch,
) -> Result<()> {
    for (i, t) in target.iter().enumerate() {
        if qm.evaluate(p0, t.frequency_hz, dq, s).is_none() {
            return Err(AnalysisError::invalid(
                "target",
                format!("row {} frequency_hz = {}", i + 1, t.frequency_hz),
                format!(
                    "the model's {} is singular there (an undamped resonance or a zero of its denominator): leave that frequency out",
                    quantity.name()
                ),
            ));
        }
    }
    Ok(())
}

fn report(
    qm: &QuantityModel,
    quantity: &Quantity,
    params: &[String],
    target: &[TargetPoint],
    p0: &[f64],
    result: &lm::LmResult,
    complex: bool,
) -> Result<FitReport> {
    let n = params.len();
    let p: Vec<f64> = result
        .x
        .iter()
        .zip(p0)
        .map(|(u, p0)| p0 * u.exp())
        .collect();
    let mut message = result.stop.message().to_string();
    let cov = match lm::covariance(result) {
        Ok(c) => Some(c),
        Err(e) => {
            message.push_str(&format!("; no intervals: {e}"));
            None
        }
    };
    let t = cov
        .as_ref()
        .map(|c| ride_optim::stats::student_t_quantile(0.975, c.dof as f64));
    let free_pos = |k: usize| {
        cov.as_ref()
            .and_then(|c| c.free.iter().position(|&f| f == k))
    };
    let parameters = ByName(
        (0..n)
            .map(|k| {
                let su = free_pos(k).map(|q| cov.as_ref().expect("free").std_error(q));
                let fp = FittedParameter {
                    initial: p0[k],
                    value: p[k],
                    std_error: su.map(|s| p[k] * s),
                    ci95: su
                        .zip(t)
                        .map(|(s, t)| [p[k] * (-t * s).exp(), p[k] * (t * s).exp()]),
                    at_bound: result.at_bound[k].is_some(),
                };
                (params[k].clone(), fp)
            })
            .collect(),
    );
    let correlation = ByName(
        (0..n)
            .map(|a| {
                let row = (0..n)
                    .map(|b| {
                        let r = free_pos(a)
                            .zip(free_pos(b))
                            .map(|(qa, qb)| cov.as_ref().expect("free").correlation(qa, qb));
                        (params[b].clone(), r)
                    })
                    .collect();
                (params[a].clone(), ByName(row))
            })
            .collect(),
    );
    let mut s = qm.scratch();
    let mut dq = vec![C64::new(0.0, 0.0); n];
    let mut fitted = Vec::with_capacity(target.len());
    let mut ss = 0.0;
    for tp in target {
        let q = qm
            .evaluate(&p, tp.frequency_hz, &mut dq, &mut s)
            .ok_or_else(|| {
                AnalysisError::failed(format!(
                    "the fitted model's {} is singular at {} Hz",
                    quantity.name(),
                    tp.frequency_hz
                ))
            })?;
        ss += (q.norm().ln() - tp.magnitude.ln()).powi(2);
        fitted.push(FittedPoint {
            frequency_hz: tp.frequency_hz,
            target: tp.magnitude,
            model: q.norm(),
            target_phase_deg: if complex { tp.phase_deg } else { None },
            model_phase_deg: complex.then(|| ride_freq::response::phase_deg(q)),
        });
    }
    crate::metrics::ensure_finite("ride fit", p.iter().copied().chain([result.cost, ss]))?;
    Ok(FitReport {
        quantity: quantity.name(),
        parameters,
        correlation,
        cost: result.cost,
        rms_log_residual: (ss / target.len() as f64).sqrt(),
        iterations: result.iterations,
        converged: result.stop.converged(),
        message,
        fitted,
    })
}

impl FitReport {
    /// The human table.
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "fit of {} ({} points)", self.quantity, self.fitted.len());
        let g = |v: f64| significant(v, 6);
        let _ = writeln!(
            s,
            "{:<12} {:>10} {:>10} {:>10} {:>23}  at bound",
            "parameter", "initial", "value", "std error", "95 % interval"
        );
        for (name, p) in &self.parameters.0 {
            let ci = p
                .ci95
                .map_or("-".to_string(), |[a, b]| format!("[{}, {}]", g(a), g(b)));
            let _ = writeln!(
                s,
                "{:<12} {:>10} {:>10} {:>10} {:>23}  {}",
                name,
                g(p.initial),
                g(p.value),
                p.std_error.map_or("-".into(), g),
                ci,
                if p.at_bound { "yes" } else { "" }
            );
        }
        let names: Vec<&String> = self.correlation.0.iter().map(|(a, _)| a).collect();
        let head: Vec<String> = names
            .iter()
            .map(|n| format!("{:>6}", n.chars().take(6).collect::<String>()))
            .collect();
        let _ = writeln!(s, "correlation:\n  {:<12} {}", "", head.join(" "));
        for (a, row) in &self.correlation.0 {
            let cells: Vec<String> = row
                .0
                .iter()
                .map(|(_, r)| r.map_or("     -".into(), |r| fixed(r, 3, true)))
                .map(|c| format!("{c:>6}"))
                .collect();
            let _ = writeln!(s, "  {:<12} {}", a, cells.join(" "));
        }
        let _ = writeln!(
            s,
            "cost {}  rms log residual {}  iterations {}  {}",
            g(self.cost),
            g(self.rms_log_residual),
            self.iterations,
            self.message
        );
        s
    }
}

#[cfg(test)]
mod tests;
