//! `spectral`: RMS accelerations of every DOF, SEAT and STHT on an ISO 8608 road, from the PSD.
//!
//! [`SpectralConfig`] is what a user asks (road, speed, band, weighting, tolerance);
//! [`SpectralConfig::request`] validates it into a [`SpectralRequest`] (the road at the speed and
//! the options), which the studies evaluate for every parameter set; [`run`] evaluates one model
//! into a [`SpectralReport`] (whose JSON is what `ride spectral --format json` prints) and
//! [`PsdCurve`] gives the PSD of every DOF on a log grid (`--psd-out`).
use std::fmt::Write as _;

use ride_freq::inputs::InputsScratch;
use ride_freq::{
    Band, Coherence, FrequencyGrid, InputsPlan, Integration, SpectralOptions, SpectralPlan,
    SpectralResult,
};
use ride_iso::{TemporalRoadPsd, Weighting, WeightingCurve};
use ride_model::{Model, ParameterKind, Response};
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::metrics::{ensure_finite, Comfort, Metrics, PerDof};
use crate::responses::{self, PerResponse, ResponseRms};
use crate::road::{band_serde, check_band, weighting_serde, BandReport, RoadConfig, RoadReport};
use crate::tracks::TrackCoherence;

/// What `ride spectral` computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectralConfig {
    /// The road (default: the seed paper's class E).
    #[serde(default)]
    pub road: RoadConfig,
    /// Vehicle speed, km/h.
    #[serde(default = "default_speed")]
    pub speed_kmh: f64,
    /// The band.
    #[serde(with = "band_serde", default = "default_band")]
    pub band: Band,
    /// ISO 2631-1 weighting of every acceleration PSD.
    #[serde(with = "weighting_serde", default)]
    pub weighting: Option<WeightingCurve>,
    /// Target relative error of each mean square.
    #[serde(default = "default_tol")]
    pub tol: f64,
    /// Responses besides the accelerations, `[LABEL=]SPEC` or a name the model gives
    /// ([`crate::responses`]); the weighting applies to acceleration responses only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub responses: Vec<String>,
    /// Coherence of a vehicle's two tracks (a model with contacts at two lateral offsets); left
    /// out of the config when `identical`.
    #[serde(default, skip_serializing_if = "TrackCoherence::is_identical")]
    pub track_coherence: TrackCoherence,
}

fn default_speed() -> f64 {
    80.0
}

fn default_band() -> Band {
    Band::DEFAULT
}

fn default_tol() -> f64 {
    1e-8
}

impl Default for SpectralConfig {
    fn default() -> Self {
        SpectralConfig {
            road: RoadConfig::default(),
            speed_kmh: default_speed(),
            band: default_band(),
            weighting: None,
            tol: default_tol(),
            responses: Vec::new(),
            track_coherence: TrackCoherence::Identical,
        }
    }
}

impl SpectralConfig {
    /// Validates the road, band, weighting and tolerance.
    pub fn request(&self) -> Result<SpectralRequest> {
        let road = self.road.at_speed_or_class_e(self.speed_kmh)?;
        let band = check_band(self.band)?;
        if !(self.tol.is_finite() && self.tol >= 1e-14 && self.tol <= 0.1) {
            return Err(AnalysisError::invalid(
                "tol",
                self.tol.to_string(),
                "must be in [1e-14, 0.1]",
            ));
        }
        Ok(SpectralRequest {
            road,
            options: SpectralOptions {
                band,
                rel_tol: self.tol,
                weighting: self.weighting,
                ..SpectralOptions::default()
            },
            responses: self.responses.clone(),
            coherence: self.track_coherence.coherence()?,
        })
    }
}

