//! Models with several road inputs (one per road contact of a vehicle): the exact discretisation
//! with an `n × m` input matrix and its stepping, with the weighting filters and oversampling of
//! [`crate::WeightedSimulation`].
//!
//! The augmented matrix of [`crate::Discretised`] grows to `n + 2m`:
//!
//! ```text
//!        ⎡ A h   B h   0 ⎤          ⎡ Φ   Γ   Γ₁ ⎤
//!  F  =  ⎢ 0     0     I ⎥,  e^F =  ⎢ 0   I   I  ⎥
//!        ⎣ 0     0     0 ⎦          ⎣ 0   0   I  ⎦
//! ```
//!
//! (`B` is `n × m`, every `I` is `m × m`), so that `x_{k+1} = Φ x_k + Γ₀ y_k + Γ₁ y_{k+1}` with
//! `y_k` the vector of the contacts' displacements; each contact's road is held as
//! [`crate::Hold`] says, independently of the others. The outputs are the absolute accelerations
//! `C_a x_k + D_a y_k + E_a ẏ_k`, `ẏ_k` per contact as [`crate::Discretised`] takes it (the FOH
//! centred slope, zero for ZOH). Each [`crate::Sample`] handed out carries the first contact's
//! road displacement and velocity in `road_m` and `road_velocity_m_s`.
//!
//! With one contact the matrices are those of [`crate::Discretised`] (the same exponential),
//! but the single-input path never comes here: its kernels stay as they are.
use ride_model::{InputsStateSpace, Matrix, Model};

use crate::{expm, Hold, Sample, TimeError, WeightingFilter, MAX_OVERSAMPLE};

/// `(Φ, Γ, Γ₁)` of `ẋ = A x + B u` with `m` inputs (`B`: `n × m`) and step `h`, from one
/// exponential of the `(n + 2m)`-square augmented matrix (see the module documentation).
pub fn van_loan_inputs(
    a: &Matrix,
    b: &Matrix,
    h: f64,
) -> Result<(Matrix, Matrix, Matrix), TimeError> {
    let (n, m) = (b.rows(), b.cols());
    let mut f = Matrix::zeros(n + 2 * m, n + 2 * m);
    for i in 0..n {
        for j in 0..n {
            f[(i, j)] = a[(i, j)] * h;
        }
        for c in 0..m {
            f[(i, n + c)] = b[(i, c)] * h;
        }
    }
    for c in 0..m {
        f[(n + c, n + m + c)] = 1.0;
    }
    let e = expm(&f)?;
    let phi = Matrix::from_fn(n, n, |i, j| e[(i, j)]);
    let gamma = Matrix::from_fn(n, m, |i, c| e[(i, n + c)]);
    let gamma_slope = Matrix::from_fn(n, m, |i, c| e[(i, n + m + c)]);
    Ok((phi, gamma, gamma_slope))
}

/// A model with `m` road inputs discretised once at a sampling rate and a hold.
#[derive(Debug, Clone)]
pub struct InputsDiscretised {
    fs_hz: f64,
    hold: Hold,
    phi: Matrix,
    gamma0: Matrix,
    gamma1: Matrix,
    acc_c: Matrix,
    acc_d: Matrix,
    acc_e: Matrix,
}

impl InputsDiscretised {
    /// Discretises `model` (one input per road contact, [`Model::inputs_state_space`]).
    ///
    /// # Errors
    /// [`TimeError::SamplingRate`] unless `fs_hz` is finite and > 0; the errors of [`expm`].
    pub fn new(model: &Model, fs_hz: f64, hold: Hold) -> Result<Self, TimeError> {
        InputsDiscretised::from_state_space(&model.inputs_state_space(), fs_hz, hold)
    }

