"""forcecoef.curved: linear vs Kienzle (AIC) and quadratic (F-test) models of the mean force in feed."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import calibration_data
from forcecoef import fit_trial_table
from forcecoef.curved import compare_feed_models

FEEDS = np.array([0.025, 0.05, 0.075, 0.1, 0.125, 0.15])


def group(forces):
    return SimpleNamespace(feeds_mm_per_tooth=FEEDS, mean_forces_N=np.column_stack(forces))


def test_power_law_data_prefer_kienzle_and_recover_m():
    rng = np.random.default_rng(3)
    noise = rng.normal(0.0, 0.2, (3, FEEDS.size))          # 0.2 N on forces of 50-400 N
    power = [900.0 * FEEDS ** 0.7 + noise[0], -400.0 * FEEDS ** 0.6 + noise[1],
             150.0 * FEEDS ** 0.8 + noise[2]]
    result = compare_feed_models(group(power))
    assert [c.preferred for c in result] == ["kienzle"] * 3
    # m = 1 - p; with 0.2 N noise it stays within 0.017 of the truth over the seeds 0-19 (and
    # Kienzle wins on every axis of every one of them): 0.02 allowed
    assert [c.kienzle_m for c in result] == pytest.approx([0.3, 0.4, 0.2], abs=0.02)


def test_linear_data_prefer_the_line():
    rng = np.random.default_rng(4)
    noise = rng.normal(0.0, 0.2, (3, FEEDS.size))
    linear = [40.0 + 1200.0 * FEEDS + noise[0], -20.0 - 400.0 * FEEDS + noise[1],
              5.0 + 300.0 * FEEDS + noise[2]]
    result = compare_feed_models(group(linear))
    assert [c.preferred for c in result] == ["linear"] * 3
    assert all(c.quadratic_p > 0.001 for c in result)


def test_quadratic_p_is_the_fit_curvature_test():
    result = fit_trial_table(calibration_data.recordings_path() / "trials.csv")
    for fit in result.fits:
        comparison = compare_feed_models(fit.diagnostics)
        np.testing.assert_allclose([c.quadratic_p for c in comparison], fit.diagnostics.curvature_p,
                                   rtol=1e-8)
    records = result.feed_models()
    assert len(records) == 4 * 3 and {r["preferred"] for r in records} == {"linear"}
