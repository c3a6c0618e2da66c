//! `ride_comfort.Model` and the result types of its methods.
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use num_complex::Complex64 as C64;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyString, PyTuple};
use ride_analysis::frf::{FrfMethod, FrfPlan};
use ride_analysis::gradient::GradientConfig;
use ride_analysis::spectral::SpectralRequest;
use ride_analysis::state_space::{acceleration_state_space, RoadInput};
use ride_analysis::tracks::TrackCoherence;
use ride_analysis::{AnalysisError, ModelSource, ModelSpec};
use ride_freq::SpectralPlan;
use ride_model::Matrix;

use crate::args;
use crate::errors::IntoPy;

/// A lumped vehicle–seat–occupant model: DOFs (masses moving vertically), springs and dampers
/// between DOFs or to the road, named parameters.
///
/// Immutable: :meth:`with_params` returns a new model. Make one with :meth:`Model.preset` or
/// :meth:`Model.from_toml`. Units are SI (kg, N/m, N·s/m, Hz, m/s²); every array and dict is in
/// the model's DOF order (:attr:`dofs`). A model plans its spectral evaluator once, on the first
/// :meth:`spectral` call, and reuses it; it is safe to use from several threads, and every long
/// computation releases the GIL.
#[pyclass(name = "Model", module = "ride_comfort", frozen)]
pub struct PyModel {
    model: ride_model::Model,
    /// The spectral plan, made on first use (or the reason it cannot be made).
    prototype: OnceLock<Result<SpectralPlan, AnalysisError>>,
    /// Plans not in use (one per thread that ran `spectral` at the same time).
    plans: Mutex<Vec<SpectralPlan>>,
}

impl PyModel {
    fn new(model: ride_model::Model) -> Self {
        PyModel {
            model,
            prototype: OnceLock::new(),
            plans: Mutex::new(Vec::new()),
        }
    }

    fn load(py: Python<'_>, spec: ModelSpec) -> PyResult<Self> {
        py.detach(|| spec.load()).py().map(PyModel::new)
    }

    /// A spectral plan for this call: a free one, or a copy of the first one made.
    fn take_plan(&self) -> Result<SpectralPlan, AnalysisError> {
        let free = self.plans.lock().unwrap_or_else(|e| e.into_inner()).pop();
        match free {
            Some(p) => Ok(p),
            None => self
                .prototype
                .get_or_init(|| ride_analysis::spectral::plan(&self.model))
                .clone(),
        }
    }

    fn give_back(&self, plan: SpectralPlan) {
        self.plans
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(plan);
    }

    /// The model.
    pub fn model(&self) -> &ride_model::Model {
        &self.model
    }
}

fn matrix<'py>(py: Python<'py>, m: &Matrix) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((m.rows(), m.cols()), m.as_slice().to_vec())
        .expect("a Matrix has rows × cols entries")
        .into_pyarray(py)
}

fn column<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
    let n = v.len();
    Array2::from_shape_vec((n, 1), v)
        .expect("n entries")
        .into_pyarray(py)
}

