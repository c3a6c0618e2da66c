//! Spectral ride-comfort metrics on a stationary random road.
//!
//! The mean square acceleration of DOF `d` over a band is `∫ (2πf)⁴ |H_d(j2πf)|² G_y(f) df`.
//! [`SpectralPlan`] integrates it for all DOFs at once by vector-valued adaptive Gauss–Kronrod
//! (7/15 points) quadrature in `u = ln f`, with the band split at every modal frequency inside it, and
//! bisects the interval with the largest error estimate until every DOF meets the relative tolerance.
//! The error estimate `|K15 − G7|` is conservative for these smooth integrands.
//!
//! With an ISO 2631-1 weighting ([`SpectralOptions::weighting`]) the PSD is multiplied by `|W(j2πf)|²`
//! and the weighting's corner frequencies join the breakpoints.
//!
//! `Band::Full` means `(0, ∞)`: with waviness 2 it is computed in closed form, unweighted by the
//! pole–residue sum ([`crate::exact`]) and weighted, for a chain, by [`crate::closed`];
//! otherwise by quadrature over `[f_lo, f_hi]` = `[10⁻³, 10⁴] ×` the modal frequency range, plus the
//! low-frequency tail in closed form (`H → 1`) and the high-frequency tail of the fitted power law.
use num_complex::Complex64 as C64;
use ride_iso::{TemporalRoadPsd, Weighting, WeightingCurve};
use ride_model::{Model, Roles};

use crate::closed::ChainEvaluator;
use crate::{exact, DirectScratch, DirectSolver, FreqError, ModalForm};

/// A frequency band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Band {
    /// `[f1_hz, f2_hz]`.
    Hz {
        /// Lower edge, Hz.
        f1_hz: f64,
        /// Upper edge, Hz.
        f2_hz: f64,
    },
    /// `(0, ∞)`.
    Full,
}

impl Band {
    /// The default band of `ride spectral`: 0.5–80 Hz (ISO 2631-1's range for health and comfort).
    pub const DEFAULT: Band = Band::Hz {
        f1_hz: 0.5,
        f2_hz: 80.0,
    };
}

/// How a spectral result was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integration {
    /// Adaptive quadrature.
    Quadrature,
    /// Closed form from the pole–residue sum (white road velocity).
    ClosedForm,
}

/// Options of a spectral evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralOptions {
    /// The band.
    pub band: Band,
    /// Target relative error of each mean square (the RMS error is half of it).
    pub rel_tol: f64,
    /// Cap on the number of quadrature intervals.
    pub max_intervals: usize,
    /// ISO 2631-1 frequency weighting applied to every acceleration PSD (`None`: unweighted).
    pub weighting: Option<WeightingCurve>,
}

impl Default for SpectralOptions {
    fn default() -> Self {
        SpectralOptions {
            band: Band::DEFAULT,
            rel_tol: 1e-8,
            max_intervals: 2000,
            weighting: None,
        }
    }
}

/// RMS accelerations of every DOF and the seed paper's transmissibility metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralResult {
    /// RMS acceleration per DOF (DOF order), m/s².
    pub rms_m_s2: Vec<f64>,
    /// Estimated relative error of each RMS value (0 for the closed form up to rounding).
    pub rms_rel_error: Vec<f64>,
    /// SEAT = RMS(seat surface)/RMS(seat base), when the model has both roles.
    pub seat: Option<f64>,
    /// STHT = RMS(head)/RMS(seat surface), when the model has both roles.
    pub stht: Option<f64>,
    /// How it was integrated.
    pub integration: Integration,
    /// Number of frequencies at which `H` was evaluated.
    pub evaluations: usize,
    /// Number of quadrature intervals at the end.
    pub intervals: usize,
    /// True when every DOF met the tolerance.
    pub converged: bool,
}

// Gauss–Kronrod 7/15 nodes and weights (QUADPACK qk15), abscissae on [−1, 1] as ± pairs.
pub(crate) const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
pub(crate) const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
// Gauss 7-point weights for XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// A spectral evaluator planned once for a model and reused for any road and band.
#[derive(Debug, Clone)]
pub struct SpectralPlan {
    n: usize,
    solver: DirectSolver,
    modal: ModalForm,
    roles: Roles,
    dof_names: Vec<String>,
    /// Damped modal frequencies, Hz, ascending: the breakpoints of the quadrature.
    breaks_hz: Vec<f64>,
    scratch: DirectScratch,
    h: Vec<C64>,
    /// The 15 Kronrod nodes' ω and `H` there (15 × n), for one batched solve per interval.
    nodes_omega: [f64; 15],
    nodes_h: Vec<C64>,
    // Interval pool: a, b, then n values and n errors each.
    segs: Vec<f64>,
    tmp: Vec<f64>,
    /// The model, when the polynomial closed form applies to it (a chain with the road at its end).
    chain_closed: Option<Model>,
}

