"""Helpers shared by the subcommands: --json, --force, number lists, output.

Every ``--json`` document has one shape (README, "JSON output")::

    {"results": [record, ...],   # one record per point / row / run, units in the key names
     "warnings": ["...", ...],   # what the text output warns about
     "inputs": {...},            # the options used, file paths as given
     ...}                        # extra top-level keys where a command needs them

and an error with ``--json`` is ``{"error": "..."}`` on stdout (plus the one
line on stderr, exit status 2).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from thinwall_base.errors import InvalidParameterError

__all__ = ["add_common_options", "emit", "emit_error", "inputs_of", "to_jsonable", "parse_points",
           "parse_float_list", "positive_float", "nonnegative_float", "positive_int"]

#: argparse attributes that are plumbing, not inputs (left out of ``inputs``).
_NOT_INPUTS = frozenset({"func", "json", "force", "command"})


def add_common_options(parser, *, force: bool = True) -> None:
    """Add ``--json`` (machine-readable stdout) and, for writers, ``--force``."""
    parser.add_argument("--json", action="store_true",
                        help="print machine-readable JSON on stdout and nothing else")
    if force:
        parser.add_argument("--force", action="store_true",
                            help="overwrite existing output files")


def to_jsonable(value):
    """:func:`thinwall_base.jsonable.to_jsonable` (imported when used: it loads numpy)."""
    from thinwall_base.jsonable import to_jsonable as convert

    return convert(value)


def inputs_of(args) -> dict:
    """The options of one invocation as given (file paths unresolved), for the ``inputs`` key."""
    return {key: value for key, value in vars(args).items()
            if key not in _NOT_INPUTS and not key.endswith("_command") and not key.endswith("_action")
            and key != "action"}


def emit(args, results, text: str | None = None, *, warnings=(), inputs: dict | None = None, **extra) -> None:
    """Print the JSON document with --json, else the human ``text``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (``args.json`` selects the output; the rest become ``inputs``). [-]
    results : iterable of dict, or dict
        The records, units in the key names; or a whole document (a dict) that a
        command built itself (``fit``), printed as it is, with ``warnings`` and
        ``inputs`` added when it has ``results`` but lacks them. [-]
    text : str or None
        The human output. [-]
    warnings : iterable of str
        Warnings the text output also shows. [-]
    inputs : dict or None
        Inputs beyond the options (resolved names, defaults used), merged over the options. [-]
    **extra
        Further top-level keys (a command's nested details). [-]
    """
    if getattr(args, "json", False):
        if isinstance(results, dict):
            payload = dict(results)
            if "results" in payload:
                payload.setdefault("warnings", [str(w) for w in warnings])
                payload.setdefault("inputs", {**inputs_of(args), **(inputs or {})})
        else:
            payload = {"results": list(results), "warnings": [str(w) for w in warnings],
                       "inputs": {**inputs_of(args), **(inputs or {})}, **extra}
        json.dump(to_jsonable(payload), sys.stdout, indent=2)
        sys.stdout.write("\n")
    elif text is not None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")


def emit_error(message: str) -> None:
    """The ``--json`` form of an error: ``{"error": message}`` on stdout."""
    json.dump({"error": message}, sys.stdout)
    sys.stdout.write("\n")


def parse_float_list(text: str, *, option: str, count: int | None = None) -> list[float]:
    """Parse ``"1,2,3"``; the error names the option."""
    try:
        values = [float(part) for part in text.split(",") if part.strip() != ""]
    except ValueError:
        raise InvalidParameterError(f"{option}: expected comma-separated numbers, got {text!r}") from None
    if count is not None and len(values) != count:
        raise InvalidParameterError(f"{option}: expected {count} numbers, got {text!r}")
    if not all(math.isfinite(v) for v in values):
        raise InvalidParameterError(f"{option}: numbers must be finite, got {text!r}")
    return values


def parse_points(text: str, *, option: str = "--points"):
    """Parse ``"x1,y1;x2,y2"`` into an (n, 2) array [mm]."""
    import numpy as np

    rows = [part for part in text.split(";") if part.strip()]
    if not rows:
        raise InvalidParameterError(f"{option}: no points given")
    return np.array([parse_float_list(row, option=option, count=2) for row in rows], dtype=float)


def _finite_float(option: str, accept, rule: str):
    """argparse type: a finite float for which ``accept(value)`` holds (``rule`` says which)."""
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not (math.isfinite(value) and accept(value)):
            raise argparse.ArgumentTypeError(f"must be a finite number {rule}, got {text!r}")
        return value
    convert.__name__ = option
    return convert


def positive_float(option: str):
    """argparse type: a finite float > 0 (argparse names ``option`` in the error)."""
    return _finite_float(option, lambda value: value > 0, "> 0")


def nonnegative_float(option: str):
    """argparse type: a finite float >= 0 (a support force, a lower bound)."""
    return _finite_float(option, lambda value: value >= 0, ">= 0")


def positive_int(option: str):
    """argparse type: an integer >= 1."""
    def convert(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
        return value
    convert.__name__ = option
    return convert


#: Width every text table of the CLI fits (issue 8: a 100-column terminal). [characters]
TEXT_WIDTH = 100
#: How a missing number (NaN, None) prints in a text table.
MISSING = "–"


def format_cell(value, float_format: str = ".4g") -> str:
    """Text of one table cell: numbers with ``float_format``, NaN/None as :data:`MISSING`."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return MISSING
    if isinstance(value, bool) or not isinstance(value, (int, float)) and not hasattr(value, "dtype"):
        return str(value)
    if hasattr(value, "item"):  # numpy scalar
        return format_cell(value.item(), float_format)
    return format(value, float_format) if isinstance(value, float) else str(value)


def format_table(records: list[dict], *, keys: int = 0, float_format: str = ".4g",
                 width: int = TEXT_WIDTH) -> str:
    """Right-aligned text table of ``records`` that fits ``width`` columns.

    Parameters
    ----------
    records : list of dict
        The rows (every dict has the same keys, in column order). [-]
    keys : int
        The first ``keys`` columns identify a row; when the table is wider than
        ``width`` it is split into blocks of columns, each repeating them. [-]
    float_format : str
        Format of float cells (NaN prints as :data:`MISSING`). [-]
    width : int
        Line width. [characters]
    """
    if not records:
        return ""
    columns = list(records[0])
    cells = {c: [format_cell(r[c], float_format) for r in records] for c in columns}
    widths = {c: max(len(c), *(len(v) for v in cells[c])) for c in columns}

    def block(cols):
        lines = [" ".join(c.rjust(widths[c]) for c in cols)]
        lines += [" ".join(cells[c][i].rjust(widths[c]) for c in cols) for i in range(len(records))]
        return "\n".join(line.rstrip() for line in lines)

    head, rest = columns[:keys], columns[keys:]
    used = sum(widths[c] + 1 for c in head)
    blocks, current = [], []
    for c in rest:
        if current and used + sum(widths[k] + 1 for k in current) + widths[c] > width:
            blocks.append(current)
            current = []
        current.append(c)
    blocks.append(current)
    return "\n\n".join(block(head + cols) for cols in blocks)


def wrap(text: str, *, indent: str = "", subsequent: str | None = None, width: int = TEXT_WIDTH) -> str:
    """``text`` wrapped to ``width`` columns (continuation lines indented by ``subsequent``)."""
    import textwrap

    return textwrap.fill(text, width=width, initial_indent=indent,
                         subsequent_indent=indent + "  " if subsequent is None else subsequent,
                         break_long_words=False, break_on_hyphens=False)


def progress_steps(description: str, total: int | None = None, unit: str = "step", log_every: int = 1):
    """Progress of long work on stderr: a tqdm bar on a terminal, one line per step in a log (not a TTY).

    Returns ``(step, close)``: call ``step(label)`` after each step and ``close()`` at the end.
    ``log_every``: in a log, only every n-th step is printed (a percentage counter would print 100 lines).
    """
    from tqdm import tqdm

    if not sys.stderr.isatty():
        count = [0]

        def line(label):
            count[0] += 1
            if count[0] % max(1, int(log_every)) == 0:
                print(f"{description}: {label}", file=sys.stderr, flush=True)
        return line, lambda: None
    bar = tqdm(desc=description, total=total, unit=unit, file=sys.stderr)

    def progress(label):
        bar.set_postfix_str(label)
        bar.update(1)
    return progress, bar.close
