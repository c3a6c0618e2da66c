//! Analytic parameter gradients of band-limited spectral metrics (any waviness, weighted or not).
//!
//! With `F = b + jω b_c` and `Z(ω) H = F`, a parameter `p` changes `H` by
//! `∂H/∂p = Z⁻¹ (∂F/∂p − (∂Z/∂p) H)`. Because `Z` is complex symmetric, `∂H_d/∂p = λ_dᵀ g_p` with the
//! adjoint `λ_d = Z⁻¹ e_d` (one per DOF, i.e. one per metric) and the sparse `g_p = ∂F/∂p − (∂Z/∂p) H`
//! of the parameter's element stamp. The mean square's derivative
//! `∂J_d/∂p = ∫ 2 Re(conj(H_d) ∂H_d/∂p)·(2πf)⁴ G_y |W|² df` is integrated with the Gauss–Kronrod
//! 15-point rule on the partition on which the values converged (the derivatives' integrands have the
//! same resonances); their error is not estimated separately for well-damped models.
//!
//! ## Lightly damped resonances
//! Inside the windows of [`spectral`](mod@crate::spectral) (damping ratio below [`crate::spectral::RESONANCE_ZETA`])
//! `H`, `Z⁻¹` and the derivatives come from the modal form with `x = jω − λ` exact, as the values
//! do, and every derivative gets an error estimate: `|K15 − G7|` summed over the log-frequency pieces
//! and, signed, over each window (its mirrored pieces carry the integrand's odd part, whose errors
//! cancel as its values do), plus the rounding of the sum, `16 ε Σ|w·g|`. With respect to a damper the integrand is as benign as the value's
//! (the elasticity of the RMS tends to −1/2 with the damping ratio); with respect to a mass or a
//! stiffness the resonance shifts by far more than its width, the odd part of the integrand
//! cancels, and the estimate grows like `ε/ζ`. A derivative whose elasticity is not known to
//! [`MAX_ELASTICITY_ERROR`] is refused ([`FreqError::UnresolvedDerivative`]).
use num_complex::Complex64 as C64;
use ride_iso::{TemporalRoadPsd, Weighting};
use ride_model::{ElementKind, Model, Node};

use crate::linalg::lu_solve_in_place;
use crate::spectral::{Coordinate, SpectralPlan, SpectralResult, WGK, XGK};
use crate::{Band, FreqError, SpectralOptions};

/// Largest estimated error of an elasticity `(p/RMS)·∂RMS/∂p` (or relative error of a derivative
/// with respect to a zero parameter) that the band gradient of a lightly damped model returns.
pub const MAX_ELASTICITY_ERROR: f64 = 1e-6;

/// Band-limited metrics and their derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct BandGradient {
    /// The metrics.
    pub result: SpectralResult,
    /// `d_rms[p][d]` = ∂RMS_d/∂p_p.
    pub d_rms: Vec<Vec<f64>>,
    /// ∂SEAT/∂p.
    pub d_seat: Option<Vec<f64>>,
    /// ∂STHT/∂p.
    pub d_stht: Option<Vec<f64>>,
    /// `d_response_rms[p][r]` = ∂RMS_r/∂p_p of every response ([`band_gradient_with_responses`]).
    pub d_response_rms: Vec<Vec<f64>>,
}

/// Per response: the terms whose gain is a parameter, with its index.
type GainTerms<'a> = Vec<(usize, &'a ride_model::Term)>;

#[derive(Debug, Clone, Copy)]
enum Stamp {
    Mass(usize),
    Element(ElementKind, usize, Node),
}

/// Metrics over a finite band and their analytic gradients with respect to every named parameter.
pub fn band_gradient(
    model: &Model,
    road: &TemporalRoadPsd,
    options: &SpectralOptions,
) -> Result<BandGradient, FreqError> {
    band_gradient_with_responses(model, road, options, &[])
}

