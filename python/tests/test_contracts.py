"""dtype, shape and layout contracts of every array in and out; what a model reports of itself."""
import numpy as np
import pytest

import ride_comfort as rc


def test_frf_shapes_dtypes_and_zero_copy_input(paper):
    f = np.logspace(-1, 2, 257)
    r = paper.frf(f)
    assert r.h.dtype == np.complex128 and r.h.shape == (257, 8) and r.h.flags.c_contiguous
    assert not r.h.flags.writeable  # a result; stht and seat are computed from it when read
    assert r.stht.dtype == np.float64 and r.stht.shape == (257,)
    assert r.seat.dtype == np.float64 and r.seat.shape == (257,)
    assert r.frequencies_hz is f  # a contiguous float64 array is read in place and handed back
    assert r.dofs == paper.dofs and len(r) == 257
    assert np.asarray(r) is r.h
    assert np.asarray(r, dtype=np.complex64).dtype == np.complex64
    # H(0) = 1 for every DOF; STHT and SEAT are ratios of |H|.
    h0 = paper.frf([0.0]).h
    np.testing.assert_allclose(h0, np.ones((1, 8)), rtol=1e-12)
    np.testing.assert_allclose(r.stht, np.abs(r.h[:, 0]) / np.abs(r.h[:, 4]), rtol=1e-15)
    np.testing.assert_allclose(r.seat, np.abs(r.h[:, 4]) / np.abs(r.h[:, 5]), rtol=1e-15)


def test_frf_accepts_lists_integers_and_strided_arrays(paper):
    f = np.logspace(-1, 2, 101)
    base = paper.frf(f).h
    assert np.array_equal(paper.frf(list(f)).h, base)
    assert np.array_equal(paper.frf(f[::2]).h, base[::2])
    assert np.array_equal(paper.frf(np.array([1, 2, 3])).h, paper.frf([1.0, 2.0, 3.0]).h)
    assert np.array_equal(paper.frf(f.astype(np.float32)).h, paper.frf(f.astype(np.float32).astype(float)).h)
    empty = paper.frf(np.array([]))
    assert empty.h.shape == (0, 8) and empty.stht.shape == (0,)


def test_a_long_grid_shared_between_threads_gives_the_numbers_of_short_ones(paper):
    # 70 000 points are shared between rayon's threads; 10 000 are computed by one.
    f = np.logspace(-2, 3, 70_000)
    whole = paper.frf(f)
    parts = [paper.frf(f[i : i + 10_000]) for i in range(0, len(f), 10_000)]
    assert np.array_equal(whole.h, np.concatenate([p.h for p in parts]))
    assert np.array_equal(whole.stht, np.concatenate([p.stht for p in parts]))
    weighted = paper.frf(f, weighting="wk").h
    assert np.array_equal(weighted, np.concatenate([paper.frf(f[i : i + 10_000], weighting="wk").h for i in range(0, len(f), 10_000)]))


def test_frf_weighting_multiplies_h_and_keeps_the_ratios(paper):
    f = np.logspace(-1, 2, 50)
    plain = paper.frf(f)
    weighted = paper.frf(f, weighting="wk")
    w = rc.weighting("wk", f)
    np.testing.assert_allclose(weighted.h, plain.h * w[:, None], rtol=1e-14)
    np.testing.assert_allclose(weighted.stht, plain.stht, rtol=1e-13)
    assert np.array_equal(paper.frf(f, weighting="none").h, plain.h)


def test_modal_and_direct_agree(paper):
    f = np.logspace(-2, 3, 400)
    np.testing.assert_allclose(paper.frf(f, method="modal").h, paper.frf(f).h, rtol=1e-9)


def test_models_without_roles_have_no_ratio_curves():
    qc = rc.Model.preset("quarter-car")
    assert qc.roles == {"head": None, "seat_surface": None, "seat_base": None}
    r = qc.frf([1.0, 2.0])
    assert r.stht is None and r.seat is None and r.h.shape == (2, len(qc.dofs))
    s = qc.spectral(band="full")
    assert s["seat"] is None and s["stht"] is None and s["comfort"] is None


