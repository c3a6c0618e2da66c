//! The settings every time-domain analysis shares (`simulate`, `crosscheck`, the studies'
//! simulate analysis): the sampling rate and record length, the hold, how an ISO 2631-1 weighting
//! is applied ([`WeightingMethod`]) and the oversampling that goes with it ([`Oversample`],
//! resolved against the rate into a [`WeightingChoice`]), and the limits on time and memory.
use ride_iso::WeightingCurve;
use ride_time::{Amplitudes, Hold, MAX_OVERSAMPLE};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{AnalysisError, Result};
use crate::message::Phrase;
use crate::number::show;

/// Lowest and highest sampling rate, Hz.
pub const FS_RANGE_HZ: (f64, f64) = (1.0, 1e6);

/// Most simulation steps of one run (a bound on time; the stepping itself streams in constant
/// memory).
pub const MAX_STEPS: usize = 2_000_000_000;

/// Most values a run may hold in memory at once: a synthesised road (one period, made by an
/// inverse FFT) or the record of [`WeightingMethod::Fft`]. 5·10⁷ values are 0.4 GB, about 1.2 GB
/// with the FFT's buffers; 10 h at 1 kHz is 3.6·10⁷ samples.
pub const MAX_STORED_VALUES: usize = 50_000_000;

/// With [`Oversample::Auto`] and a filter weighting whose `f2` is at or above Nyquist, the smallest
/// `K` with `K·fs ≥ AUTO_SIMULATION_RATE_HZ` (4 at 200 Hz); see docs/time-domain.md for the errors.
pub const AUTO_SIMULATION_RATE_HZ: f64 = 800.0;

/// Checks `fs_hz`: finite, in [`FS_RANGE_HZ`].
pub fn sampling_rate(value: f64) -> Result<f64> {
    if !(value.is_finite() && value > 0.0) {
        return Err(AnalysisError::invalid(
            "fs_hz",
            show(value),
            format!(
                "must be a finite number > 0 Hz (from {} to {} Hz)",
                FS_RANGE_HZ.0, FS_RANGE_HZ.1
            ),
        ));
    }
    crate::road::in_range("fs_hz", value, FS_RANGE_HZ.0, FS_RANGE_HZ.1, "Hz")
}

/// `N = round(duration·fs)`, at least 1 and at most 2·10⁹.
pub fn samples(duration_s: f64, fs_hz: f64) -> Result<usize> {
    let n = (duration_s * fs_hz).round();
    if !(1.0..=2e9).contains(&n) {
        return Err(AnalysisError::rule(
            "duration_s",
            duration_s.to_string(),
            Phrase::text(format!("gives {n} samples at "))
                .and("fs_hz")
                .then(format!(" {fs_hz}; need between 1 and 2e9")),
        ));
    }
    Ok(n as usize)
}

/// Refuses a run that would hold more than [`MAX_STORED_VALUES`] values: `samples × channels`
/// values of `what`, for `duration_s` at `fs_hz`.
pub fn check_stored(
    duration_s: f64,
    fs_hz: f64,
    samples: usize,
    channels: usize,
    what: &str,
) -> Result<()> {
    let values = samples as f64 * channels as f64;
    if values > MAX_STORED_VALUES as f64 {
        return Err(AnalysisError::rule(
            "duration_s",
            duration_s.to_string(),
            Phrase::text(format!(
                "{what} would hold {values:.3e} values in memory ({samples} samples x {channels}) at {fs_hz} Hz; \
                 at most {MAX_STORED_VALUES:.1e}: shorten the record or lower "
            ))
            .and("fs_hz"),
        ));
    }
    Ok(())
}

/// Refuses `n` output samples at `K` simulation steps each beyond [`MAX_STEPS`].
pub fn check_steps(k: usize, duration_s: f64, fs_hz: f64, n: usize) -> Result<()> {
    if (n as f64) * (k as f64) > MAX_STEPS as f64 {
        return Err(AnalysisError::rule(
            "oversample",
            k.to_string(),
            Phrase::field("duration_s").then(format!(
                " {duration_s} s at {} Hz needs {} samples; at most {MAX_STEPS:.1e}",
                k as f64 * fs_hz,
                n * k
            )),
        ));
    }
    Ok(())
}

/// How an ISO 2631-1 weighting is applied to the simulated accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightingMethod {
    /// Exact FOH discretisation of the weighting's state space, stepped with the simulation
    /// (streaming; oversampled by [`Oversample::Auto`] when `fs ≤ 2·f2`).
    #[default]
    Filter,
    /// FFT of the recorded series, times `W(j2πf)`, inverse FFT (stores the record).
    Fft,
}

impl WeightingMethod {
    /// `filter` or `fft`.
    pub fn name(self) -> &'static str {
        match self {
            WeightingMethod::Filter => "filter",
            WeightingMethod::Fft => "fft",
        }
    }
}

/// The oversampling factor: `"auto"` or an integer `K` from 1 to [`MAX_OVERSAMPLE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Oversample {
    /// `K = ⌈AUTO_SIMULATION_RATE_HZ / fs⌉` when a filter weighting's `f2` is at or above `fs/2`,
    /// else 1.
    #[default]
    Auto,
    /// This `K`.
    Factor(usize),
}

impl Serialize for Oversample {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            Oversample::Auto => s.serialize_str("auto"),
            Oversample::Factor(k) => s.serialize_u64(*k as u64),
        }
    }
}

