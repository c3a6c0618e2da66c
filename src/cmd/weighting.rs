//! `ride weighting`: an ISO 2631-1 weighting curve as CSV.
use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use ride_iso::{Weighting, WeightingCurve};

use crate::cmd::frf::{grid, GridArgs};
use crate::common::{ensure_finite, write_atomic, CliError, CliResult};

#[derive(Args, Debug)]
pub struct WeightingArgs {
    /// The curve: wb, wc, wd, we, wf, wj, wk
    #[arg(long, value_name = "wk|wd|...")]
    pub curve: String,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Write the CSV here instead of stdout
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
}

pub fn run(args: &WeightingArgs) -> CliResult {
    let curve: WeightingCurve = args.curve.parse().map_err(|_| {
        CliError::input(format!(
            "--curve {}: unknown weighting; allowed: wb, wc, wd, we, wf, wj, wk",
            args.curve
        ))
    })?;
    let w = Weighting::new(curve);
    let grid = grid(&args.grid)?;
    let mut csv = String::from("frequency_hz,magnitude,phase_deg\n");
    for &f in &grid.0 {
        let (m, p) = (w.magnitude(f), w.phase_deg(f));
        ensure_finite("ride weighting", [m, p])?;
        let _ = writeln!(csv, "{f},{m},{p}");
    }
    match &args.out {
        Some(path) => write_atomic(path, csv.as_bytes()),
        None => {
            print!("{csv}");
            Ok(())
        }
    }
}
