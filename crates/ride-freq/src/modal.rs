//! Modes and the modal (pole–residue) form of `H(s)`.
use faer::Mat;
use num_complex::Complex64 as C64;
use ride_model::{Matrices, Model, StateSpace};

use crate::linalg::lu_solve_in_place;
use crate::FreqError;

/// An oscillatory mode: one complex-conjugate pair of eigenvalues of the state matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Undamped natural frequency of the pair `|λ|/2π`, Hz.
    pub frequency_hz: f64,
    /// Damped natural frequency `Im λ/2π`, Hz.
    pub damped_frequency_hz: f64,
    /// Damping ratio `−Re λ/|λ|`.
    pub damping_ratio: f64,
    /// The eigenvalue with positive imaginary part, 1/s.
    pub eigenvalue: C64,
    /// Displacement part of the eigenvector, DOF order, scaled so that its largest entry is 1.
    pub shape: Vec<C64>,
}

impl Mode {
    /// True when the damping ratio is below `threshold`, decided on the eigenvalue
    /// (`−Re λ < threshold·|λ|`) so that a ratio that underflows to 0 (a subnormal damper) still
    /// counts.
    pub fn is_lightly_damped(&self, threshold: f64) -> bool {
        -self.eigenvalue.re < threshold * self.eigenvalue.norm()
    }
}

/// The damping ratio below which `ride check-model` notes a mode as lightly damped: its resonance
/// is then narrower than a millionth of its frequency, spectral results scale like `1/ζ` near it,
/// and they are only as good as the damping that sets `ζ` (see [`spectral`](mod@crate::spectral) for what is
/// resolved and what is refused).
pub const LIGHT_DAMPING_RATIO: f64 = 1e-6;

/// The modes of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Oscillatory modes, one per complex pair, sorted by [`Mode::frequency_hz`].
    pub oscillatory: Vec<Mode>,
    /// Real (overdamped) eigenvalues, 1/s, sorted by magnitude.
    pub real_poles_per_s: Vec<f64>,
    /// Undamped natural frequencies from `K φ = ω² M φ`, Hz, ascending.
    pub undamped_hz: Vec<f64>,
}

impl Modes {
    /// The oscillatory modes whose damping ratio is below `threshold` (e.g.
    /// [`LIGHT_DAMPING_RATIO`]), with their index in [`Modes::oscillatory`], in that order.
    pub fn lightly_damped(&self, threshold: f64) -> Vec<(usize, &Mode)> {
        self.oscillatory
            .iter()
            .enumerate()
            .filter(|(_, m)| m.is_lightly_damped(threshold))
            .collect()
    }
}

/// `H_d(s) = Σ_k R_dk/(s − λ_k)`: the displacement transmissibility of every DOF as a sum over the
/// `2n` poles of the state matrix, factored once and evaluated on any grid.
///
/// ## Accuracy at high frequency
/// Far above the modes `|H_d|` falls like `|s|^(−r_d)` (`r_d` is the relative degree of `H_d`, 9 for
/// the head of the paper's chain) while each term of the sum falls like `1/|s|`: the plain sum loses
/// digits to cancellation. Because the moments `Σ_k R_dk λ_k^j` vanish for `j ≤ r_d − 2`, the same
/// function is, exactly, `H_d(s) = s^(−m) Σ_k R_dk λ_k^m/(s − λ_k)` for any `m ≤ r_d − 1`, a sum
/// without that cancellation. The plan picks, per DOF and frequency, the `m` with the smallest
/// rounding-error bound `Σ_k |R_dk λ_k^m| / (|s|^m |s − λ_k|)`. `r_d` comes from the network: the
/// shortest path from the road, one per damped link and two per spring-only link.
#[derive(Debug, Clone)]
pub struct ModalForm {
    n: usize,
    poles: Vec<C64>,
    /// Residues, DOF-major: `residues[d * 2n + k]`.
    residues: Vec<C64>,
    shapes: Vec<C64>,
    /// `φ_kᵀ Z'(λ_k) φ_k` per pole: `Z(s)⁻¹ = Σ_k φ_k φ_kᵀ / (n_k (s − λ_k))`.
    pole_norms: Vec<C64>,
    /// Per DOF: the deflated residues `R_dk λ_k^m` for m = 0..=m_max, and the ω above which each m
    /// is used.
    deflated: Vec<Deflation>,
}

