//! The gradient of a few chosen outputs of the chain closed form, planned once and evaluated on a
//! reused scratch: what an optimiser needs at every step (its objective's and constraints'
//! metrics with respect to the parameters it varies), without the adjoint of every DOF and
//! response that [`ChainEvaluator::gradient`] computes, and without allocation per call.
//!
//! The arithmetic of each selected entry is that of [`ChainEvaluator::gradient`] (the same
//! forward evaluation, Hurwitz factorisation, transposed solve and backward sweep, in the same
//! order), so the two agree to the last bit; `gradient` stays as the all-outputs form and its
//! oracle, with [`ChainEvaluator::gradient_forward`] (dual numbers) above both.
use std::f64::consts::PI;

use ride_iso::TemporalRoadPsd;

use super::{
    corr_into, hurwitz_matrix, poly_mul_into, white_level, Adjoint, ChainEvaluator, ChainScratch,
    Slot, Sweep,
};
use crate::linalg::RealLu;
use crate::FreqError;

/// One output of a [`ChainEvaluator`] (its metrics as [`super::ExactMetrics`] names them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChainOutput {
    /// RMS acceleration of a DOF (m/s², weighted when the evaluator is).
    Rms(usize),
    /// SEAT: RMS of the seat surface over that of the seat base.
    Seat,
    /// STHT: RMS of the head over that of the seat surface.
    Stht,
    /// RMS of the evaluator's response of this index, in its unit.
    Response(usize),
}

/// Why a [`SelectedGradient`] cannot be planned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SelectionError {
    /// A DOF index beyond the model's DOFs.
    Dof {
        /// The index asked for.
        index: usize,
        /// Number of DOFs.
        dofs: usize,
    },
    /// A response index beyond the evaluator's responses.
    Response {
        /// The index asked for.
        index: usize,
        /// Number of responses.
        responses: usize,
    },
    /// A parameter index beyond the model's parameters.
    Parameter {
        /// The index asked for.
        index: usize,
        /// Number of parameters.
        parameters: usize,
    },
    /// SEAT or STHT of a model without the roles they need.
    Roles {
        /// `seat` or `stht`.
        output: &'static str,
    },
}

impl std::fmt::Display for SelectionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SelectionError::Dof { index, dofs } => {
                write!(f, "DOF {index} selected of a model with {dofs} DOFs")
            }
            SelectionError::Response { index, responses } => write!(
                f,
                "response {index} selected of an evaluator with {responses} responses"
            ),
            SelectionError::Parameter { index, parameters } => write!(
                f,
                "parameter {index} selected of a model with {parameters} parameters"
            ),
            SelectionError::Roles { output } => {
                write!(f, "{output} selected of a model without its roles")
            }
        }
    }
}

impl std::error::Error for SelectionError {}

/// Values and derivatives of chosen outputs with respect to chosen parameters, planned once.
#[derive(Debug, Clone)]
pub struct SelectedGradient {
    evaluator: ChainEvaluator,
    outputs: Vec<ChainOutput>,
    params: Vec<usize>,
    /// The DOFs whose mean square's adjoint the outputs read, ascending.
    dofs: Vec<usize>,
    /// The responses whose adjoint the outputs read, ascending.
    responses: Vec<usize>,
}

/// Reused buffers of [`SelectedGradient::evaluate`], and its results.
#[derive(Debug, Clone)]
pub struct SelectedScratch {
    chain: ChainScratch<f64>,
    qs: Vec<Vec<f64>>,
    h: Vec<f64>,
    lu: RealLu,
    e0: Vec<f64>,
    u: Vec<f64>,
    adj: Adjoint,
    sweep: Option<Sweep>,
    ntilde: Vec<Vec<f64>>,
    nt_bar: Vec<Vec<f64>>,
    road_bar: Vec<f64>,
    gains: Vec<f64>,
    /// `∂ms/∂p` of `dofs` then `responses`, one row of the selected parameters each.
    d_ms: Vec<f64>,
    values: Vec<f64>,
    derivatives: Vec<f64>,
    /// Number of selected parameters (the length of a row of `derivatives`).
    params: usize,
}

impl SelectedScratch {
    /// The outputs' values at the last evaluation, in the plan's order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// `∂output/∂p_k` of output `i` for each selected parameter `k`, at the last evaluation.
    ///
    /// # Panics
    /// If `i` is not an index of the plan's outputs.
    pub fn derivatives(&self, i: usize) -> &[f64] {
        &self.derivatives[i * self.params..(i + 1) * self.params]
    }
}

