//! `Model.simulate` and `Model.crosscheck`: the time domain through ride-analysis, the keyword
//! arguments named as the CLI's flags, the series as numpy arrays.
use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyTypeError, PyUserWarning};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use ride_analysis::crosscheck::{Crosscheck, CrosscheckConfig};
use ride_analysis::sampling::{check_stored, Oversample, WeightingMethod};
use ride_analysis::simulate::{
    ExcitationConfig, ProfileSource, SeriesSample, SimulateConfig, Simulation, SineFrequency,
    BUMP_HEIGHT_M, BUMP_LENGTH_M, POTHOLE_DEPTH_M, RAMP_M, SINE_AMPLITUDE_M, SINE_FREQUENCY_HZ,
};
use ride_analysis::{AnalysisError, Warning};
use ride_time::{Amplitudes, Hold};

use crate::errors::{keyword, IntoPy};

/// `name` among `allowed` (case-insensitive), or the library's refusal of `field`.
fn choice<T: Copy>(field: &'static str, text: &str, allowed: &[(&str, T)]) -> PyResult<T> {
    allowed
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(text.trim()))
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = allowed.iter().map(|(n, _)| *n).collect();
            AnalysisError::invalid(
                field,
                text,
                format!("unknown {field}; allowed: {}", names.join(", ")),
            )
        })
        .py()
}

pub fn hold(text: &str) -> PyResult<Hold> {
    choice("hold", text, &[("foh", Hold::Foh), ("zoh", Hold::Zoh)])
}

pub fn amplitudes(text: &str) -> PyResult<Amplitudes> {
    choice(
        "amplitudes",
        text,
        &[
            ("deterministic", Amplitudes::Deterministic),
            ("rayleigh", Amplitudes::Rayleigh),
        ],
    )
}

pub fn weighting_method(text: Option<&str>) -> PyResult<Option<WeightingMethod>> {
    text.map(|t| {
        choice(
            "weighting_method",
            t,
            &[
                ("filter", WeightingMethod::Filter),
                ("fft", WeightingMethod::Fft),
            ],
        )
    })
    .transpose()
}

/// `oversample=`: ``"auto"`` or an integer.
pub fn oversample(value: &Bound<'_, PyAny>) -> PyResult<Oversample> {
    if let Ok(text) = value.cast::<PyString>() {
        let text = text.to_cow()?;
        if text.trim().eq_ignore_ascii_case("auto") {
            return Ok(Oversample::Auto);
        }
        return Err(AnalysisError::invalid(
            "oversample",
            text.as_ref(),
            format!(
                "must be auto or an integer from 1 to {}",
                ride_time::MAX_OVERSAMPLE
            ),
        ))
        .py();
    }
    let k: i64 = value
        .extract()
        .map_err(|_| PyTypeError::new_err("oversample: expected \"auto\" or an integer"))?;
    Ok(Oversample::Factor(usize::try_from(k).unwrap_or(0)))
}

