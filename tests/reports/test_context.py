"""ReportContext: memoised and deferred entries, and a missing package as a visible skip."""

from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool

import pytest

from reports.content import SectionUnavailable
from reports.context import ReportContext


def test_memo_calls_the_factory_once():
    context, calls = ReportContext(), []
    assert context.memo("k", lambda: calls.append(1) or 42) == 42
    assert context.memo("k", lambda: calls.append(1) or 0) == 42
    assert calls == [1]


def test_deferred_entry_comes_from_the_future():
    context, future = ReportContext(), Future()
    future.set_result("from worker")
    context.defer("k", future)
    assert context.has("k")
    assert context.memo("k", lambda: "here") == "from worker"


def test_deferred_error_is_raised_not_hidden():
    context, future = ReportContext(), Future()
    future.set_exception(ValueError("bad input in the worker"))
    context.defer("k", future)
    with pytest.raises(ValueError, match="bad input in the worker"):
        context.memo("k", lambda: "here")


def test_broken_worker_falls_back_to_computing_here():
    context, future = ReportContext(), Future()
    future.set_exception(BrokenProcessPool("worker died"))
    context.defer("k", future)
    assert context.memo("k", lambda: "here") == "here"


def test_a_real_import_error_fails_the_section_loudly(monkeypatch):
    """A broken dependency is a bug, not an "unavailable" section (issue 8 §1)."""
    import reports.sections.forces as forces
    from reports.sections import build_section

    def broken(context):
        import no_such_package_xyz  # noqa: F401

    monkeypatch.setattr(forces, "build", broken)
    with pytest.raises(ImportError, match="no_such_package_xyz"):
        build_section("forces", ReportContext())


def test_no_report_module_loads_a_package_from_a_string():
    """Dependencies are imported by name, so a real ImportError fails the build (issue 8 §1)."""
    from pathlib import Path

    import reports

    folder = Path(reports.__file__).parent
    # sections/__init__.py loads the report's own section modules by name (its registry), nothing else
    offenders = [p.name for p in folder.rglob("*.py")
                 if "require(" in p.read_text()
                 or ("import_module(" in p.read_text() and p.relative_to(folder).as_posix() != "sections/__init__.py")]
    assert offenders == []


def test_unavailable_section_is_a_visible_note(monkeypatch):
    import reports.sections as sections
    from reports.sections import build_section

    def unavailable(context):
        raise SectionUnavailable("package x is not there yet")

    import reports.sections.forces as forces

    monkeypatch.setattr(forces, "build", unavailable)
    result = build_section("forces", ReportContext())
    assert not result.available and result.unavailable == "package x is not there yet"
    assert result.title == sections.section_title("forces")
