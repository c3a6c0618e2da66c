//! `paper`: the seed paper's study redone, side by side with its numbers, with plots and an
//! honest report of where its numbers cannot be reproduced.
//!
//! [`run`] computes [`PaperResults`] (one function per investigation, each in its module);
//! [`render::files`] turns them into the report directory's files (CSV, SVG, Markdown, HTML).
//! Every number goes through the same analyses as the commands (`spectral`, `simulate`,
//! `gradient`, `sobol`), so the report's numbers can be reproduced one command at a time; the
//! paper's own numbers are in [`data`].
pub mod beyond;
pub mod data;
pub mod design;
pub mod erratum;
pub mod excitations;
pub mod figures;
pub mod html;
pub mod identify;
pub mod investigations;
mod markdown;
pub mod recording;
pub mod region;
pub mod render;
pub mod sine;
pub mod sweeps;
pub mod vehicle;

use std::collections::BTreeMap;

use ride_freq::{Band, FrequencyGrid, FrequencyResponse, Method, SpectralOptions, SpectralPlan};
use ride_model::Model;
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::number::show;
use crate::road::band_serde;
use crate::simulate::{ExcitationConfig, SimulateConfig, SimulateRequest};

/// What the paper leaves open, and the study's sizes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperConfig {
    /// Ramp of the trapezoid bump and pothole, m (the paper's Figure 2 is missing).
    #[serde(default = "default_ramp")]
    pub ramp_m: f64,
    /// Frequency of the periodic (sine) excitation, Hz (the paper gives none).
    #[serde(default = "default_sine")]
    pub sine_frequency_hz: f64,
    /// Simulated time of the bump and pothole passages, s (obstacle met at 0.5 s).
    #[serde(default = "default_obstacle")]
    pub obstacle_duration_s: f64,
    /// Band of the Grade E spectral RMS.
    #[serde(with = "band_serde", default = "default_band")]
    pub road_band: Band,
    /// Base samples of the Sobol study of the 12 body parameters.
    #[serde(default = "default_sobol")]
    pub sobol_samples: usize,
    /// Length of the time-domain random road of the cross-check, s.
    #[serde(default = "default_crosscheck")]
    pub crosscheck_duration_s: f64,
}

fn default_ramp() -> f64 {
    0.1
}
fn default_sine() -> f64 {
    1.0
}
fn default_obstacle() -> f64 {
    5.0
}
fn default_band() -> Band {
    Band::DEFAULT
}
fn default_sobol() -> usize {
    1024
}
fn default_crosscheck() -> f64 {
    600.0
}

impl Default for PaperConfig {
    fn default() -> Self {
        PaperConfig {
            ramp_m: default_ramp(),
            sine_frequency_hz: default_sine(),
            obstacle_duration_s: default_obstacle(),
            road_band: default_band(),
            sobol_samples: default_sobol(),
            crosscheck_duration_s: default_crosscheck(),
        }
    }
}

impl PaperConfig {
    /// Checks every setting.
    pub fn validate(&self) -> Result<()> {
        let bad =
            |field, value: f64, rule: &str| Err(AnalysisError::invalid(field, show(value), rule));
        if !(self.ramp_m >= 0.0 && self.ramp_m <= 0.25) {
            return bad(
                "ramp_m",
                self.ramp_m,
                "must be in [0, 0.25] m (half the 0.5 m obstacle)",
            );
        }
        let f = self.sine_frequency_hz;
        if !(f.is_finite() && f > 0.0 && f < 100.0) {
            return bad("sine_frequency_hz", f, "must be in (0, 100) Hz");
        }
        let d = self.obstacle_duration_s;
        if !(d.is_finite() && d > 1.0 && d <= 600.0) {
            return bad("obstacle_duration_s", d, "must be in (1, 600] s");
        }
        let c = self.crosscheck_duration_s;
        if !(c.is_finite() && (60.0..=7200.0).contains(&c)) {
            return bad("crosscheck_duration_s", c, "must be in [60, 7200] s");
        }
        if !(16..=65536).contains(&self.sobol_samples) {
            return Err(AnalysisError::invalid(
                "sobol_samples",
                self.sobol_samples.to_string(),
                "must be between 16 and 65536",
            ));
        }
        crate::road::check_band(self.road_band)?;
        Ok(())
    }

