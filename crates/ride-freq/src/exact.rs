//! Band RMS in closed form when the road velocity is white (ISO 8608 waviness `w = 2`).
//!
//! With `G_ẏ = L` constant, the acceleration PSD of DOF `d` is `L·|T_d(jω)|²` with the velocity
//! transmissibility `T_d(s) = s·H_d(s) = D_d + Σ_k ρ_dk/(s − λ_k)`, `ρ_dk = R_dk λ_k`,
//! `D_d = Σ_k R_dk` (zero unless a damper joins a DOF to the road). Writing `g_k = 1/(jω − λ_k)` and
//! using `1/((jω − λ_k)(−jω − λ̄_l)) = −(g_k + ḡ_l)/(λ_k + λ̄_l)`,
//!
//! `|T_d|² = |D_d|² + 2 Re Σ_k (D̄_d ρ_dk + c_dk) g_k`,  `c_dk = −ρ_dk Σ_l ρ̄_dl/(λ_k + λ̄_l)`,
//!
//! and `∫ g_k dω = −j ln(jω − λ_k)`, continuous on the real axis because `Re(jω − λ_k) > 0`.
//! The mean square over `[f1, f2]` is `(L/2π)·∫_{ω1}^{ω2} |T_d|² dω`. The full band `(0, ∞)` uses the
//! limit `ln(jΩ − λ) → ln Ω + jπ/2`; it converges when `D_d = 0`.
use num_complex::Complex64 as C64;
use ride_iso::TemporalRoadPsd;

use crate::{Band, FreqError, ModalForm};

/// Mean square acceleration (m²/s⁴) of every DOF over `band` for a road with white velocity.
pub fn mean_square_white_velocity(
    modal: &ModalForm,
    road: &TemporalRoadPsd,
    band: Band,
    dof_names: &[&str],
) -> Result<Vec<f64>, FreqError> {
    let level = road.white_velocity_level().ok_or(FreqError::NotWhite {
        waviness: road.road().waviness(),
    })?;
    if !modal.is_stable() {
        let p = modal.least_damped_pole();
        return Err(FreqError::Unstable {
            pole_re: p.re,
            pole_im: p.im,
        });
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    let (w1, w2) = match band {
        Band::Full => (0.0, f64::INFINITY),
        Band::Hz { f1_hz, f2_hz } => {
            if !(f1_hz >= 0.0 && f1_hz < f2_hz && f2_hz.is_finite()) {
                return Err(FreqError::Band { f1_hz, f2_hz });
            }
            (two_pi * f1_hz, two_pi * f2_hz)
        }
    };
    let poles = modal.poles();
    let np = poles.len();
    let mut out = Vec::with_capacity(modal.dofs());
    let mut rho = vec![C64::new(0.0, 0.0); np];
    for d in 0..modal.dofs() {
        let mut dd = C64::new(0.0, 0.0);
        for k in 0..np {
            let r = modal.residue(d, k);
            dd += r;
            rho[k] = r * poles[k];
        }
        // D_d is zero in exact arithmetic without a road damper; keep only a significant one.
        let scale: f64 = (0..np).map(|k| modal.residue(d, k).norm()).sum();
        if dd.norm() <= 1e-11 * scale {
            dd = C64::new(0.0, 0.0);
        }
        let mut total = 0.0;
        for k in 0..np {
            let mut s = C64::new(0.0, 0.0);
            for l in 0..np {
                s += rho[l].conj() / (poles[k] + poles[l].conj());
            }
            let c = -rho[k] * s;
            let coef = dd.conj() * rho[k] + c;
            let integral = if w2.is_finite() {
                let num = C64::new(-poles[k].re, w2 - poles[k].im);
                let den = C64::new(-poles[k].re, w1 - poles[k].im);
                C64::new(0.0, -1.0) * (num / den).ln()
            } else {
                // −j[ln(jΩ − λ) − ln(jω1 − λ)] without the divergent −j ln Ω, which cancels in the sum.
                let den = C64::new(-poles[k].re, w1 - poles[k].im);
                C64::new(0.0, -1.0) * (C64::new(0.0, std::f64::consts::FRAC_PI_2) - den.ln())
            };
            total += 2.0 * (coef * integral).re;
        }
        if w2.is_finite() {
            total += dd.norm_sqr() * (w2 - w1);
        } else if dd.norm_sqr() > 0.0 {
            return Err(FreqError::Divergent {
                dof: dof_names.get(d).unwrap_or(&"?").to_string(),
            });
        }
        out.push((level / two_pi * total).max(0.0));
    }
    Ok(out)
}
