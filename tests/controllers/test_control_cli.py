"""``thinwall control``: JSON keys, errors on bad input, nothing written on failure."""

import json

import pytest

from controllers.runs import JSON_KEYS
from thinwall.cli import main


def run_cli(capsys, *argv):
    code = main(["control", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_has_exactly_the_issue_keys_first(capsys):
    code, out, err = run_cli(capsys, "--controller", "fmm", "--case", "1", "--json")
    assert code == 0
    payload = json.loads(out)["results"][0]
    assert tuple(payload)[:len(JSON_KEYS)] == JSON_KEYS
    assert payload["controller"] == "fmm" and payload["case"] == 1
    assert 8.0 < payload["improvement_pct"] < 13.0
    assert payload["contact_lost"] is False
    assert payload["rise_time_s"] == pytest.approx(0.06) and payload["settling_time_s"] == pytest.approx(0.1)


def test_text_output_and_csv(capsys, tmp_path):
    target = tmp_path / "run.csv"
    code, out, _err = run_cli(capsys, "--controller", "tcm", "--case", "2", "--path", "rectangle", "--safe",
                              "--csv", str(target))
    assert code == 0
    assert "RECONSTRUCTED" in out and "force limit 350 N" in out
    header = target.read_text().splitlines()[0]
    assert header.startswith("time_s,s_mm,x_mm,y_mm,stiffness_N_per_mm")
    before = target.read_text()
    code, _out, err = run_cli(capsys, "--controller", "tcm", "--csv", str(target))
    assert code == 2 and "exists; pass --force" in err
    assert target.read_text() == before


@pytest.mark.parametrize("argv, message", [
    (["--controller", "pid"], "invalid choice: 'pid'"),
    (["--path", "square"], "unknown path 'square'; known paths: circle, rectangle, straight"),
    (["--case", "3"], "invalid choice: 3"),
    (["--period", "0"], "argument --period: must be a finite number > 0"),
    (["--period", "-0.01"], "argument --period: must be a finite number > 0"),
    (["--force-limit", "0"], "argument --force-limit: must be a finite number > 0"),
    (["--force-limit", "-350"], "argument --force-limit: must be a finite number > 0"),
    (["--radial-immersion", "0"], r"radial immersion must lie in (0, 100] %"),
    (["--radial-immersion", "100.5"], r"radial immersion must lie in (0, 100] %"),
    (["--controller", "tcm", "--kp", "0.192", "--ki", "38.3"], "wrong sign for the plant"),
    (["--controller", "fmm", "--ki", "-0.02"], "positive feedback"),
    (["--controller", "planner", "--kp", "1"], "has no feedback loop"),
    (["--stiffness", "rubber"], "unknown stiffness model 'rubber'"),
])
def test_bad_input_is_one_line_and_writes_nothing(capsys, tmp_path, argv, message):
    target = tmp_path / "never.csv"
    code, out, err = run_cli(capsys, *argv, "--csv", str(target))
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert not target.exists() and out == ""


def test_sweep_prints_rows_and_rejects_unknown_studies(capsys, tmp_path):
    code, out, _err = run_cli(capsys, "sweep", "tuning", "--json")
    assert code == 0
    payload = json.loads(out)
    assert payload["study"] == "tuning" and len(payload["results"]) == 4
    assert {"thesis_ki", "tuned_ki"} <= set(payload["results"][0])
    code, _out, err = run_cli(capsys, "sweep", "everything", "--csv", str(tmp_path / "x.csv"))
    assert code == 2 and "unknown study 'everything'; known studies: cases, stiffness" in err
    assert not (tmp_path / "x.csv").exists()
