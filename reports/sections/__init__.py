"""The report's sections, in display order: one builder function per section.

Each builder takes a :class:`reports.context.ReportContext` and returns a
:class:`reports.content.SectionResult`; it uses only the public APIs of the
packages it reports on. A builder raises
:class:`reports.content.SectionUnavailable` when the data it needs is not
there; :func:`build_section` turns that into a visible "not available" note.
A missing or broken package is an ImportError and fails the build: the
sections import their dependencies normally.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from reports.content import SectionResult, SectionUnavailable
from thinwall_base.errors import UnknownModelError

__all__ = ["SECTIONS", "section_keys", "section_title", "build_section"]


@dataclass(frozen=True, slots=True)
class _Section:
    key: str
    title: str
    module: str
    function: str = "build"


#: key -> where its builder lives, in display order.
SECTIONS = (
    _Section("coefficients", "1. Cutting-force coefficients from the dynamometer recordings",
             "reports.sections.coefficients"),
    _Section("forces", "2. Cutting-force histories", "reports.sections.forces"),
    _Section("stiffness", "3. Stiffness of the wall", "reports.sections.stiffness"),
    _Section("peripheral", "4. Peripheral milling with a support force", "reports.sections.peripheral"),
    _Section("benchmark", "5. SLE models against the measured form errors", "reports.sections.benchmark"),
    _Section("controllers", "6. Support-robot controllers in face milling", "reports.sections.controllers"),
    _Section("stability", "7. Chatter stability of the wall, with and without the support",
             "reports.sections.stability"),
    _Section("pocket", "8. Pocket milling of the eight-pocket L-profile (Table 5.1, paper D.1)",
             "reports.sections.pocket"),
    _Section("simulation", "9. Virtual machining: a time-domain simulation of the supported pass",
             "reports.sections.simulation"),
    _Section("notes", "10. Where the thesis contradicts itself; method and data", "reports.sections.notes"),
)


def section_keys() -> list[str]:
    """Keys of every section, in display order."""
    return [s.key for s in SECTIONS]


def _lookup(key: str) -> _Section:
    for section in SECTIONS:
        if section.key == key:
            return section
    raise UnknownModelError(f"unknown report section {key!r}; known sections: {', '.join(section_keys())}")


def build_section(key: str, context) -> SectionResult:
    """Build one section; :class:`SectionUnavailable` gives a result with ``unavailable`` set."""
    section = _lookup(key)
    try:
        import matplotlib

        from reports.figures import REPORT_RC

        module = importlib.import_module(section.module)
        builder = getattr(module, section.function)
        with matplotlib.rc_context(REPORT_RC):
            result = builder(context)
    except SectionUnavailable as exc:
        return SectionResult(key=section.key, title=section.title, unavailable=str(exc))
    if result.key != section.key:
        raise RuntimeError(f"section builder {section.module} returned key {result.key!r}, "
                           f"expected {section.key!r}")
    return result


def section_title(key: str) -> str:
    """Heading of section ``key``."""
    return _lookup(key).title
