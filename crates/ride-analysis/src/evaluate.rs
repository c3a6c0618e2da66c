//! `evaluate`: the ISO 2631-1 evaluation of a measured recording, SEAT from a measured seat pair,
//! the daily exposure against Directive 2002/44/EC, and the seat's measured transmissibility
//! beside a model's.
//!
//! [`EvaluateConfig`] is what a user asks (the recording, its channels, the purpose, the vector
//! sum, the exposure, a seat pair, the method, a model for the comparison); [`run`] reads the
//! recording row by row (`ride_time::recording`, constant memory with the filter method) through
//! `ride_time::evaluate`'s [`Evaluator`](ride_time::Evaluator) into an [`EvaluateReport`], whose
//! JSON is what `ride evaluate --format json` prints and whose [`EvaluateReport::table`] is its
//! table; [`EvaluateReport::transmissibility`] hands out the rows of `--transmissibility-out`.
//! The numerics are ride-time's; this module chooses the defaults, checks the request against the
//! recording's header, names every refusal by its config key and shapes the report.
//!
//! ## Defaults
//! - `channels` empty: every acceleration column of the recording, axis `z` (Wk, `k = 1`).
//!   A channel of the seat pair that `channels` does not name is evaluated with the defaults of
//!   axis `z`.
//! - `vector_sum` absent: every evaluated channel **except the seat pair's base**. ISO 2631-1
//!   §6.5 combines the axes of one point of entry into the body (the seat surface, the backrest,
//!   the feet); the seat base is the seat's input (ISO 10326-1), the floor under the cushion, and
//!   the seat surface channel already carries its vibration as the body feels it. Summing both
//!   would count the same vertical vibration twice (`√(a_seat² + a_floor²)`). A user who wants the
//!   floor in the sum names it.
//! - `exposure_hours` absent: the evaluated duration.
//!
//! ## Two exposure bases
//! The issue's `exposure` is the **vector sum**'s (`A(8) = a_v·√(T_exp/8 h)`, its definition);
//! `exposure_highest_axis` adds Directive 2002/44/EC's own basis (Annex B.1: the highest of
//! `1.4·a_wx, 1.4·a_wy, a_wz`), which is what the Directive's limit values are stated against. The
//! vector sum is never below it, so the basis errs on the safe side; both are reported so
//! that a reader comparing with the Directive sees its number too. `exceeds_eav` (`_elv`) is true
//! when A(8) **or** the exposure VDV exceeds its action (limit) value, and `hours_to_eav`
//! (`_elv`) is the shorter of the two daily exposures at which either would be reached; the
//! `a8_check` and `vdv_check` objects hold each on its own.
//!
//! ## Comfort
//! ISO 2631-1 Annex C grades the vibration total value of §8.2, whose multiplying factors are 1
//! for every axis of the seat surface; under `purpose = "health"` the vector sum uses 1.4 for `x`
//! and `y`. `comfort` therefore recombines the vector sum's channels with the comfort factors
//! (a channel's explicit `k` is kept): under `purpose = "comfort"` its `a_v_m_s2` is the vector
//! sum's.
//!
//! ## The transmissibility against a model
//! With a seat pair, the unweighted H1 `= G_xy/G_xx` (base `x`, surface `y`) and the coherence by
//! Welch (Hann, 50 % overlap, `segment` samples, default ≈ 4 s). With a model, its
//! `|H_surface/H_base|` at the same frequencies (`seat_mag`; the model's seat-surface and seat-base
//! roles, by the direct solve of ride-freq) and `rms_log_ratio`, the RMS of `ln(|H1|/seat_mag)`
//! over the rows in [`COMPARISON_BAND_HZ`] (0.5–80 Hz, ISO 2631-1's band, capped at Nyquist) where
//! both are non-zero: `0.05` means the measured curve is within about 5 % of the model's, RMS over
//! the band (`8.686 × rms_log_ratio` in dB).
use std::fmt::Write as _;
use std::path::PathBuf;

use ride_freq::{FrequencyGrid, FrequencyResponse, Method};
use ride_iso::{comfort_label, comfort_labels, WeightingCurve};
use ride_model::Model;
use ride_time::evaluate::{
    ChannelEvaluation, Dose, EvaluateError, Evaluation, EvaluationConfig, Exposure, ExposureBasis,
    LimitCheck, SeatEvaluation, SeatPair, EAV_A8_M_S2, EAV_VDV_M_S1_75, ELV_A8_M_S2,
    ELV_VDV_M_S1_75,
};
use ride_time::recording::{OtherColumn, ReadOptions, RecordingReader, Sampling};
use ride_time::{Axis, ChannelSpec, Purpose, TimeWarning, Transmissibility};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{AnalysisError, Result};
use crate::input::{require_stable, ModelSpec};
use crate::message::{Phrase, Warning};
use crate::number::show;
use crate::sampling::{sampling_rate, WeightingMethod, FS_RANGE_HZ, MAX_STORED_VALUES};

/// The band of the transmissibility comparison, Hz (ISO 2631-1's 0.5–80 Hz; capped at Nyquist).
pub const COMPARISON_BAND_HZ: (f64, f64) = (0.5, 80.0);
/// Longest Welch segment, samples (as `ride crosscheck --welch-segment`).
pub const MAX_SEGMENT_SAMPLES: usize = 1 << 20;
/// Longest daily exposure, hours.
pub const MAX_EXPOSURE_HOURS: f64 = 24.0;

/// Where the recording comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordingSource {
    /// A CSV file (read row by row, never whole).
    File(PathBuf),
    /// CSV text; `origin` names it in messages and reports.
    Csv {
        /// The CSV text.
        text: String,
        /// What to call it (a path, `<string>`).
        origin: String,
    },
}

impl RecordingSource {
    /// The name reports and messages give it (a path as given, or the origin).
    pub fn name(&self) -> String {
        match self {
            RecordingSource::File(p) => crate::sanitize(&p.display().to_string()),
            RecordingSource::Csv { origin, .. } => crate::sanitize(origin),
        }
    }
}

/// One channel to evaluate: `NAME[:AXIS[:WEIGHTING[:K]]]` on the command line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelConfig {
    /// The channel's name: its column's header without the unit suffix (`seat_z` for
    /// `seat_z_g`).
    pub name: String,
    /// The axis (default `z`).
    #[serde(with = "axis_serde", default = "default_axis")]
    pub axis: Axis,
    /// The weighting; `None` for the axis's (Wk for `z`, Wd for `x`, `y`).
    #[serde(with = "curve_serde", default)]
    pub weighting: Option<WeightingCurve>,
    /// The multiplying factor `k`; `None` for the purpose's (1.4 for `x`, `y` under health).
    #[serde(default)]
    pub k: Option<f64>,
}

fn default_axis() -> Axis {
    Axis::Z
}

