"""Load the shipped tables and parameter sets, checked against the catalog.

Files are read through :mod:`importlib.resources`, so this works from a
source checkout and from an installed wheel alike. Every call parses the file
again and returns new objects: mutating a returned DataFrame or dict never
affects the next load.
"""

from __future__ import annotations

import copy
import io
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from calibration_data._catalog import BOOL, CATALOG, TEXT, TableSpec
from thinwall_base.errors import InputFileError, UnknownModelError

if TYPE_CHECKING:   # pandas is imported where a table is read: a parameter set needs none (start-up time)
    import pandas as pd

__all__ = ["list_tables", "table_metadata", "load_table", "load_columns", "load_parameters", "recordings_path",
           "table_spec"]

_PACKAGE = "calibration_data"


def list_tables(kind: str | None = None) -> list[str]:
    """Names of all catalog entries (optionally only ``"table"`` or ``"parameters"``)."""
    if kind not in (None, "table", "parameters"):
        raise UnknownModelError(f"kind must be 'table' or 'parameters', got {kind!r}")
    return [name for name, spec in CATALOG.items() if kind is None or spec.kind == kind]


def table_spec(name: str) -> TableSpec:
    """The :class:`TableSpec` of ``name``; unknown names list the known ones."""
    try:
        return CATALOG[name]
    except (KeyError, TypeError):
        raise UnknownModelError(
            f"unknown calibration table {name!r}; known: {', '.join(CATALOG)}") from None


def table_metadata(name: str) -> dict:
    """Metadata record of ``name``.

    Returns
    -------
    dict
        Keys ``name``, ``kind`` ("table" | "parameters"), ``file``,
        ``description``, ``source``, ``units`` ({column or dotted key: unit}),
        ``columns`` (required columns / keys), ``notes``, ``synthetic``.
    """
    return table_spec(name).metadata()


def _resource(spec: TableSpec):
    return resources.files(_PACKAGE).joinpath(spec.file)


def _read_bytes(spec: TableSpec) -> bytes:
    res = _resource(spec)
    if not res.is_file():
        hint = (" (generate it with scripts/make_example_recordings.py)" if spec.synthetic
                else "")
        raise InputFileError(f"calibration_data/{spec.file}: file missing for table "
                             f"{spec.name!r}{hint}")
    return res.read_bytes()


