//! Several road inputs: a vehicle whose contacts meet the road at their own places, on one or two
//! tracks.
//!
//! Contact `i` at `x_i` (forward of the vehicle's reference) on track `t(i)` sees
//! `y_i(t) = y_{t(i)}(v·t + x_i)`, so `Y_i(ω) = Y_{t(i)}(ω)·e^{jωx_i/v}`. Both tracks have the road's
//! PSD `G(f)`; between them the cross-PSD is `c(n)·G(f)` with the track coherence `c` a real
//! function of the wavenumber `n = f/v` ([`Coherence`]). The inputs' cross-PSD is therefore
//! `S_ij(f) = G(f)·e^{jω(x_i−x_j)/v}·c_ij(f)` with `c_ij = 1` on one track.
//!
//! Per frequency a response is evaluated per *track*: `T_t = Σ_{i on t} H_i·e^{jωx_i/v}` (one solve
//! of the dense dynamic stiffness with one right-hand side per track), and its PSD is
//! `G·(|T_1|² + |T_2|² + 2c·Re(T_1·conj T_2))` (`G·|T_1|²` on one track). The band RMS comes from an
//! adaptive Gauss–Kronrod 7/15 quadrature in log-frequency. **No closed form applies**: the delays
//! make the integrand non-rational (the pole–residue and chain closed forms, and the chain
//! recursion, are for one input), so the full band `(0, ∞)` is refused and every result is a
//! quadrature with an error estimate.
use num_complex::Complex64 as C64;
use ride_iso::{TemporalRoadPsd, Weighting};
use ride_model::{Model, Response};

use crate::spectral::{Band, Integration, SpectralOptions, SpectralResult, WG, WGK, XGK};
use crate::{FreqError, ModalForm};

pub mod gradient;

/// Most tracks a model may run on: one coherence function relates two.
pub const MAX_TRACKS: usize = 2;

/// A DOF's band mean square below this fraction of the largest DOF's is rounding, not a response
/// (an RMS below 1e-10 of the largest): the quadrature does not try to converge it.
pub const NEGLIGIBLE_MEAN_SQUARE: f64 = 1e-20;

/// Modes less damped than this get a break of the initial partition at their frequency.
pub const SHARP_MODE_RATIO: f64 = 0.1;

/// Coherence of the two tracks, a function of the wavenumber.
#[derive(Debug, Clone, PartialEq)]
pub enum Coherence {
    /// One profile under both tracks (`c = 1`).
    Identical,
    /// Uncorrelated tracks (`c = 0`).
    Independent,
    /// `c(n)` interpolated linearly in `n` between the points (constant beyond the ends).
    Table {
        /// Wavenumbers, cycles/m, strictly increasing, > 0.
        n_cycles_per_m: Vec<f64>,
        /// Coherence at each, in [0, 1].
        coherence: Vec<f64>,
    },
}

impl Coherence {
    /// `c(n)`.
    pub fn at(&self, n_cycles_per_m: f64) -> f64 {
        match self {
            Coherence::Identical => 1.0,
            Coherence::Independent => 0.0,
            Coherence::Table {
                n_cycles_per_m: n,
                coherence: c,
            } => {
                let k = n.partition_point(|&x| x <= n_cycles_per_m);
                if k == 0 {
                    c[0]
                } else if k == n.len() {
                    c[n.len() - 1]
                } else {
                    let t = (n_cycles_per_m - n[k - 1]) / (n[k] - n[k - 1]);
                    c[k - 1] + t * (c[k] - c[k - 1])
                }
            }
        }
    }
}

