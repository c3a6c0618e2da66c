//! ISO 2631-1 evaluation of measured acceleration recordings, streaming.
//!
//! An [`Evaluator`] is planned once from an [`EvaluationConfig`] and a sampling rate, then fed one
//! row per sample ([`Evaluator::push`], values in m/s² in the order of
//! [`EvaluationConfig::channels`]) and [`Evaluator::finish`]ed into an [`Evaluation`]. With the
//! `filter` method nothing is stored: an hour or a day runs in constant memory.
//! [`evaluate_recording`] binds it to a [`RecordingReader`] (the CSV format of
//! [`crate::recording`]); [`evaluate_series`] to series in memory.
//!
//! ## Per channel (ISO 2631-1:1997, §6)
//! Each channel has an axis `x | y | z` ([`Axis`]), a frequency weighting (default **Wk** for `z`,
//! **Wd** for `x` and `y`, §6.4 and Annex A; any curve of [`WeightingCurve`] may be named, **Wf** for
//! motion sickness, §9) and a multiplying factor `k` (under [`Purpose::Health`], seated, `k = 1.4`
//! for `x`, `y` and 1 for `z`, §7.2; under [`Purpose::Comfort`] 1 for all, §8.2). From the
//! weighted acceleration `a_w(t)` over the evaluated samples (`t ≥ settle`, duration `T = N/fs`,
//! `Δt = 1/fs`):
//! - `a_w = [(1/T) ∫ a_w² dt]^½`, the weighted RMS of the basic method, §6.1;
//! - MTVV, the largest value of the running RMS of §6.3.1,
//!   `a_w(t0) = [(1/τ) ∫_{t0−τ}^{t0} a_w² dt]^½` with **linear (rectangular) integration** (the
//!   standard's eq. (2); its exponential form is not used), `τ = 1 s`: [`crate::RunningRms`], the
//!   code of `ride simulate`; only whole windows count;
//! - VDV `= (∫ a_w⁴ dt)^¼`, §6.3.2, m/s^1.75;
//! - peak `max|a_w|` and crest factor `peak/a_w`, §6.2;
//! - `mtvv_ratio = MTVV/a_w` and `vdv_ratio = VDV/(a_w·T^¼)`, §6.3.3. The **basic method** (the
//!   RMS) is taken as insufficient when the crest factor exceeds 9 (§6.2.1), the MTVV ratio 1.5 or
//!   the VDV ratio 1.75 (§6.3.3); each reason is listed ([`Insufficiency`]);
//! - for Wf, the motion sickness dose value `MSDV = (∫ a_w² dt)^½ = a_w·T^½`, §9, m/s^1.5.
//!
//! Ratios are 0 where `a_w = 0`.
//!
//! ## Two weighting methods ([`WeightingMethod`])
//! - `filter`: the exact FOH discretisation of the weighting ([`crate::WeightingFilter`], one per
//!   curve, every channel stepped by one [`crate::MixedFilterBank`]), causal, streaming. A sampled
//!   sine of frequency `f` comes out scaled by `|H_d(f)| ≈ |W(f)|·sinc²(f/fs)` (the hold joins
//!   samples by straight lines): 0.99967 at 10 Hz and 0.967 at 100 Hz for 1 kHz. When `fs ≤ 2·f2`
//!   (200 Hz for every curve but Wf) the
//!   evaluation carries [`TimeWarning::WeightingAboveNyquist`]. The remedy of the simulation,
//!   oversampling, does not apply to a recording: running the FOH filter at `K·fs` on the
//!   recording joined by straight lines is the same filter on the same input, exactly (FOH is exact
//!   for a piecewise-linear input); a band-limited interpolation would be needed. The remedy here
//!   is the `fft` method.
//! - `fft`: [`crate::weight_fft`] with [`Extension::ZeroPadded`] on the stored record: the exact
//!   `W(j2πf)` at every bin up to Nyquist, no hold (the record is taken as band-limited, as an
//!   anti-aliased measurement is). It stores the record: at most [`MAX_STORED_SAMPLES`] values
//!   (channels × samples). Not causal at the record's end.
//!
//! On a steady sine the two agree to `|H_d(f)|/|W(f)|`, i.e. to `sinc²(f/fs)` (tests).
//!
//! ## Several axes and the daily exposure
//! Two ways to combine channels, both reported ([`Exposure`], [`ExposureBasis`]):
//! - [`ExposureBasis::VectorSum`]: the vibration total value of ISO 2631-1 §6.5,
//!   `a_v = (Σ (k·a_w)²)^½`, over the named channels (default all), and for the dose the
//!   fourth-power sum `VDV_v = (Σ (k·VDV)⁴)^¼`. ISO 2631-1 combines doses this way for successive
//!   periods of exposure (§6.3.2: the fourth root of the sum of the fourth powers of the periods'
//!   VDVs); it gives no rule for combining the VDVs of axes, and asks health assessments to use the
//!   highest axis unless axes are comparable (§7.2). ride combines axes with the same fourth-power
//!   sum, as BS 6841:1987 does for its total VDV.
//! - [`ExposureBasis::HighestAxis`]: the daily exposure of Directive 2002/44/EC (Annex, part B,
//!   point 1): the highest of the `k·a_w` for A(8), the highest of the `k·VDV` for the VDV, i.e. of
//!   `1.4a_wx, 1.4a_wy, a_wz` seated.
//!
//! Neither is below the highest axis, so the vector sum errs on the safe side. With `T_exp` the
//! daily exposure (given hours, or the evaluated duration `T`): `A(8) = a·√(T_exp / 8 h)`
//! (Directive, Annex B.1) and `VDV_exp = VDV·(T_exp/T)^¼` (the fourth-power sum of §6.3.2 over
//! `T_exp/T` repetitions of the measured period). The Directive's values (Article 3(2)): exposure
//! action value 0.5 m/s² (A(8)) or 9.1 m/s^1.75 (VDV), exposure limit value 1.15 m/s² or
//! 21 m/s^1.75 ([`EAV_A8_M_S2`] …); "exceeds" means strictly above. The daily exposure at which a
//! value would be reached ([`LimitCheck`]): `8 h·(value/a)²` for A(8), `T·(value/VDV)⁴` for the VDV.
//!
//! ## SEAT from a measured pair (ISO 10326-1)
//! With a [`SeatPair`], `SEAT% = 100·a_w,surface / a_w,base`, each channel with its own weighting
//! (Wk for `z` channels by default), and the floor-to-seat transmissibility of the **unweighted**
//! pair by Welch ([`crate::CrossWelch`]: Hann, 50 % overlap, segments of `L` samples, default
//! `2·round(2 s·fs)` ≈ 4 s): `H1 = G_xy/G_xx` (base `x`, surface `y`), its phase in degrees and
//! the coherence `|G_xy|²/(G_xx G_yy)`, one-sided, at `f_k = k·fs/L`. One segment gives a coherence
//! of 1 everywhere (meaningless): use records of many segments.
use std::fmt;
use std::io::Read;
use std::str::FromStr;

