"""Helpers shared by the subcommands: --json, --force, number lists, output."""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from thinwall_base.errors import InvalidParameterError
from thinwall_base.jsonable import to_jsonable

__all__ = ["add_common_options", "emit", "to_jsonable", "parse_points", "parse_float_list",
           "positive_float", "nonnegative_float", "positive_int"]


def add_common_options(parser, *, force: bool = True) -> None:
    """Add ``--json`` (machine-readable stdout) and, for writers, ``--force``."""
    parser.add_argument("--json", action="store_true",
                        help="print machine-readable JSON on stdout and nothing else")
    if force:
        parser.add_argument("--force", action="store_true",
                            help="overwrite existing output files")


def emit(args, payload, text: str | None = None) -> None:
    """Print ``payload`` as JSON with --json, else the human ``text``."""
    if getattr(args, "json", False):
        json.dump(to_jsonable(payload), sys.stdout, indent=2)
        sys.stdout.write("\n")
    elif text is not None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")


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


def parse_points(text: str, *, option: str = "--points") -> np.ndarray:
    """Parse ``"x1,y1;x2,y2"`` into an (n, 2) array [mm]."""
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
