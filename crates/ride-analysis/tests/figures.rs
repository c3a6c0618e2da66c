//! Issue 16, point 5: every SVG the report writes (and `ride frf --plot`'s, the driving-point
//! and design-triangle figures) checked structurally, so that a figure that hides its point fails
//! CI: it parses; every axis has a label with a unit (`name [unit]`); a log y axis spans no more
//! than its configured decades, and one whose range holds 1 labels it; no tick reads `-0`; every
//! text lies inside the viewBox (its width estimated as the plotter does); no legend overlaps a
//! plot area; point labels do not overlap one another.
use ride_analysis::biodynamics::{self, BiodynamicsConfig};
use ride_analysis::frf::{Frf, FrfConfig, GridSpec, PlotKind, PlotOptions, Spacing};
use ride_analysis::paper::{self, PaperConfig};
use ride_analysis::plot::CHAR_WIDTH_EM;
use ride_analysis::triangle::{design_triangle, TriangleConfig};
use ride_model::presets;

type Rect = (f64, f64, f64, f64);

fn num(n: roxmltree::Node, a: &str) -> f64 {
    n.attribute(a)
        .unwrap_or_else(|| panic!("{:?} has no {a}", n.tag_name().name()))
        .parse()
        .unwrap_or_else(|e| panic!("{a}: {e}"))
}

fn has_class(n: &roxmltree::Node, c: &str) -> bool {
    n.attribute("class")
        .is_some_and(|v| v.split(' ').any(|x| x == c))
}

/// The font size of a text: its own or the nearest ancestor's.
fn font_size(n: roxmltree::Node) -> f64 {
    n.ancestors()
        .find_map(|a| a.attribute("font-size"))
        .map_or(12.0, |v| v.parse().expect("font-size"))
}

fn text_of(n: roxmltree::Node) -> String {
    n.descendants()
        .filter(|d| d.is_text())
        .filter_map(|d| d.text())
        .collect()
}

/// The estimated box of a text (width: characters × CHAR_WIDTH_EM × size).
fn text_box(n: roxmltree::Node) -> Rect {
    let (x, y, fs) = (num(n, "x"), num(n, "y"), font_size(n));
    let w = text_of(n).chars().count() as f64 * CHAR_WIDTH_EM * fs;
    let x0 = match n.attribute("text-anchor") {
        Some("middle") => x - w / 2.0,
        Some("end") => x - w,
        _ => x,
    };
    if n.attribute("transform")
        .is_some_and(|t| t.starts_with("rotate(-90"))
    {
        // Rotated about (x, y): the text runs upwards, centred or from its anchor.
        let (y0, y1) = match n.attribute("text-anchor") {
            Some("middle") => (y - w / 2.0, y + w / 2.0),
            _ => (y - w, y),
        };
        return (x - 0.8 * fs, y0, x + 0.25 * fs, y1);
    }
    (x0, y - 0.8 * fs, x0 + w, y + 0.25 * fs)
}