/// [`band_gradient`] with the RMS of every response and its derivatives too: the adjoint of a
/// response `R = Σ_d p_d H_d + r` is `λ_R = Σ_d p_d λ_d` (one more row of `Z⁻¹`), and a force's
/// own spring or damper adds `s^order (H_a − H_b)` to `∂R/∂p`.
pub fn band_gradient_with_responses(
    model: &Model,
    road: &TemporalRoadPsd,
    options: &SpectralOptions,
    responses: &[ride_model::Response],
) -> Result<BandGradient, FreqError> {
    if options.band == Band::Full {
        return Err(FreqError::Band {
            f1_hz: 0.0,
            f2_hz: f64::INFINITY,
        });
    }
    if !model.bodies().is_empty() || model.contacts().len() != 1 {
        return Err(FreqError::VehicleModel {
            route: "the band gradient",
            reason: "its stamps are of point masses on one road input; this model has rigid \
                     bodies or several road contacts",
        });
    }
    let mut plan = SpectralPlan::with_responses(model, responses)?;
    let result = plan.evaluate(road, options)?;
    let channels = crate::Channel::all(model, responses);
    let weighting = options.weighting.map(Weighting::new);
    let integrand = Integrand::new(model, &channels, responses, road, weighting.as_ref());
    let pieces = plan.last_partition();
    let windowed = pieces
        .iter()
        .any(|p| matches!(p.coordinate, Coordinate::Window { .. }));
    let mut sums = Sums::new(
        integrand.stamps.len(),
        integrand.rows(),
        plan.resonances().len(),
    );
    let mut work = Work::new(integrand.n, channels.len());
    for piece in &pieces {
        if windowed {
            sums.start_piece();
        }
        match piece.coordinate {
            Coordinate::LogFrequency if windowed => {
                integrand.log_piece_with_errors((piece.lo, piece.hi), &mut work, &mut sums)?;
            }
            Coordinate::LogFrequency => {
                integrand.log_piece((piece.lo, piece.hi), &mut work, &mut sums.d_ms)?;
            }
            Coordinate::Window { .. } => integrand.window_piece(&plan, piece, &mut work, &mut sums),
        }
        if windowed {
            sums.end_piece(piece.coordinate);
        }
    }
    if windowed {
        let err = sums.errors();
        check_derivatives(model, &plan, &result, &sums.d_ms, &err, &sums.abs_sum)?;
    }
    Ok(rms_gradient(model, result, &sums.d_ms))
}

/// The gradients of the RMS values (and of SEAT and STHT) from those of the mean squares,
/// `∂RMS/∂p = (∂J/∂p)/(2 RMS)`.
fn rms_gradient(model: &Model, result: SpectralResult, d_ms: &[Vec<f64>]) -> BandGradient {
    let n = model.len();
    let per_rms = |g: &[f64], rms: &[f64]| -> Vec<f64> {
        g.iter().zip(rms).map(|(dm, r)| dm / (2.0 * r)).collect()
    };
    let rms = &result.rms_m_s2;
    let d_rms: Vec<Vec<f64>> = d_ms.iter().map(|g| per_rms(&g[..n], rms)).collect();
    let d_response_rms: Vec<Vec<f64>> = d_ms
        .iter()
        .map(|g| per_rms(&g[n..], &result.response_rms))
        .collect();
    let roles = model.roles();
    BandGradient {
        d_response_rms,
        d_seat: crate::closed::ratio_gradient(rms, &d_rms, roles.seat_surface, roles.seat_base),
        d_stht: crate::closed::ratio_gradient(rms, &d_rms, roles.head, roles.seat_surface),
        d_rms,
        result,
    }
}

