"""Geometry: T-profile mesh, ray-cast thickness fields, pockets, mesh validation, map meshes."""

import numpy as np
import pytest
import trimesh

from stiffness.geometry import (map_mesh_bytes, map_surface_mesh, stepped_wall_mesh, thickness_field_from_mesh,
                                tprofile_mesh, validate_solid_mesh)
from stiffness.plate import PlateModel, PlateStiffnessMap
from stiffness.beam import BeamStiffnessMap
from thinwall_base.errors import InputFileError, InvalidParameterError

POINTS_X = np.array([-10.0, -125.0, -200.0, -125.0])
POINTS_Y = np.array([-6.0, -25.0, -60.0, -95.0])


@pytest.fixture(scope="module")
def tee():
    return tprofile_mesh()


def test_tprofile_is_watertight_solid(tee):
    assert tee.is_watertight and tee.is_winding_consistent
    assert tee.volume == pytest.approx(250 * (101.6 * 9.5 + 101.6 * 9.5), rel=1e-12)
    assert np.allclose(tee.bounds, [[-250, -111.1, 4.75 - 50.8], [0, 0, 4.75 + 50.8]])
    validate_solid_mesh(tee)


def test_tprofile_thickness_field_is_uniform(tee):
    field = thickness_field_from_mesh(tee)
    assert np.allclose(field.thickness_mm, 9.5, rtol=1e-12)


def test_tprofile_gives_box_model_stiffness(tee):
    box = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0))
    tp = PlateStiffnessMap(PlateModel(mesh_size_mm=10.0, thickness=thickness_field_from_mesh(tee)))
    assert np.allclose(tp.stiffness_N_per_mm(POINTS_X, POINTS_Y), box.stiffness_N_per_mm(POINTS_X, POINTS_Y),
                       rtol=1e-10)


def test_box_mesh_from_trimesh_also_uniform():
    box = trimesh.creation.box(extents=[250, 101.6, 9.5])
    box.apply_translation([-125, -50.8, 4.75])
    assert np.allclose(thickness_field_from_mesh(box).thickness_mm, 9.5)


@pytest.fixture(scope="module")
def pocket():
    t = np.full((3, 3), 9.5)
    t[1, 1] = 5.5          # 4 mm deep pocket, x -150..-100, y -40..-10
    return stepped_wall_mesh([-250, -150, -100, 0], [-101.6, -40, -10, 0], t)


def test_pocket_mesh_and_thickness(pocket):
    assert pocket.is_watertight and pocket.is_winding_consistent
    assert pocket.volume == pytest.approx(250 * 101.6 * 9.5 - 50 * 30 * 4, rel=1e-12)
    field = thickness_field_from_mesh(pocket)
    assert field.at(-125.0, -25.0) == pytest.approx(5.5)
    assert field.at(-50.0, -60.0) == pytest.approx(9.5)


def test_pocket_lowers_stiffness_where_material_removed(pocket):
    field = thickness_field_from_mesh(pocket)
    box = PlateStiffnessMap(PlateModel(mesh_size_mm=5.0))
    cut = PlateStiffnessMap(PlateModel(mesh_size_mm=5.0, thickness=field))
    k_box = box.stiffness_N_per_mm(POINTS_X, POINTS_Y)
    k_cut = cut.stiffness_N_per_mm(POINTS_X, POINTS_Y)
    # in the pocket (42 % thinner over 50 x 30 mm): -10 %; the wall around it carries most of the bending
    assert k_cut[1] < 0.93 * k_box[1]
    assert np.all(k_cut <= k_box * (1 + 1e-9))       # removing material never stiffens
    from stiffness.registry import build_map
    beam_cut = build_map("beam", thickness=field)   # the beam sees the pocket through its mean t^3
    assert beam_cut.stiffness_N_per_mm(-125.0, -6.0) < build_map("beam").stiffness_N_per_mm(-125.0, -6.0)


