"""What a report section returns: figures, tables, notes and key numbers.

A section is a pure function of the shipped data (see :mod:`reports.sections`);
it returns a :class:`SectionResult` holding matplotlib figures (not yet
rendered), pandas tables, captions that name the data source, free-text notes
and a dict of key numbers for ``summary.json``. The writers
(:mod:`reports.html`, :mod:`reports.markdown`) only format these records.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import pandas as pd

from reports.citations import cite

__all__ = ["ReportFigure", "ReportTable", "SectionResult", "SectionUnavailable", "slug"]

_SLUG = re.compile(r"[^a-z0-9]+")


def slug(text: str) -> str:
    """File-name stem from a title: lowercase, ``_`` between words."""
    out = _SLUG.sub("_", text.lower()).strip("_")
    if not out:
        raise ValueError(f"cannot make a file name from {text!r}")
    return out


class SectionUnavailable(Exception):
    """A section (or part of one) needs a package or API that is not there yet.

    Raised by a section builder; the orchestrator turns it into a visible
    "not available: <reason>" note instead of crashing the report.
    """


@dataclass(frozen=True, slots=True, kw_only=True)
class ReportFigure:
    """One figure of a section.

    Parameters
    ----------
    name : str
        File stem of the PNG (``figures/<name>.png``), unique in the report. [-]
    figure : matplotlib.figure.Figure
        The figure (Agg canvas), rendered by the orchestrator. [-]
    caption : str
        What the figure shows, like the thesis figure it mirrors. [-]
    source : str
        Where the data come from ("Table 6.3 (thesis App. C.6), measured; models: ...").
        Printed after the caption. [-]
    """

    name: str
    figure: object
    caption: str
    source: str

    def __post_init__(self):
        if slug(self.name) != self.name:
            raise ValueError(f"ReportFigure.name must be a slug (a-z, 0-9, _), got {self.name!r}")
        if not self.source.strip():
            raise ValueError(f"ReportFigure {self.name}: source must name the data source")

    @property
    def full_caption(self) -> str:
        """Caption followed by the data source."""
        return cite(f"{self.caption.rstrip('.')}. Data: {self.source.rstrip('.')}.")


@dataclass(frozen=True, slots=True, kw_only=True)
class ReportTable:
    """One table of a section (also written as ``tables/<name>.csv``).

    Parameters
    ----------
    name : str
        File stem of the CSV, unique in the report. [-]
    frame : pandas.DataFrame
        The numbers; column names carry their unit (``max_abs_mm``, ``Fy_N``). [-]
    caption : str
        What the table lists. [-]
    source : str
        Where the numbers come from. [-]
    digits : int
        Significant digits shown in HTML/Markdown (the CSV keeps 12). [-]
    """

    name: str
    frame: pd.DataFrame
    caption: str
    source: str
    digits: int = 4

    def __post_init__(self):
        if slug(self.name) != self.name:
            raise ValueError(f"ReportTable.name must be a slug (a-z, 0-9, _), got {self.name!r}")
        if not self.source.strip():
            raise ValueError(f"ReportTable {self.name}: source must name the data source")

    @property
    def full_caption(self) -> str:
        return cite(f"{self.caption.rstrip('.')}. Data: {self.source.rstrip('.')}.")


@dataclass(frozen=True, slots=True, kw_only=True)
class SectionResult:
    """Everything one section contributes to the report.

    Parameters
    ----------
    key : str
        Short identifier ("coefficients", "forces", ...), the key in summary.json. [-]
    title : str
        Heading. [-]
    intro : str
        A paragraph saying what the section reproduces and how. [-]
    answer : str
        The section's answer in one or two sentences, computed from its own
        results; printed first, before the findings. [-]
    undecided : tuple of str
        What the section's data could not decide (one sentence each, with the
        reason); collected into the report's opening summary. [-]
    figures, tables : tuple
        :class:`ReportFigure` / :class:`ReportTable` in display order. [-]
    notes : tuple of str
        Findings, departures from the thesis, warnings (one paragraph each). [-]
    summary : dict
        Key numbers (JSON-serialisable after :func:`thinwall_base.jsonable.to_jsonable`). [-]
    unavailable : str or None
        Why the section could not be built (None = it was built). [-]
    """

    key: str
    title: str
    intro: str = ""
    answer: str = ""
    undecided: tuple = ()
    figures: tuple = ()
    tables: tuple = ()
    notes: tuple = ()
    summary: dict = field(default_factory=dict)
    unavailable: str | None = None

    @property
    def available(self) -> bool:
        return self.unavailable is None