/// A model with several road contacts planned for evaluation: dense matrices, the contacts'
/// places and tracks, the responses' coefficients.
#[derive(Debug, Clone)]
pub struct InputsPlan {
    n: usize,
    mass: Vec<f64>,
    k: Vec<f64>,
    c: Vec<f64>,
    /// Per contact: its column of `B` and `B_c`.
    bk: Vec<Vec<f64>>,
    bc: Vec<Vec<f64>>,
    x_m: Vec<f64>,
    track: Vec<usize>,
    tracks: usize,
    /// Damped natural frequencies of the oscillatory modes with damping ratio below
    /// [`SHARP_MODE_RATIO`], Hz (the quadrature's breaks; broader resonances are left to the
    /// adaptive bisection).
    modes_hz: Vec<f64>,
    responses: Vec<InputsChannel>,
    roles: ride_model::Roles,
}

/// A response's coefficients over the DOFs (sparse) and per contact, and whether the weighting
/// applies to it (an acceleration).
type InputsChannel = (Vec<(usize, [f64; 3])>, Vec<[f64; 3]>, bool);

/// Work space of [`InputsPlan::solve`].
#[derive(Debug, Clone, Default)]
pub struct InputsScratch {
    z: Vec<C64>,
    rhs: Vec<C64>,
    /// [`InputsPlan::psd`]'s weights, solutions and response values.
    weights: Vec<Vec<C64>>,
    h: Vec<C64>,
    r: Vec<C64>,
}

impl InputsPlan {
    /// Plans `model` with `responses`. Refuses an unstable model and more than two tracks.
    pub fn new(model: &Model, responses: &[Response]) -> Result<Self, FreqError> {
        let mut ys: Vec<f64> = Vec::new();
        for c in model.contacts() {
            if !ys.contains(&c.y_m) {
                ys.push(c.y_m);
            }
        }
        if ys.len() > MAX_TRACKS {
            return Err(FreqError::VehicleModel {
                route: "the multi-input spectral evaluation",
                reason: "its contacts lie on more than two tracks (distinct Y); one coherence \
                         function relates two",
            });
        }
        let modal = ModalForm::new(model)?;
        if !modal.is_stable() {
            let p = modal.least_damped_pole();
            return Err(FreqError::Unstable {
                pole_re: p.re,
                pole_im: p.im,
            });
        }
        let m = model.assemble();
        let n = m.len();
        let col = |mat: &ride_model::Matrix, j: usize| (0..n).map(|i| mat[(i, j)]).collect();
        let contacts = model.contacts();
        Ok(InputsPlan {
            n,
            mass: m.mass.clone(),
            k: m.stiffness.as_slice().to_vec(),
            c: m.damping.as_slice().to_vec(),
            bk: (0..contacts.len())
                .map(|j| col(&m.input_stiffness, j))
                .collect(),
            bc: (0..contacts.len())
                .map(|j| col(&m.input_damping, j))
                .collect(),
            x_m: contacts.iter().map(|c| c.x_m).collect(),
            track: contacts
                .iter()
                .map(|c| ys.iter().position(|y| *y == c.y_m).unwrap_or(0))
                .collect(),
            tracks: ys.len().max(1),
            modes_hz: modal
                .poles()
                .iter()
                .filter(|p| p.im > 0.0 && -p.re < SHARP_MODE_RATIO * p.norm())
                .map(|p| p.im / (2.0 * std::f64::consts::PI))
                .collect(),
            responses: responses
                .iter()
                .map(|r| {
                    let co = r.coefficients(model);
                    (co.sparse(), co.inputs.clone(), r.is_acceleration())
                })
                .collect(),
            roles: model.roles(),
        })
    }

    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// Number of tracks (1 or 2).
    pub fn tracks(&self) -> usize {
        self.tracks
    }

    /// Number of contacts.
    pub fn contacts(&self) -> usize {
        self.x_m.len()
    }

    /// Number of responses planned.
    pub fn responses(&self) -> usize {
        self.responses.len()
    }

    /// A scratch buffer.
    pub fn scratch(&self) -> InputsScratch {
        InputsScratch::default()
    }

