"""The pocket benchmark: measured per-pocket errors against the form-error models (small one-pocket solid)."""

import numpy as np
import pandas as pd
import pytest

from pocket_milling.benchmark import MODELS, predict_measured, read_measured_sle, score_models
from pocket_milling.layout import PocketProfile
from pocket_milling.model import Pad, PocketPartModel, PocketSolver
from pocket_milling.process import pocket_tool, published_coefficients
from thinwall_base.errors import InputFileError

TOOL = pocket_tool()
CO, _ = published_coefficients()
PAD = Pad(size_mm=16.0)


@pytest.fixture(scope="module")
def solver():
    profile = PocketProfile(length_mm=42, width_mm=44, height_mm=20, pocket_length_mm=40, pocket_width_mm=30,
                            pocket_depth_mm=10, floor_mm=2, wall_mm=2, columns=1, rows=1)
    return PocketSolver(PocketPartModel(profile=profile, element_mm=10.0))


def _rows():
    rows = []
    for part in ("AU", "AS", "CU"):
        rows += [(part, 1, "floor", 20.0, 15.0), (part, 1, "floor", 10.0, 7.5), (part, 1, "wall y0", 20.0, 7.0)]
    return pd.DataFrame(rows, columns=["part", "pocket", "where", "u_or_s_mm", "v_or_h_mm"])


@pytest.mark.slow   # ~3 s on an idle machine (carried wall tables for every model and part)
def test_the_model_that_made_the_data_scores_zero_and_the_others_do_not(solver, tmp_path):
    base = _rows().assign(sle_mm=0.0)
    truth = predict_measured(solver, TOOL, CO, PAD, base)["roughing carried, pad held"]
    path = tmp_path / "sle.csv"
    path.write_text("# SYNTHETIC test data\n" + base.assign(sle_mm=truth.round(12)).to_csv(index=False))
    measured = read_measured_sle(path, 1)
    scores = score_models(predict_measured(solver, TOOL, CO, PAD, measured))
    overall = scores[scores["part"] == "all"].set_index(["model", "where"])["rms_mm"]
    assert overall[("roughing carried, pad held", "floor")] < 1e-9
    assert overall[("roughing carried, pad held", "walls")] < 1e-9
    assert overall[("finishing, pad held", "floor")] > 1e-4     # the finishing-only model misses the roughing
    assert set(scores["model"]) == {m[0] for m in MODELS}


def test_unsupported_parts_do_not_depend_on_the_pad_mode(solver):
    rows = _rows()
    p = predict_measured(solver, TOOL, CO, PAD, rows[(rows["part"] == "CU") & (rows["where"] == "floor")].assign(sle_mm=0.0))
    cu = p[p["part"] == "CU"]
    np.testing.assert_allclose(cu["finishing, pad held"], cu["finishing, pad force-controlled"])
    np.testing.assert_allclose(cu["roughing carried, pad held"], cu["roughing carried, pad force-controlled"])


@pytest.mark.parametrize("text, needle", [
    ("part,pocket,where,u_or_s_mm,v_or_h_mm\nAU,1,floor,1,1\n", "missing column"),
    ("part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm\nXX,1,floor,1,1,0.01\n", "'part'"),
    ("part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm\nAU,9,floor,1,1,0.01\n", "'pocket'"),
    ("part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm\nAU,1,roof,1,1,0.01\n", "'where'"),
    ("part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm\nAU,1,floor,1,x,0.01\n", "'v_or_h_mm'"),
    ("part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm\nAU,1,floor,1,1,40\n", "in um"),
])
def test_bad_measured_files_are_refused_naming_the_column(tmp_path, text, needle):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputFileError, match=needle):
        read_measured_sle(path, 8)


def test_a_one_point_command_refuses_several_points_naming_the_option(capsys):
    """pocket frf / pad-fit take one point: two are refused in one line (was a bare unpacking error)."""
    from thinwall.cli import main

    assert main(["pocket", "frf", "--pocket", "1", "--uv", "10,10;20,20"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["thinwall pocket: error: --uv: one point expected here, got 2"]
