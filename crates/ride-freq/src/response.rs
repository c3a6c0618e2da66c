//! Frequency grids and frequency responses of every DOF.
use num_complex::Complex64 as C64;
use ride_model::Model;

use crate::{DirectSolver, FreqError, ModalForm};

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
    /// `points` frequencies `f_i = fmin·(fmax/fmin)^(i/(points−1))`, both ends included.
    ///
    /// # Panics
    /// If `points < 2` or the range is not `0 < fmin < fmax` (callers validate user input first).
    pub fn log(fmin_hz: f64, fmax_hz: f64, points: usize) -> Self {
        assert!(points >= 2 && fmin_hz > 0.0 && fmin_hz < fmax_hz);
        let ratio = fmax_hz / fmin_hz;
        let last = (points - 1) as f64;
        let mut f: Vec<f64> = (0..points)
            .map(|i| fmin_hz * ratio.powf(i as f64 / last))
            .collect();
        f[points - 1] = fmax_hz;
        FrequencyGrid(f)
    }

    /// `points` evenly spaced frequencies from `fmin` to `fmax` inclusive.
    ///
    /// # Panics
    /// If `points < 2` or `fmin >= fmax`.
    pub fn linear(fmin_hz: f64, fmax_hz: f64, points: usize) -> Self {
        assert!(points >= 2 && fmin_hz < fmax_hz);
        let step = (fmax_hz - fmin_hz) / (points - 1) as f64;
        let mut f: Vec<f64> = (0..points).map(|i| fmin_hz + step * i as f64).collect();
        f[points - 1] = fmax_hz;
        FrequencyGrid(f)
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

impl FrequencyResponse {
    /// Computes the response of `model` on `grid` with `method`.
    pub fn compute(model: &Model, grid: &FrequencyGrid, method: Method) -> Result<Self, FreqError> {
        let n = model.len();
        let mut values = vec![C64::new(0.0, 0.0); grid.0.len() * n];
        match method {
            Method::Direct => {
                let solver = DirectSolver::new(&model.assemble());
                let mut scratch = solver.scratch();
                let omegas: Vec<f64> = grid
                    .0
                    .iter()
                    .map(|f| 2.0 * std::f64::consts::PI * f)
                    .collect();
                if !solver.solve_batch(&omegas, &mut values, &mut scratch) {
                    // Find the offending frequency for the message.
                    let mut one = vec![C64::new(0.0, 0.0); n];
                    let f = grid
                        .0
                        .iter()
                        .copied()
                        .find(|f| {
                            !solver.solve_with(
                                2.0 * std::f64::consts::PI * f,
                                &mut one,
                                &mut scratch,
                            )
                        })
                        .unwrap_or(f64::NAN);
                    return Err(FreqError::Singular { frequency_hz: f });
                }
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
                let mut scratch = modal.scratch();
                let omegas: Vec<f64> = grid
                    .0
                    .iter()
                    .map(|f| 2.0 * std::f64::consts::PI * f)
                    .collect();
                modal.evaluate_batch(&omegas, &mut values, &mut scratch);
            }
        }
        if values
            .iter()
            .any(|v| !(v.re.is_finite() && v.im.is_finite()))
        {
            let i = values
                .iter()
                .position(|v| !v.re.is_finite() || !v.im.is_finite())
                .unwrap()
                / n;
            return Err(FreqError::Singular {
                frequency_hz: grid.0[i],
            });
        }
        Ok(FrequencyResponse {
            frequencies_hz: grid.0.clone(),
            dofs: n,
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
