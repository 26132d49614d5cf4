"""EPM (thesis Eq 3.9-3.13): limits, invariants, and the change-only force evaluation."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sle_models import predict_sle
from sle_models._common import generation_angles_rad, period_angles_rad, wall_normal_force_N
from sle_models.coupling import solve_deflected_depth
from sle_models.coupling import ChangedOnly

#: a few positions keep the hypothesis examples fast
X_FEW = np.array([-230.0, -130.0, -10.0])


@pytest.fixture(scope="module")
def few(probe_case):
    return replace(probe_case, x_mm=X_FEW, measured_sle=None)


@pytest.mark.parametrize("mode", ["generation", "peak"])
def test_infinitely_stiff_wall_gives_the_static_model(few, mode):
    """k -> infinity: b' -> b0, so the EPM's force is the static model's (same generating force)."""
    stiff = replace(few, stiffness=few.stiffness.scaled(1e7))
    epm = predict_sle("epm", stiff, 100.0, options={"generating_force": mode})
    stat = predict_sle("static", stiff, 100.0, options={"generating_force": mode})
    # deflections ~1e-5 mm change the force by < 0.01 N
    np.testing.assert_allclose(epm.cutting_force_N, stat.cutting_force_N, rtol=1e-4)
    np.testing.assert_allclose(epm.sle_mm * epm.stiffness_N_per_mm, stat.sle_mm * stat.stiffness_N_per_mm,
                               rtol=1e-4, atol=1e-2)
    np.testing.assert_allclose(epm.effective_depth_mm, few.cut.radial_depth_mm, atol=1e-4)


@settings(deadline=None, max_examples=10)
@given(scale=st.floats(0.3, 3.0))
def test_peak_sle_vanishes_when_the_support_equals_the_nominal_peak(few, scale):
    """sign(Fc(b') - Fs) = sign(Fc(b0) - Fs) sample by sample, so Fs = max Fc(b0) nulls the peak SLE for any k."""
    case = replace(few, stiffness=few.stiffness.scaled(scale))
    nominal_peak = predict_sle("static", case, 0.0, options={"generating_force": "peak"}).cutting_force_N[0]
    pred = predict_sle("epm", case, nominal_peak)
    # the force model's disc steps bound the residual of the depth solve (sle_models.coupling)
    assert np.all(np.abs(pred.sle_mm) <= pred.max_residual_mm + 1e-9)
    assert pred.converged


@settings(deadline=None, max_examples=10)
@given(f1=st.floats(0.0, 600.0), f2=st.floats(0.0, 600.0))
def test_sle_decreases_with_the_support_force(few, f1, f2):
    lo, hi = sorted((f1, f2))
    a, b = predict_sle("epm", few, lo), predict_sle("epm", few, hi)
    tol = a.max_residual_mm + b.max_residual_mm + 1e-12
    assert np.all(b.sle_mm <= a.sle_mm + tol)
    assert np.all(b.effective_depth_mm >= a.effective_depth_mm - tol)


def test_effective_depth_is_the_nominal_depth_minus_the_sle(few):
    """Eq 3.9 + 3.13: b' = b0 + (Fs - Fc)/k = b0 - SLE, up to the solve's residual."""
    pred = predict_sle("epm", few, 120.0)
    assert pred.converged and pred.iterations > 1
    np.testing.assert_allclose(pred.effective_depth_mm, few.cut.radial_depth_mm - pred.sle_mm,
                               atol=pred.max_residual_mm + 1e-12)


def test_unsupported_wall_deflects_away_and_the_force_drops(few):
    """Fig 4.2: the peak force is below the nominal one, least where the wall is stiffest."""
    pred = predict_sle("epm", few, 0.0)
    nominal = predict_sle("static", few, 0.0, options={"generating_force": "peak"}).cutting_force_N
    assert np.all(pred.peak_cutting_force_N < nominal)
    assert pred.peak_cutting_force_N[1] == pred.peak_cutting_force_N.max()  # X = -130, the stiffest of the three


def test_change_only_evaluation_matches_the_plain_force(few):
    tool = few.tool
    angles = generation_angles_rad(tool, 4.0)
    phi = np.concatenate([angles, period_angles_rad(tool, angles[0], 90)])[None, :]
    k = few.stiffness.stiffness_N_per_mm(few.x_mm, -6.0)[:, None]

    def plain(depth):
        return wall_normal_force_N(few, phi, depth, n_discs=100)

    def evaluate(angle, depth):
        return wall_normal_force_N(few, angle, depth, n_discs=100)

    a = solve_deflected_depth(plain, np.full(k.shape, 2.0), 50.0, k)
    b = solve_deflected_depth(ChangedOnly(evaluate, phi), np.full(k.shape, 2.0), 50.0, k)
    np.testing.assert_array_equal(a.depth_mm, b.depth_mm)
    np.testing.assert_array_equal(a.cutting_force_N, b.cutting_force_N)
    assert a.iterations == b.iterations
