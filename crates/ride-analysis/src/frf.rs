//! `frf`: `H(jω)` of every DOF (magnitude and phase), the seat-to-head curve `|H_h/H_st|` and the
//! seat curve `|H_st/H_cf|` on a frequency grid, computed and handed out a block at a time so that
//! 10⁷ frequencies need no more memory than ten; and the transmissibility plot.
use num_complex::Complex64 as C64;
use ride_freq::response::phase_deg;
use ride_freq::{FreqError, FrequencyGrid, Method, ResponsePlan};
use ride_iso::{Weighting, WeightingCurve};
use ride_model::Model;
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::metrics::ensure_finite;
use crate::number::{show, RowBlocks};
use crate::plot::{Axis, Figure, Panel, Series};
use crate::road::MAX_FREQUENCY_HZ;

/// Most frequencies one request may ask for (the rows are streamed: memory does not grow with it).
pub const MAX_POINTS: usize = 10_000_000;

/// Lowest frequency of a log grid, Hz: `fmax/fmin` stays finite.
pub const MIN_LOG_FREQUENCY_HZ: f64 = 1e-6;

/// Frequencies computed and handed out together.
const BLOCK: usize = 4096;

/// Frequencies of a block of [`Frf`]'s rows ([`RowBlocks`]): a thread's buffers stay small
/// (≈ 0.6 MB for 8 DOFs), and the last block, which one thread computes alone, short.
const ROW_BLOCK: usize = 1024;

/// Grid spacing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// `f_i = fmin·(fmax/fmin)^(i/(N−1))`.
    #[default]
    Log,
    /// `f_i = fmin + i·(fmax − fmin)/(N−1)`.
    Linear,
}

/// A frequency grid as asked: a range with a count and a spacing, or an explicit list (Hz).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum GridSpec {
    /// An explicit list, Hz.
    List {
        /// The frequencies, Hz.
        frequencies_hz: Vec<f64>,
    },
    /// A range.
    Range {
        /// Lowest frequency, Hz.
        fmin_hz: f64,
        /// Highest frequency, Hz.
        fmax_hz: f64,
        /// Number of frequencies, both ends included.
        points: usize,
        /// Spacing.
        #[serde(default)]
        spacing: Spacing,
    },
}

impl Default for GridSpec {
    fn default() -> Self {
        GridSpec::Range {
            fmin_hz: 0.1,
            fmax_hz: 100.0,
            points: 1000,
            spacing: Spacing::Log,
        }
    }
}

/// A validated frequency grid, generated point by point (a 10⁷-point grid is never stored).
#[derive(Debug, Clone, PartialEq)]
pub enum Grid {
    /// An explicit list.
    List(Vec<f64>),
    /// [`FrequencyGrid::log_point`].
    Log {
        /// Lowest frequency, Hz.
        fmin: f64,
        /// Highest frequency, Hz.
        fmax: f64,
        /// Points.
        points: usize,
    },
    /// [`FrequencyGrid::linear_point`].
    Linear {
        /// Lowest frequency, Hz.
        fmin: f64,
        /// Highest frequency, Hz.
        fmax: f64,
        /// Points.
        points: usize,
    },
}

impl Grid {
    /// Number of frequencies.
    pub fn len(&self) -> usize {
        match self {
            Grid::List(v) => v.len(),
            Grid::Log { points, .. } | Grid::Linear { points, .. } => *points,
        }
    }

    /// True for an empty list.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Frequency `i`, Hz.
    pub fn at(&self, i: usize) -> f64 {
        match *self {
            Grid::List(ref v) => v[i],
            Grid::Log { fmin, fmax, points } => FrequencyGrid::log_point(fmin, fmax, points, i),
            Grid::Linear { fmin, fmax, points } => {
                FrequencyGrid::linear_point(fmin, fmax, points, i)
            }
        }
    }

    /// True when every frequency is > 0 and the grid is logarithmic (or a list): log x axis.
    pub fn log_axis(&self) -> bool {
        match self {
            Grid::List(v) => v.iter().all(|f| *f > 0.0),
            Grid::Log { .. } => true,
            Grid::Linear { .. } => false,
        }
    }
}

impl GridSpec {
    /// Validates the grid.
    pub fn grid(&self) -> Result<Grid> {
        let max = MAX_FREQUENCY_HZ;
        match self {
            GridSpec::List { frequencies_hz: f } => {
                let list = || f.iter().map(|v| show(*v)).collect::<Vec<_>>().join(",");
                if let Some(bad) = f.iter().find(|v| !(**v >= 0.0 && **v <= max)) {
                    return Err(AnalysisError::invalid(
                        "frequencies",
                        list(),
                        format!(
                            "{} is out of range; frequencies must be from 0 to {max} Hz",
                            show(*bad)
                        ),
                    ));
                }
                if f.len() > MAX_POINTS {
                    return Err(AnalysisError::missing(
                        "frequencies",
                        format!("{} values; at most {MAX_POINTS}", f.len()),
                    ));
                }
                Ok(Grid::List(f.clone()))
            }
            &GridSpec::Range {
                fmin_hz: fmin,
                fmax_hz: fmax,
                points,
                spacing,
            } => {
                if !(2..=MAX_POINTS).contains(&points) {
                    return Err(AnalysisError::invalid(
                        "points",
                        points.to_string(),
                        format!("must be between 2 and {MAX_POINTS}"),
                    ));
                }
                let lower_ok = match spacing {
                    Spacing::Log => fmin >= MIN_LOG_FREQUENCY_HZ,
                    Spacing::Linear => fmin >= 0.0,
                };
                if !fmin.is_finite() || !lower_ok || fmin >= max {
                    return Err(AnalysisError::invalid(
                        "fmin",
                        show(fmin),
                        format!(
                            "must be a finite number from {} Hz and below {max} Hz",
                            if spacing == Spacing::Log {
                                "1e-6 (log spacing)"
                            } else {
                                "0"
                            }
                        ),
                    ));
                }
                if !fmax.is_finite() || fmax <= fmin || fmax > max {
                    return Err(AnalysisError::conflict(
                        "fmax",
                        show(fmax),
                        format!("must be finite, above fmin and at most {max} Hz"),
                        "fmin",
                        show(fmin),
                    ));
                }
                Ok(match spacing {
                    Spacing::Log => Grid::Log { fmin, fmax, points },
                    Spacing::Linear => Grid::Linear { fmin, fmax, points },
                })
            }
        }
    }
}

