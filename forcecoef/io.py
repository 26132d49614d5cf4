"""Readers of dynamometer recordings: plain CSV, Kistler DynoWare ASCII, NI TDMS.

Every reader returns ``(Recording, metadata)`` (the pvlib ``iotools``
pattern): the :class:`Recording` holds the absolute sample times and the three
force channels exactly as the dynamometer recorded them (its own X, Y, Z, the
force on the workpiece; :mod:`forcecoef.axes` maps them to the tool frame),
converted to newtons and seconds; the metadata dict keeps what the file said
(header fields, units, the conversions applied, the sample rate).

The readers refuse, with a one-line message naming the file and where it
applies the line and column: missing or ambiguous channels, non-numeric cells,
NaN/Inf, time not increasing or duplicated, non-uniform sampling, unknown
units, clipped (saturated) channels, multi-cycle or ambiguous DynoWare exports,
truncated TDMS files. See ``shared/FORMATS.md`` for the layouts.

Metadata keys
-------------
format : {"csv", "dynoware", "tdms"}
source : str -- the file
sample_rate_Hz, sample_interval_s : float -- from the time axis
n_samples : int; start_s, end_s : float -- absolute times of the first/last sample
channels : dict -- file name of the channel read as dynamometer X, Y, Z
time_column : str or None
units : dict -- unit of each channel read, as the file gives it
conversions : list of str -- every unit conversion applied
header : dict -- header fields (DynoWare), comment lines (CSV), properties (TDMS)
notes : list of str -- assumptions made (e.g. a missing unit taken as N)
"""

from __future__ import annotations

import csv
import logging
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = [
    "Recording",
    "read_recording",
    "read_csv_recording",
    "read_dynoware",
    "read_tdms",
    "detect_format",
    "parse_channels",
    "format_dynoware",
    "CLIP_MIN_RUN",
    "UNIFORM_SAMPLING_TOLERANCE",
]

N_PER_KN = 1e3       #: newtons in one kilonewton
S_PER_MS = 1e-3      #: seconds in one millisecond

#: Force units a channel may carry (lower case) -> factor to N.
FORCE_UNITS = {"n": 1.0, "kn": N_PER_KN}
#: Time units (lower case) -> factor to s.
TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": S_PER_MS}

#: A channel is clipped when its maximum (or minimum) value is held for at
#: least this many consecutive samples (see :func:`_check_clipping`).
CLIP_MIN_RUN = 5
#: Largest allowed deviation of a sample interval from the mean one (relative),
#: on top of the printed resolution of a text time column.
UNIFORM_SAMPLING_TOLERANCE = 0.01

_FORCE_BASES = ("fx", "fy", "fz")
_TIME_BASES = ("time", "t")
_AXES = ("X", "Y", "Z")


