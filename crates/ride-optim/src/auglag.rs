//! Minimise `f(x)` subject to `g_i(x) ≤ 0` and `lo ≤ x ≤ hi`, by an augmented Lagrangian.
//!
//! ## Method
//! The Powell–Hestenes–Rockafellar augmented Lagrangian of the inequality constraints,
//! `φ(x) = f(x) + Σ_i (max(0, λ_i + ρ g_i(x))² − λ_i²)/(2ρ)`, is minimised over the box for fixed
//! multipliers `λ` and penalty `ρ` by a projected BFGS method ([`minimise_box`]), warm-started
//! from the previous subproblem's Hessian approximation. Then `λ_i ← max(0, λ_i + ρ g_i)`, or
//! the first-order (least-squares) estimate from `∇f` and the `∇g_i` of the constraints near
//! their limits on the variables no bound holds, whichever gives the smaller KKT residual; and
//! `ρ` grows tenfold when the constraint violation did not shrink to a quarter and still exceeds
//! the tolerance (the penalty's curvature `Δρ ∇g ∇gᵀ` added to the warm start). The subproblem
//! tolerance tightens with the outer iterations. Once the KKT residual is below 0.1, each
//! subproblem is followed by equality-constrained quasi-Newton (SQP) steps on the active set
//! (kept while each halves the KKT residual): the multiplier iteration converges
//! linearly at a rate set by `ρ` (a factor of about 8 per subproblem with `ρ = 10` on the quarter
//! car), Newton's step on the active constraints quadratically.
//!
//! The least-squares estimate is what lets a search end whose subproblems are limited by
//! rounding: near a tolerance of 1e-8 the decrease of `φ` a step buys is below `φ`'s last digit,
//! the update `λ + ρ g` is only as good as the subproblem's solution, and growing `ρ` on a point
//! that no longer moves only worsens it (issue 19: a seat optimum with the travel limit and a
//! bound active at once ended there with `λ = 0`, `ρ = 10¹²` and a KKT residual of 0.15).
//!
//! ## The KKT residual
//! Of the result, with the final multipliers: the largest of the projected stationarity
//! `‖x − P(x − ∇_x L)‖∞` (`∇_x L = ∇f + Σ λ_i ∇g_i`, `P` the projection onto the box, which
//! accounts for the bounds' multipliers), the violation `max(0, max_i g_i)` and the
//! complementarity `max_i |λ_i g_i|`. It is in the units of the problem as given: scale `f` and
//! the `g_i` to order one (`ride optimise` divides the objective by its value at the start and
//! writes each constraint as `metric/limit − 1`).
use std::fmt;

use crate::dense;

/// `f`, `∇f`, the constraints `g` and their gradients at a point.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `f(x)`.
    pub f: f64,
    /// `∇f(x)`.
    pub grad: Vec<f64>,
    /// `g_i(x)`, feasible when `≤ 0`.
    pub g: Vec<f64>,
    /// `∇g_i(x)` per constraint.
    pub g_grad: Vec<Vec<f64>>,
}

/// Tolerances and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlOptions {
    /// KKT residual at which the search ends.
    pub tol: f64,
    /// Most outer (multiplier) iterations.
    pub max_outer: usize,
    /// Most BFGS iterations per subproblem.
    pub max_inner: usize,
}

impl Default for AlOptions {
    fn default() -> Self {
        AlOptions {
            tol: 1e-9,
            max_outer: 40,
            max_inner: 500,
        }
    }
}

/// The result of [`minimise`].
#[derive(Debug, Clone, PartialEq)]
pub struct AlResult {
    /// The solution.
    pub x: Vec<f64>,
    /// Everything at the solution.
    pub at: Evaluation,
    /// Lagrange multipliers of the constraints (`≥ 0`; zero for an inactive one).
    pub multipliers: Vec<f64>,
    /// The KKT residual (module documentation).
    pub kkt_residual: f64,
    /// BFGS iterations over all subproblems.
    pub iterations: usize,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// True when the KKT residual reached [`AlOptions::tol`].
    pub converged: bool,
}

/// Why [`minimise`] could not run.
#[derive(Debug, Clone, PartialEq)]
pub enum AlError<E> {
    /// The start lies outside the box (or a bound is NaN, or `lo > hi`).
    StartOutsideBounds {
        /// The variable.
        index: usize,
        /// Its start.
        value: f64,
    },
    /// A value or gradient at the start is not finite.
    NonFiniteStart,
    /// The closure failed.
    Problem(E),
}