/// How `H(jω)` is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrfMethod {
    /// Direct solve of the dynamic stiffness per frequency (chain recursion or dense LU).
    #[default]
    Direct,
    /// Modal pole–residue sum.
    Modal,
}

/// What `ride frf` computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FrfConfig {
    /// The frequencies.
    #[serde(default)]
    pub grid: GridSpec,
    /// ISO 2631-1 weighting applied to every DOF's transmissibility (`W·H`).
    #[serde(with = "crate::road::weighting_serde", default)]
    pub weighting: Option<WeightingCurve>,
    /// How `H` is computed.
    #[serde(default)]
    pub method: FrfMethod,
    /// Phases unwrapped along the grid (each within 180° of the one before it) instead of wrapped
    /// into (−180°, 180°]; the CSV's phase columns are then `<dof>_phase_unwrapped_deg`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unwrap_phase: bool,
    /// Responses besides the transmissibilities ([`crate::responses`]), per metre of road
    /// displacement; the weighting applies to acceleration responses only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub responses: Vec<String>,
    /// Vehicle speed, km/h: required by a model with several road contacts (the single-track
    /// transmissibility `Σ_i H_i·e^{jωx_i/v}` with the wheelbase delays), refused otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_kmh: Option<f64>,
    /// With several contacts: also each contact's own transmissibility `H_{d,i}` (no delay).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub per_input: bool,
}

/// The multi-input part of an [`FrfPlan`]: the plan and the speed.
#[derive(Debug, Clone)]
struct InputsFrf {
    plan: ride_freq::InputsPlan,
    speed_m_s: f64,
    scratch: ride_freq::inputs::InputsScratch,
}

impl InputsFrf {
    /// The single-track transmissibility of every DOF at `fs` into `hb`.
    fn evaluate(&mut self, model_name: &str, fs: &[f64], hb: &mut [C64]) -> Result<()> {
        let n = self.plan.dofs();
        for (&f, hi) in fs.iter().zip(hb.chunks_exact_mut(n)) {
            let omega = 2.0 * std::f64::consts::PI * f;
            let w = self.plan.single_track_weights(omega, self.speed_m_s);
            if !self.plan.solve(omega, &w, hi, &mut self.scratch) {
                return Err(singular(f, model_name));
            }
        }
        Ok(())
    }
}

fn singular(frequency_hz: f64, model_name: &str) -> AnalysisError {
    AnalysisError::missing(
        "grid",
        format!(
            "{frequency_hz} Hz is a natural frequency of the undamped model {model_name}: H \
             is infinite there; leave it out of the grid or add damping"
        ),
    )
}

/// `H(jω)` of a model planned once (solver set up or modal form factored), evaluated on any
/// frequencies as complex values, weighted by an ISO 2631-1 curve when asked; the STHT and SEAT
/// curves from those values. [`Frf`] streams `ride frf`'s rows through it; the Python package
/// fills numpy arrays with it. A clone is a plan of its own (a thread's).
#[derive(Clone)]
pub struct FrfPlan {
    plan: ResponsePlan,
    /// The model and method, for the plans of the worker threads of [`FrfPlan::evaluate_parallel`].
    model: Model,
    method: Method,
    weighting: Option<Weighting>,
    dofs: usize,
    stht: Option<(usize, usize)>,
    seat: Option<(usize, usize)>,
    model_name: String,
    inputs: Option<Box<InputsFrf>>,
}

/// Fewest frequencies [`FrfPlan::evaluate_parallel`] shares between threads.
pub const PARALLEL_MIN_POINTS: usize = 4 * BLOCK;

impl FrfPlan {
    /// Plans the response of `model` by `method`, weighted by `weighting`.
    pub fn new(
        model: &Model,
        weighting: Option<WeightingCurve>,
        method: FrfMethod,
    ) -> Result<Self> {
        FrfPlan::at_speed(model, weighting, method, None)
    }

    /// [`FrfPlan::new`] with the speed that a model with several road contacts needs (`None`
    /// refuses such a model; a speed is refused for a model with one contact).
    pub fn at_speed(
        model: &Model,
        weighting: Option<WeightingCurve>,
        method: FrfMethod,
        speed_kmh: Option<f64>,
    ) -> Result<Self> {
        let inputs = match speed_kmh {
            None if model.contacts().len() > 1 => {
                return Err(AnalysisError::missing(
                    "speed_kmh",
                    format!(
                        "model {} has {} road contacts: its transmissibility depends on the \
                         speed (the wheelbase delays); give it",
                        crate::sanitize(model.name()),
                        model.contacts().len()
                    ),
                ))
            }
            None => None,
            Some(v) if model.contacts().len() < 2 => {
                return Err(AnalysisError::invalid(
                    "speed_kmh",
                    show(v),
                    "is for a model with several road contacts (the wheelbase delays); this \
                     model has one",
                ))
            }
            Some(v) => {
                if method == FrfMethod::Modal {
                    return Err(AnalysisError::invalid(
                        "method",
                        "modal",
                        "the modal sum is of one road input; a model with several contacts takes \
                         method direct",
                    ));
                }
                let speed_m_s = crate::road::speed_m_s(v)?;
                let plan = ride_freq::InputsPlan::new(model, &[])
                    .map_err(|e| AnalysisError::freq(model.name(), e))?;
                let scratch = plan.scratch();
                Some(Box::new(InputsFrf {
                    plan,
                    speed_m_s,
                    scratch,
                }))
            }
        };
        let method = match method {
            FrfMethod::Direct => Method::Direct,
            FrfMethod::Modal => Method::Modal,
        };
        let plan = ResponsePlan::new(model, method).map_err(|e| {
            AnalysisError::invalid(
                "method",
                if method == Method::Modal {
                    "modal"
                } else {
                    "direct"
                },
                format!(
                    "model {}: {e}; --method direct evaluates it off its natural frequencies",
                    model.name()
                ),
            )
        })?;
        let roles = model.roles();
        Ok(FrfPlan {
            plan,
            model: model.clone(),
            method,
            weighting: weighting.map(Weighting::new),
            dofs: model.len(),
            stht: roles.head.zip(roles.seat_surface),
            seat: roles.seat_surface.zip(roles.seat_base),
            model_name: model.name().to_string(),
            inputs,
        })
    }

