"""The report as a document for colleagues: opening summary, section answers, citations, figures, tables.

Fast tests use hand-made section results and small frames; the tests on the built report
(``built_report``, ``report_dir``) are slow and share the one build of tests/reports/conftest.py.
"""

from __future__ import annotations

import re
import struct

import numpy as np
import pandas as pd
import pytest

from reports.content import SectionResult
from reports.digest import digest_lines, part_name


def _section(key, **kw):
    return SectionResult(key=key, title=key, **kw)


def test_digest_is_built_from_the_sections_answers_and_undecided_questions():
    sections = [_section("peripheral", answer="push 400 N"), _section("benchmark", answer="npm best"),
                _section("controllers", unavailable="no controllers package"),
                _section("stiffness", undecided=("the stiffness below the line",)),
                _section("notes", undecided=("which rectangle",))]
    lines = digest_lines(sections)
    assert lines[0][0] == "Part" and part_name() in lines[0][1]
    by_label = dict(lines)
    assert by_label["Support force (peripheral cut)"] == "push 400 N"
    assert by_label["Best model out of sample"] == "npm best"
    assert "not available (no controllers package)" in by_label["Controller (face cut)"]
    assert [t for label, t in lines if label == "Not decided"] == ["the stiffness below the line", "which rectangle"]
    assert "Stability" not in by_label  # a section not built is not claimed


def test_digest_says_when_nothing_was_left_undecided():
    lines = digest_lines([_section("forces", answer="x")])
    assert lines[-1] == ("Not decided", "nothing flagged by the sections built")


def test_cite_replaces_the_seed_file_name_by_author_and_title():
    from calibration_data._catalog import THESIS
    from reports.citations import THESIS_REFERENCE, cite

    text = cite(f"coefficients of {THESIS}; truth Table 3.3")
    assert "seed" not in text and "000_9cbf" not in text
    assert THESIS_REFERENCE in text and "Fomo Kengne" in text
    assert cite("no citation here") == "no citation here"


def test_wide_tables_split_into_parts_repeating_the_key_columns():
    from reports.tables import split_columns

    frame = pd.DataFrame({"model": ["a", "b"], "path": ["r", "c"], **{f"v{i}_mm": [1.0 * i, 2.0] for i in range(11)}})
    parts = split_columns(frame, max_columns=6)
    assert all(p.shape[1] <= 6 for p in parts)
    assert all(list(p.columns[:2]) == ["model", "path"] for p in parts)
    covered = [c for p in parts for c in p.columns[2:]]
    assert covered == [c for c in frame.columns if c not in ("model", "path")]  # every column once, in order
    narrow = frame.iloc[:, :5]
    assert len(split_columns(narrow, 6)) == 1 and split_columns(narrow, 6)[0] is narrow


def test_shared_log_levels_cover_every_map():
    from reports.sections.stiffness import _shared_log_levels

    a = np.array([[1e3, 2e3], [np.inf, 5e4]])
    b = np.array([[3e2, np.nan], [1e6, 7e5]])
    levels = _shared_log_levels([a, b])
    assert levels[0] <= np.log10(3e2) and levels[-1] >= np.log10(1e6)
    assert np.all(np.diff(levels) > 0)


def test_fig_4_20_legend_lists_only_controllers_with_a_curve():
    """A controller whose step times are all missing (the planner) is not in the legend, and the caption
    helper names it instead."""
    from reports.sections.controllers import _fig_4_20, _untimed_controllers

    rows = []
    for m in (0.5, 1.0, 2.0):
        for c, rise in (("fmm", 0.1 / m), ("tcm", 0.06), ("planner", np.nan)):
            rows.append({"stiffness_multiple": m, "controller": c, "rise_time_s": rise,
                         "settling_time_s": rise if np.isfinite(rise) else np.nan,
                         "thesis_rise_time_s": 0.06 if m == 1.0 else np.nan,
                         "thesis_settling_time_s": 0.1 if m == 1.0 else np.nan})
    table = type("T", (), {"frame": pd.DataFrame(rows)})()
    fig = _fig_4_20(table)
    labels = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
    assert "planner" not in labels and {"fmm", "tcm"} <= set(labels)
    for line in fig.axes[1].get_lines():
        if line.get_label() in labels:
            assert np.isfinite(np.asarray(line.get_ydata(), dtype=float)).any()
    assert _untimed_controllers(table) == ["planner"]