/// The sums of the derivatives' integrands, `[parameter][row]` with rows the DOFs then the
/// responses: the derivatives of the mean squares and, for windowed models, per piece the Kronrod
/// and Gauss sums, the absolute sums, and the error estimates.
struct Sums {
    d_ms: Vec<Vec<f64>>,
    piece_k: Vec<Vec<f64>>,
    piece_g: Vec<Vec<f64>>,
    /// `|K − G|` summed over the log-frequency pieces.
    err: Vec<Vec<f64>>,
    abs_sum: Vec<Vec<f64>>,
    /// Signed sums of K − G over each resonance window: its mirrored pieces carry the odd part
    /// of the integrand (a resonance shifting with a mass or a stiffness), whose quadrature
    /// errors cancel between them as its values do.
    window_err: Vec<Vec<Vec<f64>>>,
}

impl Sums {
    fn new(np: usize, rows: usize, resonances: usize) -> Self {
        let zero = || vec![vec![0.0; rows]; np];
        Sums {
            d_ms: zero(),
            piece_k: zero(),
            piece_g: zero(),
            err: zero(),
            abs_sum: zero(),
            window_err: (0..resonances).map(|_| zero()).collect(),
        }
    }

    fn start_piece(&mut self) {
        self.piece_k.iter_mut().for_each(|v| v.fill(0.0));
        self.piece_g.iter_mut().for_each(|v| v.fill(0.0));
    }

    /// Adds the piece's Kronrod sums to the derivatives and `K − G` to its error estimate.
    fn end_piece(&mut self, coordinate: Coordinate) {
        for p in 0..self.d_ms.len() {
            for d in 0..self.d_ms[p].len() {
                self.d_ms[p][d] += self.piece_k[p][d];
                let diff = self.piece_k[p][d] - self.piece_g[p][d];
                match coordinate {
                    Coordinate::LogFrequency => self.err[p][d] += diff.abs(),
                    Coordinate::Window { resonance, .. } => {
                        self.window_err[resonance][p][d] += diff
                    }
                }
            }
        }
    }

    /// The error estimate of every derivative: the log pieces' plus each window's `|Σ (K − G)|`.
    fn errors(&self) -> Vec<Vec<f64>> {
        let mut err = self.err.clone();
        for w in &self.window_err {
            for (e, w) in err.iter_mut().zip(w) {
                for (e, w) in e.iter_mut().zip(w) {
                    *e += w.abs();
                }
            }
        }
        err
    }
}

/// The buffers of one frequency's evaluation: `Z`, `Z⁻¹` (with the responses' adjoint rows),
/// `H`, the responses, and inside windows `H·x` and the modal scratch.
struct Work {
    z: Vec<C64>,
    inv: Vec<C64>,
    col: Vec<C64>,
    h: Vec<C64>,
    rv: Vec<C64>,
    g_mat: Vec<C64>,
    hx: Vec<C64>,
}

impl Work {
    fn new(n: usize, nr: usize) -> Self {
        let zero = |len| vec![C64::new(0.0, 0.0); len];
        Work {
            z: zero(n * n),
            inv: zero((n + nr) * n),
            col: zero(n),
            h: zero(n),
            rv: zero(nr),
            g_mat: zero(2 * n),
            hx: zero(n),
        }
    }
}

/// What the derivatives' integrands are made of: the model's matrices, each parameter's stamp,
/// the responses and their gain terms, the road and the weighting.
struct Integrand<'a> {
    mats: ride_model::Matrices,
    stamps: Vec<Stamp>,
    channels: &'a [crate::Channel],
    gains: Vec<GainTerms<'a>>,
    road: &'a TemporalRoadPsd,
    weighting: Option<&'a Weighting>,
    n: usize,
}

impl<'a> Integrand<'a> {
    fn new(
        model: &Model,
        channels: &'a [crate::Channel],
        responses: &'a [ride_model::Response],
        road: &'a TemporalRoadPsd,
        weighting: Option<&'a Weighting>,
    ) -> Self {
        let gains = responses
            .iter()
            .map(|r| {
                r.terms()
                    .iter()
                    .filter_map(|t| t.gain.map(|g| (g, t)))
                    .collect()
            })
            .collect();
        let mut stamps = vec![Stamp::Mass(0); model.parameters().len()];
        for (i, d) in model.dofs().iter().enumerate() {
            stamps[d.mass] = Stamp::Mass(i);
        }
        for e in model.elements() {
            // No bodies (refused by the caller): every element has a DOF end.
            let (a, other) = e
                .dof_and_other()
                .expect("an element of a plain network has a DOF end");
            stamps[e.parameter] = Stamp::Element(e.kind, a, other);
        }
        Integrand {
            mats: model.assemble(),
            stamps,
            channels,
            gains,
            road,
            weighting,
            n: model.len(),
        }
    }