    /// Number of DOFs (the row length of `h` in [`FrfPlan::evaluate`]).
    pub fn dofs(&self) -> usize {
        self.dofs
    }

    /// The (head, seat surface) DOFs of the STHT curve `|H_h/H_st|`, when the model has them.
    pub fn stht_dofs(&self) -> Option<(usize, usize)> {
        self.stht
    }

    /// The (seat surface, seat base) DOFs of the SEAT curve `|H_st/H_cf|`, when the model has them.
    pub fn seat_dofs(&self) -> Option<(usize, usize)> {
        self.seat
    }

    /// `H` (weighted: `W·H`) at `frequencies_hz` into `h` (frequency-major, `frequencies × dofs`).
    /// The frequencies are those of a validated grid ([`GridSpec::grid`], [`check_frequencies`]).
    /// A natural frequency of an undamped model is refused, as is a non-finite value.
    ///
    /// # Panics
    /// If `h` is not `frequencies × dofs` long.
    pub fn evaluate(&mut self, frequencies_hz: &[f64], h: &mut [C64]) -> Result<()> {
        if let Some(inputs) = &mut self.inputs {
            inputs.evaluate(&self.model_name, frequencies_hz, h)?;
            if let Some(w) = &self.weighting {
                for (&f, hi) in frequencies_hz.iter().zip(h.chunks_exact_mut(self.dofs)) {
                    let g = w.response(f);
                    hi.iter_mut().for_each(|v| *v *= g);
                }
            }
            return Ok(());
        }
        for (fs, hb) in frequencies_hz
            .chunks(BLOCK)
            .zip(h.chunks_mut(BLOCK * self.dofs))
        {
            block(
                &mut self.plan,
                self.weighting.as_ref(),
                &self.model_name,
                (fs, self.dofs),
                hb,
            )?;
        }
        Ok(())
    }

    /// [`FrfPlan::evaluate`] with the blocks of frequencies shared between rayon's threads when
    /// there are at least [`PARALLEL_MIN_POINTS`] of them and the method is direct (a worker's
    /// plan costs microseconds; a modal one an eigen-decomposition): the same numbers, since each
    /// frequency is computed alone and the blocks are the same; an error names the lowest
    /// frequency that fails, as the serial form does.
    ///
    /// # Panics
    /// If `h` is not `frequencies × dofs` long.
    pub fn evaluate_parallel(&mut self, frequencies_hz: &[f64], h: &mut [C64]) -> Result<()> {
        use rayon::prelude::*;
        if frequencies_hz.len() < PARALLEL_MIN_POINTS
            || self.method != Method::Direct
            || self.inputs.is_some()
        {
            return self.evaluate(frequencies_hz, h);
        }
        assert_eq!(h.len(), frequencies_hz.len() * self.dofs);
        let (model, method, weighting, dofs) =
            (&self.model, self.method, self.weighting.as_ref(), self.dofs);
        let name = self.model_name.as_str();
        let results: Vec<Result<()>> = frequencies_hz
            .par_chunks(BLOCK)
            .zip(h.par_chunks_mut(BLOCK * self.dofs))
            .map_init(
                || ResponsePlan::new(model, method),
                |plan, (fs, hb)| match plan {
                    Ok(plan) => block(plan, weighting, name, (fs, dofs), hb),
                    Err(e) => Err(AnalysisError::Freq(e.clone())),
                },
            )
            .collect();
        results.into_iter().collect()
    }
}

/// `|H_a/H_b|` of every row of `h` (frequency-major, `dofs` values a row, as
/// [`FrfPlan::evaluate`] fills it) into `out`, for the DOFs `(a, b)` of [`FrfPlan::stht_dofs`] or
/// [`FrfPlan::seat_dofs`]: the STHT and SEAT curves (ratios of weighted values equal those of the
/// unweighted ones).
///
/// # Panics
/// If `out` does not have one entry per row of `h`, or `a` or `b` is not below `dofs`.
pub fn ratio_curve(h: &[C64], dofs: usize, (a, b): (usize, usize), out: &mut [f64]) {
    assert_eq!(h.len(), out.len() * dofs);
    for (o, hi) in out.iter_mut().zip(h.chunks_exact(dofs)) {
        *o = hi[a].norm() / hi[b].norm();
    }
}

/// One block of [`FrfPlan::evaluate`].
fn block(
    plan: &mut ResponsePlan,
    weighting: Option<&Weighting>,
    model_name: &str,
    (fs, dofs): (&[f64], usize),
    hb: &mut [C64],
) -> Result<()> {
    plan.evaluate(fs, hb).map_err(|e| match e {
        FreqError::Singular { frequency_hz } => singular(frequency_hz, model_name),
        e => AnalysisError::Freq(e),
    })?;
    if let Some(w) = weighting {
        for (&f, hi) in fs.iter().zip(hb.chunks_exact_mut(dofs)) {
            let g = w.response(f);
            hi.iter_mut().for_each(|v| *v *= g);
        }
    }
    Ok(())
}

