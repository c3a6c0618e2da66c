//! The matrix exponential by scaling and squaring with a Padé approximant.
//!
//! N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//! SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3: the degree `m ∈ {3, 5, 7, 9, 13}` is the
//! smallest whose θ_m bounds `‖A‖₁`, which guarantees a backward error below the unit roundoff;
//! above θ₁₃ the matrix is scaled by `2^−s` so that `‖A/2^s‖₁ ≤ θ₁₃`, and the approximant is squared
//! `s` times.
use ride_model::Matrix;

use crate::linalg::{matmul, norm1, solve_in_place};
use crate::TimeError;

/// θ_m of Higham (2005), Table 2.3: the largest `‖A‖₁` for which `r_m(A)` is accurate to the unit
/// roundoff in IEEE double precision.
const THETA: [(usize, f64); 5] = [
    (3, 1.495_585_217_958_292e-2),
    (5, 2.539_398_330_063_23e-1),
    (7, 9.504_178_996_162_932e-1),
    (9, 2.097_847_961_257_068e0),
    (13, 5.371_920_351_148_152e0),
];

/// Coefficients of the numerator of the diagonal Padé approximant `r_m`, lowest power first.
fn pade_coefficients(m: usize) -> &'static [f64] {
    match m {
        3 => &[120.0, 60.0, 12.0, 1.0],
        5 => &[30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
        7 => &[
            17_297_280.0,
            8_648_640.0,
            1_995_840.0,
            277_200.0,
            25_200.0,
            1_512.0,
            56.0,
            1.0,
        ],
        9 => &[
            17_643_225_600.0,
            8_821_612_800.0,
            2_075_673_600.0,
            302_702_400.0,
            30_270_240.0,
            2_162_160.0,
            110_880.0,
            3_960.0,
            90.0,
            1.0,
        ],
        13 => &[
            64_764_752_532_480_000.0,
            32_382_376_266_240_000.0,
            7_771_770_303_897_600.0,
            1_187_353_796_428_800.0,
            129_060_195_264_000.0,
            10_559_470_521_600.0,
            670_442_572_800.0,
            33_522_128_640.0,
            1_323_241_920.0,
            40_840_800.0,
            960_960.0,
            16_380.0,
            182.0,
            1.0,
        ],
        _ => unreachable!("Padé degrees are 3, 5, 7, 9, 13"),
    }
}

/// `e^A` of a square matrix.
///
/// The matrix is first balanced by an exact diagonal similarity of powers of two (Parlett–Reinsch),
/// so that stiff state matrices (a 1e9 N/m spring beside a 10 N/m one) are not overscaled: the
/// number of squarings follows the balanced norm, about the spectral radius, not `k/m`. Accurate
/// to a small multiple of the unit roundoff relative to `‖e^A‖` in the balanced coordinates (tests
/// hold it to 1e-13 against closed forms, 1e-12 entrywise on a stiffness ratio of 1e8).
///
/// # Errors
/// [`TimeError::NonFiniteMatrix`] when an entry is NaN or infinite; [`TimeError::SingularPade`]
/// when the Padé denominator is singular (impossible in exact arithmetic for the scaled norms).
///
/// # Panics
/// If `a` is not square.
pub fn expm(a: &Matrix) -> Result<Matrix, TimeError> {
    assert_eq!(a.rows(), a.cols(), "expm needs a square matrix");
    let n = a.rows();
    if let Some(index) = a.as_slice().iter().position(|v| !v.is_finite()) {
        return Err(TimeError::NonFiniteMatrix {
            row: index / n,
            col: index % n,
            value: a.as_slice()[index],
        });
    }
    if n == 0 {
        return Ok(Matrix::zeros(0, 0));
    }
    // Balance first: B = D⁻¹ A D with D a diagonal of powers of two (exact), so that a stiff
    // state matrix [[0, I], [−K/m, −C/m]] (‖A‖ ~ k/m, spectral radius ~ √(k/m)) is not overscaled;
    // e^A = D e^B D⁻¹.
    let (balanced, d) = balance(n, a.as_slice());
    let e = expm_unbalanced(n, &balanced)?;
    Ok(Matrix::from_fn(n, n, |i, j| e[i * n + j] * d[i] / d[j]))
}