impl<E: fmt::Display> fmt::Display for AlError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AlError::StartOutsideBounds { index, value } => {
                write!(f, "variable {index} starts at {value}, outside its bounds")
            }
            AlError::NonFiniteStart => {
                write!(
                    f,
                    "the objective or a constraint at the start is not finite"
                )
            }
            AlError::Problem(e) => write!(f, "{e}"),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for AlError<E> {}

fn finite(e: &Evaluation) -> bool {
    e.f.is_finite()
        && e.grad.iter().all(|v| v.is_finite())
        && e.g.iter().all(|v| v.is_finite())
        && e.g_grad.iter().flatten().all(|v| v.is_finite())
}

fn project(x: &mut [f64], lo: &[f64], hi: &[f64]) {
    for k in 0..x.len() {
        x[k] = x[k].clamp(lo[k], hi[k]);
    }
}

/// `‖x − P(x − d)‖∞`.
fn projected_norm(x: &[f64], d: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    (0..x.len())
        .map(|k| (x[k] - (x[k] - d[k]).clamp(lo[k], hi[k])).abs())
        .fold(0.0, f64::max)
}

/// `∇_x L = ∇f + Σ λ_i ∇g_i`.
fn lagrangian_gradient(e: &Evaluation, lambda: &[f64]) -> Vec<f64> {
    let mut d = e.grad.clone();
    for (l, gg) in lambda.iter().zip(&e.g_grad) {
        for (dk, gk) in d.iter_mut().zip(gg) {
            *dk += l * gk;
        }
    }
    d
}

/// The KKT residual of `x` with multipliers `lambda` (module documentation).
pub fn kkt_residual(x: &[f64], e: &Evaluation, lambda: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    let stat = projected_norm(x, &lagrangian_gradient(e, lambda), lo, hi);
    let feas = e.g.iter().fold(0.0f64, |s, g| s.max(*g));
    let comp =
        e.g.iter()
            .zip(lambda)
            .fold(0.0f64, |s, (g, l)| s.max((g * l).abs()));
    stat.max(feas).max(comp)
}

/// The result of [`minimise_box`].
#[derive(Debug, Clone, PartialEq)]
pub struct BoxResult {
    /// The solution.
    pub x: Vec<f64>,
    /// `φ` there.
    pub value: f64,
    /// `∇φ` there.
    pub grad: Vec<f64>,
    /// The quasi-Newton approximation `B` of `∇²φ` there (row-major `n × n`): the warm start of
    /// a next search on a nearby function.
    pub hessian: Vec<f64>,
    /// Iterations.
    pub iterations: usize,
    /// True when the projected gradient reached the tolerance.
    pub converged: bool,
}

/// Relative change of `φ` below which its rounding may hide a decrease: there the line search
/// judges a step by the slopes (the approximate Wolfe conditions).
const ROUNDING: f64 = 1e-12;

