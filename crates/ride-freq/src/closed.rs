//! Exact full-band metrics of a chain for white road velocity (ISO 8608 waviness 2), and their
//! analytic parameter gradients: the fast path of studies.
//!
//! For a chain with the road at its last DOF, Cramer's rule on the tridiagonal dynamic stiffness
//! gives every transfer function as a ratio of polynomials:
//! `x_i/y = Q_i(s) P_{i−1}(s) f(s) / P_{n−1}(s)`, where `P_k = z_kk P_{k−1} − l_{k−1}² P_{k−2}` are the
//! leading principal minors of `Z(s) = M s² + C s + K` (`P_{−1} = 1`), `l_k = c_k s + k_k` the link
//! polynomials, `Q_i = Π_{j≥i} l_j` and `f = k_u + c_u s` the road coupling. With white road velocity
//! the acceleration of DOF `i` is `T_i = s x_i/y` times the velocity, optionally times a weighting
//! `W(s)`. For a stable `D(s)` of even degree `n` and `deg N < n`,
//!
//! `∫_{−∞}^{∞} |N(jω)/D(jω)|² dω = −(π/d_0) Σ_j e_{n−1−j} u_j`,  `H u = e_0`,
//!
//! (Gradshteyn–Ryzhik 3.112 in real form) with `H_{rc} = d_{2c+1−r}` the Hurwitz matrix of `D`
//! (`d_k` the coefficient of `s^{n−k}`) and `e_m` the coefficient of `s^{2m}` in `N(s)N(−s)`. One
//! Hurwitz solve serves every DOF. RMS² = `L/(4π)·∫`, `L` the one-sided road-velocity PSD.
//!
//! Gradients are reverse-mode ([`ChainEvaluator::gradient`]: one evaluation, then per DOF a
//! transposed Hurwitz solve and a backward sweep through the polynomial recursions), with
//! forward-mode dual numbers `v + ε·dv/dp` ([`ChainEvaluator::gradient_forward`], one pass per
//! parameter) kept as their oracle; both are exact to rounding (no step size). An optimiser, which
//! needs a few outputs with respect to a few parameters at every step, plans a
//! [`SelectedGradient`] once: the same arithmetic for those entries only, on a reused scratch.
//!
//! ## Responses
//! A response ([`ChainEvaluator::with_responses`]) `R = Σ gain·s^order·(x_a − x_b)` per metre of
//! road has the numerator `N_R = Σ gain·s^order·(Ñ_a − Ñ_b)` over the same `P_{n−1}`, with
//! `Ñ_i = f Q_i P_{i−1}` and `Ñ_road = P_{n−1}`; per unit road velocity it is `N_R/s`, a polynomial
//! when `R(0) = 0` (the constant terms of `Ñ_a − Ñ_b` vanish: `H(0) = 1`, and are dropped). So one
//! Hurwitz solve serves the responses too. A weighting multiplies acceleration responses by `W`;
//! the others by `W`'s denominator, which cancels against the weighted `D`. Gradients: the same
//! backward sweep from the adjoints of every `Ñ_i` the response reads, plus the gains' own terms
//! (`∂N_R/∂k = s^order·(Ñ_a − Ñ_b)` for a force's spring or damper).
use std::f64::consts::PI;
use std::ops::{Add, Div, Mul, Neg, Sub};

use ride_iso::{TemporalRoadPsd, Weighting, WeightingCurve};
use ride_model::{ElementKind, Model, Node, ParameterKind, Response, Term};

use crate::{ClosedRoute, FreqError};

mod reference;
mod selected;
pub use selected::{ChainOutput, SelectedGradient, SelectedScratch, SelectionError};

/// Largest estimated relative error of a mean square the chain closed form returns; beyond it
/// ([`FreqError::IllConditioned`]) a mode is far less damped than the others (the bound grows like
/// the ratio of their damping ratios) and another route is needed.
pub const CHAIN_MAX_REL_ERROR: f64 = 1e-8;

/// Arithmetic the evaluator runs on: `f64` for values, [`Dual`] for derivatives.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn constant(x: f64) -> Self;
    /// The value part.
    fn value(self) -> f64;
    /// The derivative part (0 for plain numbers).
    fn derivative(self) -> f64;
    /// A value with an infinite derivative (a metric whose derivative diverges).
    fn with_infinite_derivative(self) -> Self;
}

impl Scalar for f64 {
    #[inline]
    fn constant(x: f64) -> Self {
        x
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
    #[inline]
    fn derivative(self) -> f64 {
        0.0
    }
    fn with_infinite_derivative(self) -> Self {
        self
    }
}

/// A dual number `v + ε d` with `ε² = 0`: forward-mode differentiation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual {
    /// Value.
    pub v: f64,
    /// Derivative.
    pub d: f64,
}

impl Add for Dual {
    type Output = Dual;
    #[inline]
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for Dual {
    type Output = Dual;
    #[inline]
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for Dual {
    type Output = Dual;
    #[inline]
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Div for Dual {
    type Output = Dual;
    #[inline]
    fn div(self, o: Dual) -> Dual {
        let q = self.v / o.v;
        Dual {
            v: q,
            d: (self.d - q * o.d) / o.v,
        }
    }
}
impl Neg for Dual {
    type Output = Dual;
    #[inline]
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: -self.d,
        }
    }
}
impl Scalar for Dual {
    #[inline]
    fn constant(x: f64) -> Self {
        Dual { v: x, d: 0.0 }
    }
    #[inline]
    fn value(self) -> f64 {
        self.v
    }
    #[inline]
    fn derivative(self) -> f64 {
        self.d
    }
    fn with_infinite_derivative(self) -> Self {
        Dual {
            v: self.v,
            d: f64::INFINITY,
        }
    }
}

/// Where one parameter lands in the chain's polynomial coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    /// `K_ii` (`z_ii`'s constant term).
    K(usize),
    /// `C_ii`.
    C(usize),
    /// `m_i`.
    M(usize),
    /// Link `i`'s stiffness (i–i+1).
    LinkK(usize),
    /// Link `i`'s damping.
    LinkC(usize),
    /// Road stiffness at the last DOF.
    RoadK,
    /// Road damping at the last DOF.
    RoadC,
}

/// All metrics of one evaluation. A DOF whose full-band RMS diverges (an unweighted DOF with a
/// damper to the road) has `f64::INFINITY`, as has a response that diverges.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactMetrics {
    /// RMS acceleration per DOF (m/s²), weighted when the evaluator has a weighting.
    pub rms_m_s2: Vec<f64>,
    /// RMS of every response of the evaluator, in its unit (acceleration responses weighted).
    pub response_rms: Vec<f64>,
    /// SEAT (seat surface / seat base), if the model has both roles.
    pub seat: Option<f64>,
    /// STHT (head / seat surface), if the model has both roles.
    pub stht: Option<f64>,
}

/// Derivatives of every metric with respect to every parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactGradient {
    /// The metrics at the point.
    pub metrics: ExactMetrics,
    /// `d_rms[p][d]` = ∂RMS_d/∂p_p.
    pub d_rms: Vec<Vec<f64>>,
    /// ∂SEAT/∂p per parameter.
    pub d_seat: Option<Vec<f64>>,
    /// ∂STHT/∂p per parameter.
    pub d_stht: Option<Vec<f64>>,
    /// `d_response_rms[p][r]` = ∂RMS_r/∂p_p of every response.
    pub d_response_rms: Vec<Vec<f64>>,
}

/// A response in the evaluator's form.
#[derive(Debug, Clone)]
struct ChainResponse {
    terms: Vec<Term>,
    weighted: bool,
    zero_static_gain: bool,
    label: String,
}

