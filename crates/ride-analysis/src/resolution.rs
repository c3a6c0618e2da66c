//! Whether a sampling rate resolves a model and an excitation (issue 11): the documented
//! criterion every time-domain analysis applies ([`Resolution`]), and the exact response of the
//! sampled model to a road sine ([`SampledResponse`]), from which the cross-check predicts what
//! the sampling does to its time RMS.
//!
//! ## What goes wrong
//! The discretisation of ride-time is exact for its hold: the FOH road (straight lines between
//! samples) drives the model exactly. What the samples cannot carry is a road, or a response,
//! faster than they are. With `F = K·fs` the simulation rate, `h = 1/F`:
//!
//! - **Road-velocity feed-through.** A damper to the road puts `E = c/m` (1/s) times `ẏ` straight
//!   into the DOF's acceleration (`ride_model::StateSpace::acc_e`); the state follows `ẏ` only on
//!   the time scale `1/E`. ẏ of the FOH road is piecewise constant and is taken at a sample as the
//!   mean of the two slopes; below `F ≈ E` both the state's response to the FOH kinks and that
//!   estimate are wrong by multiples (the quarter car with `c_u = 1e6`, `E = 37037` 1/s, gives 68
//!   times the spectral RMS of u at 200 Hz). The error of the RMS falls like `E/F`; measured
//!   (docs/time-domain.md) on bumps, potholes and half-sines at 30 km/h it is 0.4–1.8 % at
//!   `F = 40·E` ([`VELOCITY_FEED_THROUGH_FACTOR`]; 1.0–3.2 % at `20·E`), and on a random road
//!   far less (the cross-check's prediction states it). The maximum of such a DOF (a spike of
//!   width `1/E` at each kink) is within 0–10 % there.
//! - **Road-displacement feed-through.** A spring to the road puts `D` (1/s², `acc_d`,
//!   `k/m − c·(c/m)/m`) times `y` into the acceleration, while the state's part `G − D` is
//!   attenuated by the hold (`sinc²(f/F)`): the DOF's acceleration is off by about
//!   `|D|/(12 F²)` of itself for a DOF that follows the road; `F ≥ 2.5·√|D|`
//!   ([`DISPLACEMENT_FEED_THROUGH_FACTOR`]) keeps it within `1/(12·2.5²)` = 1.3 %. The paper's
//!   tire (`√D = 77` 1/s) needs 192 Hz; at 200 Hz it gives the cross-check's −1.25 %.
//! - **A mode above Nyquist.** An oscillatory pole `λ` whose damped frequency is above `F/2` is
//!   aliased by the samples unless it decays within a step (`e^{Re λ·h} ≤` [`STEP_DECAY`]: the
//!   paper model's real poles down to −2404 1/s are harmless). The hold's error on content at
//!   `|λ|` is `1/(12 (F/|λ|)²)`, 1.3 % at `F = 2.5·|λ|` ([`MODE_FACTOR`]), the rate suggested.
//! - **An obstacle shorter than the samples.** A bump whose whole length, or one of whose ramps
//!   (when > 0), lasts fewer than [`OBSTACLE_SAMPLES`] samples at the speed may fall between samples:
//!   its response then depends on the delay (a 1 mm bump at 30 km/h gives a head maximum of 0.10
//!   or 0 at 200 Hz). The rate suggested gives it that many samples. Vertical edges (ramp 0) are
//!   moved onto the samples by the FOH: the pulse's area is exact when it spans a whole number of
//!   samples and otherwise off by up to one sample.
//!
//! Each finding states the rate that resolves it; the suggestion is `--fs` (or `--oversample`,
//! which simulates at `K·fs` and keeps the output rate) up to the highest rate ride offers
//! (`fs` 10⁶ Hz with `K` = 64); beyond it the time domain cannot resolve the model.
use std::f64::consts::PI;

use num_complex::Complex64 as C64;
use ride_freq::ModalForm;
use ride_model::{Model, StateSpace};
use ride_time::{Hold, MAX_OVERSAMPLE};
use serde::Serialize;

