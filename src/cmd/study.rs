//! `ride sweep`, `ride sobol`, `ride morris`, `ride merge`: sensitivity studies over any analysis.
//!
//! The analysis is a subcommand with exactly its own flags (`… spectral --road-class E --band full`);
//! its model flags choose the base model. Every evaluation clones the base model, sets the study's
//! parameters and runs the analysis.
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use ride_model::Model;
use ride_study::oat::{linspace, polyfit, summary, sweep, PAPER_STEPS, PAPER_TABLE5};
use ride_study::sobol::{indices, merge, shard_rows, Partial, SobolDesign};
use ride_study::Distribution;
use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};

use crate::cmd::simulate::SimulateArgs;
use crate::cmd::spectral::SpectralArgs;
use crate::common::{print_text, require_damped, CliError, CliResult, ForceArg, Num};
use crate::output::OutputPath;
use ride_analysis::spectral::{SpectralConfig, SpectralRequest};
use ride_analysis::SimulateRequest;

/// The analysis a study runs.
#[derive(Subcommand, Debug)]
pub enum Analysis {
    /// Spectral metrics (RMS per DOF, SEAT, STHT) on an ISO 8608 road
    #[command(allow_negative_numbers = true)]
    Spectral(SpectralArgs),
    /// Time-domain metrics (max, RMS per DOF, SEAT, STHT) of a simulated excitation
    #[command(allow_negative_numbers = true)]
    Simulate(SimulateArgs),
}

/// An analysis ready to evaluate models.
enum Prepared {
    Spectral(SpectralRequest),
    Simulate(Box<SimulateRequest>),
}

impl Analysis {
    fn base_model(&self) -> CliResult<Model> {
        match self {
            Analysis::Spectral(a) => a.model.load(),
            Analysis::Simulate(a) => a.model.load(),
        }
    }

    fn prepare(&self) -> CliResult<Prepared> {
        Ok(match self {
            Analysis::Spectral(a) => {
                if let Some(p) = &a.psd_out {
                    return Err(CliError::input(format!(
                        "--psd-out {}: a study's spectral analysis writes no PSD; give --out to the study",
                        p.display()
                    )));
                }
                if a.force.force {
                    return Err(CliError::input(
                        "--force: a study's analysis writes no file; give --force to the study, before the analysis (ride sweep --force --out FILE ... spectral ...)",
                    ));
                }
                Prepared::Spectral(SpectralConfig::try_from(a)?.request()?)
            }
            Analysis::Simulate(a) => {
                if a.force.force {
                    return Err(CliError::input(
                        "--force: a study's analysis writes no file; give --force to the study, before the analysis (ride sweep --force --out FILE ... simulate ...)",
                    ));
                }
                Prepared::Simulate(Box::new(SimulateRequest::try_from(a)?))
            }
        })
    }

    /// What was evaluated, so that only shards of the same study merge.
    fn signature(&self) -> String {
        format!("{self:?}")
    }
}

impl Prepared {
    fn names(&self, model: &Model) -> Vec<String> {
        match self {
            Prepared::Spectral(r) => r.metric_names(model),
            Prepared::Simulate(r) => r.metric_names(model),
        }
    }

    fn metrics(&self, model: &Model) -> Result<Vec<f64>, String> {
        match self {
            Prepared::Spectral(r) => r.metrics(model).map_err(|e| e.to_string()),
            Prepared::Simulate(r) => r.metrics(model).map_err(|e| e.to_string()),
        }
    }
}

/// A model evaluator over parameter vectors (names fixed at construction).
struct Evaluator {
    base: Model,
    params: Vec<usize>,
    analysis: Prepared,
    /// For a full-band spectral analysis of a chain with waviness 2: the exact evaluator, used
    /// directly on parameter vectors (no model rebuilt per evaluation).
    fast: Option<(ride_freq::closed::ChainEvaluator, ride_iso::TemporalRoadPsd)>,
}