#[pymethods]
impl PyModel {
    /// A built-in model by name (:func:`ride_comfort.presets` lists them): ``paper-8dof`` (the
    /// seed paper's 8-DOF chain), ``quarter-car``, ``seat-quarter-car``, ``driver-rigid-seat``.
    ///
    /// Raises InputError for an unknown name.
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        PyModel::load(py, ModelSpec::preset(name))
    }

    /// A model from a TOML model file (docs/model-file.md): a path (``str`` or ``os.PathLike``)
    /// or the TOML text itself. A ``str`` is read as TOML text when it contains a newline, ``=``
    /// or ``[``, and as a path otherwise; pass a ``pathlib.Path`` to force a path.
    ///
    /// Raises InputError for a missing or unreadable file (at most 4 MiB) and for a model the
    /// file format refuses (with line, column and a did-you-mean for unknown keys).
    #[staticmethod]
    fn from_toml(py: Python<'_>, path_or_text: &Bound<'_, PyAny>) -> PyResult<Self> {
        let source = if let Ok(text) = path_or_text.cast::<PyString>() {
            let text = text.to_cow()?;
            if text.contains(['\n', '=', '[']) {
                ModelSource::Toml {
                    text: text.into_owned(),
                    origin: "<string>".into(),
                }
            } else {
                ModelSource::File(PathBuf::from(text.as_ref()))
            }
        } else {
            let os = py.import("os")?;
            let path: PathBuf = os
                .call_method1("fspath", (path_or_text,))
                .map_err(|_| {
                    PyTypeError::new_err(
                        "from_toml: expected a path (str or os.PathLike) or TOML text",
                    )
                })?
                .extract()?;
            ModelSource::File(path)
        };
        PyModel::load(
            py,
            ModelSpec {
                source,
                set: Vec::new(),
            },
        )
    }

    /// A copy with parameters set by name, e.g. ``model.with_params(k_tp=9e4, c_st=250)`` or
    /// ``model.with_params({"k_tp": 9e4})``; applied in order, the model itself is unchanged.
    ///
    /// Raises InputError for an unknown name or a value out of its range (masses 1e-6 to 1e7 kg,
    /// stiffness 0 to 1e12 N/m, damping 0 to 1e10 N·s/m) or one that leaves a DOF without a
    /// spring path to the road.
    #[pyo3(signature = (params=None, **kwargs))]
    fn with_params(
        &self,
        params: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut set = Vec::new();
        for dict in params.into_iter().chain(kwargs) {
            for (k, v) in dict.iter() {
                let name: String = k.extract().map_err(|_| {
                    PyTypeError::new_err("with_params: parameter names must be str")
                })?;
                let value: f64 = v.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "with_params: {name} must be a real number, got {}",
                        v.get_type()
                            .name()
                            .map(|n| n.to_string())
                            .unwrap_or_default()
                    ))
                })?;
                set.push((name, value));
            }
        }
        let mut model = self.model.clone();
        ride_analysis::apply_overrides(&mut model, &set).py()?;
        Ok(PyModel::new(model))
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// The model's description.
    #[getter]
    fn description(&self) -> &str {
        self.model.description()
    }

    /// DOF names in model order (the order of every array's DOF axis).
    #[getter]
    fn dofs(&self) -> Vec<&str> {
        self.model.dof_names()
    }

    /// Every named parameter and its value (SI units), in model order.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in self.model.parameters() {
            d.set_item(&p.name, p.value)?;
        }
        Ok(d)
    }

    /// The unit of every parameter (``kg``, ``N/m``, ``N s/m``), in model order.
    #[getter]
    fn units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in self.model.parameters() {
            d.set_item(&p.name, p.kind.unit())?;
        }
        Ok(d)
    }

    /// The DOFs that SEAT and STHT use: ``{"head": "h", "seat_surface": "st", "seat_base":
    /// "cf"}`` for the paper's model; a role the model lacks is None.
    #[getter]
    fn roles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = self.model.dof_names();
        let r = self.model.roles();
        let d = PyDict::new(py);
        for (k, v) in [
            ("head", r.head),
            ("seat_surface", r.seat_surface),
            ("seat_base", r.seat_base),
        ] {
            d.set_item(k, v.map(|i| names[i]))?;
        }
        Ok(d)
    }

    /// ``M, C, K, b`` of ``M q'' + C q' + K q = b y + b_c y'`` (y the road displacement):
    /// float64 arrays (n, n), (n, n), (n, n), (n,); ``b_c``, the road damping vector, is the
    /// attribute :attr:`Matrices.b_c` of the result (zero unless a damper joins a DOF to the road).
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Matrices> {
        let m = self.model.assemble();
        let n = m.len();
        let mass = Matrix::from_fn(n, n, |i, j| if i == j { m.mass[i] } else { 0.0 });
        Ok(Matrices {
            m: matrix(py, &mass).unbind(),
            c: matrix(py, &m.damping).unbind(),
            k: matrix(py, &m.stiffness).unbind(),
            b: PyArray1::from_vec(py, m.road_stiffness).unbind(),
            b_c: PyArray1::from_vec(py, m.road_damping).unbind(),
        })
    }

    /// ``A, B, C, D`` of ``x' = A x + B u``, ``q'' = C x + D u``: the absolute accelerations of
    /// every DOF (model order) as outputs, one road input, float64 arrays (ns, ns), (ns, 1),
    /// (n, ns), (n, 1), ready for ``scipy.signal.StateSpace`` or ``control.ss``.
    ///
    /// ``input="displacement"`` (default): u is the road displacement y (m), x = [q; q'], and
    /// ``D = M⁻¹b``; the response at jω is ``-ω²·H``. A model with a damper to the road (``c_u >
    /// 0``) has no such realisation (its accelerations respond to the road velocity directly, so
    /// the transfer grows like s): InputError. ``input="velocity"``: u is the road velocity y'
    /// (m/s), proper for every model: the road displacement is the last state (a pole at 0) and
    /// ``D = M⁻¹b_c``; the response at jω is ``jω·H``.
    #[pyo3(signature = (input = "displacement"))]
    fn state_space<'py>(&self, py: Python<'py>, input: &str) -> PyResult<StateSpace> {
        let input = RoadInput::parse("input", input).py()?;
        let ss = acceleration_state_space(&self.model, input).py()?;
        Ok(StateSpace {
            a: matrix(py, &ss.a).unbind(),
            b: column(py, ss.b).unbind(),
            c: matrix(py, &ss.c).unbind(),
            d: column(py, ss.d).unbind(),
            input: input.name(),
            outputs: self
                .model
                .dof_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
        })
    }

    /// Natural frequencies, damping ratios and mode shapes: a dict with the keys and values of
    /// ``ride modes --format json`` (``"modes"`` is the list of oscillatory modes sorted by
    /// frequency, each a dict with ``frequency_hz``, ``damped_frequency_hz``, ``damping_ratio``,
    /// ``eigenvalue_re_per_s``, ``eigenvalue_im_per_s``, ``dominant_dof`` and ``shape``; then
    /// ``real_poles_per_s``, ``undamped_natural_frequencies_hz``, ``stable``).
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let report = py.detach(|| ride_analysis::modes::run(&self.model)).py()?;
        crate::topy::to_py(py, &report)
    }

    /// The transmissibility ``H = X/Y`` of every DOF at ``frequencies_hz`` (1-D, Hz, from 0 to
    /// 1e6; a float64 array is read in place).
    ///
    /// ``method``: ``"direct"`` (solve of the dynamic stiffness per frequency: the O(n) chain
    /// recursion for a chain) or ``"modal"`` (pole–residue sum; refused for an unstable model).
    /// ``weighting``: an ISO 2631-1 curve (``"wk"``, ``"wd"``, …) multiplying every H (``W·H``).
    /// Returns a :class:`FrequencyResponse`: ``h`` complex128 (n_freq, n_dof), ``stht``
    /// ``|H_head/H_seat|`` and ``seat`` ``|H_seat/H_base|`` float64 (n_freq,) (None without the
    /// roles). The GIL is released while it computes.
    ///
    /// ``speed_kmh``: required by a model with several road contacts (a vehicle): ``H`` is then
    /// the single-track transmissibility with the wheelbase delays, ``Σ_i H_i e^{jω x_i/v}``, as
    /// ``ride frf --speed-kmh``; refused for a model with one contact.
    #[pyo3(signature = (frequencies_hz, method = "direct", weighting = None, *, speed_kmh = None))]
    fn frf<'py>(
        &self,
        py: Python<'py>,
        frequencies_hz: &Bound<'py, PyAny>,
        method: &str,
        weighting: Option<&str>,
        speed_kmh: Option<f64>,
    ) -> PyResult<FrequencyResponse> {
        let f = args::checked_frequencies(frequencies_hz)?;
        let method = match method {
            "direct" => FrfMethod::Direct,
            "modal" => FrfMethod::Modal,
            _ => {
                return Err(AnalysisError::invalid(
                    "method",
                    method,
                    "unknown method; allowed: direct, modal",
                ))
                .py()
            }
        };
        let curve = args::weighting(weighting)?;
        let mut plan = py
            .detach(|| FrfPlan::at_speed(&self.model, curve, method, speed_kmh))
            .py()?;
        let n = f.as_slice().len();
        let values = n as f64 * plan.dofs() as f64;
        if values > ride_analysis::sampling::MAX_STORED_VALUES as f64 {
            return Err(crate::errors::input_error(
                "frequencies_hz",
                format!(
                    "frequencies_hz: {n} frequencies x {} DOFs would hold {values:.3e} complex values; at most {:.1e}: split the grid",
                    plan.dofs(),
                    ride_analysis::sampling::MAX_STORED_VALUES as f64
                ),
            ));
        }
        let h = PyArray2::<C64>::zeros(py, [n, plan.dofs()], false);
        {
            let mut hw = h.readwrite();
            let hs = hw.as_slice_mut().expect("a new array is contiguous");
            let freqs = f.as_slice();
            py.detach(|| plan.evaluate_parallel(freqs, hs)).py()?;
        }
        let frequencies = match f {
            args::Frequencies::Borrowed(a) => a.as_unbound().clone_ref(py),
            args::Frequencies::Owned(v) => PyArray1::from_vec(py, v).unbind(),
        };
        // A result is immutable: the STHT and SEAT curves are computed from it when first read.
        h.call_method("setflags", (), Some(&[("write", false)].into_py_dict(py)?))?;
        Ok(FrequencyResponse {
            frequencies_hz: frequencies,
            h: h.unbind(),
            stht_dofs: plan.stht_dofs(),
            seat_dofs: plan.seat_dofs(),
            stht: OnceLock::new(),
            seat: OnceLock::new(),
            dofs: self
                .model
                .dof_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
        })
    }

    /// RMS acceleration of every DOF, SEAT and STHT on an ISO 8608 road, from the PSD: a dict with
    /// the keys and values of ``ride spectral --format json`` (``rms_acceleration_m_s2`` per DOF,
    /// ``seat``, ``stht``, ``seat_percent``, ``comfort``, ``road``, …), the same numbers bit for bit.
    ///
    /// The road: ``road_class`` (``"A"``–``"H"``, their geometric means), ``gd0`` (Gd(n0) at
    /// n0 = 0.1 cycles/m, m³) or ``phi0`` (Φ(Ω0) at Ω0 = 1 rad/m, m³), at most one (default: class
    /// E); ``waviness``; ``speed_kmh``. ``band``: ``(f1, f2)`` in Hz or ``"full"`` (exact closed
    /// form for waviness 2). ``weighting``: None or an ISO 2631-1 curve (``"wk"``, …) for every
    /// acceleration. ``tol``: target relative error of each mean square (quadrature).
    /// ``responses``: responses besides the accelerations, each ``[LABEL=]SPEC`` or a name the
    /// model gives (``"rel:s:u"``, ``"tire_load=force:k_u+c_u"``, ``"suspension_travel"``; see
    /// ``docs/model-file.md``): the result's ``responses`` maps each label to its ``spec``,
    /// ``unit``, ``rms`` and error estimate (the weighting applies to acceleration responses only).
    ///
    /// A model with several road contacts (``half-car-driver``, ``full-car-driver``,
    /// ``full-car-two-occupants``, a file with ``road@X[,Y]`` ends) is evaluated with the
    /// wheelbase delays and ``track_coherence``: ``"identical"`` (default), ``"independent"`` or the
    /// path of a CSV ``n_cycles_per_m,coherence`` (as ``ride spectral --track-coherence``); the
    /// band must be finite (no closed form with delays).
    ///
    /// The first call plans the model (an eigen-decomposition, ≈ 0.3 ms); later calls reuse it.
    #[pyo3(signature = (road_class = None, *, gd0 = None, phi0 = None, waviness = 2.0, speed_kmh = 80.0, band = None, weighting = None, tol = 1e-8, responses = None, track_coherence = "identical"))]
    #[allow(clippy::too_many_arguments)]
    fn spectral<'py>(
        &self,
        py: Python<'py>,
        road_class: Option<&str>,
        gd0: Option<f64>,
        phi0: Option<f64>,
        waviness: f64,
        speed_kmh: f64,
        band: Option<&Bound<'py, PyAny>>,
        weighting: Option<&str>,
        tol: f64,
        responses: Option<Vec<String>>,
        track_coherence: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut config = args::spectral_config(
            road_class,
            gd0,
            phi0,
            waviness,
            speed_kmh,
            band,
            weighting,
            tol,
            responses.unwrap_or_default(),
        )?;
        config.track_coherence = TrackCoherence::parse(track_coherence);
        let request: SpectralRequest = config.request().py()?;
        if self.model.contacts().len() > 1 {
            // Several road contacts (a vehicle): the multi-input quadrature, as `ride spectral`.
            let report = py
                .detach(|| ride_analysis::spectral::run(&self.model, &config))
                .py()?;
            return crate::topy::to_py(py, &report);
        }
        let report = py
            .detach(|| {
                let mut plan = self.take_plan()?;
                let r = ride_analysis::spectral::run_planned(&mut plan, &self.model, &request);
                self.give_back(plan);
                r
            })
            .py()?;
        crate::topy::to_py(py, &report)
    }

    /// Analytic derivatives and elasticities of every spectral metric with respect to every
    /// parameter: a dict with the keys and values of ``ride gradient --format json``
    /// (``parameters`` maps each parameter to its ``d_rms_<dof>``, ``d_seat``, ``d_stht`` and
    /// ``elasticity_*``; None where a derivative diverges).
    ///
    /// Road, speed, band and weighting as in :meth:`spectral`. ``band="full"`` is exact (chain
    /// polynomials, reverse mode; needs waviness 2 and a chain model); a finite band uses the
    /// adjoint of the dynamic stiffness on the converged quadrature partition. ``responses`` as in
    /// :meth:`spectral`: adds ``d_rms_<label>`` and ``elasticity_rms_<label>`` per parameter. A
    /// model with several road contacts: the adjoint per track over the multi-input cross-PSD with
    /// ``track_coherence`` as in :meth:`spectral` (every parameter, the body's mass and inertias
    /// too); ``band="full"`` is refused.
    #[pyo3(signature = (road_class = None, *, gd0 = None, phi0 = None, waviness = 2.0, speed_kmh = 80.0, band = None, weighting = None, responses = None, track_coherence = "identical"))]
    #[allow(clippy::too_many_arguments)]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        road_class: Option<&str>,
        gd0: Option<f64>,
        phi0: Option<f64>,
        waviness: f64,
        speed_kmh: f64,
        band: Option<&Bound<'py, PyAny>>,
        weighting: Option<&str>,
        responses: Option<Vec<String>>,
        track_coherence: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let config = GradientConfig {
            road: args::road(road_class, gd0, phi0, waviness)?,
            speed_kmh,
            band: match band {
                Some(b) => args::band(b)?,
                None => ride_freq::Band::DEFAULT,
            },
            weighting: args::weighting(weighting)?,
            responses: responses.unwrap_or_default(),
            track_coherence: TrackCoherence::parse(track_coherence),
        };
        let report = py
            .detach(|| ride_analysis::gradient::run(&self.model, &config))
            .py()?;
        crate::topy::to_py(py, &report)
    }

    /// The time response to a road input by exact ZOH/FOH discretisation: a dict with
    /// ``time_s`` (n,), ``road_m`` (n,), ``acceleration_m_s2`` (n, n_dof), with a weighting
    /// ``weighted_acceleration_m_s2`` (n, n_dof), and ``summary``: the dict of ``ride simulate
    /// --format json`` (maxima, RMS, VDV, crest factors, SEAT, STHT, the ISO 2631-1 evaluation
    /// with a weighting). ``series=False`` keeps only ``summary``.
    ///
    /// ``excitation``: ``"bump"`` (``length``, ``height``, ``ramp``), ``"pothole"`` (``length``,
    /// ``depth``, ``ramp``), ``"halfsine"`` (``length``, ``height``), ``"sine"`` (``amplitude``,
    /// ``frequency_hz`` or ``wavelength``), ``"road"`` (``road_class``/``gd0``/``phi0``,
    /// ``waviness``, ``seed``, ``band``, ``amplitudes``) or ``"profile"`` (``profile``: a CSV path
    /// or text ``distance_m,height_m``); an argument the excitation does not use is refused. The
    /// seed paper's defaults (m, s, Hz): bump 0.5 long, 0.01 high, ramp 0.1; pothole 0.04 deep;
    /// sine 0.005 at 1 Hz; speed 30 km/h (80 for the sine and the road); ``delay`` 0.5;
    /// ``duration`` 5 (sine 30, road 600); ``fs`` 200; ``hold`` ``"foh"``. ``weighting``: an ISO
    /// 2631-1 curve; ``weighting_method``: ``"filter"`` (default) or ``"fft"``; ``oversample``:
    /// ``"auto"`` or an integer; ``settle``: the metrics exclude ``t < settle``. Warnings (a
    /// record that dilutes its metrics, a weighting above Nyquist) are issued as ``UserWarning``
    /// and listed in ``summary["warnings"]``. ``responses`` as in :meth:`spectral`: the result
    /// gains ``responses`` (label → array, each in its unit, unweighted) and the summary their
    /// ``max``, ``min`` and ``rms``. The GIL is released while it runs.
    #[pyo3(signature = (excitation, *, height = None, depth = None, length = None, ramp = None, amplitude = None, frequency_hz = None, wavelength = None, road_class = None, gd0 = None, phi0 = None, waviness = 2.0, seed = 1, band = None, amplitudes = "deterministic".to_string(), profile = None, speed_kmh = None, delay = 0.5, duration = None, fs = 200.0, hold = "foh".to_string(), settle = 0.0, weighting = None, weighting_method = None, oversample = None, responses = None, track_coherence = None, series = true))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        excitation: &str,
        height: Option<f64>,
        depth: Option<f64>,
        length: Option<f64>,
        ramp: Option<f64>,
        amplitude: Option<f64>,
        frequency_hz: Option<f64>,
        wavelength: Option<f64>,
        road_class: Option<String>,
        gd0: Option<f64>,
        phi0: Option<f64>,
        waviness: f64,
        seed: u64,
        band: Option<Bound<'py, PyAny>>,
        amplitudes: String,
        profile: Option<Bound<'py, PyAny>>,
        speed_kmh: Option<f64>,
        delay: f64,
        duration: Option<f64>,
        fs: f64,
        hold: String,
        settle: f64,
        weighting: Option<String>,
        weighting_method: Option<String>,
        oversample: Option<Bound<'py, PyAny>>,
        responses: Option<Vec<String>>,
        track_coherence: Option<String>,
        series: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let args = crate::time::SimulateArgs {
            excitation: excitation.to_string(),
            height,
            depth,
            length,
            ramp,
            amplitude,
            frequency_hz,
            wavelength,
            road_class,
            gd0,
            phi0,
            waviness,
            seed,
            band,
            amplitudes,
            profile,
            speed_kmh,
            delay,
            duration,
            fs,
            hold,
            settle,
            weighting,
            weighting_method,
            oversample,
            responses: responses.unwrap_or_default(),
            track_coherence,
        };
        let config = args.config(py)?;
        crate::time::simulate(py, &self.model, &config, series)
    }

    /// The time domain against the frequency domain on the same ISO 8608 road, DOF by DOF: the
    /// dict of ``ride crosscheck --format json`` (time RMS of one period of the periodic steady
    /// state, the spectral RMS over the band, the prediction from H at the record's harmonics
    /// with the hold's attenuation, their ratios).
    ///
    /// The road (a level is required): ``road_class``/``gd0``/``phi0``, ``waviness``; ``speed_kmh``
    /// (required); ``duration`` 600 s (one period); ``seed``; ``band`` (0.5, 80) Hz; ``fs`` 200;
    /// ``hold``; ``amplitudes``; ``weighting``, ``weighting_method``, ``oversample``; ``settle``
    /// (warm-up, default: until the start-up transient is below 1e-9). ``welch_segment`` (even
    /// samples): adds ``"psd"``, the Welch PSD of the road and of every DOF beside the analytic
    /// ones, as arrays keyed by the CLI's ``--psd-out`` columns. ``responses`` as in
    /// :meth:`spectral`: ``responses`` maps each label to its ``spectral_rms`` and ``time_rms``.
    #[pyo3(signature = (road_class = None, *, gd0 = None, phi0 = None, waviness = 2.0, speed_kmh, duration = 600.0, seed = 1, band = None, fs = 200.0, hold = "foh", amplitudes = "deterministic", weighting = None, weighting_method = None, oversample = None, settle = None, welch_segment = None, responses = None, track_coherence = None))]
    #[allow(clippy::too_many_arguments)]
    fn crosscheck<'py>(
        &self,
        py: Python<'py>,
        road_class: Option<&str>,
        gd0: Option<f64>,
        phi0: Option<f64>,
        waviness: f64,
        speed_kmh: f64,
        duration: f64,
        seed: u64,
        band: Option<&Bound<'py, PyAny>>,
        fs: f64,
        hold: &str,
        amplitudes: &str,
        weighting: Option<&str>,
        weighting_method: Option<&str>,
        oversample: Option<&Bound<'py, PyAny>>,
        settle: Option<f64>,
        welch_segment: Option<usize>,
        responses: Option<Vec<String>>,
        track_coherence: Option<String>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let config = ride_analysis::crosscheck::CrosscheckConfig {
            road: args::road(road_class, gd0, phi0, waviness)?,
            speed_kmh,
            duration_s: duration,
            seed,
            band: match band {
                Some(b) => args::band(b)?,
                None => ride_freq::Band::DEFAULT,
            },
            fs_hz: fs,
            hold: crate::time::hold(hold)?,
            amplitudes: crate::time::amplitudes(amplitudes)?,
            weighting: args::weighting(weighting)?,
            weighting_method: crate::time::weighting_method(weighting_method)?,
            oversample: match oversample {
                Some(o) => crate::time::oversample(o)?,
                None => ride_analysis::sampling::Oversample::Auto,
            },
            settle_s: settle,
            welch_segment,
            responses: responses.unwrap_or_default(),
            track_coherence: crate::time::track_coherence(track_coherence.as_deref()),
        };
        crate::time::crosscheck(py, &self.model, &config)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({:?}: {} DOFs [{}], {} parameters)",
            self.model.name(),
            self.model.len(),
            self.model.dof_names().join(", "),
            self.model.parameters().len()
        )
    }
}

