//! The Eq. (4) erratum: the paper prints `c_ut` in the lt–tp damping term of the tp equation. What
//! that misprint would change: `|H_h|` over 0.1–100 Hz and the class E head RMS over 0.5–80 Hz.
use num_complex::Complex64 as C64;
use ride_freq::FrequencyGrid;
use ride_iso::TemporalRoadPsd;
use ride_model::{Matrix, Model};

/// What the misprinted damping matrix changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Erratum {
    /// Largest relative change of `|H_h|` over 0.1–100 Hz.
    pub worst_relative_change: f64,
    /// Where it occurs, Hz.
    pub at_hz: f64,
    /// Relative change of the class E head RMS over 0.5–80 Hz.
    pub head_rms_change: f64,
    /// Largest asymmetry of the misprinted C, N·s/m.
    pub asymmetry_n_s_m: f64,
}

/// The erratum's effect on `model` (`None` without the DOFs `h`, `lt`, `tp` or the parameters
/// `c_ut`, `c_lt`): both damping matrices solved by the same dense LU on 4000 log-spaced
/// frequencies, the RMS by the rectangle rule in `ln f` on that grid.
pub fn eq4_erratum(model: &Model, road: &TemporalRoadPsd) -> Option<Erratum> {
    let mats = model.assemble();
    let h = model.dof_index("h")?;
    let (lt, tp) = (model.dof_index("lt")?, model.dof_index("tp")?);
    let (c_ut, c_lt) = (model.get("c_ut").ok()?, model.get("c_lt").ok()?);
    let mut c = mats.damping.clone();
    // Row tp, as printed: + c_ut (ẋ_lt − ẋ_tp) instead of + c_lt (ẋ_lt − ẋ_tp).
    c[(tp, lt)] += c_lt - c_ut;
    c[(tp, tp)] += c_ut - c_lt;
    let n = model.len();
    let solve = |cm: &Matrix, w: f64| -> Vec<C64> {
        let mut z: Vec<C64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                C64::new(
                    mats.stiffness[(i, j)] - if i == j { w * w * mats.mass[i] } else { 0.0 },
                    w * cm[(i, j)],
                )
            })
            .collect();
        let mut x: Vec<C64> = (0..n)
            .map(|i| C64::new(mats.road_stiffness[i], w * mats.road_damping[i]))
            .collect();
        ride_freq::linalg::lu_solve_in_place(n, &mut z, &mut x);
        x
    };
    let g = FrequencyGrid::log(0.1, 100.0, 4000);
    let (mut worst, mut at) = (0.0f64, 0.0);
    let (mut ms_ok, mut ms_typo) = (0.0, 0.0);
    let du = (100f64.ln() - 0.1f64.ln()) / (g.0.len() - 1) as f64;
    for &f in &g.0 {
        let w = 2.0 * std::f64::consts::PI * f;
        let (a, b) = (solve(&mats.damping, w), solve(&c, w));
        let r = (b[h].norm() - a[h].norm()).abs() / a[h].norm();
        if r > worst {
            worst = r;
            at = f;
        }
        if (0.5..=80.0).contains(&f) {
            let psd = w.powi(4) * road.displacement_m2_hz(f) * f * du;
            ms_ok += psd * a[h].norm_sqr();
            ms_typo += psd * b[h].norm_sqr();
        }
    }
    Some(Erratum {
        worst_relative_change: worst,
        at_hz: at,
        head_rms_change: (ms_typo / ms_ok).sqrt() - 1.0,
        asymmetry_n_s_m: c.asymmetry(),
    })
}
