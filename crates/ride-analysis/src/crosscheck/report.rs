//! The result of `crosscheck` ([`CrosscheckReport`], its JSON key for key), its table, and the
//! Welch PSDs beside the analytic ones ([`PsdComparison`], `--psd-out`).
use std::fmt::Write as _;

use ride_freq::inputs::InputsScratch;
use ride_freq::{Coherence, InputsPlan, SpectralPlan};
use ride_iso::{TemporalRoadPsd, Weighting};
use ride_model::Model;
use ride_time::{Hold, Psd};
use serde::Serialize;

use super::predict::sinc;
use super::{Crosscheck, TimeSide};
use crate::error::{AnalysisError, Result};
use crate::message::Warning;
use crate::metrics::{ensure_finite, ratio, seat_percent, Comfort, Metrics, PerDof};
use crate::road::RoadReport;
use crate::sampling::{amplitudes_serde, WeightingMethod};

/// One quantity on both sides.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectralTime<T> {
    /// The frequency domain's.
    pub spectral: T,
    /// The time domain's.
    pub time: T,
}

/// One DOF compared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DofComparison {
    /// Spectral RMS over the band, m/s².
    pub spectral_rms: f64,
    /// Time RMS over one period, m/s².
    pub time_rms: f64,
    /// `(time − spectral)/spectral`.
    pub relative_difference: f64,
    /// The time RMS predicted from `H` at the record's harmonics with the hold's attenuation.
    pub predicted_time_rms: f64,
    /// `(time − predicted)/predicted`.
    pub relative_difference_to_prediction: f64,
}

/// What the sampling does to one DOF, predicted from the model's poles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledDof {
    /// The time RMS the sampled model gives over the record's harmonics (the hold and its images
    /// included, weighted as the time side is), m/s².
    pub predicted_time_rms: f64,
    /// The continuous response's RMS over the same harmonics, m/s².
    pub continuous_rms: f64,
    /// `predicted/continuous − 1`: what the sampling does.
    pub sampling_error: f64,
    /// `time/predicted − 1`: how exactly the time domain computes its samples.
    pub time_vs_prediction: f64,
}

/// Whether the simulation rate resolves the model on this road.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrosscheckResolution {
    /// The criterion of [`crate::resolution`] at the simulation rate.
    #[serde(flatten)]
    pub criterion: crate::resolution::Resolution,
    /// Per DOF, the sampled prediction.
    pub sampled: PerDof<SampledDof>,
    /// The largest `|sampling_error|`.
    pub max_abs_sampling_error: f64,
    /// The tolerance of the sampling error.
    pub tolerance: f64,
    /// The lowest simulation rate that keeps every DOF within it (the current one when it does;
    /// `null` when no rate ride offers does), Hz.
    pub fs_within_tolerance_hz: Option<f64>,
}

