//! Analytic parameter gradients of band-limited spectral metrics (any waviness, weighted or not).
//!
//! With `F = b + jω b_c` and `Z(ω) H = F`, a parameter `p` changes `H` by
//! `∂H/∂p = Z⁻¹ (∂F/∂p − (∂Z/∂p) H)`. Because `Z` is complex symmetric, `∂H_d/∂p = λ_dᵀ g_p` with the
//! adjoint `λ_d = Z⁻¹ e_d` (one per DOF, i.e. one per metric) and the sparse `g_p = ∂F/∂p − (∂Z/∂p) H`
//! of the parameter's element stamp. The mean square's derivative
//! `∂J_d/∂p = ∫ 2 Re(conj(H_d) ∂H_d/∂p)·(2πf)⁴ G_y |W|² df` is integrated with the Gauss–Kronrod
//! 15-point rule on the partition on which the values converged (the derivatives' integrands have the
//! same resonances); their error is not estimated separately.
use num_complex::Complex64 as C64;
use ride_iso::{TemporalRoadPsd, Weighting};
use ride_model::{ElementKind, Model, Node};

use crate::linalg::lu_solve_in_place;
use crate::spectral::{SpectralPlan, SpectralResult, WGK, XGK};
use crate::{Band, FreqError, SpectralOptions};

/// Band-limited metrics and their derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct BandGradient {
    /// The metrics.
    pub result: SpectralResult,
    /// `d_rms[p][d]` = ∂RMS_d/∂p_p.
    pub d_rms: Vec<Vec<f64>>,
    /// ∂SEAT/∂p.
    pub d_seat: Option<Vec<f64>>,
    /// ∂STHT/∂p.
    pub d_stht: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Copy)]
enum Stamp {
    Mass(usize),
    Element(ElementKind, usize, Node),
}

/// Metrics over a finite band and their analytic gradients with respect to every named parameter.
pub fn band_gradient(
    model: &Model,
    road: &TemporalRoadPsd,
    options: &SpectralOptions,
) -> Result<BandGradient, FreqError> {
    if options.band == Band::Full {
        return Err(FreqError::Band {
            f1_hz: 0.0,
            f2_hz: f64::INFINITY,
        });
    }
    let mut plan = SpectralPlan::new(model)?;
    let result = plan.evaluate(road, options)?;
    let n = model.len();
    let np = model.parameters().len();
    let mut stamps = vec![Stamp::Mass(0); np];
    for (i, d) in model.dofs().iter().enumerate() {
        stamps[d.mass] = Stamp::Mass(i);
    }
    for e in model.elements() {
        stamps[e.parameter] = Stamp::Element(e.kind, e.dof, e.other);
    }
    let mats = model.assemble();
    let weighting = options.weighting.map(Weighting::new);
    let two_pi = 2.0 * std::f64::consts::PI;
    let coef = road.displacement_coefficient();
    let w = road.road().waviness();
    let mut d_ms = vec![vec![0.0; n]; np];
    let mut z = vec![C64::new(0.0, 0.0); n * n];
    let mut inv = vec![C64::new(0.0, 0.0); n * n];
    let mut col = vec![C64::new(0.0, 0.0); n];
    let mut h = vec![C64::new(0.0, 0.0); n];
    for (ua, ub) in plan.last_partition() {
        let half = 0.5 * (ub - ua);
        let mid = 0.5 * (ua + ub);
        for j in 0..15 {
            let (idx, sign) = if j < 8 { (j, 1.0) } else { (j - 8, -1.0) };
            let f = (mid + sign * half * XGK[idx]).exp();
            let omega = two_pi * f;
            let mut scale = WGK[idx] * half * two_pi.powi(4) * coef * f.powf(5.0 - w);
            if let Some(wt) = &weighting {
                scale *= wt.magnitude_squared(f);
            }
            // Z⁻¹ column by column (Z is small), then H = Z⁻¹ F.
            for k in 0..n {
                fill_z(&mats, omega, &mut z);
                col.iter_mut().for_each(|c| *c = C64::new(0.0, 0.0));
                col[k] = C64::new(1.0, 0.0);
                if !lu_solve_in_place(n, &mut z, &mut col) {
                    return Err(FreqError::Singular { frequency_hz: f });
                }
                for r in 0..n {
                    inv[r * n + k] = col[r];
                }
            }
            for r in 0..n {
                h[r] = (0..n)
                    .map(|k| {
                        inv[r * n + k]
                            * C64::new(mats.road_stiffness[k], omega * mats.road_damping[k])
                    })
                    .sum();
            }
            for (p, stamp) in stamps.iter().enumerate() {
                for d in 0..n {
                    // ∂H_d/∂p = Σ_i (Z⁻¹)_{d,i} g_p[i]
                    let dh = match *stamp {
                        Stamp::Mass(i) => inv[d * n + i] * (omega * omega) * h[i],
                        Stamp::Element(kind, a, other) => {
                            let factor = match kind {
                                ElementKind::Spring => C64::new(1.0, 0.0),
                                ElementKind::Damper => C64::new(0.0, omega),
                            };
                            match other {
                                Node::Dof(b) => {
                                    -factor * (h[a] - h[b]) * (inv[d * n + a] - inv[d * n + b])
                                }
                                Node::Road => factor * (C64::new(1.0, 0.0) - h[a]) * inv[d * n + a],
                            }
                        }
                    };
                    d_ms[p][d] += scale * 2.0 * (h[d].conj() * dh).re;
                }
            }
        }
    }
    let rms = &result.rms_m_s2;
    let d_rms: Vec<Vec<f64>> = d_ms
        .iter()
        .map(|g| g.iter().zip(rms).map(|(dm, r)| dm / (2.0 * r)).collect())
        .collect();
    let roles = model.roles();

    Ok(BandGradient {
        d_seat: crate::closed::ratio_gradient(rms, &d_rms, roles.seat_surface, roles.seat_base),
        d_stht: crate::closed::ratio_gradient(rms, &d_rms, roles.head, roles.seat_surface),
        d_rms,
        result,
    })
}

fn fill_z(m: &ride_model::Matrices, omega: f64, z: &mut [C64]) {
    let n = m.len();
    for i in 0..n {
        for j in 0..n {
            let mass = if i == j { m.mass[i] } else { 0.0 };
            z[i * n + j] = C64::new(
                m.stiffness[(i, j)] - omega * omega * mass,
                omega * m.damping[(i, j)],
            );
        }
    }
}
