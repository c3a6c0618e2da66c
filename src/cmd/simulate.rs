//! `ride simulate`: the time response to a bump, pothole, half-sine, sine, ISO 8608 road or measured
//! profile, by exact ZOH/FOH discretisation (ride-time).
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ride_iso::{comfort_label, comfort_labels, Weighting, WeightingCurve};
use ride_model::Model;
use ride_time::{
    weight_fft, Amplitudes, Excitation, Extension, HalfSine, Hold, Metrics, Passage, Profile,
    RandomRoad, RoadSpec, Sample, SimulationOptions, Sine, Summary, Trapezoid, WeightedMetrics,
    WeightedSimulation, WeightedSummary, MTVV_INTEGRATION_TIME_S,
};
use serde_json::{json, Map, Value};

use super::spectral::{parse_band, speed_m_s, RoadArgs};
use crate::common::{
    ensure_finite, json_opt, positive, print_json, sampling_rate, show, CliError, CliResult,
    ForceArg, Format, ModelArgs, Num,
};
use crate::output::{OutputPath, TempFile};
use ride_freq::Band;

/// Paper defaults (seed paper, Section 2.2) and ride's documented choices where it is silent.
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

/// The kind of road input.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExcitationKind {
    /// Trapezoid bump (--length, --height, --ramp)
    Bump,
    /// Trapezoid pothole (--length, --depth, --ramp)
    Pothole,
    /// Half-sine bump (--length, --height)
    Halfsine,
    /// Sine y = A sin(2 pi f t) from t = 0 (--amplitude, --frequency-hz or --wavelength)
    Sine,
    /// ISO 8608 random road (--road-class/--gd0/--phi0, --waviness, --seed, --band)
    Road,
    /// Measured profile from CSV distance_m,height_m (or height_mm) (--profile)
    Profile,
}

/// The hold of the road between samples.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum HoldArg {
    /// Road linear between samples (exact for piecewise-linear roads)
    Foh,
    /// Road constant between samples
    Zoh,
}

impl HoldArg {
    pub fn hold(self) -> Hold {
        match self {
            HoldArg::Foh => Hold::Foh,
            HoldArg::Zoh => Hold::Zoh,
        }
    }
}

/// How an ISO 2631-1 weighting is applied to the simulated accelerations.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum WeightingMethod {
    /// Exact FOH discretisation of the weighting's state space, stepped with the simulation
    /// (streaming; oversampled by --oversample auto when fs <= 2 f2)
    Filter,
    /// FFT of the recorded series, times W(j2 pi f), inverse FFT (stores the record)
    Fft,
}

impl WeightingMethod {
    pub fn name(self) -> &'static str {
        match self {
            WeightingMethod::Filter => "filter",
            WeightingMethod::Fft => "fft",
        }
    }
}

/// With `--oversample auto` and a filter weighting whose `f2` is at or above Nyquist, the smallest
/// `K` with `K·fs ≥ AUTO_SIMULATION_RATE_HZ` (4 at 200 Hz); see docs/time-domain.md for the errors.
pub const AUTO_SIMULATION_RATE_HZ: f64 = 800.0;

/// The resolved weighting options shared by `simulate` and `crosscheck`.
#[derive(Debug, Clone, Copy)]
pub struct WeightingChoice {
    pub curve: Option<WeightingCurve>,
    pub method: WeightingMethod,
    pub oversample: usize,
}

/// Parses `--weighting`, `--weighting-method` and `--oversample auto|K` against `fs`.
pub fn weighting_choice(
    weighting: &str,
    method: Option<WeightingMethod>,
    oversample: &str,
    fs: f64,
) -> CliResult<WeightingChoice> {
    let curve = crate::cmd::frf::parse_weighting(weighting)?;
    if curve.is_none() {
        if let Some(m) = method {
            return Err(CliError::input(format!(
                "--weighting-method {}: needs --weighting wb|wc|wd|we|wf|wj|wk (the weighting is none)",
                m.name()
            )));
        }
    }
    let method = method.unwrap_or(WeightingMethod::Filter);
    let max = ride_time::weighting::MAX_OVERSAMPLE;
    let oversample = if oversample.trim().eq_ignore_ascii_case("auto") {
        match curve {
            Some(c) if method == WeightingMethod::Filter && fs <= 2.0 * c.parameters().f2_hz => {
                ((AUTO_SIMULATION_RATE_HZ / fs).ceil() as usize).clamp(1, max)
            }
            _ => 1,
        }
    } else {
        match oversample.trim().parse::<usize>() {
            Ok(k) if (1..=max).contains(&k) => k,
            _ => {
                return Err(CliError::input(format!(
                    "--oversample {oversample}: must be auto or an integer from 1 to {max}"
                )))
            }
        }
    };
    Ok(WeightingChoice {
        curve,
        method,
        oversample,
    })
}

