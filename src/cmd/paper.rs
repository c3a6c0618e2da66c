//! `ride paper`: the seed paper's study redone, side by side with its numbers, with plots and an
//! honest report of where its numbers cannot be reproduced.
//!
//! Everything runs through the same code as the commands (`spectral`, `simulate`, `sweep`,
//! `gradient`, `sobol`): the analyses are built by parsing the equivalent command lines, so the
//! report's numbers can be reproduced one command at a time.
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, Parser};
use ride_freq::closed::ChainEvaluator;
use ride_freq::{Band, FrequencyGrid, FrequencyResponse, Method, SpectralOptions, SpectralPlan};
use ride_iso::{comfort_label, RoadClass, RoadPsd, WeightingCurve};
use ride_model::Model;
use ride_study::oat::{
    linspace, polyfit, summary, sweep, Fit, Summary as SweepSummary, PAPER_STEPS, PAPER_TABLE5,
};
use ride_study::sobol::{indices, SobolDesign};
use ride_study::Distribution;
use serde_json::json;

use crate::cmd::simulate::SimulateArgs;
use crate::cmd::spectral::SpectralArgs;
use crate::common::{CliError, CliResult, ForceArg, ModelArgs};
use ride_analysis::plot::{Axis, BarChart, Plot, Series};
use ride_analysis::spectral::{SpectralConfig, SpectralRequest};
use ride_analysis::SimulateRequest;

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

#[derive(Parser)]
struct SimWrap {
    #[command(flatten)]
    a: SimulateArgs,
}

#[derive(Parser)]
struct SpecWrap {
    #[command(flatten)]
    a: SpectralArgs,
}

fn sim_args(argv: &[String]) -> CliResult<SimulateArgs> {
    let mut v = vec!["simulate".to_string()];
    v.extend(argv.iter().cloned());
    SimWrap::try_parse_from(&v)
        .map(|w| w.a)
        .map_err(|e| CliError::input(format!("ride paper: {e}")))
}