#[derive(Debug, Clone)]
struct Deflation {
    /// `residues[m][k] = R_dk λ_k^m`.
    residues: Vec<Vec<C64>>,
    /// `(omega_from, m)`, ascending in omega; the first entry starts at 0.
    switch: Vec<(f64, usize)>,
}

/// Imaginary parts below this fraction of |λ| count as a real pole.
const REAL_POLE_REL: f64 = 1e-10;

impl ModalForm {
    /// Eigen-decomposes the state matrix of `model` and forms the residues of every displacement.
    pub fn new(model: &Model) -> Result<Self, FreqError> {
        Self::from_parts(&model.assemble(), &model.state_space())
    }

    /// As [`ModalForm::new`], from the model's matrices and realisation.
    ///
    /// The eigenvalues of the state matrix (faer) are the starting guesses. Each pair `(λ, φ)` of
    /// eigenvalue and displacement shape is then refined on the quadratic eigenproblem
    /// `Z(λ) φ = 0`, `Z(s) = M s² + C s + K`, by inverse iteration with a Newton update of `λ`, and the
    /// residue comes from the symmetric form of `Z`:
    /// `R_k = φ_k (φ_kᵀ (b + λ_k b_c)) / (φ_kᵀ Z'(λ_k) φ_k)`, `Z'(s) = 2 M s + C`.
    /// This avoids inverting the eigenvector matrix.
    pub fn from_parts(mats: &Matrices, ss: &StateSpace) -> Result<Self, FreqError> {
        let Refined {
            n,
            poles,
            residues,
            shapes,
            pole_norms,
        } = Refined::new(mats, ss)?;
        let ns = poles.len();
        let degrees = relative_degrees(ss);
        let deflated = (0..n)
            .map(|d| Deflation::plan(&poles, &residues[d * ns..(d + 1) * ns], degrees[d]))
            .collect();
        Ok(ModalForm {
            n,
            poles,
            residues,
            shapes,
            pole_norms,
            deflated,
        })
    }

    /// The poles of [`ModalForm::new`] alone, bit for bit (the same eigenvalues refined the same
    /// way), without the deflation plans of its residues: what a stability check needs, in a
    /// fraction of the time.
    pub fn poles_of(model: &Model) -> Result<Vec<C64>, FreqError> {
        Ok(Refined::new(&model.assemble(), &model.state_space())?.poles)
    }

    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// The `2n` poles (eigenvalues of the state matrix), 1/s, in the eigensolver's order.
    pub fn poles(&self) -> &[C64] {
        &self.poles
    }

    /// Residue of DOF `d` at pole `k`.
    pub fn residue(&self, d: usize, k: usize) -> C64 {
        self.residues[d * self.poles.len() + k]
    }

    /// `H(jω)` of every DOF into `out` (length n), with `inv` (length 2n) as scratch.
    #[inline]
    pub fn evaluate_with(&self, omega: f64, out: &mut [C64], inv: &mut [C64]) {
        let s = C64::new(0.0, omega);
        for (g, &p) in inv.iter_mut().zip(&self.poles) {
            *g = (s - p).inv();
        }
        for (o, defl) in out.iter_mut().zip(&self.deflated) {
            let m = defl.order_at(omega);
            let mut acc = C64::new(0.0, 0.0);
            for (rk, gk) in defl.residues[m].iter().zip(inv.iter()) {
                acc += rk * gk;
            }
            *o = acc * inverse_power(omega, m);
        }
    }

    /// Scratch for [`ModalForm::evaluate_batch`].
    pub fn scratch(&self) -> ModalScratch {
        let np = self.poles.len();
        ModalScratch {
            g: vec![[0.0; LANES]; np],
            gi: vec![[0.0; LANES]; np],
        }
    }