/// A validated spectral request: what a study evaluates for each parameter set.
#[derive(Debug, Clone)]
pub struct SpectralRequest {
    /// The road at the speed.
    pub road: TemporalRoadPsd,
    /// Band, tolerance, weighting.
    pub options: SpectralOptions,
    /// The response requests (resolved on each model).
    pub responses: Vec<String>,
    /// The tracks' coherence (used by models with two tracks).
    pub coherence: Coherence,
}

impl SpectralRequest {
    /// Names of the metrics [`SpectralRequest::metrics`] returns ([`Metrics::names`], then
    /// `rms_<label>` of every response).
    pub fn metric_names(&self, model: &Model) -> Vec<String> {
        let mut v = Metrics::names(model);
        v.extend(self.labels(model).iter().map(|l| format!("rms_{l}")));
        v
    }

    /// The labels of the responses on `model` (the default label of a request that does not
    /// resolve: [`SpectralRequest::metrics`] refuses it).
    fn labels(&self, model: &Model) -> Vec<String> {
        self.responses
            .iter()
            .map(|q| match model.response(q) {
                Ok(r) => r.label().to_string(),
                Err(_) => ride_model::response::default_label(q),
            })
            .collect()
    }

    /// The metrics of one model, by the one spectral evaluation path ([`SpectralPlan::evaluate`]:
    /// the chain closed form over the full band with waviness 2, the pole–residue sum or the
    /// quadrature otherwise) that `ride spectral` reports too.
    pub fn metrics(&self, model: &Model) -> Result<Vec<f64>> {
        let freq = |e| AnalysisError::freq(model.name(), e);
        let rs = responses::resolve(model, &self.responses)?;
        let result = if model.contacts().len() > 1 {
            InputsPlan::new(model, &rs)
                .and_then(|p| p.evaluate(&self.road, &self.coherence, &self.options))
                .map_err(freq)?
        } else {
            let mut plan = SpectralPlan::with_responses(model, &rs).map_err(freq)?;
            plan.evaluate(&self.road, &self.options).map_err(freq)?
        };
        let extra = result.response_rms.clone();
        let m: Metrics = result.into();
        let mut v = m.vector(model.name())?;
        ensure_finite("the response metrics", extra.iter().copied())?;
        v.extend(extra);
        Ok(v)
    }
}

/// The result of `ride spectral` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectralReport {
    /// The model's name.
    pub model: String,
    /// The DOFs' descriptions, in DOF order (for the table; not in the JSON).
    #[serde(skip)]
    pub dof_descriptions: Vec<String>,
    /// Whether each DOF is a rotation (a rigid body's pitch or roll, whose RMS is in rad/s²; not in
    /// the JSON).
    #[serde(skip)]
    pub dof_rotational: Vec<bool>,
    /// The road at the speed.
    pub road: RoadReport,
    /// The band.
    pub band_hz: BandReport,
    /// The weighting of the RMS values (`none`).
    pub weighting: &'static str,
    /// RMS acceleration per DOF, m/s² (weighted with a weighting).
    pub rms_acceleration_m_s2: PerDof<f64>,
    /// Estimated relative error of each RMS.
    pub rms_relative_error_estimate: PerDof<f64>,
    /// SEAT (paper, unweighted ratio of the values above).
    pub seat: Option<f64>,
    /// STHT.
    pub stht: Option<f64>,
    /// Griffin's SEAT%, with [`SpectralReport::seat_percent_weighting`].
    pub seat_percent: Option<f64>,
    /// The weighting of SEAT% and the comfort value (the requested one, or Wk).
    pub seat_percent_weighting: &'static str,
    /// ISO 2631-1 Annex C at the seat surface.
    pub comfort: Option<Comfort>,
    /// How it was integrated.
    pub integration: &'static str,
    /// Frequencies at which `H` was evaluated.
    pub frequency_evaluations: usize,
    /// True when every DOF (and every response) met the tolerance.
    pub converged: bool,
    /// The responses asked for, by label (absent without).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub responses: Option<PerResponse<ResponseRms>>,
}