/// Parlett–Reinsch balancing by powers of two (LAPACK's `gebal`, scaling only): returns
/// `D⁻¹ A D` and the diagonal of `D`. Off-diagonal row and column norms end within a factor 2 of
/// each other; the similarity is exact in floating point.
fn balance(n: usize, a: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut b = a.to_vec();
    let mut d = vec![1.0f64; n];
    for _ in 0..64 {
        let mut converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += b[j * n + i].abs();
                    r += b[i * n + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let total = c + r;
            let mut f = 1.0f64;
            let mut g = r / 2.0;
            while c < g && f < 1e150 {
                f *= 2.0;
                c *= 4.0;
            }
            g = r * 2.0;
            while c >= g && f > 1e-150 {
                f /= 2.0;
                c /= 4.0;
            }
            if (c + r) / f < 0.95 * total {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    b[i * n + j] /= f;
                    b[j * n + i] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    (b, d)
}

/// Scaling and squaring with Padé 13 (Higham 2005) of a row-major `n × n` matrix.
fn expm_unbalanced(n: usize, a: &[f64]) -> Result<Vec<f64>, TimeError> {
    let norm = norm1(n, a);
    let identity = Matrix::identity(n);
    let eye = identity.as_slice();
    for &(m, theta) in &THETA[..4] {
        if norm <= theta {
            return pade_low(n, a, eye, m);
        }
    }
    let theta13 = THETA[4].1;
    let s = if norm > theta13 {
        (norm / theta13).log2().ceil().max(0.0) as i32
    } else {
        0
    };
    let scale = 0.5f64.powi(s);
    let scaled: Vec<f64> = a.iter().map(|v| v * scale).collect();
    let mut r = pade13(n, &scaled, eye)?;
    for _ in 0..s {
        r = matmul(n, &r, &r);
    }
    Ok(r)
}

/// `r_m(A) = (V − U)⁻¹ (V + U)` for `m ≤ 9`, with `U` the odd and `V` the even part.
fn pade_low(n: usize, a: &[f64], eye: &[f64], m: usize) -> Result<Vec<f64>, TimeError> {
    let b = pade_coefficients(m);
    let a2 = matmul(n, a, a);
    // Even powers A^0, A^2, …, A^(m−1).
    let mut powers = vec![eye.to_vec(), a2.clone()];
    while powers.len() < m.div_ceil(2) {
        let next = matmul(n, powers.last().expect("non-empty"), &a2);
        powers.push(next);
    }
    let mut u_inner = vec![0.0; n * n];
    let mut v = vec![0.0; n * n];
    for (k, p) in powers.iter().enumerate() {
        for (idx, pv) in p.iter().enumerate() {
            u_inner[idx] += b[2 * k + 1] * pv;
            v[idx] += b[2 * k] * pv;
        }
    }
    let u = matmul(n, a, &u_inner);
    finish(n, u, v)
}

/// `r_13(A)` with the six-product evaluation of Higham (2005), eq. (2.12).
fn pade13(n: usize, a: &[f64], eye: &[f64]) -> Result<Vec<f64>, TimeError> {
    let b = pade_coefficients(13);
    let a2 = matmul(n, a, a);
    let a4 = matmul(n, &a2, &a2);
    let a6 = matmul(n, &a4, &a2);
    let lin = |c6: f64, c4: f64, c2: f64, c0: f64| -> Vec<f64> {
        (0..n * n)
            .map(|i| c6 * a6[i] + c4 * a4[i] + c2 * a2[i] + c0 * eye[i])
            .collect()
    };
    let u_hi = matmul(n, &a6, &lin(b[13], b[11], b[9], 0.0));
    let u_lo = lin(b[7], b[5], b[3], b[1]);
    let u_inner: Vec<f64> = u_hi.iter().zip(&u_lo).map(|(x, y)| x + y).collect();
    let u = matmul(n, a, &u_inner);
    let v_hi = matmul(n, &a6, &lin(b[12], b[10], b[8], 0.0));
    let v_lo = lin(b[6], b[4], b[2], b[0]);
    let v: Vec<f64> = v_hi.iter().zip(&v_lo).map(|(x, y)| x + y).collect();
    finish(n, u, v)
}

fn finish(n: usize, u: Vec<f64>, v: Vec<f64>) -> Result<Vec<f64>, TimeError> {
    let denominator: Vec<f64> = v.iter().zip(&u).map(|(v, u)| v - u).collect();
    let mut numerator: Vec<f64> = v.iter().zip(&u).map(|(v, u)| v + u).collect();
    if solve_in_place(n, denominator, &mut numerator) {
        Ok(numerator)
    } else {
        Err(TimeError::SingularPade)
    }
}
