//! `report.md`: every table beside the paper's, every disagreement measured, and what ride adds.
use std::fmt::Write as _;

use ride_study::oat::{polyfit, summary, PAPER_TABLE5};

use super::data::PaperData;
use super::render::{self, rel};
use super::{PaperResults, TableRow};
use crate::study::sobol::{negative_note, with_interval};

/// A number as the report prints it: four decimals, or four significant digits in exponent form
/// outside [0.01, 1000).
pub fn fmt(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1000.0 || v.abs() < 0.01 {
        format!("{v:.4e}")
    } else {
        format!("{v:.4}")
    }
}

/// The report's Markdown (`figures`: the Figure 4–13 analogues' file names).
pub fn report(r: &PaperResults, figures: &[String]) -> String {
    let mut md = String::new();
    introduction(&mut md, r);
    tables_3_4(&mut md, r);
    obstacles(&mut md, r);
    sine(&mut md, r);
    region(&mut md, r);
    grade_e(&mut md, r);
    errata(&mut md, r);
    tables_6_7(&mut md, r, figures);
    random_road(&mut md, r);
    elasticities_sobol_iso(&mut md, r);
    super::design::markdown(&mut md, &r.design);
    recording(&mut md, r);
    super::identify::markdown(&mut md, &r.identify);
    super::vehicle::markdown(&mut md, &r.vehicle);
    md
}

fn introduction(md: &mut String, r: &PaperResults) {
    let _ = writeln!(md, "# The seed paper's study, redone by ride\n");
    let _ = writeln!(md, "Model `{}` ({} DOFs: {}). Everything below was computed by `ride paper` with the defaults stated here; every number can be reproduced by the command shown beside it.\n", r.model, r.dofs.len(), r.dofs.join(", "));
    let _ = writeln!(md, "## Model and conventions\n");
    let _ = writeln!(md, "The 8-DOF chain of the paper's Section 2.1 with its default values, the lt-tp damper being `c_lt` (Eq. 4 misprints it). SI units; accelerations are absolute, in m/s². Frequency domain: `H(jω) = (K − ω²M + jωC)⁻¹ b`; time domain: exact FOH discretisation at 200 Hz. See `docs/theory.md`.\n");
    let _ = writeln!(md, "![transmissibility](plots/transmissibility.svg)\n");
    let _ = writeln!(md, "### Defaults for what the paper leaves open\n");
    let _ = writeln!(md, "| what | value | flag |\n|---|---|---|");
    let _ = writeln!(
        md,
        "| bump / pothole ramp (Figure 2 missing) | {} m (flat top {} m) | `--ramp` |",
        r.config.ramp_m,
        0.5 - 2.0 * r.config.ramp_m
    );
    let _ = writeln!(
        md,
        "| sine frequency (not given) | {} Hz, amplitude 0.005 m | `--sine-frequency-hz` |",
        r.config.sine_frequency_hz
    );
    let _ = writeln!(md, "| obstacle passages | met at 0.5 s, {} s simulated at 200 Hz, 30 km/h | `--obstacle-duration` |", r.config.obstacle_duration_s);
    let _ = writeln!(
        md,
        "| periodic window | 30 s simulated, metrics after 10 s (steady state) | |"
    );
    let _ = writeln!(md, "| Grade E road | class E geometric mean Gd(n0) = 4096e-6 m³, w = 2, 80 km/h, band {} Hz, from the PSD | `--road-band` |", r.config.road_band_text());
    let _ = writeln!(
        md,
        "| maximum | the largest (signed) head acceleration in the record | |\n"
    );
    let _ = writeln!(
        md,
        "Commands: bump `{}`; pothole `{}`; periodic `{}`; Grade E `{}`.\n",
        r.excitations[0].command,
        r.excitations[1].command,
        r.excitations[2].command,
        r.excitations[3].command
    );
}