/// A point the box search evaluated: `φ`, `∇φ` and what the caller keeps of the evaluation.
struct Point<T> {
    x: Vec<f64>,
    v: f64,
    g: Vec<f64>,
    payload: T,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

fn identity(n: usize, scale: f64) -> Vec<f64> {
    let mut h = vec![0.0; n * n];
    for k in 0..n {
        h[k * n + k] = scale;
    }
    h
}

/// The variables a bound holds: on it, with the descent direction `−d` pointing out of the box.
fn held(x: &[f64], d: &[f64], lo: &[f64], hi: &[f64]) -> Vec<bool> {
    (0..x.len())
        .map(|k| (x[k] <= lo[k] && d[k] > 0.0) || (x[k] >= hi[k] && d[k] < 0.0))
        .collect()
}

/// The quasi-Newton step on the free variables, `B_FF d_F = −g_F` (the reduced Hessian, not the
/// free block of its inverse: the two differ when a held variable is coupled to a free one), zero
/// on the held ones; `None` when `B_FF` is not positive definite.
fn newton_direction(b: &[f64], g: &[f64], held: &[bool]) -> Option<Vec<f64>> {
    let n = g.len();
    let free: Vec<usize> = (0..n).filter(|&k| !held[k]).collect();
    let m = free.len();
    let mut a: Vec<f64> = free
        .iter()
        .flat_map(|&k| free.iter().map(move |&l| b[k * n + l]))
        .collect();
    if !dense::cholesky(m, &mut a) {
        return None;
    }
    let mut r: Vec<f64> = free.iter().map(|&k| -g[k]).collect();
    dense::cholesky_solve(m, &a, &mut r);
    let mut d = vec![0.0; n];
    for (i, &k) in free.iter().enumerate() {
        d[k] = r[i];
    }
    Some(d)
}

/// `B ← B − B s sᵀ B/(sᵀ B s) + y yᵀ/(yᵀ s)`, when the curvature `sᵀy` is positive.
fn bfgs_update(b: &mut [f64], s: &[f64], y: &[f64]) {
    let n = s.len();
    let sy = dot(s, y);
    let bs: Vec<f64> = (0..n).map(|k| dot(&b[k * n..(k + 1) * n], s)).collect();
    let sbs = dot(s, &bs);
    if sy > 1e-12 * (dot(s, s) * dot(y, y)).sqrt() && sbs > 0.0 {
        for k in 0..n {
            for l in 0..n {
                b[k * n + l] += y[k] * y[l] / sy - bs[k] * bs[l] / sbs;
            }
        }
    }
}

/// Backtracking along the projected path `P(x + α d)`, `α = 1, ½, …`: the first trial with
/// Armijo's decrease `φ(x_t) ≤ φ(x) + 10⁻⁴ ∇φᵀs` (`s = x_t − x`), or, where the decrease is below
/// what the rounding of `φ` resolves, with the approximate Wolfe conditions of Hager and Zhang
/// (2005): `φ(x_t) ≤ φ(x) + ε|φ(x)|` and `0.9 ∇φ(x)ᵀs ≤ ∇φ(x_t)ᵀs ≤ (1 − 2·10⁻⁴)|∇φ(x)ᵀs|`.
/// Without the second test a search that asks for a projected gradient near `√ε_f` of `φ`'s
/// scale stalls on rounding.
#[allow(clippy::type_complexity)]
fn line_search<T, E>(
    at: &Point<T>,
    d: &[f64],
    lo: &[f64],
    hi: &[f64],
    phi: &mut impl FnMut(&[f64]) -> Result<(f64, Vec<f64>, T), E>,
) -> Result<Option<Point<T>>, E> {
    let mut alpha = 1.0;
    for _ in 0..60 {
        let mut xt: Vec<f64> = at.x.iter().zip(d).map(|(x, d)| x + alpha * d).collect();
        project(&mut xt, lo, hi);
        if xt == at.x {
            break;
        }
        let s: Vec<f64> = xt.iter().zip(&at.x).map(|(a, b)| a - b).collect();
        let slope = dot(&at.g, &s);
        let (vt, gt, payload) = phi(&xt)?;
        if vt.is_finite() {
            let armijo = vt <= at.v + 1e-4 * slope;
            let wolfe = vt <= at.v + ROUNDING * at.v.abs() && {
                let st = dot(&gt, &s);
                0.9 * slope <= st && st <= -(1.0 - 2e-4) * slope
            };
            if armijo || wolfe {
                return Ok(Some(Point {
                    x: xt,
                    v: vt,
                    g: gt,
                    payload,
                }));
            }
        }
        alpha *= 0.5;
    }
    Ok(None)
}

/// Minimises a smooth `φ` over the box by projected BFGS: the quasi-Newton step of the reduced
/// Hessian on the variables not held at a bound (held: on a bound with the gradient pointing
/// out), a projected backtracking search (Armijo, or the approximate Wolfe conditions where `φ`'s
/// rounding hides the decrease), the BFGS update of the Hessian approximation when the curvature
/// `sᵀy` is positive, and a restart from the identity when the step is not one of descent or the
/// search fails. `phi(x)` returns `(φ, ∇φ)`. It stops when `‖x − P(x − ∇φ)‖∞ ≤ tol`, or when no
/// step of the line search lowers `φ` (then `converged` says whether the tolerance was met).
pub fn minimise_box<E>(
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    tol: f64,
    max_iterations: usize,
    mut phi: impl FnMut(&[f64]) -> Result<(f64, Vec<f64>), E>,
) -> Result<BoxResult, E> {
    let search = BoxSearch {
        lo,
        hi,
        tol,
        max_iterations,
    };
    Ok(search.run(x0, None, |x| phi(x).map(|(v, g)| (v, g, ())))?.0)
}

/// The box, tolerance and iteration limit of one projected BFGS search.
struct BoxSearch<'a> {
    lo: &'a [f64],
    hi: &'a [f64],
    tol: f64,
    max_iterations: usize,
}