    /// The Grade E band as the commands write it (`0.5,80` or `full`).
    pub fn road_band_text(&self) -> String {
        match self.road_band {
            Band::Full => "full".into(),
            Band::Hz { f1_hz, f2_hz } => format!("{f1_hz},{f2_hz}"),
        }
    }
}

/// An excitation as the report names it.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationSummary {
    /// `bump`, `pothole`, `periodic` or `grade_e`.
    pub key: &'static str,
    /// Its title.
    pub title: &'static str,
    /// The head metric.
    pub metric: &'static str,
    /// The command that reproduces it.
    pub command: String,
}

/// A row of Table 3 or 4 against the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    /// The excitation.
    pub excitation: String,
    /// The metric.
    pub metric: String,
    /// The paper's value.
    pub paper: f64,
    /// ride's.
    pub ride: f64,
}

/// `H(jω)` of the default model on 600 log-spaced frequencies from 0.1 to 100 Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct Transmissibility {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// `|H_d|` per DOF.
    pub magnitude: Vec<Vec<f64>>,
    /// `|H_h/H_st|`.
    pub stht: Vec<f64>,
    /// `|H_st/H_cf|`.
    pub seat: Vec<f64>,
}

/// A passage's record: the road and the head, cushion and frame accelerations.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// `bump` or `pothole`.
    pub key: &'static str,
    /// Its title.
    pub title: &'static str,
    /// Time, s.
    pub time_s: Vec<f64>,
    /// Road displacement, m.
    pub road_m: Vec<f64>,
    /// Head, seat cushion and seat frame accelerations, m/s².
    pub h: Vec<f64>,
    /// Seat cushion.
    pub st: Vec<f64>,
    /// Seat frame.
    pub cf: Vec<f64>,
}

/// The class E road in the time domain against the spectral RMS.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeCheck {
    /// Time-domain RMS per DOF, m/s².
    pub time_rms: Vec<f64>,
    /// Spectral RMS per DOF over 0.5–80 Hz, m/s².
    pub spectral_rms: Vec<f64>,
    /// Welch frequencies in 0.5–80 Hz, Hz.
    pub welch_frequency_hz: Vec<f64>,
    /// The head's Welch PSD there.
    pub welch_psd: Vec<f64>,
    /// The head's analytic PSD there.
    pub analytic_psd: Vec<f64>,
    /// Per DOF, the relative standard deviation of the time-domain RMS of a Gaussian record of
    /// this length, `1/(2·√(B_e·T))` with `B_e` the equivalent bandwidth of the analytic PSD over
    /// 0.5–80 Hz ([`crate::metrics::equivalent_bandwidth_hz`]); the deterministic amplitudes of
    /// the simulated road scatter less, so ±2σ is a conservative band.
    pub relative_sigma: Vec<f64>,
}

/// Everything the report shows.
#[derive(Debug, Clone)]
pub struct PaperResults {
    /// The settings.
    pub config: PaperConfig,
    /// The model's name.
    pub model: String,
    /// Its DOFs.
    pub dofs: Vec<String>,
    /// Its DOFs as legends name them: `h (head and neck)`.
    pub dof_labels: Vec<String>,
    /// The four excitations.
    pub excitations: Vec<ExcitationSummary>,
    /// Every metric of each excitation on the default model.
    pub defaults: Vec<BTreeMap<String, f64>>,
    /// Table 3.
    pub table3: Vec<TableRow>,
    /// Table 4.
    pub table4: Vec<TableRow>,
    /// The twelve sweeps of each excitation.
    pub sweeps: sweeps::Sweeps,
    /// Table 6.
    pub table6: Vec<sweeps::SweptRow>,
    /// Table 7.
    pub table7: Vec<sweeps::SweptRow>,
    /// The transmissibility curves.
    pub transmissibility: Transmissibility,
    /// The bump and pothole records.
    pub time_series: Vec<TimeSeries>,
    /// The Eq. (4) erratum.
    pub erratum: Option<erratum::Erratum>,
    /// The sine frequencies.
    pub sine: sine::SineSearch,
    /// The ramp dependence.
    pub ramps: Vec<investigations::RampRow>,
    /// The damping increment.
    pub increments: Vec<investigations::IncrementRow>,
    /// The masses outside Table 5.
    pub outside: Vec<investigations::OutsideMass>,
    /// Grade E.
    pub grade_e: investigations::GradeE,
    /// The class E road in the time domain.
    pub crosscheck: TimeCheck,
    /// The reachable (SEAT, STHT) region.
    pub region: region::SeatSthtRegion,
    /// The elasticities.
    pub elasticities: Vec<beyond::ElasticityRow>,
    /// The Sobol indices.
    pub sobol: beyond::SobolResult,
    /// The ISO 2631-1 evaluation.
    pub iso: Vec<beyond::IsoRow>,
    /// The design triangle and the driver's driving-point functions.
    pub design: design::DesignSection,
    /// The example recording against the model.
    pub recording: recording::RecordingCheck,
    /// The head's maximum of the bump and the pothole at the samples and between them.
    pub peaks: Vec<PeakRow>,
    /// Identifiability of the driver from its apparent mass and the optimal seat.
    pub identify: identify::IdentifySection,
    /// The quarter-car driver against the half-car driver.
    pub vehicle: vehicle::VehicleSection,
}

