"""Kistler DynoWare ASCII exports (one cycle); layout in ``shared/FORMATS.md``."""

from __future__ import annotations

import csv
import re

from forcecoef.io._common import (_all_numbers, _checked_recording, _find_channels, _find_time,
                                  _has_decimal_comma, _metadata, _read_text, _split_unit,
                                  _time_and_forces, _tokenise, parse_channels)
from thinwall_base.errors import InputFileError

__all__ = ["read_dynoware"]

_DYNOWARE_NUMERIC_KEYS = ("Sampling rate [Hz]", "Measuring time [s]", "Delay time [s]",
                          "Cycle time [s]", "Cycles", "Samples per channel")


def read_dynoware(path, *, channels=None, rate_Hz: float | None = None):
    """Read a Kistler DynoWare ASCII export (one cycle).

    Layout (``shared/FORMATS.md``): ``DynoWare,Version x`` then ``key:,value``
    header lines (each split on its first delimiter only: the Date value can
    hold commas), a channel-name row, a unit row and the data rows. The time
    column is absolute within the original recording, so an exported window
    keeps its start (e.g. 8 s); ``Samples per channel`` and ``Measuring
    time`` describe the whole recording and are only kept in the metadata.

    Channel names are user-defined: by default the channels named Fx, Fy, Fz
    are read; otherwise name them (``channels=("AFx", "AFy", "AFz")``).
    The delimiter (comma, semicolon, tab) comes from the first line; with a
    semicolon or tab a decimal comma is detected and accepted; a comma
    delimiter with decimal commas is ambiguous and refused, as are
    multi-cycle exports (``Cycles`` > 1), whose layout is not public.

    Parameters and returns as :func:`read_recording`.
    """
    source = str(path)
    channels = parse_channels(channels)
    lines = _read_text(path)
    first = lines[0].lstrip("\ufeff").strip() if lines else ""
    if not first.lower().startswith("dynoware") or len(first) < 9:
        raise InputFileError(f"{source}: line 1: not a DynoWare export (expected 'DynoWare,Version ...')")
    delimiter = first[8]
    if delimiter not in (",", ";", "\t"):
        raise InputFileError(f"{source}: line 1: unknown delimiter {delimiter!r} after 'DynoWare'")
    header = {"DynoWare": first[9:].strip()}
    i = 1
    while i < len(lines):
        key, sep, value = lines[i].partition(delimiter)
        if not sep or not key.strip().endswith(":"):
            break
        header[key.strip()[:-1].strip()] = value.strip()
        i += 1
    if i >= len(lines):
        raise InputFileError(f"{source}: no channel-name row after the header")
    decimal_comma = _dynoware_decimal(header, delimiter, source)
    cycles = header.get("Cycles", "1").replace(",", ".")
    try:
        n_cycles = float(cycles) if cycles else 1.0
    except ValueError:
        raise InputFileError(f"{source}: header 'Cycles:' is {header['Cycles']!r}, not a number") from None
    if n_cycles > 1:
        raise InputFileError(f"{source}: multi-cycle DynoWare export (Cycles: {header['Cycles']}) "
                             f"is not supported (its layout is not documented publicly); export "
                             f"each cycle to its own file")
    names_line = i
    names = [n.strip() for n in next(csv.reader([lines[names_line]], delimiter=delimiter))]
    if any(n == "" for n in names):
        raise InputFileError(f"{source}: line {names_line + 1}: empty channel name")
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise InputFileError(f"{source}: line {names_line + 1}: duplicate channel names {duplicates}")
    unit_row = None
    data_start = names_line + 1
    if data_start < len(lines):
        tokens = next(csv.reader([lines[data_start]], delimiter=delimiter), [])
        if tokens and not _all_numbers(tokens, decimal_comma):
            unit_row = [u.strip() for u in tokens]
            if len(unit_row) != len(names):
                raise InputFileError(f"{source}: line {data_start + 1}: {len(unit_row)} units for "
                                     f"{len(names)} channels")
            data_start += 1
    rows, line_numbers = _tokenise(lines, data_start, delimiter, len(names), source,
                                   decimal_comma_ambiguous_hint=delimiter == ",")
    if delimiter != "," and not decimal_comma:
        decimal_comma = _has_decimal_comma(rows)
    force_cols = _find_channels(names, source, channels)
    time_col = _find_time(names, source)
    notes, conversions, units = [], [], {}
    unit_of = (lambda c: unit_row[c]) if unit_row is not None else (lambda c: _split_unit(names[c])[1])
    if unit_row is None:
        notes.append("no unit row: units taken from the channel names")
    header_rate = _header_number(header, "Sampling rate [Hz]")
    rate = rate_Hz if rate_Hz is not None else header_rate
    if time_col is None and rate is None:
        raise InputFileError(f"{source}: no Time channel and no 'Sampling rate [Hz]' in the "
                             f"header; give --rate")
    time, forces, resolution = _time_and_forces(
        rows, line_numbers, names, time_col, force_cols, unit_of, rate, source, decimal_comma,
        units, notes, conversions, what="Time channel")
    recording = _checked_recording(time, forces, names=names, time_col=time_col,
                                   force_cols=force_cols, time_name="Time", source=source,
                                   line_numbers=line_numbers, resolution_s=resolution,
                                   rate_Hz=rate_Hz)
    if header_rate is not None and abs(recording.sample_rate_Hz - header_rate) > 0.01 * header_rate:
        notes.append(f"header sampling rate {header_rate:g} Hz differs from the time column's "
                     f"{recording.sample_rate_Hz:.6g} Hz; the time column is used")
    meta = _metadata("dynoware", recording, names, force_cols, time_col, units, conversions,
                     header, notes)
    meta["header_sample_rate_Hz"] = header_rate
    meta["delimiter"] = delimiter
    meta["decimal"] = "," if decimal_comma else "."
    return recording, meta


def _header_number(header, key):
    value = header.get(key)
    if value is None or value.strip() == "":
        return None
    try:
        return float(value.replace(",", "."))
    except ValueError:
        return None


def _dynoware_decimal(header, delimiter, source) -> bool:
    """True when the header prints decimal commas; refuse the comma/comma case."""
    for key in _DYNOWARE_NUMERIC_KEYS:
        value = header.get(key, "")
        if re.fullmatch(r"-?\d+,\d+", value.strip()):
            if delimiter == ",":
                raise InputFileError(
                    f"{source}: header '{key}:' reads {value!r}: decimal commas with a comma "
                    f"delimiter are ambiguous; re-export with a semicolon or tab delimiter, or "
                    f"with a decimal point")
            return True
    return False
