"""The closed-form axial integration of the flat end mill (issue 20 §4) against the disc model.

Three ways: an analytical limit (its tooth-period average is the closed-form
average force of Altintas eq. 2.29, to rounding), the disc model converging to
it as the discs get thinner (first order: the discs at the entry and exit of
the arc are in or out whole), and properties (linear in the coefficients,
equal to the discs where the flutes are straight, refused where it does not apply).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from forcecoef.model import Cut, CuttingCoefficients, Tool, average_forces, cutting_forces
from thinwall_base.errors import InvalidParameterError

TOOL = Tool(flutes=2, diameter_mm=20.0, helix_deg=25.0)
COEF = CuttingCoefficients(ktc=1168.0, krc=632.0, kac=200.0, kte=0.75, kre=0.27, kae=0.3)


def _forces(axial, phi, tool=TOOL, coefficients=COEF, radial=2.0, milling="down", depth=10.0, n_discs=None):
    return np.array(cutting_forces(phi, tool=tool, coefficients=coefficients, feed_mm_per_tooth=0.107,
                                   axial_depth_mm=depth, radial_depth_mm=radial, milling=milling,
                                   n_discs=n_discs, axial=axial))


@pytest.mark.parametrize("radial, milling", [(2.0, "down"), (7.0, "up"), (16.0, "up")])
def test_its_tooth_period_average_is_the_closed_form_average_force(radial, milling):
    tool = Tool(flutes=3, diameter_mm=16.0, helix_deg=30.0)
    cut = Cut(feed_mm_per_tooth=0.107, axial_depth_mm=8.0, radial_depth_mm=radial, rpm=7000.0, milling=milling)
    phi = (np.arange(36000) + 0.5) * (2 * math.pi / 36000)   # midpoint rule over a revolution: exact to 1e-8
    f = _forces("closed-form", phi, tool=tool, radial=radial, milling=milling, depth=8.0)
    np.testing.assert_allclose(f[:3].mean(axis=1), average_forces(tool, cut, COEF), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("radial, milling", [(2.0, "down"), (7.0, "up")])
def test_the_discs_converge_to_it_at_first_order(radial, milling):
    phi = np.linspace(0.0, 4 * math.pi, 1201)
    exact = _forces("closed-form", phi, radial=radial, milling=milling)
    scale = np.abs(exact[:3]).max()
    errors = {n: np.abs(_forces("discs", phi, radial=radial, milling=milling, n_discs=n) - exact)[:3].max() / scale
              for n in (100, 400, 1600)}
    # 100 discs (the default 0.1 mm) are within 1 % of the continuous model; each 4x thinner disc
    # divides the largest error by about 4 (between 2.5 and 6: the entry/exit discs are in or out whole)
    assert errors[100] < 0.01
    for coarse, fine in ((100, 400), (400, 1600)):
        assert 2.5 < errors[coarse] / errors[fine] < 6.0, errors


def test_straight_flutes_equal_the_discs_exactly():
    straight = Tool(flutes=4, diameter_mm=12.0, helix_deg=0.0, pitch_deg=(80.0, 100.0, 85.0, 95.0))
    phi = np.linspace(0.0, 2 * math.pi, 721)
    np.testing.assert_allclose(_forces("closed-form", phi, tool=straight, radial=5.0),
                               _forces("discs", phi, tool=straight, radial=5.0), rtol=1e-12, atol=1e-9)


def test_a_time_varying_depth_and_immersion_are_integrated_to_the_local_depth():
    phi = np.linspace(0.0, 6 * math.pi, 3001)
    depth = 6.0 + 3.0 * np.sin(phi / 3)
    f = np.array(cutting_forces(phi, tool=TOOL, coefficients=COEF, feed_mm_per_tooth=0.107, axial_depth_mm=depth,
                                radial_depth_mm=2.0 + np.cos(phi / 5), milling="down", axial="closed-form"))
    ref = np.array(cutting_forces(phi, tool=TOOL, coefficients=COEF, feed_mm_per_tooth=0.107, axial_depth_mm=depth,
                                  radial_depth_mm=2.0 + np.cos(phi / 5), milling="down", n_discs=4000))
    assert np.abs(f - ref)[:3].max() < 2e-3 * np.abs(ref[:3]).max()


@settings(deadline=None, max_examples=25)
@given(k1=st.lists(st.floats(0, 3000), min_size=6, max_size=6), k2=st.lists(st.floats(0, 3000), min_size=6,
                                                                           max_size=6))
def test_it_is_linear_in_the_coefficients(k1, k2):
    names = ("ktc", "krc", "kac", "kte", "kre", "kae")
    a, b = (CuttingCoefficients(**dict(zip(names, k))) for k in (k1, k2))
    both = CuttingCoefficients(**{n: x + y for n, x, y in zip(names, k1, k2)})
    phi = np.linspace(0.0, 2 * math.pi, 181)
    fa, fb, fab = (_forces("closed-form", phi, coefficients=c) for c in (a, b, both))
    np.testing.assert_allclose(fab, fa + fb, rtol=1e-9, atol=1e-7)


def test_corner_radius_and_runout_keep_the_discs():
    phi = np.linspace(0.0, 1.0, 5)
    for tool in (Tool(flutes=2, diameter_mm=20.0, helix_deg=25.0, corner_radius_mm=1.0),
                 Tool(flutes=2, diameter_mm=20.0, helix_deg=25.0, runout_mm=0.01)):
        with pytest.raises(InvalidParameterError, match="closed-form.*use the discs"):
            _forces("closed-form", phi, tool=tool)
    with pytest.raises(InvalidParameterError, match="axial must be one of"):
        _forces("simpson", phi)
