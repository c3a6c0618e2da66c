//! Keyword arguments into ride-analysis configs: the road level, the band, the weighting, arrays
//! of frequencies. Every refusal is the library's (the same rule and message as the CLI's).
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};
use ride_analysis::road::{self, RoadConfig, RoadLevel};
use ride_analysis::AnalysisError;
use ride_freq::Band;
use ride_iso::WeightingCurve;

use crate::errors::{input_error, IntoPy};

/// The road of `road_class=`, `gd0=`, `phi0=` (at most one) and `waviness=`.
pub fn road(
    road_class: Option<&str>,
    gd0: Option<f64>,
    phi0: Option<f64>,
    waviness: f64,
) -> PyResult<RoadConfig> {
    let given: Vec<&str> = [
        road_class.map(|_| "road_class"),
        gd0.map(|_| "gd0"),
        phi0.map(|_| "phi0"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if given.len() > 1 {
        return Err(AnalysisError::missing(
            "road_level",
            format!("give at most one of them (got {})", given.join(" and ")),
        ))
        .py();
    }
    let level = match (road_class, gd0, phi0) {
        (Some(c), _, _) => Some(RoadLevel::Class(road::parse_class(c).py()?)),
        (_, Some(g), _) => Some(RoadLevel::Gd0M3(g)),
        (_, _, Some(p)) => Some(RoadLevel::Phi0M3(p)),
        _ => None,
    };
    Ok(RoadConfig { level, waviness })
}

/// `band=`: `"full"`, `"F1,F2"` or a pair `(f1, f2)` in Hz.
pub fn band(value: &Bound<'_, PyAny>) -> PyResult<Band> {
    if let Ok(text) = value.cast::<PyString>() {
        return road::parse_band(&text.to_cow()?).py();
    }
    let pair: Result<(f64, f64), _> = value.extract();
    match pair {
        Ok((f1_hz, f2_hz)) => road::check_band(Band::Hz { f1_hz, f2_hz }).py(),
        Err(_) => Err(PyTypeError::new_err(format!(
            "band: expected \"full\" or a pair (f1_hz, f2_hz), got {}",
            value.get_type().name()?
        ))),
    }
}

/// `weighting=`: `None`, `"none"` or a curve name.
pub fn weighting(value: Option<&str>) -> PyResult<Option<WeightingCurve>> {
    match value {
        None => Ok(None),
        Some(text) => road::parse_weighting("weighting", text).py(),
    }
}

/// A 1-D array of frequencies in Hz: a float64 numpy array is read in place (zero-copy when it is
/// contiguous); anything else numpy can turn into one (a list, an integer array) is converted.
pub enum Frequencies<'py> {
    /// A contiguous float64 array, read in place.
    Borrowed(numpy::PyReadonlyArray1<'py, f64>),
    /// A copy.
    Owned(Vec<f64>),
}

impl Frequencies<'_> {
    /// The values.
    pub fn as_slice(&self) -> &[f64] {
        match self {
            // A contiguous array (checked when it was made).
            Frequencies::Borrowed(a) => a.as_slice().unwrap_or(&[]),
            Frequencies::Owned(v) => v,
        }
    }
}

/// Reads `frequencies_hz`, refusing complex values and arrays that are not 1-D.
pub fn frequencies<'py>(value: &Bound<'py, PyAny>) -> PyResult<Frequencies<'py>> {
    let py = value.py();
    let array = match value.cast::<PyArray1<f64>>() {
        Ok(a) => a.clone(),
        Err(_) => {
            let np = py.import("numpy")?;
            if let Ok(dtype) = value.getattr("dtype") {
                if dtype.getattr("kind")?.extract::<String>()? == "c" {
                    return Err(PyTypeError::new_err(
                        "frequencies_hz: complex values; give real frequencies in Hz",
                    ));
                }
            }
            let converted = np.call_method1("asarray", (value, np.getattr("float64")?))?;
            let ndim: usize = converted.getattr("ndim")?.extract()?;
            if ndim != 1 {
                let shape = converted.getattr("shape")?.cast_into::<PyTuple>()?;
                return Err(input_error(
                    "frequencies_hz",
                    format!("frequencies_hz: expected a 1-D array of frequencies in Hz, got shape {shape}"),
                ));
            }
            converted.cast_into::<PyArray1<f64>>()?
        }
    };
    let readonly = array
        .try_readonly()
        .map_err(|e| input_error("frequencies_hz", format!("frequencies_hz: {e}")))?;
    if readonly.as_slice().is_ok() {
        Ok(Frequencies::Borrowed(readonly))
    } else {
        Ok(Frequencies::Owned(
            readonly.as_array().iter().copied().collect(),
        ))
    }
}

/// The frequencies of `value`, checked as the library checks an explicit list.
pub fn checked_frequencies<'py>(value: &Bound<'py, PyAny>) -> PyResult<Frequencies<'py>> {
    let f = frequencies(value)?;
    ride_analysis::frf::check_frequencies(f.as_slice()).py()?;
    Ok(f)
}
