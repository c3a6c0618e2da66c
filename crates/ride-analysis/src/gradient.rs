//! `gradient`: analytic derivatives and elasticities of every spectral metric with respect to every
//! named parameter: over the full band exactly (chain polynomials, reverse mode), over a band by
//! the adjoint of the dynamic stiffness on the converged quadrature partition.

use ride_freq::closed::ChainEvaluator;
use ride_freq::gradient::band_gradient_with_responses;
use ride_freq::{Band, Divergence, FreqError, SpectralOptions};
use ride_iso::WeightingCurve;
use ride_model::{Model, Response};
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};

use crate::error::{AnalysisError, Result};
use crate::input::check_stable;
use crate::metrics::{Metrics, PerDof};
use crate::number::{show, CsvWriter};
use crate::responses::{self, PerResponse};
use crate::road::{band_serde, check_band, weighting_serde, BandReport, RoadConfig, RoadReport};
use crate::tracks::TrackCoherence;

/// What `ride gradient` computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradientConfig {
    /// The road (default: the seed paper's class E).
    #[serde(default)]
    pub road: RoadConfig,
    /// Vehicle speed, km/h.
    #[serde(default = "default_speed")]
    pub speed_kmh: f64,
    /// The band (`full`: exact, needs waviness 2 and a chain model).
    #[serde(with = "band_serde", default = "default_band")]
    pub band: Band,
    /// ISO 2631-1 weighting of the accelerations.
    #[serde(with = "weighting_serde", default)]
    pub weighting: Option<WeightingCurve>,
    /// Responses besides the accelerations ([`crate::responses`]); the weighting applies to
    /// acceleration responses only.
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

impl Default for GradientConfig {
    fn default() -> Self {
        GradientConfig {
            road: RoadConfig::default(),
            speed_kmh: default_speed(),
            band: default_band(),
            weighting: None,
            responses: Vec::new(),
            track_coherence: TrackCoherence::Identical,
        }
    }
}

/// The metrics at a point and their derivatives with respect to every model parameter (in
/// [`Model::parameters`] order), in metric units per parameter unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradients {
    /// The metrics.
    pub metrics: Metrics,
    /// `d_rms[p][d]` = ∂RMS_d/∂p.
    pub d_rms: Vec<Vec<f64>>,
    /// ∂SEAT/∂p per parameter.
    pub d_seat: Option<Vec<f64>>,
    /// ∂STHT/∂p per parameter.
    pub d_stht: Option<Vec<f64>>,
    /// How they were computed.
    pub method: &'static str,
    /// The responses, their RMS and `d_response_rms[p][r]` = ∂RMS_r/∂p.
    pub responses: Vec<Response>,
    /// RMS of every response, in its unit.
    pub response_rms: Vec<f64>,
    /// ∂RMS_r/∂p per parameter and response.
    pub d_response_rms: Vec<Vec<f64>>,
}

/// The elasticity `(p/J)·dJ/dp` (0 at `p = 0` with a finite derivative).
pub fn elasticity(p: f64, d: f64, j: f64) -> f64 {
    if p == 0.0 && d.is_finite() {
        0.0
    } else {
        p / j * d
    }
}

/// The gradients of `model`'s spectral metrics as `config` asks.
pub fn gradients(model: &Model, config: &GradientConfig) -> Result<Gradients> {
    let (road, band, rs) = checked(model, config)?;
    if model.contacts().len() > 1 {
        return several_inputs(model, config, &road, band, rs);
    }
    Ok(match band {
        Band::Full => {
            let ev = full_band_evaluator(model, config, &road, &rs)?;
            let r = ev
                .gradient(ev.nominal(), &road)
                .map_err(|e| AnalysisError::freq(model.name(), e))?;
            refuse_divergent(model, &rs, &r.metrics.response_rms)?;
            Gradients {
                response_rms: r.metrics.response_rms.clone(),
                d_response_rms: r.d_response_rms,
                responses: rs,
                metrics: r.metrics.into(),
                d_rms: r.d_rms,
                d_seat: r.d_seat,
                d_stht: r.d_stht,
                method: "exact full band: chain polynomials and a Hurwitz solve, reverse-mode (adjoint) derivatives",
            }
        }
        Band::Hz { .. } => {
            let options = SpectralOptions {
                band,
                weighting: config.weighting,
                rel_tol: 1e-10,
                ..SpectralOptions::default()
            };
            let r = band_gradient_with_responses(model, &road, &options, &rs)
                .map_err(|e| AnalysisError::freq(model.name(), e))?;
            Gradients {
                response_rms: r.result.response_rms.clone(),
                d_response_rms: r.d_response_rms,
                responses: rs,
                metrics: r.result.into(),
                d_rms: r.d_rms,
                d_seat: r.d_seat,
                d_stht: r.d_stht,
                method: "adjoint dH/dp = -Z^-1 (dZ/dp) H, Gauss-Kronrod on the converged quadrature partition",
            }
        }
    })
}

