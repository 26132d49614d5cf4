"""Section 6 (controllers) built on the shipped data: the thesis's tables side by side with ours, figures."""

import numpy as np
import pytest

from report_checks import assert_section_well_formed, data_axes, data_lines


def test_section_is_built_and_labelled(section_results):
    assert_section_well_formed(section_results["controllers"])


def _table(section, name):
    return next(t for t in section.tables if t.name == name).frame


def test_table_4_3_side_by_side_matches_the_shipped_thesis_table(section_results):
    import calibration_data

    frame = _table(section_results["controllers"], "table_4_3_side_by_side")
    thesis, _ = calibration_data.load_table("face_sle_cases")
    assert list(frame["case"]) == list(thesis["case"])
    np.testing.assert_array_equal(frame["unsupported_thesis_mm"], thesis["unsupported_mm"])
    np.testing.assert_array_equal(frame["fmm_thesis_mm"], thesis["fmm_mm"])
    np.testing.assert_array_equal(frame["tcm_improvement_thesis_pct"], thesis["tcm_improvement_pct"])
    study = _table(section_results["controllers"], "controller_study_cases")
    ours = study[(study.case == 1) & (study.controller == "tcm")]["mean_sle_mm"].iloc[0]
    assert frame.set_index("case").loc[1, "tcm_ours_mm"] == ours


def test_table_4_4_and_4_5_side_by_side(section_results):
    import calibration_data

    section = section_results["controllers"]
    t44 = _table(section, "table_4_4_side_by_side").set_index("path")
    thesis, _ = calibration_data.load_table("paths_force_limits")
    thesis = thesis.set_index("path")
    for path in ("rectangle", "circle"):
        assert t44.loc[path, "tcm_safe_improvement_thesis_pct"] == thesis.loc[path, "improvement_tcm_safe_pct"]
        assert t44.loc[path, "stiffness_thesis_N_per_mm"] == thesis.loc[path, "stiffness_N_per_mm"]
    t45 = _table(section, "table_4_5_side_by_side")
    immersion, _ = calibration_data.load_table("radial_immersion")
    assert list(t45["radial_immersion_pct"]) == list(immersion["immersion_pct"])
    assert list(t45["fmm_successful_thesis"]) == list(immersion["fmm_successful"])


def test_controller_figures(section_results):
    section = section_results["controllers"]
    figs = {f.name: f for f in section.figures}
    for name in ("fig_4_13_position_errors", "fig_4_15_4_17_case1", "fig_4_18_case2", "fig_4_20_step_times",
                 "fig_4_21_first_5mm", "fig_6_4_6_5_path_support_force", "fig_4_23_immersion_force"):
        assert name in figs
    assert "RECONSTRUCTED" in figs["fig_4_13_position_errors"].source
    assert len(data_lines(data_axes(figs["fig_4_13_position_errors"])[0])) == 3
    from reports.sections.controller_runs import CASE_CONTROLLERS

    for name in ("fig_4_15_4_17_case1", "fig_4_18_case2"):
        axes = data_axes(figs[name])
        assert [ax.get_ylabel() for ax in axes] == ["SLE [mm]", "robot push dz [mm]", "support force F_s [N]"]
        for ax in axes:
            assert len(data_lines(ax)) == len(CASE_CONTROLLERS)
    rise, settle = data_axes(figs["fig_4_20_step_times"])
    assert rise.get_ylabel().endswith("[s]") and settle.get_ylabel().endswith("[s]")


@pytest.mark.parametrize("path", ["rectangle", "circle"])
def test_safe_runs_respect_the_force_limit_in_the_figure(section_results, path):
    fig = next(f for f in section_results["controllers"].figures if f.name == "fig_6_4_6_5_path_support_force")
    ax = next(a for a in data_axes(fig) if a.get_title().startswith(path))
    for line in ax.get_lines():
        if line.get_label().endswith("_safe"):
            assert np.nanmax(line.get_ydata()) <= 350.0 + 1e-6
