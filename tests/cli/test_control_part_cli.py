"""``thinwall control --part``, ``control sweep --part`` and ``control tune --part`` (issue 10 §3)."""

from __future__ import annotations

import json

import pytest

from thinwall.cli import main

#: whole controller passes on the example part (10-30 s together): the slow run (CI) runs them;
#: the default run keeps the pipeline's own tests (tests/pipelines/test_control_pipeline.py)
pytestmark = pytest.mark.slow


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_control_on_a_part_is_the_pipeline_run(capsys):
    from thinwall.parts import resolve_part
    from thinwall.pipelines.control import run_controller_for_part

    code, out, err = run(capsys, "control", "--part", "pocketed_rib", "--controller", "tcm", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert set(doc) >= {"results", "warnings", "inputs"} and doc["inputs"]["part"].startswith("pocketed_rib")
    expected = run_controller_for_part(resolve_part("pocketed_rib"), "tcm").record()
    assert doc["results"][0]["mean_sle_mm"] == pytest.approx(expected["mean_sle_mm"], rel=1e-12)
    # the part's 350 N force limit applies by default (issue 20 §3): TCM is capped (measured 78 %
    # better than the unsupported pass); without the limit it drives the thickness error to (near) zero
    limited = doc["results"][0]["improvement_pct"]
    code, out, err = run(capsys, "control", "--part", "pocketed_rib", "--controller", "tcm", "--no-limit", "--json")
    assert code == 0, err
    free = json.loads(out)["results"][0]["improvement_pct"]
    assert free > 95.0 and 50.0 < limited < free


def test_control_text_names_the_part_and_the_contact_force(capsys):
    code, out, _ = run(capsys, "control", "--part", "pocketed_rib", "--controller", "fcm")
    assert code == 0
    assert out.startswith("part pocketed_rib") and "contact needs >=" in out


@pytest.mark.parametrize("argv, message", [
    (("control", "--part", "pocketed_rib", "--path", "circle"), "leaves the wall"),
    (("control", "--part", "pocketed_rib", "--case", "1"), "--case: not with --part"),
    (("control", "--position-error", "x.csv"), "--position-error: needs --part"),
    (("control", "--gains", "tuned"), "--gains tuned: needs --part"),
    (("control", "--part", "no_such_part"), "no_such_part"),
    (("control", "sweep"), "give a study NAME"),
    (("control", "sweep", "cases", "--part", "pocketed_rib"), "not both"),
])
def test_what_the_loop_cannot_do_is_one_line_and_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1


def test_tune_meets_the_settling_target_over_the_part_range(capsys):
    code, out, err = run(capsys, "control", "tune", "--part", "pocketed_rib", "--controller", "tcm",
                         "--settling", "0.1", "--json")
    assert code == 0, err
    record = json.loads(out)["results"][0]
    assert record["worst_settling_time_s"] <= 0.1 + 1e-9


def test_sweep_on_a_part_runs_every_controller_on_every_path(capsys):
    code, out, err = run(capsys, "control", "sweep", "--part", "pocketed_rib", "--controllers", "none,tcm",
                         "--json")
    assert code == 0, err
    rows = json.loads(out)["results"]
    assert {r["controller"] for r in rows} == {"none", "tcm"}
    by = {r["controller"]: r for r in rows}
    assert abs(by["tcm"]["mean_sle_mm"]) < abs(by["none"]["mean_sle_mm"])


def _part_with_gains(tmp_path, gains: str):
    import shutil

    from thinwall.parts import resolve_part

    folder = tmp_path / "part"
    shutil.copytree(resolve_part("pocketed_rib").file.parent, folder)
    text = (folder / "part.toml").read_text()
    (folder / "part.toml").write_text(text.replace('paths = ["straight"]', f'paths = ["straight"]\ngains = {gains}', 1))
    return folder / "part.toml"


def test_gains_from_the_part_file_drive_the_loop(tmp_path, capsys):
    from controllers.pid import PIDGains
    from thinwall.parts import load_part
    from thinwall.pipelines.control import run_controller_for_part

    path = _part_with_gains(tmp_path, "{ tcm = { kp = -0.25, ki = -50.0 } }")
    code, out, err = run(capsys, "control", "--part", str(path), "--controller", "tcm", "--json")
    assert code == 0, err
    record = json.loads(out)["results"][0]
    assert record["gains_source"] == "part file support.gains"
    given = run_controller_for_part(load_part(path), "tcm",
                                    gains=PIDGains(kp=-0.25, ki=-50.0, kd=0.0, input_unit="mm")).record()
    assert record["mean_sle_mm"] == given["mean_sle_mm"]


@pytest.mark.parametrize("gains, message", [
    ("{ tcm = { kp = 0.25, ki = -50.0 } }", "wrong sign"),
    ("{ tcmx = { kp = -0.25 } }", "no controller 'tcmx'"),
    ("{ none = { kp = 1.0 } }", "no feedback loop"),
    ("{ tcm = { kp = -0.25, kq = 1.0 } }", "support.gains.tcm"),
])
def test_bad_part_gains_are_one_line(tmp_path, capsys, gains, message):
    path = _part_with_gains(tmp_path, gains)
    code, out, err = run(capsys, "control", "--part", str(path), "--controller", "tcm")
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
