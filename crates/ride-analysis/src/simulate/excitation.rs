//! The road input of a simulation: what a user asks ([`ExcitationConfig`]), built into a
//! [`ride_time::Excitation`] with the description every report carries ([`ExcitationReport`]) and
//! the record's default duration; and the checks of the record against the passage
//! ([`check_passage`]).
use std::path::PathBuf;

use ride_freq::Band;
use ride_time::{
    Amplitudes, Excitation, HalfSine, Passage, Profile, RandomRoad, RoadSpec, Sine, Trapezoid,
};
use serde::{Deserialize, Serialize};

use super::describe::{
    ExcitationReport, HalfSineReport, ProfileReport, RoadExcitationReport, SineReport,
    TrapezoidReport,
};
use crate::error::{AnalysisError, Result};
use crate::message::{json_number, Phrase, Warning};
use crate::number::show;
use crate::road::{band_serde, non_negative, positive, speed_m_s, RoadConfig};
use crate::sampling::{amplitudes_serde, check_stored, samples};

/// Bump length, m (seed paper, Section 2.2.1).
pub const BUMP_LENGTH_M: f64 = 0.5;
/// Bump height, m (paper).
pub const BUMP_HEIGHT_M: f64 = 0.01;
/// Pothole depth, m (paper).
pub const POTHOLE_DEPTH_M: f64 = 0.04;
/// Ramp of the trapezoids, m (not in the paper: ride's choice, flat top 0.3 m).
pub const RAMP_M: f64 = 0.1;
/// Sine amplitude, m (paper).
pub const SINE_AMPLITUDE_M: f64 = 0.005;
/// Sine frequency, Hz (not in the paper: ride's choice).
pub const SINE_FREQUENCY_HZ: f64 = 1.0;
/// Largest obstacle height or depth, sine amplitude, m: far beyond any road, small enough that
/// nothing overflows.
pub const MAX_HEIGHT_M: f64 = 10.0;
/// Longest obstacle, m.
pub const MAX_LENGTH_M: f64 = 10_000.0;
/// Seconds of flat road after a profile's end in the default duration; a longer record is
/// allowed but warned about (the flat extension dilutes every RMS).
pub const PROFILE_TAIL_S: f64 = 3.0;
/// Record length of an obstacle passage by default, s.
pub const OBSTACLE_DURATION_S: f64 = 5.0;
/// Record length of a sine by default, s.
pub const SINE_DURATION_S: f64 = 30.0;
/// Record length of a random road by default, s.
pub const ROAD_DURATION_S: f64 = 600.0;

/// The frequency of a sine road.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SineFrequency {
    /// In Hz.
    Hz(f64),
    /// By wavelength, m: `f = v/λ`.
    #[serde(rename = "wavelength_m")]
    Wavelength(f64),
}

impl Default for SineFrequency {
    fn default() -> Self {
        SineFrequency::Hz(SINE_FREQUENCY_HZ)
    }
}

/// How a profile's CSV is read (`ride_time::ProfileOptions`): the defaults find the delimiter
/// and the `distance_m|mm`, `height_m|mm` columns from the header.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileFormat {
    /// The field delimiter (`None`: the first of `,` `;` tab `|` in the header).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<char>,
    /// The distance column's name, ending in `_m` or `_mm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_column: Option<String>,
    /// The height column's name, ending in `_m` or `_mm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_column: Option<String>,
}

impl ProfileFormat {
    /// Whether every field is the default.
    pub fn is_default(&self) -> bool {
        *self == ProfileFormat::default()
    }

    /// The reader's options.
    pub fn options(&self) -> ride_time::ProfileOptions {
        ride_time::ProfileOptions {
            delimiter: self.delimiter,
            distance_column: self.distance_column.clone(),
            height_column: self.height_column.clone(),
        }
    }
}

/// Where a measured profile comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileSource {
    /// A CSV file `distance_m|distance_mm,height_m|height_mm`.
    File(PathBuf),
    /// CSV text; `origin` names it in messages and reports.
    Csv {
        /// The CSV text.
        text: String,
        /// What to call it (a path, `<string>`).
        origin: String,
    },
}

