//! `ride spectral`.
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use ride_freq::{Band, FrequencyGrid, Integration, SpectralOptions, SpectralPlan};
use ride_iso::{
    comfort_label, comfort_labels, RoadClass, RoadPsd, TemporalRoadPsd, Weighting, WeightingCurve,
};
use ride_model::Model;
use serde_json::{json, Map, Value};

use crate::common::{
    ensure_finite, json_opt, number_list, positive, print_json, require_damped, show, CliError,
    CliResult, ForceArg, Format, ModelArgs, Num, MAX_FREQUENCY_HZ, MAX_SPEED_KMH, MIN_SPEED_KMH,
};
use crate::output::OutputPath;

/// The ISO 8608 road flags: a level (class, Gd(n0) or Φ(Ω0)), a waviness and a speed.
#[derive(Args, Debug, Clone)]
pub struct RoadArgs {
    /// ISO 8608 class A..H (its geometric mean Gd(n0)); ride spectral defaults to E
    #[arg(long, value_name = "A..H", group = "level")]
    pub road_class: Option<String>,
    /// Gd(n0) at n0 = 0.1 cycles/m, m^3 (e.g. 4096e-6 for class E)
    #[arg(long, value_name = "M3", group = "level")]
    pub gd0: Option<f64>,
    /// Phi(Omega0) at Omega0 = 1 rad/m, m^3
    #[arg(long, value_name = "M3", group = "level")]
    pub phi0: Option<f64>,
    /// Waviness w of Gd(n) = Gd(n0) (n/n0)^-w
    #[arg(long, default_value_t = 2.0)]
    pub waviness: f64,
}

impl RoadArgs {
    /// The spatial PSD, or `None` when no level flag was given.
    pub fn psd(&self) -> CliResult<Option<RoadPsd>> {
        let w = self.waviness;
        let err = |flag: &str, value: String, e: ride_iso::RoadPsdError| {
            CliError::input(match e {
                ride_iso::RoadPsdError::Waviness(_) => {
                    format!("--waviness {w}: must be finite and in (0, 5]")
                }
                _ => format!("{flag} {value}: {e}"),
            })
        };
        if let Some(c) = &self.road_class {
            let class: RoadClass = c.parse().map_err(|_| {
                CliError::input(format!(
                    "--road-class {c}: unknown class; allowed: A, B, C, D, E, F, G, H"
                ))
            })?;
            return RoadPsd::from_class(class, w)
                .map(Some)
                .map_err(|e| err("--road-class", c.clone(), e));
        }
        if let Some(g) = self.gd0 {
            return RoadPsd::from_gd0(g, w)
                .map(Some)
                .map_err(|e| err("--gd0", g.to_string(), e));
        }
        if let Some(p) = self.phi0 {
            return RoadPsd::from_phi0(p, w)
                .map(Some)
                .map_err(|e| err("--phi0", p.to_string(), e));
        }
        Ok(None)
    }

    /// The temporal PSD at `speed_kmh`; without a level flag, the seed paper's class E road.
    pub fn at_speed_or_class_e(&self, speed_kmh: f64) -> CliResult<TemporalRoadPsd> {
        self.psd()?
            .map_or_else(|| RoadPsd::from_class(RoadClass::E, self.waviness), Ok)
            .map_err(|e| CliError::input(format!("--waviness {}: {e}", self.waviness)))?
            .at_speed(speed_m_s(speed_kmh)?)
            .map_err(|e| CliError::input(format!("--speed-kmh {speed_kmh}: {e}")))
    }

    /// The spatial PSD; a level flag is required.
    pub fn require(&self) -> CliResult<RoadPsd> {
        self.psd()?.ok_or_else(|| {
            CliError::input(
                "--road-class, --gd0 or --phi0: one of them is required to set the road level",
            )
        })
    }
}

/// `--speed-kmh` to m/s: finite, from [`MIN_SPEED_KMH`] to [`MAX_SPEED_KMH`].
pub fn speed_m_s(speed_kmh: f64) -> CliResult<f64> {
    let v = positive("--speed-kmh", speed_kmh, "km/h")?;
    if !(MIN_SPEED_KMH..=MAX_SPEED_KMH).contains(&v) {
        return Err(CliError::input(format!(
            "--speed-kmh {}: must be from {MIN_SPEED_KMH} to {MAX_SPEED_KMH} km/h",
            show(speed_kmh)
        )));
    }
    Ok(v / 3.6)
}

