//! What the cross-check expects of the time side: the warm-up that lets the transient from rest
//! decay ([`warmup_samples`]) and the prediction of the time RMS from the analytic response at the
//! record's harmonics.
use ride_freq::SpectralPlan;
use ride_iso::Weighting;
use ride_model::Matrix;
use ride_time::Hold;

use super::Crosscheck;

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