impl SpectralPlan {
    /// Plans the evaluator; refuses a model with a pole on or right of the imaginary axis.
    pub fn new(model: &Model) -> Result<Self, FreqError> {
        let modal = ModalForm::new(model)?;
        if !modal.is_stable() {
            let p = modal.least_damped_pole();
            return Err(FreqError::Unstable {
                pole_re: p.re,
                pole_im: p.im,
            });
        }
        let mut breaks_hz: Vec<f64> = modal
            .poles()
            .iter()
            .filter(|p| p.im > 0.0)
            .map(|p| p.im / (2.0 * std::f64::consts::PI))
            .collect();
        breaks_hz.sort_by(f64::total_cmp);
        let solver = DirectSolver::new(&model.assemble());
        let n = model.len();
        Ok(SpectralPlan {
            n,
            scratch: solver.scratch(),
            solver,
            modal,
            roles: model.roles(),
            dof_names: model.dof_names().iter().map(|s| s.to_string()).collect(),
            breaks_hz,
            h: vec![C64::new(0.0, 0.0); n],
            nodes_omega: [0.0; 15],
            nodes_h: vec![C64::new(0.0, 0.0); 15 * n],
            segs: Vec::new(),
            tmp: vec![0.0; 2 * n],
            chain_closed: ChainEvaluator::new(model, None).ok().map(|_| model.clone()),
        })
    }

    /// The intervals `(ln f_a, ln f_b)` of the last quadrature, in pool order (for integrating other
    /// quantities, e.g. derivatives, on the partition the values converged on).
    pub fn last_partition(&self) -> Vec<(f64, f64)> {
        let stride = 2 + 2 * self.n;
        self.segs
            .chunks_exact(stride)
            .map(|s| (s[0], s[1]))
            .collect()
    }

    /// The modal form the plan was built on.
    pub fn modal(&self) -> &ModalForm {
        &self.modal
    }

    /// The one-sided acceleration PSD of every DOF at `frequency_hz`, (m/s²)²/Hz, into `out`.
    pub fn acceleration_psd(&mut self, road: &TemporalRoadPsd, frequency_hz: f64, out: &mut [f64]) {
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let gy = road.displacement_m2_hz(frequency_hz);
        self.solver
            .solve_with(omega, &mut self.h, &mut self.scratch);
        let w4 = omega * omega * omega * omega;
        for (o, h) in out.iter_mut().zip(&self.h) {
            *o = w4 * h.norm_sqr() * gy;
        }
    }

    /// Evaluates every DOF's RMS acceleration and SEAT/STHT.
    pub fn evaluate(
        &mut self,
        road: &TemporalRoadPsd,
        options: &SpectralOptions,
    ) -> Result<SpectralResult, FreqError> {
        let weighting = options.weighting.map(Weighting::new);
        let result = match options.band {
            Band::Full if road.white_velocity_level().is_some() && weighting.is_none() => {
                let names: Vec<&str> = self.dof_names.iter().map(String::as_str).collect();
                let ms = exact::mean_square_white_velocity(&self.modal, road, Band::Full, &names)?;
                self.finish(&ms, vec![0.0; self.n], Integration::ClosedForm, 0, 0, true)
            }
            Band::Full if road.white_velocity_level().is_some() && self.chain_closed.is_some() => {
                // Weighted, white road velocity, a chain: the exact polynomial closed form.
                let ev = ChainEvaluator::new(
                    self.chain_closed.as_ref().expect("checked"),
                    options.weighting,
                )?;
                let m = ev.evaluate(ev.nominal(), road)?;
                let ms: Vec<f64> = m.rms_m_s2.iter().map(|r| r * r).collect();
                self.finish(&ms, vec![0.0; self.n], Integration::ClosedForm, 0, 0, true)
            }
            Band::Full => self.full_band_quadrature(road, options, weighting.as_ref())?,
            Band::Hz { f1_hz, f2_hz } => {
                if !(f1_hz > 0.0 && f1_hz < f2_hz && f2_hz.is_finite()) {
                    return Err(FreqError::Band { f1_hz, f2_hz });
                }
                let (ms, err, evals, segs, ok) =
                    self.quadrature(road, f1_hz, f2_hz, options, weighting.as_ref())?;
                self.finish(&ms, err, Integration::Quadrature, evals, segs, ok)
            }
        };
        Ok(result)
    }

