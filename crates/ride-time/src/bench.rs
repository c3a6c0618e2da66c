//! Timing of the stepping kernel: ns per time step of a long simulation, for `ride bench` and
//! `benches/step.rs`. The sizes live here, in one place.
use std::hint::black_box;
use std::time::Instant;

use ride_model::Model;

use crate::{
    Amplitudes, Discretised, Hold, Metrics, RandomRoad, RoadError, RoadSpec, SimulationOptions,
    TimeError, WeightedMetrics, WeightedSimulation,
};

/// The benchmark's record: an hour of driving at 200 Hz (720 000 steps).
pub const FS_HZ: f64 = 200.0;
/// Record length, s.
pub const DURATION_S: f64 = 3600.0;

/// What consumes the samples in the timed loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Consumer {
    /// Every sample into [`Metrics`] (max, min, sums of squares and fourth powers of all
    /// outputs) inside the stepping kernel ([`Discretised::simulate_metrics`]): what `ride
    /// simulate` does without `--out`.
    Metrics,
    /// The same metrics observed in the sink closure, outside the kernel's SIMD code (the
    /// previous way, kept for comparison).
    MetricsInSink,
    /// Only the head's and the last DOF's accelerations summed: the kernel's own cost.
    Minimal,
    /// Only the state's first and last entries summed: the state update alone (the compiler
    /// drops the outputs nobody reads), what one core of a split kernel would do.
    StateOnly,
}

/// Best and median time of repeated simulations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTiming {
    /// Steps per simulation.
    pub steps: usize,
    /// Best time per simulation, s.
    pub best_s: f64,
    /// Median time per simulation, s.
    pub median_s: f64,
    /// Best time per step, ns.
    pub best_ns_per_step: f64,
    /// Median time per step, ns.
    pub median_ns_per_step: f64,
    /// One-off discretisation (matrix exponential), best of the repeats, µs.
    pub discretise_us: f64,
}

/// Times `repeats` simulations of `duration_s` at `fs_hz` with `hold`: a precomputed road (a sum of
/// two sines, so that the road's cost is not measured), consumed by `consumer`, nothing stored.
pub fn time_steps(
    model: &Model,
    fs_hz: f64,
    duration_s: f64,
    hold: Hold,
    consumer: Consumer,
    repeats: usize,
) -> Result<StepTiming, TimeError> {
    let mut discretise = f64::INFINITY;
    let mut plan = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        plan = Some(Discretised::new(black_box(model), fs_hz, hold)?);
        discretise = discretise.min(t.elapsed().as_secs_f64());
    }
    let plan = plan.expect("at least one repeat");
    let steps = (duration_s * fs_hz).round() as usize;
    let road: Vec<f64> = (0..steps)
        .map(|k| {
            let t = k as f64 / fs_hz;
            0.005 * (2.0 * std::f64::consts::PI * 1.3 * t).sin()
                + 0.001 * (2.0 * std::f64::consts::PI * 11.0 * t).sin()
        })
        .collect();
    let dofs = plan.dofs();
    let mut times: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let mut metrics = Metrics::new(dofs, 0);
            let mut sum = 0.0;
            let t = Instant::now();
            match consumer {
                Consumer::Metrics => {
                    plan.simulate_metrics(road.iter().copied(), &mut metrics, |_| {});
                }
                Consumer::MetricsInSink => {
                    plan.simulate(road.iter().copied(), |s| metrics.observe(&s));
                }
                Consumer::StateOnly => {
                    plan.simulate(road.iter().copied(), |s| {
                        sum += s.state[0] + s.state[s.state.len() - 1];
                    });
                }
                Consumer::Minimal => {
                    plan.simulate(road.iter().copied(), |s| {
                        let a = s.acceleration_m_s2;
                        sum += a[0] * a[0] + a[a.len() - 1];
                    });
                }
            }
            let elapsed = t.elapsed().as_secs_f64();
            black_box((&metrics, sum));
            elapsed
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let (best, median) = (times[0], times[times.len() / 2]);
    Ok(StepTiming {
        steps,
        best_s: best,
        median_s: median,
        best_ns_per_step: best / steps.max(1) as f64 * 1e9,
        median_ns_per_step: median / steps.max(1) as f64 * 1e9,
        discretise_us: discretise * 1e6,
    })
}

