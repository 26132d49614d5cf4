"""``thinwall report --part``: the report on a user's part (issue 10 §4)."""

from __future__ import annotations

import json
import shutil

import pytest

from thinwall.cli import main

pytestmark = pytest.mark.slow  # builds whole part reports (about 30 s each on this machine)


@pytest.fixture(scope="module")
def rib_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("rib") / "report"
    assert main(["report", "--part", "pocketed_rib", "--out", str(out), "--no-progress"]) == 0
    return out


def test_the_part_report_opens_with_its_answer(rib_report):
    md = (rib_report / "report.md").read_text()
    assert md.startswith("# thinwall report: pocketed rib")
    summary = md.split("## Summary", 1)[1].split("\n## ", 1)[0]
    assert "Recommended: **" in summary and "Best form-error model" in summary
    assert "SYNTHETIC" in summary   # a colleague must not take the example for a real wall


def test_the_part_report_has_every_section_with_its_figures(rib_report):
    doc = json.loads((rib_report / "summary.json").read_text())
    # pocketed_rib has no [pocket]: no pocket section
    assert list(doc["sections"]) == ["summary", "stiffness", "frf", "sle", "controllers", "stability", "simulation"]
    figures = sorted(p.name for p in (rib_report / "figures").iterdir())
    assert figures == ["part_controllers.png", "part_frf_fits.png", "part_sle_measured_vs_model.png",
                       "part_stability_lobes.png", "part_stiffness_map.png", "simulation_virtual_machining.png"]


def test_the_stability_section_answers_for_the_process_speed(rib_report):
    """Lobes with and without the support and the SLE lobes at the wall's weakest point (issue 12 §1-3)."""
    import pandas as pd

    doc = json.loads((rib_report / "summary.json").read_text())
    s = doc["sections"]["stability"]["numbers"]
    # pocketed_rib is clamped bottom and left: its weakest tapped point is the free right end
    assert s["point_mm"] == [-30.0, -6.0]
    # a spring and damper at the cutting point only stiffens it
    assert s["lowest_limit_mm"]["supported"] > s["lowest_limit_mm"]["unsupported"]
    assert s["contact_assumed"]   # the example part gives no contact stiffness: said, not hidden
    table = pd.read_csv(rib_report / "tables" / "part_stability_lobes.csv")
    assert s["rpm_process"] in set(table.rpm)
    row = table[table.rpm == s["rpm_process"]].iloc[0]
    assert row.depth_limit_supported_mm == pytest.approx(s["limit_at_process_rpm_mm"]["supported"])
    # the SLE is drawn only where the cut's depth is stable, and every window is within the tolerance
    stable = table.depth_limit_supported_mm > s["depth_mm"]
    assert table.sle_supported_mm[~stable].isna().all()
    for w in s["windows"]:
        inside = table[(table.rpm >= w["rpm_start"]) & (table.rpm <= w["rpm_stop"])]
        assert (inside.sle_supported_mm.abs() <= 0.05).all()
    md = (rib_report / "report.md").read_text()
    assert "ASSUMED: the part gives no support.contact_stiffness_N_per_mm" in md
    assert "Chatter: At the process's" in md.split("## Summary", 1)[1].split("\n## ", 1)[0]


def test_a_section_without_its_data_says_what_is_missing(tmp_path, capsys):
    from thinwall.parts import resolve_part

    source = resolve_part("pocketed_rib").file.parent
    folder = tmp_path / "part"
    shutil.copytree(source, folder)
    text = (folder / "part.toml").read_text()
    lines = [ln for ln in text.splitlines() if not ln.strip().startswith(("sle =", "frf ="))]
    (folder / "part.toml").write_text("\n".join(lines) + "\n")
    out = tmp_path / "report"
    assert main(["report", "--part", str(folder / "part.toml"), "--out", str(out), "--no-progress"]) == 0
    md = (out / "report.md").read_text()
    assert "lists no tap tests: add [measurements] frf" in md
    assert "lists no measured form errors: add [measurements] sle" in md
    # without tap tests the stability section takes the FE plate of the part's wall
    assert "## 5. Chatter stability" in md and "from fe FRFs" in md
