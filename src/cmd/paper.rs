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

/// With `RIDE_PAPER_TIMING` set, a line per section on stderr (even with `--quiet`): its wall and
/// CPU time (user + sys, every thread): a profile per section without a profiler
/// (docs/PERFORMANCE.md).
struct Sections {
    last: std::cell::RefCell<(std::time::Instant, f64, String)>,
}

impl Sections {
    fn new() -> Option<Self> {
        std::env::var_os("RIDE_PAPER_TIMING").map(|_| Sections {
            last: std::cell::RefCell::new((
                std::time::Instant::now(),
                cpu_seconds(),
                "loading".to_string(),
            )),
        })
    }

    /// Ends the section under way and starts `next`.
    fn lap(&self, next: &str) {
        let (t, c, label) =
            self.last
                .replace((std::time::Instant::now(), cpu_seconds(), next.to_string()));
        let (now, cpu) = {
            let l = self.last.borrow();
            (l.0, l.1)
        };
        crate::common::say(&format!(
            "ride paper: timing: {label}: {:.1} ms wall, {:.1} ms CPU",
            1e3 * (now - t).as_secs_f64(),
            1e3 * (cpu - c)
        ));
    }
}

/// CPU time of the process's live threads, s, from `/proc/self/task/*/schedstat` (Linux; 0
/// elsewhere).
fn cpu_seconds() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0.0;
    };
    tasks
        .flatten()
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .sum::<f64>()
        * 1e-9
}

pub fn run(args: &PaperArgs) -> CliResult {
    crate::output::check_report_dir("--out", &args.out, args.force.force)?;
    let timing = Sections::new();
    let say = |m: &str| {
        if let Some(t) = &timing {
            t.lap(m);
        }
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
    if let Some(t) = &timing {
        t.lap("writing the report directory");
    }
    crate::output::write_report_dir("--out", &args.out, "paper", &files, args.force.force)?;
    if let Some(t) = &timing {
        t.lap("");
    }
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
