"""Disk cache of meshes, stiffness points and modes (joblib.Memory), keyed by geometry + mesh + material.

The cache folder is ``$THINWALL_CACHE_DIR`` if set (``off`` disables the cache),
else ``$XDG_CACHE_HOME/thinwall/structure`` or ``~/.cache/thinwall/structure``.
Keys are :meth:`structure.solid.SolidPart.cache_key` (file contents, not names)
plus the query, in a folder named by the digest of the structure package's own source
(:func:`code_digest`), so results of older code are never read back; a factorisation itself cannot be stored (PARDISO and CHOLMOD
factors live in C memory), so a cached query skips the mesh, the assembly and
the factorisation altogether, and a new query on a cached part re-meshes
nothing but factorises once.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

import numpy as np

__all__ = ["cache_dir", "versioned_cache_dir", "code_digest", "solid_model", "stiffness_at", "modes_of", "CACHE_ENV"]

CACHE_ENV = "THINWALL_CACHE_DIR"


def cache_dir() -> Path | None:
    """The cache folder (None = caching off). [-]"""
    env = os.environ.get(CACHE_ENV)
    if env is not None:
        return None if env.strip().lower() in ("", "off", "0", "none") else Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "thinwall" / "structure"


@lru_cache(maxsize=8)
def code_digest(*packages: str) -> str:
    """Digest of the source of ``packages`` (and of gmsh's version): part of every cache folder, so
    an entry written by other code (an upgrade, a fix to the mesher) is never read back. [-]

    joblib.Memory notices a change of the cached function's own code only, not of what it calls.
    """
    import hashlib
    import importlib.util

    h = hashlib.sha256()
    for name in packages or ("structure",):
        spec = importlib.util.find_spec(name)
        folder = Path(spec.origin).parent
        for file in sorted(folder.rglob("*.py")):
            h.update(file.relative_to(folder).as_posix().encode())
            h.update(file.read_bytes())
    try:
        from importlib.metadata import version
        h.update(version("gmsh").encode())
    except Exception:   # gmsh not installed as a distribution: its version is not part of the key
        pass
    return h.hexdigest()[:16]


def versioned_cache_dir(*packages: str) -> Path | None:
    """:func:`cache_dir` / the :func:`code_digest` of ``packages`` (None = caching off). [-]"""
    folder = cache_dir()
    return None if folder is None else folder / code_digest(*(packages or ("structure",)))


def _memory():
    import joblib

    folder = versioned_cache_dir("structure")
    return joblib.Memory(None if folder is None else str(folder), verbose=0)


def _cached(func, *args, **kwargs):
    return _memory().cache(func, ignore=["part"])(*args, **kwargs)


def _mesh(key: str, part):
    from structure.mesh import mesh_geometry
    return mesh_geometry(part.geometry, part.mesh)


def mesh_key(part) -> str:
    """Digest of what the mesh depends on: geometry (file contents) and mesh options, not material or clamps."""
    import hashlib
    return hashlib.sha256(repr((part.geometry.cache_key(), part.mesh)).encode()).hexdigest()[:24]


@lru_cache(maxsize=4)
def _model(key: str, part, require_clamps: bool):
    from structure.solid import SolidModel
    return SolidModel(part, _cached(_mesh, mesh_key(part), part=part), require_clamps=require_clamps)


def solid_model(part, *, require_clamps: bool = True):
    """The assembled model of the part (mesh from the disk cache; one model kept per process)."""
    return _model(part.cache_key(), part, require_clamps)


def _stiffness(key: str, points: np.ndarray, direction, patch_mm: float, read: str, part):
    model = solid_model(part)
    k, info = model.stiffness(points, direction=direction, patch_mm=patch_mm, read=read)
    return k, {**info, "model": model.describe()}


def stiffness_at(part, points_mm, *, direction=None, patch_mm: float = 4.0, read: str = "front"):
    """Cached :meth:`SolidModel.stiffness`: (stiffness [N/mm], info with the model's description)."""
    pts = np.round(np.asarray(points_mm, dtype=float).reshape(-1, 3), 9)
    d = None if direction is None else tuple(np.asarray(direction, float).reshape(-1).round(12))
    return _cached(_stiffness, part.cache_key(), pts, d, float(patch_mm), read, part=part)


def _modes(key: str, n_modes: int, part):
    return solid_model(part).modes(n_modes)


def modes_of(part, n_modes: int = 20):
    """Cached lowest ``n_modes`` modes of the clamped part. [Hz]"""
    return _cached(_modes, part.cache_key(), int(n_modes), part=part)
