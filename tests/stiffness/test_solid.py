"""The plate against an independent 3-D solid model (27-node hexahedra) of walls other than the thesis's.

Acceptance (issue 9 §2): within 8 % at points at least five wall thicknesses from every clamped
edge. The solid itself is converged to ~0.5 % there at one element per thickness (the thesis wall:
h = t and 1 layer vs h = t/2 or 2 layers differ by <= 0.4 % at >= 5 t from the clamp; see
benchmarks/solid_vs_plate.py). The plate is the stiffer of the two everywhere we looked (it has
no transverse shear); far from the clamps the difference is 1-4 %.
"""

import numpy as np
import pytest

from stiffness.maps import TRUST_BAND_THICKNESSES, Wall
from stiffness.plate import PlateModel, PlateStiffnessMap
from stiffness.solid import SolidModel, hex27_stiffness, solid_stiffness_N_per_mm
from stiffness.thickness import Pocket, pocketed_thickness
from thinwall_base.errors import InvalidParameterError

#: Issue 9 §2: plate vs solid at >= 5 thicknesses from every clamp. [-]
TOLERANCE = 0.08

ALUMINIUM = {"youngs_modulus_MPa": 70_000.0, "poisson_ratio": 0.33}
STEEL = {"youngs_modulus_MPa": 210_000.0, "poisson_ratio": 0.30, "density_t_per_mm3": 7.85e-9}
TITANIUM = {"youngs_modulus_MPa": 110_000.0, "poisson_ratio": 0.34, "density_t_per_mm3": 4.43e-9}
POCKET = Pocket(x_mm=(-117.0, -63.0), y_mm=(-43.0, -17.0), floor_mm=2.0)

#: (label, wall, pockets, points (x, y) [mm]); every point >= 5 t from every clamped edge.
FAST_CASE = ("100x40x4 Al, bottom+left", Wall(length_mm=100.0, height_mm=40.0, thickness_mm=4.0,
                                              clamped=("bottom", "left"), **ALUMINIUM), (),
             [(-30.0, -5.0), (-60.0, -10.0), (-5.0, -15.0)])
SLOW_CASES = [
    ("200x80x6 Al, bottom", Wall(length_mm=200.0, height_mm=80.0, thickness_mm=6.0, **ALUMINIUM), (),
     [(-100.0, -5.0), (-20.0, -5.0), (-100.0, -45.0), (-170.0, -25.0)]),
    ("160x60x5 steel, bottom+left+right", Wall(length_mm=160.0, height_mm=60.0, thickness_mm=5.0,
                                               clamped=("bottom", "left", "right"), **STEEL), (),
     [(-80.0, -5.0), (-30.0, -10.0), (-80.0, -30.0)]),
    ("180x60x5 Al, bottom, 2 mm pocket", Wall(length_mm=180.0, height_mm=60.0, thickness_mm=5.0, **ALUMINIUM),
     (POCKET,), [(-90.0, -30.0), (-90.0, -5.0), (-150.0, -5.0), (-70.0, -20.0)]),
    ("150x70x4 Ti, left only", Wall(length_mm=150.0, height_mm=70.0, thickness_mm=4.0, clamped=("left",),
                                    **TITANIUM), (),
     [(-10.0, -35.0), (-60.0, -5.0), (-100.0, -60.0), (-129.0, -35.0)]),
]


def compare(case, plate_mesh_mm=None):
    """(points, plate, solid, relative difference plate/solid - 1) for one case."""
    label, wall, pockets, points = case
    x, y = np.array(points, dtype=float).T
    thickness = pocketed_thickness(wall, pockets) if pockets else None
    plate = PlateStiffnessMap(PlateModel(wall=wall, thickness=thickness,
                                         **({} if plate_mesh_mm is None else {"mesh_size_mm": plate_mesh_mm})))
    kp = plate.stiffness_N_per_mm(x, y)
    ks = solid_stiffness_N_per_mm(SolidModel(wall=wall, pockets=tuple(pockets)), x, y)
    return x, y, kp, ks, kp / ks - 1.0


def _check(case):
    _, wall, _, points = case
    x, y = np.array(points, dtype=float).T
    assert np.all(wall.clamp_distance_mm(x, y) >= TRUST_BAND_THICKNESSES * wall.thickness_mm)
    *_, diff = compare(case)
    assert np.all(np.abs(diff) < TOLERANCE), diff


def test_hex27_matches_scikit_fem_element():
    from skfem import ElementHex2, ElementVector, MeshHex, Basis, asm
    from skfem.models.elasticity import lame_parameters, linear_elasticity
    m = MeshHex.init_tensor(np.array([0.0, 7.0]), np.array([0.0, 3.0]), np.array([0.0, 2.0]))
    K = asm(linear_elasticity(*lame_parameters(70000.0, 0.33)), Basis(m, ElementVector(ElementHex2()))).toarray()
    ours = hex27_stiffness(7.0, 3.0, 2.0, 70000.0, 0.33)
    # DOF orderings differ; the spectrum does not (6 rigid-body zeros, then the element's modes)
    lam_k, lam_o = np.linalg.eigvalsh(K), np.linalg.eigvalsh(ours)
    assert np.allclose(lam_o, lam_k, rtol=1e-9, atol=1e-8 * lam_k[-1])
    assert np.sum(np.abs(lam_o) < 1e-8 * lam_o[-1]) == 6


def test_plate_matches_solid_fast_case():
    _check(FAST_CASE)


@pytest.mark.slow
@pytest.mark.parametrize("case", SLOW_CASES, ids=[c[0] for c in SLOW_CASES])
def test_plate_matches_solid(case):
    _check(case)


def test_solid_is_softer_near_the_clamp_than_the_plate():
    # the reason for the trust band: at 1 t from the clamp the plate is far too stiff
    _, wall, _, _ = FAST_CASE
    case = ("near", wall, (), [(-50.0, -36.0), (-50.0, -20.0)])
    *_, diff = compare(case)
    assert diff[0] > 0.3 and diff[0] > diff[1]


def test_solid_patch_must_lie_on_the_wall():
    with pytest.raises(InvalidParameterError, match="load patch"):
        solid_stiffness_N_per_mm(SolidModel(wall=FAST_CASE[1]), -1.0, -5.0)