/// The road input (`kind` in configs), with the seed paper's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationConfig {
    /// A trapezoid bump: ramp up over `ramp_m`, flat top `length_m − 2·ramp_m`, ramp down.
    Bump {
        /// Base length, m.
        #[serde(default = "bump_length")]
        length_m: f64,
        /// Height, m.
        #[serde(default = "bump_height")]
        height_m: f64,
        /// Ramp, m (`0 ≤ ramp ≤ length/2`).
        #[serde(default = "ramp")]
        ramp_m: f64,
    },
    /// A trapezoid pothole.
    Pothole {
        /// Base length, m.
        #[serde(default = "bump_length")]
        length_m: f64,
        /// Depth, m.
        #[serde(default = "pothole_depth")]
        depth_m: f64,
        /// Ramp, m.
        #[serde(default = "ramp")]
        ramp_m: f64,
    },
    /// A half-sine bump `h·sin(πs/L)`.
    #[serde(rename = "halfsine")]
    HalfSine {
        /// Length, m.
        #[serde(default = "bump_length")]
        length_m: f64,
        /// Height, m.
        #[serde(default = "bump_height")]
        height_m: f64,
    },
    /// A sine `A·sin(2πft)` from `t = 0`.
    Sine {
        /// Amplitude, m.
        #[serde(default = "sine_amplitude")]
        amplitude_m: f64,
        /// Frequency or wavelength.
        #[serde(default)]
        frequency: SineFrequency,
    },
    /// An ISO 8608 random road, periodic with the record.
    Road {
        /// The road; a level is required.
        #[serde(default)]
        road: RoadConfig,
        /// The temporal band `[f1, f2]`, Hz (generated over `[f1/v, f2/v]` cycles/m).
        #[serde(with = "band_serde", default = "road_band")]
        band: Band,
        /// Seed of the random phases.
        #[serde(default = "one")]
        seed: u64,
        /// Harmonic amplitudes.
        #[serde(with = "amplitudes_serde", default = "amplitudes_serde::default")]
        amplitudes: Amplitudes,
    },
    /// A measured profile, linear between points, relative to its first point.
    Profile {
        /// The CSV.
        profile: ProfileSource,
        /// How to read it (delimiter, columns); omitted when the header says everything.
        #[serde(default, skip_serializing_if = "ProfileFormat::is_default")]
        format: ProfileFormat,
    },
}

fn bump_length() -> f64 {
    BUMP_LENGTH_M
}
fn bump_height() -> f64 {
    BUMP_HEIGHT_M
}
fn pothole_depth() -> f64 {
    POTHOLE_DEPTH_M
}
fn ramp() -> f64 {
    RAMP_M
}
fn sine_amplitude() -> f64 {
    SINE_AMPLITUDE_M
}
fn road_band() -> Band {
    Band::DEFAULT
}
fn one() -> u64 {
    1
}

impl ExcitationConfig {
    /// The default speed of this input, km/h: 80 for the sine and the road, 30 otherwise (seed
    /// paper, Section 3.1).
    pub fn default_speed_kmh(&self) -> f64 {
        match self {
            ExcitationConfig::Sine { .. } | ExcitationConfig::Road { .. } => 80.0,
            _ => 30.0,
        }
    }

    /// The name of the kind (`bump`, `pothole`, `halfsine`, `sine`, `road`, `profile`).
    pub fn kind(&self) -> &'static str {
        match self {
            ExcitationConfig::Bump { .. } => "bump",
            ExcitationConfig::Pothole { .. } => "pothole",
            ExcitationConfig::HalfSine { .. } => "halfsine",
            ExcitationConfig::Sine { .. } => "sine",
            ExcitationConfig::Road { .. } => "road",
            ExcitationConfig::Profile { .. } => "profile",
        }
    }
}

/// An excitation ready to sample, its description and the record's default duration (s).
#[derive(Debug, Clone)]
pub struct BuiltExcitation {
    /// What the simulation samples.
    pub excitation: Excitation,
    /// What reports say of it.
    pub report: ExcitationReport,
    /// The duration used when none is given, s.
    pub default_duration_s: f64,
}

/// What building an excitation needs besides its config.
#[derive(Debug, Clone, Copy)]
pub struct Passing {
    /// Speed, km/h (`None`: the kind's default).
    pub speed_kmh: Option<f64>,
    /// When the tire meets an obstacle or profile, s.
    pub delay_s: f64,
    /// The requested record length, s (a random road is synthesised over it).
    pub duration_s: Option<f64>,
    /// Output rate, Hz.
    pub fs_hz: f64,
    /// Oversampling factor: a random road is synthesised at `oversample·fs`.
    pub oversample: usize,
}

