//! Levenberg–Marquardt for bounded nonlinear least squares: minimise `½‖r(x)‖²` over
//! `lo ≤ x ≤ hi`.
//!
//! Each iteration solves `(JᵀJ + μ D) δ = −Jᵀr` on the free variables (Moré's scaling: `D` the
//! largest `diag(JᵀJ)` met so far, floored at 1e-6 of its largest entry; the step at most
//! [`MAX_STEP`] in any variable), where a variable is held when it sits on a bound and the gradient pushes it
//! outwards; the step is projected onto the box, accepted when the cost falls, and `μ` follows
//! Nielsen's update (`μ·max(1/3, 1 − (2ρ − 1)³)` on success, doubling factors on failure), `ρ` the
//! ratio of the actual to the predicted reduction. It stops when the step is below
//! [`LmOptions::xtol`] relative to `1 + ‖x‖∞`, when the residuals are orthogonal to the free
//! columns of the Jacobian to [`LmOptions::gtol`], when an
//! accepted step lowers the cost by less than [`LmOptions::ftol`] of it, or after
//! [`LmOptions::max_iterations`]. The caller chooses the variables; `ride fit` hands it
//! `ln(p/p₀)`, which scales every parameter by its default and keeps it positive.
use std::fmt;

use crate::dense::{cholesky, cholesky_solve, spd_inverse};

/// Largest change of any variable in one step (the variables are scaled to order one).
pub const MAX_STEP: f64 = 1.0;

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Most iterations.
    pub max_iterations: usize,
    /// Step tolerance, relative to `1 + ‖x‖∞`.
    pub xtol: f64,
    /// Relative cost reduction below which an accepted step ends the search (0: never; such a
    /// stop leaves `x` accurate to only about `√ftol` of its scale).
    pub ftol: f64,
    /// Largest cosine `|J_kᵀr|/(‖J_k‖‖r‖)` over the free columns below which the search ends
    /// (MINPACK's `gtol`: scale-free; at a minimum with non-zero residuals it falls to rounding).
    pub gtol: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 200,
            xtol: 1e-12,
            ftol: 0.0,
            gtol: 1e-10,
        }
    }
}

/// Why the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LmStop {
    /// The step fell below the tolerance.
    Step,
    /// The residuals became orthogonal to the free columns of the Jacobian ([`LmOptions::gtol`]).
    Gradient,
    /// The predicted improvement fell below the cost's rounding, or an accepted step lowered the
    /// cost by less than [`LmOptions::ftol`] of it.
    Cost,
    /// The residuals vanished.
    ZeroResidual,
    /// No step lowered the cost even with the largest damping.
    Stalled,
    /// The iteration limit was reached.
    MaxIterations,
}

impl LmStop {
    /// True for the stops that mean a local minimum was reached.
    pub fn converged(self) -> bool {
        !matches!(self, LmStop::MaxIterations | LmStop::Stalled)
    }

    /// A sentence for a report.
    pub fn message(self) -> &'static str {
        match self {
            LmStop::Step => "converged: the step fell below the tolerance",
            LmStop::Gradient => {
                "converged: the residuals are orthogonal to the Jacobian's free columns"
            }
            LmStop::Cost => "converged: the predicted improvement is below the cost's rounding",
            LmStop::ZeroResidual => "converged: the residuals vanish",
            LmStop::Stalled => {
                "stopped: no step lowers the cost (the Jacobian may be wrong or the problem flat)"
            }
            LmStop::MaxIterations => "stopped: the iteration limit was reached before convergence",
        }
    }
}

/// Which bound a variable ends on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The lower bound.
    Lower,
    /// The upper bound.
    Upper,
}

/// The result of [`minimise`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmResult {
    /// The solution.
    pub x: Vec<f64>,
    /// `½‖r‖²` there.
    pub cost: f64,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// The Jacobian there, `m × n` row-major.
    pub jacobian: Vec<f64>,
    /// Iterations (steps tried).
    pub iterations: usize,
    /// Evaluations of the residuals.
    pub evaluations: usize,
    /// Why it stopped.
    pub stop: LmStop,
    /// Per variable: the bound it ends on, if any.
    pub at_bound: Vec<Option<Side>>,
}