@dataclass(frozen=True, slots=True, kw_only=True)
class Recording:
    """One dynamometer recording: sample times and three force channels.

    Parameters
    ----------
    time_s : ndarray, shape (n,)
        Absolute time of each sample as the file gives it (an exported window
        keeps its start, e.g. 8 s). Strictly increasing, uniform. [s]
    forces_N : ndarray, shape (n, 3)
        Dynamometer channels X, Y, Z as recorded (force on the workpiece,
        dynamometer axes). [N]
    channels : tuple of str
        Names of the three channels in the file.
    source : str
        The file (or another label) the recording came from.
    """

    time_s: np.ndarray
    forces_N: np.ndarray
    channels: tuple[str, str, str] = ("Fx", "Fy", "Fz")
    source: str = "<memory>"

    def __post_init__(self):
        time = np.array(self.time_s, dtype=float).reshape(-1)
        forces = np.array(self.forces_N, dtype=float)
        if forces.ndim != 2 or forces.shape[1] != 3 or forces.shape[0] != time.size:
            raise InvalidParameterError(
                f"{self.source}: Recording.forces_N must have shape ({time.size}, 3), "
                f"got {forces.shape}")
        if len(tuple(self.channels)) != 3:
            raise InvalidParameterError(f"{self.source}: Recording.channels must name 3 channels")
        if time.size < 2:
            raise InputFileError(f"{self.source}: fewer than 2 samples")
        if not (np.all(np.isfinite(time)) and np.all(np.isfinite(forces))):
            raise InputFileError(f"{self.source}: time or forces hold NaN/Inf")
        if np.any(np.diff(time) <= 0):
            raise InputFileError(f"{self.source}: time is not strictly increasing")
        time.flags.writeable = False
        forces.flags.writeable = False
        object.__setattr__(self, "time_s", time)
        object.__setattr__(self, "forces_N", forces)
        object.__setattr__(self, "channels", tuple(str(c) for c in self.channels))

    @property
    def n_samples(self) -> int:
        return int(self.time_s.size)

    @property
    def sample_interval_s(self) -> float:
        """Mean sample interval. [s]"""
        return float((self.time_s[-1] - self.time_s[0]) / (self.time_s.size - 1))

    @property
    def sample_rate_Hz(self) -> float:
        """Sampling rate. [Hz]"""
        return 1.0 / self.sample_interval_s

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample. [s]"""
        return float(self.time_s[-1] - self.time_s[0])


# ----------------------------------------------------------------------------- dispatch

def detect_format(path) -> str:
    """``"tdms"``, ``"dynoware"`` or ``"csv"`` from the file's first bytes (not its name)."""
    path = Path(path)
    try:
        with open(path, "rb") as handle:
            head = handle.read(64)
    except FileNotFoundError:
        raise InputFileError(f"{path}: file not found") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read ({exc.strerror})") from None
    if head.startswith(b"TDSm"):
        return "tdms"
    if head.startswith(b"TDSh"):
        raise InputFileError(f"{path}: a TDMS index file (.tdms_index); read the .tdms file")
    text = head.lstrip(b"\xef\xbb\xbf").lstrip()
    if text[:8].lower() == b"dynoware":
        return "dynoware"
    if b"\x00" in head:
        raise InputFileError(f"{path}: binary file of unknown format (not TDMS, DynoWare or CSV)")
    return "csv"


def read_recording(path, *, channels=None, rate_Hz: float | None = None):
    """Read a dynamometer recording, its format detected from its content.

    Parameters
    ----------
    path : str or Path
        CSV, DynoWare ASCII export or TDMS file.
    channels : sequence of 3 str, optional
        File names of the channels that hold dynamometer X, Y, Z (e.g.
        ``("AFx", "AFy", "AFz")``); default: the channels named Fx, Fy, Fz
        (case-insensitive, with or without a unit such as ``Fx_N``, ``Fx [N]``).
    rate_Hz : float, optional
        Sampling rate for files without a time axis; checked against the time
        axis when there is one. [Hz]

    Returns
    -------
    (Recording, dict)
        The recording and its metadata (see the module docstring).
    """
    fmt = detect_format(path)
    if fmt == "tdms":
        return read_tdms(path, channels=channels, rate_Hz=rate_Hz)
    if fmt == "dynoware":
        return read_dynoware(path, channels=channels, rate_Hz=rate_Hz)
    return read_csv_recording(path, channels=channels, rate_Hz=rate_Hz)


# ----------------------------------------------------------------------------- names and units

_BRACKET = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$")
_SLASH = re.compile(r"^(.*?)\s*/\s*([A-Za-z]+)\s*$")
_KNOWN_SUFFIXES = set(FORCE_UNITS) | set(TIME_UNITS)


def _split_unit(name: str) -> tuple[str, str]:
    """``"Fx [N]"`` -> ``("fx", "N")``; also ``Fx (N)``, ``Fx / N``, ``Fx_N``, ``time_s``."""
    text = name.strip().strip('"').strip()
    for pattern in (_BRACKET, _SLASH):
        match = pattern.match(text)
        if match and match.group(1):
            return match.group(1).strip().lower(), match.group(2).strip()
    if "_" in text:
        base, suffix = text.rsplit("_", 1)
        if base and suffix.lower() in _KNOWN_SUFFIXES:
            return base.strip().lower(), suffix
    return text.lower(), ""


def parse_channels(channels):
    """Three distinct channel names from ``"AFx,AFy,AFz"`` or a sequence; None stays None."""
    if channels is None:
        return None
    if isinstance(channels, str):
        channels = [part.strip() for part in channels.split(",")]
    channels = [str(c).strip() for c in channels]
    if len(channels) != 3 or any(c == "" for c in channels):
        raise InvalidParameterError(
            f"--channels: expected three channel names for dynamometer X, Y, Z, got {channels!r}")
    if len({c.lower() for c in channels}) != 3:
        raise InvalidParameterError(f"--channels: the three names must differ, got {channels!r}")
    return channels


