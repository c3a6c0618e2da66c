//! The report's figures, each drawn for the one point it makes (issue 16):
//! - the transmissibility over 0.5–20 Hz, the seat ratios in a panel of their own;
//! - the ISO 8608 road PSD against the spatial frequency n with the class bands A–H;
//! - the bump and pothole records: accelerations, and the road in mm on an axis of its own;
//! - Figures 4–13: one panel per parameter, against its physical value with its unit, the model's
//!   default marked, and a y range of at least [`SWEEP_MIN_SPAN`] of the value (a 0.05 % change
//!   stays a flat line instead of filling the height);
//! - the cross-check as relative differences (%) per DOF inside the ±2σ band of a record of its
//!   length; the head's PSDs over the decades holding its energy;
//! - the (SEAT, STHT) region zoomed to the eight points, each labelled.
use ride_iso::{RoadClass, RoadPsd};

use super::render::{paper_pairs, ride_pairs};
use super::PaperResults;
use crate::frf::{transmissibility_figure, PlotOptions, TransmissibilityCurves};
use crate::plot::{Axis, Figure, Panel, Series};

/// Smallest y span of a sweep panel, as a fraction of the metric's value.
pub const SWEEP_MIN_SPAN: f64 = 0.1;

/// Decades of a PSD plot below its peak: what lies lower holds less than 10⁻⁴ of the peak's
/// density, a negligible share of the variance over the plotted band.
pub const PSD_DECADES: f64 = 4.0;

/// The transmissibility figure of the default model.
pub fn transmissibility(r: &PaperResults) -> String {
    let t = &r.transmissibility;
    let f = &t.frequency_hz;
    let curves = TransmissibilityCurves {
        labels: r.dof_labels.clone(),
        magnitude: t.magnitude.iter().map(|m| (f.clone(), m.clone())).collect(),
        phase: Vec::new(),
        unwrapped: false,
        stht: Some((f.clone(), t.stht.clone())),
        seat: Some((f.clone(), t.seat.clone())),
    };
    let (lo, hi) = (f[0], f[f.len() - 1]);
    transmissibility_figure(
        &format!("Transmissibility, model {}", r.model),
        &curves,
        (lo, hi),
        true,
        PlotOptions::default(),
    )
    .to_svg()
}

/// The ISO 8608 classes as bands between their limits, against n, and the paper's class E.
pub fn road_psd() -> String {
    let n: Vec<f64> = ride_freq::FrequencyGrid::log(0.01, 3.0, 120).0;
    let gd = |gd0: f64| -> Vec<f64> { n.iter().map(|v| gd0 * (v / 0.1).powi(-2)).collect() };
    let mut panel = Panel::new(
        "",
        Axis::new("spatial frequency n [cycles/m]", true),
        Axis::new("G_d(n) [m²/(cycles/m)]", true).decades(10.0),
        Vec::new(),
    );
    for (i, c) in RoadClass::ALL.iter().enumerate() {
        let g0 = c.gd0_m3();
        let (lo, hi) = c.limits_m3();
        let (lo, hi) = (lo.unwrap_or(g0 / 2.0), hi.unwrap_or(2.0 * g0));
        panel = panel.band(&format!("class {c}"), &n, &gd(lo), &gd(hi), i);
    }
    let e = RoadPsd::from_class(RoadClass::E, 2.0)
        .expect("class E")
        .gd0_m3();
    panel.series.push(
        Series::line(
            "class E geometric mean (the paper's road, w = 2)",
            &n,
            &gd(e),
        )
        .colour(3)
        .markers(false),
    );
    panel
        .vmarks
        .push(crate::plot::Mark::new("n0 = 0.1 cycles/m", 0.1));
    Figure::stacked(
        "ISO 8608 road displacement PSD: classes A-H between their limits (w = 2)",
        vec![panel],
        480.0,
    )
    .to_svg()
}

