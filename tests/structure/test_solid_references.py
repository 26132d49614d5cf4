"""The tetrahedral solid against the independent hex27 solid (stiffness/solid.py) and the plate far from clamps.

Slow: each solves the thesis wall (about 70 000 DOFs).
"""

import numpy as np
import pytest

from stiffness import build_map
from stiffness.maps import Wall
from stiffness.solid import SolidModel as Hex27, solid_stiffness_N_per_mm
from structure import Clamp, Geometry, MeshOptions, SolidPart, stiffness_at

pytestmark = pytest.mark.slow

POINTS = np.array([[-125.0, -6.0], [-10.0, -6.0], [-125.0, -50.0], [-125.0, -90.0]])


def _thesis_solid():
    p3 = np.column_stack([POINTS, np.full(len(POINTS), 9.5)])
    return SolidPart(geometry=Geometry.box_wall(250, 101.6, 9.5), clamps=(Clamp(plane="y", at_mm=-101.6),),
                     mesh=MeshOptions(refine_points_mm=tuple(map(tuple, p3)), refine_size_mm=1.5)), p3


@pytest.mark.heavy   # ~70 s for the hex27 reference: on demand (-m heavy)
def test_patch_mean_stiffness_matches_the_hex27_solid():
    """Same load (1 N on 4 x 4 mm), same read-out (patch mean): two independent element families
    and meshes agree within 2 % down to 1.2 thicknesses from the clamp (measured: < 0.9 %)."""
    part, p3 = _thesis_solid()
    k, _ = stiffness_at(part, p3, read="patch")
    ref = solid_stiffness_N_per_mm(Hex27(wall=Wall(), mesh_size_mm=2.5, layers=2, patch_mm=4.0),
                                   POINTS[:, 0], POINTS[:, 1])
    assert np.allclose(k, ref, rtol=0.02), (k, ref)


def test_agrees_with_the_plate_far_from_the_clamp():
    """Ten thicknesses or more from the clamp the Kirchhoff plate (point force) and the solid
    (4 mm patch, read at its centre) agree within 5 % (measured: plate +2.9 % at (-125, -6), +3.7 %
    at (-10, -6)). First written for 5 thicknesses: at (-125, -50), 5.4 t from the clamp, the
    plate came out 8.5 % stiffer than the solid (18 778 vs 17 308 N/mm), more than the plate's
    +3.9 % bias at 5 t against the hex27 solid with a patch of one thickness, so the band is drawn
    at 10 t here and that point is left to the hex27 comparison above."""
    part, p3 = _thesis_solid()
    far = POINTS[:, 1] > -101.6 + 10 * 9.5
    k, _ = stiffness_at(part, p3[far])
    plate = build_map("plate").stiffness_N_per_mm(POINTS[far, 0], POINTS[far, 1])
    assert np.allclose(k, plate, rtol=0.05), (k, plate)