/// Evaluates `model` as `config` asks.
pub fn run(model: &Model, config: &SpectralConfig) -> Result<SpectralReport> {
    let request = config.request()?;
    let rs = responses::resolve(model, &config.responses)?;
    if model.contacts().len() > 1 {
        return run_inputs(model, &request, &rs);
    }
    let mut plan = SpectralPlan::with_responses(model, &rs)
        .map_err(|e| AnalysisError::freq(model.name(), e))?;
    run_planned(&mut plan, model, &request)
}

/// The spectral plan of `model`: what a caller evaluating one model many times plans once (its
/// eigen-decomposition, which is also the stability check, is most of the cost of one [`run`])
/// and hands to [`run_planned`].
pub fn plan(model: &Model) -> Result<SpectralPlan> {
    SpectralPlan::new(model).map_err(|e| AnalysisError::freq(model.name(), e))
}

/// [`run`] with a plan of `model` made by [`plan`] (the same report, number for number). A
/// request with responses other than the plan's replans it with them.
pub fn run_planned(
    plan: &mut SpectralPlan,
    model: &Model,
    request: &SpectralRequest,
) -> Result<SpectralReport> {
    let (road, options) = (request.road, request.options);
    let freq = |e| AnalysisError::freq(model.name(), e);
    let rs = responses::resolve(model, &request.responses)?;
    if plan.responses() != rs.as_slice() {
        *plan = SpectralPlan::with_responses(model, &rs).map_err(freq)?;
    }
    let result = plan.evaluate(&road, &options).map_err(freq)?;
    // ISO 2631-1 evaluation at the seat surface: with the requested weighting, or Wk (vertical,
    // seat surface) when the accelerations above are unweighted.
    let iso = match options.weighting {
        Some(_) => result.clone(),
        None => plan
            .evaluate(
                &road,
                &SpectralOptions {
                    weighting: Some(WeightingCurve::Wk),
                    ..options
                },
            )
            .map_err(freq)?,
    };
    report(model, request, &rs, result, iso)
}

/// `ride spectral` of a model with several road contacts: the multi-input quadrature
/// ([`InputsPlan`]) with the request's track coherence.
fn run_inputs(model: &Model, request: &SpectralRequest, rs: &[Response]) -> Result<SpectralReport> {
    let freq = |e| AnalysisError::freq(model.name(), e);
    let plan = InputsPlan::new(model, rs).map_err(freq)?;
    let (road, options) = (request.road, request.options);
    let result = plan
        .evaluate(&road, &request.coherence, &options)
        .map_err(freq)?;
    let iso = match options.weighting {
        Some(_) => result.clone(),
        None => plan
            .evaluate(
                &road,
                &request.coherence,
                &SpectralOptions {
                    weighting: Some(WeightingCurve::Wk),
                    ..options
                },
            )
            .map_err(freq)?,
    };
    report(model, request, rs, result, iso)
}