fn tables_3_4(md: &mut String, r: &PaperResults) {
    let rows_34: Vec<&TableRow> = r.table3.iter().chain(&r.table4).collect();
    let _ = writeln!(md, "## Table 3 and Table 4 against the paper\n");
    let _ = writeln!(
        md,
        "| excitation | metric | paper | ride | relative difference |\n|---|---|---|---|---|"
    );
    for x in &rows_34 {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:+.1} % |",
            x.excitation,
            x.metric,
            x.paper,
            fmt(x.ride),
            100.0 * rel(x.ride, x.paper)
        );
    }
    let rows: Vec<f64> = rows_34.iter().map(|x| rel(x.ride, x.paper)).collect();
    let close = rows.iter().filter(|r| r.abs() < 0.05).count();
    let _ = writeln!(
        md,
        "\n{close} of the paper's {} values {} reproduced within 5 %; the sections below measure why the others are not.\n",
        rows.len(),
        if close == 1 { "is" } else { "are" }
    );
    let peaks: Vec<String> = r
        .peaks
        .iter()
        .map(|p| {
            format!(
                "the {}'s {} m/s² at the samples is {} m/s² between them (at {} s, {:+.2} %)",
                p.excitation,
                fmt(p.sampled_m_s2),
                fmt(p.exact_m_s2),
                fmt(p.time_s),
                100.0 * rel(p.exact_m_s2, p.sampled_m_s2)
            )
        })
        .collect();
    let _ = writeln!(
        md,
        "Table 3's `max_h` is the largest sample at {} Hz, as the paper reads it; the exact maximum of the held-road solution between the samples (`ride simulate --peaks exact`): {}.\n",
        r.peaks.first().map_or(0.0, |p| p.fs_hz),
        peaks.join("; ")
    );
    let _ = writeln!(
        md,
        "![bump](plots/bump_time.svg)\n\n![pothole](plots/pothole_time.svg)\n"
    );
}

fn obstacles(md: &mut String, r: &PaperResults) {
    let ramp_rows: Vec<(&str, f64, f64)> = r
        .ramps
        .iter()
        .map(|x| (x.excitation, x.ramp_m, x.max_h))
        .collect();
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
        fmt(r.default("bump", "seat")), fmt(r.default("pothole", "seat")), fmt(r.default("bump", "stht")), fmt(r.default("pothole", "stht")));
    let _ = writeln!(md, "![ramp](plots/ramp.svg)\n");
}

fn sine(md: &mut String, r: &PaperResults) {
    let roots: Vec<(f64, f64, f64, f64)> = r
        .sine
        .roots
        .iter()
        .map(|x| (x.frequency_hz, x.head_rms_m_s2, x.seat, x.stht))
        .collect();
    let _ = writeln!(md, "### The sine frequency the paper does not give\n");
    if roots.is_empty() {
        let _ = writeln!(md, "No frequency between 0.2 and 30 Hz gives a steady-state head RMS of 0.6805 m/s² for a 0.005 m sine.\n");
    } else {
        let _ = writeln!(md, "The steady-state head RMS of a 0.005 m sine, `|H_h(jω)|·ω²·A/√2`, equals the paper's 0.6805 m/s² at these frequencies; SEAT and STHT are then `|H_st/H_cf|` and `|H_h/H_st|` there:\n");
        let _ = writeln!(
            md,
            "| frequency [Hz] | head RMS [m/s²] | SEAT | STHT |\n|---|---|---|---|"
        );
        for (f, rms, se, sh) in &roots {
            let _ = writeln!(
                md,
                "| {f:.4} | {} | {} | {} |",
                fmt(*rms),
                fmt(*se),
                fmt(*sh)
            );
        }
        let matches = roots
            .iter()
            .any(|(_, _, se, sh)| (se - 1.11).abs() < 0.005 && (sh - 0.93).abs() < 0.005);
        let band = match r.sine.stht_above_one_hz {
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
            r.config.sine_frequency_hz,
            fmt(r.default("periodic", "rms_h"))
        );
    }
}

