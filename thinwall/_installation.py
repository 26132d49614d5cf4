"""Check that the distribution's top-level packages are the ones installed with thinwall.

The distribution installs the top-level packages :data:`PACKAGES` next to
``thinwall``. Two of the names are taken on PyPI by unrelated distributions
(``reports``, ``controllers``): a venv that holds one of those, or a folder of
that name earlier on ``sys.path``, would hand thinwall someone else's module.
:func:`check_installation` finds that out with :func:`importlib.util.find_spec`
(which locates a top-level package without importing it) before anything is
imported, so the user gets one line naming the package and where it came from
instead of an ``AttributeError`` deep in a report.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

from thinwall_base.errors import ThinwallError

__all__ = ["PACKAGES", "InstallationError", "clashing_packages", "check_installation"]

#: Top-level packages of the thinwall distribution besides ``thinwall`` itself (pyproject.toml).
PACKAGES = ("thinwall_base", "calibration_data", "forcecoef", "stiffness", "sle_models", "controllers", "reports")


class InstallationError(ThinwallError, ImportError):
    """A top-level package of the distribution resolves outside thinwall's installation."""


def _package_dir(spec) -> Path | None:
    """Folder of a regular package's spec (None for a module, a namespace package or no spec)."""
    if spec is None or spec.origin is None or spec.submodule_search_locations is None:
        return None
    return Path(spec.origin).resolve().parent


def clashing_packages() -> list[tuple[str, str]]:
    """``(name, location)`` of every package of :data:`PACKAGES` that resolves elsewhere than thinwall.

    ``location`` is the folder or file found instead, or ``"not found"``.
    """
    home = Path(__file__).resolve().parent.parent   # the folder holding the thinwall package
    clashes = []
    for name in PACKAGES:
        module = sys.modules.get(name)
        spec = module.__spec__ if module is not None and getattr(module, "__spec__", None) else \
            importlib.util.find_spec(name)
        folder = _package_dir(spec)
        if folder is None or folder.parent != home:
            where = str(folder) if folder is not None else (spec.origin if spec is not None and spec.origin
                                                             else "not found")
            clashes.append((name, where))
    return clashes


def check_installation() -> None:
    """Raise :class:`InstallationError` (one line) if a package of the distribution is shadowed."""
    clashes = clashing_packages()
    if clashes:
        name, where = clashes[0]
        raise InstallationError(
            f"package {name!r} resolves to {where}, not to the thinwall installation in "
            f"{Path(__file__).resolve().parent.parent}: another distribution or folder named {name!r} shadows it; "
            f"install thinwall in its own virtual environment (README, 'Package names')")