use crate::message::{Phrase, Warning};
use crate::number::show;
use crate::sampling::FS_RANGE_HZ;
use crate::simulate::ExcitationReport;

/// The simulation rate resolves a road damper's feed-through `E = c/m` when `F ≥` this `·E`.
pub const VELOCITY_FEED_THROUGH_FACTOR: f64 = 40.0;
/// The simulation rate resolves a road spring's feed-through `D` when `F ≥` this `·√|D|`.
pub const DISPLACEMENT_FEED_THROUGH_FACTOR: f64 = 2.5;
/// A mode above Nyquist is resolved by `F ≥` this `·|λ|`.
pub const MODE_FACTOR: f64 = 2.5;
/// A mode decays within a step when its amplitude falls to this fraction or less per sample.
pub const STEP_DECAY: f64 = 0.1;
/// An obstacle, and each ramp, must last at least this many samples.
pub const OBSTACLE_SAMPLES: f64 = 2.0;
/// The relative error of a time RMS the criterion aims at, and above which the cross-check's
/// prediction of the sampled response warns.
pub const SAMPLING_TOLERANCE: f64 = 0.02;

/// The highest simulation rate ride offers: `fs` at its maximum times the largest `K`.
pub fn max_simulation_fs_hz() -> f64 {
    FS_RANGE_HZ.1 * MAX_OVERSAMPLE as f64
}

/// Something the simulation rate does not resolve.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Finding {
    /// A DOF's acceleration carries `E·ẏ` with `E = c/m` from a damper to the road.
    VelocityFeedThrough {
        /// The DOF.
        dof: String,
        /// `E`, 1/s.
        rate_per_s: f64,
        /// `VELOCITY_FEED_THROUGH_FACTOR · E`, Hz.
        required_fs_hz: f64,
    },
    /// A DOF's acceleration carries `D·y` from a spring to the road.
    DisplacementFeedThrough {
        /// The DOF.
        dof: String,
        /// `|D|`, 1/s².
        rate_per_s2: f64,
        /// The hold's relative error on the acceleration of a DOF that follows the road,
        /// `|D|/(12 F²)`.
        hold_error: f64,
        /// `DISPLACEMENT_FEED_THROUGH_FACTOR · √|D|`, Hz.
        required_fs_hz: f64,
    },
    /// An oscillatory mode above the Nyquist frequency that does not decay within a step.
    Mode {
        /// Damped frequency `|Im λ|/2π`, Hz.
        frequency_hz: f64,
        /// Damping ratio `−Re λ/|λ|`.
        damping_ratio: f64,
        /// `e^{Re λ/F}`: how much of its amplitude is left after one sample.
        decay_per_sample: f64,
        /// `MODE_FACTOR · |λ|`, Hz.
        required_fs_hz: f64,
    },
    /// An obstacle, or one of its ramps, that lasts fewer than [`OBSTACLE_SAMPLES`] samples.
    Obstacle {
        /// `bump`, `pothole`, `halfsine`, or `ramp`.
        part: &'static str,
        /// Its length, m.
        length_m: f64,
        /// How long the tire takes over it, s.
        duration_s: f64,
        /// That duration in samples of the simulation rate.
        samples: f64,
        /// `OBSTACLE_SAMPLES · v / length`, Hz.
        required_fs_hz: f64,
    },
}

impl Finding {
    /// The simulation rate that resolves it, Hz.
    pub fn required_fs_hz(&self) -> f64 {
        match self {
            Finding::VelocityFeedThrough { required_fs_hz, .. }
            | Finding::DisplacementFeedThrough { required_fs_hz, .. }
            | Finding::Mode { required_fs_hz, .. }
            | Finding::Obstacle { required_fs_hz, .. } => *required_fs_hz,
        }
    }

