//! `ride frf`.
use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ride_freq::{FrequencyGrid, FrequencyResponse, Method};
use ride_iso::{Weighting, WeightingCurve};

use crate::common::{ensure_finite, number_list, write_atomic, CliError, CliResult, ModelArgs};
use crate::plot::{Axis, Plot, Series};

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    Log,
    Linear,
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
    #[arg(long, value_name = "F1,F2,...")]
    pub frequencies: Option<String>,
}

/// Parses `--weighting none|wb|wc|wd|we|wf|wj|wk`.
pub fn parse_weighting(text: &str) -> CliResult<Option<WeightingCurve>> {
    if text.trim().eq_ignore_ascii_case("none") {
        return Ok(None);
    }
    text.parse::<WeightingCurve>().map(Some).map_err(|_| {
        CliError::input(format!(
            "--weighting {text}: unknown weighting; allowed: none, wb, wc, wd, we, wf, wj, wk"
        ))
    })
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
    /// Also draw the transmissibility curves as SVG
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// How H(jw) is computed
    #[arg(long, value_enum, default_value_t = MethodArg::Direct)]
    pub method: MethodArg,
}

/// Most frequencies one request may ask for.
pub const MAX_POINTS: usize = 10_000_000;

pub fn grid(args: &GridArgs) -> CliResult<FrequencyGrid> {
    if let Some(list) = &args.frequencies {
        let f = number_list("--frequencies", list)?;
        if let Some(bad) = f.iter().find(|v| **v < 0.0) {
            return Err(CliError::input(format!(
                "--frequencies {list}: {bad} is negative; frequencies must be >= 0 Hz"
            )));
        }
        return Ok(FrequencyGrid(f));
    }
    if args.points < 2 || args.points > MAX_POINTS {
        return Err(CliError::input(format!(
            "--points {}: must be between 2 and {MAX_POINTS}",
            args.points
        )));
    }
    let lower_ok = match args.spacing {
        Spacing::Log => args.fmin > 0.0,
        Spacing::Linear => args.fmin >= 0.0,
    };
    if !args.fmin.is_finite() || !lower_ok {
        return Err(CliError::input(format!(
            "--fmin {}: must be finite and {} Hz",
            args.fmin,
            if args.spacing == Spacing::Log {
                "> 0 for log spacing"
            } else {
                ">= 0"
            }
        )));
    }
    if !args.fmax.is_finite() || args.fmax <= args.fmin {
        return Err(CliError::input(format!(
            "--fmax {}: must be finite and > --fmin ({}) Hz",
            args.fmax, args.fmin
        )));
    }
    Ok(match args.spacing {
        Spacing::Log => FrequencyGrid::log(args.fmin, args.fmax, args.points),
        Spacing::Linear => FrequencyGrid::linear(args.fmin, args.fmax, args.points),
    })
}

pub fn run(args: &FrfArgs) -> CliResult {
    let model = args.model.load()?;
    let grid = grid(&args.grid)?;
    let weighting = parse_weighting(&args.weighting)?.map(Weighting::new);
    let method = match args.method {
        MethodArg::Direct => Method::Direct,
        MethodArg::Modal => Method::Modal,
    };
    let mut resp = FrequencyResponse::compute(&model, &grid, method)
        .map_err(|e| CliError::failure(e.to_string()))?;
    if let Some(w) = &weighting {
        // Weighted transmissibility W·H; the STHT and SEAT ratios are unchanged by it.
        for (i, f) in grid.0.iter().enumerate() {
            let g = w.response(*f);
            for v in &mut resp.values[i * resp.dofs..(i + 1) * resp.dofs] {
                *v *= g;
            }
        }
    }
    let names = model.dof_names();
    let roles = model.roles();
    let stht = roles.head.zip(roles.seat_surface);
    let seat = roles.seat_surface.zip(roles.seat_base);
    let mut csv = String::with_capacity(grid.0.len() * (names.len() + 1) * 48);
    csv.push_str("frequency_hz");
    for n in &names {
        let _ = write!(csv, ",{n}_mag,{n}_phase_deg");
    }
    if stht.is_some() {
        csv.push_str(",stht_mag");
    }
    if seat.is_some() {
        csv.push_str(",seat_mag");
    }
    csv.push('\n');
    let mags: Vec<Vec<f64>> = (0..names.len()).map(|d| resp.magnitude(d)).collect();
    let phases: Vec<Vec<f64>> = (0..names.len()).map(|d| resp.phase_deg(d)).collect();
    let stht_curve = stht.map(|(a, b)| resp.ratio_magnitude(a, b));
    let seat_curve = seat.map(|(a, b)| resp.ratio_magnitude(a, b));
    for c in mags
        .iter()
        .chain(&phases)
        .chain(stht_curve.iter())
        .chain(seat_curve.iter())
    {
        ensure_finite("ride frf", c.iter().copied())?;
    }
    for (i, f) in grid.0.iter().enumerate() {
        let _ = write!(csv, "{f}");
        for d in 0..names.len() {
            let _ = write!(csv, ",{},{}", mags[d][i], phases[d][i]);
        }
        if let Some(c) = &stht_curve {
            let _ = write!(csv, ",{}", c[i]);
        }
        if let Some(c) = &seat_curve {
            let _ = write!(csv, ",{}", c[i]);
        }
        csv.push('\n');
    }
    if let Some(path) = &args.plot {
        let mut series: Vec<Series> = names
            .iter()
            .enumerate()
            .map(|(d, n)| Series::line(&format!("|H_{n}|"), &grid.0, &mags[d]))
            .collect();
        if let Some(c) = &stht_curve {
            series.push(Series::dashed("STHT |H_h/H_st|", &grid.0, c));
        }
        if let Some(c) = &seat_curve {
            series.push(Series::dashed("SEAT |H_st/H_cf|", &grid.0, c));
        }
        let log_x = args.grid.spacing == Spacing::Log && grid.0.iter().all(|f| *f > 0.0);
        let plot = Plot {
            title: match &weighting {
                Some(w) => format!(
                    "Transmissibility weighted by {}, model {}",
                    w.curve(),
                    model.name()
                ),
                None => format!("Transmissibility, model {}", model.name()),
            },
            x: Axis::new("frequency [Hz]", log_x),
            y: Axis::new("|X/Y| [-]", true),
            series,
        };
        write_atomic(path, plot.to_svg().as_bytes())?;
    }
    match &args.out {
        Some(path) => write_atomic(path, csv.as_bytes())?,
        None => print!("{csv}"),
    }
    Ok(())
}
