//! Exact discretisation (Van Loan) and the stepping kernels.
//!
//! With step `h = 1/fs`, the exponential of the augmented matrix
//!
//! ```text
//!        ⎡ A h   B h   0 ⎤          ⎡ Φ   Γ   Γ₁ ⎤
//!  F  =  ⎢ 0     0     1 ⎥,  e^F =  ⎢ 0   1   1  ⎥
//!        ⎣ 0     0     0 ⎦          ⎣ 0   0   1  ⎦
//! ```
//!
//! gives `Φ = e^{Ah}`, `Γ = ∫₀ʰ e^{Aτ} dτ B` and `Γ₁ = ∫₀ʰ e^{A(h−s)} B s/h ds` in one exponential.
//! ZOH (road held at `y_k` over the step): `x_{k+1} = Φ x_k + Γ y_k`. FOH (road linear between the
//! samples): `x_{k+1} = Φ x_k + Γ₀ y_k + Γ₁ y_{k+1}` with `Γ₀ = Γ − Γ₁`. Both are exact for their hold:
//! the only approximation is the hold itself.
use ride_model::{Matrix, Model, StateSpace};

use crate::metrics::FixedMetrics;
use crate::{expm, Metrics, TimeError};

/// `(Φ, Γ, Γ₁)` of `ẋ = A x + B u` with step `h`, from one exponential of the `(n+2)`-square
/// augmented matrix (see the module documentation): `Φ = e^{Ah}`, `Γ = ∫₀ʰ e^{Aτ}dτ B`,
/// `Γ₁ = ∫₀ʰ e^{A(h−s)} B s/h ds`. ZOH uses `(Φ, Γ)`; FOH uses `(Φ, Γ − Γ₁, Γ₁)`.
pub(crate) fn van_loan(
    a: &Matrix,
    b: &[f64],
    h: f64,
) -> Result<(Matrix, Vec<f64>, Vec<f64>), TimeError> {
    let n = b.len();
    let mut f = Matrix::zeros(n + 2, n + 2);
    for i in 0..n {
        for j in 0..n {
            f[(i, j)] = a[(i, j)] * h;
        }
        f[(i, n)] = b[i] * h;
    }
    f[(n, n + 1)] = 1.0;
    let e = expm(&f)?;
    let phi = Matrix::from_fn(n, n, |i, j| e[(i, j)]);
    let gamma: Vec<f64> = (0..n).map(|i| e[(i, n)]).collect();
    let gamma_slope: Vec<f64> = (0..n).map(|i| e[(i, n + 1)]).collect();
    Ok((phi, gamma, gamma_slope))
}

/// How the road behaves between two samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hold {
    /// Zero-order hold: `y(t) = y_k` on `[t_k, t_{k+1})`.
    Zoh,
    /// First-order hold: `y` linear between `y_k` and `y_{k+1}` (exact for a piecewise-linear road).
    #[default]
    Foh,
}

impl Hold {
    /// `"zoh"` or `"foh"`.
    pub fn name(self) -> &'static str {
        match self {
            Hold::Zoh => "zoh",
            Hold::Foh => "foh",
        }
    }
}

/// One output sample handed to a simulation sink.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Sample index `k`; the time is `k / fs`.
    pub index: usize,
    /// Road displacement `y_k`, m.
    pub road_m: f64,
    /// Road velocity `ẏ_k` as the accelerations see it, m/s: the FOH slope (mean of the two
    /// segments meeting at `t_k`, one-sided at the ends), 0 for ZOH.
    pub road_velocity_m_s: f64,
    /// Absolute acceleration of every DOF at `t_k`, m/s², DOF order.
    pub acceleration_m_s2: &'a [f64],
    /// The state `x_k = [q; q̇ − M⁻¹ b_c y]` at `t_k` (see [`ride_model::StateSpace`]).
    pub state: &'a [f64],
}

/// A model discretised once at a sampling rate and a hold, to be stepped over any road.
#[derive(Debug, Clone)]
pub struct Discretised {
    fs_hz: f64,
    hold: Hold,
    phi: Matrix,
    gamma0: Vec<f64>,
    gamma1: Vec<f64>,
    acc_c: Matrix,
    acc_d: Vec<f64>,
    acc_e: Vec<f64>,
    kernel: Kernel,
}