/// The ISO 2631-1 Annex C comfort reaction at the seat surface, as JSON (`None` without that role).
pub fn comfort_json(model: &Model, weighted_rms: &[f64], curve: WeightingCurve) -> Option<Value> {
    let names = model.dof_names();
    model.roles().seat_surface.map(|st| {
        let a = weighted_rms[st];
        json!({
            "value_m_s2": a,
            "dof": names[st],
            "weighting": curve.name(),
            "label": comfort_label(a),
            "labels": comfort_labels(a),
            "scale": "ISO 2631-1:1997 Annex C",
        })
    })
}

/// Amplitudes of the random road's harmonics.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AmplitudesArg {
    /// Fixed by the PSD: the record's RMS equals the band's spectral RMS
    Deterministic,
    /// Rayleigh-distributed (a Gaussian road; RMS matches on average)
    Rayleigh,
}

impl AmplitudesArg {
    pub fn amplitudes(self) -> Amplitudes {
        match self {
            AmplitudesArg::Deterministic => Amplitudes::Deterministic,
            AmplitudesArg::Rayleigh => Amplitudes::Rayleigh,
        }
    }
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Road input
    #[arg(long, value_enum)]
    pub excitation: ExcitationKind,
    /// Bump or half-sine height, m [default: 0.01]
    #[arg(long, value_name = "M")]
    pub height: Option<f64>,
    /// Pothole depth, m [default: 0.04]
    #[arg(long, value_name = "M")]
    pub depth: Option<f64>,
    /// Obstacle base length, m [default: 0.5]
    #[arg(long, value_name = "M")]
    pub length: Option<f64>,
    /// Trapezoid ramp length, m, 0 <= ramp <= length/2; flat top = length - 2 ramp [default: 0.1]
    #[arg(long, value_name = "M")]
    pub ramp: Option<f64>,
    /// Sine amplitude, m [default: 0.005]
    #[arg(long, value_name = "M")]
    pub amplitude: Option<f64>,
    /// Sine frequency, Hz [default: 1]
    #[arg(long, value_name = "HZ", conflicts_with = "wavelength")]
    pub frequency_hz: Option<f64>,
    /// Sine wavelength, m (frequency = speed / wavelength)
    #[arg(long, value_name = "M")]
    pub wavelength: Option<f64>,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Seed of the random road's phases (Xoshiro256++; same seed, same road)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Band F1,F2 (Hz) of the random road, generated over the spatial band [F1/v, F2/v]
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub band: String,
    /// Harmonic amplitudes of the random road
    #[arg(long, value_enum, default_value_t = AmplitudesArg::Deterministic)]
    pub amplitudes: AmplitudesArg,
    /// Measured profile CSV (distance_m,height_m or distance_m,height_mm)
    #[arg(long, value_name = "FILE.csv")]
    pub profile: Option<PathBuf>,
    /// Vehicle speed, km/h [default: 30 for bump, pothole, halfsine, profile; 80 for sine, road]
    #[arg(long, value_name = "V")]
    pub speed_kmh: Option<f64>,
    /// Time at which the tire meets the obstacle's (or profile's) start, s
    #[arg(long, value_name = "S", default_value_t = 0.5)]
    pub delay: f64,
    /// Record length, s [default: 5 for obstacles, 30 for sine, 600 for road, delay + profile + 3 s]
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Sampling rate, Hz
    #[arg(long, value_name = "HZ", default_value_t = 200.0)]
    pub fs: f64,
    /// Road between samples
    #[arg(long, value_enum, default_value_t = HoldArg::Foh)]
    pub hold: HoldArg,
    /// Metrics exclude t < settle, s
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub settle: f64,
    /// ISO 2631-1 weighting of every DOF's acceleration: none, wb, wc, wd, we, wf, wj, wk
    #[arg(long, default_value = "none", value_name = "none|wb|wc|wd|we|wf|wj|wk")]
    pub weighting: String,
    /// How the weighting is applied [default: filter]
    #[arg(long, value_enum)]
    pub weighting_method: Option<WeightingMethod>,
    /// Simulate at K fs and hand out every K-th sample; auto: K = ceil(800 Hz / fs) when a filter
    /// weighting's f2 is at or above fs/2, else 1
    #[arg(long, value_name = "auto|K", default_value = "auto")]
    pub oversample: String,
    /// Write the time series (time_s,road_m,acc_DOF..., with a weighting also acc_w_DOF...) to this CSV
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub force: ForceArg,
}