def _find_channels(names, source, channels, units=None):
    """Indices of the columns holding dynamometer X, Y, Z.

    ``names`` are the file's column names; ``units`` (optional) their units
    from a separate unit row. Default: the columns whose name without its unit
    is fx, fy, fz. With ``channels`` each given name matches a column by its
    full name or its name without unit, case-insensitively.
    """
    full = [n.strip().strip('"').strip().lower() for n in names]
    bases = [_split_unit(n)[0] for n in names]
    listed = ", ".join(repr(n) for n in names)
    found = []
    wanted = channels if channels is not None else [f"F{a.lower()}" for a in _AXES]
    for axis, want in zip(_AXES, wanted):
        key = want.lower()
        if channels is None:
            hits = [i for i, base in enumerate(bases) if base == key]
        else:
            hits = [i for i, name in enumerate(full) if name == key]
            if not hits:
                hits = [i for i, base in enumerate(bases) if base == _split_unit(want)[0]]
        if not hits:
            hint = "; name the force channels with --channels X,Y,Z" if channels is None else ""
            raise InputFileError(f"{source}: no channel {want!r} for dynamometer {axis} "
                                 f"(channels: {listed}){hint}")
        if len(hits) > 1:
            raise InputFileError(
                f"{source}: channel {want!r} for dynamometer {axis} is ambiguous: columns "
                f"{', '.join(repr(names[i]) for i in hits)}; name them with --channels")
        found.append(hits[0])
    if len(set(found)) != 3:
        raise InputFileError(f"{source}: the same column is given for two dynamometer axes")
    return found


def _find_time(names, source):
    hits = [i for i, n in enumerate(names) if _split_unit(n)[0] in _TIME_BASES]
    if len(hits) > 1:
        raise InputFileError(f"{source}: more than one time column: "
                             f"{', '.join(repr(names[i]) for i in hits)}")
    return hits[0] if hits else None


def _unit_factor(unit: str, table: dict, kind: str, column: str, source: str, notes: list,
                 conversions: list) -> float:
    key = unit.strip().lower()
    if key == "":
        notes.append(f"column {column!r} gives no unit: taken as {'N' if kind == 'force' else 's'}")
        return 1.0
    if key not in table:
        allowed = "N, kN" if kind == "force" else "s, ms"
        raise InputFileError(f"{source}: column {column!r} is in {unit!r}, not a {kind} unit "
                             f"({allowed})")
    factor = table[key]
    if factor != 1.0:
        conversions.append(f"{column}: {unit} -> {'N' if kind == 'force' else 's'} (x{factor:g})")
    return factor


# ----------------------------------------------------------------------------- numeric table

def _to_float_columns(rows, line_numbers, columns, names, source, decimal_comma=False):
    """Convert the selected columns of tokenised rows to a float array (rows, columns).

    Non-numeric and empty cells raise with their line and column.
    """
    picked = [[row[c] for c in columns] for row in rows]
    if decimal_comma:
        picked = [[cell.replace(",", ".") for cell in row] for row in picked]
    try:
        return np.array(picked, dtype=float).reshape(len(rows), len(columns))
    except ValueError:
        pass
    for r, row in enumerate(picked):   # slow path, only to locate the bad cell
        for k, cell in enumerate(row):
            try:
                float(cell)
            except ValueError:
                what = "empty cell" if cell.strip() == "" else f"{cell.strip()!r} is not a number"
                raise InputFileError(f"{source}: line {line_numbers[r]}, column "
                                     f"{names[columns[k]]!r}: {what}") from None
    raise InputFileError(f"{source}: cannot convert the data to numbers")  # pragma: no cover


