"""Type stubs of ride_comfort._native, the Rust extension (see ride_comfort's docstring)."""

import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, Literal, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
#: Frequencies in Hz: a 1-D float64 array is read in place; a list or an integer array is converted.
Frequencies = Union[npt.ArrayLike, Sequence[float]]
#: A band in Hz: ``(f1, f2)``, ``"F1,F2"`` or ``"full"`` (0 to infinity).
BandLike = Union[tuple[float, float], Sequence[float], str]
#: ``"A"`` to ``"H"``: an ISO 8608 class, by its geometric-mean Gd(n0).
RoadClass = Literal["A", "B", "C", "D", "E", "F", "G", "H"]
#: An ISO 2631-1 weighting curve (case-insensitive).
Curve = Literal["wb", "wc", "wd", "we", "wf", "wj", "wk"]
#: A curve, or ``"none"`` (None) for unweighted.
WeightingName = Union[Curve, Literal["none"]]

class InputError(ValueError):
    """Bad input: a keyword argument, a model file or a parameter value that ride refuses.

    The message names the argument, the value and what is allowed (the same text as the ``ride``
    CLI's first error line, with flags written as keyword names).
    """

    #: The keyword argument (or method) the error is about, or None.
    field: Optional[str]

class ComputationError(RuntimeError):
    """A computation that failed on valid input (a non-finite result, an eigensolver that did not
    converge)."""

    field: Optional[str]

class Matrices:
    """``M, C, K, b`` of ``M q'' + C q' + K q = b y + b_c y'`` (unpacks as those four)."""

    #: Mass matrix, kg, (n, n), diagonal.
    M: FloatArray
    #: Damping matrix, N s/m, (n, n), symmetric.
    C: FloatArray
    #: Stiffness matrix, N/m, (n, n), symmetric.
    K: FloatArray
    #: Road stiffness coupling, N/m, (n,).
    b: FloatArray
    #: Road damping coupling, N s/m, (n,): zero unless a damper joins a DOF to the road.
    b_c: FloatArray
    def __iter__(self) -> Iterator[FloatArray]: ...
    def __len__(self) -> int: ...

class StateSpace:
    """``A, B, C, D`` of ``x' = A x + B u``, ``q'' = C x + D u`` (unpacks as those four): the
    absolute accelerations (m/s²) of every DOF as outputs, one road input."""

    #: State matrix, (ns, ns).
    A: FloatArray
    #: Input matrix, (ns, 1).
    B: FloatArray
    #: Output matrix, (n, ns).
    C: FloatArray
    #: Feed-through, (n, 1).
    D: FloatArray
    #: ``"displacement"`` (u = road displacement, m) or ``"velocity"`` (u = road velocity, m/s).
    input: Literal["displacement", "velocity"]
    #: The DOF of every output row, in model order.
    outputs: list[str]
    def __iter__(self) -> Iterator[FloatArray]: ...
    def __len__(self) -> int: ...

class FrequencyResponse:
    """The transmissibility of every DOF on a frequency grid (``numpy.asarray`` of it is ``h``).

    ``h`` is read-only (copy it to change it); ``stht`` and ``seat`` are computed from it when
    first read."""

    #: The frequencies, Hz, (n_freq,): the caller's float64 array itself when it was contiguous.
    frequencies_hz: FloatArray
    #: ``H = X/Y`` of every DOF (weighted: ``W·H``), complex128, (n_freq, n_dof), C order, read-only.
    h: ComplexArray
    #: ``|H_head / H_seat surface|``, float64 (n_freq,), or None when the model lacks the roles.
    stht: Optional[FloatArray]
    #: ``|H_seat surface / H_seat base|``, float64 (n_freq,), or None.
    seat: Optional[FloatArray]
    #: The DOF of every column of ``h``.
    dofs: list[str]
    def __array__(self, dtype: Any = None, copy: Optional[bool] = None) -> ComplexArray: ...
    def __len__(self) -> int: ...