/// Table 3's `max_h` of one obstacle read at the samples (the paper's definition at its rate) and
/// the exact maximum of the held-road solution between them ([`ride_time::exact_peaks`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakRow {
    /// `bump` or `pothole`.
    pub excitation: &'static str,
    /// The largest head acceleration at the samples, m/s².
    pub sampled_m_s2: f64,
    /// The largest head acceleration between them, m/s².
    pub exact_m_s2: f64,
    /// When it occurs, s.
    pub time_s: f64,
    /// The sampling rate, Hz.
    pub fs_hz: f64,
}

/// [`PeakRow`]s of the bump and the pothole (`ride simulate --excitation KIND --peaks exact`).
fn peaks(model: &Model, config: &PaperConfig) -> Result<Vec<PeakRow>> {
    ["bump", "pothole"]
        .into_iter()
        .map(|key| {
            let c = excitations::obstacle(key, config.ramp_m, config.obstacle_duration_s);
            let report = crate::simulate::Simulation::new(model, &c)?
                .with_exact_peaks(true)
                .run(&mut ())?;
            let exact = report
                .peaks_between_samples
                .as_ref()
                .ok_or_else(|| AnalysisError::failed("exact peaks asked for"))?;
            let h = |p: &crate::metrics::PerDof<f64>| *p.get("h").expect("checked: the head");
            Ok(PeakRow {
                excitation: key,
                sampled_m_s2: h(&report.max_acceleration_m_s2),
                exact_m_s2: h(&exact.max_acceleration_m_s2),
                time_s: h(&exact.time_of_max_s),
                fs_hz: report.fs_hz,
            })
        })
        .collect()
}

impl PaperResults {
    /// The index of excitation `key`.
    pub fn lookup(&self, key: &str) -> usize {
        self.excitations
            .iter()
            .position(|e| e.key == key)
            .expect("known excitation")
    }

    /// Metric `m` of excitation `key` on the default model.
    pub fn default(&self, key: &str, m: &str) -> f64 {
        self.defaults[self.lookup(key)][m]
    }
}

fn failed(e: impl std::fmt::Display) -> AnalysisError {
    AnalysisError::failed(e.to_string())
}