/// Parses `--band F1,F2` or `--band full`.
pub fn parse_band(text: &str) -> CliResult<Band> {
    if text.trim().eq_ignore_ascii_case("full") {
        return Ok(Band::Full);
    }
    let v = number_list("--band", text)?;
    match v[..] {
        [f1, f2] if f1 > 0.0 && f1 < f2 && f2 <= MAX_FREQUENCY_HZ => Ok(Band::Hz {
            f1_hz: f1,
            f2_hz: f2,
        }),
        _ => Err(CliError::input(format!(
            "--band {text}: expected F1,F2 with 0 < F1 < F2 <= {MAX_FREQUENCY_HZ} (Hz), or full"
        ))),
    }
}

/// JSON description of a road at a speed.
pub fn road_json(road: &TemporalRoadPsd) -> Value {
    let r = road.road();
    json!({
        "class": r.class().map(|c| c.to_string()),
        "class_convention": "geometric mean of the ISO 8608 class",
        "gd0_m3": r.gd0_m3(),
        "n0_cycles_per_m": ride_iso::N0_CYCLES_PER_M,
        "phi0_m3": r.phi0_m3(),
        "waviness": r.waviness(),
        "speed_m_s": road.speed_m_s(),
        "speed_kmh": road.speed_m_s() * 3.6,
    })
}

#[derive(Args, Debug)]
pub struct SpectralArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Vehicle speed, km/h (default: the seed paper's 80 km/h)
    #[arg(long, value_name = "V", default_value_t = 80.0)]
    pub speed_kmh: f64,
    /// Frequency band F1,F2 in Hz, or full for (0, inf)
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub band: String,
    /// ISO 2631-1 weighting of the accelerations: none, wb, wc, wd, we, wf, wj, wk
    #[arg(long, default_value = "none", value_name = "none|wb|wc|wd|we|wf|wj|wk")]
    pub weighting: String,
    /// Target relative error of each mean square
    #[arg(long, default_value_t = 1e-8)]
    pub tol: f64,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the acceleration PSD of every DOF over the band to this CSV
    #[arg(long, value_name = "FILE.csv")]
    pub psd_out: Option<PathBuf>,
    /// Number of log-spaced frequencies in --psd-out
    #[arg(long, default_value_t = 400)]
    pub psd_points: usize,
    #[command(flatten)]
    pub force: ForceArg,
}

/// The metric vector of [`SpectralRequest::metric_names`]: the RMS values, then SEAT and STHT when
/// defined; refused if any is not finite.
pub fn metric_vector(
    mut rms: Vec<f64>,
    seat: Option<f64>,
    stht: Option<f64>,
    model_name: &str,
) -> Result<Vec<f64>, String> {
    rms.extend(seat);
    rms.extend(stht);
    match rms.iter().find(|x| !x.is_finite()) {
        Some(bad) => Err(format!(
            "a metric is not finite ({bad}) for model {model_name}"
        )),
        None => Ok(rms),
    }
}

/// The validated request of `ride spectral`: what a study evaluates for each parameter set.
#[derive(Debug, Clone)]
pub struct SpectralRequest {
    /// The road at the speed.
    pub road: TemporalRoadPsd,
    /// Band, tolerance, weighting.
    pub options: SpectralOptions,
}

impl SpectralRequest {
    /// Validates the road, band, weighting and tolerance flags.
    pub fn new(args: &SpectralArgs) -> CliResult<Self> {
        let road = args.road.at_speed_or_class_e(args.speed_kmh)?;
        let band = parse_band(&args.band)?;
        let weighting = crate::cmd::frf::parse_weighting(&args.weighting)?;
        if !(args.tol.is_finite() && args.tol >= 1e-14 && args.tol <= 0.1) {
            return Err(CliError::input(format!(
                "--tol {}: must be in [1e-14, 0.1]",
                args.tol
            )));
        }
        Ok(SpectralRequest {
            road,
            options: SpectralOptions {
                band,
                rel_tol: args.tol,
                weighting,
                ..SpectralOptions::default()
            },
        })
    }

