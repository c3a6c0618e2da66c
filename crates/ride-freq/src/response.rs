//! Frequency grids and frequency responses of every DOF.
use num_complex::Complex64 as C64;
use ride_model::Model;

use crate::{DirectScratch, DirectSolver, FreqError, ModalForm, ModalScratch};

/// Which computation produces `H(jω)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// [`DirectSolver`]: chain recursion or dense LU per frequency.
    Direct,
    /// [`ModalForm`]: pole–residue sum.
    Modal,
}

/// A set of frequencies, Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyGrid(pub Vec<f64>);

impl FrequencyGrid {
    /// Frequency `i` of the log grid [`FrequencyGrid::log`] (so that a caller can stream a grid
    /// without storing it): `fmin·(fmax/fmin)^(i/(points−1))`, exactly `fmax` at the last point.
    pub fn log_point(fmin_hz: f64, fmax_hz: f64, points: usize, i: usize) -> f64 {
        if i + 1 == points {
            fmax_hz
        } else {
            fmin_hz * (fmax_hz / fmin_hz).powf(i as f64 / (points - 1) as f64)
        }
    }

    /// Frequency `i` of the linear grid [`FrequencyGrid::linear`], exactly `fmax` at the last point.
    pub fn linear_point(fmin_hz: f64, fmax_hz: f64, points: usize, i: usize) -> f64 {
        if i + 1 == points {
            fmax_hz
        } else {
            fmin_hz + (fmax_hz - fmin_hz) / (points - 1) as f64 * i as f64
        }
    }

    /// `points` frequencies `f_i = fmin·(fmax/fmin)^(i/(points−1))`, both ends included.
    ///
    /// # Panics
    /// If `points < 2` or the range is not `0 < fmin < fmax` (callers validate user input first).
    pub fn log(fmin_hz: f64, fmax_hz: f64, points: usize) -> Self {
        assert!(points >= 2 && fmin_hz > 0.0 && fmin_hz < fmax_hz);
        FrequencyGrid(
            (0..points)
                .map(|i| Self::log_point(fmin_hz, fmax_hz, points, i))
                .collect(),
        )
    }

    /// `points` evenly spaced frequencies from `fmin` to `fmax` inclusive.
    ///
    /// # Panics
    /// If `points < 2` or `fmin >= fmax`.
    pub fn linear(fmin_hz: f64, fmax_hz: f64, points: usize) -> Self {
        assert!(points >= 2 && fmin_hz < fmax_hz);
        FrequencyGrid(
            (0..points)
                .map(|i| Self::linear_point(fmin_hz, fmax_hz, points, i))
                .collect(),
        )
    }
}

/// `H(jω)` of every DOF on a grid. Axis order: frequency × DOF (`values[i * dofs + d]`).
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// The frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Number of DOFs.
    pub dofs: usize,
    /// Complex displacement transmissibility, frequency-major.
    pub values: Vec<C64>,
}

#[derive(Clone)]
enum Kernel {
    Direct(Box<(DirectSolver, DirectScratch)>),
    Modal(Box<(ModalForm, ModalScratch)>),
}

/// A model's `H(jω)` planned once (the solver set up or the modal form factored), then evaluated
/// on any number of frequency blocks: what a caller streaming a very long grid uses. A clone is a
/// plan of its own (a thread's), with the same numbers.
#[derive(Clone)]
pub struct ResponsePlan {
    dofs: usize,
    kernel: Kernel,
}

impl ResponsePlan {
    /// Plans `model` with `method`. The modal method refuses a model with a pole on or right of the
    /// imaginary axis ([`FreqError::Unstable`]); the direct method evaluates it wherever `Z(ω)` is
    /// regular.
    pub fn new(model: &Model, method: Method) -> Result<Self, FreqError> {
        let kernel = match method {
            Method::Direct => {
                let solver = DirectSolver::new(&model.assemble());
                let scratch = solver.scratch();
                Kernel::Direct(Box::new((solver, scratch)))
            }
            Method::Modal => {
                let modal = ModalForm::new(model)?;
                if !modal.is_stable() {
                    let p = modal.least_damped_pole();
                    return Err(FreqError::Unstable {
                        pole_re: p.re,
                        pole_im: p.im,
                    });
                }
                let scratch = modal.scratch();
                Kernel::Modal(Box::new((modal, scratch)))
            }
        };
        Ok(ResponsePlan {
            dofs: model.len(),
            kernel,
        })
    }