/// Most simulation steps of one run (a bound on time; the stepping itself streams in constant
/// memory).
pub const MAX_STEPS: usize = 2_000_000_000;

/// Most values a run may hold in memory at once: a synthesised road (one period, made by an
/// inverse FFT) or the record of `--weighting-method fft`. 5·10⁷ values are 0.4 GB, about 1.2 GB
/// with the FFT's buffers; 10 h at 1 kHz is 3.6·10⁷ samples.
pub const MAX_STORED_VALUES: usize = 50_000_000;

/// Largest obstacle height or depth, sine amplitude, m: far beyond any road, small enough that
/// nothing overflows.
pub const MAX_HEIGHT_M: f64 = 10.0;

/// Longest obstacle, m.
pub const MAX_LENGTH_M: f64 = 10_000.0;

/// Refuses a run that would hold more than [`MAX_STORED_VALUES`] values: `samples × channels`
/// values of `what`, for `--duration duration` at `fs`.
pub fn check_stored(
    flag: &str,
    duration: f64,
    fs: f64,
    samples: usize,
    channels: usize,
    what: &str,
) -> CliResult {
    let values = samples as f64 * channels as f64;
    if values > MAX_STORED_VALUES as f64 {
        return Err(CliError::input(format!(
            "{flag} {duration}: {what} would hold {values:.3e} values in memory ({samples} samples x {channels}) at {fs} Hz; \
             at most {MAX_STORED_VALUES:.1e}: shorten the record or lower --fs"
        )));
    }
    Ok(())
}

/// Refuses a flag that the excitation does not use.
fn unused(flag: &str, given: bool, kind: ExcitationKind) -> CliResult {
    if given {
        Err(CliError::input(format!(
            "{flag}: not used by --excitation {}; see ride simulate --help",
            kind.to_possible_value().expect("named").get_name()
        )))
    } else {
        Ok(())
    }
}

pub(crate) fn non_negative(flag: &str, value: f64, unit: &str) -> CliResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CliError::input(format!(
            "{flag} {}: must be a finite number >= 0 {unit}",
            show(value)
        )))
    }
}

