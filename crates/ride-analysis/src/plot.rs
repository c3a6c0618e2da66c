//! The SVG plotter of every figure ride writes: panels of curves on linear or log axes, bar
//! charts, legends beside the plot area.
//!
//! # Why hand-written, not plotters
//! plotters (with its SVG backend) was the alternative. It lays out by **measuring text**: tick
//! label areas, legend boxes and captions need glyph metrics, from system fonts (`ttf`, font-kit
//! and fontconfig) or from a font file bundled and registered (`ab_glyph`). A headless CI machine
//! has no fonts, and the layout, hence the bytes the golden tests hash, would follow whichever
//! font file was found. What the reports need on top (1-2-5 and decade ticks that always
//! include 1, minor ticks, one label style per axis, ranges chosen from the data that matter,
//! legends outside the plot area, marks for a default value or a tolerance band, machine-checkable
//! structure) would be written against plotters' API anyway. So this module stays: no
//! dependencies, no fonts measured (a width estimate of [`CHAR_WIDTH_EM`] per character keeps text
//! inside the figure; the viewer renders it), byte-identical output on every machine.
//!
//! # What a figure is
//! A [`Figure`] is a title over one or more [`Panel`]s in a grid (a Bode plot: magnitude over
//! phase; a transmissibility figure: the DOFs over the seat ratios). A panel has two [`Axis`]es,
//! its [`Series`], filled [`Band`]s between two curves (ISO 8608 classes, a tolerance) and
//! [`Mark`]s (a default value, a reference level), each listed in the panel's legend. [`Plot`] is
//! the one-panel figure; [`BarChart`] groups bars by category.
//!
//! # Axes
//! Without explicit [`Axis::limits`], a range is chosen from the data shown: y from the points
//! whose x lies in the x range; a log range ends at 1-2-5 values and spans at most
//! [`Axis::max_decades`] decades below its top ([`DEFAULT_MAX_DECADES`]), so a decayed tail
//! cannot squash the curves. Major ticks: every decade (every k-th, k dividing the exponents so
//! that 1 is always a tick) or, over at most [`FEW_DECADES`], at 1, 2 and 5; on linear axes steps
//! of 1, 2 or 5 times a power of ten (degrees: 15, 30, 45, 90, 180, …). Log axes get minor ticks
//! at 2…9. One label style per axis: plain (`0.01`, `20`) or powers of ten (`10⁻⁵`, `2×10⁻⁵`).
//!
//! # Structure
//! Each panel is a `<g class="panel">` whose `<rect class="frame">` is the plot area, with
//! `<g class="axis" data-axis="x|y" data-scale data-min data-max data-max-decades>` and a
//! `<g class="legend" data-x data-y data-w data-h>` box; `tests/figures.rs` checks them. Clip-path
//! ids are derived from the figure's title, so that the figures inlined in one HTML page do not
//! share them.
use std::fmt::Write as _;

/// Decades a log axis spans at most, unless [`Axis::decades`] says otherwise.
pub const DEFAULT_MAX_DECADES: f64 = 6.0;

/// Log axes spanning at most this many decades get major ticks at 1, 2 and 5.
pub const FEW_DECADES: f64 = 2.5;

/// Line series with at most this many points get markers (a sparse sweep shows its samples).
pub const SPARSE_POINTS: usize = 30;

/// Estimated width of one character, in em (sans-serif digits and lower case are 0.5–0.6 em).
pub const CHAR_WIDTH_EM: f64 = 0.6;

/// Figure width, px.
pub const WIDTH: f64 = 940.0;

const FONT: f64 = 12.0;
const TITLE_FONT: f64 = 15.0;
const COLOURS: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// Estimated width of `text` at `font` px.
pub fn text_width(text: &str, font: f64) -> f64 {
    text.chars().count() as f64 * CHAR_WIDTH_EM * font
}

/// An axis.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Axis label, with its unit in brackets (`frequency [Hz]`, `|X/Y| [-]`).
    pub label: String,
    /// Logarithmic scale.
    pub log: bool,
    /// Fixed range (otherwise chosen from the data).
    pub limits: Option<(f64, f64)>,
    /// Most decades a log range spans below its top.
    pub max_decades: f64,
    /// Ticks at multiples of 15, 30, 45, 90, 180 or 360 (a phase in degrees).
    pub degrees: bool,
    /// The range includes 0 (linear axes).
    pub zero: bool,
    /// A linear range chosen from the data spans at least this fraction of its midpoint's
    /// magnitude (0: none), so that a 0.05 % change does not fill the height.
    pub min_relative_span: f64,
    /// Category names at 1, 2, … (a linear axis of named items, e.g. DOFs) instead of numbers.
    pub categories: Vec<String>,
}

impl Axis {
    /// An axis labelled `label`.
    pub fn new(label: &str, log: bool) -> Self {
        Axis {
            label: label.to_string(),
            log,
            limits: None,
            max_decades: DEFAULT_MAX_DECADES,
            degrees: false,
            zero: false,
            min_relative_span: 0.0,
            categories: Vec::new(),
        }
    }

    /// A fixed range.
    pub fn limits(mut self, lo: f64, hi: f64) -> Self {
        self.limits = Some((lo, hi));
        self
    }

    /// At most `n` decades below the top (log axes).
    pub fn decades(mut self, n: f64) -> Self {
        self.max_decades = n;
        self
    }

    /// Ticks for degrees.
    pub fn degrees(mut self) -> Self {
        self.degrees = true;
        self
    }

    /// The range includes 0.
    pub fn with_zero(mut self) -> Self {
        self.zero = true;
        self
    }

    /// A range from the data spans at least `fraction` of its midpoint (linear axes).
    pub fn span_at_least(mut self, fraction: f64) -> Self {
        self.min_relative_span = fraction;
        self
    }