    /// `H` at `frequencies_hz` into `out` (frequency-major, `frequencies × dofs`); a frequency where
    /// `Z(ω)` is singular or the result is not finite is refused with [`FreqError::Singular`].
    ///
    /// # Panics
    /// If `out.len() != frequencies_hz.len() * dofs`.
    pub fn evaluate(&mut self, frequencies_hz: &[f64], out: &mut [C64]) -> Result<(), FreqError> {
        let n = self.dofs;
        assert_eq!(out.len(), frequencies_hz.len() * n);
        let omegas: Vec<f64> = frequencies_hz
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        match &mut self.kernel {
            Kernel::Direct(k) => {
                let (solver, scratch) = &mut **k;
                if !solver.solve_batch(&omegas, out, scratch) {
                    // Find the offending frequency for the message.
                    let mut one = vec![C64::new(0.0, 0.0); n];
                    let f = frequencies_hz
                        .iter()
                        .copied()
                        .find(|f| {
                            !solver.solve_with(2.0 * std::f64::consts::PI * f, &mut one, scratch)
                        })
                        .unwrap_or(f64::NAN);
                    return Err(FreqError::Singular { frequency_hz: f });
                }
            }
            Kernel::Modal(k) => {
                let (modal, scratch) = &mut **k;
                modal.evaluate_batch(&omegas, out, scratch)
            }
        }
        if let Some(i) = out
            .iter()
            .position(|v| !(v.re.is_finite() && v.im.is_finite()))
        {
            return Err(FreqError::Singular {
                frequency_hz: frequencies_hz[i / n],
            });
        }
        Ok(())
    }
}

impl FrequencyResponse {
    /// Computes the response of `model` on `grid` with `method` (a [`ResponsePlan`] evaluated once).
    pub fn compute(model: &Model, grid: &FrequencyGrid, method: Method) -> Result<Self, FreqError> {
        let mut plan = ResponsePlan::new(model, method)?;
        let mut values = vec![C64::new(0.0, 0.0); grid.0.len() * model.len()];
        plan.evaluate(&grid.0, &mut values)?;
        Ok(FrequencyResponse {
            frequencies_hz: grid.0.clone(),
            dofs: model.len(),
            values,
        })
    }

    /// `H_d` at frequency index `i`.
    pub fn at(&self, i: usize, d: usize) -> C64 {
        self.values[i * self.dofs + d]
    }

    /// `|H_d|` over the grid.
    pub fn magnitude(&self, d: usize) -> Vec<f64> {
        (0..self.frequencies_hz.len())
            .map(|i| self.at(i, d).norm())
            .collect()
    }

    /// Phase of `H_d` in degrees, in (−180, 180].
    pub fn phase_deg(&self, d: usize) -> Vec<f64> {
        (0..self.frequencies_hz.len())
            .map(|i| phase_deg(self.at(i, d)))
            .collect()
    }

    /// `|H_a/H_b|` over the grid: e.g. the seat-to-head curve `|H_h/H_st|` or the seat curve
    /// `|H_st/H_cf|`.
    pub fn ratio_magnitude(&self, a: usize, b: usize) -> Vec<f64> {
        (0..self.frequencies_hz.len())
            .map(|i| self.at(i, a).norm() / self.at(i, b).norm())
            .collect()
    }
}

/// The angle of `z` in degrees, in (−180, 180].
pub fn phase_deg(z: C64) -> f64 {
    let d = z.im.atan2(z.re).to_degrees();
    if d <= -180.0 {
        d + 360.0
    } else {
        d
    }
}
