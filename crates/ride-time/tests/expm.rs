//! The matrix exponential against closed forms and against an independent integrator.
mod common;

use common::{assert_close, GaussLegendre};
use ride_model::{presets, Matrix};
use ride_time::{expm, TimeError};

fn max_abs_diff(a: &Matrix, b: &Matrix) -> f64 {
    a.as_slice()
        .iter()
        .zip(b.as_slice())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn diagonal_matrices_exponentiate_entrywise_at_every_pade_degree() {
    // Norms that select degree 3, 5, 7, 9, 13 and scaling (up to 2^10).
    for d in [1e-3, 0.1, 0.5, 1.5, 4.0, 30.0, -700.0] {
        let a = Matrix::from_fn(3, 3, |i, j| {
            if i == j {
                d * (i as f64 + 1.0) / 3.0
            } else {
                0.0
            }
        });
        let e = expm(&a).unwrap();
        for i in 0..3 {
            let want = (d * (i as f64 + 1.0) / 3.0).exp();
            assert_close(
                &format!("exp({d}) [{i}]"),
                e[(i, i)],
                want,
                4e-14,
                want.max(1e-300),
            );
        }
        assert!(
            max_abs_diff(
                &e,
                &Matrix::from_fn(3, 3, |i, j| if i == j { e[(i, i)] } else { 0.0 })
            ) == 0.0
        );
    }
}

#[test]
fn nilpotent_matrix_gives_the_finite_series() {
    // N strictly upper triangular with N³ = 0: e^N = I + N + N²/2.
    for s in [0.01, 1.0, 50.0] {
        let a = Matrix::from_fn(3, 3, |i, j| {
            if j == i + 1 {
                s
            } else if i == 0 && j == 2 {
                2.0 * s
            } else {
                0.0
            }
        });
        let e = expm(&a).unwrap();
        let want = Matrix::from_fn(3, 3, |i, j| match (i, j) {
            (i, j) if i == j => 1.0,
            (0, 1) | (1, 2) => s,
            (0, 2) => 2.0 * s + s * s / 2.0,
            _ => 0.0,
        });
        assert!(
            max_abs_diff(&e, &want) <= 1e-14 * (1.0 + s * s),
            "s = {s}: {e:?}"
        );
    }
}

#[test]
fn rotation_and_damped_oscillator_closed_forms() {
    for theta in [0.3, 2.0, 40.0, 1000.0] {
        let a = Matrix::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => -theta,
            (1, 0) => theta,
            _ => 0.0,
        });
        let e = expm(&a).unwrap();
        let (c, s) = (theta.cos(), theta.sin());
        let want = Matrix::from_fn(2, 2, |i, j| [[c, -s], [s, c]][i][j]);
        // Squaring amplifies the rounding of a rotation by about its number of squarings.
        assert!(
            max_abs_diff(&e, &want) <= 1e-15 * theta.max(1.0) * 4.0,
            "θ = {theta}: {e:?}"
        );
    }
    // [[σ, ω], [−ω, σ]] = σ I + ω J: e^A = e^σ [[cos ω, sin ω], [−sin ω, cos ω]].
    let (sigma, omega) = (-3.0, 17.0);
    let a = Matrix::from_fn(2, 2, |i, j| [[sigma, omega], [-omega, sigma]][i][j]);
    let e = expm(&a).unwrap();
    let g = sigma.exp();
    let want = Matrix::from_fn(2, 2, |i, j| {
        [
            [g * omega.cos(), g * omega.sin()],
            [-g * omega.sin(), g * omega.cos()],
        ][i][j]
    });
    assert!(max_abs_diff(&e, &want) <= 1e-15 * 20.0 * g);
    // Upper triangular with distinct eigenvalues: off-diagonal (e^a − e^c)/(a − c)·b.
    let (p, b, q) = (0.7, 5.0, -2.2);
    let e = expm(&Matrix::from_fn(2, 2, |i, j| [[p, b], [0.0, q]][i][j])).unwrap();
    assert_close(
        "triangular (0,1)",
        e[(0, 1)],
        b * (p.exp() - q.exp()) / (p - q),
        1e-14,
        10.0,
    );
}

#[test]
fn paper_state_matrix_exponential_matches_gauss_legendre_integration() {
    // Columns of e^{Ah} (h = 5 ms, ‖Ah‖₁ ≈ 600, so 7 squarings) against integrating ẋ = A x from
    // the unit vectors with 256 Gauss–Legendre steps.
    let ss = presets::paper_8dof().state_space();
    let n = ss.states();
    let h = 1.0 / 200.0;
    let ah = Matrix::from_fn(n, n, |i, j| ss.a[(i, j)] * h);
    let e = expm(&ah).unwrap();
    let substeps = 256;
    let gl = GaussLegendre::new(&ss, h / substeps as f64);
    let zero = |_t: f64| 0.0;
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let mut x = vec![0.0; n];
        x[j] = 1.0;
        for s in 0..substeps {
            x = gl.step(&x, s as f64 * h / substeps as f64, &zero);
        }
        let scale = (0..n).map(|i| e[(i, j)].abs()).fold(0.0, f64::max);
        for i in 0..n {
            worst = worst.max((e[(i, j)] - x[i]).abs() / scale);
        }
    }
    assert!(worst < 1e-11, "worst column-relative difference {worst:e}");
}

#[test]
fn non_finite_entries_are_refused_with_their_place() {
    let mut a = Matrix::identity(3);
    a[(1, 2)] = f64::NAN;
    match expm(&a) {
        Err(TimeError::NonFiniteMatrix {
            row: 1,
            col: 2,
            value,
        }) => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    assert_eq!(expm(&Matrix::zeros(0, 0)).unwrap(), Matrix::zeros(0, 0));
}