impl BoxSearch<'_> {
    /// [`minimise_box`] from `x0` with the Hessian approximation `hessian` (the identity when
    /// `None`), returning also the payload `phi` gave at the solution.
    fn run<T, E>(
        &self,
        x0: &[f64],
        hessian: Option<Vec<f64>>,
        mut phi: impl FnMut(&[f64]) -> Result<(f64, Vec<f64>, T), E>,
    ) -> Result<(BoxResult, T), E> {
        let (lo, hi) = (self.lo, self.hi);
        let n = x0.len();
        let mut x = x0.to_vec();
        project(&mut x, lo, hi);
        let (v, g, payload) = phi(&x)?;
        let mut at = Point { x, v, g, payload };
        let (mut b, mut fresh) = match hessian {
            Some(b) if b.len() == n * n => (b, false),
            _ => (identity(n, 1.0), true),
        };
        let mut iterations = 0;
        let mut converged = false;
        while iterations < self.max_iterations {
            if projected_norm(&at.x, &at.g, lo, hi) <= self.tol {
                converged = true;
                break;
            }
            iterations += 1;
            let held = held(&at.x, &at.g, lo, hi);
            let d = match newton_direction(&b, &at.g, &held).filter(|d| dot(d, &at.g) < 0.0) {
                Some(d) => d,
                None => {
                    b = identity(n, 1.0);
                    fresh = true;
                    (0..n)
                        .map(|k| if held[k] { 0.0 } else { -at.g[k] })
                        .collect()
                }
            };
            // A first step of at most 1 in any variable (the problem is scaled to order one).
            let dmax = d.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let d: Vec<f64> = if fresh && dmax > 1.0 {
                d.iter().map(|v| v / dmax).collect()
            } else {
                d
            };
            let Some(next) = line_search(&at, &d, lo, hi, &mut phi)? else {
                if !fresh {
                    // Retry once along the steepest descent.
                    b = identity(n, 1.0);
                    fresh = true;
                    continue;
                }
                converged = projected_norm(&at.x, &at.g, lo, hi) <= self.tol;
                break;
            };
            let s: Vec<f64> = next.x.iter().zip(&at.x).map(|(a, b)| a - b).collect();
            let y: Vec<f64> = next.g.iter().zip(&at.g).map(|(a, b)| a - b).collect();
            let sy = dot(&s, &y);
            if fresh && sy > 1e-12 * (dot(&s, &s) * dot(&y, &y)).sqrt() {
                b = identity(n, dot(&y, &y) / sy);
                fresh = false;
            }
            bfgs_update(&mut b, &s, &y);
            at = next;
        }
        let result = BoxResult {
            x: at.x,
            value: at.v,
            grad: at.g,
            hessian: b,
            iterations,
            converged,
        };
        Ok((result, at.payload))
    }
}

/// `φ` of the augmented Lagrangian and its gradient from an evaluation (module documentation).
fn augmented(e: &Evaluation, lambda: &[f64], rho: f64) -> (f64, Vec<f64>) {
    let mut v = e.f;
    let mut d = e.grad.clone();
    for (i, l) in lambda.iter().enumerate() {
        let t = (l + rho * e.g[i]).max(0.0);
        v += (t * t - l * l) / (2.0 * rho);
        for (dk, gk) in d.iter_mut().zip(&e.g_grad[i]) {
            *dk += t * gk;
        }
    }
    (v, d)
}