use ride_iso::{Weighting, WeightingCurve};
use ride_model::Roles;

use crate::recording::{RecordingError, RecordingInfo, RecordingReader};
use crate::weighting::{
    weight_fft, Extension, MixedFilterBank, TimeWarning, WeightedMetrics, WeightingFilter,
    MTVV_INTEGRATION_TIME_S,
};
use crate::welch::{CrossWelch, Transmissibility, WelchError};
use crate::{Hold, TimeError};

/// Most values (channels × samples) the `fft` method stores (256 MiB of `f64`; an hour of four
/// channels at 1 kHz is 14.4 M).
pub const MAX_STORED_SAMPLES: usize = 1 << 25;

/// Crest factor above which the basic method may not suffice (ISO 2631-1 §6.2.1).
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// `MTVV/a_w` above which the additional methods apply (ISO 2631-1 §6.3.3).
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// `VDV/(a_w T^¼)` above which the additional methods apply (ISO 2631-1 §6.3.3).
pub const VDV_RATIO_LIMIT: f64 = 1.75;

/// Daily exposure action value for A(8), m/s² (Directive 2002/44/EC Article 3(2)(b)).
pub const EAV_A8_M_S2: f64 = 0.5;
/// Daily exposure limit value for A(8), m/s² (Directive 2002/44/EC Article 3(2)(a)).
pub const ELV_A8_M_S2: f64 = 1.15;
/// Exposure action value for the VDV, m/s^1.75 (Directive 2002/44/EC Article 3(2)(b)).
pub const EAV_VDV_M_S1_75: f64 = 9.1;
/// Exposure limit value for the VDV, m/s^1.75 (Directive 2002/44/EC Article 3(2)(a)).
pub const ELV_VDV_M_S1_75: f64 = 21.0;
/// The reference duration of A(8), s (8 h).
pub const A8_REFERENCE_S: f64 = 8.0 * 3600.0;
/// Default Welch segment of the seat transmissibility, s (0.25 Hz resolution).
pub const DEFAULT_SEGMENT_S: f64 = 4.0;

/// A measurement axis (ISO 2631-1 Figure 1: `x` back-to-chest, `y` right-to-left, `z` vertical).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Fore-and-aft.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
}

impl Axis {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }

    /// The default weighting: Wk for `z`, Wd for `x` and `y` (ISO 2631-1 §6.4, seat surface).
    pub fn default_weighting(self) -> WeightingCurve {
        match self {
            Axis::Z => WeightingCurve::Wk,
            Axis::X | Axis::Y => WeightingCurve::Wd,
        }
    }

    /// The default multiplying factor `k`: 1.4 for `x`, `y` and 1 for `z` under health (seated,
    /// ISO 2631-1 §7.2), 1 under comfort (§8.2, seat surface).
    pub fn default_k(self, purpose: Purpose) -> f64 {
        match (purpose, self) {
            (Purpose::Health, Axis::X | Axis::Y) => 1.4,
            _ => 1.0,
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not one of the allowed values.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownName {
    /// What was named (`axis`, `purpose`, `weighting method`).
    pub what: &'static str,
    /// The text.
    pub found: String,
    /// The allowed names.
    pub allowed: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {:?} is unknown; allowed: {}",
            self.what,
            self.found,
            self.allowed.join(", ")
        )
    }
}

impl std::error::Error for UnknownName {}

fn parse_name<T: Copy>(
    s: &str,
    what: &'static str,
    allowed: &'static [&'static str],
    values: &[T],
) -> Result<T, UnknownName> {
    let low = s.trim().to_ascii_lowercase();
    allowed
        .iter()
        .position(|a| *a == low)
        .map(|i| values[i])
        .ok_or_else(|| UnknownName {
            what,
            found: s.to_string(),
            allowed,
        })
}

