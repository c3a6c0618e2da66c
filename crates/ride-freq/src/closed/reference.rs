//! The plain evaluation of the chain's closed form, as it was before the banded and lane-parallel
//! kernels of the parent module: kept as their oracle (`tests/closed.rs` holds the two equal bit
//! for bit, values and dual-number derivatives, over random parameter sets of several presets,
//! weighted and not, with responses). Dense loops, one numerator at a time, the Hurwitz solve by
//! [`crate::linalg::gepp_in_place`] on the full matrix.
use std::f64::consts::PI;

use super::{
    hurwitz_matrix, response_numerator, ChainEvaluator, ChainScratch, Scalar, Slot,
    CHAIN_MAX_REL_ERROR,
};
use crate::{ClosedRoute, FreqError};

/// Mean squares into `s.out` and `s.rout`, by the plain route.
pub(super) fn mean_squares_into<T: Scalar>(
    ev: &ChainEvaluator,
    p: &[T],
    level: f64,
    s: &mut ChainScratch<T>,
) -> Result<(), FreqError> {
    let n = ev.n;
    let zero = T::constant(0.0);
    let one = T::constant(1.0);
    for v in [&mut s.kd, &mut s.cd, &mut s.m] {
        v.clear();
        v.resize(n, zero);
    }
    for v in [&mut s.lk, &mut s.lc] {
        v.clear();
        v.resize(n.saturating_sub(1), zero);
    }
    let (mut rk, mut rc) = (zero, zero);
    for (slots, &v) in ev.slots.iter().zip(p) {
        for slot in slots {
            match *slot {
                Slot::K(i) => s.kd[i] = s.kd[i] + v,
                Slot::C(i) => s.cd[i] = s.cd[i] + v,
                Slot::M(i) => s.m[i] = s.m[i] + v,
                Slot::LinkK(i) => s.lk[i] = s.lk[i] + v,
                Slot::LinkC(i) => s.lc[i] = s.lc[i] + v,
                Slot::RoadK => rk = rk + v,
                Slot::RoadC => rc = rc + v,
            }
        }
    }
    // Leading principal minors P_k (ascending coefficients); minors[k + 1] = P_k.
    s.minors[0].clear();
    s.minors[0].push(one);
    for k in 0..n {
        let z = [s.kd[k], s.cd[k], s.m[k]];
        poly_mul_plain(&z, &s.minors[k], &mut s.t1);
        if k > 0 {
            let l = [s.lk[k - 1], s.lc[k - 1]];
            poly_mul_plain(&l, &l, &mut s.q);
            poly_mul_plain(&s.q, &s.minors[k - 1], &mut s.t2);
            for (a, b) in s.t1.iter_mut().zip(&s.t2) {
                *a = *a - *b;
            }
        }
        let (_, tail) = s.minors.split_at_mut(k + 1);
        tail[0].clear();
        tail[0].extend_from_slice(&s.t1);
    }
    s.den.clear();
    s.den.extend_from_slice(&s.minors[n]);
    let road = [rk, rc];
    // Q_i = Π_{j=i}^{n−2} l_j, built from the bottom; N_i = s · f · Q_i · P_{i−1}.
    s.q.clear();
    s.q.push(one);
    for i in (0..n).rev() {
        if i + 1 < n {
            poly_mul_plain(&[s.lk[i], s.lc[i]], &s.q, &mut s.t1);
            s.q.clear();
            s.q.extend_from_slice(&s.t1);
        }
        poly_mul_plain(&road, &s.q, &mut s.t1);
        poly_mul_plain(&s.t1, &s.minors[i], &mut s.t2);
        let num = &mut s.nums[i];
        num.clear();
        num.push(zero);
        num.extend_from_slice(&s.t2);
    }
    for (r, resp) in ev.responses.iter().enumerate() {
        response_numerator(resp, p, &s.nums, &s.den, &mut s.rnums[r]);
    }
    if let Some((wn, wd)) = &ev.weighting {
        s.t1.clear();
        s.t1.extend(wd.iter().map(|&c| T::constant(c)));
        poly_mul_plain(&s.den, &s.t1, &mut s.t2);
        s.den.clear();
        s.den.extend_from_slice(&s.t2);
        s.t1.clear();
        s.t1.extend(wn.iter().map(|&c| T::constant(c)));
        for i in 0..n {
            poly_mul_plain(&s.nums[i], &s.t1, &mut s.t2);
            s.nums[i].clear();
            s.nums[i].extend_from_slice(&s.t2);
        }
        s.q.clear();
        s.q.extend(wd.iter().map(|&c| T::constant(c)));
        for (r, resp) in ev.responses.iter().enumerate() {
            let w = if resp.weighted { &s.t1 } else { &s.q };
            poly_mul_plain(&s.rnums[r], w, &mut s.t2);
            s.rnums[r].clear();
            s.rnums[r].extend_from_slice(&s.t2);
        }
    }
    s.d.clear();
    s.d.extend(s.den.iter().rev().copied());
    hurwitz_first_column(&s.d, &mut s.lu.h, &mut s.u, &mut s.lu.piv)?;
    condition_probe(&s.d, &s.lu.h, &s.lu.piv, &s.u, &mut s.y);
    s.out.clear();
    for i in 0..n {
        let ms = numerator_mean_square(&s.nums[i], &s.d, &s.u, &s.y, level, &|| {
            ev.dof_names[i].clone()
        })?;
        s.out.push(ms);
    }
    s.rout.clear();
    for (r, resp) in ev.responses.iter().enumerate() {
        let ms = if resp.zero_static_gain {
            numerator_mean_square(&s.rnums[r], &s.d, &s.u, &s.y, level, &|| resp.label.clone())?
        } else {
            T::constant(f64::INFINITY)
        };
        s.rout.push(ms);
    }
    Ok(())
}