/// The first-order multiplier estimate: the `λ ≥ 0`, zero off `active`, that minimise
/// `‖(∇f + Σ λ_i ∇g_i)_F‖₂` over the free variables `F` (those a bound does not hold under
/// `∇_x L` of `lambda`), by the normal equations, dropping the most negative multiplier until
/// none is; `None` when the normal equations are singular. Where the augmented Lagrangian's own
/// update `max(0, λ + ρ g)` is only as good as the subproblem's solution (rounding-limited near
/// the tolerance), this one is as good as the point.
fn least_squares_multipliers(
    x: &[f64],
    e: &Evaluation,
    lambda: &[f64],
    lo: &[f64],
    hi: &[f64],
    active: &[bool],
) -> Option<Vec<f64>> {
    let holds = held(x, &lagrangian_gradient(e, lambda), lo, hi);
    let free: Vec<usize> = (0..x.len()).filter(|&k| !holds[k]).collect();
    let mut set: Vec<usize> = (0..lambda.len()).filter(|&i| active[i]).collect();
    loop {
        let m = set.len();
        let mut a = vec![0.0; m * m];
        let mut r = vec![0.0; m];
        for (p, &i) in set.iter().enumerate() {
            for (q, &j) in set.iter().enumerate() {
                a[p * m + q] = free.iter().map(|&k| e.g_grad[i][k] * e.g_grad[j][k]).sum();
            }
            r[p] = -free
                .iter()
                .map(|&k| e.g_grad[i][k] * e.grad[k])
                .sum::<f64>();
        }
        if !dense::cholesky(m, &mut a) {
            return None;
        }
        dense::cholesky_solve(m, &a, &mut r);
        let worst = (0..m)
            .filter(|&p| r[p] < 0.0)
            .min_by(|&p, &q| r[p].total_cmp(&r[q]));
        if let Some(p) = worst {
            set.remove(p);
            continue;
        }
        let mut out = vec![0.0; lambda.len()];
        for (p, &i) in set.iter().enumerate() {
            out[i] = r[p];
        }
        return Some(out);
    }
}

/// The constraints the multiplier estimates and the active-set step treat as active: a positive
/// multiplier, or within `near` of the limit (or beyond it).
fn active_set(e: &Evaluation, lambda: &[f64], near: f64) -> Vec<bool> {
    (0..lambda.len())
        .map(|i| lambda[i] > 0.0 || e.g[i] > -near)
        .collect()
}

/// The equality-constrained quasi-Newton (SQP) step on the active set: with `F` the variables no
/// bound holds under `∇_x L` of `lambda` and `A` the `active` constraints,
/// `[B_FF J_AFᵀ; J_AF 0] [d_F; μ] = [−∇f_F; −g_A]`, zero on the held variables. `B` may carry the
/// penalty's curvature `ρ J_Aᵀ J_A` too: on `J_AF d = −g_A` it adds a constant, so `d` is the
/// same. `None` when the system is singular.
fn active_set_step(
    x: &[f64],
    e: &Evaluation,
    b: &[f64],
    lambda: &[f64],
    bounds: (&[f64], &[f64]),
    active: &[bool],
) -> Option<Vec<f64>> {
    let n = x.len();
    let holds = held(x, &lagrangian_gradient(e, lambda), bounds.0, bounds.1);
    let free: Vec<usize> = (0..n).filter(|&k| !holds[k]).collect();
    let act: Vec<usize> = (0..lambda.len()).filter(|&i| active[i]).collect();
    let (nf, m) = (free.len(), free.len() + act.len());
    let mut a = vec![0.0; m * m];
    let mut r = vec![0.0; m];
    for (p, &k) in free.iter().enumerate() {
        for (q, &l) in free.iter().enumerate() {
            a[p * m + q] = b[k * n + l];
        }
        for (q, &i) in act.iter().enumerate() {
            a[p * m + nf + q] = e.g_grad[i][k];
            a[(nf + q) * m + p] = e.g_grad[i][k];
        }
        r[p] = -e.grad[k];
    }
    for (q, &i) in act.iter().enumerate() {
        r[nf + q] = -e.g[i];
    }
    if nf == 0 || !dense::lu_solve(m, &mut a, &mut r) {
        return None;
    }
    let mut d = vec![0.0; n];
    for (p, &k) in free.iter().enumerate() {
        d[k] = r[p];
    }
    Some(d)
}

/// KKT residual below which the active-set step is tried.
const POLISH_BELOW: f64 = 0.1;
/// Largest active-set step (scaled variables).
const POLISH_STEP: f64 = 0.5;
/// Most active-set steps after one subproblem.
const POLISH_STEPS: usize = 8;

/// The point, its evaluation, multipliers and KKT residual, as the outer iteration carries them.
struct Iterate {
    x: Vec<f64>,
    at: Evaluation,
    lambda: Vec<f64>,
    kkt: f64,
}

/// The multipliers after a subproblem and their KKT residual: the augmented Lagrangian's update
/// `max(0, λ + ρ g)`, or the least-squares estimate when its KKT residual is smaller.
fn next_multipliers(
    x: &[f64],
    at: &Evaluation,
    lambda: &[f64],
    rho: f64,
    bounds: (&[f64], &[f64]),
    tol: f64,
) -> (Vec<f64>, f64) {
    let (lo, hi) = bounds;
    let updated: Vec<f64> = (0..lambda.len())
        .map(|i| (lambda[i] + rho * at.g[i]).max(0.0))
        .collect();
    let kkt = kkt_residual(x, at, &updated, lo, hi);
    let active = active_set(at, &updated, tol.sqrt());
    if let Some(estimate) = least_squares_multipliers(x, at, &updated, lo, hi, &active) {
        let k = kkt_residual(x, at, &estimate, lo, hi);
        if k < kkt {
            return (estimate, k);
        }
    }
    (updated, kkt)
}

