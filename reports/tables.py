"""Number formatting and table rendering (HTML, Markdown, CSV) for the report.

The CSV files keep 12 significant digits; HTML and Markdown
show ``digits`` significant digits. Non-finite numbers and missing values
print as an en dash, booleans as yes/no.
"""

from __future__ import annotations

import html
import math
import numbers

import numpy as np
import pandas as pd

__all__ = ["format_value", "frame_to_html", "frame_to_markdown", "frame_to_csv", "split_columns", "MAX_COLUMNS"]

MISSING = "\u2013"
#: Widest table shown in one piece (HTML and Markdown): wider ones are split into parts that each
#: repeat the leading key columns, so a page never scrolls sideways. The CSV keeps every column. [-]
MAX_COLUMNS = 8


def format_value(value, digits: int = 4) -> str:
    """One cell as text: ``digits`` significant digits for floats. [-]"""
    if value is None:
        return MISSING
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if not math.isfinite(v):
            return MISSING
        if v == 0:
            return "0"
        text = f"{v:.{digits}g}"
        if "e" in text:  # 1.23e-05 -> 1.23e-5, easier to read
            mantissa, exponent = text.split("e")
            text = f"{mantissa}e{int(exponent)}"
        return text
    if isinstance(value, float) and math.isnan(value):
        return MISSING
    if isinstance(value, dict):  # a nested record (gains, contact): "key value; ..." not a Python repr
        return "; ".join(f"{k} {format_value(v, digits)}" for k, v in value.items()) or MISSING
    if isinstance(value, (list, tuple)):
        return ", ".join(format_value(v, digits) for v in value) or MISSING
    text = str(value)
    return text if text != "nan" else MISSING


def _cells(frame: pd.DataFrame, digits: int):
    for row in frame.itertuples(index=False, name=None):
        yield [format_value(v, digits) for v in row]


def frame_to_html(frame: pd.DataFrame, digits: int = 4) -> str:
    """A plain ``<table>`` (no pandas styling, no external CSS). [-]"""
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    numeric = [pd.api.types.is_numeric_dtype(frame[c]) and not pd.api.types.is_bool_dtype(frame[c])
               for c in frame.columns]
    body = []
    for cells in _cells(frame, digits):
        tds = "".join(f'<td class="num">{html.escape(t)}</td>' if num else f"<td>{html.escape(t)}</td>"
                      for t, num in zip(cells, numeric))
        body.append(f"<tr>{tds}</tr>")
    return f"<table>\n<thead><tr>{head}</tr></thead>\n<tbody>\n" + "\n".join(body) + "\n</tbody>\n</table>"


def _md_escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def frame_to_markdown(frame: pd.DataFrame, digits: int = 4) -> str:
    """A GitHub-flavoured Markdown table. [-]"""
    header = "| " + " | ".join(_md_escape(str(c)) for c in frame.columns) + " |"
    rule = "| " + " | ".join("---" for _ in frame.columns) + " |"
    rows = ["| " + " | ".join(_md_escape(t) for t in cells) + " |" for cells in _cells(frame, digits)]
    return "\n".join([header, rule, *rows])


def _key_columns(frame: pd.DataFrame) -> list:
    """Leading label columns (text or bool) that identify a row; at least the first column. [-]"""
    keys = []
    for c in frame.columns:
        if pd.api.types.is_numeric_dtype(frame[c]) and not pd.api.types.is_bool_dtype(frame[c]) and keys:
            break
        keys.append(c)
        if len(keys) >= 3:
            break
    return keys


def split_columns(frame: pd.DataFrame, max_columns: int = MAX_COLUMNS) -> list[pd.DataFrame]:
    """``frame`` cut into parts of at most ``max_columns`` columns, each repeating the key columns. [-]"""
    if frame.shape[1] <= max_columns:
        return [frame]
    keys = _key_columns(frame)
    rest = [c for c in frame.columns if c not in keys]
    width = max(1, max_columns - len(keys))
    return [frame[keys + rest[i:i + width]] for i in range(0, len(rest), width)]


def frame_to_csv(frame: pd.DataFrame) -> str:
    """CSV text, floats to 12 significant digits. [-]"""
    return frame.to_csv(index=False, float_format="%.12g", lineterminator="\n")