impl SelectedGradient {
    /// Plans the derivatives of `outputs` with respect to the parameters `params` (indices into the
    /// model's parameter vector) for `evaluator`, which the plan keeps a copy of.
    pub fn new(
        evaluator: &ChainEvaluator,
        outputs: &[ChainOutput],
        params: &[usize],
    ) -> Result<Self, SelectionError> {
        let (n, nr, np) = (
            evaluator.n,
            evaluator.responses.len(),
            evaluator.slots.len(),
        );
        if let Some(&index) = params.iter().find(|&&k| k >= np) {
            return Err(SelectionError::Parameter {
                index,
                parameters: np,
            });
        }
        let roles = evaluator.roles;
        let (mut dofs, mut responses) = (Vec::new(), Vec::new());
        for &o in outputs {
            match o {
                ChainOutput::Rms(index) if index >= n => {
                    return Err(SelectionError::Dof { index, dofs: n })
                }
                ChainOutput::Rms(d) => dofs.push(d),
                ChainOutput::Response(index) if index >= nr => {
                    return Err(SelectionError::Response {
                        index,
                        responses: nr,
                    })
                }
                ChainOutput::Response(r) => responses.push(r),
                ChainOutput::Seat => match roles.seat_surface.zip(roles.seat_base) {
                    Some((a, b)) => dofs.extend([a, b]),
                    None => return Err(SelectionError::Roles { output: "seat" }),
                },
                ChainOutput::Stht => match roles.head.zip(roles.seat_surface) {
                    Some((a, b)) => dofs.extend([a, b]),
                    None => return Err(SelectionError::Roles { output: "stht" }),
                },
            }
        }
        for v in [&mut dofs, &mut responses] {
            v.sort_unstable();
            v.dedup();
        }
        Ok(SelectedGradient {
            evaluator: evaluator.clone(),
            outputs: outputs.to_vec(),
            params: params.to_vec(),
            dofs,
            responses,
        })
    }

    /// The evaluator the plan was made for.
    pub fn evaluator(&self) -> &ChainEvaluator {
        &self.evaluator
    }

    /// The scratch of [`SelectedGradient::evaluate`] (one per thread).
    pub fn scratch(&self) -> SelectedScratch {
        let ev = &self.evaluator;
        let n = ev.n;
        let chain = ev.scratch::<f64>();
        let wdeg = ev.weighting.as_ref().map_or(0, |(_, d)| d.len() - 1);
        let deg = 2 * n + wdeg;
        let rows = self.dofs.len() + self.responses.len();
        SelectedScratch {
            chain,
            qs: vec![Vec::with_capacity(n); n],
            h: Vec::with_capacity(deg * deg),
            lu: RealLu::empty(),
            e0: Vec::with_capacity(deg),
            u: Vec::with_capacity(deg),
            adj: Adjoint::new(deg, 2 * n + 1),
            sweep: None,
            ntilde: vec![Vec::with_capacity(2 * n + 1); n],
            nt_bar: vec![Vec::with_capacity(2 * n + 1); n],
            road_bar: Vec::with_capacity(2 * n + 1),
            gains: vec![0.0; ev.slots.len()],
            d_ms: vec![0.0; rows * self.params.len()],
            values: vec![0.0; self.outputs.len()],
            derivatives: vec![0.0; self.outputs.len() * self.params.len()],
            params: self.params.len(),
        }
    }

    /// The outputs and their derivatives at `p` (the full parameter vector, model order) for the
    /// white-velocity road `road`, into `s` ([`SelectedScratch::values`],
    /// [`SelectedScratch::derivatives`]): entry for entry those of [`ChainEvaluator::gradient`],
    /// bit for bit, with its errors.
    pub fn evaluate(
        &self,
        p: &[f64],
        road: &TemporalRoadPsd,
        s: &mut SelectedScratch,
    ) -> Result<(), FreqError> {
        let ev = &self.evaluator;
        let level = white_level(road)?;
        ev.check(p)?;
        ev.mean_squares_into(p, level, &mut s.chain)?;
        self.forward(s)?;
        let c = level / (4.0 * PI);
        let pref = -(PI / s.chain.d[0]) * c;
        for (row, &i) in self.dofs.iter().enumerate() {
            self.dof_row(row, i, p, pref, c, s);
        }
        if !self.responses.is_empty() {
            self.unweighted_numerators(p, s);
        }
        for (k, &r) in self.responses.iter().enumerate() {
            self.response_row(self.dofs.len() + k, r, p, pref, c, s);
        }
        self.outputs_into(s);
        Ok(())
    }

