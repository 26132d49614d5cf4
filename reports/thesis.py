"""The thesis's reported numbers, looked up by name for side-by-side tables.

Every number comes from ``calibration_data`` (``reported_values`` and the
tables); nothing here is typed in by hand, so a report can never quote a
thesis value that the data package does not ship with its source.
"""

from __future__ import annotations

import functools
import math

import pandas as pd

__all__ = ["reported", "reported_value", "comparison_frame", "table_source"]


@functools.lru_cache(maxsize=1)
def _reported_values() -> dict:
    import calibration_data

    values, _meta = calibration_data.load_parameters("reported_values")
    return values


def reported(name: str) -> dict:
    """Entry ``name`` of ``reported_values``: value, unit, source, note (a fresh dict)."""
    entries = _reported_values()
    if name not in entries:
        raise KeyError(f"reported_values has no entry {name!r}")
    return dict(entries[name])


def reported_value(name: str) -> float:
    """Just the value of a reported number. [its unit]"""
    return reported(name)["value"]


def table_source(name: str) -> str:
    """Short source of a calibration table ("thesis, Table 6.3 (App. C.6)...")."""
    import calibration_data

    return calibration_data.table_spec(name).short_source()


def comparison_frame(rows) -> pd.DataFrame:
    """Side-by-side table: quantity, unit, ours, thesis, difference, source, note.

    Parameters
    ----------
    rows : iterable of dict
        Each with ``quantity``, ``unit``, ``ours`` and either ``reported`` (a
        ``reported_values`` name) or ``thesis`` + ``source``; optional ``note``.

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity, unit, ours, thesis, difference_pct, source, note``;
        ``difference_pct`` = 100 (ours - thesis)/|thesis|. [%]
    """
    out = []
    for row in rows:
        if "reported" in row:
            entry = reported(row["reported"])
            thesis, source = entry["value"], entry["source"]
            note = row.get("note", entry.get("note", ""))
        else:
            thesis, source, note = row.get("thesis"), row["source"], row.get("note", "")
        ours = row["ours"]
        diff = (100.0 * (ours - thesis) / abs(thesis)
                if isinstance(thesis, (int, float)) and isinstance(ours, (int, float))
                and thesis not in (0, None) and math.isfinite(ours) else float("nan"))
        out.append({"quantity": row["quantity"], "unit": row["unit"], "ours": ours,
                    "thesis": thesis, "difference_pct": diff, "source": source, "note": note})
    return pd.DataFrame(out, columns=["quantity", "unit", "ours", "thesis", "difference_pct",
                                      "source", "note"])
