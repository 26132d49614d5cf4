"""Part-report rendering (issue 20 §3): bold markup, nested records, the data sentence."""

from reports.html import _data_sentence, inline
from reports.tables import format_value


def test_markdown_bold_is_rendered_and_the_rest_escaped():
    assert inline("Recommended: **tcm** (path straight) & <x>") == \
        "Recommended: <b>tcm</b> (path straight) &amp; &lt;x&gt;"
    assert inline("no bold here") == "no bold here"


def test_a_nested_record_is_a_readable_cell_not_a_python_dict():
    cell = format_value({"kp": 9.86e-05, "ki": 0.0197, "input_unit": "N"})
    assert cell == "kp 9.86e-5; ki 0.0197; input_unit N" and "{" not in cell
    assert format_value([1.0, 2.5]) == "1, 2.5"


def test_a_part_report_names_the_part_files_data_not_the_shipped_tables():
    assert "calibration_data" not in _data_sentence({"data": "the part file p.toml and the files it names"})
    assert "calibration_data" in _data_sentence({})
