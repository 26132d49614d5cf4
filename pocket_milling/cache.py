"""Disk cache of the pocket study (joblib.Memory), keyed by the model, pad and coefficients.

The folder is the structure package's cache folder (``$THINWALL_CACHE_DIR``,
``off`` disables it) under the digest of the structure, pocket_milling and forcecoef
sources, with ``/pocket`` appended. A factorisation cannot be
stored (PARDISO's lives in C memory), so a cached study skips the mesh, the
assembly, the factorisation and every solve; a changed pad or coefficient set
is a new key and recomputes.
"""

from __future__ import annotations

from dataclasses import astuple

__all__ = ["cached_pocket_study"]


def _study(model_key: tuple, pad_key: tuple, coefficients_key: tuple, pockets: tuple, model, pad, coefficients):
    from pocket_milling.model import PocketSolver
    from pocket_milling.process import pocket_tool
    from pocket_milling.study import pocket_study

    return pocket_study(PocketSolver(model), pocket_tool(), coefficients, pad, pockets=pockets)


def cached_pocket_study(model, pad, coefficients, *, pockets=None) -> dict:
    """:func:`pocket_milling.study.pocket_study` through the disk cache (module docstring)."""
    import joblib

    from structure.cache import versioned_cache_dir

    numbers = tuple(range(1, len(model.profile.pockets()) + 1)) if pockets is None else tuple(int(p) for p in pockets)
    folder = versioned_cache_dir("structure", "pocket_milling", "forcecoef")  # older code's studies never read back
    memory = joblib.Memory(None if folder is None else str(folder / "pocket"), verbose=0)
    key = (astuple(model.profile), model.youngs_modulus_MPa, model.poisson_ratio, model.element_mm, model.patch_mm,
           tuple(map(tuple, (tuple(map(tuple, c)) for c in model.clamp_boxes()))))
    run = memory.cache(_study, ignore=["model", "pad", "coefficients"])
    return run(key, astuple(pad), tuple(coefficients.as_dict().items()), numbers, model, pad, coefficients)
