"""The part file's solid sections: [geometry] boxes/cuts/file, [[clamp]], [machined]; the CLI's solid records."""

import json

import numpy as np
import pytest

from thinwall.cli import main
from thinwall.parts import resolve_part
from thinwall.parts.load import load_part
from thinwall_base.errors import InputFileError

SMALL = """
name = "small L"
[wall]
length_mm = 60.0
height_mm = 30.0
thickness_mm = 3.0
[material]
name = "Al 6082-T6"
[geometry]
[[geometry.box]]
corners_mm = [[-60.0, -30.0, 0.0], [0.0, 0.0, 3.0]]
[[geometry.box]]
corners_mm = [[-60.0, -30.0, -15.0], [0.0, -27.0, 0.0]]
[[clamp]]
plane = "x"
at_mm = -60.0
"""


def test_every_shipped_part_builds_a_solid():
    rib = resolve_part("ribbed_wall").solid()
    assert len(rib.geometry.boxes) == 3 and rib.clamps[0].describe() == "y = -80 mm"
    cell = resolve_part("pocket_cell").solid()
    assert len(cell.geometry.cuts) == 1 and cell.clamps[0].plane == "z"
    thesis = resolve_part("thesis").solid()          # no [geometry]: the wall as a box, clamped edges as planes
    assert thesis.geometry.boxes[0].hi_mm == (0.0, 0.0, 9.5) and thesis.clamps[0].describe() == "y = -101.6 mm"
    rib_plate = resolve_part("pocketed_rib").solid()  # pockets become cuts from the back face
    assert len(rib_plate.geometry.cuts) == 1 and {c.describe() for c in rib_plate.clamps} == {"y = -60 mm",
                                                                                             "x = -180 mm"}


@pytest.mark.parametrize("text, message", [
    ('[[clamp]]\nplane = "w"\nat_mm = 0.0\n', "clamp.0.*plane must be one of x, y, z|clamp\\[0\\].*x, y, z"),
    ('[[clamp]]\nplane = "x"\n', "clamp\\[0\\]: give plane"),
    ('[[clamp]]\nplane = "x"\nat_mm = 0.0\nradius_mm = 3.0\n', "clamp\\[0\\]"),
    ('[geometry]\nfile = "missing.step"\n', "geometry: .*missing.step: geometry file not found"),
    ('[machined]\nnormal = [0.0, 0.0]\n', "machined.normal: must be three numbers"),
])
def test_bad_solid_sections_are_one_line_errors(tmp_path, text, message):
    path = tmp_path / "part.toml"
    path.write_text('name = "p"\n[wall]\nlength_mm = 60.0\nheight_mm = 30.0\nthickness_mm = 3.0\n'
                    '[material]\nname = "Al 6082-T6"\n' + text)
    with pytest.raises(InputFileError, match=message):
        load_part(path)


@pytest.mark.slow   # meshes and refines at the two points: ~17 s on the loaded 2-core machine
def test_stiffness_solid_json_records(tmp_path, capsys):
    path = tmp_path / "part.toml"
    path.write_text(SMALL)
    code = main(["stiffness", "--model", "solid", "--part", str(path), "--points", "-10,-10;-30,-28.5,-15",
                 "--mesh-size", "3", "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    r = out["results"]
    assert set(r[0]) == {"x_mm", "y_mm", "z_mm", "stiffness_N_per_mm", "read_face", "model"}
    assert r[0]["z_mm"] == pytest.approx(3.0) and r[0]["model"] == "solid" and r[0]["read_face"] == "front"
    assert np.all(np.array([x["stiffness_N_per_mm"] for x in r]) > 0)
    assert out["mesh"]["dofs"] > 0


def test_modulus_calibration_recovers_a_known_scale():
    """Points made by the solid with E x 1.2 give a modulus scale of 1.2 and chi^2 = 0 (k is linear in E)."""
    from stiffness.maps import Wall
    from stiffness.solid_map import SolidStiffnessMap, calibrate_solid_modulus
    from structure import Box, Clamp, Geometry, MeshOptions, SolidPart

    part = SolidPart(geometry=Geometry(boxes=(Box((-60, -30, 0), (0, 0, 3)),)), clamps=(Clamp(plane="y", at_mm=-30.0),),
                     mesh=MeshOptions(size_mm=3.0))
    wall = Wall(length_mm=60, height_mm=30, thickness_mm=3)
    x, y = np.array([-10.0, -30.0, -50.0]), np.array([-5.0, -10.0, -5.0])
    stiff = SolidStiffnessMap(wall, part.with_modulus_scale(1.2)).stiffness_N_per_mm(x, y)
    result = calibrate_solid_modulus(SolidStiffnessMap(wall, part), x, y, stiff)
    assert result["modulus_scale"] == pytest.approx(1.2, rel=1e-9)
    assert result["chi_square"] == pytest.approx(0.0, abs=1e-12)
    assert result["E_MPa"] == pytest.approx(1.2 * part.material.E_MPa)