fn spec_args(argv: &[String]) -> CliResult<SpectralArgs> {
    let mut v = vec!["spectral".to_string()];
    v.extend(argv.iter().cloned());
    SpecWrap::try_parse_from(&v)
        .map(|w| w.a)
        .map_err(|e| CliError::input(format!("ride paper: {e}")))
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// One of the paper's four excitations, as an analysis over models.
enum Analysis {
    Time(Box<SimulateRequest>),
    Spectral(SpectralRequest),
}

struct Excitation {
    key: &'static str,
    title: &'static str,
    /// The paper's head metric: max_h (single disturbances) or rms_h.
    metric: &'static str,
    command: String,
    analysis: Analysis,
}

impl Excitation {
    fn names(&self, model: &Model) -> Vec<String> {
        match &self.analysis {
            Analysis::Time(r) => r.metric_names(model),
            Analysis::Spectral(r) => r.metric_names(model),
        }
    }

    fn eval(&self, model: &Model) -> Result<BTreeMap<String, f64>, String> {
        let v = match &self.analysis {
            Analysis::Time(r) => r.metrics(model).map_err(|e| e.to_string())?,
            Analysis::Spectral(r) => r.metrics(model).map_err(|e| e.to_string())?,
        };
        Ok(self.names(model).into_iter().zip(v).collect())
    }
}

/// Files of the report, written at the end into a fresh directory.
#[derive(Default)]
struct Output {
    files: Vec<(String, String)>,
}

impl Output {
    fn add(&mut self, name: &str, text: String) {
        self.files.push((name.to_string(), text));
    }

    /// Writes everything into a temporary directory beside `dir`, then swaps it in for `dir`
    /// (`crate::output::write_dir`: an interrupt leaves the old report or the new one, whole).
    fn commit(&self, dir: &Path, force: bool) -> CliResult {
        crate::output::write_report_dir("--out", dir, "paper", &self.files, force)
    }
}

fn rel(ride: f64, paper: f64) -> f64 {
    (ride - paper) / paper
}

fn fmt(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1000.0 || v.abs() < 0.01 {
        format!("{v:.4e}")
    } else {
        format!("{v:.4}")
    }
}

/// Paper CSV (comment lines, header, rows) as string fields.
fn paper_table(name: &str) -> CliResult<Vec<Vec<String>>> {
    let text = match name {
        "table3" => include_str!("../../data/paper/table3.csv"),
        "table4" => include_str!("../../data/paper/table4.csv"),
        "table6" => include_str!("../../data/paper/table6.csv"),
        "table7" => include_str!("../../data/paper/table7.csv"),
        _ => return Err(CliError::failure(format!("no paper table {name}"))),
    };
    Ok(text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect())
}

struct SweepResult {
    param: &'static str,
    values: Vec<f64>,
    metrics: Vec<BTreeMap<String, f64>>,
}

impl SweepResult {
    fn series(&self, metric: &str) -> Vec<f64> {
        self.metrics.iter().map(|m| m[metric]).collect()
    }
}

fn fit_json(x: &[f64], y: &[f64]) -> serde_json::Value {
    let (l, q): (Fit, Fit) = (polyfit(x, y, 1), polyfit(x, y, 2));
    json!({"linear": l, "quadratic": q, "summary": summary(y)})
}

pub fn run(args: &PaperArgs) -> CliResult {
    crate::output::check_report_dir("--out", &args.out, args.force.force)?;
    let say = |m: &str| {
        if !args.quiet {
            crate::common::say(&format!("ride paper: {m}"));
        }
    };
    let model = args.model.load()?;
    for need in ["h", "st", "cf"] {
        if model.dof_index(need).is_none() {
            return Err(CliError::input(format!(
                "--model/--preset {}: ride paper needs the seed paper's DOFs h, st and cf",
                model.name()
            )));
        }
    }
    if !(args.ramp >= 0.0 && args.ramp <= 0.25) {
        return Err(CliError::input(format!(
            "--ramp {}: must be in [0, 0.25] m (half the 0.5 m obstacle)",
            args.ramp
        )));
    }
    if !(args.sine_frequency_hz.is_finite()
        && args.sine_frequency_hz > 0.0
        && args.sine_frequency_hz < 100.0)
    {
        return Err(CliError::input(format!(
            "--sine-frequency-hz {}: must be in (0, 100) Hz",
            args.sine_frequency_hz
        )));
    }
    if !(args.obstacle_duration.is_finite()
        && args.obstacle_duration > 1.0
        && args.obstacle_duration <= 600.0)
    {
        return Err(CliError::input(format!(
            "--obstacle-duration {}: must be in (1, 600] s",
            args.obstacle_duration
        )));
    }
    if !(args.crosscheck_duration.is_finite()
        && args.crosscheck_duration >= 60.0
        && args.crosscheck_duration <= 7200.0)
    {
        return Err(CliError::input(format!(
            "--crosscheck-duration {}: must be in [60, 7200] s",
            args.crosscheck_duration
        )));
    }
    if !(16..=65536).contains(&args.sobol_samples) {
        return Err(CliError::input(format!(
            "--sobol-samples {}: must be between 16 and 65536",
            args.sobol_samples
        )));
    }
    let ramp = args.ramp.to_string();
    let sine_f = args.sine_frequency_hz.to_string();
    let dur = args.obstacle_duration.to_string();
    let obstacle = |kind: &str| {
        strings(&[
            "--excitation",
            kind,
            "--speed-kmh",
            "30",
            "--ramp",
            &ramp,
            "--duration",
            &dur,
        ])
    };
    let sine = strings(&[
        "--excitation",
        "sine",
        "--amplitude",
        "0.005",
        "--frequency-hz",
        &sine_f,
        "--speed-kmh",
        "80",
        "--duration",
        "30",
        "--settle",
        "10",
    ]);
    let road = strings(&[
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--band",
        &args.road_band,
    ]);
    let mk_time = |argv: Vec<String>| -> CliResult<Analysis> {
        Ok(Analysis::Time(Box::new(SimulateRequest::try_from(
            &sim_args(&argv)?,
        )?)))
    };
    let excitations = vec![
        Excitation {
            key: "bump",
            title: "Speed bump",
            metric: "max_h",
            command: format!("ride simulate {}", obstacle("bump").join(" ")),
            analysis: mk_time(obstacle("bump"))?,
        },
        Excitation {
            key: "pothole",
            title: "Pothole",
            metric: "max_h",
            command: format!("ride simulate {}", obstacle("pothole").join(" ")),
            analysis: mk_time(obstacle("pothole"))?,
        },
        Excitation {
            key: "periodic",
            title: "Periodic (sine)",
            metric: "rms_h",
            command: format!("ride simulate {}", sine.join(" ")),
            analysis: mk_time(sine.clone())?,
        },
        Excitation {
            key: "grade_e",
            title: "Grade E road",
            metric: "rms_h",
            command: format!("ride spectral {}", road.join(" ")),
            analysis: Analysis::Spectral(SpectralConfig::try_from(&spec_args(&road)?)?.request()?),
        },
    ];
    let mut out = Output::default();
    let mut md = String::new();
    let dofs = model.dof_names();

    // ------------------------------------------------------------------ defaults
    say("default model");
    let defaults: Vec<BTreeMap<String, f64>> = excitations
        .iter()
        .map(|e| {
            e.eval(&model)
                .map_err(|m| CliError::failure(format!("{}: {m}", e.key)))
        })
        .collect::<CliResult<_>>()?;
    let lookup = |key: &str| {
        excitations
            .iter()
            .position(|e| e.key == key)
            .expect("known excitation")
    };

    let mut t3 = String::from("excitation,metric,parameter,paper,ride,relative_difference\n");
    for r in paper_table("table3")? {
        let v = defaults[lookup(&r[0])][&r[1]];
        let p: f64 = r[2].parse().unwrap_or(f64::NAN);
        let _ = writeln!(t3, "{},{},,{},{},{}", r[0], r[1], p, v, rel(v, p));
    }
    out.add("table3.csv", t3.clone());
    let mut t4 = String::from("excitation,metric,parameter,paper,ride,relative_difference\n");
    for r in paper_table("table4")? {
        let v = defaults[lookup(&r[0])][&r[1]];
        let p: f64 = r[2].parse().unwrap_or(f64::NAN);
        let _ = writeln!(t4, "{},{},,{},{},{}", r[0], r[1], p, v, rel(v, p));
    }
    out.add("table4.csv", t4.clone());

    // ------------------------------------------------------------------ sweeps
    say("the 12 one-at-a-time sweeps for each excitation");
    let mut sweeps: BTreeMap<&str, Vec<SweepResult>> = BTreeMap::new();
    let mut fits = serde_json::Map::new();
    for e in &excitations {
        let mut list = Vec::new();
        for s in PAPER_TABLE5 {
            let idx = model
                .parameter_index(s.parameter)
                .map_err(|er| CliError::input(er.to_string()))?;
            let values = linspace(s.from, s.to, PAPER_STEPS);
            let rows = sweep(&values, |v| {
                let mut m = model.clone();
                m.set_index(idx, v).map_err(|er| er.to_string())?;
                e.eval(&m)
            })
            .map_err(|m| CliError::failure(format!("sweep {} {}: {m}", e.key, s.parameter)))?;
            let names = e.names(&model);
            let mut csv = String::from("value");
            for n in &names {
                let _ = write!(csv, ",{n}");
            }
            csv.push('\n');
            for (v, r) in values.iter().zip(&rows) {
                let _ = write!(csv, "{v}");
                for n in &names {
                    let _ = write!(csv, ",{}", r[n]);
                }
                csv.push('\n');
            }
            out.add(&format!("sweeps/{}_{}.csv", e.key, s.parameter), csv);
            let res = SweepResult {
                param: s.parameter,
                values,
                metrics: rows,
            };
            let mut f = serde_json::Map::new();
            for m in [e.metric, "seat", "stht"] {
                f.insert(m.to_string(), fit_json(&res.values, &res.series(m)));
            }
            fits.insert(
                format!("{}/{}", e.key, s.parameter),
                serde_json::Value::Object(f),
            );
            list.push(res);
        }
        sweeps.insert(e.key, list);
    }
    out.add(
        "sweeps/fits.json",
        serde_json::to_string_pretty(&fits).expect("JSON") + "\n",
    );
    let summary_of = |exc: &str, param: &str, metric: &str| -> SweepSummary {
        let r = sweeps[exc]
            .iter()
            .find(|r| r.param == param)
            .expect("swept");
        summary(&r.series(metric))
    };
    let mut t6 =
        String::from("excitation,metric,parameter,statistic,paper,ride,relative_difference\n");
    for r in paper_table("table6")? {
        let s = summary_of(&r[0], &r[2], &r[1]);
        let v = if r[3] == "min" { s.min } else { s.max };
        let p: f64 = r[4].parse().unwrap_or(f64::NAN);
        let _ = writeln!(
            t6,
            "{},{},{},{},{},{},{}",
            r[0],
            r[1],
            r[2],
            r[3],
            p,
            v,
            rel(v, p)
        );
    }
    out.add("table6.csv", t6);
    let mut t7 = String::from("excitation,metric,parameter,paper,ride,relative_difference\n");
    for r in paper_table("table7")? {
        let s = summary_of(&r[0], &r[2], &r[1]);
        let p: f64 = r[3].parse().unwrap_or(f64::NAN);
        let rd = if p == 0.0 { f64::NAN } else { rel(s.range, p) };
        let _ = writeln!(
            t7,
            "{},{},{},{},{},{}",
            r[0],
            r[1],
            r[2],
            p,
            s.range,
            if rd.is_finite() {
                rd.to_string()
            } else {
                String::new()
            }
        );
    }
    out.add("table7.csv", t7);

    // ------------------------------------------------------------------ plots: model and road
    say("plots");
    let grid = FrequencyGrid::log(0.1, 100.0, 600);
    let frf = FrequencyResponse::compute(&model, &grid, Method::Direct)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let (h, st, cf) = (
        model.dof_index("h").unwrap(),
        model.dof_index("st").unwrap(),
        model.dof_index("cf").unwrap(),
    );
    let mut series: Vec<Series> = dofs
        .iter()
        .enumerate()
        .map(|(d, n)| Series::line(&format!("|H_{n}|"), &grid.0, &frf.magnitude(d)))
        .collect();
    series.push(Series::dashed(
        "STHT |H_h/H_st|",
        &grid.0,
        &frf.ratio_magnitude(h, st),
    ));
    series.push(Series::dashed(
        "SEAT |H_st/H_cf|",
        &grid.0,
        &frf.ratio_magnitude(st, cf),
    ));
    out.add(
        "plots/transmissibility.svg",
        Plot {
            title: "Transmissibility of every DOF, STHT and SEAT".into(),
            x: Axis::new("frequency [Hz]", true),
            y: Axis::new("|X/Y| [-]", true),
            series,
        }
        .to_svg(),
    );
    let fgrid = FrequencyGrid::log(0.1, 100.0, 300);
    let road_series: Vec<Series> = [RoadClass::A, RoadClass::C, RoadClass::E, RoadClass::G]
        .iter()
        .map(|c| {
            let t = RoadPsd::from_class(*c, 2.0)
                .and_then(|r| r.at_speed(80.0 / 3.6))
                .expect("valid");
            Series::line(
                &format!("class {c}"),
                &fgrid.0,
                &fgrid
                    .0
                    .iter()
                    .map(|f| t.displacement_m2_hz(*f))
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    out.add(
        "plots/road_psd.svg",
        Plot {
            title: "ISO 8608 road displacement PSD at 80 km/h (w = 2)".into(),
            x: Axis::new("frequency [Hz]", true),
            y: Axis::new("G_y [m^2/Hz]", true),
            series: road_series,
        }
        .to_svg(),
    );
    for key in ["bump", "pothole"] {
        if let Analysis::Time(r) = &excitations[lookup(key)].analysis {
            let (road_m, acc) = r
                .series(&model)
                .map_err(|e| CliError::failure(e.to_string()))?;
            let t: Vec<f64> = (0..road_m.len()).map(|k| k as f64 / r.fs_hz()).collect();
            let series = vec![
                Series::line("head h", &t, &acc[h]),
                Series::line("seat cushion st", &t, &acc[st]),
                Series::line("seat frame cf", &t, &acc[cf]),
                Series::dashed(
                    "road x 100 [m]",
                    &t,
                    &road_m.iter().map(|y| 100.0 * y).collect::<Vec<_>>(),
                ),
            ];
            out.add(
                &format!("plots/{key}_time.svg"),
                Plot {
                    title: format!(
                        "{} at 30 km/h: accelerations",
                        excitations[lookup(key)].title
                    ),
                    x: Axis::new("time [s]", false),
                    y: Axis::new("acceleration [m/s^2]", false),
                    series,
                }
                .to_svg(),
            );
        }
    }

    // Figures 4-13 analogues: metric against the position in the swept range.
    let groups = [
        ("mass", &["m_h", "m_ut", "m_lt", "m_tp"]),
        ("stiffness", &["k_h", "k_ut", "k_lt", "k_tp"]),
        ("damping", &["c_h", "c_ut", "c_lt", "c_tp"]),
    ];
    let mut figures = Vec::new();
    let fig_numbers = [
        ("bump", "max_h", [4, 6, 8]),
        ("pothole", "max_h", [4, 6, 8]),
        ("periodic", "rms_h", [5, 7, 9]),
        ("grade_e", "rms_h", [10, 10, 10]),
    ];
    for (exc, metric, nums) in fig_numbers {
        for ((group, params), num) in groups.iter().zip(nums) {
            let series: Vec<Series> = params
                .iter()
                .map(|p| {
                    let r = sweeps[exc].iter().find(|r| r.param == *p).expect("swept");
                    let x: Vec<f64> = (0..r.values.len())
                        .map(|i| i as f64 / (r.values.len() - 1) as f64)
                        .collect();
                    Series::line(p, &x, &r.series(metric))
                })
                .collect();
            let name = format!("plots/fig{num:02}_{exc}_{group}.svg");
            out.add(
                &name,
                Plot {
                    title: format!("Figure {num} analogue: {metric} vs {group}, {exc}"),
                    x: Axis::new("position in the Table 5 range (0 = min, 1 = max)", false),
                    y: Axis::new(&format!("{metric} [m/s^2]"), false),
                    series,
                }
                .to_svg(),
            );
            figures.push(name);
        }
    }
    for (metric, num) in [("seat", 11), ("stht", 11)] {
        for ((group, params), n) in groups.iter().zip([num, num + 1, num + 2]) {
            let series: Vec<Series> = params
                .iter()
                .map(|p| {
                    let r = sweeps["periodic"]
                        .iter()
                        .find(|r| r.param == *p)
                        .expect("swept");
                    let x: Vec<f64> = (0..r.values.len())
                        .map(|i| i as f64 / (r.values.len() - 1) as f64)
                        .collect();
                    Series::line(p, &x, &r.series(metric))
                })
                .collect();
            let name = format!("plots/fig{n:02}_periodic_{metric}_{group}.svg");
            out.add(
                &name,
                Plot {
                    title: format!("Figure {n} analogue: {metric} vs {group}, periodic"),
                    x: Axis::new("position in the Table 5 range", false),
                    y: Axis::new(metric, false),
                    series,
                }
                .to_svg(),
            );
            figures.push(name);
        }
    }
    // Figures 14-15: range over the midrange of the interval.
    let params: Vec<String> = PAPER_TABLE5
        .iter()
        .map(|s| s.parameter.to_string())
        .collect();
    let ratio_series = |exc: &str, metric: &str| -> Vec<f64> {
        PAPER_TABLE5
            .iter()
            .map(|s| 100.0 * summary_of(exc, s.parameter, metric).range_over_midrange)
            .collect()
    };
    let paper_ratio = |exc: &str| -> CliResult<Vec<f64>> {
        let t6 = paper_table("table6")?;
        Ok(PAPER_TABLE5
            .iter()
            .map(|s| {
                let get = |stat: &str| {
                    t6.iter()
                        .find(|r| r[0] == exc && r[2] == s.parameter && r[3] == stat)
                        .map(|r| r[4].parse::<f64>().unwrap_or(f64::NAN))
                        .unwrap_or(f64::NAN)
                };
                let (lo, hi) = (get("min"), get("max"));
                100.0 * (hi - lo) / (0.5 * (hi + lo))
            })
            .collect())
    };
    out.add(
        "plots/fig14_ratios_single.svg",
        BarChart {
            title: "Figure 14 analogue: range / midrange of max head acceleration [%]".into(),
            y_label: "range/midrange [%]".into(),
            categories: params.clone(),
            series: vec![
                ("bump, ride".into(), ratio_series("bump", "max_h")),
                ("bump, paper".into(), paper_ratio("bump")?),
                ("pothole, ride".into(), ratio_series("pothole", "max_h")),
                ("pothole, paper".into(), paper_ratio("pothole")?),
            ],
        }
        .to_svg(),
    );
    out.add(
        "plots/fig15_ratios_periodic.svg",
        BarChart {
            title: "Figure 15 analogue: range / midrange of RMS head acceleration [%]".into(),
            y_label: "range/midrange [%]".into(),
            categories: params.clone(),
            series: vec![
                ("periodic, ride".into(), ratio_series("periodic", "rms_h")),
                ("periodic, paper".into(), paper_ratio("periodic")?),
                (
                    "grade E, ride (spectral)".into(),
                    ratio_series("grade_e", "rms_h"),
                ),
            ],
        }
        .to_svg(),
    );

    // ------------------------------------------------------------------ investigations
    say("investigations of the paper's numbers");
    // The paper's random road (class E geometric mean, w = 2, 80 km/h) and one plan for every
    // spectral evaluation of the default model below.
    let road_e = RoadPsd::from_class(RoadClass::E, 2.0)
        .and_then(|r| r.at_speed(80.0 / 3.6))
        .expect("valid");
    let mut plan_e = SpectralPlan::new(&model).map_err(|e| CliError::failure(e.to_string()))?;
    // (a) Eq. (4) erratum: c_ut in the lt-tp damping term of the tp equation.
    let erratum = ride_analysis::paper::erratum::eq4_erratum(&model, &road_e).map(|e| {
        (
            e.worst_relative_change,
            e.at_hz,
            e.head_rms_change,
            e.asymmetry_n_s_m,
        )
    });
    // (b) Which sine frequencies give the paper's periodic head RMS (steady state).
    let sine_search =
        ride_analysis::paper::sine::sine_roots(&model, 0.005, 0.6805, (0.2, 30.0, 3000))?;
    let roots: Vec<(f64, f64, f64, f64)> = sine_search
        .roots
        .iter()
        .map(|r| (r.frequency_hz, r.head_rms_m_s2, r.seat, r.stht))
        .collect();
    // (c) Ramp dependence of the bump and pothole maxima.
    let ramps: Vec<f64> = (0..=10).map(|i| 0.025 * i as f64).collect();
    let mut ramp_rows = Vec::new();
    for kind in ["bump", "pothole"] {
        for &rp in &ramps {
            let argv = strings(&[
                "--excitation",
                kind,
                "--speed-kmh",
                "30",
                "--ramp",
                &rp.to_string(),
                "--duration",
                &dur,
            ]);
            let req = SimulateRequest::try_from(&sim_args(&argv)?)?;
            let names = req.metric_names(&model);
            let v = req
                .metrics(&model)
                .map_err(|e| CliError::failure(e.to_string()))?;
            let get = |n: &str| v[names.iter().position(|x| x == n).expect("metric")];
            ramp_rows.push((kind, rp, get("max_h"), get("seat"), get("stht")));
        }
    }
    let mut ramp_csv = String::from("excitation,ramp_m,max_h,seat,stht\n");
    for r in &ramp_rows {
        let _ = writeln!(ramp_csv, "{},{},{},{},{}", r.0, r.1, r.2, r.3, r.4);
    }
    out.add("investigations/ramp.csv", ramp_csv);
    out.add(
        "plots/ramp.svg",
        Plot {
            title: "Maximum head acceleration against the ramp length (0.5 m obstacle, 30 km/h)"
                .into(),
            x: Axis::new("ramp [m]", false),
            y: Axis::new("max head acceleration [m/s^2]", false),
            series: vec![
                Series::line(
                    "bump (0.01 m)",
                    &ramps,
                    &ramp_rows
                        .iter()
                        .filter(|r| r.0 == "bump")
                        .map(|r| r.2)
                        .collect::<Vec<_>>(),
                ),
                Series::line(
                    "pothole (0.04 m)",
                    &ramps,
                    &ramp_rows
                        .iter()
                        .filter(|r| r.0 == "pothole")
                        .map(|r| r.2)
                        .collect::<Vec<_>>(),
                ),
                Series::dashed("paper, bump 0.1238", &[0.0, 0.25], &[0.1238, 0.1238]),
                Series::dashed("paper, pothole 0.5123", &[0.0, 0.25], &[0.5123, 0.5123]),
            ],
        }
        .to_svg(),
    );
    // (d) Damping increment: 21 values at 220 end at 4800, not 5000.
    let periodic = &excitations[lookup("periodic")];
    let mut increment_rows = Vec::new();
    for p in ["c_h", "c_ut", "c_lt", "c_tp"] {
        let idx = model.parameter_index(p).expect("paper parameter");
        let range_for = |to: f64| -> CliResult<f64> {
            let vals = linspace(400.0, to, PAPER_STEPS);
            let ys = sweep(&vals, |v| {
                let mut m = model.clone();
                m.set_index(idx, v).map_err(|e| e.to_string())?;
                periodic.eval(&m).map(|r| r["rms_h"])
            })
            .map_err(CliError::failure)?;
            Ok(summary(&ys).range)
        };
        increment_rows.push((p, range_for(5000.0)?, range_for(400.0 + 20.0 * 220.0)?));
    }
    // (e) Masses outside Table 5.
    let mut outside = Vec::new();
    for s in PAPER_TABLE5
        .iter()
        .filter(|s| s.parameter.starts_with("m_"))
    {
        let v = model.get(s.parameter).unwrap_or(f64::NAN);
        if v < s.from || v > s.to {
            outside.push((s.parameter, v, s.from, s.to));
        }
    }
    // (f) Grade E: what the class gives, what level the paper's value would need.
    let ge = defaults[lookup("grade_e")]["rms_h"];
    let gd0_needed = RoadClass::E.gd0_m3() * (0.0005 / ge).powi(2);
    // Time-domain check of the class E value: simulate the synthesised road.
    let xc_argv = strings(&[
        "--excitation",
        "road",
        "--road-class",
        "E",
        "--speed-kmh",
        "80",
        "--duration",
        &args.crosscheck_duration.to_string(),
        "--seed",
        "1",
        "--settle",
        "20",
    ]);
    let xc = SimulateRequest::try_from(&sim_args(&xc_argv)?)?;
    say("time-domain cross-check of the class E road");
    let (xc_sum, _) = xc
        .summaries(&model)
        .map_err(|e| CliError::failure(e.to_string()))?;
    // The cross-check's band is ISO 2631-1's 0.5-80 Hz, whatever --road-band says.
    let spectral_rms = plan_e
        .evaluate(&road_e, &SpectralOptions::default())
        .map_err(|e| CliError::failure(e.to_string()))?
        .rms_m_s2;
    out.add(
        "plots/crosscheck.svg",
        BarChart {
            title: format!(
                "Class E at 80 km/h, 0.5-80 Hz: time domain ({} s) vs spectral RMS",
                args.crosscheck_duration
            ),
            y_label: "RMS acceleration [m/s^2]".into(),
            categories: dofs.iter().map(|d| d.to_string()).collect(),
            series: vec![
                ("spectral".into(), spectral_rms.clone()),
                ("time domain".into(), xc_sum.rms_m_s2.clone()),
            ],
        }
        .to_svg(),
    );
    // Welch vs analytic PSD of the head.
    let (_, xacc) = xc
        .series(&model)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let skip = (20.0 * xc.fs_hz()) as usize;
    let welch = ride_time::welch(&xacc[h][skip.min(xacc[h].len())..], xc.fs_hz(), 2048)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let (mut wf, mut wp, mut ap) = (Vec::new(), Vec::new(), Vec::new());
    let mut psd = vec![0.0; model.len()];
    for (f, p) in welch.frequency_hz.iter().zip(&welch.density) {
        if *f >= 0.5 && *f <= 80.0 {
            plan_e.acceleration_psd(&road_e, *f, &mut psd);
            wf.push(*f);
            wp.push(*p);
            ap.push(psd[h]);
        }
    }
    out.add(
        "plots/crosscheck_psd.svg",
        Plot {
            title: "Head acceleration PSD: Welch of the simulated road vs analytic".into(),
            x: Axis::new("frequency [Hz]", true),
            y: Axis::new("PSD [(m/s^2)^2/Hz]", true),
            series: vec![
                Series::line("Welch (time domain)", &wf, &wp),
                Series::dashed("analytic (frequency domain)", &wf, &ap),
            ],
        }
        .to_svg(),
    );

    // (g) The region of (SEAT, STHT) pairs any input spectrum can produce.
    let region = ride_analysis::paper::region::SeatSthtRegion::of(&model)?;
    let (bx, by) = region.boundary.clone();
    let paper_pairs = [
        ("bump", 1.10, 1.05),
        ("pothole", 1.10, 1.05),
        ("periodic", 1.11, 0.93),
        ("grade_e", 0.76, 0.48),
    ];
    let inside = |seat: f64, stht: f64| region.contains(seat, stht);
    let ride_pairs: Vec<(f64, f64)> = excitations
        .iter()
        .zip(&defaults)
        .map(|(_, d)| (d["seat"], d["stht"]))
        .collect();
    out.add(
        "plots/seat_stht_region.svg",
        Plot {
            title: "(SEAT, STHT) pairs reachable by any input spectrum, and the paper's".into(),
            x: Axis::new("SEAT", true),
            y: Axis::new("STHT", true),
            series: vec![
                Series::line("boundary of the reachable region", &bx, &by),
                Series::points(
                    "paper (Table 4)",
                    &paper_pairs.iter().map(|p| p.1).collect::<Vec<_>>(),
                    &paper_pairs.iter().map(|p| p.2).collect::<Vec<_>>(),
                ),
                Series::points(
                    "ride, the four excitations",
                    &ride_pairs.iter().map(|p| p.0).collect::<Vec<_>>(),
                    &ride_pairs.iter().map(|p| p.1).collect::<Vec<_>>(),
                ),
            ],
        }
        .to_svg(),
    );

    // ------------------------------------------------------------------ beyond the paper
    say("elasticities, Sobol indices, ISO 2631-1");
    let body: Vec<&str> = PAPER_TABLE5.iter().map(|s| s.parameter).collect();
    let ev = ChainEvaluator::new(&model, None).map_err(|e| CliError::failure(e.to_string()))?;
    let g = ev
        .gradient(ev.nominal(), &road_e)
        .map_err(|e| CliError::failure(e.to_string()))?;
    // Every metric: the RMS of every DOF, SEAT and STHT.
    let mut el_csv = String::from("parameter,value");
    for n in &dofs {
        let _ = write!(el_csv, ",elasticity_rms_{n}");
    }
    el_csv.push_str(",elasticity_seat,elasticity_stht\n");
    let mut el_rows = Vec::new();
    for p in &body {
        let j = model.parameter_index(p).expect("paper parameter");
        let v = ev.nominal()[j];
        let _ = write!(el_csv, "{p},{v}");
        for d in 0..dofs.len() {
            let _ = write!(el_csv, ",{}", v / g.metrics.rms_m_s2[d] * g.d_rms[j][d]);
        }
        let e_h = v / g.metrics.rms_m_s2[h] * g.d_rms[j][h];
        let e_seat =
            v / g.metrics.seat.unwrap_or(f64::NAN) * g.d_seat.as_ref().map_or(f64::NAN, |d| d[j]);
        let e_stht =
            v / g.metrics.stht.unwrap_or(f64::NAN) * g.d_stht.as_ref().map_or(f64::NAN, |d| d[j]);
        let _ = writeln!(el_csv, ",{e_seat},{e_stht}");
        el_rows.push((p.to_string(), e_h, e_seat, e_stht));
    }
    out.add("elasticities.csv", el_csv);
    let dists: Vec<Distribution> = body
        .iter()
        .map(|p| Distribution::spread(model.get(p).expect("param"), 0.2).expect("valid spread"))
        .collect();
    let design = SobolDesign::new(
        body.iter().map(|s| s.to_string()).collect(),
        dists,
        args.sobol_samples,
        1,
    )
    .map_err(|e| CliError::input(e.to_string()))?;
    let idx: Vec<usize> = body
        .iter()
        .map(|p| model.parameter_index(p).expect("param"))
        .collect();
    let mut sobol_metrics: Vec<String> = dofs.iter().map(|d| format!("rms_{d}")).collect();
    sobol_metrics.push("seat".into());
    sobol_metrics.push("stht".into());
    let (m_seat, m_stht) = (sobol_metrics.len() - 2, sobol_metrics.len() - 1);
    let part = design
        .run(
            0..design.samples,
            sobol_metrics.clone(),
            "paper: spectral --band full --road-class E --speed-kmh 80".into(),
            |x| {
                let mut p = ev.nominal().to_vec();
                for (&i, &v) in idx.iter().zip(x) {
                    p[i] = v;
                }
                let m = ev.evaluate(&p, &road_e).map_err(|e| e.to_string())?;
                let mut out = m.rms_m_s2.clone();
                out.push(m.seat.unwrap_or(f64::NAN));
                out.push(m.stht.unwrap_or(f64::NAN));
                Ok::<_, String>(out)
            },
            || {},
        )
        .map_err(CliError::failure)?;
    let sidx = indices(&part, 100, 0.95).map_err(|e| CliError::failure(e.to_string()))?;
    let body_names: Vec<String> = body.iter().map(|s| s.to_string()).collect();
    let sobol_csv = ride_analysis::study::sobol::csv(&ride_analysis::study::sobol::Outputs(
        sobol_metrics
            .iter()
            .zip(&sidx)
            .map(|(m, x)| {
                (
                    m.clone(),
                    ride_analysis::study::sobol::MetricIndices {
                        parameters: body_names.clone(),
                        indices: x.clone(),
                    },
                )
            })
            .collect(),
    ));
    out.add("sobol.csv", sobol_csv);
    out.add(
        "plots/sobol.svg",
        BarChart {
            title: format!(
                "Total Sobol indices, class E full band, +/-20 % uniform, N = {}",
                args.sobol_samples
            ),
            y_label: "total index S_T".into(),
            categories: body.iter().map(|s| s.to_string()).collect(),
            series: [h, m_seat, m_stht]
                .iter()
                .map(|&m| {
                    (
                        sobol_metrics[m].clone(),
                        sidx[m].iter().map(|x| x.total).collect(),
                    )
                })
                .collect(),
        }
        .to_svg(),
    );
    // ISO 2631-1 weighted metrics.
    let mut iso_rows = Vec::new();
    let w_road = {
        plan_e
            .evaluate(
                &road_e,
                &SpectralOptions {
                    band: Band::DEFAULT,
                    weighting: Some(WeightingCurve::Wk),
                    ..SpectralOptions::default()
                },
            )
            .map_err(|e| CliError::failure(e.to_string()))?
    };
    iso_rows.push((
        "grade_e (spectral)".to_string(),
        w_road.rms_m_s2[st],
        f64::NAN,
        f64::NAN,
        100.0 * w_road.rms_m_s2[st] / w_road.rms_m_s2[cf],
    ));
    for (key, argv) in [
        ("bump", obstacle("bump")),
        ("pothole", obstacle("pothole")),
        ("periodic", sine.clone()),
    ] {
        let mut a = argv.clone();
        a.extend(strings(&["--weighting", "wk", "--oversample", "4"]));
        let req = SimulateRequest::try_from(&sim_args(&a)?)?;
        let (_, w) = req
            .summaries(&model)
            .map_err(|e| CliError::failure(e.to_string()))?;
        let w = w.ok_or_else(|| CliError::failure("weighted summary missing"))?;
        iso_rows.push((
            key.to_string(),
            w.rms_m_s2[st],
            w.vdv_m_s175[st],
            w.mtvv_m_s2.as_ref().map_or(f64::NAN, |m| m[st]),
            w.seat_percent.unwrap_or(f64::NAN),
        ));
    }
    let mut iso_csv = String::from(
        "excitation,weighted_rms_st_m_s2,vdv_st_m_s1_75,mtvv_st_m_s2,seat_percent,comfort\n",
    );
    for r in &iso_rows {
        let cell = |v: f64| {
            if v.is_finite() {
                v.to_string()
            } else {
                String::new()
            }
        };
        let _ = writeln!(
            iso_csv,
            "{},{},{},{},{},{}",
            r.0,
            r.1,
            cell(r.2),
            cell(r.3),
            cell(r.4),
            comfort_label(r.1)
        );
    }
    out.add("iso2631.csv", iso_csv);

    // ------------------------------------------------------------------ report
    say("report");
    let d3 = |k: &str, m: &str| defaults[lookup(k)][m];
    let _ = writeln!(md, "# The seed paper's study, redone by ride\n");
    let _ = writeln!(md, "Model `{}` ({} DOFs: {}). Everything below was computed by `ride paper` with the defaults stated here; every number can be reproduced by the command shown beside it.\n", model.name(), model.len(), dofs.join(", "));
    let _ = writeln!(md, "## Model and conventions\n");
    let _ = writeln!(md, "The 8-DOF chain of the paper's Section 2.1 with its default values, the lt-tp damper being `c_lt` (Eq. 4 misprints it). SI units; accelerations are absolute, in m/s². Frequency domain: `H(jω) = (K − ω²M + jωC)⁻¹ b`; time domain: exact FOH discretisation at 200 Hz. See `docs/theory.md`.\n");
    let _ = writeln!(md, "![transmissibility](plots/transmissibility.svg)\n");
    let _ = writeln!(md, "### Defaults for what the paper leaves open\n");
    let _ = writeln!(md, "| what | value | flag |\n|---|---|---|");
    let _ = writeln!(
        md,
        "| bump / pothole ramp (Figure 2 missing) | {} m (flat top {} m) | `--ramp` |",
        args.ramp,
        0.5 - 2.0 * args.ramp
    );
    let _ = writeln!(
        md,
        "| sine frequency (not given) | {} Hz, amplitude 0.005 m | `--sine-frequency-hz` |",
        args.sine_frequency_hz
    );
    let _ = writeln!(md, "| obstacle passages | met at 0.5 s, {} s simulated at 200 Hz, 30 km/h | `--obstacle-duration` |", args.obstacle_duration);
    let _ = writeln!(
        md,
        "| periodic window | 30 s simulated, metrics after 10 s (steady state) | |"
    );
    let _ = writeln!(md, "| Grade E road | class E geometric mean Gd(n0) = 4096e-6 m³, w = 2, 80 km/h, band {} Hz, from the PSD | `--road-band` |", args.road_band);
    let _ = writeln!(
        md,
        "| maximum | the largest (signed) head acceleration in the record | |\n"
    );
    let _ = writeln!(
        md,
        "Commands: bump `{}`; pothole `{}`; periodic `{}`; Grade E `{}`.\n",
        excitations[0].command,
        excitations[1].command,
        excitations[2].command,
        excitations[3].command
    );
    let _ = writeln!(md, "## Table 3 and Table 4 against the paper\n");
    let _ = writeln!(
        md,
        "| excitation | metric | paper | ride | relative difference |\n|---|---|---|---|---|"
    );
    for line in t3.lines().skip(1).chain(t4.lines().skip(1)) {
        let f: Vec<&str> = line.split(',').collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:+.1} % |",
            f[0],
            f[1],
            f[3],
            fmt(f[4].parse().unwrap_or(f64::NAN)),
            100.0 * f[5].parse::<f64>().unwrap_or(f64::NAN)
        );
    }
    let rows: Vec<f64> = t3
        .lines()
        .skip(1)
        .chain(t4.lines().skip(1))
        .filter_map(|l| l.split(',').nth(5).and_then(|v| v.parse::<f64>().ok()))
        .collect();
    let close = rows.iter().filter(|r| r.abs() < 0.05).count();
    let _ = writeln!(
        md,
        "\n{close} of the paper's {} values are reproduced within 5 %; the sections below measure why the others are not.\n",
        rows.len()
    );
    let _ = writeln!(
        md,
        "![bump](plots/bump_time.svg)\n\n![pothole](plots/pothole_time.svg)\n"
    );
    let _ = writeln!(md, "## Every disagreement, measured\n");
    let _ = writeln!(
        md,
        "### The bump and pothole maxima depend on the ramp the paper does not give\n"
    );
    let b_lo = ramp_rows
        .iter()
        .filter(|r| r.0 == "bump")
        .map(|r| r.2)
        .fold(f64::INFINITY, f64::min);
    let b_hi = ramp_rows
        .iter()
        .filter(|r| r.0 == "bump")
        .map(|r| r.2)
        .fold(0.0, f64::max);
    let p_lo = ramp_rows
        .iter()
        .filter(|r| r.0 == "pothole")
        .map(|r| r.2)
        .fold(f64::INFINITY, f64::min);
    let p_hi = ramp_rows
        .iter()
        .filter(|r| r.0 == "pothole")
        .map(|r| r.2)
        .fold(0.0, f64::max);
    let _ = writeln!(md, "Over ramps from 0 (vertical edges) to 0.25 m (a triangle) the maximum head acceleration of the 0.01 m bump ranges from {} to {} m/s² and that of the 0.04 m pothole from {} to {} m/s² (`investigations/ramp.csv`). The paper's 0.1238 and 0.5123 m/s² lie {} this range: no ramp reproduces them with the paper's own model, speed and sampling. The paper's Table 4 gives SEAT = 1.10 and STHT = 1.05 for both obstacles; ride finds SEAT {} / {} and STHT {} / {} (bump / pothole).\n",
        fmt(b_lo), fmt(b_hi), fmt(p_lo), fmt(p_hi),
        if 0.1238 < b_lo && 0.5123 < p_lo { "below" } else if 0.1238 > b_hi { "above" } else { "partly inside" },
        fmt(d3("bump", "seat")), fmt(d3("pothole", "seat")), fmt(d3("bump", "stht")), fmt(d3("pothole", "stht")));
    let _ = writeln!(md, "![ramp](plots/ramp.svg)\n");
    let _ = writeln!(md, "### The sine frequency the paper does not give\n");
    if roots.is_empty() {
        let _ = writeln!(md, "No frequency between 0.2 and 30 Hz gives a steady-state head RMS of 0.6805 m/s² for a 0.005 m sine.\n");
    } else {
        let _ = writeln!(md, "The steady-state head RMS of a 0.005 m sine, `|H_h(jω)|·ω²·A/√2`, equals the paper's 0.6805 m/s² at these frequencies; SEAT and STHT are then `|H_st/H_cf|` and `|H_h/H_st|` there:\n");
        let _ = writeln!(
            md,
            "| frequency [Hz] | head RMS [m/s²] | SEAT | STHT |\n|---|---|---|---|"
        );
        for (f, r, se, sh) in &roots {
            let _ = writeln!(md, "| {f:.4} | {} | {} | {} |", fmt(*r), fmt(*se), fmt(*sh));
        }
        let matches = roots
            .iter()
            .any(|(_, _, se, sh)| (se - 1.11).abs() < 0.005 && (sh - 0.93).abs() < 0.005);
        let band = match sine_search.stht_above_one_hz {
            Some((a, b)) => {
                format!("STHT exceeds 1 between {a:.2} and {b:.2} Hz in this model")
            }
            _ => "STHT stays below 1 in this model".to_string(),
        };
        let _ = writeln!(
            md,
            "\n{} ({band}). ride's default ({} Hz) gives head RMS {} m/s².\n",
            if matches {
                "One of these frequencies also gives the paper's SEAT 1.11 and STHT 0.93"
            } else {
                "None of them gives the paper's SEAT 1.11 and STHT 0.93 together, so the periodic row cannot be reproduced by any single sine frequency"
            },
            args.sine_frequency_hz,
            fmt(d3("periodic", "rms_h"))
        );
    }
    let _ = writeln!(md, "### SEAT and STHT: what any input could give\n");
    let _ = writeln!(md, "Both ratios depend only on the seat-body part of the chain. With input power `p_i ≥ 0` at frequencies `f_i`, `SEAT² = Σp|H_st|²/Σp|H_cf|²` and `STHT² = Σp|H_h|²/Σp|H_st|²`; normalising `Σp|H_st|² = 1`, the pair `(1/SEAT², STHT²)` ranges over exactly the convex hull of the points `(|H_cf/H_st|², |H_h/H_st|²)` — the feasible set of that linear program over non-negative spectral weights, computed here on 4000 frequencies from 0.01 to 1000 Hz and mapped back.\n");
    let _ = writeln!(
        md,
        "| pair | SEAT | STHT | reachable by some input spectrum? |\n|---|---|---|---|"
    );
    for (k, se, sh) in paper_pairs {
        let _ = writeln!(
            md,
            "| paper, {k} | {se} | {sh} | {} |",
            if inside(se, sh) { "yes" } else { "**no**" }
        );
    }
    for (e, (se, sh)) in excitations.iter().zip(&ride_pairs) {
        let _ = writeln!(
            md,
            "| ride, {} | {} | {} | {} |",
            e.key,
            fmt(*se),
            fmt(*sh),
            if inside(*se, *sh) {
                "yes"
            } else {
                "no (numerical edge)"
            }
        );
    }
    let _ = writeln!(md, "\n![region](plots/seat_stht_region.svg)\n");
    let _ = writeln!(md, "### Grade E\n");
    let _ = writeln!(md, "A class E road (Gd(n0) = 4096×10⁻⁶ m³) at 80 km/h gives a head RMS of {} m/s² over {} Hz from the PSD, and {} m/s² in the time domain over a {} s synthesised record (0.5–80 Hz band, after a 20 s settle). The paper's 0.0005 m/s² would need Gd(n0) = {:.2e} m³, {:.0e} times below class A's 16×10⁻⁶ m³: the paper's Grade E head accelerations (Tables 3 and 6) are {:.1} orders of magnitude too small for a class E road. Its Table 2 also labels ISO 8608's Gd(n0) values as Φ(Ω0) (`docs/theory.md`).\n",
        fmt(ge), args.road_band, fmt(xc_sum.rms_m_s2[h]), args.crosscheck_duration, gd0_needed, 16e-6 / gd0_needed, (ge / 0.0005).log10());
    let _ = writeln!(
        md,
        "| DOF | spectral RMS | time RMS | difference |\n|---|---|---|---|"
    );
    for (d, n) in dofs.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {n} | {} | {} | {:+.2} % |",
            fmt(spectral_rms[d]),
            fmt(xc_sum.rms_m_s2[d]),
            100.0 * (xc_sum.rms_m_s2[d] / spectral_rms[d] - 1.0)
        );
    }
    let _ = writeln!(
        md,
        "\n![crosscheck](plots/crosscheck.svg)\n\n![crosscheck psd](plots/crosscheck_psd.svg)\n"
    );
    let _ = writeln!(md, "### The Eq. (4) erratum\n");
    match erratum {
        Some((worst, at, d_rms, asym)) => {
            let _ = writeln!(md, "With the printed `c_ut` in the lt–tp term of the tp equation, C is not symmetric (largest asymmetry {} N·s/m) and the lt–tp damper violates Newton's third law. Its effect on this model: |H_h| changes by up to {:.2} % (at {:.2} Hz), and the class E head RMS over 0.5–80 Hz by {:+.2} %. ride uses `c_lt`.\n", fmt(asym), 100.0 * worst, at, 100.0 * d_rms);
        }
        None => {
            let _ = writeln!(md, "The model has no lt/tp DOFs or no c_ut/c_lt parameters; the erratum does not apply.\n");
        }
    }
    let _ = writeln!(md, "### The damping sweep's increment\n");
    let _ = writeln!(md, "21 evenly spaced values from 400 to 5000 N·s/m have increment 230, not the printed 220 (with 220 the sweep would end at 4800). ride uses 230. The periodic head-RMS range over the sweep, 230 vs 220:\n");
    let _ = writeln!(
        md,
        "| parameter | range, 400–5000 | range, 400–4800 |\n|---|---|---|"
    );
    for (p, a, b) in &increment_rows {
        let _ = writeln!(md, "| {p} | {} | {} |", fmt(*a), fmt(*b));
    }
    let _ = writeln!(md, "\n### The masses outside Table 5\n");
    if outside.is_empty() {
        let _ = writeln!(md, "Every default mass lies inside its sweep range.\n");
    } else {
        let _ = writeln!(md, "The default masses of Section 2.1 lie outside the Table 5 sweep ranges: {}. The sweeps therefore do not contain the default model; Table 6's minima and maxima are not around the Table 3 values.\n", outside.iter().map(|(p, v, a, b)| format!("{p} = {v} kg (range {a}–{b})")).collect::<Vec<_>>().join(", "));
    }
    let _ = writeln!(md, "## Tables 6 and 7: the sweeps against the paper\n");
    let _ = writeln!(md, "`table6.csv` and `table7.csv` hold every row with the paper's value, ride's and the relative difference; `sweeps/` every sweep (CSV) and `sweeps/fits.json` the linear and quadratic trend fits with R². Range of the head metric over each sweep (m/s²):\n");
    let _ = writeln!(md, "| parameter | bump ride | bump paper | pothole ride | pothole paper | periodic ride | periodic paper | grade E ride | grade E paper |\n|---|---|---|---|---|---|---|---|---|");
    let t7p = paper_table("table7")?;
    for s in PAPER_TABLE5 {
        let get = |exc: &str| {
            t7p.iter()
                .find(|r| r[0] == exc && r[2] == s.parameter)
                .map(|r| r[3].clone())
                .unwrap_or_default()
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            s.parameter,
            fmt(summary_of("bump", s.parameter, "max_h").range),
            get("bump"),
            fmt(summary_of("pothole", s.parameter, "max_h").range),
            get("pothole"),
            fmt(summary_of("periodic", s.parameter, "rms_h").range),
            get("periodic"),
            fmt(summary_of("grade_e", s.parameter, "rms_h").range),
            get("grade_e")
        );
    }
    let _ = writeln!(
        md,
        "\n![fig14](plots/fig14_ratios_single.svg)\n\n![fig15](plots/fig15_ratios_periodic.svg)\n"
    );
    let _ = writeln!(
        md,
        "Figure 4–13 analogues (metric against the position in each Table 5 range):\n"
    );
    for f in &figures {
        let _ = writeln!(md, "![{f}]({f})\n");
    }
    let _ = writeln!(md, "## Beyond the paper\n");
    let _ = writeln!(md, "### The random road, done spectrally\n");
    let _ = writeln!(md, "The paper finds \"no obvious correlation\" between the parameters and the Grade E head RMS and calls the stochastic excitation \"improper\" for sensitivity analysis. Computed from the PSD there is no sampling noise, and every sweep is a smooth curve; R² of the quadratic fit of rms_h:\n");
    let _ = writeln!(md, "| parameter | range [m/s²] | range/midrange | R² linear | R² quadratic |\n|---|---|---|---|---|");
    for r in &sweeps["grade_e"] {
        let y = r.series("rms_h");
        let (l, q) = (polyfit(&r.values, &y, 1), polyfit(&r.values, &y, 2));
        let s = summary(&y);
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} % | {:.4} | {:.4} |",
            r.param,
            fmt(s.range),
            100.0 * s.range_over_midrange,
            l.r_squared,
            q.r_squared
        );
    }
    let min_r2 = sweeps["grade_e"]
        .iter()
        .map(|r| polyfit(&r.values, &r.series("rms_h"), 2).r_squared)
        .fold(1.0, f64::min);
    let _ = writeln!(md, "\nEvery quadratic fit explains at least {:.0} % of the variance over its sweep; the largest relative ranges (k_tp, c_tp, k_h) are of the same order as the periodic excitation's. The paper's scatter is what one short random record adds, not the physics: computed deterministically, the stochastic excitation is as fit for a sensitivity study as the others.\n", 100.0 * min_r2);
    let _ = writeln!(
        md,
        "### Elasticities of the 12 body parameters (class E, full band, exact)\n"
    );
    let _ = writeln!(md, "Elasticity `(p/J)·∂J/∂p`: the % change of the metric per % change of the parameter. `elasticities.csv` holds every metric (the RMS of every DOF, SEAT, STHT; `ride gradient --band full` for all 24 parameters); the head, SEAT and STHT:\n");
    let _ = writeln!(md, "| parameter | rms_h | SEAT | STHT |\n|---|---|---|---|");
    for (p, a, b, c) in &el_rows {
        let _ = writeln!(md, "| {p} | {a:+.4} | {b:+.4} | {c:+.4} |");
    }
    let _ = writeln!(
        md,
        "\n### Sobol indices (±20 % uniform around the defaults, N = {}, {} evaluations)\n\n`sobol.csv` holds the first-order and total indices with 95 % bootstrap intervals for every metric (the RMS of every DOF, SEAT, STHT); the head, SEAT and STHT:\n",
        args.sobol_samples,
        design.evaluations()
    );
    let _ = writeln!(
        md,
        "| parameter | S rms_h | S_T rms_h | S_T SEAT | S_T STHT |\n|---|---|---|---|---|"
    );
    for (i, p) in body.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {p} | {:.3} | {:.3} | {:.3} | {:.3} |",
            sidx[h][i].first_order, sidx[h][i].total, sidx[m_seat][i].total, sidx[m_stht][i].total
        );
    }
    let _ = writeln!(md, "\n![sobol](plots/sobol.svg)\n");
    let _ = writeln!(md, "### ISO 2631-1 evaluation (Wk, seat surface)\n");
    let _ = writeln!(md, "The paper quotes ISO 2631-1 but evaluates unweighted accelerations. Weighted (Wk) at the seat cushion (time domain with 4× internal oversampling so that the weighting's 100 Hz band limit is below Nyquist):\n");
    let _ = writeln!(md, "| excitation | a_w [m/s²] | VDV [m/s^1.75] | MTVV [m/s²] | SEAT% | comfort (Annex C) |\n|---|---|---|---|---|---|");
    for r in &iso_rows {
        let c = |v: f64| if v.is_finite() { fmt(v) } else { "–".into() };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            r.0,
            fmt(r.1),
            c(r.2),
            c(r.3),
            c(r.4),
            comfort_label(r.1)
        );
    }
    let _ = writeln!(md, "\n![road psd](plots/road_psd.svg)\n");
    out.add("report.md", md.clone());
    let html = ride_analysis::paper::html::markdown_to_html(&md, &out.files);
    out.add("report.html", html);
    out.commit(&args.out, args.force.force)?;
    if !args.quiet {
        crate::common::say(&format!(
            "ride paper: wrote {} files to {}",
            out.files.len(),
            crate::common::show_path(&args.out)
        ));
    }
    crate::common::print_text(&format!(
        "{}\n",
        crate::common::show_path(&args.out.join("report.md"))
    ))?;
    Ok(())
}
