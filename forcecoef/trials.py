"""The trial table: one row per dynamometer recording of a coefficient-fitting campaign.

Columns (header row, comma-separated, ``#`` lines are comments):

==================  ========  ==================================================
column              unit      meaning
==================  ========  ==================================================
file                          recording, path relative to the table
rpm                 rpm       spindle speed
feed_mm_per_tooth   mm        feed per tooth c
axial_depth_mm      mm        axial depth a
radial_depth_mm     mm        radial depth b (= diameter for a full slot)
milling                       ``up`` or ``down``
flutes              -         number of flutes
diameter_mm         mm        tool diameter
helix_deg           deg       helix angle (its sign multiplies Kac)
start_s, end_s      s         optional steady window (absolute recording time);
                              empty: detected automatically
group                         optional; trials fitted together (default: rpm)
dyno_axes                     optional signed dynamometer axes behind tool X, Y,
                              Z (``+y,+x,+z``); default ``--dyno-axes``
corner_radius_mm    mm        optional corner radius (default 0)
air_start_s,        s         optional air-cutting stretch (absolute recording
air_end_s                     time) whose mean is the zero offset removed
offset_x_N,         N         optional measured zero offsets of dynamometer
offset_y_N,                   channels X, Y, Z (all three), removed from the
offset_z_N                    recording
==================  ========  ==================================================

Without an air window or offsets the offset is estimated from air cutting
detected at the start and/or end of the recording; without air cutting it
is not removed, and the fit warns how much a 1 N offset moves Ke.

Read the way recordings are read: the delimiter (comma, semicolon or tab)
comes from the header row, and with a semicolon or tab a decimal comma is
accepted; header names are case-insensitive (``RPM``, ``Feed_mm_per_tooth``).
Columns the table does not know are kept in :attr:`Trial.extra` and named by
:func:`unused_columns` (the fit reports them), not refused. An optional
``channels`` column (``AFx AFy AFz``) names the force channels of that row's
recording (default ``--channels``).

Cut and tool values are checked by :class:`forcecoef.model.Tool` and
:class:`forcecoef.model.Cut`; every error names the table, the line and the
column.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

from forcecoef.axes import DEFAULT_DYNO_AXES, DynoAxes, parse_dyno_axes
from forcecoef.io._common import _sniff_delimiter, parse_channels
from forcecoef.model import Cut, Tool
from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["Trial", "read_trial_table", "unused_columns", "TRIAL_COLUMNS", "REQUIRED_TRIAL_COLUMNS"]

REQUIRED_TRIAL_COLUMNS = ("file", "rpm", "feed_mm_per_tooth", "axial_depth_mm", "radial_depth_mm",
                          "milling", "flutes", "diameter_mm", "helix_deg")
OFFSET_COLUMNS = ("offset_x_N", "offset_y_N", "offset_z_N")
TRIAL_COLUMNS = REQUIRED_TRIAL_COLUMNS + ("start_s", "end_s", "group", "dyno_axes",
                                          "corner_radius_mm", "air_start_s", "air_end_s",
                                          "channels") + OFFSET_COLUMNS
_CANONICAL = {name.lower(): name for name in TRIAL_COLUMNS}
_NUMERIC = set(TRIAL_COLUMNS) - {"file", "milling", "group", "dyno_axes", "channels"}


@dataclass(frozen=True, slots=True, kw_only=True)
class Trial:
    """One row of the trial table.

    Parameters
    ----------
    file : Path
        The recording (resolved against the table's folder).
    line : int
        Line of the row in the table (for messages). [-]
    tool : Tool
        Tool geometry.
    cut : Cut
        Cutting conditions.
    group : str
        Trials of one group are fitted together.
    dyno_axes : DynoAxes
        Dynamometer channel behind each tool-frame axis.
    start_s, end_s : float or None
        Steady window in absolute recording time; None: detect it. [s]
    air_s : (float, float) or None
        Air-cutting stretch whose mean is the zero offset; None: detect. [s]
    offset_N : (float, float, float) or None
        Measured zero offsets of dynamometer channels X, Y, Z. [N]
    channels : tuple of 3 str or None
        Force channels of this recording (None: the caller's default).
    extra : dict
        Cells of columns the table does not know, by column name (kept, unused).
    """

    file: Path
    line: int
    tool: Tool
    cut: Cut
    group: str
    dyno_axes: DynoAxes = DEFAULT_DYNO_AXES
    start_s: float | None = None
    end_s: float | None = None
    air_s: tuple[float, float] | None = None
    offset_N: tuple[float, float, float] | None = None
    channels: tuple[str, str, str] | None = None
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.start_s is not None and self.end_s is not None and not self.end_s > self.start_s:
            raise InvalidParameterError(
                f"Trial.end_s ({self.end_s:g} s) must be after start_s ({self.start_s:g} s)")


def read_trial_table(path, *, dyno_axes: DynoAxes | str | None = None) -> tuple[Trial, ...]:
    """Read and check a trial table.

    Parameters
    ----------
    path : str or Path
        The CSV table.
    dyno_axes : DynoAxes or str, optional
        Mapping for rows without a ``dyno_axes`` value (default ``-x,-y,-z``).

    Returns
    -------
    tuple of Trial
        In table order.

    Raises
    ------
    InputFileError
        Missing/duplicate columns, bad cells, impossible cuts or
        missing recordings; the message names the table, line and column.
    """
    path = Path(path)
    if isinstance(dyno_axes, str):
        dyno_axes = parse_dyno_axes(dyno_axes)
    default_axes = dyno_axes if dyno_axes is not None else DEFAULT_DYNO_AXES
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputFileError(f"{path}: trial table not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: cannot read the trial table ({exc})") from None
    numbered = [(i + 1, line) for i, line in enumerate(text.splitlines())
                if line.strip() and not line.lstrip().startswith("#")]
    if not numbered:
        raise InputFileError(f"{path}: empty trial table (no header row)")
    delimiter = _sniff_delimiter(numbered[0][1])
    rows = list(csv.reader((line for _, line in numbered), delimiter=delimiter))
    header = [name.strip() for name in rows[0]]
    header = [_CANONICAL.get(name.lower(), name) for name in header]
    _check_header(header, path, numbered[0][0])
    if len(rows) == 1:
        raise InputFileError(f"{path}: the trial table has no trials")
    trials = []
    for (line, _), row in zip(numbered[1:], rows[1:]):
        if len(row) != len(header):
            raise InputFileError(f"{path}: line {line} has {len(row)} fields, expected "
                                 f"{len(header)}")
        cells = {name: cell.strip() for name, cell in zip(header, row)}
        if delimiter != ",":      # a decimal comma is unambiguous with ; or tab
            cells = {name: cell.replace(",", ".") if name in _NUMERIC else cell
                     for name, cell in cells.items()}
        trials.append(_trial(cells, path, line, default_axes))
    return tuple(trials)


def unused_columns(trials) -> tuple[str, ...]:
    """Names of the columns kept in :attr:`Trial.extra` (not trial-table columns), table order."""
    names: dict[str, None] = {}
    for trial in trials:
        names.update(dict.fromkeys(trial.extra))
    return tuple(names)


def _check_header(header, path, line):
    duplicated = sorted({n for n in header if header.count(n) > 1})
    if duplicated:
        raise InputFileError(f"{path}: line {line}: duplicate columns {duplicated}")
    missing = [n for n in REQUIRED_TRIAL_COLUMNS if n not in header]
    if missing:
        raise InputFileError(f"{path}: line {line}: missing columns {missing}")


def _number(cells, column, path, line, *, optional=False):
    text = cells.get(column, "")
    if text == "":
        if optional:
            return None
        raise InputFileError(f"{path}: line {line}, column {column!r}: empty")
    try:
        value = float(text)
    except ValueError:
        raise InputFileError(f"{path}: line {line}, column {column!r}: {text!r} is not a "
                             f"number") from None
    if not math.isfinite(value):
        raise InputFileError(f"{path}: line {line}, column {column!r}: {text!r} is not finite")
    return value


def _trial(cells, path, line, default_axes) -> Trial:
    where = f"{path}: line {line}"
    flutes = _number(cells, "flutes", path, line)
    if flutes != int(flutes):
        raise InputFileError(f"{where}, column 'flutes': {cells['flutes']!r} is not a whole number")
    numbers = {c: _number(cells, c, path, line) for c in
               ("rpm", "feed_mm_per_tooth", "axial_depth_mm", "radial_depth_mm", "diameter_mm",
                "helix_deg")}
    corner = _number(cells, "corner_radius_mm", path, line, optional=True) or 0.0
    try:
        tool = Tool(flutes=int(flutes), diameter_mm=numbers["diameter_mm"],
                    helix_deg=numbers["helix_deg"], corner_radius_mm=corner)
        cut = Cut(feed_mm_per_tooth=numbers["feed_mm_per_tooth"],
                  axial_depth_mm=numbers["axial_depth_mm"],
                  radial_depth_mm=numbers["radial_depth_mm"], rpm=numbers["rpm"],
                  milling=cells["milling"].lower())
        cut.check_tool(tool)
    except InvalidParameterError as exc:
        raise InputFileError(f"{where}: {exc}") from None
    axes_text = cells.get("dyno_axes", "")
    try:
        axes = parse_dyno_axes(axes_text, option="column 'dyno_axes'") if axes_text else default_axes
    except InvalidParameterError as exc:
        raise InputFileError(f"{where}: {exc}") from None
    start = _number(cells, "start_s", path, line, optional=True)
    end = _number(cells, "end_s", path, line, optional=True)
    if start is not None and end is not None and not end > start:
        raise InputFileError(f"{where}: end_s ({end:g} s) must be after start_s ({start:g} s)")
    name = cells["file"]
    if name == "":
        raise InputFileError(f"{where}, column 'file': empty")
    file = (path.parent / name)
    if not file.is_file():
        raise InputFileError(f"{where}, column 'file': {name} not found (looked for {file})")
    group = cells.get("group", "") or f"{cut.rpm:g}"
    channels = None
    if cells.get("channels", ""):
        try:
            channels = tuple(parse_channels(cells["channels"].replace(" ", ",").replace(";", ",")))
        except InvalidParameterError as exc:
            raise InputFileError(f"{where}, column 'channels': {exc}") from None
    return Trial(file=file, line=line, tool=tool, cut=cut, group=group, dyno_axes=axes,
                 start_s=start, end_s=end, air_s=_air(cells, path, line),
                 offset_N=_offsets(cells, path, line), channels=channels,
                 extra={k: v for k, v in cells.items() if k not in TRIAL_COLUMNS})


def _air(cells, path, line):
    start = _number(cells, "air_start_s", path, line, optional=True)
    end = _number(cells, "air_end_s", path, line, optional=True)
    if start is None and end is None:
        return None
    if start is None or end is None or not end > start:
        raise InputFileError(f"{path}: line {line}: air_start_s and air_end_s must both be "
                             f"given, air_end_s after air_start_s")
    return (start, end)


def _offsets(cells, path, line):
    values = [_number(cells, c, path, line, optional=True) for c in OFFSET_COLUMNS]
    if all(v is None for v in values):
        return None
    if any(v is None for v in values):
        raise InputFileError(f"{path}: line {line}: give all three of {', '.join(OFFSET_COLUMNS)} "
                             f"or none")
    if cells.get("air_start_s", "") or cells.get("air_end_s", ""):
        raise InputFileError(f"{path}: line {line}: give offsets or an air window, not both")
    return tuple(values)
