//! `ride simulate`: the time response to a bump, pothole, half-sine, sine, ISO 8608 road or measured
//! profile, by exact ZOH/FOH discretisation (ride-time).
use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ride_model::Model;
use ride_time::{
    Amplitudes, Discretised, Excitation, HalfSine, Hold, Metrics, Passage, Profile, RandomRoad,
    RoadSpec, Sine, Summary, Trapezoid,
};
use serde_json::{json, Map, Value};

use super::spectral::{parse_band, speed_m_s, RoadArgs};
use crate::common::{
    ensure_finite, json_opt, positive, print_json, write_atomic, CliError, CliResult, Format,
    ModelArgs,
};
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
    #[arg(long, default_value = "0.5,80")]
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
    /// Write the time series (time_s,road_m,acc_<dof>...) to this CSV
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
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

fn non_negative(flag: &str, value: f64, unit: &str) -> CliResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CliError::input(format!(
            "{flag} {value}: must be a finite number >= 0 {unit}"
        )))
    }
}

/// The excitation, its JSON description and the default duration.
fn build_excitation(args: &SimulateArgs, fs: f64) -> CliResult<(Excitation, Value, f64)> {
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
                let h = positive("--height", args.height.unwrap_or(BUMP_HEIGHT_M), "m")?;
                (Trapezoid::bump(length, h, ramp), "height_m", h)
            } else {
                let d = positive("--depth", args.depth.unwrap_or(POTHOLE_DEPTH_M), "m")?;
                (Trapezoid::pothole(length, d, ramp), "depth_m", d)
            };
            let shape =
                shape.map_err(|e| CliError::input(format!("--excitation {kind:?}: {e}")))?;
            let name = if kind == K::Bump { "bump" } else { "pothole" };
            (
                Excitation::Trapezoid(shape, passage),
                describe(
                    json!({"kind": name, "shape": "trapezoid", "length_m": length, field: value,
                    "ramp_m": ramp, "flat_top_m": length - 2.0 * ramp, "delay_s": delay}),
                ),
                obstacle_duration,
            )
        }
        K::Halfsine => {
            let h = positive("--height", args.height.unwrap_or(BUMP_HEIGHT_M), "m")?;
            let shape =
                HalfSine::new(length, h).map_err(|e| CliError::input(format!("--height: {e}")))?;
            (
                Excitation::HalfSine(shape, passage),
                describe(
                    json!({"kind": "halfsine", "length_m": length, "height_m": h, "delay_s": delay}),
                ),
                obstacle_duration,
            )
        }
        K::Sine => {
            let a = positive(
                "--amplitude",
                args.amplitude.unwrap_or(SINE_AMPLITUDE_M),
                "m",
            )?;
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
                return Err(CliError::input(format!(
                    "--frequency-hz {}: must be below fs/2 = {} Hz (--fs {fs})",
                    sine.frequency_hz(),
                    0.5 * fs
                )));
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
            let spec = RoadSpec {
                psd,
                speed_m_s: v,
                band_hz: (f1, f2),
                seed: args.seed,
                amplitudes: args.amplitudes.amplitudes(),
            };
            let duration = args.duration.unwrap_or(600.0);
            let n = samples(duration, fs)?;
            let road = RandomRoad::synthesise(&spec, fs, n).map_err(|e| {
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
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::input(format!(
                    "--profile {}: cannot read the file: {e}",
                    path.display()
                ))
            })?;
            let profile = Profile::from_csv_str(&text, &path.display().to_string())
                .map_err(|e| CliError::input(format!("--profile {e}")))?;
            let duration = delay + profile.length_m() / v + 3.0;
            let desc = describe(
                json!({"kind": "profile", "file": path.display().to_string(),
                "points": profile.distance_m().len(), "length_m": profile.length_m(), "delay_s": delay,
                "interpolation": "linear; first/last height held outside"}),
            );
            (Excitation::Profile(profile, passage), desc, duration)
        }
    })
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