def _tokenise(lines, start, delimiter, ncols, source, decimal_comma_ambiguous_hint=False):
    """Split data lines from index ``start``; blank lines are skipped."""
    numbered = [(i + 1, line) for i, line in enumerate(lines[start:], start=start) if line.strip()]
    if not numbered:
        raise InputFileError(f"{source}: no data rows")
    line_numbers = np.array([n for n, _ in numbered])
    rows = list(csv.reader((line for _, line in numbered), delimiter=delimiter))
    counts = np.fromiter((len(r) for r in rows), dtype=int, count=len(rows))
    # a trailing delimiter gives one empty extra field: accept it
    trailing = (counts == ncols + 1) & np.array([r[-1].strip() == "" for r in rows])
    if np.any(trailing):
        rows = [r[:ncols] if t else r for r, t in zip(rows, trailing)]
        counts = np.where(trailing, ncols, counts)
    bad = np.flatnonzero(counts != ncols)
    if bad.size:
        i = int(bad[0])
        hint = ""
        if decimal_comma_ambiguous_hint and counts[i] > ncols:
            hint = ("; decimal commas with a comma delimiter are ambiguous: re-export with a "
                    "semicolon or tab delimiter, or with a decimal point")
        raise InputFileError(f"{source}: line {line_numbers[i]} has {counts[i]} fields, "
                             f"expected {ncols}{hint}")
    return rows, line_numbers


# ----------------------------------------------------------------------------- validation

def _row_label(line_numbers, i):
    return f"line {line_numbers[i]}" if line_numbers is not None else f"sample {i}"


def _validate(time, forces, *, names, source, line_numbers=None, time_resolution_s=0.0):
    """Reject NaN/Inf, non-increasing or non-uniform time, clipped channels."""
    if time.size < 2:
        raise InputFileError(f"{source}: fewer than 2 samples")
    columns = [names[0]] + list(names[1:])
    values = np.column_stack([time, forces])
    bad = ~np.isfinite(values)
    if bad.any():
        r, k = np.argwhere(bad)[0]
        raise InputFileError(f"{source}: {_row_label(line_numbers, r)}, column {columns[k]!r}: "
                             f"{values[r, k]} (NaN/Inf not allowed)")
    step = np.diff(time)
    if np.any(step == 0):
        i = int(np.flatnonzero(step == 0)[0]) + 1
        raise InputFileError(f"{source}: {_row_label(line_numbers, i)}: time {time[i]:.9g} s "
                             f"duplicated")
    if np.any(step < 0):
        i = int(np.flatnonzero(step < 0)[0]) + 1
        raise InputFileError(f"{source}: {_row_label(line_numbers, i)}: time not increasing "
                             f"({time[i]:.9g} s after {time[i - 1]:.9g} s)")
    mean_step = (time[-1] - time[0]) / (time.size - 1)
    tolerance = UNIFORM_SAMPLING_TOLERANCE * mean_step
    if time_resolution_s > 0:
        # printed times are exact when the interval is a whole number of printed
        # units (10 kHz printed to 4 decimals); otherwise two roundings can move
        # an interval by up to one unit of the last printed digit
        units = mean_step / time_resolution_s
        if abs(units - round(units)) > 1e-6 * max(1.0, units):
            tolerance = max(tolerance, 1.01 * time_resolution_s)
    off = np.abs(step - mean_step) > tolerance
    if off.any():
        i = int(np.flatnonzero(off)[0]) + 1
        raise InputFileError(
            f"{source}: {_row_label(line_numbers, i)}: non-uniform sampling (interval "
            f"{step[i - 1]:.6g} s, mean {mean_step:.6g} s)")
    for k in range(3):
        _check_clipping(forces[:, k], names[k + 1], source, line_numbers)


def _check_clipping(x, name, source, line_numbers):
    """Raise if the channel looks saturated.

    Criterion: the channel's largest (or smallest) value is held for at least
    :data:`CLIP_MIN_RUN` consecutive samples. A real dynamometer signal is
    never flat at its extreme: noise and the tooth-passing oscillation move
    it every sample, and the real exports in ``shared/data`` hold their
    extreme for one or two samples only; a charge amplifier or ADC at the end
    of its range holds it. A run of exact zeros is exempt: that is a noise-free
    simulated signal out of the cut, never a sensor limit.
    """
    for value in (np.max(x), np.min(x)):
        if value == 0.0:
            continue
        at = np.concatenate(([False], x == value, [False]))
        edges = np.flatnonzero(np.diff(at.astype(np.int8)))
        starts, ends = edges[0::2], edges[1::2]
        runs = ends - starts
        if runs.size and runs.max() >= CLIP_MIN_RUN:
            i = int(starts[np.argmax(runs)])
            kind = "maximum" if value == np.max(x) else "minimum"
            raise InputFileError(
                f"{source}: column {name!r} looks clipped (saturated): its {kind} {value:g} is "
                f"held for {int(runs.max())} consecutive samples from {_row_label(line_numbers, i)}")