/// Runs the whole study on `model`, telling `say` what it is doing.
pub fn run(model: &Model, config: &PaperConfig, say: &dyn Fn(&str)) -> Result<PaperResults> {
    for need in ["h", "st", "cf"] {
        if model.dof_index(need).is_none() {
            return Err(AnalysisError::invalid(
                "model_spec",
                model.name(),
                "ride paper needs the seed paper's DOFs h, st and cf",
            ));
        }
    }
    config.validate()?;
    let data = data::PaperData::load();
    let excitations = excitations::excitations(config)?;
    say("default model");
    let defaults: Vec<BTreeMap<String, f64>> = excitations
        .iter()
        .map(|e| e.eval(model).map_err(|m| failed(format!("{}: {m}", e.key))))
        .collect::<Result<_>>()?;
    let position = |key: &str| {
        excitations
            .iter()
            .position(|e| e.key == key)
            .expect("known excitation")
    };
    let rows = |t: &data::PaperTable| -> Vec<TableRow> {
        t.0.iter()
            .map(|r| TableRow {
                excitation: r.excitation.clone(),
                metric: r.metric.clone(),
                paper: r.value,
                ride: defaults[position(&r.excitation)][&r.metric],
            })
            .collect()
    };
    let (table3, table4) = (rows(&data.table3), rows(&data.table4));
    say("the 12 one-at-a-time sweeps for each excitation");
    let sweeps = sweeps::Sweeps::run(model, &excitations)?;
    let (table6, table7) = sweeps::tables_6_7(&data, &sweeps);
    say("plots");
    let transmissibility = transmissibility(model)?;
    let time_series = time_series(model, &excitations)?;
    say("investigations of the paper's numbers");
    // The paper's random road (class E geometric mean, w = 2, 80 km/h) and one plan for every
    // spectral evaluation of the default model below.
    let road_e = investigations::class_e_at_80();
    let mut plan_e = SpectralPlan::new(model).map_err(failed)?;
    let erratum = erratum::eq4_erratum(model, &road_e);
    let sine = sine::sine_roots(
        model,
        data::SINE_AMPLITUDE_M,
        data.table3.get("periodic", "rms_h").expect("Table 3"),
        (0.2, 30.0, 3000),
    )?;
    let ramps = investigations::ramp_dependence(model, config.obstacle_duration_s)?;
    let increments =
        investigations::damping_increment(model, &excitations[position("periodic")], &sweeps)?;
    let outside = investigations::masses_outside(model);
    let grade_e = investigations::GradeE::new(
        defaults[position("grade_e")]["rms_h"],
        data.table3.get("grade_e", "rms_h").expect("Table 3"),
    );
    say("time-domain cross-check of the class E road");
    let crosscheck = time_check(model, config, &mut plan_e, &road_e)?;
    let region = region::SeatSthtRegion::of(model)?;
    say("elasticities, Sobol indices, ISO 2631-1");
    let elasticities = beyond::elasticities(model, &road_e)?;
    let sobol = beyond::sobol(model, &road_e, config)?;
    let iso = beyond::iso2631(model, &mut plan_e, &road_e, config)?;
    let peaks = peaks(model, config)?;
    say("the example recording against the model");
    let recording = recording::cross_validation(model, &mut plan_e, &road_e)?;
    say("the design triangle, the driver's identifiability and the optimal seat");
    let (design, identify) = rayon::join(|| design::compute(model), || identify::compute(model));
    let (design, identify) = (design?, identify?);
    say("the quarter-car driver against the half-car driver");
    let vehicle = vehicle::compute(model)?;
    Ok(PaperResults {
        config: config.clone(),
        model: model.name().to_string(),
        dofs: model.dof_names().iter().map(|d| d.to_string()).collect(),
        dof_labels: model
            .dofs()
            .iter()
            .map(|d| crate::frf::dof_label(&d.name, &d.description))
            .collect(),
        excitations: excitations
            .iter()
            .map(|e| ExcitationSummary {
                key: e.key,
                title: e.title,
                metric: e.metric,
                command: e.command.clone(),
            })
            .collect(),
        defaults,
        table3,
        table4,
        sweeps,
        table6,
        table7,
        transmissibility,
        time_series,
        erratum,
        sine,
        ramps,
        increments,
        outside,
        grade_e,
        crosscheck,
        region,
        elasticities,
        sobol,
        iso,
        peaks,
        design,
        recording,
        identify,
        vehicle,
    })
}

/// Computes the study and renders it: the report directory's files, in order.
pub fn report(
    model: &Model,
    config: &PaperConfig,
    say: &dyn Fn(&str),
) -> Result<Vec<(String, String)>> {
    let results = run(model, config, say)?;
    say("report");
    Ok(render::files(&results))
}

/// The transmissibility of every DOF, STHT and SEAT on 0.1–100 Hz.
fn transmissibility(model: &Model) -> Result<Transmissibility> {
    let grid = FrequencyGrid::log(0.1, 100.0, 600);
    let frf = FrequencyResponse::compute(model, &grid, Method::Direct).map_err(failed)?;
    let (h, st, cf) = (
        model.dof_index("h").expect("checked"),
        model.dof_index("st").expect("checked"),
        model.dof_index("cf").expect("checked"),
    );
    Ok(Transmissibility {
        magnitude: (0..model.len()).map(|d| frf.magnitude(d)).collect(),
        stht: frf.ratio_magnitude(h, st),
        seat: frf.ratio_magnitude(st, cf),
        frequency_hz: grid.0,
    })
}