class Model:
    """A lumped vehicle–seat–occupant model: DOFs (masses moving vertically), springs and dampers
    between DOFs or to the road, named parameters.

    Immutable: :meth:`with_params` returns a new model. SI units; every array and dict is in the
    model's DOF order (:attr:`dofs`). Safe to share between threads; long computations release the
    GIL.
    """

    @staticmethod
    def preset(name: str) -> Model:
        """A built-in model (:func:`presets`): ``paper-8dof``, ``quarter-car``,
        ``seat-quarter-car``, ``driver-rigid-seat``. InputError for an unknown name."""
    @staticmethod
    def from_toml(path_or_text: Union[str, os.PathLike[str]]) -> Model:
        """A model from a TOML model file or its text (a ``str`` containing a newline, ``=`` or
        ``[`` is TOML text; pass a ``pathlib.Path`` to force a path). InputError for a missing
        file or a model the format refuses (with line and column)."""
    def with_params(
        self, params: Optional[Mapping[str, float]] = None, **kwargs: float
    ) -> Model:
        """A copy with parameters set by name (``model.with_params(k_tp=9e4)``); InputError for
        an unknown name or a value out of range."""
    @property
    def name(self) -> str:
        """The model's name."""
    @property
    def description(self) -> str:
        """The model's description."""
    @property
    def dofs(self) -> list[str]:
        """DOF names in model order."""
    @property
    def parameters(self) -> dict[str, float]:
        """Every named parameter and its value (SI), in model order."""
    @property
    def units(self) -> dict[str, str]:
        """The unit of every parameter (``kg``, ``N/m``, ``N s/m``)."""
    @property
    def roles(self) -> dict[str, Optional[str]]:
        """The DOFs SEAT and STHT use: ``head``, ``seat_surface``, ``seat_base`` (None if absent)."""
    def matrices(self) -> Matrices:
        """``M, C, K, b`` (and ``b_c`` as an attribute) as float64 arrays."""
    def state_space(
        self, input: Literal["displacement", "velocity"] = "displacement"
    ) -> StateSpace:
        """``A, B, C, D`` with the absolute accelerations of every DOF as outputs.

        ``input="displacement"``: u is the road displacement, x = [q; q'], ``D = M⁻¹b``; the
        response at jω is ``-ω²·H``. A model with a damper to the road has no proper realisation
        with this input (InputError). ``input="velocity"``: u is the road velocity, the road
        displacement is the last state (a pole at 0), ``D = M⁻¹b_c``; the response is ``jω·H``.
        """
    def modes(self) -> dict[str, Any]:
        """Natural frequencies, damping ratios and mode shapes: the dict of
        ``ride modes --format json`` (``"modes"`` is the list of oscillatory modes)."""
    def frf(
        self,
        frequencies_hz: Frequencies,
        method: Literal["direct", "modal"] = "direct",
        weighting: Optional[WeightingName] = None,
        *,
        speed_kmh: Optional[float] = None,
    ) -> FrequencyResponse:
        """The transmissibility H = X/Y of every DOF (complex128 (n_freq, n_dof)) and the STHT
        and SEAT curves, at 1-D frequencies in Hz (0 to 1e6). Releases the GIL; a grid of 16384
        frequencies or more is shared between threads (direct method), with the same numbers.
        speed_kmh: required by a model with several road contacts (the single-track
        transmissibility with the wheelbase delays, as ``ride frf --speed-kmh``)."""
    def spectral(
        self,
        road_class: Optional[RoadClass] = None,
        *,
        gd0: Optional[float] = None,
        phi0: Optional[float] = None,
        waviness: float = 2.0,
        speed_kmh: float = 80.0,
        band: Optional[BandLike] = None,
        weighting: Optional[WeightingName] = None,
        tol: float = 1e-8,
    ) -> dict[str, Any]:
        """RMS acceleration of every DOF, SEAT, STHT, SEAT% and the comfort reaction on an ISO
        8608 road: the dict of ``ride spectral --format json``, bit for bit.

        At most one of ``road_class``, ``gd0`` (m³, at n0 = 0.1 cycles/m), ``phi0`` (m³, at
        Ω0 = 1 rad/m); default class E. ``band`` defaults to (0.5, 80) Hz; ``"full"`` is exact
        for waviness 2. The first call plans the model; later calls reuse the plan.
        """
    def gradient(
        self,
        road_class: Optional[RoadClass] = None,
        *,
        gd0: Optional[float] = None,
        phi0: Optional[float] = None,
        waviness: float = 2.0,
        speed_kmh: float = 80.0,
        band: Optional[BandLike] = None,
        weighting: Optional[WeightingName] = None,
    ) -> dict[str, Any]:
        """Derivatives and elasticities of every spectral metric with respect to every parameter:
        the dict of ``ride gradient --format json``."""
    def simulate(
        self,
        excitation: Literal["bump", "pothole", "halfsine", "sine", "road", "profile"],
        *,
        height: Optional[float] = None,
        depth: Optional[float] = None,
        length: Optional[float] = None,
        ramp: Optional[float] = None,
        amplitude: Optional[float] = None,
        frequency_hz: Optional[float] = None,
        wavelength: Optional[float] = None,
        road_class: Optional[RoadClass] = None,
        gd0: Optional[float] = None,
        phi0: Optional[float] = None,
        waviness: float = 2.0,
        seed: int = 1,
        band: Optional[BandLike] = None,
        amplitudes: Literal["deterministic", "rayleigh"] = "deterministic",
        profile: Union[str, os.PathLike[str], None] = None,
        speed_kmh: Optional[float] = None,
        delay: float = 0.5,
        duration: Optional[float] = None,
        fs: float = 200.0,
        hold: Literal["foh", "zoh"] = "foh",
        settle: float = 0.0,
        weighting: Optional[WeightingName] = None,
        weighting_method: Optional[Literal["filter", "fft"]] = None,
        oversample: Union[int, Literal["auto"], None] = None,
        responses: Optional[Sequence[str]] = None,
        track_coherence: Optional[str] = None,
        series: bool = True,
    ) -> dict[str, Any]:
        """The time response to a road input (exact ZOH/FOH discretisation).

        Returns ``{"time_s": (n,), "road_m": (n,), "acceleration_m_s2": (n, n_dof)[,
        "weighted_acceleration_m_s2": (n, n_dof)], "summary": <ride simulate --format json>}``;
        ``series=False`` keeps only ``summary``. Keyword names are the CLI's flags; an argument the
        excitation does not use is refused. Warnings are issued as ``UserWarning`` and listed in
        ``summary["warnings"]``.
        """
    def crosscheck(
        self,
        road_class: Optional[RoadClass] = None,
        *,
        gd0: Optional[float] = None,
        phi0: Optional[float] = None,
        waviness: float = 2.0,
        speed_kmh: float,
        duration: float = 600.0,
        seed: int = 1,
        band: Optional[BandLike] = None,
        fs: float = 200.0,
        hold: Literal["foh", "zoh"] = "foh",
        amplitudes: Literal["deterministic", "rayleigh"] = "deterministic",
        weighting: Optional[WeightingName] = None,
        weighting_method: Optional[Literal["filter", "fft"]] = None,
        oversample: Union[int, Literal["auto"], None] = None,
        settle: Optional[float] = None,
        welch_segment: Optional[int] = None,
        responses: Optional[Sequence[str]] = None,
        track_coherence: Optional[str] = None,
    ) -> dict[str, Any]:
        """The time domain against the frequency domain on the same ISO 8608 road: the dict of
        ``ride crosscheck --format json``; with ``welch_segment``, also ``"psd"`` (arrays keyed
        by the CLI's ``--psd-out`` columns)."""