const CHANNEL_FORM: &str =
    "expected NAME[:AXIS[:WEIGHTING[:K]]], e.g. seat_x:x or seat_z:z:wk:1 (AXIS x, y or z; \
     WEIGHTING wb, wc, wd, we, wf, wj or wk, empty for the axis's; K > 0)";

impl ChannelConfig {
    /// A channel with the defaults of `axis`.
    pub fn new(name: &str, axis: Axis) -> Self {
        ChannelConfig {
            name: name.to_string(),
            axis,
            weighting: None,
            k: None,
        }
    }

    /// Parses `NAME[:AXIS[:WEIGHTING[:K]]]` (an empty WEIGHTING is the axis's).
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |rule: String| AnalysisError::invalid("channels", text, rule);
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        if parts.len() > 4 || parts[0].is_empty() {
            return Err(bad(CHANNEL_FORM.to_string()));
        }
        let axis = match parts.get(1) {
            None => Axis::Z,
            Some(a) => a
                .parse::<Axis>()
                .map_err(|e| bad(format!("{e}; {CHANNEL_FORM}")))?,
        };
        let weighting = match parts.get(2) {
            None | Some(&"") => None,
            Some(w) => Some(w.parse::<WeightingCurve>().map_err(|_| {
                bad(format!(
                    "weighting {w:?} is unknown; allowed: wb, wc, wd, we, wf, wj, wk"
                ))
            })?),
        };
        let k = match parts.get(3) {
            None => None,
            Some(k) => {
                let v: f64 = k
                    .parse()
                    .map_err(|_| bad(format!("K {k:?} is not a number; {CHANNEL_FORM}")))?;
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(format!("K {k} must be a finite number > 0")));
                }
                Some(v)
            }
        };
        Ok(ChannelConfig {
            name: parts[0].to_string(),
            axis,
            weighting,
            k,
        })
    }
}

/// A measured seat pair: the seat base (floor, the input) and the seat surface (the output).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatPairConfig {
    /// The seat-base channel.
    pub base: String,
    /// The seat-surface channel.
    pub surface: String,
}

impl SeatPairConfig {
    /// Parses `BASE,SURFACE`.
    pub fn parse(text: &str) -> Result<Self> {
        match text.split(',').map(str::trim).collect::<Vec<_>>()[..] {
            [base, surface] if !base.is_empty() && !surface.is_empty() => Ok(SeatPairConfig {
                base: base.to_string(),
                surface: surface.to_string(),
            }),
            _ => Err(AnalysisError::invalid(
                "seat_pair",
                text,
                "expected BASE,SURFACE: the seat-base (floor) channel, then the seat-surface channel",
            )),
        }
    }
}

/// What `ride evaluate` computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateConfig {
    /// The recording.
    pub input: RecordingSource,
    /// The sampling rate, Hz; `None` for the recording's `time_s` column (which must then be
    /// uniform).
    #[serde(default)]
    pub fs_hz: Option<f64>,
    /// The channels; empty for every acceleration column, axis `z`.
    #[serde(default)]
    pub channels: Vec<ChannelConfig>,
    /// Health or comfort: the default multiplying factors.
    #[serde(with = "purpose_serde", default)]
    pub purpose: Purpose,
    /// The channels of the vector sum; `None` for every channel but the seat base.
    #[serde(default)]
    pub vector_sum: Option<Vec<String>>,
    /// The daily exposure, hours; `None` for the evaluated duration.
    #[serde(default)]
    pub exposure_hours: Option<f64>,
    /// A seat pair, for SEAT% and the transmissibility.
    #[serde(default)]
    pub seat_pair: Option<SeatPairConfig>,
    /// The Welch segment of the transmissibility, samples (even, ≥ 4); `None` for
    /// `2·round(2 s·fs)`.
    #[serde(default)]
    pub segment: Option<usize>,
    /// Filter (streaming) or FFT weighting.
    #[serde(default)]
    pub method: WeightingMethod,
    /// The metrics exclude the samples before this time from the first sample, s (the filters
    /// run from the first sample, at rest: their start-up transient stays out of the metrics).
    #[serde(default)]
    pub settle_s: f64,
    /// A model whose seat transmissibility is compared with the measured one.
    #[serde(default)]
    pub model: Option<ModelSpec>,
}

impl EvaluateConfig {
    /// Every channel of `input` with the defaults: health, filter, no seat pair, no model.
    pub fn new(input: RecordingSource) -> Self {
        EvaluateConfig {
            input,
            fs_hz: None,
            channels: Vec::new(),
            purpose: Purpose::Health,
            vector_sum: None,
            exposure_hours: None,
            seat_pair: None,
            segment: None,
            method: WeightingMethod::Filter,
            settle_s: 0.0,
            model: None,
        }
    }
}

macro_rules! named_serde {
    ($module:ident, $ty:ty) => {
        mod $module {
            use super::*;

            pub fn serialize<S: Serializer>(v: &$ty, s: S) -> std::result::Result<S::Ok, S::Error> {
                s.serialize_str(v.name())
            }

            pub fn deserialize<'de, D: Deserializer<'de>>(
                d: D,
            ) -> std::result::Result<$ty, D::Error> {
                String::deserialize(d)?
                    .parse::<$ty>()
                    .map_err(serde::de::Error::custom)
            }
        }
    };
}

named_serde!(axis_serde, Axis);
named_serde!(purpose_serde, Purpose);

mod curve_serde {
    use super::*;

