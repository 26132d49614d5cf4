"""The distribution's top-level packages must be thinwall's own: a package of the same name earlier on
sys.path (PyPI has distributions called ``reports`` and ``controllers``) is refused with one line."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from thinwall._installation import PACKAGES, clashing_packages


def _run(code: str, tmp_path, *, shadow: str | None = None):
    env = dict(os.environ)
    if shadow is not None:
        fake = tmp_path / "site" / shadow
        fake.mkdir(parents=True)
        (fake / "__init__.py").write_text("raise RuntimeError('the impostor was imported')\n")
        env["PYTHONPATH"] = str(tmp_path / "site")   # ahead of the installation on sys.path
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                          timeout=120)


def test_this_installation_is_consistent():
    assert clashing_packages() == []
    assert set(PACKAGES) | {"thinwall"} == {"thinwall", "thinwall_base", "calibration_data", "forcecoef", "stiffness",
                                             "sle_models", "controllers", "reports"}


@pytest.mark.parametrize("shadow", ["reports", "controllers"])
def test_a_shadowing_package_is_one_line_naming_it(tmp_path, shadow):
    result = _run("import sys; from thinwall.cli import main; sys.exit(main(['data', 'list', '--json']))",
                  tmp_path, shadow=shadow)
    assert result.returncode == 2
    (line,) = result.stderr.strip().splitlines()
    assert f"package '{shadow}' resolves to {tmp_path / 'site' / shadow}" in line and "own virtual environment" in line
    assert json.loads(result.stdout) == {"error": line}
    assert "impostor" not in result.stderr   # found by find_spec, never imported


def test_the_api_refuses_a_shadowing_package_before_importing_it(tmp_path):
    result = _run("import thinwall\ntry:\n    thinwall.build_report\nexcept ImportError as exc:\n    print(exc)",
                  tmp_path, shadow="reports")
    assert result.returncode == 0 and "package 'reports' resolves to" in result.stdout
    assert "impostor" not in result.stdout + result.stderr