/// Why [`minimise`] could not run.
#[derive(Debug, Clone, PartialEq)]
pub enum LmError<E> {
    /// The start lies outside the bounds (or a bound is NaN, or `lo > hi`).
    StartOutsideBounds {
        /// The variable.
        index: usize,
        /// Its start.
        value: f64,
        /// Its bounds.
        lo: f64,
        /// Its bounds.
        hi: f64,
    },
    /// Fewer residuals than variables.
    Underdetermined {
        /// Residuals.
        residuals: usize,
        /// Variables.
        variables: usize,
    },
    /// The residuals or the Jacobian at the start are not finite.
    NonFiniteStart,
    /// The closure failed.
    Problem(E),
}

impl<E: fmt::Display> fmt::Display for LmError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LmError::StartOutsideBounds {
                index,
                value,
                lo,
                hi,
            } => write!(
                f,
                "variable {index} starts at {value}, outside [{lo}, {hi}]"
            ),
            LmError::Underdetermined {
                residuals,
                variables,
            } => write!(
                f,
                "{residuals} residuals cannot determine {variables} variables"
            ),
            LmError::NonFiniteStart => write!(f, "the residuals at the start are not finite"),
            LmError::Problem(e) => write!(f, "{e}"),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for LmError<E> {}

fn half_norm_sq(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// Minimises `½‖r(x)‖²` over `lo ≤ x ≤ hi` from `x0`. `f(x, r, j)` writes the `m` residuals and
/// their Jacobian (`m × n`, row-major: `j[i·n + k] = ∂r_i/∂x_k`); an error it returns ends the
/// search. A trial point whose residuals are not finite is rejected like a step that raises the
/// cost.
pub fn minimise<E>(
    m: usize,
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    options: &LmOptions,
    mut f: impl FnMut(&[f64], &mut [f64], &mut [f64]) -> Result<(), E>,
) -> Result<LmResult, LmError<E>> {
    let n = x0.len();
    check_start(m, x0, lo, hi)?;
    let mut x = x0.to_vec();
    let mut r = vec![0.0; m];
    let mut j = vec![0.0; m * n];
    f(&x, &mut r, &mut j).map_err(LmError::Problem)?;
    let mut evaluations = 1;
    if !r.iter().chain(&j).all(|v| v.is_finite()) {
        return Err(LmError::NonFiniteStart);
    }
    let mut cost = half_norm_sq(&r);
    let (mut rt, mut jt) = (vec![0.0; m], vec![0.0; m * n]);
    let mut a = vec![0.0; n * n];
    let mut g = vec![0.0; n];
    let mut mu = -1.0;
    let mut scale = vec![f64::MIN_POSITIVE; n];
    let mut nu = 2.0;
    let mut stop = LmStop::MaxIterations;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        if cost == 0.0 {
            stop = LmStop::ZeroResidual;
            break;
        }
        normal_equations(m, n, &j, &r, &mut g, &mut a);
        // Free: not on a bound that the descent direction pushes against.
        let free: Vec<usize> = (0..n)
            .filter(|&k| !((x[k] <= lo[k] && g[k] > 0.0) || (x[k] >= hi[k] && g[k] < 0.0)))
            .collect();
        if gradient_cosine(&free, &g, &a, cost) <= options.gtol {
            stop = LmStop::Gradient;
            break;
        }
        update_scale(&mut scale, &a);
        if mu < 0.0 {
            mu = 1.0;
        }
        iterations += 1;
        let mut af = vec![0.0; free.len() * free.len()];
        let damping = Damping {
            a: &a,
            g: &g,
            scale: &scale,
            free: &free,
        };
        if let Some(xt) = unverifiable_gain(&damping, (&x, lo, hi), cost, &mut af) {
            f(&xt, &mut rt, &mut jt).map_err(LmError::Problem)?;
            evaluations += 1;
            let cost_t = half_norm_sq(&rt);
            if rt.iter().chain(&jt).all(|v| v.is_finite()) && cost_t <= cost * (1.0 + 1e-14) {
                x = xt;
                std::mem::swap(&mut r, &mut rt);
                std::mem::swap(&mut j, &mut jt);
                cost = cost_t;
            }
            stop = LmStop::Cost;
            break;
        }
        let Some(step) = damped_step(damping, (&x, lo, hi), (&mut mu, &mut nu), &mut af) else {
            stop = LmStop::Stalled;
            break;
        };
        let xnorm = x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let snorm = step.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let tiny = snorm <= options.xtol * (1.0 + xnorm);
        let pred = predicted_reduction(n, &a, &g, &step);
        let xt: Vec<f64> = x.iter().zip(&step).map(|(x, s)| x + s).collect();
        f(&xt, &mut rt, &mut jt).map_err(LmError::Problem)?;
        evaluations += 1;
        let finite = rt.iter().chain(&jt).all(|v| v.is_finite());
        let cost_t = if finite {
            half_norm_sq(&rt)
        } else {
            f64::INFINITY
        };
        let rho = if pred > 0.0 {
            (cost - cost_t) / pred
        } else {
            -1.0
        };
        if rho > 0.0 && cost_t < cost {
            let reduction = cost - cost_t;
            x = xt;
            std::mem::swap(&mut r, &mut rt);
            std::mem::swap(&mut j, &mut jt);
            cost = cost_t;
            mu *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
            nu = 2.0;
            if tiny {
                stop = LmStop::Step;
                break;
            }
            if reduction <= options.ftol * (cost + reduction) {
                stop = LmStop::Cost;
                break;
            }
        } else {
            if tiny {
                stop = LmStop::Step;
                break;
            }
            mu *= nu;
            nu *= 2.0;
            if mu >= 1e30 {
                stop = LmStop::Stalled;
                break;
            }
        }
    }
    let at_bound = (0..n)
        .map(|k| {
            if x[k] <= lo[k] {
                Some(Side::Lower)
            } else if x[k] >= hi[k] {
                Some(Side::Upper)
            } else {
                None
            }
        })
        .collect();
    Ok(LmResult {
        x,
        cost,
        residuals: r,
        jacobian: j,
        iterations,
        evaluations,
        stop,
        at_bound,
    })
}

