"""95 % intervals (sle_models.intervals), the ours-shape model, and the generalised benchmark.

Three ways: the analytical limit (the in-sample NPM interval is the textbook
polynomial prediction interval; ours-shape's is the textbook linear one),
invariants (monotonic SLE in Fs, intervals widen as measurements are removed),
and coverage on synthetic data drawn from a known model.
"""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import stats

from sle_models import MeasuredSLE, predict_sle
from sle_models.benchmark import run_benchmark
from sle_models.intervals import (InputUncertainty, column_fit_covariance, identified_halfwidth_mm,
                                  predict_with_interval, t_quantile)
from sle_models.ours import identify_ours_shape


def test_t_quantile_is_students_t():
    assert t_quantile(0.95, 9) == pytest.approx(stats.t.ppf(0.975, 9), rel=1e-10)
    assert np.isnan(t_quantile(0.95, 0))


def test_in_sample_npm_interval_is_the_polynomial_prediction_interval(probe_case, table_6_3):
    """With one column per force and Fs identified, SLE = parabola: var = s^2 (1 + v (V^T V)^-1 v)."""
    pred = predict_with_interval("npm", probe_case, 120.0, method="parametric")
    s2, dof, inv = column_fit_covariance(table_6_3, 2)
    i = list(table_6_3.forces_N).index(120.0)
    v = np.vander(probe_case.x_mm, 3)
    expected = t_quantile(0.95, dof) * np.sqrt(s2 * (1 + np.einsum("ni,ij,nj->n", v, inv[i], v)))
    # tolerance: central differences of a function linear in the coefficients are exact to rounding
    np.testing.assert_allclose(pred.sle_high_mm - pred.sle_mm, expected, rtol=1e-6)
    np.testing.assert_allclose(pred.sle_mm - pred.sle_low_mm, expected, rtol=1e-6)
    assert dof == 60 - 5 * 3


def test_ours_shape_interval_is_the_linear_prediction_interval(probe_case, table_6_3):
    pred = predict_with_interval("ours-shape", probe_case, 200.0, method="parametric")
    k = probe_case.stiffness.stiffness_N_per_mm(table_6_3.x_mm, -6.0)
    X = np.column_stack([1 / k, -table_6_3.support_force_N / k])
    theta = np.linalg.lstsq(X, table_6_3.sle_mm, rcond=None)[0]
    s2 = np.sum((table_6_3.sle_mm - X @ theta) ** 2) / (X.shape[0] - 2)
    kq = probe_case.stiffness.stiffness_N_per_mm(probe_case.x_mm, -6.0)
    v = np.column_stack([1 / kq, -200.0 / kq])
    half = stats.t.ppf(0.975, X.shape[0] - 2) * np.sqrt(s2 * (1 + np.einsum("ni,ij,nj->n", v,
                                                                             np.linalg.inv(X.T @ X), v)))
    np.testing.assert_allclose(pred.sle_high_mm - pred.sle_mm, half, rtol=1e-9)
    np.testing.assert_allclose(pred.sle_mm, v @ theta, rtol=1e-12)


def test_models_without_interval_are_nan_and_say_why(probe_case):
    pred = predict_with_interval("npm", probe_case, 120.0, options={"cutting_force": "epm"}, method="parametric")
    assert np.all(np.isnan(pred.sle_low_mm)) and "no interval" in pred.interval
    plain = predict_sle("static", probe_case, 0.0)
    assert np.all(np.isnan(plain.sle_low_mm)) and not plain.has_interval
    assert "sle_low_mm" not in plain.to_frame().columns  # today's tables keep their columns


def test_physics_band_grows_with_the_coefficient_uncertainty(probe_case):
    """The static force is linear in the coefficients: the band is |d SLE/d Ktc| times the half-width."""
    a = predict_with_interval("static", probe_case, 60.0, method="inputs", uncertainty=InputUncertainty(
        coefficient_halfwidth={"ktc": 10.0}, stiffness_relative_halfwidth=0.0))
    b = predict_with_interval("static", probe_case, 60.0, method="inputs", uncertainty=InputUncertainty(
        coefficient_halfwidth={"ktc": 20.0}, stiffness_relative_halfwidth=0.0))
    np.testing.assert_allclose(b.sle_high_mm - b.sle_mm, 2 * (a.sle_high_mm - a.sle_mm), rtol=1e-6)
    assert "ktc" in a.interval