    /// Rows of the sums: the DOFs, then the responses.
    fn rows(&self) -> usize {
        self.n + self.channels.len()
    }

    /// Adds one log-frequency piece's Gauss–Kronrod sums of the derivatives to `d_ms`.
    fn log_piece(
        &self,
        piece: (f64, f64),
        work: &mut Work,
        d_ms: &mut [Vec<f64>],
    ) -> Result<(), FreqError> {
        self.log_nodes(piece, work, true, |_, p, row, v| d_ms[p][row] += v)
    }

    /// One log-frequency piece by Gauss–Kronrod into the piece's Kronrod and Gauss sums and the
    /// absolute sums (windowed models: every piece gets an error estimate).
    fn log_piece_with_errors(
        &self,
        piece: (f64, f64),
        work: &mut Work,
        sums: &mut Sums,
    ) -> Result<(), FreqError> {
        let Sums {
            piece_k,
            piece_g,
            abs_sum,
            ..
        } = sums;
        self.log_nodes(piece, work, false, |idx, p, row, v| {
            let wg = if idx % 2 == 1 {
                crate::spectral::WG[idx / 2]
            } else {
                0.0
            };
            piece_k[p][row] += WGK[idx] * v;
            piece_g[p][row] += wg * v;
            abs_sum[p][row] += (WGK[idx] * v).abs();
        })
    }

    /// The derivative integrands at the 15 Kronrod nodes of the log-frequency piece `(ua, ub)`:
    /// `add(idx, p, row, v)` with `v` the integrand of row `row` (a DOF, then the responses) with
    /// respect to parameter `p` at node `idx` of [`XGK`], times the piece's half width and, if
    /// `weighted`, the node's Kronrod weight.
    fn log_nodes(
        &self,
        (ua, ub): (f64, f64),
        work: &mut Work,
        weighted: bool,
        mut add: impl FnMut(usize, usize, usize, f64),
    ) -> Result<(), FreqError> {
        let (n, nr) = (self.n, self.channels.len());
        let two_pi = 2.0 * std::f64::consts::PI;
        let coef = self.road.displacement_coefficient();
        let w = self.road.road().waviness();
        let half = 0.5 * (ub - ua);
        let mid = 0.5 * (ua + ub);
        let Work {
            z, inv, col, h, rv, ..
        } = work;
        for j in 0..15 {
            let (idx, sign) = if j < 8 { (j, 1.0) } else { (j - 8, -1.0) };
            // The Kronrod weight first when it is in (the sums' arithmetic is fixed: golden).
            let weight = |x: f64| if weighted { WGK[idx] * x } else { x };
            let f = (mid + sign * half * XGK[idx]).exp();
            let omega = two_pi * f;
            let mut scale = weight(half) * two_pi.powi(4) * coef * f.powf(5.0 - w);
            if let Some(wt) = self.weighting {
                scale *= wt.magnitude_squared(f);
            }
            inverse_and_response(&self.mats, omega, z, inv, col, h)
                .map_err(|()| FreqError::Singular { frequency_hz: f })?;
            for (p, stamp) in self.stamps.iter().enumerate() {
                for d in 0..n {
                    let dh = derivative(*stamp, omega, h, inv, d, n);
                    add(idx, p, d, scale * 2.0 * (h[d].conj() * dh).re);
                }
            }
            if nr == 0 {
                continue;
            }
            let base = weight(half) * coef * f.powf(1.0 - w);
            let wsq = self.weighting.map_or(1.0, |wt| wt.magnitude_squared(f));
            response_rows(self.channels, omega, h, inv, rv, n);
            for (r, ch) in self.channels.iter().enumerate() {
                let sc = if ch.is_weighted() { base * wsq } else { base };
                for (p, stamp) in self.stamps.iter().enumerate() {
                    let dr = derivative(*stamp, omega, h, inv, n + r, n)
                        + explicit(&self.gains[r], p, omega, h, C64::new(1.0, 0.0));
                    add(idx, p, n + r, sc * 2.0 * (rv[r].conj() * dr).re);
                }
            }
        }
        Ok(())
    }