/// A passage: the accelerations, and the road under the tire on its own axis (mm).
pub fn time_record(ts: &super::TimeSeries) -> String {
    let t = &ts.time_s;
    // Time from 0 to half a second after the last sample above 1 % of the peak, in whole
    // half-seconds (the response has died out there; the record goes on).
    let peak =
        ts.h.iter()
            .chain(&ts.st)
            .chain(&ts.cf)
            .fold(0.0f64, |m, a| m.max(a.abs()));
    let last = (0..t.len())
        .rev()
        .find(|&k| {
            [ts.h[k], ts.st[k], ts.cf[k]]
                .iter()
                .any(|a| a.abs() > 0.01 * peak)
        })
        .map_or(t[t.len() - 1], |k| t[k]);
    let end = ((last + 0.5) * 2.0).ceil() / 2.0;
    let time = || Axis::new("time [s]", false).limits(0.0, end.min(t[t.len() - 1]));
    let acc = Panel::new(
        "accelerations",
        time(),
        Axis::new("acceleration [m/s²]", false),
        vec![
            Series::line("head h", t, &ts.h).markers(false),
            Series::line("seat cushion st", t, &ts.st).markers(false),
            Series::line("seat frame cf", t, &ts.cf).markers(false),
        ],
    );
    let road_mm: Vec<f64> = ts.road_m.iter().map(|y| 1e3 * y).collect();
    let road = Panel::new(
        "road displacement under the tire",
        time(),
        Axis::new("road y [mm]", false),
        vec![Series::line("road y", t, &road_mm).markers(false).colour(7)],
    );
    Figure::stacked(&format!("{} at 30 km/h", ts.title), vec![acc, road], 300.0).to_svg()
}

/// The unit of a body parameter by its name.
fn unit_of(param: &str) -> &'static str {
    match param.as_bytes().first() {
        Some(b'm') => "kg",
        Some(b'k') => "N/m",
        Some(b'c') => "N·s/m",
        _ => "-",
    }
}

/// A metric's axis label with its unit.
fn metric_label(metric: &str) -> String {
    match metric {
        "max_h" => "max head acceleration [m/s²]".into(),
        "rms_h" => "RMS head acceleration [m/s²]".into(),
        "seat" => "SEAT ratio (paper, unweighted) [-]".into(),
        "stht" => "STHT ratio (unweighted) [-]".into(),
        m => format!("{m} [-]"),
    }
}

/// One figure of four panels: `metric` of `exc` against each of `params` in its own unit.
fn sweep_figure(r: &PaperResults, exc: &str, metric: &str, params: &[&str], title: &str) -> String {
    let panels = params
        .iter()
        .map(|p| {
            let s = r.sweeps.get(exc, p);
            let unit = unit_of(p);
            let mut panel = Panel::new(
                p,
                Axis::new(&format!("{p} [{unit}]"), false),
                Axis::new(&metric_label(metric), false).span_at_least(SWEEP_MIN_SPAN),
                vec![Series::line(p, &s.values, &s.series(metric)).markers(true)],
            );
            if let Some(d) = r.elasticities.iter().find(|e| e.param == *p) {
                panel.vmarks.push(crate::plot::Mark::new(
                    &format!("default {}", show_value(d.value, unit)),
                    d.value,
                ));
            }
            panel
        })
        .collect();
    Figure::grid(title, panels, 2, 300.0).to_svg()
}

/// `5.31 kg`, `18000 N/m`.
fn show_value(v: f64, unit: &str) -> String {
    format!("{} {unit}", crate::number::show(v))
}