impl Evaluator {
    fn new(analysis: &Analysis, params: &[String]) -> CliResult<Self> {
        let base = analysis.base_model()?;
        if matches!(analysis, Analysis::Spectral(_)) {
            require_damped(&base)?;
        }
        let params = params
            .iter()
            .map(|p| {
                base.parameter_index(p)
                    .map_err(|e| CliError::input(format!("--params {p}: {e}")))
            })
            .collect::<CliResult<Vec<usize>>>()?;
        let analysis = analysis.prepare()?;
        let fast = match &analysis {
            Prepared::Spectral(r)
                if r.options.band == ride_freq::Band::Full
                    && r.road.white_velocity_level().is_some()
                    && r.responses.is_empty() =>
            {
                ride_freq::closed::ChainEvaluator::new(&base, r.options.weighting)
                    .ok()
                    .map(|ev| (ev, r.road))
            }
            _ => None,
        };
        Ok(Evaluator {
            analysis,
            base,
            params,
            fast,
        })
    }

    fn names(&self) -> Vec<String> {
        self.analysis.names(&self.base)
    }

    fn eval(&self, x: &[f64]) -> Result<Vec<f64>, String> {
        if let Some((ev, road)) = &self.fast {
            // The same numbers as the general path (SpectralRequest::metrics uses this evaluator
            // too), without cloning the model: only the parameters' ranges are checked here, so the
            // general path below also runs when a parameter would unground the model.
            let mut p = ev.nominal().to_vec();
            for (&i, &v) in self.params.iter().zip(x) {
                p[i] = v;
            }
            let grounded = self.params.iter().zip(x).all(|(&i, &v)| {
                self.base.parameters()[i].kind != ride_model::ParameterKind::Stiffness || v > 0.0
            });
            if grounded {
                let m = ev.evaluate(&p, road).map_err(|e| e.to_string())?;
                return ride_analysis::Metrics::from(m)
                    .vector(self.base.name())
                    .map_err(|e| e.to_string());
            }
        }
        let mut m = self.base.clone();
        for (&i, &v) in self.params.iter().zip(x) {
            m.set_index(i, v).map_err(|e| e.to_string())?;
        }
        self.analysis.metrics(&m).map_err(|e| {
            let at: Vec<String> = self
                .params
                .iter()
                .zip(x)
                .map(|(&i, v)| format!("{} = {v}", self.base.parameters()[i].name))
                .collect();
            format!("at {}: {e}", at.join(", "))
        })
    }
}

/// A progress bar on stderr, drawn only when stderr is a terminal, not `--quiet`, and the work has
/// run for more than a second.
struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicU64,
    enabled: bool,
}

impl Progress {
    fn new(total: u64, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} ({eta} left)")
                .expect("valid template")
                .progress_chars("=> "),
        );
        Progress {
            bar,
            start: Instant::now(),
            shown: AtomicU64::new(0),
            enabled: !quiet && std::io::stderr().is_terminal(),
        }
    }

    fn tick(&self) {
        self.bar.inc(1);
        if self.enabled
            && self.start.elapsed().as_secs_f64() > 1.0
            && self.shown.swap(1, Ordering::Relaxed) == 0
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum StudyFormat {
    Csv,
    Json,
}

fn emit(out: &Option<OutputPath>, text: &str) -> CliResult {
    match out {
        Some(path) => path.write(text.as_bytes()),
        None => print_text(text),
    }
}

// ---------------------------------------------------------------------------------------------
// ride sweep

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Parameter to sweep (any named parameter of the model)
    #[arg(
        long,
        required_unless_present = "paper_table5",
        conflicts_with = "paper_table5"
    )]
    pub param: Option<String>,
    /// First value
    #[arg(long, requires = "param")]
    pub from: Option<f64>,
    /// Last value
    #[arg(long, requires = "param")]
    pub to: Option<f64>,
    /// Number of values (both ends included)
    #[arg(long, default_value_t = 21)]
    pub steps: usize,
    /// Run the seed paper's 12 sweeps (Table 5 ranges; damping 400-5000 N s/m), 21 values each
    #[arg(long)]
    pub paper_table5: bool,
    /// csv (the sweep values and metrics) or json (with trend fits and summaries)
    #[arg(long, value_enum, default_value_t = StudyFormat::Csv)]
    pub format: StudyFormat,
    /// Write here instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub force: ForceArg,
    /// No progress bar
    #[arg(long)]
    pub quiet: bool,
    #[command(subcommand)]
    pub analysis: Analysis,
}