    /// The displacement transmissibility of every DOF to each right-hand side `rhs[r]` of
    /// `Z(ω)·H = Σ_i w_ri·(B_i + jω B_c,i)` with the weights `w` (rows of `weights`, one per
    /// right-hand side, a weight per contact), into `out` (right-hand side × DOF). Returns false
    /// when `Z(ω)` is singular.
    pub fn solve(
        &self,
        omega: f64,
        weights: &[Vec<C64>],
        out: &mut [C64],
        s: &mut InputsScratch,
    ) -> bool {
        let n = self.n;
        let r = weights.len();
        s.z.clear();
        let w2 = omega * omega;
        for i in 0..n {
            for j in 0..n {
                let m = if i == j { self.mass[i] } else { 0.0 };
                s.z.push(C64::new(
                    self.k[i * n + j] - w2 * m,
                    omega * self.c[i * n + j],
                ));
            }
        }
        s.rhs.clear();
        s.rhs.resize(r * n, C64::new(0.0, 0.0));
        for (q, w) in weights.iter().enumerate() {
            for (c, wc) in w.iter().enumerate() {
                if *wc == C64::new(0.0, 0.0) {
                    continue;
                }
                for i in 0..n {
                    s.rhs[q * n + i] += wc * C64::new(self.bk[c][i], omega * self.bc[c][i]);
                }
            }
        }
        if !lu_solve_many(n, r, &mut s.z, &mut s.rhs) {
            return false;
        }
        out[..r * n].copy_from_slice(&s.rhs);
        true
    }

    /// The delay weights of each track at `ω` and speed `v`: `e^{jωx_i/v}` for the track's contacts,
    /// 0 for the others (rows: tracks; `v = ∞` puts every contact in phase).
    pub fn track_weights(&self, omega: f64, speed_m_s: f64) -> Vec<Vec<C64>> {
        let mut w = Vec::new();
        self.track_weights_into(omega, speed_m_s, &mut w);
        w
    }

    fn track_weights_into(&self, omega: f64, speed_m_s: f64, w: &mut Vec<Vec<C64>>) {
        w.resize(self.tracks, Vec::new());
        for row in w.iter_mut() {
            row.clear();
            row.resize(self.contacts(), C64::new(0.0, 0.0));
        }
        for i in 0..self.contacts() {
            w[self.track[i]][i] = C64::from_polar(1.0, omega * self.x_m[i] / speed_m_s);
        }
    }

    /// The single-track weights: every contact on one profile, `e^{jωx_i/v}` (one row).
    pub fn single_track_weights(&self, omega: f64, speed_m_s: f64) -> Vec<Vec<C64>> {
        vec![self
            .x_m
            .iter()
            .map(|x| C64::from_polar(1.0, omega * x / speed_m_s))
            .collect()]
    }

    /// The per-contact weights: contact `i` alone, no delay (rows: contacts).
    pub fn contact_weights(&self) -> Vec<Vec<C64>> {
        (0..self.contacts())
            .map(|i| {
                (0..self.contacts())
                    .map(|j| C64::new(f64::from(u8::from(i == j)), 0.0))
                    .collect()
            })
            .collect()
    }

    /// The value of each response for each right-hand side: `R = Σ_d p_d(jω)·H_d + Σ_i w_i·r_i(jω)`
    /// from the solutions `h` of [`InputsPlan::solve`] with `weights`, into `out` (rhs × response).
    pub fn response_values(&self, omega: f64, weights: &[Vec<C64>], h: &[C64], out: &mut [C64]) {
        let n = self.n;
        let s = C64::new(0.0, omega);
        let poly = |p: &[f64; 3]| C64::new(p[0], 0.0) + s * p[1] + s * s * p[2];
        for (q, w) in weights.iter().enumerate() {
            for (k, (dofs, inputs, _)) in self.responses.iter().enumerate() {
                let mut v = C64::new(0.0, 0.0);
                for (d, p) in dofs {
                    v += poly(p) * h[q * n + d];
                }
                for (i, p) in inputs.iter().enumerate() {
                    if w[i] != C64::new(0.0, 0.0) {
                        v += poly(p) * w[i];
                    }
                }
                out[q * self.responses.len() + k] = v;
            }
        }
    }