/// The excitation, its JSON description and the default duration; a random road is synthesised at
/// the simulation rate `oversample·fs`.
pub(crate) fn build_excitation(
    args: &SimulateArgs,
    fs: f64,
    oversample: usize,
) -> CliResult<(Excitation, Value, f64)> {
    use ExcitationKind as K;
    let kind = args.excitation;
    let obstacle = matches!(kind, K::Bump | K::Pothole | K::Halfsine);
    if !matches!(kind, K::Bump | K::Halfsine) {
        unused("--height", args.height.is_some(), kind)?;
    }
    if kind != K::Pothole {
        unused("--depth", args.depth.is_some(), kind)?;
    }
    if !obstacle {
        unused("--length", args.length.is_some(), kind)?;
    }
    if !matches!(kind, K::Bump | K::Pothole) {
        unused("--ramp", args.ramp.is_some(), kind)?;
    }
    if kind != K::Sine {
        unused("--amplitude", args.amplitude.is_some(), kind)?;
        unused("--frequency-hz", args.frequency_hz.is_some(), kind)?;
        unused("--wavelength", args.wavelength.is_some(), kind)?;
    }
    if kind != K::Road {
        let r = &args.road;
        unused("--road-class", r.road_class.is_some(), kind)?;
        unused("--gd0", r.gd0.is_some(), kind)?;
        unused("--phi0", r.phi0.is_some(), kind)?;
    }
    if kind != K::Profile {
        unused("--profile", args.profile.is_some(), kind)?;
    }
    let default_speed = if matches!(kind, K::Sine | K::Road) {
        80.0
    } else {
        30.0
    };
    let speed_kmh = args.speed_kmh.unwrap_or(default_speed);
    let v = speed_m_s(speed_kmh)?;
    let delay = non_negative("--delay", args.delay, "s")?;
    let passage =
        Passage::new(v, delay).map_err(|e| CliError::input(format!("--speed-kmh/--delay: {e}")))?;
    let length = positive("--length", args.length.unwrap_or(BUMP_LENGTH_M), "m")?;
    let height = |flag: &str, value: f64| -> CliResult<f64> {
        let h = positive(flag, value, "m")?;
        if h > MAX_HEIGHT_M {
            return Err(CliError::input(format!(
                "{flag} {}: must be at most {MAX_HEIGHT_M} m",
                show(value)
            )));
        }
        Ok(h)
    };
    if length > MAX_LENGTH_M {
        return Err(CliError::input(format!(
            "--length {length}: must be at most {MAX_LENGTH_M} m"
        )));
    }
    let ramp = || -> CliResult<f64> {
        let ramp = non_negative("--ramp", args.ramp.unwrap_or(RAMP_M), "m")?;
        if ramp > 0.5 * length {
            return Err(CliError::input(format!(
                "--ramp {ramp}: must be at most half of --length {length} m ({} m), since the flat top is length - 2 ramp",
                0.5 * length
            )));
        }
        Ok(ramp)
    };
    let base = json!({"speed_kmh": speed_kmh, "speed_m_s": v});
    let describe = |extra: Value| {
        let mut m = base.as_object().expect("object").clone();
        for (k, v) in extra.as_object().expect("object") {
            m.insert(k.clone(), v.clone());
        }
        Value::Object(m)
    };
    let obstacle_duration = 5.0;
    Ok(match kind {
        K::Bump | K::Pothole => {
            let ramp = ramp()?;
            let (shape, field, value) = if kind == K::Bump {
                let h = height("--height", args.height.unwrap_or(BUMP_HEIGHT_M))?;
                (Trapezoid::bump(length, h, ramp), "height_m", h)
            } else {
                let d = height("--depth", args.depth.unwrap_or(POTHOLE_DEPTH_M))?;
                (Trapezoid::pothole(length, d, ramp), "depth_m", d)
            };
            let shape =
                shape.map_err(|e| CliError::input(format!("--excitation {kind:?}: {e}")))?;
            let name = if kind == K::Bump { "bump" } else { "pothole" };
            (
                Excitation::Trapezoid(shape, passage),
                describe(
                    json!({"kind": name, "shape": "trapezoid", "length_m": length, field: value,
                    "ramp_m": ramp, "flat_top_m": length - 2.0 * ramp, "delay_s": delay,
                    "input_end_s": delay + length / v}),
                ),
                obstacle_duration,
            )
        }
        K::Halfsine => {
            let h = height("--height", args.height.unwrap_or(BUMP_HEIGHT_M))?;
            let shape =
                HalfSine::new(length, h).map_err(|e| CliError::input(format!("--height: {e}")))?;
            (
                Excitation::HalfSine(shape, passage),
                describe(
                    json!({"kind": "halfsine", "length_m": length, "height_m": h, "delay_s": delay,
                    "input_end_s": delay + length / v}),
                ),
                obstacle_duration,
            )
        }
        K::Sine => {
            let a = height("--amplitude", args.amplitude.unwrap_or(SINE_AMPLITUDE_M))?;
            let sine = match args.wavelength {
                Some(w) => {
                    let w = positive("--wavelength", w, "m")?;
                    Sine::from_wavelength(a, w, v)
                }
                None => Sine::new(
                    a,
                    positive(
                        "--frequency-hz",
                        args.frequency_hz.unwrap_or(SINE_FREQUENCY_HZ),
                        "Hz",
                    )?,
                ),
            }
            .map_err(|e| CliError::input(format!("--excitation sine: {e}")))?;
            if sine.frequency_hz() >= 0.5 * fs {
                return Err(CliError::input(match args.wavelength {
                    Some(w) => format!(
                        "--wavelength {}: gives f = v/wavelength = {:.6e} Hz at {speed_kmh} km/h; must be below fs/2 = {} Hz (--fs {fs})",
                        show(w),
                        sine.frequency_hz(),
                        0.5 * fs
                    ),
                    None => format!(
                        "--frequency-hz {}: must be below fs/2 = {} Hz (--fs {fs})",
                        sine.frequency_hz(),
                        0.5 * fs
                    ),
                }));
            }
            (
                Excitation::Sine(sine),
                describe(
                    json!({"kind": "sine", "amplitude_m": a, "frequency_hz": sine.frequency_hz(),
                    "wavelength_m": v / sine.frequency_hz()}),
                ),
                30.0,
            )
        }
        K::Road => {
            let psd = args.road.require()?;
            let (f1, f2) = match parse_band(&args.band)? {
                Band::Hz { f1_hz, f2_hz } => (f1_hz, f2_hz),
                Band::Full => {
                    return Err(CliError::input(format!(
                        "--band {}: a synthesised road needs a finite band F1,F2 with F2 < fs/2",
                        args.band
                    )))
                }
            };
            if f2 >= 0.5 * fs {
                return Err(CliError::input(format!(
                    "--band {}: F2 = {f2} Hz must be below fs/2 = {} Hz (--fs {fs})",
                    args.band,
                    0.5 * fs
                )));
            }
            let spec = RoadSpec {
                psd,
                speed_m_s: v,
                band_hz: (f1, f2),
                seed: args.seed,
                amplitudes: args.amplitudes.amplitudes(),
            };
            let duration = args.duration.unwrap_or(600.0);
            let n = samples(duration, fs)?;
            check_stored(
                "--duration",
                duration,
                fs * oversample as f64,
                n * oversample,
                1,
                "the synthesised road (one period)",
            )?;
            let road = RandomRoad::synthesise(&spec, fs * oversample as f64, n * oversample)
                .map_err(|e| {
                    CliError::input(format!(
                        "--excitation road (--band {}, --duration {duration}): {e}",
                        args.band
                    ))
                })?;
            let desc = describe(
                json!({"kind": "road", "class": psd.class().map(|c| c.to_string()),
                "gd0_m3": psd.gd0_m3(), "waviness": psd.waviness(), "seed": args.seed,
                "band_hz": [f1, f2], "spatial_band_cycles_per_m": [f1 / v, f2 / v],
                "amplitudes": if spec.amplitudes == Amplitudes::Deterministic { "deterministic" } else { "rayleigh" },
                "harmonics": road.harmonics().len(), "band_rms_m": road.band_mean_square_m2().sqrt(),
                "rng": "Xoshiro256++ seed_from_u64", "periodic_with_record": true}),
            );
            (Excitation::Random(road), desc, 600.0)
        }
        K::Profile => {
            let path = args.profile.as_ref().ok_or_else(|| {
                CliError::input("--profile FILE.csv: required with --excitation profile")
            })?;
            let text = crate::output::read_input(
                "--profile",
                path,
                ride_time::profile::MAX_PROFILE_BYTES,
                "profile",
            )?;
            let profile = Profile::from_csv_str(&text, &path.display().to_string())
                .map_err(|e| CliError::input(format!("--profile {e}")))?;
            if !profile.length_m().is_finite() {
                return Err(CliError::input(format!(
                    "--profile {}: the points span {} m; the distances must span a finite length",
                    path.display(),
                    profile.length_m()
                )));
            }
            let end = delay + profile.length_m() / v;
            let duration = end + PROFILE_TAIL_S;
            let desc = describe(
                json!({"kind": "profile", "file": path.display().to_string(),
                "points": profile.distance_m().len(), "length_m": profile.length_m(), "delay_s": delay,
                "first_height_m": profile.height_m()[0],
                "reference": "heights relative to the first point: the vehicle starts at rest, in static equilibrium there",
                "interpolation": "linear between points",
                "input_end_s": end,
                "extension": format!("before the first point and after the last the road is flat at that point's height; the default --duration adds {PROFILE_TAIL_S} s after the end for the response to decay")}),
            );
            (Excitation::Profile(profile, passage), desc, duration)
        }
    })
}

