//! Naive oracles kept in the tree: a Gauss–Legendre collocation integrator and a dense complex
//! solve of `(K − ω²M + jωC) x = b + jω b_c`. Neither shares code with ride-time.
#![allow(dead_code)]

use ride_model::{Model, StateSpace};
use rustfft::num_complex::Complex64 as C64;

/// Asserts `|got − want| ≤ tol · scale`, naming `what`.
pub fn assert_close(what: &str, got: f64, want: f64, tol: f64, scale: f64) {
    assert!(
        (got - want).abs() <= tol * scale,
        "{what}: got {got:e}, want {want:e}, |diff| = {:e} > {tol:e} × {scale:e}",
        (got - want).abs()
    );
}

/// Solves `a x = b` (dense, row-major, partial pivoting) in real arithmetic.
pub fn solve_real(n: usize, a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut m: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut r = a[i * n..(i + 1) * n].to_vec();
            r.push(b[i]);
            r
        })
        .collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap();
        m.swap(k, p);
        for i in k + 1..n {
            let l = m[i][k] / m[k][k];
            for j in k..=n {
                m[i][j] -= l * m[k][j];
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k][j] * x[j]).sum();
        x[k] = (m[k][n] - s) / m[k][k];
    }
    x
}

/// Three-stage Gauss–Legendre collocation (order 6, A-stable) for `ẋ = A x + B u(t)` with a fixed
/// step; the stage system is solved afresh by dense elimination (no exponential anywhere).
pub struct GaussLegendre<'a> {
    ss: &'a StateSpace,
    h: f64,
}

const S15: f64 = 3.872_983_346_207_417;

impl<'a> GaussLegendre<'a> {
    pub fn new(ss: &'a StateSpace, h: f64) -> Self {
        GaussLegendre { ss, h }
    }

    /// One step from `t`.
    pub fn step(&self, x: &[f64], t: f64, u: &dyn Fn(f64) -> f64) -> Vec<f64> {
        let n = x.len();
        let a = [
            [5.0 / 36.0, 2.0 / 9.0 - S15 / 15.0, 5.0 / 36.0 - S15 / 30.0],
            [5.0 / 36.0 + S15 / 24.0, 2.0 / 9.0, 5.0 / 36.0 - S15 / 24.0],
            [5.0 / 36.0 + S15 / 30.0, 2.0 / 9.0 + S15 / 15.0, 5.0 / 36.0],
        ];
        let c = [0.5 - S15 / 10.0, 0.5, 0.5 + S15 / 10.0];
        let w = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];
        // K_i − h Σ_j a_ij A K_j = A x + B u(t + c_i h).
        let m = 3 * n;
        let mut big = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        for i in 0..3 {
            for r in 0..n {
                big[(i * n + r) * m + i * n + r] += 1.0;
                for j in 0..3 {
                    for col in 0..n {
                        big[(i * n + r) * m + j * n + col] -=
                            self.h * a[i][j] * self.ss.a[(r, col)];
                    }
                }
                let ax: f64 = (0..n).map(|col| self.ss.a[(r, col)] * x[col]).sum();
                rhs[i * n + r] = ax + self.ss.b[r] * u(t + c[i] * self.h);
            }
        }
        let k = solve_real(m, &big, &rhs);
        (0..n)
            .map(|r| x[r] + self.h * (0..3).map(|i| w[i] * k[i * n + r]).sum::<f64>())
            .collect()
    }
}

/// `H(jω)` of every DOF by a dense complex solve (displacement transmissibility `X/Y`).
pub fn transmissibility(model: &Model, omega: f64) -> Vec<C64> {
    let m = model.assemble();
    let n = m.len();
    let mut z: Vec<Vec<C64>> = (0..n)
        .map(|i| {
            let mut row: Vec<C64> = (0..n)
                .map(|j| {
                    let mass = if i == j { m.mass[i] } else { 0.0 };
                    C64::new(
                        m.stiffness[(i, j)] - omega * omega * mass,
                        omega * m.damping[(i, j)],
                    )
                })
                .collect();
            row.push(C64::new(m.road_stiffness[i], omega * m.road_damping[i]));
            row
        })
        .collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| z[i][k].norm().total_cmp(&z[j][k].norm()))
            .unwrap();
        z.swap(k, p);
        for i in k + 1..n {
            let l = z[i][k] / z[k][k];
            for j in k..=n {
                let v = z[k][j];
                z[i][j] -= l * v;
            }
        }
    }
    let mut x = vec![C64::new(0.0, 0.0); n];
    for k in (0..n).rev() {
        let mut s = z[k][n];
        for j in k + 1..n {
            s -= z[k][j] * x[j];
        }
        x[k] = s / z[k][k];
    }
    x
}

/// `sin(πx)/(πx)`.
pub fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x)
    }
}
