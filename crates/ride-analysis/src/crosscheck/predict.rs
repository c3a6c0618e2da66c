//! What the cross-check expects of the time side: the warm-up that lets the transient from rest
//! decay ([`warmup_samples`]), the prediction of the time RMS from the analytic response at the
//! record's harmonics with the hold's attenuation (the report's `predicted_time_rms`), and the
//! exact prediction of the sampled model with the hold's images ([`SampledResponse`]), from which
//! the cross-check states what the sampling does and which rate keeps it within tolerance.
use num_complex::Complex64 as C64;
use ride_freq::{ModalForm, SpectralPlan};
use ride_iso::Weighting;
use ride_model::{Matrix, StateSpace};
use ride_time::{Harmonic, Hold, WeightingFilter};

use super::Crosscheck;
use crate::resolution::SampledResponse;

fn matmul(a: &Matrix, b: &Matrix) -> Matrix {
    let n = a.rows();
    Matrix::from_fn(n, n, |i, j| (0..n).map(|k| a[(i, k)] * b[(k, j)]).sum())
}

fn norm_inf(a: &Matrix) -> f64 {
    (0..a.rows())
        .map(|i| a.row(i).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The smallest power of two `m` (in samples) with `‖Φ^m‖∞ ≤ 1e-9`, capped at `cap`: after `m`
/// steps the transient from rest is below 1e-9 of its initial size.
pub fn warmup_samples(phi: &Matrix, cap: usize) -> usize {
    let mut p = phi.clone();
    let mut m = 1usize;
    while norm_inf(&p) > 1e-9 && m < cap {
        p = matmul(&p, &p);
        m *= 2;
    }
    m.min(cap)
}

/// `sin(πx)/(πx)`.
pub(crate) fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x)
    }
}

/// The hold's attenuation of a harmonic at `x = f/F`: `sinc²(x)` (FOH) or `sinc(x)` (ZOH).
pub(crate) fn hold_kernel(hold: Hold, x: f64) -> f64 {
    match hold {
        Hold::Foh => sinc(x) * sinc(x),
        Hold::Zoh => sinc(x),
    }
}

/// The time RMS of every DOF predicted from the analytic `H` at the record's harmonics, with the
/// model's hold at the simulation rate and the weighting as the time side applies it (the
/// discrete filter's own response, or `W` itself for the FFT); images of the hold are left out.
pub(super) fn predicted_rms(
    plan: &mut SpectralPlan,
    xc: &Crosscheck<'_>,
    continuous: Option<Weighting>,
) -> Vec<f64> {
    let dofs = xc.model.len();
    let fine_fs = xc.sim.simulation_fs_hz();
    let weight_sq = |f: f64| -> f64 {
        match (xc.sim.filter(), &continuous) {
            (Some(filter), _) => filter.discrete_response(f).norm_sqr(),
            (None, Some(w)) => w.magnitude_squared(f),
            (None, None) => 1.0,
        }
    };
    let mut predicted_ms = vec![0.0; dofs];
    let mut psd = vec![0.0; dofs];
    for h in xc.road.harmonics() {
        let f = h.frequency_hz;
        plan.acceleration_psd(&xc.temporal, f, &mut psd);
        let gy = xc.temporal.displacement_m2_hz(f);
        let kernel = hold_kernel(xc.config.hold, f / fine_fs);
        let w2 = weight_sq(f);
        for d in 0..dofs {
            predicted_ms[d] +=
                psd[d] / gy * kernel * kernel * w2 * h.amplitude_m * h.amplitude_m / 2.0;
        }
    }
    predicted_ms.iter().map(|m| m.sqrt()).collect()
}

/// How the time side weights its samples at the simulation rate (for the prediction).
#[derive(Debug, Clone)]
pub(super) enum TimeWeighting {
    /// Unweighted.
    None,
    /// The exact FOH discretisation of the curve at the simulation rate.
    Filter(ride_iso::WeightingCurve),
    /// `W(j2πf)` itself (FFT of the measured period).
    Fft(Weighting),
}

