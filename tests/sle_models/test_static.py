"""Static deflection model (D.2 §2.1, Eq 5): published value, analytical properties."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from forcecoef.model import Cut, cutting_forces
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

    case = SLECase(tool=tool, cut=d2_cut, coefficients=coefficients, x_mm=[-125.0], stiffness=measured_map())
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
    tool, cut, coefficients = probe_case.tool, probe_case.cut, probe_case.coefficients
    pred = predict_sle("static", probe_case, 0.0)
    phi = generation_angles_rad(tool, 4.0)[0]
    expected = cutting_forces(np.array([phi]), tool=tool, coefficients=coefficients, feed_mm_per_tooth=0.107,
                              axial_depth_mm=10.0, radial_depth_mm=2.0, milling="down")[1][0]
    np.testing.assert_allclose(pred.cutting_force_N, expected, rtol=1e-12)


def test_peak_option_uses_the_largest_force(probe_case):
    pred = predict_sle("static", probe_case, 0.0, options={"generating_force": "peak"})
    np.testing.assert_allclose(pred.cutting_force_N, pred.peak_cutting_force_N)
    assert pred.cutting_force_N[0] > 400.0  # the peak of Table 3.4 (Fig 3.7), not the ~77 N at generation


@settings(deadline=None, max_examples=25)
@given(support=st.floats(0.0, 600.0), scale=st.floats(0.2, 5.0), feed=st.floats(0.02, 0.3),
       radial=st.floats(0.2, 10.0))
def test_sle_is_zero_when_the_support_equals_the_generating_force(probe_case, support, scale, feed, radial):
    case = replace(probe_case, stiffness=probe_case.stiffness.scaled(scale),
                   cut=Cut(feed_mm_per_tooth=feed, axial_depth_mm=10.0, radial_depth_mm=radial, rpm=7000.0))
    first = predict_sle("static", case, support)
    balanced = predict_sle("static", case, first.cutting_force_N)
    np.testing.assert_allclose(balanced.sle_mm, 0.0, atol=1e-15)


@settings(deadline=None, max_examples=25)
@given(f1=st.floats(0.0, 500.0), f2=st.floats(0.0, 500.0), scale=st.floats(0.2, 5.0))
def test_sle_falls_linearly_with_the_support_force_with_slope_minus_one_over_k(probe_case, f1, f2, scale):
    case = replace(probe_case, stiffness=probe_case.stiffness.scaled(scale))
    a, b = predict_sle("static", case, f1), predict_sle("static", case, f2)
    k = case.stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    np.testing.assert_allclose(b.sle_mm - a.sle_mm, -(f2 - f1) / k, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(a.support_deflection_mm, f1 / k, rtol=1e-12)


def test_support_force_profile_is_applied_position_by_position(probe_case):
    profile = np.linspace(0.0, 280.0, probe_case.x_mm.size)
    pred = static(tool=probe_case.tool, cut=probe_case.cut, coefficients=probe_case.coefficients,
                  x_mm=probe_case.x_mm, stiffness=probe_case.stiffness, support_force_N=profile)
    k = probe_case.stiffness.stiffness_N_per_mm(probe_case.x_mm, -6.0)
    np.testing.assert_allclose(pred.sle_mm, (pred.cutting_force_N - profile) / k, rtol=1e-12)