    /// Discretises a realisation with several inputs (see [`InputsDiscretised::new`]).
    pub fn from_state_space(
        ss: &InputsStateSpace,
        fs_hz: f64,
        hold: Hold,
    ) -> Result<Self, TimeError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(TimeError::SamplingRate(fs_hz));
        }
        let (phi, gamma, slope) = van_loan_inputs(&ss.a, &ss.b, 1.0 / fs_hz)?;
        let (gamma0, gamma1) = match hold {
            Hold::Zoh => (gamma, Matrix::zeros(slope.rows(), slope.cols())),
            Hold::Foh => (
                Matrix::from_fn(gamma.rows(), gamma.cols(), |i, c| {
                    gamma[(i, c)] - slope[(i, c)]
                }),
                slope,
            ),
        };
        Ok(InputsDiscretised {
            fs_hz,
            hold,
            phi,
            gamma0,
            gamma1,
            acc_c: ss.acc_c.clone(),
            acc_d: ss.acc_d.clone(),
            acc_e: ss.acc_e.clone(),
        })
    }

    /// Sampling rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Number of inputs `m`.
    pub fn inputs(&self) -> usize {
        self.gamma0.cols()
    }

    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.acc_c.rows()
    }

    /// `Φ = e^{Ah}`.
    pub fn phi(&self) -> &Matrix {
        &self.phi
    }

    /// The input matrix of `y_k` (`Γ` for ZOH, `Γ − Γ₁` for FOH), states × inputs.
    pub fn gamma0(&self) -> &Matrix {
        &self.gamma0
    }

    /// The input matrix of `y_{k+1}` (`Γ₁` for FOH, zero for ZOH), states × inputs.
    pub fn gamma1(&self) -> &Matrix {
        &self.gamma1
    }

    /// Simulates `samples` steps from rest; `road(k, y)` writes the contacts' displacements at
    /// `t_k = k/fs` into `y` (one per input). Every sample goes to `sink`; returns the count.
    pub fn simulate<R, F>(&self, samples: usize, road: R, mut sink: F) -> usize
    where
        R: FnMut(usize, &mut [f64]),
        F: FnMut(Sample<'_>),
    {
        self.simulate_contacts(samples, road, |s, _| sink(s))
    }

    /// [`InputsDiscretised::simulate`], handing every sample with the contacts' displacements
    /// and velocities (what a response's output row over several inputs needs,
    /// [`crate::InputsResponseOutputs`]).
    pub fn simulate_contacts<R, F>(&self, samples: usize, mut road: R, mut sink: F) -> usize
    where
        R: FnMut(usize, &mut [f64]),
        F: FnMut(Sample<'_>, ContactSample<'_>),
    {
        let (n, p, m) = (self.phi.rows(), self.dofs(), self.inputs());
        let slope_gain = match self.hold {
            Hold::Zoh => 0.0,
            Hold::Foh => self.fs_hz,
        };
        let mut x = vec![0.0; n];
        let mut xn = vec![0.0; n];
        let mut acc = vec![0.0; p];
        let mut slope = vec![0.0; m];
        // The previous, current and next samples of every input.
        let (mut prev, mut y, mut next) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        if samples == 0 {
            return 0;
        }
        road(0, &mut y);
        for k in 0..samples {
            let has_next = k + 1 < samples;
            if has_next {
                road(k + 1, &mut next);
            }
            for c in 0..m {
                let d = match (k > 0, has_next) {
                    (true, true) => 0.5 * (next[c] - prev[c]),
                    (false, true) => next[c] - y[c],
                    (true, false) => y[c] - prev[c],
                    (false, false) => 0.0,
                };
                slope[c] = slope_gain * d;
            }
            for (i, a) in acc.iter_mut().enumerate() {
                let mut v: f64 = self.acc_c.row(i).iter().zip(&x).map(|(c, x)| c * x).sum();
                for c in 0..m {
                    v += self.acc_d[(i, c)] * y[c] + self.acc_e[(i, c)] * slope[c];
                }
                *a = v;
            }
            sink(
                Sample {
                    index: k,
                    road_m: y[0],
                    road_velocity_m_s: slope[0],
                    acceleration_m_s2: &acc,
                    state: &x,
                },
                ContactSample {
                    road_m: &y,
                    road_velocity_m_s: &slope,
                },
            );
            if !has_next {
                break;
            }
            for (i, v) in xn.iter_mut().enumerate() {
                let mut s: f64 = self.phi.row(i).iter().zip(&x).map(|(c, x)| c * x).sum();
                for c in 0..m {
                    s += self.gamma0[(i, c)] * y[c] + self.gamma1[(i, c)] * next[c];
                }
                *v = s;
            }
            std::mem::swap(&mut x, &mut xn);
            std::mem::swap(&mut prev, &mut y);
            std::mem::swap(&mut y, &mut next);
        }
        samples
    }
}