impl ChainResponse {
    /// The adjoint `num_bar` of the response's numerator spread over its terms: each term's node
    /// numerator (a DOF's `ntilde`, the road's minor) gets `±g·num_bar[j + order − 1]` in `nt_bar`
    /// (or `road_bar`), and a gain parameter `k` gets `±num_bar[j + order − 1]·value[j]` in `gains`.
    fn spread_adjoint(
        &self,
        p: &[f64],
        num_bar: &[f64],
        (ntilde, road): (&[Vec<f64>], &[f64]),
        (nt_bar, road_bar, gains): (&mut [Vec<f64>], &mut [f64], &mut [f64]),
    ) {
        for t in &self.terms {
            let g = t.gain.map_or(1.0, |k| p[k]);
            let order = usize::from(t.order);
            for (node, sign) in [(Some(t.plus), 1.0), (t.minus, -1.0)] {
                let Some(node) = node else { continue };
                let (bar, vals): (&mut [f64], &[f64]) = match node {
                    Node::Dof(dof) => (&mut nt_bar[dof], &ntilde[dof]),
                    Node::Road(_) => (&mut *road_bar, road),
                    Node::Point(_) => unreachable!("a chain has no body (ChainEvaluator::new)"),
                };
                for (j, v) in vals.iter().enumerate() {
                    let Some(idx) = (j + order).checked_sub(1) else {
                        continue;
                    };
                    let Some(&nb) = num_bar.get(idx) else {
                        continue;
                    };
                    bar[j] += sign * g * nb;
                    if let Some(k) = t.gain {
                        gains[k] += sign * nb * v;
                    }
                }
            }
        }
    }
}

/// Exact full-band evaluator for a chain model, planned once and evaluated for any parameter vector.
#[derive(Debug, Clone)]
pub struct ChainEvaluator {
    n: usize,
    /// Per parameter: the slots it adds into (with sign +1).
    slots: Vec<Vec<Slot>>,
    kinds: Vec<ParameterKind>,
    nominal: Vec<f64>,
    weighting: Option<(Vec<f64>, Vec<f64>)>,
    roles: ride_model::Roles,
    names: Vec<String>,
    dof_names: Vec<String>,
    responses: Vec<ChainResponse>,
}

impl ChainEvaluator {
    /// Plans the evaluator. Needs a chain (`K`, `C` tridiagonal in DOF order) whose only road
    /// coupling is at the last DOF, as the seed paper's model.
    pub fn new(model: &Model, weighting: Option<WeightingCurve>) -> Result<Self, FreqError> {
        ChainEvaluator::with_responses(model, weighting, &[])
    }

    /// Plans the evaluator for the accelerations and the `responses` (resolved on `model`; see
    /// the module documentation). The weighting applies to acceleration responses only.
    pub fn with_responses(
        model: &Model,
        weighting: Option<WeightingCurve>,
        responses: &[Response],
    ) -> Result<Self, FreqError> {
        let n = model.len();
        let mut slots = vec![Vec::new(); model.parameters().len()];
        for (i, d) in model.dofs().iter().enumerate() {
            slots[d.mass].push(Slot::M(i));
        }
        // A chain of point masses on one road input: no rigid bodies (their lever arms are not
        // links), no second contact (the chain's polynomials are of one input).
        if !model.bodies().is_empty() || model.contacts().len() != 1 {
            return Err(FreqError::NotChain);
        }
        for e in model.elements() {
            let spring = e.kind == ElementKind::Spring;
            let s = &mut slots[e.parameter];
            let Some((dof, other)) = e.dof_and_other() else {
                return Err(FreqError::NotChain);
            };
            match other {
                Node::Road(_) if dof == n - 1 => {
                    s.push(if spring { Slot::K(dof) } else { Slot::C(dof) });
                    s.push(if spring { Slot::RoadK } else { Slot::RoadC });
                }
                Node::Dof(j) if j.abs_diff(dof) == 1 => {
                    let link = dof.min(j);
                    for i in [dof, j] {
                        s.push(if spring { Slot::K(i) } else { Slot::C(i) });
                    }
                    s.push(if spring {
                        Slot::LinkK(link)
                    } else {
                        Slot::LinkC(link)
                    });
                }
                _ => return Err(FreqError::NotChain),
            }
        }
        let weighting = weighting.map(|c| Weighting::new(c).polynomials());
        Ok(ChainEvaluator {
            n,
            slots,
            kinds: model.parameters().iter().map(|p| p.kind).collect(),
            nominal: model.parameters().iter().map(|p| p.value).collect(),
            weighting,
            roles: model.roles(),
            names: model.parameter_names(),
            dof_names: model.dof_names().iter().map(|d| d.to_string()).collect(),
            responses: responses
                .iter()
                .map(|r| ChainResponse {
                    terms: r.terms().to_vec(),
                    weighted: r.is_acceleration(),
                    zero_static_gain: r.zero_static_gain(),
                    label: r.label().to_string(),
                })
                .collect(),
        })
    }

    /// Number of responses.
    pub fn response_count(&self) -> usize {
        self.responses.len()
    }

    /// The model's parameter values (the nominal point).
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    /// Parameter names, in the order of parameter vectors.
    pub fn parameter_names(&self) -> &[String] {
        &self.names
    }

    /// Metrics at parameter vector `p` (model parameter order) for the white-velocity road `road`.
    pub fn evaluate(&self, p: &[f64], road: &TemporalRoadPsd) -> Result<ExactMetrics, FreqError> {
        let level = white_level(road)?;
        self.check(p)?;
        let mut s = self.scratch::<f64>();
        self.mean_squares_into(p, level, &mut s)?;
        Ok(self.metrics(&s.out, &s.rout))
    }

    /// Metrics for many parameter sets (`sets` holds one parameter vector after another), in
    /// parallel over the sets with rayon. The result for each set does not depend on the number of
    /// threads.
    pub fn evaluate_many(
        &self,
        sets: &[f64],
        road: &TemporalRoadPsd,
    ) -> Vec<Result<ExactMetrics, FreqError>> {
        use rayon::prelude::*;
        let np = self.kinds.len().max(1);
        sets.par_chunks(np)
            .map_init(
                || (self.scratch::<f64>(), vec![0.0; self.n]),
                |(s, rms), p| {
                    let (seat, stht) = self.evaluate_with(p, road, s, rms)?;
                    Ok(ExactMetrics {
                        rms_m_s2: rms.clone(),
                        response_rms: s.response_rms(),
                        seat,
                        stht,
                    })
                },
            )
            .collect()
    }

