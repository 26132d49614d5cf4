"""The disk cache of a calibration on given points (issue 20 §4): same result, no second fit, off when asked."""

from __future__ import annotations

import numpy as np
import pytest

import stiffness.calibrated as calibrated
from stiffness.maps import Wall

POINTS = (np.array([-40.0, -125.0, -210.0]), np.array([-6.0, -6.0, -6.0]), np.array([2400.0, 4800.0, 2400.0]))


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("THINWALL_CACHE_DIR", str(tmp_path))
    return tmp_path


@pytest.mark.slow   # a real plate calibration: ~1-3 s
def test_a_second_calibration_is_read_back_and_not_fitted(cache, monkeypatch):
    first = calibrated.calibrated_map(Wall(), points=POINTS, mesh_size_mm=25.0).calibration
    assert len(list(cache.rglob("*.pkl"))) == 1

    def no_fit(*args, **kwargs):
        raise AssertionError("fitted again")

    monkeypatch.setattr(calibrated, "calibrate_plate", no_fit)
    again = calibrated.calibrated_map(Wall(), points=POINTS, mesh_size_mm=25.0).calibration
    assert again.parameters == first.parameters and again.warnings == first.warnings
    np.testing.assert_array_equal(again.predicted_N_per_mm, first.predicted_N_per_mm)
    # other points are another entry: fitted (here: refused by the stub)
    with pytest.raises(AssertionError, match="fitted again"):
        calibrated.calibrated_map(Wall(), points=(POINTS[0], POINTS[1], POINTS[2] * 1.01), mesh_size_mm=25.0)


def test_the_cache_key_follows_every_input():
    key = calibrated._cache_key(Wall(), *POINTS, free=None)
    assert key == calibrated._cache_key(Wall(), *(p.copy() for p in POINTS), free=None)
    assert key != calibrated._cache_key(Wall(thickness_mm=9.0), *POINTS, free=None)
    assert key != calibrated._cache_key(Wall(), *POINTS, free=("modulus_scale",))
    assert key != calibrated._cache_key(Wall(), POINTS[0], POINTS[1] - 1.0, POINTS[2], free=None)


@pytest.mark.slow   # two real plate calibrations
def test_a_corrupt_entry_is_fitted_again_and_off_disables(cache, monkeypatch):
    calibrated.calibrated_map(Wall(), points=POINTS, mesh_size_mm=25.0)
    (entry,) = cache.rglob("*.pkl")
    entry.write_bytes(b"not a pickle")
    result = calibrated.calibrated_map(Wall(), points=POINTS, mesh_size_mm=25.0).calibration
    assert result.parameters["modulus_scale"] > 0
    monkeypatch.setenv("THINWALL_CACHE_DIR", "off")
    calls = []
    real = calibrated.calibrate_plate
    monkeypatch.setattr(calibrated, "calibrate_plate", lambda *a, **k: calls.append(1) or real(*a, **k))
    calibrated.calibrated_map(Wall(), points=POINTS, mesh_size_mm=25.0)
    assert calls == [1]