/// A profile given as a path (str or os.PathLike) or as CSV text (a str with a newline or a comma).
fn profile(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<ProfileSource> {
    if let Ok(text) = value.cast::<PyString>() {
        let text = text.to_cow()?;
        return Ok(if text.contains(['\n', ',']) {
            ProfileSource::Csv {
                text: text.into_owned(),
                origin: "<string>".into(),
            }
        } else {
            ProfileSource::File(PathBuf::from(text.as_ref()))
        });
    }
    let path: PathBuf = py
        .import("os")?
        .call_method1("fspath", (value,))
        .map_err(|_| {
            PyTypeError::new_err("profile: expected a path (str or os.PathLike) or CSV text")
        })?
        .extract()?;
    Ok(ProfileSource::File(path))
}

/// The keyword arguments of `Model.simulate` that describe the road input.
pub struct ExcitationArgs<'a, 'py> {
    pub excitation: &'a str,
    pub height: Option<f64>,
    pub depth: Option<f64>,
    pub length: Option<f64>,
    pub ramp: Option<f64>,
    pub amplitude: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub wavelength: Option<f64>,
    pub road: ride_analysis::road::RoadConfig,
    pub road_level_given: [(&'static str, bool); 3],
    pub seed: u64,
    pub band: ride_freq::Band,
    pub amplitudes: Amplitudes,
    pub profile: Option<&'a Bound<'py, PyAny>>,
}

impl ExcitationArgs<'_, '_> {
    /// The excitation, with the seed paper's defaults for what is not given; an argument the
    /// excitation does not use is refused (as the CLI refuses its flag).
    pub fn config(&self, py: Python<'_>) -> PyResult<ExcitationConfig> {
        let kinds = ["bump", "pothole", "halfsine", "sine", "road", "profile"];
        let kind = *kinds
            .iter()
            .find(|k| k.eq_ignore_ascii_case(self.excitation.trim()))
            .ok_or_else(|| {
                crate::errors::to_py(AnalysisError::invalid(
                    "excitation",
                    self.excitation,
                    format!("unknown excitation; allowed: {}", kinds.join(", ")),
                ))
            })?;
        let uses = |name: &str| match name {
            "height" => matches!(kind, "bump" | "halfsine"),
            "depth" => kind == "pothole",
            "length" => matches!(kind, "bump" | "pothole" | "halfsine"),
            "ramp" => matches!(kind, "bump" | "pothole"),
            "amplitude" | "frequency_hz" | "wavelength" => kind == "sine",
            "road_class" | "gd0" | "phi0" => kind == "road",
            "profile" => kind == "profile",
            _ => true,
        };
        let given = [
            ("height", self.height.is_some()),
            ("depth", self.depth.is_some()),
            ("length", self.length.is_some()),
            ("ramp", self.ramp.is_some()),
            ("amplitude", self.amplitude.is_some()),
            ("frequency_hz", self.frequency_hz.is_some()),
            ("wavelength", self.wavelength.is_some()),
            self.road_level_given[0],
            self.road_level_given[1],
            self.road_level_given[2],
            ("profile", self.profile.is_some()),
        ];
        if let Some((name, _)) = given.iter().find(|(n, g)| *g && !uses(n)) {
            return Err(crate::errors::input_error(
                name,
                format!("{name}: not used by excitation {kind}"),
            ));
        }
        if self.frequency_hz.is_some() && self.wavelength.is_some() {
            return Err(crate::errors::input_error(
                "frequency_hz",
                "frequency_hz, wavelength: give at most one of them".into(),
            ));
        }
        let length_m = self.length.unwrap_or(BUMP_LENGTH_M);
        let ramp_m = self.ramp.unwrap_or(RAMP_M);
        Ok(match kind {
            "bump" => ExcitationConfig::Bump {
                length_m,
                height_m: self.height.unwrap_or(BUMP_HEIGHT_M),
                ramp_m,
            },
            "pothole" => ExcitationConfig::Pothole {
                length_m,
                depth_m: self.depth.unwrap_or(POTHOLE_DEPTH_M),
                ramp_m,
            },
            "halfsine" => ExcitationConfig::HalfSine {
                length_m,
                height_m: self.height.unwrap_or(BUMP_HEIGHT_M),
            },
            "sine" => ExcitationConfig::Sine {
                amplitude_m: self.amplitude.unwrap_or(SINE_AMPLITUDE_M),
                frequency: match self.wavelength {
                    Some(w) => SineFrequency::Wavelength(w),
                    None => SineFrequency::Hz(self.frequency_hz.unwrap_or(SINE_FREQUENCY_HZ)),
                },
            },
            "road" => ExcitationConfig::Road {
                road: self.road,
                band: self.band,
                seed: self.seed,
                amplitudes: self.amplitudes,
            },
            _ => ExcitationConfig::Profile {
                profile: match self.profile {
                    Some(p) => profile(py, p)?,
                    None => {
                        return Err(crate::errors::input_error(
                            "profile",
                            "profile: required with excitation profile (a CSV path or text)".into(),
                        ))
                    }
                },
                // The header decides the delimiter and the columns (as the CLI without
                // --delimiter/--distance-column/--height-column).
                format: Default::default(),
            },
        })
    }
}

/// Emits every warning as a Python `UserWarning` and returns their messages (keyword names).
fn warn(py: Python<'_>, warnings: &[Warning]) -> PyResult<Vec<String>> {
    let category = py.get_type::<PyUserWarning>();
    warnings
        .iter()
        .map(|w| {
            let text = w.message(&keyword);
            let c = std::ffi::CString::new(text.replace('\0', " "))
                .expect("no NUL after the replacement");
            PyErr::warn(py, &category, &c, 2)?;
            Ok(text)
        })
        .collect()
}

/// The time series of a simulation, kept in memory.
#[derive(Default)]
struct Series {
    time: Vec<f64>,
    road: Vec<f64>,
    acc: Vec<f64>,
    weighted: Vec<f64>,
    responses: Vec<f64>,
}

/// Runs `config` on `model`: the summary dict (the CLI's JSON, warnings named by keyword) and,
/// with `series`, the time series.
pub fn simulate<'py>(
    py: Python<'py>,
    model: &ride_model::Model,
    config: &SimulateConfig,
    series: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let simulation = py.detach(|| Simulation::new(model, config)).py()?;
    let messages = warn(py, simulation.warnings())?;
    let n = simulation.samples();
    let dofs = model.len();
    let weighted = simulation.weighted();
    // The responses' labels: the columns after the accelerations.
    let labels: Vec<String> = simulation
        .columns()
        .split_off(2 + dofs * if weighted { 2 } else { 1 });
    if series {
        let channels = 2 + dofs * if weighted { 2 } else { 1 } + labels.len();
        check_stored(
            config.duration_s.unwrap_or(n as f64 / config.fs_hz),
            config.fs_hz,
            n,
            channels,
            "the time series kept in memory (time, road and every DOF)",
        )
        .py()?;
    }
    let (report, kept) = py
        .detach(|| {
            if series {
                let mut s = Series {
                    time: Vec::with_capacity(n),
                    road: Vec::with_capacity(n),
                    acc: Vec::with_capacity(n * dofs),
                    weighted: Vec::with_capacity(if weighted { n * dofs } else { 0 }),
                    responses: Vec::with_capacity(n * labels.len()),
                };
                let mut sink = |x: &SeriesSample<'_>| {
                    s.time.push(x.time_s);
                    s.road.push(x.road_m);
                    s.acc.extend_from_slice(x.acceleration_m_s2);
                    if let Some(w) = x.weighted_m_s2 {
                        s.weighted.extend_from_slice(w);
                    }
                    s.responses.extend_from_slice(x.responses);
                };
                simulation.run(&mut sink).map(|r| (r, Some(s)))
            } else {
                simulation.run(&mut ()).map(|r| (r, None))
            }
        })
        .py()?;
    let out = PyDict::new(py);
    if let Some(s) = kept {
        let rows = s.time.len();
        out.set_item("time_s", PyArray1::from_vec(py, s.time))?;
        out.set_item("road_m", PyArray1::from_vec(py, s.road))?;
        let matrix = |v: Vec<f64>| {
            Array2::from_shape_vec((rows, dofs), v)
                .map(|a| a.into_pyarray(py))
                .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
        };
        out.set_item("acceleration_m_s2", matrix(s.acc)?)?;
        if weighted {
            out.set_item("weighted_acceleration_m_s2", matrix(s.weighted)?)?;
        }
        if !labels.is_empty() {
            let responses = PyDict::new(py);
            for (j, label) in labels.iter().enumerate() {
                let column: Vec<f64> = s
                    .responses
                    .iter()
                    .skip(j)
                    .step_by(labels.len())
                    .copied()
                    .collect();
                responses.set_item(label, PyArray1::from_vec(py, column))?;
            }
            out.set_item("responses", responses)?;
        }
    }
    let summary = crate::topy::to_py(py, &report)?;
    summary.set_item("warnings", messages)?;
    out.set_item("summary", summary)?;
    Ok(out)
}

/// Runs the cross-check `config` on `model`: the CLI's JSON (warnings named by keyword) and, with
/// a Welch segment, `"psd"`: the Welch and analytic PSDs as arrays keyed by the CLI's
/// `--psd-out` columns.
pub fn crosscheck<'py>(
    py: Python<'py>,
    model: &ride_model::Model,
    config: &CrosscheckConfig,
) -> PyResult<Bound<'py, PyAny>> {
    let check = py.detach(|| Crosscheck::new(model, config)).py()?;
    let messages = warn(py, check.warnings())?;
    let (report, columns) = py
        .detach(|| -> Result<_, AnalysisError> {
            let result = check.run()?;
            let columns = match result.psd {
                Some(mut psd) => {
                    let header = ride_analysis::crosscheck::PsdComparison::header(model);
                    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(psd.len()); header.len()];
                    for i in 0..psd.len() {
                        let (f, in_band, values) = psd.row(i);
                        cols[0].push(f);
                        cols[1].push(if in_band { 1.0 } else { 0.0 });
                        for (c, v) in cols[2..].iter_mut().zip(values) {
                            c.push(*v);
                        }
                    }
                    Some((header, cols))
                }
                None => None,
            };
            Ok((result.report, columns))
        })
        .py()?;
    let out = crate::topy::to_py(py, &report)?;
    out.set_item("warnings", messages)?;
    if let Some((header, cols)) = columns {
        let psd = PyDict::new(py);
        for (name, col) in header.iter().zip(cols) {
            if name == "in_band" {
                let flags: Vec<bool> = col.iter().map(|v| *v != 0.0).collect();
                psd.set_item(name, PyArray1::from_vec(py, flags))?;
            } else {
                psd.set_item(name, PyArray1::from_vec(py, col))?;
            }
        }
        out.set_item("psd", psd)?;
    }
    Ok(out)
}

