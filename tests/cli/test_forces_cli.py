"""`thinwall forces` end to end through thinwall.cli.main."""

import json

import numpy as np
import pandas as pd
import pytest

from thinwall.cli import main

PERIPHERAL = ["--flutes", "2", "--diameter", "20", "--helix", "25", "--feed", "0.1", "--rpm", "7000",
              "--axial-depth", "10", "--radial-depth", "2", "--milling", "down",
              "--ktc", "1168", "--krc", "632", "--kte", "0.75", "--kre", "0.27"]


def run(capsys, *argv):
    code = main(["forces", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_has_the_documented_shape(capsys):
    code, out, err = run(capsys, *PERIPHERAL, "--steps-per-rev", "3600", "--json")
    assert code == 0 and err == ""
    payload = json.loads(out)  # nothing but JSON on stdout
    assert [r["component"] for r in payload["results"]] == ["Fx", "Fy", "Fz"]
    for record in payload["results"]:
        assert set(record) == {"component", "mean_N", "min_N", "max_N", "closed_form_mean_N"}
    assert _component(out, "Fy")["max_N"] == pytest.approx(430.0, rel=0.03)  # D.2: 430 N
    assert payload["totals"]["samples"] == 3600 and payload["inputs"]["steps_per_rev"] == 3600


def _component(out: str, name: str) -> dict:
    """The --json record of force component ``name``."""
    return next(r for r in json.loads(out)["results"] if r["component"] == name)


def test_scenario_with_override(capsys):
    code, out, _ = run(capsys, "--scenario", "scenario_face", "--json")
    base = _component(out, "Fz")["mean_N"]
    code, out, _ = run(capsys, "--scenario", "scenario_face", "--helix", "35", "--json")
    assert code == 0
    assert base > 0 > _component(out, "Fz")["mean_N"]


def test_csv_columns_and_no_overwrite(tmp_path, capsys):
    target = tmp_path / "f.csv"
    code, out, _ = run(capsys, *PERIPHERAL, "--revolutions", "2", "--csv", str(target))
    assert code == 0 and "wrote" in out
    frame = pd.read_csv(target)
    assert list(frame.columns[:5]) == ["angle_deg", "time_s", "Fx_N", "Fy_N", "Fz_N"]
    assert len(frame) == 720 and np.all(np.diff(frame["time_s"]) > 0)
    before = target.read_bytes()
    code, _, err = run(capsys, *PERIPHERAL, "--csv", str(target))
    assert code == 2 and "exists" in err and "--force" in err and target.read_bytes() == before
    assert run(capsys, *PERIPHERAL, "--csv", str(target), "--force")[0] == 0


@pytest.mark.parametrize("argv, message", [
    (["--flutes", "2"], "missing --diameter"),
    (PERIPHERAL + ["--radial-depth", "30"], "exceeds the tool diameter"),
    (PERIPHERAL + ["--feed", "-1"], "argument --feed: must be a finite number > 0"),
    (PERIPHERAL + ["--flutes", "0"], "argument --flutes: must be an integer >= 1"),
    (["--scenario", "no_such_scenario"], "unknown"),
    (PERIPHERAL + ["--pitch", "100,100"], "summing to 360"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, argv, message):
    target = tmp_path / "never.csv"
    code, out, err = run(capsys, *argv, "--csv", str(target))
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1
    assert not target.exists()


def test_a_diameter_in_metres_is_named(capsys):
    code, out, _ = run(capsys, "--flutes", "3", "--diameter", "0.02", "--helix", "30", "--feed", "0.1",
                       "--rpm", "4300", "--axial-depth", "2", "--radial-depth", "0.01", "--ktc", "800",
                       "--krc", "300")
    assert code == 0
    assert out.splitlines()[-1] == ("warning: diameter 0.02 mm is below 0.5 mm: it looks like metres; "
                                    "give millimetres unless this is micro-milling (0.02 m = 20 mm)")
    code, out, _ = run(capsys, "--scenario", "scenario_peripheral")
    assert code == 0 and "warning" not in out



def test_forces_take_the_fit_output_and_a_part(tmp_path, capsys):
    """The JSON `thinwall fit --out` writes is read as the coefficients: no retyping (issue 10 §1)."""
    import json

    import calibration_data
    from thinwall.cli import main

    assert main(["fit", str(calibration_data.recordings_path() / "trials.csv"), "--out", str(tmp_path / "fit")]) == 0
    capsys.readouterr()
    fit = json.loads((tmp_path / "fit" / "coefficients.json").read_text())
    group = next(g for g in fit["results"] if g["group"] == "4300")
    assert main(["forces", "--scenario", "scenario_face", "--coefficients", str(tmp_path / "fit" / "coefficients.json"),
                 "--group", "4300", "--json"]) == 0
    by_json = json.loads(capsys.readouterr().out)
    options = [f"--{k.lower()}={group[f'{k}_N_per_mm2' if k.endswith('c') else f'{k}_N_per_mm']!r}"
               for k in ("Ktc", "Krc", "Kac", "Kte", "Kre", "Kae")]
    assert main(["forces", "--scenario", "scenario_face", *options, "--json"]) == 0
    by_hand = json.loads(capsys.readouterr().out)
    assert by_json["results"] == by_hand["results"]
    assert main(["forces", "--scenario", "scenario_face", "--coefficients",
                 str(tmp_path / "fit" / "coefficients.json")]) == 2
    assert "--group" in capsys.readouterr().err
    assert main(["forces", "--part", "pocketed_rib", "--json"]) == 0
