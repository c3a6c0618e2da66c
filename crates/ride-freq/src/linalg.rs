//! Small dense complex linear algebra: LU with partial pivoting on caller-provided storage.
use num_complex::Complex64 as C64;

/// Solves `A x = b` in place for an `n × n` complex matrix stored row-major in `a` (overwritten by its
/// LU factors) and right-hand side `b` (overwritten by `x`). Returns `false` when a pivot is exactly
/// zero (the matrix is singular), leaving `b` unspecified.
pub fn lu_solve_in_place(n: usize, a: &mut [C64], b: &mut [C64]) -> bool {
    debug_assert!(a.len() == n * n && b.len() == n);
    for k in 0..n {
        // Partial pivoting on the largest |entry| in column k.
        let mut p = k;
        let mut best = a[k * n + k].norm_sqr();
        for i in k + 1..n {
            let v = a[i * n + k].norm_sqr();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        let inv = a[k * n + k].inv();
        for i in k + 1..n {
            let f = a[i * n + k] * inv;
            if f == C64::new(0.0, 0.0) {
                continue;
            }
            for j in k + 1..n {
                let t = a[k * n + j];
                a[i * n + j] -= f * t;
            }
            let t = b[k];
            b[i] -= f * t;
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
    true
}
