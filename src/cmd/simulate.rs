//! `ride simulate`: the time response to a bump, pothole, half-sine, sine, ISO 8608 road or measured
//! profile, by exact ZOH/FOH discretisation. The analysis is `ride_analysis::simulate`; this module
//! holds the flags, their conversion into a `SimulateConfig`, the CSV time series and the printing.
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ride_analysis::road;
use ride_analysis::simulate::{
    ExcitationConfig, ProfileFormat, ProfileSource, SeriesSample, SeriesSink, SimulateConfig,
    Simulation, SineFrequency, BUMP_HEIGHT_M, BUMP_LENGTH_M, POTHOLE_DEPTH_M, RAMP_M,
    SINE_AMPLITUDE_M, SINE_FREQUENCY_HZ,
};
use ride_analysis::{SimulateRequest, Warning};

use super::spectral::{parse_band, RoadArgs};
use crate::common::{
    flag, print_json, say, CliError, CliResult, CsvWriter, ForceArg, Format, ModelArgs,
    ResponseArgs,
};
use crate::flags::{parse_oversample, RandomRoadArgs, SamplingArgs, WeightingMethod};
use crate::output::{OutputPath, TempFile};

/// Where the extremes are read.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeaksArg {
    /// The largest and smallest sample
    Sampled,
    /// Also the exact extremes between the samples (the state is known analytically there)
    Exact,
}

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

#[derive(Args, Debug)]
#[command(mut_arg("road_class", |a| a.help("ISO 8608 class A..H of --excitation road (its geometric mean Gd(n0)); a level (--road-class, --gd0 or --phi0) is required there")))]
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
    #[command(flatten)]
    pub random: RandomRoadArgs,
    /// Band F1,F2 (Hz) of the random road, generated over the spatial band [F1/v, F2/v]
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub band: String,
    /// The extremes: at the samples only, or also the exact extremes of the held-road solution
    /// between them (reported beside the sampled ones)
    #[arg(long, value_enum, default_value_t = PeaksArg::Sampled)]
    pub peaks: PeaksArg,
    /// Measured profile CSV (distance_m,height_m or distance_m,height_mm; other columns ignored)
    #[arg(long, value_name = "FILE.csv")]
    pub profile: Option<PathBuf>,
    /// Field delimiter of the profile: one character, or `tab` [default: the first of , ; tab |
    /// in its header]
    #[arg(long, value_name = "CHAR")]
    pub delimiter: Option<String>,
    /// The profile's distance column, by name (ending in _m or _mm) [default: distance_m|distance_mm]
    #[arg(long, value_name = "NAME")]
    pub distance_column: Option<String>,
    /// The profile's height column, by name (ending in _m or _mm) [default: height_m|height_mm];
    /// a vehicle on two tracks takes two, LEFT,RIGHT
    #[arg(long, value_name = "NAME")]
    pub height_column: Option<String>,
    /// Coherence of a vehicle's two tracks under --excitation road: identical, independent, or
    /// FILE.csv (n_cycles_per_m,coherence); used by models with contacts at two lateral offsets
    #[arg(
        long,
        value_name = "identical|independent|FILE.csv",
        default_value = "identical"
    )]
    pub track_coherence: String,
    /// Vehicle speed, km/h [default: 30 for bump, pothole, halfsine, profile; 80 for sine, road]
    #[arg(long, value_name = "V")]
    pub speed_kmh: Option<f64>,
    /// Time at which the tire meets the obstacle's (or profile's) start, s
    #[arg(long, value_name = "S", default_value_t = 0.5)]
    pub delay: f64,
    /// Record length, s [default: 5 for obstacles, 30 for sine, 600 for road, delay + profile + 3 s]
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub sampling: SamplingArgs,
    /// Metrics exclude t < settle, s
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub settle: f64,
    /// Write the time series (time_s,road_m,acc_DOF_m_s2..., with a weighting also acc_w_DOF_m_s2...)
    /// to this CSV
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub responses: ResponseArgs,
    #[command(flatten)]
    pub force: ForceArg,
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

