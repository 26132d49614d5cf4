"""Every ``--json`` follows one convention (issue 8 §3): ``{"results": [records], "warnings": [str],
"inputs": {...}}``, and an error with ``--json`` is ``{"error": "..."}`` on stdout, one line on stderr,
exit status 2. Each subcommand is run once through ``thinwall.cli.main``."""

from __future__ import annotations

import json
import math

import pytest

from thinwall.cli import main

FAST = {
    "fit": ["fit", "--example"],
    "forces": ["forces", "--scenario", "scenario_peripheral"],
    "data list": ["data", "list"],
    "data show (table)": ["data", "show", "sle_measured"],
    "data show (parameters)": ["data", "show", "controller_gains"],
    "stiffness": ["stiffness", "--model", "measured", "--points", "-10,-6;-125,-6"],
    "stiffness --path": ["stiffness", "--model", "measured", "--path", "rectangle", "--path-spacing", "10"],
    "frf": ["frf", "--model", "beam", "--point", "-125,-6", "--fmax", "500", "--n-freq", "5"],
    "geometry tprofile": ["geometry", "tprofile", "--out", "t.stl"],
    "geometry pocket": ["geometry", "pocket", "--pocket", "-150,-100,-40,-10,4", "--out", "p.stl"],
    "sle models": ["sle", "models"],
    "sle predict": ["sle", "predict", "--model", "static", "--support-force", "120"],
    "sle sweep": ["sle", "sweep", "--model", "static", "--forces", "0,280", "--step", "50"],
    "sle benchmark": ["sle", "benchmark", "--models", "static,npm"],
    "control": ["control", "--controller", "tcm", "--case", "1"],
    "control sweep tuning": ["control", "sweep", "tuning"],
    "report": ["report", "--out", "r", "--sections", "forces", "--no-progress"],
    "simulate": ["simulate", "--mode", "800,0.03,2500", "--depth", "1", "--x", "0:-5"],
}
SLOW = {
    "sle reproduce": ["sle", "reproduce"],
    "control sweep cases": ["control", "sweep", "cases"],
    "control sweep stiffness": ["control", "sweep", "stiffness"],
    "control sweep paths": ["control", "sweep", "paths"],
    "control sweep immersion": ["control", "sweep", "immersion"],
    "control sweep peripheral": ["control", "sweep", "peripheral"],
}
#: fit.py and its JSON belong to the fit rewrite (issue 8 §2, forcecoef.fit_trial_table); until it lands
#: the fit document is the old {"groups": ...}. Strict: this fails as soon as fit follows the convention.
PENDING: dict[str, str] = {}  # subcommands whose JSON is not converted yet (none)


def _params(commands, *marks):
    return [pytest.param(argv, id=name, marks=[*marks] + ([pytest.mark.xfail(reason=PENDING[name], strict=True)]
                                                          if name in PENDING else []))
            for name, argv in commands.items()]


def _run_json(capsys, argv):
    code = main([*argv, "--json"])
    out, err = capsys.readouterr()
    return code, out, err


def _check_shape(document: dict) -> None:
    assert isinstance(document, dict)
    assert isinstance(document["results"], list) and document["results"]
    assert all(isinstance(record, dict) and record for record in document["results"])
    assert isinstance(document["warnings"], list) and all(isinstance(w, str) for w in document["warnings"])
    assert isinstance(document["inputs"], dict)
    # records carry scalars (or short lists such as bounds); no record hides a table inside itself
    for record in document["results"]:
        for key, value in record.items():
            assert not (isinstance(value, list) and value and isinstance(value[0], dict)), key


@pytest.mark.parametrize("argv", _params(FAST) + _params(SLOW, pytest.mark.slow))
def test_every_subcommand_follows_the_json_convention(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)   # commands that write files write them here
    code, out, err = _run_json(capsys, argv)
    assert code == 0, err
    _check_shape(json.loads(out))


