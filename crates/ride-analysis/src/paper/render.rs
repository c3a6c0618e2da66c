//! [`PaperResults`] rendered: the report directory's files (CSV tables, SVG figures, `report.md`,
//! the self-contained `report.html`), in the order the manifest lists them.

use ride_study::oat::PAPER_TABLE5;

use super::data::PaperData;
use super::{figures, markdown, PaperResults};
use crate::number::CsvWriter;
use crate::plot::{Axis, BarChart, Figure, Panel, Series};

/// `(ride − paper)/paper`.
pub fn rel(ride: f64, paper: f64) -> f64 {
    (ride - paper) / paper
}

/// Every file of the report, `(relative path, contents)`, in order.
pub fn files(r: &PaperResults) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut add = |name: &str, text: String| out.push((name.to_string(), text));
    add("table3.csv", table_csv(&r.table3));
    add("table4.csv", table_csv(&r.table4));
    for e in &r.excitations {
        for s in &r.sweeps.by_excitation[e.key] {
            add(
                &format!("sweeps/{}_{}.csv", e.key, s.param),
                sweep_csv(r, e.key, s),
            );
        }
    }
    add("sweeps/fits.json", fits_json(r));
    add("table6.csv", table6_csv(r));
    add("table7.csv", table7_csv(r));
    add("plots/transmissibility.svg", figures::transmissibility(r));
    add("plots/road_psd.svg", figures::road_psd());
    for ts in &r.time_series {
        add(
            &format!("plots/{}_time.svg", ts.key),
            figures::time_record(ts),
        );
    }
    let figures = figures::sweeps(r);
    for (name, svg) in &figures {
        add(name, svg.clone());
    }
    add("plots/fig14_ratios_single.svg", fig14_svg(r));
    add("plots/fig15_ratios_periodic.svg", fig15_svg(r));
    add("investigations/ramp.csv", ramp_csv(r));
    add("plots/ramp.svg", ramp_svg(r));
    add("plots/crosscheck.svg", figures::crosscheck(r));
    add("plots/crosscheck_psd.svg", figures::crosscheck_psd(r));
    add("plots/seat_stht_region.svg", figures::region(r));
    add("elasticities.csv", elasticities_csv(r));
    add("sobol.csv", sobol_csv(r));
    add("plots/sobol.svg", sobol_svg(r));
    add("iso2631.csv", iso_csv(r));
    for (name, text) in super::design::files(&r.design)
        .into_iter()
        .chain(super::identify::files(&r.identify))
        .chain(super::vehicle::files(&r.vehicle))
    {
        add(&name, text);
    }
    add("recording.csv", recording_csv(r));
    let names: Vec<String> = figures.into_iter().map(|(n, _)| n).collect();
    let md = markdown::report(r, &names);
    add("report.md", md.clone());
    let html = super::html::markdown_to_html(&md, &out);
    out.push(("report.html".to_string(), html));
    out
}

/// Writing into a `Vec` cannot fail; the rows are built in memory.
fn done(w: std::io::Result<()>) {
    w.expect("writing CSV into memory");
}

fn table_csv(rows: &[super::TableRow]) -> String {
    let mut t = CsvWriter::string();
    done(t.text_row([
        "excitation",
        "metric",
        "parameter",
        "paper",
        "ride",
        "relative_difference",
    ]));
    for r in rows {
        done(t.text(&r.excitation));
        done(t.text(&r.metric));
        done(t.text(""));
        done(t.number_row(&[r.paper, r.ride, rel(r.ride, r.paper)]));
    }
    t.finish_string()
}

fn sweep_csv(r: &PaperResults, key: &str, s: &super::sweeps::SweepResult) -> String {
    let names = &r.sweeps.names[key];
    let mut csv = CsvWriter::string();
    done(csv.text_row(std::iter::once("value").chain(names.iter().map(String::as_str))));
    for (v, row) in s.values.iter().zip(&s.metrics) {
        done(csv.number(*v));
        for n in names {
            done(csv.number(row[n]));
        }
        done(csv.end_row());
    }
    csv.finish_string()
}

fn fits_json(r: &PaperResults) -> String {
    let mut fits = serde_json::Map::new();
    for e in &r.excitations {
        for s in &r.sweeps.by_excitation[e.key] {
            let mut f = serde_json::Map::new();
            for m in [e.metric, "seat", "stht"] {
                f.insert(
                    m.to_string(),
                    serde_json::to_value(super::sweeps::trend(&s.values, &s.series(m)))
                        .expect("plain JSON"),
                );
            }
            fits.insert(
                format!("{}/{}", e.key, s.param),
                serde_json::Value::Object(f),
            );
        }
    }
    serde_json::to_string_pretty(&fits).expect("JSON") + "\n"
}