    pub fn serialize<S: Serializer>(
        w: &Option<WeightingCurve>,
        s: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        match w {
            Some(c) => s.serialize_str(c.name()),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> std::result::Result<Option<WeightingCurve>, D::Error> {
        match Option::<String>::deserialize(d)? {
            None => Ok(None),
            Some(t) => t.parse::<WeightingCurve>().map(Some).map_err(|_| {
                serde::de::Error::custom(format!(
                    "weighting {t:?} is unknown; allowed: wb, wc, wd, we, wf, wj, wk"
                ))
            }),
        }
    }
}

/// Values keyed by channel name, in the configuration's order (a JSON object keeping it).
#[derive(Debug, Clone, PartialEq)]
pub struct ByChannel<T>(pub Vec<(String, T)>);

impl<T> ByChannel<T> {
    /// The value of channel `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl<T: Serialize> Serialize for ByChannel<T> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// The ISO 2631-1 evaluation of one channel (ISO 2631-1:1997 §6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelReport {
    /// `x`, `y` or `z`.
    pub axis: &'static str,
    /// The weighting applied.
    pub weighting: &'static str,
    /// The multiplying factor.
    pub k: f64,
    /// Weighted RMS, m/s² (without `k`).
    pub a_w_m_s2: f64,
    /// `(∫ a_w⁴ dt)^¼`, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// The largest 1 s running RMS (linear window), m/s².
    pub mtvv_m_s2: f64,
    /// `max |a_w|`, m/s².
    pub peak_m_s2: f64,
    /// `peak / a_w`.
    pub crest_factor: f64,
    /// `MTVV / a_w`.
    pub mtvv_ratio: f64,
    /// `VDV / (a_w T^¼)`.
    pub vdv_ratio: f64,
    /// False when the crest factor exceeds 9, the MTVV ratio 1.5 or the VDV ratio 1.75: the
    /// additional methods (VDV, MTVV) must be used (ISO 2631-1 §6.2.1, §6.3.3).
    pub basic_method_sufficient: bool,
    /// Why it is not sufficient (empty when it is).
    pub insufficiency: Vec<String>,
    /// For Wf: the motion sickness dose value `(∫ a_w² dt)^½`, m/s^1.5 (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub msdv_m_s1_5: Option<f64>,
}

impl From<&ChannelEvaluation> for ChannelReport {
    fn from(c: &ChannelEvaluation) -> Self {
        ChannelReport {
            axis: c.axis.name(),
            weighting: c.weighting.name(),
            k: c.k,
            a_w_m_s2: c.a_w_m_s2,
            vdv_m_s1_75: c.vdv_m_s1_75,
            mtvv_m_s2: c.mtvv_m_s2,
            peak_m_s2: c.peak_m_s2,
            crest_factor: c.crest_factor,
            mtvv_ratio: c.mtvv_ratio,
            vdv_ratio: c.vdv_ratio,
            basic_method_sufficient: c.basic_method_sufficient,
            insufficiency: c.insufficiency.iter().map(|i| i.to_string()).collect(),
            msdv_m_s1_5: c.msdv_m_s1_5,
        }
    }
}

/// The vibration total value (ISO 2631-1 §6.5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VectorSumReport {
    /// `a_v = (Σ (k·a_w)²)^½`, m/s².
    pub a_v_m_s2: f64,
    /// The channels summed.
    pub channels: Vec<String>,
    /// `(Σ (k·VDV)⁴)^¼` over the measurement, m/s^1.75.
    pub vdv_m_s1_75: f64,
}

/// The ISO 2631-1 Annex C reaction to the vibration total value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComfortReport {
    /// `a_v` of the vector sum's channels with the comfort factors (§8.2: 1 for every axis unless
    /// a channel gives its own `k`), m/s².
    pub a_v_m_s2: f64,
    /// The multiplying factor of each channel, in the vector sum's order.
    pub k: Vec<f64>,
    /// The reaction of the scale's bands that contain `a_v` (they overlap), joined.
    pub label: String,
    /// Every reaction whose band contains `a_v`.
    pub labels: Vec<&'static str>,
    /// Where the scale is from.
    pub scale: &'static str,
}

/// One daily value against the Directive's action and limit values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitReport {
    /// Strictly above the exposure action value.
    pub exceeds_eav: bool,
    /// Strictly above the exposure limit value.
    pub exceeds_elv: bool,
    /// The daily exposure at which the action value is reached, h (`null`: no vibration).
    pub hours_to_eav: Option<f64>,
    /// The daily exposure at which the limit value is reached, h (`null`: no vibration).
    pub hours_to_elv: Option<f64>,
}

impl From<&LimitCheck> for LimitReport {
    fn from(c: &LimitCheck) -> Self {
        LimitReport {
            exceeds_eav: c.exceeds_eav,
            exceeds_elv: c.exceeds_elv,
            hours_to_eav: c.hours_to_eav,
            hours_to_elv: c.hours_to_elv,
        }
    }
}

/// The daily exposure (Directive 2002/44/EC) on one basis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExposureReport {
    /// The daily exposure `T_exp`, h.
    pub hours: f64,
    /// `A(8) = a·√(T_exp/8 h)`, m/s².
    pub a8_m_s2: f64,
    /// The exposure VDV `VDV·(T_exp/T)^¼`, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// 0.5 m/s².
    pub eav_a8_m_s2: f64,
    /// 1.15 m/s².
    pub elv_a8_m_s2: f64,
    /// 9.1 m/s^1.75.
    pub eav_vdv_m_s1_75: f64,
    /// 21 m/s^1.75.
    pub elv_vdv_m_s1_75: f64,
    /// A(8) or the exposure VDV strictly above its action value.
    pub exceeds_eav: bool,
    /// A(8) or the exposure VDV strictly above its limit value.
    pub exceeds_elv: bool,
    /// The shorter daily exposure at which A(8) or the VDV reaches its action value, h.
    pub hours_to_eav: Option<f64>,
    /// The shorter daily exposure at which A(8) or the VDV reaches its limit value, h.
    pub hours_to_elv: Option<f64>,
    /// A(8) alone.
    pub a8_check: LimitReport,
    /// The exposure VDV alone.
    pub vdv_check: LimitReport,
    /// `vector_sum` or `highest_axis`.
    pub basis: &'static str,
    /// The value over the measurement (`a_v`, or the highest `k·a_w`), m/s².
    pub a_m_s2: f64,
    /// The channels combined.
    pub channels: Vec<String>,
}

fn shorter(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

impl From<&Exposure> for ExposureReport {
    fn from(e: &Exposure) -> Self {
        ExposureReport {
            hours: e.exposure_s / 3600.0,
            a8_m_s2: e.a8_m_s2,
            vdv_m_s1_75: e.vdv_exposure_m_s1_75,
            eav_a8_m_s2: EAV_A8_M_S2,
            elv_a8_m_s2: ELV_A8_M_S2,
            eav_vdv_m_s1_75: EAV_VDV_M_S1_75,
            elv_vdv_m_s1_75: ELV_VDV_M_S1_75,
            exceeds_eav: e.a8.exceeds_eav || e.vdv.exceeds_eav,
            exceeds_elv: e.a8.exceeds_elv || e.vdv.exceeds_elv,
            hours_to_eav: shorter(e.a8.hours_to_eav, e.vdv.hours_to_eav),
            hours_to_elv: shorter(e.a8.hours_to_elv, e.vdv.hours_to_elv),
            a8_check: (&e.a8).into(),
            vdv_check: (&e.vdv).into(),
            basis: match e.basis {
                ExposureBasis::VectorSum => "vector_sum",
                ExposureBasis::HighestAxis => "highest_axis",
            },
            a_m_s2: e.a_m_s2,
            channels: e.channels.clone(),
        }
    }
}

/// The measured seat transmissibility against a model's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelComparison {
    /// The model's name.
    pub model: String,
    /// Its seat-base DOF.
    pub seat_base_dof: String,
    /// Its seat-surface DOF.
    pub seat_surface_dof: String,
    /// The band of the comparison, Hz.
    pub band_hz: [f64; 2],
    /// Rows in the band where both magnitudes are non-zero.
    pub rows: usize,
    /// RMS of `ln(h1_mag/seat_mag)` over those rows (`null` without rows).
    pub rms_log_ratio: Option<f64>,
}