def test_inputs_hold_the_options_as_given(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, _ = _run_json(capsys, ["stiffness", "--model", "beam", "--points", "-10,-6", "--csv", "k.csv"])
    inputs = json.loads(out)["inputs"]
    assert code == 0 and inputs["csv"] == "k.csv" and inputs["points"] == "-10,-6" and inputs["model"] == "beam"
    assert "func" not in inputs and "json" not in inputs


def test_units_are_in_the_key_names(capsys):
    code, out, _ = _run_json(capsys, ["stiffness", "--model", "measured", "--points", "-10,-6"])
    (record,) = json.loads(out)["results"]
    assert code == 0 and set(record) == {"x_mm", "y_mm", "stiffness_N_per_mm"}
    assert math.isclose(record["stiffness_N_per_mm"], 2381.0, rel_tol=1e-3)   # README: k = 2381 N/mm at X -10


def test_warnings_carry_the_runs_notes(capsys):
    code, out, _ = _run_json(capsys, ["control", "--controller", "none", "--case", "2"])
    document = json.loads(out)
    assert code == 0 and any("RECONSTRUCTED" in w for w in document["warnings"])


@pytest.mark.parametrize("argv, fragment", [
    (["stiffness", "--model", "foo"], "invalid choice: 'foo'"),                          # argparse usage error
    (["data", "show", "nope"], "unknown calibration table 'nope'"),                        # ThinwallError
    (["fit", "missing_trials.csv"], "missing_trials.csv"),                                 # fit too
    (["control", "--path", "square"], "unknown path 'square'"),
])
def test_an_error_with_json_is_json_on_stdout_and_one_line_on_stderr(argv, fragment, capsys, tmp_path,
                                                                      monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run_json(capsys, argv)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and fragment in err
    assert json.loads(out) == {"error": err.strip()}
    assert list(tmp_path.iterdir()) == []


def test_an_error_without_json_prints_nothing_on_stdout(capsys):
    code = main(["data", "show", "nope"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and "unknown calibration table" in err


def test_the_offered_controllers_and_cases_are_the_registered_ones():
    """--controller/--case list the names without importing the controllers; they must follow the registry."""
    from controllers.position_error import available_cases
    from controllers.registry import available_controllers
    from thinwall.cli.control import CASES, CONTROLLERS

    assert CONTROLLERS == tuple(available_controllers()) and CASES == tuple(available_cases())


# ----------------------------------------------------------------------------- one shape, thesis or part
# issue 20 §3: the records of `control --part`, `sle predict --part` and `frf --measured` had other keys than
# the thesis runs (gains and contact nested; no step_metrics, model, converged, summary, top-level modes).


def _document(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run_json(capsys, argv)
    assert code == 0, err
    document = json.loads(out)
    _check_shape(document)
    return document


@pytest.mark.slow   # the part's calibrated map and two passes: ~3 s
def test_control_records_have_one_shape_thesis_or_part(capsys, tmp_path, monkeypatch):
    from controllers.runs import RECORD_KEYS

    thesis = _document(capsys, tmp_path, monkeypatch, ["control", "--controller", "tcm", "--case", "1"])
    part = _document(capsys, tmp_path, monkeypatch, ["control", "--part", "pocketed_rib", "--controller", "tcm"])
    assert tuple(thesis["results"][0]) == tuple(part["results"][0]) == RECORD_KEYS
    assert set(thesis) == set(part) == {"results", "warnings", "inputs", "gains", "contact", "step", "step_metrics"}
    # every value a scalar or a list of strings; the gains flat, the events' details in `contact`
    for document in (thesis, part):
        record = document["results"][0]
        assert all(not isinstance(v, dict) for v in record.values())
        assert record["ki_per_s"] == document["gains"]["ki"] == -38.3   # Eq 4.2 on both
        assert record["contact_events"] == [e["kind"] for e in document["contact"]["events"]]
    assert thesis["results"][0]["case"] == 1 and part["results"][0]["case"] is None
    assert part["results"][0]["contact_force_needed_N"] > 0 and thesis["results"][0]["contact_force_needed_N"] > 0


@pytest.mark.slow   # the part's calibrated map and FRFs: ~2 s
def test_sle_predict_records_have_one_shape_thesis_or_part(capsys, tmp_path, monkeypatch):
    from thinwall.cli.sle import PREDICT_RECORD_KEYS

    argv = ["sle", "predict", "--model", "static", "--support-force", "120"]
    thesis = _document(capsys, tmp_path, monkeypatch, argv)
    part = _document(capsys, tmp_path, monkeypatch, [*argv, "--part", "pocketed_rib"])
    assert set(thesis) == set(part) >= {"model", "converged", "summary", "interval"}
    assert all(tuple(r) == PREDICT_RECORD_KEYS for d in (thesis, part) for r in d["results"])
    assert thesis["interval"] == "not computed" and thesis["results"][0]["sle_low_mm"] is None
    assert all(r["sle_low_mm"] <= r["sle_mm"] <= r["sle_high_mm"] for r in part["results"])


@pytest.mark.slow   # three tap tests fitted: ~2 s
def test_frf_modes_have_one_shape_fe_or_measured(capsys, tmp_path, monkeypatch):
    """The FE FRF's results are receptance samples and the measured one's the tapped points (they are not
    the same thing); the modes are one top-level list of one shape in both."""
    from thinwall.cli.frf import MODE_KEYS

    fe = _document(capsys, tmp_path, monkeypatch, FAST["frf"])
    measured = _document(capsys, tmp_path, monkeypatch, ["frf", "--part", "pocketed_rib", "--measured",
                                                         "--point", "-60,-6"])
    assert {"model", "modes"} <= set(fe) & set(measured)
    assert all(tuple(m) == MODE_KEYS for d in (fe, measured) for m in d["modes"])
    assert fe["modes"][0]["x_mm"] == -125.0 and fe["modes"][0]["source"] == "beam FE model"
    tapped = {(r["x_mm"], r["y_mm"]) for r in measured["results"]}
    assert {(m["x_mm"], m["y_mm"]) for m in measured["modes"] if m["source"] != "interpolated"} == tapped
    assert [m["x_mm"] for m in measured["modes"] if m["source"] == "interpolated"] == [-60.0, -60.0]