    fn describe(&self, fine_fs: f64) -> String {
        let f = show(fine_fs);
        match self {
            Finding::VelocityFeedThrough {
                dof,
                rate_per_s,
                required_fs_hz,
            } => format!(
                "{dof}: its road damper feeds c/m = {} 1/s times the road velocity into its \
                 acceleration, which the simulation rate {f} Hz does not resolve (within about 2 % \
                 of the RMS needs a rate of {VELOCITY_FEED_THROUGH_FACTOR} c/m = {} Hz)",
                show3(*rate_per_s),
                show3(*required_fs_hz)
            ),
            Finding::DisplacementFeedThrough {
                dof,
                rate_per_s2,
                hold_error,
                required_fs_hz,
            } => format!(
                "{dof}: its road spring feeds D = {} 1/s^2 times the road displacement into its \
                 acceleration, and at the simulation rate {f} Hz the hold errs by about D/(12 fs^2) \
                 = {} of the acceleration of a DOF that moves with the road (within 1.3 % needs a \
                 rate of {DISPLACEMENT_FEED_THROUGH_FACTOR} sqrt(D) = {} Hz)",
                show3(*rate_per_s2),
                percent(*hold_error),
                show3(*required_fs_hz)
            ),
            Finding::Mode {
                frequency_hz,
                damping_ratio,
                decay_per_sample,
                required_fs_hz,
            } => format!(
                "a mode at {} Hz (damping ratio {}) lies above the Nyquist frequency {} Hz of the \
                 simulation rate {f} Hz and keeps {} of its amplitude per sample: the samples alias \
                 it (a rate of {MODE_FACTOR} |lambda| = {} Hz resolves it)",
                show3(*frequency_hz),
                show3(*damping_ratio),
                show(0.5 * fine_fs),
                show3(*decay_per_sample),
                show3(*required_fs_hz)
            ),
            Finding::Obstacle {
                part,
                length_m,
                duration_s,
                samples,
                required_fs_hz,
            } => format!(
                "the {} ({} m) lasts {} s = {} samples at {f} Hz, fewer than {OBSTACLE_SAMPLES}: \
                 the samples may miss it and its response then depends on the delay (a rate of \
                 {} Hz gives it {OBSTACLE_SAMPLES} samples)",
                if *part == "ramp" { "obstacle's ramp" } else { part },
                show(*length_m),
                show3(*duration_s),
                show3(*samples),
                show3(*required_fs_hz)
            ),
        }
    }
}

