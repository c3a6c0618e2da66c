"""The package against the ``ride`` CLI: the same inputs give the same numbers, bit for bit.

The CLI prints JSON with round-trip digits (every f64 reads back as itself), so ``json.loads`` of
its output equals the package's dict exactly when both computed the same f64s.
"""
import csv
import io
import json
import math

import numpy as np
import pytest

import ride_comfort as rc
from conftest import ride_json, run_ride
from test_errors import as_keywords

SPECTRAL = [
    ({}, []),
    ({"band": "full"}, ["--band", "full"]),
    ({"band": (1.0, 20.0)}, ["--band", "1,20"]),
    ({"band": "full", "weighting": "wk"}, ["--band", "full", "--weighting", "wk"]),
    ({"weighting": "wd", "tol": 1e-6}, ["--weighting", "wd", "--tol", "1e-6"]),
    ({"road_class": "C", "speed_kmh": 50.0}, ["--road-class", "C", "--speed-kmh", "50"]),
    ({"gd0": 1e-4, "band": "full"}, ["--gd0", "1e-4", "--band", "full"]),
    ({"phi0": 2e-5, "waviness": 2.5}, ["--phi0", "2e-5", "--waviness", "2.5"]),
    ({"waviness": 2.5, "band": "full"}, ["--waviness", "2.5", "--band", "full"]),
]


def same(a, b, path="report"):
    """Exact equality of two JSON-like values, with the path of the first difference."""
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        assert list(a) == list(b), f"{path}: keys {list(a)} != {list(b)}"
        for k in a:
            same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, float) and isinstance(b, float), f"{path}: {a!r} vs {b!r}"
        assert a == b or (math.isnan(a) and math.isnan(b)), f"{path}: {a!r} != {b!r}"
    else:
        assert type(a) is type(b) and a == b, f"{path}: {a!r} != {b!r}"


@pytest.mark.parametrize("kwargs, flags", SPECTRAL)
def test_spectral_equals_the_cli(paper, kwargs, flags):
    same(paper.spectral(**kwargs), ride_json("spectral", *flags))


@pytest.mark.parametrize("preset", ["quarter-car", "seat-quarter-car", "driver-rigid-seat"])
def test_spectral_of_every_preset_equals_the_cli(preset):
    m = rc.Model.preset(preset)
    for kwargs, flags in SPECTRAL[:4]:
        args = ["spectral", "--preset", preset, *flags, "--format", "json"]
        proc = run_ride(*args, check=False)
        if proc.returncode == 0:
            same(m.spectral(**kwargs), json.loads(proc.stdout))
        else:
            # The same refusal (a road damper makes the full-band RMS of an acceleration
            # diverge): status 2 is an InputError, 1 a ComputationError.
            error = rc.InputError if proc.returncode == 2 else rc.ComputationError
            with pytest.raises(error) as e:
                m.spectral(**kwargs)
            assert str(e.value) == as_keywords(proc.stderr.splitlines()[0][len("error: ") :])


def test_spectral_with_params_equals_the_cli_with_set(paper):
    m = paper.with_params(k_tp=95000.0, c_st=250.0, m_h=6.0)
    flags = ["--set", "k_tp=95000", "--set", "c_st=250", "--set", "m_h=6"]
    same(m.spectral(band="full"), ride_json("spectral", "--band", "full", *flags))
    same(m.spectral(), ride_json("spectral", *flags))


def test_a_planned_model_gives_the_numbers_of_a_fresh_one(paper):
    # The plan is reused between calls (and between weightings): nothing it keeps changes a number.
    first = [paper.spectral(**kw) for kw, _ in SPECTRAL]
    again = [paper.spectral(**kw) for kw, _ in reversed(SPECTRAL)][::-1]
    fresh = [rc.Model.preset("paper-8dof").spectral(**kw) for kw, _ in SPECTRAL]
    for a, b, c in zip(first, again, fresh):
        same(a, b)
        same(a, c)


def test_model_file_equals_the_cli(repo, paper):
    path = repo / "data" / "paper-8dof.toml"
    if not path.exists():
        pytest.skip("no data/paper-8dof.toml")
    from_file = rc.Model.from_toml(path)
    same(from_file.spectral(band="full"), ride_json("spectral", "--model", str(path), "--band", "full"))
    same(from_file.spectral(band="full"), paper.spectral(band="full"))


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({"band": "full"}, ["--band", "full"]),
        ({"band": "full", "weighting": "wk"}, ["--band", "full", "--weighting", "wk"]),
        ({}, []),
        ({"road_class": "D", "speed_kmh": 60.0, "band": (1.0, 40.0)}, ["--road-class", "D", "--speed-kmh", "60", "--band", "1,40"]),
    ],
)
def test_gradient_equals_the_cli(paper, kwargs, flags):
    same(paper.gradient(**kwargs), ride_json("gradient", *flags))