    /// Named items at 1, 2, …, n: the range is 0.5 to n + 0.5 and the ticks carry the names.
    pub fn categories(mut self, names: &[String]) -> Self {
        self.categories = names.to_vec();
        self.limits = Some((0.5, names.len().max(1) as f64 + 0.5));
        self.log = false;
        self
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
    /// Markers on a line: `None` draws them when the series has at most [`SPARSE_POINTS`].
    pub markers: Option<bool>,
    /// Text beside each point (empty: none).
    pub point_labels: Vec<String>,
    /// Colour index (default: the series' position).
    pub colour: Option<usize>,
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
            markers: None,
            point_labels: Vec::new(),
            colour: None,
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

    /// With (or without) markers on the line.
    pub fn markers(mut self, on: bool) -> Self {
        self.markers = Some(on);
        self
    }

    /// With a text beside each point.
    pub fn labelled(mut self, labels: Vec<String>) -> Self {
        self.point_labels = labels;
        self
    }

    /// In colour `i` of the palette.
    pub fn colour(mut self, i: usize) -> Self {
        self.colour = Some(i);
        self
    }

    fn has_markers(&self) -> bool {
        self.points || self.markers.unwrap_or(self.x.len() <= SPARSE_POINTS)
    }
}

/// A filled region between two curves over the same abscissae.
#[derive(Debug, Clone)]
pub struct Band {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Lower edge.
    pub lo: Vec<f64>,
    /// Upper edge.
    pub hi: Vec<f64>,
    /// Colour index.
    pub colour: usize,
}

/// A horizontal or vertical reference line.
#[derive(Debug, Clone)]
pub struct Mark {
    /// Legend text.
    pub label: String,
    /// Where (an x value for a vertical mark, a y value for a horizontal one).
    pub value: f64,
}

impl Mark {
    /// A mark at `value`.
    pub fn new(label: &str, value: f64) -> Self {
        Mark {
            label: label.to_string(),
            value,
        }
    }
}

/// One plot area: axes, curves, bands, marks and a legend.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Title above the panel (may be empty).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The curves.
    pub series: Vec<Series>,
    /// Filled bands, drawn below the curves.
    pub bands: Vec<Band>,
    /// Vertical marks at x values.
    pub vmarks: Vec<Mark>,
    /// Horizontal marks at y values.
    pub hmarks: Vec<Mark>,
}

impl Panel {
    /// A panel of `series` on `x` and `y`.
    pub fn new(title: &str, x: Axis, y: Axis, series: Vec<Series>) -> Self {
        Panel {
            title: title.to_string(),
            x,
            y,
            series,
            bands: Vec::new(),
            vmarks: Vec::new(),
            hmarks: Vec::new(),
        }
    }

    /// With a vertical mark at `x` (a default value).
    pub fn vmark(mut self, label: &str, x: f64) -> Self {
        self.vmarks.push(Mark::new(label, x));
        self
    }

    /// With a horizontal mark at `y` (a reference level).
    pub fn hmark(mut self, label: &str, y: f64) -> Self {
        self.hmarks.push(Mark::new(label, y));
        self
    }

    /// With a filled band from `lo` to `hi` over `x`, in colour `colour`.
    pub fn band(mut self, label: &str, x: &[f64], lo: &[f64], hi: &[f64], colour: usize) -> Self {
        self.bands.push(Band {
            label: label.to_string(),
            x: x.to_vec(),
            lo: lo.to_vec(),
            hi: hi.to_vec(),
            colour,
        });
        self
    }
}

/// Panels under one title, `columns` to a row.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title above the figure.
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Height of one panel, px.
    pub panel_height: f64,
}

/// A plot of several curves on shared axes (a one-panel [`Figure`]).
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

impl Plot {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        Figure {
            title: self.title.clone(),
            panels: vec![Panel::new(
                "",
                self.x.clone(),
                self.y.clone(),
                self.series.clone(),
            )],
            columns: 1,
            panel_height: 440.0,
        }
        .to_svg()
    }
}

/// The smallest of 1, 2, 5 × 10^k at or above `v` (`up`), or the largest at or below it.
fn nice_125(v: f64, up: bool) -> f64 {
    let e = v.log10().floor();
    let base = 10f64.powf(e);
    let m = v / base;
    let steps = [1.0, 2.0, 5.0, 10.0];
    let tol = 1e-9;
    if up {
        steps
            .iter()
            .find(|s| **s >= m * (1.0 - tol))
            .map_or(10.0 * base, |s| s * base)
    } else {
        steps
            .iter()
            .rev()
            .find(|s| **s <= m * (1.0 + tol))
            .map_or(base, |s| s * base)
    }
}

/// A linear tick step for `span` aiming at about `target` intervals.
fn linear_step(span: f64, target: f64, degrees: bool) -> f64 {
    let raw = span / target;
    if degrees && raw >= 10.0 {
        let mut s = [15.0, 30.0, 45.0, 90.0, 180.0]
            .into_iter()
            .find(|s| *s >= raw)
            .unwrap_or(360.0);
        while s < raw {
            s *= 2.0;
        }
        return s;
    }
    nice_125(raw, true)
}

/// A resolved axis: range and ticks.
#[derive(Debug, Clone)]
struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
    major: Vec<f64>,
    minor: Vec<f64>,
    labels: Vec<String>,
}