impl FromStr for Axis {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_name(s, "axis", &["x", "y", "z"], &[Axis::X, Axis::Y, Axis::Z])
    }
}

/// What the evaluation is for: it sets the default multiplying factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Purpose {
    /// Health (ISO 2631-1 §7, Annex B): `k = 1.4` for `x`, `y`.
    #[default]
    Health,
    /// Comfort (ISO 2631-1 §8, Annex C): `k = 1` for all.
    Comfort,
}

impl Purpose {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Purpose::Health => "health",
            Purpose::Comfort => "comfort",
        }
    }
}

impl FromStr for Purpose {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_name(
            s,
            "purpose",
            &["health", "comfort"],
            &[Purpose::Health, Purpose::Comfort],
        )
    }
}

/// How the weighting is applied (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WeightingMethod {
    /// The exact FOH time-domain filter, streaming.
    #[default]
    Filter,
    /// `W(j2πf)` on the FFT of the stored, zero-padded record.
    Fft,
}

impl WeightingMethod {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            WeightingMethod::Filter => "filter",
            WeightingMethod::Fft => "fft",
        }
    }
}

impl FromStr for WeightingMethod {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_name(
            s,
            "weighting method",
            &["filter", "fft"],
            &[WeightingMethod::Filter, WeightingMethod::Fft],
        )
    }
}

/// One channel to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    /// The channel's name (a recording's column without the unit suffix).
    pub name: String,
    /// Its axis.
    pub axis: Axis,
    /// The weighting; `None` for the axis's default ([`Axis::default_weighting`]).
    pub weighting: Option<WeightingCurve>,
    /// The multiplying factor; `None` for the default ([`Axis::default_k`]).
    pub k: Option<f64>,
}

impl ChannelSpec {
    /// A channel with the defaults of its axis.
    pub fn new(name: &str, axis: Axis) -> Self {
        ChannelSpec {
            name: name.to_string(),
            axis,
            weighting: None,
            k: None,
        }
    }
}

/// A measured seat pair for SEAT% and the transmissibility.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatPair {
    /// The seat-surface channel (the output).
    pub surface: String,
    /// The seat-base (floor) channel (the input).
    pub base: String,
    /// The Welch segment `L`, samples (even, ≥ 4); `None` for `2·round(2 s·fs)`.
    pub segment_samples: Option<usize>,
}

/// What to evaluate and how.
#[derive(Debug, Clone, PartialEq)]
pub struct EvaluationConfig {
    /// The channels, in the order of the rows handed to [`Evaluator::push`].
    pub channels: Vec<ChannelSpec>,
    /// Health or comfort (default multiplying factors).
    pub purpose: Purpose,
    /// Filter or FFT weighting.
    pub method: WeightingMethod,
    /// Samples before this time (from the first sample, s) are weighted but not evaluated.
    pub settle_s: f64,
    /// The channels of the vector sum; `None` for all.
    pub vector_sum: Option<Vec<String>>,
    /// The daily exposure, hours; `None` for the evaluated duration.
    pub exposure_hours: Option<f64>,
    /// A seat pair, for SEAT% and the transmissibility.
    pub seat: Option<SeatPair>,
}

impl EvaluationConfig {
    /// Health, the filter method, no settle, every channel in the vector sum, the recording's
    /// duration as the exposure, no seat pair.
    pub fn new(channels: Vec<ChannelSpec>) -> Self {
        EvaluationConfig {
            channels,
            purpose: Purpose::Health,
            method: WeightingMethod::Filter,
            settle_s: 0.0,
            vector_sum: None,
            exposure_hours: None,
            seat: None,
        }
    }
}

/// Why an evaluation could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum EvaluateError {
    /// The recording (with its place).
    Recording(RecordingError),
    /// No channel to evaluate.
    NoChannel,
    /// A vector sum over an empty list of channels.
    EmptyVectorSum,
    /// A name that the recording (or the configuration) does not have.
    UnknownChannel {
        /// What named it (`channel`, `vector sum`, `seat surface`, `seat base`).
        context: &'static str,
        /// The name.
        name: String,
        /// The names there are.
        known: Vec<String>,
    },
    /// A channel named twice in the configuration.
    DuplicateChannel {
        /// The name.
        name: String,
    },
    /// The seat surface and base are one channel.
    SeatPairSameChannel {
        /// The name.
        name: String,
    },
    /// A multiplying factor that is not finite and > 0.
    Multiplier {
        /// The channel.
        channel: String,
        /// The factor.
        k: f64,
    },
    /// A sampling rate that is not finite and > 0, Hz.
    SamplingRate {
        /// The rate, Hz.
        fs_hz: f64,
    },
    /// A settle time that is not finite and ≥ 0, s.
    Settle {
        /// The time, s.
        settle_s: f64,
    },
    /// An exposure duration that is not finite and > 0, h.
    ExposureHours {
        /// The duration, h.
        hours: f64,
    },
    /// A Welch segment that is not even and ≥ 4.
    SegmentLength {
        /// The segment, samples.
        segment_samples: usize,
    },
    /// Fewer evaluated samples than one Welch segment.
    SegmentTooLong {
        /// The segment, samples.
        segment_samples: usize,
        /// The evaluated samples.
        samples: usize,
    },
    /// Fewer evaluated samples than one MTVV window.
    TooFewSamples {
        /// Evaluated samples (after the settle time).
        found: usize,
        /// Samples needed.
        needed: usize,
    },
    /// The `fft` method would store more than [`MAX_STORED_SAMPLES`] values.
    TooLarge {
        /// The limit, values.
        max_values: usize,
        /// The channels.
        channels: usize,
    },
    /// A weighting could not be discretised at the rate.
    Discretisation(TimeError),
}