    fn finish(
        &self,
        ms: &[f64],
        ms_err: Vec<f64>,
        integration: Integration,
        evaluations: usize,
        intervals: usize,
        converged: bool,
    ) -> SpectralResult {
        let rms: Vec<f64> = ms.iter().map(|v| v.sqrt()).collect();
        let rel: Vec<f64> = ms
            .iter()
            .zip(&ms_err)
            .map(|(v, e)| if *v > 0.0 { 0.5 * e / v } else { 0.0 })
            .collect();
        let ratio = |a: Option<usize>, b: Option<usize>| match (a, b) {
            (Some(a), Some(b)) => Some(rms[a] / rms[b]),
            _ => None,
        };
        SpectralResult {
            seat: ratio(self.roles.seat_surface, self.roles.seat_base),
            stht: ratio(self.roles.head, self.roles.seat_surface),
            rms_m_s2: rms,
            rms_rel_error: rel,
            integration,
            evaluations,
            intervals,
            converged,
        }
    }

    fn full_band_quadrature(
        &mut self,
        road: &TemporalRoadPsd,
        options: &SpectralOptions,
        weighting: Option<&Weighting>,
    ) -> Result<SpectralResult, FreqError> {
        let w = road.road().waviness();
        let lo = self.breaks_hz.first().copied().unwrap_or(1.0) * 1e-3;
        let hi = self
            .modal
            .poles()
            .iter()
            .map(|p| p.norm() / (2.0 * std::f64::consts::PI))
            .fold(0.0, f64::max)
            * 1e4;
        let (mut ms, mut err, evals, segs, ok) =
            self.quadrature(road, lo, hi, options, weighting)?;
        let n = self.n;
        // Low tail: H → 1, PSD → (2π)⁴ G f^(4−w); ∫₀^lo = (2π)⁴ G lo^(5−w)/(5−w) (needs w < 5).
        // A weighting's high-pass makes it smaller still; |W(lo)|² bounds it.
        let g = road.displacement_coefficient();
        let gain = weighting.map_or(1.0, |wt| wt.magnitude_squared(lo));
        let low = gain * (2.0 * std::f64::consts::PI).powi(4) * g * lo.powf(5.0 - w) / (5.0 - w);
        // High tail: fit PSD ∝ f^(−p) from hi/2 and hi; ∫_hi^∞ = PSD(hi)·hi/(p − 1).
        let mut at_hi = vec![0.0; n];
        let mut at_half = vec![0.0; n];
        self.acceleration_psd(road, hi, &mut at_hi);
        self.acceleration_psd(road, hi / 2.0, &mut at_half);
        if let Some(wt) = weighting {
            let (g1, g2) = (wt.magnitude_squared(hi), wt.magnitude_squared(hi / 2.0));
            at_hi.iter_mut().for_each(|v| *v *= g1);
            at_half.iter_mut().for_each(|v| *v *= g2);
        }
        for d in 0..n {
            let p = (at_half[d] / at_hi[d]).log2();
            if p.is_nan() || p <= 1.0 {
                return Err(FreqError::Divergent {
                    dof: self.dof_names[d].clone(),
                });
            }
            let high = at_hi[d] * hi / (p - 1.0);
            ms[d] += low + high;
            err[d] += 1e-6 * low + high;
        }
        Ok(self.finish(&ms, err, Integration::Quadrature, evals + 2, segs, ok))
    }

    /// Gauss–Kronrod on `[ln a, ln b]` of `g(u) = f·PSD(f)`; writes values and errors to `out`.
    fn kronrod(
        &mut self,
        road: &TemporalRoadPsd,
        ua: f64,
        ub: f64,
        weighting: Option<&Weighting>,
        out: &mut [f64],
    ) {
        let n = self.n;
        let half = 0.5 * (ub - ua);
        let mid = 0.5 * (ua + ub);
        let (k, g) = out.split_at_mut(n);
        k.fill(0.0);
        g.fill(0.0);
        let coef = road.displacement_coefficient();
        let w = road.road().waviness();
        let two_pi = 2.0 * std::f64::consts::PI;
        let two_pi4 = two_pi.powi(4);
        // Node j: index into XGK and sign. j = 0..8 are the right half and the centre (XGK[7] = 0),
        // j = 8..15 the left half XGK[0..7] mirrored: 15 distinct nodes.
        let node = |j: usize| if j < 8 { (j, 1.0) } else { (j - 8, -1.0) };
        let mut scale = [0.0; 15];
        for j in 0..15 {
            let (idx, sign) = node(j);
            let f = (mid + sign * half * XGK[idx]).exp();
            self.nodes_omega[j] = two_pi * f;
            // f·(2πf)⁴·G·f^(−w), times |H|² below
            scale[j] = two_pi4 * coef * f.powf(5.0 - w);
            if let Some(wt) = weighting {
                scale[j] *= wt.magnitude_squared(f);
            }
        }
        self.solver
            .solve_batch(&self.nodes_omega, &mut self.nodes_h, &mut self.scratch);
        for j in 0..15 {
            let (idx, _) = node(j);
            let wg = if idx % 2 == 1 { WG[idx / 2] } else { 0.0 };
            let h = &self.nodes_h[j * n..(j + 1) * n];
            for d in 0..n {
                let v = scale[j] * h[d].norm_sqr();
                k[d] += WGK[idx] * v;
                g[d] += wg * v;
            }
        }
        for d in 0..n {
            let kv = k[d] * half;
            let gv = g[d] * half;
            k[d] = kv;
            g[d] = (kv - gv).abs();
        }
    }

