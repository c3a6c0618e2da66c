"""simulate, crosscheck, sobol, sweep and evaluate against the CLI: the same numbers, bit for bit."""
import csv
import io
import json
import warnings

import numpy as np
import pytest

import ride_comfort as rc
from conftest import ride_error, ride_json, run_ride
from test_cli import same
from test_errors import as_keywords

SIMULATE = [
    ({"excitation": "bump"}, ["--excitation", "bump"]),
    ({"excitation": "pothole", "depth": 0.03, "ramp": 0.05, "speed_kmh": 20.0}, ["--excitation", "pothole", "--depth", "0.03", "--ramp", "0.05", "--speed-kmh", "20"]),
    ({"excitation": "halfsine", "hold": "zoh", "fs": 500.0}, ["--excitation", "halfsine", "--hold", "zoh", "--fs", "500"]),
    ({"excitation": "sine", "frequency_hz": 4.0, "duration": 10.0, "settle": 2.0}, ["--excitation", "sine", "--frequency-hz", "4", "--duration", "10", "--settle", "2"]),
    ({"excitation": "road", "road_class": "D", "duration": 20.0, "weighting": "wk"}, ["--excitation", "road", "--road-class", "D", "--duration", "20", "--weighting", "wk"]),
    ({"excitation": "road", "road_class": "C", "duration": 8.0, "weighting": "wk", "weighting_method": "fft", "seed": 7}, ["--excitation", "road", "--road-class", "C", "--duration", "8", "--weighting", "wk", "--weighting-method", "fft", "--seed", "7"]),
]


def keyword_warnings(report):
    """The CLI's report with its warnings as the package words them (flags as keywords)."""
    if "warnings" in report:
        report["warnings"] = [as_keywords(w) for w in report["warnings"]]
    return report


def series_csv(path):
    rows = list(csv.reader(io.StringIO(path.read_text())))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("kwargs, flags", SIMULATE, ids=[k["excitation"] + str(i) for i, (k, _) in enumerate(SIMULATE)])
def test_simulate_equals_the_cli(paper, tmp_path, kwargs, flags):
    out = tmp_path / "series.csv"
    cli = keyword_warnings(ride_json("simulate", *flags, "--out", str(out)))
    r = paper.simulate(**kwargs)
    same(r["summary"], cli)
    header, table = series_csv(out)
    n = len(paper.dofs)
    assert np.array_equal(r["time_s"], table[:, 0])
    assert np.array_equal(r["road_m"], table[:, 1])
    assert np.array_equal(r["acceleration_m_s2"], table[:, 2 : 2 + n])
    if "weighting" in kwargs:
        assert header[2 + n] == "acc_w_h_m_s2"
        assert np.array_equal(r["weighted_acceleration_m_s2"], table[:, 2 + n :])
    else:
        assert "weighted_acceleration_m_s2" not in r
    assert r["acceleration_m_s2"].shape == (len(table), n) and r["acceleration_m_s2"].dtype == np.float64
    short = paper.simulate(**kwargs, series=False)
    assert list(short) == ["summary"]
    same(short["summary"], cli)


