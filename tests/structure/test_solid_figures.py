"""The solid map's figures: colouring of the 3-D surface, clamps, and the PNG / GLB / PLY bytes."""

import numpy as np
import pytest

from structure import Box, Clamp, Geometry, SolidPart, surface_of
from thinwall.cli._solid_figure import SolidMapScene, solid_map_mesh_bytes, solid_map_png

pytestmark = pytest.mark.slow   # gmsh + trimesh + matplotlib set-up: seconds, more than the default tier allows

PART = SolidPart(geometry=Geometry(boxes=(Box((-60, -30, 0), (0, 0, 3)),)), clamps=(Clamp(plane="y", at_mm=-30.0),))


@pytest.fixture(scope="module")
def scene():
    X, Y = np.meshgrid(np.linspace(-55, -5, 6), np.linspace(-25, -5, 3))
    pts = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, 3.0)])
    k = 100.0 + 10.0 * (pts[:, 0] + 60)              # known values: 150 .. 650 N/mm along x
    return SolidMapScene(PART, pts, k, surface=surface_of(PART.geometry, size_mm=2.0))


def test_front_face_takes_the_points_values_and_the_back_face_none(scene):
    c, n = scene.surface.triangles_center, scene.surface.face_normals
    front = n[:, 2] > 0.9
    back = n[:, 2] < -0.9
    assert np.all(np.isnan(scene.log_k[back]))          # no point lies on the back face
    near = front & (np.abs(c[:, 0] + 30) < 1.0) & (np.abs(c[:, 1] + 15) < 1.0)
    assert near.any()
    # between the points x = -35 and -25 (k 350, 450): inverse-distance mean of the log, inside that range
    assert np.all((10 ** scene.log_k[near] > 350) & (10 ** scene.log_k[near] < 450))
    values = 10 ** scene.log_k[np.isfinite(scene.log_k)]
    assert values.min() >= 150 - 1e-9 and values.max() <= 650 + 1e-9   # a weighted mean never overshoots


def test_the_clamped_face_is_marked(scene):
    c = scene.surface.triangles_center
    assert np.all(np.abs(c[scene.clamped, 1] + 30) < 1e-6)
    assert scene.clamped.sum() >= 2
    colours, _ = scene.rgba()
    assert np.allclose(colours[scene.clamped, :3], 0.25)


@pytest.mark.parametrize("kind, magic", [("glb", b"glTF"), ("ply", b"ply")])
def test_coloured_mesh_bytes(scene, kind, magic):
    data = solid_map_mesh_bytes(scene, kind)
    assert data[:len(magic)] == magic
    import io

    import trimesh
    mesh = trimesh.load(io.BytesIO(data), file_type=kind, force="mesh")
    assert len(mesh.faces) == len(scene.faces)


@pytest.mark.slow
def test_png_bytes(scene):
    png = solid_map_png(scene, title="box", probes=(scene.points[:2], ["P1", "P2"]),
                        path_mm=scene.points[:6], support_mm=[-30.0, -15.0, 0.0])
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