    /// The one-sided PSD of every DOF's acceleration and every response at `f` (DOFs, then
    /// responses, into `out`), with the road `road` on the tracks related by `coherence`;
    /// `weighting` multiplies the accelerations (and the acceleration responses). Returns false at
    /// a singular frequency.
    pub fn psd(
        &self,
        frequency_hz: f64,
        road: &TemporalRoadPsd,
        coherence: &Coherence,
        weighting: Option<&Weighting>,
        out: &mut [f64],
        s: &mut InputsScratch,
    ) -> bool {
        let n = self.n;
        let nr = self.responses.len();
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let v = road.speed_m_s();
        // The buffers live in the scratch: no allocation per frequency.
        let mut weights = std::mem::take(&mut s.weights);
        self.track_weights_into(omega, v, &mut weights);
        let t = weights.len();
        let mut h = std::mem::take(&mut s.h);
        h.resize(t * n, C64::new(0.0, 0.0));
        let mut r = std::mem::take(&mut s.r);
        r.resize(t * nr, C64::new(0.0, 0.0));
        let solved = self.solve(omega, &weights, &mut h, s);
        if solved {
            self.response_values(omega, &weights, &h, &mut r);
            let g = road.displacement_m2_hz(frequency_hz);
            let c = if t == 2 {
                coherence.at(frequency_hz / v)
            } else {
                0.0
            };
            let combine = |a: C64, b: Option<C64>| match b {
                None => a.norm_sqr(),
                Some(b) => a.norm_sqr() + b.norm_sqr() + 2.0 * c * (a * b.conj()).re,
            };
            let wsq = weighting.map_or(1.0, |w| w.magnitude_squared(frequency_hz));
            let w4 = omega.powi(4);
            for d in 0..n {
                let second = (t == 2).then(|| h[n + d]);
                out[d] = g * w4 * wsq * combine(h[d], second);
            }
            for k in 0..nr {
                let second = (t == 2).then(|| r[nr + k]);
                let ws = if self.responses[k].2 { wsq } else { 1.0 };
                out[n + k] = g * ws * combine(r[k], second);
            }
        }
        (s.weights, s.h, s.r) = (weights, h, r);
        solved
    }

    /// Band RMS of every DOF's acceleration and every response (see the module documentation).
    pub fn evaluate(
        &self,
        road: &TemporalRoadPsd,
        coherence: &Coherence,
        options: &SpectralOptions,
    ) -> Result<SpectralResult, FreqError> {
        self.evaluate_partitioned(road, coherence, options)
            .map(|(r, _)| r)
    }

    /// [`InputsPlan::evaluate`] with the converged partition, `(ln f_a, ln f_b)` per panel (the
    /// band gradient integrates its derivatives on it).
    fn evaluate_partitioned(
        &self,
        road: &TemporalRoadPsd,
        coherence: &Coherence,
        options: &SpectralOptions,
    ) -> Result<(SpectralResult, Vec<(f64, f64)>), FreqError> {
        let (f1, f2) = match options.band {
            Band::Hz { f1_hz, f2_hz } if f1_hz > 0.0 && f1_hz < f2_hz && f2_hz.is_finite() => {
                (f1_hz, f2_hz)
            }
            Band::Hz { f1_hz, f2_hz } => return Err(FreqError::Band { f1_hz, f2_hz }),
            Band::Full => {
                return Err(FreqError::VehicleModel {
                    route: "the full band (0, inf)",
                    reason: "its closed forms are of one road input; with several contacts the \
                             delays make the PSD non-rational: give a band f1 > 0 to f2",
                })
            }
        };
        let weighting = options.weighting.map(Weighting::new);
        let q = Quadrature {
            plan: self,
            road,
            coherence,
            weighting: weighting.as_ref(),
        };
        let (ms, err, evaluations, partition, converged) =
            q.integrate(f1, f2, options.rel_tol, options.max_intervals)?;
        let intervals = partition.len();
        let n = self.n;
        let rms: Vec<f64> = ms.iter().map(|v| v.max(0.0).sqrt()).collect();
        let rel: Vec<f64> = ms
            .iter()
            .zip(&err)
            .map(|(m, e)| if *m > 0.0 { 0.5 * e / m } else { 0.0 })
            .collect();
        let ratio = |a: Option<usize>, b: Option<usize>| a.zip(b).map(|(a, b)| rms[a] / rms[b]);
        let result = SpectralResult {
            seat: ratio(self.roles.seat_surface, self.roles.seat_base),
            stht: ratio(self.roles.head, self.roles.seat_surface),
            rms_m_s2: rms[..n].to_vec(),
            rms_rel_error: rel[..n].to_vec(),
            integration: Integration::Quadrature,
            evaluations,
            intervals,
            converged,
            response_rms: rms[n..].to_vec(),
            response_rel_error: rel[n..].to_vec(),
            responses_converged: converged,
        };
        Ok((result, partition))
    }
}