def load_table(name: str) -> "tuple[pd.DataFrame, dict]":
    """Load a CSV table as a new DataFrame, checked against its spec.

    Parameters
    ----------
    name : str
        Catalog name, e.g. ``"coefficients_face"`` (see :func:`list_tables`).

    Returns
    -------
    (pandas.DataFrame, dict)
        The table (units in the column names and in ``meta["units"]``) and
        its metadata record (:func:`table_metadata`).

    Raises
    ------
    UnknownModelError
        ``name`` is not in the catalog, or is a parameter set.
    InputFileError
        The file is missing or does not match its spec (the message names the
        file and column).
    """
    spec = table_spec(name)
    if spec.kind != "table":
        raise UnknownModelError(
            f"{name!r} is a parameter set, not a table: use load_parameters; tables: "
            f"{', '.join(list_tables('table'))}")
    import pandas as pd

    label = f"calibration_data/{spec.file}"
    try:
        frame = pd.read_csv(io.BytesIO(_read_bytes(spec)), skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{label}: cannot parse CSV: {' '.join(str(exc).split())}") from None
    _check_frame(frame, spec, label)
    return frame, spec.metadata()


def load_columns(name: str, columns) -> dict:
    """Columns of a CSV table as arrays (float; str for text columns), without pandas (issue 20 §4).

    For a command that needs a few numbers of a small table (the measured stiffness points
    of ``thinwall control``): importing pandas costs more than the whole pass. The file is
    read with the :mod:`csv` module; each requested column must be in the catalog spec, and a
    numeric one must hold a finite number in every row. The full check of every column stays
    :func:`load_table`'s (the calibration tests run it on every shipped table).

    Returns
    -------
    dict
        ``{column: numpy.ndarray}`` in file order (float, or str for a text column). [units of the spec]

    Raises
    ------
    UnknownModelError, InputFileError
        As :func:`load_table`; the message names the file, column and line.
    """
    import csv

    import numpy as np

    spec = table_spec(name)
    if spec.kind != "table":
        raise UnknownModelError(f"{name!r} is a parameter set, not a table: use load_parameters")
    label = f"calibration_data/{spec.file}"
    columns = tuple(columns)
    bad = [c for c in columns if spec.units.get(c) in (None, BOOL)]
    if bad:
        raise UnknownModelError(f"{label}: columns {bad} are not numeric or text columns of table {spec.name!r}")
    try:
        rows = list(csv.reader(io.StringIO(_read_bytes(spec).decode("utf-8")), skipinitialspace=True))
    except (csv.Error, UnicodeDecodeError) as exc:
        raise InputFileError(f"{label}: cannot parse CSV: {exc}") from None
    header = [h.strip() for h in rows[0]] if rows else []
    missing = [c for c in columns if c not in header]
    if missing:
        raise InputFileError(f"{label}: missing columns {missing} (table {spec.name!r})")
    body = [r for r in rows[1:] if r]
    if not body:
        raise InputFileError(f"{label}: no rows")
    out = {}
    for column in columns:
        j = header.index(column)
        if spec.units[column] == TEXT:
            out[column] = np.array([row[j].strip() if j < len(row) else "" for row in body])
            continue
        values = []
        for line, row in enumerate(body, start=2):
            try:
                value = float(row[j])
            except (IndexError, ValueError):
                raise InputFileError(f"{label}: column {column!r} [{spec.units[column]}] must be numeric "
                                     f"(line {line})") from None
            if not math.isfinite(value):
                raise InputFileError(f"{label}: column {column!r} holds {row[j]!r} at line {line}")
            values.append(value)
        out[column] = np.array(values)
    return out


def _check_frame(frame: "pd.DataFrame", spec: TableSpec, label: str) -> None:
    import pandas as pd

    columns = list(frame.columns)
    duplicated = sorted({c for c in columns if columns.count(c) > 1})
    if duplicated:
        raise InputFileError(f"{label}: duplicate columns {duplicated}")
    missing = [c for c in spec.required if c not in frame.columns]
    if missing:
        raise InputFileError(f"{label}: missing columns {missing} (table {spec.name!r})")
    unknown = [c for c in frame.columns if c not in spec.units]
    if unknown:
        raise InputFileError(f"{label}: columns {unknown} are not in the catalog spec of "
                             f"{spec.name!r}")
    if frame.empty:
        raise InputFileError(f"{label}: no rows")
    for column in frame.columns:
        unit = spec.units[column]
        values = frame[column]
        if unit == TEXT:
            continue
        if unit == BOOL:
            if values.dtype != bool:
                raise InputFileError(f"{label}: column {column!r} must be true/false")
            continue
        if not pd.api.types.is_numeric_dtype(values) or pd.api.types.is_bool_dtype(values):
            raise InputFileError(f"{label}: column {column!r} [{unit}] must be numeric")
        finite = values.dropna().map(math.isfinite)
        if not finite.all():
            raise InputFileError(f"{label}: column {column!r} holds Inf")
        if values.isna().any() and column not in spec.nullable:
            row = int(values.isna().to_numpy().nonzero()[0][0]) + 2  # +1 header, +1 one-based
            raise InputFileError(f"{label}: column {column!r} is empty at line {row}")


def load_parameters(name: str) -> tuple[dict, dict]:
    """Load a TOML parameter set as a new nested dict, checked against its spec.

    Parameters
    ----------
    name : str
        Catalog name of a parameter set, e.g. ``"scenario_face"``.

    Returns
    -------
    (dict, dict)
        The parameters (TOML tables become nested dicts; units in the key
        names and in ``meta["units"]`` keyed ``"section.key"``) and the
        metadata record.

    Raises
    ------
    UnknownModelError
        ``name`` is not in the catalog, or is a CSV table.
    InputFileError
        The file is missing, not valid TOML, or lacks a required key.
    """
    spec = table_spec(name)
    if spec.kind != "parameters":
        raise UnknownModelError(
            f"{name!r} is a table, not a parameter set: use load_table; parameter sets: "
            f"{', '.join(list_tables('parameters'))}")
    label = f"calibration_data/{spec.file}"
    try:
        params = tomllib.loads(_read_bytes(spec).decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{label}: invalid TOML: {exc}") from None
    for dotted in spec.required:
        node = params
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                raise InputFileError(f"{label}: missing key {dotted!r} (parameter set "
                                     f"{spec.name!r})")
            node = node[part]
    for entry, body in params.items():
        if spec.entry_keys:
            if not isinstance(body, dict):
                raise InputFileError(f"{label}: entry {entry!r} must be a table")
            absent = [k for k in spec.entry_keys if k not in body]
            if absent:
                raise InputFileError(f"{label}: entry {entry!r} lacks {absent}")
    return copy.deepcopy(params), spec.metadata()


def recordings_path() -> Path:
    """Folder of the shipped synthetic dynamometer recordings (and their trial table).

    A wheel installs the package as plain files, so the resource is a real
    directory; the path is returned even if the recordings are not generated.
    """
    return Path(str(resources.files(_PACKAGE).joinpath("recordings")))