def test_simulate_a_profile_from_text_or_path(paper, repo, tmp_path):
    path = next((repo / "data" / "profiles").glob("*.csv"))
    cli = keyword_warnings(ride_json("simulate", "--excitation", "profile", "--profile", str(path)))
    same(paper.simulate("profile", profile=path)["summary"], cli)
    text = paper.simulate("profile", profile=path.read_text(), series=False)["summary"]
    # The text's origin is "<string>" where the CLI names the file; every number is the same.
    assert text["rms_acceleration_m_s2"] == cli["rms_acceleration_m_s2"]


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        # A weighting whose band limit is above the Nyquist frequency of the filtered series.
        ({"excitation": "bump", "weighting": "wk", "fs": 100.0, "oversample": 1}, ["--excitation", "bump", "--weighting", "wk", "--fs", "100", "--oversample", "1"]),
        # A record far longer than the profile's passage.
        ({"excitation": "profile", "profile": "data/profiles/sample-road.csv", "duration": 60.0}, ["--excitation", "profile", "--profile", "data/profiles/sample-road.csv", "--duration", "60"]),
    ],
)
def test_simulate_warnings_are_python_warnings(paper, repo, monkeypatch, kwargs, flags):
    monkeypatch.chdir(repo)
    cli_warnings = ride_json("simulate", *flags)["warnings"]
    assert cli_warnings
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = paper.simulate(**kwargs, series=False)
    assert [str(w.message) for w in caught] == r["summary"]["warnings"]
    assert r["summary"]["warnings"] == [as_keywords(w) for w in cli_warnings]
    assert all(issubclass(w.category, UserWarning) for w in caught)


@pytest.mark.parametrize(
    "call, cli",
    [
        (lambda m: m.simulate("bump", ramp=0.3), ["simulate", "--excitation", "bump", "--ramp", "0.3"]),
        (lambda m: m.simulate("bump", fs=0.5), ["simulate", "--excitation", "bump", "--fs", "0.5"]),
        (lambda m: m.simulate("bump", height=-1.0), ["simulate", "--excitation", "bump", "--height", "-1"]),
        (lambda m: m.simulate("road"), ["simulate", "--excitation", "road"]),
        (lambda m: m.simulate("sine", duration=5.0, settle=6.0), ["simulate", "--excitation", "sine", "--duration", "5", "--settle", "6"]),
        (lambda m: m.crosscheck("E", speed_kmh=80.0, fs=0.1), ["crosscheck", "--road-class", "E", "--speed-kmh", "80", "--fs", "0.1"]),
        (lambda m: rc.sobol(m, ["k_zz"], band="full"), ["sobol", "--params", "k_zz", "--spread", "0.2", "spectral", "--band", "full"]),
        (lambda m: rc.sobol(m, ["k_tp"], spread=1.5), ["sobol", "--params", "k_tp", "--spread", "1.5", "spectral"]),
        (lambda m: rc.sweep(m, "k_tp", (1.0, 1.0, 5)), ["sweep", "--param", "k_tp", "--from", "1", "--to", "1", "--steps", "5", "spectral"]),
    ],
)
def test_time_and_study_refusals_say_what_the_cli_says(paper, call, cli):
    status, message = ride_error(*cli)
    assert status == 2
    with pytest.raises(rc.InputError) as e:
        call(paper)
    assert str(e.value) == as_keywords(message)


def test_simulate_refuses_what_the_excitation_does_not_use(paper):
    with pytest.raises(rc.InputError, match="^height: not used by excitation sine$"):
        paper.simulate("sine", height=0.1)
    with pytest.raises(rc.InputError, match="^road_class: not used by excitation bump$"):
        paper.simulate("bump", road_class="E")
    with pytest.raises(rc.InputError, match="unknown excitation; allowed: bump, pothole"):
        paper.simulate("speedbump")
    with pytest.raises(rc.InputError, match="^hold x: unknown hold; allowed: foh, zoh$"):
        paper.simulate("bump", hold="x")
    with pytest.raises(rc.InputError, match="profile: required"):
        paper.simulate("profile")


CROSSCHECK = [
    ({"road_class": "E", "speed_kmh": 80.0, "duration": 60.0}, ["--road-class", "E", "--speed-kmh", "80", "--duration", "60"]),
    ({"road_class": "D", "speed_kmh": 50.0, "duration": 40.0, "hold": "zoh", "weighting": "wk", "band": (1.0, 40.0)}, ["--road-class", "D", "--speed-kmh", "50", "--duration", "40", "--hold", "zoh", "--weighting", "wk", "--band", "1,40"]),
]


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("kwargs, flags", CROSSCHECK)
def test_crosscheck_equals_the_cli(paper, kwargs, flags):
    same(paper.crosscheck(**kwargs), keyword_warnings(ride_json("crosscheck", *flags)))


