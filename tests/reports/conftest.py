"""Shared fixtures: one report context, each section built once, the full report built once.

Building the report runs the fits, the FE maps, the SLE benchmark and the
controller studies, so everything expensive is built at most once per test
session: the section results share one :class:`reports.ReportContext` (which
memoises the maps and studies; the controller studies run in a worker
process meanwhile, as ``thinwall report`` does), and the full report is
rendered from those results.
"""

from __future__ import annotations

import pytest

from reports import ReportContext, build_section, section_keys, write_report
from reports.build import report_from_sections, start_prefetch

#: The fixtures that build every section (about a minute): a test that uses one is slow, so the default
#: run stays short and `.ci/run` builds the whole report once in its `-m slow` run.
WHOLE_REPORT_FIXTURES = {"report_context", "section_results", "built_report", "report_dir"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if WHOLE_REPORT_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session")
def report_context():
    context = ReportContext()
    # the controller studies run in a worker process while the other sections build
    executor = start_prefetch(section_keys(), context)
    yield context
    if executor is not None:
        executor.shutdown(wait=True, cancel_futures=True)


@pytest.fixture(scope="session")
def section_results(report_context):
    """{key: SectionResult}, figures intact (the report build drops them after rendering)."""
    return {key: build_section(key, report_context) for key in section_keys()}


@pytest.fixture(scope="session")
def built_report(section_results):
    """The full report from the sections above (rendered once, not rebuilt)."""
    return report_from_sections(section_results[key] for key in section_keys())


@pytest.fixture(scope="session")
def report_dir(built_report, tmp_path_factory):
    return write_report(built_report, tmp_path_factory.mktemp("report") / "out")