def test_three_levels_meeting_stay_watertight():
    t = np.full((3, 3), 9.5)
    t[1, 1], t[1, 2], t[2, 1] = 5.0, 3.0, 7.0
    mesh = stepped_wall_mesh([-250, -150, -100, 0], [-101.6, -40, -10, 0], t)
    assert mesh.is_watertight and mesh.is_winding_consistent
    field = thickness_field_from_mesh(mesh)
    assert field.at(-50.0, -25.0) == pytest.approx(3.0)


def test_inverted_mesh_rejected(tee):
    bad = tee.copy()
    bad.invert()
    with pytest.raises(InputFileError, match="mis-oriented"):
        thickness_field_from_mesh(bad)


def test_open_mesh_rejected(tee):
    bad = trimesh.Trimesh(vertices=tee.vertices, faces=tee.faces[:-1], process=False)
    with pytest.raises(InputFileError, match="not watertight"):
        thickness_field_from_mesh(bad)


def test_inconsistent_winding_rejected(tee):
    faces = tee.faces.copy()
    faces[0] = faces[0][::-1]
    bad = trimesh.Trimesh(vertices=tee.vertices, faces=faces, process=False)
    with pytest.raises(InputFileError, match="not consistently wound|not watertight"):
        thickness_field_from_mesh(bad)


def test_degenerate_mesh_rejected():
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0.0]])
    bad = trimesh.Trimesh(vertices=v, faces=[[0, 1, 2], [0, 1, 3], [1, 2, 3], [0, 2, 3]], process=False)
    with pytest.raises(InputFileError, match="degenerate"):
        validate_solid_mesh(bad)


def test_mesh_not_covering_wall_rejected():
    small = trimesh.creation.box(extents=[10, 10, 9.5])
    small.apply_translation([-125, -50, 4.75])
    with pytest.raises(InvalidParameterError, match="does not cover the wall"):
        thickness_field_from_mesh(small)


def test_bad_stepped_wall():
    with pytest.raises(InvalidParameterError, match="> 0 mm"):
        stepped_wall_mesh([-250, 0], [-101.6, 0], [[0.0]])


@pytest.mark.parametrize("suffix", ["ply", "glb"])
def test_map_mesh_export_round_trip(suffix, tmp_path):
    beam = BeamStiffnessMap()
    data = map_mesh_bytes(beam, f"map.{suffix}", nx=11, ny=5)
    path = tmp_path / f"map.{suffix}"
    path.write_bytes(data)
    loaded = trimesh.load(str(path), force="mesh")
    assert len(loaded.vertices) == 55
    colours = loaded.visual.vertex_colors
    # stiff base (bottom row) and soft top get the two ends of the colour map
    assert not np.array_equal(colours[0], colours[-1])


def test_map_mesh_rejects_other_formats():
    with pytest.raises(InvalidParameterError, match=".ply or .glb"):
        map_mesh_bytes(BeamStiffnessMap(), "map.stl")
    with pytest.raises(InvalidParameterError, match="2 x 2"):
        map_surface_mesh(BeamStiffnessMap(), 1, 5)


def test_too_fine_thickness_grid_rejected(tee):
    # 0.01 mm over the wall would be 2.5e8 rays; refused before any allocation
    with pytest.raises(InvalidParameterError, match="more than 2000000"):
        thickness_field_from_mesh(tee, spacing_mm=0.01)


def test_ray_casting_in_blocks_matches_one_block(pocket, monkeypatch):
    # the (triangle, cell) pairs are tested in blocks to bound the memory; the block size must not matter
    import stiffness.geometry as geometry

    whole = thickness_field_from_mesh(pocket, spacing_mm=1.0)
    monkeypatch.setattr(geometry, "_RAY_BLOCK", 997)
    assert np.array_equal(thickness_field_from_mesh(pocket, spacing_mm=1.0).thickness_mm, whole.thickness_mm)
