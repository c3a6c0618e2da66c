//! Small dense symmetric positive definite systems (row-major `n × n`), by Cholesky. n is the number
//! of fitted or optimised parameters: plain loops.

/// Factors `a = L Lᵀ` in place (the lower triangle holds `L`; the upper is left as it was).
/// Returns `false` when `a` is not positive definite (a pivot `≤ 0` or not finite).
pub fn cholesky(n: usize, a: &mut [f64]) -> bool {
    debug_assert_eq!(a.len(), n * n);
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place with the factor of [`cholesky`].
pub fn cholesky_solve(n: usize, l: &[f64], b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// The inverse of a symmetric positive definite `a`, or `None` when it is not.
pub fn spd_inverse(n: usize, a: &[f64]) -> Option<Vec<f64>> {
    let mut l = a.to_vec();
    if !cholesky(n, &mut l) {
        return None;
    }
    let mut inv = vec![0.0; n * n];
    let mut col = vec![0.0; n];
    for j in 0..n {
        col.iter_mut().for_each(|c| *c = 0.0);
        col[j] = 1.0;
        cholesky_solve(n, &l, &mut col);
        for i in 0..n {
            inv[i * n + j] = col[i];
        }
    }
    Some(inv)
}

/// Solves the square system `a x = b` in place (`b` becomes `x`) by Gaussian elimination with
/// partial pivoting, for the small indefinite (KKT) systems Cholesky does not take. Returns
/// `false` when `a` is singular (a pivot below `1e-14` of the largest entry, or not finite).
pub fn lu_solve(n: usize, a: &mut [f64], b: &mut [f64]) -> bool {
    debug_assert_eq!(a.len(), n * n);
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for j in 0..n {
        let p = (j..n)
            .max_by(|&r, &q| a[r * n + j].abs().total_cmp(&a[q * n + j].abs()))
            .expect("a row");
        let pivot = a[p * n + j];
        if !(pivot.abs() > 1e-14 * scale && pivot.is_finite()) {
            return false;
        }
        if p != j {
            for k in 0..n {
                a.swap(j * n + k, p * n + k);
            }
            b.swap(j, p);
        }
        for r in j + 1..n {
            let f = a[r * n + j] / pivot;
            for k in j..n {
                a[r * n + k] -= f * a[j * n + k];
            }
            b[r] -= f * b[j];
        }
    }
    for j in (0..n).rev() {
        let s: f64 = (j + 1..n).map(|k| a[j * n + k] * b[k]).sum();
        b[j] = (b[j] - s) / a[j * n + j];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_reconstructs_identity() {
        let a = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let inv = spd_inverse(3, &a).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let s: f64 = (0..3).map(|k| a[i * 3 + k] * inv[k * 3 + j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((s - e).abs() < 1e-15, "{i} {j} {s}");
            }
        }
        assert!(spd_inverse(2, &[1.0, 2.0, 2.0, 1.0]).is_none());
    }
    #[test]
    fn lu_solves_an_indefinite_kkt_system() {
        // [[2, 0, 1], [0, 2, 1], [1, 1, 0]] x = [2, 4, 1]: x = (0, 1, 2).
        let mut a = [2.0, 0.0, 1.0, 0.0, 2.0, 1.0, 1.0, 1.0, 0.0];
        let mut b = [2.0, 4.0, 1.0];
        assert!(lu_solve(3, &mut a, &mut b));
        for (x, e) in b.iter().zip([0.0, 1.0, 2.0]) {
            assert!((x - e).abs() < 1e-15, "{b:?}");
        }
        assert!(!lu_solve(2, &mut [1.0, 2.0, 2.0, 4.0], &mut [1.0, 1.0]));
    }
}