/// The start must lie in its box, and there must be no fewer residuals than variables.
fn check_start<E>(m: usize, x0: &[f64], lo: &[f64], hi: &[f64]) -> Result<(), LmError<E>> {
    let n = x0.len();
    assert!(lo.len() == n && hi.len() == n, "one bound per variable");
    for i in 0..n {
        if !(lo[i] <= x0[i] && x0[i] <= hi[i]) {
            return Err(LmError::StartOutsideBounds {
                index: i,
                value: x0[i],
                lo: lo[i],
                hi: hi[i],
            });
        }
    }
    if m < n {
        return Err(LmError::Underdetermined {
            residuals: m,
            variables: n,
        });
    }
    Ok(())
}

/// The normal equations of the Gauss–Newton model: `g = Jᵀr` and `a = JᵀJ` (`n × n`, both
/// triangles written) from the `m × n` row-major `j`.
fn normal_equations(m: usize, n: usize, j: &[f64], r: &[f64], g: &mut [f64], a: &mut [f64]) {
    for k in 0..n {
        g[k] = (0..m).map(|i| j[i * n + k] * r[i]).sum();
        for l in 0..=k {
            let s: f64 = (0..m).map(|i| j[i * n + k] * j[i * n + l]).sum();
            a[k * n + l] = s;
            a[l * n + k] = s;
        }
    }
}

/// MINPACK's gradient test: the largest cosine of the angle between `r` (of half squared norm
/// `cost`) and a free column of `J`, from `g = Jᵀr` and the diagonal of `a = JᵀJ`.
fn gradient_cosine(free: &[usize], g: &[f64], a: &[f64], cost: f64) -> f64 {
    let n = g.len();
    let rnorm = (2.0 * cost).sqrt();
    free.iter()
        .map(|&k| g[k].abs() / (a[k * n + k].sqrt() * rnorm).max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max)
}

