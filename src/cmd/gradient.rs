//! `ride gradient`: analytic derivatives and elasticities of every spectral metric with respect to
//! every named parameter.
use std::path::PathBuf;

use clap::Args;
use ride_analysis::gradient::{self, GradientConfig};
use ride_analysis::road;

use crate::cmd::spectral::{parse_band, RoadArgs};
use crate::common::{print_text, CliError, CliResult, ForceArg, ModelArgs, ResponseArgs};
use crate::output::OutputPath;

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientFormat {
    Json,
    Csv,
}

#[derive(Args, Debug)]
#[command(
    mut_arg("band", |a| a.help("Band F1,F2 in Hz, or full (exact closed form; needs waviness 2 and a chain model)")),
    mut_arg("road_class", |a| a.help("ISO 8608 class A..H (its geometric mean Gd(n0)) [default: E]")),
)]
pub struct GradientArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub spectral: crate::flags::SpectralFlags,
    /// Output format
    #[arg(long, value_enum, default_value_t = GradientFormat::Json)]
    pub format: GradientFormat,
    /// Write the output here instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Coherence of a vehicle's two tracks: identical, independent, or FILE.csv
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

impl TryFrom<&GradientArgs> for GradientConfig {
    type Error = CliError;

    fn try_from(args: &GradientArgs) -> CliResult<Self> {
        Ok(GradientConfig {
            road: args.road.config()?,
            speed_kmh: args.spectral.speed_kmh,
            band: parse_band(&args.spectral.band)?,
            weighting: road::parse_weighting("weighting", &args.spectral.weighting)?,
            responses: args.responses.responses.clone(),
            track_coherence: ride_analysis::tracks::TrackCoherence::parse(&args.track_coherence),
        })
    }
}

pub fn run(args: &GradientArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let model = args.model.load()?;
    let config = GradientConfig::try_from(args)?;
    let report = gradient::run(&model, &config)?;
    let text = match args.format {
        GradientFormat::Json => serde_json::to_string_pretty(&report).expect("plain JSON") + "\n",
        GradientFormat::Csv => report.csv(),
    };
    match &out {
        Some(path) => path.write(text.as_bytes()),
        None => print_text(&text),
    }
}
