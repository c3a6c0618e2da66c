//! One-at-a-time (OAT) sweeps: the seed paper's sensitivity study, with trend fits and summaries.
use rayon::prelude::*;
use serde::Serialize;

/// `steps` evenly spaced values from `from` to `to` inclusive.
///
/// # Panics
/// If `steps < 2` (callers validate user input).
pub fn linspace(from: f64, to: f64, steps: usize) -> Vec<f64> {
    assert!(steps >= 2);
    let h = (to - from) / (steps - 1) as f64;
    let mut v: Vec<f64> = (0..steps).map(|i| from + h * i as f64).collect();
    v[steps - 1] = to;
    v
}

/// Evaluates `f` at every value (in parallel, results in value order).
pub fn sweep<T: Send, E: Send>(
    values: &[f64],
    f: impl Fn(f64) -> Result<T, E> + Sync,
) -> Result<Vec<T>, E> {
    values.par_iter().map(|&v| f(v)).collect()
}

/// A least-squares polynomial trend `y ≈ Σ c_k x^k` and its coefficient of determination.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// Coefficients in ascending powers of `x`.
    pub coefficients: Vec<f64>,
    /// R² = 1 − SS_res/SS_tot (1 for a constant `y` fitted exactly).
    pub r_squared: f64,
}

/// Least-squares fit of degree `degree` (1 linear, 2 quadratic), solved on the centred and scaled
/// abscissa for conditioning and mapped back to powers of `x`.
pub fn polyfit(x: &[f64], y: &[f64], degree: usize) -> Fit {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let scale = x
        .iter()
        .map(|v| (v - mean).abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let t: Vec<f64> = x.iter().map(|v| (v - mean) / scale).collect();
    let m = degree + 1;
    // Normal equations in t (small and well conditioned after scaling).
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    for (ti, yi) in t.iter().zip(y) {
        let pows: Vec<f64> = (0..m).map(|k| ti.powi(k as i32)).collect();
        for r in 0..m {
            b[r] += pows[r] * yi;
            for c in 0..m {
                a[r * m + c] += pows[r] * pows[c];
            }
        }
    }
    let ct = solve(m, &mut a, &mut b);
    // Expand Σ ct_k ((x − mean)/scale)^k into powers of x.
    let mut coefficients = vec![0.0; m];
    for (k, ck) in ct.iter().enumerate() {
        for j in 0..=k {
            let binom = binomial(k, j) as f64;
            coefficients[j] += ck * binom * (-mean).powi((k - j) as i32) / scale.powi(k as i32);
        }
    }
    let ybar = y.iter().sum::<f64>() / n as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - ybar).powi(2)).sum();
    let ss_res: f64 = t
        .iter()
        .zip(y)
        .map(|(ti, yi)| {
            let fit: f64 = ct
                .iter()
                .enumerate()
                .map(|(k, c)| c * ti.powi(k as i32))
                .sum();
            (yi - fit).powi(2)
        })
        .sum();
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Fit {
        coefficients,
        r_squared,
    }
}

fn binomial(n: usize, k: usize) -> u64 {
    (0..k).fold(1u64, |acc, i| acc * (n - i) as u64 / (i + 1) as u64)
}

fn solve(m: usize, a: &mut [f64], b: &mut [f64]) -> Vec<f64> {
    for k in 0..m {
        let p = (k..m)
            .max_by(|&i, &j| a[i * m + k].abs().total_cmp(&a[j * m + k].abs()))
            .unwrap();
        for j in 0..m {
            a.swap(k * m + j, p * m + j);
        }
        b.swap(k, p);
        for i in k + 1..m {
            let f = if a[k * m + k] != 0.0 {
                a[i * m + k] / a[k * m + k]
            } else {
                0.0
            };
            for j in k..m {
                a[i * m + j] -= f * a[k * m + j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; m];
    for k in (0..m).rev() {
        let s: f64 = b[k] - (k + 1..m).map(|j| a[k * m + j] * x[j]).sum::<f64>();
        x[k] = if a[k * m + k] != 0.0 {
            s / a[k * m + k]
        } else {
            0.0
        };
    }
    x
}

/// The seed paper's summaries of one metric over one sweep (Tables 6–7, Figures 14–15).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// `max − min` (Table 7).
    pub range: f64,
    /// Statistical median of the values.
    pub median: f64,
    /// `range / ((min + max)/2)`: the paper's "range over the median value of the interval" of
    /// Figures 14–15 (the interval's midpoint).
    pub range_over_midrange: f64,
    /// `range / median`.
    pub range_over_median: f64,
}

/// Summarises a sweep's values.
pub fn summary(values: &[f64]) -> Summary {
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let median = if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    };
    Summary {
        min,
        max,
        range: max - min,
        median,
        range_over_midrange: (max - min) / (0.5 * (min + max)),
        range_over_median: (max - min) / median,
    }
}

/// One row of the seed paper's Table 5 (masses and stiffnesses) or its damping sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperSweep {
    /// Parameter name.
    pub parameter: &'static str,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Increment printed in the paper (`None` for the damping sweep's inconsistent 220).
    pub paper_increment: f64,
}