/// `B += Δρ Σ ∇g_i ∇g_iᵀ` over the constraints the penalty `rho` acts on (`λ_i + ρ g_i > 0`):
/// the curvature the penalty's growth by `delta` adds to the warm start.
fn add_penalty_curvature(b: &mut [f64], at: &Evaluation, lambda: &[f64], rho: f64, delta: f64) {
    let n = at.grad.len();
    for i in (0..lambda.len()).filter(|&i| lambda[i] + rho * at.g[i] > 0.0) {
        let gg = &at.g_grad[i];
        for k in 0..n {
            for l in 0..n {
                b[k * n + l] += delta * gg[k] * gg[l];
            }
        }
    }
}

/// Minimises `f` subject to `g_i ≤ 0` over `lo ≤ x ≤ hi` from `x0` (module documentation).
/// `problem(x)` evaluates everything at `x`; an error it returns ends the search.
pub fn minimise<E>(
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    options: &AlOptions,
    mut problem: impl FnMut(&[f64]) -> Result<Evaluation, E>,
) -> Result<AlResult, AlError<E>> {
    for k in 0..x0.len() {
        if !(lo[k] <= x0[k] && x0[k] <= hi[k]) {
            return Err(AlError::StartOutsideBounds {
                index: k,
                value: x0[k],
            });
        }
    }
    let start = problem(x0).map_err(AlError::Problem)?;
    if !finite(&start) {
        return Err(AlError::NonFiniteStart);
    }
    let n = x0.len();
    let mc = start.g.len();
    let mut lambda = vec![0.0; mc];
    let mut rho = 10.0;
    let mut x = x0.to_vec();
    let mut evaluations = 1;
    let mut iterations = 0;
    let mut inner_tol = 1e-3f64.max(options.tol);
    let mut violation_prev = f64::INFINITY;
    let mut at = start;
    let mut hessian = None;
    let mut kkt = kkt_residual(&x, &at, &lambda, lo, hi);
    for _ in 0..options.max_outer {
        if kkt <= options.tol {
            break;
        }
        let search = BoxSearch {
            lo,
            hi,
            tol: inner_tol,
            max_iterations: options.max_inner,
        };
        let (r, e) = search
            .run(&x, hessian.take(), |xt| {
                let e = problem(xt)?;
                evaluations += 1;
                if !finite(&e) {
                    return Ok((f64::INFINITY, vec![0.0; n], e));
                }
                let (v, d) = augmented(&e, &lambda, rho);
                Ok((v, d, e))
            })
            .map_err(AlError::Problem)?;
        iterations += r.iterations;
        x = r.x;
        at = e;
        let violation = (0..mc)
            .map(|i| at.g[i].max(-lambda[i] / rho).abs())
            .fold(0.0, f64::max);
        (lambda, kkt) = next_multipliers(&x, &at, &lambda, rho, (lo, hi), options.tol);
        let mut b = r.hessian;
        if kkt > options.tol && kkt < POLISH_BELOW {
            let it = Iterate { x, at, lambda, kkt };
            let it = polish(it, &b, (lo, hi), options.tol, &mut |xt: &[f64]| {
                evaluations += 1;
                problem(xt)
            })
            .map_err(AlError::Problem)?;
            (x, at, lambda, kkt) = (it.x, it.at, it.lambda, it.kkt);
        }
        if violation > 0.25 * violation_prev && violation > options.tol {
            let grown = (10.0 * rho).min(1e12);
            add_penalty_curvature(&mut b, &at, &lambda, grown, grown - rho);
            rho = grown;
        }
        hessian = Some(b);
        violation_prev = violation;
        inner_tol = (0.1 * inner_tol).max(0.1 * options.tol);
    }
    Ok(AlResult {
        converged: kkt <= options.tol,
        x,
        at,
        multipliers: lambda,
        kkt_residual: kkt,
        iterations,
        evaluations,
    })
}