def _time_and_forces(rows, line_numbers, names, time_col, force_cols, unit_of, rate_Hz, source,
                     decimal_comma, units, notes, conversions, *, what, rate_origin=""):
    """Parse the time and force columns of a text recording into s and N.

    Shared by the CSV and DynoWare readers: ``unit_of(c)`` gives column c's unit
    (from a unit row or the header name); units and conversions are recorded in
    ``units``/``conversions``. Without a time column, time is ``i / rate_Hz``.
    Returns (time_s, forces_N (n x 3), time resolution [s]; 0 when synthesised).
    """
    factors = []
    for c in force_cols:
        units[names[c]] = unit_of(c) or None
        factors.append(_unit_factor(unit_of(c), FORCE_UNITS, "force", names[c], source, notes,
                                    conversions))
    cols = force_cols if time_col is None else [time_col] + force_cols
    data = _to_float_columns(rows, line_numbers, cols, names, source, decimal_comma)
    if time_col is None:
        time = np.arange(data.shape[0]) / _check_rate(rate_Hz)
        notes.append(f"no {what}: time from {rate_origin}{rate_Hz:g} Hz, first sample at 0 s")
        return time, data * np.array(factors), 0.0
    units[names[time_col]] = unit_of(time_col) or None
    t_factor = _unit_factor(unit_of(time_col), TIME_UNITS, "time", names[time_col], source, notes,
                            conversions)
    resolution = _time_resolution([r[time_col] for r in rows]) * t_factor
    return data[:, 0] * t_factor, data[:, 1:] * np.array(factors), resolution


def _time_resolution(cells) -> float:
    """Resolution of a printed time column: one unit of its last printed decimal. [s]"""
    decimals = 0
    # every cell, not a prefix: a later stretch printed with more decimals
    # (a half-sample jump, 0.4999 -> 0.50005) must not hide behind the
    # one-unit tolerance that a coarse resolution allows
    for cell in cells:
        text = cell.strip().lower().replace(",", ".")
        if "e" in text:
            return 0.0
        if "." in text:
            decimals = max(decimals, len(text.split(".", 1)[1]))
    return 10.0 ** (-decimals)


# ----------------------------------------------------------------------------- plain CSV

def _checked_recording(time, forces, *, names, time_col, force_cols, time_name, source,
                       line_numbers, resolution_s, rate_Hz):
    """Validate the parsed columns of a text recording and wrap them in a :class:`Recording`."""
    label_names = [names[time_col] if time_col is not None else time_name] + \
        [names[c] for c in force_cols]
    _validate(time, forces, names=label_names, source=source, line_numbers=line_numbers,
              time_resolution_s=resolution_s)
    recording = Recording(time_s=time, forces_N=forces, channels=tuple(names[c] for c in force_cols),
                          source=source)
    _check_rate_agrees(recording, rate_Hz, source, time_col is not None)
    return recording


def _read_text(path) -> list[str]:
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputFileError(f"{path}: file not found") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    return text.splitlines()


def _sniff_delimiter(line: str) -> str:
    counts = {d: line.count(d) for d in ("\t", ";", ",")}
    best = max(counts, key=counts.get)
    return best if counts[best] > 0 else ","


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


def _has_decimal_comma(rows) -> bool:
    sample = rows[: min(len(rows), 50)]
    return any("," in cell for row in sample for cell in row)


def _check_rate(rate_Hz) -> float:
    try:
        rate = float(rate_Hz)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"--rate: expected a number [Hz], got {rate_Hz!r}") from None
    if not (math.isfinite(rate) and rate > 0):
        raise InvalidParameterError(f"--rate: must be > 0 Hz, got {rate_Hz!r}")
    return rate


def _check_rate_agrees(recording, rate_Hz, source, has_time):
    if rate_Hz is None or not has_time:
        return
    rate = _check_rate(rate_Hz)
    if abs(recording.sample_rate_Hz - rate) > 0.01 * rate:
        raise InputFileError(f"{source}: the time column gives {recording.sample_rate_Hz:.6g} Hz "
                             f"but --rate is {rate:g} Hz")