/// The result of `ride crosscheck` (its JSON, key for key).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrosscheckReport {
    /// The model's name.
    pub model: String,
    /// The road at the speed.
    pub road: RoadReport,
    /// `[f1, f2]`, Hz.
    pub band_hz: [f64; 2],
    /// `[f1/v, f2/v]`, cycles/m.
    pub spatial_band_cycles_per_m: [f64; 2],
    /// How the two sides are matched, in words.
    pub band_matching: String,
    /// `foh` or `zoh`.
    pub hold: &'static str,
    /// Output rate, Hz.
    pub fs_hz: f64,
    /// Oversampling factor `K`.
    pub oversample: usize,
    /// `K·fs`, Hz.
    pub simulation_fs_hz: f64,
    /// The weighting of both sides, or `none`.
    pub weighting: &'static str,
    /// How the time side is weighted.
    pub weighting_method: Option<&'static str>,
    /// What the user should know about the comparison.
    pub warnings: Vec<Warning>,
    /// The measured period, s.
    pub duration_s: f64,
    /// Its samples.
    pub samples: usize,
    /// The warm-up before it, s.
    pub warmup_s: f64,
    /// Seed of the road's phases.
    pub seed: u64,
    /// `deterministic` or `rayleigh`.
    pub amplitudes: &'static str,
    /// Harmonics of the road.
    pub harmonics: usize,
    /// RMS of the road, m.
    pub road_rms_m: SpectralTime<f64>,
    /// Every DOF compared (weighted values with a weighting).
    pub dofs: PerDof<DofComparison>,
    /// SEAT on both sides.
    pub seat: SpectralTime<Option<f64>>,
    /// STHT on both sides.
    pub stht: SpectralTime<Option<f64>>,
    /// The largest `|relative_difference|`.
    pub max_abs_relative_difference: f64,
    /// Griffin's SEAT% on both sides, with a weighting.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat_percent: Option<SpectralTime<Option<f64>>>,
    /// ISO 2631-1 Annex C at the seat surface on both sides, with a weighting.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comfort: Option<SpectralTime<Option<Comfort>>>,
    /// Whether the simulation rate resolves the model on this road.
    pub resolution: CrosscheckResolution,
    /// The responses asked for, by label (absent without).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub responses: Option<crate::responses::PerResponse<ResponseComparison>>,
    /// A vehicle's road contacts (absent with one contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contacts: Option<Vec<crate::simulate::contacts::ContactReport>>,
    /// The coherence of a vehicle's two tracks on both sides (absent with one contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_coherence: Option<String>,
}

/// One response compared in both domains.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseComparison {
    /// The spec.
    pub spec: String,
    /// Its unit.
    pub unit: &'static str,
    /// The weighting of both values (`none` unless an acceleration with a weighting).
    pub weighting: &'static str,
    /// RMS over the band by the frequency domain.
    pub spectral_rms: f64,
    /// RMS over the measured period by the time domain.
    pub time_rms: f64,
    /// `(time − spectral)/spectral`.
    pub relative_difference: f64,
}

/// The responses' comparison.
pub(super) fn response_comparison(
    responses: &[ride_model::Response],
    weighting: Option<ride_iso::WeightingCurve>,
    spectral: &[f64],
    time: &[f64],
) -> Result<crate::responses::PerResponse<ResponseComparison>> {
    ensure_finite(
        "ride crosscheck (responses)",
        spectral.iter().chain(time).copied(),
    )?;
    Ok(crate::responses::per_response(
        responses,
        responses
            .iter()
            .enumerate()
            .map(|(i, r)| ResponseComparison {
                spec: r.spec().to_string(),
                unit: r.unit(),
                weighting: crate::responses::weighting_of(r, weighting),
                spectral_rms: spectral[i],
                time_rms: time[i],
                relative_difference: (time[i] - spectral[i]) / spectral[i],
            }),
    ))
}

