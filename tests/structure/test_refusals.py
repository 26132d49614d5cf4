"""Each refusal of §1-2 of issue 16: hole, several bodies, metres/inches, self-intersection, empty clamp, far point."""

import numpy as np
import pytest
import trimesh

from structure import Box, Clamp, Geometry, MeshOptions, Placement, SolidPart, solid_model
from structure.geometry import load_surface_mesh
from thinwall_base.errors import InputFileError, InvalidParameterError, OutOfDomainError


def _box(tmp_path, name, extents=(40.0, 20.0, 5.0), translate=(0.0, 0.0, 0.0)):
    mesh = trimesh.creation.box(extents=extents)
    mesh.apply_translation(translate)
    path = tmp_path / name
    mesh.export(path)
    return path, mesh


def test_a_hole_is_refused_with_its_location(tmp_path):
    _, mesh = _box(tmp_path, "whole.stl")
    keep = np.ones(len(mesh.faces), dtype=bool)
    keep[0] = False
    holed = trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False)
    path = tmp_path / "holed.stl"
    holed.export(path)
    centre = mesh.vertices[mesh.faces[0]].mean(axis=0)
    with pytest.raises(InputFileError, match=r"hole .* near \(") as err:
        load_surface_mesh(path)
    # the location given is the centre of the open edges: the removed triangle's corners
    numbers = [float(v) for v in str(err.value).split("near (")[1].split(")")[0].split(",")]
    assert np.allclose(numbers, centre, atol=0.01 * 40)


def test_several_bodies_are_refused(tmp_path):
    a = trimesh.creation.box(extents=(40, 20, 5))
    b = trimesh.creation.box(extents=(40, 20, 5))
    b.apply_translation((100, 0, 0))
    path = tmp_path / "two.stl"
    trimesh.util.concatenate([a, b]).export(path)
    with pytest.raises(InputFileError, match="2 separate bodies"):
        load_surface_mesh(path)


@pytest.mark.parametrize("size, unit", [(0.2, "metres"), (8.0, "inches")])
def test_a_size_in_metres_or_inches_is_refused(tmp_path, size, unit):
    path, _ = _box(tmp_path, "small.stl", extents=(size, size / 2, size / 10))
    with pytest.raises(InputFileError, match=unit):
        load_surface_mesh(path)
    # the fix it names works
    load_surface_mesh(path, Placement(scale=1000.0 if unit == "metres" else 25.4))


def test_a_self_intersecting_surface_is_refused(tmp_path):
    _, mesh = _box(tmp_path, "box.stl")
    v = mesh.vertices.copy()
    top = int(np.argmax(v[:, 2] + 1e-3 * v[:, 0]))
    v[top, 2] = -12.0                      # one top corner pushed through the bottom face
    bad = trimesh.Trimesh(v, mesh.faces, process=False)
    path = tmp_path / "crossed.stl"
    bad.export(path)
    geometry = Geometry(file=str(path))
    with pytest.raises(InputFileError, match="intersect|inconsistent|no volume"):
        solid_model(SolidPart(geometry=geometry, clamps=(Clamp(plane="x", at_mm=-20.0),),
                              mesh=MeshOptions(size_mm=4.0)))


def test_a_clamp_that_holds_nothing_lists_the_largest_faces():
    part = SolidPart(geometry=Geometry(boxes=(Box((-40, -20, 0), (0, 0, 4)),)),
                     clamps=(Clamp(plane="y", at_mm=-25.0),), mesh=MeshOptions(size_mm=4.0))
    with pytest.raises(InvalidParameterError, match=r"holds no face.*largest flat faces are: z = [04] mm.*y = -20 mm"):
        solid_model(part)


def test_a_point_off_the_surface_is_refused_with_its_distance():
    part = SolidPart(geometry=Geometry(boxes=(Box((-40, -20, 0), (0, 0, 4)),)),
                     clamps=(Clamp(plane="y", at_mm=-20.0),), mesh=MeshOptions(size_mm=4.0))
    model = solid_model(part)
    with pytest.raises(OutOfDomainError, match=r"lies 1 mm from the part's surface"):
        model.stiffness([[-20.0, -10.0, 5.0]])


def test_separate_boxes_are_refused():
    with pytest.raises(InvalidParameterError, match="2 separate bodies"):
        solid_model(SolidPart(geometry=Geometry(boxes=(Box((0, 0, 0), (10, 10, 2)), Box((20, 0, 0), (30, 10, 2)))),
                              clamps=(Clamp(plane="x", at_mm=0.0),), mesh=MeshOptions(size_mm=3.0)))