def test_frequency_band_contains_the_shifted_prediction(probe_case_frf):
    pred = predict_with_interval("frequency", probe_case_frf, 120.0, method="inputs",
                                 uncertainty=InputUncertainty(stiffness_relative_halfwidth=0.0))
    shifted = replace(probe_case_frf, frf=tuple(replace(f, natural_frequency_Hz=f.natural_frequency_Hz * 1.1)
                                                for f in probe_case_frf.frf))
    moved = predict_sle("frequency", shifted, 120.0).sle_mm
    assert np.all((moved >= pred.sle_low_mm - 1e-12) & (moved <= pred.sle_high_mm + 1e-12))


@pytest.fixture(scope="module")
def probe_case_frf(probe_case):
    from stiffness import ModalFRF

    frf = tuple(ModalFRF.single_mode(900.0, 0.03, float(k)) for k in
                probe_case.stiffness.stiffness_N_per_mm(probe_case.x_mm, -6.0))
    return replace(probe_case, frf=frf)


@settings(deadline=None, max_examples=15)
@given(f1=st.floats(0.0, 400.0), f2=st.floats(0.0, 400.0))
def test_ours_shape_falls_with_the_support_force(probe_case, f1, f2):
    """Static and EPM: tests/sle_models/test_static.py. ours-shape on Table 6.3: beta > 0 identified."""
    lo, hi = sorted((f1, f2))
    a, b = predict_sle("ours-shape", probe_case, lo), predict_sle("ours-shape", probe_case, hi)
    assert np.all(b.sle_mm <= a.sle_mm + 1e-12)


def test_npm_is_not_monotonic_on_table_6_3_because_the_data_are_not(probe_case, table_6_3):
    """A finding, not a wish: the measured 120 N column lies above the 60 N one at X = -70 mm
    (69.0 vs 58.8 um), the in-sample NPM reproduces the columns, so it rises from 60 to 120 N there."""
    x60, s60 = table_6_3.column(60.0)
    x120, s120 = table_6_3.column(120.0)
    assert s120[x120 == -70.0][0] > s60[x60 == -70.0][0]
    j = int(np.flatnonzero(probe_case.x_mm == -70.0)[0])
    assert predict_sle("npm", probe_case, 120.0).sle_mm[j] > predict_sle("npm", probe_case, 60.0).sle_mm[j]


@settings(deadline=None, max_examples=15)
@given(force=st.floats(300.0, 467.0), stiffening=st.floats(0.0, 0.01), f1=st.floats(0.0, 400.0),
       f2=st.floats(0.0, 400.0))
def test_npm_falls_with_the_support_force_on_data_that_do(probe_case, force, stiffening, f1, f2):
    """Truth SLE = (F - Fs)/(k(x) (1 + c Fs)), F <= F_id = 467 N: the columns fall with Fs at every x.
    NPM's k_s rule is then monotone: between identified forces SLE = (F_id - Fs)/k_s(Fs) with k_s
    linear in Fs is a linear-fractional function (monotone, in the direction of its end values); below
    the first supported column the 60 N profile is used with F_id/k0 >= (F_id - 0)/k_60 since F <= F_id."""
    forces = np.array([0.0, 60.0, 120.0, 200.0, 280.0])
    x = probe_case.x_mm
    k = probe_case.stiffness.stiffness_N_per_mm(x, -6.0)
    f = np.repeat(forces, x.size)
    table = MeasuredSLE(x_mm=np.tile(x, forces.size), support_force_N=f,
                        sle_mm=(force - f) / (np.tile(k, forces.size) * (1 + stiffening * f)))
    case = replace(probe_case, measured_sle=table)
    lo, hi = sorted((f1, f2))
    a, b = predict_sle("npm", case, lo), predict_sle("npm", case, hi)
    assert np.all(b.sle_mm <= a.sle_mm + 1e-12)