    /// Metrics and their derivatives with respect to every parameter at `p`, by reverse-mode
    /// (adjoint) differentiation of the closed form: one evaluation, one Hurwitz factorisation,
    /// then for each DOF a transposed solve and one backward sweep through the polynomial
    /// recursions. A DOF whose RMS diverges has NaN derivatives; the unweighted RMS of the road DOF
    /// has an infinite derivative with respect to a zero road damper.
    pub fn gradient(&self, p: &[f64], road: &TemporalRoadPsd) -> Result<ExactGradient, FreqError> {
        let level = white_level(road)?;
        self.check(p)?;
        let n = self.n;
        let mut s = self.scratch::<f64>();
        self.mean_squares_into(p, level, &mut s)?;
        let ms = s.out.clone();
        let metrics = self.metrics(&ms, &s.rout);
        let c = level / (4.0 * PI);
        // Forward intermediates the scratch does not keep: Q_i and the unweighted numerators.
        let mut qs: Vec<Vec<f64>> = vec![vec![1.0]; n];
        for i in (0..n.saturating_sub(1)).rev() {
            qs[i] = poly_mul(&[s.lk[i], s.lc[i]], &qs[i + 1]);
        }
        let (rk, rc) = self.road_coefficients(p);
        let fpoly = [rk, rc];
        let (wn, wd) = match &self.weighting {
            Some((a, b)) => (a.clone(), b.clone()),
            None => (vec![1.0], vec![1.0]),
        };
        let d = s.d.clone();
        let deg = d.len() - 1;
        let mut h = Vec::with_capacity(d.len() * d.len());
        hurwitz_matrix(&d, &mut h);
        let lu = crate::linalg::RealLu::factor(d.len() - 1, h).ok_or(FreqError::Defective)?;
        let u = lu.solve(&{
            let mut e0 = vec![0.0; deg];
            e0[0] = 1.0;
            e0
        });
        let np = p.len();
        let mut d_ms = vec![vec![0.0; n]; np];
        let mut adj = Adjoint::new(deg, s.minors.len());
        let mut sweep = Sweep::new(n, &s.minors, &qs);
        let pref = -(PI / d[0]) * c;
        for i in 0..n {
            if !ms[i].is_finite() {
                for g in d_ms.iter_mut() {
                    g[i] = f64::NAN;
                }
                continue;
            }
            adj.numerator(&s.nums[i], &u, &lu, &d, pref, c);
            // The unweighted numerator's and the denominator's adjoints.
            corr_into(&adj.dw_bar, &wd, s.minors[n].len(), &mut adj.den_bar);
            corr_into(
                &adj.nw_bar,
                &wn,
                s.nums[i].len() + 1 - wn.len(),
                &mut adj.num_bar,
            );
            sweep.reset();
            // N_i = s · (f · Q_i · P_{i−1}): B̄_a = N̄_{a+1}.
            sweep.pull(i, &adj.num_bar[1..], &s.minors, &qs, &fpoly);
            sweep.finish(i, &adj.den_bar, &s, &qs);
            for (j, slots) in self.slots.iter().enumerate() {
                let mut g = sweep.parameter(slots);
                // A zero road damper at the road DOF, unweighted: the slope diverges.
                if self.weighting.is_none()
                    && i == n - 1
                    && rc == 0.0
                    && slots.contains(&Slot::RoadC)
                {
                    g = f64::INFINITY;
                }
                d_ms[j][i] = g;
            }
        }
        let d_rms = to_rms_gradient(&d_ms, &metrics.rms_m_s2);
        // Responses: the adjoint of N_R/s, then of every Ñ_i it reads and of its gains.
        let nr = self.responses.len();
        let mut d_rs = vec![vec![0.0; nr]; np];
        // The unweighted Ñ_i = f·Q_i·P_{i−1} (the scratch's numerators are weighted).
        let ntilde: Vec<Vec<f64>> = if nr == 0 {
            Vec::new()
        } else {
            (0..n)
                .map(|i| poly_mul(&poly_mul(&fpoly, &qs[i]), &s.minors[i]))
                .collect()
        };
        let mut nt_bar: Vec<Vec<f64>> = ntilde.iter().map(|v| vec![0.0; v.len()]).collect();
        let mut road_bar = vec![0.0; s.minors[n].len()];
        for (r, resp) in self.responses.iter().enumerate() {
            if !s.rout[r].is_finite() {
                for g in d_rs.iter_mut() {
                    g[r] = f64::NAN;
                }
                continue;
            }
            adj.numerator(&s.rnums[r], &u, &lu, &d, pref, c);
            corr_into(&adj.dw_bar, &wd, s.minors[n].len(), &mut adj.den_bar);
            // The response's weighting factor: W_n (acceleration) or W_d (cancels with D's).
            let wr = if resp.weighted { &wn } else { &wd };
            let unweighted_len = s.rnums[r].len() + 1 - wr.len();
            corr_into(&adj.nw_bar, wr, unweighted_len, &mut adj.num_bar);
            nt_bar.iter_mut().for_each(|v| v.fill(0.0));
            road_bar.fill(0.0);
            let mut gains = vec![0.0; np];
            let bars = (&mut nt_bar[..], &mut road_bar[..], &mut gains[..]);
            resp.spread_adjoint(p, &adj.num_bar, (&ntilde, &s.minors[n]), bars);
            sweep.reset();
            let mut first = n;
            for (dof, b) in nt_bar.iter().enumerate() {
                if b.iter().any(|x| *x != 0.0) {
                    first = first.min(dof);
                    sweep.pull(dof, b, &s.minors, &qs, &fpoly);
                }
            }
            add(&mut adj.den_bar, &road_bar);
            sweep.finish(first, &adj.den_bar, &s, &qs);
            for (j, slots) in self.slots.iter().enumerate() {
                let mut g = sweep.parameter(slots) + gains[j];
                if rc == 0.0 && slots.contains(&Slot::RoadC) && self.slope_diverges(resp, j) {
                    g = f64::INFINITY;
                }
                d_rs[j][r] = g;
            }
        }
        let d_response = to_rms_gradient(&d_rs, &metrics.response_rms);
        Ok(self.finish_gradient(metrics, d_rms, d_response))
    }

    /// True when the mean square of `resp` has an infinite derivative with respect to the road
    /// damper `j` at zero: a positive value would make its numerator improper (a force term of that
    /// damper, `c·ẏ`; or the unweighted acceleration of the road DOF). Forward mode finds the same
    /// from the dropped coefficients (tested).
    fn slope_diverges(&self, resp: &ChainResponse, j: usize) -> bool {
        resp.terms.iter().any(|t| {
            let road_end =
                matches!(t.plus, Node::Road(_)) || matches!(t.minus, Some(Node::Road(_)));
            let road_dof =
                t.plus == Node::Dof(self.n - 1) || t.minus == Some(Node::Dof(self.n - 1));
            (t.order == 1 && road_end && t.gain == Some(j))
                || (t.order == 2 && road_dof && self.weighting.is_none())
        })
    }

    /// SEAT and STHT derivatives from the RMS ones, by the quotient rule.
    fn finish_gradient(
        &self,
        metrics: ExactMetrics,
        d_rms: Vec<Vec<f64>>,
        d_response_rms: Vec<Vec<f64>>,
    ) -> ExactGradient {
        let r = self.roles;
        ExactGradient {
            d_response_rms,
            d_seat: ratio_gradient(&metrics.rms_m_s2, &d_rms, r.seat_surface, r.seat_base),
            d_stht: ratio_gradient(&metrics.rms_m_s2, &d_rms, r.head, r.seat_surface),
            metrics,
            d_rms,
        }
    }

    /// The road coupling `(k, c)` at the last DOF for parameter vector `p`.
    fn road_coefficients(&self, p: &[f64]) -> (f64, f64) {
        let (mut rk, mut rc) = (0.0, 0.0);
        for (slots, &v) in self.slots.iter().zip(p) {
            for slot in slots {
                match slot {
                    Slot::RoadK => rk += v,
                    Slot::RoadC => rc += v,
                    _ => {}
                }
            }
        }
        (rk, rc)
    }