/// The Welch estimate of the seat pair's transmissibility, summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransmissibilitySummary {
    /// Segment length `L`, samples.
    pub segment_samples: usize,
    /// Segments averaged (50 % overlap).
    pub segments: usize,
    /// `fs/L`, Hz.
    pub frequency_resolution_hz: f64,
    /// Rows (`L/2 + 1`, from 0 to Nyquist).
    pub frequencies: usize,
    /// The comparison with the model, with a model.
    pub model: Option<ModelComparison>,
}

/// SEAT from the measured pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatReport {
    /// The seat-base channel.
    pub base: String,
    /// The seat-surface channel.
    pub surface: String,
    /// The surface's weighting.
    pub weighting: &'static str,
    /// The base's weighting (the same unless a channel says otherwise).
    pub base_weighting: &'static str,
    /// `100·a_w,surface/a_w,base` (`null` when the base does not move).
    pub seat_percent: Option<f64>,
    /// The unweighted transmissibility.
    pub transmissibility: TransmissibilitySummary,
}

/// A column of the recording that was not evaluated, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotEvaluated {
    /// Its header.
    pub column: String,
    /// Why: another quantity (`m, a length`), or not among the configured channels.
    pub reason: String,
}

/// The rows of `--transmissibility-out`: `frequency_hz,h1_mag,h1_phase_deg,coherence` and, with
/// a model, `seat_mag`.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatTransmissibility {
    /// The measured H1 and coherence.
    pub measured: Transmissibility,
    /// The model's `|H_surface/H_base|` at the same frequencies.
    pub seat_mag: Option<Vec<f64>>,
}

impl SeatTransmissibility {
    /// The CSV header.
    pub fn header(&self) -> Vec<&'static str> {
        let mut h = vec!["frequency_hz", "h1_mag", "h1_phase_deg", "coherence"];
        if self.seat_mag.is_some() {
            h.push("seat_mag");
        }
        h
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.measured.frequency_hz.len()
    }

    /// True without rows (never: a segment has at least 3 frequencies).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i`, in the header's order.
    pub fn row(&self, i: usize) -> Vec<f64> {
        let m = &self.measured;
        let mut r = vec![
            m.frequency_hz[i],
            m.magnitude[i],
            m.phase_deg[i],
            m.coherence[i],
        ];
        if let Some(s) = &self.seat_mag {
            r.push(s[i]);
        }
        r
    }
}

/// The result of `ride evaluate` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvaluateReport {
    /// The recording, as named.
    pub input: String,
    /// The sampling rate, Hz.
    pub fs_hz: f64,
    /// The evaluated duration `T = samples/fs`, s (after the settle time).
    pub duration_s: f64,
    /// The evaluated samples (after the settle time).
    pub samples: usize,
    /// Per channel, in the configuration's order.
    pub channels: ByChannel<ChannelReport>,
    /// The vibration total value.
    pub vector_sum: VectorSumReport,
    /// The Annex C reaction to it.
    pub comfort: ComfortReport,
    /// The daily exposure of the vector sum (the definition).
    pub exposure: ExposureReport,
    /// SEAT and the transmissibility, with a seat pair.
    pub seat: Option<SeatReport>,
    /// The daily exposure on the Directive's basis, the highest `k·a_w` and `k·VDV`.
    pub exposure_highest_axis: ExposureReport,
    /// `health` or `comfort`.
    pub purpose: &'static str,
    /// `filter` or `fft`.
    pub method: &'static str,
    /// The metrics exclude `t < settle_s` from the first sample, s.
    pub settle_s: f64,
    /// The first time of the `time_s` column, s.
    pub start_time_s: Option<f64>,
    /// Columns of the recording that were not evaluated.
    pub not_evaluated: Vec<NotEvaluated>,
    /// What the user should know about these numbers.
    pub warnings: Vec<Warning>,
    /// The transmissibility rows (not in the JSON: `--transmissibility-out`).
    #[serde(skip)]
    pub transmissibility: Option<SeatTransmissibility>,
}

impl EvaluateReport {
    /// The transmissibility rows, with a seat pair.
    pub fn transmissibility(&self) -> Option<&SeatTransmissibility> {
        self.transmissibility.as_ref()
    }
}

/// Why the core refused, named by config key.
fn core_error(e: EvaluateError) -> AnalysisError {
    match e {
        EvaluateError::Recording(e) => AnalysisError::Recording(e),
        EvaluateError::NoChannel => AnalysisError::missing("channels", "name at least one"),
        EvaluateError::EmptyVectorSum => AnalysisError::invalid(
            "vector_sum",
            "",
            "names no channel; name at least one (or leave it out for the default)",
        ),
        EvaluateError::UnknownChannel {
            context,
            name,
            known,
        } => AnalysisError::invalid(
            match context {
                "vector sum" => "vector_sum",
                "seat surface" | "seat base" => "seat_pair",
                _ => "channels",
            },
            name,
            format!("no such evaluated channel; evaluated: {}", known.join(", ")),
        ),
        EvaluateError::DuplicateChannel { name } => {
            AnalysisError::invalid("channels", name, "named twice")
        }
        EvaluateError::SeatPairSameChannel { name } => AnalysisError::invalid(
            "seat_pair",
            format!("{name},{name}"),
            "the base and the surface must be two channels",
        ),
        EvaluateError::Multiplier { channel, k } => AnalysisError::invalid(
            "channels",
            format!("{channel}: k {}", show(k)),
            "must be a finite number > 0",
        ),
        EvaluateError::SamplingRate { fs_hz } => {
            AnalysisError::invalid("fs_hz", show(fs_hz), "must be a finite number > 0 Hz")
        }
        EvaluateError::Settle { settle_s } => AnalysisError::invalid(
            "settle_s",
            show(settle_s),
            "must be a finite number >= 0 s",
        ),
        EvaluateError::ExposureHours { hours } => AnalysisError::invalid(
            "exposure_hours",
            show(hours),
            "must be a finite number > 0 h",
        ),
        EvaluateError::SegmentLength { segment_samples } => AnalysisError::invalid(
            "segment",
            segment_samples.to_string(),
            "must be even and >= 4 samples",
        ),
        EvaluateError::SegmentTooLong {
            segment_samples,
            samples,
        } => AnalysisError::invalid(
            "segment",
            segment_samples.to_string(),
            format!(
                "the Welch segment is longer than the recording's {samples} samples; give a shorter one"
            ),
        ),
        EvaluateError::TooFewSamples { found, needed } => AnalysisError::invalid(
            "settle_s",
            "(the settle time)",
            format!(
                "leaves {found} evaluated sample(s); the evaluation needs at least {needed} (one 1 s \
                 MTVV window): settle for less, or record longer"
            ),
        ),
        e @ EvaluateError::TooLarge { .. } => {
            AnalysisError::rule("method", "fft", Phrase::text(e.to_string()))
        }
        EvaluateError::Discretisation(e) => AnalysisError::Time(e),
    }
}