/// Every keyword argument of `Model.simulate`, as given.
pub struct SimulateArgs<'py> {
    pub excitation: String,
    pub height: Option<f64>,
    pub depth: Option<f64>,
    pub length: Option<f64>,
    pub ramp: Option<f64>,
    pub amplitude: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub wavelength: Option<f64>,
    pub road_class: Option<String>,
    pub gd0: Option<f64>,
    pub phi0: Option<f64>,
    pub waviness: f64,
    pub seed: u64,
    pub band: Option<Bound<'py, PyAny>>,
    pub amplitudes: String,
    pub profile: Option<Bound<'py, PyAny>>,
    pub speed_kmh: Option<f64>,
    pub delay: f64,
    pub duration: Option<f64>,
    pub fs: f64,
    pub hold: String,
    pub settle: f64,
    pub weighting: Option<String>,
    pub weighting_method: Option<String>,
    pub oversample: Option<Bound<'py, PyAny>>,
    pub responses: Vec<String>,
    pub track_coherence: Option<String>,
}

impl<'py> SimulateArgs<'py> {
    /// The defaults of every argument but `excitation`.
    pub fn new(excitation: &str) -> Self {
        SimulateArgs {
            excitation: excitation.to_string(),
            height: None,
            depth: None,
            length: None,
            ramp: None,
            amplitude: None,
            frequency_hz: None,
            wavelength: None,
            road_class: None,
            gd0: None,
            phi0: None,
            waviness: 2.0,
            seed: 1,
            band: None,
            amplitudes: "deterministic".into(),
            profile: None,
            speed_kmh: None,
            delay: 0.5,
            duration: None,
            fs: 200.0,
            hold: "foh".into(),
            settle: 0.0,
            weighting: None,
            weighting_method: None,
            oversample: None,
            responses: Vec::new(),
            track_coherence: None,
        }
    }