impl CrosscheckReport {
    pub(super) fn new(
        xc: &Crosscheck<'_>,
        time: &TimeSide,
        spectral: &Metrics,
        predicted: &[f64],
    ) -> Result<Self> {
        let model = xc.model;
        let roles = model.roles();
        let time_rms = &time.rms_m_s2;
        let spectral_rms = &spectral.rms_m_s2;
        let rel: Vec<f64> = (0..model.len())
            .map(|d| (time_rms[d] - spectral_rms[d]) / spectral_rms[d])
            .collect();
        let time_seat = ratio(time_rms, roles.seat_surface, roles.seat_base);
        let time_stht = ratio(time_rms, roles.head, roles.seat_surface);
        let seat_pct = xc.choice.curve.map(|_| SpectralTime {
            spectral: seat_percent(model, spectral_rms),
            time: seat_percent(model, time_rms),
        });
        ensure_finite(
            "ride crosscheck",
            time_rms
                .iter()
                .chain(spectral_rms)
                .chain(predicted)
                .chain(&rel)
                .copied()
                .chain(time_seat)
                .chain(time_stht)
                .chain(
                    seat_pct
                        .iter()
                        .flat_map(|p| p.spectral.into_iter().chain(p.time)),
                ),
        )?;
        let names = model.dof_names();
        let dofs = PerDof::new(
            &names,
            (0..model.len()).map(|d| DofComparison {
                spectral_rms: spectral_rms[d],
                time_rms: time_rms[d],
                relative_difference: rel[d],
                predicted_time_rms: predicted[d],
                relative_difference_to_prediction: (time_rms[d] - predicted[d]) / predicted[d],
            }),
        );
        let (f1, f2) = xc.band;
        let v = xc.temporal.speed_m_s();
        let fs = xc.config.fs_hz;
        let n = xc.samples;
        Ok(CrosscheckReport {
            model: model.name().to_string(),
            road: RoadReport::new(&xc.temporal),
            band_hz: [f1, f2],
            spatial_band_cycles_per_m: [f1 / v, f2 / v],
            band_matching: band_matching(xc),
            hold: xc.config.hold.name(),
            fs_hz: fs,
            oversample: xc.choice.oversample,
            simulation_fs_hz: xc.sim.simulation_fs_hz(),
            weighting: xc.choice.curve_name(),
            weighting_method: xc.choice.method_name(),
            warnings: xc.warnings.clone(),
            duration_s: n as f64 / fs,
            samples: n,
            warmup_s: xc.warmup as f64 / fs,
            seed: xc.config.seed,
            amplitudes: amplitudes_serde::name(xc.config.amplitudes),
            harmonics: xc.road.harmonics().len(),
            road_rms_m: SpectralTime {
                spectral: xc.road.band_mean_square_m2().sqrt(),
                time: time.road_rms_m,
            },
            dofs,
            seat: SpectralTime {
                spectral: spectral.seat,
                time: time_seat,
            },
            stht: SpectralTime {
                spectral: spectral.stht,
                time: time_stht,
            },
            max_abs_relative_difference: rel.iter().fold(0.0f64, |m, r| m.max(r.abs())),
            seat_percent: seat_pct,
            comfort: xc.choice.curve.map(|c| SpectralTime {
                spectral: Comfort::at_seat(model, spectral_rms, c),
                time: Comfort::at_seat(model, time_rms, c)
                    .zip(time.seat_shape)
                    .map(|(comfort, shape)| comfort.judged(shape)),
            }),
            resolution: resolution(xc, time_rms, &names),
            responses: None,
            contacts: None,
            track_coherence: None,
        })
    }

    /// The human-readable table of `ride crosscheck`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let curve_name = self.weighting;
        let _ = writeln!(s, "model {}; {}", self.model, self.band_matching);
        let _ = writeln!(
            s,
            "{:>4} {:>14} {:>14} {:>10} {:>14} {:>10}   weighting {curve_name}",
            "dof", "spectral RMS", "time RMS", "rel diff", "predicted", "vs pred"
        );
        for (name, d) in &self.dofs.0 {
            let _ = writeln!(
                s,
                "{name:>4} {:>14.6} {:>14.6} {:>+10.2e} {:>14.6} {:>+10.2e}",
                d.spectral_rms,
                d.time_rms,
                d.relative_difference,
                d.predicted_time_rms,
                d.relative_difference_to_prediction
            );
        }
        if let (Some(a), Some(b)) = (self.seat.spectral, self.seat.time) {
            let _ = writeln!(s, "SEAT spectral {a:.6}  time {b:.6}");
        }
        if let (Some(a), Some(b)) = (self.stht.spectral, self.stht.time) {
            let _ = writeln!(s, "STHT spectral {a:.6}  time {b:.6}");
        }
        if let Some(SpectralTime {
            spectral: Some(a),
            time: Some(b),
        }) = self.seat_percent
        {
            let _ = writeln!(
                s,
                "SEAT% ({curve_name}-weighted) spectral {a:.3} %  time {b:.3} %"
            );
        }
        if let Some(c) = &self.comfort {
            for (side, comfort) in [("spectral", &c.spectral), ("time", &c.time)] {
                if let Some(c) = comfort {
                    let _ = writeln!(
                        s,
                        "comfort, {side} (ISO 2631-1 Annex C, {curve_name}-weighted RMS at {} = {:.4} m/s2): {}",
                        c.dof,
                        c.value_m_s2,
                        c.verdict()
                    );
                }
            }
        }
        let _ = writeln!(
            s,
            "max |relative difference| = {:.3e}",
            self.max_abs_relative_difference
        );
        s
    }
}

