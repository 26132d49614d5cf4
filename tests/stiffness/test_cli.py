"""CLI: thinwall stiffness / frf / geometry — JSON shapes, files, no overwrite, errors write nothing."""

import json

import numpy as np
import pytest

from thinwall.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_stiffness_json_shape(capsys):
    code, out, _ = run(capsys, "stiffness", "--model", "beam", "--points=-10,-6;-125,-50", "--json")
    assert code == 0
    data = json.loads(out)
    assert set(data) == {"results", "warnings", "inputs"} and data["inputs"]["model"] == "beam"
    assert [set(p) for p in data["results"]] == [{"x_mm", "y_mm", "stiffness_N_per_mm"}] * 2
    assert data["results"][1]["y_mm"] == -50.0 and data["results"][1]["stiffness_N_per_mm"] > 1e4


@pytest.mark.parametrize("model", ["measured", "separable", "plate"])
def test_stiffness_models_and_path(capsys, model):
    code, out, _ = run(capsys, "stiffness", "--model", model, "--path", "rectangle", "--path-spacing", "5", "--json")
    assert code == 0
    pts = json.loads(out)["results"]
    assert len(pts) >= 30 and all(p["stiffness_N_per_mm"] > 0 for p in pts)


def test_clamp_point_is_null(capsys):
    code, out, _ = run(capsys, "stiffness", "--model", "plate", "--mesh-size", "10", "--points=-125,-101.6", "--json")
    assert code == 0 and json.loads(out)["results"][0]["stiffness_N_per_mm"] is None


def test_grid_csv_png_mesh_and_no_overwrite(capsys, tmp_path):
    csv, png, ply = tmp_path / "k.csv", tmp_path / "k.png", tmp_path / "k.ply"
    code, out, _ = run(capsys, "stiffness", "--model", "separable", "--grid", "6,4", "--csv", str(csv),
                       "--png", str(png), "--mesh-out", str(ply))
    assert code == 0 and csv.exists() and png.stat().st_size > 1000 and ply.stat().st_size > 100
    lines = csv.read_text().splitlines()
    assert lines[0] == "x_mm,y_mm,stiffness_N_per_mm" and len(lines) == 25
    before = csv.read_text()
    code, _, err = run(capsys, "stiffness", "--model", "beam", "--grid", "3,3", "--csv", str(csv))
    assert code == 2 and "exists" in err and csv.read_text() == before
    code, _, _ = run(capsys, "stiffness", "--model", "beam", "--grid", "3,3", "--csv", str(csv), "--force")
    assert code == 0 and len(csv.read_text().splitlines()) == 10


@pytest.mark.parametrize("argv, message", [
    (["--model", "beam", "--points=10,-6"], "outside the wall"),
    (["--model", "beam"], "exactly one of"),
    (["--model", "beam", "--points=-1,-1", "--grid", "2,2"], "exactly one of"),
    (["--model", "measured", "--points=-1,-1", "--elements", "3"], "does not take --elements"),
    (["--model", "plate", "--points=-1,-1", "--geometry", "missing.stl"], "not found"),
    (["--model", "beam", "--points=-1,-1", "--rigid-base", "--base-stiffness", "5"], "not both"),
    (["--model", "beam", "--grid", "2.5,3"], "positive integers"),
])
def test_stiffness_errors_write_nothing(capsys, tmp_path, argv, message):
    csv = tmp_path / "out.csv"
    code, out, err = run(capsys, "stiffness", *argv, "--csv", str(csv))
    assert code == 2 and message in err and err.startswith("thinwall stiffness: error:")
    assert not csv.exists() and out == ""


def test_geometry_tprofile_then_stiffness(capsys, tmp_path):
    stl = tmp_path / "tee.stl"
    code, out, _ = run(capsys, "geometry", "tprofile", "--out", str(stl), "--json")
    assert code == 0 and json.loads(out)["results"][0]["watertight"] is True
    code, out, _ = run(capsys, "stiffness", "--model", "plate", "--mesh-size", "10", "--geometry", str(stl),
                       "--points=-125,-6", "--json")
    box = run(capsys, "stiffness", "--model", "plate", "--mesh-size", "10", "--points=-125,-6", "--json")[1]
    assert json.loads(out)["results"][0]["stiffness_N_per_mm"] == pytest.approx(
        json.loads(box)["results"][0]["stiffness_N_per_mm"], rel=1e-10)


