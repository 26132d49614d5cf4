"""``thinwall sle predict|sweep|benchmark|reproduce --part`` (issue 10 §2)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from thinwall.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_predict_on_a_part_carries_its_interval(capsys):
    code, out, err = run(capsys, "sle", "predict", "--part", "pocketed_rib", "--model", "static",
                         "--support-force", "50", "--x", "-150,-90,-30", "--json")
    assert code == 0, err
    doc = json.loads(out)
    rows = doc["results"]
    assert [r["x_mm"] for r in rows] == [-150.0, -90.0, -30.0]
    for r in rows:
        assert r["sle_low_mm"] <= r["sle_mm"] <= r["sle_high_mm"]
    assert doc["inputs"]["part_option"] == "pocketed_rib" and doc["inputs"]["synthetic"] is True


def test_static_prediction_on_a_part_is_the_hand_formula(capsys):
    """Static model: SLE = (Fc - Fs)/k with the part's own calibrated map, checked by hand."""
    from thinwall.parts import resolve_part
    from thinwall.pipelines.sle import sle_inputs_for_part

    code, out, _ = run(capsys, "sle", "predict", "--part", "pocketed_rib", "--model", "static",
                       "--support-force", "50", "--x", "-120,-60", "--json")
    assert code == 0
    rows = json.loads(out)["results"]
    case = sle_inputs_for_part(resolve_part("pocketed_rib"), x_mm=[-120.0, -60.0], need_frf=False).case
    k = case.stiffness.stiffness_N_per_mm(np.array([-120.0, -60.0]), case.y_mm)
    for r, ki in zip(rows, k):
        assert r["sle_mm"] == pytest.approx((r["cutting_force_N"] - 50.0) / ki, rel=1e-9)


def test_sweep_on_a_part_falls_with_the_support_force(capsys):
    code, out, err = run(capsys, "sle", "sweep", "--part", "pocketed_rib", "--model", "static",
                         "--forces", "0,50,100", "--json")
    assert code == 0, err
    rows = json.loads(out)["results"]
    means = [np.mean([r["sle_mm"] for r in rows if r["support_force_N"] == f]) for f in (0.0, 50.0, 100.0)]
    assert means[0] > means[1] > means[2]


def test_benchmark_on_a_part_scores_against_its_own_table_with_coverage(capsys):
    code, out, err = run(capsys, "sle", "benchmark", "--part", "pocketed_rib", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert {"results", "warnings", "inputs", "coverage"} <= set(doc)
    assert {r["validation"] for r in doc["results"]} == {"in-sample", "leave-one-out"}
    # the synthetic table was made by the static model: static is best, within the 5 um noise (x3)
    overall = {(c["model"], c["validation"]): c for c in doc["coverage"]}
    assert overall[("static", "leave-one-out")]["rms_mm"] < 3 * 0.005


def test_reproduce_needs_the_thesis_part(capsys):
    code, out, err = run(capsys, "sle", "reproduce", "--part", "pocketed_rib")
    assert code == 2 and "only the thesis part" in err


@pytest.mark.parametrize("option", [("--stiffness", "beam"), ("--scenario", "scenario_face")])
def test_options_that_contradict_the_part_are_refused(capsys, option):
    code, _, err = run(capsys, "sle", "predict", "--part", "pocketed_rib", "--model", "static", *option)
    assert code == 2 and "not with --part" in err
