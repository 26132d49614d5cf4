"""Reproduction of the thesis's controller results (Tables 4.3-4.5, Fig 4.20, §4.2.2).

Thesis values are hard-coded here (with their source) rather than read back
through the code under test; every tolerance says why it is what it is.
"""

import math

import numpy as np
import pytest

from controllers.contact import critical_radial_immersion_pct, engagement_geometry
from controllers.loop import ControllerConfig, simulate_pass
from controllers.process import face_process
from controllers.studies import (case_study, path_study, peripheral_study, planner_gain_over_tcm,
                                 simulated_immersion_threshold_pct, stiffness_study)
from stiffness import build_map
from stiffness.paths import straight_path

# Table 4.3 (mm): unsupported, FMM, TCM per case
TABLE_4_3 = {0: (1.41e-2, -5.36e-4, -4.88e-4), 1: (1.29e-1, 1.16e-1, -6.39e-5), 2: (1.31e-1, 1.17e-1, 5.99e-5)}


@pytest.fixture(scope="module")
def cases():
    rows = (("none", "none", "mean"), ("fmm", "fmm", "mean"), ("tcm", "tcm", "mean"), ("tcm-ff", "tcm-ff", "mean"),
            ("planner-exact", "planner", "exact"))
    return case_study(rows=rows).frame.set_index(["case", "controller"])


@pytest.fixture(scope="module")
def paths():
    return path_study(controllers=("fmm", "tcm", "tcm-ff", "planner")).frame.set_index(["path", "controller"])


@pytest.mark.parametrize("case", [0, 1, 2])
def test_table_4_3_unsupported_sle_within_15_percent(cases, case):
    # 15 % (issue target): our stiffness map is the least-squares parabola through D.2 Table 1, which
    # differs from the thesis's drawn fit; the unsupported SLE follows Fz/k
    ours = cases.loc[(case, "none"), "mean_sle_mm"]
    assert ours == pytest.approx(TABLE_4_3[case][0], rel=0.15)


@pytest.mark.parametrize("case", [1, 2])
def test_table_4_3_fmm_improves_8_to_13_percent_with_position_errors(cases, case):
    # thesis 10.7 % / 10.6 %: FMM nulls the force, not the position error, so SLE -> -delta_pe
    assert 8.0 <= cases.loc[(case, "fmm"), "improvement_pct"] <= 13.0


@pytest.mark.parametrize("case", [0, 1, 2])
def test_table_4_3_tcm_improves_more_than_99_percent(cases, case):
    assert cases.loc[(case, "tcm"), "improvement_pct"] > 99.0


def test_table_4_3_case_0_fmm_and_tcm_are_near_zero(cases):
    # thesis: overcut of 0.54 um (FMM) and 0.49 um (TCM). Ours is an *undercut* of ~0.1 um: the mean
    # is the start-up transient (SLE 0.025 mm decaying in 0.1 s) spread over the 5.8 s pass; the
    # thesis's systematic overcut cannot be reproduced from its equations (see the report). Target:
    # both within 1 um of zero and within 1 um of the thesis's value.
    for controller, thesis in (("fmm", -5.36e-4), ("tcm", -4.88e-4)):
        ours = cases.loc[(0, controller), "mean_sle_mm"]
        assert abs(ours) < 1e-3
        assert abs(ours - thesis) < 1e-3


def test_case_1_support_forces_match_fig_4_17(cases):
    # about 48 N (FMM) and 472 N (TCM); 5 %: the TCM force is k * 0.1161 mm + Fz and our k differs
    assert cases.loc[(1, "fmm"), "mean_support_force_N"] == pytest.approx(48.0, rel=0.05)
    assert cases.loc[(1, "tcm"), "mean_support_force_N"] == pytest.approx(472.0, rel=0.05)


def test_case_2_tcm_peak_force_is_just_under_900_N(cases):
    # a check on the RECONSTRUCTED profile (its dip location was not fitted to this)
    assert 700.0 < cases.loc[(2, "tcm"), "max_support_force_N"] < 900.0


def test_planner_knowing_the_error_beats_tcm_where_there_is_no_force_limit(cases):
    # the planner's gain over TCM: no start-up transient and no lag behind the stiffness and error changes
    for case in (0, 1, 2):
        assert cases.loc[(case, "planner-exact"), "rms_sle_mm"] < 0.5 * cases.loc[(case, "tcm"), "rms_sle_mm"]
        assert cases.loc[(case, "tcm-ff"), "rms_sle_mm"] < cases.loc[(case, "tcm"), "rms_sle_mm"]


def test_table_4_4_fmm_safe_equals_fmm(paths):
    # FMM needs only ~50 N: the 350 N limit never acts
    for name in ("rectangle", "circle"):
        assert paths.loc[(name, "fmm_safe"), "mean_sle_mm"] == paths.loc[(name, "fmm"), "mean_sle_mm"]


def test_table_4_4_tcm_safe_improvements(paths):
    # thesis 62 % (rectangle) and 14 % (circle); issue windows 50-75 % and 5-30 %. Ours are lower
    # because our separable map is stiffer on both paths (mean 4.56e3 vs 3.99e3 N/mm, 6.7e4 vs 5.8e4)
    assert 50.0 <= paths.loc[("rectangle", "tcm_safe"), "improvement_pct"] <= 75.0
    assert 5.0 <= paths.loc[("circle", "tcm_safe"), "improvement_pct"] <= 30.0
    for name in ("rectangle", "circle"):
        assert paths.loc[(name, "tcm"), "improvement_pct"] > 99.0
        assert paths.loc[(name, "tcm_safe"), "max_support_force_N"] <= 350.0


