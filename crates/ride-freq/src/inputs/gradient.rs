//! Band-limited parameter gradients with several road inputs: the adjoint of
//! [`crate::gradient`] on the cross-PSD of [`InputsPlan`].
//!
//! Per track `t` the DOFs answer `Z(ω)·H_t = F_t` with `F_t = Σ_{i on t} e^{jωx_i/v}(B_i + jω B_c,i)`.
//! An element of coefficient `v` whose ends move `Gᵀq + Rᵀy` (see [`Model::assemble`]) adds
//! `v·φ·G·Gᵀ` to `Z` and `−v·φ·G·Rᵀ` to the inputs (`φ = 1` for a spring, `jω` for a damper), so
//! `∂H_t/∂v = −φ·Z⁻¹G·δ_t` with the element's elongation `δ_t = GᵀH_t + Rᵀw_t`; a mass (or an
//! inertia) on DOF `i` gives `∂H_t/∂m = ω²·Z⁻¹e_i·H_{t,i}`. `Z` is complex symmetric, so the
//! adjoint of a DOF `d` is `λ_d = Z⁻¹e_d` and that of a response `R = Σ_d p_d H_d + Σ_i w_i r_i` is
//! `Σ_d p_d λ_d`; a force response's own coefficient adds its explicit term. The PSD
//! `G·(|X_1|² + |X_2|² + 2c·Re(X_1 X̄_2))` of a channel `X` then has the derivative
//! `G·(2Re(X̄_1 ∂X_1) + 2Re(X̄_2 ∂X_2) + 2c·Re(∂X_1 X̄_2 + X_1 ∂X̄_2))`.
//!
//! The derivatives are integrated with the Gauss–Kronrod 15-point rule on the partition on which
//! the values converged ([`InputsPlan::evaluate`]); the derivatives' integrands have the same
//! resonances and wheelbase nulls, and their error is not estimated separately (as for
//! well-damped single-input models, [`crate::gradient`]). There is no full-band form: the delays
//! make the integrand non-rational.
use num_complex::Complex64 as C64;
use ride_iso::{TemporalRoadPsd, Weighting};
use ride_model::{ElementKind, Model, Node, Response};

use super::{lu_solve_many, Coherence, InputsPlan};
use crate::gradient::BandGradient;
use crate::spectral::{Band, SpectralOptions, WGK, XGK};
use crate::FreqError;

/// A linear form over the DOFs and the contacts: `Σ g·q_d + Σ r·y_c`.
#[derive(Debug, Clone, Default)]
struct Form {
    dofs: Vec<(usize, f64)>,
    contacts: Vec<(usize, f64)>,
}

impl Form {
    fn of(model: &Model, node: Node, sign: f64, into: &mut Form) {
        let e = model.end_terms(node);
        for &(d, g) in e.dofs() {
            if g != 0.0 {
                into.dofs.push((d, sign * g));
            }
        }
        if let Some(c) = e.contact {
            into.contacts.push((c, sign));
        }
    }

    /// The form's value with the DOFs `h` and the contacts' weights `w`.
    fn at(&self, h: &[C64], w: &[C64]) -> C64 {
        let mut v = C64::new(0.0, 0.0);
        for &(d, g) in &self.dofs {
            v += g * h[d];
        }
        for &(c, r) in &self.contacts {
            v += r * w[c];
        }
        v
    }

    /// `Gᵀλ` over the DOFs only.
    fn dofs_at(&self, lambda: &[C64]) -> C64 {
        self.dofs.iter().map(|&(d, g)| g * lambda[d]).sum()
    }
}

/// What a parameter's value multiplies.
#[derive(Debug, Clone)]
enum Stamp {
    /// The mass (or inertia) of a DOF.
    Mass(usize),
    /// A spring or a damper with its elongation `Gᵀq + Rᵀy`.
    Element(ElementKind, Form),
}

/// An explicit term of a response: `(jω)^order·(end_plus − end_minus)` scaled by parameter `p`.
#[derive(Debug, Clone)]
struct GainTerm {
    parameter: usize,
    order: u8,
    form: Form,
}

/// The model's stamps and the responses' explicit gain terms.
struct Stamps {
    of: Vec<Option<Stamp>>,
    gains: Vec<Vec<GainTerm>>,
}

