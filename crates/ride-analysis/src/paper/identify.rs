//! The report's identifiability and seat-optimum section (issue 19 point 3).
//!
//! **Identifiability.** The driver's apparent mass of the model itself, on 60 log-spaced
//! frequencies from 0.5 to 20 Hz, times `exp(0.05·N(0,1))` (5 % multiplicative noise, a fixed
//! splitmix64 seed), is refitted with [`crate::fit::fit`] (what `ride fit` runs): every body
//! parameter alone (the others known), then sets of them, each from a stated start. The estimates,
//! 95 % intervals and correlations show which parameters the apparent mass determines; the set
//! `(k_tp, c_tp, k_ut, c_ut)` is fitted from two starts, and from the second also to the exact
//! curve, to show its second minimum. Both targets are written as `ride fit` target CSVs.
//!
//! **Seat optimum.** [`crate::optimise::run`] (what `ride optimise` runs) minimises the seat
//! surface's Wk-weighted RMS acceleration (`rms_st`) over `k_cf, c_cf` on the class E road at
//! 80 km/h over the full band (the chain closed form and its adjoint: exact, microseconds per
//! evaluation), with the RMS seat-suspension travel `rel:cf:s` at most the paper seat's own, in
//! the box 0.5×–2× the paper's values (the design triangle's range), from the paper's seat. The
//! paper seat's values over ISO 2631-1's 0.5–80 Hz are reported beside, so that the difference
//! the band makes is stated: the Wk weighting leaves little acceleration outside it, the travel
//! (unweighted) a little more (0.06 % and 0.18 % at the paper's seat).
use std::fmt::Write as _;

use ride_freq::Band;
use ride_iso::WeightingCurve;
use ride_model::Model;

use super::markdown::fmt;
use crate::error::Result;
use crate::fit::{self, Bound, FitMode, FitReport, Quantity, QuantityModel, TargetPoint};
use crate::gradient::GradientConfig;
use crate::number::CsvWriter;
use crate::optimise::{self, metric, Constraint, OptimiseConfig, OptimiseReport};
use crate::plot::{Axis, Plot, Series};

/// The body parameters fitted one at a time.
pub const BODY: [&str; 12] = [
    "m_h", "k_h", "c_h", "m_ut", "k_ut", "c_ut", "m_lt", "k_lt", "c_lt", "m_tp", "k_tp", "c_tp",
];
/// The target's frequencies: `POINTS` log-spaced from `F1_HZ` to `F2_HZ`.
pub const F1_HZ: f64 = 0.5;
/// Highest target frequency, Hz.
pub const F2_HZ: f64 = 20.0;
/// Target points.
pub const POINTS: usize = 60;
/// Relative (log) standard deviation of the noise.
pub const NOISE: f64 = 0.05;
/// The noise's seed.
pub const SEED: u64 = 2024;
/// Start of a one-parameter fit, × truth.
pub const SINGLE_START: f64 = 1.2;
/// The fitted sets: label, parameters, start (× truth), target (`true`: the exact curve).
pub const SETS: [(&str, &[&str], &[f64], bool); 5] = [
    ("tp", &["k_tp", "c_tp"], &[1.2, 0.8], false),
    (
        "tp_mut_cut",
        &["k_tp", "c_tp", "m_ut", "c_ut"],
        &[1.3, 0.7, 0.8, 1.25],
        false,
    ),
    (
        "tp_ut_from_truth",
        &["k_tp", "c_tp", "k_ut", "c_ut"],
        &[1.0, 1.0, 1.0, 1.0],
        false,
    ),
    (
        "tp_ut_from_away",
        &["k_tp", "c_tp", "k_ut", "c_ut"],
        &[1.1, 1.1, 0.9, 0.9],
        false,
    ),
    (
        "tp_ut_from_away_exact",
        &["k_tp", "c_tp", "k_ut", "c_ut"],
        &[1.1, 1.1, 0.9, 0.9],
        true,
    ),
];
/// The seat optimum's box, × the paper's values.
pub const SEAT_BOX: (f64, f64) = (0.5, 2.0);