fn region(md: &mut String, r: &PaperResults) {
    let inside = |seat: f64, stht: f64| r.region.contains(seat, stht);
    let ride_pairs = render::ride_pairs(r);
    let _ = writeln!(md, "### SEAT and STHT: what any input could give\n");
    let _ = writeln!(md, "Both ratios depend only on the seat-body part of the chain. With input power `p_i ≥ 0` at frequencies `f_i`, `SEAT² = Σp|H_st|²/Σp|H_cf|²` and `STHT² = Σp|H_h|²/Σp|H_st|²`; normalising `Σp|H_st|² = 1`, the pair `(1/SEAT², STHT²)` ranges over exactly the convex hull of the points `(|H_cf/H_st|², |H_h/H_st|²)` — the feasible set of that linear program over non-negative spectral weights, computed here on 4000 frequencies from 0.01 to 1000 Hz and mapped back.\n");
    let _ = writeln!(
        md,
        "| pair | SEAT | STHT | reachable by some input spectrum? |\n|---|---|---|---|"
    );
    for (k, se, sh) in render::paper_pairs() {
        let _ = writeln!(
            md,
            "| paper, {k} | {se} | {sh} | {} |",
            if inside(se, sh) { "yes" } else { "**no**" }
        );
    }
    for (e, (se, sh)) in r.excitations.iter().zip(&ride_pairs) {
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
}

fn grade_e(md: &mut String, r: &PaperResults) {
    let h = r.dofs.iter().position(|d| d == "h").expect("checked");
    let (ge, gd0_needed) = (r.grade_e.head_rms_m_s2, r.grade_e.gd0_needed_m3);
    let (time_rms, spectral_rms) = (&r.crosscheck.time_rms, &r.crosscheck.spectral_rms);
    let _ = writeln!(md, "### Grade E\n");
    let _ = writeln!(md, "A class E road (Gd(n0) = 4096×10⁻⁶ m³) at 80 km/h gives a head RMS of {} m/s² over {} Hz from the PSD, and {} m/s² in the time domain over a {} s synthesised record (0.5–80 Hz band, after a 20 s settle; simulated at {} Hz, {}× the paper's 200 Hz: at 200 Hz the FOH hold alone lowers the RMS of u by 1.25 % and of s by 1.0 %, a sampling bias ∝ 1/fs², the same for every seed and record length, that `ride crosscheck` predicts from the poles and that lies outside the band of the record's scatter; at 800 Hz it is 0.08 %). The ±2σ band of the figure, σ = 1/(2√(B_e·T)) with each DOF's equivalent bandwidth B_e, is the scatter of a record with random (Rayleigh) amplitudes; this road's amplitudes are deterministic, which leaves only the 20 s cut from the periodic record to scatter (measured on the 600 s record over seeds 1–8 at 200 Hz: u −1.26 % ± 0.05 %, h +0.07 % ± 0.22 %, against σ = 0.37 % and 1.33 %), so the band is conservative. The paper's 0.0005 m/s² would need Gd(n0) = {:.2e} m³, {:.0e} times below class A's 16×10⁻⁶ m³: the paper's Grade E head accelerations (Tables 3 and 6) are {:.1} orders of magnitude too small for a class E road. Its Table 2 also labels ISO 8608's Gd(n0) values as Φ(Ω0) (`docs/theory.md`).\n",
        fmt(ge), r.config.road_band_text(), fmt(time_rms[h]), r.config.crosscheck_duration_s, 200 * super::CROSSCHECK_OVERSAMPLE, super::CROSSCHECK_OVERSAMPLE, gd0_needed, 16e-6 / gd0_needed, (ge / 0.0005).log10());
    let _ = writeln!(
        md,
        "| DOF | spectral RMS | time RMS | difference |\n|---|---|---|---|"
    );
    for (d, n) in r.dofs.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {n} | {} | {} | {:+.2} % |",
            fmt(spectral_rms[d]),
            fmt(time_rms[d]),
            100.0 * (time_rms[d] / spectral_rms[d] - 1.0)
        );
    }
    let _ = writeln!(
        md,
        "\n![crosscheck](plots/crosscheck.svg)\n\n![crosscheck psd](plots/crosscheck_psd.svg)\n"
    );
}

fn errata(md: &mut String, r: &PaperResults) {
    let erratum = r.erratum.map(|e| {
        (
            e.worst_relative_change,
            e.at_hz,
            e.head_rms_change,
            e.asymmetry_n_s_m,
        )
    });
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
    for x in &r.increments {
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            x.param,
            fmt(x.range_5000),
            fmt(x.range_4800)
        );
    }
    let _ = writeln!(md, "\n### The masses outside Table 5\n");
    if r.outside.is_empty() {
        let _ = writeln!(md, "Every default mass lies inside its sweep range.\n");
    } else {
        let _ = writeln!(md, "The default masses of Section 2.1 lie outside the Table 5 sweep ranges: {}. The sweeps therefore do not contain the default model; Table 6's minima and maxima are not around the Table 3 values.\n", r.outside.iter().map(|(p, v, a, b)| format!("{p} = {v} kg (range {a}–{b})")).collect::<Vec<_>>().join(", "));
    }
}