/// Newton's method on the active set after a subproblem: the [`active_set_step`] from the
/// iterate, kept while each step at least halves the KKT residual (with the least-squares
/// multipliers of the new point), up to [`POLISH_STEPS`] of them. Where the active set is right,
/// this converges quadratically in the constraints (at a vertex, where as many constraints and
/// bounds are active as there are variables, `d` is Newton's step on `g_A = 0` alone), where the
/// multiplier iteration converges linearly at a rate set by `ρ`.
fn polish<E>(
    mut it: Iterate,
    b: &[f64],
    bounds: (&[f64], &[f64]),
    tol: f64,
    problem: &mut impl FnMut(&[f64]) -> Result<Evaluation, E>,
) -> Result<Iterate, E> {
    let (lo, hi) = bounds;
    let near = tol.sqrt();
    for _ in 0..POLISH_STEPS {
        if it.kkt <= tol {
            break;
        }
        let active = active_set(&it.at, &it.lambda, near);
        let Some(d) = active_set_step(&it.x, &it.at, b, &it.lambda, bounds, &active) else {
            break;
        };
        if !d.iter().all(|v| v.abs() <= POLISH_STEP) {
            break;
        }
        let mut xt: Vec<f64> = it.x.iter().zip(&d).map(|(x, d)| x + d).collect();
        project(&mut xt, lo, hi);
        let et = problem(&xt)?;
        if !finite(&et) {
            break;
        }
        let active_t = active_set(&et, &it.lambda, near);
        let lt = least_squares_multipliers(&xt, &et, &it.lambda, lo, hi, &active_t)
            .unwrap_or_else(|| it.lambda.clone());
        let kt = kkt_residual(&xt, &et, &lt, lo, hi);
        if kt.is_nan() || kt > 0.5 * it.kkt {
            break;
        }
        it = Iterate {
            x: xt,
            at: et,
            lambda: lt,
            kkt: kt,
        };
    }
    Ok(it)
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    /// min (x0 − 2)² + (x1 − 1)² s.t. x0 + x1 ≤ 2: the projection of (2, 1) onto the half-plane,
    /// (1.5, 0.5), with multiplier 1 (∇f = (−1, −1) = −λ∇g).
    #[test]
    fn a_projection_onto_a_half_plane() {
        let r = minimise(
            &[0.0, 0.0],
            &[-INF; 2],
            &[INF; 2],
            &AlOptions::default(),
            |x| {
                Ok::<_, ()>(Evaluation {
                    f: (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
                    grad: vec![2.0 * (x[0] - 2.0), 2.0 * (x[1] - 1.0)],
                    g: vec![x[0] + x[1] - 2.0],
                    g_grad: vec![vec![1.0, 1.0]],
                })
            },
        )
        .unwrap();
        assert!(r.converged, "{r:?}");
        assert!(
            (r.x[0] - 1.5).abs() < 1e-8 && (r.x[1] - 0.5).abs() < 1e-8,
            "{:?}",
            r.x
        );
        assert!((r.multipliers[0] - 1.0).abs() < 1e-7);
        assert!(r.kkt_residual <= 1e-9);
    }

    /// Rosenbrock over the box x ≤ 0.5 with an inactive constraint: the bound holds x0 = 0.5
    /// and x1 = 0.25 minimises (1 − x0)² + 100 (x1 − x0²)² there.
    #[test]
    fn rosenbrock_on_a_bound_with_an_inactive_constraint() {
        let r = minimise(
            &[-1.2, 1.0],
            &[-2.0, -2.0],
            &[0.5, 2.0],
            &AlOptions::default(),
            |x| {
                Ok::<_, ()>(Evaluation {
                    f: (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2),
                    grad: vec![
                        -2.0 * (1.0 - x[0]) - 400.0 * x[0] * (x[1] - x[0] * x[0]),
                        200.0 * (x[1] - x[0] * x[0]),
                    ],
                    g: vec![x[0] * x[0] + x[1] * x[1] - 4.0],
                    g_grad: vec![vec![2.0 * x[0], 2.0 * x[1]]],
                })
            },
        )
        .unwrap();
        assert!(r.converged, "{r:?}");
        assert_eq!(r.x[0], 0.5);
        assert!((r.x[1] - 0.25).abs() < 1e-9, "{:?}", r.x);
        assert_eq!(r.multipliers[0], 0.0);
    }

    /// Two active constraints and a bound: min −x0 − x1 s.t. x0² + x1² ≤ 1 (a circle) with
    /// x1 ≤ 0.6 (a bound): the optimum (0.8, 0.6), where ∇f = (−1, −1) = −λ (1.6, 1.2) − μ (0, 1)
    /// gives λ = 1/1.6 = 0.625 and the bound's multiplier μ = 1 − 0.75 = 0.25.
    #[test]
    fn circle_and_bound() {
        let r = minimise(
            &[0.0, 0.0],
            &[-2.0, -2.0],
            &[2.0, 0.6],
            &AlOptions::default(),
            |x| {
                Ok::<_, ()>(Evaluation {
                    f: -x[0] - x[1],
                    grad: vec![-1.0, -1.0],
                    g: vec![x[0] * x[0] + x[1] * x[1] - 1.0],
                    g_grad: vec![vec![2.0 * x[0], 2.0 * x[1]]],
                })
            },
        )
        .unwrap();
        assert!(r.converged, "{r:?}");
        assert!((r.x[0] - 0.8).abs() < 1e-8 && r.x[1] == 0.6, "{:?}", r.x);
        assert!((r.multipliers[0] - 0.625).abs() < 1e-7);
    }

    /// Issue 19's failure in miniature: a bound and a constraint active at once (a vertex), an
    /// objective of order ten at the optimum (so the decrease near the tolerance is below its
    /// rounding). min 10 + (x0 − 2)² + (x1 − 2)² s.t. x0² + x1² ≤ 1, x1 ≤ 0.6: the optimum
    /// (0.8, 0.6); stationarity in x0, 2(0.8 − 2) + 1.6 λ = 0, gives λ = 1.5, and in x1 the
    /// bound's multiplier 2·1.4 − 1.2 λ = 1 > 0. The multiplier is −∂f*/∂r of the limit r of
    /// x0² + x1² ≤ r: f*(r) = 10 + (√(r − 0.36) − 2)² + 1.96, f*'(1) = (0.8 − 2)/0.8 = −1.5.
    #[test]
    fn a_bound_and_a_constraint_active_at_a_vertex() {
        let r = minimise(
            &[0.0, 0.0],
            &[-2.0, -2.0],
            &[2.0, 0.6],
            &AlOptions::default(),
            |x| {
                Ok::<_, ()>(Evaluation {
                    f: 10.0 + (x[0] - 2.0).powi(2) + (x[1] - 2.0).powi(2),
                    grad: vec![2.0 * (x[0] - 2.0), 2.0 * (x[1] - 2.0)],
                    g: vec![x[0] * x[0] + x[1] * x[1] - 1.0],
                    g_grad: vec![vec![2.0 * x[0], 2.0 * x[1]]],
                })
            },
        )
        .unwrap();
        assert!(r.converged && r.kkt_residual <= 1e-9, "{r:?}");
        assert!((r.x[0] - 0.8).abs() < 1e-9 && r.x[1] == 0.6, "{:?}", r.x);
        assert!((r.multipliers[0] - 1.5).abs() < 1e-8, "{:?}", r.multipliers);
        // f* to λ times the violation the KKT tolerance allows.
        assert!((r.at.f - 13.4).abs() <= 1.5e-9, "{}", r.at.f);
        // The search before the reduced Hessian, the warm start and the slope test took 325.
        assert!(r.evaluations <= 100, "{}", r.evaluations);
    }

    /// The reduced Hessian, not the free block of the inverse: on the coupled quadratic
    /// ½ xᵀ A x − bᵀx with A = [[2, 1.9], [1.9, 2]] and x1 held at its bound 0, the minimum in
    /// x0 is b0/A00. BFGS learns A from the first steps; the search must then reach the reduced
    /// minimum without wandering.
    #[test]
    fn box_search_uses_the_reduced_hessian() {
        let (a, b) = ([2.0, 1.9, 1.9, 2.0], [1.0, 3.0]);
        let r = minimise_box(&[0.0, -1.0], &[-5.0, -5.0], &[5.0, 0.0], 1e-12, 100, |x| {
            let ax = [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]];
            let v = 0.5 * (x[0] * ax[0] + x[1] * ax[1]) - b[0] * x[0] - b[1] * x[1];
            Ok::<_, ()>((v, vec![ax[0] - b[0], ax[1] - b[1]]))
        })
        .unwrap();
        assert!(r.converged, "{r:?}");
        assert_eq!(r.x[1], 0.0);
        assert!((r.x[0] - 0.5).abs() < 1e-12, "{:?}", r.x);
        assert!(r.iterations <= 20, "{r:?}");
    }
}