/// The seed paper's 12 sweeps, 21 values each. The damping sweep is 400–5000 N·s/m: 21 evenly spaced
/// values have increment 230, not the paper's printed 220 (erratum).
pub const PAPER_TABLE5: [PaperSweep; 12] = [
    PaperSweep {
        parameter: "m_h",
        from: 6.0,
        to: 7.4,
        paper_increment: 0.070,
    },
    PaperSweep {
        parameter: "m_ut",
        from: 26.3,
        to: 32.2,
        paper_increment: 0.295,
    },
    PaperSweep {
        parameter: "m_lt",
        from: 9.6,
        to: 11.8,
        paper_increment: 0.110,
    },
    PaperSweep {
        parameter: "m_tp",
        from: 14.4,
        to: 17.6,
        paper_increment: 0.160,
    },
    PaperSweep {
        parameter: "k_h",
        from: 10000.0,
        to: 400000.0,
        paper_increment: 19500.0,
    },
    PaperSweep {
        parameter: "k_ut",
        from: 150000.0,
        to: 200000.0,
        paper_increment: 2500.0,
    },
    PaperSweep {
        parameter: "k_lt",
        from: 100000.0,
        to: 300000.0,
        paper_increment: 10000.0,
    },
    PaperSweep {
        parameter: "k_tp",
        from: 10000.0,
        to: 100000.0,
        paper_increment: 4500.0,
    },
    PaperSweep {
        parameter: "c_h",
        from: 400.0,
        to: 5000.0,
        paper_increment: 220.0,
    },
    PaperSweep {
        parameter: "c_ut",
        from: 400.0,
        to: 5000.0,
        paper_increment: 220.0,
    },
    PaperSweep {
        parameter: "c_lt",
        from: 400.0,
        to: 5000.0,
        paper_increment: 220.0,
    },
    PaperSweep {
        parameter: "c_tp",
        from: 400.0,
        to: 5000.0,
        paper_increment: 220.0,
    },
];

/// Number of values of every paper sweep.
pub const PAPER_STEPS: usize = 21;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_recover_exact_polynomials() {
        let x = linspace(10000.0, 400000.0, 21);
        let y: Vec<f64> = x.iter().map(|v| 0.3 - 2e-7 * v + 4e-13 * v * v).collect();
        let q = polyfit(&x, &y, 2);
        assert!((q.coefficients[0] - 0.3).abs() < 1e-12);
        assert!((q.coefficients[1] + 2e-7).abs() < 1e-18);
        assert!((q.coefficients[2] - 4e-13).abs() < 1e-24);
        assert!((q.r_squared - 1.0).abs() < 1e-12);
        let l = polyfit(&x, &y, 1);
        assert!(
            l.r_squared < 0.9,
            "the parabola has its vertex inside the range: {}",
            l.r_squared
        );
    }

    #[test]
    fn summaries_and_the_paper_grid() {
        let s = summary(&[3.0, 1.0, 2.0, 5.0]);
        assert_eq!((s.min, s.max, s.range, s.median), (1.0, 5.0, 4.0, 2.5));
        assert_eq!(s.range_over_midrange, 4.0 / 3.0);
        let c = linspace(400.0, 5000.0, PAPER_STEPS);
        assert!(
            (c[1] - c[0] - 230.0).abs() < 1e-9,
            "the damping increment is 230, not 220"
        );
        let mh = linspace(6.0, 7.4, PAPER_STEPS);
        assert!((mh[1] - mh[0] - 0.07).abs() < 1e-12);
    }
}
