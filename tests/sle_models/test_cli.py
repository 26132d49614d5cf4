"""``thinwall sle``: JSON on stdout, CSV with units, no overwrite without --force, one-line errors."""

import json

import pandas as pd
import pytest

from thinwall.cli import main


def run(capsys, *argv):
    code = main(["sle", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_models_lists_requirements(capsys):
    code, out, _ = run(capsys, "models", "--json")
    assert code == 0
    rows = {r["model"]: r for r in json.loads(out)["results"]}
    assert list(rows) == ["static", "frequency", "hybrid", "epm", "npm", "npm-m", "ours-shape", "simulation"]
    assert rows["hybrid"]["requires"] == ["stiffness", "frf"]


def test_predict_writes_a_csv_with_units_and_refuses_to_overwrite(capsys, tmp_path):
    target = tmp_path / "sle.csv"
    code, out, _ = run(capsys, "predict", "--model", "epm", "--support-force", "120", "--x=-10,-125",
                       "--csv", str(target), "--json")
    assert code == 0
    payload = json.loads(out)
    assert payload["model"] == "epm" and payload["converged"] is True and len(payload["results"]) == 2
    frame = pd.read_csv(target)
    assert list(frame.columns) == ["x_mm", "y_mm", "support_force_N", "sle_mm", "cutting_force_N",
                                   "peak_cutting_force_N", "stiffness_N_per_mm", "cutting_deflection_mm",
                                   "support_deflection_mm", "effective_depth_mm"]
    before = target.read_bytes()
    code, _, err = run(capsys, "predict", "--model", "static", "--x=-10", "--csv", str(target))
    assert code == 2 and "exists; pass --force" in err and target.read_bytes() == before
    code, _, _ = run(capsys, "predict", "--model", "static", "--x=-10", "--csv", str(target), "--force")
    assert code == 0 and len(pd.read_csv(target)) == 1


@pytest.mark.parametrize(("argv", "message"), [
    (("predict", "--model", "nope"), "unknown SLE model 'nope'; known models: static, frequency"),
    (("predict", "--model", "static", "--x", "5"), "lies outside the wall"),
    (("predict", "--model", "npm", "--generating-force", "peak"), "--generating-force does not apply to model 'npm'"),
    (("predict", "--model", "static", "--stiffness", "nomap"), "nomap"),
    (("benchmark", "--models", "static,bogus"), "unknown SLE model 'bogus'"),
])
def test_errors_are_one_line_with_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1 and err.startswith("thinwall sle: error: ")


def test_benchmark_json_shape(capsys, tmp_path):
    code, out, _ = run(capsys, "benchmark", "--models", "static,npm", "--json", "--csv", str(tmp_path / "p.csv"))
    assert code == 0
    payload = json.loads(out)
    assert list(payload) == ["results", "warnings", "inputs", "validation", "forces_N", "coverage"]
    # the same coverage records as `sle benchmark --part` (issue 20 §2: CLI, JSON and reports agree)
    npm = next(c for c in payload["coverage"] if c["model"] == "npm" and c["validation"] == "leave-one-out")
    assert npm["n_points"] == 60 and npm["n_with_interval"] == 60 and npm["label"].startswith("95 %")
    assert {tuple(r) for r in payload["results"]} == {
        ("model", "validation", "support_force_N", "max_abs_mm", "max_signed_mm", "mean_mm", "rms_mm")}
    assert len(pd.read_csv(tmp_path / "p.csv")) == 2 * 2 * 5 * 12


def test_sweep_text(capsys):
    code, out, _ = run(capsys, "sweep", "--model", "static", "--forces", "0,280", "--step", "50")
    assert code == 0
    assert "best constant force (mean)" in out and "zero-SLE profile" in out


def test_empty_positions_and_benchmark_height_are_refused(capsys):
    code, out, err = run(capsys, "predict", "--model", "static", "--x", "")
    assert code == 2 and out == "" and "--x: no positions given" in err
    # Table 6.3 was probed at Yw = -6 mm only: the benchmark has no --y
    code, out, err = run(capsys, "benchmark", "--models", "static", "--y", "-9")
    assert code == 2 and out == "" and "unrecognized arguments: --y" in err


def test_negative_positions_need_no_equals_sign(capsys):
    code, out, _ = run(capsys, "predict", "--model", "static", "--x", "-10,-125", "--y", "-6", "--json")
    assert code == 0 and [p["x_mm"] for p in json.loads(out)["results"]] == [-10.0, -125.0]