    /// Names of the metrics [`SpectralRequest::metrics`] returns: `rms_<dof>` for every DOF, then
    /// `seat` and `stht` when the model has those roles.
    pub fn metric_names(&self, model: &Model) -> Vec<String> {
        let mut v: Vec<String> = model
            .dof_names()
            .iter()
            .map(|d| format!("rms_{d}"))
            .collect();
        let r = model.roles();
        if r.seat_surface.is_some() && r.seat_base.is_some() {
            v.push("seat".into());
        }
        if r.head.is_some() && r.seat_surface.is_some() {
            v.push("stht".into());
        }
        v
    }

    /// The metrics of one model (the fast exact closed form for a chain over the full band with
    /// waviness 2, else a spectral plan).
    pub fn metrics(&self, model: &Model) -> Result<Vec<f64>, String> {
        let r = if self.options.band == Band::Full && self.road.white_velocity_level().is_some() {
            match ride_freq::closed::ChainEvaluator::new(model, self.options.weighting) {
                Ok(ev) => {
                    let m = ev
                        .evaluate(ev.nominal(), &self.road)
                        .map_err(|e| e.to_string())?;
                    (m.rms_m_s2, m.seat, m.stht)
                }
                Err(_) => self.planned(model)?,
            }
        } else {
            self.planned(model)?
        };
        let (v, seat, stht) = r;
        metric_vector(v, seat, stht, model.name())
    }

    #[allow(clippy::type_complexity)]
    fn planned(&self, model: &Model) -> Result<(Vec<f64>, Option<f64>, Option<f64>), String> {
        let mut plan = SpectralPlan::new(model).map_err(|e| e.to_string())?;
        let r = plan
            .evaluate(&self.road, &self.options)
            .map_err(|e| e.to_string())?;
        Ok((r.rms_m_s2, r.seat, r.stht))
    }
}

