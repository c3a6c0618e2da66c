//! A small, dependency-free SVG line plotter for reports: linear or log axes, ticks, a legend.
//!
//! Deterministic output (no fonts are measured: text is left to the SVG viewer).
use std::fmt::Write as _;

/// An axis.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Axis label, with its unit.
    pub label: String,
    /// Logarithmic scale.
    pub log: bool,
}

impl Axis {
    /// An axis labelled `label`.
    pub fn new(label: &str, log: bool) -> Self {
        Axis {
            label: label.to_string(),
            log,
        }
    }
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Dashed line.
    pub dashed: bool,
    /// Draw markers at the points instead of a line.
    pub points: bool,
}

impl Series {
    /// A solid line.
    pub fn line(label: &str, x: &[f64], y: &[f64]) -> Self {
        Series {
            label: label.to_string(),
            x: x.to_vec(),
            y: y.to_vec(),
            dashed: false,
            points: false,
        }
    }

    /// Markers only.
    pub fn points(label: &str, x: &[f64], y: &[f64]) -> Self {
        Series {
            points: true,
            ..Series::line(label, x, y)
        }
    }

    /// A dashed line.
    pub fn dashed(label: &str, x: &[f64], y: &[f64]) -> Self {
        Series {
            dashed: true,
            ..Series::line(label, x, y)
        }
    }
}

/// A plot of several curves on shared axes.
#[derive(Debug, Clone)]
pub struct Plot {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The curves.
    pub series: Vec<Series>,
}

const COLOURS: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
const W: f64 = 940.0;
const H: f64 = 520.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 270.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        // Whole decades, at most 12 below the top so tiny tails do not squash the plot.
        let top = hi.log10().ceil();
        let bottom = lo.log10().floor().max(top - 12.0);
        let top = if top <= bottom { bottom + 1.0 } else { top };
        (10f64.powf(bottom), 10f64.powf(top))
    } else if hi == lo {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if log {
        let (a, b) = (lo.log10().round() as i32, hi.log10().round() as i32);
        let step = ((b - a) as f64 / 8.0).ceil().max(1.0) as i32;
        (a..=b)
            .step_by(step as usize)
            .map(|e| 10f64.powi(e))
            .collect()
    } else {
        let raw = (hi - lo) / 6.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let mut t = (lo / step).ceil() * step;
        let mut out = Vec::new();
        while t <= hi + 1e-12 * step {
            out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
            t += step;
        }
        out
    }
}

fn label(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Horizontal grid lines and their labels at the `y` ticks.
fn y_grid(s: &mut String, ticks: Vec<f64>, py: impl Fn(f64) -> f64, pw: f64) {
    for t in ticks {
        let y = py(t);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y:.2}" x2="{}" y2="{y:.2}" stroke="#e0e0e0"/>"##,
            LEFT + pw
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.2}" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + 4.0,
            label(t)
        );
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Plot {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let (x0, x1) = range(
            self.series.iter().flat_map(|s| s.x.iter().copied()),
            self.x.log,
        );
        let (y0, y1) = range(
            self.series.iter().flat_map(|s| s.y.iter().copied()),
            self.y.log,
        );
        let map = |v: f64, lo: f64, hi: f64, log: bool| {
            if log {
                (v.log10() - lo.log10()) / (hi.log10() - lo.log10())
            } else {
                (v - lo) / (hi - lo)
            }
        };
        let pw = W - LEFT - RIGHT;
        let ph = H - TOP - BOTTOM;
        let px = |v: f64| LEFT + pw * map(v, x0, x1, self.x.log);
        let py = |v: f64| TOP + ph * (1.0 - map(v, y0, y1, self.y.log));
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
            LEFT + pw / 2.0,
            escape(&self.title)
        );
        for t in ticks(x0, x1, self.x.log) {
            let x = px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{TOP}" x2="{x:.2}" y2="{}" stroke="#e0e0e0"/>"##,
                TOP + ph
            );
            let _ = writeln!(
                s,
                r#"<text x="{x:.2}" y="{}" text-anchor="middle">{}</text>"#,
                TOP + ph + 18.0,
                label(t)
            );
        }
        y_grid(&mut s, ticks(y0, y1, self.y.log), py, pw);
        let _ = writeln!(
            s,
            r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            H - 15.0,
            escape(&self.x.label)
        );
        let _ = writeln!(
            s,
            r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
            TOP + ph / 2.0,
            TOP + ph / 2.0,
            escape(&self.y.label)
        );
        let _ = writeln!(
            s,
            r#"<clipPath id="plot"><rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/></clipPath>"#
        );
        for (i, ser) in self.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let mut d = String::new();
            let mut pen_up = true;
            for (&x, &y) in ser.x.iter().zip(&ser.y) {
                let ok = x.is_finite()
                    && y.is_finite()
                    && (!self.x.log || x > 0.0)
                    && (!self.y.log || y > 0.0);
                if !ok {
                    pen_up = true;
                    continue;
                }
                let _ = write!(
                    d,
                    "{}{:.2},{:.2} ",
                    if pen_up { "M" } else { "L" },
                    px(x),
                    py(y).clamp(-1e4, 1e4)
                );
                pen_up = false;
            }
            let dash = if ser.dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            if ser.points {
                for (&x, &y) in ser.x.iter().zip(&ser.y) {
                    let ok = x.is_finite()
                        && y.is_finite()
                        && (!self.x.log || x > 0.0)
                        && (!self.y.log || y > 0.0);
                    if ok {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{:.2}" cy="{:.2}" r="4" fill="{colour}" clip-path="url(#plot)"/>"#,
                            px(x),
                            py(y)
                        );
                    }
                }
            } else {
                let _ = writeln!(
                    s,
                    r#"<path d="{}" fill="none" stroke="{colour}" stroke-width="1.6"{dash} clip-path="url(#plot)"/>"#,
                    d.trim_end()
                );
            }
            let ly = TOP + 14.0 + 18.0 * i as f64;
            let lx = LEFT + pw + 12.0;
            if ser.points {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{}" cy="{ly}" r="4" fill="{colour}"/>"#,
                    lx + 12.0
                );
            } else {
                let _ = writeln!(
                    s,
                    r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="2"{dash}/>"#,
                    lx + 24.0
                );
            }
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}">{}</text>"#,
                lx + 30.0,
                ly + 4.0,
                escape(&ser.label)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