/// The Nyquist warning of a recording: oversampling is no remedy here.
fn nyquist_warning(w: &TimeWarning) -> Warning {
    let TimeWarning::WeightingAboveNyquist {
        curve,
        f2_hz,
        fs_hz,
    } = w;
    Warning(
        Phrase::text(format!(
            "weighting {curve}: its band limit f2 = {f2_hz} Hz is at or above the Nyquist frequency \
             {} Hz of the {fs_hz} Hz recording; the filter method's FOH hold attenuates the weighted \
             band near Nyquist (sinc^2(f/fs), 0.405 at fs/2). Oversampling does not help a recording \
             (the filter at K fs sees the same straight lines between samples); use ",
            0.5 * fs_hz
        ))
        .and("method")
        .then(" fft (|W| exact up to Nyquist), or record above 200 Hz"),
    )
}

/// A validated model for the comparison: its name and seat roles.
struct ComparisonModel<'m> {
    model: &'m Model,
    surface: usize,
    base: usize,
}

fn comparison_model(model: &Model) -> Result<ComparisonModel<'_>> {
    let roles = model.roles();
    let (Some(surface), Some(base)) = (roles.seat_surface, roles.seat_base) else {
        return Err(AnalysisError::invalid(
            "model_spec",
            model.name(),
            "the transmissibility comparison needs a model with seat-surface and seat-base roles",
        ));
    };
    require_stable(model)?;
    Ok(ComparisonModel {
        model,
        surface,
        base,
    })
}

/// The model's `|H_surface/H_base|` at the measured frequencies and the RMS log-ratio.
fn compare(
    m: &ComparisonModel,
    measured: &Transmissibility,
    fs_hz: f64,
) -> Result<(Vec<f64>, ModelComparison)> {
    let grid = FrequencyGrid(measured.frequency_hz.clone());
    let frf = FrequencyResponse::compute(m.model, &grid, Method::Direct)
        .map_err(|e| AnalysisError::freq(m.model.name(), e))?;
    let seat_mag = frf.ratio_magnitude(m.surface, m.base);
    let (f1, f2) = (COMPARISON_BAND_HZ.0, COMPARISON_BAND_HZ.1.min(0.5 * fs_hz));
    let (mut sum, mut rows) = (0.0, 0usize);
    for ((f, h1), s) in measured
        .frequency_hz
        .iter()
        .zip(&measured.magnitude)
        .zip(&seat_mag)
    {
        if *f >= f1 && *f <= f2 && *h1 > 0.0 && *s > 0.0 && s.is_finite() {
            sum += (h1 / s).ln().powi(2);
            rows += 1;
        }
    }
    crate::metrics::ensure_finite(
        "the model's seat transmissibility",
        seat_mag.iter().copied(),
    )?;
    let names = m.model.dof_names();
    Ok((
        seat_mag,
        ModelComparison {
            model: m.model.name().to_string(),
            seat_base_dof: names[m.base].to_string(),
            seat_surface_dof: names[m.surface].to_string(),
            band_hz: [f1, f2],
            rows,
            rms_log_ratio: (rows > 0).then(|| (sum / rows as f64).sqrt()),
        },
    ))
}

/// The checks that need no recording.
fn check_request(config: &EvaluateConfig) -> Result<()> {
    if let Some(fs) = config.fs_hz {
        sampling_rate(fs)?;
    }
    crate::road::non_negative("settle_s", config.settle_s, "s")?;
    if let Some(h) = config.exposure_hours {
        if !(h.is_finite() && h > 0.0 && h <= MAX_EXPOSURE_HOURS) {
            return Err(AnalysisError::invalid(
                "exposure_hours",
                show(h),
                format!("must be a daily exposure, a finite number of hours in (0, {MAX_EXPOSURE_HOURS}]"),
            ));
        }
    }
    let seatless = |field: &'static str, value: String| {
        Err(AnalysisError::rule(
            field,
            value,
            Phrase::text("is about the seat transmissibility (a measured pair); give ")
                .and("seat_pair")
                .then(" BASE,SURFACE too"),
        ))
    };
    if config.seat_pair.is_none() {
        if let Some(s) = config.segment {
            return seatless("segment", s.to_string());
        }
        if let Some(m) = &config.model {
            let name = match &m.source {
                crate::input::ModelSource::Preset(n) => n.clone(),
                crate::input::ModelSource::File(p) => crate::sanitize(&p.display().to_string()),
                crate::input::ModelSource::Toml { origin, .. } => origin.clone(),
            };
            return seatless("model_spec", name);
        }
    }
    if let Some(s) = config.segment {
        if s < 4 || s % 2 != 0 || s > MAX_SEGMENT_SAMPLES {
            return Err(AnalysisError::invalid(
                "segment",
                s.to_string(),
                format!("must be an even number of samples from 4 to {MAX_SEGMENT_SAMPLES}"),
            ));
        }
    }
    for (i, c) in config.channels.iter().enumerate() {
        if config.channels[..i].iter().any(|d| d.name == c.name) {
            return Err(AnalysisError::invalid(
                "channels",
                c.name.clone(),
                "is named twice",
            ));
        }
        if let Some(k) = c.k {
            if !(k.is_finite() && k > 0.0) {
                return Err(AnalysisError::invalid(
                    "channels",
                    format!("{}: k {}", c.name, show(k)),
                    "must be a finite number > 0",
                ));
            }
        }
    }
    if let Some(list) = &config.vector_sum {
        if list.is_empty() {
            return Err(core_error(EvaluateError::EmptyVectorSum));
        }
        for (i, n) in list.iter().enumerate() {
            if list[..i].contains(n) {
                return Err(AnalysisError::invalid(
                    "vector_sum",
                    n.clone(),
                    "is named twice",
                ));
            }
        }
    }
    if let Some(p) = &config.seat_pair {
        if p.base == p.surface {
            return Err(core_error(EvaluateError::SeatPairSameChannel {
                name: p.base.clone(),
            }));
        }
    }
    Ok(())
}

/// The file's channels and other columns, for messages.
fn known_columns(channels: &[String], other: &[OtherColumn]) -> String {
    let mut s = format!("the recording's channels: {}", channels.join(", "));
    if !other.is_empty() {
        let list: Vec<String> = other.iter().map(|c| c.to_string()).collect();
        let _ = write!(s, " (not accelerations, read past: {})", list.join(", "));
    }
    s
}

/// Reads and evaluates the recording as `config` asks (its `model` loaded for the comparison).
pub fn run(config: &EvaluateConfig) -> Result<EvaluateReport> {
    check_request(config)?;
    // The model first: a bad model is refused before an hour of recording is read.
    let model = match &config.model {
        Some(spec) => Some(spec.load()?),
        None => None,
    };
    run_inner(config, model.as_ref())
}

/// [`run`] with the comparison model given as a model (`config.model` is not loaded; `model`
/// needs seat-surface and seat-base roles and a seat pair).
pub fn run_with_model(config: &EvaluateConfig, model: &Model) -> Result<EvaluateReport> {
    let config = EvaluateConfig {
        model: None,
        ..config.clone()
    };
    check_request(&config)?;
    if config.seat_pair.is_none() {
        return Err(AnalysisError::missing(
            "seat_pair",
            "the transmissibility comparison with a model needs a seat pair",
        ));
    }
    run_inner(&config, Some(model))
}

