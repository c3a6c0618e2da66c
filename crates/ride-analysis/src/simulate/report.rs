//! The result of `simulate` ([`SimulateReport`], its JSON key for key) and its table.
use std::fmt::Write as _;

use ride_model::Model;
use ride_time::{ResponseSummary, Summary, WeightedSummary, MTVV_INTEGRATION_TIME_S};
use serde::Serialize;

use super::{ExcitationReport, Setup};
use crate::error::{AnalysisError, Result};
use crate::message::Warning;
use crate::metrics::{ensure_finite, Comfort, PerDof, RecordShape};
use crate::responses::{per_response, PerResponse};

/// The running-RMS window of the MTVV.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MtvvIntegration {
    /// `linear` (ISO 2631-1 eq. 2).
    pub window: &'static str,
    /// Integration time, s.
    pub tau_s: f64,
    /// Window, samples.
    pub samples: usize,
}

/// The ISO 2631-1 metrics of a weighted simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WeightedReport {
    /// Weighted RMS per DOF, m/s².
    pub weighted_rms_m_s2: PerDof<f64>,
    /// VDV per DOF, m/s^1.75.
    pub vdv_m_s1_75: PerDof<f64>,
    /// MTVV per DOF, m/s² (`null` for a window shorter than the integration time).
    pub mtvv_m_s2: Option<PerDof<f64>>,
    /// How the MTVV integrates.
    pub mtvv_integration: MtvvIntegration,
    /// Largest `|a_w|` per DOF, m/s².
    pub weighted_peak_m_s2: PerDof<f64>,
}

/// The result of `ride simulate` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateReport {
    /// The model's name.
    pub model: String,
    /// The road input.
    pub excitation: ExcitationReport,
    /// A vehicle's road contacts, where each meets the road (absent with one contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contacts: Option<Vec<super::contacts::ContactReport>>,
    /// `foh` or `zoh`.
    pub hold: &'static str,
    /// Output rate, Hz.
    pub fs_hz: f64,
    /// Oversampling factor `K`.
    pub oversample: usize,
    /// `K·fs`, Hz.
    pub simulation_fs_hz: f64,
    /// Record length, s.
    pub duration_s: f64,
    /// Start of the metrics window, s.
    pub settle_s: f64,
    /// Samples of the record.
    pub samples: usize,
    /// Samples in the metrics window.
    pub window_samples: usize,
    /// Largest acceleration per DOF, m/s².
    pub max_acceleration_m_s2: PerDof<f64>,
    /// Smallest acceleration per DOF, m/s².
    pub min_acceleration_m_s2: PerDof<f64>,
    /// RMS acceleration per DOF, m/s².
    pub rms_acceleration_m_s2: PerDof<f64>,
    /// Unweighted VDV per DOF, m/s^1.75.
    pub vdv_unweighted_m_s1_75: PerDof<f64>,
    /// Crest factor per DOF: of the weighted series with a weighting (ISO 2631-1 defines it
    /// there), else of the unweighted one.
    pub crest_factor: PerDof<f64>,
    /// Crest factor of the unweighted series.
    pub crest_factor_unweighted: PerDof<f64>,
    /// RMS road displacement over the window, m.
    pub road_rms_m: f64,
    /// SEAT (unweighted).
    pub seat: Option<f64>,
    /// STHT (unweighted).
    pub stht: Option<f64>,
    /// The weighting, or `none`.
    pub weighting: &'static str,
    /// How it was applied.
    pub weighting_method: Option<&'static str>,
    /// What the user should know about these numbers.
    pub warnings: Vec<Warning>,
    /// ISO 2631-1 Annex C at the seat surface, with a weighting.
    pub comfort: Option<Comfort>,
    /// Griffin's SEAT%, with a weighting.
    pub seat_percent: Option<f64>,
    /// The weighted metrics, with a weighting (their keys are absent otherwise).
    #[serde(flatten)]
    pub weighted: Option<WeightedReport>,
    /// The responses asked for, by label (absent without): unweighted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub responses: Option<PerResponse<TimeResponse>>,
    /// The exact extremes of the continuous held-road solution between the samples (`--peaks
    /// exact`; absent otherwise), beside the sampled `max_acceleration_m_s2`/`min_…`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peaks_between_samples: Option<ExactPeaksReport>,
}

/// The exact peaks between samples ([`ride_time::exact_peaks`]) per DOF, unweighted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactPeaksReport {
    /// Largest acceleration of the continuous solution, m/s².
    pub max_acceleration_m_s2: PerDof<f64>,
    /// When it occurs, s.
    pub time_of_max_s: PerDof<f64>,
    /// Smallest acceleration of the continuous solution, m/s².
    pub min_acceleration_m_s2: PerDof<f64>,
    /// When it occurs, s.
    pub time_of_min_s: PerDof<f64>,
    /// How much the sampled maximum |a| falls short of the exact one, % (≥ 0).
    pub sampled_peak_shortfall_percent: PerDof<f64>,
    /// Segments refined by root search.
    pub refined_segments: usize,
}