/// ``M, C, K, b`` of a model (unpacks as those four), with the road damping ``b_c``.
#[pyclass(module = "ride_comfort", frozen)]
pub struct Matrices {
    /// Mass matrix, kg (n, n), diagonal.
    #[pyo3(get, name = "M")]
    m: Py<PyArray2<f64>>,
    /// Damping matrix, N·s/m (n, n), symmetric.
    #[pyo3(get, name = "C")]
    c: Py<PyArray2<f64>>,
    /// Stiffness matrix, N/m (n, n), symmetric.
    #[pyo3(get, name = "K")]
    k: Py<PyArray2<f64>>,
    /// Road stiffness coupling b, N/m (n,).
    #[pyo3(get)]
    b: Py<PyArray1<f64>>,
    /// Road damping coupling b_c, N·s/m (n,).
    #[pyo3(get)]
    b_c: Py<PyArray1<f64>>,
}

#[pymethods]
impl Matrices {
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let items = [
            self.m.bind(py).as_any(),
            self.c.bind(py).as_any(),
            self.k.bind(py).as_any(),
            self.b.bind(py).as_any(),
        ];
        Ok(PyTuple::new(py, items)?.try_iter()?.into_any())
    }

    fn __len__(&self) -> usize {
        4
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!("Matrices(n={})", self.b.bind(py).len().unwrap_or_default())
    }
}

