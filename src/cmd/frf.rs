//! `ride frf`.
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use num_complex::Complex64 as C64;
use ride_freq::response::phase_deg;
use ride_freq::{FreqError, FrequencyGrid, Method, ResponsePlan};
use ride_iso::{Weighting, WeightingCurve};

use crate::common::{
    ensure_finite, number_list, show, CliError, CliResult, ForceArg, ModelArgs, Num,
    MAX_FREQUENCY_HZ, MIN_LOG_FREQUENCY_HZ,
};
use crate::output::{self, OutputPath, Sink};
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
    #[arg(
        long,
        value_name = "F1,F2,...",
        allow_hyphen_values = true,
        conflicts_with_all = ["fmin", "fmax", "points", "spacing"]
    )]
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
    #[command(flatten)]
    pub force: ForceArg,
}

/// Most frequencies one request may ask for (the CSV is streamed: memory does not grow with it).
pub const MAX_POINTS: usize = 10_000_000;

/// Frequencies computed and written together.
const BLOCK: usize = 4096;

/// A validated frequency grid, generated point by point (a 10⁷-point grid is never stored).
#[derive(Debug, Clone)]
pub enum Grid {
    /// An explicit list.
    List(Vec<f64>),
    /// [`FrequencyGrid::log_point`].
    Log { fmin: f64, fmax: f64, points: usize },
    /// [`FrequencyGrid::linear_point`].
    Linear { fmin: f64, fmax: f64, points: usize },
}

impl Grid {
    pub fn len(&self) -> usize {
        match self {
            Grid::List(v) => v.len(),
            Grid::Log { points, .. } | Grid::Linear { points, .. } => *points,
        }
    }

    pub fn at(&self, i: usize) -> f64 {
        match *self {
            Grid::List(ref v) => v[i],
            Grid::Log { fmin, fmax, points } => FrequencyGrid::log_point(fmin, fmax, points, i),
            Grid::Linear { fmin, fmax, points } => {
                FrequencyGrid::linear_point(fmin, fmax, points, i)
            }
        }
    }

    /// True when every frequency is > 0 and the grid is logarithmic (or a list): log x axis.
    fn log_axis(&self) -> bool {
        match self {
            Grid::List(v) => v.iter().all(|f| *f > 0.0),
            Grid::Log { .. } => true,
            Grid::Linear { .. } => false,
        }
    }
}

pub fn grid(args: &GridArgs) -> CliResult<Grid> {
    let max = MAX_FREQUENCY_HZ;
    if let Some(list) = &args.frequencies {
        let f = number_list("--frequencies", list)?;
        if let Some(bad) = f.iter().find(|v| !(**v >= 0.0 && **v <= max)) {
            return Err(CliError::input(format!(
                "--frequencies {list}: {} is out of range; frequencies must be from 0 to {max} Hz",
                show(*bad)
            )));
        }
        if f.len() > MAX_POINTS {
            return Err(CliError::input(format!(
                "--frequencies: {} values; at most {MAX_POINTS}",
                f.len()
            )));
        }
        return Ok(Grid::List(f));
    }
    if args.points < 2 || args.points > MAX_POINTS {
        return Err(CliError::input(format!(
            "--points {}: must be between 2 and {MAX_POINTS}",
            args.points
        )));
    }
    let lower_ok = match args.spacing {
        Spacing::Log => args.fmin >= MIN_LOG_FREQUENCY_HZ,
        Spacing::Linear => args.fmin >= 0.0,
    };
    if !args.fmin.is_finite() || !lower_ok || args.fmin >= max {
        return Err(CliError::input(format!(
            "--fmin {}: must be a finite number from {} Hz and below {max} Hz",
            show(args.fmin),
            if args.spacing == Spacing::Log {
                "1e-6 (log spacing)"
            } else {
                "0"
            }
        )));
    }
    if !args.fmax.is_finite() || args.fmax <= args.fmin || args.fmax > max {
        return Err(CliError::input(format!(
            "--fmax {}: must be finite, > --fmin ({}) and at most {max} Hz",
            show(args.fmax),
            show(args.fmin)
        )));
    }
    let (fmin, fmax, points) = (args.fmin, args.fmax, args.points);
    Ok(match args.spacing {
        Spacing::Log => Grid::Log { fmin, fmax, points },
        Spacing::Linear => Grid::Linear { fmin, fmax, points },
    })
}