    /// [`ChainEvaluator::gradient`] by forward-mode differentiation: one dual-number pass of the
    /// whole evaluation per parameter. Slower than the reverse-mode `gradient`; kept as its oracle.
    pub fn gradient_forward(
        &self,
        p: &[f64],
        road: &TemporalRoadPsd,
    ) -> Result<ExactGradient, FreqError> {
        let level = white_level(road)?;
        self.check(p)?;
        let mut s0 = self.scratch::<f64>();
        self.mean_squares_into(p, level, &mut s0)?;
        let metrics = self.metrics(&s0.out, &s0.rout);
        let np = p.len();
        let mut d_rms = Vec::with_capacity(np);
        let mut d_response = Vec::with_capacity(np);
        for j in 0..np {
            let x: Vec<Dual> = p
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual {
                    v,
                    d: if i == j { 1.0 } else { 0.0 },
                })
                .collect();
            let mut sd = self.scratch::<Dual>();
            self.mean_squares_into(&x, level, &mut sd)?;
            let dms = &sd.out;
            d_response.push(
                sd.rout
                    .iter()
                    .zip(&metrics.response_rms)
                    .map(|(m, r)| {
                        if r.is_finite() {
                            m.d / (2.0 * r)
                        } else {
                            f64::NAN
                        }
                    })
                    .collect::<Vec<f64>>(),
            );
            // ∂RMS = ∂(ms)/(2 RMS); NaN for a DOF whose RMS diverges.
            d_rms.push(
                dms.iter()
                    .zip(&metrics.rms_m_s2)
                    .map(|(m, r)| {
                        if r.is_finite() {
                            m.d / (2.0 * r)
                        } else {
                            f64::NAN
                        }
                    })
                    .collect::<Vec<f64>>(),
            );
        }
        Ok(self.finish_gradient(metrics, d_rms, d_response))
    }

    fn check(&self, p: &[f64]) -> Result<(), FreqError> {
        if p.len() != self.kinds.len() {
            return Err(FreqError::ParameterCount {
                expected: self.kinds.len(),
                got: p.len(),
            });
        }
        let params = self.kinds.iter().zip(&self.names).zip(&self.nominal);
        for (((k, name), nominal), v) in params.zip(p) {
            // The model's own values are valid (a model always is): only changed ones are checked.
            if v == nominal {
                continue;
            }
            k.check(name, *v)
                .map_err(|e| FreqError::Parameter(e.to_string()))?;
        }
        Ok(())
    }

    fn metrics(&self, ms: &[f64], rs: &[f64]) -> ExactMetrics {
        let rms: Vec<f64> = ms.iter().map(|v| v.sqrt()).collect();
        let ratio = |a: Option<usize>, b: Option<usize>| a.zip(b).map(|(a, b)| rms[a] / rms[b]);
        ExactMetrics {
            response_rms: rs.iter().map(|v| v.sqrt()).collect(),
            seat: ratio(self.roles.seat_surface, self.roles.seat_base),
            stht: ratio(self.roles.head, self.roles.seat_surface),
            rms_m_s2: rms,
        }
    }

    /// Allocates the scratch of [`ChainEvaluator::evaluate_with`] (and of the dual passes).
    pub fn scratch<T: Scalar>(&self) -> ChainScratch<T> {
        let n = self.n;
        let wdeg = self.weighting.as_ref().map_or(0, |(_, d)| d.len() - 1);
        let cap = 2 * n + 2 + wdeg;
        let buf = || Vec::with_capacity(cap);
        let lanes = n + self.responses.len();
        ChainScratch {
            kd: Vec::with_capacity(n),
            cd: Vec::with_capacity(n),
            m: Vec::with_capacity(n),
            lk: Vec::with_capacity(n),
            lc: Vec::with_capacity(n),
            minors: (0..=n).map(|_| buf()).collect(),
            nums: (0..n).map(|_| buf()).collect(),
            q: buf(),
            t1: buf(),
            t2: buf(),
            den: buf(),
            d: buf(),
            lu: HurwitzLu::with_capacity(cap),
            u: buf(),
            y: Vec::with_capacity(cap),
            out: Vec::with_capacity(n),
            rnums: (0..self.responses.len()).map(|_| buf()).collect(),
            rout: Vec::with_capacity(self.responses.len()),
            tops: Vec::with_capacity(lanes),
            e: Vec::with_capacity(lanes * cap),
            nt: Vec::with_capacity(cap),
            ns: Vec::with_capacity(cap),
        }
    }

    /// [`ChainEvaluator::evaluate`] without allocation: the RMS values go to `rms` (length n) and
    /// `(seat, stht)` is returned.
    pub fn evaluate_with(
        &self,
        p: &[f64],
        road: &TemporalRoadPsd,
        scratch: &mut ChainScratch<f64>,
        rms: &mut [f64],
    ) -> Result<(Option<f64>, Option<f64>), FreqError> {
        let level = white_level(road)?;
        self.check(p)?;
        self.mean_squares_into(p, level, scratch)?;
        for (r, m) in rms.iter_mut().zip(&scratch.out) {
            *r = m.sqrt();
        }
        let ratio = |a: Option<usize>, b: Option<usize>| a.zip(b).map(|(a, b)| rms[a] / rms[b]);
        Ok((
            ratio(self.roles.seat_surface, self.roles.seat_base),
            ratio(self.roles.head, self.roles.seat_surface),
        ))
    }

    /// Mean squares into `s.out` (DOFs) and `s.rout` (responses); every buffer lives in `s`, so a
    /// reused scratch allocates nothing. The numbers are those of the plain route kept in
    /// [`reference`], bit for bit: every sum is taken in the same order, and the kernels skip only
    /// terms that are exactly zero by structure (see [`HurwitzLu`] and [`autocorrelations`]).
    fn mean_squares_into<T: Scalar>(
        &self,
        p: &[T],
        level: f64,
        s: &mut ChainScratch<T>,
    ) -> Result<(), FreqError> {
        let road = self.assemble_into(p, s);
        minors_into(s);
        numerators_into(road, s);
        // Responses per unit road velocity, from the unweighted Ñ_i = nums[i]/s and P_{n−1}.
        for (r, resp) in self.responses.iter().enumerate() {
            response_numerator(resp, p, &s.nums, &s.den, &mut s.rnums[r]);
        }
        if let Some(w) = &self.weighting {
            self.weigh(w, s);
        }
        // Descending coefficients d_k of s^(deg−k).
        s.d.clear();
        s.d.extend(s.den.iter().rev().copied());
        s.lu.factor_solve(&s.d, &mut s.u)?;
        condition_probe(&s.d, &s.lu, &s.u, &mut s.y);
        self.finish_mean_squares(level, s)
    }

    /// The diagonal (`z_ii = K_ii + C_ii s + m_i s²`) and link (`l_i = k_i + c_i s`) coefficients
    /// of parameter vector `p` into `s`; returns the road coupling `[k, c]` at the last DOF.
    fn assemble_into<T: Scalar>(&self, p: &[T], s: &mut ChainScratch<T>) -> [T; 2] {
        let n = self.n;
        let zero = T::constant(0.0);
        for v in [&mut s.kd, &mut s.cd, &mut s.m] {
            v.clear();
            v.resize(n, zero);
        }
        for v in [&mut s.lk, &mut s.lc] {
            v.clear();
            v.resize(n.saturating_sub(1), zero);
        }
        let (mut rk, mut rc) = (zero, zero);
        for (slots, &v) in self.slots.iter().zip(p) {
            for slot in slots {
                match *slot {
                    Slot::K(i) => s.kd[i] = s.kd[i] + v,
                    Slot::C(i) => s.cd[i] = s.cd[i] + v,
                    Slot::M(i) => s.m[i] = s.m[i] + v,
                    Slot::LinkK(i) => s.lk[i] = s.lk[i] + v,
                    Slot::LinkC(i) => s.lc[i] = s.lc[i] + v,
                    Slot::RoadK => rk = rk + v,
                    Slot::RoadC => rc = rc + v,
                }
            }
        }
        [rk, rc]
    }

    /// Multiplies the denominator and every DOF's numerator by the weighting (`W_d`, `W_n`), and
    /// each response's numerator by `W_n` (acceleration) or by `W_d` (the others: it cancels
    /// against the weighted denominator).
    fn weigh<T: Scalar>(&self, (wn, wd): &(Vec<f64>, Vec<f64>), s: &mut ChainScratch<T>) {
        s.t1.clear();
        s.t1.extend(wd.iter().map(|&c| T::constant(c)));
        poly_mul_into(&s.den, &s.t1, &mut s.t2);
        std::mem::swap(&mut s.den, &mut s.t2);
        s.q.clear();
        s.q.extend(wn.iter().map(|&c| T::constant(c)));
        for num in s.nums.iter_mut() {
            poly_mul_into(num, &s.q, &mut s.t2);
            std::mem::swap(num, &mut s.t2);
        }
        for (r, resp) in self.responses.iter().enumerate() {
            let w = if resp.weighted { &s.q } else { &s.t1 };
            poly_mul_into(&s.rnums[r], w, &mut s.t2);
            std::mem::swap(&mut s.rnums[r], &mut s.t2);
        }
    }

    /// The mean squares of the DOFs' numerators into `s.out`, then of the responses' into
    /// `s.rout` (`+∞` for one not strictly proper or with a static gain), from their
    /// autocorrelations; the first error in that order is returned.
    fn finish_mean_squares<T: Scalar>(
        &self,
        level: f64,
        s: &mut ChainScratch<T>,
    ) -> Result<(), FreqError> {
        let (n, deg) = (self.n, s.d.len() - 1);
        s.tops.clear();
        for q in 0..n + self.responses.len() {
            let proper = q < n || self.responses[q - n].zero_static_gain;
            let num = numerator_of(&s.nums, &s.rnums, q);
            s.tops.push(if proper { trim(num, deg) } else { None });
        }
        autocorrelations(s, deg);
        s.out.clear();
        s.rout.clear();
        for (q, top) in s.tops.iter().enumerate() {
            let ms = match top {
                None => T::constant(f64::INFINITY),
                Some(t) => {
                    let name = || match q.checked_sub(n) {
                        None => self.dof_names[q].clone(),
                        Some(r) => self.responses[r].label.clone(),
                    };
                    let e = &s.e[q * deg..(q + 1) * deg];
                    mean_square(e, *t, &s.d, &s.u, &s.y, level, &name)?
                }
            };
            if q < n {
                s.out.push(ms);
            } else {
                s.rout.push(ms);
            }
        }
        Ok(())
    }

    /// The mean squares of every DOF and response at `p` (`(DOFs, responses)`), by the kernels of
    /// [`ChainEvaluator::evaluate`] on a fresh scratch; dual numbers give their derivatives.
    pub fn mean_squares<T: Scalar>(
        &self,
        p: &[T],
        road: &TemporalRoadPsd,
    ) -> Result<(Vec<T>, Vec<T>), FreqError> {
        let level = white_level(road)?;
        let mut s = self.scratch::<T>();
        self.mean_squares_into(p, level, &mut s)?;
        Ok((s.out, s.rout))
    }

    /// [`ChainEvaluator::mean_squares`] by the plain route the kernels replaced (dense loops, one
    /// numerator at a time, [`crate::linalg::gepp_in_place`]): kept as their oracle, equal bit for
    /// bit (`tests/closed.rs`).
    pub fn mean_squares_reference<T: Scalar>(
        &self,
        p: &[T],
        road: &TemporalRoadPsd,
    ) -> Result<(Vec<T>, Vec<T>), FreqError> {
        let level = white_level(road)?;
        let mut s = self.scratch::<T>();
        reference::mean_squares_into(self, p, level, &mut s)?;
        Ok((s.out, s.rout))
    }
}