/// The band integral of [`InputsPlan::psd`]: global adaptive Gauss–Kronrod 7/15 in `u = ln f`.
struct Quadrature<'a> {
    plan: &'a InputsPlan,
    road: &'a TemporalRoadPsd,
    coherence: &'a Coherence,
    weighting: Option<&'a Weighting>,
}

/// One interval's Kronrod estimate and error (|K15 − G7|) per channel.
struct Panel {
    a: f64,
    b: f64,
    value: Vec<f64>,
    error: Vec<f64>,
}

/// Mean squares, their error estimates, evaluations, the partition `(ln f_a, ln f_b)`, converged.
type Integrated = (Vec<f64>, Vec<f64>, usize, Vec<(f64, f64)>, bool);

impl Quadrature<'_> {
    fn channels(&self) -> usize {
        self.plan.n + self.plan.responses.len()
    }

    fn panel(&self, a: f64, b: f64, s: &mut InputsScratch) -> Result<Panel, FreqError> {
        let nc = self.channels();
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let mut kron = vec![0.0; nc];
        let mut gauss = vec![0.0; nc];
        let mut y = vec![0.0; nc];
        for (k, (&x, &wk)) in XGK.iter().zip(&WGK).enumerate() {
            let signs: &[f64] = if x == 0.0 { &[1.0] } else { &[1.0, -1.0] };
            for &sign in signs {
                let u = mid + sign * half * x;
                let f = u.exp();
                if !self
                    .plan
                    .psd(f, self.road, self.coherence, self.weighting, &mut y, s)
                {
                    return Err(FreqError::Singular { frequency_hz: f });
                }
                for c in 0..nc {
                    // d f = f du
                    let v = y[c] * f;
                    kron[c] += wk * v;
                    if k % 2 == 1 {
                        gauss[c] += WG[k / 2] * v;
                    }
                }
            }
        }
        Ok(Panel {
            a,
            b,
            value: kron.iter().map(|v| v * half).collect(),
            error: kron
                .iter()
                .zip(&gauss)
                .map(|(k, g)| ((k - g) * half).abs())
                .collect(),
        })
    }

    /// The initial partition: 6 panels per decade, the sharp modes' frequencies, and panels no wider
    /// than one period `v/Δx` of the longest delay (the wheelbase filter's nulls); the adaptive
    /// bisection refines from there.
    fn breaks(&self, f1: f64, f2: f64) -> Vec<f64> {
        let p = self.plan;
        let span = p.x_m.iter().fold(0.0f64, |m, x| m.max(*x))
            - p.x_m.iter().fold(0.0f64, |m, x| m.min(*x));
        let step_hz = if span > 0.0 {
            self.road.speed_m_s() / span
        } else {
            f64::INFINITY
        };
        let mut breaks = vec![f1];
        let mut f = f1;
        while f < f2 {
            let next = (f * 10f64.powf(1.0 / 6.0)).min(f + step_hz);
            f = next.min(f2);
            breaks.push(f);
        }
        for &m in &p.modes_hz {
            if m > f1 && m < f2 {
                breaks.push(m);
            }
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
        breaks
    }

    fn integrate(&self, f1: f64, f2: f64, tol: f64, max: usize) -> Result<Integrated, FreqError> {
        let mut s = self.plan.scratch();
        let breaks = self.breaks(f1, f2);
        let mut panels = Vec::new();
        for w in breaks.windows(2) {
            panels.push(self.panel(w[0].ln(), w[1].ln(), &mut s)?);
        }
        let nc = self.channels();
        let mut evaluations = 15 * panels.len();
        loop {
            let mut total = vec![0.0; nc];
            let mut error = vec![0.0; nc];
            for p in &panels {
                for c in 0..nc {
                    total[c] += p.value[c];
                    error[c] += p.error[c];
                }
            }
            // A DOF whose mean square is at the rounding level of the largest (the roll of a
            // laterally symmetric car on identical tracks: zero but for rounding) has no digits
            // to converge; it neither blocks convergence nor steers the bisection.
            let floor = NEGLIGIBLE_MEAN_SQUARE
                * total[..self.plan.n].iter().fold(0.0, |m: f64, v| m.max(*v));
            let live = |c: usize| total[c] > 0.0 && (c >= self.plan.n || total[c] > floor);
            let ok = |c: usize| error[c] <= tol * total[c].abs() || !live(c);
            let done = (0..nc).all(ok);
            if done || panels.len() >= max {
                let partition = panels.iter().map(|p| (p.a, p.b)).collect();
                return Ok((total, error, evaluations, partition, done));
            }
            // Split the panel with the largest error relative to its channel's total.
            let worst = panels
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let r = (0..nc)
                        .filter(|&c| live(c))
                        .map(|c| p.error[c] / total[c])
                        .fold(0.0, f64::max);
                    (i, r)
                })
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(0, |w| w.0);
            let p = panels.swap_remove(worst);
            let mid = 0.5 * (p.a + p.b);
            panels.push(self.panel(p.a, mid, &mut s)?);
            panels.push(self.panel(mid, p.b, &mut s)?);
            evaluations += 30;
        }
    }
}