def test_no_planner_beats_tcm_under_the_force_limit_on_the_circle(paths):
    # honest limit of the planner: on the circle the needed force exceeds 350 N everywhere, every
    # controller saturates at F/k, and the mean SLE is the same to 1 %
    tcm_safe = paths.loc[("circle", "tcm_safe"), "mean_sle_mm"]
    for other in ("planner_safe", "tcm-ff_safe"):
        assert paths.loc[("circle", other), "mean_sle_mm"] == pytest.approx(tcm_safe, rel=0.01)


def test_planner_gain_table_lists_every_comparison(cases, paths):
    from controllers.studies import StudyTable

    tables = [StudyTable("cases", "", cases.reset_index()), StudyTable("paths", "", paths.reset_index())]
    gain = planner_gain_over_tcm(tables)
    assert set(gain["study"]) == {"cases", "paths"}
    assert {"tcm", "tcm_safe"} <= set(gain["reference"])


def test_fig_4_20_tcm_is_insensitive_and_fmm_speeds_up_with_stiffness():
    table = stiffness_study(controllers=("fmm", "tcm", "fmm-gs"), first_mm=1.0).frame
    tcm = table[table.controller == "tcm"].sort_values("stiffness_multiple")
    fmm = table[table.controller == "fmm"].sort_values("stiffness_multiple")
    gs = table[table.controller == "fmm-gs"]
    nominal_tcm = tcm[tcm.stiffness_multiple == 1.0].iloc[0]
    # within 10 % (issue target): TCM's plant gain -k/(k + dFz/da) moves by 6 % from 1/5x to 5x, which
    # is worth one 10 ms period (0.11 vs 0.10 s) at the softest walls
    for metric in ("rise_time_s", "settling_time_s"):
        assert np.all(np.abs(tcm[metric] / nominal_tcm[metric] - 1.0) <= 0.10 + 1e-9), metric
        assert np.all(np.diff(fmm[metric].to_numpy()) <= 1e-12), f"FMM {metric} falls with the stiffness"
        assert fmm[metric].iloc[0] > 3 * fmm[metric].iloc[-1]
    # at the nominal stiffness both settle in about 0.1 s (Fig 4.7, 4.10), rise in 0.06 s
    nominal_fmm = fmm[fmm.stiffness_multiple == 1.0].iloc[0]
    for row in (nominal_fmm, nominal_tcm):
        assert row.settling_time_s == pytest.approx(0.10, abs=1e-9)
        assert row.rise_time_s == pytest.approx(0.06, abs=1e-9)
    # beyond the thesis: the gain-scheduled FMM is the nominal loop at every multiple
    assert np.allclose(gs.settling_time_s, 0.10) and np.allclose(gs.rise_time_s, 0.06)


def test_radial_immersion_threshold_lies_between_64_and_65_percent_by_geometry():
    # derived, not hard-coded: engaged arc acos(1 - 2b/D) + helix lag 2 tan|beta| a/D = 2 pi/N
    process = face_process()
    geometric = critical_radial_immersion_pct(process.tool, process.cut.axial_depth_mm)
    assert 64.0 < geometric < 65.0
    # the force model's own threshold (thin discs) agrees with the geometry to 0.1 % of immersion
    simulated = simulated_immersion_threshold_pct()
    assert 64.0 < simulated < 65.0
    assert simulated == pytest.approx(geometric, abs=0.1)


@pytest.mark.parametrize("percent, thesis_ok", [(100, True), (90, True), (80, True), (70, True), (60, False),
                                                (69, True), (68, True), (67, True), (66, True), (65, True),
                                                (64, False)])
def test_table_4_5_fmm_contact_loss_agrees_with_the_thesis_and_the_geometry(percent, thesis_ok):
    process = face_process(float(percent))
    geometry = engagement_geometry(process.tool, process.cut.radial_depth_mm, process.cut.axial_depth_mm)
    r = simulate_pass(process, build_map("measured"), straight_path(x_end_mm=-245.0),
                      controller=ControllerConfig(controller="fmm"))
    assert r.contact.contact_lost == (not thesis_ok)
    assert geometry.continuous == thesis_ok
    if not thesis_ok:
        event = r.contact.event("cutting_force_zero")
        assert event is not None and math.isfinite(event.first_time_s)


@pytest.fixture(scope="module")
def peripheral():
    return peripheral_study(forces_N=(0, 280, 450), controllers=()).frame.set_index("target_force_N")


def test_peripheral_unsupported_sle_and_force_match_fig_4_2_and_4_3(peripheral):
    row = peripheral.loc[0.0]
    # 0.098 mm at X -125 (Fig 4.3): 10 %, our parabola peaks at 4286 N/mm where the thesis's is ~4500
    assert row.sle_at_x_minus125_mm == pytest.approx(0.098, rel=0.10)
    # 447 N max (Fig 4.2): 5 %, same force model, the deflected depth differs with k
    assert row.max_cutting_force_N == pytest.approx(447.0, rel=0.05)


def test_peripheral_fcm_280_N_removes_about_60_percent_and_450_N_nulls_it(peripheral):
    # §4.2.2: "nearly a 60 % decrease" at 280 N; window 50-75 %
    assert 50.0 <= peripheral.loc[280.0, "improvement_pct"] <= 75.0
    # "at around 450 N the form errors are nearly null": within 2 % of the unsupported SLE
    assert abs(peripheral.loc[450.0, "mean_sle_mm"]) < 0.02 * peripheral.loc[0.0, "mean_sle_mm"]
    # push at 280 N within the thesis's 0.062-0.155 mm range give or take the map difference (15 %)
    assert peripheral.loc[280.0, "min_push_mm"] == pytest.approx(0.062, rel=0.15)
