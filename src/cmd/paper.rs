//! `ride paper`: the seed paper's study redone (`ride_analysis::paper`), written as a report
//! directory that carries a manifest of what ride wrote.
use std::path::PathBuf;

use clap::Args;
use ride_analysis::paper::PaperConfig;

use crate::cmd::spectral::parse_band;
use crate::common::{CliResult, ForceArg, ModelArgs};

#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Output directory (replaced as a whole when the run succeeds; a directory that is not a ride
    /// paper report, i.e. has no report.md, needs --force)
    #[arg(long, default_value = "out/paper")]
    pub out: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
    /// No progress messages on stderr
    #[arg(long)]
    pub quiet: bool,
    /// Ramp length of the trapezoid bump and pothole, m (the paper's Figure 2 is missing)
    #[arg(long, default_value_t = 0.1)]
    pub ramp: f64,
    /// Frequency of the periodic (sine) excitation, Hz (the paper gives none)
    #[arg(long, default_value_t = 1.0)]
    pub sine_frequency_hz: f64,
    /// Simulated time of the bump and pothole passages, s (obstacle met at 0.5 s)
    #[arg(long, default_value_t = 5.0)]
    pub obstacle_duration: f64,
    /// Band of the Grade E spectral RMS, Hz (F1,F2 or full)
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub road_band: String,
    /// Base samples of the Sobol study of the 12 body parameters
    #[arg(long, default_value_t = 1024)]
    pub sobol_samples: usize,
    /// Length of the time-domain random road of the cross-check, s
    #[arg(long, default_value_t = 600.0)]
    pub crosscheck_duration: f64,
    #[command(flatten)]
    pub model: ModelArgs,
}

impl TryFrom<&PaperArgs> for PaperConfig {
    type Error = crate::common::CliError;

    fn try_from(args: &PaperArgs) -> CliResult<Self> {
        Ok(PaperConfig {
            ramp_m: args.ramp,
            sine_frequency_hz: args.sine_frequency_hz,
            obstacle_duration_s: args.obstacle_duration,
            road_band: parse_band(&args.road_band)?,
            sobol_samples: args.sobol_samples,
            crosscheck_duration_s: args.crosscheck_duration,
        })
    }
}

pub fn run(args: &PaperArgs) -> CliResult {
    crate::output::check_report_dir("--out", &args.out, args.force.force)?;
    let say = |m: &str| {
        if !args.quiet {
            crate::common::say(&format!("ride paper: {m}"));
        }
    };
    let model = args.model.load()?;
    let config = PaperConfig::try_from(args)?;
    config.validate()?;
    let files = ride_analysis::paper::report(&model, &config, &say).map_err(|e| match e {
        // Name the model as the user gave it.
        ride_analysis::AnalysisError::Invalid {
            field: "model_spec",
            rule,
            ..
        } => crate::common::CliError::input(format!("{}: {rule}", args.model.given())),
        e => e.into(),
    })?;
    crate::output::write_report_dir("--out", &args.out, "paper", &files, args.force.force)?;
    if !args.quiet {
        crate::common::say(&format!(
            "ride paper: wrote {} files to {}",
            files.len(),
            crate::common::show_path(&args.out)
        ));
    }
    crate::common::print_text(&format!(
        "{}\n",
        crate::common::show_path(&args.out.join("report.md"))
    ))
}