/// Figures 4–13 analogues, `(file name, SVG)`.
pub fn sweeps(r: &PaperResults) -> Vec<(String, String)> {
    let groups: [(&str, [&str; 4]); 3] = [
        ("mass", ["m_h", "m_ut", "m_lt", "m_tp"]),
        ("stiffness", ["k_h", "k_ut", "k_lt", "k_tp"]),
        ("damping", ["c_h", "c_ut", "c_lt", "c_tp"]),
    ];
    let mut figures = Vec::new();
    let numbers = [
        ("bump", "max_h", [4, 6, 8], "bump (0.01 m, 30 km/h)"),
        ("pothole", "max_h", [4, 6, 8], "pothole (0.04 m, 30 km/h)"),
        ("periodic", "rms_h", [5, 7, 9], "periodic (sine, 80 km/h)"),
        ("grade_e", "rms_h", [10, 10, 10], "class E road (80 km/h)"),
    ];
    for (exc, metric, nums, what) in numbers {
        for ((group, params), num) in groups.iter().zip(nums) {
            let title = format!(
                "Figure {num} analogue: {} against the body {group}, {what}",
                metric_label(metric).split(" [").next().unwrap_or(metric)
            );
            figures.push((
                format!("plots/fig{num:02}_{exc}_{group}.svg"),
                sweep_figure(r, exc, metric, params, &title),
            ));
        }
    }
    for (metric, first) in [("seat", 11), ("stht", 11)] {
        for ((group, params), n) in groups.iter().zip([first, first + 1, first + 2]) {
            let title = format!(
                "Figure {n} analogue: {} against the body {group}, periodic",
                metric_label(metric).split(" [").next().unwrap_or(metric)
            );
            figures.push((
                format!("plots/fig{n:02}_periodic_{metric}_{group}.svg"),
                sweep_figure(r, "periodic", metric, params, &title),
            ));
        }
    }
    figures
}

