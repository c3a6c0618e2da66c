//! `ride crosscheck`: the time domain (ride-time) against the frequency domain (ride-freq) on the
//! same ISO 8608 road, DOF by DOF. The comparison is `ride_analysis::crosscheck` (how the two sides
//! are matched is documented there and in docs/time-domain.md); this module holds the flags, their
//! conversion into a `CrosscheckConfig`, the `--psd-out` file and the printing.
use std::path::PathBuf;

use clap::Args;
use ride_analysis::crosscheck::{Crosscheck, CrosscheckConfig, PsdComparison};
use ride_analysis::road;

use super::simulate::{report_json, say_warnings};
use super::spectral::{parse_band, RoadArgs};
use crate::common::{
    ensure_finite, print_json, CliError, CliResult, CsvWriter, ForceArg, Format, ModelArgs,
    ResponseArgs,
};
use crate::flags::{parse_oversample, RandomRoadArgs, SamplingArgs, WeightingMethod};
use crate::output::OutputPath;

#[derive(Args, Debug)]
#[command(
    mut_arg("weighting", |a| a.help("ISO 2631-1 weighting of both sides: none, wb, wc, wd, we, wf, wj, wk")),
    mut_arg("weighting_method", |a| a.help("How the time side is weighted [default: filter]; fft weights the measured period (circular)")),
    mut_arg("oversample", |a| a.help("Simulate at K fs and measure every K-th sample; auto: K = ceil(800 Hz / fs) when a filter weighting's f2 is at or above fs/2, else 1")),
    mut_arg("seed", |a| a.help("Seed of the road's random phases (Xoshiro256++; same seed, same road)")),
    mut_arg("road_class", |a| a.help("ISO 8608 class A..H (its geometric mean Gd(n0)); a level (--road-class, --gd0 or --phi0) is required")),
)]
pub struct CrosscheckArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Vehicle speed, km/h (required)
    #[arg(long, value_name = "V")]
    pub speed_kmh: Option<f64>,
    /// Record length (one period of the synthesised road), s
    #[arg(long, value_name = "S", default_value_t = 600.0)]
    pub duration: f64,
    #[command(flatten)]
    pub random: RandomRoadArgs,
    /// Band F1,F2 in Hz: spectral RMS from F1 to F2, road generated from F1/v to F2/v cycles/m
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub band: String,
    #[command(flatten)]
    pub sampling: SamplingArgs,
    /// Warm-up before the measured period, s [default: until the transient from rest is < 1e-9]
    #[arg(long, value_name = "S")]
    pub settle: Option<f64>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the Welch and the analytic PSD of the road and of every DOF side by side to this CSV
    #[arg(long, value_name = "FILE.csv")]
    pub psd_out: Option<PathBuf>,
    /// Welch segment length in samples (even), for --psd-out
    #[arg(long, value_name = "N", default_value_t = 4096)]
    pub welch_segment: usize,
    /// Coherence of a vehicle's two tracks on both sides: identical, independent, or FILE.csv
    /// (n_cycles_per_m,coherence); used by models with contacts at two lateral offsets
    #[arg(
        long,
        value_name = "identical|independent|FILE.csv",
        default_value = "identical"
    )]
    pub track_coherence: String,
    #[command(flatten)]
    pub responses: ResponseArgs,
    #[command(flatten)]
    pub force: ForceArg,
}

impl TryFrom<&CrosscheckArgs> for CrosscheckConfig {
    type Error = CliError;

    fn try_from(args: &CrosscheckArgs) -> CliResult<Self> {
        // Every missing required flag named at once.
        let road = args.road.config()?;
        let mut missing = Vec::new();
        if args.speed_kmh.is_none() {
            missing.push("--speed-kmh <V>");
        }
        if road.level.is_none() {
            missing.push("a road level: --road-class <A..H>, --gd0 <M3> or --phi0 <M3>");
        }
        let Some(speed_kmh) = args.speed_kmh.filter(|_| missing.is_empty()) else {
            return Err(CliError::input(format!(
                "ride crosscheck: the following required arguments were not provided: {}",
                missing.join("; ")
            )));
        };
        Ok(CrosscheckConfig {
            road,
            speed_kmh,
            duration_s: args.duration,
            seed: args.random.seed,
            band: parse_band(&args.band)?,
            fs_hz: args.sampling.fs,
            hold: args.sampling.hold.hold(),
            amplitudes: args.random.amplitudes.amplitudes(),
            weighting: road::parse_weighting("weighting", &args.sampling.weighting)?,
            weighting_method: args.sampling.weighting_method.map(WeightingMethod::method),
            oversample: parse_oversample(&args.sampling.oversample)?,
            settle_s: args.settle,
            welch_segment: args.psd_out.as_ref().map(|_| args.welch_segment),
            responses: args.responses.responses.clone(),
            track_coherence: ride_analysis::tracks::TrackCoherence::parse(&args.track_coherence),
        })
    }
}

/// Writes the Welch and analytic PSDs, row by row.
fn write_psd(path: &OutputPath, psd: &mut PsdComparison, model: &ride_model::Model) -> CliResult {
    let mut csv = CsvWriter::numeric(path.create()?);
    let io = |csv: &CsvWriter<crate::output::TempFile>, e| csv.get_ref().error(e);
    csv.text_row(PsdComparison::header(model))
        .map_err(|e| io(&csv, e))?;
    for i in 0..psd.len() {
        let (f, in_band, values) = psd.row(i);
        ensure_finite("--psd-out", values.iter().copied())?;
        csv.number(f)
            .and_then(|()| csv.text(if in_band { "1" } else { "0" }))
            .and_then(|()| csv.number_row(values))
            .map_err(|e| io(&csv, e))?;
    }
    csv.flush().map_err(|e| io(&csv, e))?;
    csv.into_inner()
        .map_err(crate::output::stdout_error)?
        .commit()
}

pub fn run(args: &CrosscheckArgs) -> CliResult {
    let psd_out = OutputPath::optional("--psd-out", args.psd_out.as_ref(), args.force.force)?;
    let model = args.model.load()?;
    let config = CrosscheckConfig::try_from(args)?;
    let crosscheck = Crosscheck::new(&model, &config)?;
    say_warnings(crosscheck.warnings());
    let result = crosscheck.run()?;
    if let (Some(path), Some(mut psd)) = (&psd_out, result.psd) {
        write_psd(path, &mut psd, &model)?;
    }
    let report = result.report;
    match args.format {
        Format::Json => print_json(&report_json(&report, &report.warnings)),
        Format::Table => crate::common::print_text(&report.table()),
    }
}
