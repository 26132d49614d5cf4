"""The report folder: new_output_dir behaviour, files, self-contained HTML, summary."""

import base64
import json
import re

import pytest

from reports import build_report, report_files, section_keys, write_report
from thinwall_base.errors import OutputExistsError, UnknownModelError


def _small_report():
    """A one-section report: quick, enough for the folder mechanics."""
    return build_report(["forces"])


@pytest.fixture(scope="module")
def small_report():
    return _small_report()


def test_unknown_section_lists_the_known_ones():
    with pytest.raises(UnknownModelError, match="known sections: coefficients, forces"):
        build_report(["nope"])


def test_write_refuses_existing_folder(small_report, tmp_path):
    out = tmp_path / "rep"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    with pytest.raises(OutputExistsError, match="exists; pass --force"):
        write_report(small_report, out)
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_force_replaces_existing_folder(small_report, tmp_path):
    out = tmp_path / "rep"
    out.mkdir()
    (out / "stale.txt").write_text("old")
    write_report(small_report, out, force=True)
    assert not (out / "stale.txt").exists() and (out / "index.html").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # no temporary folders left


def test_missing_parent_is_an_error(small_report, tmp_path):
    with pytest.raises(OutputExistsError, match="does not exist"):
        write_report(small_report, tmp_path / "no" / "rep")


def test_error_while_writing_leaves_nothing(small_report, tmp_path, monkeypatch):
    import thinwall_base.outputs

    calls = {"n": 0}
    real = thinwall_base.outputs.atomic_write_bytes

    def failing(path, data, **kw):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError("disk full")
        return real(path, data, **kw)

    monkeypatch.setattr(thinwall_base.outputs, "atomic_write_bytes", failing)
    with pytest.raises(OSError, match="disk full"):
        write_report(small_report, tmp_path / "rep")
    assert list(tmp_path.iterdir()) == []


def test_error_with_force_keeps_the_old_folder(small_report, tmp_path, monkeypatch):
    import thinwall_base.outputs

    out = tmp_path / "rep"
    out.mkdir()
    (out / "old.txt").write_text("old")

    def failing(path, data, **kw):
        raise OSError("disk full")

    monkeypatch.setattr(thinwall_base.outputs, "atomic_write_bytes", failing)
    with pytest.raises(OSError):
        write_report(small_report, out, force=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    assert (out / "old.txt").read_text() == "old"


def test_files_of_a_report(small_report):
    files = report_files(small_report)
    names = set(files)
    assert {"index.html", "report.md", "summary.json"} <= names
    figures = [f.name for s in small_report.sections for f in s.figures]
    assert {f"figures/{n}.png" for n in figures} == {n for n in names if n.startswith("figures/")}
    tables = [t.name for s in small_report.sections for t in s.tables]
    assert {f"tables/{n}.csv" for n in tables} == {n for n in names if n.startswith("tables/")}
    for n in figures:
        assert files[f"figures/{n}.png"][:8] == b"\x89PNG\r\n\x1a\n"


# --- the full report (built once per session, tests/reports/conftest.py) ---------------------

def test_full_report_has_every_section_available(built_report):
    assert [s.key for s in built_report.sections] == section_keys()
    missing = {s.key: s.unavailable for s in built_report.sections if not s.available}
    assert not missing, f"sections not available: {missing}"


def test_readme_report_transcript_is_what_the_command_prints_for_the_built_report(built_report):
    """README "What the main job prints" (tests/cli/readme_transcripts.py): the lines ``thinwall report``
    prints, for the report built once for these tests (build times are ``…`` in the README)."""
    from readme_transcripts import README, readme_examples, transcript_mismatch
    from thinwall.cli.report import summary_lines

    (example,) = [e for e in readme_examples(README.read_text(encoding="utf-8")) if e[1][0] == "report"]
    _, argv, expected = example
    assert argv == ["report", "--out", "thinwall-report", "--force"]
    assert transcript_mismatch(expected, summary_lines(built_report, "thinwall-report")) is None


def test_html_is_self_contained(report_dir):
    html = (report_dir / "index.html").read_text(encoding="utf-8")
    # no external resources of any kind: no http(s) URLs, no linked CSS or scripts
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html)
    assert "<script" not in html and "<link" not in html
    images = re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert len(images) == len(list((report_dir / "figures").glob("*.png"))) > 0
    for data in images:
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"
    # every local link points at a file of the folder
    for target in re.findall(r'href="((?:figures|tables)/[^"]+)"', html):
        assert (report_dir / target).is_file(), target


def test_markdown_links_resolve(report_dir):
    md = (report_dir / "report.md").read_text(encoding="utf-8")
    targets = re.findall(r"\]\(((?:figures|tables)/[^)]+)\)", md)
    assert targets
    for target in targets:
        assert (report_dir / target).is_file(), target
    assert md.count("![") == len(list((report_dir / "figures").glob("*.png")))


def test_summary_json(report_dir, built_report):
    summary = json.loads((report_dir / "summary.json").read_text())
    assert list(summary["sections"]) == section_keys()
    assert summary["report"]["build_time_s"] > 0
    for key, entry in summary["sections"].items():
        assert entry["available"], key
        assert entry["numbers"], key


def test_every_caption_names_a_source(built_report):
    for section in built_report.sections:
        for fig in section.figures:
            assert "Data: " in fig.full_caption and len(fig.source) > 10, fig.name


def test_unavailable_section_is_shown_in_html_and_markdown():
    from reports.build import report_from_sections
    from reports.content import SectionResult
    from reports.html import render_html
    from reports.markdown import render_markdown

    report = report_from_sections([SectionResult(key="forces", title="2. Forces", unavailable="no force model")])
    assert '<p class="unavailable">not available: no force model</p>' in render_html(report)
    assert "> **not available:** no force model" in render_markdown(report)