impl Stamps {
    fn new(model: &Model, responses: &[Response]) -> Self {
        let mut of = vec![None; model.parameters().len()];
        for (i, d) in model.dofs().iter().enumerate() {
            of[d.mass] = Some(Stamp::Mass(i));
        }
        for e in model.elements() {
            let mut form = Form::default();
            Form::of(model, e.ends[0], 1.0, &mut form);
            Form::of(model, e.ends[1], -1.0, &mut form);
            of[e.parameter] = Some(Stamp::Element(e.kind, form));
        }
        let gains = responses
            .iter()
            .map(|r| {
                r.terms()
                    .iter()
                    .filter_map(|t| {
                        let parameter = t.gain?;
                        let mut form = Form::default();
                        Form::of(model, t.plus, 1.0, &mut form);
                        if let Some(m) = t.minus {
                            Form::of(model, m, -1.0, &mut form);
                        }
                        Some(GainTerm {
                            parameter,
                            order: t.order,
                            form,
                        })
                    })
                    .collect()
            })
            .collect();
        Stamps { of, gains }
    }
}

/// One frequency's solutions: per track `H_t` and the channels' values `X_t`, and the channels'
/// adjoints `λ_k` (channel × DOF).
struct Node15 {
    h: Vec<C64>,
    x: Vec<C64>,
    lambda: Vec<C64>,
    weights: Vec<Vec<C64>>,
}

/// Band metrics of a model with several road contacts and their analytic gradients with respect
/// to every named parameter (masses, inertias, springs, dampers; see the module documentation).
/// The full band is refused ([`FreqError::VehicleModel`]).
pub fn band_gradient(
    model: &Model,
    responses: &[Response],
    road: &TemporalRoadPsd,
    coherence: &Coherence,
    options: &SpectralOptions,
) -> Result<BandGradient, FreqError> {
    if options.band == Band::Full {
        return Err(FreqError::VehicleModel {
            route: "the full-band gradient",
            reason: "with several road contacts the delays make the PSD non-rational (no closed \
                     form): give a band f1 > 0 to f2",
        });
    }
    let plan = InputsPlan::new(model, responses)?;
    let (result, partition) = plan.evaluate_partitioned(road, coherence, options)?;
    let stamps = Stamps::new(model, responses);
    let weighting = options.weighting.map(Weighting::new);
    let (n, nk) = (plan.n, plan.n + plan.responses.len());
    let mut d_ms = vec![vec![0.0; nk]; stamps.of.len()];
    for &(ua, ub) in &partition {
        let (mid, half) = (0.5 * (ua + ub), 0.5 * (ub - ua));
        for (&x, &wk) in XGK.iter().zip(&WGK) {
            let signs: &[f64] = if x == 0.0 { &[1.0] } else { &[1.0, -1.0] };
            for &sign in signs {
                let f = (mid + sign * half * x).exp();
                let node = plan.node(f, road.speed_m_s())?;
                let scale = wk * half * f;
                plan.accumulate(
                    &stamps, &node, f, road, coherence, &weighting, scale, &mut d_ms,
                );
            }
        }
    }
    let all: Vec<f64> = result
        .rms_m_s2
        .iter()
        .chain(&result.response_rms)
        .copied()
        .collect();
    let d_all: Vec<Vec<f64>> = d_ms
        .iter()
        .map(|g| g.iter().zip(&all).map(|(dm, r)| dm / (2.0 * r)).collect())
        .collect();
    let d_rms: Vec<Vec<f64>> = d_all.iter().map(|g| g[..n].to_vec()).collect();
    let roles = model.roles();
    let rms = &result.rms_m_s2;
    Ok(BandGradient {
        d_response_rms: d_all.iter().map(|g| g[n..].to_vec()).collect(),
        d_seat: crate::closed::ratio_gradient(rms, &d_rms, roles.seat_surface, roles.seat_base),
        d_stht: crate::closed::ratio_gradient(rms, &d_rms, roles.head, roles.seat_surface),
        d_rms,
        result,
    })
}

