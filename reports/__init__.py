"""The comparison report: figures and tables of every thinwall model next to the thesis.

``thinwall report --out DIR`` fits the coefficients from the shipped
recordings, builds the stiffness maps, runs the peripheral simulations, the
SLE benchmark and the controller studies, and writes a self-contained HTML
page, a Markdown version, PNG figures, CSV tables and a JSON summary into a
new folder. Each section (:mod:`reports.sections`) is one function of the
shipped data, testable alone. Only this package imports matplotlib (Agg
backend); nothing imports this package.

>>> from reports import build_report, write_report          # doctest: +SKIP
>>> report = build_report(progress=True)                      # doctest: +SKIP
>>> write_report(report, "thinwall-report")                   # doctest: +SKIP
"""

from reports.build import (BuiltReport, build_report, report_files, report_from_sections, summary_of,
                           write_report)
from reports.content import ReportFigure, ReportTable, SectionResult, SectionUnavailable
from reports.context import ReportContext
from reports.sections import build_section, section_keys

__all__ = ["build_report", "report_from_sections", "write_report", "report_files", "summary_of", "BuiltReport", "build_section",
           "section_keys", "ReportContext", "ReportFigure", "ReportTable", "SectionResult",
           "SectionUnavailable"]