    /// One resonance window's nodes from the modal form with `x = jω − λ` exact, into the piece's
    /// Kronrod and Gauss sums and the absolute sums.
    fn window_piece(
        &self,
        plan: &SpectralPlan,
        piece: &crate::spectral::Piece,
        work: &mut Work,
        sums: &mut Sums,
    ) {
        let n = self.n;
        let two_pi = 2.0 * std::f64::consts::PI;
        let coef = self.road.displacement_coefficient();
        let w = self.road.road().waviness();
        let Work {
            inv, rv, g_mat, hx, ..
        } = work;
        let Sums {
            piece_k,
            piece_g,
            abs_sum,
            ..
        } = sums;
        for node in plan.nodes(piece) {
            let (pole, x) = node.resonant.expect("a window node");
            let omega = node.omega;
            let f = omega / two_pi;
            let modal = plan.modal();
            modal.evaluate_times_pole(omega, pole, x, hx, g_mat);
            modal.inverse_times_pole(omega, pole, x, inv, g_mat);
            let mut sc = omega.powi(4) * (coef * f.powf(-w)) / two_pi;
            if let Some(wt) = self.weighting {
                sc *= wt.magnitude_squared(f);
            }
            for (p, stamp) in self.stamps.iter().enumerate() {
                for d in 0..n {
                    // ∂H_d/∂p·x² from H·x and Z⁻¹·x; the integrand 2 Re(H̄_d ∂H_d)·S·|x|².
                    let dhx2 = derivative_scaled(*stamp, omega, x, hx, inv, d, n);
                    let v = sc * 2.0 * (hx[d].conj() * (dhx2 / x)).re;
                    piece_k[p][d] += node.kronrod * v;
                    piece_g[p][d] += node.gauss * v;
                    abs_sum[p][d] += (node.kronrod * v).abs();
                }
            }
            if self.channels.is_empty() {
                continue;
            }
            // R·x from H·x (the road's H·x is x), λ_R·x from Z⁻¹·x.
            let base = coef * f.powf(-w) / two_pi;
            let wsq = self.weighting.map_or(1.0, |wt| wt.magnitude_squared(f));
            for (r, ch) in self.channels.iter().enumerate() {
                rv[r] = ch.evaluate_times(omega, hx, x);
            }
            adjoint_rows(self.channels, omega, inv, n);
            for (r, ch) in self.channels.iter().enumerate() {
                let rsc = if ch.is_weighted() { base * wsq } else { base };
                for (p, stamp) in self.stamps.iter().enumerate() {
                    let drx2 = derivative_scaled(*stamp, omega, x, hx, inv, n + r, n)
                        + explicit(&self.gains[r], p, omega, hx, x) * x;
                    let v = rsc * 2.0 * (rv[r].conj() * (drx2 / x)).re;
                    piece_k[p][n + r] += node.kronrod * v;
                    piece_g[p][n + r] += node.gauss * v;
                    abs_sum[p][n + r] += (node.kronrod * v).abs();
                }
            }
        }
    }
}

fn fill_z(m: &ride_model::Matrices, omega: f64, z: &mut [C64]) {
    let n = m.len();
    for i in 0..n {
        for j in 0..n {
            let mass = if i == j { m.mass[i] } else { 0.0 };
            z[i * n + j] = C64::new(
                m.stiffness[(i, j)] - omega * omega * mass,
                omega * m.damping[(i, j)],
            );
        }
    }
}