pub fn run_sweep(args: &SweepArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let plan: Vec<(String, f64, f64, usize)> = if args.paper_table5 {
        PAPER_TABLE5
            .iter()
            .map(|s| (s.parameter.to_string(), s.from, s.to, PAPER_STEPS))
            .collect()
    } else {
        let p = args.param.clone().expect("clap requires --param");
        let from = args
            .from
            .ok_or_else(|| CliError::input("--from: required with --param"))?;
        let to = args
            .to
            .ok_or_else(|| CliError::input("--to: required with --param"))?;
        if !(from.is_finite() && to.is_finite() && from != to) {
            return Err(CliError::input(format!(
                "--from {from} --to {to}: need two different finite values"
            )));
        }
        if args.steps < 2 || args.steps > 1_000_000 {
            return Err(CliError::input(format!(
                "--steps {}: must be between 2 and 1000000",
                args.steps
            )));
        }
        vec![(p, from, to, args.steps)]
    };
    let base = args.analysis.base_model()?;
    let mut notes = Vec::new();
    for (p, from, to, _) in &plan {
        let i = base
            .parameter_index(p)
            .map_err(|e| CliError::input(format!("--param {p}: {e}")))?;
        let v = base.parameters()[i].value;
        let (lo, hi) = (from.min(*to), from.max(*to));
        if v < lo || v > hi {
            notes.push(format!(
                "{p}: the model's value {v} lies outside the swept range [{lo}, {hi}]"
            ));
        }
    }
    if args.paper_table5 {
        notes.push("damping sweeps: 21 evenly spaced values from 400 to 5000 N s/m have increment 230; the paper prints 220".into());
    }
    let total: usize = plan.iter().map(|p| p.3).sum();
    let progress = Progress::new(total as u64, args.quiet);
    let mut results = Vec::new();
    for (p, from, to, steps) in &plan {
        let ev = Evaluator::new(&args.analysis, std::slice::from_ref(p))?;
        let values = linspace(*from, *to, *steps);
        let rows = sweep(&values, |v| {
            let r = ev.eval(&[v]);
            progress.tick();
            r
        })
        .map_err(|e| CliError::input(format!("--param {p}: {e}")))?;
        results.push((p.clone(), values, rows, ev.names()));
    }
    progress.finish();
    let text = match args.format {
        StudyFormat::Csv => {
            let mut csv = String::new();
            let names = &results[0].3;
            if args.paper_table5 {
                csv.push_str("parameter,");
            }
            csv.push_str("value");
            for n in names {
                let _ = write!(csv, ",{n}");
            }
            csv.push('\n');
            for (p, values, rows, _) in &results {
                for (v, r) in values.iter().zip(rows) {
                    if args.paper_table5 {
                        let _ = write!(csv, "{p},");
                    }
                    let _ = write!(csv, "{}", Num(*v));
                    for x in r {
                        let _ = write!(csv, ",{}", Num(*x));
                    }
                    csv.push('\n');
                }
            }
            csv
        }
        StudyFormat::Json => {
            let sweeps: Vec<Value> = results
                .iter()
                .map(|(p, values, rows, names)| {
                    let mut metrics = Map::new();
                    for (k, n) in names.iter().enumerate() {
                        let y: Vec<f64> = rows.iter().map(|r| r[k]).collect();
                        let lin = polyfit(values, &y, 1);
                        let quad = polyfit(values, &y, 2);
                        metrics.insert(
                            n.clone(),
                            json!({
                                "values": y,
                                "summary": summary(&y),
                                "linear_fit": lin,
                                "quadratic_fit": quad,
                            }),
                        );
                    }
                    json!({"parameter": p, "values": values, "metrics": metrics})
                })
                .collect();
            let v = json!({
                "analysis": args.analysis.signature(),
                "sweeps": sweeps,
                "notes": notes,
                "fits": "coefficients in ascending powers of the parameter; r_squared of the least-squares fit",
                "summary": "min, max, range (Table 7), median, range/midrange (the paper's Figures 14-15), range/median",
            });
            serde_json::to_string_pretty(&v).expect("plain JSON") + "\n"
        }
    };
    for n in &notes {
        if !args.quiet {
            crate::common::say(&format!("note: {n}"));
        }
    }
    emit(&out, &text)
}

// ---------------------------------------------------------------------------------------------
// Distributions shared by sobol and morris