/// About three significant digits (`37037`, `0.830`, `1.23e-7`).
fn show3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return show(v);
    }
    if !(1e-3..1e9).contains(&v.abs()) {
        return format!("{v:.2e}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

fn percent(v: f64) -> String {
    format!("{} %", show3(100.0 * v))
}

/// What the simulation rate resolves of a model and an excitation: the findings of the criterion
/// (module documentation) at the simulation rate `K·fs`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resolution {
    /// The rate the model is simulated at, `K·fs`, Hz.
    pub simulation_fs_hz: f64,
    /// The criterion, in words.
    pub criterion: &'static str,
    /// What it does not resolve (empty: resolved).
    pub findings: Vec<Finding>,
    /// The simulation rate that resolves every finding, Hz (`None`: resolved).
    pub required_fs_hz: Option<f64>,
}

/// The criterion as reports state it.
pub const CRITERION: &str = "the simulation rate F = K fs resolves a road damper's feed-through \
     c/m when F >= 40 c/m, a road spring's feed-through D when F >= 2.5 sqrt(|D|), a mode above \
     F/2 that keeps more than 0.1 of its amplitude per sample when F >= 2.5 |lambda|, and an obstacle \
     (and each ramp > 0) when it lasts at least 2 samples; each aims at about 2 % of the RMS";

impl Resolution {
    /// The criterion for `model` (its poles from `modal`, when they could be computed) at the
    /// simulation rate `simulation_fs_hz`.
    pub fn new(model: &Model, modal: Option<&ModalForm>, simulation_fs_hz: f64) -> Self {
        let mut findings = feed_through(model, &model.state_space(), simulation_fs_hz);
        if let Some(modal) = modal {
            findings.extend(modes(modal, simulation_fs_hz));
        }
        Resolution::from_findings(simulation_fs_hz, findings)
    }

    fn from_findings(simulation_fs_hz: f64, findings: Vec<Finding>) -> Self {
        let required = findings
            .iter()
            .map(Finding::required_fs_hz)
            .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
        Resolution {
            simulation_fs_hz,
            criterion: CRITERION,
            findings,
            required_fs_hz: required,
        }
    }

    /// Adds the findings about the road input (obstacles and their ramps).
    pub fn with_excitation(self, excitation: &ExcitationReport) -> Self {
        let mut findings = self.findings;
        findings.extend(obstacles(excitation, self.simulation_fs_hz));
        Resolution::from_findings(self.simulation_fs_hz, findings)
    }

    /// True when nothing is unresolved.
    pub fn is_resolved(&self) -> bool {
        self.findings.is_empty()
    }

    /// One warning per finding, each with the remedy ([`remedy`]), for a run at `fs_hz` with
    /// `K = oversample` of a band-limited input or not.
    pub fn warnings(&self, fs_hz: f64, oversample: usize, band_limited: bool) -> Vec<Warning> {
        self.findings
            .iter()
            .map(|f| {
                Warning(
                    Phrase::text(format!(
                        "resolution: {}; ",
                        f.describe(self.simulation_fs_hz)
                    ))
                    .append(remedy(
                        f.required_fs_hz(),
                        fs_hz,
                        oversample,
                        band_limited,
                    )),
                )
            })
            .collect()
    }
}

/// What to run instead to reach a simulation rate of `required_hz`, from `fs_hz` with `K`.
///
/// `--oversample K` is offered when the input is band-limited below `fs/2` (a random road, a sine):
/// the samples at `fs` then carry the whole response. An obstacle's response has content at every
/// frequency, and the metrics are sums over the output samples: it needs the output rate itself.
pub fn remedy(required_hz: f64, fs_hz: f64, oversample: usize, band_limited: bool) -> Phrase {
    let max_fs = FS_RANGE_HZ.1;
    let fs_needed = required_hz.ceil();
    let k_needed = (required_hz / fs_hz).ceil() as usize;
    if required_hz <= max_fs {
        let mut p = Phrase::text("use ")
            .and("fs_hz")
            .then(format!(" {}", show(fs_needed)));
        if band_limited && k_needed <= MAX_OVERSAMPLE && k_needed > oversample {
            p = p.then(" or ").and("oversample").then(format!(
                " {k_needed} (the output stays at {} Hz)",
                show(fs_hz)
            ));
        }
        p
    } else if required_hz <= max_simulation_fs_hz() {
        Phrase::text("use ")
            .and("fs_hz")
            .then(format!(" {} with ", show(max_fs)))
            .and("oversample")
            .then(format!(" {}", (required_hz / max_fs).ceil() as usize))
    } else {
        Phrase::text(format!(
            "no rate ride offers reaches {} Hz (at most ",
            show(fs_needed)
        ))
        .and("fs_hz")
        .then(format!(" {} with ", show(max_fs)))
        .and("oversample")
        .then(format!(
            " {MAX_OVERSAMPLE}, {} Hz): the time domain cannot resolve this model; use the \
             frequency domain",
            show(max_simulation_fs_hz())
        ))
    }
}

fn feed_through(model: &Model, ss: &StateSpace, fine_fs: f64) -> Vec<Finding> {
    let names = model.dof_names();
    let mut v = Vec::new();
    for (d, name) in names.iter().enumerate() {
        let e = ss.acc_e[d].abs();
        let required = VELOCITY_FEED_THROUGH_FACTOR * e;
        if e > 0.0 && fine_fs < required {
            v.push(Finding::VelocityFeedThrough {
                dof: name.to_string(),
                rate_per_s: e,
                required_fs_hz: required,
            });
        }
        let dd = ss.acc_d[d].abs();
        let required = DISPLACEMENT_FEED_THROUGH_FACTOR * dd.sqrt();
        if dd > 0.0 && fine_fs < required {
            v.push(Finding::DisplacementFeedThrough {
                dof: name.to_string(),
                rate_per_s2: dd,
                hold_error: dd / (12.0 * fine_fs * fine_fs),
                required_fs_hz: required,
            });
        }
    }
    v
}

fn modes(modal: &ModalForm, fine_fs: f64) -> Vec<Finding> {
    let nyquist = 0.5 * fine_fs;
    let mut v: Vec<Finding> = modal
        .poles()
        .iter()
        .filter(|p| p.im > 0.0)
        .filter_map(|p| {
            let frequency_hz = p.im / (2.0 * PI);
            let decay = (p.re / fine_fs).exp();
            (frequency_hz > nyquist && decay > STEP_DECAY).then(|| Finding::Mode {
                frequency_hz,
                damping_ratio: -p.re / p.norm(),
                decay_per_sample: decay,
                required_fs_hz: MODE_FACTOR * p.norm(),
            })
        })
        .collect();
    v.sort_by(|a, b| a.required_fs_hz().total_cmp(&b.required_fs_hz()));
    v
}

fn obstacles(excitation: &ExcitationReport, fine_fs: f64) -> Vec<Finding> {
    let (kind, length, ramp, v) = match excitation {
        ExcitationReport::Trapezoid(t) => (t.kind, t.length_m, t.ramp_m, t.speed_m_s),
        ExcitationReport::HalfSine(h) => (h.kind, h.length_m, 0.0, h.speed_m_s),
        _ => return Vec::new(),
    };
    let mut found = Vec::new();
    for (part, l) in [(kind, length), ("ramp", ramp)] {
        if l <= 0.0 {
            continue;
        }
        let duration_s = l / v;
        let samples = duration_s * fine_fs;
        if samples < OBSTACLE_SAMPLES {
            found.push(Finding::Obstacle {
                part,
                length_m: l,
                duration_s,
                samples,
                required_fs_hz: OBSTACLE_SAMPLES * v / l,
            });
        }
    }
    found
}

/// The response of the sampled model to a road sine, at the samples: what the time domain
/// computes in the steady state, predicted from the frequency domain's poles and residues.
///
/// With `H_d(s) = Σ_k R_dk/(s − λ_k)` ([`ModalForm`]) the acceleration is
/// `G_d = s² H_d = T_d + D_d + s E_d` with the strictly proper part
/// `T_d(s) = Σ_k R_dk λ_k²/(s − λ_k)`, `D` and `E` the feed-throughs of ride-time's outputs
/// (`acc_d`, `acc_e`). At the simulation rate `F` (`h = 1/F`, `z = e^{j2πf/F}`) the state part is
/// driven by the held road: each pole's steady state at the samples is
/// `X_k = (γ0 + γ1 z)/(z − e^{λh})` with FOH's `γ1 = h (e^a − 1 − a)/a²`,
/// `γ0 = h (a e^a − e^a + 1)/a²`, `a = λh` (ZOH: `X_k = h (e^a − 1)/a / (z − e^a)`), which is the
/// image sum `Σ_m K((f + mF)/F)/(j2π(f + mF) − λ_k)` of the hold's kernel `K` in closed form;
/// the road velocity is FOH's central difference, `E·jF sin(2πf/F)` (0 for ZOH). So
///
/// `P_d(f) = Σ_k R_dk λ_k² X_k + D_d + E_d·jF sin(2πf/F)`,
///
/// which tends to `G_d(f)` as `F → ∞`.
#[derive(Debug, Clone)]
pub struct SampledResponse {
    fs_hz: f64,
    hold: Hold,
    poles: Vec<C64>,
    /// `e^{λh}` per pole.
    decay: Vec<C64>,
    /// `(γ0, γ1)` per pole (ZOH: `(γ, 0)`).
    gamma: Vec<(C64, C64)>,
    /// `R_dk λ_k²`, DOF-major.
    t_residues: Vec<C64>,
    acc_d: Vec<f64>,
    acc_e: Vec<f64>,
}

/// `(e^a − 1)/a`, `(e^a − 1 − a)/a²` and `(a e^a − e^a + 1)/a²`, by series near 0.
fn phi_functions(a: C64) -> (C64, C64, C64) {
    if a.norm() < 0.5 {
        let (mut p1, mut p2, mut p3) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let mut term = C64::new(1.0, 0.0); // a^j / (j+2)!·(j+2)(j+1) built up below
        let mut fact = 1.0; // (j+1)!
        for j in 0..30 {
            let jf = j as f64;
            let fact1 = fact; // (j+1)!
            let fact2 = fact * (jf + 2.0); // (j+2)!
            p1 += term / fact1;
            p2 += term / fact2;
            p3 += term * (jf + 1.0) / fact2;
            term *= a;
            fact = fact2;
        }
        (p1, p2, p3)
    } else {
        let e = a.exp();
        let one = C64::new(1.0, 0.0);
        (
            (e - one) / a,
            (e - one - a) / (a * a),
            (a * e - e + one) / (a * a),
        )
    }
}

impl SampledResponse {
    /// The sampled response of the model `modal` and `ss` describe at the simulation rate
    /// `simulation_fs_hz` with `hold`.
    pub fn new(modal: &ModalForm, ss: &StateSpace, simulation_fs_hz: f64, hold: Hold) -> Self {
        let h = 1.0 / simulation_fs_hz;
        let poles = modal.poles().to_vec();
        let n = modal.dofs();
        let mut decay = Vec::with_capacity(poles.len());
        let mut gamma = Vec::with_capacity(poles.len());
        for &p in &poles {
            let a = p * h;
            let (p1, p2, p3) = phi_functions(a);
            decay.push(a.exp());
            gamma.push(match hold {
                Hold::Foh => (p3 * h, p2 * h),
                Hold::Zoh => (p1 * h, C64::new(0.0, 0.0)),
            });
        }
        let t_residues = (0..n)
            .flat_map(|d| {
                poles
                    .iter()
                    .enumerate()
                    .map(move |(k, p)| modal.residue(d, k) * p * p)
            })
            .collect();
        SampledResponse {
            fs_hz: simulation_fs_hz,
            hold,
            poles,
            decay,
            gamma,
            t_residues,
            acc_d: ss.acc_d.clone(),
            acc_e: ss.acc_e.clone(),
        }
    }

    /// The simulation rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// `P_d(f)` of every DOF into `out` (acceleration at the samples per unit road sine
    /// `e^{j2πft}`), with `x` (one per pole) as scratch.
    pub fn evaluate_with(&self, frequency_hz: f64, out: &mut [C64], x: &mut [C64]) {
        let theta = 2.0 * PI * frequency_hz / self.fs_hz;
        let z = C64::from_polar(1.0, theta);
        for (k, xk) in x.iter_mut().enumerate() {
            let (g0, g1) = self.gamma[k];
            *xk = (g0 + g1 * z) / (z - self.decay[k]);
        }
        let np = self.poles.len();
        let slope = match self.hold {
            Hold::Foh => C64::new(0.0, self.fs_hz * theta.sin()),
            Hold::Zoh => C64::new(0.0, 0.0),
        };
        for (d, o) in out.iter_mut().enumerate() {
            let t: C64 = self.t_residues[d * np..(d + 1) * np]
                .iter()
                .zip(x.iter())
                .map(|(r, xk)| r * xk)
                .sum();
            *o = t + self.acc_d[d] + slope * self.acc_e[d];
        }
    }

    /// `P_d(f)` of every DOF.
    pub fn evaluate(&self, frequency_hz: f64) -> Vec<C64> {
        let mut out = vec![C64::new(0.0, 0.0); self.acc_d.len()];
        let mut x = vec![C64::new(0.0, 0.0); self.poles.len()];
        self.evaluate_with(frequency_hz, &mut out, &mut x);
        out
    }
}