fn run_inner(config: &EvaluateConfig, model: Option<&Model>) -> Result<EvaluateReport> {
    let model = match model {
        Some(m) => Some(comparison_model(m)?),
        None => None,
    };
    let options = ReadOptions {
        sampling: match config.fs_hz {
            Some(fs_hz) => Sampling::Rate { fs_hz },
            None => Sampling::TimeColumn,
        },
        ..ReadOptions::default()
    };
    match &config.input {
        RecordingSource::File(path) => {
            let reader = RecordingReader::open(path, &options).map_err(AnalysisError::Recording)?;
            evaluate(reader, config, model.as_ref())
        }
        RecordingSource::Csv { text, origin } => {
            let reader = RecordingReader::new(text.as_bytes(), origin, &options)
                .map_err(AnalysisError::Recording)?;
            evaluate(reader, config, model.as_ref())
        }
    }
}

fn evaluate<R: std::io::Read>(
    reader: RecordingReader<R>,
    config: &EvaluateConfig,
    model: Option<&ComparisonModel<'_>>,
) -> Result<EvaluateReport> {
    let input = config.input.name();
    let fs = reader.fs_hz();
    check_rate(config, &input, fs)?;
    let file_channels: Vec<String> = reader.channels().iter().map(|c| c.name.clone()).collect();
    let other = reader.other_columns().to_vec();
    let channels = resolve_channels(config, &input, &file_channels, &other)?;
    let evaluated: Vec<String> = channels.iter().map(|c| c.name.clone()).collect();
    let vector_sum = resolve_vector_sum(config, &evaluated)?;
    check_windows(channels.len(), fs)?;
    let not_evaluated = not_evaluated(&reader, &other, &evaluated);
    let core_config = core_config(config, &channels, vector_sum);
    let evaluation = ride_time::evaluate_recording(reader, &core_config).map_err(|e| match e {
        // After the reader's own check of the whole record: the settle time took the samples.
        EvaluateError::TooFewSamples { found, needed } => AnalysisError::invalid(
            "settle_s",
            show(config.settle_s),
            format!(
                "leaves {found} evaluated sample(s); the evaluation needs at least {needed} (one 1 s \
                 MTVV window): settle for less, or record longer"
            ),
        ),
        e => core_error(e),
    })?;
    report(input, config, &channels, evaluation, not_evaluated, model)
}

/// The recording's rate from its time column must be plausible unless `fs_hz` overrides it.
fn check_rate(config: &EvaluateConfig, input: &str, fs: f64) -> Result<()> {
    if config.fs_hz.is_none() && !(FS_RANGE_HZ.0..=FS_RANGE_HZ.1).contains(&fs) {
        return Err(AnalysisError::rule(
            "input",
            input,
            Phrase::text(format!(
                "its time_s column gives {} Hz (first step {} s); the rate must be from {} to {} Hz \
                 (is the time column in seconds?), or give ",
                show(fs),
                show(1.0 / fs),
                FS_RANGE_HZ.0,
                FS_RANGE_HZ.1
            ))
            .and("fs_hz"),
        ));
    }
    Ok(())
}

/// The channels to evaluate: as configured (the seat pair's added), or every one of the file;
/// each must be a channel of the file.
fn resolve_channels(
    config: &EvaluateConfig,
    input: &str,
    file_channels: &[String],
    other: &[OtherColumn],
) -> Result<Vec<ChannelConfig>> {
    let mut channels: Vec<ChannelConfig> = if config.channels.is_empty() {
        file_channels
            .iter()
            .map(|n| ChannelConfig::new(n, Axis::Z))
            .collect()
    } else {
        config.channels.clone()
    };
    for c in &channels {
        if !file_channels.contains(&c.name) {
            return Err(AnalysisError::invalid(
                "channels",
                c.name.clone(),
                format!(
                    "no such channel in {input}; {}",
                    known_columns(file_channels, other)
                ),
            ));
        }
    }
    if let Some(p) = &config.seat_pair {
        for name in [&p.base, &p.surface] {
            if !file_channels.contains(name) {
                return Err(AnalysisError::invalid(
                    "seat_pair",
                    format!("{},{}", p.base, p.surface),
                    format!(
                        "channel {name:?} is not in {input}; {}",
                        known_columns(file_channels, other)
                    ),
                ));
            }
            if !channels.iter().any(|c| &c.name == name) {
                channels.push(ChannelConfig::new(name, Axis::Z));
            }
        }
    }
    Ok(channels)
}

/// The channels of the vector sum: as configured (each an evaluated one), or every evaluated
/// channel but the seat base (the seat base alone when it is the only one).
fn resolve_vector_sum(config: &EvaluateConfig, evaluated: &[String]) -> Result<Vec<String>> {
    if let Some(list) = &config.vector_sum {
        if let Some(n) = list.iter().find(|n| !evaluated.contains(n)) {
            return Err(AnalysisError::invalid(
                "vector_sum",
                n.clone(),
                format!(
                    "is not an evaluated channel; evaluated: {}",
                    evaluated.join(", ")
                ),
            ));
        }
        return Ok(list.clone());
    }
    let base = config.seat_pair.as_ref().map(|p| p.base.as_str());
    let v: Vec<String> = evaluated
        .iter()
        .filter(|n| Some(n.as_str()) != base)
        .cloned()
        .collect();
    Ok(if v.is_empty() { evaluated.to_vec() } else { v })
}

/// Memory: each channel's running RMS holds one 1 s window.
fn check_windows(channels: usize, fs: f64) -> Result<()> {
    let window = fs.round().max(1.0);
    if channels as f64 * window > MAX_STORED_VALUES as f64 {
        return Err(AnalysisError::invalid(
            "channels",
            format!("{channels} channels"),
            format!(
                "at {} Hz their 1 s MTVV windows would hold {:.3e} values; at most {MAX_STORED_VALUES:.1e}: \
                 name fewer channels",
                show(fs),
                channels as f64 * window
            ),
        ));
    }
    Ok(())
}

/// The file's columns left out, each with its reason.
fn not_evaluated<R: std::io::Read>(
    reader: &RecordingReader<R>,
    other: &[OtherColumn],
    evaluated: &[String],
) -> Vec<NotEvaluated> {
    other
        .iter()
        .map(|c| NotEvaluated {
            column: c.header.clone(),
            reason: format!("not an acceleration: {}", c.unit.describe()),
        })
        .chain(
            reader
                .channels()
                .iter()
                .filter(|c| !evaluated.contains(&c.name))
                .map(|c| NotEvaluated {
                    column: reader.headers()[c.column - 1].clone(),
                    reason: "not among the configured channels".into(),
                }),
        )
        .collect()
}