/// The band gradient of a model with several road contacts (a vehicle): the adjoint over the
/// multi-input cross-PSD with the tracks' coherence ([`ride_freq::inputs::gradient`]). The full
/// band is refused: with the wheelbase delays the PSD is not rational, so no closed form applies.
/// The checks every request passes first: the road at its speed, the band, the model's stability
/// (from its poles), the responses.
fn checked(
    model: &Model,
    config: &GradientConfig,
) -> Result<(ride_iso::TemporalRoadPsd, Band, Vec<Response>)> {
    let road = config.road.at_speed_or_class_e(config.speed_kmh)?;
    let band = check_band(config.band)?;
    check_stable(model)?;
    let rs = responses::resolve(model, &config.responses)?;
    Ok((road, band, rs))
}

/// The full band's evaluator of a single-contact model: white road velocity and a chain.
fn full_band_evaluator(
    model: &Model,
    config: &GradientConfig,
    road: &ride_iso::TemporalRoadPsd,
    rs: &[Response],
) -> Result<ChainEvaluator> {
    if road.white_velocity_level().is_none() {
        return Err(AnalysisError::conflict(
            "band",
            "full",
            "the exact full-band gradient needs waviness 2 (white road velocity); give a finite band",
            "waviness",
            show(road.road().waviness()),
        ));
    }
    ChainEvaluator::with_responses(model, config.weighting, rs)
        .map_err(|e| AnalysisError::invalid("band", "full", format!("{e}; give a finite band")))
}

/// Refuses a response whose full-band RMS diverges (`rms`, one per response of `rs`).
fn refuse_divergent(model: &Model, rs: &[Response], rms: &[f64]) -> Result<()> {
    let Some(i) = rms.iter().position(|v| !v.is_finite()) else {
        return Ok(());
    };
    let e = FreqError::DivergentResponse {
        response: rs[i].label().to_string(),
        reason: if rs[i].zero_static_gain() {
            Divergence::HighFrequency
        } else {
            Divergence::StaticGain
        },
    };
    Err(AnalysisError::freq(model.name(), e))
}

/// What [`gradients`] refuses of a full-band request (`config.band` full), without computing the
/// gradient: the checks, a vehicle, the chain, an evaluation's errors and a divergent response at
/// the model's values (from one evaluation of the values alone). The planned evaluator and the
/// road, for the optimiser's repeated evaluations.
pub(crate) fn full_band_plan(
    model: &Model,
    config: &GradientConfig,
) -> Result<(ChainEvaluator, ride_iso::TemporalRoadPsd)> {
    let (road, _, rs) = checked(model, config)?;
    if model.contacts().len() > 1 {
        return Err(no_vehicle_closed_form(model));
    }
    let ev = full_band_evaluator(model, config, &road, &rs)?;
    let values = ev
        .evaluate(ev.nominal(), &road)
        .map_err(|e| AnalysisError::freq(model.name(), e))?;
    refuse_divergent(model, &rs, &values.response_rms)?;
    Ok((ev, road))
}

/// The refusal of the full band for a model with several road contacts.
fn no_vehicle_closed_form(model: &Model) -> AnalysisError {
    AnalysisError::invalid(
        "band",
        "full",
        format!(
            "model {} has {} road contacts: with the wheelbase delays the PSD is not rational \
             and no closed form applies; give a finite band F1,F2",
            crate::sanitize(model.name()),
            model.contacts().len()
        ),
    )
}

