//! ride-freq's one dense linear-algebra module, on caller-provided row-major storage: complex LU
//! with partial pivoting (the direct solver of a general network, [`lu_solve_in_place`]), real LU
//! with solves by `A` and `Aᵀ` ([`RealLu`], the reverse-mode gradient's Hurwitz solves) and the same
//! elimination generic over dual numbers ([`gepp_in_place`], forward-mode derivatives). The
//! Lyapunov route ([`crate::lyapunov`]) keeps its own Kronecker solve on purpose: it is the
//! independent oracle of both closed forms. n is at most tens here: plain loops, no blocking.
use num_complex::Complex64 as C64;

use crate::closed::Scalar;
use crate::FreqError;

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

/// Gaussian elimination with partial pivoting on the values of `h` (`n × n`, row-major) and one
/// right-hand side `rhs`, both in place, generic over plain numbers and the dual numbers of
/// [`crate::closed`]: `rhs` becomes the solution, `h` holds the unit-lower multipliers below the
/// diagonal and `U` on and above it (rows interchanged as a whole), `piv` the interchanges, for
/// [`solve_factored`]. [`FreqError::Defective`] when a pivot is exactly zero.
pub fn gepp_in_place<T: Scalar>(
    n: usize,
    h: &mut [T],
    rhs: &mut [T],
    piv: &mut Vec<usize>,
) -> Result<(), FreqError> {
    piv.clear();
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if h[i * n + k].value().abs() > h[p * n + k].value().abs() {
                p = i;
            }
        }
        if h[p * n + k].value() == 0.0 {
            return Err(FreqError::Defective);
        }
        piv.push(p);
        if p != k {
            for j in 0..n {
                h.swap(k * n + j, p * n + j);
            }
            rhs.swap(k, p);
        }
        let pivot = h[k * n + k];
        for i in k + 1..n {
            let f = h[i * n + k] / pivot;
            if f.value() == 0.0 {
                continue;
            }
            for j in k + 1..n {
                h[i * n + j] = h[i * n + j] - f * h[k * n + j];
            }
            rhs[i] = rhs[i] - f * rhs[k];
            h[i * n + k] = f;
        }
    }
    for k in (0..n).rev() {
        let mut s = rhs[k];
        for j in k + 1..n {
            s = s - h[k * n + j] * rhs[j];
        }
        rhs[k] = s / h[k * n + k];
    }
    Ok(())
}

/// `H x = b` with the factors of [`gepp_in_place`] (values only), in place.
pub fn solve_factored<T: Scalar>(h: &[T], piv: &[usize], x: &mut [f64]) {
    let n = x.len();
    for (k, &p) in piv.iter().enumerate() {
        x.swap(k, p);
    }
    for i in 0..n {
        let mut acc = x[i];
        for (k, l) in h[i * n..i * n + i].iter().enumerate() {
            acc -= l.value() * x[k];
        }
        x[i] = acc;
    }
    for k in (0..n).rev() {
        let row = &h[k * n..(k + 1) * n];
        let mut acc = x[k];
        for j in k + 1..n {
            acc -= row[j].value() * x[j];
        }
        x[k] = acc / row[k].value();
    }
}

/// Real LU factors with partial pivoting (`P A = L U`), for solves with `A` and `Aᵀ`.
#[derive(Debug, Clone)]
pub struct RealLu {
    n: usize,
    lu: Vec<f64>,
    perm: Vec<usize>,
}

impl RealLu {
    /// Factors the `n × n` row-major matrix `lu` (consumed); `None` when a pivot is exactly zero.
    pub fn factor(n: usize, lu: Vec<f64>) -> Option<Self> {
        let mut f = RealLu {
            n,
            lu,
            perm: Vec::with_capacity(n),
        };
        f.factor_in_place().then_some(f)
    }

    /// An empty factorisation whose storage [`RealLu::refactor`] fills and reuses.
    pub fn empty() -> Self {
        RealLu {
            n: 0,
            lu: Vec::new(),
            perm: Vec::new(),
        }
    }

    /// Factors the `n × n` row-major matrix `a` into the storage of `self` (no allocation once it
    /// has held a matrix this large), with the arithmetic of [`RealLu::factor`]; `false` when a
    /// pivot is exactly zero (the factors are then unspecified).
    pub fn refactor(&mut self, n: usize, a: &[f64]) -> bool {
        self.n = n;
        self.lu.clear();
        self.lu.extend_from_slice(a);
        self.factor_in_place()
    }

    fn factor_in_place(&mut self) -> bool {
        let (n, lu) = (self.n, &mut self.lu);
        self.perm.clear();
        self.perm.extend(0..n);
        for k in 0..n {
            let p = (k..n)
                .max_by(|&a, &b| lu[a * n + k].abs().total_cmp(&lu[b * n + k].abs()))
                .unwrap_or(k);
            if lu[p * n + k] == 0.0 {
                return false;
            }
            if p != k {
                for j in 0..n {
                    lu.swap(k * n + j, p * n + j);
                }
                self.perm.swap(k, p);
            }
            for i in k + 1..n {
                let f = lu[i * n + k] / lu[k * n + k];
                lu[i * n + k] = f;
                for j in k + 1..n {
                    lu[i * n + j] -= f * lu[k * n + j];
                }
            }
        }
        true
    }

    /// `H x = b` (P H = L U).
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = Vec::with_capacity(self.n);
        self.solve_into(b, &mut x);
        x
    }

    /// [`RealLu::solve`] into a reused `x`.
    pub fn solve_into(&self, b: &[f64], x: &mut Vec<f64>) {
        let n = self.n;
        x.clear();
        x.extend(self.perm.iter().map(|&i| b[i]));
        for i in 0..n {
            for j in 0..i {
                x[i] -= self.lu[i * n + j] * x[j];
            }
        }
        for i in (0..n).rev() {
            for j in i + 1..n {
                x[i] -= self.lu[i * n + j] * x[j];
            }
            x[i] /= self.lu[i * n + i];
        }
    }

    /// `Hᵀ x = b`: `Uᵀ Lᵀ P x = b`, into `x`.
    pub fn solve_transposed_into(&self, b: &[f64], x: &mut [f64], y: &mut Vec<f64>) {
        let n = self.n;
        y.clear();
        y.extend_from_slice(b);
        for i in 0..n {
            for j in 0..i {
                y[i] -= self.lu[j * n + i] * y[j];
            }
            y[i] /= self.lu[i * n + i];
        }
        for i in (0..n).rev() {
            for j in i + 1..n {
                y[i] -= self.lu[j * n + i] * y[j];
            }
        }
        for (k, &pk) in self.perm.iter().enumerate() {
            x[pk] = y[k];
        }
    }
}
