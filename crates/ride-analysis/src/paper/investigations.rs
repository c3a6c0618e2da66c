//! Investigations of the paper's numbers that its text leaves open: the ramp the bump and the
//! pothole maxima depend on, the damping sweep's increment, the default masses outside Table 5,
//! and the Grade E road (what level the paper's value would need, and the time-domain check).
use ride_iso::{RoadClass, TemporalRoadPsd};
use ride_model::Model;
use ride_study::oat::{linspace, summary, sweep, PAPER_STEPS, PAPER_TABLE5};

use super::excitations::{obstacle, PaperExcitation};
use super::sweeps::Sweeps;
use crate::error::{AnalysisError, Result};
use crate::simulate::SimulateRequest;

/// The bump's or pothole's metrics at one ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct RampRow {
    /// `bump` or `pothole`.
    pub excitation: &'static str,
    /// The ramp, m.
    pub ramp_m: f64,
    /// Maximum head acceleration, m/s².
    pub max_h: f64,
    /// SEAT.
    pub seat: f64,
    /// STHT.
    pub stht: f64,
}

/// The ramps the dependence is computed at: 0 to 0.25 m in 0.025 m steps.
pub fn ramps() -> Vec<f64> {
    (0..=10).map(|i| 0.025 * i as f64).collect()
}

/// The bump's and the pothole's maxima against the ramp (each simulated for `duration_s`).
pub fn ramp_dependence(model: &Model, duration_s: f64) -> Result<Vec<RampRow>> {
    let mut rows = Vec::new();
    for kind in ["bump", "pothole"] {
        for rp in ramps() {
            let req = SimulateRequest::new(&obstacle(kind, rp, duration_s))?;
            let names = req.metric_names(model);
            let v = req.metrics(model)?;
            let get = |n: &str| v[names.iter().position(|x| x == n).expect("metric")];
            rows.push(RampRow {
                excitation: kind,
                ramp_m: rp,
                max_h: get("max_h"),
                seat: get("seat"),
                stht: get("stht"),
            });
        }
    }
    Ok(rows)
}

/// A damping parameter's periodic head-RMS range over 400–5000 (increment 230) and over 400–4800
/// (the printed increment 220).
#[derive(Debug, Clone, PartialEq)]
pub struct IncrementRow {
    /// The parameter.
    pub param: &'static str,
    /// Range over 400–5000 N·s/m.
    pub range_5000: f64,
    /// Range over 400–4800 N·s/m.
    pub range_4800: f64,
}

/// The damping increment's effect on the periodic excitation's head RMS. A range whose values
/// `sweeps` holds already (Table 5 sweeps the four dampers over 400–5000 N·s/m in the same steps)
/// is read from there instead of being simulated again.
pub fn damping_increment(
    model: &Model,
    periodic: &PaperExcitation,
    sweeps: &Sweeps,
) -> Result<Vec<IncrementRow>> {
    ["c_h", "c_ut", "c_lt", "c_tp"]
        .into_iter()
        .map(|p| {
            let idx = model
                .parameter_index(p)
                .map_err(|source| AnalysisError::Model {
                    field: "model",
                    value: model.name().to_string(),
                    source,
                })?;
            let range_for = |to: f64| -> Result<f64> {
                let vals = linspace(400.0, to, PAPER_STEPS);
                let swept = sweeps
                    .by_excitation
                    .get(periodic.key)
                    .and_then(|list| list.iter().find(|r| r.param == p && r.values == vals));
                if let Some(r) = swept {
                    return Ok(summary(&r.series("rms_h")).range);
                }
                let ys = sweep(&vals, |v| {
                    let mut m = model.clone();
                    m.set_index(idx, v)
                        .map_err(|e| AnalysisError::failed(e.to_string()))?;
                    periodic.eval(&m).map(|r| r["rms_h"])
                })?;
                Ok(summary(&ys).range)
            };
            Ok(IncrementRow {
                param: p,
                range_5000: range_for(5000.0)?,
                range_4800: range_for(400.0 + 20.0 * 220.0)?,
            })
        })
        .collect()
}

/// A default mass outside its Table 5 range: `(parameter, value, from, to)`.
pub type OutsideMass = (&'static str, f64, f64, f64);

/// The default masses that lie outside their Table 5 sweep ranges.
pub fn masses_outside(model: &Model) -> Vec<OutsideMass> {
    PAPER_TABLE5
        .iter()
        .filter(|s| s.parameter.starts_with("m_"))
        .filter_map(|s| {
            let v = model.get(s.parameter).unwrap_or(f64::NAN);
            (v < s.from || v > s.to).then_some((s.parameter, v, s.from, s.to))
        })
        .collect()
}

/// What the class E road gives and what the paper's value would need.
#[derive(Debug, Clone, PartialEq)]
pub struct GradeE {
    /// The head RMS of the class E road over the paper's band, m/s².
    pub head_rms_m_s2: f64,
    /// `Gd(n0)` the paper's 0.0005 m/s² would need, m³.
    pub gd0_needed_m3: f64,
}

impl GradeE {
    /// From the class E head RMS `head_rms_m_s2` and the paper's value `paper_m_s2` (RMS scales
    /// with the square root of the level).
    pub fn new(head_rms_m_s2: f64, paper_m_s2: f64) -> Self {
        GradeE {
            head_rms_m_s2,
            gd0_needed_m3: RoadClass::E.gd0_m3() * (paper_m_s2 / head_rms_m_s2).powi(2),
        }
    }
}

/// The class E road at 80 km/h with waviness 2 (the paper's random road).
pub fn class_e_at_80() -> TemporalRoadPsd {
    ride_iso::RoadPsd::from_class(RoadClass::E, 2.0)
        .and_then(|r| r.at_speed(80.0 / 3.6))
        .expect("a valid road")
}