impl fmt::Display for EvaluateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvaluateError::Recording(e) => write!(f, "{e}"),
            EvaluateError::NoChannel => write!(f, "no channel to evaluate"),
            EvaluateError::EmptyVectorSum => write!(
                f,
                "the vector sum names no channel; name at least one (or none for all)"
            ),
            EvaluateError::UnknownChannel {
                context,
                name,
                known,
            } => write!(
                f,
                "{context}: channel {name:?} is unknown; known: {}",
                known.join(", ")
            ),
            EvaluateError::DuplicateChannel { name } => {
                write!(f, "channel {name:?} is named twice")
            }
            EvaluateError::SeatPairSameChannel { name } => write!(
                f,
                "seat pair: surface and base are both {name:?}; they must be two channels"
            ),
            EvaluateError::Multiplier { channel, k } => write!(
                f,
                "channel {channel:?}: multiplying factor {k} must be finite and > 0"
            ),
            EvaluateError::SamplingRate { fs_hz } => {
                write!(f, "sampling rate {fs_hz} Hz: must be finite and > 0")
            }
            EvaluateError::Settle { settle_s } => {
                write!(f, "settle time {settle_s} s: must be finite and >= 0")
            }
            EvaluateError::ExposureHours { hours } => {
                write!(f, "exposure {hours} h: must be finite and > 0")
            }
            EvaluateError::SegmentLength { segment_samples } => write!(
                f,
                "Welch segment {segment_samples} samples: must be even and >= 4"
            ),
            EvaluateError::SegmentTooLong {
                segment_samples,
                samples,
            } => write!(
                f,
                "Welch segment {segment_samples} samples is longer than the {samples} evaluated samples; \
                 give a shorter segment"
            ),
            EvaluateError::TooFewSamples { found, needed } => write!(
                f,
                "{found} evaluated sample(s); the evaluation needs at least {needed} (one 1 s MTVV window)"
            ),
            EvaluateError::TooLarge {
                max_values,
                channels,
            } => write!(
                f,
                "the fft method stores the record: more than {max_values} values over {channels} channel(s) \
                 ({} samples each); use the filter method, which streams",
                max_values / (*channels).max(1)
            ),
            EvaluateError::Discretisation(e) => write!(f, "weighting: {e}"),
        }
    }
}

impl std::error::Error for EvaluateError {}

impl From<RecordingError> for EvaluateError {
    fn from(e: RecordingError) -> Self {
        EvaluateError::Recording(e)
    }
}

/// Why the basic (RMS) method may not suffice (ISO 2631-1 §6.2.1, §6.3.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Insufficiency {
    /// Crest factor above [`CREST_FACTOR_LIMIT`].
    CrestFactor {
        /// The crest factor.
        value: f64,
    },
    /// `MTVV/a_w` above [`MTVV_RATIO_LIMIT`].
    MtvvRatio {
        /// The ratio.
        value: f64,
    },
    /// `VDV/(a_w T^¼)` above [`VDV_RATIO_LIMIT`].
    VdvRatio {
        /// The ratio.
        value: f64,
    },
}

impl fmt::Display for Insufficiency {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Insufficiency::CrestFactor { value } => {
                write!(f, "crest factor {value:.3} > {CREST_FACTOR_LIMIT}")
            }
            Insufficiency::MtvvRatio { value } => {
                write!(f, "MTVV/a_w {value:.3} > {MTVV_RATIO_LIMIT}")
            }
            Insufficiency::VdvRatio { value } => {
                write!(f, "VDV/(a_w T^1/4) {value:.3} > {VDV_RATIO_LIMIT}")
            }
        }
    }
}

/// The ISO 2631-1 evaluation of one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelEvaluation {
    /// The channel's name.
    pub name: String,
    /// Its axis.
    pub axis: Axis,
    /// The weighting applied.
    pub weighting: WeightingCurve,
    /// The multiplying factor `k`.
    pub k: f64,
    /// Weighted RMS `a_w`, m/s² (without `k`).
    pub a_w_m_s2: f64,
    /// `VDV = (∫ a_w⁴ dt)^¼`, m/s^1.75 (without `k`).
    pub vdv_m_s1_75: f64,
    /// MTVV, the largest 1 s running RMS (linear window), m/s².
    pub mtvv_m_s2: f64,
    /// `max |a_w|`, m/s².
    pub peak_m_s2: f64,
    /// `peak / a_w`.
    pub crest_factor: f64,
    /// `MTVV / a_w`.
    pub mtvv_ratio: f64,
    /// `VDV / (a_w T^¼)`.
    pub vdv_ratio: f64,
    /// Whether the basic method suffices (no [`ChannelEvaluation::insufficiency`]).
    pub basic_method_sufficient: bool,
    /// Why it does not.
    pub insufficiency: Vec<Insufficiency>,
    /// For Wf: the motion sickness dose value `(∫ a_w² dt)^½`, m/s^1.5.
    pub msdv_m_s1_5: Option<f64>,
}

