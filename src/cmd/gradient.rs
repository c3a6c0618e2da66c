//! `ride gradient`: analytic derivatives and elasticities of every spectral metric with respect to
//! every named parameter.
use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use ride_freq::closed::ChainEvaluator;
use ride_freq::gradient::band_gradient;
use ride_freq::{Band, SpectralOptions};
use serde_json::{json, Map, Value};

use crate::cmd::frf::parse_weighting;
use crate::cmd::spectral::{parse_band, road_json, RoadArgs};
use crate::common::{print_text, require_damped, CliError, CliResult, ForceArg, ModelArgs, Num};
use crate::output::OutputPath;

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientFormat {
    Json,
    Csv,
}

#[derive(Args, Debug)]
pub struct GradientArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Vehicle speed, km/h
    #[arg(long, value_name = "V", default_value_t = 80.0)]
    pub speed_kmh: f64,
    /// Band F1,F2 in Hz, or full (exact closed form; needs waviness 2 and a chain model)
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub band: String,
    /// ISO 2631-1 weighting of the accelerations
    #[arg(long, default_value = "none", value_name = "none|wb|wc|wd|we|wf|wj|wk")]
    pub weighting: String,
    /// Output format
    #[arg(long, value_enum, default_value_t = GradientFormat::Json)]
    pub format: GradientFormat,
    /// Write the output here instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub force: ForceArg,
}

struct Gradients {
    rms: Vec<f64>,
    seat: Option<f64>,
    stht: Option<f64>,
    d_rms: Vec<Vec<f64>>,
    d_seat: Option<Vec<f64>>,
    d_stht: Option<Vec<f64>>,
    method: &'static str,
}