/// Seconds of flat road after a profile's end in the default `--duration`; a longer record is
/// allowed but warned about (the flat extension dilutes every RMS).
pub const PROFILE_TAIL_S: f64 = 3.0;

/// Checks the record against the passage described by `description` (obstacles and profiles
/// carry `delay_s` and `input_end_s`): the tire must meet the input before the record ends; a
/// profile record that runs more than [`PROFILE_TAIL_S`] past the profile's end gets a warning
/// saying how it is extended.
pub fn check_passage(description: &Value, duration: f64) -> CliResult<Vec<String>> {
    let (Some(delay), Some(end)) = (
        description["delay_s"].as_f64(),
        description["input_end_s"].as_f64(),
    ) else {
        return Ok(Vec::new());
    };
    if delay >= duration {
        return Err(CliError::input(format!(
            "--delay {delay}: the tire meets the {} at {delay} s, after the record ends (--duration {duration} s); \
             the delay must be less than the duration",
            description["kind"].as_str().unwrap_or("input")
        )));
    }
    let mut warnings = Vec::new();
    if description["kind"] == "profile" && duration > end + PROFILE_TAIL_S {
        warnings.push(format!(
            "--duration {duration}: the profile {} ends at {end:.6} s ({} m at {} km/h after --delay {delay} s); \
             the last {:.6} s of the record are flat road at the last height, which dilutes the RMS metrics \
             (the default duration adds {PROFILE_TAIL_S} s)",
            description["file"].as_str().unwrap_or("?"),
            description["length_m"],
            description["speed_kmh"],
            duration - end
        ));
    }
    Ok(warnings)
}