/// The cross-check: `100·(time − spectral)/spectral` per DOF, inside ±2σ of a record of this
/// length ([`super::TimeCheck::relative_sigma`]).
pub fn crosscheck(r: &PaperResults) -> String {
    let c = &r.crosscheck;
    let n = r.dofs.len();
    let x: Vec<f64> = (1..=n).map(|i| i as f64).collect();
    let diff: Vec<f64> = c
        .time_rms
        .iter()
        .zip(&c.spectral_rms)
        .map(|(t, s)| 100.0 * (t - s) / s)
        .collect();
    // The band as steps: ±2σ over each DOF's slot.
    let (mut bx, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
    for (i, s) in c.relative_sigma.iter().enumerate() {
        for dx in [-0.4, 0.4] {
            bx.push(i as f64 + 1.0 + dx);
            lo.push(-200.0 * s);
            hi.push(200.0 * s);
        }
    }
    let labels = diff.iter().map(|d| format!("{d:+.2} %")).collect();
    let panel = Panel::new(
        "",
        Axis::new("DOF", false).categories(&r.dofs),
        Axis::new("(time − spectral)/spectral RMS [%]", false).with_zero(),
        vec![Series::points("time domain against spectral", &x, &diff).labelled(labels)],
    )
    .band(
        &format!(
            "±2σ: scatter of the RMS of a {} s random-amplitude record",
            r.config.crosscheck_duration_s
        ),
        &bx,
        &lo,
        &hi,
        2,
    )
    .hmark("no difference", 0.0);
    Figure::stacked(
        &format!(
            "Class E at 80 km/h, 0.5-80 Hz: time-domain RMS ({} s at {} Hz) against the spectral RMS",
            r.config.crosscheck_duration_s,
            200 * super::CROSSCHECK_OVERSAMPLE
        ),
        vec![panel],
        440.0,
    )
    .to_svg()
}

/// The head's PSD: Welch of the simulated road against the analytic one, over the decades that
/// hold its energy.
pub fn crosscheck_psd(r: &PaperResults) -> String {
    let c = &r.crosscheck;
    // Up to the frequency where the analytic PSD has fallen PSD_DECADES below its peak.
    let peak = c.analytic_psd.iter().fold(0.0f64, |m, p| m.max(*p));
    let f_end = c
        .welch_frequency_hz
        .iter()
        .zip(&c.analytic_psd)
        .filter(|(_, p)| **p >= peak * 10f64.powf(-PSD_DECADES))
        .map(|(f, _)| *f)
        .fold(0.0f64, f64::max);
    let f_max = [2.0, 5.0, 10.0, 20.0, 50.0, 80.0]
        .into_iter()
        .find(|v| *v >= f_end)
        .unwrap_or(80.0);
    let panel = Panel::new(
        "",
        Axis::new("frequency [Hz]", true).limits(0.5, f_max),
        Axis::new("head acceleration PSD [(m/s²)²/Hz]", true).decades(PSD_DECADES),
        vec![
            Series::line("Welch (time domain)", &c.welch_frequency_hz, &c.welch_psd).markers(false),
            Series::dashed(
                "analytic (frequency domain)",
                &c.welch_frequency_hz,
                &c.analytic_psd,
            )
            .markers(false),
        ],
    );
    Figure::stacked(
        "Head acceleration PSD, class E at 80 km/h: Welch of the simulated road against the analytic PSD",
        vec![panel],
        440.0,
    )
    .to_svg()
}

/// The (SEAT, STHT) region zoomed to the paper's and ride's points, each labelled.
pub fn region(r: &PaperResults) -> String {
    let (bx, by) = &r.region.boundary;
    let paper = paper_pairs();
    let ride = ride_pairs(r);
    let name = |k: &str| match k {
        "grade_e" => "class E".to_string(),
        k => k.to_string(),
    };
    let (mut xs, mut ys): (Vec<f64>, Vec<f64>) = paper.iter().map(|p| (p.1, p.2)).unzip();
    xs.extend(ride.iter().map(|p| p.0));
    ys.extend(ride.iter().map(|p| p.1));
    let span = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let pad = 0.15 * (hi - lo).max(0.1);
        ((lo - pad).max(0.0), hi + pad)
    };
    let ((x0, x1), (y0, y1)) = (span(&xs), span(&ys));
    // Points that coincide (the bump and the pothole share SEAT and STHT) get one label.
    let labels = |pts: &[(f64, f64)], suffix: &str| -> Vec<String> {
        (0..pts.len())
            .map(|i| {
                let same = |j: usize| {
                    (pts[i].0 - pts[j].0).abs() <= 1e-9 * pts[i].0.abs()
                        && (pts[i].1 - pts[j].1).abs() <= 1e-9 * pts[i].1.abs()
                };
                if (0..i).any(same) {
                    return String::new();
                }
                let names: Vec<String> = (i..pts.len())
                    .filter(|&j| same(j))
                    .map(|j| name(paper[j].0))
                    .collect();
                format!("{}{suffix}", names.join(", "))
            })
            .collect()
    };
    let paper_pts: Vec<(f64, f64)> = paper.iter().map(|p| (p.1, p.2)).collect();
    let paper_labels = labels(&paper_pts, " (paper)");
    let ride_labels = labels(&ride, "");
    let panel = Panel::new(
        "",
        Axis::new("SEAT ratio (paper, unweighted) [-]", false).limits(x0, x1),
        Axis::new("STHT ratio (unweighted) [-]", false).limits(y0, y1),
        vec![
            Series::line("boundary of the reachable region", bx, by).markers(false),
            Series::points(
                "paper (Table 4)",
                &paper.iter().map(|p| p.1).collect::<Vec<_>>(),
                &paper.iter().map(|p| p.2).collect::<Vec<_>>(),
            )
            .labelled(paper_labels),
            Series::points(
                "ride, the four excitations",
                &ride.iter().map(|p| p.0).collect::<Vec<_>>(),
                &ride.iter().map(|p| p.1).collect::<Vec<_>>(),
            )
            .labelled(ride_labels),
        ],
    );
    Figure::stacked(
        "(SEAT, STHT) pairs reachable by any input spectrum, the paper's and ride's",
        vec![panel],
        480.0,
    )
    .to_svg()
}