/// The responses at `ω` into `rv` and their adjoint rows `λ_R = Σ_d p_d(jω) (Z⁻¹)_{d,·}` into rows
/// `n..` of `inv` (whose first `n` rows hold `Z⁻¹`).
fn response_rows(
    channels: &[crate::Channel],
    omega: f64,
    h: &[C64],
    inv: &mut [C64],
    rv: &mut [C64],
    n: usize,
) {
    for (r, ch) in channels.iter().enumerate() {
        rv[r] = ch.evaluate(omega, h);
    }
    adjoint_rows(channels, omega, inv, n);
}

/// Rows `n..` of `inv`: `Σ_d p_d(jω) inv[d, ·]` per response.
fn adjoint_rows(channels: &[crate::Channel], omega: f64, inv: &mut [C64], n: usize) {
    let (z, extra) = inv.split_at_mut(n * n);
    for (r, ch) in channels.iter().enumerate() {
        let row = &mut extra[r * n..(r + 1) * n];
        row.fill(C64::new(0.0, 0.0));
        for (d, p) in ch.dofs() {
            let wd = crate::responses::at_jw(p, omega);
            for i in 0..n {
                row[i] += wd * z[d * n + i];
            }
        }
    }
}

/// The explicit part of `∂R/∂p` (times `x`, the window's scale; 1 outside windows): the terms whose
/// gain is parameter `p`, `(jω)^order·(h_a − h_b)` with `h` = `H` (or `H·x`) and the road's `x`.
fn explicit(terms: &[(usize, &ride_model::Term)], p: usize, omega: f64, h: &[C64], x: C64) -> C64 {
    let mut acc = C64::new(0.0, 0.0);
    for (g, t) in terms {
        if *g != p {
            continue;
        }
        let node = |nd: Node| match nd {
            Node::Dof(d) => h[d],
            Node::Road(_) => x,
            Node::Point(_) => unreachable!("no bodies (band_gradient_with_responses)"),
        };
        let mut diff = node(t.plus);
        if let Some(m) = t.minus {
            diff -= node(m);
        }
        acc += C64::new(0.0, omega).powi(i32::from(t.order)) * diff;
    }
    acc
}

/// `Z(ω)⁻¹` column by column (Z is small) into `inv`, then `H = Z⁻¹ F` into `h`.
fn inverse_and_response(
    mats: &ride_model::Matrices,
    omega: f64,
    z: &mut [C64],
    inv: &mut [C64],
    col: &mut [C64],
    h: &mut [C64],
) -> Result<(), ()> {
    let n = mats.len();
    for k in 0..n {
        fill_z(mats, omega, z);
        col.iter_mut().for_each(|c| *c = C64::new(0.0, 0.0));
        col[k] = C64::new(1.0, 0.0);
        if !lu_solve_in_place(n, z, col) {
            return Err(());
        }
        for r in 0..n {
            inv[r * n + k] = col[r];
        }
    }
    for r in 0..n {
        h[r] = (0..n)
            .map(|k| {
                inv[r * n + k] * C64::new(mats.road_stiffness[k], omega * mats.road_damping[k])
            })
            .sum();
    }
    Ok(())
}

/// `∂H_d/∂p·x²` from `H·x` and `Z⁻¹·x` (inside a window, `x = jω − λ` of the resonant pole):
/// [`derivative`] with every factor scaled so that nothing divides by the tiny `x`.
#[inline]
fn derivative_scaled(
    stamp: Stamp,
    omega: f64,
    x: C64,
    hx: &[C64],
    zx: &[C64],
    d: usize,
    n: usize,
) -> C64 {
    match stamp {
        Stamp::Mass(i) => zx[d * n + i] * (omega * omega) * hx[i],
        Stamp::Element(kind, a, other) => {
            let factor = match kind {
                ElementKind::Spring => C64::new(1.0, 0.0),
                ElementKind::Damper => C64::new(0.0, omega),
            };
            match other {
                Node::Dof(b) => -factor * (hx[a] - hx[b]) * (zx[d * n + a] - zx[d * n + b]),
                Node::Road(_) => factor * (x - hx[a]) * zx[d * n + a],
                Node::Point(_) => unreachable!("no bodies (band_gradient_with_responses)"),
            }
        }
    }
}