fn finite_or_null(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

pub fn run(args: &GradientArgs) -> CliResult {
    let out = OutputPath::optional("--out", args.out.as_ref(), args.force.force)?;
    let model = args.model.load()?;
    let road = args.road.at_speed_or_class_e(args.speed_kmh)?;
    let band = parse_band(&args.band)?;
    let weighting = parse_weighting(&args.weighting)?;
    require_damped(&model)?;
    let g = match band {
        Band::Full => {
            if road.white_velocity_level().is_none() {
                return Err(CliError::input(format!(
                    "--band full: the exact full-band gradient needs --waviness 2 (white road velocity), got {}; give a finite band",
                    road.road().waviness()
                )));
            }
            let ev = ChainEvaluator::new(&model, weighting)
                .map_err(|e| CliError::input(format!("--band full: {e}; give a finite band")))?;
            let r = ev
                .gradient(ev.nominal(), &road)
                .map_err(|e| CliError::failure(e.to_string()))?;
            Gradients {
                rms: r.metrics.rms_m_s2,
                seat: r.metrics.seat,
                stht: r.metrics.stht,
                d_rms: r.d_rms,
                d_seat: r.d_seat,
                d_stht: r.d_stht,
                method: "exact full band: chain polynomials and a Hurwitz solve, reverse-mode (adjoint) derivatives",
            }
        }
        Band::Hz { .. } => {
            let options = SpectralOptions {
                band,
                weighting,
                rel_tol: 1e-10,
                ..SpectralOptions::default()
            };
            let r = band_gradient(&model, &road, &options)
                .map_err(|e| CliError::failure(e.to_string()))?;
            Gradients {
                rms: r.result.rms_m_s2,
                seat: r.result.seat,
                stht: r.result.stht,
                d_rms: r.d_rms,
                d_seat: r.d_seat,
                d_stht: r.d_stht,
                method: "adjoint dH/dp = -Z^-1 (dZ/dp) H, Gauss-Kronrod on the converged quadrature partition",
            }
        }
    };
    let names = model.dof_names();
    let params = model.parameters();
    let elasticity = |p: f64, d: f64, j: f64| {
        if p == 0.0 && d.is_finite() {
            0.0
        } else {
            p / j * d
        }
    };
    let text = match args.format {
        GradientFormat::Json => {
            let mut all = Map::new();
            for (k, p) in params.iter().enumerate() {
                let mut o = Map::new();
                o.insert("value".into(), json!(p.value));
                o.insert("unit".into(), json!(p.kind.unit()));
                for (d, n) in names.iter().enumerate() {
                    o.insert(format!("d_rms_{n}"), finite_or_null(g.d_rms[k][d]));
                }
                if let (Some(ds), Some(s)) = (&g.d_seat, g.seat) {
                    o.insert("d_seat".into(), finite_or_null(ds[k]));
                    o.insert(
                        "elasticity_seat".into(),
                        finite_or_null(elasticity(p.value, ds[k], s)),
                    );
                }
                if let (Some(ds), Some(s)) = (&g.d_stht, g.stht) {
                    o.insert("d_stht".into(), finite_or_null(ds[k]));
                    o.insert(
                        "elasticity_stht".into(),
                        finite_or_null(elasticity(p.value, ds[k], s)),
                    );
                }
                for (d, n) in names.iter().enumerate() {
                    o.insert(
                        format!("elasticity_rms_{n}"),
                        finite_or_null(elasticity(p.value, g.d_rms[k][d], g.rms[d])),
                    );
                }
                all.insert(p.name.clone(), Value::Object(o));
            }
            let mut rms = Map::new();
            for (d, n) in names.iter().enumerate() {
                rms.insert(n.to_string(), finite_or_null(g.rms[d]));
            }
            let v = json!({
                "model": model.name(),
                "road": road_json(&road),
                "band_hz": match band { Band::Full => json!("full"), Band::Hz { f1_hz, f2_hz } => json!([f1_hz, f2_hz]) },
                "weighting": weighting.map_or("none", |w| w.name()),
                "method": g.method,
                "rms_acceleration_m_s2": rms,
                "seat": g.seat,
                "stht": g.stht,
                "parameters": all,
                "note": "d_* are derivatives in metric units per parameter unit; elasticity = (p/J) dJ/dp; null marks a derivative that diverges (e.g. the unweighted full-band RMS of the unsprung mass with respect to a zero tire damper)",
            });
            serde_json::to_string_pretty(&v).expect("plain JSON") + "\n"
        }
        GradientFormat::Csv => {
            let mut csv = String::from("parameter,value");
            for n in &names {
                let _ = write!(csv, ",d_rms_{n}");
            }
            csv.push_str(",d_seat,d_stht");
            for n in &names {
                let _ = write!(csv, ",elasticity_rms_{n}");
            }
            csv.push_str(",elasticity_seat,elasticity_stht\n");
            let cell = |v: Option<f64>| match v {
                Some(x) if x.is_finite() => Num(x).to_string(),
                _ => String::new(),
            };
            for (k, p) in params.iter().enumerate() {
                let _ = write!(csv, "{},{}", p.name, p.value);
                for d in 0..names.len() {
                    let _ = write!(csv, ",{}", cell(Some(g.d_rms[k][d])));
                }
                let ds = g.d_seat.as_ref().map(|v| v[k]);
                let dt = g.d_stht.as_ref().map(|v| v[k]);
                let _ = write!(csv, ",{},{}", cell(ds), cell(dt));
                for d in 0..names.len() {
                    let _ = write!(
                        csv,
                        ",{}",
                        cell(Some(elasticity(p.value, g.d_rms[k][d], g.rms[d])))
                    );
                }
                let es = ds.zip(g.seat).map(|(d, s)| elasticity(p.value, d, s));
                let et = dt.zip(g.stht).map(|(d, s)| elasticity(p.value, d, s));
                let _ = writeln!(csv, ",{},{}", cell(es), cell(et));
            }
            csv
        }
    };
    match &out {
        Some(path) => path.write(text.as_bytes()),
        None => print_text(&text),
    }
}
