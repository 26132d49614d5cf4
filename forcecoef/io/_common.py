"""Shared pieces of the recording readers: :class:`Recording`, channel and unit
names, the numeric table of a text export, validation (uniform sampling,
NaN/Inf, clipping) and the metadata dict every reader returns."""

from __future__ import annotations

import csv
import math
import operator
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["Recording", "parse_channels", "CLIP_MIN_RUN", "UNIFORM_SAMPLING_TOLERANCE",
           "FORCE_UNITS", "TIME_UNITS"]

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
    picked = list(map(operator.itemgetter(*columns), rows)) if len(columns) > 1 else \
        [[row[columns[0]]] for row in rows]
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
    counts = np.fromiter(map(len, rows), dtype=int, count=len(rows))
    # a trailing delimiter gives one empty extra field: accept it
    trailing = counts == ncols + 1
    if np.any(trailing):
        trailing &= np.array([t and r[-1].strip() == "" for r, t in zip(rows, trailing)])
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


_DECIMALS = re.compile(r"\.([0-9_]*)")


def _time_resolution(cells) -> float:
    """Resolution of a printed time column: one unit of its last printed decimal. [s]

    The cells are numbers already (:func:`_to_float_columns` has read them), so
    the digits after a decimal point, in the whole column at once, are the
    printed decimals; an exponent anywhere means no fixed resolution (0).
    """
    # every cell, not a prefix: a later stretch printed with more decimals
    # (a half-sample jump, 0.4999 -> 0.50005) must not hide behind the
    # one-unit tolerance that a coarse resolution allows
    text = "\n".join(cells).lower().replace(",", ".")
    if "e" in text:
        return 0.0
    decimals = max(map(len, _DECIMALS.findall(text)), default=0)
    return 10.0 ** (-decimals)


# ----------------------------------------------------------------------------- text exports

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


def _all_numbers(tokens, decimal_comma) -> bool:
    try:
        [float(t.replace(",", ".") if decimal_comma else t) for t in tokens]
        return True
    except ValueError:
        return False