def _metadata(fmt, recording, names, force_cols, time_col, units, conversions, header, notes):
    return {
        "format": fmt,
        "source": recording.source,
        "sample_rate_Hz": recording.sample_rate_Hz,
        "sample_interval_s": recording.sample_interval_s,
        "n_samples": recording.n_samples,
        "start_s": float(recording.time_s[0]),
        "end_s": float(recording.time_s[-1]),
        "channels": {axis: names[c] for axis, c in zip(_AXES, force_cols)},
        "time_column": names[time_col] if time_col is not None else None,
        "all_columns": list(names),
        "units": units,
        "conversions": conversions,
        "header": header,
        "notes": notes,
    }


# ----------------------------------------------------------------------------- DynoWare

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


def _all_numbers(tokens, decimal_comma) -> bool:
    try:
        [float(t.replace(",", ".") if decimal_comma else t) for t in tokens]
        return True
    except ValueError:
        return False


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


def format_dynoware(recording: Recording, *, header: dict | None = None, time_decimals: int = 5,
                    force_decimals: int = 3) -> str:
    """Text of a DynoWare 2.5-style ASCII export of ``recording`` (comma, decimal point).

    ``header`` overrides the 17 ``key:`` fields (keys without the colon);
    fields not given get neutral values, the sampling rate and measuring time
    come from the recording. Used for the shipped example recordings and the
    reader's round-trip tests.
    """
    fields = {"Path": "", "Filename": "", "Config ID": "", "Setup ID": "0", "Manipulated": "0",
              "Filename 1": " ", "Filename 2": " ", "Date": " ", "Time": " ",
              "Sampling rate [Hz]": f"{recording.sample_rate_Hz:.10g}",
              "Measuring time [s]": f"{recording.duration_s + recording.sample_interval_s:.10g}",
              "Delay time [s]": "0", "Cycle time [s]": "0", "Cycles": "1",
              "Samples per channel": str(recording.n_samples), "Cycle interval": "0",
              "Cycle No": "1"}
    fields.update(header or {})
    lines = ["DynoWare,Version 2.5.1.2"] + [f"{k}:,{v}" for k, v in fields.items()]
    lines.append(",".join(("Time",) + recording.channels))
    lines.append("s,N,N,N")
    data = np.column_stack([recording.time_s, recording.forces_N])
    fmt = ",".join([f"%.{time_decimals}f"] + [f"%.{force_decimals}f"] * 3)
    body = "\n".join(fmt % tuple(row) for row in data)
    return "\n".join(lines) + "\n" + body + "\n"


# ----------------------------------------------------------------------------- TDMS

