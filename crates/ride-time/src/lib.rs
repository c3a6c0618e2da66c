//! # ride-time: the time domain
//!
//! Exact discretisation of a [`ride_model::Model`] (matrix exponential, ZOH and FOH), road
//! excitations (bumps, potholes, sines, ISO 8608 random roads, measured profiles), simulation in
//! constant memory, time metrics and Welch PSD estimates, and the ISO 2631-1 evaluation of measured
//! recordings. It is an independent check of the frequency domain: **it never depends on
//! `ride-freq`**.
//!
//! ## Conventions
//! - SI units: time in s, road displacement in m, accelerations in m/s², sampling rate in Hz, PSDs
//!   one-sided in units²/Hz.
//! - Sampling: a record of duration `T` at `fs` has `N = round(T·fs)` samples at `t_k = k/fs`,
//!   `k = 0 … N−1`; the road is sampled at `t_k`.
//! - The system starts **at rest**: `x_0 = 0` (all displacements and velocities zero) at `t = 0`,
//!   whatever the road does there.
//! - State `x = [q; q̇ − M⁻¹ b_c y]` as in [`ride_model::StateSpace`]; outputs are the absolute
//!   accelerations of every DOF in DOF order, `q̈_k = C_a x_k + D_a y_k + E_a ẏ_k`.
//! - Holds ([`Hold`]): ZOH keeps `y_k` over `[t_k, t_{k+1})`; FOH joins the samples by straight lines
//!   (exact for a piecewise-linear road whose kinks fall on samples). The discretisation of either
//!   hold is exact ([`Discretised`], one Van Loan block exponential); what a hold changes is the road
//!   seen between samples. For a sine of frequency `f` the FOH road's fundamental is attenuated by
//!   `sinc²(f/fs) = (sin(πf/fs)/(πf/fs))²` with no phase shift, and images at `m·fs ± f` appear; ZOH
//!   attenuates by `sinc(f/fs)` and delays by half a sample.
//! - With a road damper (`c_u > 0`) the acceleration needs `ẏ_k`: the FOH slope (mean of the two
//!   segments meeting at `t_k`, one-sided at the ends); zero for ZOH.
//!
//! ## Principal types
//! - [`expm`]: `e^A` by scaling and squaring with Padé 13 (Higham 2005).
//! - [`Discretised`]: plan once (`Φ, Γ₀, Γ₁`), then [`Discretised::simulate`] over any road iterator
//!   with a sink closure; an hour at 200 Hz of the 8-DOF chain takes 20–30 ms (`benches/step.rs`).
//! - [`Excitation`] with [`Trapezoid`], [`HalfSine`], [`Sine`], [`RandomRoad`] ([`RoadSpec`]) and
//!   [`Profile`].
//! - [`ResponseOutputs`]: responses beyond acceleration (`rel:s:u`, `force:k_u+c_u`, …) as output
//!   rows over the state, held as the accelerations are; [`ResponseMetrics`] → [`ResponseSummary`].
//! - [`Metrics`] → [`Summary`] (max, min, RMS, VDV, crest factor, SEAT, STHT over a window) and
//!   [`welch()`] / [`Welch`] → [`Psd`].
//! - [`mod@weighting`], ISO 2631-1 in the time domain: [`WeightingFilter`] (the exact FOH
//!   discretisation of a weighting's state space, with a [`TimeWarning`] when `fs ≤ 2·f2`) stepped
//!   per DOF by a [`FilterBank`]; [`WeightedSimulation`] (model and filters at `K·fs`, outputs at
//!   `fs`: oversampling); [`weight_fft`] (frequency-domain weighting of a record); [`WeightedMetrics`]
//!   → [`WeightedSummary`] (weighted RMS, VDV, MTVV by [`RunningRms`], crest factor, SEAT%).
//! - [`mod@recording`], measured accelerations from CSV (`time_s`, `NAME_m_s2` / `NAME_g` columns):
//!   [`RecordingReader`] hands out one row at a time in m/s², checks uniform sampling and names the
//!   line and column of every [`RecordingError`].
//! - [`mod@evaluate`], ISO 2631-1 evaluation of a recording: an [`Evaluator`] planned from an
//!   [`EvaluationConfig`] (channels with axis, weighting and `k`; purpose; `filter` or `fft`
//!   [`WeightingMethod`]; a [`SeatPair`]) is fed row by row and gives an [`Evaluation`]: per
//!   channel a_w, VDV, MTVV, peak, crest factor and the basic method's sufficiency
//!   ([`ChannelEvaluation`]), the vector sum and the Directive's highest axis with A(8), VDV and the
//!   action and limit values ([`Exposure`]), SEAT% and the floor-to-seat H1 and coherence
//!   ([`SeatEvaluation`], by [`CrossWelch`]). [`evaluate_recording`] reads and evaluates a file in
//!   one pass: an hour of four channels at 1 kHz in about a second, in constant memory.
//! - [`mod@bench`]: ns per time step, for `ride bench`.
//!
//! ```
//! use ride_time::{Discretised, Excitation, Hold, Metrics, Passage, Trapezoid};
//! let model = ride_model::presets::paper_8dof();
//! let plan = Discretised::new(&model, 200.0, Hold::Foh).unwrap();
//! let bump = Excitation::Trapezoid(
//!     Trapezoid::bump(0.5, 0.01, 0.1).unwrap(),
//!     Passage::new(30.0 / 3.6, 0.5).unwrap(),
//! );
//! let mut metrics = Metrics::new(model.len(), 0);
//! plan.simulate(bump.samples(200.0, 1000), |s| metrics.observe(&s));
//! let summary = metrics.summary(200.0, model.roles()).unwrap();
//! assert!(summary.max_m_s2[0] > 0.0);
//! ```
//!
//! The ISO 2631-1 evaluation of a sine road, Wk-weighted, simulated at 4 × 200 Hz:
//!
//! ```
//! use ride_iso::WeightingCurve;
//! use ride_time::{Excitation, Hold, SimulationOptions, Sine, WeightedMetrics, WeightedSimulation};
//! let model = ride_model::presets::paper_8dof();
//! let options = SimulationOptions {
//!     fs_hz: 200.0,
//!     hold: Hold::Foh,
//!     oversample: 4,
//!     weighting: Some(WeightingCurve::Wk),
//! };
//! let sim = WeightedSimulation::new(&model, &options).unwrap();
//! assert!(sim.warnings().is_empty()); // the filters run at 800 Hz > 2·f2
//! let road = Excitation::Sine(Sine::new(0.005, 2.0).unwrap());
//! let n = 30 * 200;
//! let mut iso = WeightedMetrics::new(model.len(), 10 * 200, 200.0).unwrap();
//! sim.simulate(road.samples(sim.simulation_fs_hz(), sim.simulation_samples(n)), |s, w| {
//!     iso.observe(s.index, w.unwrap())
//! });
//! let s = iso.summary(model.roles()).unwrap();
//! let st = model.roles().seat_surface.unwrap();
//! // A steady sine: MTVV = RMS, crest factor √2 (to the sampling of the crest).
//! let mtvv = s.mtvv_m_s2.as_ref().unwrap()[st];
//! assert!((mtvv / s.rms_m_s2[st] - 1.0).abs() < 1e-6);
//! assert!((s.crest_factor[st] - 2f64.sqrt()).abs() < 2e-3);
//! ```
//!
//! The evaluation of a recording (a 4 Hz sine of 1 m/s² on the seat, read from CSV text):
//!
//! ```
//! use ride_time::{evaluate_recording, Axis, ChannelSpec, EvaluationConfig, ReadOptions,
//!     RecordingReader};
//! let mut csv = String::from("time_s,seat_z_m_s2\n");
//! for k in 0..40_000 {
//!     let t = k as f64 / 1000.0;
//!     csv.push_str(&format!("{t},{}\n", (2.0 * std::f64::consts::PI * 4.0 * t).sin()));
//! }
//! let reader = RecordingReader::new(csv.as_bytes(), "seat.csv", &ReadOptions::default()).unwrap();
//! let config = EvaluationConfig {
//!     settle_s: 20.0, // let the Wk filter settle before evaluating
//!     ..EvaluationConfig::new(vec![ChannelSpec::new("seat_z", Axis::Z)])
//! };
//! let e = evaluate_recording(reader, &config).unwrap();
//! let wk = ride_iso::Weighting::new(ride_iso::WeightingCurve::Wk).magnitude(4.0);
//! assert!((e.channels[0].a_w_m_s2 / (wk / 2f64.sqrt()) - 1.0).abs() < 1e-3);
//! assert!(e.channels[0].basic_method_sufficient);
//! ```
#![deny(missing_docs)]

