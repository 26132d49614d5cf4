"""The import ladder: every import of one thinwall package runs down, never up or sideways.

ground (``thinwall_base``) -> ``calibration_data`` -> ``structure`` (3-D solids) -> ``forcecoef``, ``stiffness``
-> ``simulation`` (time domain: scored as one more SLE model) -> ``sle_models``, ``stability`` -> ``controllers``
-> ``pocket_milling`` (its floor pass runs the support controllers) -> ``reports`` -> ``thinwall`` (the roof).
The walk reads every ``import``/``from`` statement (module level and inside
functions) and every ``importlib.import_module("...")`` with a literal name,
so a lazy import cannot hide an arrow that runs the wrong way.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: rung of each top-level package; an import must go to a strictly lower rung (or stay inside its package)
RUNG = {
    "thinwall_base": 0,
    "calibration_data": 1,
    "forcecoef": 2,
    "structure": 1.5,
    "stiffness": 2,
    "sle_models": 3,
    "stability": 3,
    "pocket_milling": 4.5,   # above controllers: pocket_milling.floor_control runs their loop
    "simulation": 2.5,       # below sle_models, which scores it as one more model
    "controllers": 4,
    "reports": 5,
    "thinwall": 6,
}


def imported_packages(source: str) -> list[tuple[int, str]]:
    """(line, top-level package) for every absolute import in ``source``, lazy ones included."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name.split(".")[0]) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module.split(".")[0]))
        elif (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", None))
              == "import_module" and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str)):
            found.append((node.lineno, node.args[0].value.split(".")[0]))
    return found


def ladder_violations(package: str) -> list[str]:
    bad = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for line, target in imported_packages(path.read_text(encoding="utf-8")):
            if target in RUNG and target != package and RUNG[target] >= RUNG[package]:
                bad.append(f"{path.relative_to(ROOT)}:{line}: {package} (rung {RUNG[package]}) "
                           f"imports {target} (rung {RUNG[target]})")
    return bad


@pytest.mark.parametrize("package", sorted(RUNG))
def test_imports_run_down_the_ladder(package):
    assert (ROOT / package / "__init__.py").exists(), f"{package} is not a package"
    assert ladder_violations(package) == []


def test_every_project_package_has_a_rung():
    packages = {p.parent.name for p in ROOT.glob("*/__init__.py")}
    assert packages - set(RUNG) == set(), "a new top-level package needs a rung in RUNG"


def test_the_walk_sees_lazy_and_dynamic_imports():
    # the checker itself must catch what it is there to catch
    source = ("def f():\n    import reports.build\n"
              "import importlib\nimportlib.import_module('controllers.loop')\n"
              "from sle_models import x\n")
    assert sorted(t for _, t in imported_packages(source)) == ["controllers", "importlib", "reports", "sle_models"]