/// Each contact's own transmissibility `H_{d,i}` at `f` (contact-major), weighted, appended to
/// `row` as magnitude and phase.
fn per_input_columns(
    plan: &ride_freq::InputsPlan,
    weighting: Option<&Weighting>,
    f: f64,
    model_name: &str,
    row: &mut Vec<f64>,
) -> Result<()> {
    let omega = 2.0 * std::f64::consts::PI * f;
    let weights = plan.contact_weights();
    let mut h = vec![C64::new(0.0, 0.0); weights.len() * plan.dofs()];
    if !plan.solve(omega, &weights, &mut h, &mut plan.scratch()) {
        return Err(singular(f, model_name));
    }
    let g = weighting.map_or(C64::new(1.0, 0.0), |w| w.response(f));
    for v in &h {
        let v = v * g;
        let (m, p) = (v.norm(), phase_deg(v));
        ensure_finite("ride frf", [m, p])?;
        row.push(m);
        row.push(p);
    }
    Ok(())
}

/// Checks an explicit list of frequencies given as an array (Hz): at most [`MAX_POINTS`], each
/// from 0 to [`MAX_FREQUENCY_HZ`]; the first offending one is named by its index.
pub fn check_frequencies(frequencies_hz: &[f64]) -> Result<()> {
    let max = MAX_FREQUENCY_HZ;
    if frequencies_hz.len() > MAX_POINTS {
        return Err(AnalysisError::missing(
            "frequencies",
            format!("{} values; at most {MAX_POINTS}", frequencies_hz.len()),
        ));
    }
    match frequencies_hz
        .iter()
        .position(|v| !(*v >= 0.0 && *v <= max))
    {
        Some(i) => Err(AnalysisError::invalid(
            "frequencies",
            format!("[{i}] = {}", show(frequencies_hz[i])),
            format!("out of range; frequencies must be from 0 to {max} Hz"),
        )),
        None => Ok(()),
    }
}

/// A planned frequency response: the rows of `ride frf`'s CSV, a block at a time.
pub struct Frf {
    grid: Grid,
    plan: FrfPlan,
    names: Vec<String>,
    descriptions: Vec<String>,
    unwrap_phase: bool,
    /// The responses' kernels.
    channels: Vec<ride_freq::Channel>,
    /// With responses and a weighting: the plan is unweighted (the responses need `H`) and the
    /// weighting is applied here to the DOF columns and the acceleration responses.
    weighting: Option<Weighting>,
    /// With `per_input`: the plan of each contact's own transmissibility (and its weighting).
    per_input: Option<(ride_freq::InputsPlan, Option<Weighting>)>,
}

impl Frf {
    /// Plans the response of `model` as `config` asks.
    pub fn new(model: &Model, config: &FrfConfig) -> Result<Self> {
        let grid = config.grid.grid()?;
        let rs = crate::responses::resolve(model, &config.responses)?;
        let own = !rs.is_empty() && config.weighting.is_some();
        let plan = FrfPlan::at_speed(
            model,
            if own { None } else { config.weighting },
            config.method,
            config.speed_kmh,
        )?;
        if plan.inputs.is_some() {
            // A response with a road term needs each contact's delayed road, which the channels
            // of one input do not have.
            if let Some(r) = rs.iter().find(|r| {
                r.coefficients(model)
                    .inputs
                    .iter()
                    .flatten()
                    .any(|c| *c != 0.0)
            }) {
                return Err(AnalysisError::invalid(
                    "responses",
                    r.label(),
                    "names the road; with several road contacts frf takes responses of DOFs only",
                ));
            }
        }
        let per_input = match (config.per_input, &plan.inputs) {
            (false, _) => None,
            (true, Some(i)) => Some((i.plan.clone(), config.weighting.map(Weighting::new))),
            (true, None) => {
                return Err(AnalysisError::invalid(
                    "per_input",
                    "true",
                    "is for a model with several road contacts (with speed_kmh)",
                ))
            }
        };
        Ok(Frf {
            grid,
            per_input,
            plan,
            names: model.dof_names().iter().map(|n| n.to_string()).collect(),
            descriptions: model.dofs().iter().map(|d| d.description.clone()).collect(),
            unwrap_phase: config.unwrap_phase,
            channels: ride_freq::Channel::all(model, &rs),
            weighting: if own {
                config.weighting.map(Weighting::new)
            } else {
                None
            },
        })
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The column names: `frequency_hz`, `<dof>_mag,<dof>_phase_deg` per DOF, then `stht_mag` and
    /// `seat_mag` when the model has those roles, then `<label>_mag,<label>_phase_deg` of every
    /// response (per metre of road displacement: m/m, N/m, (m/s)/m, (m/s²)/m); with
    /// [`FrfConfig::unwrap_phase`] every phase column is `…_phase_unwrapped_deg`.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["frequency_hz".to_string()];
        let phase = if self.unwrap_phase {
            "phase_unwrapped_deg"
        } else {
            "phase_deg"
        };
        for n in &self.names {
            h.push(format!("{n}_mag"));
            h.push(format!("{n}_{phase}"));
        }
        if self.plan.stht.is_some() {
            h.push("stht_mag".into());
        }
        if self.plan.seat.is_some() {
            h.push("seat_mag".into());
        }
        for c in &self.channels {
            h.push(format!("{}_mag", c.label()));
            h.push(format!("{}_{phase}", c.label()));
        }
        if let Some((p, _)) = &self.per_input {
            for i in 0..p.contacts() {
                for n in &self.names {
                    h.push(format!("{n}_in{}_mag", i + 1));
                    h.push(format!("{n}_in{}_phase_deg", i + 1));
                }
            }
        }
        h
    }

    /// Number of curves of the plot: every DOF, then STHT and SEAT when defined.
    fn curves(&self) -> usize {
        self.plan.dofs
            + usize::from(self.plan.stht.is_some())
            + usize::from(self.plan.seat.is_some())
    }

    /// Numbers a row: the length of [`Frf::header`].
    pub fn width(&self) -> usize {
        1 + 2 * self.plan.dofs
            + usize::from(self.plan.stht.is_some())
            + usize::from(self.plan.seat.is_some())
            + 2 * self.channels.len()
            + self
                .per_input
                .as_ref()
                .map_or(0, |(p, _)| 2 * p.contacts() * self.plan.dofs)
    }

