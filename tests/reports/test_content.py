"""Records and formatting of the report (no physics)."""

import numpy as np
import pandas as pd
import pytest

from reports.content import ReportFigure, ReportTable, SectionResult, slug
from reports.tables import format_value, frame_to_csv, frame_to_html, frame_to_markdown


def test_slug_makes_file_stems():
    assert slug("Fig 3.3: coefficient fits!") == "fig_3_3_coefficient_fits"
    with pytest.raises(ValueError, match="file name"):
        slug("!!!")


def test_figure_requires_slug_name_and_source():
    with pytest.raises(ValueError, match="slug"):
        ReportFigure(name="Fig 1", figure=None, caption="c", source="s")
    with pytest.raises(ValueError, match="source"):
        ReportFigure(name="fig_1", figure=None, caption="c", source="  ")
    fig = ReportFigure(name="fig_1", figure=None, caption="A plot.", source="Table 6.3")
    assert fig.full_caption == "A plot. Data: Table 6.3."


def test_table_requires_source():
    with pytest.raises(ValueError, match="source"):
        ReportTable(name="t", frame=pd.DataFrame(), caption="c", source="")


def test_section_available_flag():
    assert SectionResult(key="k", title="t").available
    assert not SectionResult(key="k", title="t", unavailable="no package").available


@pytest.mark.parametrize("value, text", [
    (None, "\u2013"), (float("nan"), "\u2013"), (float("inf"), "\u2013"), (True, "yes"),
    (np.bool_(False), "no"), (3, "3"), (np.int64(7), "7"), (0.0, "0"), (-0.0, "0"),
    (1234.5678, "1235"), (1.5e-5, "1.5e-5"), (-6.39e-05, "-6.39e-5"), ("text", "text"),
])
def test_format_value(value, text):
    assert format_value(value, 4) == text


def test_markdown_and_html_escape_cells():
    frame = pd.DataFrame({"name": ["a|b", "<x>"], "value_mm": [1.0, np.nan]})
    md = frame_to_markdown(frame)
    assert "a\\|b" in md and md.splitlines()[1] == "| --- | --- |"
    html = frame_to_html(frame)
    assert "&lt;x&gt;" in html and '<td class="num">1</td>' in html


def test_csv_keeps_twelve_digits():
    text = frame_to_csv(pd.DataFrame({"k_N_per_mm": [4285.485714285713]}))
    assert text.splitlines() == ["k_N_per_mm", "4285.48571429"]