/// Refuses every flag the chosen excitation does not use.
fn check_unused(args: &SimulateArgs) -> CliResult {
    use ExcitationKind as K;
    let kind = args.excitation;
    if !matches!(kind, K::Bump | K::Halfsine) {
        unused("--height", args.height.is_some(), kind)?;
    }
    if kind != K::Pothole {
        unused("--depth", args.depth.is_some(), kind)?;
    }
    if !matches!(kind, K::Bump | K::Pothole | K::Halfsine) {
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
        unused("--delimiter", args.delimiter.is_some(), kind)?;
        unused("--distance-column", args.distance_column.is_some(), kind)?;
        unused("--height-column", args.height_column.is_some(), kind)?;
    }
    Ok(())
}

/// `--delimiter`: one character, or `tab`.
fn parse_delimiter(text: &str) -> CliResult<char> {
    let mut chars = text.chars();
    match (text, chars.next(), chars.next()) {
        ("tab" | "\\t", _, _) => Ok('\t'),
        (_, Some(c), None) => Ok(c),
        _ => Err(CliError::input(format!(
            "--delimiter {text:?}: one character (e.g. ';'), or tab"
        ))),
    }
}

/// The excitation the flags describe, with the paper's defaults for what is not given.
fn excitation(args: &SimulateArgs) -> CliResult<ExcitationConfig> {
    use ExcitationKind as K;
    let length_m = args.length.unwrap_or(BUMP_LENGTH_M);
    let ramp_m = args.ramp.unwrap_or(RAMP_M);
    Ok(match args.excitation {
        K::Bump => ExcitationConfig::Bump {
            length_m,
            height_m: args.height.unwrap_or(BUMP_HEIGHT_M),
            ramp_m,
        },
        K::Pothole => ExcitationConfig::Pothole {
            length_m,
            depth_m: args.depth.unwrap_or(POTHOLE_DEPTH_M),
            ramp_m,
        },
        K::Halfsine => ExcitationConfig::HalfSine {
            length_m,
            height_m: args.height.unwrap_or(BUMP_HEIGHT_M),
        },
        K::Sine => ExcitationConfig::Sine {
            amplitude_m: args.amplitude.unwrap_or(SINE_AMPLITUDE_M),
            frequency: match args.wavelength {
                Some(w) => SineFrequency::Wavelength(w),
                None => SineFrequency::Hz(args.frequency_hz.unwrap_or(SINE_FREQUENCY_HZ)),
            },
        },
        K::Road => ExcitationConfig::Road {
            road: args.road.config()?,
            band: parse_band(&args.band)?,
            seed: args.random.seed,
            amplitudes: args.random.amplitudes.amplitudes(),
        },
        K::Profile => ExcitationConfig::Profile {
            profile: ProfileSource::File(args.profile.clone().ok_or_else(|| {
                CliError::input("--profile FILE.csv: required with --excitation profile")
            })?),
            format: ProfileFormat {
                delimiter: args.delimiter.as_deref().map(parse_delimiter).transpose()?,
                distance_column: args.distance_column.clone(),
                height_column: args.height_column.clone(),
            },
        },
    })
}

impl TryFrom<&SimulateArgs> for SimulateConfig {
    type Error = CliError;

    fn try_from(args: &SimulateArgs) -> CliResult<Self> {
        check_unused(args)?;
        Ok(SimulateConfig {
            excitation: excitation(args)?,
            speed_kmh: args.speed_kmh,
            delay_s: args.delay,
            duration_s: args.duration,
            fs_hz: args.sampling.fs,
            hold: args.sampling.hold.hold(),
            settle_s: args.settle,
            weighting: road::parse_weighting("weighting", &args.sampling.weighting)?,
            weighting_method: args.sampling.weighting_method.map(WeightingMethod::method),
            oversample: parse_oversample(&args.sampling.oversample)?,
            responses: args.responses.responses.clone(),
            track_coherence: ride_analysis::tracks::TrackCoherence::parse(&args.track_coherence),
        })
    }
}

/// The flags of a study's simulate analysis, validated as `ride simulate` validates them.
impl TryFrom<&SimulateArgs> for SimulateRequest {
    type Error = CliError;

    fn try_from(args: &SimulateArgs) -> CliResult<Self> {
        refuse_in_a_study(args)?;
        Ok(SimulateRequest::new(&SimulateConfig::try_from(args)?)?)
    }
}

/// The flags a study's simulate analysis refuses: `--out` (the study writes its own) and `--peaks
/// exact` (a study takes the sampled extremes).
pub fn refuse_in_a_study(args: &SimulateArgs) -> CliResult {
    if let Some(out) = &args.out {
        return Err(CliError::input(format!(
            "--out {}: a study's simulate analysis writes no time series; give --out to the study",
            out.display()
        )));
    }
    if args.peaks == PeaksArg::Exact {
        return Err(CliError::input(
            "--peaks exact: a study's simulate analysis takes the sampled extremes; \
             allowed: sampled (run ride simulate --peaks exact for one model)",
        ));
    }
    Ok(())
}