@settings(deadline=None, max_examples=15)
@given(seed=st.integers(0, 2**16), extra=st.integers(1, 12), force=st.sampled_from([0.0, 60.0, 200.0]))
@pytest.mark.parametrize("model", ["npm", "ours-shape"])
def test_intervals_widen_as_measurements_are_removed(probe_case, table_6_3, model, seed, extra, force):
    """Removing measurements that lie on the fit leaves the fit and the residual sum unchanged but
    lowers the dof (s^2 and t grow) and the information (V^T V shrinks): the interval cannot narrow."""
    rng = np.random.default_rng(seed)
    if model == "npm":
        ident_coef = {f: np.polyfit(*table_6_3.column(f), 2) for f in table_6_3.forces_N}
        fx = rng.choice(table_6_3.forces_N, extra)
        xx = rng.uniform(-230, -10, extra)
        on_fit = np.array([np.polyval(ident_coef[f], x) for f, x in zip(fx, xx)])
    else:
        theta = identify_ours_shape(probe_case)[0]
        fx = rng.choice(table_6_3.forces_N, extra)
        xx = rng.choice(np.unique(table_6_3.x_mm), extra)
        k = probe_case.stiffness.stiffness_N_per_mm(xx, -6.0)
        on_fit = (theta[0] - theta[1] * fx) / k
    more = MeasuredSLE(x_mm=np.r_[table_6_3.x_mm, xx], support_force_N=np.r_[table_6_3.support_force_N, fx],
                       sle_mm=np.r_[table_6_3.sle_mm, on_fit])
    full = predict_with_interval(model, replace(probe_case, measured_sle=more), force, method="parametric")
    fewer = predict_with_interval(model, probe_case, force, method="parametric")
    np.testing.assert_allclose(full.sle_mm, fewer.sle_mm, atol=1e-12)
    assert np.all(fewer.sle_high_mm - fewer.sle_mm >= full.sle_high_mm - full.sle_mm - 1e-12)


#: Coverage trials. With n independent trials of a correct 95 % interval the fraction inside is
#: binomial: sd = sqrt(0.95 * 0.05 / n) (0.0109 for 400, 0.0069 for 1000); the tolerance is 3.5 sd,
#: so a correct interval fails with probability < 5e-4 and the seeds are fixed (deterministic).
NPM_TRIALS, OURS_TRIALS = 400, 1000


def _coverage_tolerance(n):
    return 3.5 * np.sqrt(0.95 * 0.05 / n)


@pytest.mark.slow  # about 11 s: many seeds
def test_npm_coverage_on_data_from_a_known_parabola_model(probe_case):
    """Truth: SLE(x; Fs) = parabola per force + N(0, 6 um); one new measurement per trial, at a random
    measured force and position, must fall inside the in-sample NPM interval 95 % of the time."""
    rng = np.random.default_rng(20261215)
    x = probe_case.x_mm
    forces = np.array([0.0, 120.0])
    truth = {0.0: (5e-6, 1.2e-3, 0.12), 120.0: (4e-6, 9e-4, 0.07)}  # positive over the wall [mm]
    sd = 0.006
    inside = 0
    for _ in range(NPM_TRIALS):
        f = np.repeat(forces, x.size)
        xx = np.tile(x, forces.size)
        mean = np.array([np.polyval(truth[fi], xi) for fi, xi in zip(f, xx)])
        table = MeasuredSLE(x_mm=xx, support_force_N=f, sle_mm=mean + sd * rng.standard_normal(mean.size))
        case = replace(probe_case, measured_sle=table)
        fi, j = rng.choice(forces), rng.integers(x.size)
        hw, _ = identified_halfwidth_mm(case, fi, mean_supported=False)
        pred = predict_sle("npm", case, fi).sle_mm[j]
        new = np.polyval(truth[fi], x[j]) + sd * rng.standard_normal()
        inside += abs(new - pred) <= hw[j]
    assert abs(inside / NPM_TRIALS - 0.95) <= _coverage_tolerance(NPM_TRIALS)