/// The report of a spectral evaluation (`iso`: the same with the ISO weighting of SEAT% and the
/// comfort value).
fn report(
    model: &Model,
    request: &SpectralRequest,
    rs: &[Response],
    result: SpectralResult,
    iso: SpectralResult,
) -> Result<SpectralReport> {
    let (road, options) = (request.road, request.options);
    ensure_finite("ride spectral", result.rms_m_s2.iter().copied())?;
    ensure_finite("ride spectral", result.response_rms.iter().copied())?;
    let iso_curve = options.weighting.unwrap_or(WeightingCurve::Wk);
    let names = model.dof_names();
    Ok(SpectralReport {
        model: model.name().to_string(),
        dof_descriptions: model.dofs().iter().map(|d| d.description.clone()).collect(),
        dof_rotational: model
            .dofs()
            .iter()
            .map(|d| model.parameters()[d.mass].kind == ParameterKind::Inertia)
            .collect(),
        road: RoadReport::new(&road),
        band_hz: BandReport(options.band),
        weighting: options.weighting.map_or("none", |w| w.name()),
        rms_acceleration_m_s2: PerDof::new(&names, result.rms_m_s2.iter().copied()),
        rms_relative_error_estimate: PerDof::new(&names, result.rms_rel_error.iter().copied()),
        seat: result.seat,
        stht: result.stht,
        seat_percent: seat_percent_raw(model, &iso.rms_m_s2),
        seat_percent_weighting: iso_curve.name(),
        comfort: Comfort::at_seat(model, &iso.rms_m_s2, iso_curve),
        integration: match result.integration {
            Integration::Quadrature if model.contacts().len() > 1 => {
                "adaptive Gauss-Kronrod quadrature (several road inputs: no closed form)"
            }
            Integration::Quadrature => "adaptive Gauss-Kronrod quadrature",
            Integration::ClosedForm => "closed form (pole-residue, white road velocity)",
            Integration::ChainPolynomial => {
                "closed form (chain polynomials and a Hurwitz solve, white road velocity)"
            }
        },
        frequency_evaluations: result.evaluations,
        converged: result.converged && result.responses_converged,
        responses: (!rs.is_empty()).then(|| {
            responses::rms_report(
                rs,
                options.weighting,
                &result.response_rms,
                &result.response_rel_error,
            )
        }),
    })
}

/// SEAT% as `ride spectral` has always computed it (no guard against a still seat base: the
/// spectral RMS of a moving DOF is never 0).
fn seat_percent_raw(model: &Model, rms: &[f64]) -> Option<f64> {
    let r = model.roles();
    r.seat_surface
        .zip(r.seat_base)
        .map(|(st, cf)| 100.0 * rms[st] / rms[cf])
}

impl SpectralReport {
    /// The table's rows of the DOFs: name, description, RMS and its error; a unit column when a
    /// DOF is a rotation (rad/s²), the name column as wide as the longest name.
    fn dof_rows(&self, s: &mut String) {
        let rotations = self.dof_rotational.iter().any(|&r| r);
        let rms = match (self.weighting, rotations) {
            ("none", false) => "RMS acc [m/s2]".to_string(),
            ("none", true) => "RMS acc".to_string(),
            (w, false) => format!("{w}-weighted RMS [m/s2]"),
            (w, true) => format!("{w}-weighted RMS"),
        };
        let width = self
            .dof_descriptions
            .iter()
            .map(|d| d.chars().count())
            .max()
            .unwrap_or(0)
            .max(4);
        let dof_width = self
            .rms_acceleration_m_s2
            .0
            .iter()
            .map(|(n, _)| n.chars().count())
            .max()
            .unwrap_or(0)
            .max(4);
        let unit_header = if rotations { " unit  " } else { "" };
        let _ = writeln!(
            s,
            "{:>dof_width$} {:<width$} {rms:>22}{unit_header} {:>12}",
            "dof", "name", "rel. error [-]"
        );
        for (i, ((n, v), (_, err))) in self
            .rms_acceleration_m_s2
            .0
            .iter()
            .zip(&self.rms_relative_error_estimate.0)
            .enumerate()
        {
            let name = self.dof_descriptions.get(i).map_or("", String::as_str);
            let unit = match (rotations, self.dof_rotational.get(i) == Some(&true)) {
                (false, _) => String::new(),
                (true, true) => format!(" {:<6}", "rad/s2"),
                (true, false) => format!(" {:<6}", "m/s2"),
            };
            let _ = writeln!(
                s,
                "{n:>dof_width$} {name:<width$} {v:>22.6}{unit} {err:>14.1e}"
            );
        }
    }

