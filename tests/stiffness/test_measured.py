"""Measured-point map: the thesis's parabola through D.2 Table 1 (Fig 3.5 / 4.1)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stiffness.maps import Wall
from stiffness.measured import MeasuredStiffnessMap, measured_map, measured_points
from thinwall_base.errors import FitError, InvalidParameterError

# Paper D.2 (Sun et al. 2019), Table 1, hard-coded so the fit test does not depend on the loader.
D2_X_MM = np.array([-10.0, -67.5, -125.0, -182.5, -240.0])
D2_K_N_PER_MM = np.array([2500.0, 3333.0, 5000.0, 3333.0, 2500.0])


def test_loader_gives_table_1():
    x, y, k = measured_points()
    order = np.argsort(x)[::-1]
    assert np.allclose(x[order], D2_X_MM) and np.allclose(k[order], D2_K_N_PER_MM)
    assert np.allclose(y, -6.0)


def test_parabola_through_table_1():
    # Closed form: the data are symmetric about -125 mm, so k = a + c (x+125)^2 with normal equations
    # 5a + S2 c = Sk, S2 a + S4 c = Sku (hand-derived, independent of numpy.polyfit).
    u2 = (D2_X_MM + 125.0) ** 2
    A = np.array([[5, u2.sum()], [u2.sum(), (u2**2).sum()]])
    a, c = np.linalg.solve(A, [D2_K_N_PER_MM.sum(), (D2_K_N_PER_MM * u2).sum()])
    m = measured_map()
    x = np.linspace(-250, 0, 11)
    assert np.allclose(m.stiffness_N_per_mm(x, -6.0), a + c * (x + 125) ** 2, rtol=1e-10)
    # peak 4285 N/mm at mid-length, 2035 N/mm at the ends (Fig 4.1 extrapolates to X0 and X-250)
    assert m.stiffness_N_per_mm(-125.0, 0.0) == pytest.approx(4285.5, abs=0.5)
    assert m.stiffness_N_per_mm(0.0, 0.0) == pytest.approx(2035.3, abs=0.5)
    assert np.allclose(m.residuals_N_per_mm().sum(), 0.0, atol=1e-8)


def test_constant_over_height():
    m = measured_map()
    assert np.allclose(m.stiffness_N_per_mm(-80.0, np.linspace(-101.6, 0, 7)), m.stiffness_N_per_mm(-80.0, -6))


@settings(deadline=None, max_examples=25)
@given(st.permutations(range(5)))
def test_fit_independent_of_order(perm):
    perm = list(perm)
    a = MeasuredStiffnessMap(D2_X_MM, D2_K_N_PER_MM)
    b = MeasuredStiffnessMap(D2_X_MM[perm], D2_K_N_PER_MM[perm])
    assert np.allclose(a.coefficients, b.coefficients, rtol=1e-9)


@settings(deadline=None, max_examples=25)
@given(st.floats(-250, 0), st.floats(0.01, 100.0))
def test_linear_in_data_and_unit_invariant(x, factor):
    a = MeasuredStiffnessMap(D2_X_MM, D2_K_N_PER_MM)
    assert MeasuredStiffnessMap(D2_X_MM, factor * D2_K_N_PER_MM).stiffness_N_per_mm(x, -6) == pytest.approx(
        factor * a.stiffness_N_per_mm(x, -6), rel=1e-9)
    wall_m = Wall(length_mm=0.25, height_mm=0.1016, thickness_mm=0.0095, youngs_modulus_MPa=7e10)
    m = MeasuredStiffnessMap(D2_X_MM / 1000, D2_K_N_PER_MM * 1000, wall=wall_m)
    assert m.stiffness_N_per_mm(x / 1000, -0.006) == pytest.approx(1000 * a.stiffness_N_per_mm(x, -6), rel=1e-9)


def test_degree_four_interpolates():
    m = measured_map(degree=4)
    assert np.allclose(m.stiffness_N_per_mm(D2_X_MM, -6), D2_K_N_PER_MM, rtol=1e-9)


def test_bad_inputs():
    with pytest.raises(FitError, match="at least 3 distinct"):
        MeasuredStiffnessMap([-10, -10, -20], [1, 2, 3])
    with pytest.raises(InvalidParameterError, match="> 0 N/mm"):
        MeasuredStiffnessMap([-10, -20, -30], [1, -2, 3])
    with pytest.raises(InvalidParameterError, match="positions but"):
        MeasuredStiffnessMap([-10, -20, -30], [1, 2])
    with pytest.raises(FitError, match="not positive"):
        MeasuredStiffnessMap([-100, -125, -150], [100, 5000, 100])
    with pytest.raises(InvalidParameterError, match="both"):
        measured_map(x_mm=[1.0])
