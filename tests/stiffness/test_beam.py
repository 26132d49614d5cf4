"""Euler-Bernoulli beam: analytical limits, thesis Fig 4.19, properties, bad input."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from stiffness.beam import (BeamModel, BeamStiffnessMap, beam_element_stiffness, beam_height_profile,
                            beam_static_compliance)
from stiffness.maps import Wall, looks_like_metres
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

WALL = Wall()
EI = WALL.youngs_modulus_MPa * WALL.length_mm * WALL.thickness_mm**3 / 12.0  # [N mm^2]


def test_element_stiffness_matches_textbook():
    k = beam_element_stiffness(2.0, 3.0, 5.0)
    assert k[0, 0] == pytest.approx(12 * 6 / 125)
    assert k[1, 1] == pytest.approx(4 * 6 / 5)
    assert np.allclose(k, k.T)
    # rigid-body modes (translation, rotation) carry no energy
    assert np.allclose(k @ [1, 0, 1, 0], 0)
    assert np.allclose(k @ [0, 1, 5, 1], 0)


def test_rigid_base_tip_stiffness_is_3EI_over_L3():
    # Hermite elements are nodally exact for a uniform cantilever: 0.1 % is the bound.
    _, k = beam_height_profile(BeamModel(base_stiffness_N_per_mm=math.inf))
    assert k[-1] == pytest.approx(3 * EI / WALL.height_mm**3, rel=1e-3)


@pytest.mark.parametrize("n_elements", [1, 5, 21])
def test_rigid_base_nodal_stiffness_is_3EI_over_y3(n_elements):
    y, c = beam_static_compliance(BeamModel(base_stiffness_N_per_mm=math.inf, n_elements=n_elements))
    s = y[1:] + WALL.height_mm            # distance from the clamp
    assert np.allclose(1.0 / c[1:], 3 * EI / s**3, rtol=1e-3)
    assert c[0] == 0.0


def test_between_nodes_converges_with_elements():
    # between nodes the consistent-load compliance is approximate; its error must shrink with h
    y = np.array([-101.6 + 101.6 / 42, -50.3, -7.7])
    exact = 3 * EI / (y + WALL.height_mm) ** 3
    errors = []
    for n in (3, 6, 12, 24):
        m = BeamStiffnessMap(BeamModel(base_stiffness_N_per_mm=math.inf, n_elements=n))
        errors.append(np.max(np.abs(m.stiffness_N_per_mm(0.0, y) / exact - 1)))
    assert all(b < a for a, b in zip(errors, errors[1:]))
    # away from the first element (where k varies as 1/s^3 within one element) it is already tight
    m = BeamStiffnessMap(BeamModel(base_stiffness_N_per_mm=math.inf, n_elements=6))
    assert np.allclose(m.stiffness_N_per_mm(0.0, y[1:]), exact[1:], rtol=1e-3)


def test_base_spring_in_series():
    kb = 2.0e6
    _, c = beam_static_compliance(BeamModel(base_stiffness_N_per_mm=kb))
    # cantilever with a clamped base slope on a spring: compliances add (statically determinate)
    assert c[-1] == pytest.approx(WALL.height_mm**3 / (3 * EI) + 1 / kb, rel=1e-9)
    assert c[0] == pytest.approx(1 / kb, rel=1e-9)


def test_fig_4_19_range_1_to_over_500():
    # Thesis §4.3.4.1: the 21-element beam on the dynamometer spring gives 1 to "over 500" times
    # the top value; our first node above the base gives 528x and the base node 560x.
    y, k = beam_height_profile(BeamModel())
    ratio = k / k[-1]
    assert ratio[-1] == 1.0
    assert 500 < ratio[1] < 600
    assert 500 < ratio.max() < 600
    assert np.all(np.diff(k) < 0)            # monotonic toward the clamp


@settings(deadline=None, max_examples=25)
@given(st.floats(1e3, 3e5), st.floats(1.0, 30.0), st.floats(-101.6, 0.0))
def test_properties_linear_in_E_cubic_in_thickness(E, t, y):
    base = BeamStiffnessMap(BeamModel(base_stiffness_N_per_mm=math.inf))
    other = BeamStiffnessMap(BeamModel(wall=Wall(youngs_modulus_MPa=E, thickness_mm=t),
                                       base_stiffness_N_per_mm=math.inf))
    k0, k1 = base.stiffness_N_per_mm(-1.0, y), other.stiffness_N_per_mm(-1.0, y)
    if np.isinf(k0):
        assert np.isinf(k1)
    else:
        assert k1 == pytest.approx(k0 * (E / WALL.youngs_modulus_MPa) * (t / WALL.thickness_mm) ** 3, rel=1e-9)


@settings(deadline=None, max_examples=25)
@given(st.floats(-250.0, 0.0), st.floats(-101.6, 0.0), st.integers(1, 40))
def test_properties_positive_finite_with_spring(x, y, n):
    assume(not looks_like_metres(Wall(), x, y))   # refused as metres
    k = BeamStiffnessMap(BeamModel(n_elements=n)).stiffness_N_per_mm(x, y)
    assert np.isfinite(k) and k > 0


@settings(deadline=None, max_examples=15)
@given(st.floats(-250.0, 0.0), st.floats(-101.6, 0.0))
def test_unit_invariance_mm_vs_m(x, y):
    assume(not looks_like_metres(Wall(), x, y))   # refused as metres
    # the same beam in metres/pascals: k [N/m] = 1000 k [N/mm]; no hidden unit constant
    m_mm = BeamStiffnessMap(BeamModel())
    wall_m = Wall(length_mm=0.25, height_mm=0.1016, thickness_mm=0.0095, youngs_modulus_MPa=70e9,
                  density_t_per_mm3=2700.0)
    m_m = BeamStiffnessMap(BeamModel(wall=wall_m, base_stiffness_N_per_mm=2e9))
    assert m_m.stiffness_N_per_mm(x / 1000, y / 1000) == pytest.approx(1000 * m_mm.stiffness_N_per_mm(x, y),
                                                                       rel=1e-8)


def test_thinner_top_lowers_stiffness():
    t = np.full(21, 9.5)
    t[10:] = 9.0     # material removed on the upper half
    k_full = BeamStiffnessMap(BeamModel()).stiffness_N_per_mm(0.0, -6.0)
    k_cut = BeamStiffnessMap(BeamModel(thickness_mm=t)).stiffness_N_per_mm(0.0, -6.0)
    assert k_cut < k_full


@pytest.mark.parametrize("kwargs, match", [
    ({"n_elements": 0}, "n_elements"),
    ({"base_stiffness_N_per_mm": 0.0}, "base_stiffness"),
    ({"base_stiffness_N_per_mm": float("nan")}, "base_stiffness"),
    ({"thickness_mm": [9.5] * 20}, "one value per element"),
    ({"thickness_mm": [9.5] * 20 + [0.0]}, "thickness_mm must be > 0"),
    ({"width_mm": -1.0}, "width_mm"),
    ({"rayleigh_stiffness_s": -1.0}, "rayleigh_stiffness_s"),
])
def test_bad_parameters(kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        BeamModel(**kwargs)


@pytest.mark.parametrize("kwargs", [{"thickness_mm": 0.0}, {"youngs_modulus_MPa": -7e4}, {"height_mm": 0.0}])
def test_bad_wall(kwargs):
    with pytest.raises(InvalidParameterError, match="Wall"):
        Wall(**kwargs)


def test_point_outside_wall():
    with pytest.raises(OutOfDomainError, match="outside the wall"):
        BeamStiffnessMap().stiffness_N_per_mm(-10.0, -120.0)