@pytest.mark.parametrize("preset", ["paper-8dof", "quarter-car", "driver-rigid-seat"])
def test_modes_equal_the_cli(preset):
    same(rc.Model.preset(preset).modes(), ride_json("modes", "--preset", preset))


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


@pytest.mark.parametrize("method", ["direct", "modal"])
@pytest.mark.parametrize("weighting", [None, "wk"])
def test_frf_equals_the_cli_csv(paper, method, weighting):
    flags = ["--fmin", "0.1", "--fmax", "200", "--points", "500", "--method", method]
    if weighting:
        flags += ["--weighting", weighting]
    header, table = read_csv(run_ride("frf", *flags).stdout)
    f = table[:, 0]
    r = paper.frf(f, method=method, weighting=weighting)
    n = len(paper.dofs)
    # The CSV's numbers are shortest round-trip decimals: the CLI's f64s. Its magnitudes are
    # Rust's hypot of the same H, numpy's abs may differ from it in the last bit.
    np.testing.assert_allclose(np.abs(r.h), table[:, 1 : 1 + 2 * n : 2], rtol=4.5e-16, atol=0)
    np.testing.assert_allclose(np.angle(r.h, deg=True), table[:, 2 : 2 + 2 * n : 2], rtol=0, atol=1e-12)
    assert header[-2:] == ["stht_mag", "seat_mag"]
    # The ratio curves are computed by the same code as the CLI's: bit for bit.
    assert np.array_equal(r.stht, table[:, -2])
    assert np.array_equal(r.seat, table[:, -1])


def test_weighting_equals_the_cli_csv():
    _, table = read_csv(run_ride("weighting", "--curve", "wk", "--fmin", "0.1", "--fmax", "400", "--points", "300").stdout)
    w = rc.weighting("wk", table[:, 0])
    np.testing.assert_allclose(np.abs(w), table[:, 1], rtol=1e-15, atol=0)
    np.testing.assert_allclose(np.angle(w, deg=True), table[:, 2], rtol=0, atol=1e-12)


@pytest.mark.parametrize("preset", ["half-car-driver", "full-car-driver", "full-car-two-occupants"])
def test_vehicle_spectral_and_gradient_equal_the_cli(preset, tmp_path):
    # Several road inputs (issue 18): the package's dict is the CLI's JSON, bit for bit, with the
    # track coherence given by name or as a CSV file.
    table = tmp_path / "coherence.csv"
    table.write_text("n_cycles_per_m,coherence\n0.05,0.9\n0.5,0.4\n5,0.05\n")
    m = rc.Model.preset(preset)
    for coherence in ["identical", "independent", str(table)]:
        flags = ["--preset", preset, "--track-coherence", coherence, "--speed-kmh", "60"]
        same(
            m.spectral(speed_kmh=60.0, track_coherence=coherence, weighting="wk"),
            ride_json("spectral", *flags, "--weighting", "wk"),
        )
    same(
        m.gradient(speed_kmh=60.0, track_coherence=str(table), responses=["rel:st:cf"]),
        ride_json("gradient", "--preset", preset, "--track-coherence", str(table),
                  "--speed-kmh", "60", "--response", "rel:st:cf"),
    )


@pytest.mark.parametrize("preset", ["half-car-driver", "full-car-two-occupants"])
def test_vehicle_frf_at_speed_equals_the_cli_csv(preset):
    # Several road inputs (issue 18): the single-track transmissibility with the wheelbase delays,
    # as ride frf --speed-kmh writes it (its magnitudes Rust's hypot of the same H).
    flags = ["--preset", preset, "--speed-kmh", "60", "--fmin", "0.5", "--fmax", "40", "--points", "200"]
    header, table = read_csv(run_ride("frf", *flags).stdout)
    m = rc.Model.preset(preset)
    r = m.frf(table[:, 0], speed_kmh=60.0)
    n = len(m.dofs)
    assert header[1 : 1 + 2 * n : 2] == [f"{d}_mag" for d in m.dofs]
    np.testing.assert_allclose(np.abs(r.h), table[:, 1 : 1 + 2 * n : 2], rtol=4.5e-16, atol=0)
    np.testing.assert_allclose(np.angle(r.h, deg=True), table[:, 2 : 2 + 2 * n : 2], rtol=0, atol=1e-12)