def test_ours_shape_leave_one_out_coverage_on_data_from_its_own_model(probe_case):
    """Truth: SLE = (80 - 0.7 Fs)/k(x) + N(0, 5 um) at 4 forces; a held-out force predicted from the
    other three (its LS prediction interval is exact for this model) covers 95 % of new points."""
    rng = np.random.default_rng(4711)
    x = probe_case.x_mm
    k = probe_case.stiffness.stiffness_N_per_mm(x, -6.0)
    forces = np.array([0.0, 40.0, 80.0, 120.0])
    sd = 0.005
    inside = 0
    for _ in range(OURS_TRIALS):
        f = np.repeat(forces, x.size)
        kk = np.tile(k, forces.size)
        table = MeasuredSLE(x_mm=np.tile(x, forces.size), support_force_N=f,
                            sle_mm=(80 - 0.7 * f) / kk + sd * rng.standard_normal(f.size))
        held = rng.choice(forces)
        case = replace(probe_case, measured_sle=table.without(held))
        j = rng.integers(x.size)
        pred = predict_with_interval("ours-shape", case, held, method="parametric")
        new = (80 - 0.7 * held) / k[j] + sd * rng.standard_normal()
        inside += pred.sle_low_mm[j] <= new <= pred.sle_high_mm[j]
    assert abs(inside / OURS_TRIALS - 0.95) <= _coverage_tolerance(OURS_TRIALS)


# ----------------------------------------------------------------------------- benchmark on any table

def test_fewer_than_three_forces_say_leave_one_out_is_impossible(probe_case, table_6_3):
    keep = np.isin(table_6_3.support_force_N, [0.0, 120.0])
    two = MeasuredSLE(x_mm=table_6_3.x_mm[keep], support_force_N=table_6_3.support_force_N[keep],
                      sle_mm=table_6_3.sle_mm[keep], source="two columns")
    result = run_benchmark(replace(probe_case, measured_sle=two), models=["static", "npm"])
    assert result.validations == ("in-sample",)
    assert set(result.scores.validation) == {"in-sample"}
    assert any("leave-one-out is impossible" in w and "2 support force" in w for w in result.warnings)
    assert result.to_json_payload()["warnings"] == list(result.warnings)


def test_repeat_rows_are_scored_one_by_one(probe_case, table_6_3):
    doubled = MeasuredSLE(x_mm=np.r_[table_6_3.x_mm, table_6_3.x_mm],
                          support_force_N=np.r_[table_6_3.support_force_N, table_6_3.support_force_N],
                          sle_mm=np.r_[table_6_3.sle_mm, table_6_3.sle_mm + 0.002])
    result = run_benchmark(replace(probe_case, measured_sle=doubled), models=["static"], validations=("in-sample",))
    assert len(result.points) == 120
    single = run_benchmark(probe_case, models=["static"], validations=("in-sample",))
    # the static model does not see the measurements: the errors are today's and today's - 2 um
    e = result.points.sort_values(["support_force_N", "x_mm", "measured_mm"]).error_mm.to_numpy()
    e1 = single.points.sort_values(["support_force_N", "x_mm"]).error_mm.to_numpy()
    np.testing.assert_allclose(e[0::2], e1, atol=1e-15)
    np.testing.assert_allclose(e[1::2], e1 - 0.002, atol=1e-12)


def test_coverage_sits_beside_the_errors(probe_case):
    result = run_benchmark(probe_case, models=["static", "npm"], intervals=True)
    cov = result.coverage()
    assert set(cov.columns) >= {"coverage", "rms_mm", "max_abs_mm", "mean_halfwidth_mm", "n_inside", "label"}
    pts = result.interval_points
    sel = pts[(pts.model == "npm") & (pts.validation == "leave-one-out")]
    row = cov[(cov.model == "npm") & (cov.validation == "leave-one-out")].iloc[0]
    # the jackknife+ gives NPM an interval also where it falls back to the unsupported map (held-out 0 N)
    assert row.n_with_interval == 60 == row.n_points
    inside = (sel.measured_mm >= sel.sle_low_mm) & (sel.measured_mm <= sel.sle_high_mm)
    assert row.coverage == pytest.approx(inside.sum() / len(sel))
    assert "coverage" in result.to_json_payload(coverage=True)
    assert "coverage" not in result.to_json_payload()