/// The leading principal minors `P_k = z_kk P_{k−1} − l_{k−1}² P_{k−2}` (ascending coefficients,
/// `minors[k + 1] = P_k`, `P_{−1} = 1`) into `s.minors`, and `s.den = P_{n−1}`.
fn minors_into<T: Scalar>(s: &mut ChainScratch<T>) {
    let n = s.m.len();
    s.minors[0].clear();
    s.minors[0].push(T::constant(1.0));
    for k in 0..n {
        let (done, rest) = s.minors.split_at_mut(k + 1);
        let pk = &mut rest[0];
        poly_mul_into(&[s.kd[k], s.cd[k], s.m[k]], &done[k], pk);
        if k > 0 {
            let l = [s.lk[k - 1], s.lc[k - 1]];
            poly_mul_into(&l, &l, &mut s.q);
            poly_mul_into(&s.q, &done[k - 1], &mut s.t2);
            for (a, &b) in pk.iter_mut().zip(&s.t2) {
                *a = *a - b;
            }
        }
    }
    s.den.clear();
    s.den.extend_from_slice(&s.minors[n]);
}

/// The unweighted numerators `N_i = s · f · Q_i · P_{i−1}` of every DOF into `s.nums`
/// (`Q_i = Π_{j=i}^{n−2} l_j`, built from the bottom; `f = road`).
fn numerators_into<T: Scalar>(road: [T; 2], s: &mut ChainScratch<T>) {
    let n = s.m.len();
    s.q.clear();
    s.q.push(T::constant(1.0));
    for i in (0..n).rev() {
        if i + 1 < n {
            poly_mul_into(&[s.lk[i], s.lc[i]], &s.q, &mut s.t1);
            std::mem::swap(&mut s.q, &mut s.t1);
        }
        poly_mul_into(&road, &s.q, &mut s.t1);
        let num = &mut s.nums[i];
        num.clear();
        num.resize(s.t1.len() + s.minors[i].len(), T::constant(0.0));
        poly_mul_add(&s.t1, &s.minors[i], &mut num[1..]);
    }
}

/// `N_R/s` of a response per unit road velocity (ascending coefficients) from the unweighted
/// `nums[i] = s·Ñ_i` and `den = Ñ_road = P_{n−1}`: `Σ gain·s^(order−1)·(Ñ_a − Ñ_b)`, the constant
/// term of every order-0 difference dropped (zero in exact arithmetic, `H(0) = 1`). Empty for a
/// response with a static gain.
fn response_numerator<T: Scalar>(
    resp: &ChainResponse,
    p: &[T],
    nums: &[Vec<T>],
    den: &[T],
    out: &mut Vec<T>,
) {
    out.clear();
    if !resp.zero_static_gain {
        return;
    }
    let zero = T::constant(0.0);
    // Ñ of a node, at ascending index j.
    let coef = |node: Node, j: usize| -> T {
        match node {
            Node::Dof(d) => nums[d].get(j + 1).copied().unwrap_or(zero),
            Node::Road(_) => den.get(j).copied().unwrap_or(zero),
            Node::Point(_) => unreachable!("a chain has no body (ChainEvaluator::new)"),
        }
    };
    let len_of = |node: Node| match node {
        Node::Dof(d) => nums[d].len() - 1,
        Node::Road(_) => den.len(),
        Node::Point(_) => unreachable!("a chain has no body (ChainEvaluator::new)"),
    };
    for t in &resp.terms {
        let g = t.gain.map_or(T::constant(1.0), |k| p[k]);
        let len = len_of(t.plus).max(t.minus.map_or(0, len_of));
        for j in 0..len {
            // s^order·Δ_j lands at s^(j + order − 1) after the division by s.
            let Some(idx) = (j + usize::from(t.order)).checked_sub(1) else {
                continue;
            };
            let mut dj = coef(t.plus, j);
            if let Some(m) = t.minus {
                dj = dj - coef(m, j);
            }
            if out.len() <= idx {
                out.resize(idx + 1, zero);
            }
            out[idx] = out[idx] + g * dj;
        }
    }
    if out.is_empty() {
        out.push(zero);
    }
}

/// Numerator `q` of an evaluation: DOF `q` below `n = nums.len()`, response `q − n` above.
fn numerator_of<'a, T>(nums: &'a [Vec<T>], rnums: &'a [Vec<T>], q: usize) -> &'a [T] {
    match q.checked_sub(nums.len()) {
        None => &nums[q],
        Some(r) => &rnums[r],
    }
}

/// A strictly proper numerator's length once its exactly-zero coefficients of degree ≥ `deg` are
/// dropped, and whether one of them has a nonzero derivative (the tire damper `c_u` at 0 for the
/// unsprung mass: the derivative of the mean square diverges).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Trim {
    top: usize,
    derivative_diverges: bool,
}

/// The [`Trim`] of `num` over a denominator of degree `deg`; `None` when `num` is not strictly
/// proper (a road damper at this DOF, unweighted: the full-band mean square is infinite). Only
/// coefficients of degree ≥ `deg` are dropped: lower zero ones still carry derivatives (a zero
/// road damper at s¹ of every numerator).
fn trim<T: Scalar>(num: &[T], deg: usize) -> Option<Trim> {
    let mut top = num.len();
    let mut derivative_diverges = false;
    while top > deg && num[top - 1].value() == 0.0 {
        derivative_diverges |= num[top - 1].derivative() != 0.0;
        top -= 1;
    }
    (top <= deg).then_some(Trim {
        top,
        derivative_diverges,
    })
}

/// Numerators whose autocorrelations [`autocorrelations`] sums side by side.
const LANES: usize = 8;

/// `e_m` of every strictly proper numerator `q` (those with a `s.tops[q]`) into `s.e[q·deg + m]`:
/// the coefficient of `s^{2m}` in `N(s)N(−s)`, `Σ_{a+b=2m} (−1)^b N_a N_b` with `a` ascending, for
/// `m < top` (the others are 0 and unused). [`LANES`] numerators at a time, their coefficients
/// interleaved and padded with zeros to the longest: a padded term adds an exact zero (`+0` to a
/// sum that starts at `+0`, or to a nonzero one), so each lane is the single numerator's sum bit
/// for bit; `(−1)^b N_b` is taken once per coefficient (`x − y` is `x + (−y)` exactly).
fn autocorrelations<T: Scalar>(s: &mut ChainScratch<T>, deg: usize) {
    let zero = T::constant(0.0);
    s.e.clear();
    s.e.resize(s.tops.len() * deg, zero);
    let mut q = 0;
    while q < s.tops.len() {
        // The next LANES proper numerators.
        let (mut group, mut count, mut top) = ([0usize; LANES], 0, 0);
        while q < s.tops.len() && count < LANES {
            if let Some(t) = s.tops[q] {
                group[count] = q;
                count += 1;
                top = top.max(t.top);
            }
            q += 1;
        }
        if count == 0 {
            break;
        }
        s.nt.clear();
        s.nt.resize(top, [zero; LANES]);
        s.ns.clear();
        s.ns.resize(top, [zero; LANES]);
        for (l, &g) in group[..count].iter().enumerate() {
            let num = numerator_of(&s.nums, &s.rnums, g);
            let len = s.tops[g].map_or(0, |t| t.top);
            for (a, &c) in num[..len].iter().enumerate() {
                s.nt[a][l] = c;
                s.ns[a][l] = if a % 2 == 0 { c } else { -c };
            }
        }
        for m in 0..top {
            let lo = (2 * m).saturating_sub(top - 1);
            let mut acc = [zero; LANES];
            for a in lo..=(2 * m).min(top - 1) {
                let (x, y) = (&s.nt[a], &s.ns[2 * m - a]);
                for l in 0..LANES {
                    acc[l] = acc[l] + x[l] * y[l];
                }
            }
            for (l, &g) in group[..count].iter().enumerate() {
                s.e[g * deg + m] = acc[l];
            }
        }
    }
}