impl ChannelEvaluation {
    /// The channel's part in an exposure.
    pub fn dose(&self) -> Dose {
        Dose {
            k: self.k,
            a_w_m_s2: self.a_w_m_s2,
            vdv_m_s1_75: self.vdv_m_s1_75,
        }
    }
}

/// One channel's part in an [`Exposure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dose {
    /// Multiplying factor.
    pub k: f64,
    /// Weighted RMS, m/s².
    pub a_w_m_s2: f64,
    /// VDV over the measurement, m/s^1.75.
    pub vdv_m_s1_75: f64,
}

/// How channels combine into an exposure (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExposureBasis {
    /// `a_v = (Σ (k a_w)²)^½` (ISO 2631-1 §6.5), `VDV = (Σ (k VDV)⁴)^¼` (§6.3.2's sum of doses).
    VectorSum,
    /// The highest `k a_w` and the highest `k VDV` (Directive 2002/44/EC, Annex B.1).
    HighestAxis,
}

/// A daily value against the Directive's action and limit values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCheck {
    /// Above the exposure action value.
    pub exceeds_eav: bool,
    /// Above the exposure limit value.
    pub exceeds_elv: bool,
    /// The daily exposure at which the action value is reached, h (`None`: never, no vibration).
    pub hours_to_eav: Option<f64>,
    /// The daily exposure at which the limit value is reached, h (`None`: never).
    pub hours_to_elv: Option<f64>,
}

/// The daily exposure of a set of channels.
#[derive(Debug, Clone, PartialEq)]
pub struct Exposure {
    /// How the channels were combined.
    pub basis: ExposureBasis,
    /// The channels combined.
    pub channels: Vec<String>,
    /// `a_v` (vector sum) or the highest `k a_w`, m/s², over the measurement.
    pub a_m_s2: f64,
    /// The combined VDV over the measurement, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// The measured duration `T`, s.
    pub measured_s: f64,
    /// The daily exposure `T_exp`, s.
    pub exposure_s: f64,
    /// `A(8) = a·√(T_exp/8 h)`, m/s².
    pub a8_m_s2: f64,
    /// `VDV·(T_exp/T)^¼`, m/s^1.75.
    pub vdv_exposure_m_s1_75: f64,
    /// A(8) against 0.5 and 1.15 m/s².
    pub a8: LimitCheck,
    /// The exposure VDV against 9.1 and 21 m/s^1.75.
    pub vdv: LimitCheck,
}

impl Exposure {
    /// Combines `doses` (named `channels`) measured over `measured_s` into a daily exposure of
    /// `exposure_s`.
    ///
    /// # Panics
    /// If `channels` and `doses` differ in length.
    pub fn new(
        basis: ExposureBasis,
        channels: Vec<String>,
        doses: &[Dose],
        measured_s: f64,
        exposure_s: f64,
    ) -> Exposure {
        assert_eq!(channels.len(), doses.len(), "one name per dose");
        let (a, vdv) = match basis {
            ExposureBasis::VectorSum => (
                doses
                    .iter()
                    .map(|d| (d.k * d.a_w_m_s2).powi(2))
                    .sum::<f64>()
                    .sqrt(),
                doses
                    .iter()
                    .map(|d| (d.k * d.vdv_m_s1_75).powi(4))
                    .sum::<f64>()
                    .powf(0.25),
            ),
            ExposureBasis::HighestAxis => (
                doses.iter().map(|d| d.k * d.a_w_m_s2).fold(0.0, f64::max),
                doses
                    .iter()
                    .map(|d| d.k * d.vdv_m_s1_75)
                    .fold(0.0, f64::max),
            ),
        };
        let a8 = a * (exposure_s / A8_REFERENCE_S).sqrt();
        let vdv_exposure = vdv * (exposure_s / measured_s).powf(0.25);
        let hours = |t: f64| (t.is_finite()).then_some(t / 3600.0);
        let a8_hours = |value: f64| {
            if a > 0.0 {
                hours(A8_REFERENCE_S * (value / a).powi(2))
            } else {
                None
            }
        };
        let vdv_hours = |value: f64| {
            if vdv > 0.0 {
                hours(measured_s * (value / vdv).powi(4))
            } else {
                None
            }
        };
        Exposure {
            basis,
            channels,
            a_m_s2: a,
            vdv_m_s1_75: vdv,
            measured_s,
            exposure_s,
            a8_m_s2: a8,
            vdv_exposure_m_s1_75: vdv_exposure,
            a8: LimitCheck {
                exceeds_eav: a8 > EAV_A8_M_S2,
                exceeds_elv: a8 > ELV_A8_M_S2,
                hours_to_eav: a8_hours(EAV_A8_M_S2),
                hours_to_elv: a8_hours(ELV_A8_M_S2),
            },
            vdv: LimitCheck {
                exceeds_eav: vdv_exposure > EAV_VDV_M_S1_75,
                exceeds_elv: vdv_exposure > ELV_VDV_M_S1_75,
                hours_to_eav: vdv_hours(EAV_VDV_M_S1_75),
                hours_to_elv: vdv_hours(ELV_VDV_M_S1_75),
            },
        }
    }
}