    /// Computes every row in grid order and hands it to `sink` as `[f, |H_1|, ∠H_1, …, stht,
    /// seat]` (the phases unwrapped along the grid with [`FrfConfig::unwrap_phase`]); a
    /// non-finite value stops with an error after the rows before it, as does an error of
    /// `sink`. One thread; [`crate::number::CsvWriter::write_blocks`] writes the same rows on
    /// every core ([`RowBlocks`]).
    pub fn for_each_row<E: From<AnalysisError>>(
        &self,
        mut sink: impl FnMut(&[f64]) -> std::result::Result<(), E>,
    ) -> std::result::Result<(), E> {
        let (mut worker, mut carry, mut rows) = (self.worker(), self.carry(), Vec::new());
        for k in 0..self.blocks() {
            rows.clear();
            let produced = self.block_rows(&mut worker, k, &mut rows);
            self.unwrap_rows(&mut carry, &mut rows);
            for row in rows.chunks_exact(self.width()) {
                sink(row)?;
            }
            produced?;
        }
        Ok(())
    }

    /// The rows of block `k` (frequencies `k·ROW_BLOCK..`, phases wrapped) appended to `rows`; on an
    /// error (a natural frequency of an undamped model, a non-finite value), the rows before it.
    fn block_rows(&self, w: &mut FrfWorker, k: usize, rows: &mut Vec<f64>) -> Result<()> {
        let dofs = self.plan.dofs;
        let (start, end) = (k * ROW_BLOCK, ((k + 1) * ROW_BLOCK).min(self.grid.len()));
        w.freqs.clear();
        w.freqs.extend((start..end).map(|i| self.grid.at(i)));
        let n = w.freqs.len();
        let h = &mut w.values[..n * dofs];
        w.plan.evaluate(&w.freqs, h)?;
        self.weigh_and_respond(&w.freqs, h, &mut w.resp);
        let nr = self.channels.len();
        for (i, &f) in w.freqs.iter().enumerate() {
            let at = rows.len();
            let values = (&h[i * dofs..(i + 1) * dofs], &w.resp[i * nr..(i + 1) * nr]);
            if let Err(e) = self.push_row(f, values, rows) {
                rows.truncate(at);
                return Err(e);
            }
        }
        Ok(())
    }

    /// The responses of a block from the unweighted `h` into `resp` (frequency-major), then the
    /// weighting of `h` and of the acceleration responses (the plan is unweighted when there
    /// are responses and a weighting).
    fn weigh_and_respond(&self, freqs: &[f64], h: &mut [C64], resp: &mut Vec<C64>) {
        let dofs = self.plan.dofs;
        resp.clear();
        for (&f, hi) in freqs.iter().zip(h.chunks_exact_mut(dofs)) {
            let omega = 2.0 * std::f64::consts::PI * f;
            let g = self.weighting.as_ref().map(|w| w.response(f));
            for c in &self.channels {
                let r = c.evaluate(omega, hi);
                resp.push(match g {
                    Some(g) if c.is_weighted() => r * g,
                    _ => r,
                });
            }
            if let Some(g) = g {
                hi.iter_mut().for_each(|v| *v *= g);
            }
        }
    }

    /// One row appended to `rows`: `f`, magnitude and phase of every DOF (`values.0`), STHT and
    /// SEAT (when the model has them: the ratios of the magnitudes just written, as
    /// [`ratio_curve`] computes them), every response (`values.1`), each contact's own
    /// transmissibility.
    fn push_row(&self, f: f64, (h, resp): (&[C64], &[C64]), rows: &mut Vec<f64>) -> Result<()> {
        let magnitude = rows.len() + 1;
        rows.push(f);
        push_polar(h, rows)?;
        let first = rows.len();
        for (a, b) in [self.plan.stht, self.plan.seat].into_iter().flatten() {
            rows.push(rows[magnitude + 2 * a] / rows[magnitude + 2 * b]);
        }
        ensure_finite("ride frf", rows[first..].iter().copied())?;
        push_polar(resp, rows)?;
        if let Some((p, w)) = &self.per_input {
            per_input_columns(p, w.as_ref(), f, &self.plan.model_name, rows)?;
        }
        Ok(())
    }

    /// The phases of `rows` (DOFs and responses) unwrapped along the grid on from `previous`
    /// (each one's last phase, updated), with [`FrfConfig::unwrap_phase`]; blocks in order.
    fn unwrap_rows(&self, previous: &mut [Option<f64>], rows: &mut [f64]) {
        if !self.unwrap_phase {
            return;
        }
        let dofs = self.plan.dofs;
        let responses =
            rows_first_response(dofs, self.plan.stht.is_some(), self.plan.seat.is_some());
        for row in rows.chunks_exact_mut(self.width()) {
            let phases = (0..dofs)
                .map(|d| 2 + 2 * d)
                .chain((0..self.channels.len()).map(|c| responses + 1 + 2 * c));
            for (i, prev) in phases.zip(previous.iter_mut()) {
                let p = unwrap(*prev, row[i]);
                row[i] = p;
                *prev = Some(p);
            }
        }
    }

    /// A collector of the rows for the transmissibility plot (decimated, see [`Decimator`]), drawn
    /// with the default [`PlotOptions`].
    pub fn plot_collector(&self) -> TransmissibilityPlot {
        self.plot_collector_with(PlotOptions::default())
    }