    /// The human-readable table of `ride spectral`; `config` is what was asked (the speed as given).
    pub fn table(&self, config: &SpectralConfig) -> String {
        let mut s = String::new();
        let r = &self.road;
        let _ = writeln!(
            s,
            "model {}; road Gd(n0) = {:e} m^3{}, w = {}, speed {} km/h; band {}",
            self.model,
            r.gd0_m3,
            r.class
                .as_ref()
                .map(|c| format!(" (class {c})"))
                .unwrap_or_default(),
            r.waviness,
            config.speed_kmh,
            match self.band_hz.0 {
                Band::Hz { f1_hz, f2_hz } => format!("{f1_hz}-{f2_hz} Hz"),
                Band::Full => "full (0, inf)".to_string(),
            }
        );
        self.dof_rows(&mut s);
        if let Some(v) = self.seat {
            let _ = writeln!(
                s,
                "SEAT ratio (paper, unweighted: RMS st / RMS cf) = {v:.6}"
            );
        }
        if let Some(v) = self.stht {
            let _ = writeln!(
                s,
                "STHT ratio (paper, unweighted: RMS h / RMS st)  = {v:.6}"
            );
        }
        let curve_display = self.seat_percent_weighting;
        if let Some(p) = self.seat_percent {
            let _ = writeln!(
                s,
                "SEAT% (ISO 10326-1, Griffin; {curve_display}-weighted a_w st / a_w cf) = {p:.2} %"
            );
        }
        if let Some(c) = &self.comfort {
            let _ = writeln!(
                s,
                "comfort (ISO 2631-1 Annex C, {curve_display}-weighted RMS at {} = {:.4} m/s2): {}",
                c.dof,
                c.value_m_s2,
                c.verdict()
            );
        }
        if let Some(rs) = &self.responses {
            let _ = writeln!(
                s,
                "responses (a weighting applies to accelerations only):\n{:>20} {:>16} {:>8} {:>16} {:>12} {:>9}",
                "label", "spec", "unit", "RMS", "rel. error", "weighting"
            );
            for (label, r) in &rs.0 {
                let _ = writeln!(
                    s,
                    "{label:>20} {:>16} {:>8} {:>16.6e} {:>12.1e} {:>9}",
                    r.spec, r.unit, r.rms, r.rms_relative_error_estimate, r.weighting
                );
            }
        }
        let _ = writeln!(
            s,
            "{}, {} frequency evaluations",
            self.integration, self.frequency_evaluations
        );
        s
    }
}

/// The PSD of every DOF's acceleration on a log grid over the band (0.01–1000 Hz for `full`),
/// evaluated row by row (`--psd-out` streams up to 10⁶ rows).
pub struct PsdCurve {
    plan: CurvePlan,
    road: TemporalRoadPsd,
    weighting: Option<Weighting>,
    f1_hz: f64,
    f2_hz: f64,
    points: usize,
    psd: Vec<f64>,
    /// The responses' PSD columns: label, unit suffix, weighted.
    responses: Vec<(String, &'static str, bool)>,
}

/// The plan of a PSD curve: one road input, or several with the tracks' coherence.
#[derive(Debug)]
enum CurvePlan {
    Single(Box<SpectralPlan>),
    Inputs(Box<(InputsPlan, Coherence, InputsScratch)>),
}

/// Most rows of a PSD curve.
pub const MAX_PSD_POINTS: usize = 1_000_000;

impl PsdCurve {
    /// Plans the curve of `model` for `request` with `points` rows.
    pub fn new(model: &Model, request: &SpectralRequest, points: usize) -> Result<Self> {
        if !(2..=MAX_PSD_POINTS).contains(&points) {
            return Err(AnalysisError::invalid(
                "psd_points",
                points.to_string(),
                format!("must be between 2 and {MAX_PSD_POINTS}"),
            ));
        }
        let (f1_hz, f2_hz) = match request.options.band {
            Band::Hz { f1_hz, f2_hz } => (f1_hz, f2_hz),
            Band::Full => (0.01, 1000.0),
        };
        let rs = responses::resolve(model, &request.responses)?;
        let freq = |e| AnalysisError::freq(model.name(), e);
        let plan = if model.contacts().len() > 1 {
            let p = InputsPlan::new(model, &rs).map_err(freq)?;
            let s = p.scratch();
            CurvePlan::Inputs(Box::new((p, request.coherence.clone(), s)))
        } else {
            let plan = SpectralPlan::with_responses(model, &rs).map_err(AnalysisError::Freq)?;
            CurvePlan::Single(Box::new(plan))
        };
        Ok(PsdCurve {
            plan,
            road: request.road,
            weighting: request.options.weighting.map(Weighting::new),
            f1_hz,
            f2_hz,
            points,
            psd: vec![0.0; model.len() + rs.len()],
            responses: rs
                .iter()
                .map(|r| {
                    (
                        r.label().to_string(),
                        r.quantity().psd_suffix(),
                        r.is_acceleration(),
                    )
                })
                .collect(),
        })
    }

