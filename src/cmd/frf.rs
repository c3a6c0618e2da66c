//! `ride frf`.
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ride_analysis::frf::{self, Frf, FrfConfig, FrfMethod, Grid, GridSpec, PlotKind, PlotOptions};
use ride_analysis::number::PipeError;
use ride_analysis::{road, AnalysisError};
use ride_iso::WeightingCurve;

use crate::common::{CliError, CliResult, CsvWriter, ForceArg, ModelArgs, ResponseArgs};
use crate::output::{self, OutputPath, Sink};

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    Log,
    Linear,
}

/// What `--plot` draws.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotKindArg {
    /// |H| of every DOF, and the SEAT and STHT curves in a panel of their own
    Magnitude,
    /// Bode plot: |H|, the phase of every DOF, then the SEAT and STHT curves
    Bode,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// Direct solve of the dynamic stiffness per frequency (chain recursion or dense LU)
    Direct,
    /// Modal pole-residue sum
    Modal,
}

/// A frequency grid: a range with a count and a spacing, or an explicit list.
#[derive(Args, Debug, Clone)]
pub struct GridArgs {
    /// Lowest frequency, Hz
    #[arg(long, default_value_t = 0.1)]
    pub fmin: f64,
    /// Highest frequency, Hz
    #[arg(long, default_value_t = 100.0)]
    pub fmax: f64,
    /// Number of frequencies (both ends included)
    #[arg(long, default_value_t = 1000)]
    pub points: usize,
    /// Grid spacing
    #[arg(long, value_enum, default_value_t = Spacing::Log)]
    pub spacing: Spacing,
    /// Explicit frequencies F1,F2,... in Hz (replaces --fmin/--fmax/--points)
    #[arg(
        long,
        value_name = "F1,F2,...",
        allow_hyphen_values = true,
        conflicts_with_all = ["fmin", "fmax", "points", "spacing"]
    )]
    pub frequencies: Option<String>,
}

#[derive(Args, Debug)]
pub struct FrfArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// ISO 2631-1 weighting applied to every DOF's transmissibility (magnitude and phase of W·H)
    #[arg(long, default_value = "none", value_name = "none|wb|wc|wd|we|wf|wj|wk")]
    pub weighting: String,
    /// Write the CSV here instead of stdout
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Also draw the transmissibility curves as SVG (0.5-20 Hz when the grid covers it, at most
    /// four decades below the peak)
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// What --plot draws
    #[arg(long, value_enum, default_value_t = PlotKindArg::Magnitude, requires = "plot")]
    pub plot_kind: PlotKindArg,
    /// Draw the magnitudes of --plot in dB (20 log10 |H|) on a linear axis
    #[arg(long, requires = "plot")]
    pub plot_db: bool,
    // As `help` (not a doc comment): rustdoc would read <dof> as an HTML tag.
    #[arg(
        long,
        help = "Unwrap the phase along the grid (each value within 180 deg of the one before it) \
                instead of wrapping it into (-180, 180]; the CSV's phase columns become \
                <dof>_phase_unwrapped_deg"
    )]
    pub unwrap: bool,
    /// How H(jw) is computed
    #[arg(long, value_enum, default_value_t = MethodArg::Direct)]
    pub method: MethodArg,
    /// Vehicle speed, km/h: required for a model with several road contacts (the single-track
    /// transmissibility with the wheelbase delays)
    #[arg(long, value_name = "V")]
    pub speed_kmh: Option<f64>,
    #[arg(
        long,
        help = "With several road contacts: add each contact's own transmissibility \
                (<dof>_in<i>_mag, <dof>_in<i>_phase_deg, contacts in model order)"
    )]
    pub per_input: bool,
    #[command(flatten)]
    pub responses: ResponseArgs,
    #[command(flatten)]
    pub force: ForceArg,
}

/// Parses `--weighting none|wb|wc|wd|we|wf|wj|wk`.
pub fn parse_weighting(text: &str) -> CliResult<Option<WeightingCurve>> {
    Ok(road::parse_weighting("weighting", text)?)
}

impl GridArgs {
    /// The grid as ride-analysis takes it.
    pub fn spec(&self) -> CliResult<GridSpec> {
        Ok(match &self.frequencies {
            Some(list) => GridSpec::List {
                frequencies_hz: road::number_list("frequencies", list).map_err(CliError::from)?,
            },
            None => GridSpec::Range {
                fmin_hz: self.fmin,
                fmax_hz: self.fmax,
                points: self.points,
                spacing: match self.spacing {
                    Spacing::Log => frf::Spacing::Log,
                    Spacing::Linear => frf::Spacing::Linear,
                },
            },
        })
    }
}

/// Validates `--fmin/--fmax/--points/--spacing` or `--frequencies`.
pub fn grid(args: &GridArgs) -> CliResult<Grid> {
    let spec = args.spec()?;
    spec.grid().map_err(|e| match (&e, &args.frequencies) {
        // Name the list as the user typed it.
        (
            AnalysisError::Invalid {
                field: "frequencies",
                rule,
                ..
            },
            Some(typed),
        ) => CliError::input(format!("--frequencies {typed}: {rule}")),
        _ => e.into(),
    })
}

impl TryFrom<&FrfArgs> for FrfConfig {
    type Error = CliError;

    fn try_from(args: &FrfArgs) -> CliResult<Self> {
        Ok(FrfConfig {
            grid: args.grid.spec()?,
            weighting: parse_weighting(&args.weighting)?,
            method: match args.method {
                MethodArg::Direct => FrfMethod::Direct,
                MethodArg::Modal => FrfMethod::Modal,
            },
            unwrap_phase: args.unwrap,
            responses: args.responses.responses.clone(),
            speed_kmh: args.speed_kmh,
            per_input: args.per_input,
        })
    }
}

pub fn run(args: &FrfArgs) -> CliResult {
    let force = args.force.force;
    let out = OutputPath::optional("--out", args.out.as_ref(), force)?;
    let plot_out = OutputPath::optional("--plot", args.plot.as_ref(), force)?;
    output::distinct(&[out.as_ref(), plot_out.as_ref()])?;
    let model = args.model.load()?;
    grid(&args.grid)?;
    let config = FrfConfig::try_from(args)?;
    let frf = Frf::new(&model, &config)?;
    let mut csv = CsvWriter::numeric(Sink::open(out.as_ref())?);
    csv.text_row(frf.header())
        .map_err(|e| csv.get_ref().error(e))?;
    let options = PlotOptions {
        kind: match args.plot_kind {
            PlotKindArg::Magnitude => PlotKind::Magnitude,
            PlotKindArg::Bode => PlotKind::Bode,
        },
        db: args.plot_db,
    };
    let mut plot = plot_out.as_ref().map(|_| frf.plot_collector_with(options));
    // Blocks of rows computed and formatted on every core, written in order.
    let piped = csv.write_blocks(&frf, |row: &[f64]| {
        if let Some(p) = plot.as_mut() {
            p.push(row);
        }
    });
    match piped {
        Ok(()) => {}
        Err(PipeError::Produce(e)) => return Err(e.into()),
        Err(PipeError::Write(e)) => return Err(csv.get_ref().error(e)),
    }
    if let (Some(path), Some(plot)) = (&plot_out, plot) {
        path.write(plot.svg().as_bytes())?;
    }
    csv.flush().map_err(|e| csv.get_ref().error(e))?;
    csv.into_inner()
        .map_err(crate::output::stdout_error)?
        .finish()
}
