"""Pockets milled into the back face: thickness field, validation, and the plate's resolution of their edges."""

import numpy as np
import pytest

from stiffness.maps import Wall
from stiffness.plate import PlateModel, PlateStiffnessMap
from stiffness.thickness import Pocket, pocketed_thickness
from thinwall_base.errors import InvalidParameterError

WALL = Wall(length_mm=180.0, height_mm=60.0, thickness_mm=5.0)
POCKET = {"x_mm": (-117.0, -63.0), "y_mm": (-43.0, -17.0), "floor_mm": 2.0}   # edges off the 5 mm grid


def test_field_is_floor_inside_and_wall_outside():
    f = pocketed_thickness(WALL, [POCKET])
    x = np.array([-90.0, -117.0, -63.0, -117.01, -62.99, -90.0, -90.0])
    y = np.array([-30.0, -30.0, -30.0, -30.0, -30.0, -43.01, -16.99])
    assert np.allclose(f.at(x, y), [2, 2, 2, 5, 5, 5, 5])
    assert f.breaks_x_mm == (-117.0, -63.0) and f.breaks_y_mm == (-43.0, -17.0)


def test_overlapping_pockets_take_the_thinnest_floor():
    f = pocketed_thickness(WALL, [POCKET, Pocket(x_mm=(-80.0, -40.0), y_mm=(-30.0, -5.0), floor_mm=1.5)])
    assert f.at(-70.0, -25.0) == pytest.approx(1.5)
    assert f.at(-100.0, -25.0) == pytest.approx(2.0)
    assert f.at(-50.0, -10.0) == pytest.approx(1.5)


@pytest.mark.parametrize("pocket, match", [
    ({"x_mm": (-200.0, -63.0), "y_mm": (-43.0, -17.0), "floor_mm": 2.0}, r"pockets\[0\].*does not lie on the wall"),
    ({"x_mm": (-117.0, -63.0), "y_mm": (-43.0, 5.0), "floor_mm": 2.0}, r"pockets\[0\].*does not lie on the wall"),
    ({"x_mm": (-117.0, -63.0), "y_mm": (-43.0, -17.0), "floor_mm": 5.0}, r"pockets\[0\].*not thinner"),
    ({"x_mm": (-117.0, -63.0), "y_mm": (-43.0, -17.0), "floor_mm": 0.0}, r"pockets\[0\].*floor_mm must be > 0"),
    ({"x_mm": (-63.0, -117.0), "y_mm": (-43.0, -17.0), "floor_mm": 2.0}, r"pockets\[0\].*lo < hi"),
    ({"x_mm": (-117.0, -63.0), "y_mm": (-43.0, -17.0), "floor": 2.0}, r"pockets\[0\].*unknown key 'floor'"),
])
def test_bad_pockets_refused_by_name(pocket, match):
    with pytest.raises(InvalidParameterError, match=match):
        pocketed_thickness(WALL, [pocket])


def test_plate_puts_mesh_lines_on_pocket_edges():
    f = pocketed_thickness(WALL, [POCKET])
    plate = PlateStiffnessMap(PlateModel(wall=WALL, mesh_size_mm=5.0, thickness=f))
    xn, yn = plate.system.x_nodes_mm, plate.system.y_nodes_mm
    for b in f.breaks_x_mm:
        assert np.min(np.abs(xn - b)) < 1e-9
    for b in f.breaks_y_mm:
        assert np.min(np.abs(yn - b)) < 1e-9
    assert np.min(np.diff(xn)) > 0.3 * 5.0 - 1e-9


def test_pocketed_plate_converges_with_the_mesh():
    # reference: 1 mm elements (the pocket edges are then on the uniform grid anyway). The 5 mm
    # default is within 0.5 % of it because no element straddles a pocket edge; the tolerance
    # 1 % leaves room for the reference's own error (0.02 % between 1.25 and 0.5 mm).
    f = pocketed_thickness(WALL, [POCKET])
    x, y = np.array([-90.0, -50.0, -125.0]), np.array([-30.0, -10.0, -20.0])
    ref = PlateStiffnessMap(PlateModel(wall=WALL, mesh_size_mm=1.0, thickness=f)).stiffness_N_per_mm(x, y)
    k5 = PlateStiffnessMap(PlateModel(wall=WALL, mesh_size_mm=5.0, thickness=f)).stiffness_N_per_mm(x, y)
    assert np.allclose(k5, ref, rtol=0.01)


def test_pocket_softens_inside_and_never_stiffens():
    plain = PlateStiffnessMap(PlateModel(wall=WALL, mesh_size_mm=5.0))
    pocket = PlateStiffnessMap(PlateModel(wall=WALL, mesh_size_mm=5.0, thickness=pocketed_thickness(WALL, [POCKET])))
    X, Y = np.meshgrid(np.linspace(-180, 0, 19), np.linspace(-55, 0, 12))
    kp, k0 = pocket.stiffness_N_per_mm(X, Y), plain.stiffness_N_per_mm(X, Y)
    assert np.all(kp <= k0 * (1 + 1e-9))
    assert pocket.stiffness_N_per_mm(-90.0, -30.0) < 0.8 * plain.stiffness_N_per_mm(-90.0, -30.0)