/// Every contact's road at one sample: what [`Sample`]'s `road_m` and `road_velocity_m_s` are for
/// the first contact.
#[derive(Debug, Clone, Copy)]
pub struct ContactSample<'a> {
    /// Each contact's road displacement `y_c`, m.
    pub road_m: &'a [f64],
    /// Each contact's road velocity `ẏ_c` as the hold takes it (the FOH centred slope, 0 for
    /// ZOH), m/s.
    pub road_velocity_m_s: &'a [f64],
}

/// A model with several inputs discretised at `K·fs` with one weighting filter per DOF, handing
/// out every `K`-th sample (the several-input [`crate::WeightedSimulation`]).
#[derive(Debug, Clone)]
pub struct InputsSimulation {
    plan: InputsDiscretised,
    filter: Option<WeightingFilter>,
    oversample: usize,
    fs_hz: f64,
}

impl InputsSimulation {
    /// Discretises `model` and the weighting at `K·fs`.
    ///
    /// # Errors
    /// As [`crate::WeightedSimulation::new`].
    pub fn new(model: &Model, options: &crate::SimulationOptions) -> Result<Self, TimeError> {
        let k = options.oversample;
        if !(1..=MAX_OVERSAMPLE).contains(&k) {
            return Err(TimeError::Oversample(k));
        }
        if !(options.fs_hz.is_finite() && options.fs_hz > 0.0) {
            return Err(TimeError::SamplingRate(options.fs_hz));
        }
        let fine = options.fs_hz * k as f64;
        let plan = InputsDiscretised::new(model, fine, options.hold)?;
        let filter = options
            .weighting
            .map(|c| WeightingFilter::new(c, fine, Hold::Foh))
            .transpose()?;
        Ok(InputsSimulation {
            plan,
            filter,
            oversample: k,
            fs_hz: options.fs_hz,
        })
    }

    /// The discretisation at the simulation rate.
    pub fn plan(&self) -> &InputsDiscretised {
        &self.plan
    }

    /// Simulation rate `K·fs`, Hz.
    pub fn simulation_fs_hz(&self) -> f64 {
        self.plan.fs_hz()
    }

    /// Output rate `fs`, Hz.
    pub fn output_fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Road samples at the simulation rate needed for `n` output samples: `K·(n − 1) + 1`.
    pub fn simulation_samples(&self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            self.oversample * (n - 1) + 1
        }
    }

    /// Simulates `samples` steps at the simulation rate (`road(j, y)`: the contacts at
    /// `j/(K·fs)`) and hands every `K`-th sample to `sink` with its output index and the
    /// weighted accelerations (with a weighting); returns the number of output samples.
    pub fn simulate<R, F>(&self, samples: usize, road: R, mut sink: F) -> usize
    where
        R: FnMut(usize, &mut [f64]),
        F: FnMut(Sample<'_>, Option<&[f64]>),
    {
        self.simulate_contacts(samples, road, |s, w, _| sink(s, w))
    }

    /// [`InputsSimulation::simulate`], handing every output sample with the contacts' roads.
    pub fn simulate_contacts<R, F>(&self, samples: usize, road: R, mut sink: F) -> usize
    where
        R: FnMut(usize, &mut [f64]),
        F: FnMut(Sample<'_>, Option<&[f64]>, ContactSample<'_>),
    {
        let k = self.oversample;
        let dofs = self.plan.dofs();
        let mut bank = self.filter.as_ref().map(|f| f.bank(dofs));
        let mut weighted = vec![0.0; dofs];
        let mut count = 0;
        self.plan.simulate_contacts(samples, road, |s, c| {
            if let Some(b) = bank.as_mut() {
                b.process(s.acceleration_m_s2, &mut weighted);
            }
            if s.index % k == 0 {
                count += 1;
                sink(
                    Sample {
                        index: s.index / k,
                        ..s
                    },
                    bank.as_ref().map(|_| &weighted[..]),
                    c,
                );
            }
        });
        count
    }
}