    #[allow(clippy::type_complexity)]
    fn quadrature(
        &mut self,
        road: &TemporalRoadPsd,
        f1: f64,
        f2: f64,
        options: &SpectralOptions,
        weighting: Option<&Weighting>,
    ) -> Result<(Vec<f64>, Vec<f64>, usize, usize, bool), FreqError> {
        let n = self.n;
        let stride = 2 + 2 * n;
        let (u1, u2) = (f1.ln(), f2.ln());
        // Initial breakpoints: the band edges, the modal frequencies inside, at most one e-fold apart.
        let mut cuts = vec![u1];
        let corners = weighting
            .map(|w| w.corner_frequencies_hz())
            .unwrap_or_default();
        let mut inside: Vec<f64> = self.breaks_hz.iter().chain(&corners).copied().collect();
        inside.sort_by(f64::total_cmp);
        for &fb in &inside {
            let ub = fb.ln();
            if ub > u1 && ub < u2 {
                cuts.push(ub);
            }
        }
        cuts.push(u2);
        let mut breaks = Vec::with_capacity(cuts.len() * 2);
        for w in cuts.windows(2) {
            let parts = ((w[1] - w[0]) / 1.0).ceil().max(1.0) as usize;
            for p in 0..parts {
                breaks.push(w[0] + (w[1] - w[0]) * p as f64 / parts as f64);
            }
        }
        breaks.push(u2);
        self.segs.clear();
        let mut evals = 0;
        let mut tmp = std::mem::take(&mut self.tmp);
        for w in breaks.windows(2) {
            self.kronrod(road, w[0], w[1], weighting, &mut tmp);
            evals += 15;
            self.segs.push(w[0]);
            self.segs.push(w[1]);
            self.segs.extend_from_slice(&tmp);
        }
        let mut total = vec![0.0; n];
        let mut total_err = vec![0.0; n];
        let sum = |segs: &[f64], total: &mut [f64], total_err: &mut [f64]| {
            total.fill(0.0);
            total_err.fill(0.0);
            for s in segs.chunks_exact(stride) {
                for d in 0..n {
                    total[d] += s[2 + d];
                    total_err[d] += s[2 + n + d];
                }
            }
        };
        sum(&self.segs, &mut total, &mut total_err);
        let mut converged = false;
        loop {
            if (0..n).all(|d| total_err[d] <= options.rel_tol * total[d]) {
                converged = true;
                break;
            }
            let count = self.segs.len() / stride;
            if count >= options.max_intervals {
                break;
            }
            // The interval with the largest error relative to each DOF's total.
            let mut worst = 0;
            let mut worst_val = -1.0;
            for (i, s) in self.segs.chunks_exact(stride).enumerate() {
                let mut e: f64 = 0.0;
                for d in 0..n {
                    if total[d] > 0.0 {
                        e = e.max(s[2 + n + d] / total[d]);
                    }
                }
                if e > worst_val {
                    worst_val = e;
                    worst = i;
                }
            }
            let (a, b) = (self.segs[worst * stride], self.segs[worst * stride + 1]);
            let m = 0.5 * (a + b);
            self.kronrod(road, a, m, weighting, &mut tmp);
            self.segs[worst * stride..(worst + 1) * stride][..2].copy_from_slice(&[a, m]);
            self.segs[worst * stride + 2..(worst + 1) * stride].copy_from_slice(&tmp);
            self.kronrod(road, m, b, weighting, &mut tmp);
            self.segs.push(m);
            self.segs.push(b);
            self.segs.extend_from_slice(&tmp);
            evals += 30;
            sum(&self.segs, &mut total, &mut total_err);
        }
        self.tmp = tmp;
        Ok((total, total_err, evals, self.segs.len() / stride, converged))
    }
}

/// One-shot spectral evaluation of `model` on `road`.
pub fn spectral(
    model: &Model,
    road: &TemporalRoadPsd,
    options: &SpectralOptions,
) -> Result<SpectralResult, FreqError> {
    SpectralPlan::new(model)?.evaluate(road, options)
}
