//! Full-band mean squares from a Lyapunov equation: the state-space oracle of the closed forms.
//!
//! With white road velocity of one-sided PSD `L`, the acceleration of DOF `d` equals the velocity
//! `q̇_d` of the model driven by a white *displacement* input of two-sided intensity `L/2`, so
//! `E[a_d²] = C P Cᵀ` with `A P + P Aᵀ + (L/2) B Bᵀ = 0`. A weighting `W` is appended as extra states
//! driven by `q̇_d`. The equation is solved by its Kronecker form `(I ⊗ A + A ⊗ I) vec P = −vec Q`
//! after a diagonal balancing of `A`: `O(n⁶)`, for tests and cross-checks, not for studies.
use ride_iso::{TemporalRoadPsd, Weighting, WeightingCurve};
use ride_model::Model;

use crate::FreqError;

/// Solves `A P + P Aᵀ + Q = 0` (row-major `n × n`) by dense Gaussian elimination on the Kronecker
/// form, after balancing `A` by a diagonal similarity of powers of two.
pub fn solve_lyapunov(n: usize, a: &[f64], q: &[f64]) -> Result<Vec<f64>, FreqError> {
    // Balance: A' = D⁻¹ A D, Q' = D⁻¹ Q D⁻¹, P = D P' D.
    let mut d = vec![1.0; n];
    let mut ab = a.to_vec();
    for _ in 0..20 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += ab[j * n + i].abs();
                    r += ab[i * n + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            while c * f * 2.0 < r / (f * 2.0) {
                f *= 2.0;
            }
            while c * f / 2.0 > r * 2.0 / f {
                f /= 2.0;
            }
            if f != 1.0 {
                changed = true;
                d[i] *= f;
                for j in 0..n {
                    ab[j * n + i] *= f;
                    ab[i * n + j] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let qb: Vec<f64> = (0..n * n).map(|k| q[k] / (d[k / n] * d[k % n])).collect();
    // Unknown p[i*n + j] = P'_ij; equation (i, j): Σ_k A_ik P_kj + Σ_k P_ik A_jk = −Q_ij.
    let m = n * n;
    let mut big = vec![0.0; m * m];
    let mut rhs: Vec<f64> = qb.iter().map(|v| -v).collect();
    for i in 0..n {
        for j in 0..n {
            let row = i * n + j;
            for k in 0..n {
                big[row * m + k * n + j] += ab[i * n + k];
                big[row * m + i * n + k] += ab[j * n + k];
            }
        }
    }
    for k in 0..m {
        let p = (k..m)
            .max_by(|&x, &y| big[x * m + k].abs().total_cmp(&big[y * m + k].abs()))
            .unwrap_or(k);
        if big[p * m + k] == 0.0 {
            return Err(FreqError::Defective);
        }
        if p != k {
            for j in 0..m {
                big.swap(k * m + j, p * m + j);
            }
            rhs.swap(k, p);
        }
        let piv = big[k * m + k];
        for i in k + 1..m {
            let f = big[i * m + k] / piv;
            if f == 0.0 {
                continue;
            }
            for j in k + 1..m {
                big[i * m + j] -= f * big[k * m + j];
            }
            rhs[i] -= f * rhs[k];
        }
    }
    for k in (0..m).rev() {
        let mut s = rhs[k];
        for j in k + 1..m {
            s -= big[k * m + j] * rhs[j];
        }
        rhs[k] = s / big[k * m + k];
    }
    Ok((0..m).map(|k| rhs[k] * d[k / n] * d[k % n]).collect())
}

/// Full-band mean square acceleration of every DOF (m²/s⁴) by the Lyapunov route, weighted or not.
/// A DOF with a road damper has an infinite unweighted full-band mean square (`f64::INFINITY`).
pub fn mean_squares(
    model: &Model,
    road: &TemporalRoadPsd,
    weighting: Option<WeightingCurve>,
) -> Result<Vec<f64>, FreqError> {
    let level = road.white_velocity_level().ok_or(FreqError::NotWhite {
        waviness: road.road().waviness(),
    })?;
    let ss = model.state_space();
    let n = ss.dofs();
    let ns = ss.states();
    let mut out = Vec::with_capacity(n);
    for d in 0..n {
        // q̇_d = x_{n+d} + (M⁻¹ b_c)_d y: a feed-through makes the velocity-input acceleration improper.
        if ss.acc_e[d] != 0.0 && weighting.is_none() {
            out.push(f64::INFINITY);
            continue;
        }
        let (na, a, b, c) = match weighting {
            None => {
                let mut c = vec![0.0; ns];
                c[n + d] = 1.0;
                (ns, ss.a.as_slice().to_vec(), ss.b.clone(), c)
            }
            Some(curve) => {
                let w = Weighting::new(curve).state_space();
                let na = ns + w.states;
                let mut a = vec![0.0; na * na];
                for i in 0..ns {
                    for j in 0..ns {
                        a[i * na + j] = ss.a[(i, j)];
                    }
                }
                // Filter input u = q̇_d = x_{n+d} + e_d y; with a road damper the e_d·y part is a
                // direct input into the filter.
                for i in 0..w.states {
                    for j in 0..w.states {
                        a[(ns + i) * na + ns + j] = w.a[i * w.states + j];
                    }
                    a[(ns + i) * na + n + d] += w.b[i];
                }
                let mut b = ss.b.clone();
                b.extend(w.b.iter().map(|bi| bi * ss.acc_e[d]));
                let mut c = vec![0.0; na];
                c[n + d] = w.d;
                c[ns..].copy_from_slice(&w.c);
                if ss.acc_e[d] != 0.0 && w.d != 0.0 {
                    out.push(f64::INFINITY);
                    continue;
                }
                (na, a, b, c)
            }
        };
        let q: Vec<f64> = (0..na * na)
            .map(|k| 0.5 * level * b[k / na] * b[k % na])
            .collect();
        let p = solve_lyapunov(na, &a, &q)?;
        let mut ms = 0.0;
        for i in 0..na {
            for j in 0..na {
                ms += c[i] * p[i * na + j] * c[j];
            }
        }
        out.push(ms);
    }
    Ok(out)
}
