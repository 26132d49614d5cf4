"""Kirchhoff (BFS) plate: independent check against scikit-fem, convergence, symmetry, limits, properties."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from stiffness.beam import BeamModel, BeamStiffnessMap
from stiffness.maps import Wall, looks_like_metres
from stiffness.plate import PlateModel, PlateStiffnessMap, hermite_1d, top_edge_line_stiffness
from stiffness.thickness import ThicknessField, uniform_thickness
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

MEASURED_X = np.array([-10.0, -67.5, -125.0, -182.5, -240.0])


def test_hermite_functions_interpolate():
    H, dH, _ = hermite_1d(np.array([0.0, 1.0]), 3.0)
    assert np.allclose(H, [[1, 0, 0, 0], [0, 0, 1, 0]])
    assert np.allclose(dH, [[0, 1, 0, 0], [0, 0, 0, 1]])


def test_matches_scikit_fem_bfs_element():
    # Independent implementation: scikit-fem's ElementQuadBFS with the same bilinear form and a
    # thickness varying linearly along x; agreement to solver round-off (1e-6 relative).
    from scipy.sparse.linalg import spsolve
    from skfem import Basis, BilinearForm, ElementQuadBFS, MeshQuad, asm
    from skfem.helpers import dd, ddot, trace

    E, nu = 70000.0, 0.33
    mesh = MeshQuad.init_tensor(np.linspace(-250, 0, 11), np.linspace(-101.6, 0, 6))
    basis = Basis(mesh, ElementQuadBFS())

    @BilinearForm
    def bending(u, v, w):
        D = E * (9.5 + 0.01 * w.x[0]) ** 3 / (12 * (1 - nu**2))
        return D * ((1 - nu) * ddot(dd(u), dd(v)) + nu * trace(dd(u)) * trace(dd(v)))

    K = asm(bending, basis)
    fixed = basis.get_dofs(mesh.facets_satisfying(lambda x: np.isclose(x[1], -101.6))).all()
    free = np.setdiff1d(np.arange(K.shape[0]), fixed)
    pts = np.array([[-10, -67.5, -125, -182.5, -240, -33.3], [-6, -6, -6, -50, -90, -60]])
    P = basis.probes(pts).tocsr()[:, free].toarray().T
    c_ref = np.sum(P * spsolve(K[free][:, free].tocsc(), P), axis=0)
    x = np.linspace(-250, 0, 11)
    field = ThicknessField(x_mm=x, y_mm=[-101.6, 0], thickness_mm=np.tile(9.5 + 0.01 * x, (2, 1)))
    ours = PlateStiffnessMap(PlateModel(mesh_size_mm=25.0, thickness=field))
    assert ours.model.shape == (10, 5)
    assert np.allclose(ours.stiffness_N_per_mm(pts[0], pts[1]) * c_ref, 1.0, rtol=1e-6)


def test_mesh_convergence_below_one_percent(plate10, plate5):
    # Issue: the reported point stiffness changes < 1 % on the last refinement. BFS converges fast:
    # 10 -> 5 -> 2.5 mm changes are ~3e-4 and ~3e-5 at the measured points.
    fine = PlateStiffnessMap(PlateModel(mesh_size_mm=2.5))
    x = np.concatenate([MEASURED_X, [-125.0, -40.0]])
    y = np.concatenate([np.full(5, -6.0), [-60.0, -90.0]])
    k10, k5, k25 = (m.stiffness_N_per_mm(x, y) for m in (plate10, plate5, fine))
    last = np.abs(k25 / k5 - 1)
    assert np.all(last < 0.01)
    assert np.all(last[:5] < 1e-3)
    assert np.max(last) < np.max(np.abs(k5 / k10 - 1))


def test_values_at_measured_points(plate5):
    # Regression pin of the reported numbers (report/README); the physics is checked elsewhere.
    k = plate5.stiffness_N_per_mm(MEASURED_X, -6.0)
    assert np.allclose(k, [1792.5, 3011.9, 3445.0, 3011.9, 1792.5], rtol=2e-4)


def test_symmetric_about_mid_length(plate5):
    x = np.array([-3.0, -40.0, -77.7, -120.0])
    y = np.array([0.0, -6.0, -50.0, -99.0])
    assert np.allclose(plate5.stiffness_N_per_mm(x, y), plate5.stiffness_N_per_mm(-250.0 - x, y), rtol=1e-9)


@pytest.mark.parametrize("x", [0.0, -10.0, -125.0])
def test_monotonic_toward_clamp(plate5, x):
    y = np.linspace(0.0, -100.0, 41)
    k = plate5.stiffness_N_per_mm(x, y)
    assert np.all(np.diff(k) > 0)
    assert np.isinf(plate5.stiffness_N_per_mm(x, -101.6))    # rigid clamp


def test_plate_softer_than_full_width_beam_under_point_load(plate5):
    # a point force is carried by part of the width only
    beam = BeamStiffnessMap(BeamModel(base_stiffness_N_per_mm=math.inf))
    assert np.all(plate5.stiffness_N_per_mm(MEASURED_X, -6.0) < beam.stiffness_N_per_mm(MEASURED_X, -6.0))


def test_line_load_with_zero_poisson_equals_beam():
    # nu = 0: a uniform top-edge line load bends the plate cylindrically, exactly like the beam
    wall = Wall(poisson_ratio=0.0)
    plate = PlateStiffnessMap(PlateModel(wall=wall, mesh_size_mm=10.0))
    EI = wall.youngs_modulus_MPa * wall.length_mm * wall.thickness_mm**3 / 12
    assert top_edge_line_stiffness(plate) == pytest.approx(3 * EI / wall.height_mm**3, rel=1e-9)


def test_wide_plate_line_load_approaches_beam():
    # nu = 0.33: between the beam (free anticlastic bending) and beam/(1 - nu^2) (cylindrical bending),
    # approaching the latter as the plate gets wider
    ratios = []
    for length in (100.0, 250.0, 1000.0):
        wall = Wall(length_mm=length)
        EI = wall.youngs_modulus_MPa * length * wall.thickness_mm**3 / 12
        plate = PlateStiffnessMap(PlateModel(wall=wall, mesh_size_mm=10.0))
        ratios.append(top_edge_line_stiffness(plate) / (3 * EI / wall.height_mm**3))
    upper = 1 / (1 - 0.33**2)
    assert all(1.0 < r < upper for r in ratios)
    assert ratios[0] < ratios[1] < ratios[2]
    assert ratios[2] == pytest.approx(upper, rel=0.02)


def test_uniform_thickness_field_equals_constant(plate10):
    field = plate10.model.thickness
    assert field is None
    same = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0, thickness=uniform_thickness()))
    x, y = np.array([-10.0, -125.0, -200.0]), np.array([-6.0, -50.0, -90.0])
    assert np.allclose(same.stiffness_N_per_mm(x, y), plate10.stiffness_N_per_mm(x, y), rtol=1e-12)


def test_thinner_region_lowers_stiffness(plate10):
    x = np.linspace(-250, 0, 51)
    y = np.linspace(-101.6, 0, 21)
    t = np.full((21, 51), 9.5)
    t[np.ix_((y > -40) & (y < -10), (x > -150) & (x < -100))] = 5.5
    pocket = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0, thickness=ThicknessField(x_mm=x, y_mm=y, thickness_mm=t)))
    assert pocket.stiffness_N_per_mm(-125.0, -25.0) < 0.9 * plate10.stiffness_N_per_mm(-125.0, -25.0)
    assert pocket.stiffness_N_per_mm(-10.0, -6.0) <= plate10.stiffness_N_per_mm(-10.0, -6.0)


@settings(deadline=None, max_examples=20)
@given(st.floats(5e3, 3e5), st.floats(2.0, 20.0))
def test_properties_linear_in_E_cubic_in_thickness(E, t):
    base = PlateStiffnessMap(PlateModel(mesh_size_mm=25.0))
    other = PlateStiffnessMap(PlateModel(wall=Wall(youngs_modulus_MPa=E, thickness_mm=t), mesh_size_mm=25.0))
    x, y = np.array([-10.0, -125.0]), np.array([-6.0, -70.0])
    expected = base.stiffness_N_per_mm(x, y) * (E / 70000.0) * (t / 9.5) ** 3
    assert np.allclose(other.stiffness_N_per_mm(x, y), expected, rtol=1e-9)


@settings(deadline=None, max_examples=25)
@given(st.floats(-250.0, 0.0), st.floats(-101.0, 0.0))
def test_positive_and_finite_off_the_clamp(plate10, x, y):
    assume(not looks_like_metres(Wall(), x, y))   # refused as metres
    k = plate10.stiffness_N_per_mm(x, y)
    assert np.isfinite(k) and k > 0


@settings(deadline=None, max_examples=10)
@given(st.floats(-250.0, 0.0), st.floats(-101.0, 0.0))
def test_unit_invariance_mm_vs_m(plate10, x, y):
    assume(not looks_like_metres(Wall(), x, y))   # refused as metres
    wall_m = Wall(length_mm=0.25, height_mm=0.1016, thickness_mm=0.0095, youngs_modulus_MPa=7e10,
                  density_t_per_mm3=2700.0)
    metres = _metre_plate(wall_m)
    assert metres.stiffness_N_per_mm(x / 1000, y / 1000) == pytest.approx(
        1000 * plate10.stiffness_N_per_mm(x, y), rel=1e-7)


_CACHE = {}


def _metre_plate(wall_m):
    if "m" not in _CACHE:
        _CACHE["m"] = PlateStiffnessMap(PlateModel(wall=wall_m, mesh_size_mm=0.01))
    return _CACHE["m"]


def test_elastic_clamp_softens():
    rigid = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0))
    soft = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0, base_rotation_stiffness_N_per_rad=5e4))
    assert soft.stiffness_N_per_mm(-125.0, -6.0) < rigid.stiffness_N_per_mm(-125.0, -6.0)
    assert np.isinf(soft.stiffness_N_per_mm(-125.0, -101.6))   # translation still clamped
    both = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0, base_rotation_stiffness_N_per_rad=5e4,
                                        base_translation_stiffness_N_per_mm2=8e3))
    assert np.isfinite(both.stiffness_N_per_mm(-125.0, -101.6))


@pytest.mark.parametrize("kwargs, match", [
    ({"mesh_size_mm": 0.0}, "mesh_size_mm must be > 0"),
    ({"mesh_size_mm": float("nan")}, "mesh_size_mm must be > 0"),
    ({"mesh_size_mm": 1000.0}, "must not exceed"),
    ({"mesh_size_mm": 0.2}, "DOFs"),
    ({"base_rotation_stiffness_N_per_rad": -1.0}, "base_rotation"),
    ({"thickness": 9.5}, "ThicknessField"),
])
def test_bad_parameters(kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        PlateModel(**kwargs)


def test_thickness_field_with_hole_rejected():
    t = np.full((3, 3), 9.5)
    t[1, 1] = 0.0
    with pytest.raises(InvalidParameterError, match="hole"):
        ThicknessField(x_mm=[-250, -125, 0], y_mm=[-101.6, -50, 0], thickness_mm=t)
    with pytest.raises(InvalidParameterError, match="strictly increasing"):
        ThicknessField(x_mm=[0, -250], y_mm=[-101.6, 0], thickness_mm=np.ones((2, 2)))


def test_point_outside(plate10):
    with pytest.raises(OutOfDomainError, match="outside the wall"):
        plate10.stiffness_N_per_mm(10.0, -6.0)
