"""Cuts already made on a part: speed, depths and whether they chattered (``[measurements] cuts``).

CSV columns (header required, units in the names)::

    rpm, axial_depth_mm, radial_depth_mm, result            required; result is stable or chatter
    chatter_frequency_Hz, x_mm, y_mm, note                  optional (empty cells allowed)

Every error names the file, the column and the row.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thinwall_base.errors import InputFileError

__all__ = ["Cuts", "read_cuts", "REQUIRED_COLUMNS", "OPTIONAL_COLUMNS"]

REQUIRED_COLUMNS = ("rpm", "axial_depth_mm", "radial_depth_mm", "result")
OPTIONAL_COLUMNS = ("chatter_frequency_Hz", "x_mm", "y_mm", "note")
RESULTS = ("stable", "chatter")


@dataclass(frozen=True, slots=True)
class Cuts:
    """Cuts made: arrays of one entry per cut. [rpm], [mm], [mm], [-], [Hz] (nan: unknown), [mm] (nan)."""

    rpm: np.ndarray
    axial_depth_mm: np.ndarray
    radial_depth_mm: np.ndarray
    stable: np.ndarray
    chatter_frequency_Hz: np.ndarray
    x_mm: np.ndarray
    y_mm: np.ndarray
    source: str = ""

    def __len__(self) -> int:
        return int(self.rpm.size)

    def records(self) -> list[dict]:
        def opt(v):
            return float(v) if math.isfinite(v) else None
        return [{"rpm": float(r), "axial_depth_mm": float(a), "radial_depth_mm": float(b),
                 "result": "stable" if s else "chatter", "chatter_frequency_Hz": opt(f), "x_mm": opt(x),
                 "y_mm": opt(y)} for r, a, b, s, f, x, y in
                zip(self.rpm, self.axial_depth_mm, self.radial_depth_mm, self.stable, self.chatter_frequency_Hz,
                    self.x_mm, self.y_mm)]


def _number(text, path, column, row, *, positive: bool, optional: bool) -> float:
    text = (text or "").strip()
    if text == "":
        if optional:
            return math.nan
        raise InputFileError(f"{path}: column {column}, row {row}: empty")
    try:
        value = float(text)
    except ValueError:
        raise InputFileError(f"{path}: column {column}, row {row}: {text!r} is not a number") from None
    if not math.isfinite(value) or (positive and value <= 0):
        raise InputFileError(f"{path}: column {column}, row {row}: must be finite{' and > 0' if positive else ''}, "
                             f"got {text}")
    return value


def read_cuts(path) -> Cuts:
    """Read and check a cuts CSV (see the module)."""
    path = Path(path)
    if not path.is_file():
        raise InputFileError(f"{path}: no such cuts file")
    with path.open(newline="", encoding="utf-8") as handle:
        rows = [r for r in csv.reader(handle) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise InputFileError(f"{path}: empty (expected a header {','.join(REQUIRED_COLUMNS)})")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise InputFileError(f"{path}: missing column(s) {', '.join(missing)} (have {', '.join(header)})")
    unknown = [c for c in header if c not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS]
    if unknown:
        raise InputFileError(f"{path}: unknown column(s) {', '.join(unknown)} (known: "
                             f"{', '.join(REQUIRED_COLUMNS + OPTIONAL_COLUMNS)}; depths in mm, speed in rpm)")
    if len(rows) < 2:
        raise InputFileError(f"{path}: no cuts below the header")
    col = {name: header.index(name) for name in header}
    out = {name: [] for name in ("rpm", "axial_depth_mm", "radial_depth_mm", "chatter_frequency_Hz", "x_mm", "y_mm")}
    stable = []
    for i, row in enumerate(rows[1:], start=2):
        if len(row) > len(header):
            raise InputFileError(f"{path}: row {i}: {len(row)} cells for {len(header)} columns")
        cell = {name: (row[j] if j < len(row) else "") for name, j in col.items()}
        for name in ("rpm", "axial_depth_mm", "radial_depth_mm"):
            out[name].append(_number(cell[name], path, name, i, positive=True, optional=False))
        for name in ("chatter_frequency_Hz", "x_mm", "y_mm"):
            out[name].append(_number(cell.get(name), path, name, i, positive=name == "chatter_frequency_Hz",
                                     optional=True))
        result = cell["result"].strip().lower()
        if result not in RESULTS:
            raise InputFileError(f"{path}: column result, row {i}: {cell['result']!r} is not stable or chatter")
        if result == "stable" and math.isfinite(out["chatter_frequency_Hz"][-1]):
            raise InputFileError(f"{path}: column chatter_frequency_Hz, row {i}: a stable cut has no chatter "
                                 "frequency")
        stable.append(result == "stable")
    return Cuts(**{k: np.asarray(v, dtype=float) for k, v in out.items()}, stable=np.asarray(stable, dtype=bool),
                source=str(path))