    /// The arguments of a study's simulate analysis, given as a dict; returns them and `series`.
    pub fn from_kwargs(kw: crate::args::Kw<'py>) -> PyResult<(Self, bool)> {
        let excitation: String = kw.get("excitation")?.ok_or_else(|| {
            crate::errors::input_error(
                "excitation",
                "excitation: required (bump, pothole, halfsine, sine, road or profile)".into(),
            )
        })?;
        let mut a = SimulateArgs::new(&excitation);
        a.height = kw.get("height")?;
        a.depth = kw.get("depth")?;
        a.length = kw.get("length")?;
        a.ramp = kw.get("ramp")?;
        a.amplitude = kw.get("amplitude")?;
        a.frequency_hz = kw.get("frequency_hz")?;
        a.wavelength = kw.get("wavelength")?;
        a.road_class = kw.get("road_class")?;
        a.gd0 = kw.get("gd0")?;
        a.phi0 = kw.get("phi0")?;
        a.waviness = kw.get("waviness")?.unwrap_or(a.waviness);
        a.seed = kw.get("seed")?.unwrap_or(a.seed);
        a.band = kw.any("band")?;
        a.amplitudes = kw.get("amplitudes")?.unwrap_or(a.amplitudes);
        a.profile = kw.any("profile")?;
        a.speed_kmh = kw.get("speed_kmh")?;
        a.delay = kw.get("delay")?.unwrap_or(a.delay);
        a.duration = kw.get("duration")?;
        a.fs = kw.get("fs")?.unwrap_or(a.fs);
        a.hold = kw.get("hold")?.unwrap_or(a.hold);
        a.settle = kw.get("settle")?.unwrap_or(a.settle);
        a.weighting = kw.get("weighting")?;
        a.weighting_method = kw.get("weighting_method")?;
        a.oversample = kw.any("oversample")?;
        a.responses = kw.get("responses")?.unwrap_or_default();
        a.track_coherence = kw.get("track_coherence")?;
        let series = kw.get("series")?.unwrap_or(false);
        kw.finish()?;
        Ok((a, series))
    }