def test_crosscheck_psd_equals_the_cli_psd_out(paper, tmp_path):
    out = tmp_path / "psd.csv"
    flags = ["--road-class", "E", "--speed-kmh", "80", "--duration", "30", "--psd-out", str(out), "--welch-segment", "1024"]
    cli = keyword_warnings(ride_json("crosscheck", *flags))
    r = paper.crosscheck("E", speed_kmh=80.0, duration=30.0, welch_segment=1024)
    psd = r.pop("psd")
    same(r, cli)
    header, table = series_csv(out)
    assert list(psd) == header
    for k, name in enumerate(header):
        if name == "in_band":
            assert np.array_equal(psd[name], table[:, k] == 1.0)
        else:
            assert np.array_equal(psd[name], table[:, k]), name


def test_sobol_equals_the_cli(paper):
    cli = study_json("sobol", "--params", "k_tp,c_st,m_h", "--spread", "0.2", "--samples", "256", "spectral", "--band", "full")
    same(rc.sobol(paper, ["k_tp", "c_st", "m_h"], spread=0.2, samples=256, band="full"), cli)


def test_sobol_with_distributions_and_a_simulate_analysis_equals_the_cli(paper, tmp_path):
    table = tmp_path / "d.toml"
    table.write_text('[k_tp]\nkind = "uniform"\nlow = 80000.0\nhigh = 100000.0\n\n[c_st]\nkind = "normal"\nmean = 200.0\nsd = 20.0\n')
    cli = study_json("sobol", "--params", "k_tp,c_st", "--distributions", str(table), "--samples", "64", "--bootstrap", "50", "simulate", "--excitation", "bump")
    d = {"k_tp": {"kind": "uniform", "low": 80000.0, "high": 100000.0}, "c_st": {"kind": "normal", "mean": 200.0, "sd": 20.0}}
    ours = rc.sobol(paper, ["k_tp", "c_st"], distributions=d, samples=64, bootstrap=50, analysis="simulate", excitation="bump")
    same(ours, cli)


def study_json(*args):
    """A study's JSON: ``--format json`` is the study's flag, before its analysis."""
    return json.loads(run_ride(args[0], "--format", "json", "--quiet", *args[1:]).stdout)


def test_sweep_equals_the_cli(paper):
    cli = study_json("sweep", "--param", "k_tp", "--from", "80000", "--to", "100000", "--steps", "7", "spectral", "--band", "full")
    same(rc.sweep(paper, "k_tp", (80000.0, 100000.0, 7), band="full"), cli)
    cli = study_json("sweep", "--param", "c_st", "--from", "100", "--to", "400", "--steps", "4", "simulate", "--excitation", "pothole")
    same(rc.sweep(paper, "c_st", (100.0, 400.0, 4), analysis="simulate", excitation="pothole"), cli)


def test_vehicle_sweep_equals_the_cli():
    # Issue 18 point 5: a study's simulate analysis of a vehicle, each contact on its own road.
    m = rc.Model.preset("half-car-driver")
    cli = study_json("sweep", "--param", "k_s_f", "--from", "20000", "--to", "30000", "--steps", "2", "simulate", "--preset", "half-car-driver", "--excitation", "bump", "--response", "force:k_u_r")
    same(rc.sweep(m, "k_s_f", (20000.0, 30000.0, 2), analysis="simulate", excitation="bump", responses=["force:k_u_r"]), cli)