def test_geometry_pocket_and_thickness(capsys, tmp_path):
    stl, csv = tmp_path / "p.stl", tmp_path / "t.csv"
    assert run(capsys, "geometry", "pocket", "--pocket=-150,-100,-40,-10,4", "--out", str(stl))[0] == 0
    code, out, _ = run(capsys, "geometry", "thickness", str(stl), "--csv", str(csv), "--json")
    assert code == 0 and json.loads(out)["results"][0]["thickness_mm_min"] == pytest.approx(5.5)
    code, _, err = run(capsys, "geometry", "pocket", "--pocket=-150,-100,-40,-10,12", "--out", str(tmp_path / "q.stl"))
    assert code == 2 and "depth" in err and not (tmp_path / "q.stl").exists()


def test_frf_csv_static_limit(capsys, tmp_path):
    csv = tmp_path / "frf.csv"
    code, out, _ = run(capsys, "frf", "--model", "plate", "--mesh-size", "10", "--point=-125,-6", "--fmax", "2000",
                       "--n-freq", "101", "--csv", str(csv), "--json")
    assert code == 0
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert csv.read_text().splitlines()[0] == "freq_Hz,re_mm_per_N,im_mm_per_N"
    assert rows.shape == (101, 3) and rows[0, 0] == 0.0 and rows[-1, 0] == 2000.0
    data = json.loads(out)
    assert rows[0, 1] == pytest.approx(data["static_compliance_mm_per_N"], rel=1e-9)
    assert data["modes"][-1]["natural_frequency_Hz"] > 2 * 2000     # modes kept up to 2 x fmax


def test_frf_errors(capsys, tmp_path):
    code, _, err = run(capsys, "frf", "--model", "beam", "--point=-125,-6", "--fmax", "100", "--fmin", "200")
    assert code == 2 and "--fmin" in err
    code, _, err = run(capsys, "frf", "--model", "measured", "--point=-1,-1", "--fmax", "100")
    assert code == 2 and "invalid choice" in err


def test_negative_values_need_no_equals_sign(capsys):
    # argparse takes "-10,-6;..." as a value (thinwall.cli treats "-<digit>" as a number)
    code, out, _ = run(capsys, "stiffness", "--model", "beam", "--points", "-10,-6;-125,-50", "--json")
    assert code == 0 and [p["x_mm"] for p in json.loads(out)["results"]] == [-10.0, -125.0]
    code, out, _ = run(capsys, "frf", "--model", "beam", "--point", "-125,-6", "--fmax", "100", "--n-freq", "3",
                       "--json")
    assert code == 0 and json.loads(out)["point"] == {"x_mm": -125.0, "y_mm": -6.0}


@pytest.mark.parametrize("argv, message", [
    (["--grid", "100000,100000"], "--grid: 1e+10 query points, more than"),
    (["--path", "circle", "--path-spacing", "1e-6"], "--path-spacing: 1.571e+08 query points"),
    (["--points=-1,-1", "--png", "{tmp}/same.png", "--mesh-out", "{tmp}/same.png"], "must name different files"),
    (["--points=-1,-1", "--csv", "{tmp}", "--force"], "is a folder, not a file name"),
])
def test_stiffness_output_and_size_errors_write_nothing(capsys, tmp_path, argv, message):
    # a typo in --grid or --path-spacing must fail before it allocates; one file named twice, or a folder
    # given as a file, must fail before the first file is written
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    code, out, err = run(capsys, "stiffness", "--model", "beam", *argv)
    assert code == 2 and out == "" and message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_frf_rejects_a_point_on_the_rigid_clamp_and_too_many_frequencies(capsys):
    code, out, err = run(capsys, "frf", "--model", "plate", "--mesh-size", "25", "--point", "-125,-101.6",
                         "--fmax", "2000")
    assert code == 2 and out == "" and "lies on the rigidly clamped edge" in err
    code, out, err = run(capsys, "frf", "--model", "beam", "--point", "-125,-6", "--fmax", "2000", "--n-freq",
                         "100000000")
    assert code == 2 and out == "" and "--n-freq must be at most" in err