impl<'de> Deserialize<'de> for Oversample {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Factor(usize),
            Name(String),
        }
        match Form::deserialize(d)? {
            Form::Factor(k) => Ok(Oversample::Factor(k)),
            Form::Name(n) if n.trim().eq_ignore_ascii_case("auto") => Ok(Oversample::Auto),
            Form::Name(n) => Err(serde::de::Error::custom(format!(
                "oversample {n:?}: expected \"auto\" or an integer"
            ))),
        }
    }
}

/// The resolved weighting options of a time-domain run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingChoice {
    /// The weighting, if any.
    pub curve: Option<WeightingCurve>,
    /// How it is applied.
    pub method: WeightingMethod,
    /// The oversampling factor `K`.
    pub oversample: usize,
}

impl WeightingChoice {
    /// Resolves `weighting`, `weighting_method` and `oversample` against `fs_hz`.
    pub fn new(
        curve: Option<WeightingCurve>,
        method: Option<WeightingMethod>,
        oversample: Oversample,
        fs_hz: f64,
    ) -> Result<Self> {
        if curve.is_none() {
            if let Some(m) = method {
                return Err(AnalysisError::rule(
                    "weighting_method",
                    m.name(),
                    Phrase::text("needs ")
                        .and("weighting")
                        .then(" wb|wc|wd|we|wf|wj|wk (the weighting is none)"),
                ));
            }
        }
        let method = method.unwrap_or_default();
        let oversample = match oversample {
            Oversample::Auto => match curve {
                Some(c)
                    if method == WeightingMethod::Filter && fs_hz <= 2.0 * c.parameters().f2_hz =>
                {
                    ((AUTO_SIMULATION_RATE_HZ / fs_hz).ceil() as usize).clamp(1, MAX_OVERSAMPLE)
                }
                _ => 1,
            },
            Oversample::Factor(k) if (1..=MAX_OVERSAMPLE).contains(&k) => k,
            Oversample::Factor(k) => {
                return Err(AnalysisError::invalid(
                    "oversample",
                    k.to_string(),
                    format!("must be auto or an integer from 1 to {MAX_OVERSAMPLE}"),
                ))
            }
        };
        Ok(WeightingChoice {
            curve,
            method,
            oversample,
        })
    }

    /// The curve the discretised filters run (none for [`WeightingMethod::Fft`]).
    pub fn filter_curve(&self) -> Option<WeightingCurve> {
        self.curve
            .filter(|_| self.method == WeightingMethod::Filter)
    }

    /// The curve applied by FFT to the recorded series, if that is the method.
    pub fn fft_curve(&self) -> Option<WeightingCurve> {
        self.curve.filter(|_| self.method == WeightingMethod::Fft)
    }

    /// The method's name when there is a weighting (`null` in reports otherwise).
    pub fn method_name(&self) -> Option<&'static str> {
        self.curve.map(|_| self.method.name())
    }

    /// The weighting's name, or `none`.
    pub fn curve_name(&self) -> &'static str {
        self.curve.map_or("none", |c| c.name())
    }
}

/// The remedy the weighting filter's Nyquist warning names, as ride offers it.
pub(crate) fn nyquist_remedy(warning: &ride_time::TimeWarning) -> Phrase {
    Phrase::text(format!("{warning} (ride: "))
        .and("oversample")
        .then(" K with K fs > 400 Hz, or ")
        .and("weighting_method")
        .then(" fft)")
}

/// Serde form of a [`Hold`]: `"foh"` or `"zoh"`.
pub mod hold_serde {
    use super::*;

    /// Serialises a hold.
    pub fn serialize<S: Serializer>(h: &Hold, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(h.name())
    }

    /// Deserialises a hold.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Hold, D::Error> {
        match String::deserialize(d)?.to_ascii_lowercase().as_str() {
            "foh" => Ok(Hold::Foh),
            "zoh" => Ok(Hold::Zoh),
            other => Err(serde::de::Error::custom(format!(
                "hold {other:?}: expected \"foh\" or \"zoh\""
            ))),
        }
    }

    /// FOH, the default.
    pub fn default() -> Hold {
        Hold::Foh
    }
}

/// Serde form of the random road's [`Amplitudes`]: `"deterministic"` or `"rayleigh"`.
pub mod amplitudes_serde {
    use super::*;

    /// The name of `a`.
    pub fn name(a: Amplitudes) -> &'static str {
        match a {
            Amplitudes::Deterministic => "deterministic",
            Amplitudes::Rayleigh => "rayleigh",
        }
    }

    /// Serialises amplitudes.
    pub fn serialize<S: Serializer>(a: &Amplitudes, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(name(*a))
    }

    /// Deserialises amplitudes.
    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> std::result::Result<Amplitudes, D::Error> {
        match String::deserialize(d)?.to_ascii_lowercase().as_str() {
            "deterministic" => Ok(Amplitudes::Deterministic),
            "rayleigh" => Ok(Amplitudes::Rayleigh),
            other => Err(serde::de::Error::custom(format!(
                "amplitudes {other:?}: expected \"deterministic\" or \"rayleigh\""
            ))),
        }
    }

    /// Deterministic, the default.
    pub fn default() -> Amplitudes {
        Amplitudes::Deterministic
    }
}