    /// `H(jω)` of every DOF at every `omegas[i]` into `out[i * n + d]`, [`LANES`] frequencies at a
    /// time (the same sums as [`ModalForm::evaluate_with`]).
    pub fn evaluate_batch(&self, omegas: &[f64], out: &mut [C64], scratch: &mut ModalScratch) {
        let n = self.n;
        assert_eq!(
            out.len(),
            omegas.len() * n,
            "out must hold n values per frequency"
        );
        let mut inv: Vec<C64> = Vec::new();
        for (ws, os) in omegas.chunks(LANES).zip(out.chunks_mut(LANES * n)) {
            if ws.len() < LANES / 2 {
                inv.resize(self.poles.len(), C64::new(0.0, 0.0));
                for (&w, o) in ws.iter().zip(os.chunks_exact_mut(n)) {
                    self.evaluate_with(w, o, &mut inv);
                }
                continue;
            }
            // A short batch is padded with its last frequency; only the real lanes are written.
            let w: [f64; LANES] = std::array::from_fn(|l| ws[l.min(ws.len() - 1)]);
            let used = ws.len();
            for (k, p) in self.poles.iter().enumerate() {
                let (g, gi) = (&mut scratch.g[k], &mut scratch.gi[k]);
                for l in 0..LANES {
                    // 1/(jω − λ) = (a − jb)/(a² + b²), a = −Re λ, b = ω − Im λ
                    let a = -p.re;
                    let b = w[l] - p.im;
                    let q = 1.0 / (a * a + b * b);
                    g[l] = a * q;
                    gi[l] = -b * q;
                }
            }
            for (d, defl) in self.deflated.iter().enumerate() {
                let m0 = defl.order_at(w[0]);
                if defl.order_at(w[used - 1]) == m0 {
                    let (mut acc, mut acci) = ([0.0; LANES], [0.0; LANES]);
                    for (k, r) in defl.residues[m0].iter().enumerate() {
                        let (g, gi) = (&scratch.g[k], &scratch.gi[k]);
                        for l in 0..LANES {
                            acc[l] += r.re * g[l] - r.im * gi[l];
                            acci[l] += r.re * gi[l] + r.im * g[l];
                        }
                    }
                    for l in 0..used {
                        os[l * n + d] = C64::new(acc[l], acci[l]) * inverse_power(w[l], m0);
                    }
                } else {
                    for l in 0..used {
                        let m = defl.order_at(w[l]);
                        let mut acc = C64::new(0.0, 0.0);
                        for (k, r) in defl.residues[m].iter().enumerate() {
                            acc += r * C64::new(scratch.g[k][l], scratch.gi[k][l]);
                        }
                        os[l * n + d] = acc * inverse_power(w[l], m);
                    }
                }
            }
        }
    }

    /// `H(jω)·x` of every DOF into `out` (length n), where `x = jω − λ_k` is given exactly for the
    /// pole `k` (`x = −Re λ_k + jδ` with `ω = Im λ_k + δ`), with `g` (length 2n) as scratch.
    ///
    /// This is how a resonance far narrower than the spacing of doubles near its frequency is still
    /// evaluated to full relative precision: the resonant term contributes its residue (`R_dk·1`),
    /// every other term `R_dl·x/(jω − λ_l)`, so nothing divides by the tiny `x` and the offset `δ`
    /// from the pole is never rounded into `ω`. `ω` itself only enters the smooth terms.
    pub fn evaluate_times_pole(
        &self,
        omega: f64,
        k: usize,
        x: C64,
        out: &mut [C64],
        g: &mut [C64],
    ) {
        let s = C64::new(0.0, omega);
        for (l, (gl, &p)) in g.iter_mut().zip(&self.poles).enumerate() {
            *gl = if l == k {
                C64::new(1.0, 0.0)
            } else {
                x / (s - p)
            };
        }
        for (o, defl) in out.iter_mut().zip(&self.deflated) {
            let m = defl.order_at(omega);
            let mut acc = C64::new(0.0, 0.0);
            for (rk, gk) in defl.residues[m].iter().zip(g.iter()) {
                acc += rk * gk;
            }
            *o = acc * inverse_power(omega, m);
        }
    }

    /// `Z(jω)⁻¹·x` (row-major n × n into `out`) from the modal expansion
    /// `Z(s)⁻¹ = Σ_l φ_l φ_lᵀ / (n_l (s − λ_l))`, `n_l = φ_lᵀ Z'(λ_l) φ_l`, with `x = jω − λ_k` given
    /// exactly as in [`ModalForm::evaluate_times_pole`]; `g` (length 2n) is scratch. The plain sum:
    /// accurate near a resonance (where its term dominates), not far above every mode.
    pub fn inverse_times_pole(&self, omega: f64, k: usize, x: C64, out: &mut [C64], g: &mut [C64]) {
        let n = self.n;
        let ns = self.poles.len();
        let s = C64::new(0.0, omega);
        for (l, (gl, &p)) in g.iter_mut().zip(&self.poles).enumerate() {
            let r = if l == k {
                C64::new(1.0, 0.0)
            } else {
                x / (s - p)
            };
            *gl = r / self.pole_norms[l];
        }
        out.fill(C64::new(0.0, 0.0));
        for (l, gl) in g.iter().enumerate() {
            for d in 0..n {
                let a = self.shapes[d * ns + l] * gl;
                for i in 0..n {
                    out[d * n + i] += a * self.shapes[i * ns + l];
                }
            }
        }
    }

