"""Roughing's error carried into finishing (pocket_milling.carried), on given compliances: no FE, fast."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pocket_milling.carried import carried_floor, carried_wall
from pocket_milling.form_error import FloorErrors, WallErrors
from pocket_milling.process import pocket_tool, published_coefficients

TOOL = pocket_tool()
CO, _ = published_coefficients()


def _floor(k0, kp, push_mm=0.0):
    k0, kp = np.atleast_1d(np.asarray(k0, float)), np.atleast_1d(np.asarray(kp, float))
    fz = 40.0
    return FloorErrors(pocket=1, uv_mm=np.zeros((k0.size, 2)), unsupported_mm=fz / k0, pad_held_mm=fz / kp - push_mm,
                       pad_force_controlled_mm=fz / k0 - push_mm, stiffness_unsupported_N_per_mm=k0,
                       stiffness_pad_N_per_mm=kp, floor_force_N=fz, support_force_N=60.0)


def _wall(k0, kp=None, h=28.0):
    k0 = np.atleast_1d(np.asarray(k0, float))
    kp = k0 if kp is None else np.atleast_1d(np.asarray(kp, float))
    pts = tuple(("y0", 10.0 * i, h) for i in range(k0.size))
    return WallErrors(pocket=1, points=pts, unsupported_mm=np.zeros(k0.size), pad_mm=np.zeros(k0.size),
                      stiffness_unsupported_N_per_mm=k0, stiffness_pad_N_per_mm=kp, force_N=np.zeros(k0.size))


def test_a_rigid_part_leaves_the_nominal_stock_and_no_error():
    f = carried_floor(_floor(1e9, 1e9), TOOL, CO, "AU")
    np.testing.assert_allclose(f.stock_mm, 0.5, atol=1e-6)
    np.testing.assert_allclose(f.final_mm, 0.0, atol=1e-6)
    w = carried_wall(_wall(1e9), TOOL, CO, "CU")
    np.testing.assert_allclose(w.stock_mm, 0.2, atol=1e-6)
    np.testing.assert_allclose(w.final_mm, 0.0, atol=1e-6)


def test_stiff_limit_matches_the_linear_finishing_error():
    # at 1e5 N/mm the depth feedback is negligible: e = Fz(0.5 + e_r) / k to first order
    k = 1e5
    f = carried_floor(_floor(k, k), TOOL, CO, "CU")
    assert f.final_mm[0] == pytest.approx(f.finishing_force_N[0] / k, rel=1e-3)


@pytest.mark.parametrize("k", [40.0, 800.0])
def test_aggressive_roughing_leaves_more_wall_stock_and_a_larger_wall_error(k):
    au = carried_wall(_wall(k), TOOL, CO, "AU")
    cu = carried_wall(_wall(k), TOOL, CO, "CU")
    assert au.stock_mm[0] >= cu.stock_mm[0] - 1e-9
    assert au.final_mm[0] >= cu.final_mm[0] - 1e-9
    # the wall cannot deflect past the stock: the tool then cuts nothing
    assert 0.0 <= au.final_mm[0] <= au.stock_mm[0] + 1e-9


@settings(max_examples=15, deadline=None)
@given(st.floats(50.0, 5000.0), st.floats(1.0, 3.0))
def test_a_stiffer_held_pad_never_raises_the_roughing_error(k, gain):
    # the helix pulls the floor towards the tool; a stiffer held pad holds it back
    a = carried_floor(_floor(k, k * gain, 0.05), TOOL, CO, "AS", "held")
    b = carried_floor(_floor(k, k * gain * 1.5, 0.05), TOOL, CO, "AS", "held")
    assert abs(b.roughing_mm[0]) <= abs(a.roughing_mm[0]) + 1e-9


def test_an_overcut_roughing_floor_is_kept_when_finishing_cuts_nothing():
    f = carried_floor(_floor(50.0, 50.0), TOOL, CO, "AU")     # helix pulls the soft floor past the final face
    assert f.stock_mm[0] < 0
    assert f.final_mm[0] == pytest.approx(f.stock_mm[0])
    assert f.finishing_force_N[0] == 0.0