/// The bump and pothole records of the default model.
fn time_series(
    model: &Model,
    excitations: &[excitations::PaperExcitation],
) -> Result<Vec<TimeSeries>> {
    let (h, st, cf) = (
        model.dof_index("h").expect("checked"),
        model.dof_index("st").expect("checked"),
        model.dof_index("cf").expect("checked"),
    );
    let mut out = Vec::new();
    for key in ["bump", "pothole"] {
        let e = excitations.iter().find(|e| e.key == key).expect("known");
        if let crate::study::Prepared::Simulate(r) = &e.prepared {
            let (road_m, mut acc) = r.series(model)?;
            let time_s: Vec<f64> = (0..road_m.len()).map(|k| k as f64 / r.fs_hz()).collect();
            out.push(TimeSeries {
                key,
                title: e.title,
                time_s,
                road_m,
                cf: std::mem::take(&mut acc[cf]),
                st: std::mem::take(&mut acc[st]),
                h: std::mem::take(&mut acc[h]),
            });
        }
    }
    Ok(out)
}

/// The oversampling of the report's time-domain cross-check (its class E record is simulated at
/// this many times 200 Hz and measured every this-many-th sample).
pub const CROSSCHECK_OVERSAMPLE: usize = 4;

/// The class E road simulated for `config.crosscheck_duration_s` (seed 1, after a 20 s settle)
/// against the spectral RMS over 0.5–80 Hz, and the head's Welch PSD against the analytic one.
///
/// The simulation runs at [`CROSSCHECK_OVERSAMPLE`] × 200 Hz: at 200 Hz the FOH hold alone
/// lowers the RMS of u by 1.25 % (of s by 1.0 %), a bias ∝ 1/fs² that `ride crosscheck` predicts
/// from the poles (measured −1.249 %, −0.317 %, −0.080 %, −0.020 % at 200, 400, 800, 1600 Hz,
/// the same for every seed and record length), outside the ±2σ band of the record's scatter.
fn time_check(
    model: &Model,
    config: &PaperConfig,
    plan: &mut SpectralPlan,
    road: &ride_iso::TemporalRoadPsd,
) -> Result<TimeCheck> {
    let h = model.dof_index("h").expect("checked");
    let xc = SimulateRequest::new(&SimulateConfig {
        speed_kmh: Some(data::ROAD_SPEED_KMH),
        duration_s: Some(config.crosscheck_duration_s),
        settle_s: 20.0,
        oversample: crate::sampling::Oversample::Factor(CROSSCHECK_OVERSAMPLE),
        ..SimulateConfig::new(ExcitationConfig::Road {
            road: excitations::grade_e(config).road,
            band: Band::DEFAULT,
            seed: 1,
            amplitudes: ride_time::Amplitudes::Deterministic,
        })
    })?;
    let (summary, _) = xc.summaries(model)?;
    // The cross-check's band is ISO 2631-1's 0.5-80 Hz, whatever the Grade E band says.
    let spectral_rms = plan
        .evaluate(road, &SpectralOptions::default())
        .map_err(failed)?
        .rms_m_s2;
    let (_, xacc) = xc.series(model)?;
    let skip = (20.0 * xc.fs_hz()) as usize;
    let welch =
        ride_time::welch(&xacc[h][skip.min(xacc[h].len())..], xc.fs_hz(), 2048).map_err(failed)?;
    let (mut wf, mut wp, mut ap) = (Vec::new(), Vec::new(), Vec::new());
    let mut psd = vec![0.0; model.len()];
    for (f, p) in welch.frequency_hz.iter().zip(&welch.density) {
        if *f >= 0.5 && *f <= 80.0 {
            plan.acceleration_psd(road, *f, &mut psd);
            wf.push(*f);
            wp.push(*p);
            ap.push(psd[h]);
        }
    }
    // The scatter of an RMS over the record: the equivalent bandwidth of each DOF's PSD.
    let grid = FrequencyGrid::log(0.5, 80.0, 4000);
    let mut table = vec![Vec::with_capacity(grid.0.len()); model.len()];
    for f in &grid.0 {
        plan.acceleration_psd(road, *f, &mut psd);
        for (d, p) in psd.iter().enumerate() {
            table[d].push(*p);
        }
    }
    let relative_sigma = table
        .iter()
        .map(|s| {
            crate::metrics::equivalent_bandwidth_hz(&grid.0, s).map_or(f64::NAN, |b| {
                crate::metrics::rms_relative_sigma(b, config.crosscheck_duration_s)
            })
        })
        .collect();
    Ok(TimeCheck {
        relative_sigma,
        time_rms: summary.rms_m_s2,
        spectral_rms,
        welch_frequency_hz: wf,
        welch_psd: wp,
        analytic_psd: ap,
    })
}
