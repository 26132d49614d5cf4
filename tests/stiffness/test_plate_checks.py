"""The plate checked three ways on walls other than the thesis's: mesh convergence, closed-form limits,
and property tests of invariants (hypothesis, small meshes)."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stiffness.maps import Wall
from stiffness.plate import PlateModel, PlateStiffnessMap, edge_line_stiffness
from stiffness.thickness import ThicknessField, pocketed_thickness


def _plate(wall, h, thickness=None):
    return PlateStiffnessMap(PlateModel(wall=wall, mesh_size_mm=h, thickness=thickness))


# --- convergence -------------------------------------------------------------------------------------------
def test_point_compliance_converges_at_second_order():
    # observed order from three meshes, p = log2((c10 - c5) / (c5 - c2.5)), no reference solution needed.
    # Measured 1.96-2.0: the point load's r^2 log r singularity limits the BFS element (O(h^4) for smooth
    # loads) to second order in the point compliance. Accept 1.5 < p < 3.
    wall = Wall(length_mm=200.0, height_mm=80.0, thickness_mm=6.0, clamped=("bottom", "left"))
    x, y = np.array([-100.0, -37.0, -150.0]), np.array([-20.0, -3.0, -50.0])
    c = {h: 1.0 / _plate(wall, h).stiffness_N_per_mm(x, y) for h in (10.0, 5.0, 2.5)}
    p = np.log2((c[10.0] - c[5.0]) / (c[5.0] - c[2.5]))
    assert np.all((p > 1.5) & (p < 3.0)), p
    # the default 5 mm mesh is within 0.1 % of the extrapolated limit (c2.5 + (c2.5 - c5)/3)
    limit = c[2.5] + (c[2.5] - c[5.0]) / 3
    assert np.all(np.abs(c[5.0] / limit - 1) < 1e-3)


# --- closed-form limits --------------------------------------------------------------------------------------
def test_cantilever_along_x_line_load_nu0_is_beam_exactly():
    # left edge clamped, line load P along the free right edge, nu = 0: every section bends alike,
    # w = P L^3 / (3 E I), I = H t^3 / 12 -- exact in the cubic Hermite elements
    wall = Wall(length_mm=100.0, height_mm=80.0, thickness_mm=5.0, poisson_ratio=0.0, clamped=("left",))
    EI = wall.youngs_modulus_MPa * wall.height_mm * wall.thickness_mm**3 / 12
    assert edge_line_stiffness(_plate(wall, 10.0), "right") == pytest.approx(3 * EI / 100.0**3, rel=1e-9)


def test_wide_cantilever_approaches_cylindrical_bending():
    # nu = 0.33: a wide plate (H = 8 L) bends cylindrically away from its free top/bottom edges,
    # w = P L^3 / (3 D b) with D = E t^3 / (12 (1 - nu^2)), i.e. 1/(1 - nu^2) = 1.122 times the beam;
    # measured 1.116 (the anticlastic free edges soften it), 1.070 at H = 0.8 L
    ratios = []
    for height in (80.0, 800.0):
        wall = Wall(length_mm=100.0, height_mm=height, thickness_mm=5.0, clamped=("left",))
        D = wall.youngs_modulus_MPa * wall.thickness_mm**3 / (12 * (1 - wall.poisson_ratio**2))
        cylindrical = 3 * D * height / 100.0**3
        ratios.append(edge_line_stiffness(_plate(wall, 10.0), "right") / cylindrical)
    assert 1 - 0.33**2 < ratios[0] < ratios[1] < 1.0
    assert ratios[1] == pytest.approx(1.0, rel=0.01)


def test_bottom_clamped_line_load_matches_beam_nu0():
    # the same limit for the bottom clamp and the top edge, on a non-thesis wall
    wall = Wall(length_mm=160.0, height_mm=60.0, thickness_mm=4.0, poisson_ratio=0.0)
    EI = wall.youngs_modulus_MPa * wall.length_mm * wall.thickness_mm**3 / 12
    assert edge_line_stiffness(_plate(wall, 10.0), "top") == pytest.approx(3 * EI / 60.0**3, rel=1e-9)


def test_edge_line_stiffness_refuses_unknown_edge():
    with pytest.raises(Exception, match="edge must be one of"):
        edge_line_stiffness(_plate(Wall(), 25.0), "front")


# --- property tests ------------------------------------------------------------------------------------------
CLAMP_SETS = [("bottom",), ("left",), ("right",), ("bottom", "left"), ("bottom", "right"), ("left", "right"),
              ("bottom", "left", "right")]
walls = st.builds(lambda L, H, t, E, nu, c: Wall(length_mm=L, height_mm=H, thickness_mm=t, youngs_modulus_MPa=E,
                                                 poisson_ratio=nu, clamped=c),
                  st.floats(60.0, 200.0), st.floats(30.0, 100.0), st.floats(2.0, 10.0), st.floats(5e4, 2.5e5),
                  st.floats(0.2, 0.4), st.sampled_from(CLAMP_SETS))
fractions = st.floats(0.05, 0.95)


def _mesh(wall):
    return max(wall.length_mm, wall.height_mm) / 8


def _points(wall, n=5):
    """A fixed spread of interior points (off every edge). [mm]"""
    u = np.linspace(0.1, 0.9, n)
    return -wall.length_mm * u, -wall.height_mm * u[::-1]


@settings(deadline=None, max_examples=15)
@given(walls, st.floats(0.3, 3.0), st.floats(0.5, 2.0))
def test_stiffness_scales_with_E_t_cubed(wall, e_factor, t_factor):
    other = dataclasses.replace(wall, youngs_modulus_MPa=wall.youngs_modulus_MPa * e_factor,
                                thickness_mm=wall.thickness_mm * t_factor)
    x, y = _points(wall)
    k0 = _plate(wall, _mesh(wall)).stiffness_N_per_mm(x, y)
    k1 = _plate(other, _mesh(wall)).stiffness_N_per_mm(x, y)
    assert np.allclose(k1, k0 * e_factor * t_factor**3, rtol=1e-8)


@settings(deadline=None, max_examples=15)
@given(walls, st.sampled_from([("bottom",), ("left", "right"), ("bottom", "left", "right")]), fractions, fractions)
def test_symmetric_wall_and_clamps_give_symmetric_map(wall, clamped, u, v):
    wall = dataclasses.replace(wall, clamped=clamped)
    plate = _plate(wall, _mesh(wall))
    x, y = -u * wall.length_mm, -v * wall.height_mm
    mirror = -wall.length_mm - x
    assert plate.stiffness_N_per_mm(x, y) == pytest.approx(plate.stiffness_N_per_mm(mirror, y), rel=1e-8)


@settings(deadline=None, max_examples=15)
@given(walls, st.sampled_from(["bottom", "left", "right"]))
def test_adding_a_clamp_never_lowers_stiffness(wall, edge):
    more = dataclasses.replace(wall, clamped=tuple(set(wall.clamped) | {edge}))
    X, Y = np.meshgrid(np.linspace(-wall.length_mm, 0, 9), np.linspace(-wall.height_mm, 0, 6))
    k0 = _plate(wall, _mesh(wall)).stiffness_N_per_mm(X, Y)
    k1 = _plate(more, _mesh(wall)).stiffness_N_per_mm(X, Y)
    assert np.all(k1 >= k0 * (1 - 1e-9))


@settings(deadline=None, max_examples=15)
@given(walls, fractions, fractions, fractions, fractions, st.floats(0.1, 0.9))
def test_a_pocket_never_raises_stiffness(wall, a, b, c, d, floor):
    (x0, x1), (y0, y1) = sorted([-a * wall.length_mm, -b * wall.length_mm]), sorted([-c * wall.height_mm,
                                                                                        -d * wall.height_mm])
    if x1 - x0 < 1.0 or y1 - y0 < 1.0:
        x0, x1, y0, y1 = -0.6 * wall.length_mm, -0.4 * wall.length_mm, -0.6 * wall.height_mm, -0.4 * wall.height_mm
    pocket = pocketed_thickness(wall, [{"x_mm": (x0, x1), "y_mm": (y0, y1), "floor_mm": floor * wall.thickness_mm}])
    # the plain wall on the same grid (same break lines), so that only the thickness differs
    plain = ThicknessField(x_mm=[-wall.length_mm, 0.0], y_mm=[-wall.height_mm, 0.0],
                           thickness_mm=np.full((2, 2), wall.thickness_mm),
                           breaks_x_mm=pocket.breaks_x_mm, breaks_y_mm=pocket.breaks_y_mm)
    X, Y = np.meshgrid(np.linspace(-wall.length_mm, 0, 9), np.linspace(-wall.height_mm, 0, 6))
    k_plain = _plate(wall, _mesh(wall), plain).stiffness_N_per_mm(X, Y)
    k_pocket = _plate(wall, _mesh(wall), pocket).stiffness_N_per_mm(X, Y)
    finite = np.isfinite(k_plain)
    assert np.all(np.isinf(k_pocket[~finite]))
    assert np.all(k_pocket[finite] <= k_plain[finite] * (1 + 1e-9))


def test_clamped_clamped_strip_under_a_central_line_load_nu0():
    # left and right clamped, top and bottom free, nu = 0, a line load P over the height at mid-length:
    # every horizontal strip is a clamped-clamped beam with a central load, w = P L^3 / (192 E I),
    # I = H t^3 / 12 -- exact in the cubic Hermite elements (the node line x = -L/2 carries the load)
    wall = Wall(length_mm=120.0, height_mm=50.0, thickness_mm=4.0, poisson_ratio=0.0, clamped=("left", "right"))
    plate = _plate(wall, 10.0)
    sysm = plate.system
    xn, yn = sysm.x_nodes_mm, sysm.y_nodes_mm
    i = int(np.argmin(np.abs(xn + 60.0)))
    assert abs(xn[i] + 60.0) < 1e-9
    ny = yn.size - 1
    h = np.diff(yn)
    nodes = i * (ny + 1) + np.arange(ny + 1)
    phi = np.zeros(4 * xn.size * (ny + 1))
    np.add.at(phi, 4 * nodes[:-1], h / 2)           # int of the value functions along y
    np.add.at(phi, 4 * nodes[1:], h / 2)
    np.add.at(phi, 4 * nodes[:-1] + 2, h**2 / 12)   # and of the slope functions
    np.add.at(phi, 4 * nodes[1:] + 2, -(h**2) / 12)
    b = phi[sysm.free]
    k = wall.height_mm**2 / (b @ plate.solve(b))
    EI = wall.youngs_modulus_MPa * wall.height_mm * wall.thickness_mm**3 / 12
    assert k == pytest.approx(192 * EI / wall.length_mm**3, rel=1e-9)