    /// The forward intermediates the chain scratch does not keep (`Q_i`), the Hurwitz factors and
    /// `u = H⁻¹ e_0`.
    fn forward(&self, s: &mut SelectedScratch) -> Result<(), FreqError> {
        let n = self.evaluator.n;
        let ch = &s.chain;
        s.qs[n - 1].clear();
        s.qs[n - 1].push(1.0);
        for i in (0..n.saturating_sub(1)).rev() {
            let (lo, hi) = s.qs.split_at_mut(i + 1);
            poly_mul_into(&[ch.lk[i], ch.lc[i]], &hi[0], &mut lo[i]);
        }
        let deg = ch.d.len() - 1;
        hurwitz_matrix(&ch.d, &mut s.h);
        if !s.lu.refactor(deg, &s.h) {
            return Err(FreqError::Defective);
        }
        s.e0.clear();
        s.e0.resize(deg, 0.0);
        s.e0[0] = 1.0;
        s.lu.solve_into(&s.e0, &mut s.u);
        if s.sweep.is_none() {
            s.sweep = Some(Sweep::new(n, &ch.minors, &s.qs));
        }
        Ok(())
    }

    /// The weighting's numerator and denominator (`[1]`, `[1]` without one).
    fn weighting(&self) -> (&[f64], &[f64]) {
        match &self.evaluator.weighting {
            Some((a, b)) => (a, b),
            None => (&[1.0], &[1.0]),
        }
    }

    /// Row `row` of `d_ms`: `∂ms_i/∂p` of DOF `i` (NaN where its RMS diverges).
    fn dof_row(&self, row: usize, i: usize, p: &[f64], pref: f64, c: f64, s: &mut SelectedScratch) {
        let ev = &self.evaluator;
        let n = ev.n;
        let np = self.params.len();
        let out = &mut s.d_ms[row * np..(row + 1) * np];
        let ch = &s.chain;
        if !ch.out[i].is_finite() {
            out.fill(f64::NAN);
            return;
        }
        let (wn, wd) = self.weighting();
        let (rk, rc) = ev.road_coefficients(p);
        let adj = &mut s.adj;
        adj.numerator(&ch.nums[i], &s.u, &s.lu, &ch.d, pref, c);
        corr_into(&adj.dw_bar, wd, ch.minors[n].len(), &mut adj.den_bar);
        let len = ch.nums[i].len() + 1 - wn.len();
        corr_into(&adj.nw_bar, wn, len, &mut adj.num_bar);
        let sweep = s.sweep.as_mut().expect("made by forward");
        sweep.reset();
        sweep.pull(i, &adj.num_bar[1..], &ch.minors, &s.qs, &[rk, rc]);
        sweep.finish(i, &adj.den_bar, ch, &s.qs);
        for (g, &j) in out.iter_mut().zip(&self.params) {
            let slots = &ev.slots[j];
            *g = sweep.parameter(slots);
            // A zero road damper at the road DOF, unweighted: the slope diverges.
            if ev.weighting.is_none() && i == n - 1 && rc == 0.0 && slots.contains(&Slot::RoadC) {
                *g = f64::INFINITY;
            }
        }
    }

    /// The unweighted `Ñ_i = f·Q_i·P_{i−1}` the responses read.
    fn unweighted_numerators(&self, p: &[f64], s: &mut SelectedScratch) {
        let (rk, rc) = self.evaluator.road_coefficients(p);
        let mut t = std::mem::take(&mut s.road_bar);
        for (i, nt) in s.ntilde.iter_mut().enumerate() {
            poly_mul_into(&[rk, rc], &s.qs[i], &mut t);
            poly_mul_into(&t, &s.chain.minors[i], nt);
        }
        s.road_bar = t;
        for (bar, v) in s.nt_bar.iter_mut().zip(&s.ntilde) {
            bar.clear();
            bar.resize(v.len(), 0.0);
        }
    }

