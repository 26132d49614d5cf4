"""Static deflection model (D.2 §2.1, Eq 5): published value, analytical properties."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from forcecoef.model import Cut, cutting_forces
from forcecoef.scenario import Scenario
from sle_models import predict_sle, static
from sle_models._common import generation_angles_rad, generation_height_mm


def test_d2_force_when_the_flute_passes_yw_minus_6(peripheral):
    """D.2 §3.2: 'When the flute of the tool pass the points at Yw = -6 mm, the force in Zw is 70 N' (c = 0.1).

    Tolerance 65-75 N: D.2 prints two significant figures read from its simulation
    and does not state its disc count; ours is 71.9 N with 0.1 mm discs.
    """
    tool, cut, coefficients = peripheral
    d2_cut = replace(cut, feed_mm_per_tooth=0.1)
    from sle_models import SLECase
    from stiffness import measured_map

    case = SLECase(scenario=Scenario(tool, d2_cut, coefficients), x_mm=[-125.0], stiffness=measured_map())
    pred = predict_sle("static", case, 0.0)
    assert 65.0 <= pred.cutting_force_N[0] <= 75.0


def test_generation_geometry(peripheral):
    """Yw = -6 mm of a 10 mm cut is 4 mm above the tip; the flute is at the exit angle pi there."""
    tool, cut, _ = peripheral
    z = generation_height_mm(cut, -6.0)
    assert z == pytest.approx(4.0)
    angles = generation_angles_rad(tool, z)
    lag = 2 * math.tan(math.radians(25.0)) * 4.0 / 20.0
    np.testing.assert_allclose(angles, [math.pi + lag, lag], atol=1e-12)


def test_generation_force_is_the_force_model_at_that_angle(probe_case):
    tool, coefficients = probe_case.tool, probe_case.coefficients
    pred = predict_sle("static", probe_case, 0.0)
    phi = generation_angles_rad(tool, 4.0)[0]
    expected = cutting_forces(np.array([phi]), tool=tool, coefficients=coefficients, feed_mm_per_tooth=0.107,
                              axial_depth_mm=10.0, radial_depth_mm=2.0, milling="down")[1][0]
    np.testing.assert_allclose(pred.cutting_force_N, expected, rtol=1e-12)


def test_peak_option_uses_the_largest_force(probe_case):
    pred = predict_sle("static", probe_case, 0.0, options={"generating_force": "peak"})
    np.testing.assert_allclose(pred.cutting_force_N, pred.peak_cutting_force_N)
    assert pred.cutting_force_N[0] > 400.0  # the peak of Table 3.4 (Fig 3.7), not the ~77 N at generation


@settings(deadline=None, max_examples=20)
@given(f1=st.floats(0.0, 600.0), f2=st.floats(0.0, 600.0))
@pytest.mark.parametrize("model", ["static", "epm"])
def test_sle_never_grows_with_the_support_force(probe_case, model, f1, f2):
    """More push never leaves more material: SLE is non-increasing in Fs at every position.

    For EPM this is the coupling at work: a larger Fs deepens the cut, which raises Fc, but the
    self-consistent depth d' = d0 + (Fs - Fc(d'))/k still moves toward the tool (dFc/dd > -k).
    """
    lo, hi = sorted((f1, f2))
    a, b = predict_sle(model, probe_case, lo), predict_sle(model, probe_case, hi)
    # Tolerance: in down milling a disc enters the cut with a finite chip (h = c sin(phi_st) > 0), so
    # the discretised force jumps by one disc's share when the entry angle passes it; at such a jump
    # d' = d0 + (Fs - Fc(d'))/k has no exact root and the solve stops at the jump with the residual it
    # reports (up to 2.5e-3 mm for Table 3.4 with 100 discs). Between two solves the SLE is only
    # defined to within those residuals (plus the 1e-7 mm solve tolerance).
    slack = a.max_residual_mm + b.max_residual_mm + 1e-7
    assert np.all(b.sle_mm <= a.sle_mm + slack)


@settings(deadline=None, max_examples=20)
@given(support=st.floats(0.0, 600.0), scale=st.floats(0.2, 5.0))
def test_static_sle_is_inverse_in_the_stiffness_at_a_fixed_force(probe_case, support, scale):
    """The generating force does not depend on the wall, so a wall s times stiffer has an SLE s times smaller."""
    base = predict_sle("static", probe_case, support)
    stiffer = predict_sle("static", replace(probe_case, stiffness=probe_case.stiffness.scaled(scale)), support)
    np.testing.assert_array_equal(stiffer.cutting_force_N, base.cutting_force_N)
    np.testing.assert_allclose(stiffer.sle_mm * scale, base.sle_mm, rtol=1e-9, atol=1e-15)


@settings(deadline=None, max_examples=15)
@given(fraction=st.floats(0.05, 0.95), feed=st.floats(0.02, 0.3), radial=st.floats(0.5, 10.0))
@pytest.mark.parametrize("model", ["static", "epm"])
def test_sle_changes_sign_where_the_support_exceeds_the_generating_force(probe_case, model, fraction, feed, radial):
    """Undercut (SLE > 0) below the generating force of the nominal cut, overcut above it."""
    cut = Cut(feed_mm_per_tooth=feed, axial_depth_mm=10.0, radial_depth_mm=radial, rpm=7000.0)
    case = replace(probe_case, scenario=replace(probe_case.scenario, cut=cut))
    options = {"generating_force": "peak"}
    nominal = predict_sle("static", case, 0.0, options=options).cutting_force_N   # peak force at b0 [N]
    below = predict_sle(model, case, fraction * nominal, options=options)
    above = predict_sle(model, case, nominal / fraction, options=options)
    assert np.all(below.sle_mm > 0) and np.all(above.sle_mm < 0)


def test_support_force_profile_is_applied_position_by_position(probe_case):
    profile = np.linspace(0.0, 280.0, probe_case.x_mm.size)
    pred = static(probe_case, profile)
    k = probe_case.stiffness.stiffness_N_per_mm(probe_case.x_mm, -6.0)
    np.testing.assert_allclose(pred.sle_mm, (pred.cutting_force_N - profile) / k, rtol=1e-12)