/// `N = round(duration·fs)`, at least 1.
pub fn samples(duration: f64, fs: f64) -> CliResult<usize> {
    let n = (duration * fs).round();
    if !(1.0..=2e9).contains(&n) {
        return Err(CliError::input(format!(
            "--duration {duration}: gives {n} samples at --fs {fs}; need between 1 and 2e9"
        )));
    }
    Ok(n as usize)
}

/// Per-DOF JSON object.
pub fn per_dof(names: &[&str], values: &[f64]) -> Value {
    let mut m = Map::new();
    for (n, v) in names.iter().zip(values) {
        m.insert(n.to_string(), json!(v));
    }
    Value::Object(m)
}

fn check_summary(s: &Summary) -> CliResult {
    ensure_finite(
        "ride simulate",
        s.max_m_s2
            .iter()
            .chain(&s.min_m_s2)
            .chain(&s.rms_m_s2)
            .chain(&s.vdv_m_s175)
            .chain(&s.crest_factor)
            .copied()
            .chain(s.seat)
            .chain(s.stht)
            .chain([s.road_rms_m]),
    )
}

fn check_weighted(s: &WeightedSummary) -> CliResult {
    ensure_finite(
        "ride simulate (weighted)",
        s.rms_m_s2
            .iter()
            .chain(&s.vdv_m_s175)
            .chain(s.mtvv_m_s2.iter().flatten())
            .chain(&s.peak_m_s2)
            .chain(&s.crest_factor)
            .copied()
            .chain(s.seat_percent),
    )
}

/// Why the streamed CSV stopped.
enum RecordFailure {
    /// A non-finite value at this sample.
    NonFinite(usize),
    /// Writing failed.
    Io(std::io::Error),
}

/// What the sink does with every output sample: metrics, weighted metrics and the CSV row,
/// streamed to the temporary output file (constant memory whatever the duration).
struct Recorder {
    fs: f64,
    metrics: Metrics,
    weighted: Option<WeightedMetrics>,
    csv: Option<TempFile>,
    row: String,
    failed: Option<RecordFailure>,
}

impl Recorder {
    fn record(&mut self, sample: &Sample<'_>, weighted: Option<&[f64]>) {
        self.metrics.observe(sample);
        if let (Some(m), Some(w)) = (self.weighted.as_mut(), weighted) {
            m.observe(sample.index, w);
        }
        if let (Some(csv), None) = (self.csv.as_mut(), &self.failed) {
            let acc = sample.acceleration_m_s2;
            let finite = sample.road_m.is_finite()
                && acc
                    .iter()
                    .chain(weighted.unwrap_or(&[]))
                    .all(|a| a.is_finite());
            if !finite {
                self.failed = Some(RecordFailure::NonFinite(sample.index));
                return;
            }
            self.row.clear();
            let _ = write!(
                self.row,
                "{},{}",
                Num(sample.index as f64 / self.fs),
                Num(sample.road_m)
            );
            for a in acc.iter().chain(weighted.unwrap_or(&[])) {
                let _ = write!(self.row, ",{}", Num(*a));
            }
            self.row.push('\n');
            if let Err(e) = csv.write_all(self.row.as_bytes()) {
                self.failed = Some(RecordFailure::Io(e));
            }
        }
    }
}