class _Capture(logging.Handler):
    def __init__(self):
        super().__init__(level=logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def read_tdms(path, *, channels=None, rate_Hz: float | None = None):
    """Read an NI TDMS file with npTDMS.

    Channels are looked up in every group by name (``"Fx"``) or as
    ``"group/channel"``; by default the channels named Fx, Fy, Fz. Each
    channel's time axis is ``wf_start_offset + i * wf_increment``, shifted by
    its ``wf_start_time`` relative to the earliest one, so channels that start
    at different times are aligned on absolute time (they must share one
    sample grid) and cut to the interval they all cover. Units come from
    ``unit_string`` (none: taken as N and noted). A file npTDMS can only read
    in part (truncated, corrupt) is refused.

    Parameters and returns as :func:`read_recording`; ``rate_Hz`` is used for
    channels without ``wf_increment``.
    """
    from nptdms import TdmsFile

    source = str(path)
    channels = parse_channels(channels)
    capture = _Capture()
    logger = logging.getLogger("nptdms")
    logger.addHandler(capture)
    # npTDMS also prints its warnings to stderr through its own console
    # handler; they are turned into the one-line error below, so mute it
    console = getattr(getattr(sys.modules.get("nptdms.log"), "log_manager", None),
                      "console_handler", None)
    console_level = console.level if console is not None else None
    if console is not None:
        console.setLevel(logging.CRITICAL + 1)
    try:
        tdms = TdmsFile.read(str(path))
        objects = [(g.name, c) for g in tdms.groups() for c in g.channels()]
        arrays = [np.asarray(c[:], dtype=float) for _, c in objects]
    except FileNotFoundError:
        raise InputFileError(f"{source}: file not found") from None
    except Exception as exc:  # npTDMS raises low-level errors on damaged files
        raise InputFileError(f"{source}: cannot read the TDMS file ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split()) or 'no detail'}); it may be truncated "
                             f"or corrupt") from None
    finally:
        logger.removeHandler(capture)
        if console is not None:
            console.setLevel(console_level)
    if capture.messages:
        raise InputFileError(f"{source}: TDMS file looks truncated or corrupt (npTDMS: "
                             f"{' '.join(capture.messages[0].split())})")
    if not objects:
        raise InputFileError(f"{source}: TDMS file holds no channels")
    names = [f"{g}/{c.name}" for g, c in objects]
    short = [c.name for _, c in objects]
    if channels is not None and any("/" in want for want in channels):
        # "group/channel" names match the full path, plain names the channel name
        picked = []
        for axis, want in zip(_AXES, channels):
            pool = names if "/" in want else short
            hits = [i for i, name in enumerate(pool) if name.lower() == want.lower()]
            if len(hits) != 1:
                problem = "no" if not hits else "more than one"
                raise InputFileError(f"{source}: {problem} channel {want!r} for dynamometer {axis} "
                                     f"(channels: {', '.join(repr(n) for n in names)})")
            picked.append(hits[0])
        if len(set(picked)) != 3:
            raise InputFileError(f"{source}: the same channel is given for two dynamometer axes")
    else:
        picked = _find_channels(short, source, channels)
    notes, conversions, units, factors, series = [], [], {}, [], []
    for k in picked:
        group, channel = objects[k]
        data = arrays[k]
        if data.size < 2:
            raise InputFileError(f"{source}: channel {names[k]!r} holds {data.size} samples; the "
                                 f"file may be truncated")
        props = channel.properties
        unit = str(props.get("unit_string", "") or "")
        units[names[k]] = unit or None
        factors.append(_unit_factor(unit, FORCE_UNITS, "force", names[k], source, notes,
                                    conversions))
        increment = props.get("wf_increment")
        if increment is None:
            if rate_Hz is None:
                raise InputFileError(f"{source}: channel {names[k]!r} has no wf_increment; give the "
                                     f"sampling rate with --rate")
            increment = 1.0 / _check_rate(rate_Hz)
            notes.append(f"{names[k]}: no wf_increment, time from --rate {rate_Hz:g} Hz")
        increment = float(increment)
        if not (math.isfinite(increment) and increment > 0):
            raise InputFileError(f"{source}: channel {names[k]!r}: wf_increment {increment!r} is "
                                 f"not a positive time step")
        offset = float(props.get("wf_start_offset", 0.0) or 0.0)
        start_time = props.get("wf_start_time")
        series.append((data, increment, offset, start_time))
    time, forces = _align_tdms(series, [names[k] for k in picked], source)
    forces = forces * np.array(factors)
    _validate(time, forces, names=["time"] + [names[k] for k in picked], source=source)
    recording = Recording(time_s=time, forces_N=forces, channels=tuple(short[k] for k in picked),
                          source=source)
    _check_rate_agrees(recording, rate_Hz, source, has_time=True)
    header = {names[k]: {key: str(v) for key, v in objects[k][1].properties.items()}
              for k in picked}
    meta = _metadata("tdms", recording, names, picked, None, units, conversions, header, notes)
    return recording, meta


def _align_tdms(series, names, source):
    """Common time axis of channels that may start at different absolute times."""
    increments = np.array([s[1] for s in series])
    if np.any(np.abs(increments - increments[0]) > 1e-9 * increments[0]):
        raise InputFileError(f"{source}: channels {names} are sampled at different rates "
                             f"(wf_increment {', '.join(f'{v:g}' for v in increments)} s)")
    dt = float(increments[0])
    starts = np.array([s[2] for s in series], dtype=float)
    times = [s[3] for s in series]
    if all(t is not None for t in times):
        stamps = np.array([np.datetime64(t, "ns") for t in times])
        starts = starts + (stamps - stamps.min()).astype("timedelta64[ns]").astype(float) * 1e-9
    common = float(starts.max())
    shift = (common - starts) / dt
    first = np.rint(shift).astype(int)
    if np.any(np.abs(shift - first) > 1e-3):
        raise InputFileError(f"{source}: channels {names} do not share one sample grid (start "
                             f"times differ by a fraction of the {dt:g} s sample interval)")
    lengths = np.array([s[0].size for s in series]) - first
    n = int(lengths.min())
    if n < 2:
        raise InputFileError(f"{source}: channels {names} do not overlap in time")
    forces = np.column_stack([s[0][f:f + n] for s, f in zip(series, first)])
    return common + np.arange(n) * dt, forces
