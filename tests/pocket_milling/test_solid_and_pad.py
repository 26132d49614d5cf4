"""The pocket's tensor-grid solid (structure.hex_grid): the wall solid's grid, clamped-plate closed form, symmetry, the pad."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from structure.hex_grid import FacePatch, build_grid_solid, factorize, patch_vector, spring_bed_matrix
from pocket_milling.layout import PocketProfile
from pocket_milling.model import Pad, PocketPartModel, PocketSolver
from stiffness.maps import Wall
from stiffness.solid import SolidModel, _axis, solid_stiffness_N_per_mm
from stiffness.thickness import Pocket

E, NU = 71_700.0, 0.33


def _k(solid, fac, patch):
    f = patch_vector(solid, patch)
    return 1.0 / (f[fac.free] @ fac.solve(f))


def test_pocket_cell_floor_against_the_hex27_wall_model():
    # one 40 x 30 x 10 mm pocket with 2 mm floor and walls, outer faces clamped on three sides;
    # stiffness.solid.SolidModel meshes it its own way (pocket from the back face, load on the
    # front face, clamps as end faces) and shares only structure.hex_grid's element and assembly
    # (review D2), so this checks the pocket part's box meshing, clamp boxes and patch quadrature.
    # On our own mesh the two differ by the mesh (2.2 % seen: 3 %); on the reference's mesh lines
    # they are the same discrete model (round-off). The element itself is checked against
    # scikit-fem's (tests/stiffness/test_solid.py) and the clamped-plate closed form below.
    wall = Wall(length_mm=44, height_mm=34, thickness_mm=12, youngs_modulus_MPa=E, poisson_ratio=NU,
                clamped=("left", "right", "bottom"))
    ref = SolidModel(wall=wall, pockets=(Pocket(x_mm=(-42, -2), y_mm=(-32, -2), floor_mm=2.0),),
                     mesh_size_mm=4.0, patch_mm=4.0)
    x, y = np.array([-22.0, -10.0]), np.array([-17.0, -8.0])
    k_ref = solid_stiffness_N_per_mm(ref, x, y)
    ref_lines = (_axis(-44, 0, 4.0, np.r_[x - 2, x + 2, -42, -2]) + 44,
                 _axis(-34, 0, 4.0, np.r_[y - 2, y + 2, -32, -2]) + 34)
    for lines, rtol in ((((), ()), 0.03), (ref_lines, 1e-7)):
        # ours: x' = x + 44, y' = y + 34, z' = 12 - z (floor at z' in [0, 2])
        s = build_grid_solid([((0, 0, 0), (44, 34, 12))], [((2, 2, 2), (42, 32, 13))], youngs_modulus_MPa=E,
                             poisson_ratio=NU, element_mm=4.0, xy_lines=lines,
                             clamps=[((0, 0, 0), (0, 34, 12)), ((44, 0, 0), (44, 34, 12)), ((0, 0, 0), (44, 0, 12))])
        fac = factorize(s)
        ours = [_k(s, fac, FacePatch(axis=2, at_mm=0.0, side=1, center_mm=(a + 44, b + 34), size_mm=4.0))
                for a, b in zip(x, y)]
        np.testing.assert_allclose(ours, k_ref, rtol=rtol)


def test_clamped_square_plate_centre_load_closed_form():
    # Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, Table 58: clamped square plate,
    # central load, w = 0.00560 P a^2 / D. 80 x 80 x 2 mm (a/t = 40, shear < 1 %); the 4 mm patch
    # and the mesh (4 mm quadratic) move it by about 1 %: 3 % tolerance.
    a, t = 80.0, 2.0
    s = build_grid_solid([((0, 0, 0), (a, a, t))], [], youngs_modulus_MPa=E, poisson_ratio=NU, element_mm=4.0,
                         clamps=[((0, 0, 0), (0, a, t)), ((a, 0, 0), (a, a, t)), ((0, 0, 0), (a, 0, t)),
                                 ((0, a, 0), (a, a, t))])
    k = _k(s, factorize(s), FacePatch(axis=2, at_mm=0.0, side=1, center_mm=(a / 2, a / 2), size_mm=4.0))
    D = E * t ** 3 / (12 * (1 - NU ** 2))
    assert k == pytest.approx(D / (0.00560 * a ** 2), rel=0.03)


@pytest.fixture(scope="module")
def cell():
    """A small symmetric cell: one 40 x 30 x 10 mm pocket, clamped on all four outer side faces."""
    s = build_grid_solid([((0, 0, 0), (44, 34, 12))], [((2, 2, 2), (42, 32, 13))], youngs_modulus_MPa=E,
                         poisson_ratio=NU, element_mm=4.0,
                         clamps=[((0, 0, 0), (0, 34, 12)), ((44, 0, 0), (44, 34, 12)), ((0, 0, 0), (44, 0, 12)),
                                 ((0, 34, 0), (44, 34, 12))])
    return s, factorize(s)


def test_floor_map_has_the_mirror_symmetry_of_a_symmetric_pocket(cell):
    s, fac = cell
    u, v = 9.3, 7.1   # off any grid line, so the patch quadrature is exercised
    ks = [_k(s, fac, FacePatch(axis=2, at_mm=0.0, side=1, center_mm=(x, y), size_mm=4.0))
          for x, y in [(2 + u, 2 + v), (42 - u, 2 + v), (2 + u, 32 - v), (42 - u, 32 - v)]]
    np.testing.assert_allclose(ks, ks[0], rtol=1e-8)


def _small_solver(element_mm=5.0):
    profile = PocketProfile(length_mm=42, width_mm=44, height_mm=20, pocket_length_mm=40, pocket_width_mm=30,
                            pocket_depth_mm=10, floor_mm=2, wall_mm=2, columns=1, rows=1)
    return PocketSolver(PocketPartModel(profile=profile, element_mm=element_mm))


@pytest.fixture(scope="module")
def small():
    return _small_solver()


def test_woodbury_pad_equals_factorising_the_supported_matrix(small):
    pad = Pad(size_mm=16.0, stiffness_N_per_mm3=2.0)
    patches = [small.floor_patch(1, 20, 15), small.floor_patch(1, 8, 6)]
    woodbury = small.compliance(patches, pad_pocket=1, pad=pad)
    bed = spring_bed_matrix(small.solid, small.pad_patch(1, pad), pad.stiffness_N_per_mm3)
    direct = factorize(small.solid, bed)
    F = np.column_stack([patch_vector(small.solid, p) for p in patches])
    np.testing.assert_allclose(woodbury, F[direct.free].T @ direct.solve(F), rtol=1e-8)


def test_pad_stiffness_to_zero_gives_the_unsupported_answers(small):
    patches = [small.floor_patch(1, 20, 15), small.wall_patch(1, "y0", 20, 8)]
    free = small.compliance(patches)
    np.testing.assert_allclose(small.compliance(patches, pad_pocket=1, pad=Pad(stiffness_N_per_mm3=1e-12,
                                                                               size_mm=16.0)), free, rtol=1e-9)
    np.testing.assert_allclose(small.compliance(patches, pad_pocket=1, pad=Pad(stiffness_N_per_mm3=0.0,
                                                                               size_mm=16.0)), free, rtol=0)


@pytest.fixture(scope="module")
def tiny():
    return _small_solver(element_mm=10.0)


@settings(max_examples=10, deadline=None)
@given(k1=st.floats(0.0, 5.0), factor=st.floats(1.0, 100.0), u=st.floats(4.0, 36.0), v=st.floats(4.0, 26.0))
def test_a_stiffer_pad_never_raises_a_floors_form_error(tiny, k1, factor, u, v):
    small = tiny
    # same force, stiffer bed: the compliance at any floor point can only fall (K + B grows by a PSD term)
    patch = [small.floor_patch(1, u, v)]
    g1 = small.compliance(patch, pad_pocket=1, pad=Pad(size_mm=16.0, stiffness_N_per_mm3=k1))[0, 0]
    g2 = small.compliance(patch, pad_pocket=1, pad=Pad(size_mm=16.0, stiffness_N_per_mm3=k1 * factor + 1e-3))[0, 0]
    assert g2 <= g1 * (1 + 1e-10)


def test_the_floor_pad_barely_stiffens_a_side_wall(small):
    pad = Pad(size_mm=16.0, stiffness_N_per_mm3=10.0)
    floor, wall = small.floor_patch(1, 20, 15), small.wall_patch(1, "y0", 20, 8)
    k0 = 1 / np.diag(small.compliance([floor, wall]))
    k1 = 1 / np.diag(small.compliance([floor, wall], pad_pocket=1, pad=pad))
    assert k1[0] / k0[0] > 1.5          # the floor over the pad: much stiffer
    assert k1[1] / k0[1] < 1.10         # the wall top: within 10 %


def test_modes_are_positive_the_pad_raises_them_and_truncated_modes_stay_below_the_static_compliance(tiny):
    from pocket_milling.dynamics import part_modes, point_dynamics

    pad = Pad(size_mm=16.0, stiffness_N_per_mm3=5.0)
    f0, v0 = part_modes(tiny, 2.81e-9, 4)
    f1, v1 = part_modes(tiny, 2.81e-9, 4, pad_pocket=1, pad=pad)
    assert np.all(f0 > 0) and np.all(np.diff(f0) >= 0)
    assert np.all(f1 >= f0 * (1 - 1e-9))           # a bed adds stiffness, never mass (Rayleigh)
    patch = tiny.floor_patch(1, 20, 15)
    dyn = point_dynamics(tiny, patch, f0, v0, damping_ratio=0.02)
    modal = np.sum(dyn.shape_at_cut ** 2 / (2 * np.pi * f0) ** 2)
    assert 0 < modal <= tiny.compliance([patch])[0, 0] * (1 + 1e-9)
    damped = point_dynamics(tiny, patch, f1, v1, damping_ratio=0.02, pad_pocket=1, pad=pad)
    assert np.all(damped.damping_ratio >= 0.02)
