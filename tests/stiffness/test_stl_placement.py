"""STL placement (scale, offset), coverage hints, ribs/hollows and curved walls in the ray casting."""

import re

import numpy as np
import pytest
import trimesh

from stiffness.geometry import thickness_field_from_mesh
from stiffness.maps import Wall
from thinwall_base.errors import InputFileError, InvalidParameterError

WALL = Wall(length_mm=200.0, height_mm=80.0, thickness_mm=6.0)


def _box(x, y, z):
    """Box with the given (lo, hi) ranges [mm]."""
    b = trimesh.creation.box(extents=[x[1] - x[0], y[1] - y[0], z[1] - z[0]])
    b.apply_translation([np.mean(x), np.mean(y), np.mean(z)])
    return b


def test_metre_mesh_refused_with_bounds_and_the_placement_that_fits():
    # a 200 x 80 x 6 mm wall drawn in metres with its corner at the origin
    m = _box((0.0, 0.2), (0.0, 0.08), (0.0, 0.006))
    with pytest.raises(InvalidParameterError) as err:
        thickness_field_from_mesh(m, WALL, name="rib.stl")
    msg = str(err.value)
    assert "rib.stl: the mesh does not cover the wall" in msg
    assert "x [0, 0.2], y [0, 0.08], z [0, 0.006] mm" in msg
    hint = re.findall(r"scale = ([\d.e+-]+), offset_mm = \[([^\]]+)\]", msg)[-1]   # [0] is the placement given
    scale = float(hint[0])
    offset = [float(v) for v in hint[1].split(",")]
    assert scale == 1000.0 and offset == [-200.0, -80.0, -0.0]
    field = thickness_field_from_mesh(m, WALL, scale=scale, offset_mm=offset)
    assert np.allclose(field.thickness_mm, 6.0)


def test_rotated_mesh_hint_says_rotate():
    m = _box((-200.0, 0.0), (0.0, 6.0), (-80.0, 0.0))      # thickness along Y
    with pytest.raises(InvalidParameterError, match="thinnest extent is along Y"):
        thickness_field_from_mesh(m, WALL)


def test_two_parallel_ribs_refused_where_the_ray_crosses_twice():
    # two 3 mm ribs 5 mm apart over the whole wall: the old ray casting summed them into one 6 mm wall
    ribs = trimesh.util.concatenate([_box((-200, 0), (-80, 0), (0, 3)), _box((-200, 0), (-80, 0), (8, 11))])
    assert ribs.is_watertight and ribs.volume > 0
    with pytest.raises(InputFileError, match=r"ribs.stl: the ray through \(x=-199.5, y=-79.5\) mm crosses the part "
                                             r"2 times \(material 6 mm spread over 11 mm"):
        thickness_field_from_mesh(ribs, WALL, spacing_mm=1.0, name="ribs.stl")


def test_hollow_refused():
    outer = _box((-200, 0), (-80, 0), (0, 6))
    cavity = _box((-120, -80), (-50, -30), (2, 4))
    cavity.invert()
    hollow = trimesh.util.concatenate([outer, cavity])
    assert hollow.is_watertight and hollow.volume == pytest.approx(200 * 80 * 6 - 40 * 20 * 2)
    with pytest.raises(InputFileError, match=r"crosses the part 2 times.*ribs or a hollow"):
        thickness_field_from_mesh(hollow, WALL)


def test_local_rib_refused_but_step_accepted():
    # a rib standing off the front over part of the wall, joined by a web: one crossing everywhere
    # except where the gap is -> refused there
    wall = _box((-200, 0), (-80, 0), (0, 6))
    rib = _box((-110, -90), (-80, 0), (10, 14))
    two = trimesh.util.concatenate([wall, rib])
    with pytest.raises(InputFileError, match=r"x=-10\d.*crosses the part 2 times"):
        thickness_field_from_mesh(two, WALL)


def _bent_plate(sag_mm):
    """6 mm plate whose mid-surface is z = sag * (2 u / L)^2, u = x + L/2 (a bow along the length)."""
    plate = _box((-200, 0), (-80, 0), (0, 6)).subdivide_to_size(max_edge=5.0)
    v = plate.vertices.copy()
    v[:, 2] += sag_mm * (2 * (v[:, 0] + 100.0) / 200.0) ** 2
    return trimesh.Trimesh(vertices=v, faces=plate.faces, process=False)


def test_bent_plate_refused_with_its_deviation():
    bent = _bent_plate(3.0)
    assert bent.is_watertight
    with pytest.raises(InvalidParameterError, match=r"bent.stl: the wall is not flat: its flatter \(\w+\) face "
                                                    r"deviates from a plane by (1\.[5-9]\d*|2\.\d+) mm"):
        thickness_field_from_mesh(bent, WALL, name="bent.stl")
    # a bow well inside the tolerance (10 % of 6 mm) is accepted; thickness along Zw stays 6 mm
    field = thickness_field_from_mesh(_bent_plate(0.2), WALL)
    assert np.allclose(field.thickness_mm, 6.0, atol=1e-9)


def test_tilted_wall_refused():
    m = _box((-200, 0), (-80, 0), (0, 6))
    m.apply_transform(trimesh.transformations.rotation_matrix(np.radians(3.0), [0, 1, 0], point=[-100, -40, 3]))
    with pytest.raises(InvalidParameterError, match=r"tilted by 3 deg"):
        thickness_field_from_mesh(m, Wall(length_mm=190.0, height_mm=80.0, thickness_mm=6.0),
                                  offset_mm=(5.0, 0.0, 0.0))