/// ``A, B, C, D`` of a model's road-to-acceleration realisation (unpacks as those four).
#[pyclass(module = "ride_comfort", frozen)]
pub struct StateSpace {
    /// State matrix (ns, ns).
    #[pyo3(get, name = "A")]
    a: Py<PyArray2<f64>>,
    /// Input matrix (ns, 1).
    #[pyo3(get, name = "B")]
    b: Py<PyArray2<f64>>,
    /// Output matrix (n, ns): absolute accelerations, m/s², model order.
    #[pyo3(get, name = "C")]
    c: Py<PyArray2<f64>>,
    /// Feed-through (n, 1).
    #[pyo3(get, name = "D")]
    d: Py<PyArray2<f64>>,
    /// ``"displacement"`` (u = road displacement, m) or ``"velocity"`` (u = road velocity, m/s).
    #[pyo3(get)]
    input: &'static str,
    /// The DOF of every output, in order.
    #[pyo3(get)]
    outputs: Vec<String>,
}

#[pymethods]
impl StateSpace {
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let items = [
            self.a.bind(py).as_any(),
            self.b.bind(py).as_any(),
            self.c.bind(py).as_any(),
            self.d.bind(py).as_any(),
        ];
        Ok(PyTuple::new(py, items)?.try_iter()?.into_any())
    }

    fn __len__(&self) -> usize {
        4
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "StateSpace(states={}, outputs={}, input={:?})",
            self.b.bind(py).len().unwrap_or_default(),
            self.outputs.len(),
            self.input
        )
    }
}