    /// The plain pole–residue sum `Σ_k R_dk/(jω − λ_k)` without deflation (for tests).
    pub fn evaluate_plain(&self, omega: f64) -> Vec<C64> {
        let s = C64::new(0.0, omega);
        let ns = self.poles.len();
        (0..self.n)
            .map(|d| {
                (0..ns)
                    .map(|k| self.residues[d * ns + k] / (s - self.poles[k]))
                    .sum()
            })
            .collect()
    }

    /// Allocating form of [`ModalForm::evaluate_with`].
    pub fn evaluate(&self, omega: f64) -> Vec<C64> {
        let mut out = vec![C64::new(0.0, 0.0); self.n];
        let mut inv = vec![C64::new(0.0, 0.0); self.poles.len()];
        self.evaluate_with(omega, &mut out, &mut inv);
        out
    }

    /// True when every pole has a negative real part (the model is asymptotically stable, so that
    /// `H(jω)` is finite for every real ω and spectral RMS values are finite).
    pub fn is_stable(&self) -> bool {
        all_stable(&self.poles)
    }

    /// The pole with the largest real part (the least damped).
    pub fn least_damped_pole(&self) -> C64 {
        least_damped(&self.poles)
    }

    /// Sorts the poles into oscillatory modes and real poles.
    pub fn modes(&self, model: &Model) -> Result<Modes, FreqError> {
        let ns = self.poles.len();
        let mut oscillatory = Vec::new();
        let mut real_poles_per_s = Vec::new();
        for (k, &p) in self.poles.iter().enumerate() {
            let mag = p.norm();
            if p.im.abs() <= REAL_POLE_REL * mag {
                real_poles_per_s.push(p.re);
            } else if p.im > 0.0 {
                let mut shape: Vec<C64> = (0..self.n).map(|d| self.shapes[d * ns + k]).collect();
                let big = shape.iter().copied().fold(C64::new(0.0, 0.0), |a, c| {
                    if c.norm() > a.norm() {
                        c
                    } else {
                        a
                    }
                });
                for c in &mut shape {
                    *c /= big;
                }
                oscillatory.push(Mode {
                    frequency_hz: mag / (2.0 * std::f64::consts::PI),
                    damped_frequency_hz: p.im / (2.0 * std::f64::consts::PI),
                    damping_ratio: -p.re / mag,
                    eigenvalue: p,
                    shape,
                });
            }
        }
        oscillatory.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        real_poles_per_s.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        Ok(Modes {
            oscillatory,
            real_poles_per_s,
            undamped_hz: undamped_frequencies_hz(model)?,
        })
    }
}

/// Frequencies evaluated together by [`ModalForm::evaluate_batch`].
pub const LANES: usize = 16;

/// Scratch of [`ModalForm::evaluate_batch`]: `1/(jω_l − λ_k)` for a batch of frequencies.
#[derive(Debug, Clone)]
pub struct ModalScratch {
    g: Vec<[f64; LANES]>,
    gi: Vec<[f64; LANES]>,
}

/// `(jω)^(−m) = ω^(−m)·(−j)^m`.
#[inline]
fn inverse_power(omega: f64, m: usize) -> C64 {
    if m == 0 {
        return C64::new(1.0, 0.0);
    }
    let mag = omega.powi(-(m as i32));
    match m % 4 {
        0 => C64::new(mag, 0.0),
        1 => C64::new(0.0, -mag),
        2 => C64::new(-mag, 0.0),
        _ => C64::new(0.0, mag),
    }
}

/// Scales `v` so that its largest entry is 1.
fn normalise(v: &mut [C64]) {
    let big = v.iter().copied().fold(
        C64::new(0.0, 0.0),
        |a, c| if c.norm() > a.norm() { c } else { a },
    );
    if big.norm() > 0.0 {
        for c in v.iter_mut() {
            *c /= big;
        }
    }
}