pub fn run(args: &SpectralArgs) -> CliResult {
    let psd_out = OutputPath::optional("--psd-out", args.psd_out.as_ref(), args.force.force)?;
    let model = args.model.load()?;
    let SpectralRequest { road, options } = SpectralRequest::new(args)?;
    require_damped(&model)?;
    let band = options.band;
    let weighting = options.weighting;
    if args.psd_out.is_some() && !(2..=1_000_000).contains(&args.psd_points) {
        return Err(CliError::input(format!(
            "--psd-points {}: must be between 2 and 1000000",
            args.psd_points
        )));
    }
    let mut plan = SpectralPlan::new(&model)
        .map_err(|e| CliError::input(format!("model {}: {e}", model.name())))?;
    let result = plan
        .evaluate(&road, &options)
        .map_err(|e| CliError::failure(e.to_string()))?;
    ensure_finite("ride spectral", result.rms_m_s2.iter().copied())?;
    // ISO 2631-1 evaluation at the seat surface: with the requested weighting, or Wk (vertical,
    // seat surface) when the accelerations above are unweighted.
    let iso = match weighting {
        Some(_) => result.clone(),
        None => plan
            .evaluate(
                &road,
                &SpectralOptions {
                    weighting: Some(WeightingCurve::Wk),
                    ..options
                },
            )
            .map_err(|e| CliError::failure(e.to_string()))?,
    };
    let iso_curve = weighting.unwrap_or(WeightingCurve::Wk);
    let roles = model.roles();
    let names = model.dof_names();

    if let Some(path) = &psd_out {
        let (f1, f2) = match band {
            Band::Hz { f1_hz, f2_hz } => (f1_hz, f2_hz),
            Band::Full => (0.01, 1000.0),
        };
        let mut file = path.create()?;
        let mut csv = String::from("frequency_hz,road_displacement_psd_m2_hz");
        for n in &names {
            let _ = write!(csv, ",psd_{n}_m2_s4_hz");
        }
        csv.push('\n');
        let mut psd = vec![0.0; names.len()];
        let wt = weighting.map(Weighting::new);
        // Streamed row by row (up to 10⁶ rows).
        for i in 0..args.psd_points {
            let f = FrequencyGrid::log_point(f1, f2, args.psd_points, i);
            plan.acceleration_psd(&road, f, &mut psd);
            if let Some(w) = &wt {
                let g = w.magnitude_squared(f);
                psd.iter_mut().for_each(|v| *v *= g);
            }
            ensure_finite("--psd-out", psd.iter().copied())?;
            let _ = write!(csv, "{},{}", Num(f), Num(road.displacement_m2_hz(f)));
            for v in &psd {
                let _ = write!(csv, ",{}", Num(*v));
            }
            csv.push('\n');
            file.write_all(csv.as_bytes()).map_err(|e| file.error(e))?;
            csv.clear();
        }
        file.commit()?;
    }

    let band_json = match band {
        Band::Hz { f1_hz, f2_hz } => json!([f1_hz, f2_hz]),
        Band::Full => json!("full"),
    };
    let integration = match result.integration {
        Integration::Quadrature => "adaptive Gauss-Kronrod quadrature",
        Integration::ClosedForm => "closed form (pole-residue, white road velocity)",
    };
    let comfort = roles.seat_surface.map(|st| {
        let a = iso.rms_m_s2[st];
        json!({
            "value_m_s2": a,
            "dof": names[st],
            "weighting": iso_curve.name(),
            "label": comfort_label(a),
            "labels": comfort_labels(a),
            "scale": "ISO 2631-1:1997 Annex C",
        })
    });
    let seat_percent = match (roles.seat_surface, roles.seat_base) {
        (Some(st), Some(cf)) => Some(100.0 * iso.rms_m_s2[st] / iso.rms_m_s2[cf]),
        _ => None,
    };
    match args.format {
        Format::Json => {
            let mut rms = Map::new();
            let mut err = Map::new();
            for (d, n) in names.iter().enumerate() {
                rms.insert(n.to_string(), json!(result.rms_m_s2[d]));
                err.insert(n.to_string(), json!(result.rms_rel_error[d]));
            }
            print_json(&json!({
                "model": model.name(),
                "road": road_json(&road),
                "band_hz": band_json,
                "weighting": weighting.map_or("none", |w| w.name()),
                "rms_acceleration_m_s2": rms,
                "rms_relative_error_estimate": err,
                "seat": json_opt(result.seat),
                "stht": json_opt(result.stht),
                "seat_percent": json_opt(seat_percent),
                "seat_percent_weighting": iso_curve.name(),
                "comfort": comfort.clone().unwrap_or(Value::Null),
                "integration": integration,
                "frequency_evaluations": result.evaluations,
                "converged": result.converged,
            }))?;
        }
        Format::Table => {
            let r = road.road();
            crate::outln!(
                "model {}; road Gd(n0) = {:e} m^3{} , w = {}, speed {} km/h; band {}",
                model.name(),
                r.gd0_m3(),
                r.class()
                    .map(|c| format!(" (class {c})"))
                    .unwrap_or_default(),
                r.waviness(),
                args.speed_kmh,
                match band {
                    Band::Hz { f1_hz, f2_hz } => format!("{f1_hz}-{f2_hz} Hz"),
                    Band::Full => "full (0, inf)".to_string(),
                }
            );
            crate::outln!(
                "{:>4} {:>16} {:>12}   weighting {}",
                "dof",
                "RMS acc [m/s2]",
                "rel. error",
                weighting.map_or("none", |w| w.name())
            );
            for (d, n) in names.iter().enumerate() {
                crate::outln!(
                    "{n:>4} {:>16.6} {:>12.1e}",
                    result.rms_m_s2[d],
                    result.rms_rel_error[d]
                );
            }
            if let Some(s) = result.seat {
                crate::outln!("SEAT (RMS st / RMS cf) = {s:.6}");
            }
            if let Some(s) = result.stht {
                crate::outln!("STHT (RMS h / RMS st)  = {s:.6}");
            }
            if let Some(p) = seat_percent {
                crate::outln!("SEAT% (Griffin, {iso_curve}-weighted) = {p:.2} %");
            }
            if let Some(c) = &comfort {
                crate::outln!(
                    "comfort (ISO 2631-1 Annex C, {iso_curve}-weighted RMS at {} = {:.4} m/s2): {}",
                    c["dof"].as_str().unwrap_or("?"),
                    c["value_m_s2"].as_f64().unwrap_or(f64::NAN),
                    c["label"].as_str().unwrap_or("?")
                );
            }
            crate::outln!(
                "{integration}, {} frequency evaluations",
                result.evaluations
            );
        }
    }
    Ok(())
}