impl InputsPlan {
    /// Solves `Z(ω)` at `f` for every track's right-hand side and every unit vector.
    fn node(&self, f: f64, speed_m_s: f64) -> Result<Node15, FreqError> {
        let (n, nr) = (self.n, self.responses.len());
        let omega = 2.0 * std::f64::consts::PI * f;
        let mut weights = Vec::new();
        self.track_weights_into(omega, speed_m_s, &mut weights);
        let t = weights.len();
        let mut z = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let m = if i == j { self.mass[i] } else { 0.0 };
                z.push(C64::new(
                    self.k[i * n + j] - omega * omega * m,
                    omega * self.c[i * n + j],
                ));
            }
        }
        let mut rhs = vec![C64::new(0.0, 0.0); (t + n) * n];
        for (q, w) in weights.iter().enumerate() {
            for (c, wc) in w.iter().enumerate() {
                for i in 0..n {
                    rhs[q * n + i] += wc * C64::new(self.bk[c][i], omega * self.bc[c][i]);
                }
            }
        }
        for d in 0..n {
            rhs[(t + d) * n + d] = C64::new(1.0, 0.0);
        }
        if !lu_solve_many(n, t + n, &mut z, &mut rhs) {
            return Err(FreqError::Singular { frequency_hz: f });
        }
        let h = rhs[..t * n].to_vec();
        let mut x = vec![C64::new(0.0, 0.0); t * (n + nr)];
        self.response_values(omega, &weights, &h, &mut x[..t * nr]);
        // Channels per track: the DOFs, then the responses.
        let mut xs = Vec::with_capacity(t * (n + nr));
        for q in 0..t {
            xs.extend_from_slice(&h[q * n..(q + 1) * n]);
            xs.extend_from_slice(&x[q * nr..(q + 1) * nr]);
        }
        let mut lambda = rhs[t * n..].to_vec();
        for (dofs, _, _) in &self.responses {
            let mut row = vec![C64::new(0.0, 0.0); n];
            for (d, p) in dofs {
                let pd = crate::responses::at_jw(p, omega);
                for i in 0..n {
                    row[i] += pd * lambda[d * n + i];
                }
            }
            lambda.extend(row);
        }
        Ok(Node15 {
            h,
            x: xs,
            lambda,
            weights,
        })
    }

    /// Adds one node's derivative integrands, times `scale`, into `d_ms` (parameter × channel).
    #[allow(clippy::too_many_arguments)]
    fn accumulate(
        &self,
        stamps: &Stamps,
        node: &Node15,
        f: f64,
        road: &TemporalRoadPsd,
        coherence: &Coherence,
        weighting: &Option<Weighting>,
        scale: f64,
        d_ms: &mut [Vec<f64>],
    ) {
        let (n, nr) = (self.n, self.responses.len());
        let nk = n + nr;
        let t = node.weights.len();
        let omega = 2.0 * std::f64::consts::PI * f;
        let jw = C64::new(0.0, omega);
        let g = road.displacement_m2_hz(f) * scale;
        let c = if t == 2 {
            coherence.at(f / road.speed_m_s())
        } else {
            0.0
        };
        let wsq = weighting.as_ref().map_or(1.0, |w| w.magnitude_squared(f));
        let channel_scale = |k: usize| {
            if k < n {
                g * omega.powi(4) * wsq
            } else if self.responses[k - n].2 {
                g * wsq
            } else {
                g
            }
        };
        let h = |q: usize| &node.h[q * n..(q + 1) * n];
        let mut dx = vec![C64::new(0.0, 0.0); t * nk];
        for (p, stamp) in stamps.of.iter().enumerate() {
            dx.fill(C64::new(0.0, 0.0));
            for q in 0..t {
                let hq = h(q);
                for k in 0..nk {
                    let lam = &node.lambda[k * n..(k + 1) * n];
                    dx[q * nk + k] = match stamp {
                        Some(Stamp::Mass(i)) => omega * omega * lam[*i] * hq[*i],
                        Some(Stamp::Element(kind, form)) => {
                            let phi = match kind {
                                ElementKind::Spring => C64::new(1.0, 0.0),
                                ElementKind::Damper => jw,
                            };
                            -phi * form.dofs_at(lam) * form.at(hq, &node.weights[q])
                        }
                        None => C64::new(0.0, 0.0),
                    };
                }
                for (r, terms) in stamps.gains.iter().enumerate() {
                    for term in terms.iter().filter(|g| g.parameter == p) {
                        dx[q * nk + n + r] +=
                            jw.powi(i32::from(term.order)) * term.form.at(hq, &node.weights[q]);
                    }
                }
            }
            for k in 0..nk {
                let x1 = node.x[k];
                let d1 = dx[k];
                let mut ds = 2.0 * (x1.conj() * d1).re;
                if t == 2 {
                    let (x2, d2) = (node.x[nk + k], dx[nk + k]);
                    ds += 2.0 * (x2.conj() * d2).re
                        + 2.0 * c * ((d1 * x2.conj()).re + (x1 * d2.conj()).re);
                }
                d_ms[p][k] += channel_scale(k) * ds;
            }
        }
    }
}
