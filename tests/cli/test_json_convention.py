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