/// The transmissibility of every DOF on a frequency grid (``numpy.asarray`` of it is ``h``).
///
/// ``h`` is read-only (copy it to change it); ``stht`` and ``seat`` are computed from it when
/// first read.
#[pyclass(module = "ride_comfort", frozen)]
pub struct FrequencyResponse {
    /// The frequencies, Hz (n_freq,).
    #[pyo3(get)]
    frequencies_hz: Py<PyArray1<f64>>,
    /// ``H = X/Y`` (weighted: ``W·H``), complex128 (n_freq, n_dof), DOFs in model order,
    /// read-only.
    #[pyo3(get)]
    h: Py<PyArray2<C64>>,
    stht_dofs: Option<(usize, usize)>,
    seat_dofs: Option<(usize, usize)>,
    stht: OnceLock<Py<PyArray1<f64>>>,
    seat: OnceLock<Py<PyArray1<f64>>>,
    /// The DOF of every column of ``h``.
    #[pyo3(get)]
    dofs: Vec<String>,
}

impl FrequencyResponse {
    fn curve(
        &self,
        py: Python<'_>,
        dofs: Option<(usize, usize)>,
        cache: &OnceLock<Py<PyArray1<f64>>>,
    ) -> Option<Py<PyArray1<f64>>> {
        let pair = dofs?;
        if let Some(c) = cache.get() {
            return Some(c.clone_ref(py));
        }
        let h = self.h.bind(py).readonly();
        let hs = h.as_slice().expect("h is a new contiguous array");
        let n_dofs = self.dofs.len();
        let out = PyArray1::<f64>::zeros(py, hs.len() / n_dofs, false);
        {
            let mut w = out.readwrite();
            let o = w.as_slice_mut().expect("a new array is contiguous");
            py.detach(|| ride_analysis::frf::ratio_curve(hs, n_dofs, pair, o));
        }
        // Two threads may both compute it; either result is the same array of numbers.
        Some(cache.get_or_init(|| out.unbind()).clone_ref(py))
    }
}