/// One fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitCase {
    /// The case's name in the CSVs.
    pub label: String,
    /// The fitted parameters, with their true values and starts.
    pub params: Vec<(String, f64, f64)>,
    /// True when fitted to the exact curve, not the noisy one.
    pub exact: bool,
    /// What `ride fit` reports.
    pub report: FitReport,
}

/// The seat optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatOptimum {
    /// Seat Wk RMS of the paper's seat, m/s².
    pub paper_wk_m_s2: f64,
    /// RMS seat travel of the paper's seat, m (the limit).
    pub paper_travel_m: f64,
    /// Seat Wk RMS and RMS seat travel of the paper's seat over 0.5–80 Hz (m/s², m).
    pub paper_in_band: (f64, f64),
    /// What `ride optimise` reports.
    pub report: OptimiseReport,
}

/// The section's results, or why the model has none.
#[derive(Debug, Clone, PartialEq)]
pub enum IdentifySection {
    /// The fits and the seat.
    Computed {
        /// The exact target.
        exact: Vec<TargetPoint>,
        /// The noisy target.
        noisy: Vec<TargetPoint>,
        /// The one-parameter fits (the order of [`BODY`]).
        singles: Vec<FitCase>,
        /// The sets (the order of [`SETS`]).
        sets: Vec<FitCase>,
        /// The seat.
        seat: Box<SeatOptimum>,
    },
    /// The model lacks what the section needs (named).
    NotApplicable(String),
}

/// splitmix64 and Box–Muller: a fixed, dependency-free normal generator.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn next(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

fn one_fit(
    model: &Model,
    label: String,
    names: &[&str],
    factors: &[f64],
    target: &[TargetPoint],
    exact: bool,
) -> Result<FitCase> {
    let mut start = model.clone();
    let mut params = Vec::new();
    for (n, f) in names.iter().zip(factors) {
        let t = model.get(n).map_err(super::failed)?;
        start.set(n, t * f).map_err(super::failed)?;
        params.push((n.to_string(), t, t * f));
    }
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    let report = fit::fit(
        &start,
        &Quantity::ApparentMass,
        &names,
        &[],
        target,
        &vec![1.0; target.len()],
        FitMode::Magnitude,
    )?;
    Ok(FitCase {
        label,
        params,
        exact,
        report,
    })
}

/// The analysis of the seat optimum (class E, 80 km/h, 0.5–80 Hz, Wk).
pub fn seat_analysis() -> GradientConfig {
    GradientConfig {
        weighting: Some(WeightingCurve::Wk),
        band: Band::Full,
        ..GradientConfig::default()
    }
}

