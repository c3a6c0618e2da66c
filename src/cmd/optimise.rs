//! `ride optimise`: parameters that minimise a spectral metric under bounds and constraints, and
//! the trade-off curve against one constraint metric (`--pareto`).
use std::path::PathBuf;

use clap::Args;
use ride_analysis::gradient::GradientConfig;
use ride_analysis::optimise::{self, Constraint, OptimiseConfig};
use ride_analysis::road;

use crate::cmd::fit::{parse_bound, parse_params};
use crate::cmd::spectral::{parse_band, RoadArgs};
use crate::common::{print_text, CliError, CliResult, ForceArg, Format, ModelArgs, ResponseArgs};
use crate::output::{self, OutputPath};

#[derive(Args, Debug)]
pub struct OptimiseArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The parameters to vary, NAME[,NAME...]
    #[arg(long, value_name = "NAME[,NAME...]", required = true)]
    pub params: String,
    /// A box on a varied parameter, NAME=LO,HI (default: a decade either side of its value); repeatable
    #[arg(long = "bounds", value_name = "NAME=LO,HI")]
    pub bounds: Vec<String>,
    /// The metric to minimise: rms_DOF, seat, stht or rms_LABEL of a response
    #[arg(long, value_name = "METRIC", required = true)]
    pub objective: String,
    /// An upper limit on a metric, METRIC<=VALUE; repeatable
    #[arg(long = "constraint", value_name = "METRIC<=VALUE")]
    pub constraints: Vec<String>,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub spectral: crate::flags::SpectralFlags,
    #[command(flatten)]
    pub responses: ResponseArgs,
    /// Sobol starts in the box besides the model's values
    #[arg(long, default_value_t = 4)]
    pub starts: usize,
    /// Seed of the Sobol starts
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// Trace the minimum objective against this metric's limit (CSV; --plot for SVG)
    #[arg(long, value_name = "METRIC")]
    pub pareto: Option<String>,
    /// Points of the trade-off curve
    #[arg(long, default_value_t = 20, requires = "pareto")]
    pub points: usize,
    /// The trade-off curve as SVG
    #[arg(long, value_name = "FILE.svg", requires = "pareto")]
    pub plot: Option<PathBuf>,
    /// Output format (without --pareto)
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the output here instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub force: ForceArg,
}

/// Parses `METRIC<=VALUE`.
fn parse_constraint(text: &str) -> CliResult<Constraint> {
    let bad = || {
        CliError::input(format!(
            "--constraint {}: expected METRIC<=VALUE (a positive number)",
            crate::common::sanitize(text)
        ))
    };
    let (m, v) = text.split_once("<=").ok_or_else(bad)?;
    Ok(Constraint {
        metric: m.trim().to_string(),
        limit: v.trim().parse().map_err(|_| bad())?,
    })
}

impl TryFrom<&OptimiseArgs> for OptimiseConfig {
    type Error = CliError;

    fn try_from(args: &OptimiseArgs) -> CliResult<Self> {
        Ok(OptimiseConfig {
            params: parse_params(&args.params)?,
            bounds: args
                .bounds
                .iter()
                .map(|b| parse_bound(b))
                .collect::<CliResult<_>>()?,
            objective: args.objective.trim().to_string(),
            constraints: args
                .constraints
                .iter()
                .map(|c| parse_constraint(c))
                .collect::<CliResult<_>>()?,
            analysis: GradientConfig {
                road: args.road.config()?,
                speed_kmh: args.spectral.speed_kmh,
                band: parse_band(&args.spectral.band)?,
                weighting: road::parse_weighting("weighting", &args.spectral.weighting)?,
                responses: args.responses.responses.clone(),
                ..GradientConfig::default()
            },
            starts: args.starts,
            seed: args.seed,
        })
    }
}

pub fn run(args: &OptimiseArgs) -> CliResult {
    let force = args.force.force;
    let out = OutputPath::optional("--out", args.out.as_ref(), force)?;
    let plot = OutputPath::optional("--plot", args.plot.as_ref(), force)?;
    output::distinct(&[out.as_ref(), plot.as_ref()])?;
    let model = args.model.load()?;
    let config = OptimiseConfig::try_from(args)?;
    let text = match &args.pareto {
        Some(metric) => {
            let curve = optimise::pareto(&model, &config, metric.trim(), args.points)?;
            if let Some(path) = &plot {
                path.write(curve.svg().as_bytes())?;
            }
            curve.csv()
        }
        None => {
            let report = optimise::run(&model, &config)?;
            match args.format {
                Format::Json => serde_json::to_string_pretty(&report).expect("plain JSON") + "\n",
                Format::Table => report.table(),
            }
        }
    };
    match &out {
        Some(path) => path.write(text.as_bytes()),
        None => print_text(&text),
    }
}