impl Scale {
    fn unit(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    fn new(axis: &Axis, values: &[f64]) -> Scale {
        let (lo, hi) = match axis.limits {
            Some(l) => l,
            None => auto_range(axis, values),
        };
        let (major, minor) = if axis.log {
            log_ticks(lo, hi)
        } else {
            let step = linear_step(hi - lo, 6.0, axis.degrees);
            (linear_ticks(lo, hi, step), Vec::new())
        };
        let (major, labels) = if axis.categories.is_empty() {
            let labels = tick_labels(&major, axis.log);
            (major, labels)
        } else {
            let at = (1..=axis.categories.len()).map(|i| i as f64).collect();
            (at, axis.categories.clone())
        };
        Scale {
            lo,
            hi,
            log: axis.log,
            major,
            minor,
            labels,
        }
    }
}

fn auto_range(axis: &Axis, values: &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values
        .iter()
        .filter(|v| v.is_finite() && (!axis.log || **v > 0.0))
    {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if axis.zero && !axis.log {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if !axis.log && axis.min_relative_span > 0.0 && lo.is_finite() {
        let (mid, span) = (0.5 * (lo + hi), hi - lo);
        let least = axis.min_relative_span * mid.abs();
        if span < least {
            lo = mid - 0.5 * least;
            hi = mid + 0.5 * least;
        }
    }
    if !lo.is_finite() {
        return if axis.log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if axis.log {
        let top = nice_125(hi, true);
        let floor = top / 10f64.powf(axis.max_decades);
        let mut bottom = nice_125(lo.max(floor), false).max(floor);
        if bottom >= top {
            bottom = nice_125(top / 2.0, false);
        }
        (bottom, top)
    } else {
        if hi == lo {
            let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            lo -= d;
            hi += d;
        }
        // 2 % of room at an end that is not 0 (a curve does not run along the frame).
        let pad = if axis.degrees { 0.0 } else { 0.02 * (hi - lo) };
        let (lo, hi) = (
            if lo == 0.0 { lo } else { lo - pad },
            if hi == 0.0 { hi } else { hi + pad },
        );
        let step = linear_step(hi - lo, 6.0, axis.degrees);
        let (a, b) = ((lo / step).floor() * step, (hi / step).ceil() * step);
        (a, b)
    }
}

fn linear_ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    for k in first..=last {
        let t = k as f64 * step;
        out.push(if k == 0 { 0.0 } else { t });
    }
    out
}

/// Major and minor ticks of a log axis.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let decades = (hi / lo).log10();
    let (a, b) = (
        (lo.log10() - 1e-9).floor() as i32,
        (hi.log10() + 1e-9).ceil() as i32,
    );
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let mut major = Vec::new();
    let mut minor = Vec::new();
    if decades <= FEW_DECADES {
        for e in a..=b {
            for m in 1..10 {
                let v = m as f64 * 10f64.powi(e);
                if !inside(v) {
                    continue;
                }
                if matches!(m, 1 | 2 | 5) {
                    major.push(v);
                } else {
                    minor.push(v);
                }
            }
        }
        if major.len() < 2 {
            // Less than a 1-2-5 interval: linear steps on the log axis.
            let step = linear_step(hi - lo, 4.0, false);
            major = linear_ticks(lo, hi, step)
                .into_iter()
                .filter(|v| *v > 0.0)
                .collect();
            minor = linear_ticks(lo, hi, step / 5.0)
                .into_iter()
                .filter(|v| *v > 0.0 && !major.iter().any(|m| (m - v).abs() < 1e-9 * step))
                .collect();
        }
    } else {
        let step = (decades / 8.0).ceil().max(1.0) as i32;
        for e in a..=b {
            let v = 10f64.powi(e);
            if inside(v) {
                if e.rem_euclid(step) == 0 {
                    major.push(v);
                } else {
                    minor.push(v);
                }
            }
            if step == 1 {
                minor.extend((2..10).map(|m| m as f64 * v).filter(|v| inside(*v)));
            }
        }
    }
    (major, minor)
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10⁻³` for `e = −3`.
fn power_of_ten(e: i32) -> String {
    let mut s = String::from("10");
    if e < 0 {
        s.push('⁻');
    }
    for d in e.unsigned_abs().to_string().bytes() {
        s.push(SUPERSCRIPT[(d - b'0') as usize]);
    }
    s
}

/// Labels of one axis in one style: plain when every tick reads well that way, else powers of ten.
fn tick_labels(ticks: &[f64], log: bool) -> Vec<String> {
    let plain_ok = ticks
        .iter()
        .all(|v| *v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e5));
    if plain_ok {
        if log {
            return ticks
                .iter()
                .map(|v| plain(*v, decimals_of(&[*v])))
                .collect();
        }
        let d = decimals_of(ticks);
        return ticks.iter().map(|v| plain(*v, d)).collect();
    }
    ticks
        .iter()
        .map(|&v| {
            if v == 0.0 {
                return "0".into();
            }
            let e = v.abs().log10().floor() as i32;
            let m = v / 10f64.powi(e);
            let m = (m * 1000.0).round() / 1000.0;
            let (m, e) = if m.abs() >= 10.0 {
                (m / 10.0, e + 1)
            } else {
                (m, e)
            };
            if (m - 1.0).abs() < 1e-9 {
                power_of_ten(e)
            } else if (m + 1.0).abs() < 1e-9 {
                format!("−{}", power_of_ten(e))
            } else {
                format!("{}×{}", plain(m, decimals_of(&[m])), power_of_ten(e))
            }
        })
        .collect()
}

/// Fewest decimals (at most 6) that write every value exactly.
fn decimals_of(values: &[f64]) -> usize {
    (0..=6)
        .find(|&d| {
            let s = 10f64.powi(d as i32);
            values
                .iter()
                .all(|v| ((v * s).round() - v * s).abs() < 1e-6 * (1.0 + (v * s).abs()) * 1e-3)
        })
        .unwrap_or(6)
}

/// `v` with `d` decimals, a true minus sign, and never `-0`.
fn plain(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    let zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    if zero {
        return format!("{:.d$}", 0.0);
    }
    s.replacen('-', "−", 1)
}

/// Escapes text for SVG.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A short deterministic id from a title (FNV-1a).
fn id_of(title: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in title.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("f{:08x}", h >> 32)
}

fn svg_open(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="{FONT}">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
}

/// The title, shrunk to fit the width.
fn title(s: &mut String, text: &str, cx: f64, y: f64, width: f64, font: f64) {
    let f = font.min(width / (text.chars().count().max(1) as f64 * CHAR_WIDTH_EM));
    let _ = writeln!(
        s,
        r#"<text class="title" x="{cx:.1}" y="{y:.1}" text-anchor="middle" font-size="{f:.1}">{}</text>"#,
        escape(text)
    );
}

/// One legend entry's swatch.
enum Swatch {
    Line {
        colour: String,
        dashed: bool,
        marker: bool,
    },
    Marker(String),
    Fill(String),
    Mark,
}

struct Legend {
    entries: Vec<(Swatch, String)>,
}

impl Legend {
    const ROW: f64 = 18.0;
    const SWATCH: f64 = 28.0;

    fn width(&self) -> f64 {
        self.entries
            .iter()
            .map(|(_, t)| Self::SWATCH + 6.0 + text_width(t, FONT))
            .fold(0.0, f64::max)
            + 8.0
    }

    /// Draws the legend at `(x, y)` within `max_w` px: a text too long for it is set smaller.
    fn draw(&self, s: &mut String, x: f64, y: f64, max_w: f64) {
        if self.entries.is_empty() {
            return;
        }
        let h = Self::ROW * self.entries.len() as f64 + 4.0;
        let w = self.width().min(max_w);
        let room = w - Self::SWATCH - 14.0;
        let _ = writeln!(
            s,
            r#"<g class="legend" data-x="{x:.1}" data-y="{y:.1}" data-w="{w:.1}" data-h="{h:.1}">"#
        );
        for (i, (sw, text)) in self.entries.iter().enumerate() {
            let ly = y + 11.0 + Self::ROW * i as f64;
            let (x0, x1) = (x + 4.0, x + 4.0 + Self::SWATCH);
            match sw {
                Swatch::Line {
                    colour,
                    dashed,
                    marker,
                } => {
                    let dash = if *dashed {
                        r#" stroke-dasharray="6,4""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        s,
                        r#"<line x1="{x0:.1}" y1="{ly:.1}" x2="{x1:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/>"#
                    );
                    if *marker {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{:.1}" cy="{ly:.1}" r="3" fill="{colour}"/>"#,
                            (x0 + x1) / 2.0
                        );
                    }
                }
                Swatch::Marker(colour) => {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.1}" cy="{ly:.1}" r="4" fill="{colour}"/>"#,
                        (x0 + x1) / 2.0
                    );
                }
                Swatch::Fill(colour) => {
                    let _ = writeln!(
                        s,
                        r#"<rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="10" fill="{colour}" fill-opacity="0.25" stroke="{colour}"/>"#,
                        ly - 5.0,
                        Self::SWATCH
                    );
                }
                Swatch::Mark => {
                    let _ = writeln!(
                        s,
                        r##"<line x1="{x0:.1}" y1="{ly:.1}" x2="{x1:.1}" y2="{ly:.1}" stroke="#444" stroke-width="1.2" stroke-dasharray="2,3"/>"##
                    );
                }
            }
            let font = FONT.min(room / (text.chars().count().max(1) as f64 * CHAR_WIDTH_EM));
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="{font:.1}">{}</text>"#,
                x1 + 6.0,
                ly + 4.0,
                escape(text)
            );
        }
        s.push_str("</g>\n");
    }
}

impl Panel {
    fn legend(&self) -> Legend {
        let mut entries = Vec::new();
        for b in &self.bands {
            entries.push((Swatch::Fill(colour(b.colour).into()), b.label.clone()));
        }
        for (i, ser) in self.series.iter().enumerate() {
            if ser.label.is_empty() {
                continue;
            }
            let c = colour(ser.colour.unwrap_or(i)).to_string();
            let sw = if ser.points {
                Swatch::Marker(c)
            } else {
                Swatch::Line {
                    colour: c,
                    dashed: ser.dashed,
                    marker: ser.has_markers(),
                }
            };
            entries.push((sw, ser.label.clone()));
        }
        for m in self.vmarks.iter().chain(&self.hmarks) {
            entries.push((Swatch::Mark, m.label.clone()));
        }
        Legend { entries }
    }

    /// The x scale.
    fn x_scale(&self) -> Scale {
        let xs: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.x.iter().copied())
            .chain(self.bands.iter().flat_map(|b| b.x.iter().copied()))
            .chain(self.vmarks.iter().map(|m| m.value))
            .collect();
        Scale::new(&self.x, &xs)
    }

    /// The y scale, from the points inside the x range.
    fn y_scale(&self, xs: &Scale) -> Scale {
        let inside = |x: f64| x >= xs.lo.min(xs.hi) && x <= xs.hi.max(xs.lo);
        let mut ys: Vec<f64> = Vec::new();
        for s in &self.series {
            ys.extend(
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, _)| inside(**x))
                    .map(|(_, y)| *y),
            );
        }
        for b in &self.bands {
            for ((x, lo), hi) in b.x.iter().zip(&b.lo).zip(&b.hi) {
                if inside(*x) {
                    ys.push(*lo);
                    ys.push(*hi);
                }
            }
        }
        ys.extend(self.hmarks.iter().map(|m| m.value));
        Scale::new(&self.y, &ys)
    }

    /// The room the panel needs in a cell `cw` wide: left of the plot area (tick labels and the
    /// axis label) and right of it (the legend).
    fn margins(&self, cw: f64) -> (f64, f64) {
        let xs = self.x_scale();
        let ys = self.y_scale(&xs);
        let legend = self.legend();
        let lw = if legend.entries.is_empty() {
            0.0
        } else {
            legend.width().min(0.45 * cw)
        };
        let y_label_w = ys
            .labels
            .iter()
            .map(|l| text_width(l, FONT))
            .fold(0.0, f64::max);
        (34.0 + y_label_w, lw)
    }

    /// Draws the panel into the cell at `(x, y)` of `w × h`, with `left` px for the y axis and
    /// `lw` px for the legend (the widest of the panels in its column, so that they line up).
    fn draw(
        &self,
        s: &mut String,
        (cx, cy, cw, ch): (f64, f64, f64, f64),
        id: &str,
        (left, lw): (f64, f64),
    ) {
        let xs = self.x_scale();
        let ys = self.y_scale(&xs);
        let legend = self.legend();
        let top = if self.title.is_empty() { 10.0 } else { 28.0 };
        let area = Area {
            xs: &xs,
            ys: &ys,
            px0: cx + left,
            py0: cy + top,
            pw: cw - left - lw - 22.0,
            ph: ch - top - 46.0,
            id,
        };
        let Area {
            px0, py0, pw, ph, ..
        } = area;
        let _ = writeln!(s, r#"<g class="panel">"#);
        if !self.title.is_empty() {
            title(s, &self.title, px0 + pw / 2.0, cy + 18.0, pw + lw, 13.0);
        }
        let _ = writeln!(
            s,
            r#"<clipPath id="{id}"><rect x="{px0:.1}" y="{py0:.1}" width="{pw:.1}" height="{ph:.1}"/></clipPath>"#
        );
        area.grid(s);
        // Bands, marks, curves (clipped). The boxes of the labels placed so far (the marks',
        // then the points'), so that none overlaps another.
        let mut placed: Vec<LabelBox> = Vec::new();
        for b in &self.bands {
            area.band(s, b);
        }
        for m in &self.vmarks {
            area.vmark(s, m, &mut placed);
        }
        for m in &self.hmarks {
            area.hmark(s, m, &mut placed);
        }
        for (i, ser) in self.series.iter().enumerate() {
            let c = colour(ser.colour.unwrap_or(i));
            if !ser.points {
                area.curve(s, ser, c);
            }
            if ser.has_markers() {
                area.markers(s, ser, c);
            }
            area.point_labels(s, ser, c, &mut placed);
        }
        let _ = writeln!(
            s,
            r#"<rect class="frame" x="{px0:.1}" y="{py0:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="black"/>"#
        );
        // Axes: ticks, labels, axis labels.
        area.x_axis(s, &self.x);
        area.y_axis(s, &self.y, cx);
        legend.draw(s, px0 + pw + 14.0, py0, lw);
        s.push_str("</g>\n");
    }
}

/// A text label's box on the page: (x0, y0, x1, y1), px.
type LabelBox = (f64, f64, f64, f64);

/// Whether `b` overlaps none of the labels `placed` so far.
fn clear_of(b: &LabelBox, placed: &[LabelBox]) -> bool {
    placed
        .iter()
        .all(|p| b.2 <= p.0 || b.0 >= p.2 || b.3 <= p.1 || b.1 >= p.3)
}

/// A panel's plot area on the page (`px0`, `py0` its top-left corner, `pw` × `ph` its size, px),
/// the scales that map values onto it and the id of its clip path: what every layer of
/// [`Panel::draw`] needs.
#[derive(Clone, Copy)]
struct Area<'a> {
    xs: &'a Scale,
    ys: &'a Scale,
    px0: f64,
    py0: f64,
    pw: f64,
    ph: f64,
    id: &'a str,
}

impl Area<'_> {
    /// The page x of the value `v`.
    fn px(&self, v: f64) -> f64 {
        self.px0 + self.pw * self.xs.unit(v)
    }

    /// The page y of the value `v`.
    fn py(&self, v: f64) -> f64 {
        self.py0 + self.ph * (1.0 - self.ys.unit(v))
    }

    /// Whether the point can be drawn on these scales (finite; positive on a log axis).
    fn drawable(&self, x: f64, y: f64) -> bool {
        ok(x, self.xs.log) && ok(y, self.ys.log)
    }

    /// The grid: minor, then major lines.
    fn grid(&self, s: &mut String) {
        let Area {
            px0, py0, pw, ph, ..
        } = *self;
        for &t in &self.xs.minor {
            let x = self.px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{py0:.1}" x2="{x:.2}" y2="{:.1}" stroke="#f0f0f0"/>"##,
                py0 + ph
            );
        }
        for &t in &self.ys.minor {
            let y = self.py(t);
            let _ = writeln!(
                s,
                r##"<line x1="{px0:.1}" y1="{y:.2}" x2="{:.1}" y2="{y:.2}" stroke="#f0f0f0"/>"##,
                px0 + pw
            );
        }
        for &t in &self.xs.major {
            let x = self.px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{py0:.1}" x2="{x:.2}" y2="{:.1}" stroke="#d8d8d8"/>"##,
                py0 + ph
            );
        }
        for &t in &self.ys.major {
            let y = self.py(t);
            let _ = writeln!(
                s,
                r##"<line x1="{px0:.1}" y1="{y:.2}" x2="{:.1}" y2="{y:.2}" stroke="#d8d8d8"/>"##,
                px0 + pw
            );
        }
    }

    /// A filled band between its two curves, clipped to the area.
    fn band(&self, s: &mut String, b: &Band) {
        let id = self.id;
        let mut d = String::new();
        let pts: Vec<(f64, f64, f64)> = b
            .x
            .iter()
            .zip(&b.lo)
            .zip(&b.hi)
            .map(|((x, l), h)| (*x, *l, *h))
            .filter(|(x, l, h)| ok(*x, self.xs.log) && ok(*l, self.ys.log) && ok(*h, self.ys.log))
            .collect();
        for (i, (x, _, h)) in pts.iter().enumerate() {
            let _ = write!(
                d,
                "{}{:.2},{:.2} ",
                if i == 0 { "M" } else { "L" },
                self.px(*x),
                clampy(self.py(*h))
            );
        }
        for (x, l, _) in pts.iter().rev() {
            let _ = write!(d, "L{:.2},{:.2} ", self.px(*x), clampy(self.py(*l)));
        }
        let c = colour(b.colour);
        let _ = writeln!(
            s,
            r#"<path d="{}Z" fill="{c}" fill-opacity="0.18" stroke="{c}" stroke-opacity="0.5" clip-path="url(#{id})"/>"#,
            d
        );
    }

    /// A vertical mark (a default value) with its name at the top, on the side with room, one
    /// line lower for each label it would overlap; left out (the legend names the mark) when four
    /// lines do not free it.
    fn vmark(&self, s: &mut String, m: &Mark, placed: &mut Vec<LabelBox>) {
        let Area {
            px0,
            py0,
            pw,
            ph,
            id,
            ..
        } = *self;
        if !ok(m.value, self.xs.log) {
            return;
        }
        let x = self.px(m.value);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.2}" y1="{py0:.1}" x2="{x:.2}" y2="{:.1}" stroke="#444" stroke-width="1.2" stroke-dasharray="2,3" clip-path="url(#{id})"/>"##,
            py0 + ph
        );
        if (px0..=px0 + pw).contains(&x) {
            let w = text_width(&m.label, 11.0);
            let (tx, anchor) = if x + 4.0 + w <= px0 + pw {
                (x + 4.0, "start")
            } else {
                (x - 4.0, "end")
            };
            let x0 = if anchor == "start" { tx } else { tx - w };
            let free = |b: &LabelBox| clear_of(b, placed);
            let line = (0..4)
                .map(|k| py0 + 13.0 + 13.0 * k as f64)
                .map(|y| (y, (x0, y - 11.0, x0 + w, y + 2.0)))
                .find(|(_, b)| free(b));
            if let Some((ty, b)) = line {
                placed.push(b);
                let _ = writeln!(
                    s,
                    r##"<text class="mark-label" x="{tx:.1}" y="{ty:.1}" text-anchor="{anchor}" font-size="11" fill="#444">{}</text>"##,
                    escape(&m.label)
                );
            }
        }
    }

    /// A horizontal mark (a reference level) with its name above it at the right end (below it
    /// near the top); its label's box joins `placed`.
    fn hmark(&self, s: &mut String, m: &Mark, placed: &mut Vec<LabelBox>) {
        let Area {
            px0,
            py0,
            pw,
            ph,
            id,
            ..
        } = *self;
        if !ok(m.value, self.ys.log) {
            return;
        }
        let y = self.py(m.value);
        let _ = writeln!(
            s,
            r##"<line x1="{px0:.1}" y1="{y:.2}" x2="{:.1}" y2="{y:.2}" stroke="#444" stroke-width="1.2" stroke-dasharray="2,3" clip-path="url(#{id})"/>"##,
            px0 + pw
        );
        if (py0..=py0 + ph).contains(&y) {
            let ty = if y - 4.0 - 11.0 >= py0 {
                y - 4.0
            } else {
                y + 13.0
            };
            let right = px0 + pw - 4.0;
            placed.push((
                right - text_width(&m.label, 11.0),
                ty - 11.0,
                right,
                ty + 2.0,
            ));
            let _ = writeln!(
                s,
                r##"<text class="mark-label" x="{:.1}" y="{ty:.1}" text-anchor="end" font-size="11" fill="#444">{}</text>"##,
                px0 + pw - 4.0,
                escape(&m.label)
            );
        }
    }

    /// A series as a line, lifting the pen over points that cannot be drawn.
    fn curve(&self, s: &mut String, ser: &Series, c: &str) {
        let id = self.id;
        let mut d = String::new();
        let mut pen_up = true;
        for (&x, &y) in ser.x.iter().zip(&ser.y) {
            if !self.drawable(x, y) {
                pen_up = true;
                continue;
            }
            let _ = write!(
                d,
                "{}{:.2},{:.2} ",
                if pen_up { "M" } else { "L" },
                self.px(x),
                clampy(self.py(y))
            );
            pen_up = false;
        }
        let dash = if ser.dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<path d="{}" fill="none" stroke="{c}" stroke-width="1.6"{dash} clip-path="url(#{id})"/>"#,
            d.trim_end()
        );
    }

    /// A series' markers: large for a point series, small on a sparse line.
    fn markers(&self, s: &mut String, ser: &Series, c: &str) {
        let id = self.id;
        let r = if ser.points { 4.5 } else { 2.8 };
        for (&x, &y) in ser.x.iter().zip(&ser.y) {
            if self.drawable(x, y) {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="{r}" fill="{c}" clip-path="url(#{id})"/>"#,
                    self.px(x),
                    clampy(self.py(y))
                );
            }
        }
    }

    /// A series' point labels, each where it overlaps none placed before (`placed`, grown).
    fn point_labels(&self, s: &mut String, ser: &Series, c: &str, placed: &mut Vec<LabelBox>) {
        let Area {
            px0, py0, pw, ph, ..
        } = *self;
        for ((&x, &y), text) in ser.x.iter().zip(&ser.y).zip(&ser.point_labels) {
            if text.is_empty() || !self.drawable(x, y) {
                continue;
            }
            let (tx, ty) = (self.px(x), self.py(y));
            if !(px0..=px0 + pw).contains(&tx) || !(py0..=py0 + ph).contains(&ty) {
                continue;
            }
            let Some((b, right, ay)) = self.label_place((tx, ty), text_width(text, 11.0), placed)
            else {
                continue;
            };
            placed.push(b);
            let (ax, anchor) = if right { (b.0, "start") } else { (b.2, "end") };
            let _ = writeln!(
                s,
                r#"<text class="point-label" x="{ax:.1}" y="{ay:.1}" text-anchor="{anchor}" font-size="11" fill="{c}">{}</text>"#,
                escape(text)
            );
        }
    }

    /// Where a label `w` px wide goes beside the point (tx, ty): the first candidate (above
    /// right, below right, above left, below left, then further out) inside the plot area that
    /// overlaps no label placed before; its box, whether it is on the right, and its baseline.
    fn label_place(
        &self,
        (tx, ty): (f64, f64),
        w: f64,
        placed: &[LabelBox],
    ) -> Option<(LabelBox, bool, f64)> {
        let Area {
            px0, py0, pw, ph, ..
        } = *self;
        let fits = |b: &LabelBox| b.0 >= px0 && b.2 <= px0 + pw && b.1 >= py0 && b.3 <= py0 + ph;
        let free = |b: &LabelBox| clear_of(b, placed);
        for lift in [0.0, 12.0, 24.0] {
            for (right, up) in [(true, true), (true, false), (false, true), (false, false)] {
                let baseline = if up {
                    ty - 6.0 - lift
                } else {
                    ty + 16.0 + lift
                };
                let x0 = if right { tx + 8.0 } else { tx - 8.0 - w };
                let b = (x0, baseline - 11.0, x0 + w, baseline + 2.0);
                if fits(&b) && free(&b) {
                    return Some((b, right, baseline));
                }
            }
        }
        None
    }

    /// The x axis: its group with the scale's data attributes, ticks, tick labels, axis label.
    fn x_axis(&self, s: &mut String, axis: &Axis) {
        let Area {
            px0,
            py0,
            pw,
            ph,
            xs,
            ..
        } = *self;
        let _ = writeln!(
            s,
            r#"<g class="axis" data-axis="x" data-scale="{}" data-min="{}" data-max="{}" data-max-decades="{}">"#,
            if !axis.categories.is_empty() {
                "category"
            } else if xs.log {
                "log"
            } else {
                "linear"
            },
            xs.lo,
            xs.hi,
            axis.max_decades
        );
        for &t in &xs.minor {
            let x = self.px(t);
            let _ = writeln!(
                s,
                r#"<line x1="{x:.2}" y1="{:.1}" x2="{x:.2}" y2="{:.1}" stroke="black"/>"#,
                py0 + ph,
                py0 + ph + 3.0
            );
        }
        for (t, l) in xs.major.iter().zip(&xs.labels) {
            let x = self.px(*t);
            let _ = writeln!(
                s,
                r#"<line x1="{x:.2}" y1="{:.1}" x2="{x:.2}" y2="{:.1}" stroke="black"/>"#,
                py0 + ph,
                py0 + ph + 6.0
            );
            let _ = writeln!(
                s,
                r#"<text class="tick" x="{x:.2}" y="{:.1}" text-anchor="middle">{l}</text>"#,
                py0 + ph + 19.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text class="axis-label" x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            px0 + pw / 2.0,
            py0 + ph + 38.0,
            escape(&axis.label)
        );
        s.push_str("</g>\n");
    }

    /// The y axis: as the x axis, its label rotated at `cx + 14` (the panel's left edge) and
    /// shrunk to the plot area's height when long.
    fn y_axis(&self, s: &mut String, axis: &Axis, cx: f64) {
        let Area {
            px0, py0, ph, ys, ..
        } = *self;
        let _ = writeln!(
            s,
            r#"<g class="axis" data-axis="y" data-scale="{}" data-min="{}" data-max="{}" data-max-decades="{}">"#,
            if ys.log { "log" } else { "linear" },
            ys.lo,
            ys.hi,
            axis.max_decades
        );
        for &t in &ys.minor {
            let y = self.py(t);
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{y:.2}" x2="{px0:.1}" y2="{y:.2}" stroke="black"/>"#,
                px0 - 3.0
            );
        }
        for (t, l) in ys.major.iter().zip(&ys.labels) {
            let y = self.py(*t);
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{y:.2}" x2="{px0:.1}" y2="{y:.2}" stroke="black"/>"#,
                px0 - 6.0
            );
            let _ = writeln!(
                s,
                r#"<text class="tick" x="{:.1}" y="{:.2}" text-anchor="end">{l}</text>"#,
                px0 - 8.0,
                y + 4.0
            );
        }
        let (lx, ly) = (cx + 14.0, py0 + ph / 2.0);
        let f = FONT.min(ph / (axis.label.chars().count().max(1) as f64 * CHAR_WIDTH_EM));
        let _ = writeln!(
            s,
            r#"<text class="axis-label" x="{lx:.1}" y="{ly:.1}" text-anchor="middle" font-size="{f:.1}" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"#,
            escape(&axis.label)
        );
        s.push_str("</g>\n");
    }
}

fn ok(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

fn clampy(y: f64) -> f64 {
    y.clamp(-1e4, 1e4)
}

fn colour(i: usize) -> &'static str {
    COLOURS[i % COLOURS.len()]
}

impl Figure {
    /// A figure of `panels`, one per row, each `panel_height` px high.
    pub fn stacked(title: &str, panels: Vec<Panel>, panel_height: f64) -> Self {
        Figure {
            title: title.to_string(),
            panels,
            columns: 1,
            panel_height,
        }
    }

    /// A figure of `panels`, `columns` to a row, each `panel_height` px high.
    pub fn grid(title: &str, panels: Vec<Panel>, columns: usize, panel_height: f64) -> Self {
        Figure {
            columns,
            ..Figure::stacked(title, panels, panel_height)
        }
    }

    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        let head = 34.0;
        let h = head + rows as f64 * self.panel_height + 6.0;
        let cw = (WIDTH - 10.0) / cols as f64;
        let mut s = String::new();
        svg_open(&mut s, WIDTH, h);
        title(
            &mut s,
            &self.title,
            WIDTH / 2.0,
            22.0,
            WIDTH - 20.0,
            TITLE_FONT,
        );
        let id = id_of(&self.title);
        let mut margins = vec![(0.0f64, 0.0f64); cols];
        for (i, p) in self.panels.iter().enumerate() {
            let (l, w) = p.margins(cw);
            let m = &mut margins[i % cols];
            *m = (m.0.max(l), m.1.max(w));
        }
        for (i, p) in self.panels.iter().enumerate() {
            let (r, c) = (i / cols, i % cols);
            p.draw(
                &mut s,
                (
                    5.0 + c as f64 * cw,
                    head + r as f64 * self.panel_height,
                    cw,
                    self.panel_height,
                ),
                &format!("{id}-{i}"),
                margins[c],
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
    /// Label of the value axis, with its unit.
    pub y_label: String,
    /// One label per bar group.
    pub categories: Vec<String>,
    /// `(label, one value per category)`.
    pub series: Vec<(String, Vec<f64>)>,
}

impl BarChart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let values: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.1.iter().copied())
            .filter(|v| v.is_finite())
            .collect();
        let axis = Axis::new(&self.y_label, false).with_zero();
        let ys = Scale::new(&axis, &values);
        let legend = Legend {
            entries: self
                .series
                .iter()
                .enumerate()
                .map(|(g, (name, _))| (Swatch::Fill(colour(g).into()), name.clone()))
                .collect(),
        };
        let h = 520.0;
        let lw = legend.width().min(0.4 * WIDTH);
        let y_label_w = ys
            .labels
            .iter()
            .map(|l| text_width(l, FONT))
            .fold(0.0, f64::max);
        let (px0, py0) = (40.0 + y_label_w, 44.0);
        let pw = WIDTH - px0 - lw - 26.0;
        let ph = h - py0 - 56.0;
        let py = |v: f64| py0 + ph * (1.0 - ys.unit(v));
        let mut s = String::new();
        svg_open(&mut s, WIDTH, h);
        title(
            &mut s,
            &self.title,
            WIDTH / 2.0,
            22.0,
            WIDTH - 20.0,
            TITLE_FONT,
        );
        let _ = writeln!(s, r#"<g class="panel">"#);
        for &t in &ys.major {
            let y = py(t);
            let _ = writeln!(
                s,
                r##"<line x1="{px0:.1}" y1="{y:.2}" x2="{:.1}" y2="{y:.2}" stroke="{}"/>"##,
                px0 + pw,
                if t == 0.0 { "#000000" } else { "#d8d8d8" }
            );
        }
        let n = self.categories.len().max(1) as f64;
        let groups = self.series.len().max(1) as f64;
        let slot = pw / n;
        let bar = slot * 0.8 / groups;
        let label_font = FONT.min(slot / (CHAR_WIDTH_EM * longest(&self.categories)));
        for (c, cat) in self.categories.iter().enumerate() {
            let x0 = px0 + slot * c as f64 + slot * 0.1;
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
                    colour(g)
                );
            }
            let _ = writeln!(
                s,
                r#"<text class="tick" x="{:.2}" y="{:.1}" text-anchor="middle" font-size="{label_font:.1}">{}</text>"#,
                x0 + slot * 0.4,
                py0 + ph + 18.0,
                escape(cat)
            );
        }
        let _ = writeln!(
            s,
            r#"<rect class="frame" x="{px0:.1}" y="{py0:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<g class="axis" data-axis="y" data-scale="linear" data-min="{}" data-max="{}" data-max-decades="{}">"#,
            ys.lo, ys.hi, axis.max_decades
        );
        for (t, l) in ys.major.iter().zip(&ys.labels) {
            let y = py(*t);
            let _ = writeln!(
                s,
                r#"<text class="tick" x="{:.1}" y="{:.2}" text-anchor="end">{l}</text>"#,
                px0 - 8.0,
                y + 4.0
            );
        }
        let (lx, ly) = (14.0, py0 + ph / 2.0);
        let _ = writeln!(
            s,
            r#"<text class="axis-label" x="{lx:.1}" y="{ly:.1}" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"#,
            escape(&self.y_label)
        );
        s.push_str("</g>\n");
        legend.draw(&mut s, px0 + pw + 14.0, py0, lw);
        s.push_str("</g>\n</svg>\n");
        s
    }
}

fn longest(labels: &[String]) -> f64 {
    labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(1)
        .max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_always_include_one_and_decades_below() {
        let (major, minor) = log_ticks(1e-9, 10.0);
        assert!(major.contains(&1.0), "{major:?}");
        assert!(major.len() <= 9);
        assert!(!minor.is_empty());
        let (major, minor) = log_ticks(0.5, 20.0);
        assert_eq!(major, vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert!(minor.contains(&3.0));
        let (major, _) = log_ticks(1e-4, 10.0);
        assert_eq!(major.len(), 6);
    }

    #[test]
    fn one_label_style_per_axis() {
        let (major, _) = log_ticks(1e-6, 1.0);
        let l = tick_labels(&major, true);
        assert!(l.iter().all(|s| s.starts_with("10")), "{l:?}");
        assert_eq!(l.last().unwrap(), "10⁰");
        let l = tick_labels(&[0.001, 0.01, 0.1, 1.0], true);
        assert_eq!(l, ["0.001", "0.01", "0.1", "1"]);
        let l = tick_labels(&[-0.5, 0.0, 0.5, 1.0], false);
        assert_eq!(l, ["−0.5", "0.0", "0.5", "1.0"]);
    }

    #[test]
    fn a_log_range_spans_at_most_its_decades() {
        let axis = Axis::new("y [-]", true).decades(4.0);
        let (lo, hi) = auto_range(&axis, &[1e-12, 2.7]);
        assert_eq!(hi, 5.0);
        assert!((hi / lo).log10() <= 4.0 + 1e-12, "{lo} {hi}");
        // Ends at 1-2-5 values around the data.
        let (lo, hi) = auto_range(&Axis::new("y [-]", true), &[0.93, 1.21]);
        assert_eq!((lo, hi), (0.5, 2.0));
    }

    #[test]
    fn linear_ranges_end_on_ticks_and_never_write_minus_zero() {
        let axis = Axis::new("y [-]", false);
        let (lo, hi) = auto_range(&axis, &[-0.0003, 2.2]);
        assert_eq!((lo, hi), (-0.5, 2.5));
        assert_eq!(plain(-0.0001, 3), "0.000");
        let deg = Axis::new("phase [deg]", false).degrees();
        let (lo, hi) = auto_range(&deg, &[-179.0, 175.0]);
        assert_eq!((lo, hi), (-180.0, 180.0));
        assert_eq!(linear_step(360.0, 6.0, true), 90.0);
    }
}
