"""The pocket study's form-error models against a user's measured floor and wall errors, per pocket.

Measured file (CSV; lines starting with ``#`` are comments, e.g. a SYNTHETIC label), one row per
probed point of one of the D.1 parts::

    part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm
    AS,1,floor,61,44,0.021          floor point (u, v) of pocket 1 of the supported part
    CU,3,wall y0,30.5,28,0.41       side-wall point (s, h) of wall y0 of pocket 3

``sle_mm`` > 0 is an undercut (material left), the thesis's sign. The models scored are the
finishing-only static errors of :mod:`pocket_milling.form_error` and the roughing-carried ones of
:mod:`pocket_milling.carried`, each with the pad force-controlled or held (AS only; AU and CU have
no pad); statistics of predicted - measured by :func:`sle_models.benchmark.score_errors`, over all
rows and per part.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from pocket_milling.carried import carried_floor, carried_wall
from pocket_milling.form_error import PARTS, floor_errors, wall_errors
from pocket_milling.layout import WALLS
from sle_models.benchmark import score_errors
from thinwall_base.errors import InputFileError

__all__ = ["read_measured_sle", "predict_measured", "score_models", "MODELS", "COLUMNS"]

COLUMNS = ("part", "pocket", "where", "u_or_s_mm", "v_or_h_mm", "sle_mm")
#: (model name, roughing carried?, how the pad carries the force change for AS).
MODELS = (("finishing, pad force-controlled", False, "force-controlled"), ("finishing, pad held", False, "held"),
          ("roughing carried, pad force-controlled", True, "force-controlled"),
          ("roughing carried, pad held", True, "held"))


def read_measured_sle(path, n_pockets: int) -> pd.DataFrame:
    """The measured-error CSV (module docstring), checked; a clear one-line error naming the column otherwise."""
    path = Path(path)
    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise InputFileError(f"{path}: cannot read the measured pocket errors ({exc})") from None
    missing = [c for c in COLUMNS if c not in frame.columns]
    if missing:
        raise InputFileError(f"{path}: missing column(s) {', '.join(missing)} (need {', '.join(COLUMNS)})")
    frame = frame[list(COLUMNS)].copy()
    frame["part"] = frame["part"].astype(str).str.strip()
    frame["where"] = frame["where"].astype(str).str.strip()
    bad = sorted(set(frame["part"]) - set(PARTS))
    if bad:
        raise InputFileError(f"{path}: column 'part' must be one of {', '.join(PARTS)}, got {bad[0]!r}")
    known = {"floor"} | {f"wall {w}" for w in WALLS}
    bad = sorted(set(frame["where"]) - known)
    if bad:
        raise InputFileError(f"{path}: column 'where' must be 'floor' or 'wall x0|x1|y0|y1', got {bad[0]!r}")
    for c in ("pocket", "u_or_s_mm", "v_or_h_mm", "sle_mm"):
        values = pd.to_numeric(frame[c], errors="coerce")
        if values.isna().any() or not np.all(np.isfinite(values)):
            raise InputFileError(f"{path}: column {c!r} has a missing or non-numeric value "
                                 f"(row {int(np.flatnonzero(values.isna().to_numpy())[0]) + 2})")
        frame[c] = values
    if not frame["pocket"].between(1, n_pockets).all() or (frame["pocket"] % 1 != 0).any():
        raise InputFileError(f"{path}: column 'pocket' must be whole numbers 1..{n_pockets}")
    frame["pocket"] = frame["pocket"].astype(int)
    if frame.empty:
        raise InputFileError(f"{path}: no rows")
    if frame["sle_mm"].abs().max() > 2.0:
        raise InputFileError(f"{path}: column 'sle_mm' reaches {frame['sle_mm'].abs().max():g} mm, more than the "
                             "2 mm floors and walls; are the values in um?")
    return frame.reset_index(drop=True)


def predict_measured(solver, tool, coefficients, pad, measured: pd.DataFrame) -> pd.DataFrame:
    """The measured rows with one column per model of :data:`MODELS`: its predicted error there. [mm]"""
    out = measured.copy()
    for name, *_ in MODELS:
        out[name] = np.nan
    for pocket, rows in measured.groupby("pocket"):
        floor = rows[rows["where"] == "floor"]
        wall = rows[rows["where"] != "floor"]
        if not floor.empty:
            uv = floor[["u_or_s_mm", "v_or_h_mm"]].to_numpy(dtype=float)
            f = floor_errors(solver, int(pocket), tool, coefficients, pad, uv_mm=uv)
            _fill(out, floor, f, lambda part, support: carried_floor(f, tool, coefficients, part, support), True)
        if not wall.empty:
            points = [(w.split()[1], float(s), float(h)) for w, s, h in
                      zip(wall["where"], wall["u_or_s_mm"], wall["v_or_h_mm"])]
            w = wall_errors(solver, int(pocket), tool, coefficients, pad, points=points)
            _fill(out, wall, w, lambda part, support: carried_wall(w, tool, coefficients, part, support), False)
    return out


def _fill(out, rows, errors, carried, is_floor):
    """Per measured row: the prediction of every model for that row's part (rows and errors align)."""
    for part in rows["part"].unique():
        at = (rows["part"] == part).to_numpy()
        index = rows.index[at]
        supported = PARTS[part][1]
        for name, with_roughing, support in MODELS:
            if with_roughing:
                value = carried(part, support).final_mm
            elif not supported:
                value = errors.unsupported_mm
            elif is_floor:
                value = errors.pad_force_controlled_mm if support == "force-controlled" else errors.pad_held_mm
            else:   # the pad pushes normal to the floor: walls see only its stiffness
                value = errors.unsupported_mm if support == "force-controlled" else errors.pad_mm
            out.loc[index, name] = np.asarray(value)[at]


def score_models(predicted: pd.DataFrame) -> pd.DataFrame:
    """Rows: model x (all parts, AU, AS, CU) x (floor, walls) -> score_errors of predicted - measured. [mm]"""
    records = []
    for name, *_ in MODELS:
        for part in ("all", *PARTS):
            sel = predicted if part == "all" else predicted[predicted["part"] == part]
            for where, rows in (("floor", sel[sel["where"] == "floor"]), ("walls", sel[sel["where"] != "floor"])):
                if rows.empty:
                    continue
                records.append({"model": name, "part": part, "where": where, "points": int(len(rows)),
                                **score_errors(rows[name].to_numpy() - rows["sle_mm"].to_numpy())})
    return pd.DataFrame(records)