fn table6_csv(r: &PaperResults) -> String {
    let mut t = CsvWriter::string();
    done(t.text_row([
        "excitation",
        "metric",
        "parameter",
        "statistic",
        "paper",
        "ride",
        "relative_difference",
    ]));
    for x in &r.table6 {
        done(t.text(&x.excitation));
        done(t.text(&x.metric));
        done(t.text(&x.parameter));
        done(t.text(x.statistic.as_deref().unwrap_or("")));
        done(t.number_row(&[x.paper, x.ride, rel(x.ride, x.paper)]));
    }
    t.finish_string()
}

fn table7_csv(r: &PaperResults) -> String {
    let mut t = CsvWriter::string();
    done(t.text_row([
        "excitation",
        "metric",
        "parameter",
        "paper",
        "ride",
        "relative_difference",
    ]));
    for x in &r.table7 {
        let rd = if x.paper == 0.0 {
            f64::NAN
        } else {
            rel(x.ride, x.paper)
        };
        done(t.text(&x.excitation));
        done(t.text(&x.metric));
        done(t.text(&x.parameter));
        done(t.numbers(&[x.paper, x.ride]));
        done(t.finite_or_empty(Some(rd)));
        done(t.end_row());
    }
    t.finish_string()
}

/// `100·range/midrange` of `metric` over every Table 5 sweep of `exc`.
fn ratio_series(r: &PaperResults, exc: &str, metric: &str) -> Vec<f64> {
    PAPER_TABLE5
        .iter()
        .map(|s| {
            100.0
                * r.sweeps
                    .summary(exc, s.parameter, metric)
                    .range_over_midrange
        })
        .collect()
}

/// The paper's `100·range/midrange` of `exc` from Table 6.
fn paper_ratio(exc: &str) -> Vec<f64> {
    let t6 = PaperData::load().table6;
    PAPER_TABLE5
        .iter()
        .map(|s| {
            let get = |stat: &str| {
                t6.get_swept(exc, s.parameter, Some(stat))
                    .unwrap_or(f64::NAN)
            };
            let (lo, hi) = (get("min"), get("max"));
            100.0 * (hi - lo) / (0.5 * (hi + lo))
        })
        .collect()
}

fn body_names() -> Vec<String> {
    PAPER_TABLE5
        .iter()
        .map(|s| s.parameter.to_string())
        .collect()
}

fn fig14_svg(r: &PaperResults) -> String {
    BarChart {
        title: "Figure 14 analogue: range / midrange of max head acceleration [%]".into(),
        y_label: "range/midrange [%]".into(),
        categories: body_names(),
        series: vec![
            ("bump, ride".into(), ratio_series(r, "bump", "max_h")),
            ("bump, paper".into(), paper_ratio("bump")),
            ("pothole, ride".into(), ratio_series(r, "pothole", "max_h")),
            ("pothole, paper".into(), paper_ratio("pothole")),
        ],
    }
    .to_svg()
}

fn fig15_svg(r: &PaperResults) -> String {
    BarChart {
        title: "Figure 15 analogue: range / midrange of RMS head acceleration [%]".into(),
        y_label: "range/midrange [%]".into(),
        categories: body_names(),
        series: vec![
            (
                "periodic, ride".into(),
                ratio_series(r, "periodic", "rms_h"),
            ),
            ("periodic, paper".into(), paper_ratio("periodic")),
            (
                "grade E, ride (spectral)".into(),
                ratio_series(r, "grade_e", "rms_h"),
            ),
        ],
    }
    .to_svg()
}

fn ramp_csv(r: &PaperResults) -> String {
    let mut csv = CsvWriter::string();
    done(csv.text_row(["excitation", "ramp_m", "max_h", "seat", "stht"]));
    for x in &r.ramps {
        done(csv.text(x.excitation));
        done(csv.number_row(&[x.ramp_m, x.max_h, x.seat, x.stht]));
    }
    csv.finish_string()
}

fn ramp_svg(r: &PaperResults) -> String {
    let ramps = super::investigations::ramps();
    let of = |kind: &str| -> Vec<f64> {
        r.ramps
            .iter()
            .filter(|x| x.excitation == kind)
            .map(|x| x.max_h)
            .collect()
    };
    let panel = Panel::new(
        "",
        Axis::new("ramp length [m]", false),
        Axis::new("max head acceleration [m/s²]", false).with_zero(),
        vec![
            Series::line("bump (0.01 m)", &ramps, &of("bump")),
            Series::line("pothole (0.04 m)", &ramps, &of("pothole")),
        ],
    )
    .hmark("paper, bump: 0.1238 m/s²", 0.1238)
    .hmark("paper, pothole: 0.5123 m/s²", 0.5123);
    Figure::stacked(
        "Maximum head acceleration against the ramp length (0.5 m obstacle, 30 km/h)",
        vec![panel],
        440.0,
    )
    .to_svg()
}

