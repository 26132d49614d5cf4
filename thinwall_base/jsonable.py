"""Plain-JSON encoding of results: numpy scalars and arrays, NaN, nested containers.

Every ``--json`` output and every JSON file the report writes goes through
:func:`to_jsonable`, so the two agree on how a NaN or a numpy integer looks.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["to_jsonable"]


def to_jsonable(value):
    """Convert numpy scalars/arrays, NaN/inf (to ``None``) and nested containers for ``json.dumps``."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return None if not math.isfinite(value) else value
    if callable(getattr(value, "as_dict", None)):  # model inputs that describe themselves (e.g. a support head)
        return to_jsonable(value.as_dict())
    return value