#[derive(Args, Debug, Clone)]
pub struct ParamSpace {
    /// Parameters P1,P2,... (named parameters of the model)
    #[arg(long, value_name = "P1,P2,...")]
    pub params: String,
    /// Uniform on [(1-F) p, (1+F) p] around each parameter's model value
    #[arg(
        long,
        value_name = "F",
        conflicts_with = "distributions",
        required_unless_present = "distributions"
    )]
    pub spread: Option<f64>,
    /// TOML file with one table per parameter: kind = "uniform" (low, high), "normal" (mean, sd) or "lognormal" (mu, sigma)
    #[arg(long, value_name = "FILE")]
    pub distributions: Option<PathBuf>,
}

#[derive(Deserialize)]
struct DistFile(std::collections::BTreeMap<String, Distribution>);

impl ParamSpace {
    fn resolve(&self, base: &Model) -> CliResult<(Vec<String>, Vec<Distribution>)> {
        let names: Vec<String> = self
            .params
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect();
        if names.is_empty() {
            return Err(CliError::input(format!(
                "--params {:?}: give at least one parameter name",
                self.params
            )));
        }
        for (i, n) in names.iter().enumerate() {
            base.parameter_index(n)
                .map_err(|e| CliError::input(format!("--params {}: {e}", self.params)))?;
            if names[..i].contains(n) {
                return Err(CliError::input(format!(
                    "--params {}: {n} is repeated",
                    self.params
                )));
            }
        }
        let dists = match (&self.spread, &self.distributions) {
            (Some(f), _) => names
                .iter()
                .map(|n| {
                    let v = base.get(n).expect("checked");
                    Distribution::spread(v, *f)
                        .map_err(|e| CliError::input(format!("--spread {f}: {e} (for {n} = {v})")))
                })
                .collect::<CliResult<Vec<_>>>()?,
            (None, Some(path)) => {
                let text = crate::output::read_input(
                    "--distributions",
                    path,
                    MAX_DISTRIBUTIONS_BYTES,
                    "distributions file",
                )?;
                let file: DistFile = toml::from_str(&text).map_err(|e| {
                    CliError::input(format!("--distributions {}: {e}", path.display()))
                })?;
                names
                    .iter()
                    .map(|n| {
                        let d = file.0.get(n).ok_or_else(|| {
                            CliError::input(format!(
                                "--distributions {}: no table [{n}] for parameter {n}",
                                path.display()
                            ))
                        })?;
                        d.validated().map_err(|e| {
                            CliError::input(format!(
                                "--distributions {}: [{n}] {e}",
                                path.display()
                            ))
                        })
                    })
                    .collect::<CliResult<Vec<_>>>()?
            }
            (None, None) => unreachable!("clap requires --spread or --distributions"),
        };
        Ok((names, dists))
    }
}

// ---------------------------------------------------------------------------------------------
// ride sobol / ride merge

#[derive(Args, Debug)]
pub struct SobolArgs {
    #[command(flatten)]
    pub space: ParamSpace,
    /// Base samples N (the design evaluates N (k + 2) models); at most 65536
    #[arg(long, default_value_t = 1024)]
    pub samples: usize,
    /// Seed of the scrambled Sobol sequence
    #[arg(long, default_value_t = 1)]
    pub seed: u32,
    /// Bootstrap resamples for the confidence intervals (95 %)
    #[arg(long, default_value_t = 200)]
    pub bootstrap: usize,
    /// Evaluate only shard i of N (1-based, e.g. 3/8) and write a partial file to --out
    #[arg(long, value_name = "i/N", requires = "out")]
    pub shard: Option<String>,
    /// Output format of the indices
    #[arg(long, value_enum, default_value_t = StudyFormat::Json)]
    pub format: StudyFormat,
    /// Write here instead of stdout (the partial file with --shard)
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub force: ForceArg,
    /// No progress bar
    #[arg(long)]
    pub quiet: bool,
    #[command(subcommand)]
    pub analysis: Analysis,
}

/// What a shard writes.
#[derive(Serialize, Deserialize)]
struct PartialFile {
    format: String,
    bootstrap: usize,
    partial: Partial,
}

const PARTIAL_FORMAT: &str = "ride-sobol-partial-1";

fn parse_shard(text: &str) -> CliResult<(usize, usize)> {
    let bad = || {
        CliError::input(format!(
            "--shard {text}: expected i/N with 1 <= i <= N, e.g. 3/8"
        ))
    };
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || i > n {
        return Err(bad());
    }
    Ok((i - 1, n))
}