    /// A collector of the rows for the transmissibility plot drawn as `options` say.
    pub fn plot_collector_with(&self, options: PlotOptions) -> TransmissibilityPlot {
        let n = self.grid.len();
        let (lo, hi) = (self.grid.at(0), self.grid.at(n.saturating_sub(1)));
        TransmissibilityPlot {
            curves: (0..self.curves()).map(|_| Decimator::new(n)).collect(),
            phases: match options.kind {
                PlotKind::Bode => (0..self.plan.dofs).map(|_| Decimator::new(n)).collect(),
                PlotKind::Magnitude => Vec::new(),
            },
            dofs: self.plan.dofs,
            stht: self.plan.stht.is_some(),
            seat: self.plan.seat.is_some(),
            labels: self
                .names
                .iter()
                .zip(&self.descriptions)
                .map(|(n, d)| dof_label(n, d))
                .collect(),
            grid: (lo.min(hi), lo.max(hi)),
            log_x: self.grid.log_axis(),
            options,
            unwrapped: self.unwrap_phase,
            title: match self.weighting.as_ref().or(self.plan.weighting.as_ref()) {
                Some(w) => format!(
                    "Transmissibility weighted by {}, model {}",
                    w.curve(),
                    self.plan.model_name
                ),
                None => format!("Transmissibility, model {}", self.plan.model_name),
            },
        }
    }
}

/// One thread's state for the blocks of an [`Frf`]: a plan of its own and a block's buffers.
pub struct FrfWorker {
    plan: FrfPlan,
    freqs: Vec<f64>,
    values: Vec<C64>,
    resp: Vec<C64>,
}

/// The rows of `ride frf`, 1024 frequencies a block; the phase unwrapping is the carry.
impl RowBlocks for Frf {
    type Worker = FrfWorker;
    type Carry = Vec<Option<f64>>;
    type Error = AnalysisError;

    fn width(&self) -> usize {
        Frf::width(self)
    }

    fn blocks(&self) -> usize {
        self.grid.len().div_ceil(ROW_BLOCK)
    }

    fn worker(&self) -> FrfWorker {
        let dofs = self.plan.dofs;
        FrfWorker {
            plan: self.plan.clone(),
            freqs: Vec::with_capacity(ROW_BLOCK),
            values: vec![C64::new(0.0, 0.0); ROW_BLOCK * dofs],
            resp: Vec::with_capacity(ROW_BLOCK * self.channels.len()),
        }
    }

    fn carry(&self) -> Vec<Option<f64>> {
        vec![None; self.plan.dofs + self.channels.len()]
    }

    fn ordered(&self) -> bool {
        self.unwrap_phase
    }

    fn rows(&self, worker: &mut FrfWorker, k: usize, rows: &mut Vec<f64>) -> Result<()> {
        self.block_rows(worker, k, rows)
    }

    fn pass_on(&self, carry: &mut Vec<Option<f64>>, rows: &mut [f64]) {
        self.unwrap_rows(carry, rows)
    }
}

/// Index in a row of the first response's magnitude: after `f`, the DOFs and STHT and SEAT.
fn rows_first_response(dofs: usize, stht: bool, seat: bool) -> usize {
    1 + 2 * dofs + usize::from(stht) + usize::from(seat)
}

/// Magnitude and (wrapped) phase of every value appended to `rows`; a non-finite one refused.
fn push_polar(values: &[C64], rows: &mut Vec<f64>) -> Result<()> {
    for v in values {
        let (m, p) = (v.norm(), phase_deg(*v));
        ensure_finite("ride frf", [m, p])?;
        rows.push(m);
        rows.push(p);
    }
    Ok(())
}

/// `p` (degrees) plus the multiple of 360° that puts it nearest `previous`.
fn unwrap(previous: Option<f64>, p: f64) -> f64 {
    match previous {
        Some(q) => p + 360.0 * ((q - p) / 360.0).round(),
        None => p,
    }
}

/// A DOF as a legend names it: `h (head and neck)`.
pub fn dof_label(name: &str, description: &str) -> String {
    if description.is_empty() {
        name.to_string()
    } else {
        format!("{name} ({description})")
    }
}

/// What the transmissibility plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlotKind {
    /// `|H|` of every DOF, and the SEAT and STHT curves in a panel of their own.
    #[default]
    Magnitude,
    /// A Bode plot: `|H|`, the phase of every DOF, then the SEAT and STHT curves.
    Bode,
}

/// How the transmissibility plot is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlotOptions {
    /// Magnitude or Bode.
    pub kind: PlotKind,
    /// Magnitudes in dB (`20·log10|H|`) on a linear axis instead of a log axis.
    pub db: bool,
}

/// The lowest and highest frequency a transmissibility plot shows by default, Hz: the band of
/// ride comfort (ISO 2631-1's 0.5–80 Hz holds it, the body's resonances lie below 20 Hz).
pub const PLOT_BAND_HZ: (f64, f64) = (0.5, 20.0);

/// Decades a transmissibility plot shows below its peak (80 dB in dB).
pub const PLOT_DECADES: f64 = 4.0;

/// The x range of a transmissibility plot over a grid from `lo` to `hi` Hz: [`PLOT_BAND_HZ`]
/// when the grid covers it, else the grid.
pub fn plot_range(lo: f64, hi: f64) -> (f64, f64) {
    if lo <= PLOT_BAND_HZ.0 && hi >= PLOT_BAND_HZ.1 {
        PLOT_BAND_HZ
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo * 0.9, hi * 1.1 + f64::MIN_POSITIVE)
    }
}

/// A curve of a figure: `(abscissae, ordinates)`.
pub type Curve = (Vec<f64>, Vec<f64>);

/// The curves of a transmissibility figure.
pub struct TransmissibilityCurves {
    /// Legend label of each DOF (`h (head and neck)`).
    pub labels: Vec<String>,
    /// `(frequencies, |H_d|)` per DOF.
    pub magnitude: Vec<Curve>,
    /// `(frequencies, phase of H_d in degrees)` per DOF, for a Bode plot.
    pub phase: Vec<Curve>,
    /// Whether the phases are unwrapped.
    pub unwrapped: bool,
    /// `(frequencies, |H_h/H_st|)`.
    pub stht: Option<Curve>,
    /// `(frequencies, |H_st/H_cf|)`.
    pub seat: Option<Curve>,
}