pub mod bench;
mod discrete;
pub mod evaluate;
mod excitation;
mod expm;
pub mod inputs;
mod linalg;
mod metrics;
pub mod outputs;
pub mod peaks;
pub mod profile;
pub mod recording;
pub mod road;
pub mod weighting;
pub mod welch;

pub use discrete::{Discretised, Hold, Sample};
pub use evaluate::{
    evaluate_recording, evaluate_series, Axis, ChannelEvaluation, ChannelSpec, EvaluateError,
    Evaluation, EvaluationConfig, Evaluator, Exposure, ExposureBasis, Purpose, SeatEvaluation,
    SeatPair, WeightingMethod,
};
pub use excitation::{Excitation, ExcitationError, HalfSine, Passage, Samples, Sine, Trapezoid};
pub use expm::expm;
pub use inputs::{ContactSample, InputsDiscretised, InputsSimulation};
pub use metrics::{Metrics, Summary};
pub use outputs::{InputsResponseOutputs, ResponseMetrics, ResponseOutputs, ResponseSummary};
pub use peaks::{exact_peaks, Peaks};
pub use profile::{Profile, ProfileError, ProfileErrorKind, ProfileOptions};
pub use recording::{
    Channel, OtherColumn, OtherUnit, ReadOptions, RecordingError, RecordingErrorKind,
    RecordingInfo, RecordingReader, Sampling, Unit,
};
pub use road::{Amplitudes, ContactPlacement, Harmonic, RandomRoad, RoadError, RoadSpec};
pub use weighting::{
    weight_fft, Extension, FilterBank, MixedFilterBank, RunningRms, SimulationOptions, TimeWarning,
    WeightedMetrics, WeightedSimulation, WeightedSummary, WeightingFilter, MAX_OVERSAMPLE,
    MTVV_INTEGRATION_TIME_S,
};
pub use welch::{
    cross_welch, welch, CrossSpectrum, CrossWelch, Psd, Transmissibility, Welch, WelchError,
};