/// SEAT% and the transmissibility of a measured seat pair.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatEvaluation {
    /// The seat-surface channel.
    pub surface: String,
    /// The seat-base channel.
    pub base: String,
    /// `100·a_w,surface / a_w,base` (`None` when the base does not move).
    pub seat_percent: Option<f64>,
    /// H1 and coherence of the unweighted pair (base → surface).
    pub transmissibility: Transmissibility,
}

/// The evaluation of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// Evaluated samples (after the settle time).
    pub samples: usize,
    /// Evaluated duration `T = samples/fs`, s.
    pub duration_s: f64,
    /// The purpose.
    pub purpose: Purpose,
    /// The weighting method.
    pub method: WeightingMethod,
    /// Per channel, in the configuration's order.
    pub channels: Vec<ChannelEvaluation>,
    /// The vector sum and its daily exposure.
    pub vector_sum: Exposure,
    /// The highest axis (the Directive's A(8) and VDV) and its daily exposure.
    pub highest_axis: Exposure,
    /// SEAT of the seat pair, if one was named.
    pub seat: Option<SeatEvaluation>,
    /// Warnings of the weighting filters.
    pub warnings: Vec<TimeWarning>,
    /// What the reader found (by [`evaluate_recording`]).
    pub recording: Option<RecordingInfo>,
}

/// The resolved configuration of one channel.
#[derive(Debug, Clone)]
struct Resolved {
    name: String,
    axis: Axis,
    weighting: WeightingCurve,
    k: f64,
}

#[derive(Debug, Clone)]
enum Weigher {
    /// One filter per channel in one bank (four channels per block step, whatever their curves).
    Filter(MixedFilterBank),
    Fft(Vec<Vec<f64>>),
}

/// The streaming evaluator (plan once, push every row, finish).
#[derive(Debug)]
pub struct Evaluator {
    fs_hz: f64,
    channels: Vec<Resolved>,
    purpose: Purpose,
    method: WeightingMethod,
    start: usize,
    index: usize,
    weigher: Weigher,
    weighted: Vec<f64>,
    metrics: WeightedMetrics,
    roles: Roles,
    vector_sum: Vec<usize>,
    exposure_hours: Option<f64>,
    seat: Option<(usize, usize, CrossWelch)>,
    warnings: Vec<TimeWarning>,
}