def test_progress_in_a_log_is_one_line_per_section(capsys):
    """stderr is captured (not a terminal): no bar, one line per finished section."""
    from reports import build_report

    build_report(["forces"], progress=True, parallel=False)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and re.fullmatch(r"thinwall report: \[1/1\] forces ok \(\d+\.\d s\)", lines[0])
    assert "\r" not in err  # no bar redraws


def test_progress_on_a_terminal_is_a_bar(monkeypatch, capsys):
    import sys

    from reports import build

    monkeypatch.setattr(build, "_is_terminal", lambda stream: True)
    build.build_report(["forces"], progress=True, parallel=False)
    err = capsys.readouterr().err
    assert "thinwall report" in err and "section" in err and "[1/1]" not in err
    assert sys.stderr is not None


# --- the built report (slow) ---------------------------------------------------------------------------


def _png_size(png: bytes) -> tuple[int, int]:
    return struct.unpack(">II", png[16:24])


def test_summary_opens_both_documents_with_computed_answers(report_dir, built_report):
    md = (report_dir / "report.md").read_text(encoding="utf-8")
    html = (report_dir / "index.html").read_text(encoding="utf-8")
    assert md.index("## Summary") < md.index("## Contents") < md.index("## 1.")
    assert html.index('id="summary"') < html.index("<nav>")
    sections = {s.key: s for s in built_report.sections}
    for key in ("peripheral", "benchmark", "controllers", "stability"):
        assert sections[key].answer and sections[key].answer in md
    numbers = sections["benchmark"].summary
    assert f"{numbers['best_out_of_sample_rms_mm']:.4f} mm" in md and numbers["best_out_of_sample_rms"] in md
    assert f"{sections['peripheral'].summary['null_mean_support_force_N']:.0f} N" in sections["peripheral"].answer
    assert "Not decided" in md


def test_each_section_leads_with_its_answer(report_dir, built_report):
    md = (report_dir / "report.md").read_text(encoding="utf-8")
    for s in built_report.sections:
        if s.answer and s.notes:
            body = md[md.index(f"## {s.title}"):]
            assert body.index("**Answer.**") < body.index("### Findings and notes")


def test_no_seed_file_name_in_user_facing_text(report_dir):
    md = (report_dir / "report.md").read_text(encoding="utf-8")
    html = re.sub(r'src="data:image/png;base64,[^"]+"', "", (report_dir / "index.html").read_text(encoding="utf-8"))
    for text in (md, html):
        assert not re.search(r"seed text|000_9cbf", text, re.IGNORECASE)
    assert "Fomo Kengne" in md


def test_figures_are_150_dpi(built_report):
    from reports.figures import DPI

    assert DPI == 150
    for name, png in built_report.images.items():
        width, _ = _png_size(png)
        assert width >= 5 * DPI, name  # every report figure is at least 5 inches wide


def test_stability_section_answers_table_5_1(built_report):
    s = {x.key: x for x in built_report.sections}["stability"]
    t51 = {r["case"]: r for r in s.summary["table_5_1"]}
    # the report builds its inputs through the library as `thinwall lobes` does, with converged sdm
    # settings (issue 18 item 3). Reference: 120 steps and 400 depths, benchmarks/stability_convergence.py,
    # 8.97 / 50.8 mm (the 20-step report said 9.8 / 66.7 mm, +36 % supported); tolerance 2 %, the
    # convergence target of issue 18
    assert t51["unsupported"]["depth_limit_mm"] == pytest.approx(8.97, rel=0.02)
    assert t51["supported"]["depth_limit_mm"] == pytest.approx(50.8, rel=0.02)
    assert s.summary["verdict_table_5_1"] == "yes"
    assert s.summary["lowest_limit_supported_mm"] > s.summary["lowest_limit_unsupported_mm"]