/// The time RMS of every DOF that the sampled model gives over the record's harmonics
/// ([`SampledResponse`], images of the hold included), and the continuous response's RMS over the
/// same harmonics, each weighted as its side is.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SampledRms {
    pub time: Vec<f64>,
    pub continuous: Vec<f64>,
}

impl SampledRms {
    /// `time/continuous − 1` per DOF.
    pub fn errors(&self) -> Vec<f64> {
        self.time
            .iter()
            .zip(&self.continuous)
            .map(|(t, c)| t / c - 1.0)
            .collect()
    }

    /// The largest `|time/continuous − 1|`.
    pub fn max_abs_error(&self) -> f64 {
        self.errors().iter().fold(0.0f64, |m, e| m.max(e.abs()))
    }
}

/// The model's sampled prediction at `fine_fs` (see [`SampledRms`]).
pub(super) struct Predictor<'a> {
    pub modal: &'a ModalForm,
    pub ss: StateSpace,
    pub harmonics: &'a [Harmonic],
    pub hold: Hold,
    pub weighting: TimeWeighting,
    pub continuous: Option<Weighting>,
}

impl Predictor<'_> {
    pub fn at(&self, fine_fs: f64) -> SampledRms {
        let n = self.modal.dofs();
        let np = self.modal.poles().len();
        let response = SampledResponse::new(self.modal, &self.ss, fine_fs, self.hold);
        let filter = match &self.weighting {
            TimeWeighting::Filter(c) => WeightingFilter::new(*c, fine_fs, Hold::Foh).ok(),
            _ => None,
        };
        let zero = C64::new(0.0, 0.0);
        let (mut p, mut x, mut h, mut inv) =
            (vec![zero; n], vec![zero; np], vec![zero; n], vec![zero; np]);
        let (mut time, mut continuous) = (vec![0.0; n], vec![0.0; n]);
        for harmonic in self.harmonics {
            let f = harmonic.frequency_hz;
            let a2 = 0.5 * harmonic.amplitude_m * harmonic.amplitude_m;
            response.evaluate_with(f, &mut p, &mut x);
            let omega = 2.0 * std::f64::consts::PI * f;
            self.modal.evaluate_with(omega, &mut h, &mut inv);
            let wc = self
                .continuous
                .as_ref()
                .map_or(1.0, |w| w.magnitude_squared(f));
            let wt = match (&self.weighting, &filter) {
                (TimeWeighting::None, _) => 1.0,
                (TimeWeighting::Filter(_), Some(filter)) => filter.discrete_response(f).norm_sqr(),
                (TimeWeighting::Filter(_), None) => wc,
                (TimeWeighting::Fft(w), _) => w.magnitude_squared(f),
            };
            let w4 = omega.powi(4);
            for d in 0..n {
                time[d] += p[d].norm_sqr() * wt * a2;
                continuous[d] += h[d].norm_sqr() * w4 * wc * a2;
            }
        }
        SampledRms {
            time: time.iter().map(|v| v.sqrt()).collect(),
            continuous: continuous.iter().map(|v| v.sqrt()).collect(),
        }
    }

    /// The lowest simulation rate above `fine_fs` on the ladder `fine_fs·2^(j/4)` from which two
    /// consecutive rates keep every DOF within `tolerance`, up to the highest rate ride offers.
    pub fn rate_within(&self, fine_fs: f64, tolerance: f64) -> Option<f64> {
        let top = crate::resolution::max_simulation_fs_hz();
        let mut candidate: Option<f64> = None;
        for j in 1.. {
            let rate = fine_fs * 2f64.powf(j as f64 / 4.0);
            if rate > top {
                return None;
            }
            if self.at(rate).max_abs_error() <= tolerance {
                match candidate {
                    Some(c) => return Some(c),
                    None => candidate = Some(rate),
                }
            } else {
                candidate = None;
            }
        }
        None
    }
}