/// Computes the section for `model`.
pub fn compute(model: &Model) -> Result<IdentifySection> {
    let missing: Vec<&str> = BODY
        .iter()
        .chain(&["k_cf", "c_cf"])
        .filter(|p| model.parameter_index(p).is_err())
        .copied()
        .chain(
            ["cf", "s"]
                .into_iter()
                .filter(|d| model.dof_index(d).is_none()),
        )
        .collect();
    if !missing.is_empty() {
        return Ok(IdentifySection::NotApplicable(format!(
            "model {} has no {}",
            crate::sanitize(model.name()),
            missing.join(", ")
        )));
    }
    let qm = QuantityModel::new(model, &Quantity::ApparentMass, &[])?;
    let mut s = qm.scratch();
    let mut exact = Vec::with_capacity(POINTS);
    for i in 0..POINTS {
        let f = F1_HZ * (F2_HZ / F1_HZ).powf(i as f64 / (POINTS - 1) as f64);
        let q = qm.evaluate(&[], f, &mut [], &mut s).ok_or_else(|| {
            crate::error::AnalysisError::failed(format!("the apparent mass is singular at {f} Hz"))
        })?;
        exact.push(TargetPoint {
            frequency_hz: f,
            magnitude: q.norm(),
            phase_deg: None,
            std: None,
        });
    }
    let mut g = Normal(SEED);
    let noisy: Vec<TargetPoint> = exact
        .iter()
        .map(|t| TargetPoint {
            magnitude: t.magnitude * (NOISE * g.next()).exp(),
            ..*t
        })
        .collect();
    let singles = BODY
        .iter()
        .map(|p| one_fit(model, p.to_string(), &[p], &[SINGLE_START], &noisy, false))
        .collect::<Result<Vec<_>>>()?;
    let sets = SETS
        .iter()
        .map(|(label, names, factors, on_exact)| {
            let target = if *on_exact { &exact } else { &noisy };
            one_fit(model, label.to_string(), names, factors, target, *on_exact)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(IdentifySection::Computed {
        exact,
        noisy,
        singles,
        sets,
        seat: Box::new(seat_optimum(model)?),
    })
}

fn seat_optimum(model: &Model) -> Result<SeatOptimum> {
    let params = vec!["k_cf".to_string(), "c_cf".to_string()];
    let mut analysis = seat_analysis();
    let names = ["rms_st".to_string(), "rms_rel_cf_s".to_string()];
    let metrics = metric::resolve(model, &mut analysis, "objective", &names)?;
    let p0 = [
        model.get("k_cf").map_err(super::failed)?,
        model.get("c_cf").map_err(super::failed)?,
    ];
    let (values, _) = metric::Source::new(model, &analysis, &params)?.evaluate(&p0, &metrics)?;
    let (paper_wk_m_s2, paper_travel_m) = (values[0], values[1]);
    analysis.band = Band::DEFAULT;
    let (in_band, _) = metric::Source::new(model, &analysis, &params)?.evaluate(&p0, &metrics)?;
    let config = OptimiseConfig {
        bounds: params
            .iter()
            .zip(p0)
            .map(|(n, p)| Bound {
                name: n.clone(),
                lo: SEAT_BOX.0 * p,
                hi: SEAT_BOX.1 * p,
            })
            .collect(),
        params,
        objective: names[0].clone(),
        constraints: vec![Constraint {
            metric: names[1].clone(),
            limit: paper_travel_m,
        }],
        analysis: seat_analysis(),
        starts: 0,
        seed: 0,
    };
    Ok(SeatOptimum {
        paper_wk_m_s2,
        paper_travel_m,
        paper_in_band: (in_band[0], in_band[1]),
        report: optimise::run(model, &config)?,
    })
}

fn unit(name: &str) -> &'static str {
    match &name[..1] {
        "m" => "kg",
        "k" => "N/m",
        _ => "N·s/m",
    }
}

fn put(w: std::io::Result<()>) {
    w.expect("writing CSV into memory");
}

fn target_csv(points: &[TargetPoint], what: &str) -> String {
    let mut csv = CsvWriter::string();
    for p in points {
        put(csv.number_row(&[p.frequency_hz, p.magnitude]));
    }
    // The comment line first: the csv crate writes records, not comments.
    format!(
        "# the driver's apparent mass |M(f)| of the model, kg, {what}; a ride fit --quantity apparent-mass target\nfrequency_hz,magnitude\n{}",
        csv.finish_string()
    )
}

fn fits_csv(cases: &[&FitCase]) -> String {
    let mut csv = CsvWriter::string();
    put(csv.text_row([
        "case",
        "target",
        "parameter",
        "unit",
        "truth",
        "initial",
        "estimate",
        "std_error",
        "ci95_lo",
        "ci95_hi",
        "estimate_over_truth",
        "cost",
        "rms_log_residual",
        "iterations",
        "converged",
    ]));
    for c in cases {
        for (name, truth, initial) in &c.params {
            let p = c.report.parameters.get(name).expect("fitted");
            put(csv.text(&c.label));
            put(csv.text(if c.exact { "exact" } else { "noisy" }));
            put(csv.text(name));
            put(csv.text(unit(name)));
            put(csv.numbers(&[*truth, *initial, p.value]));
            put(csv.finite_or_empty(p.std_error));
            put(csv.finite_or_empty(p.ci95.map(|c| c[0])));
            put(csv.finite_or_empty(p.ci95.map(|c| c[1])));
            put(csv.numbers(&[p.value / truth, c.report.cost, c.report.rms_log_residual]));
            put(csv.text(c.report.iterations.to_string()));
            put(csv.text(c.report.converged.to_string()));
            put(csv.end_row());
        }
    }
    csv.finish_string()
}

fn correlations_csv(cases: &[FitCase]) -> String {
    let mut csv = CsvWriter::string();
    put(csv.text_row(["case", "parameter_a", "parameter_b", "correlation"]));
    for c in cases {
        for (a, row) in &c.report.correlation.0 {
            for (b, r) in &row.0 {
                put(csv.text(&c.label));
                put(csv.text(a));
                put(csv.text(b));
                put(csv.finite_or_empty(*r));
                put(csv.end_row());
            }
        }
    }
    csv.finish_string()
}

fn seat_csv(seat: &SeatOptimum) -> String {
    let r = &seat.report;
    let k = r.parameters.get("k_cf").expect("k_cf");
    let c = r.parameters.get("c_cf").expect("c_cf");
    let con = &r.constraints[0];
    let mut csv = CsvWriter::string();
    put(csv.text_row([
        "k_cf_paper_n_m",
        "c_cf_paper_n_s_m",
        "k_cf_optimal_n_m",
        "c_cf_optimal_n_s_m",
        "k_cf_at_bound",
        "c_cf_at_bound",
        "seat_wk_rms_paper_m_s2",
        "seat_wk_rms_optimal_m_s2",
        "travel_rms_paper_m",
        "travel_rms_optimal_m",
        "travel_limit_m",
        "multiplier_m_s2_per_m",
        "kkt_residual",
        "converged",
        "seat_wk_rms_paper_0.5_80hz_m_s2",
        "travel_rms_paper_0.5_80hz_m",
    ]));
    put(csv.numbers(&[k.initial, c.initial, k.value, c.value]));
    put(csv.text(k.at_bound.to_string()));
    put(csv.text(c.at_bound.to_string()));
    put(csv.numbers(&[
        seat.paper_wk_m_s2,
        r.objective.value,
        seat.paper_travel_m,
        con.value,
        con.limit,
        con.multiplier,
        r.kkt_residual,
    ]));
    put(csv.text(r.converged.to_string()));
    put(csv.numbers(&[seat.paper_in_band.0, seat.paper_in_band.1]));
    put(csv.end_row());
    csv.finish_string()
}

fn fit_svg(exact: &[TargetPoint], noisy: &[TargetPoint], sets: &[FitCase]) -> String {
    let f: Vec<f64> = exact.iter().map(|p| p.frequency_hz).collect();
    let mut series = vec![
        Series::line(
            "the model's apparent mass (truth)",
            &f,
            &exact.iter().map(|p| p.magnitude).collect::<Vec<_>>(),
        ),
        Series::points(
            "with 5 % noise (the target)",
            &f,
            &noisy.iter().map(|p| p.magnitude).collect::<Vec<_>>(),
        ),
    ];
    if let Some(c) = sets.iter().find(|c| c.label == "tp_ut_from_away") {
        let y: Vec<f64> = c.report.fitted.iter().map(|p| p.model).collect();
        series.push(Series::dashed(
            "fit of k_tp, c_tp, k_ut, c_ut from (1.1, 1.1, 0.9, 0.9)× truth",
            &f,
            &y,
        ));
    }
    Plot {
        title: "Refitting the driver to its own apparent mass".into(),
        x: Axis::new("frequency [Hz]", true),
        y: Axis::new("apparent mass |M(f)| [kg]", false),
        series,
    }
    .to_svg()
}

/// The report files of the section, `(relative path, contents)`.
pub fn files(section: &IdentifySection) -> Vec<(String, String)> {
    let IdentifySection::Computed {
        exact,
        noisy,
        singles,
        sets,
        seat,
    } = section
    else {
        return Vec::new();
    };
    let all: Vec<&FitCase> = singles.iter().chain(sets).collect();
    vec![
        (
            "identify/apparent_mass_target.csv".into(),
            target_csv(
                noisy,
                &format!("times exp({NOISE}·N(0,1)), splitmix64 seed {SEED}"),
            ),
        ),
        (
            "identify/apparent_mass_exact.csv".into(),
            target_csv(exact, "without noise"),
        ),
        ("identify/fits.csv".into(), fits_csv(&all)),
        ("identify/correlations.csv".into(), correlations_csv(sets)),
        ("identify/seat_optimum.csv".into(), seat_csv(seat)),
        (
            "plots/identify_apparent_mass.svg".into(),
            fit_svg(exact, noisy, sets),
        ),
    ]
}

fn interval(c: &FitCase, name: &str) -> String {
    let p = c.report.parameters.get(name).expect("fitted");
    let t = c.params.iter().find(|(n, ..)| n == name).expect("fitted").1;
    match p.ci95 {
        Some([lo, hi]) => format!("{} [{}, {}]", fmt(p.value / t), fmt(lo / t), fmt(hi / t)),
        None if p.at_bound => format!("{} (on its bound, no interval)", fmt(p.value / t)),
        None => format!("{} (no interval)", fmt(p.value / t)),
    }
}

/// The section's Markdown.
pub fn markdown(md: &mut String, section: &IdentifySection) {
    let _ = writeln!(
        md,
        "### Identifiability of the driver from its apparent mass, and the optimal seat\n"
    );
    let IdentifySection::Computed {
        singles,
        sets,
        seat,
        ..
    } = section
    else {
        if let IdentifySection::NotApplicable(why) = section {
            let _ = writeln!(md, "Not computed: {why} (the section needs the Boileau–Rakheja driver's 12 parameters, k_cf, c_cf and the DOFs cf and s, as `paper-8dof` has).\n");
        }
        return;
    };
    let _ = writeln!(md, "The driver was fitted to measured apparent mass; how well does the apparent mass determine it? The model's own apparent mass on {POINTS} log-spaced frequencies from {F1_HZ} to {F2_HZ} Hz, times exp(0.05·N(0,1)) (5 % noise, seed {SEED}; `identify/apparent_mass_target.csv`), is refitted with `ride fit --quantity apparent-mass` (log-magnitude residuals, intervals from the Jacobian with the residual variance). Values are estimate/truth with the 95 % interval/truth (`identify/fits.csv`, correlations in `identify/correlations.csv`).\n");
    let _ = writeln!(md, "Each body parameter alone, the other eleven known, from {SINGLE_START}× its value:\n\n| parameter | estimate/truth [95 % interval] | interval half-width |\n|---|---|---|");
    for c in singles {
        let (name, t, _) = &c.params[0];
        let p = c.report.parameters.get(name).expect("fitted");
        let width = p
            .ci95
            .filter(|[_, hi]| hi.is_finite())
            .map(|[lo, hi]| format!("{:.1} %", 50.0 * (hi - lo) / t))
            .unwrap_or_else(|| "unbounded".into());
        let _ = writeln!(md, "| {name} | {} | {width} |", interval(c, name));
    }
    let _ = writeln!(md, "\nSets fitted together (start × truth; cost ½Σr²):\n\n| set | target | start | estimate/truth [95 % interval] | truth outside its interval | largest \\|r\\| | cost |\n|---|---|---|---|---|---|---|");
    for c in sets {
        let names: Vec<&str> = c.params.iter().map(|(n, ..)| n.as_str()).collect();
        let start: Vec<String> = c
            .params
            .iter()
            .map(|(_, t, i)| format!("{}", i / t))
            .collect();
        let est: Vec<String> = names
            .iter()
            .map(|n| format!("{n} {}", interval(c, n)))
            .collect();
        let mut worst = (0.0f64, String::new());
        for (a, row) in &c.report.correlation.0 {
            for (b, r) in &row.0 {
                if let Some(r) = r {
                    if a < b && r.abs() > worst.0.abs() {
                        worst = (*r, format!("{a}–{b}"));
                    }
                }
            }
        }
        let _ = writeln!(
            md,
            "| {} | {} | ({}) | {} | {} | {:+.3} ({}) | {} |",
            names.join(", "),
            if c.exact { "exact" } else { "noisy" },
            start.join(", "),
            est.join("; "),
            outside(c),
            worst.0,
            worst.1,
            fmt(c.report.cost)
        );
    }
    let by = |l: &str| sets.iter().find(|c| c.label == l).expect("a set");
    let (truth_start, away, away_exact) = (
        by("tp_ut_from_truth"),
        by("tp_ut_from_away"),
        by("tp_ut_from_away_exact"),
    );
    let ratios = |c: &FitCase| -> String {
        c.params
            .iter()
            .map(|(n, t, _)| {
                format!(
                    "{:.3}",
                    c.report.parameters.get(n).expect("fitted").value / t
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let same = truth_start.params.iter().all(|(n, ..)| {
        let v = |c: &FitCase| c.report.parameters.get(n).expect("fitted").value;
        (v(truth_start) / v(away) - 1.0).abs() < 1e-3
    });
    let well: Vec<&str> = singles
        .iter()
        .filter(|c| half_width(c).is_some_and(|w| w < 0.1))
        .map(|c| c.params[0].0.as_str())
        .collect();
    let poor: Vec<&str> = singles
        .iter()
        .filter(|c| half_width(c).is_none_or(|w| w > 0.2))
        .map(|c| c.params[0].0.as_str())
        .collect();
    let _ = writeln!(md, "\nAlone, {} are determined to better than ±10 % and {} to no better than ±20 % (or not at all: an estimate run to its bound or an unbounded interval; the head's k_h and c_h act above the 20 Hz the apparent mass is measured to, the head–torso mode of the model being near √(k_h/m_h)/2π = {} Hz). These intervals are the best case, the other parameters known; fitted together, the parameters trade off (the correlations), the intervals widen, and a linearised interval can miss the truth.\n", well.join(", "), poor.join(", "), fmt((truth_start_k_h(singles) / truth_m_h(singles)).sqrt() / (2.0 * std::f64::consts::PI)));
    let _ = writeln!(md, "(k_tp, c_tp, k_ut, c_ut) has a second minimum: fitted to the exact curve from ({}) × truth, it ends at ({}) × truth with cost {} instead of 0 at the truth, a minimum of the model itself, not of the noise. On the noisy target the fit from the truth ends at ({}) × truth, cost {}, and from ({}) × truth at ({}) × truth, cost {}: {}. The noise's cost (about ½·{POINTS}·0.05²) dwarfs the second minimum's, so the apparent mass alone cannot separate k_ut from k_tp: the linearised intervals, local by construction, do not show that. The fits of the tests use (k_tp, c_tp, m_ut, c_ut) for that reason.\n", starts(away_exact), ratios(away_exact), fmt(away_exact.report.cost), ratios(truth_start), fmt(truth_start.report.cost), starts(away), ratios(away), fmt(away.report.cost), if same { "both starts reach the same point, the two minima merged by the noise into one valley far from the truth" } else { "the two starts end at different points" });
    let _ = writeln!(
        md,
        "![refitting the driver to its own apparent mass](plots/identify_apparent_mass.svg)\n"
    );
    let r = &seat.report;
    let (k, c) = (
        r.parameters.get("k_cf").expect("k_cf"),
        r.parameters.get("c_cf").expect("c_cf"),
    );
    let con = &r.constraints[0];
    let bound = |b: bool| if b { " (on its bound)" } else { "" };
    let _ = writeln!(
        md,
        "#### The optimal seat suspension under the paper seat's travel\n"
    );
    let _ = writeln!(md, "`ride optimise --params k_cf,c_cf --objective rms_st --weighting wk --constraint rms_rel_cf_s<=LIMIT --bounds k_cf={}×,{}× --bounds c_cf={}×,{}× --band full --starts 0` on the class E road at 80 km/h over the full band (`--band full`: the exact closed form): the seat surface's Wk-weighted RMS acceleration minimised with the RMS seat-suspension travel `rel:cf:s` at most the paper seat's own, {} mm. Over ISO 2631-1's 0.5–80 Hz the paper seat's are {} m/s² and {} mm: the full band adds {:.2} % to the Wk RMS and {:.2} % to the travel, so the question is the same one, without the band's truncation. The limit is the paper's seat because the paper gives no stroke: the question is then what the same travel could buy. The box is the design triangle's range, 0.5× to 2× the paper's values; the seat stays one whose static sag is at most twice the paper's (a decade box, `ride optimise`'s default, puts k_cf on its lower bound, a cushion that sags ten times as far). `identify/seat_optimum.csv`.\n", SEAT_BOX.0, SEAT_BOX.1, SEAT_BOX.0, SEAT_BOX.1, fmt(1e3 * seat.paper_travel_m), fmt(seat.paper_in_band.0), fmt(1e3 * seat.paper_in_band.1), 100.0 * (seat.paper_wk_m_s2 / seat.paper_in_band.0 - 1.0), 100.0 * (seat.paper_travel_m / seat.paper_in_band.1 - 1.0));
    let _ = writeln!(md, "| seat | k_cf [N/m] | c_cf [N·s/m] | seat Wk RMS [m/s²] | travel RMS [mm] |\n|---|---|---|---|---|");
    let _ = writeln!(
        md,
        "| the paper's | {} | {} | {} | {} |",
        fmt(k.initial),
        fmt(c.initial),
        fmt(seat.paper_wk_m_s2),
        fmt(1e3 * seat.paper_travel_m)
    );
    let _ = writeln!(
        md,
        "| optimal | {}{} | {}{} | {} | {} |",
        fmt(k.value),
        bound(k.at_bound),
        fmt(c.value),
        bound(c.at_bound),
        fmt(r.objective.value),
        fmt(1e3 * con.value)
    );
    let _ = writeln!(md, "\nThe optimum lowers the seat Wk RMS by {:.1} % at the same travel ({}). The constraint's multiplier is {} (m/s²)/m: another millimetre of RMS travel would lower the seat Wk RMS by about {} m/s². KKT residual {}{}.\n", 100.0 * (1.0 - r.objective.value / seat.paper_wk_m_s2), if con.active { "the travel limit binds" } else { "the travel limit does not bind" }, fmt(con.multiplier), fmt(1e-3 * con.multiplier), fmt(r.kkt_residual), if r.converged { "" } else { " (not converged)" });
}

fn starts(c: &FitCase) -> String {
    c.params
        .iter()
        .map(|(_, t, i)| format!("{}", i / t))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The relative half-width of a one-parameter fit's interval (`None`: no finite interval).
fn half_width(c: &FitCase) -> Option<f64> {
    let (name, t, _) = &c.params[0];
    let p = c.report.parameters.get(name).expect("fitted");
    p.ci95
        .filter(|[_, hi]| hi.is_finite())
        .map(|[lo, hi]| 0.5 * (hi - lo) / t)
}

fn truth_of(singles: &[FitCase], name: &str) -> f64 {
    singles
        .iter()
        .find(|c| c.params[0].0 == name)
        .expect("a body parameter")
        .params[0]
        .1
}

fn truth_start_k_h(singles: &[FitCase]) -> f64 {
    truth_of(singles, "k_h")
}

fn truth_m_h(singles: &[FitCase]) -> f64 {
    truth_of(singles, "m_h")
}

/// The parameters whose 95 % interval excludes the truth (or "none").
fn outside(c: &FitCase) -> String {
    let v: Vec<&str> = c
        .params
        .iter()
        .filter(|(n, t, _)| {
            c.report
                .parameters
                .get(n)
                .expect("fitted")
                .ci95
                .is_some_and(|[lo, hi]| !(lo <= *t && *t <= hi))
        })
        .map(|(n, ..)| n.as_str())
        .collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}