    /// The config (validated as far as the keyword arguments go; the rest by the library).
    pub fn config(&self, py: Python<'py>) -> PyResult<SimulateConfig> {
        let kind_is_road = self.excitation.trim().eq_ignore_ascii_case("road");
        let road = if kind_is_road {
            crate::args::road(
                self.road_class.as_deref(),
                self.gd0,
                self.phi0,
                self.waviness,
            )?
        } else {
            ride_analysis::road::RoadConfig {
                level: None,
                waviness: self.waviness,
            }
        };
        let excitation = ExcitationArgs {
            excitation: &self.excitation,
            height: self.height,
            depth: self.depth,
            length: self.length,
            ramp: self.ramp,
            amplitude: self.amplitude,
            frequency_hz: self.frequency_hz,
            wavelength: self.wavelength,
            road,
            road_level_given: [
                ("road_class", self.road_class.is_some()),
                ("gd0", self.gd0.is_some()),
                ("phi0", self.phi0.is_some()),
            ],
            seed: self.seed,
            band: match &self.band {
                Some(b) => crate::args::band(b)?,
                None => ride_freq::Band::DEFAULT,
            },
            amplitudes: amplitudes(&self.amplitudes)?,
            profile: self.profile.as_ref(),
        }
        .config(py)?;
        Ok(SimulateConfig {
            excitation,
            speed_kmh: self.speed_kmh,
            delay_s: self.delay,
            duration_s: self.duration,
            fs_hz: self.fs,
            hold: hold(&self.hold)?,
            settle_s: self.settle,
            weighting: crate::args::weighting(self.weighting.as_deref())?,
            weighting_method: weighting_method(self.weighting_method.as_deref())?,
            oversample: match &self.oversample {
                Some(o) => oversample(o)?,
                None => Oversample::Auto,
            },
            responses: self.responses.clone(),
            track_coherence: track_coherence(self.track_coherence.as_deref()),
        })
    }
}

/// `track_coherence`: `"identical"` (default), `"independent"` or a CSV path, as the CLI's
/// `--track-coherence` (a vehicle's two tracks).
pub fn track_coherence(value: Option<&str>) -> ride_analysis::tracks::TrackCoherence {
    value.map_or(
        ride_analysis::tracks::TrackCoherence::Identical,
        ride_analysis::tracks::TrackCoherence::parse,
    )
}