/// Sobol indices as CSV: one row per metric and parameter (`indices[metric][parameter]`).
pub fn sobol_csv(
    metrics: &[String],
    params: &[String],
    indices: &[Vec<ride_study::sobol::SobolIndex>],
) -> String {
    let mut csv = String::from(
        "metric,parameter,first_order,first_order_ci_low,first_order_ci_high,total,total_ci_low,total_ci_high\n",
    );
    for (m, metric) in metrics.iter().enumerate() {
        for (i, p) in params.iter().enumerate() {
            let x = indices[m][i];
            let _ = writeln!(
                csv,
                "{metric},{p},{},{},{},{},{},{}",
                x.first_order,
                x.first_order_ci[0],
                x.first_order_ci[1],
                x.total,
                x.total_ci[0],
                x.total_ci[1]
            );
        }
    }
    csv
}

fn sobol_output(part: &Partial, bootstrap: usize, format: StudyFormat) -> CliResult<String> {
    let idx = indices(part, bootstrap, 0.95).map_err(|e| CliError::input(e.to_string()))?;
    let names = &part.design.parameters;
    Ok(match format {
        StudyFormat::Json => {
            let mut outputs = Map::new();
            for (m, metric) in part.metrics.iter().enumerate() {
                let mut per = Map::new();
                for (i, p) in names.iter().enumerate() {
                    let x = idx[m][i];
                    per.insert(
                        p.clone(),
                        json!({"first_order": x.first_order, "first_order_ci": x.first_order_ci, "total": x.total, "total_ci": x.total_ci}),
                    );
                }
                outputs.insert(metric.clone(), Value::Object(per));
            }
            let v = json!({
                "evaluations": part.design.evaluations(),
                "samples": part.design.samples,
                "seed": part.design.seed,
                "bootstrap": bootstrap,
                "confidence": 0.95,
                "parameters": names,
                "distributions": part.design.distributions,
                "estimators": "Saltelli 2010 (first order, outputs centred by the mean of f(A) and f(B)), Jansen 1999 (total); Owen-scrambled Sobol design",
                "analysis": part.signature,
                "outputs": outputs,
            });
            serde_json::to_string_pretty(&v).expect("plain JSON") + "\n"
        }
        StudyFormat::Csv => sobol_csv(&part.metrics, names, &idx),
    })
}

pub fn run_sobol(args: &SobolArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let base = args.analysis.base_model()?;
    let (names, dists) = args.space.resolve(&base)?;
    let design = SobolDesign::new(names.clone(), dists, args.samples, args.seed)
        .map_err(|e| CliError::input(e.to_string()))?;
    if args.bootstrap > 100_000 {
        return Err(CliError::input(format!(
            "--bootstrap {}: at most 100000",
            args.bootstrap
        )));
    }
    let rows = match &args.shard {
        Some(s) => {
            let (i, n) = parse_shard(s)?;
            if n > design.samples {
                return Err(CliError::input(format!(
                    "--shard {s}: more shards than --samples {}",
                    design.samples
                )));
            }
            shard_rows(design.samples, i, n)
        }
        None => 0..design.samples,
    };
    let ev = Evaluator::new(&args.analysis, &names)?;
    let progress = Progress::new((rows.end - rows.start) as u64, args.quiet);
    let part = design
        .run(
            rows,
            ev.names(),
            args.analysis.signature(),
            |x| ev.eval(x),
            || progress.tick(),
        )
        .map_err(|e| CliError::input(format!("sobol evaluation: {e}")))?;
    progress.finish();
    if args.shard.is_some() {
        let file = PartialFile {
            format: PARTIAL_FORMAT.into(),
            bootstrap: args.bootstrap,
            partial: part,
        };
        let text = serde_json::to_string(&file).expect("plain JSON");
        return emit(&out, &text);
    }
    emit(&out, &sobol_output(&part, args.bootstrap, args.format)?)
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Partial files written by ride sobol --shard
    #[arg(required = true, value_name = "PARTIAL")]
    pub files: Vec<PathBuf>,
    /// Output format of the indices
    #[arg(long, value_enum, default_value_t = StudyFormat::Json)]
    pub format: StudyFormat,
    /// Write here instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub force: ForceArg,
}