/// Moré's scaling: the largest diagonal of JᵀJ seen so far per variable, so that a variable whose
/// column shrinks keeps its damping (and one that barely acts from the start gets at least 1e-6
/// of the largest).
fn update_scale(scale: &mut [f64], a: &[f64]) {
    let n = scale.len();
    let dmax = (0..n).map(|k| a[k * n + k]).fold(0.0, f64::max);
    for k in 0..n {
        scale[k] = scale[k].max(a[k * n + k]).max(1e-6 * dmax);
    }
}

/// The Gauss–Newton step's predicted improvement `½ gᵀA⁻¹g` bounds what any step can gain; below
/// the cost's rounding (~50 ε of it) no improvement can be verified. Then the Gauss–Newton point
/// (clipped to the box), which the search takes if it does not visibly raise the cost, and stops
/// (otherwise an inconsistent fit stops where the cost no longer resolves its improvement, about
/// √ε short of the minimum, or wanders along a flat valley); `None` while the gain is verifiable.
fn unverifiable_gain(
    d: &Damping<'_>,
    (x, lo, hi): (&[f64], &[f64], &[f64]),
    cost: f64,
    af: &mut [f64],
) -> Option<Vec<f64>> {
    let (n, nf) = (x.len(), d.free.len());
    for (p, &k) in d.free.iter().enumerate() {
        for (q, &l) in d.free.iter().enumerate() {
            af[p * nf + q] = d.a[k * n + l];
        }
        af[p * nf + p] += 1e-12 * d.scale[k];
    }
    if !cholesky(nf, af) {
        return None;
    }
    let mut dx: Vec<f64> = d.free.iter().map(|&k| -d.g[k]).collect();
    cholesky_solve(nf, af, &mut dx);
    let gain: f64 = -0.5
        * d.free
            .iter()
            .zip(&dx)
            .map(|(&k, v)| d.g[k] * v)
            .sum::<f64>();
    if gain > 1e-14 * cost {
        return None;
    }
    let mut xt = x.to_vec();
    for (p, &k) in d.free.iter().enumerate() {
        xt[k] = (x[k] + dx[p]).clamp(lo[k], hi[k]);
    }
    Some(xt)
}

/// What the damped system is made of: `a = JᵀJ`, `g = Jᵀr`, Moré's per-variable `scale`, and the
/// variables `free` to move (the others are held on their bounds).
#[derive(Clone, Copy)]
struct Damping<'a> {
    a: &'a [f64],
    g: &'a [f64],
    scale: &'a [f64],
    free: &'a [usize],
}

/// The Levenberg–Marquardt step on the free variables: `(A_FF + μ·diag(scale)) d = −g_F`, its
/// largest component at most [`MAX_STEP`], clipped to the box around `x`. Raises `μ` (by `ν`, which
/// doubles) until the damped matrix factors; `None` when it still does not at μ = 1e30. `af` is
/// scratch of `|F|²`.
fn damped_step(
    d: Damping<'_>,
    (x, lo, hi): (&[f64], &[f64], &[f64]),
    (mu, nu): (&mut f64, &mut f64),
    af: &mut [f64],
) -> Option<Vec<f64>> {
    let (n, nf) = (x.len(), d.free.len());
    let mut step = vec![0.0; n];
    while *mu < 1e30 {
        for (p, &k) in d.free.iter().enumerate() {
            for (q, &l) in d.free.iter().enumerate() {
                af[p * nf + q] = d.a[k * n + l];
            }
            af[p * nf + p] += *mu * d.scale[k];
        }
        if cholesky(nf, af) {
            let mut dx: Vec<f64> = d.free.iter().map(|&k| -d.g[k]).collect();
            cholesky_solve(nf, af, &mut dx);
            // At most MAX_STEP in any variable (a factor e in ln p for ride fit).
            let big = dx.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            if big > MAX_STEP {
                dx.iter_mut().for_each(|v| *v *= MAX_STEP / big);
            }
            for (p, &k) in d.free.iter().enumerate() {
                step[k] = (x[k] + dx[p]).clamp(lo[k], hi[k]) - x[k];
            }
            return Some(step);
        }
        *mu *= *nu;
        *nu *= 2.0;
    }
    None
}