/// Why the streamed CSV stopped.
enum CsvFailure {
    /// A non-finite value at this sample.
    NonFinite(usize),
    /// Writing failed.
    Io(std::io::Error),
}

/// The time series streamed to the temporary output file, row by row (constant memory whatever
/// the duration); the first failure stops the writing.
pub struct CsvSeries {
    csv: CsvWriter<TempFile>,
    /// Rows not yet written (formatted a block at a time on every core).
    block: Vec<f64>,
    width: usize,
    failed: Option<CsvFailure>,
}

/// Rows formatted together before they are written.
const BLOCK_ROWS: usize = 8192;

impl CsvSeries {
    /// A file that starts with the header `columns`.
    pub fn new(path: &OutputPath, columns: &[String]) -> CliResult<Self> {
        let mut csv = CsvWriter::numeric(path.create()?);
        csv.text_row(columns).map_err(|e| csv.get_ref().error(e))?;
        Ok(CsvSeries {
            csv,
            block: Vec::with_capacity(BLOCK_ROWS * columns.len()),
            width: columns.len(),
            failed: None,
        })
    }

    /// Publishes the file, or (after a failure) drops and so removes it: nothing is written.
    pub fn commit(mut self) -> CliResult {
        match self.failed {
            Some(CsvFailure::NonFinite(i)) => Err(CliError::failure(format!(
                "--out: the time series has a non-finite value at sample {i}; nothing was written"
            ))),
            Some(CsvFailure::Io(e)) => Err(self.csv.get_ref().error(e)),
            None => {
                self.csv
                    .number_rows(&self.block, self.width)
                    .and_then(|()| self.csv.flush())
                    .map_err(|e| self.csv.get_ref().error(e))?;
                let file = self.csv.into_inner().map_err(crate::output::stdout_error)?;
                file.commit()
            }
        }
    }
}

impl SeriesSink for CsvSeries {
    fn sample(&mut self, s: &SeriesSample<'_>) {
        if self.failed.is_some() {
            return;
        }
        let weighted = s.weighted_m_s2.unwrap_or(&[]);
        let values = s
            .acceleration_m_s2
            .iter()
            .chain(weighted)
            .chain(s.responses);
        if !(s.road_m.is_finite() && values.clone().all(|a| a.is_finite())) {
            self.failed = Some(CsvFailure::NonFinite(s.index));
            return;
        }
        self.block.push(s.time_s);
        self.block.push(s.road_m);
        self.block.extend_from_slice(s.acceleration_m_s2);
        self.block.extend_from_slice(weighted);
        self.block.extend_from_slice(s.responses);
        if self.block.len() >= BLOCK_ROWS * self.width {
            if let Err(e) = self.csv.number_rows(&self.block, self.width) {
                self.failed = Some(CsvFailure::Io(e));
            }
            self.block.clear();
        }
    }
}

/// Prints every warning on stderr (`warning: …`, fields named as flags).
pub fn say_warnings(warnings: &[Warning]) {
    for w in warnings {
        say(&format!("warning: {}", w.message(&flag)));
    }
}

/// A report as JSON, its `warnings` named as flags.
pub fn report_json(report: &impl serde::Serialize, warnings: &[Warning]) -> serde_json::Value {
    let mut v = serde_json::to_value(report).expect("plain JSON");
    v["warnings"] = warnings.iter().map(|w| w.message(&flag)).collect();
    v
}

pub fn run(args: &SimulateArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let model = args.model.load()?;
    let config = SimulateConfig::try_from(args)?;
    let simulation =
        Simulation::new(&model, &config)?.with_exact_peaks(args.peaks == PeaksArg::Exact);
    say_warnings(simulation.warnings());
    let report = match &out {
        Some(path) => {
            let mut csv = CsvSeries::new(path, &simulation.columns())?;
            let report = simulation.run(&mut csv)?;
            csv.commit()?;
            report
        }
        None => simulation.run(&mut ())?,
    };
    match args.format {
        Format::Json => print_json(&report_json(&report, &report.warnings)),
        Format::Table => crate::common::print_text(&report.table()),
    }
}