/// The paper's (SEAT, STHT) pairs of Table 4.
pub fn paper_pairs() -> Vec<(&'static str, f64, f64)> {
    let t4 = PaperData::load().table4;
    ["bump", "pothole", "periodic", "grade_e"]
        .into_iter()
        .map(|k| {
            (
                k,
                t4.get(k, "seat").expect("Table 4"),
                t4.get(k, "stht").expect("Table 4"),
            )
        })
        .collect()
}

/// ride's (SEAT, STHT) pair of every excitation.
pub fn ride_pairs(r: &PaperResults) -> Vec<(f64, f64)> {
    r.defaults.iter().map(|d| (d["seat"], d["stht"])).collect()
}

fn elasticities_csv(r: &PaperResults) -> String {
    let mut header = vec!["parameter".to_string(), "value".to_string()];
    header.extend(r.dofs.iter().map(|n| format!("elasticity_rms_{n}")));
    header.extend(["elasticity_seat".into(), "elasticity_stht".into()]);
    let mut el_csv = CsvWriter::string();
    done(el_csv.text_row(&header));
    for e in &r.elasticities {
        done(el_csv.text(e.param));
        done(el_csv.number(e.value));
        done(el_csv.numbers(&e.rms));
        done(el_csv.number_row(&[e.seat, e.stht]));
    }
    el_csv.finish_string()
}

fn sobol_csv(r: &PaperResults) -> String {
    use crate::study::sobol::{csv, MetricIndices, Outputs};
    let s = &r.sobol;
    csv(&Outputs(
        s.metrics
            .iter()
            .zip(&s.indices)
            .map(|(m, x)| {
                (
                    m.clone(),
                    MetricIndices {
                        parameters: s.parameters.clone(),
                        indices: x.clone(),
                    },
                )
            })
            .collect(),
    ))
}

fn sobol_svg(r: &PaperResults) -> String {
    let s = &r.sobol;
    let h = r.dofs.iter().position(|d| d == "h").expect("checked");
    let (m_seat, m_stht) = (s.metrics.len() - 2, s.metrics.len() - 1);
    BarChart {
        title: format!(
            "Total Sobol indices, class E full band, +/-20 % uniform, N = {}",
            r.config.sobol_samples
        ),
        y_label: "total Sobol index S_T [-]".into(),
        categories: s.parameters.clone(),
        series: [h, m_seat, m_stht]
            .iter()
            .map(|&m| {
                (
                    s.metrics[m].clone(),
                    s.indices[m].iter().map(|x| x.total).collect(),
                )
            })
            .collect(),
    }
    .to_svg()
}

fn iso_csv(r: &PaperResults) -> String {
    let mut iso_csv = CsvWriter::string();
    done(iso_csv.text_row([
        "excitation",
        "weighted_rms_st_m_s2",
        "vdv_st_m_s1_75",
        "mtvv_st_m_s2",
        "crest_factor_st",
        "mtvv_ratio_st",
        "vdv_ratio_st",
        "seat_percent",
        "comfort",
        "basic_method_sufficient",
    ]));
    for x in &r.iso {
        let k = &x.comfort;
        done(iso_csv.text(&x.excitation));
        done(iso_csv.number(x.weighted_rms_st_m_s2));
        for v in [
            x.vdv_st_m_s1_75,
            x.mtvv_st_m_s2,
            x.crest_factor_st,
            k.mtvv_ratio.unwrap_or(f64::NAN),
            k.vdv_ratio.unwrap_or(f64::NAN),
            x.seat_percent,
        ] {
            done(iso_csv.finite_or_empty(Some(v)));
        }
        done(iso_csv.text(&k.label));
        done(
            iso_csv.text(
                k.basic_method_sufficient
                    .map_or(String::new(), |b| b.to_string()),
            ),
        );
        done(iso_csv.end_row());
    }
    iso_csv.finish_string()
}

fn recording_csv(r: &PaperResults) -> String {
    let x = &r.recording;
    let mut csv = CsvWriter::string();
    done(csv.text_row(["quantity", "recording", "model_same_road", "model_psd"]));
    let cell = |v: f64| v.is_finite().then_some(v);
    for (name, f) in super::markdown::RECORDING_ROWS {
        done(csv.text(name));
        done(csv.finite_or_empty(cell(f(&x.measured))));
        done(csv.finite_or_empty(cell(f(&x.same_road))));
        done(csv.finite_or_empty(cell(f(&x.spectral))));
        done(csv.end_row());
    }
    csv.finish_string()
}