/// The report of exact `peaks` beside the sampled extremes of `sampled`.
pub(crate) fn peaks_report(
    model: &Model,
    peaks: &ride_time::Peaks,
    sampled: &Summary,
) -> Result<ExactPeaksReport> {
    let names = model.dof_names();
    let all = peaks
        .max_m_s2
        .iter()
        .chain(&peaks.min_m_s2)
        .chain(&peaks.max_time_s)
        .chain(&peaks.min_time_s);
    if !all.clone().all(|v| v.is_finite()) {
        return Err(AnalysisError::failed(
            "the exact peaks between samples are not finite",
        ));
    }
    Ok(ExactPeaksReport {
        max_acceleration_m_s2: PerDof::new(&names, peaks.max_m_s2.iter().copied()),
        time_of_max_s: PerDof::new(&names, peaks.max_time_s.iter().copied()),
        min_acceleration_m_s2: PerDof::new(&names, peaks.min_m_s2.iter().copied()),
        time_of_min_s: PerDof::new(&names, peaks.min_time_s.iter().copied()),
        sampled_peak_shortfall_percent: PerDof::new(
            &names,
            (0..names.len()).map(|d| {
                let exact = peaks.max_m_s2[d].abs().max(peaks.min_m_s2[d].abs());
                let at_samples = sampled.max_m_s2[d].abs().max(sampled.min_m_s2[d].abs());
                if exact > 0.0 {
                    100.0 * (1.0 - at_samples / exact)
                } else {
                    0.0
                }
            }),
        ),
        refined_segments: peaks.refined,
    })
}

/// One response's time metrics over the window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeResponse {
    /// The spec.
    pub spec: String,
    /// Its unit.
    pub unit: &'static str,
    /// Largest value.
    pub max: f64,
    /// Smallest value.
    pub min: f64,
    /// RMS.
    pub rms: f64,
}

/// The responses' report from their summary.
pub(super) fn response_report(
    responses: &[ride_model::Response],
    s: &ResponseSummary,
) -> Result<PerResponse<TimeResponse>> {
    ensure_finite(
        "ride simulate (responses)",
        s.max.iter().chain(&s.min).chain(&s.rms).copied(),
    )?;
    Ok(per_response(
        responses,
        responses.iter().enumerate().map(|(i, r)| TimeResponse {
            spec: r.spec().to_string(),
            unit: r.unit(),
            max: s.max[i],
            min: s.min[i],
            rms: s.rms[i],
        }),
    ))
}

pub(super) fn check_summary(s: &Summary) -> Result<()> {
    ensure_finite(
        "ride simulate",
        s.max_m_s2
            .iter()
            .chain(&s.min_m_s2)
            .chain(&s.rms_m_s2)
            .chain(&s.vdv_m_s175)
            .chain(&s.crest_factor)
            .copied()
            .chain(s.seat)
            .chain(s.stht)
            .chain([s.road_rms_m]),
    )
}

pub(super) fn check_weighted(s: &WeightedSummary) -> Result<()> {
    ensure_finite(
        "ride simulate (weighted)",
        s.rms_m_s2
            .iter()
            .chain(&s.vdv_m_s175)
            .chain(s.mtvv_m_s2.iter().flatten())
            .chain(&s.peak_m_s2)
            .chain(&s.crest_factor)
            .copied()
            .chain(s.seat_percent),
    )
}

impl SimulateReport {
    pub(super) fn new(
        model: &Model,
        setup: &Setup,
        simulation_fs_hz: f64,
        warnings: Vec<Warning>,
        s: &Summary,
        w: Option<&WeightedSummary>,
    ) -> Self {
        let names = model.dof_names();
        let per = |v: &[f64]| PerDof::new(&names, v.iter().copied());
        let choice = setup.choice;
        SimulateReport {
            model: model.name().to_string(),
            excitation: setup.report.clone(),
            hold: setup.options.hold.name(),
            fs_hz: setup.options.fs_hz,
            oversample: choice.oversample,
            simulation_fs_hz,
            duration_s: setup.duration_s,
            settle_s: setup.settle_s,
            samples: setup.samples,
            window_samples: s.samples,
            max_acceleration_m_s2: per(&s.max_m_s2),
            min_acceleration_m_s2: per(&s.min_m_s2),
            rms_acceleration_m_s2: per(&s.rms_m_s2),
            vdv_unweighted_m_s1_75: per(&s.vdv_m_s175),
            crest_factor: per(w.map_or(&s.crest_factor, |w| &w.crest_factor)),
            crest_factor_unweighted: per(&s.crest_factor),
            road_rms_m: s.road_rms_m,
            seat: s.seat,
            stht: s.stht,
            weighting: choice.curve_name(),
            weighting_method: choice.method_name(),
            warnings,
            comfort: choice.curve.zip(w).and_then(|(c, w)| {
                let st = model.roles().seat_surface?;
                let shape = RecordShape {
                    crest_factor: w.crest_factor[st],
                    mtvv_m_s2: w.mtvv_m_s2.as_ref().map(|m| m[st]),
                    vdv_m_s1_75: w.vdv_m_s175[st],
                    duration_s: s.samples as f64 / setup.options.fs_hz,
                };
                Comfort::at_seat_of_record(model, &w.rms_m_s2, c, shape)
            }),
            seat_percent: w.and_then(|w| w.seat_percent),
            weighted: w.map(|w| WeightedReport {
                weighted_rms_m_s2: per(&w.rms_m_s2),
                vdv_m_s1_75: per(&w.vdv_m_s175),
                mtvv_m_s2: w.mtvv_m_s2.as_deref().map(per),
                mtvv_integration: MtvvIntegration {
                    window: "linear",
                    tau_s: MTVV_INTEGRATION_TIME_S,
                    samples: w.mtvv_window_samples,
                },
                weighted_peak_m_s2: per(&w.peak_m_s2),
            }),
            responses: None,
            peaks_between_samples: None,
            contacts: None,
        }
    }