impl Evaluator {
    /// Plans the evaluation of `config` at `fs_hz`: resolves the defaults, discretises one filter
    /// per curve (filter method) and sets up the accumulators.
    ///
    /// # Errors
    /// A bad rate, settle time, exposure, multiplying factor or segment; unknown or duplicate names.
    pub fn new(fs_hz: f64, config: &EvaluationConfig) -> Result<Self, EvaluateError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(EvaluateError::SamplingRate { fs_hz });
        }
        if !(config.settle_s.is_finite() && config.settle_s >= 0.0) {
            return Err(EvaluateError::Settle {
                settle_s: config.settle_s,
            });
        }
        if let Some(hours) = config.exposure_hours {
            if !(hours.is_finite() && hours > 0.0) {
                return Err(EvaluateError::ExposureHours { hours });
            }
        }
        if config.channels.is_empty() {
            return Err(EvaluateError::NoChannel);
        }
        let mut channels: Vec<Resolved> = Vec::with_capacity(config.channels.len());
        for spec in &config.channels {
            if channels.iter().any(|c| c.name == spec.name) {
                return Err(EvaluateError::DuplicateChannel {
                    name: spec.name.clone(),
                });
            }
            let k = spec.k.unwrap_or(spec.axis.default_k(config.purpose));
            if !(k.is_finite() && k > 0.0) {
                return Err(EvaluateError::Multiplier {
                    channel: spec.name.clone(),
                    k,
                });
            }
            channels.push(Resolved {
                name: spec.name.clone(),
                axis: spec.axis,
                weighting: spec
                    .weighting
                    .unwrap_or_else(|| spec.axis.default_weighting()),
                k,
            });
        }
        let names: Vec<String> = channels.iter().map(|c| c.name.clone()).collect();
        let find = |context: &'static str, name: &str| {
            names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| EvaluateError::UnknownChannel {
                    context,
                    name: name.to_string(),
                    known: names.clone(),
                })
        };
        let vector_sum = match &config.vector_sum {
            None => (0..channels.len()).collect(),
            Some(list) => {
                if list.is_empty() {
                    return Err(EvaluateError::EmptyVectorSum);
                }
                let mut v = Vec::with_capacity(list.len());
                for name in list {
                    let i = find("vector sum", name)?;
                    if v.contains(&i) {
                        return Err(EvaluateError::DuplicateChannel { name: name.clone() });
                    }
                    v.push(i);
                }
                v
            }
        };
        let mut roles = Roles::default();
        let seat = match &config.seat {
            None => None,
            Some(pair) => {
                let surface = find("seat surface", &pair.surface)?;
                let base = find("seat base", &pair.base)?;
                if surface == base {
                    return Err(EvaluateError::SeatPairSameChannel {
                        name: pair.surface.clone(),
                    });
                }
                let segment = pair
                    .segment_samples
                    .unwrap_or(2 * ((0.5 * DEFAULT_SEGMENT_S * fs_hz).round() as usize).max(2));
                let welch = CrossWelch::new(fs_hz, segment).map_err(|e| match e {
                    WelchError::SegmentLength(l) => {
                        EvaluateError::SegmentLength { segment_samples: l }
                    }
                    WelchError::SamplingRate(fs_hz) => EvaluateError::SamplingRate { fs_hz },
                })?;
                roles.seat_surface = Some(surface);
                roles.seat_base = Some(base);
                Some((surface, base, welch))
            }
        };
        let mut warnings = Vec::new();
        let weigher = match config.method {
            WeightingMethod::Filter => {
                // One discretisation per curve, one warning per curve.
                let mut plans: Vec<WeightingFilter> = Vec::new();
                for c in &channels {
                    if !plans.iter().any(|f| f.curve() == c.weighting) {
                        let filter = WeightingFilter::new(c.weighting, fs_hz, Hold::Foh)
                            .map_err(EvaluateError::Discretisation)?;
                        warnings.extend_from_slice(filter.warnings());
                        plans.push(filter);
                    }
                }
                let per_channel: Vec<&WeightingFilter> = channels
                    .iter()
                    .map(|c| {
                        plans
                            .iter()
                            .find(|f| f.curve() == c.weighting)
                            .expect("planned above")
                    })
                    .collect();
                Weigher::Filter(MixedFilterBank::new(&per_channel))
            }
            WeightingMethod::Fft => Weigher::Fft(vec![Vec::new(); channels.len()]),
        };
        let start = (config.settle_s * fs_hz).round() as usize;
        let metrics = WeightedMetrics::new(channels.len(), start, fs_hz)
            .map_err(EvaluateError::Discretisation)?;
        Ok(Evaluator {
            fs_hz,
            weighted: vec![0.0; channels.len()],
            channels,
            purpose: config.purpose,
            method: config.method,
            start,
            index: 0,
            weigher,
            metrics,
            roles,
            vector_sum,
            exposure_hours: config.exposure_hours,
            seat,
            warnings,
        })
    }

    /// The sampling rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The channel names, in the order of a row.
    pub fn channel_names(&self) -> Vec<&str> {
        self.channels.iter().map(|c| c.name.as_str()).collect()
    }

    /// Warnings of the weighting filters (the Nyquist warning when `fs ≤ 2·f2`).
    pub fn warnings(&self) -> &[TimeWarning] {
        &self.warnings
    }

    /// Rows pushed so far (the settle time included).
    pub fn rows(&self) -> usize {
        self.index
    }

    /// Adds one sample of every channel, m/s², in the configuration's order.
    ///
    /// # Errors
    /// [`EvaluateError::TooLarge`] when the `fft` method would store more than
    /// [`MAX_STORED_SAMPLES`] values.
    ///
    /// # Panics
    /// If `row_m_s2` does not have one value per channel (a programming error).
    #[inline]
    pub fn push(&mut self, row_m_s2: &[f64]) -> Result<(), EvaluateError> {
        let n = self.channels.len();
        assert_eq!(row_m_s2.len(), n, "one value per channel");
        match &mut self.weigher {
            Weigher::Filter(bank) => {
                bank.process(row_m_s2, &mut self.weighted);
                self.metrics.observe(self.index, &self.weighted);
            }
            Weigher::Fft(stored) => {
                if (self.index + 1) * n > MAX_STORED_SAMPLES {
                    return Err(EvaluateError::TooLarge {
                        max_values: MAX_STORED_SAMPLES,
                        channels: n,
                    });
                }
                for (s, &x) in stored.iter_mut().zip(row_m_s2) {
                    s.push(x);
                }
            }
        }
        if self.index >= self.start {
            if let Some((surface, base, welch)) = &mut self.seat {
                welch.push(row_m_s2[*base], row_m_s2[*surface]);
            }
        }
        self.index += 1;
        Ok(())
    }

    /// The evaluation of every row pushed.
    ///
    /// # Errors
    /// [`EvaluateError::TooFewSamples`] with fewer evaluated samples than one 1 s window;
    /// [`EvaluateError::SegmentTooLong`] with fewer than one Welch segment.
    pub fn finish(mut self) -> Result<Evaluation, EvaluateError> {
        let found = self.index.saturating_sub(self.start);
        let needed = ((MTVV_INTEGRATION_TIME_S * self.fs_hz).round() as usize).max(1);
        if found < needed {
            return Err(EvaluateError::TooFewSamples { found, needed });
        }
        if let Some((_, _, welch)) = &self.seat {
            if welch.segments() == 0 {
                return Err(EvaluateError::SegmentTooLong {
                    segment_samples: welch.segment_samples(),
                    samples: found,
                });
            }
        }
        if let Weigher::Fft(stored) = &mut self.weigher {
            let stored = std::mem::take(stored);
            let weighted: Vec<Vec<f64>> = stored
                .into_iter()
                .zip(&self.channels)
                .map(|(series, c)| {
                    weight_fft(
                        &series,
                        self.fs_hz,
                        &Weighting::new(c.weighting),
                        Extension::ZeroPadded,
                    )
                    .map_err(EvaluateError::Discretisation)
                })
                .collect::<Result<_, _>>()?;
            let mut row = vec![0.0; self.channels.len()];
            for i in 0..self.index {
                for (r, w) in row.iter_mut().zip(&weighted) {
                    *r = w[i];
                }
                self.metrics.observe(i, &row);
            }
        }
        let summary = self
            .metrics
            .summary(self.roles)
            .expect("at least one evaluated sample");
        let duration_s = found as f64 / self.fs_hz;
        let mtvv = summary
            .mtvv_m_s2
            .clone()
            .expect("at least one whole MTVV window");
        let channels: Vec<ChannelEvaluation> = self
            .channels
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let a_w = summary.rms_m_s2[i];
                let vdv = summary.vdv_m_s175[i];
                let ratio = |x: f64| if a_w > 0.0 { x / a_w } else { 0.0 };
                let crest_factor = summary.crest_factor[i];
                let mtvv_ratio = ratio(mtvv[i]);
                let vdv_ratio = ratio(vdv / duration_s.powf(0.25));
                let mut insufficiency = Vec::new();
                if crest_factor > CREST_FACTOR_LIMIT {
                    insufficiency.push(Insufficiency::CrestFactor {
                        value: crest_factor,
                    });
                }
                if mtvv_ratio > MTVV_RATIO_LIMIT {
                    insufficiency.push(Insufficiency::MtvvRatio { value: mtvv_ratio });
                }
                if vdv_ratio > VDV_RATIO_LIMIT {
                    insufficiency.push(Insufficiency::VdvRatio { value: vdv_ratio });
                }
                ChannelEvaluation {
                    name: c.name.clone(),
                    axis: c.axis,
                    weighting: c.weighting,
                    k: c.k,
                    a_w_m_s2: a_w,
                    vdv_m_s1_75: vdv,
                    mtvv_m_s2: mtvv[i],
                    peak_m_s2: summary.peak_m_s2[i],
                    crest_factor,
                    mtvv_ratio,
                    vdv_ratio,
                    basic_method_sufficient: insufficiency.is_empty(),
                    insufficiency,
                    msdv_m_s1_5: (c.weighting == WeightingCurve::Wf)
                        .then(|| a_w * duration_s.sqrt()),
                }
            })
            .collect();
        let exposure_s = self.exposure_hours.map_or(duration_s, |h| h * 3600.0);
        let names: Vec<String> = self
            .vector_sum
            .iter()
            .map(|&i| channels[i].name.clone())
            .collect();
        let doses: Vec<Dose> = self
            .vector_sum
            .iter()
            .map(|&i| channels[i].dose())
            .collect();
        let vector_sum = Exposure::new(
            ExposureBasis::VectorSum,
            names.clone(),
            &doses,
            duration_s,
            exposure_s,
        );
        let highest_axis = Exposure::new(
            ExposureBasis::HighestAxis,
            names,
            &doses,
            duration_s,
            exposure_s,
        );
        let seat = self.seat.map(|(surface, base, welch)| SeatEvaluation {
            surface: channels[surface].name.clone(),
            base: channels[base].name.clone(),
            seat_percent: summary.seat_percent,
            transmissibility: welch.finish().transmissibility(),
        });
        Ok(Evaluation {
            fs_hz: self.fs_hz,
            samples: found,
            duration_s,
            purpose: self.purpose,
            method: self.method,
            channels,
            vector_sum,
            highest_axis,
            seat,
            warnings: self.warnings,
            recording: None,
        })
    }
}