fn overlap(a: Rect, b: Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Checks one SVG document; returns what is wrong.
fn check(name: &str, svg: &str) -> Vec<String> {
    let mut bad = Vec::new();
    let doc = match roxmltree::Document::parse(svg) {
        Ok(d) => d,
        Err(e) => return vec![format!("{name}: does not parse: {e}")],
    };
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{name}");
    let vb: Vec<f64> = root
        .attribute("viewBox")
        .expect("viewBox")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let view = (vb[0], vb[1], vb[0] + vb[2], vb[1] + vb[3]);
    let axes: Vec<_> = root
        .descendants()
        .filter(|n| has_class(n, "axis"))
        .collect();
    if axes.is_empty() {
        bad.push(format!("{name}: no axis"));
    }
    for a in &axes {
        let which = a.attribute("data-axis").unwrap_or("?");
        let scale = a.attribute("data-scale").unwrap_or("?");
        let label: Vec<String> = a
            .descendants()
            .filter(|n| has_class(n, "axis-label"))
            .map(text_of)
            .collect();
        let with_unit = |l: &String| {
            l.rfind('[')
                .is_some_and(|i| l.ends_with(']') && i + 2 < l.len() && i > 0)
        };
        match label.as_slice() {
            [l] if scale == "category" || with_unit(l) => {}
            _ => bad.push(format!(
                "{name}: {which} axis label {label:?} without a unit"
            )),
        }
        let ticks: Vec<String> = a
            .descendants()
            .filter(|n| has_class(n, "tick"))
            .map(text_of)
            .collect();
        if ticks.iter().any(|t| {
            let s = t.trim_start_matches(['-', '−']);
            t.starts_with(['-', '−']) && s.chars().all(|c| c == '0' || c == '.')
        }) {
            bad.push(format!("{name}: a tick reads minus zero: {ticks:?}"));
        }
        if scale == "log" {
            let (lo, hi, dec) = (
                num(*a, "data-min"),
                num(*a, "data-max"),
                num(*a, "data-max-decades"),
            );
            if which == "y" && (hi / lo).log10() > dec + 1e-9 {
                bad.push(format!(
                    "{name}: y spans {:.2} decades, more than {dec}",
                    (hi / lo).log10()
                ));
            }
            if lo <= 1.0 && hi >= 1.0 && !ticks.iter().any(|t| t == "1" || t == "10⁰") {
                bad.push(format!(
                    "{name}: {which} axis holds 1 but does not label it: {ticks:?}"
                ));
            }
        }
    }
    for t in root.descendants().filter(|n| n.tag_name().name() == "text") {
        let b = text_box(t);
        let e = 0.5;
        if b.0 < view.0 - e || b.1 < view.1 - e || b.2 > view.2 + e || b.3 > view.3 + e {
            bad.push(format!(
                "{name}: text {:?} outside the viewBox: {b:?}",
                text_of(t)
            ));
        }
    }
    let frames: Vec<Rect> = root
        .descendants()
        .filter(|n| has_class(n, "frame"))
        .map(|f| {
            let (x, y) = (num(f, "x"), num(f, "y"));
            (x, y, x + num(f, "width"), y + num(f, "height"))
        })
        .collect();
    if frames.is_empty() {
        bad.push(format!("{name}: no plot area"));
    }
    for l in root.descendants().filter(|n| has_class(n, "legend")) {
        let (x, y) = (num(l, "data-x"), num(l, "data-y"));
        let b = (x, y, x + num(l, "data-w"), y + num(l, "data-h"));
        if frames.iter().any(|f| overlap(b, *f)) {
            bad.push(format!("{name}: legend {b:?} overlaps a plot area"));
        }
        if b.2 > view.2 + 0.5 || b.3 > view.3 + 0.5 {
            bad.push(format!("{name}: legend {b:?} outside the viewBox"));
        }
    }
    // Point labels and mark labels (a default value, a reference level, a wheelbase null): none
    // over another.
    let labels: Vec<Rect> = root
        .descendants()
        .filter(|n| has_class(n, "point-label") || has_class(n, "mark-label"))
        .map(text_box)
        .collect();
    for (i, a) in labels.iter().enumerate() {
        if labels[..i].iter().any(|b| overlap(*a, *b)) {
            bad.push(format!("{name}: labels overlap at {a:?}"));
        }
    }
    bad
}

#[test]
fn the_checker_fails_on_bad_figures() {
    // An axis without a unit, a legend over the plot area, a text past the right edge.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 100 100">
<g class="panel"><rect class="frame" x="10" y="10" width="60" height="60"/>
<g class="axis" data-axis="y" data-scale="log" data-min="1e-9" data-max="10" data-max-decades="4">
<text class="tick" x="5" y="20">−0.0</text><text class="axis-label" x="5" y="50">magnitude</text></g>
<g class="legend" data-x="50" data-y="20" data-w="30" data-h="10"></g>
<text x="95" y="50">far too long a text</text>
<text class="mark-label" x="20" y="30" font-size="11">mark one</text><text class="point-label" x="25" y="31" font-size="11">point</text></g></svg>"#;
    let bad = check("bad", svg);
    for what in [
        "without a unit",
        "decades",
        "does not label it",
        "minus zero",
        "outside the viewBox",
        "overlaps a plot area",
        "labels overlap",
    ] {
        assert!(bad.iter().any(|b| b.contains(what)), "{what}: {bad:#?}");
    }
    assert!(check("broken", "<svg")
        .iter()
        .any(|b| b.contains("does not parse")));
}

#[test]
fn every_figure_of_the_report_and_of_frf_passes_the_structural_check() {
    let model = presets::paper_8dof();
    let config = PaperConfig {
        sobol_samples: 16,
        crosscheck_duration_s: 60.0,
        ..PaperConfig::default()
    };
    let files = paper::report(&model, &config, &|_| {}).expect("report");
    let mut svgs: Vec<(String, String)> = files
        .into_iter()
        .filter(|(n, _)| n.ends_with(".svg"))
        .collect();
    // 29, and the quarter-car vs half-car section's speed and wheelbase-filter figures.
    assert!(svgs.len() >= 31, "{} figures", svgs.len());
    for name in ["plots/vehicle_speed.svg", "plots/vehicle_wheelbase_psd.svg"] {
        assert!(svgs.iter().any(|(n, _)| n == name), "{name} missing");
    }
    for (kind, db) in [
        (PlotKind::Magnitude, false),
        (PlotKind::Bode, false),
        (PlotKind::Bode, true),
    ] {
        let frf = Frf::new(
            &model,
            &FrfConfig {
                grid: GridSpec::Range {
                    fmin_hz: 0.1,
                    fmax_hz: 100.0,
                    points: 400,
                    spacing: Spacing::Log,
                },
                unwrap_phase: db,
                ..FrfConfig::default()
            },
        )
        .unwrap();
        let mut plot = frf.plot_collector_with(PlotOptions { kind, db });
        frf.for_each_row(|row: &[f64]| -> Result<(), ride_analysis::AnalysisError> {
            plot.push(row);
            Ok(())
        })
        .unwrap();
        svgs.push((format!("frf {kind:?} db={db}"), plot.svg()));
    }
    let b = biodynamics::run(&model, &BiodynamicsConfig::default()).unwrap();
    svgs.push(("biodynamics".into(), b.svg(true)));
    let t = design_triangle(&model, &TriangleConfig::default()).unwrap();
    for table in &t.tables {
        svgs.push((
            format!("triangle {}", table.parameter),
            table.svg(&t.nominal),
        ));
    }
    let bad: Vec<String> = svgs.iter().flat_map(|(n, s)| check(n, s)).collect();
    assert!(
        bad.is_empty(),
        "{} problems:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// Issue 16 (b): every DOF of the report's cross-check lies inside the ±2σ band the figure draws
/// (at 200 Hz the FOH bias put u at −1.25 %, outside its ±0.75 %; the report now simulates at
/// 4 × 200 Hz, where that bias is −0.08 %).
#[test]
fn the_reports_crosscheck_lies_inside_its_band() {
    let model = presets::paper_8dof();
    let config = PaperConfig {
        sobol_samples: 16,
        ..PaperConfig::default()
    };
    let r = paper::run(&model, &config, &|_| {}).expect("paper");
    let c = &r.crosscheck;
    for (d, name) in r.dofs.iter().enumerate() {
        let rel = c.time_rms[d] / c.spectral_rms[d] - 1.0;
        let band = 2.0 * c.relative_sigma[d];
        assert!(band > 0.0 && band < 0.03, "{name}: band {band}");
        assert!(rel.abs() < band, "{name}: {rel} outside ±{band}");
    }
    let u = r.dofs.iter().position(|d| d == "u").unwrap();
    let rel_u = c.time_rms[u] / c.spectral_rms[u] - 1.0;
    assert!(rel_u.abs() < 2e-3, "u: {rel_u}");
}