/// The mean square of one numerator over the Hurwitz solution `u`; `+∞` when `num` is not
/// strictly proper.
fn numerator_mean_square<T: Scalar>(
    num: &[T],
    d: &[T],
    u: &[T],
    y: &[f64],
    level: f64,
    name: &dyn Fn() -> String,
) -> Result<T, FreqError> {
    let zero = T::constant(0.0);
    let deg = d.len() - 1;
    let mut top = num.len();
    let mut derivative_diverges = false;
    while top > deg && num[top - 1].value() == 0.0 {
        derivative_diverges |= num[top - 1].derivative() != 0.0;
        top -= 1;
    }
    if top > deg {
        return Ok(T::constant(f64::INFINITY));
    }
    let mut acc = zero;
    let (mut probe, mut abs) = (0.0f64, 0.0f64);
    for j in 0..deg {
        let mm = deg - 1 - j;
        if 2 * mm > 2 * (top - 1) {
            continue;
        }
        let mut e = zero;
        let lo = (2 * mm).saturating_sub(top - 1);
        for a in lo..=(2 * mm).min(top - 1) {
            let b = 2 * mm - a;
            let t = num[a] * num[b];
            e = if b % 2 == 0 { e + t } else { e - t };
        }
        acc = acc + e * u[j];
        let ev = e.value();
        probe += ev * y[j];
        abs += (ev * u[j].value()).abs();
    }
    let bound = 2.0 * deg as f64 * f64::EPSILON * (probe.abs() + abs) / acc.value().abs();
    if bound.is_nan() || bound > CHAIN_MAX_REL_ERROR {
        return Err(if acc.value().is_finite() && bound.is_finite() {
            FreqError::IllConditioned {
                route: ClosedRoute::ChainPolynomial,
                error_bound: bound,
                limit: CHAIN_MAX_REL_ERROR,
            }
        } else {
            FreqError::Overflow { dof: name() }
        });
    }
    let integral = -(T::constant(PI) / d[0]) * acc;
    let ms = integral * T::constant(level / (4.0 * PI));
    if !ms.value().is_finite() {
        return Err(FreqError::Overflow { dof: name() });
    }
    Ok(if derivative_diverges {
        ms.with_infinite_derivative()
    } else {
        ms
    })
}

/// `H u = e_0` by dense GEPP on the whole Hurwitz matrix.
fn hurwitz_first_column<T: Scalar>(
    d: &[T],
    h: &mut Vec<T>,
    rhs: &mut Vec<T>,
    piv: &mut Vec<usize>,
) -> Result<(), FreqError> {
    let n = d.len() - 1;
    hurwitz_matrix(d, h);
    rhs.clear();
    rhs.resize(n, T::constant(0.0));
    rhs[0] = T::constant(1.0);
    crate::linalg::gepp_in_place(n, h, rhs, piv)
}

/// The conditioning probe `y = H⁻¹ (σ ∘ |H||u|)` by dense solves.
fn condition_probe<T: Scalar>(d: &[T], h: &[T], piv: &[usize], u: &[T], y: &mut Vec<f64>) {
    let n = d.len() - 1;
    y.clear();
    for r in 0..n {
        let c0 = r.saturating_sub(1).div_ceil(2);
        let c1 = ((n + r - 1) / 2).min(n - 1);
        let mut acc = 0.0;
        for c in c0..=c1 {
            acc += d[2 * c + 1 - r].value().abs() * u[c].value().abs();
        }
        y.push(if r % 2 == 0 { acc } else { -acc });
    }
    crate::linalg::solve_factored(h, piv, y);
}

/// `c = a * b` by the plain double loop.
fn poly_mul_plain<T: Scalar>(a: &[T], b: &[T], out: &mut Vec<T>) {
    out.clear();
    out.resize(a.len() + b.len() - 1, T::constant(0.0));
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] = out[i + j] + x * y;
        }
    }
}
