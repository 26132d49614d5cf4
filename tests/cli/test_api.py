"""The public API (``import thinwall``): cheap to import, documented, and the README's example runs."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import thinwall

README = Path(__file__).resolve().parents[2] / "README.md"
API = ["fit_trial_table", "build_map", "load_part", "stiffness_at", "sle_case", "predict_sle", "run_controller", "build_report",
       "write_report", "check_installation"]


def _python_api_example() -> str:
    """Every ```python block of the README's "Python API" section, in order."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## Python API", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "the README's Python API section has no python example"
    return "\n".join(blocks)


def test_import_thinwall_loads_no_numerical_package():
    code = ("import sys, thinwall, thinwall.cli; heavy = [m for m in ('numpy', 'pandas', 'scipy', 'matplotlib', "
            "'control', 'forcecoef', 'stiffness', 'sle_models', 'controllers', 'reports') if m in sys.modules]; "
            "print(heavy)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert result.stdout.strip() == "[]"


@pytest.mark.parametrize("name", [n for n in API if n != "fit_trial_table"])
def test_every_api_name_resolves_and_is_documented(name):
    value = getattr(thinwall, name)
    assert callable(value) and value.__doc__ and len(value.__doc__.strip()) > 40
    assert name in thinwall.__all__ and name in dir(thinwall) and name in thinwall.__doc__


def test_fit_trial_table_is_forcecoefs():
    import forcecoef

    assert thinwall.fit_trial_table is forcecoef.fit_trial_table


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'fit_trial_tabel'"):
        thinwall.fit_trial_tabel   # noqa: B018


def test_results_have_a_short_repr_and_a_frame():
    result = thinwall.stiffness_at("measured", [-10.0, -125.0], -6.0)
    assert repr(result) == "StiffnessResult(model 'measured', 2 points, 2380.91..4285.49 N/mm)"
    frame = result.to_frame()
    assert list(frame.columns) == ["x_mm", "y_mm", "stiffness_N_per_mm"] and len(frame) == 2
    assert result.to_json()["results"] == result.results


def test_python_m_thinwall_is_the_command():
    result = subprocess.run([sys.executable, "-m", "thinwall", "--version"], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0 and result.stdout.strip() == f"thinwall {thinwall.__version__}"


def test_the_readme_python_example_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    exec(compile(_python_api_example(), "README.md (Python API)", "exec"), {"__name__": "readme_example"})
    out = capsys.readouterr().out
    assert "StiffnessResult(" in out and "SLEResult(" in out and "ControllerResult(" in out


def test_the_api_takes_a_part_file():
    """issue 20 §3: predict_sle(part=...) runs the part pipeline (its map, probe line, measured SLE)
    and carries the interval with its label; thesis-only inputs are refused with part=."""
    import pytest

    import thinwall
    from thinwall.parts import shipped_part_file
    from thinwall_base.errors import InvalidParameterError

    result = thinwall.predict_sle("ours-shape", 100.0, part=shipped_part_file("pocketed_rib"))
    frame = result.to_frame()
    assert {"sle_mm", "sle_low_mm", "sle_high_mm"} <= set(frame.columns)
    assert (frame.sle_low_mm <= frame.sle_mm).all() and (frame.sle_mm <= frame.sle_high_mm).all()
    assert result.inputs["part"].startswith("pocketed rib") and "held out" in result.inputs["interval"]
    with pytest.raises(InvalidParameterError, match="come from the part file"):
        thinwall.predict_sle("ours-shape", 100.0, part="pocketed_rib", stiffness="plate")
    with pytest.raises(InvalidParameterError, match="position_error="):
        thinwall.run_controller("tcm", case=2, part="pocketed_rib")


def test_load_part_reads_a_part_file_for_the_other_functions(tmp_path):
    """issue 20 §3 (API): a documented function that takes a part file's path."""
    from thinwall.parts import shipped_part_file
    from thinwall_base.errors import InputFileError, UnknownModelError

    path = shipped_part_file("pocketed_rib")
    part = thinwall.load_part(path)
    assert part.name == thinwall.load_part(str(path.parent)).name == thinwall.load_part("pocketed_rib").name
    assert part.wall().length_mm > 0 and len(part.probe_points()) == 8
    with pytest.raises(InputFileError, match="does not exist"):
        thinwall.load_part(tmp_path / "missing.toml")
    with pytest.raises(UnknownModelError, match="shipped parts"):
        thinwall.load_part("no_such_part")


@pytest.mark.slow   # the part's passes: ~3 s
def test_run_controller_on_a_part_file_is_the_cli_record(capsys):
    import json

    from thinwall.cli import main
    from thinwall.parts import shipped_part_file

    result = thinwall.run_controller("tcm", part=thinwall.load_part(shipped_part_file("pocketed_rib")))
    assert main(["control", "--part", "pocketed_rib", "--controller", "tcm", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert result.to_json()["results"] == document["results"] and set(result.details) == {"gains", "contact", "step",
                                                                              "step_metrics"}
    assert repr(result).startswith("ControllerResult(controller 'tcm', position error 'none', path 'straight'")