    /// Row `row` of `d_ms`: `∂ms_r/∂p` of response `r`, by the adjoint of `N_R/s`, of every `Ñ_i`
    /// it reads and of its gains (NaN where its RMS diverges).
    fn response_row(
        &self,
        row: usize,
        r: usize,
        p: &[f64],
        pref: f64,
        c: f64,
        s: &mut SelectedScratch,
    ) {
        let ev = &self.evaluator;
        let n = ev.n;
        let np = self.params.len();
        let resp = &ev.responses[r];
        let ch = &s.chain;
        let out = &mut s.d_ms[row * np..(row + 1) * np];
        if !ch.rout[r].is_finite() {
            out.fill(f64::NAN);
            return;
        }
        let (wn, wd) = self.weighting();
        let (rk, rc) = ev.road_coefficients(p);
        let adj = &mut s.adj;
        adj.numerator(&ch.rnums[r], &s.u, &s.lu, &ch.d, pref, c);
        corr_into(&adj.dw_bar, wd, ch.minors[n].len(), &mut adj.den_bar);
        // The response's weighting factor: W_n (acceleration) or W_d (cancels with D's).
        let wr = if resp.weighted { wn } else { wd };
        let unweighted_len = ch.rnums[r].len() + 1 - wr.len();
        corr_into(&adj.nw_bar, wr, unweighted_len, &mut adj.num_bar);
        s.nt_bar.iter_mut().for_each(|v| v.fill(0.0));
        s.road_bar.clear();
        s.road_bar.resize(ch.minors[n].len(), 0.0);
        s.gains.fill(0.0);
        let bars = (&mut s.nt_bar[..], &mut s.road_bar[..], &mut s.gains[..]);
        resp.spread_adjoint(p, &adj.num_bar, (&s.ntilde, &ch.minors[n]), bars);
        let sweep = s.sweep.as_mut().expect("made by forward");
        sweep.reset();
        let mut first = n;
        for (dof, b) in s.nt_bar.iter().enumerate() {
            if b.iter().any(|x| *x != 0.0) {
                first = first.min(dof);
                sweep.pull(dof, b, &ch.minors, &s.qs, &[rk, rc]);
            }
        }
        super::add(&mut adj.den_bar, &s.road_bar);
        sweep.finish(first, &adj.den_bar, ch, &s.qs);
        for (g, &j) in out.iter_mut().zip(&self.params) {
            let slots = &ev.slots[j];
            *g = sweep.parameter(slots) + s.gains[j];
            if rc == 0.0 && slots.contains(&Slot::RoadC) && ev.slope_diverges(resp, j) {
                *g = f64::INFINITY;
            }
        }
    }

    /// The outputs' values and derivatives from the mean squares and their rows of `d_ms`, by the
    /// arithmetic of `metrics`, `to_rms_gradient` and `ratio_gradient`.
    fn outputs_into(&self, s: &mut SelectedScratch) {
        let np = self.params.len();
        let roles = self.evaluator.roles;
        let ch = &s.chain;
        let dof_row = |d: usize| self.dofs.binary_search(&d).expect("planned");
        let resp_row =
            |r: usize| self.dofs.len() + self.responses.binary_search(&r).expect("planned");
        // ∂RMS = ∂(ms)/(2 RMS); NaN where the RMS diverges.
        let d_rms = |row: usize, rms: f64, k: usize| {
            if rms.is_finite() {
                s.d_ms[row * np + k] / (2.0 * rms)
            } else {
                f64::NAN
            }
        };
        for (o, &output) in self.outputs.iter().enumerate() {
            let out = &mut s.derivatives[o * np..(o + 1) * np];
            s.values[o] = match output {
                ChainOutput::Rms(d) => {
                    let rms = ch.out[d].sqrt();
                    for (k, g) in out.iter_mut().enumerate() {
                        *g = d_rms(dof_row(d), rms, k);
                    }
                    rms
                }
                ChainOutput::Response(r) => {
                    let rms = ch.rout[r].sqrt();
                    for (k, g) in out.iter_mut().enumerate() {
                        *g = d_rms(resp_row(r), rms, k);
                    }
                    rms
                }
                ChainOutput::Seat | ChainOutput::Stht => {
                    let (a, b) = if output == ChainOutput::Seat {
                        (roles.seat_surface, roles.seat_base)
                    } else {
                        (roles.head, roles.seat_surface)
                    };
                    let (a, b) = (a.expect("planned"), b.expect("planned"));
                    let (ra, rb) = (ch.out[a].sqrt(), ch.out[b].sqrt());
                    for (k, g) in out.iter_mut().enumerate() {
                        let (ga, gb) = (d_rms(dof_row(a), ra, k), d_rms(dof_row(b), rb, k));
                        *g = (ga * rb - ra * gb) / (rb * rb);
                    }
                    ra / rb
                }
            };
        }
    }
}