fn resolution(xc: &Crosscheck<'_>, time_rms: &[f64], names: &[&str]) -> CrosscheckResolution {
    let r = &xc.resolution;
    let sampled = &r.sampled;
    let errors = sampled.errors();
    CrosscheckResolution {
        criterion: r.criterion.clone(),
        sampled: PerDof::new(
            names,
            (0..names.len()).map(|d| SampledDof {
                predicted_time_rms: sampled.time[d],
                continuous_rms: sampled.continuous[d],
                sampling_error: errors[d],
                time_vs_prediction: time_rms[d] / sampled.time[d] - 1.0,
            }),
        ),
        max_abs_sampling_error: sampled.max_abs_error(),
        tolerance: crate::resolution::SAMPLING_TOLERANCE,
        fs_within_tolerance_hz: r.within_tolerance_hz,
    }
}

fn band_matching(xc: &Crosscheck<'_>) -> String {
    let (f1, f2) = xc.band;
    let v = xc.temporal.speed_m_s();
    let fs = xc.config.fs_hz;
    let fine_fs = xc.sim.simulation_fs_hz();
    let k = xc.choice.oversample;
    let hold = xc.config.hold;
    let weighting_text = match (xc.choice.curve, xc.choice.method) {
        (None, _) => "unweighted".to_string(),
        (Some(c), WeightingMethod::Filter) => format!(
            "both sides {c}-weighted: the spectral PSD times |W|^2, the time series through the exact \
             FOH discretisation of W at {fine_fs} Hz"
        ),
        (Some(c), WeightingMethod::Fft) => format!(
            "both sides {c}-weighted: the spectral PSD times |W|^2, the measured period weighted by \
             FFT (circular, exact for the periodic record)"
        ),
    };
    format!(
        "road synthesised over the spatial band [{:.6}, {:.6}] cycles/m = [f1/v, f2/v], i.e. the temporal band \
         [{f1}, {f2}] Hz of the spectral RMS; the road is periodic with the record (harmonics every {:.6} Hz), \
         the first {:.3} s (warm-up on the same road) are discarded and exactly one period of the steady \
         state is measured; simulated at {fine_fs} Hz ({k} x fs), the {} hold attenuates a harmonic at f by {} \
         (at f2: {:.4}); {weighting_text}",
        f1 / v,
        f2 / v,
        1.0 / (xc.samples as f64 / fs),
        xc.warmup as f64 / fs,
        hold.name(),
        if hold == Hold::Foh {
            "sinc^2(f/(K fs))"
        } else {
            "sinc(f/(K fs))"
        },
        match hold {
            Hold::Foh => sinc(f2 / fine_fs).powi(2),
            Hold::Zoh => sinc(f2 / fine_fs),
        }
    )
}

/// The Welch PSD of the road and of every DOF beside the analytic PSDs, bin by bin (`--psd-out`):
/// the analytic side is 0 outside the generated band and weighted by `|W|²` with a weighting.
pub struct PsdComparison {
    plan: PsdPlan,
    road: TemporalRoadPsd,
    band: (f64, f64),
    weighting: Option<Weighting>,
    welch: Vec<Psd>,
    psd: Vec<f64>,
    row: Vec<f64>,
}

/// The analytic side of a [`PsdComparison`]: one road input, or a vehicle's contacts with the
/// tracks' coherence (the road column is then the first contact's road).
enum PsdPlan {
    Single(Box<SpectralPlan>),
    Inputs(Box<(InputsPlan, Coherence, InputsScratch)>),
}

impl std::fmt::Debug for PsdComparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PsdComparison")
            .field("band", &self.band)
            .field("bins", &self.len())
            .finish_non_exhaustive()
    }
}

impl PsdComparison {
    pub(super) fn new(
        model: &Model,
        road: TemporalRoadPsd,
        band: (f64, f64),
        weighting: Option<Weighting>,
        welch: Vec<Psd>,
    ) -> Result<Self> {
        let plan = PsdPlan::Single(Box::new(
            SpectralPlan::new(model).map_err(AnalysisError::Freq)?,
        ));
        Ok(PsdComparison::with_plan(
            model, plan, road, band, weighting, welch,
        ))
    }