/// Largest `--distributions` file, bytes.
const MAX_DISTRIBUTIONS_BYTES: usize = 1 << 20;

/// Largest partial file `ride merge` reads, bytes (65536 rows of 34 points × 40 metrics fit).
const MAX_PARTIAL_BYTES: usize = 1 << 31;

pub fn run_merge(args: &MergeArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let mut parts = Vec::new();
    let mut bootstrap = None;
    for path in &args.files {
        let text = crate::output::read_input("merge", path, MAX_PARTIAL_BYTES, "partial file")?;
        let f: PartialFile = serde_json::from_str(&text).map_err(|e| {
            CliError::input(format!(
                "{}: not a ride sobol partial file: {e}",
                path.display()
            ))
        })?;
        if f.format != PARTIAL_FORMAT {
            return Err(CliError::input(format!(
                "{}: format {:?}, expected {PARTIAL_FORMAT}",
                path.display(),
                f.format
            )));
        }
        if *bootstrap.get_or_insert(f.bootstrap) != f.bootstrap {
            return Err(CliError::input(format!(
                "{}: --bootstrap {} differs from the other shards",
                path.display(),
                f.bootstrap
            )));
        }
        parts.push(f.partial);
    }
    let whole = merge(parts).map_err(|e| CliError::input(format!("ride merge: {e}")))?;
    emit(
        &out,
        &sobol_output(&whole, bootstrap.unwrap_or(0), args.format)?,
    )
}

// ---------------------------------------------------------------------------------------------
// ride morris

#[derive(Args, Debug)]
pub struct MorrisArgs {
    #[command(flatten)]
    pub space: ParamSpace,
    /// Number of trajectories r (r (k + 1) evaluations)
    #[arg(long, default_value_t = 20)]
    pub trajectories: usize,
    /// Grid levels p (even)
    #[arg(long, default_value_t = 4)]
    pub levels: usize,
    /// Seed of the trajectories
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output format
    #[arg(long, value_enum, default_value_t = StudyFormat::Json)]
    pub format: StudyFormat,
    /// Write here instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub force: ForceArg,
    /// No progress bar
    #[arg(long)]
    pub quiet: bool,
    #[command(subcommand)]
    pub analysis: Analysis,
}

pub fn run_morris(args: &MorrisArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let base = args.analysis.base_model()?;
    let (names, dists) = args.space.resolve(&base)?;
    if args.trajectories > 100_000 {
        return Err(CliError::input(format!(
            "--trajectories {}: at most 100000",
            args.trajectories
        )));
    }
    let ev = Evaluator::new(&args.analysis, &names)?;
    let progress = Progress::new((args.trajectories * (names.len() + 1)) as u64, args.quiet);
    let res = ride_study::morris::morris(&dists, args.trajectories, args.levels, args.seed, |x| {
        let r = ev.eval(x);
        progress.tick();
        r
    })
    .map_err(|e| CliError::input(e.to_string()))?
    .map_err(|e| CliError::input(format!("morris evaluation: {e}")))?;
    progress.finish();
    let metrics = ev.names();
    let text = match args.format {
        StudyFormat::Json => {
            let mut outputs = Map::new();
            for (m, metric) in metrics.iter().enumerate() {
                let mut per = Map::new();
                for (i, p) in names.iter().enumerate() {
                    per.insert(p.clone(), json!(res[m][i]));
                }
                outputs.insert(metric.clone(), Value::Object(per));
            }
            serde_json::to_string_pretty(&json!({
                "evaluations": args.trajectories * (names.len() + 1),
                "trajectories": args.trajectories,
                "levels": args.levels,
                "seed": args.seed,
                "parameters": names,
                "distributions": dists,
                "analysis": args.analysis.signature(),
                "outputs": outputs,
            }))
            .expect("plain JSON")
                + "\n"
        }
        StudyFormat::Csv => {
            let mut csv = String::from("metric,parameter,mu_star,mu,sigma\n");
            for (m, metric) in metrics.iter().enumerate() {
                for (i, p) in names.iter().enumerate() {
                    let x = res[m][i];
                    let _ = writeln!(csv, "{metric},{p},{},{},{}", x.mu_star, x.mu, x.sigma);
                }
            }
            csv
        }
    };
    emit(&out, &text)
}