    /// The CSV header of this curve: [`PsdCurve::header`], then `psd_<label>_<unit>` of every
    /// response (`psd_rel_s_u_m2_hz`, `psd_tire_force_n2_hz`).
    pub fn columns(&self, model: &Model) -> Vec<String> {
        let mut h = PsdCurve::header(model);
        h.extend(
            self.responses
                .iter()
                .map(|(label, unit, _)| format!("psd_{label}_{unit}")),
        );
        h
    }

    /// The CSV header: `frequency_hz,road_displacement_psd_m2_hz,psd_<dof>_m2_s4_hz…`.
    pub fn header(model: &Model) -> Vec<String> {
        let mut h = vec![
            "frequency_hz".to_string(),
            "road_displacement_psd_m2_hz".to_string(),
        ];
        h.extend(
            model
                .dof_names()
                .iter()
                .map(|n| format!("psd_{n}_m2_s4_hz")),
        );
        h
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.points
    }

    /// True for no rows (never: at least 2).
    pub fn is_empty(&self) -> bool {
        self.points == 0
    }

    /// Row `i`: frequency (Hz), road displacement PSD (m²/Hz), then every DOF's acceleration PSD
    /// (m²/s⁴/Hz), weighted with the request's weighting.
    ///
    /// With responses, their PSDs follow (their unit squared per Hz; acceleration responses
    /// weighted).
    pub fn row(&mut self, i: usize) -> Result<(f64, f64, &[f64])> {
        let f = FrequencyGrid::log_point(self.f1_hz, self.f2_hz, self.points, i);
        let n = self.psd.len() - self.responses.len();
        let (dofs, rs) = self.psd.split_at_mut(n);
        let plan = match &mut self.plan {
            CurvePlan::Single(plan) => plan,
            CurvePlan::Inputs(inputs) => {
                let (plan, coherence, scratch) = &mut **inputs;
                // The multi-input PSD weights itself.
                let w = self.weighting.as_ref();
                if !plan.psd(f, &self.road, coherence, w, &mut self.psd, scratch) {
                    return Err(AnalysisError::failed(format!(
                        "the PSD curve: the dynamic stiffness is singular at {f} Hz"
                    )));
                }
                ensure_finite("the PSD curve", self.psd.iter().copied())?;
                return Ok((f, self.road.displacement_m2_hz(f), &self.psd));
            }
        };
        plan.acceleration_psd(&self.road, f, dofs);
        if !rs.is_empty() {
            plan.response_psd(&self.road, f, rs);
        }
        if let Some(w) = &self.weighting {
            let g = w.magnitude_squared(f);
            dofs.iter_mut().for_each(|v| *v *= g);
            for (v, (_, _, weighted)) in rs.iter_mut().zip(&self.responses) {
                if *weighted {
                    *v *= g;
                }
            }
        }
        ensure_finite("the PSD curve", self.psd.iter().copied())?;
        Ok((f, self.road.displacement_m2_hz(f), &self.psd))
    }
}