/// The reduction of the Gauss–Newton model `−(gᵀs + ½ sᵀAs)` predicted along the (projected)
/// step `s`.
fn predicted_reduction(n: usize, a: &[f64], g: &[f64], step: &[f64]) -> f64 {
    let mut pred = 0.0;
    for k in 0..n {
        let mut as_k = 0.0;
        for l in 0..n {
            as_k += a[k * n + l] * step[l];
        }
        pred -= g[k] * step[k] + 0.5 * step[k] * as_k;
    }
    pred
}

/// The covariance of a least-squares estimate: `s² (J_FᵀJ_F)⁻¹` over the free variables `F`
/// (those not on a bound), with the residual variance `s² = ‖r‖²/(m − |F|)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Covariance {
    /// The free variables, indices into the fit's variables.
    pub free: Vec<usize>,
    /// `|F| × |F|`, row-major, in [`Covariance::free`] order.
    pub matrix: Vec<f64>,
    /// The residual variance `s²`.
    pub residual_variance: f64,
    /// Degrees of freedom `m − |F|`.
    pub dof: usize,
}

impl Covariance {
    /// The standard error of free variable `p` (position in [`Covariance::free`]).
    pub fn std_error(&self, p: usize) -> f64 {
        let n = self.free.len();
        self.matrix[p * n + p].sqrt()
    }

    /// The correlation of free variables `p` and `q`.
    pub fn correlation(&self, p: usize, q: usize) -> f64 {
        let n = self.free.len();
        self.matrix[p * n + q] / (self.std_error(p) * self.std_error(q))
    }
}

/// Why a covariance is not available.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CovarianceError {
    /// As many free variables as residuals (or more): no residual variance.
    NoDegreesOfFreedom,
    /// `J_FᵀJ_F` is singular: some combination of the free variables does not change the
    /// residuals (not identifiable from these data).
    Singular,
}

impl fmt::Display for CovarianceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CovarianceError::NoDegreesOfFreedom => write!(
                f,
                "no degrees of freedom are left for the residual variance (as many points as free parameters)"
            ),
            CovarianceError::Singular => write!(
                f,
                "J^T J is singular at the optimum: the free parameters are not identifiable from these data"
            ),
        }
    }
}

impl std::error::Error for CovarianceError {}