fn several_inputs(
    model: &Model,
    config: &GradientConfig,
    road: &ride_iso::TemporalRoadPsd,
    band: Band,
    rs: Vec<Response>,
) -> Result<Gradients> {
    if band == Band::Full {
        return Err(no_vehicle_closed_form(model));
    }
    let options = SpectralOptions {
        band,
        weighting: config.weighting,
        rel_tol: 1e-10,
        ..SpectralOptions::default()
    };
    let coherence = config.track_coherence.coherence()?;
    let r = ride_freq::inputs::gradient::band_gradient(model, &rs, road, &coherence, &options)
        .map_err(|e| AnalysisError::freq(model.name(), e))?;
    Ok(Gradients {
        response_rms: r.result.response_rms.clone(),
        d_response_rms: r.d_response_rms,
        responses: rs,
        metrics: r.result.into(),
        d_rms: r.d_rms,
        d_seat: r.d_seat,
        d_stht: r.d_stht,
        method: "adjoint over several road inputs: dH_t/dp = Z^-1 (dF_t/dp - (dZ/dp) H_t) per track, the cross-PSD with the track coherence, Gauss-Kronrod on the converged quadrature partition",
    })
}

/// One parameter's derivatives and elasticities (`null` where a derivative diverges).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterGradient {
    /// The parameter's name.
    pub name: String,
    /// Its value.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// ∂RMS_d/∂p per DOF.
    pub d_rms: PerDof<f64>,
    /// ∂SEAT/∂p and the elasticity, when SEAT is defined.
    pub seat: Option<(f64, f64)>,
    /// ∂STHT/∂p and the elasticity, when STHT is defined.
    pub stht: Option<(f64, f64)>,
    /// Elasticity of every DOF's RMS.
    pub elasticity_rms: PerDof<f64>,
    /// ∂RMS/∂p and the elasticity of every response, by label (after the DOFs' keys).
    pub responses: PerResponse<(f64, f64)>,
}

fn finite_or_none(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Serialize for ParameterGradient {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("value", &self.value)?;
        m.serialize_entry("unit", self.unit)?;
        for (n, d) in &self.d_rms.0 {
            m.serialize_entry(&format!("d_rms_{n}"), &finite_or_none(*d))?;
        }
        for (key, v) in [("seat", self.seat), ("stht", self.stht)] {
            if let Some((d, e)) = v {
                m.serialize_entry(&format!("d_{key}"), &finite_or_none(d))?;
                m.serialize_entry(&format!("elasticity_{key}"), &finite_or_none(e))?;
            }
        }
        for (n, e) in &self.elasticity_rms.0 {
            m.serialize_entry(&format!("elasticity_rms_{n}"), &finite_or_none(*e))?;
        }
        for (n, (d, _)) in &self.responses.0 {
            m.serialize_entry(&format!("d_rms_{n}"), &finite_or_none(*d))?;
        }
        for (n, (_, e)) in &self.responses.0 {
            m.serialize_entry(&format!("elasticity_rms_{n}"), &finite_or_none(*e))?;
        }
        m.end()
    }
}

/// Parameter gradients keyed by name, in model order.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterGradients(pub Vec<ParameterGradient>);

impl Serialize for ParameterGradients {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for p in &self.0 {
            m.serialize_entry(&p.name, p)?;
        }
        m.end()
    }
}

/// The result of `ride gradient` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GradientReport {
    /// The model's name.
    pub model: String,
    /// The road at the speed.
    pub road: RoadReport,
    /// The band.
    pub band_hz: BandReport,
    /// The weighting.
    pub weighting: &'static str,
    /// How the derivatives were computed.
    pub method: &'static str,
    /// RMS acceleration per DOF (`null` where it diverges).
    pub rms_acceleration_m_s2: PerDof<Option<f64>>,
    /// SEAT.
    pub seat: Option<f64>,
    /// STHT.
    pub stht: Option<f64>,
    /// The responses asked for: spec, unit, weighting and RMS by label (absent without).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub responses: Option<PerResponse<ResponseValue>>,
    /// Per parameter.
    pub parameters: ParameterGradients,
    /// How to read the numbers.
    pub note: &'static str,
}

/// A response's value in a gradient report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseValue {
    /// The spec.
    pub spec: String,
    /// Its unit.
    pub unit: &'static str,
    /// The weighting of the value (`none` unless an acceleration with a weighting).
    pub weighting: &'static str,
    /// RMS over the band.
    pub rms: f64,
}