/// The time-domain evaluation's configuration.
fn core_config(
    config: &EvaluateConfig,
    channels: &[ChannelConfig],
    vector_sum: Vec<String>,
) -> EvaluationConfig {
    EvaluationConfig {
        channels: channels
            .iter()
            .map(|c| ChannelSpec {
                name: c.name.clone(),
                axis: c.axis,
                weighting: c.weighting,
                k: c.k,
            })
            .collect(),
        purpose: config.purpose,
        method: match config.method {
            WeightingMethod::Filter => ride_time::WeightingMethod::Filter,
            WeightingMethod::Fft => ride_time::WeightingMethod::Fft,
        },
        settle_s: config.settle_s,
        vector_sum: Some(vector_sum),
        exposure_hours: config.exposure_hours,
        seat: config.seat_pair.as_ref().map(|p| SeatPair {
            surface: p.surface.clone(),
            base: p.base.clone(),
            segment_samples: config.segment,
        }),
    }
}

fn report(
    input: String,
    config: &EvaluateConfig,
    channels: &[ChannelConfig],
    e: Evaluation,
    not_evaluated: Vec<NotEvaluated>,
    model: Option<&ComparisonModel<'_>>,
) -> Result<EvaluateReport> {
    let finite = e.channels.iter().flat_map(|c| {
        [
            c.a_w_m_s2,
            c.vdv_m_s1_75,
            c.mtvv_m_s2,
            c.peak_m_s2,
            c.crest_factor,
        ]
    });
    crate::metrics::ensure_finite("ride evaluate", finite)?;
    let mut warnings: Vec<Warning> = e.warnings.iter().map(nyquist_warning).collect();
    let by_name = |n: &str| {
        e.channels
            .iter()
            .find(|c| c.name == n)
            .expect("an evaluated channel")
    };
    // Comfort: the vector sum's channels with §8.2's factors.
    let comfort_doses: Vec<Dose> = e
        .vector_sum
        .channels
        .iter()
        .map(|n| {
            let c = by_name(n);
            let spec = channels.iter().find(|s| &s.name == n).expect("configured");
            Dose {
                k: spec.k.unwrap_or(c.axis.default_k(Purpose::Comfort)),
                ..c.dose()
            }
        })
        .collect();
    let comfort_sum = Exposure::new(
        ExposureBasis::VectorSum,
        e.vector_sum.channels.clone(),
        &comfort_doses,
        e.duration_s,
        e.duration_s,
    );
    let a_comfort = comfort_sum.a_m_s2;
    let seat = match &e.seat {
        None => None,
        Some(s) => Some(seat_report(&e, s, model, &mut warnings)?),
    };
    let (seat, transmissibility) = match seat {
        Some((s, t)) => (Some(s), Some(t)),
        None => (None, None),
    };
    Ok(EvaluateReport {
        input,
        fs_hz: e.fs_hz,
        duration_s: e.duration_s,
        samples: e.samples,
        channels: ByChannel(
            e.channels
                .iter()
                .map(|c| (c.name.clone(), ChannelReport::from(c)))
                .collect(),
        ),
        vector_sum: VectorSumReport {
            a_v_m_s2: e.vector_sum.a_m_s2,
            channels: e.vector_sum.channels.clone(),
            vdv_m_s1_75: e.vector_sum.vdv_m_s1_75,
        },
        comfort: ComfortReport {
            a_v_m_s2: a_comfort,
            k: comfort_doses.iter().map(|d| d.k).collect(),
            label: comfort_label(a_comfort),
            labels: comfort_labels(a_comfort),
            scale: "ISO 2631-1:1997 Annex C",
        },
        exposure: (&e.vector_sum).into(),
        seat,
        exposure_highest_axis: (&e.highest_axis).into(),
        purpose: config.purpose.name(),
        method: config.method.name(),
        settle_s: config.settle_s,
        start_time_s: e.recording.and_then(|r| r.start_time_s),
        not_evaluated,
        warnings,
        transmissibility,
    })
}

/// The seat pair's part of the report, and its transmissibility for the CSV; warns when the two
/// are weighted apart or the transmissibility rests on one Welch segment.
fn seat_report(
    e: &Evaluation,
    s: &SeatEvaluation,
    model: Option<&ComparisonModel<'_>>,
    warnings: &mut Vec<Warning>,
) -> Result<(SeatReport, SeatTransmissibility)> {
    let by_name = |n: &str| {
        e.channels
            .iter()
            .find(|c| c.name == n)
            .expect("an evaluated channel")
    };
    let (surface, base) = (by_name(&s.surface), by_name(&s.base));
    if surface.weighting != base.weighting {
        warnings.push(Warning(Phrase::text(format!(
            "seat pair: the surface {} is {}-weighted and the base {} {}-weighted; SEAT% of two \
             weightings is not Griffin's SEAT (ISO 10326-1 weights both alike)",
            s.surface, surface.weighting, s.base, base.weighting
        ))));
    }
    let t = &s.transmissibility;
    if t.segments < 2 {
        warnings.push(Warning(
            Phrase::text(format!(
                "seat pair: the transmissibility averages {} Welch segment(s) of {} samples; \
                 one segment gives a coherence of 1 at every frequency, which says nothing: \
                 record longer or give a shorter ",
                t.segments, t.segment_samples
            ))
            .and("segment"),
        ));
    }
    let (seat_mag, comparison) = match model {
        Some(m) => {
            let (mag, c) = compare(m, t, e.fs_hz)?;
            (Some(mag), Some(c))
        }
        None => (None, None),
    };
    Ok((
        SeatReport {
            base: s.base.clone(),
            surface: s.surface.clone(),
            weighting: surface.weighting.name(),
            base_weighting: base.weighting.name(),
            seat_percent: s.seat_percent,
            transmissibility: TransmissibilitySummary {
                segment_samples: t.segment_samples,
                segments: t.segments,
                frequency_resolution_hz: e.fs_hz / t.segment_samples as f64,
                frequencies: t.frequency_hz.len(),
                model: comparison,
            },
        },
        SeatTransmissibility {
            measured: t.clone(),
            seat_mag,
        },
    ))
}

/// A number of the table: six significant digits, or exponent form when tiny or huge.
fn num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.6}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{v:.4e}")
    }
}

fn hours(h: Option<f64>) -> String {
    h.map_or("never (no vibration)".into(), |h| format!("{} h", num(h)))
}