/// The transmissibility figure: `|H|` of every DOF over [`plot_range`] with at most
/// [`PLOT_DECADES`] below its peak, the phases (Bode), and SEAT and STHT in a panel of their own.
pub fn transmissibility_figure(
    title: &str,
    curves: &TransmissibilityCurves,
    (lo, hi): (f64, f64),
    log_x: bool,
    options: PlotOptions,
) -> Figure {
    let (x0, x1) = plot_range(lo, hi);
    let x_axis = || Axis::new("frequency [Hz]", log_x).limits(x0, x1);
    let db = |v: &[f64]| v.iter().map(|m| 20.0 * m.log10()).collect::<Vec<_>>();
    let peak = |list: &mut dyn Iterator<Item = &Curve>| {
        list.flat_map(|(x, y)| x.iter().zip(y))
            .filter(|(f, _)| **f >= x0 && **f <= x1)
            .map(|(_, m)| *m)
            .filter(|m| m.is_finite() && *m > 0.0)
            .fold(f64::MIN_POSITIVE, f64::max)
    };
    let magnitude_axis = |label: &str, top: f64| {
        if options.db {
            let hi = (20.0 * top.log10() / 10.0).ceil() * 10.0;
            Axis::new(&format!("{label} [dB]"), false).limits(hi - 20.0 * PLOT_DECADES, hi)
        } else {
            Axis::new(&format!("{label} [-]"), true).decades(PLOT_DECADES)
        }
    };
    let shown = |label: &str, (x, y): &Curve| {
        Series::line(label, x, &if options.db { db(y) } else { y.clone() }).markers(false)
    };
    let mut panels = Vec::new();
    let dofs: Vec<Series> = curves
        .labels
        .iter()
        .zip(&curves.magnitude)
        .map(|(l, c)| shown(&format!("|H| {l}"), c))
        .collect();
    panels.push(Panel::new(
        "road to DOF: |H| = |X/Y| (acceleration or displacement)",
        x_axis(),
        magnitude_axis("|H|", peak(&mut curves.magnitude.iter())),
        dofs,
    ));
    if !curves.phase.is_empty() {
        let phases = curves
            .labels
            .iter()
            .zip(&curves.phase)
            .map(|(l, (x, y))| Series::line(&format!("phase {l}"), x, y).markers(false))
            .collect();
        panels.push(Panel::new(
            if curves.unwrapped {
                "phase of H, unwrapped along the grid"
            } else {
                "phase of H, wrapped into (-180, 180]"
            },
            x_axis(),
            Axis::new("phase [deg]", false).degrees(),
            phases,
        ));
    }
    let ratios: Vec<(&str, &Curve)> = [
        (
            "SEAT |H_st/H_cf| (seat cushion / frame)",
            curves.seat.as_ref(),
        ),
        (
            "STHT |H_h/H_st| (head / seat cushion)",
            curves.stht.as_ref(),
        ),
    ]
    .into_iter()
    .filter_map(|(l, c)| c.map(|c| (l, c)))
    .collect();
    if !ratios.is_empty() {
        let top = peak(&mut ratios.iter().map(|(_, c)| *c));
        let series = ratios
            .iter()
            .enumerate()
            .map(|(i, (l, c))| shown(l, c).colour(i + 3))
            .collect();
        let mut p = Panel::new(
            "seat curves: ratios between two DOFs",
            x_axis(),
            magnitude_axis("ratio", top),
            series,
        );
        p.hmarks.push(crate::plot::Mark::new(
            if options.db { "0 dB" } else { "ratio 1" },
            if options.db { 0.0 } else { 1.0 },
        ));
        panels.push(p);
    }
    Figure::stacked(title, panels, 330.0)
}

/// The transmissibility plot of a frequency response, fed row by row.
pub struct TransmissibilityPlot {
    curves: Vec<Decimator>,
    phases: Vec<Decimator>,
    dofs: usize,
    stht: bool,
    seat: bool,
    labels: Vec<String>,
    grid: (f64, f64),
    log_x: bool,
    options: PlotOptions,
    unwrapped: bool,
    title: String,
}

impl TransmissibilityPlot {
    /// Takes one row of [`Frf::for_each_row`].
    pub fn push(&mut self, row: &[f64]) {
        let f = row[0];
        for d in 0..self.dofs {
            self.curves[d].push(f, row[1 + 2 * d]);
        }
        for (d, p) in self.phases.iter_mut().enumerate() {
            p.push(f, row[2 + 2 * d]);
        }
        for j in 0..self.curves.len() - self.dofs {
            self.curves[self.dofs + j].push(f, row[1 + 2 * self.dofs + j]);
        }
    }

    /// The plot as SVG.
    pub fn svg(mut self) -> String {
        self.curves.iter_mut().for_each(Decimator::flush);
        self.phases.iter_mut().for_each(Decimator::flush);
        let take = |d: &mut Decimator| (std::mem::take(&mut d.x), std::mem::take(&mut d.y));
        let mut rest = self.curves.split_off(self.dofs).into_iter();
        let stht = if self.stht { rest.next() } else { None };
        let seat = if self.seat { rest.next() } else { None };
        let curves = TransmissibilityCurves {
            labels: self.labels,
            magnitude: self.curves.iter_mut().map(take).collect(),
            phase: self.phases.iter_mut().map(take).collect(),
            unwrapped: self.unwrapped,
            stht: stht.map(|mut d| take(&mut d)),
            seat: seat.map(|mut d| take(&mut d)),
        };
        transmissibility_figure(&self.title, &curves, self.grid, self.log_x, self.options).to_svg()
    }
}

/// Keeps at most about `2·PLOT_BUCKETS` points of a long curve for a plot: the lowest and the
/// highest point of every bucket of consecutive frequencies, in frequency order, so that no peak
/// is lost.
pub struct Decimator {
    bucket: usize,
    count: usize,
    lo: (f64, f64),
    hi: (f64, f64),
    /// Kept abscissae.
    pub x: Vec<f64>,
    /// Kept ordinates.
    pub y: Vec<f64>,
}

/// Buckets of a decimated plot curve.
pub const PLOT_BUCKETS: usize = 2000;