def weighting(curve: Curve, frequencies_hz: Frequencies) -> ComplexArray:
    """The complex response W(j2πf) of an ISO 2631-1 / ISO 8041-1 weighting curve at 1-D
    frequencies in Hz: complex128 (n_freq,)."""

def sobol(
    model: Model,
    params: Sequence[str],
    *,
    spread: Optional[float] = None,
    distributions: Optional[Mapping[str, Mapping[str, Any]]] = None,
    samples: int = 1024,
    seed: int = 1,
    bootstrap: int = 200,
    analysis: Literal["spectral", "simulate"] = "spectral",
    **kwargs: Any,
) -> dict[str, Any]:
    """Sobol indices of every metric over ``params``: the dict of ``ride sobol --format json``.

    ``spread`` (default 0.2: uniform ±20 %) or ``distributions`` (``{name: {"kind": "uniform",
    "low": .., "high": ..}}``, ``"normal"`` with ``mean``/``sd``, ``"lognormal"`` with
    ``mu``/``sigma``); the analysis and its keyword arguments as :meth:`Model.spectral` or
    :meth:`Model.simulate` take them. Runs on every core without the GIL.
    """

def sweep(
    model: Model,
    param: str,
    values: Optional[tuple[float, float, int]] = None,
    *,
    analysis: Literal["spectral", "simulate"] = "spectral",
    **kwargs: Any,
) -> dict[str, Any]:
    """One-at-a-time sweep ``values=(from, to, steps)`` of ``param`` (or ``param="paper-table5"``,
    the seed paper's twelve sweeps): the dict of ``ride sweep --format json``."""

def evaluate(
    model: Model,
    params: Sequence[str],
    sets: npt.ArrayLike,
    *,
    analysis: Literal["spectral", "simulate"] = "spectral",
    **kwargs: Any,
) -> tuple[list[str], FloatArray]:
    """Every metric of the analysis at each row of ``sets`` (n_sets, len(params)): the metric
    names and a float64 array (n_sets, n_metrics), evaluated on every core without the GIL."""

def evaluate_recording(
    input: Union[str, os.PathLike[str]],
    *,
    fs: Optional[float] = None,
    channels: Optional[Sequence[str]] = None,
    purpose: Literal["health", "comfort"] = "health",
    vector_sum: Optional[Sequence[str]] = None,
    exposure_hours: Optional[float] = None,
    seat_pair: Union[None, str, tuple[str, str]] = None,
    segment: Optional[int] = None,
    method: Literal["filter", "fft"] = "filter",
    settle: float = 0.0,
    model: Optional[Model] = None,
) -> dict[str, Any]:
    """The ISO 2631-1 evaluation of a measured recording (a CSV path or CSV text): the dict of
    ``ride evaluate --format json``; with ``seat_pair`` also ``transmissibility_rows`` (float64
    arrays ``frequency_hz``, ``h1_mag``, ``h1_phase_deg``, ``coherence``, ``seat_mag`` with a
    model). ``channels``: ``"NAME[:AXIS[:WEIGHTING[:K]]]"``; ``model``: a :class:`Model` with seat
    roles for the transmissibility comparison."""

def presets() -> list[str]:
    """The names of the built-in models."""