def test_weighting_values(paper):
    w = rc.weighting("wk", np.array([1.0, 6.3, 0.0]))
    assert w.dtype == np.complex128 and w.shape == (3,)
    # DESIGN.md: |Wk| is 0.482 at 1 Hz and peaks near 1.054 at 6.3 Hz (ISO 8041-1 K included).
    assert abs(abs(w[0]) - 0.482) < 5e-4 and abs(abs(w[1]) - 1.054) < 5e-3 and w[2] == 0
    assert np.array_equal(rc.weighting("WK", [1.0]), rc.weighting("wk", [1.0]))


def test_model_description(paper):
    assert paper.name == "paper-8dof"
    assert paper.dofs == ["h", "ut", "lt", "tp", "st", "cf", "s", "u"]
    assert list(paper.parameters)[:3] == ["m_h", "m_ut", "m_lt"]
    assert paper.units["m_h"] == "kg" and paper.units["k_h"] == "N/m"
    assert paper.roles == {"head": "h", "seat_surface": "st", "seat_base": "cf"}
    assert "paper-8dof" in repr(paper) and "8 DOFs" in repr(paper)
    assert rc.presets() == [
        "paper-8dof",
        "quarter-car",
        "seat-quarter-car",
        "driver-rigid-seat",
        "half-car-driver",
        "full-car-driver",
        "full-car-two-occupants",
    ]
    assert isinstance(rc.__version__, str)


def test_matrices_and_state_space_layout(paper):
    mats = paper.matrices()
    assert len(mats) == 4 and len(list(mats)) == 4
    for a, shape in zip(mats, [(8, 8), (8, 8), (8, 8), (8,)]):
        assert a.dtype == np.float64 and a.shape == shape
    ss = paper.state_space()
    assert [x.shape for x in ss] == [(16, 16), (16, 1), (8, 16), (8, 1)]
    assert all(x.dtype == np.float64 for x in ss)
    assert ss.outputs == paper.dofs


def test_spectral_report_types(paper):
    r = paper.spectral(band="full")
    assert list(r["rms_acceleration_m_s2"]) == paper.dofs
    assert isinstance(r["frequency_evaluations"], int) and r["converged"] is True
    assert r["band_hz"] == "full" and r["weighting"] == "none"
    assert paper.spectral(band=(0.5, 80.0)) == paper.spectral() == paper.spectral(band="0.5,80")
    assert paper.spectral(road_class="E") == paper.spectral()


VEHICLES = ["half-car-driver", "full-car-driver", "full-car-two-occupants"]


@pytest.mark.parametrize("name", [p for p in rc.presets() if p not in VEHICLES])
def test_every_preset_has_the_static_transmissibility_one(name):
    m = rc.Model.preset(name)
    np.testing.assert_allclose(m.frf([0.0]).h, np.ones((1, len(m.dofs))), rtol=1e-12)


@pytest.mark.parametrize("name", VEHICLES)
def test_vehicle_presets_take_the_multi_input_route_where_the_package_has_one(name):
    # Several road contacts (issue 18): spectral and gradient take them with the wheelbase delays
    # and the track coherence (held equal to the CLI in test_cli.py); frf needs the speed (the
    # wheelbase delays) and refuses them without it naming why, never treating them as one input.
    m = rc.Model.preset(name)
    with pytest.raises(rc.InputError, match="road contacts.*speed_kmh|speed_kmh.*road contacts"):
        m.frf([1.0])
    assert m.frf([0.0], speed_kmh=60.0).h.shape == (1, len(m.dofs))
    with pytest.raises(rc.InputError, match="speed_kmh"):
        rc.Model.preset("paper-8dof").frf([1.0], speed_kmh=60.0)
    r = m.spectral(track_coherence="independent")
    assert "several road inputs" in r["integration"] and r["converged"]
    with pytest.raises(rc.InputError, match="no closed form"):
        m.gradient(band="full")
    with pytest.raises(rc.InputError, match="track_coherence"):
        m.spectral(track_coherence="no-such-file.csv")