fn height(field: &'static str, value: f64) -> Result<f64> {
    let h = positive(field, value, "m")?;
    if h > MAX_HEIGHT_M {
        return Err(AnalysisError::invalid(
            field,
            show(value),
            format!("must be at most {MAX_HEIGHT_M} m"),
        ));
    }
    Ok(h)
}

fn length(value: f64) -> Result<f64> {
    let length = positive("length_m", value, "m")?;
    if length > MAX_LENGTH_M {
        return Err(AnalysisError::invalid(
            "length_m",
            length.to_string(),
            format!("must be at most {MAX_LENGTH_M} m"),
        ));
    }
    Ok(length)
}

fn ramp_of(ramp_m: f64, length_m: f64) -> Result<f64> {
    let ramp = non_negative("ramp_m", ramp_m, "m")?;
    if ramp > 0.5 * length_m {
        return Err(AnalysisError::RampTooLong {
            ramp_m: ramp,
            length_m,
        });
    }
    Ok(ramp)
}

fn shape_error(kind: &'static str) -> impl Fn(ride_time::ExcitationError) -> AnalysisError {
    move |source| AnalysisError::Excitation {
        field: "excitation",
        value: kind.to_string(),
        source,
    }
}

/// Builds the excitation `config` describes, at `passing`.
pub fn build(config: &ExcitationConfig, passing: &Passing) -> Result<BuiltExcitation> {
    let speed_kmh = passing
        .speed_kmh
        .unwrap_or_else(|| config.default_speed_kmh());
    let v = speed_m_s(speed_kmh)?;
    let delay = non_negative("delay_s", passing.delay_s, "s")?;
    let passage = Passage::new(v, delay).map_err(|source| AnalysisError::Excitation {
        field: "speed_kmh",
        value: show(speed_kmh),
        source,
    })?;
    let at = Speed {
        kmh: speed_kmh,
        m_s: v,
    };
    match config {
        ExcitationConfig::Bump { .. } | ExcitationConfig::Pothole { .. } => {
            trapezoid(config, passage, at)
        }
        ExcitationConfig::HalfSine { length_m, height_m } => {
            let length = length(*length_m)?;
            let h = height("height_m", *height_m)?;
            let shape = HalfSine::new(length, h).map_err(shape_error("halfsine"))?;
            Ok(BuiltExcitation {
                excitation: Excitation::HalfSine(shape, passage),
                report: ExcitationReport::HalfSine(HalfSineReport {
                    speed_kmh,
                    speed_m_s: v,
                    kind: "halfsine",
                    length_m: length,
                    height_m: h,
                    delay_s: delay,
                    input_end_s: delay + length / v,
                }),
                default_duration_s: OBSTACLE_DURATION_S,
            })
        }
        ExcitationConfig::Sine {
            amplitude_m,
            frequency,
        } => sine(*amplitude_m, *frequency, at, passing.fs_hz),
        ExcitationConfig::Road {
            road,
            band,
            seed,
            amplitudes,
        } => random_road(road, *band, *seed, *amplitudes, at, passing),
        ExcitationConfig::Profile { profile, format } => {
            measured_profile(profile, format, passage, at)
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Speed {
    kmh: f64,
    m_s: f64,
}

fn trapezoid(config: &ExcitationConfig, passage: Passage, at: Speed) -> Result<BuiltExcitation> {
    let (length_m, ramp_m) = match config {
        ExcitationConfig::Bump {
            length_m, ramp_m, ..
        }
        | ExcitationConfig::Pothole {
            length_m, ramp_m, ..
        } => (*length_m, *ramp_m),
        _ => unreachable!("a trapezoid"),
    };
    let length = length(length_m)?;
    let ramp = ramp_of(ramp_m, length)?;
    let (shape, kind, height_m, depth_m) = match config {
        ExcitationConfig::Bump { height_m, .. } => {
            let h = height("height_m", *height_m)?;
            (Trapezoid::bump(length, h, ramp), "bump", Some(h), None)
        }
        ExcitationConfig::Pothole { depth_m, .. } => {
            let d = height("depth_m", *depth_m)?;
            (
                Trapezoid::pothole(length, d, ramp),
                "pothole",
                None,
                Some(d),
            )
        }
        _ => unreachable!("a trapezoid"),
    };
    let shape = shape.map_err(shape_error(kind))?;
    let delay = passage.delay_s();
    Ok(BuiltExcitation {
        excitation: Excitation::Trapezoid(shape, passage),
        report: ExcitationReport::Trapezoid(TrapezoidReport {
            speed_kmh: at.kmh,
            speed_m_s: at.m_s,
            kind,
            shape: "trapezoid",
            length_m: length,
            height_m,
            depth_m,
            ramp_m: ramp,
            flat_top_m: length - 2.0 * ramp,
            delay_s: delay,
            input_end_s: delay + length / at.m_s,
        }),
        default_duration_s: OBSTACLE_DURATION_S,
    })
}

fn sine(amplitude_m: f64, frequency: SineFrequency, at: Speed, fs: f64) -> Result<BuiltExcitation> {
    let a = height("amplitude_m", amplitude_m)?;
    let sine = match frequency {
        SineFrequency::Wavelength(w) => {
            Sine::from_wavelength(a, positive("wavelength_m", w, "m")?, at.m_s)
        }
        SineFrequency::Hz(f) => Sine::new(a, positive("frequency_hz", f, "Hz")?),
    }
    .map_err(shape_error("sine"))?;
    let f = sine.frequency_hz();
    if f >= 0.5 * fs {
        return Err(match frequency {
            SineFrequency::Wavelength(w) => AnalysisError::conflict(
                "wavelength_m",
                show(w),
                format!(
                    "gives f = v/wavelength = {f:.6e} Hz at {} km/h; must be below fs/2 = {} Hz",
                    at.kmh,
                    0.5 * fs
                ),
                "fs_hz",
                fs.to_string(),
            ),
            SineFrequency::Hz(_) => AnalysisError::conflict(
                "frequency_hz",
                f.to_string(),
                format!("must be below fs/2 = {} Hz", 0.5 * fs),
                "fs_hz",
                fs.to_string(),
            ),
        });
    }
    Ok(BuiltExcitation {
        excitation: Excitation::Sine(sine),
        report: ExcitationReport::Sine(SineReport {
            speed_kmh: at.kmh,
            speed_m_s: at.m_s,
            kind: "sine",
            amplitude_m: a,
            frequency_hz: f,
            wavelength_m: at.m_s / f,
        }),
        default_duration_s: SINE_DURATION_S,
    })
}

/// The finite band `[f1, f2]` of a synthesised road, with `f2 < fs/2`; `purpose` says what needs
/// it when the band is `full`.
pub(crate) fn synthesis_band(band: Band, fs: f64, purpose: &str) -> Result<(f64, f64)> {
    let (f1, f2) = match band {
        Band::Hz { f1_hz, f2_hz } => (f1_hz, f2_hz),
        Band::Full => {
            return Err(AnalysisError::invalid(
                "band",
                "full",
                format!("{purpose} needs a finite band F1,F2 with F2 < fs/2"),
            ))
        }
    };
    if f2 >= 0.5 * fs {
        return Err(AnalysisError::conflict(
            "band",
            format!("{f1},{f2}"),
            format!("F2 = {f2} Hz must be below fs/2 = {} Hz", 0.5 * fs),
            "fs_hz",
            fs.to_string(),
        ));
    }
    Ok((f1, f2))
}

fn random_road(
    road: &RoadConfig,
    band: Band,
    seed: u64,
    amplitudes: Amplitudes,
    at: Speed,
    passing: &Passing,
) -> Result<BuiltExcitation> {
    let psd = road.require()?;
    let (f1, f2) = synthesis_band(band, passing.fs_hz, "a synthesised road")?;
    let spec = RoadSpec {
        psd,
        speed_m_s: at.m_s,
        band_hz: (f1, f2),
        seed,
        amplitudes,
    };
    let duration = passing.duration_s.unwrap_or(ROAD_DURATION_S);
    let n = samples(duration, passing.fs_hz)?;
    let k = passing.oversample;
    let fine_fs = passing.fs_hz * k as f64;
    check_stored(
        duration,
        fine_fs,
        n * k,
        1,
        "the synthesised road (one period)",
    )?;
    let synthesised =
        RandomRoad::synthesise(&spec, fine_fs, n * k).map_err(|e| AnalysisError::Rule {
            field: "excitation",
            message: Phrase::field("excitation")
                .then(" road (")
                .and("band")
                .then(format!(" {f1},{f2}, "))
                .and("duration_s")
                .then(format!(" {duration}): {e}")),
        })?;
    let report = RoadExcitationReport {
        speed_kmh: at.kmh,
        speed_m_s: at.m_s,
        kind: "road",
        class: psd.class().map(|c| c.to_string()),
        gd0_m3: psd.gd0_m3(),
        waviness: psd.waviness(),
        seed,
        band_hz: [f1, f2],
        spatial_band_cycles_per_m: [f1 / at.m_s, f2 / at.m_s],
        amplitudes: amplitudes_serde::name(amplitudes),
        harmonics: synthesised.harmonic_count(),
        band_rms_m: synthesised.band_mean_square_m2().sqrt(),
        rng: "Xoshiro256++ seed_from_u64",
        periodic_with_record: true,
    };
    Ok(BuiltExcitation {
        excitation: Excitation::Random(synthesised),
        report: ExcitationReport::Road(report),
        default_duration_s: ROAD_DURATION_S,
    })
}

fn measured_profile(
    source: &ProfileSource,
    format: &ProfileFormat,
    passage: Passage,
    at: Speed,
) -> Result<BuiltExcitation> {
    let (text, name) = match source {
        ProfileSource::File(path) => (
            crate::input::read_text(
                "profile",
                path,
                ride_time::profile::MAX_PROFILE_BYTES,
                "profile",
            )?,
            path.display().to_string(),
        ),
        ProfileSource::Csv { text, origin } => (text.clone(), origin.clone()),
    };
    let profile =
        Profile::from_csv_with(&text, &name, &format.options()).map_err(AnalysisError::Profile)?;
    if !profile.length_m().is_finite() {
        return Err(AnalysisError::invalid(
            "profile",
            name,
            format!(
                "the points span {} m; the distances must span a finite length",
                profile.length_m()
            ),
        ));
    }
    let delay = passage.delay_s();
    let end = delay + profile.length_m() / at.m_s;
    let report = ProfileReport {
        speed_kmh: at.kmh,
        speed_m_s: at.m_s,
        kind: "profile",
        file: name,
        points: profile.distance_m().len(),
        length_m: profile.length_m(),
        delay_s: delay,
        first_height_m: profile.height_m()[0],
        reference: "heights relative to the first point: the vehicle starts at rest, in static equilibrium there",
        interpolation: "linear between points",
        input_end_s: end,
        extension: format!(
            "before the first point and after the last the road is flat at that point's height; \
             the default --duration adds {PROFILE_TAIL_S} s after the end for the response to decay"
        ),
    };
    Ok(BuiltExcitation {
        excitation: Excitation::Profile(profile, passage),
        report: ExcitationReport::Profile(report),
        default_duration_s: end + PROFILE_TAIL_S,
    })
}

/// Checks the record against the passage `report` describes (obstacles and profiles): the tire
/// must meet the input before the record ends; a profile record that runs more than
/// [`PROFILE_TAIL_S`] past the profile's end gets a warning saying how it is extended.
pub fn check_passage(report: &ExcitationReport, duration: f64) -> Result<Vec<Warning>> {
    let Some((delay, end)) = report.passage() else {
        return Ok(Vec::new());
    };
    if delay >= duration {
        return Err(AnalysisError::rule(
            "delay_s",
            delay.to_string(),
            Phrase::text(format!(
                "the tire meets the {} at {delay} s, after the record ends (",
                report.kind()
            ))
            .and("duration_s")
            .then(format!(
                " {duration} s); the delay must be less than the duration"
            )),
        ));
    }
    let mut warnings = Vec::new();
    if let ExcitationReport::Profile(p) = report {
        if duration > end + PROFILE_TAIL_S {
            warnings.push(Warning(
                Phrase::field("duration_s")
                    .then(format!(
                        " {duration}: the profile {} ends at {end:.6} s ({} m at {} km/h after ",
                        p.file,
                        json_number(p.length_m),
                        json_number(p.speed_kmh)
                    ))
                    .and("delay_s")
                    .then(format!(
                        " {delay} s); the last {:.6} s of the record are flat road at the last height, \
                         which dilutes the RMS metrics (the default duration adds {PROFILE_TAIL_S} s)",
                        duration - end
                    )),
            ));
        }
    }
    Ok(warnings)
}