/// The mean square of one strictly proper numerator (trimmed to `t`, weighted as its denominator
/// is) from its autocorrelation `e` and the Hurwitz solution `u` of the descending denominator
/// `d`: `−(π/d_0) Σ_j e_{deg−1−j} u_j` times `level/(4π)`, refused when the error bound of the
/// solve (probe `y`) exceeds [`CHAIN_MAX_REL_ERROR`] or a value overflows.
#[allow(clippy::too_many_arguments)]
fn mean_square<T: Scalar>(
    e: &[T],
    t: Trim,
    d: &[T],
    u: &[T],
    y: &[f64],
    level: f64,
    name: &dyn Fn() -> String,
) -> Result<T, FreqError> {
    let deg = d.len() - 1;
    let mut acc = T::constant(0.0);
    let (mut probe, mut abs) = (0.0f64, 0.0f64);
    for j in 0..deg {
        let mm = deg - 1 - j;
        if mm >= t.top {
            continue;
        }
        let e = e[mm];
        acc = acc + e * u[j];
        let ev = e.value();
        probe += ev * y[j];
        abs += (ev * u[j].value()).abs();
    }
    // Relative error bound of this mean square (GEPP, then the dot product).
    let bound = 2.0 * deg as f64 * f64::EPSILON * (probe.abs() + abs) / acc.value().abs();
    // (A NaN bound, from an overflow on the way, is refused too.)
    if bound.is_nan() || bound > CHAIN_MAX_REL_ERROR {
        return Err(if acc.value().is_finite() && bound.is_finite() {
            FreqError::IllConditioned {
                route: ClosedRoute::ChainPolynomial,
                error_bound: bound,
                limit: CHAIN_MAX_REL_ERROR,
            }
        } else {
            FreqError::Overflow { dof: name() }
        });
    }
    let integral = -(T::constant(PI) / d[0]) * acc;
    let ms = integral * T::constant(level / (4.0 * PI));
    if !ms.value().is_finite() {
        return Err(FreqError::Overflow { dof: name() });
    }
    Ok(if t.derivative_diverges {
        ms.with_infinite_derivative()
    } else {
        ms
    })
}