impl EvaluateReport {
    /// The human-readable table of `ride evaluate`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        self.header(&mut s);
        self.channel_rows(&mut s);
        self.validity(&mut s);
        self.vector_sum_and_comfort(&mut s);
        self.exposures(&mut s);
        self.seat_lines(&mut s);
        self.not_evaluated_lines(&mut s);
        s
    }

    /// The recording: its samples, rate, duration, purpose and weighting method.
    fn header(&self, s: &mut String) {
        let _ = writeln!(
            s,
            "recording {}: {} samples at {} Hz ({} s{}{}), purpose {}, weighting by {}",
            self.input,
            self.samples,
            num(self.fs_hz),
            num(self.duration_s),
            self.start_time_s
                .map(|t| format!(" from t = {} s", num(t)))
                .unwrap_or_default(),
            if self.settle_s > 0.0 {
                format!(", metrics after the first {} s", num(self.settle_s))
            } else {
                String::new()
            },
            self.purpose,
            self.method
        );
    }

    /// One row per channel: the ISO 2631-1 metrics and whether the basic method suffices.
    fn channel_rows(&self, s: &mut String) {
        let _ = writeln!(
            s,
            "{:<12} {:>4} {:>5} {:>5} {:>12} {:>14} {:>12} {:>12} {:>7} {:>9} {:>9}  basic method",
            "channel",
            "axis",
            "wtg",
            "k",
            "a_w [m/s2]",
            "VDV [m/s1.75]",
            "MTVV [m/s2]",
            "peak [m/s2]",
            "crest",
            "MTVV/a_w",
            "VDV rat."
        );
        for (name, c) in &self.channels.0 {
            let _ = writeln!(
                s,
                "{:<12} {:>4} {:>5} {:>5} {:>12} {:>14} {:>12} {:>12} {:>7.3} {:>9.3} {:>9.3}  {}",
                name,
                c.axis,
                c.weighting,
                num(c.k),
                num(c.a_w_m_s2),
                num(c.vdv_m_s1_75),
                num(c.mtvv_m_s2),
                num(c.peak_m_s2),
                c.crest_factor,
                c.mtvv_ratio,
                c.vdv_ratio,
                if c.basic_method_sufficient {
                    "sufficient"
                } else {
                    "NOT sufficient"
                }
            );
        }
    }

    /// MSDV where computed, then whether the basic method suffices for every channel.
    fn validity(&self, s: &mut String) {
        for (name, c) in &self.channels.0 {
            if let Some(m) = c.msdv_m_s1_5 {
                let _ = writeln!(s, "{name}: MSDV (Wf, ISO 2631-1 §9) = {} m/s1.5", num(m));
            }
        }
        let insufficient: Vec<String> = self
            .channels
            .0
            .iter()
            .filter(|(_, c)| !c.basic_method_sufficient)
            .map(|(n, c)| format!("{n} ({})", c.insufficiency.join(", ")))
            .collect();
        if insufficient.is_empty() {
            let _ = writeln!(
                s,
                "the basic method (weighted RMS) suffices for every channel (crest <= 9, MTVV/a_w <= 1.5, VDV ratio <= 1.75)"
            );
        } else {
            let _ = writeln!(
                s,
                "the basic method (weighted RMS) is NOT sufficient for {}: use VDV and MTVV (ISO 2631-1 §6.3)",
                insufficient.join("; ")
            );
        }
    }

    /// The vector sum and the Annex C comfort label.
    fn vector_sum_and_comfort(&self, s: &mut String) {
        let v = &self.vector_sum;
        let _ = writeln!(
            s,
            "vector sum a_v = {} m/s2 over {} (VDV {} m/s1.75)",
            num(v.a_v_m_s2),
            v.channels.join(", "),
            num(v.vdv_m_s1_75)
        );
        let c = &self.comfort;
        let _ = writeln!(
            s,
            "comfort ({}, a_v with comfort factors = {} m/s2): {}",
            c.scale,
            num(c.a_v_m_s2),
            c.label
        );
    }

    /// The daily exposure against the Directive's action and limit values (vector sum, highest axis).
    fn exposures(&self, s: &mut String) {
        let verdict = |c: &LimitReport| {
            let state = if c.exceeds_elv {
                "EXCEEDS THE LIMIT VALUE"
            } else if c.exceeds_eav {
                "exceeds the action value"
            } else {
                "below the action value"
            };
            format!(
                "{state}; reaches the action value after {}, the limit value after {}",
                hours(c.hours_to_eav),
                hours(c.hours_to_elv)
            )
        };
        let same = {
            let (a, b) = (&self.exposure, &self.exposure_highest_axis);
            a.a8_m_s2 == b.a8_m_s2 && a.vdv_m_s1_75 == b.vdv_m_s1_75
        };
        for (title, x) in [
            ("vector sum", &self.exposure),
            (
                "highest axis, the Directive's basis",
                &self.exposure_highest_axis,
            ),
        ] {
            if same && x.basis == "highest_axis" {
                let _ = writeln!(s, "  (the highest axis gives the same values)");
                continue;
            }
            let _ = writeln!(
                s,
                "daily exposure of {} h (Directive 2002/44/EC), {title}:",
                num(x.hours)
            );
            let _ = writeln!(
                s,
                "  A(8) = {} m/s2 (EAV 0.5, ELV 1.15): {}",
                num(x.a8_m_s2),
                verdict(&x.a8_check)
            );
            let _ = writeln!(
                s,
                "  VDV  = {} m/s1.75 (EAV 9.1, ELV 21): {}",
                num(x.vdv_m_s1_75),
                verdict(&x.vdv_check)
            );
        }
    }

    /// SEAT% and the transmissibility of the seat pair, with the model's comparison.
    fn seat_lines(&self, s: &mut String) {
        if let Some(seat) = &self.seat {
            let _ = writeln!(
                s,
                "SEAT% ({} -> {}, {}-weighted) = {}",
                seat.base,
                seat.surface,
                seat.weighting,
                seat.seat_percent
                    .map_or("- (the base does not move)".into(), |p| format!("{p:.2} %"))
            );
            let t = &seat.transmissibility;
            let _ = writeln!(
                s,
                "transmissibility (H1, unweighted): {} frequencies every {} Hz, {} Welch segments of {} samples",
                t.frequencies,
                num(t.frequency_resolution_hz),
                t.segments,
                t.segment_samples
            );
            if let Some(m) = &t.model {
                let _ = writeln!(
                    s,
                    "model {} (|H_{}/H_{}|): RMS log-ratio {} over {}-{} Hz ({} frequencies)",
                    m.model,
                    m.seat_surface_dof,
                    m.seat_base_dof,
                    m.rms_log_ratio.map_or("-".into(), |r| format!("{r:.4}")),
                    num(m.band_hz[0]),
                    num(m.band_hz[1]),
                    m.rows
                );
            }
        }
    }

    /// The columns left out, grouped by reason.
    fn not_evaluated_lines(&self, s: &mut String) {
        let mut reasons: Vec<&str> = Vec::new();
        for n in &self.not_evaluated {
            if !reasons.contains(&n.reason.as_str()) {
                reasons.push(&n.reason);
            }
        }
        for r in reasons {
            let columns: Vec<&str> = self
                .not_evaluated
                .iter()
                .filter(|n| n.reason == r)
                .map(|n| n.column.as_str())
                .collect();
            let _ = writeln!(s, "not evaluated ({r}): {}", columns.join(", "));
        }
    }
}