/// Evaluates the gradients of `model` as `config` asks.
pub fn run(model: &Model, config: &GradientConfig) -> Result<GradientReport> {
    let g = gradients(model, config)?;
    let road = config.road.at_speed_or_class_e(config.speed_kmh)?;
    let names = model.dof_names();
    let rms = &g.metrics.rms_m_s2;
    let parameters = model
        .parameters()
        .iter()
        .enumerate()
        .map(|(k, p)| ParameterGradient {
            name: p.name.clone(),
            value: p.value,
            unit: p.kind.unit(),
            d_rms: PerDof::new(&names, g.d_rms[k].iter().copied()),
            seat: g
                .d_seat
                .as_ref()
                .zip(g.metrics.seat)
                .map(|(d, s)| (d[k], elasticity(p.value, d[k], s))),
            stht: g
                .d_stht
                .as_ref()
                .zip(g.metrics.stht)
                .map(|(d, s)| (d[k], elasticity(p.value, d[k], s))),
            elasticity_rms: PerDof::new(
                &names,
                (0..names.len()).map(|d| elasticity(p.value, g.d_rms[k][d], rms[d])),
            ),
            responses: responses::per_response(
                &g.responses,
                g.d_response_rms[k]
                    .iter()
                    .zip(&g.response_rms)
                    .map(|(d, r)| (*d, elasticity(p.value, *d, *r))),
            ),
        })
        .collect();
    Ok(GradientReport {
        model: model.name().to_string(),
        road: RoadReport::new(&road),
        band_hz: BandReport(config.band),
        weighting: config.weighting.map_or("none", |w| w.name()),
        method: g.method,
        rms_acceleration_m_s2: PerDof::new(&names, rms.iter().map(|v| finite_or_none(*v))),
        seat: g.metrics.seat,
        stht: g.metrics.stht,
        responses: (!g.responses.is_empty()).then(|| {
            responses::per_response(
                &g.responses,
                g.responses
                    .iter()
                    .zip(&g.response_rms)
                    .map(|(r, v)| ResponseValue {
                        spec: r.spec().to_string(),
                        unit: r.unit(),
                        weighting: responses::weighting_of(r, config.weighting),
                        rms: *v,
                    }),
            )
        }),
        parameters: ParameterGradients(parameters),
        note: "d_* are derivatives in metric units per parameter unit; elasticity = (p/J) dJ/dp; null marks a derivative that diverges (e.g. the unweighted full-band RMS of the unsprung mass with respect to a zero tire damper)",
    })
}

impl GradientReport {
    /// The CSV: one row per parameter, `parameter,value,d_rms_<dof>…,d_seat,d_stht,
    /// elasticity_rms_<dof>…,elasticity_seat,elasticity_stht` (empty cells where undefined), then
    /// with responses `d_rms_<label>…,elasticity_rms_<label>…`.
    pub fn csv(&self) -> String {
        let names: Vec<&str> = self
            .rms_acceleration_m_s2
            .0
            .iter()
            .map(|(n, _)| n.as_str())
            .collect();
        let mut header = vec!["parameter".to_string(), "value".to_string()];
        header.extend(names.iter().map(|n| format!("d_rms_{n}")));
        header.extend(["d_seat".into(), "d_stht".into()]);
        header.extend(names.iter().map(|n| format!("elasticity_rms_{n}")));
        header.extend(["elasticity_seat".into(), "elasticity_stht".into()]);
        let labels: Vec<&str> = self
            .responses
            .iter()
            .flat_map(|r| r.0.iter().map(|(l, _)| l.as_str()))
            .collect();
        header.extend(labels.iter().map(|l| format!("d_rms_{l}")));
        header.extend(labels.iter().map(|l| format!("elasticity_rms_{l}")));
        let mut csv = CsvWriter::string();
        let put = |w: std::io::Result<()>| w.expect("writing CSV into memory");
        put(csv.text_row(&header));
        for p in &self.parameters.0 {
            put(csv.text(&p.name));
            put(csv.number(p.value));
            for d in p.d_rms.values() {
                put(csv.finite_or_empty(Some(*d)));
            }
            put(csv.finite_or_empty(p.seat.map(|s| s.0)));
            put(csv.finite_or_empty(p.stht.map(|s| s.0)));
            for e in p.elasticity_rms.values() {
                put(csv.finite_or_empty(Some(*e)));
            }
            put(csv.finite_or_empty(p.seat.map(|s| s.1)));
            put(csv.finite_or_empty(p.stht.map(|s| s.1)));
            for (_, (d, _)) in &p.responses.0 {
                put(csv.finite_or_empty(Some(*d)));
            }
            for (_, (_, e)) in &p.responses.0 {
                put(csv.finite_or_empty(Some(*e)));
            }
            put(csv.end_row());
        }
        csv.finish_string()
    }
}