pub fn run(args: &SimulateArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let model: Model = args.model.load()?;
    let fs = sampling_rate(args.fs)?;
    let choice = weighting_choice(&args.weighting, args.weighting_method, &args.oversample, fs)?;
    let k = choice.oversample;
    let (excitation, description, default_duration) = build_excitation(args, fs, k)?;
    let duration = positive("--duration", args.duration.unwrap_or(default_duration), "s")?;
    let n = samples(duration, fs)?;
    if (n as f64) * (k as f64) > MAX_STEPS as f64 {
        return Err(CliError::input(format!(
            "--oversample {k}: --duration {duration} s at {} Hz needs {} samples; at most {MAX_STEPS:.1e}",
            k as f64 * fs,
            n * k
        )));
    }
    if choice.curve.is_some() && choice.method == WeightingMethod::Fft {
        check_stored(
            "--duration",
            duration,
            fs,
            n,
            2 * model.len(),
            "the record of --weighting-method fft (every DOF, unweighted and weighted)",
        )?;
    }
    let mut warnings = check_passage(&description, duration)?;
    let settle = non_negative("--settle", args.settle, "s")?;
    let start = (settle * fs).ceil() as usize;
    if start >= n {
        return Err(CliError::input(format!(
            "--settle {settle}: must be less than --duration {duration} s, or no sample is left for the metrics"
        )));
    }
    let hold = args.hold.hold();
    let filter_curve = choice
        .curve
        .filter(|_| choice.method == WeightingMethod::Filter);
    let sim = WeightedSimulation::new(
        &model,
        &SimulationOptions {
            fs_hz: fs,
            hold,
            oversample: k,
            weighting: filter_curve,
        },
    )
    .map_err(|e| CliError::failure(format!("discretisation of model {}: {e}", model.name())))?;
    warnings.extend(sim.warnings().iter().map(|w| {
        format!("{w} (ride: --oversample K with K fs > 400 Hz, or --weighting-method fft)")
    }));
    for w in &warnings {
        crate::common::say(&format!("warning: {w}"));
    }
    let names = model.dof_names();
    let dofs = model.len();
    let csv = match &out {
        Some(path) => {
            let mut f = path.create()?;
            let mut header = String::from("time_s,road_m");
            for d in &names {
                let _ = write!(header, ",acc_{d}");
            }
            if choice.curve.is_some() {
                for d in &names {
                    let _ = write!(header, ",acc_w_{d}");
                }
            }
            header.push('\n');
            f.write_all(header.as_bytes()).map_err(|e| f.error(e))?;
            Some(f)
        }
        None => None,
    };
    let mut rec = Recorder {
        fs,
        metrics: Metrics::new(dofs, start),
        weighted: choice
            .curve
            .map(|_| WeightedMetrics::new(dofs, start, fs).expect("fs checked > 0")),
        csv,
        row: String::new(),
        failed: None,
    };
    let fine_fs = sim.simulation_fs_hz();
    let road = excitation.samples(fine_fs, sim.simulation_samples(n));
    match (choice.curve, choice.method) {
        (Some(curve), WeightingMethod::Fft) => {
            // Record the series, weight every DOF in the frequency domain (the record starts from
            // rest: zero-padded), then hand the samples to the metrics.
            let mut road_m = Vec::with_capacity(n);
            let mut acc: Vec<Vec<f64>> = vec![Vec::with_capacity(n); dofs];
            sim.simulate(road, |s, _| {
                road_m.push(s.road_m);
                for (d, &a) in s.acceleration_m_s2.iter().enumerate() {
                    acc[d].push(a);
                }
            });
            let w = Weighting::new(curve);
            let weighted: Vec<Vec<f64>> = acc
                .iter()
                .map(|series| weight_fft(series, fs, &w, Extension::ZeroPadded))
                .collect::<Result<_, _>>()
                .map_err(|e| CliError::failure(format!("--weighting-method fft: {e}")))?;
            let (mut a, mut aw) = (vec![0.0; dofs], vec![0.0; dofs]);
            for (i, &y) in road_m.iter().enumerate() {
                for d in 0..dofs {
                    a[d] = acc[d][i];
                    aw[d] = weighted[d][i];
                }
                let sample = Sample {
                    index: i,
                    road_m: y,
                    acceleration_m_s2: &a,
                    state: &[],
                };
                rec.record(&sample, Some(&aw));
            }
        }
        _ => {
            sim.simulate(road, |s, w| rec.record(&s, w));
        }
    }
    let summary = rec
        .metrics
        .summary(fs, model.roles())
        .ok_or_else(|| CliError::failure("ride simulate: empty metrics window"))?;
    check_summary(&summary)?;
    let weighted = match &rec.weighted {
        Some(m) => {
            let w = m
                .summary(model.roles())
                .ok_or_else(|| CliError::failure("ride simulate: empty metrics window"))?;
            check_weighted(&w)?;
            Some(w)
        }
        None => None,
    };
    if let Some(csv) = rec.csv.take() {
        // A failure drops (and so removes) the temporary file: nothing is written.
        match rec.failed.take() {
            Some(RecordFailure::NonFinite(i)) => {
                return Err(CliError::failure(format!(
                "--out: the time series has a non-finite value at sample {i}; nothing was written"
            )))
            }
            Some(RecordFailure::Io(e)) => return Err(csv.error(e)),
            None => csv.commit()?,
        }
    }
    let comfort = match (choice.curve, &weighted) {
        (Some(c), Some(w)) => comfort_json(&model, &w.rms_m_s2, c),
        _ => None,
    };
    let method = choice.curve.map(|_| choice.method.name());
    match args.format {
        Format::Json => {
            let mut out = json!({
                "model": model.name(),
                "excitation": description,
                "hold": hold.name(),
                "fs_hz": fs,
                "oversample": k,
                "simulation_fs_hz": fine_fs,
                "duration_s": duration,
                "settle_s": settle,
                "samples": n,
                "window_samples": summary.samples,
                "max_acceleration_m_s2": per_dof(&names, &summary.max_m_s2),
                "min_acceleration_m_s2": per_dof(&names, &summary.min_m_s2),
                "rms_acceleration_m_s2": per_dof(&names, &summary.rms_m_s2),
                "vdv_unweighted_m_s1_75": per_dof(&names, &summary.vdv_m_s175),
                "crest_factor": per_dof(&names, &summary.crest_factor),
                "crest_factor_unweighted": per_dof(&names, &summary.crest_factor),
                "road_rms_m": summary.road_rms_m,
                "seat": json_opt(summary.seat),
                "stht": json_opt(summary.stht),
                "weighting": choice.curve.map_or("none", |c| c.name()),
                "weighting_method": method,
                "warnings": warnings,
                "comfort": comfort.clone().unwrap_or(Value::Null),
                "seat_percent": json_opt(weighted.as_ref().and_then(|w| w.seat_percent)),
            });
            if let Some(w) = &weighted {
                let o = out.as_object_mut().expect("object");
                o.insert("weighted_rms_m_s2".into(), per_dof(&names, &w.rms_m_s2));
                o.insert("vdv_m_s1_75".into(), per_dof(&names, &w.vdv_m_s175));
                o.insert(
                    "mtvv_m_s2".into(),
                    w.mtvv_m_s2
                        .as_ref()
                        .map_or(Value::Null, |m| per_dof(&names, m)),
                );
                o.insert(
                    "mtvv_integration".into(),
                    json!({"window": "linear", "tau_s": MTVV_INTEGRATION_TIME_S,
                           "samples": w.mtvv_window_samples}),
                );
                o.insert("weighted_peak_m_s2".into(), per_dof(&names, &w.peak_m_s2));
                // ISO 2631-1 defines the crest factor on the weighted signal.
                o.insert("crest_factor".into(), per_dof(&names, &w.crest_factor));
            }
            print_json(&out)?;
        }
        Format::Table => {
            crate::outln!(
                "model {}; excitation {}; {} samples at {fs} Hz ({}{}), metrics over t >= {settle} s ({} samples)",
                model.name(),
                description,
                n,
                hold.name(),
                if k > 1 {
                    format!(", simulated at {fine_fs} Hz = {k} x fs")
                } else {
                    String::new()
                },
                summary.samples
            );
            crate::outln!(
                "{:>4} {:>14} {:>14} {:>14}",
                "dof",
                "max [m/s2]",
                "min [m/s2]",
                "RMS [m/s2]"
            );
            for (d, name) in names.iter().enumerate() {
                crate::outln!(
                    "{name:>4} {:>14.6} {:>14.6} {:>14.6}",
                    summary.max_m_s2[d],
                    summary.min_m_s2[d],
                    summary.rms_m_s2[d]
                );
            }
            if let Some(s) = summary.seat {
                crate::outln!("SEAT (RMS st / RMS cf) = {s:.6}");
            }
            if let Some(s) = summary.stht {
                crate::outln!("STHT (RMS h / RMS st)  = {s:.6}");
            }
            if let (Some(curve), Some(w)) = (choice.curve, &weighted) {
                crate::outln!(
                    "ISO 2631-1 {curve}-weighted ({}), MTVV over a linear {MTVV_INTEGRATION_TIME_S} s window:",
                    choice.method.name()
                );
                crate::outln!(
                    "{:>4} {:>14} {:>14} {:>14} {:>8}",
                    "dof",
                    "a_w RMS [m/s2]",
                    "VDV [m/s1.75]",
                    "MTVV [m/s2]",
                    "crest"
                );
                for (d, name) in names.iter().enumerate() {
                    let mtvv = w
                        .mtvv_m_s2
                        .as_ref()
                        .map_or("-".to_string(), |m| format!("{:.6}", m[d]));
                    crate::outln!(
                        "{name:>4} {:>14.6} {:>14.6} {:>14} {:>8.3}",
                        w.rms_m_s2[d],
                        w.vdv_m_s175[d],
                        mtvv,
                        w.crest_factor[d]
                    );
                }
                if let Some(p) = w.seat_percent {
                    crate::outln!("SEAT% (Griffin, {curve}-weighted) = {p:.2} %");
                }
                if let Some(c) = &comfort {
                    crate::outln!(
                        "comfort (ISO 2631-1 Annex C, {curve}-weighted RMS at {} = {:.4} m/s2): {}",
                        c["dof"].as_str().unwrap_or("?"),
                        c["value_m_s2"].as_f64().unwrap_or(0.0),
                        c["label"].as_str().unwrap_or("?")
                    );
                }
            }
        }
    }
    Ok(())
}