#[pymethods]
impl FrequencyResponse {
    /// ``|H_head/H_seat surface|`` (n_freq,), or None when the model lacks the roles.
    #[getter]
    fn stht(&self, py: Python<'_>) -> Option<Py<PyArray1<f64>>> {
        self.curve(py, self.stht_dofs, &self.stht)
    }

    /// ``|H_seat surface/H_seat base|`` (n_freq,), or None when the model lacks the roles.
    #[getter]
    fn seat(&self, py: Python<'_>) -> Option<Py<PyArray1<f64>>> {
        self.curve(py, self.seat_dofs, &self.seat)
    }

    #[pyo3(signature = (dtype = None, copy = None))]
    fn __array__<'py>(
        &self,
        py: Python<'py>,
        dtype: Option<&Bound<'py, PyAny>>,
        copy: Option<bool>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let h = self.h.bind(py).as_any().clone();
        let h = match dtype {
            Some(d) => h.call_method1("astype", (d,))?,
            None => h,
        };
        if copy == Some(true) {
            h.call_method0("copy")
        } else {
            Ok(h)
        }
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.frequencies_hz.bind(py).len().unwrap_or_default()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "FrequencyResponse(n_freq={}, dofs=[{}])",
            self.__len__(py),
            self.dofs.join(", ")
        )
    }
}