/// Solves `A X = B` for `r` right-hand sides (`b`: rhs-major, `r × n`) by LU with partial pivoting,
/// in place. Returns false when a pivot is exactly zero.
///
/// A vehicle's dynamic stiffness is sparse (chains of occupants and wheels on a few body DOFs,
/// which come last), so the updates loop over the pivot row's non-zeros only: a zero entry's
/// update `a − f·0` would leave `a` unchanged, so the result is the dense elimination's, bit for
/// bit, at a fraction of its cost.
fn lu_solve_many(n: usize, r: usize, a: &mut [C64], b: &mut [C64]) -> bool {
    let zero = C64::new(0.0, 0.0);
    let mut nz: Vec<usize> = Vec::with_capacity(n);
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].norm_sqr();
        for i in k + 1..n {
            let v = a[i * n + k].norm_sqr();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            for q in 0..r {
                b.swap(q * n + k, q * n + p);
            }
        }
        nz.clear();
        nz.extend((k + 1..n).filter(|&j| a[k * n + j] != zero));
        let inv = a[k * n + k].inv();
        for i in k + 1..n {
            if a[i * n + k] == zero {
                continue;
            }
            let f = a[i * n + k] * inv;
            if f == zero {
                continue;
            }
            a[i * n + k] = f;
            for &j in &nz {
                let t = a[k * n + j];
                a[i * n + j] -= f * t;
            }
            for q in 0..r {
                let t = b[q * n + k];
                b[q * n + i] -= f * t;
            }
        }
    }
    for q in 0..r {
        for i in (0..n).rev() {
            let mut v = b[q * n + i];
            for j in i + 1..n {
                let u = a[i * n + j];
                if u != zero {
                    v -= u * b[q * n + j];
                }
            }
            b[q * n + i] = v / a[i * n + i];
        }
    }
    true
}
