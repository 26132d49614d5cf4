"""Sections 4, 5 and 7 built on the shipped data: peripheral simulations, SLE benchmark, notes.

Assertions are on returned data and artists. The physics numbers are the
SLE package's (tested there); here we check the report shows them
faithfully: every model, every support force, the thesis values next to
ours with their sources.
"""

import numpy as np
import pytest

from report_checks import assert_section_well_formed, data_axes, data_lines


@pytest.mark.parametrize("key", ["peripheral", "benchmark", "notes"])
def test_section_is_built_and_labelled(section_results, key):
    assert_section_well_formed(section_results[key])


def test_peripheral_sweeps_have_one_line_per_force(section_results):
    from reports.sections.peripheral import FIG_4_4_FORCES_N, FIG_4_5_FORCES_N

    section = section_results["peripheral"]
    figs = {f.name: f for f in section.figures}
    for name, forces in (("fig_4_4_support_sweep_0_280", FIG_4_4_FORCES_N),
                         ("fig_4_5_support_sweep_0_600", FIG_4_5_FORCES_N)):
        axes = data_axes(figs[name])
        assert [ax.get_ylabel() for ax in axes] == ["robot push F_s/k [mm]", "peak cutting force, Y [N]", "SLE [mm]"]
        for ax in axes:
            assert len(data_lines(ax)) == len(forces)
        # one legend for the three panels, above them (figure legend: it covers no curve)
        (legend,) = figs[name].figure.legends
        assert [t.get_text() for t in legend.get_texts()][0] == "0 N (unsupported)"


def test_peripheral_comparison_uses_reported_values(section_results):
    from reports.sections.peripheral import CONFIGURATIONS
    from reports.thesis import reported_value

    section = section_results["peripheral"]
    compare = next(t for t in section.tables if t.name == "peripheral_comparison").frame.set_index("quantity")
    assert set(CONFIGURATIONS) <= set(compare.columns)
    assert compare.loc["SLE at X = -125 mm, unsupported (Fig 4.3)", "thesis"] == \
        reported_value("peripheral_sle_unsupported_min")
    assert compare.loc["support force nulling the mean SLE", "thesis"] == \
        reported_value("peripheral_support_force_null_sle")
    # the summary and the figures quote the default configuration's numbers
    assert compare.loc["support force nulling the mean SLE", "default"] == section.summary["null_mean_support_force_N"]


def test_peripheral_profile_respects_the_force_limit(section_results):
    frame = next(t for t in section_results["peripheral"].tables if t.name == "peripheral_support_profile").frame
    assert np.all(frame["support_force_limited_N"] <= 350.0 + 1e-9)
    assert np.all(frame["support_force_limited_N"] <= frame["support_force_N"] + 1e-6)


def test_benchmark_figure_per_model_with_thesis_names(section_results):
    import sle_models

    section = section_results["benchmark"]
    names = [f.name for f in section.figures]
    for name in ("fig_5_8_epm_vs_measured", "fig_5_13_npm_vs_measured", "fig_5_15_npm_m_vs_measured",
                 "fig_5_9_5_14_5_16_max_discrepancy", "fig_5_12_npm_stiffness"):
        assert name in names
    model_figs = [f for f in section.figures if f.name.endswith("_vs_measured")]
    assert len(model_figs) == len(sle_models.available_sle_models())
    for fig in model_figs:
        assert "Table 6.3" in fig.source and "measured" in fig.source
        ax = data_axes(fig)[0]
        identified = "leave-one-out" in ax.get_title()
        # per support force: measured + prediction (+ leave-one-out prediction)
        assert len(data_lines(ax)) == 5 * (3 if identified else 2)


def test_benchmark_bars_one_per_model_and_force(section_results):
    import sle_models

    section = section_results["benchmark"]
    bars = next(f for f in section.figures if f.name == "fig_5_9_5_14_5_16_max_discrepancy")
    axes = data_axes(bars)
    assert [ax.get_title().split(":")[0] for ax in axes] == ["in-sample", "leave-one-out"]
    for ax in axes:
        assert len(ax.patches) == 5 * len(sle_models.available_sle_models())


def test_benchmark_tables_cover_every_model_and_validation(section_results):
    import sle_models

    section = section_results["benchmark"]
    scores = next(t for t in section.tables if t.name == "benchmark_scores").frame
    assert len(scores) == len(sle_models.available_sle_models()) * 2 * 5
    assert set(scores["validation"]) == {"in-sample", "leave-one-out"}
    d2 = next(t for t in section.tables if t.name == "benchmark_vs_d2_table_2").frame
    assert len(d2) == 9 and set(d2["model"]) == {"static", "frequency", "hybrid"}
    best = section.summary["best_out_of_sample_rms"]
    assert best in sle_models.available_sle_models()
    assert any(f"Best model out of sample: {best}" in n for n in section.notes)


def test_notes_section_states_every_named_contradiction(section_results):
    section = section_results["notes"]
    topics = " ".join(section.tables[0].frame["topic"])
    for word in ("Eq 3.7", "Table 6.5", "69 %", "rectangle", "447 N"):
        assert word in topics
    reduction = section.summary["table_6_3_reduction_0_to_280N_pct"]
    assert 89.5 < reduction < 90.5  # the 89.9 % of Table 6.3's column means (printed in reported_values)
    shipped = next(t for t in section.tables if t.name == "shipped_data").frame
    import calibration_data

    assert sorted(shipped["name"]) == sorted(calibration_data.list_tables())