/// Grouped vertical bars: one group of bars per category, one colour per series.
#[derive(Debug, Clone)]
pub struct BarChart {
    /// Title above the chart.
    pub title: String,
    /// Label of the value axis.
    pub y_label: String,
    /// One label per bar group.
    pub categories: Vec<String>,
    /// `(label, one value per category)`.
    pub series: Vec<(String, Vec<f64>)>,
}

impl BarChart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let values = self
            .series
            .iter()
            .flat_map(|s| s.1.iter().copied())
            .filter(|v| v.is_finite());
        let (lo, hi) = values.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (lo, hi) = if hi > lo { (lo, hi * 1.05) } else { (0.0, 1.0) };
        let pw = W - LEFT - RIGHT;
        let ph = H - TOP - BOTTOM;
        let py = |v: f64| TOP + ph * (1.0 - (v - lo) / (hi - lo));
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
            LEFT + pw / 2.0,
            escape(&self.title)
        );
        y_grid(&mut s, ticks(lo, hi, false), py, pw);
        let n = self.categories.len().max(1) as f64;
        let groups = self.series.len().max(1) as f64;
        let slot = pw / n;
        let bar = slot * 0.8 / groups;
        for (c, cat) in self.categories.iter().enumerate() {
            let x0 = LEFT + slot * c as f64 + slot * 0.1;
            for (g, (_, vals)) in self.series.iter().enumerate() {
                let v = vals.get(c).copied().unwrap_or(f64::NAN);
                if !v.is_finite() {
                    continue;
                }
                let (y1, y2) = (py(v.max(0.0)), py(v.min(0.0)));
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.2}" y="{y1:.2}" width="{:.2}" height="{:.2}" fill="{}"/>"#,
                    x0 + bar * g as f64,
                    bar,
                    (y2 - y1).max(0.5),
                    COLOURS[g % COLOURS.len()]
                );
            }
            let _ = writeln!(
                s,
                r#"<text x="{:.2}" y="{}" text-anchor="middle">{}</text>"#,
                x0 + slot * 0.4,
                TOP + ph + 18.0,
                escape(cat)
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
            TOP + ph / 2.0,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
        for (g, (name, _)) in self.series.iter().enumerate() {
            let ly = TOP + 14.0 + 18.0 * g as f64;
            let lx = LEFT + pw + 12.0;
            let _ = writeln!(
                s,
                r#"<rect x="{lx}" y="{}" width="14" height="10" fill="{}"/>"#,
                ly - 6.0,
                COLOURS[g % COLOURS.len()]
            );
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}">{}</text>"#,
                lx + 20.0,
                ly + 4.0,
                escape(name)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}