/// `Z(λ) = M λ² + C λ + K`, row-major.
fn dynamic_stiffness(m: &Matrices, lambda: C64, z: &mut [C64]) {
    let n = m.len();
    for i in 0..n {
        for j in 0..n {
            let mass = if i == j { m.mass[i] } else { 0.0 };
            z[i * n + j] =
                lambda * lambda * mass + lambda * m.damping[(i, j)] + m.stiffness[(i, j)];
        }
    }
}

/// `y = Z'(λ) φ = (2 M λ + C) φ`.
fn derivative_times(m: &Matrices, lambda: C64, phi: &[C64], y: &mut [C64]) {
    let n = m.len();
    for i in 0..n {
        let mut acc = 2.0 * lambda * m.mass[i] * phi[i];
        for j in 0..n {
            acc += m.damping[(i, j)] * phi[j];
        }
        y[i] = acc;
    }
}

/// True when every pole of `poles` has a negative real part ([`ModalForm::is_stable`]).
pub fn all_stable(poles: &[C64]) -> bool {
    poles.iter().all(|p| p.re < 0.0)
}

/// The pole of `poles` with the largest real part ([`ModalForm::least_damped_pole`]).
pub fn least_damped(poles: &[C64]) -> C64 {
    poles
        .iter()
        .copied()
        .fold(C64::new(f64::NEG_INFINITY, 0.0), |a, p| {
            if p.re > a.re {
                p
            } else {
                a
            }
        })
}

/// The eigenvalues of the state matrix refined on the quadratic eigenproblem, with their
/// displacement shapes, residues and `φᵀ Z'(λ) φ` (see [`ModalForm::from_parts`]).
struct Refined {
    n: usize,
    poles: Vec<C64>,
    residues: Vec<C64>,
    shapes: Vec<C64>,
    pole_norms: Vec<C64>,
}

impl Refined {
    fn new(mats: &Matrices, ss: &StateSpace) -> Result<Self, FreqError> {
        let ns = ss.states();
        let n = ss.dofs();
        let a = Mat::<f64>::from_fn(ns, ns, |i, j| ss.a[(i, j)]);
        let eig = a.eigen().map_err(|_| FreqError::EigenNoConvergence)?;
        let u = eig.U();
        let s = eig.S();
        let mut poles: Vec<C64> = Vec::with_capacity(ns);
        let mut shapes = vec![C64::new(0.0, 0.0); n * ns];
        let mut residues = vec![C64::new(0.0, 0.0); n * ns];
        let mut pole_norms = Vec::with_capacity(ns);
        let mut z = vec![C64::new(0.0, 0.0); n * n];
        let mut phi = vec![C64::new(0.0, 0.0); n];
        let mut y = vec![C64::new(0.0, 0.0); n];
        for k in 0..ns {
            let mut lambda = s[k];
            for (d, p) in phi.iter_mut().enumerate() {
                *p = u[(d, k)];
            }
            normalise(&mut phi);
            for _ in 0..3 {
                dynamic_stiffness(mats, lambda, &mut z);
                derivative_times(mats, lambda, &phi, &mut y);
                if !lu_solve_in_place(n, &mut z, &mut y) || y.iter().any(|c| !c.is_finite()) {
                    break; // λ is exact to working precision
                }
                phi.copy_from_slice(&y);
                normalise(&mut phi);
                dynamic_stiffness(mats, lambda, &mut z);
                let num = bilinear(&phi, &z, n);
                derivative_times(mats, lambda, &phi, &mut y);
                let den: C64 = phi.iter().zip(&y).map(|(a, b)| a * b).sum();
                if den.norm() == 0.0 {
                    return Err(FreqError::Defective);
                }
                lambda -= num / den;
            }
            derivative_times(mats, lambda, &phi, &mut y);
            let den: C64 = phi.iter().zip(&y).map(|(a, b)| a * b).sum();
            if den.norm() == 0.0 || !den.is_finite() {
                return Err(FreqError::Defective);
            }
            let force: C64 = (0..n)
                .map(|d| phi[d] * (mats.road_stiffness[d] + lambda * mats.road_damping[d]))
                .sum();
            for d in 0..n {
                shapes[d * ns + k] = phi[d];
                residues[d * ns + k] = phi[d] * force / den;
            }
            poles.push(lambda);
            pole_norms.push(den);
        }
        Ok(Refined {
            n,
            poles,
            residues,
            shapes,
            pole_norms,
        })
    }
}