fn tables_6_7(md: &mut String, r: &PaperResults, figures: &[String]) {
    let summary_of = |exc: &str, param: &str, metric: &str| r.sweeps.summary(exc, param, metric);
    let _ = writeln!(md, "## Tables 6 and 7: the sweeps against the paper\n");
    let _ = writeln!(md, "`table6.csv` and `table7.csv` hold every row with the paper's value, ride's and the relative difference; `sweeps/` every sweep (CSV) and `sweeps/fits.json` the linear and quadratic trend fits with R². Range of the head metric over each sweep (m/s²):\n");
    let _ = writeln!(md, "| parameter | bump ride | bump paper | pothole ride | pothole paper | periodic ride | periodic paper | grade E ride | grade E paper |\n|---|---|---|---|---|---|---|---|---|");
    let t7p = PaperData::load().table7;
    for s in PAPER_TABLE5 {
        let get = |exc: &str| {
            t7p.0
                .iter()
                .find(|r| r.excitation == exc && r.parameter.as_deref() == Some(s.parameter))
                .map(|r| r.text.clone())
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
    for f in figures {
        let _ = writeln!(md, "![{f}]({f})\n");
    }
}

fn random_road(md: &mut String, r: &PaperResults) {
    let _ = writeln!(md, "## Beyond the paper\n");
    let _ = writeln!(md, "### The random road, done spectrally\n");
    let _ = writeln!(md, "The paper finds \"no obvious correlation\" between the parameters and the Grade E head RMS and calls the stochastic excitation \"improper\" for sensitivity analysis. Computed from the PSD there is no sampling noise, and every sweep is a smooth curve; R² of the quadratic fit of rms_h:\n");
    let _ = writeln!(md, "| parameter | range [m/s²] | range/midrange | R² linear | R² quadratic |\n|---|---|---|---|---|");
    for sw in &r.sweeps.by_excitation["grade_e"] {
        let y = sw.series("rms_h");
        let (l, q) = (polyfit(&sw.values, &y, 1), polyfit(&sw.values, &y, 2));
        let s = summary(&y);
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} % | {:.4} | {:.4} |",
            sw.param,
            fmt(s.range),
            100.0 * s.range_over_midrange,
            l.r_squared,
            q.r_squared
        );
    }
    let min_r2 = r.sweeps.by_excitation["grade_e"]
        .iter()
        .map(|r| polyfit(&r.values, &r.series("rms_h"), 2).r_squared)
        .fold(1.0, f64::min);
    let _ = writeln!(md, "\nEvery quadratic fit explains at least {:.0} % of the variance over its sweep; the largest relative ranges (k_tp, c_tp, k_h) are of the same order as the periodic excitation's. The paper's scatter is what one short random record adds, not the physics: computed deterministically, the stochastic excitation is as fit for a sensitivity study as the others.\n", 100.0 * min_r2);
}

