"""Intervals that cover (issue 20 §2): group jackknife+, the physics discrepancy band, the labels.

Three ways: limits (noise-free data from the model itself collapse the
jackknife+ to the prediction; a constant bias is removed exactly by the
band), coverage on synthetic data drawn from a known model (binomial
tolerance stated), and Table 6.3's leave-one-force-out coverage counted over
all 60 held-out points.
"""

from dataclasses import replace

import numpy as np
import pytest

from sle_models import MeasuredSLE, predict_sle
from sle_models.benchmark import BenchmarkResult, run_benchmark
from sle_models.intervals import (NOMINAL_MIN_COVERAGE, discrepancy_band, interval_label,
                                  jackknife_plus_interval, predict_with_interval)


def _ours_table(case, forces, sd, rng, alpha=80.0, beta=0.7):
    x = np.tile(case.x_mm, len(forces))
    f = np.repeat(forces, case.x_mm.size)
    k = case.stiffness.stiffness_N_per_mm(x, case.y_mm)
    return MeasuredSLE(x_mm=x, support_force_N=f, sle_mm=(alpha - beta * f) / k + sd * rng.standard_normal(f.size))


def test_jackknife_plus_of_noise_free_model_data_is_the_prediction(probe_case):
    """Data exactly from ours-shape's form: every leave-one-force-out residual is 0, so is the width."""
    table = _ours_table(probe_case, [0.0, 50.0, 100.0, 150.0, 200.0], 0.0, np.random.default_rng(0))
    case = replace(probe_case, measured_sle=table.without(100.0))
    low, high, text = jackknife_plus_interval("ours-shape", case, 100.0)
    pred = predict_sle("ours-shape", case, 100.0).sle_mm
    np.testing.assert_allclose(low, pred, atol=1e-12)
    np.testing.assert_allclose(high, pred, atol=1e-12)
    assert "jackknife+" in text and "48 leave-one-force-out residuals" in text


#: Trials; with a correct interval the fraction inside is binomial, sd = sqrt(p(1-p)/n) = 0.015 at
#: p = 0.95, n = 200; the jackknife+ guarantees only 1 - 2 alpha = 90 % (Barber et al. 2021, Thm 1),
#: so the test asks for >= 90 % - 3 sd, which a correct implementation misses with p < 2e-3.
TRIALS = 200


def test_jackknife_plus_covers_a_held_out_force_on_data_from_a_known_model(probe_case):
    rng = np.random.default_rng(2021)
    forces = np.array([0.0, 40.0, 80.0, 120.0, 160.0])
    inside = 0
    for _ in range(TRIALS):
        table = _ours_table(probe_case, forces, 0.005, rng)
        held = rng.choice(forces)
        case = replace(probe_case, measured_sle=table.without(held))
        j = rng.integers(probe_case.x_mm.size)
        pred = predict_with_interval("ours-shape", case, held)
        new = (80 - 0.7 * held) / probe_case.stiffness.stiffness_N_per_mm(probe_case.x_mm[j], -6.0) \
            + 0.005 * rng.standard_normal()
        inside += pred.sle_low_mm[j] <= new <= pred.sle_high_mm[j]
    assert inside / TRIALS >= 0.90 - 3 * np.sqrt(0.95 * 0.05 / TRIALS)


def test_discrepancy_band_removes_a_constant_bias_and_uses_the_conformal_rank():
    pred = np.array([0.1, 0.2])
    low, high, text = discrepancy_band(pred, np.full(30, -0.05))
    np.testing.assert_allclose(low, pred - 0.05) and np.testing.assert_allclose(high, pred - 0.05)
    r = np.arange(1, 20, dtype=float)  # 19 points: rank ceil(0.95 * 20) = 19 -> the largest |r - median|
    low, high, _ = discrepancy_band(np.zeros(1), r)
    assert high[0] - np.median(r) == pytest.approx(9.0) and low[0] == pytest.approx(1.0)
    low, _, text = discrepancy_band(np.zeros(1), r[:18])  # 18 points cannot give a 95 % band
    assert np.isnan(low[0]) and "too few" in text
    assert "not an input uncertainty" in discrepancy_band(pred, np.full(30, 0.0))[2]


def test_only_intervals_that_cover_are_called_95_percent():
    assert interval_label(0.93, 60).startswith("95 %")
    assert interval_label(NOMINAL_MIN_COVERAGE, 60).startswith("95 %")
    text = interval_label(0.87, 60)
    assert not text.startswith("95") and "covers 87 % of 60" in text
    assert "not measured" in interval_label(float("nan"), 0)


def test_points_without_an_interval_count_as_outside(probe_case):
    result = run_benchmark(probe_case, models=["ours-shape"], intervals=True, validations=("leave-one-out",))
    pts = result.interval_points.copy()
    pts.loc[pts.index[:10], ["sle_low_mm", "sle_high_mm"]] = np.nan
    cut = BenchmarkResult(forces_N=result.forces_N, validations=result.validations, scores=result.scores,
                          points=result.points, identified_models=result.identified_models,
                          settings=result.settings, interval_points=pts)
    row = cut.coverage().iloc[0]
    assert row.n_with_interval == 50 and row.n_points == 60
    assert row.coverage == pytest.approx((pts.inside & pts.sle_low_mm.notna()).sum() / 60)


def test_table_6_3_leave_one_force_out_coverage(probe_case):
    """Regression on Table 6.3 (the numbers the README quotes): every one of the 60 held-out points
    gets an interval; NPM 56/60 with about 38 um half-width, ours-shape 52/60 (labelled with its 87 %,
    not '95 %'). Issue 20's independent check expected NPM 94-98 %, ours-shape 98 %: NPM is one
    point short of 94 %, ours-shape 11 points short; the jackknife+ is kept as it is (no tuning)."""
    result = run_benchmark(probe_case, models=["npm", "ours-shape", "static"], intervals=True,
                           validations=("leave-one-out",))
    cov = result.coverage().set_index("model")
    assert (cov.n_with_interval == 60).all()
    assert cov.loc["npm", "n_inside"] == 56 and cov.loc["ours-shape", "n_inside"] == 52
    assert 0.030 < cov.loc["npm", "mean_halfwidth_mm"] < 0.045
    assert cov.loc["npm", "label"].startswith("95 %")
    assert cov.loc["ours-shape", "label"] == "covers 87 % of 60 held out (nominal 95 %)"
    assert cov.loc["static", "coverage"] >= 0.9  # the band carries the static model's -80 um bias