/// `φᵀ Z φ` (no conjugation: `Z` is complex symmetric).
fn bilinear(phi: &[C64], z: &[C64], n: usize) -> C64 {
    let mut acc = C64::new(0.0, 0.0);
    for i in 0..n {
        let mut row = C64::new(0.0, 0.0);
        for j in 0..n {
            row += z[i * n + j] * phi[j];
        }
        acc += phi[i] * row;
    }
    acc
}

impl Deflation {
    fn plan(poles: &[C64], r: &[C64], relative_degree: usize) -> Self {
        let mut residues = vec![r.to_vec()];
        // Keep m while the dropped moment Σ R λ^(m−1) is negligible next to its terms.
        for m in 1..relative_degree {
            let prev = &residues[m - 1];
            let moment: C64 = prev.iter().sum();
            let scale: f64 = prev.iter().map(|c| c.norm()).sum();
            if moment.norm() > 1e-8 * scale {
                break;
            }
            residues.push(prev.iter().zip(poles).map(|(c, p)| c * p).collect());
        }
        // Error bound of each m on a log grid; the best m per grid point gives the switch points.
        let (lo, hi) = poles.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
            (lo.min(p.norm()), hi.max(p.norm()))
        });
        let mags: Vec<Vec<f64>> = residues
            .iter()
            .map(|r| r.iter().map(|c| c.norm()).collect())
            .collect();
        let mut switch = vec![(0.0, 0)];
        let steps = 200;
        let (a, b) = ((lo * 1e-2).ln(), (hi * 1e2).ln());
        let mut dist = vec![0.0; poles.len()];
        for i in 0..=steps {
            let w = (a + (b - a) * i as f64 / steps as f64).exp();
            for (d, p) in dist.iter_mut().zip(poles) {
                *d = 1.0 / (C64::new(0.0, w) - p).norm();
            }
            let mut best = (f64::INFINITY, 0);
            for (m, mag) in mags.iter().enumerate() {
                let bound =
                    mag.iter().zip(&dist).map(|(r, d)| r * d).sum::<f64>() / w.powi(m as i32);
                if bound < best.0 {
                    best = (bound, m);
                }
            }
            if best.1 != switch.last().map(|s| s.1).unwrap_or(0) {
                switch.push((w, best.1));
            }
        }
        Deflation { residues, switch }
    }

    #[inline]
    fn order_at(&self, omega: f64) -> usize {
        let mut m = 0;
        for &(w, order) in &self.switch {
            if omega >= w {
                m = order;
            } else {
                break;
            }
        }
        m
    }
}

/// Relative degree of each displacement transfer function `H_d`: the shortest path from the road,
/// counting one for a link with a damper and two for a spring-only link (read off the state space:
/// a nonzero damping coupling is one derivative, a stiffness coupling two).
fn relative_degrees(ss: &StateSpace) -> Vec<usize> {
    let n = ss.dofs();
    let inf = usize::MAX / 4;
    let mut dist = vec![inf; n];
    for i in 0..n {
        if ss.b[i] != 0.0 {
            dist[i] = 1; // a road damper: velocity coupling
        } else if ss.b[n + i] != 0.0 {
            dist[i] = 2;
        }
    }
    // Bellman–Ford relaxation (n is small).
    for _ in 0..n {
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let cost = if ss.a[(n + i, n + j)] != 0.0 {
                    1
                } else if ss.a[(n + i, j)] != 0.0 {
                    2
                } else {
                    continue;
                };
                if dist[j] + cost < dist[i] {
                    dist[i] = dist[j] + cost;
                }
            }
        }
    }
    dist.into_iter().map(|d| d.min(2 * n)).collect()
}

/// Undamped natural frequencies (Hz, ascending) from `K φ = ω² M φ`, via the symmetric eigenproblem
/// of `M^(−1/2) K M^(−1/2)`.
pub fn undamped_frequencies_hz(model: &Model) -> Result<Vec<f64>, FreqError> {
    let m = model.assemble();
    let n = m.len();
    let s: Vec<f64> = m.mass.iter().map(|x| 1.0 / x.sqrt()).collect();
    let a = Mat::<f64>::from_fn(n, n, |i, j| s[i] * m.stiffness[(i, j)] * s[j]);
    let ev = a
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|_| FreqError::EigenNoConvergence)?;
    let mut hz: Vec<f64> = ev
        .into_iter()
        .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    hz.sort_by(f64::total_cmp);
    Ok(hz)
}