pub fn run(args: &SimulateArgs) -> CliResult {
    let model: Model = args.model.load()?;
    let fs = positive("--fs", args.fs, "Hz")?;
    let (excitation, description, default_duration) = build_excitation(args, fs)?;
    let duration = positive("--duration", args.duration.unwrap_or(default_duration), "s")?;
    let n = samples(duration, fs)?;
    let settle = non_negative("--settle", args.settle, "s")?;
    let start = (settle * fs).ceil() as usize;
    if start >= n {
        return Err(CliError::input(format!(
            "--settle {settle}: must be less than --duration {duration} s, or no sample is left for the metrics"
        )));
    }
    let hold = args.hold.hold();
    let plan = Discretised::new(&model, fs, hold)
        .map_err(|e| CliError::failure(format!("discretisation of model {}: {e}", model.name())))?;
    let names = model.dof_names();
    let mut metrics = Metrics::new(model.len(), start);
    let mut csv = args.out.as_ref().map(|_| {
        let mut s = String::from("time_s,road_m");
        for d in &names {
            let _ = write!(s, ",acc_{d}");
        }
        s.push('\n');
        s
    });
    let mut finite = true;
    plan.simulate(excitation.samples(fs, n), |s| {
        metrics.observe(&s);
        if let Some(csv) = csv.as_mut() {
            finite &= s.road_m.is_finite() && s.acceleration_m_s2.iter().all(|a| a.is_finite());
            let _ = write!(csv, "{},{}", s.index as f64 / fs, s.road_m);
            for a in s.acceleration_m_s2 {
                let _ = write!(csv, ",{a}");
            }
            csv.push('\n');
        }
    });
    let summary = metrics
        .summary(fs, model.roles())
        .ok_or_else(|| CliError::failure("ride simulate: empty metrics window"))?;
    check_summary(&summary)?;
    if let (Some(path), Some(csv)) = (&args.out, csv) {
        if !finite {
            return Err(CliError::failure(
                "--out: the time series has a non-finite value; nothing was written",
            ));
        }
        write_atomic(path, csv.as_bytes())?;
    }
    match args.format {
        Format::Json => print_json(&json!({
            "model": model.name(),
            "excitation": description,
            "hold": hold.name(),
            "fs_hz": fs,
            "duration_s": duration,
            "settle_s": settle,
            "samples": n,
            "window_samples": summary.samples,
            "max_acceleration_m_s2": per_dof(&names, &summary.max_m_s2),
            "min_acceleration_m_s2": per_dof(&names, &summary.min_m_s2),
            "rms_acceleration_m_s2": per_dof(&names, &summary.rms_m_s2),
            "vdv_unweighted_m_s1_75": per_dof(&names, &summary.vdv_m_s175),
            "crest_factor": per_dof(&names, &summary.crest_factor),
            "road_rms_m": summary.road_rms_m,
            "seat": json_opt(summary.seat),
            "stht": json_opt(summary.stht),
            "weighting": "none",
        })),
        Format::Table => {
            println!(
                "model {}; excitation {}; {} samples at {fs} Hz ({}), metrics over t >= {settle} s ({} samples)",
                model.name(),
                description,
                n,
                hold.name(),
                summary.samples
            );
            println!(
                "{:>4} {:>14} {:>14} {:>14}",
                "dof", "max [m/s2]", "min [m/s2]", "RMS [m/s2]"
            );
            for (d, name) in names.iter().enumerate() {
                println!(
                    "{name:>4} {:>14.6} {:>14.6} {:>14.6}",
                    summary.max_m_s2[d], summary.min_m_s2[d], summary.rms_m_s2[d]
                );
            }
            if let Some(s) = summary.seat {
                println!("SEAT (RMS st / RMS cf) = {s:.6}");
            }
            if let Some(s) = summary.stht {
                println!("STHT (RMS h / RMS st)  = {s:.6}");
            }
        }
    }
    Ok(())
}
