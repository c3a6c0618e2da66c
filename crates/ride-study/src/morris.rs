//! Morris elementary effects (Morris 1991; μ* of Campolongo et al. 2007).
//!
//! `r` trajectories on a `p`-level grid of the unit cube, step `Δ = p/(2(p − 1))`: from a random base
//! point on the levels `{0, 1/(p−1), …, 1 − Δ}` each factor in a random order moves up by `Δ`. The
//! elementary effect of factor `i` is `(f(x + Δe_i) − f(x))/Δ` in unit coordinates (points mapped
//! to parameters by the quantile functions); μ* = mean |EE|, μ = mean EE, σ = standard deviation.
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

use crate::sobol::StudyError;
use crate::Distribution;

/// Morris statistics of one parameter for one metric.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MorrisIndex {
    /// Mean of the absolute elementary effects.
    pub mu_star: f64,
    /// Mean of the elementary effects.
    pub mu: f64,
    /// Standard deviation of the elementary effects.
    pub sigma: f64,
}

/// One trajectory: `k + 1` unit-cube points, and the factor moved at each step.
pub type Trajectory = (Vec<Vec<f64>>, Vec<usize>);

/// The trajectories: `r` lists of `k + 1` unit-cube points and the factor moved at each step.
pub fn trajectories(
    k: usize,
    r: usize,
    levels: usize,
    seed: u64,
) -> Result<Vec<Trajectory>, StudyError> {
    if levels < 2 || levels % 2 != 0 {
        return Err(StudyError::LevelsNotEven { levels });
    }
    if r < 2 {
        return Err(StudyError::TooFewTrajectories { trajectories: r });
    }
    let delta = levels as f64 / (2.0 * (levels - 1) as f64);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let base_levels = levels / 2; // levels 0 .. 1 − Δ
    Ok((0..r)
        .map(|_| {
            let mut x: Vec<f64> = (0..k)
                .map(|_| (rng.next_u64() % base_levels as u64) as f64 / (levels - 1) as f64)
                .collect();
            let mut order: Vec<usize> = (0..k).collect();
            for i in (1..k).rev() {
                let j = (rng.next_u64() % (i as u64 + 1)) as usize;
                order.swap(i, j);
            }
            let mut points = vec![x.clone()];
            for &i in &order {
                x[i] += delta;
                points.push(x.clone());
            }
            (points, order)
        })
        .collect())
}

/// μ*, μ and σ of every parameter for every metric (`result[metric][parameter]`).
pub fn morris<E: Send>(
    distributions: &[Distribution],
    r: usize,
    levels: usize,
    seed: u64,
    f: impl Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
) -> Result<Result<Vec<Vec<MorrisIndex>>, E>, StudyError> {
    let k = distributions.len();
    let trajs = trajectories(k, r, levels, seed)?;
    let delta = levels as f64 / (2.0 * (levels - 1) as f64);
    let evaluated: Result<Vec<Vec<Vec<f64>>>, E> = trajs
        .par_iter()
        .map(|(points, _)| {
            points
                .iter()
                .map(|u| {
                    let x: Vec<f64> = u
                        .iter()
                        .zip(distributions)
                        .map(|(u, d)| d.quantile(*u))
                        .collect();
                    f(&x)
                })
                .collect()
        })
        .collect();
    let evaluated = match evaluated {
        Ok(v) => v,
        Err(e) => return Ok(Err(e)),
    };
    let m = evaluated[0][0].len();
    let mut effects = vec![vec![Vec::with_capacity(r); k]; m];
    for ((_, order), outs) in trajs.iter().zip(&evaluated) {
        for (step, &i) in order.iter().enumerate() {
            for metric in 0..m {
                effects[metric][i].push((outs[step + 1][metric] - outs[step][metric]) / delta);
            }
        }
    }
    Ok(Ok(effects
        .into_iter()
        .map(|per_param| {
            per_param
                .into_iter()
                .map(|ee| {
                    let n = ee.len() as f64;
                    let mu = ee.iter().sum::<f64>() / n;
                    let mu_star = ee.iter().map(|v| v.abs()).sum::<f64>() / n;
                    let sigma =
                        (ee.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
                    MorrisIndex { mu_star, mu, sigma }
                })
                .collect()
        })
        .collect()))
}