fn elasticities_sobol_iso(md: &mut String, r: &PaperResults) {
    let h = r.dofs.iter().position(|d| d == "h").expect("checked");
    let s = &r.sobol;
    let (m_seat, m_stht) = (s.metrics.len() - 2, s.metrics.len() - 1);
    let _ = writeln!(
        md,
        "### Elasticities of the 12 body parameters (class E, full band, exact)\n"
    );
    let _ = writeln!(md, "Elasticity `(p/J)·∂J/∂p`: the % change of the metric per % change of the parameter. `elasticities.csv` holds every metric (the RMS of every DOF, SEAT, STHT; `ride gradient --band full` for all 24 parameters); the head, SEAT and STHT:\n");
    let _ = writeln!(md, "| parameter | rms_h | SEAT | STHT |\n|---|---|---|---|");
    for e in &r.elasticities {
        let (p, a, b, c) = (e.param, e.rms[h], e.seat, e.stht);
        let f = |v: f64| crate::number::fixed(v, 4, true);
        let _ = writeln!(md, "| {p} | {} | {} | {} |", f(a), f(b), f(c));
    }
    let _ = writeln!(
        md,
        "\n### Sobol indices (±20 % uniform around the defaults, N = {}, {} evaluations)\n\n`sobol.csv` holds the first-order and total indices with 95 % bootstrap intervals for every metric (the RMS of every DOF, SEAT, STHT); the head, SEAT and STHT, each index with its 95 % interval:\n",
        r.config.sobol_samples,
        s.evaluations
    );
    let _ = writeln!(
        md,
        "| parameter | S rms_h | S_T rms_h | S SEAT | S_T SEAT | S STHT | S_T STHT |\n|---|---|---|---|---|---|---|"
    );
    let mut negative = 0;
    for (i, p) in s.parameters.iter().enumerate() {
        let _ = write!(md, "| {p} |");
        for m in [h, m_seat, m_stht] {
            let x = &s.indices[m][i];
            negative += usize::from(x.first_order < 0.0) + usize::from(x.total < 0.0);
            let _ = write!(
                md,
                " {} | {} |",
                with_interval(x.first_order, x.first_order_ci),
                with_interval(x.total, x.total_ci)
            );
        }
        md.push('\n');
    }
    let note = negative_note(negative);
    if !note.is_empty() {
        // "note: …" as a sentence of the report.
        let _ = write!(md, "\nNote{}", &note["note".len()..]);
    }
    let _ = writeln!(md, "\n![sobol](plots/sobol.svg)\n");
    let _ = writeln!(md, "### ISO 2631-1 evaluation (Wk, seat surface)\n");
    let _ = writeln!(md, "The paper quotes ISO 2631-1 but evaluates unweighted accelerations. Weighted (Wk) at the seat cushion (time domain with 4× internal oversampling so that the weighting's 100 Hz band limit is below Nyquist):\n");
    let _ = writeln!(md, "A label from a_w holds only where ISO 2631-1's basic method suffices: crest factor ≤ 9, MTVV/a_w ≤ 1.5 and VDV/(a_w·T^¼) ≤ 1.75 (§6.2.1, §6.3.3); where one is exceeded the label is flagged and VDV or MTVV is the measure to use.\n");
    let _ = writeln!(md, "| excitation | a_w [m/s²] | VDV [m/s^1.75] | MTVV [m/s²] | crest factor [-] | MTVV/a_w [-] | VDV/(a_w·T^¼) [-] | SEAT% (ISO 10326-1, Wk) [%] | comfort (Annex C) |\n|---|---|---|---|---|---|---|---|---|");
    for x in &r.iso {
        let c = |v: f64| if v.is_finite() { fmt(v) } else { "–".into() };
        let k = &x.comfort;
        let label = match k.basic_method_sufficient {
            None => format!("{} (stationary Gaussian road)", k.label),
            Some(true) => k.label.clone(),
            Some(false) => format!(
                "{} **[{}: {}]**",
                k.label,
                crate::metrics::INSUFFICIENT,
                k.insufficiency.join(", ")
            ),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            x.excitation,
            fmt(x.weighted_rms_st_m_s2),
            c(x.vdv_st_m_s1_75),
            c(x.mtvv_st_m_s2),
            c(x.crest_factor_st),
            c(k.mtvv_ratio.unwrap_or(f64::NAN)),
            c(k.vdv_ratio.unwrap_or(f64::NAN)),
            c(x.seat_percent),
            label
        );
    }
    let _ = writeln!(md, "\n![road psd](plots/road_psd.svg)\n");
}