/// Evaluates a recording row by row: the configuration's channels are looked up by name in the
/// reader's header (channels of the file that the configuration does not name are read and
/// checked, not evaluated).
///
/// # Errors
/// The reader's errors (with line and column), the configuration's, and those of
/// [`Evaluator::finish`].
pub fn evaluate_recording<R: Read>(
    mut reader: RecordingReader<R>,
    config: &EvaluationConfig,
) -> Result<Evaluation, EvaluateError> {
    let known: Vec<String> = reader.channels().iter().map(|c| c.name.clone()).collect();
    let columns: Vec<usize> = config
        .channels
        .iter()
        .map(|spec| {
            known.iter().position(|n| *n == spec.name).ok_or_else(|| {
                EvaluateError::UnknownChannel {
                    context: "channel",
                    name: spec.name.clone(),
                    known: known.clone(),
                }
            })
        })
        .collect::<Result<_, _>>()?;
    let mut evaluator = Evaluator::new(reader.fs_hz(), config)?;
    let mut row = vec![0.0; columns.len()];
    while let Some(values) = reader.next_row()? {
        for (r, &c) in row.iter_mut().zip(&columns) {
            *r = values[c];
        }
        evaluator.push(&row)?;
    }
    let info = reader.finish()?;
    let mut evaluation = evaluator.finish()?;
    evaluation.recording = Some(info);
    Ok(evaluation)
}

/// Evaluates series in memory, one per configured channel (m/s², sampled at `fs_hz`), over their
/// common length.
///
/// # Errors
/// As [`Evaluator::new`], [`Evaluator::push`] and [`Evaluator::finish`].
///
/// # Panics
/// If `series` does not have one series per configured channel.
pub fn evaluate_series(
    series: &[&[f64]],
    fs_hz: f64,
    config: &EvaluationConfig,
) -> Result<Evaluation, EvaluateError> {
    assert_eq!(
        series.len(),
        config.channels.len(),
        "one series per channel"
    );
    let mut evaluator = Evaluator::new(fs_hz, config)?;
    let n = series.iter().map(|s| s.len()).min().unwrap_or(0);
    let mut row = vec![0.0; series.len()];
    for i in 0..n {
        for (r, s) in row.iter_mut().zip(series) {
            *r = s[i];
        }
        evaluator.push(&row)?;
    }
    evaluator.finish()
}