impl Discretised {
    /// Discretises `model` at `fs_hz` with `hold`.
    ///
    /// # Errors
    /// [`TimeError::SamplingRate`] unless `fs_hz` is finite and > 0; the errors of [`expm`].
    pub fn new(model: &Model, fs_hz: f64, hold: Hold) -> Result<Self, TimeError> {
        Discretised::from_state_space(&model.state_space(), fs_hz, hold)
    }

    /// Discretises a state-space realisation (see [`Discretised::new`]).
    pub fn from_state_space(ss: &StateSpace, fs_hz: f64, hold: Hold) -> Result<Self, TimeError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(TimeError::SamplingRate(fs_hz));
        }
        let (phi, gamma, gamma_slope) = van_loan(&ss.a, &ss.b, 1.0 / fs_hz)?;
        let (gamma0, gamma1) = match hold {
            Hold::Zoh => (gamma, vec![0.0; ss.states()]),
            Hold::Foh => (
                gamma.iter().zip(&gamma_slope).map(|(g, s)| g - s).collect(),
                gamma_slope,
            ),
        };
        let kernel = Kernel::new(&phi, &gamma0, &gamma1, &ss.acc_c, &ss.acc_d, &ss.acc_e);
        Ok(Discretised {
            fs_hz,
            hold,
            phi,
            gamma0,
            gamma1,
            acc_c: ss.acc_c.clone(),
            acc_d: ss.acc_d.clone(),
            acc_e: ss.acc_e.clone(),
            kernel,
        })
    }

    /// Sampling rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The hold.
    pub fn hold(&self) -> Hold {
        self.hold
    }

    /// Number of states (`2n`).
    pub fn states(&self) -> usize {
        self.gamma0.len()
    }

    /// Number of DOFs (acceleration outputs).
    pub fn dofs(&self) -> usize {
        self.acc_d.len()
    }

    /// `Φ = e^{Ah}`.
    pub fn phi(&self) -> &Matrix {
        &self.phi
    }

    /// The input vector of `y_k` (`Γ` for ZOH, `Γ − Γ₁` for FOH).
    pub fn gamma0(&self) -> &[f64] {
        &self.gamma0
    }

    /// The input vector of `y_{k+1}` (`Γ₁` for FOH, zero for ZOH).
    pub fn gamma1(&self) -> &[f64] {
        &self.gamma1
    }

    /// Simulates from rest (`x_0 = 0`) over the road samples `y_0, y_1, …` taken at `t_k = k/fs`,
    /// handing every sample to `sink`; returns the number of samples. Memory is constant: nothing is
    /// stored.
    ///
    /// Accelerations are `C_a x_k + D_a y_k + E_a ẏ_k`. With a road damper (`E_a ≠ 0`), `ẏ_k` is the
    /// slope of the held road: for FOH the mean of the slopes of the two segments that meet at `t_k`
    /// (one-sided at the first and the last sample), for ZOH zero (the held road is flat between
    /// samples; its jumps act through the state, whose definition absorbs them).
    pub fn simulate<I, F>(&self, road: I, sink: F) -> usize
    where
        I: IntoIterator<Item = f64>,
        F: FnMut(Sample<'_>),
    {
        self.step(road.into_iter(), None, sink)
    }

    /// As [`Discretised::simulate`], with `metrics` observing every output sample inside the
    /// stepping kernel (in fixed-size arrays, at the kernel's SIMD level): the same bits as
    /// calling [`Metrics::observe`] on each sample in `sink`, without leaving the loop for it.
    pub fn simulate_metrics<I, F>(&self, road: I, metrics: &mut Metrics, sink: F) -> usize
    where
        I: IntoIterator<Item = f64>,
        F: FnMut(Sample<'_>),
    {
        self.step(road.into_iter(), Some(metrics), sink)
    }

    fn step<I, F>(&self, road: I, metrics: Option<&mut Metrics>, mut sink: F) -> usize
    where
        I: Iterator<Item = f64>,
        F: FnMut(Sample<'_>),
    {
        let slope_gain = match self.hold {
            Hold::Zoh => 0.0,
            Hold::Foh => self.fs_hz,
        };
        // Runtime dispatch to AVX2 where the CPU has it; the arithmetic is the same plain
        // multiply-then-add on every path (no FMA contraction), so results are bit-identical.
        let arch = pulp::Arch::new();
        macro_rules! fixed {
            ($k:expr) => {
                arch.dispatch(Run {
                    kernel: &**$k,
                    road,
                    slope_gain,
                    metrics,
                    sink,
                })
            };
        }
        match &self.kernel {
            Kernel::S4(k) => fixed!(k),
            Kernel::S8(k) => fixed!(k),
            Kernel::S16(k) => fixed!(k),
            Kernel::S32(k) => fixed!(k),
            Kernel::Dynamic => match metrics {
                Some(m) => self.run_dynamic(road, slope_gain, |s| {
                    m.observe(&s);
                    sink(s)
                }),
                None => self.run_dynamic(road, slope_gain, sink),
            },
        }
    }

    /// Plain-loop stepping for models too large for the fixed-size kernels.
    fn run_dynamic<I, F>(&self, mut road: I, slope_gain: f64, mut sink: F) -> usize
    where
        I: Iterator<Item = f64>,
        F: FnMut(Sample<'_>),
    {
        let (n, p) = (self.states(), self.dofs());
        let mut x = vec![0.0; n];
        let mut xn = vec![0.0; n];
        let mut acc = vec![0.0; p];
        let Some(mut y) = road.next() else { return 0 };
        let mut y_prev: Option<f64> = None;
        let mut k = 0;
        loop {
            let y_next = road.next();
            let slope = slope_gain * centred_difference(y_prev, y, y_next);
            for (i, a) in acc.iter_mut().enumerate() {
                let row = self.acc_c.row(i);
                *a = self.acc_d[i] * y
                    + self.acc_e[i] * slope
                    + row.iter().zip(&x).map(|(c, x)| c * x).sum::<f64>();
            }
            sink(Sample {
                index: k,
                road_m: y,
                road_velocity_m_s: slope,
                acceleration_m_s2: &acc,
                state: &x,
            });
            k += 1;
            let Some(yn) = y_next else { return k };
            for (i, v) in xn.iter_mut().enumerate() {
                let row = self.phi.row(i);
                *v = self.gamma0[i] * y
                    + self.gamma1[i] * yn
                    + row.iter().zip(&x).map(|(c, x)| c * x).sum::<f64>();
            }
            std::mem::swap(&mut x, &mut xn);
            y_prev = Some(y);
            y = yn;
        }
    }
}

/// `(y_{k+1} − y_{k−1}) / 2` in units of the step, one-sided at the ends, 0 for a single sample.
#[inline(always)]
fn centred_difference(prev: Option<f64>, y: f64, next: Option<f64>) -> f64 {
    match (prev, next) {
        (Some(p), Some(n)) => 0.5 * (n - p),
        (None, Some(n)) => n - y,
        (Some(p), None) => y - p,
        (None, None) => 0.0,
    }
}

/// The stepping kernel, chosen by size: fixed-size arrays (padded with zeros) let the compiler keep
/// the state in registers and vectorise, which is what makes a step take nanoseconds.
#[derive(Debug, Clone)]
enum Kernel {
    S4(Box<Fixed<4, 2>>),
    S8(Box<Fixed<8, 4>>),
    S16(Box<Fixed<16, 8>>),
    S32(Box<Fixed<32, 16>>),
    Dynamic,
}

impl Kernel {
    fn new(phi: &Matrix, g0: &[f64], g1: &[f64], c: &Matrix, d: &[f64], e: &[f64]) -> Kernel {
        let n = g0.len();
        match n {
            0..=4 => Kernel::S4(Box::new(Fixed::new(phi, g0, g1, c, d, e))),
            5..=8 => Kernel::S8(Box::new(Fixed::new(phi, g0, g1, c, d, e))),
            9..=16 => Kernel::S16(Box::new(Fixed::new(phi, g0, g1, c, d, e))),
            17..=32 => Kernel::S32(Box::new(Fixed::new(phi, g0, g1, c, d, e))),
            _ => Kernel::Dynamic,
        }
    }
}

/// A kernel run packaged for [`pulp::Arch::dispatch`], which compiles it for the CPU's SIMD level.
struct Run<'a, K, I, F> {
    kernel: &'a K,
    road: I,
    slope_gain: f64,
    metrics: Option<&'a mut Metrics>,
    sink: F,
}

impl<const S: usize, const P: usize, I, F> pulp::WithSimd for Run<'_, Fixed<S, P>, I, F>
where
    I: Iterator<Item = f64>,
    F: FnMut(Sample<'_>),
{
    type Output = usize;

    #[inline(always)]
    fn with_simd<Simd: pulp::Simd>(self, simd: Simd) -> usize {
        match self.metrics {
            Some(m) => {
                let mut fixed = m.to_fixed::<P>();
                let n = self.kernel.run::<true, _, _, _>(
                    simd,
                    self.road,
                    self.slope_gain,
                    &mut fixed,
                    self.sink,
                );
                m.take_fixed(&fixed);
                n
            }
            None => {
                let mut unused = Metrics::new(0, 0).to_fixed::<P>();
                self.kernel.run::<false, _, _, _>(
                    simd,
                    self.road,
                    self.slope_gain,
                    &mut unused,
                    self.sink,
                )
            }
        }
    }
}

/// Column-major, zero-padded copies of the discrete system for `S` states and `P` outputs.
#[derive(Debug, Clone)]
struct Fixed<const S: usize, const P: usize> {
    n: usize,
    p: usize,
    /// Columns of Φ.
    phi: [[f64; S]; S],
    g0: [f64; S],
    g1: [f64; S],
    /// Columns of `C_a`.
    c: [[f64; P]; S],
    d: [f64; P],
    e: [f64; P],
}

impl<const S: usize, const P: usize> Fixed<S, P> {
    fn new(phi: &Matrix, g0: &[f64], g1: &[f64], c: &Matrix, d: &[f64], e: &[f64]) -> Self {
        let (n, p) = (g0.len(), d.len());
        assert!(n <= S && p <= P && S % 4 == 0, "kernel size");
        let mut k = Fixed {
            n,
            p,
            phi: [[0.0; S]; S],
            g0: [0.0; S],
            g1: [0.0; S],
            c: [[0.0; P]; S],
            d: [0.0; P],
            e: [0.0; P],
        };
        for j in 0..n {
            for i in 0..n {
                k.phi[j][i] = phi[(i, j)];
            }
            for i in 0..p {
                k.c[j][i] = c[(i, j)];
            }
        }
        k.g0[..n].copy_from_slice(g0);
        k.g1[..n].copy_from_slice(g1);
        k.d[..p].copy_from_slice(d);
        k.e[..p].copy_from_slice(e);
        k
    }

    /// `C_a x + D_a y + E_a ẏ`.
    #[inline(always)]
    fn outputs(&self, x: &[f64; S], y: f64, slope: f64) -> [f64; P] {
        let mut acc = [0.0; P];
        for i in 0..P {
            acc[i] = self.d[i] * y + self.e[i] * slope;
        }
        for j in 0..S {
            let xj = x[j];
            for i in 0..P {
                acc[i] += self.c[j][i] * xj;
            }
        }
        acc
    }

    /// `Φ x + Γ₀ y + Γ₁ y_next`, with two partial sums to shorten the dependency chain.
    #[inline(always)]
    fn advance(&self, x: &[f64; S], y: f64, y_next: f64) -> [f64; S] {
        let mut a = [0.0; S];
        let mut b = [0.0; S];
        for i in 0..S {
            a[i] = self.g0[i] * y + self.g1[i] * y_next;
        }
        for j in (0..S).step_by(2) {
            let (x0, x1) = (x[j], x[j + 1]);
            for i in 0..S {
                a[i] += self.phi[j][i] * x0;
                b[i] += self.phi[j + 1][i] * x1;
            }
        }
        for i in 0..S {
            a[i] += b[i];
        }
        a
    }

    /// Steps the road through the kernel; with `OBSERVE` every output sample also goes into
    /// `metrics`, a local copy kept in registers by the optimiser.
    #[inline(always)]
    fn run<const OBSERVE: bool, Sm: pulp::Simd, I, F>(
        &self,
        simd: Sm,
        mut road: I,
        slope_gain: f64,
        metrics: &mut FixedMetrics<P>,
        mut sink: F,
    ) -> usize
    where
        I: Iterator<Item = f64>,
        F: FnMut(Sample<'_>),
    {
        let mut x = [0.0; S];
        let Some(mut y) = road.next() else { return 0 };
        let mut y_prev: Option<f64> = None;
        let mut k = 0;
        loop {
            let y_next = road.next();
            let slope = slope_gain * centred_difference(y_prev, y, y_next);
            let acc = self.outputs(&x, y, slope);
            if OBSERVE {
                metrics.observe(simd, k, y, &acc);
            }
            sink(Sample {
                index: k,
                road_m: y,
                road_velocity_m_s: slope,
                acceleration_m_s2: &acc[..self.p],
                state: &x[..self.n],
            });
            k += 1;
            let Some(yn) = y_next else { return k };
            x = self.advance(&x, y, yn);
            y_prev = Some(y);
            y = yn;
        }
    }
}