/// The rows of the recording comparison: the CSV's quantity name and its value on one side.
pub type RecordingRow = (&'static str, fn(&super::recording::SeatNumbers) -> f64);

/// The quantities of the recording comparison, in order.
pub const RECORDING_ROWS: [RecordingRow; 5] = [
    ("a_w_seat_m_s2", |s| s.a_w_seat_m_s2),
    ("a_w_floor_m_s2", |s| s.a_w_floor_m_s2),
    ("seat_percent", |s| s.seat_percent),
    ("vdv_seat_m_s1_75", |s| s.vdv_seat_m_s1_75),
    ("mtvv_seat_m_s2", |s| s.mtvv_seat_m_s2),
];

/// The largest relative difference between the recording and the model on the same road.
fn same_road_agreement(x: &super::recording::RecordingCheck) -> f64 {
    RECORDING_ROWS
        .iter()
        .map(|(_, f)| rel(f(&x.same_road), f(&x.measured)).abs())
        .fold(0.0, f64::max)
}

/// The recording's rounding (4 decimals of m/s², 0.1 mm/s²) relative to its smallest
/// evaluated a_w is about 2·10⁻⁵; the model that made it agrees far inside this.
const SAME_MODEL_AGREEMENT: f64 = 1e-5;

/// A relative difference in per cent, two decimals, without a negative zero.
fn percent(v: f64, reference: f64) -> String {
    let p = 100.0 * rel(v, reference);
    if p.abs() < 0.005 {
        "0.00 %".into()
    } else {
        format!("{p:+.2} %")
    }
}

fn recording(md: &mut String, r: &PaperResults) {
    let x = &r.recording;
    let agreement = same_road_agreement(x);
    let _ = writeln!(md, "### The model against a recording (`ride evaluate`)\n");
    let _ = writeln!(md, "How to cross-validate a model against a test drive (`docs/recordings.md`): evaluate the recording by ISO 2631-1, predict the same quantities with the model, compare. The example recording `{}` holds the seat base (floor) and the seat surface, vertical, at {} Hz. It is synthetic: the paper model (`paper-8dof` as built in) on a seeded class E road at 80 km/h, made by `ride simulate --out` (`data/recordings/make_example.py`).",
        x.recording, super::recording::EXAMPLE_FS_HZ);
    if agreement <= SAME_MODEL_AGREEMENT {
        let _ = writeln!(md, "The model's own prediction on the same road therefore agrees to the logger's rounding (0.1 mm/s²; here within {agreement:.1e} relative), which checks the measurement path (reader, weighting, windows, SEAT%) end to end;");
    } else {
        let _ = writeln!(md, "The model of this report is not the one that made the recording (its parameters or its structure differ from `paper-8dof`'s): its prediction on the same road differs by up to {:.2} %, which is the model's difference, not the measurement path's;", 100.0 * agreement);
    }
    let _ = writeln!(md, "the prediction from the class E PSD shows what one {} s record of a random road leaves, the spread below which a disagreement with a real measurement means nothing. Evaluated over {} samples (the first {} s left out for the weighting filters' start):\n",
        x.duration_s, x.samples, super::recording::SETTLE_S);
    let _ = writeln!(
        md,
        "| quantity (Wk) | recording | model, same road | difference | model, class E PSD | difference |\n|---|---|---|---|---|---|"
    );
    for (name, f) in RECORDING_ROWS {
        let (m, s, p) = (f(&x.measured), f(&x.same_road), f(&x.spectral));
        let cell = |v: f64| if v.is_finite() { fmt(v) } else { "–".into() };
        let diff = |v: f64| {
            if v.is_finite() {
                percent(v, m)
            } else {
                "–".into()
            }
        };
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {} | {} |",
            cell(m),
            cell(s),
            diff(s),
            cell(p),
            diff(p)
        );
    }
    let _ = writeln!(md);
    if !x.basic_method_sufficient {
        let _ = writeln!(md, "The basic method does not suffice at the seat surface ({}): a random road's 1 s running RMS wanders, and ISO 2631-1 §6.3 then asks for the VDV and the MTVV beside a_w.\n", x.insufficiency.join(", "));
    }
    if let Some(l) = x.rms_log_ratio {
        let _ = writeln!(md, "The recording's seat transmissibility (H1 by Welch, {} segments of 4 s) lies within an RMS log-ratio of {:.4} (about {:.1} %) of the model's |H_st/H_cf| over 0.5–80 Hz.\n", x.segments, l, 100.0 * l);
    }
    let _ = writeln!(
        md,
        "Commands: recording `{}`; same road `{}`; PSD `{}` (`recording.csv`).\n",
        x.commands[0], x.commands[1], x.commands[2]
    );
}