/// `∂RMS = ∂(ms)/(2 RMS)`; NaN where the RMS diverges.
fn to_rms_gradient(d_ms: &[Vec<f64>], rms: &[f64]) -> Vec<Vec<f64>> {
    d_ms.iter()
        .map(|g| {
            g.iter()
                .zip(rms)
                .map(|(dm, r)| {
                    if r.is_finite() {
                        dm / (2.0 * r)
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect()
}

/// The adjoint of one numerator's mean square through the Hurwitz closed form: `nw_bar` of the
/// (weighted) numerator, `dw_bar` of the (weighted) denominator, with buffers reused across
/// numerators (the backward sweep allocates nothing per DOF).
#[derive(Debug, Clone)]
struct Adjoint {
    deg: usize,
    v: Vec<f64>,
    w: Vec<f64>,
    work: Vec<f64>,
    nw_bar: Vec<f64>,
    dw_bar: Vec<f64>,
    den_bar: Vec<f64>,
    num_bar: Vec<f64>,
}

impl Adjoint {
    fn new(deg: usize, extra: usize) -> Self {
        let cap = deg + 1 + extra;
        Adjoint {
            deg,
            v: vec![0.0; deg],
            w: vec![0.0; deg],
            work: Vec::with_capacity(deg),
            nw_bar: Vec::with_capacity(cap),
            dw_bar: vec![0.0; deg + 1],
            den_bar: Vec::with_capacity(cap),
            num_bar: Vec::with_capacity(cap),
        }
    }

    /// `nw_bar` and `dw_bar` of the mean square `pref·Σ_j e_{deg−1−j} u_j` of numerator `nw`.
    fn numerator(
        &mut self,
        nw: &[f64],
        u: &[f64],
        lu: &crate::linalg::RealLu,
        d: &[f64],
        pref: f64,
        c: f64,
    ) {
        let deg = self.deg;
        // v_j = e_{deg−1−j}, e_m = Σ_a (−1)^a N_a N_{2m−a}.
        let len = nw.len();
        for (j, vj) in self.v.iter_mut().enumerate() {
            let m2 = 2 * (deg - 1 - j);
            // Only the index pairs (a, m2 − a) inside the numerator contribute.
            let (lo, hi) = (m2.saturating_sub(len - 1), m2.min(len - 1));
            let mut acc = 0.0;
            if lo <= hi {
                for a in lo..=hi {
                    let t = nw[a] * nw[m2 - a];
                    acc += if a % 2 == 0 { t } else { -t };
                }
            }
            *vj = acc;
        }
        let sum: f64 = self.v.iter().zip(u).map(|(a, b)| a * b).sum();
        lu.solve_transposed_into(&self.v, &mut self.w, &mut self.work);
        // ∂J/∂Nw_a = pref · Σ_j u_j · 2(−1)^a Nw_{2(deg−1−j)−a}
        self.nw_bar.clear();
        for a in 0..len {
            let sign = if a % 2 == 0 { 2.0 } else { -2.0 };
            let mut acc = 0.0;
            for (j, uj) in u.iter().enumerate() {
                let idx = 2 * (deg - 1 - j);
                if idx >= a && idx - a < len {
                    acc += uj * nw[idx - a];
                }
            }
            self.nw_bar.push(pref * sign * acc);
        }
        // ∂J/∂d_k = pref·(−Σ_{2c+1−r=k} w_r u_c) + [k = 0]·(π/d0²)·S·c, stored ascending.
        self.dw_bar.iter_mut().for_each(|x| *x = 0.0);
        for r in 0..deg {
            for (cc, uc) in u.iter().enumerate() {
                let k = 2 * cc + 1;
                if k >= r && k - r <= deg {
                    self.dw_bar[deg - (k - r)] -= pref * self.w[r] * uc;
                }
            }
        }
        self.dw_bar[deg] += PI / (d[0] * d[0]) * sum * c;
    }
}

/// The backward sweep through `Ñ_i = f·Q_i·P_{i−1}`, the products `Q_j = l_j Q_{j+1}` and the
/// minors' recursion, accumulating the adjoints of every link, diagonal and road coefficient.
#[derive(Debug, Clone)]
struct Sweep {
    n: usize,
    minors_bar: Vec<Vec<f64>>,
    q_bar: Vec<Vec<f64>>,
    lk_bar: Vec<f64>,
    lc_bar: Vec<f64>,
    z_bar: Vec<[f64; 3]>,
    f_bar: [f64; 2],
    a_bar: Vec<f64>,
    a_poly: Vec<f64>,
}

impl Sweep {
    fn new(n: usize, minors: &[Vec<f64>], qs: &[Vec<f64>]) -> Self {
        Sweep {
            n,
            minors_bar: minors.iter().map(|m| vec![0.0; m.len()]).collect(),
            q_bar: qs.iter().map(|q| vec![0.0; q.len()]).collect(),
            lk_bar: vec![0.0; n.saturating_sub(1)],
            lc_bar: vec![0.0; n.saturating_sub(1)],
            z_bar: vec![[0.0; 3]; n],
            f_bar: [0.0; 2],
            a_bar: Vec::new(),
            a_poly: Vec::new(),
        }
    }

    fn reset(&mut self) {
        for mb in self.minors_bar.iter_mut() {
            mb.iter_mut().for_each(|x| *x = 0.0);
        }
        for qb in self.q_bar.iter_mut() {
            qb.iter_mut().for_each(|x| *x = 0.0);
        }
        self.lk_bar.iter_mut().for_each(|x| *x = 0.0);
        self.lc_bar.iter_mut().for_each(|x| *x = 0.0);
        self.z_bar.iter_mut().for_each(|x| *x = [0.0; 3]);
        self.f_bar = [0.0; 2];
    }

    /// Adds the adjoint `b_bar` of `Ñ_i = (f·Q_i)·P_{i−1}`.
    fn pull(&mut self, i: usize, b_bar: &[f64], minors: &[Vec<f64>], qs: &[Vec<f64>], f: &[f64]) {
        poly_mul_into(f, &qs[i], &mut self.a_poly);
        corr_into(b_bar, &minors[i], self.a_poly.len(), &mut self.a_bar);
        corr_add(b_bar, &self.a_poly, &mut self.minors_bar[i], 1.0);
        corr_add(&self.a_bar, &qs[i], &mut self.f_bar, 1.0);
        corr_add(&self.a_bar, f, &mut self.q_bar[i], 1.0);
    }

    /// The products `Q_j` from `first` down, the denominator's adjoint `den_bar`, then the minors.
    fn finish(&mut self, first: usize, den_bar: &[f64], s: &ChainScratch<f64>, qs: &[Vec<f64>]) {
        let n = self.n;
        for j in first..n.saturating_sub(1) {
            // Q_j = l_j · Q_{j+1}
            let l = [s.lk[j], s.lc[j]];
            let mut lb = [0.0; 2];
            corr_add(&self.q_bar[j], &qs[j + 1], &mut lb, 1.0);
            self.lk_bar[j] += lb[0];
            self.lc_bar[j] += lb[1];
            let (lo, hi) = self.q_bar.split_at_mut(j + 1);
            corr_add(&lo[j], &l, &mut hi[0], 1.0);
        }
        add(&mut self.minors_bar[n], den_bar);
        for k in (0..n).rev() {
            let (lo, hi) = self.minors_bar.split_at_mut(k + 1);
            let pk_bar = &hi[0];
            if pk_bar.iter().all(|x| *x == 0.0) {
                continue;
            }
            let z = [s.kd[k], s.cd[k], s.m[k]];
            corr_add(pk_bar, &s.minors[k], &mut self.z_bar[k], 1.0);
            corr_add(pk_bar, &z, &mut lo[k], 1.0);
            if k > 0 {
                let l = [s.lk[k - 1], s.lc[k - 1]];
                let l2 = [l[0] * l[0], 2.0 * l[0] * l[1], l[1] * l[1]];
                let mut l2_bar = [0.0; 3];
                corr_add(pk_bar, &s.minors[k - 1], &mut l2_bar, -1.0);
                corr_add(pk_bar, &l2, &mut lo[k - 1], -1.0);
                let mut lb = [0.0; 2];
                corr_add(&l2_bar, &l, &mut lb, 2.0);
                self.lk_bar[k - 1] += lb[0];
                self.lc_bar[k - 1] += lb[1];
            }
        }
    }

    /// The derivative with respect to a parameter landing in `slots`.
    fn parameter(&self, slots: &[Slot]) -> f64 {
        let mut g = 0.0;
        for slot in slots {
            g += match *slot {
                Slot::K(k) => self.z_bar[k][0],
                Slot::C(k) => self.z_bar[k][1],
                Slot::M(k) => self.z_bar[k][2],
                Slot::LinkK(k) => self.lk_bar[k],
                Slot::LinkC(k) => self.lc_bar[k],
                Slot::RoadK => self.f_bar[0],
                Slot::RoadC => self.f_bar[1],
            };
        }
        g
    }
}

/// Reusable buffers of [`ChainEvaluator`] (one per thread).
#[derive(Debug, Clone)]
pub struct ChainScratch<T> {
    kd: Vec<T>,
    cd: Vec<T>,
    m: Vec<T>,
    lk: Vec<T>,
    lc: Vec<T>,
    minors: Vec<Vec<T>>,
    nums: Vec<Vec<T>>,
    q: Vec<T>,
    t1: Vec<T>,
    t2: Vec<T>,
    den: Vec<T>,
    d: Vec<T>,
    lu: HurwitzLu<T>,
    u: Vec<T>,
    y: Vec<f64>,
    out: Vec<T>,
    rnums: Vec<Vec<T>>,
    rout: Vec<T>,
    /// Per numerator (DOFs, then responses), its [`Trim`] if it is strictly proper.
    tops: Vec<Option<Trim>>,
    /// The autocorrelations of every numerator, `deg` each.
    e: Vec<T>,
    /// [`LANES`] numerators' coefficients, interleaved.
    nt: Vec<[T; LANES]>,
    /// The same with alternating signs.
    ns: Vec<[T; LANES]>,
}

impl ChainScratch<f64> {
    /// The RMS of every response of the last evaluation.
    pub fn response_rms(&self) -> Vec<f64> {
        self.rout.iter().map(|v| v.sqrt()).collect()
    }

    /// The mean square of every response of the last evaluation (their RMS without a vector).
    pub fn response_mean_squares(&self) -> &[f64] {
        &self.rout
    }
}

/// `∂(RMS_a/RMS_b)/∂p` for every parameter by the quotient rule, when both roles exist.
pub(crate) fn ratio_gradient(
    rms: &[f64],
    d_rms: &[Vec<f64>],
    a: Option<usize>,
    b: Option<usize>,
) -> Option<Vec<f64>> {
    let (a, b) = (a?, b?);
    let (ra, rb) = (rms[a], rms[b]);
    Some(
        d_rms
            .iter()
            .map(|g| (g[a] * rb - ra * g[b]) / (rb * rb))
            .collect(),
    )
}

fn white_level(road: &TemporalRoadPsd) -> Result<f64, FreqError> {
    road.white_velocity_level().ok_or(FreqError::NotWhite {
        waviness: road.road().waviness(),
    })
}

/// `out = a * b` (convolution of ascending coefficients).
#[inline(always)]
fn poly_mul_into<T: Scalar>(a: &[T], b: &[T], out: &mut Vec<T>) {
    out.clear();
    out.resize(a.len() + b.len() - 1, T::constant(0.0));
    poly_mul_add(a, b, out);
}

/// `out += a * b` for `out` of length `a.len() + b.len() − 1`: each coefficient gets its terms in
/// ascending order of `a`'s index (the order of the plain double loop, so the same bits).
#[inline(always)]
fn poly_mul_add<T: Scalar>(a: &[T], b: &[T], out: &mut [T]) {
    debug_assert_eq!(out.len() + 1, a.len() + b.len());
    match *a {
        // The chain's z (3 terms), l, l² and road coupling: coefficient by coefficient.
        [a0, a1] => small_mul_add(&[a0, a1], b, out),
        [a0, a1, a2] => small_mul_add(&[a0, a1, a2], b, out),
        _ => {
            for (i, &x) in a.iter().enumerate() {
                for (o, &y) in out[i..].iter_mut().zip(b) {
                    *o = *o + x * y;
                }
            }
        }
    }
}

/// [`poly_mul_add`] for `a` of `A` coefficients, one output coefficient at a time with its terms
/// in ascending order of `a`'s index (the double loop's order); where every term exists the
/// inner loop has no test, and the outer one runs over independent coefficients.
#[inline(always)]
fn small_mul_add<T: Scalar, const A: usize>(a: &[T; A], b: &[T], out: &mut [T]) {
    let bl = b.len();
    let edge = |m: usize, out: &mut [T]| {
        let mut acc = out[m];
        for i in m.saturating_sub(bl - 1)..=m.min(A - 1) {
            acc = acc + a[i] * b[m - i];
        }
        out[m] = acc;
    };
    if bl < A {
        (0..out.len()).for_each(|m| edge(m, out));
        return;
    }
    (0..A - 1).for_each(|m| edge(m, out));
    for (m, o) in out.iter_mut().enumerate().take(bl).skip(A - 1) {
        let mut acc = *o;
        for (i, &ai) in a.iter().enumerate() {
            acc = acc + ai * b[m - i];
        }
        *o = acc;
    }
    (bl..out.len()).for_each(|m| edge(m, out));
}

/// The Hurwitz matrix `H_{rc} = d_{2c+1−r}` (row-major, `n × n`) of the descending coefficients
/// `d_0 … d_n`, zero where the index falls outside them.
fn hurwitz_matrix<T: Scalar>(d: &[T], h: &mut Vec<T>) {
    let n = d.len() - 1;
    h.clear();
    h.resize(n * n, T::constant(0.0));
    for r in 0..n {
        for c in 0..n {
            let k = 2 * c + 1;
            if k >= r && k - r <= n {
                h[r * n + c] = d[k - r];
            }
        }
    }
}

/// The Hurwitz matrix of a denominator factored by LU with partial pivoting on the values, and
/// `H u = e_0` solved, on the rows' spans: row `r` of `H_{rc} = d_{2c+1−r}` is nonzero only in
/// columns `⌊r/2⌋ ..= ⌊(n+r−1)/2⌋`, an elimination step widens a row at most to its pivot row's
/// span, and a row is interchanged with its span. Outside the spans the dense elimination
/// ([`crate::linalg::gepp_in_place`], the oracle in `reference`) subtracts products with exact
/// zeros, which change nothing (no entry of this matrix is a negative zero: its coefficients
/// are positive and elimination only subtracts); so the factors and `u` are the same, bit for bit,
/// and the loops skip about half the work.
#[derive(Debug, Clone)]
struct HurwitzLu<T> {
    n: usize,
    /// The factors, row-major `n × n`: unit-lower multipliers below the diagonal, `U` on and above
    /// it, rows interchanged as a whole.
    h: Vec<T>,
    /// The row interchanged with row `k` at step `k`.
    piv: Vec<usize>,
    /// Per (interchanged) row, its first column that may be nonzero.
    first: Vec<usize>,
    /// Per row, its last column that may be nonzero.
    last: Vec<usize>,
}

impl<T: Scalar> HurwitzLu<T> {
    fn with_capacity(cap: usize) -> Self {
        HurwitzLu {
            n: 0,
            h: Vec::with_capacity(cap * cap),
            piv: Vec::with_capacity(cap),
            first: Vec::with_capacity(cap),
            last: Vec::with_capacity(cap),
        }
    }

    /// Factors the Hurwitz matrix of the descending coefficients `d` and solves `H u = e_0` into
    /// `u`. Fails if `D` is not stable enough to pivot (a zero pivot).
    fn factor_solve(&mut self, d: &[T], u: &mut Vec<T>) -> Result<(), FreqError> {
        let n = d.len() - 1;
        self.n = n;
        self.first.clear();
        self.first.extend((0..n).map(|r| r / 2));
        self.last.clear();
        self.last
            .extend((0..n).map(|r| ((n + r - 1) / 2).min(n - 1)));
        // H_{rc} = d_{2c+1−r} on the spans ([`hurwitz_matrix`] without the tests of every entry).
        self.h.clear();
        self.h.resize(n * n, T::constant(0.0));
        for (r, row) in self.h.chunks_exact_mut(n).enumerate() {
            for c in self.first[r]..=self.last[r] {
                row[c] = d[2 * c + 1 - r];
            }
        }
        u.clear();
        u.resize(n, T::constant(0.0));
        u[0] = T::constant(1.0);
        self.piv.clear();
        for k in 0..n {
            let p = self.pivot(k)?;
            self.interchange(k, p, u);
            self.eliminate(k, u);
        }
        self.back_substitute(u);
        Ok(())
    }

    /// The row of the largest `|value|` in column `k` at or below row `k` (the first of equals).
    fn pivot(&self, k: usize) -> Result<usize, FreqError> {
        let (n, h) = (self.n, &self.h);
        let mut p = k;
        for i in k + 1..n {
            if h[i * n + k].value().abs() > h[p * n + k].value().abs() {
                p = i;
            }
        }
        if h[p * n + k].value() == 0.0 {
            return Err(FreqError::Defective);
        }
        Ok(p)
    }

    /// Interchanges rows `k` and `p` (their spans, with the multipliers left of them) and `u`'s.
    fn interchange(&mut self, k: usize, p: usize, u: &mut [T]) {
        self.piv.push(p);
        if p == k {
            return;
        }
        let n = self.n;
        let width = self.last[k].max(self.last[p]) + 1;
        let (above, below) = self.h.split_at_mut(p * n);
        above[k * n..k * n + width].swap_with_slice(&mut below[..width]);
        u.swap(k, p);
        self.first.swap(k, p);
        self.last.swap(k, p);
    }

    /// Step `k`: every lower row with a nonzero in column `k` minus its multiple of row `k`, on row
    /// `k`'s span; the multiplier stored in its place (a row whose multiplier underflows to zero
    /// is left as it is, as the dense elimination leaves it).
    fn eliminate(&mut self, k: usize, u: &mut [T]) {
        let (n, last) = (self.n, self.last[k]);
        let (upper, lower) = self.h.split_at_mut((k + 1) * n);
        let pivot_row = &upper[k * n..];
        let (pivot, span) = (pivot_row[k], &pivot_row[k + 1..=last]);
        let uk = u[k];
        for (i, row) in (k + 1..n).zip(lower.chunks_exact_mut(n)) {
            let hik = row[k];
            if hik.value() == 0.0 {
                continue;
            }
            let f = hik / pivot;
            if f.value() == 0.0 {
                continue;
            }
            for (x, &y) in row[k + 1..=last].iter_mut().zip(span) {
                *x = *x - f * y;
            }
            u[i] = u[i] - f * uk;
            row[k] = f;
            self.last[i] = self.last[i].max(last);
        }
    }

    /// `U u = (the eliminated right-hand side)`, in place, on the rows' spans.
    fn back_substitute(&self, u: &mut [T]) {
        let n = self.n;
        for k in (0..n).rev() {
            let row = &self.h[k * n..(k + 1) * n];
            let mut acc = u[k];
            for (x, &y) in row[k + 1..=self.last[k]].iter().zip(&u[k + 1..]) {
                acc = acc - *x * y;
            }
            u[k] = acc / row[k];
        }
    }

    /// `H x = b` with the factors (values only), in place: [`crate::linalg::solve_factored`] on
    /// the rows' spans.
    fn solve_values(&self, x: &mut [f64]) {
        let n = self.n;
        for (k, &p) in self.piv.iter().enumerate() {
            x.swap(k, p);
        }
        for i in 0..n {
            let (row, f) = (&self.h[i * n..i * n + i], self.first[i]);
            let mut acc = x[i];
            for (l, &xk) in row[f..].iter().zip(&x[f..]) {
                acc -= l.value() * xk;
            }
            x[i] = acc;
        }
        for k in (0..n).rev() {
            let row = &self.h[k * n..(k + 1) * n];
            let mut acc = x[k];
            for (r, &xj) in row[k + 1..=self.last[k]].iter().zip(&x[k + 1..]) {
                acc -= r.value() * xj;
            }
            x[k] = acc / row[k].value();
        }
    }
}

/// The probe of the Hurwitz solve's conditioning: `y = H⁻¹ (σ ∘ |H||u|)` with alternating signs
/// `σ_i = (−1)^i`. For a result `J = ẽᵀu`, GEPP's backward error `|δH| ≲ n ε |H|` moves it by
/// `δJ = −wᵀ δH u`, `w = H⁻ᵀ ẽ`, at most `n ε |w|ᵀ|H||u|`; and `ẽᵀ y = Σ_i w_i (|H||u|)_i σ_i` is that
/// bound whenever the terms alternate in sign, which the Hurwitz matrix's alternation of odd and
/// even coefficients makes them do (checked against the exact bound for the presets, weighted and
/// not, and lightly damped chains: equal, or smaller only where the bound is far above the actual
/// error). One solve instead of one per DOF (a small-sample estimate, Kenney–Laub).
fn condition_probe<T: Scalar>(d: &[T], lu: &HurwitzLu<T>, u: &[T], y: &mut Vec<f64>) {
    let n = d.len() - 1;
    y.clear();
    for r in 0..n {
        // H_rc = d_{2c+1−r} for 0 ≤ 2c + 1 − r ≤ n.
        let c0 = r.saturating_sub(1).div_ceil(2);
        let c1 = ((n + r - 1) / 2).min(n - 1);
        let mut acc = 0.0;
        for c in c0..=c1 {
            acc += d[2 * c + 1 - r].value().abs() * u[c].value().abs();
        }
        y.push(if r % 2 == 0 { acc } else { -acc });
    }
    lu.solve_values(y);
}

/// `c = a * b` (convolution).
fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    poly_mul_into(a, b, &mut out);
    out
}

/// The adjoint of `a` in `c = a * b` (`ā_i = Σ_j c̄_{i+j} b_j`, `a` of length `len`), into a
/// reused buffer.
fn corr_into(c_bar: &[f64], b: &[f64], len: usize, out: &mut Vec<f64>) {
    out.clear();
    out.resize(len, 0.0);
    corr_add(c_bar, b, out, 1.0);
}

/// `a_bar += scale · (adjoint of a in c = a * b)`, for `a` of length `a_bar.len()`.
fn corr_add(c_bar: &[f64], b: &[f64], a_bar: &mut [f64], scale: f64) {
    for (i, ab) in a_bar.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (j, bj) in b.iter().enumerate() {
            if let Some(cb) = c_bar.get(i + j) {
                acc += cb * bj;
            }
        }
        *ab += scale * acc;
    }
}

fn add(a: &mut [f64], b: &[f64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}