/// The covariance of `fit`'s variables that are not on a bound ([`Covariance`]).
pub fn covariance(fit: &LmResult) -> Result<Covariance, CovarianceError> {
    let n = fit.x.len();
    let m = fit.residuals.len();
    let free: Vec<usize> = (0..n).filter(|&k| fit.at_bound[k].is_none()).collect();
    let nf = free.len();
    if m <= nf {
        return Err(CovarianceError::NoDegreesOfFreedom);
    }
    let mut a = vec![0.0; nf * nf];
    for (p, &k) in free.iter().enumerate() {
        for (q, &l) in free.iter().enumerate() {
            a[p * nf + q] = (0..m)
                .map(|i| fit.jacobian[i * n + k] * fit.jacobian[i * n + l])
                .sum();
        }
    }
    // Equilibrate before inverting, so that the condition number is that of the correlations.
    let d: Vec<f64> = (0..nf).map(|p| a[p * nf + p].sqrt()).collect();
    if d.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
        return Err(CovarianceError::Singular);
    }
    for p in 0..nf {
        for q in 0..nf {
            a[p * nf + q] /= d[p] * d[q];
        }
    }
    let inv = spd_inverse(nf, &a).ok_or(CovarianceError::Singular)?;
    let dof = m - nf;
    let s2 = 2.0 * fit.cost / dof as f64;
    let matrix = (0..nf * nf)
        .map(|i| s2 * inv[i] / (d[i / nf] * d[i % nf]))
        .collect();
    Ok(Covariance {
        free,
        matrix,
        residual_variance: s2,
        dof,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    /// Rosenbrock as least squares: r = (10 (x1 − x0²), 1 − x0), minimum (1, 1), cost 0.
    fn rosenbrock(x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), ()> {
        r[0] = 10.0 * (x[1] - x[0] * x[0]);
        r[1] = 1.0 - x[0];
        j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0, 0.0]);
        Ok(())
    }

    #[test]
    fn rosenbrock_minimum() {
        let fit = minimise(
            2,
            &[-1.2, 1.0],
            &[-INF; 2],
            &[INF; 2],
            &LmOptions::default(),
            rosenbrock,
        )
        .unwrap();
        assert!(fit.stop.converged(), "{:?}", fit.stop);
        assert!(
            (fit.x[0] - 1.0).abs() < 1e-11 && (fit.x[1] - 1.0).abs() < 1e-11,
            "{:?}",
            fit.x
        );
    }

    #[test]
    fn bound_is_active_where_the_minimum_lies_outside() {
        // Minimise over x0 <= 0.5: the constrained minimum of Rosenbrock's sum of squares on
        // x0 = 0.5 is at x1 = 0.25 (the first residual vanishes), cost ½·0.25.
        let fit = minimise(
            2,
            &[-1.2, 1.0],
            &[-INF, -INF],
            &[0.5, INF],
            &LmOptions::default(),
            rosenbrock,
        )
        .unwrap();
        assert!(fit.stop.converged());
        assert_eq!(fit.at_bound, vec![Some(Side::Upper), None], "{fit:?}");
        assert!((fit.x[1] - 0.25).abs() < 1e-12, "{:?}", fit);
        assert!((fit.cost - 0.125).abs() < 1e-14);
    }

    #[test]
    fn start_outside_and_underdetermined_are_refused() {
        let e = minimise(
            2,
            &[1.0, 0.0],
            &[2.0, -INF],
            &[INF; 2],
            &LmOptions::default(),
            rosenbrock,
        );
        assert!(matches!(
            e,
            Err(LmError::StartOutsideBounds { index: 0, .. })
        ));
        let e = minimise(
            1,
            &[1.0, 0.0],
            &[-INF; 2],
            &[INF; 2],
            &LmOptions::default(),
            |_, _, _| Ok::<(), ()>(()),
        );
        assert!(matches!(e, Err(LmError::Underdetermined { .. })));
    }

    /// Linear least squares y = a + b t: the covariance is s² (XᵀX)⁻¹ exactly (a closed form).
    #[test]
    fn covariance_of_a_straight_line() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.1, 0.9, 2.2, 2.8, 4.1];
        let f = |x: &[f64], r: &mut [f64], j: &mut [f64]| {
            for i in 0..5 {
                r[i] = x[0] + x[1] * t[i] - y[i];
                j[2 * i] = 1.0;
                j[2 * i + 1] = t[i];
            }
            Ok::<(), ()>(())
        };
        let fit = minimise(
            5,
            &[0.0, 0.0],
            &[-INF; 2],
            &[INF; 2],
            &LmOptions::default(),
            f,
        )
        .unwrap();
        // Normal equations: n = 5, Σt = 10, Σt² = 30, det = 50.
        let (sy, sty): (f64, f64) = (y.iter().sum(), t.iter().zip(&y).map(|(t, y)| t * y).sum());
        let b = (5.0 * sty - 10.0 * sy) / 50.0;
        let a = (sy - 10.0 * b) / 5.0;
        assert!(
            (fit.x[0] - a).abs() < 1e-13 && (fit.x[1] - b).abs() < 1e-13,
            "{fit:?} {a} {b}"
        );
        let rss: f64 = (0..5).map(|i| (a + b * t[i] - y[i]).powi(2)).sum();
        let s2 = rss / 3.0;
        let c = covariance(&fit).unwrap();
        assert!((c.matrix[0] - s2 * 30.0 / 50.0).abs() < 1e-14);
        assert!((c.matrix[3] - s2 * 5.0 / 50.0).abs() < 1e-14);
        assert!((c.matrix[1] + s2 * 10.0 / 50.0).abs() < 1e-14);
        assert!((c.correlation(0, 1) + 10.0 / (30.0f64 * 5.0).sqrt()).abs() < 1e-13);
    }
}