/// Times `repeats` weighted simulations of `duration_s` of output at `fs_hz` (FOH road): the model
/// at `oversample·fs_hz`, one `curve` filter per DOF at that rate, and every output sample fed to
/// [`Metrics`] and [`WeightedMetrics`]; `steps` in the result counts simulation-rate steps.
///
/// # Errors
/// The errors of [`WeightedSimulation::new`] and [`WeightedMetrics::new`].
pub fn time_weighted_steps(
    model: &Model,
    fs_hz: f64,
    duration_s: f64,
    oversample: usize,
    curve: Option<ride_iso::WeightingCurve>,
    repeats: usize,
) -> Result<StepTiming, TimeError> {
    let options = SimulationOptions {
        fs_hz,
        hold: Hold::Foh,
        oversample,
        weighting: curve,
    };
    let mut discretise = f64::INFINITY;
    let mut sim = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        sim = Some(WeightedSimulation::new(black_box(model), &options)?);
        discretise = discretise.min(t.elapsed().as_secs_f64());
    }
    let sim = sim.expect("at least one repeat");
    let n = (duration_s * fs_hz).round() as usize;
    let steps = sim.simulation_samples(n);
    let fine = sim.simulation_fs_hz();
    let road: Vec<f64> = (0..steps)
        .map(|k| {
            let t = k as f64 / fine;
            0.005 * (2.0 * std::f64::consts::PI * 1.3 * t).sin()
                + 0.001 * (2.0 * std::f64::consts::PI * 11.0 * t).sin()
        })
        .collect();
    let dofs = sim.plan().dofs();
    let mut times = Vec::new();
    for _ in 0..repeats.max(1) {
        let mut metrics = Metrics::new(dofs, 0);
        let mut weighted = WeightedMetrics::new(dofs, 0, fs_hz)?;
        let t = Instant::now();
        sim.simulate(road.iter().copied(), |s, w| {
            metrics.observe(&s);
            if let Some(w) = w {
                weighted.observe(s.index, w);
            }
        });
        times.push(t.elapsed().as_secs_f64());
        black_box((&metrics, &weighted));
    }
    times.sort_by(f64::total_cmp);
    let (best, median) = (times[0], times[times.len() / 2]);
    Ok(StepTiming {
        steps,
        best_s: best,
        median_s: median,
        best_ns_per_step: best / steps.max(1) as f64 * 1e9,
        median_ns_per_step: median / steps.max(1) as f64 * 1e9,
        discretise_us: discretise * 1e6,
    })
}

/// Times of repeated syntheses of a random road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadTiming {
    /// Samples per road.
    pub samples: usize,
    /// The first synthesis, s: the one a process pays (fresh pages for every buffer).
    pub first_s: f64,
    /// Best of the repeats, s (the allocator reuses the pages of the earlier ones).
    pub best_s: f64,
    /// Median of the repeats, s.
    pub median_s: f64,
}

/// Times `repeats` syntheses of `duration_s` of ISO 8608 class E road (waviness 2) at 80 km/h,
/// `fs_hz`, band 0.5–80 Hz, seed 1, deterministic amplitudes: what `ride simulate --excitation
/// road --road-class E` synthesises.
///
/// # Errors
/// The errors of [`RandomRoad::synthesise`].
pub fn time_road(fs_hz: f64, duration_s: f64, repeats: usize) -> Result<RoadTiming, RoadError> {
    let spec = RoadSpec {
        psd: ride_iso::RoadPsd::from_class(ride_iso::RoadClass::E, 2.0)
            .expect("class E with waviness 2"),
        speed_m_s: 80.0 / 3.6,
        band_hz: (0.5, 80.0),
        seed: 1,
        amplitudes: Amplitudes::Deterministic,
    };
    let n = (duration_s * fs_hz).round() as usize;
    let mut times = Vec::new();
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let road = RandomRoad::synthesise(black_box(&spec), fs_hz, n)?;
        times.push(t.elapsed().as_secs_f64());
        black_box(road.samples()[n / 2]);
    }
    let first = times[0];
    times.sort_by(f64::total_cmp);
    Ok(RoadTiming {
        samples: n,
        first_s: first,
        best_s: times[0],
        median_s: times[times.len() / 2],
    })
}