impl Decimator {
    /// A decimator for a curve of `points` points.
    pub fn new(points: usize) -> Self {
        Decimator {
            bucket: points.div_ceil(PLOT_BUCKETS).max(1),
            count: 0,
            lo: (0.0, f64::INFINITY),
            hi: (0.0, f64::NEG_INFINITY),
            x: Vec::new(),
            y: Vec::new(),
        }
    }

    /// Takes the next point.
    pub fn push(&mut self, x: f64, y: f64) {
        if y < self.lo.1 {
            self.lo = (x, y);
        }
        if y > self.hi.1 {
            self.hi = (x, y);
        }
        self.count += 1;
        if self.count == self.bucket {
            self.flush();
        }
    }

    /// Ends the current bucket (call once more after the last point).
    pub fn flush(&mut self) {
        if self.count == 0 {
            return;
        }
        let (a, b) = if self.lo.0 <= self.hi.0 {
            (self.lo, self.hi)
        } else {
            (self.hi, self.lo)
        };
        self.x.push(a.0);
        self.y.push(a.1);
        if b.0 != a.0 {
            self.x.push(b.0);
            self.y.push(b.1);
        }
        self.count = 0;
        self.lo = (0.0, f64::INFINITY);
        self.hi = (0.0, f64::NEG_INFINITY);
    }
}

/// The rows of `ride weighting`: `[f, |W(j2πf)|, ∠W (deg)]` for every frequency of `grid`, handed
/// to `sink` in order.
pub fn weighting_rows<E: From<AnalysisError>>(
    curve: WeightingCurve,
    grid: &Grid,
    mut sink: impl FnMut(&[f64; 3]) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let w = Weighting::new(curve);
    for i in 0..grid.len() {
        let f = grid.at(i);
        let (m, p) = (w.magnitude(f), w.phase_deg(f));
        ensure_finite("ride weighting", [m, p])?;
        sink(&[f, m, p])?;
    }
    Ok(())
}

/// `W(j2πf)` of `curve` at every frequency of `frequencies_hz` (checked by [`check_frequencies`])
/// into `out`.
///
/// # Panics
/// If `out` is not as long as `frequencies_hz`.
pub fn weighting_response(
    curve: WeightingCurve,
    frequencies_hz: &[f64],
    out: &mut [C64],
) -> Result<()> {
    assert_eq!(out.len(), frequencies_hz.len());
    let w = Weighting::new(curve);
    for (o, &f) in out.iter_mut().zip(frequencies_hz) {
        *o = w.response(f);
    }
    ensure_finite("the weighting", out.iter().flat_map(|v| [v.re, v.im]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `config`'s rows on every core ([`CsvWriter::write_blocks`]) and their observer against
    /// [`Frf::for_each_row`] written row by row through the csv crate.
    fn check_blocks_against_rows(model: &Model, config: &FrfConfig) {
        use crate::number::{CsvWriter, PipeError};
        let frf = Frf::new(model, config).unwrap();
        let mut serial = CsvWriter::numeric(Vec::new());
        let mut rows = Vec::new();
        frf.for_each_row(|row: &[f64]| -> Result<()> {
            serial.number_row(row).unwrap();
            rows.extend_from_slice(row);
            Ok(())
        })
        .unwrap();
        let mut blocks = CsvWriter::numeric(Vec::new());
        let mut seen = Vec::new();
        let written = blocks.write_blocks(&frf, |row| seen.extend_from_slice(row));
        assert!(
            matches!(written, Ok(())),
            "{:?}",
            written.err().map(|e| match e {
                PipeError::Produce(e) => e.to_string(),
                PipeError::Write(e) => e.to_string(),
            })
        );
        assert_eq!(rows.len(), frf.grid().len() * frf.width());
        assert_eq!(frf.width(), frf.header().len());
        assert!(seen == rows, "observed rows");
        assert!(
            blocks.into_inner().unwrap() == serial.into_inner().unwrap(),
            "bytes"
        );
    }

    #[test]
    fn rows_written_on_every_core_are_the_rows_in_order() {
        let grid = |points| GridSpec::Range {
            fmin_hz: 0.05,
            fmax_hz: 200.0,
            points,
            spacing: Spacing::Log,
        };
        let paper = ride_model::presets::paper_8dof();
        // Several blocks and a short last one; unwrapping carried from block to block (the
        // phases turn through many multiples of 360° over the grid); responses and a weighting.
        check_blocks_against_rows(
            &paper,
            &FrfConfig {
                grid: grid(5 * ROW_BLOCK + 17),
                weighting: Some(WeightingCurve::Wk),
                unwrap_phase: true,
                responses: vec!["rel:s:road".into(), "acc:h".into()],
                ..FrfConfig::default()
            },
        );
        check_blocks_against_rows(
            &paper,
            &FrfConfig {
                grid: grid(3 * ROW_BLOCK),
                method: FrfMethod::Modal,
                ..FrfConfig::default()
            },
        );
        check_blocks_against_rows(
            &ride_model::presets::half_car_driver(),
            &FrfConfig {
                grid: grid(2 * ROW_BLOCK + 1),
                speed_kmh: Some(80.0),
                per_input: true,
                ..FrfConfig::default()
            },
        );
    }

    #[test]
    fn decimation_keeps_every_extreme_in_frequency_order() {
        let n = 1_000_003;
        let mut d = Decimator::new(n);
        let y = |i: usize| ((i as f64) * 0.001).sin() + if i == 777_777 { 50.0 } else { 0.0 };
        for i in 0..n {
            d.push(i as f64, y(i));
        }
        d.flush();
        assert!(d.x.len() <= 2 * PLOT_BUCKETS + 2, "{} points", d.x.len());
        assert!(d.x.windows(2).all(|w| w[0] < w[1]), "in order");
        // The spike and the overall minimum survive.
        assert!(d.x.contains(&777_777.0));
        let min = (0..n).map(y).fold(f64::INFINITY, f64::min);
        assert!(d.y.contains(&min));
        // A short curve is kept whole.
        let mut d = Decimator::new(10);
        (0..10).for_each(|i| d.push(i as f64, 1.0));
        d.flush();
        assert_eq!(d.x.len(), 10);
    }
}
