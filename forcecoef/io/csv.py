"""Plain CSV recordings: a header row, a time column and three force columns."""

from __future__ import annotations

import csv

from forcecoef.io._common import (_all_numbers, _checked_recording, _find_channels, _find_time,
                                  _has_decimal_comma, _metadata, _read_text, _sniff_delimiter,
                                  _split_unit, _time_and_forces, _tokenise, parse_channels)
from thinwall_base.errors import InputFileError

__all__ = ["read_csv_recording"]


def read_csv_recording(path, *, channels=None, rate_Hz: float | None = None):
    """Read a plain CSV recording: a header row, a time column and three force columns.

    Lines starting with ``#`` before the header are kept as comments in
    ``metadata["header"]["comments"]``. The delimiter (comma, semicolon or
    tab) comes from the header row; with a semicolon or tab delimiter a
    decimal comma is accepted. Column names are matched case-insensitively
    with or without a unit (``Fx``, ``Fx_N``, ``Fx [N]``, ``Fx (kN)``;
    ``time_s``, ``Time``, ``t [s]``, ``time_ms``). Without a time column give
    ``rate_Hz`` (the first sample is then t = 0).

    Parameters and returns as :func:`read_recording`.
    """
    source = str(path)
    channels = parse_channels(channels)
    lines = _read_text(path)
    comments = []
    header_index = None
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        if line.lstrip().startswith("#"):
            comments.append(line.lstrip()[1:].strip())
            continue
        header_index = i
        break
    if header_index is None:
        raise InputFileError(f"{source}: empty file (no header row)")
    header = lines[header_index]
    delimiter = _sniff_delimiter(header)
    names = [n.strip().strip('"').strip() for n in next(csv.reader([header], delimiter=delimiter))]
    if any(n == "" for n in names):
        raise InputFileError(f"{source}: line {header_index + 1}: empty column name in the header")
    if any(_all_numbers([n], decimal_comma=True) for n in names):
        raise InputFileError(f"{source}: line {header_index + 1}: column names expected, found "
                             f"numbers ({header.strip()[:40]!r}): a header row is required")
    duplicates = sorted({n for n in names if [m.lower() for m in names].count(n.lower()) > 1})
    if duplicates:
        raise InputFileError(f"{source}: duplicate column names {duplicates}")
    rows, line_numbers = _tokenise(lines, header_index + 1, delimiter, len(names), source,
                                   decimal_comma_ambiguous_hint=delimiter == ",")
    decimal_comma = delimiter != "," and _has_decimal_comma(rows)
    force_cols = _find_channels(names, source, channels)
    time_col = _find_time(names, source)
    notes, conversions = [], []
    units = {}
    if time_col is None and rate_Hz is None:
        raise InputFileError(f"{source}: no time column (time_s, Time, t [s]) among "
                             f"{', '.join(repr(n) for n in names)}; give the sampling rate "
                             f"with --rate")
    time, forces, resolution = _time_and_forces(
        rows, line_numbers, names, time_col, force_cols, lambda c: _split_unit(names[c])[1],
        rate_Hz, source, decimal_comma, units, notes, conversions, what="time column",
        rate_origin="--rate ")
    recording = _checked_recording(time, forces, names=names, time_col=time_col,
                                   force_cols=force_cols, time_name="time", source=source,
                                   line_numbers=line_numbers, resolution_s=resolution,
                                   rate_Hz=rate_Hz)
    meta = _metadata("csv", recording, names, force_cols, time_col, units, conversions,
                     {"comments": comments, "delimiter": delimiter,
                      "decimal": "," if decimal_comma else "."}, notes)
    return recording, meta
