//! Timing of `sobol::indices` (point estimates and bootstrap) on a synthetic study of the size of
//! issue 15: 12 parameters, N = 4096, 30 metrics, 100 resamples. No model is evaluated: the metrics
//! are cheap smooth functions with a mean near 6 (like the ride RMS metrics), so the time measured
//! is the estimators' alone.
//!
//! Run with `cargo bench -p ride-study --bench bootstrap` (optionally `-- --threads 1`).
//! Prints the best of `REPEATS` runs, per thread count, and the time per
//! (metric × parameter × resample).
//!
//! Results (2-vCPU Xeon VM shared with other builds, so ±30 % from run to run; best seen):
//!
//! | | 1 thread, with / without bootstrap | per (metric × parameter × resample) |
//! |---|---|---|
//! | uncentred estimator, index lists per resample (before issue 15) | 209 ms / 16 ms | 5.4 µs |
//! | tabulated terms, corrections of the design's sums, AVX2 | 61 ms / 13 ms | 1.3 µs |
//!
//! After: of the 61 ms, ≈ 43 ms are the resample sums (≈ 1 ns per row and block of 8 terms), ≈ 13 ms
//! tabulating the terms (reading the 13.7 MB of outputs once per group of metrics), ≈ 4 ms drawing
//! the resamples, ≈ 1 ms the percentiles.
use std::time::Instant;

use ride_study::sobol::{indices, SobolDesign};
use ride_study::Distribution;

/// The sizes, in one place.
const PARAMETERS: usize = 12;
const SAMPLES: usize = 4096;
const METRICS: usize = 30;
const RESAMPLES: usize = 100;
const REPEATS: usize = 7;

fn metrics(x: &[f64]) -> Result<Vec<f64>, ()> {
    Ok((0..METRICS)
        .map(|j| {
            let lin: f64 = x
                .iter()
                .enumerate()
                .map(|(i, xi)| (xi - 1.0) / (1.0 + ((i + j) % PARAMETERS) as f64))
                .sum();
            6.0 + lin + 0.5 * (x[j % PARAMETERS] - 1.0) * (x[(j + 1) % PARAMETERS] - 1.0)
        })
        .collect())
}

fn main() {
    let mut threads: Vec<usize> = vec![1, 2];
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--threads") {
        threads = vec![args[i + 1].parse().expect("--threads N")];
    }
    let design = SobolDesign::new(
        (0..PARAMETERS).map(|i| format!("p{i}")).collect(),
        vec![
            Distribution::Uniform {
                low: 0.8,
                high: 1.2
            };
            PARAMETERS
        ],
        SAMPLES,
        1,
    )
    .expect("valid design");
    let names = (0..METRICS).map(|j| format!("m{j}")).collect();
    let part = design
        .run(0..SAMPLES, names, "bench".into(), metrics, || {})
        .expect("evaluated");
    println!(
        "sobol::indices: k = {PARAMETERS}, N = {SAMPLES}, {METRICS} metrics, {RESAMPLES} resamples \
         (best of {REPEATS})"
    );
    for &t in &threads {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .expect("pool");
        let mut best = f64::INFINITY;
        let mut best_point = f64::INFINITY;
        for _ in 0..REPEATS {
            let start = Instant::now();
            let r = pool
                .install(|| indices(&part, RESAMPLES, 0.95))
                .expect("indices");
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box(r);
            let start = Instant::now();
            let r = pool.install(|| indices(&part, 0, 0.95)).expect("indices");
            best_point = best_point.min(start.elapsed().as_secs_f64());
            std::hint::black_box(r);
        }
        let per = (best - best_point) / (METRICS * PARAMETERS * RESAMPLES) as f64;
        println!(
            "  {t} thread(s): {:8.2} ms with the bootstrap, {:6.2} ms without; \
             bootstrap {:8.1} ns per (metric x parameter x resample)",
            best * 1e3,
            best_point * 1e3,
            per * 1e9
        );
    }
}