use std::fmt;

/// Why a discretisation could not be set up.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeError {
    /// A sampling rate that is not finite and > 0, Hz.
    SamplingRate(f64),
    /// A matrix entry that is NaN or infinite.
    NonFiniteMatrix {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The entry.
        value: f64,
    },
    /// The Padé denominator of the matrix exponential is singular.
    SingularPade,
    /// An oversampling factor outside `1 ..= MAX_OVERSAMPLE`.
    Oversample(usize),
    /// A running-RMS integration time that is not finite and > 0, s.
    IntegrationTime(f64),
}

impl fmt::Display for TimeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimeError::SamplingRate(fs) => {
                write!(f, "sampling rate {fs} Hz: must be finite and > 0")
            }
            TimeError::NonFiniteMatrix { row, col, value } => {
                write!(f, "matrix entry ({row}, {col}) = {value} is not finite")
            }
            TimeError::Oversample(k) => write!(
                f,
                "oversampling factor {k}: must be an integer from 1 to {}",
                weighting::MAX_OVERSAMPLE
            ),
            TimeError::IntegrationTime(t) => {
                write!(f, "integration time {t} s: must be finite and > 0")
            }
            TimeError::SingularPade => {
                write!(
                    f,
                    "the Padé denominator of the matrix exponential is singular"
                )
            }
        }
    }
}

impl std::error::Error for TimeError {}