/// `∂H_d/∂p = Σ_i (Z⁻¹)_{d,i} g_p[i]` for the parameter's stamp.
#[inline]
fn derivative(stamp: Stamp, omega: f64, h: &[C64], inv: &[C64], d: usize, n: usize) -> C64 {
    match stamp {
        Stamp::Mass(i) => inv[d * n + i] * (omega * omega) * h[i],
        Stamp::Element(kind, a, other) => {
            let factor = match kind {
                ElementKind::Spring => C64::new(1.0, 0.0),
                ElementKind::Damper => C64::new(0.0, omega),
            };
            match other {
                Node::Dof(b) => -factor * (h[a] - h[b]) * (inv[d * n + a] - inv[d * n + b]),
                Node::Road(_) => factor * (C64::new(1.0, 0.0) - h[a]) * inv[d * n + a],
                Node::Point(_) => unreachable!("no bodies (band_gradient_with_responses)"),
            }
        }
    }
}

/// Relative rounding error assumed of each node's derivative integrand inside a window (`H·x` and
/// `Z⁻¹·x` from 2n modal terms, a few products): the rounding term of the error estimate is this
/// times `Σ|w·g|`. Against mpmath the estimate exceeds the actual error 15–60-fold.
const ROUNDING: f64 = 16.0 * f64::EPSILON;

/// Refuses the gradient of a lightly damped model when an elasticity is not known to
/// [`MAX_ELASTICITY_ERROR`] (quadrature estimate plus the rounding of the sum).
fn check_derivatives(
    model: &Model,
    plan: &SpectralPlan,
    result: &SpectralResult,
    d_ms: &[Vec<f64>],
    err: &[Vec<f64>],
    abs_sum: &[Vec<f64>],
) -> Result<(), FreqError> {
    let mut worst: Option<(f64, usize, usize)> = None;
    let all: Vec<f64> = result
        .rms_m_s2
        .iter()
        .chain(&result.response_rms)
        .copied()
        .collect();
    for (p, param) in model.parameters().iter().enumerate() {
        for (d, rms) in all.iter().enumerate() {
            let ms = rms * rms;
            // Error of ∂J/∂p: the quadrature's and the rounding of the sum over the nodes.
            let e = err[p][d] + ROUNDING * abs_sum[p][d];
            // Of the elasticity of the RMS, (p/2J)·∂J/∂p; of the derivative itself when p = 0.
            let rel = if param.value != 0.0 {
                param.value.abs() * e / (2.0 * ms)
            } else if d_ms[p][d] != 0.0 {
                e / d_ms[p][d].abs()
            } else {
                0.0
            };
            let unresolved = rel.is_nan() || rel > MAX_ELASTICITY_ERROR;
            if unresolved && worst.is_none_or(|w| rel > w.0 || rel.is_nan()) {
                worst = Some((rel, p, d));
            }
        }
    }
    if let Some((rel, p, d)) = worst {
        let (_, frequency_hz, damping_ratio) = plan
            .resonances()
            .into_iter()
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .unwrap_or((0, 0.0, 0.0));
        return Err(FreqError::UnresolvedDerivative {
            parameter: model.parameters()[p].name.clone(),
            dof: match model.dof_names().get(d) {
                Some(name) => name.to_string(),
                None => plan.responses()[d - model.len()].label().to_string(),
            },
            relative_error: rel,
            frequency_hz,
            damping_ratio,
        });
    }
    Ok(())
}