    /// The human-readable table of `ride simulate`.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let k = self.oversample;
        let _ = writeln!(
            out,
            "model {}; excitation {}; {} samples at {} Hz ({}{}), metrics over t >= {} s ({} samples)",
            self.model,
            super::describe::plain(&serde_json::to_value(&self.excitation).expect("plain JSON")),
            self.samples,
            self.fs_hz,
            self.hold,
            if k > 1 {
                format!(
                    ", simulated at {} Hz = {k} x fs",
                    self.simulation_fs_hz
                )
            } else {
                String::new()
            },
            self.settle_s,
            self.window_samples
        );
        let _ = writeln!(
            out,
            "{:>4} {:>14} {:>14} {:>14}",
            "dof", "max [m/s2]", "min [m/s2]", "RMS [m/s2]"
        );
        for (((name, max), min), rms) in self
            .max_acceleration_m_s2
            .0
            .iter()
            .zip(self.min_acceleration_m_s2.values())
            .zip(self.rms_acceleration_m_s2.values())
        {
            let _ = writeln!(out, "{name:>4} {max:>14.6} {min:>14.6} {rms:>14.6}");
        }
        if let Some(p) = &self.peaks_between_samples {
            let _ = writeln!(
                out,
                "exact peaks between samples ({} segments refined):\n{:>4} {:>14} {:>10} {:>14} {:>10} {:>12}",
                p.refined_segments, "dof", "max [m/s2]", "at [s]", "min [m/s2]", "at [s]", "sampled low"
            );
            for (d, (name, max)) in p.max_acceleration_m_s2.0.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "{name:>4} {max:>14.6} {:>10.6} {:>14.6} {:>10.6} {:>11.3}%",
                    p.time_of_max_s.0[d].1,
                    p.min_acceleration_m_s2.0[d].1,
                    p.time_of_min_s.0[d].1,
                    p.sampled_peak_shortfall_percent.0[d].1
                );
            }
        }
        if let Some(s) = self.seat {
            let _ = writeln!(out, "SEAT (RMS st / RMS cf) = {s:.6}");
        }
        if let Some(s) = self.stht {
            let _ = writeln!(out, "STHT (RMS h / RMS st)  = {s:.6}");
        }
        if let Some(w) = &self.weighted {
            self.weighted_table(w, &mut out);
        }
        if let Some(rs) = &self.responses {
            let _ = writeln!(
                out,
                "responses (unweighted):\n{:>20} {:>16} {:>6} {:>14} {:>14} {:>14}",
                "label", "spec", "unit", "max", "min", "RMS"
            );
            for (label, r) in &rs.0 {
                let _ = writeln!(
                    out,
                    "{label:>20} {:>16} {:>6} {:>14.6e} {:>14.6e} {:>14.6e}",
                    r.spec, r.unit, r.max, r.min, r.rms
                );
            }
        }
        out
    }

    fn weighted_table(&self, w: &WeightedReport, out: &mut String) {
        let curve = self.weighting;
        let _ = writeln!(
            out,
            "ISO 2631-1 {curve}-weighted ({}), MTVV over a linear {MTVV_INTEGRATION_TIME_S} s window:",
            self.weighting_method.unwrap_or("filter")
        );
        let _ = writeln!(
            out,
            "{:>4} {:>14} {:>14} {:>14} {:>8}",
            "dof", "a_w RMS [m/s2]", "VDV [m/s1.75]", "MTVV [m/s2]", "crest"
        );
        for (d, (name, rms)) in w.weighted_rms_m_s2.0.iter().enumerate() {
            let mtvv = w
                .mtvv_m_s2
                .as_ref()
                .map_or("-".to_string(), |m| format!("{:.6}", m.0[d].1));
            let _ = writeln!(
                out,
                "{name:>4} {rms:>14.6} {:>14.6} {mtvv:>14} {:>8.3}",
                w.vdv_m_s1_75.0[d].1, self.crest_factor.0[d].1
            );
        }
        if let Some(p) = self.seat_percent {
            let _ = writeln!(out, "SEAT% (Griffin, {curve}-weighted) = {p:.2} %");
        }
        if let Some(c) = &self.comfort {
            let _ = writeln!(
                out,
                "comfort (ISO 2631-1 Annex C, {curve}-weighted RMS at {} = {:.4} m/s2): {}",
                c.dof,
                c.value_m_s2,
                c.verdict()
            );
        }
    }
}