def test_evaluate_equals_the_model_at_each_set(paper):
    rng = np.random.default_rng(3)
    sets = np.column_stack([rng.uniform(8e4, 1e5, 50), rng.uniform(150, 250, 50)])
    names, values = rc.evaluate(paper, ["k_tp", "c_st"], sets, band="full")
    assert names[:2] == ["rms_h", "rms_ut"] and names[-2:] == ["seat", "stht"]
    assert values.shape == (50, len(names)) and values.dtype == np.float64
    for row, (k, c) in zip(values, sets):
        r = paper.with_params(k_tp=k, c_st=c).spectral(band="full")
        expected = list(r["rms_acceleration_m_s2"].values()) + [r["seat"], r["stht"]]
        assert np.array_equal(row, expected)
    # A band-limited analysis runs the quadrature per set: the same numbers as spectral too.
    _, v = rc.evaluate(paper, ["k_tp"], sets[:3, :1], band=(1.0, 20.0))
    for row, k in zip(v, sets[:3, 0]):
        r = paper.with_params(k_tp=k).spectral(band=(1.0, 20.0))
        assert np.array_equal(row[:8], list(r["rms_acceleration_m_s2"].values()))
    with pytest.raises(rc.InputError, match="3 columns for 2 parameters"):
        rc.evaluate(paper, ["k_tp", "c_st"], np.ones((4, 3)))
    with pytest.raises(TypeError, match="unexpected keyword argument 'bnd'"):
        rc.evaluate(paper, ["k_tp"], np.ones((1, 1)), bnd="full")


def test_a_crosscheck_without_a_road_level_names_the_same_three_fields_as_the_cli(paper):
    # The CLI names every missing required flag at once (clap, before the library: issue 16); the
    # package has no argument parser in front of the library, whose message names the same three.
    status, message = ride_error("crosscheck", "--speed-kmh", "80")
    assert status == 2
    assert all(f in message for f in ("--road-class", "--gd0", "--phi0"))
    with pytest.raises(rc.InputError) as e:
        paper.crosscheck(speed_kmh=80.0)
    text = str(e.value)
    assert all(f in text for f in ("road_class", "gd0", "phi0")) and "road level" in text


VEHICLE_TIME = [
    ("half-car-driver", {"excitation": "bump"}, ["--excitation", "bump"]),
    # Issue 18 point 5: responses of a vehicle, each tire on its own contact's road.
    ("half-car-driver", {"excitation": "bump", "responses": ["force:k_u_r", "rel:car.z:u_f"]}, ["--excitation", "bump", "--response", "force:k_u_r", "--response", "rel:car.z:u_f"]),
    ("full-car-driver", {"excitation": "road", "road_class": "D", "duration": 20.0, "track_coherence": "independent"}, ["--excitation", "road", "--road-class", "D", "--duration", "20", "--track-coherence", "independent"]),
]


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("preset, kwargs, flags", VEHICLE_TIME)
def test_vehicle_simulate_equals_the_cli(tmp_path, preset, kwargs, flags):
    # Issue 18 point 4: several road contacts, one input each; the package's dicts are the CLI's.
    m = rc.Model.preset(preset)
    out = tmp_path / "series.csv"
    cli = keyword_warnings(ride_json("simulate", "--preset", preset, *flags, "--out", str(out)))
    r = m.simulate(**kwargs)
    same(r["summary"], cli)
    assert len(r["summary"]["contacts"]) == (2 if preset == "half-car-driver" else 4)
    _, table = series_csv(out)
    n = len(m.dofs)
    assert np.array_equal(r["road_m"], table[:, 1])
    assert np.array_equal(r["acceleration_m_s2"], table[:, 2 : 2 + n])


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("coherence", ["identical", "independent"])
def test_vehicle_crosscheck_equals_the_cli(coherence):
    m = rc.Model.preset("full-car-driver")
    flags = ["--road-class", "E", "--speed-kmh", "80", "--duration", "60", "--track-coherence", coherence]
    cli = keyword_warnings(ride_json("crosscheck", "--preset", "full-car-driver", *flags))
    r = m.crosscheck("E", speed_kmh=80.0, duration=60.0, track_coherence=coherence)
    same(r, cli)
    assert r["track_coherence"] == coherence
