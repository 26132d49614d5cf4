"""Sections 1-3 built on the shipped data: coefficients, forces, stiffness.

Assertions are on the returned data and artists (labels with units, line
counts, captions naming sources), never on pixels. Numbers are checked for
consistency with the packages that produced them, not re-derived here.
"""

import numpy as np
import pytest

from report_checks import assert_section_well_formed, data_axes, data_lines


@pytest.mark.parametrize("key", ["coefficients", "forces", "stiffness"])
def test_section_is_built_and_labelled(section_results, key):
    assert_section_well_formed(section_results[key])


def test_coefficients_fig_3_3_one_panel_per_speed(section_results):
    section = section_results["coefficients"]
    fig = section.figures[0]
    assert fig.name == "fig_3_3_coefficient_fits"
    assert "SYNTHETIC" in fig.source and "Table 3.3" in fig.source
    speeds = sorted(section.tables[0].frame["rpm"].unique())
    axes = data_axes(fig)
    assert len(axes) == len(speeds) == 4
    for ax, rpm in zip(axes, speeds):
        assert f"{rpm:g} rpm" in ax.get_title()
        # 3 axes x (measured means + fitted line)
        assert len(data_lines(ax)) == 6
        assert "feed" in ax.get_xlabel() and "[mm]" in ax.get_xlabel()


def test_coefficients_table_compares_with_table_3_3(section_results):
    frame = section_results["coefficients"].tables[0].frame
    assert len(frame) == 4 * 6
    np.testing.assert_allclose(frame["error"], frame["fitted"] - frame["table_3_3"])
    assert set(frame["coefficient"]) == {"Ktc", "Krc", "Kac", "Kte", "Kre", "Kae"}
    notes = " ".join(section_results["coefficients"].notes)
    assert "SYNTHETIC" in notes and "warnings" in notes.lower()


def test_forces_figures_like_3_7_3_9_3_11(section_results):
    section = section_results["forces"]
    names = [f.name for f in section.figures]
    assert names == ["fig_3_7_peripheral_forces", "fig_3_9_face_forces_helix_plus35",
                     "fig_3_11_face_forces_helix_minus35"]
    counts = [len(data_lines(data_axes(f)[0])) for f in section.figures]
    assert counts == [2, 3, 3]  # Fx, Fy (peripheral, Fz = 0 with Kac = 0); Fx, Fy, Fz (face)
    for fig in section.figures:
        assert "scenario_" in fig.source and "Table" in fig.source
        assert data_axes(fig)[0].get_ylabel() == "force on the tool [N]"


def test_forces_comparison_names_thesis_sources(section_results):
    section = section_results["forces"]
    compare = next(t for t in section.tables if t.name == "force_comparison").frame
    row = compare[compare["quantity"].str.contains("c = 0.1 mm/tooth") & (compare["thesis"] == 430.0)]
    assert len(row) == 1 and "D.2" in row["source"].iloc[0]
    assert section.summary["face_mean_Fz_helix_minus35_N"] > 0 > section.summary["face_mean_Fz_helix_plus35_N"]


def test_stiffness_maps_overlay_measured_points(section_results):
    import stiffness

    section = section_results["stiffness"]
    maps_fig = next(f for f in section.figures if f.name == "stiffness_maps")
    axes = data_axes(maps_fig)
    assert [ax.get_title() for ax in axes] == stiffness.available_maps()
    for ax in axes:
        points = [line for line in ax.get_lines() if line.get_label() == "measured points"]
        assert len(points) == 1 and len(points[0].get_xdata()) == 5
        assert ax.collections, "no contour drawn"


def test_stiffness_profile_and_path_table(section_results):
    import stiffness

    section = section_results["stiffness"]
    profile = next(f for f in section.figures if f.name == "fig_4_1_stiffness_along_x")
    ax = data_axes(profile)[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == stiffness.available_maps() + ["measured points"]
    paths = next(t for t in section.tables if t.name == "path_mean_stiffness").frame
    assert len(paths) == 2 * len(stiffness.available_maps())
    table_4_4 = paths.groupby("path")["table_4_4_N_per_mm"].first().to_dict()
    assert table_4_4 == {"circle": 5.82e4, "rectangle": 3.99e3}