/// Keeps at most about `2·PLOT_BUCKETS` points of a long curve for a plot: the lowest and the
/// highest point of every bucket of consecutive frequencies, in frequency order, so that no peak
/// is lost.
pub struct Decimator {
    bucket: usize,
    count: usize,
    lo: (f64, f64),
    hi: (f64, f64),
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// Buckets of a decimated plot curve.
pub const PLOT_BUCKETS: usize = 2000;

impl Decimator {
    pub fn new(points: usize) -> Self {
        Decimator {
            bucket: points.div_ceil(PLOT_BUCKETS).max(1),
            count: 0,
            lo: (0.0, f64::INFINITY),
            hi: (0.0, f64::NEG_INFINITY),
            x: Vec::new(),
            y: Vec::new(),
        }
    }

    pub fn push(&mut self, x: f64, y: f64) {
        if y < self.lo.1 {
            self.lo = (x, y);
        }
        if y > self.hi.1 {
            self.hi = (x, y);
        }
        self.count += 1;
        if self.count == self.bucket {
            self.flush();
        }
    }

    /// Ends the current bucket (call once more after the last point).
    pub fn flush(&mut self) {
        if self.count == 0 {
            return;
        }
        let (a, b) = if self.lo.0 <= self.hi.0 {
            (self.lo, self.hi)
        } else {
            (self.hi, self.lo)
        };
        self.x.push(a.0);
        self.y.push(a.1);
        if b.0 != a.0 {
            self.x.push(b.0);
            self.y.push(b.1);
        }
        self.count = 0;
        self.lo = (0.0, f64::INFINITY);
        self.hi = (0.0, f64::NEG_INFINITY);
    }
}

pub fn run(args: &FrfArgs) -> CliResult {
    let force = args.force.force;
    let out = OutputPath::optional("--out", args.out.as_ref(), force)?;
    let plot_out = OutputPath::optional("--plot", args.plot.as_ref(), force)?;
    output::distinct(&[out.as_ref(), plot_out.as_ref()])?;
    let model = args.model.load()?;
    let grid = grid(&args.grid)?;
    let weighting = parse_weighting(&args.weighting)?.map(Weighting::new);
    let method = match args.method {
        MethodArg::Direct => Method::Direct,
        MethodArg::Modal => Method::Modal,
    };
    let mut plan =
        ResponsePlan::new(&model, method).map_err(|e| {
            CliError::input(format!(
            "--method {}: model {}: {e}; --method direct evaluates it off its natural frequencies",
            if method == Method::Modal { "modal" } else { "direct" },
            model.name()
        ))
        })?;
    let names = model.dof_names();
    let dofs = names.len();
    let roles = model.roles();
    let stht = roles.head.zip(roles.seat_surface);
    let seat = roles.seat_surface.zip(roles.seat_base);
    let mut header = String::from("frequency_hz");
    for n in &names {
        let _ = write!(header, ",{n}_mag,{n}_phase_deg");
    }
    if stht.is_some() {
        header.push_str(",stht_mag");
    }
    if seat.is_some() {
        header.push_str(",seat_mag");
    }
    header.push('\n');
    let mut sink = Sink::open(out.as_ref())?;
    sink.write_all(header.as_bytes())
        .map_err(|e| sink.error(e))?;
    let curves = dofs + usize::from(stht.is_some()) + usize::from(seat.is_some());
    let mut plots: Option<Vec<Decimator>> = plot_out
        .as_ref()
        .map(|_| (0..curves).map(|_| Decimator::new(grid.len())).collect());
    let mut freqs = Vec::with_capacity(BLOCK);
    let mut values = vec![C64::new(0.0, 0.0); BLOCK * dofs];
    let mut row = String::with_capacity(64 * (2 * dofs + 3));
    let mut start = 0;
    while start < grid.len() {
        let end = (start + BLOCK).min(grid.len());
        freqs.clear();
        freqs.extend((start..end).map(|i| grid.at(i)));
        let h = &mut values[..freqs.len() * dofs];
        plan.evaluate(&freqs, h).map_err(|e| match e {
            FreqError::Singular { frequency_hz } => CliError::input(format!(
                "--frequencies/--fmin/--fmax: {frequency_hz} Hz is a natural frequency of the undamped \
                 model {}: H is infinite there; leave it out of the grid or add damping",
                model.name()
            )),
            e => CliError::failure(e.to_string()),
        })?;
        for (i, &f) in freqs.iter().enumerate() {
            let hi = &mut h[i * dofs..(i + 1) * dofs];
            if let Some(w) = &weighting {
                // Weighted transmissibility W·H; the STHT and SEAT ratios are unchanged by it.
                let g = w.response(f);
                hi.iter_mut().for_each(|v| *v *= g);
            }
            row.clear();
            let _ = write!(row, "{}", Num(f));
            let mut values_row = [0.0f64; 3];
            let mut k = 0;
            for (d, v) in hi.iter().enumerate() {
                let (m, p) = (v.norm(), phase_deg(*v));
                ensure_finite("ride frf", [m, p])?;
                let _ = write!(row, ",{},{}", Num(m), Num(p));
                if let Some(pl) = plots.as_mut() {
                    pl[d].push(f, m);
                }
            }
            for (a, b) in stht.iter().chain(seat.iter()) {
                values_row[k] = hi[*a].norm() / hi[*b].norm();
                k += 1;
            }
            ensure_finite("ride frf", values_row[..k].iter().copied())?;
            for (j, r) in values_row[..k].iter().enumerate() {
                let _ = write!(row, ",{}", Num(*r));
                if let Some(pl) = plots.as_mut() {
                    pl[dofs + j].push(f, *r);
                }
            }
            row.push('\n');
            sink.write_all(row.as_bytes()).map_err(|e| sink.error(e))?;
        }
        start = end;
    }
    if let (Some(path), Some(mut curves)) = (&plot_out, plots) {
        curves.iter_mut().for_each(Decimator::flush);
        let mut series: Vec<Series> = names
            .iter()
            .enumerate()
            .map(|(d, n)| Series::line(&format!("|H_{n}|"), &curves[d].x, &curves[d].y))
            .collect();
        let mut k = dofs;
        if stht.is_some() {
            series.push(Series::dashed(
                "STHT |H_h/H_st|",
                &curves[k].x,
                &curves[k].y,
            ));
            k += 1;
        }
        if seat.is_some() {
            series.push(Series::dashed(
                "SEAT |H_st/H_cf|",
                &curves[k].x,
                &curves[k].y,
            ));
        }
        let plot = Plot {
            title: match &weighting {
                Some(w) => format!(
                    "Transmissibility weighted by {}, model {}",
                    w.curve(),
                    model.name()
                ),
                None => format!("Transmissibility, model {}", model.name()),
            },
            x: Axis::new("frequency [Hz]", grid.log_axis()),
            y: Axis::new("|X/Y| [-]", true),
            series,
        };
        path.write(plot.to_svg().as_bytes())?;
    }
    sink.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_every_extreme_in_frequency_order() {
        let n = 1_000_003;
        let mut d = Decimator::new(n);
        let y = |i: usize| ((i as f64) * 0.001).sin() + if i == 777_777 { 50.0 } else { 0.0 };
        for i in 0..n {
            d.push(i as f64, y(i));
        }
        d.flush();
        assert!(d.x.len() <= 2 * PLOT_BUCKETS + 2, "{} points", d.x.len());
        assert!(d.x.windows(2).all(|w| w[0] < w[1]), "in order");
        // The spike and the overall minimum survive.
        assert!(d.x.contains(&777_777.0));
        let min = (0..n).map(y).fold(f64::INFINITY, f64::min);
        assert!(d.y.contains(&min));
        // A short curve is kept whole.
        let mut d = Decimator::new(10);
        (0..10).for_each(|i| d.push(i as f64, 1.0));
        d.flush();
        assert_eq!(d.x.len(), 10);
    }
}