    /// [`PsdComparison::new`] of a vehicle: the multi-input PSD with the tracks' `coherence`
    /// beside the Welch estimates (the road's of the first contact).
    pub(super) fn inputs(
        model: &Model,
        road: TemporalRoadPsd,
        band: (f64, f64),
        weighting: Option<Weighting>,
        welch: Vec<Psd>,
        coherence: Coherence,
    ) -> Result<Self> {
        let p = InputsPlan::new(model, &[]).map_err(AnalysisError::Freq)?;
        let scratch = p.scratch();
        let plan = PsdPlan::Inputs(Box::new((p, coherence, scratch)));
        Ok(PsdComparison::with_plan(
            model, plan, road, band, weighting, welch,
        ))
    }

    fn with_plan(
        model: &Model,
        plan: PsdPlan,
        road: TemporalRoadPsd,
        band: (f64, f64),
        weighting: Option<Weighting>,
        welch: Vec<Psd>,
    ) -> Self {
        PsdComparison {
            plan,
            road,
            band,
            weighting,
            welch,
            psd: vec![0.0; model.len()],
            row: Vec::with_capacity(2 + 2 * model.len()),
        }
    }

    /// The CSV header: `frequency_hz,in_band,welch_road_m2_hz,analytic_road_m2_hz`, then
    /// `welch_<dof>_m2_s4_hz,analytic_<dof>_m2_s4_hz` per DOF.
    pub fn header(model: &Model) -> Vec<String> {
        let mut h: Vec<String> = [
            "frequency_hz",
            "in_band",
            "welch_road_m2_hz",
            "analytic_road_m2_hz",
        ]
        .map(String::from)
        .to_vec();
        for d in model.dof_names() {
            h.push(format!("welch_{d}_m2_s4_hz"));
            h.push(format!("analytic_{d}_m2_s4_hz"));
        }
        h
    }

    /// Rows: the Welch bins above 0 Hz.
    pub fn len(&self) -> usize {
        self.welch[0].frequency_hz.len().saturating_sub(1)
    }

    /// True when there is no bin above 0 Hz.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i`: the bin's frequency (Hz), whether it is in the band, and the values
    /// `welch_road, analytic_road, (welch_dof, analytic_dof)…` (m²/Hz, then m²/s⁴/Hz).
    pub fn row(&mut self, i: usize) -> (f64, bool, &[f64]) {
        let bin = i + 1;
        let f = self.welch[0].frequency_hz[bin];
        let in_band = f >= self.band.0 && f <= self.band.1;
        let gy = if in_band {
            self.analytic(f);
            self.road.displacement_m2_hz(f)
        } else {
            self.psd.iter_mut().for_each(|p| *p = 0.0);
            0.0
        };
        self.row.clear();
        self.row.push(self.welch[0].density[bin]);
        self.row.push(gy);
        for (d, p) in self.psd.iter().enumerate() {
            self.row.push(self.welch[d + 1].density[bin]);
            self.row.push(*p);
        }
        (f, in_band, &self.row)
    }

    /// The analytic PSD of every DOF at `f`, weighted as the time side is, into `self.psd` (0
    /// at a singular frequency of a vehicle).
    fn analytic(&mut self, f: f64) {
        let weighting = self.weighting.as_ref();
        match &mut self.plan {
            PsdPlan::Single(plan) => {
                plan.acceleration_psd(&self.road, f, &mut self.psd);
                let w2 = weighting.map_or(1.0, |w| w.magnitude_squared(f));
                self.psd.iter_mut().for_each(|p| *p *= w2);
            }
            PsdPlan::Inputs(b) => {
                let (plan, coherence, scratch) = &mut **b;
                if !plan.psd(f, &self.road, coherence, weighting, &mut self.psd, scratch) {
                    self.psd.iter_mut().for_each(|p| *p = 0.0);
                }
            }
        }
    }
}
