"""Part inputs that come from other tools: a mesh, `thinwall fit --out`, CSV profiles and paths."""

from __future__ import annotations

import json

import numpy as np
import pytest

from thinwall.cli import main
from thinwall.parts import load_part
from thinwall_base.errors import InputFileError

HEAD = '[material]\nname = "Al 6082-T6"\n'


def _stepped_stl(path):
    from stiffness.geometry import mesh_bytes, stepped_wall_mesh

    # 100 x 50 mm wall, 6 mm thick with a 3 mm band over x in [-60, -40]
    mesh = stepped_wall_mesh([-100.0, -60.0, -40.0, 0.0], [-50.0, 0.0], np.array([[6.0, 3.0, 6.0]]))
    path.write_bytes(mesh_bytes(mesh, "stl"))
    return path


def test_geometry_part_takes_its_thickness_from_the_mesh(tmp_path):
    _stepped_stl(tmp_path / "wall.stl")
    path = tmp_path / "part.toml"
    path.write_text(f'name = "mesh"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\ngeometry = "wall.stl"\n{HEAD}')
    part = load_part(path)
    field = part.thickness_field()
    assert field.at(-80.0, -25.0) == pytest.approx(6.0)
    assert field.at(-50.0, -25.0) == pytest.approx(3.0)
    assert part.wall().thickness_mm == pytest.approx(6.0)   # nominal = the thickest
    records = {r["key"]: r for r in part.describe()["records"]}
    assert records["wall.geometry"]["value"] == "wall.stl"
    assert records["wall.scale"]["source"] == "default"


def test_mesh_placement_offset_moves_the_mesh_through_the_thickness_only(tmp_path):
    _stepped_stl(tmp_path / "wall.stl")
    path = tmp_path / "part.toml"
    path.write_text(f'name = "mesh"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\ngeometry = "wall.stl"\n'
                    f'scale = 1.0\noffset_mm = [0.0, 0.0, 1.0]\n{HEAD}')
    field = load_part(path).thickness_field()
    # a shift along Zw moves both faces: the thickness the rays measure is unchanged
    assert field.at(-80.0, -25.0) == pytest.approx(6.0)
    assert field.at(-50.0, -25.0) == pytest.approx(3.0)


def test_scale_without_geometry_is_refused(tmp_path):
    path = tmp_path / "part.toml"
    path.write_text(f'name = "m"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    f'scale = 1000.0\n{HEAD}')
    with pytest.raises(InputFileError, match="wall.scale: only applies to wall.geometry"):
        load_part(path)


def test_coefficients_from_thinwall_fit_out_need_no_retyping(tmp_path, capsys):
    """The JSON that `thinwall fit --out` writes is read as the part's coefficients."""
    from calibration_data import recordings_path

    assert main(["fit", str(recordings_path() / "trials.csv"), "--out", str(tmp_path / "fit")]) == 0
    capsys.readouterr()
    fit = json.loads((tmp_path / "fit" / "coefficients.json").read_text())
    wanted = next(g for g in fit["results"] if g["group"] == "2300")
    path = tmp_path / "part.toml"
    path.write_text(f'name = "fit"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n{HEAD}'
                    '[process]\nscenario = "scenario_face"\ncoefficients = "fit/coefficients.json"\n'
                    'group = "2300"\n')
    part = load_part(path)
    c = part.scenario().coefficients
    assert (c.ktc, c.krc, c.kac, c.kte, c.kre, c.kae) == tuple(
        wanted[k] for k in ("Ktc_N_per_mm2", "Krc_N_per_mm2", "Kac_N_per_mm2", "Kte_N_per_mm", "Kre_N_per_mm",
                            "Kae_N_per_mm"))
    assert part.process.group == "2300"


def test_position_error_csv_and_path_csv(tmp_path):
    (tmp_path / "err.csv").write_text("x_mm,error_mm\n-100,-0.1\n-50,-0.12\n0,-0.11\n")
    (tmp_path / "path.csv").write_text("x_mm,y_mm\n-90,-5\n-10,-5\n")
    path = tmp_path / "part.toml"
    path.write_text(f'name = "p"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n{HEAD}'
                    '[measurements]\nposition_error = ["err.csv", "case2"]\n'
                    '[support]\npaths = ["straight", "path.csv"]\ncontact_stiffness_N_per_mm = 1e4\n')
    part = load_part(path)
    csv_entry, case = part.measurements.position_error
    assert case == "case2"
    assert list(part.position_error(csv_entry)["error_mm"]) == [-0.1, -0.12, -0.11]
    assert part.support.paths[1] == (tmp_path / "path.csv").resolve()
    (tmp_path / "path.csv").write_text("x_mm,y_mm\n-90,-5\n-10,-70\n")
    with pytest.raises(InputFileError, match=r"support.paths\[1\] .*path point 2 .* outside the wall"):
        load_part(path)
    (tmp_path / "path.csv").write_text("x_mm,y_mm\n-90,-5\n-10,-5\n")
    (tmp_path / "err.csv").write_text("x_mm,error_mm\n-100,-0.1\n-50,-0.12\n-60,-0.11\n")
    with pytest.raises(InputFileError, match=r"measurements.position_error\[0\] .*strictly monotonic"):
        load_part(path)


def test_uff58_tap_test_is_accepted_and_read_by_stiffness(tmp_path):
    (tmp_path / "tap.uff").write_text("    -1\n    58\nrest of the dataset\n    -1\n")
    (tmp_path / "taps.csv").write_text("x_mm,y_mm,file\n-50,-6,tap.uff\n")
    path = tmp_path / "part.toml"
    path.write_text(f'name = "p"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n{HEAD}'
                    '[measurements]\nfrf = "taps.csv"\n')
    part = load_part(path)
    assert list(part.frf_index()["file"]) == [(tmp_path / "tap.uff").resolve()]
    # the file is a UFF58 header only: stiffness.read_frf refuses it, naming the file
    with pytest.raises(InputFileError, match="tap.uff"):
        part.frf_measurements()
