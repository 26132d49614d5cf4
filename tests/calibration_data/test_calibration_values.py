"""The shipped numbers are the thesis's numbers: spot checks against values typed in
here from the thesis text, cross-table consistency, and the contradictions the
tables carry (Table 6.3 vs the text's 69 %, Table 6.5 vs Eq 5.10)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import calibration_data as cd
from thinwall_base.units import GPA_TO_MPA, KG_PER_M3_TO_T_PER_MM3, N_PER_M_TO_N_PER_MM

SUPPORT_FORCES_N = [0, 60, 120, 200, 280]
PROBE_X_MM = [-10, -30, -50, -70, -90, -110, -130, -150, -170, -190, -210, -230]
FC_TABLE_6_5_N = 467.0   # section 5.2.1.2: the measured maximum cutting force [76]


def _column(name, force, value):
    frame, _ = cd.load_table(name)
    part = frame[frame["support_force_N"] == force].sort_values("x_mm", ascending=False)
    assert list(part["x_mm"]) == PROBE_X_MM
    return part[value].to_numpy()


def _lsq_parabola(force):
    """Least-squares parabola through the Table 6.3 column, at the probing points [mm]."""
    x = np.array(PROBE_X_MM, dtype=float)
    coeffs = np.polyfit(x, _column("sle_measured", force, "sle_mm"), 2)
    return np.polyval(coeffs, x)


# --- spot checks (values typed from the thesis, not read from the files) -------------------

def test_table_6_3_spot_values():
    frame, meta = cd.load_table("sle_measured")
    value = lambda x, f: frame.loc[(frame.x_mm == x) & (frame.support_force_N == f), "sle_mm"].item()
    assert value(-10, 0) == 0.1649069
    assert value(-230, 0) == 0.1590949
    assert value(-10, 280) == 0.023449
    assert value(-90, 280) == -0.0005328      # overcut at 280 N
    assert value(-110, 120) == 0.042731
    assert value(-130, 200) == 0.0204244
    assert len(frame) == 60 and meta["units"]["sle_mm"] == "mm"


def test_table_6_4_and_6_5_spot_values():
    fit, _ = cd.load_table("sle_parabolic_fit")
    k, _ = cd.load_table("stiffness_analytical")
    at = lambda f, x, force, col: f.loc[(f.x_mm == x) & (f.support_force_N == force), col].item()
    assert at(fit, -10, 0, "sle_mm") == 0.157
    assert at(fit, -230, 280, "sle_mm") == 0.033
    assert at(k, -10, 0, "stiffness_N_per_mm") == 2975.43
    assert at(k, -110, 280, "stiffness_N_per_mm") == 126794.61
    assert at(k, -230, 200, "stiffness_N_per_mm") == 4157.96


def test_table_3_3_4300_rpm_row():
    frame, meta = cd.load_table("coefficients_face")
    row = frame[frame.rpm == 4300].iloc[0]
    assert (row.cutting_speed_m_per_min, row.Ktc_N_per_mm2, row.Krc_N_per_mm2,
            row.Kac_N_per_mm2, row.Kte_N_per_mm, row.Kre_N_per_mm, row.Kae_N_per_mm) == \
        (162.11, 773.87, 294.88, 133.19, 47.88, 24.77, -0.11)
    assert list(frame.rpm) == [1300, 2300, 3300, 4300]
    assert frame.loc[frame.rpm == 1300, "Krc_N_per_mm2"].item() == 103.67
    assert frame.loc[frame.rpm == 2300, "Kae_N_per_mm"].item() == -0.58
    assert meta["units"]["Ktc_N_per_mm2"] == "N/mm^2" and meta["units"]["Kte_N_per_mm"] == "N/mm"


def test_table_3_2():
    frame, _ = cd.load_table("coefficients_peripheral")
    row = frame.iloc[0]
    assert (row.rpm, row.cutting_speed_m_per_min, row.Ktc_N_per_mm2, row.Krc_N_per_mm2,
            row.Kte_N_per_mm, row.Kre_N_per_mm) == (7000, 439.82, 1168.0, 632.0, 0.75, 0.27)
    assert math.isnan(row.Kac_N_per_mm2) and math.isnan(row.Kae_N_per_mm)   # printed "/"


def test_cutting_speeds_are_pi_d_n_except_the_misprinted_3300_rpm_row():
    """v = pi*D*n holds to the printed 0.01 m/min except Table 3.3 at 3300 rpm (124.71
    printed, 124.41 computed), which the catalog notes record."""
    for name, diameter_mm in (("coefficients_peripheral", 20.0), ("coefficients_face", 12.0)):
        frame, meta = cd.load_table(name)
        speed = math.pi * diameter_mm * frame.rpm / 1000.0      # mm*rpm -> m/min
        error = (frame.cutting_speed_m_per_min - speed).abs()
        ok = error <= 0.006
        assert list(frame.rpm[~ok]) == ([3300] if name == "coefficients_face" else [])
    assert "124.71" in cd.table_metadata("coefficients_face")["notes"]


def test_d2_table_1_stiffness_points():
    frame, meta = cd.load_table("stiffness_measured")
    assert list(frame.point) == ["P1", "P4", "P2", "P5", "P3"]
    assert list(frame.x_mm) == [-10, -67.5, -125, -182.5, -240]
    assert list(frame.stiffness_N_per_mm) == [2500, 3333, 5000, 3333, 2500]
    assert (frame.y_mm == -6).all()
    # Section 3.2.2.3: 57.5 mm increments between -10 and -240 mm.
    assert np.allclose(np.diff(np.sort(frame.x_mm.to_numpy())), 57.5)
    assert "25, 50, 100 and 200 N" in meta["notes"]


def test_d2_table_2_max_errors():
    frame, _ = cd.load_table("max_error_d2")
    table = frame.pivot(index="model", columns="support_force_N", values="max_error_mm")
    assert list(table.loc["static"]) == [-0.149, -0.103, -0.137]
    assert list(table.loc["frequency"]) == [0.038, 0.015, -0.069]
    assert list(table.loc["hybrid"]) == [0.038, 0.049, 0.06]
    # D.2: with no support the hybrid and frequency-domain models are the same.
    assert table.loc["hybrid", 0] == table.loc["frequency", 0]


def test_table_4_3_and_4_5():
    frame, _ = cd.load_table("face_sle_cases")
    assert list(frame.unsupported_mm) == [1.41e-2, 1.29e-1, 1.31e-1]
    assert list(frame.fmm_mm) == [-5.36e-4, 1.16e-1, 1.17e-1]
    assert list(frame.tcm_mm) == [-4.88e-4, -6.39e-5, 5.99e-5]
    immersion, _ = cd.load_table("radial_immersion")
    ok = dict(zip(immersion.immersion_pct, immersion.fmm_successful))
    assert ok[65] and not ok[64] and not ok[60] and ok[100]
    assert min(p for p, good in ok.items() if good) == 65
    assert list(immersion.order_tested) == list(range(1, 12))


def _rounding_interval(value, significant=3):
    """Interval of numbers that print as ``value`` with ``significant`` digits."""
    if value == 0:
        return 0.0, 0.0
    half = 0.5 * 10 ** (math.floor(math.log10(abs(value))) - significant + 1)
    return value - half, value + half


def _improvement_interval(sle, reference):
    lo_s, hi_s = sorted(_rounding_interval(sle))
    lo_r, hi_r = _rounding_interval(reference)
    candidates = [100 * (1 - s / r) for s in (lo_s, hi_s) for r in (lo_r, hi_r)]
    return min(candidates), max(candidates)


@pytest.mark.parametrize("table, pairs", [
    ("face_sle_cases", [("fmm_mm", "fmm_improvement_pct"), ("tcm_mm", "tcm_improvement_pct")]),
    ("paths_force_limits", [("sle_fmm_mm", "improvement_fmm_pct"),
                            ("sle_tcm_mm", "improvement_tcm_pct"),
                            ("sle_fmm_safe_mm", "improvement_fmm_safe_pct"),
                            ("sle_tcm_safe_mm", "improvement_tcm_safe_pct")]),
])
def test_printed_improvements_follow_from_printed_sle(table, pairs):
    """Improvement = 1 - SLE/SLE_unsupported. The SLEs are printed to 3 significant digits
    and the percentages to 0.1 % (Table 4.3) or 1 % (Table 4.4), so the check is that the
    printed percentage lies within (rounding of the inputs) + (half its last digit)."""
    frame, _ = cd.load_table(table)
    reference = "unsupported_mm" if table == "face_sle_cases" else "sle_unsupported_mm"
    for _, row in frame.iterrows():
        for sle_col, pct_col in pairs:
            lo, hi = _improvement_interval(row[sle_col], row[reference])
            pct = row[pct_col]
            half_digit = 0.05 if pct != round(pct) else 0.5
            assert lo - half_digit <= pct <= hi + half_digit, (table, row.iloc[0], pct_col)


def test_table_4_4_values():
    frame, _ = cd.load_table("paths_force_limits")
    rect, circ = (frame[frame.path == p].iloc[0] for p in ("rectangle", "circle"))
    assert (rect.position_error_mm, rect.stiffness_N_per_mm, rect.sle_unsupported_mm) == (-0.128, 3990.0, 0.140)
    assert (circ.position_error_mm, circ.stiffness_N_per_mm, circ.sle_unsupported_mm) == (-0.127, 58200.0, 0.129)
    assert (rect.sle_tcm_mm, rect.sle_tcm_safe_mm, circ.sle_tcm_mm, circ.sle_tcm_safe_mm) == \
        (4.24e-4, 5.25e-2, 7.25e-4, 0.111)


# --- the contradiction and the two derived tables ------------------------------------------

def test_table_6_3_mean_reduction_is_90_not_69_percent():
    """Sections 5.2.1.1 and 5.3.1 report a 69 % decrease in form error from 0 N to 280 N;
    the mean of the Table 6.3 columns gives 89.9 %. Both numbers are recorded."""
    mean_0 = _column("sle_measured", 0, "sle_mm").mean()
    mean_280 = _column("sle_measured", 280, "sle_mm").mean()
    reduction_pct = 100 * (1 - mean_280 / mean_0)
    assert 89.5 < reduction_pct < 90.5
    assert abs(reduction_pct - 69.0) > 15        # the text's 69 % does not follow from the data
    # The maximum-to-maximum reduction does not give 69 % either.
    max_reduction = 100 * (1 - _column("sle_measured", 280, "sle_mm").max()
                           / _column("sle_measured", 0, "sle_mm").max())
    assert abs(max_reduction - 69.0) > 10
    reported, _ = cd.load_parameters("reported_values")
    assert reported["experiment_sle_reduction_0_to_280N_text"]["value"] == 69.0
    assert "CONTRADICTION" in reported["experiment_sle_reduction_0_to_280N_text"]["note"]
    derived = reported["experiment_sle_reduction_0_to_280N_table_6_3"]["value"]
    assert derived == pytest.approx(reduction_pct, abs=0.05)   # recorded to 0.1 %
    assert "69" in cd.table_metadata("sle_measured")["notes"]


@pytest.mark.parametrize("force", SUPPORT_FORCES_N)
def test_table_6_4_is_the_least_squares_parabola_rounded(force):
    """Table 6.4 = least-squares parabola through the Table 6.3 column, rounded to the
    3 printed decimals: exact after rounding at all 12 points (tolerance only for float
    representation)."""
    printed = _column("sle_parabolic_fit", force, "sle_mm")
    np.testing.assert_allclose(np.round(_lsq_parabola(force), 3), printed, rtol=0, atol=1e-12)


@pytest.mark.parametrize("force", SUPPORT_FORCES_N)
def test_table_6_5_is_force_over_unrounded_fit(force):
    """Table 6.5 = (467 N - Fs)/SLE_fit(x) with the UNROUNDED parabola (the rounded
    Table 6.4 values would be off by up to 1.3 % at 0-200 N and 47 % at 280 N, where the
    fitted SLE is ~0.001-0.003 mm and 3 decimals are too coarse).
    Tolerance found necessary: relative 2e-6, i.e. the printed 2 decimals
    (0.005/2938 = 1.7e-6); we assert 1e-5, far inside the 0.5 % the brief allowed."""
    printed = _column("stiffness_analytical", force, "stiffness_N_per_mm")
    computed = (FC_TABLE_6_5_N - force) / _lsq_parabola(force)
    np.testing.assert_allclose(computed, printed, rtol=1e-5)


def test_eq_5_10_as_printed_does_not_reproduce_table_6_5():
    """Eq 5.10, k_s = Fc/(Fs/k0 + SLE), with k0 the unsupported column, misses Table 6.5
    badly at 280 N (the catalog notes say so)."""
    k0 = _column("stiffness_analytical", 0, "stiffness_N_per_mm")
    printed = _column("stiffness_analytical", 280, "stiffness_N_per_mm")
    eq_5_10 = FC_TABLE_6_5_N / (280.0 / k0 + _lsq_parabola(280))
    assert np.max(np.abs(eq_5_10 / printed - 1)) > 0.5
    assert "Eq 5.10" in cd.table_metadata("stiffness_analytical")["notes"]


# --- parameter sets --------------------------------------------------------------------------

def test_scenarios_match_their_coefficient_tables():
    face_row = cd.load_table("coefficients_face")[0].set_index("rpm").loc[4300]
    peripheral_row = cd.load_table("coefficients_peripheral")[0].iloc[0]
    names = {"ktc": "Ktc_N_per_mm2", "krc": "Krc_N_per_mm2", "kac": "Kac_N_per_mm2",
             "kte": "Kte_N_per_mm", "kre": "Kre_N_per_mm", "kae": "Kae_N_per_mm"}
    for scenario in ("scenario_face", "scenario_face_positive_helix"):
        params, _ = cd.load_parameters(scenario)
        assert params["cut"]["rpm"] == 4300
        for key, column in names.items():
            assert params["coefficients"][key] == face_row[column], (scenario, key)
    peripheral, _ = cd.load_parameters("scenario_peripheral")
    for key in ("ktc", "krc", "kte", "kre"):
        assert peripheral["coefficients"][key] == peripheral_row[names[key]]
    assert peripheral["coefficients"]["kac"] == 0.0 == peripheral["coefficients"]["kae"]


def test_scenario_values():
    peripheral, _ = cd.load_parameters("scenario_peripheral")
    assert peripheral["tool"] == {"flutes": 2, "diameter_mm": 20.0, "helix_deg": 25.0,
                                  "corner_radius_mm": 0.0}
    assert peripheral["cut"] == {"feed_mm_per_tooth": 0.107, "rpm": 7000.0, "axial_depth_mm": 10.0,
                                 "radial_depth_mm": 2.0, "milling": "down"}
    face, _ = cd.load_parameters("scenario_face")
    positive, _ = cd.load_parameters("scenario_face_positive_helix")
    assert face["tool"]["helix_deg"] == -35.0 and positive["tool"]["helix_deg"] == 35.0
    positive["tool"]["helix_deg"] = -35.0
    assert positive == face          # Tables 3.5 and 4.2 differ only in the helix sign
    assert face["cut"] == {"feed_mm_per_tooth": 0.2, "rpm": 4300.0, "axial_depth_mm": 2.0,
                           "radial_depth_mm": 12.0, "milling": "up"}
    assert face["cut"]["radial_depth_mm"] == face["tool"]["diameter_mm"]   # full slot


def test_controller_gains():
    gains, meta = cd.load_parameters("controller_gains")
    assert (gains["fmm"]["kp"], gains["fmm"]["ki"], gains["fmm"]["kd"]) == (9.86e-5, 1.97e-2, 0.0)
    assert (gains["tcm"]["kp"], gains["tcm"]["ki"], gains["tcm"]["kd"]) == (-0.192, -38.3, 0.0)
    spec = gains["spec"]
    assert (spec["period_s"], spec["settling_time_s"], spec["rise_time_s"]) == (0.01, 0.1, 0.06)
    assert (gains["safe_mode"]["force_limit_N"], gains["safe_mode"]["ball_caster_rating_N"]) == (350.0, 380.0)
    assert gains["safe_mode"]["force_limit_N"] < gains["safe_mode"]["ball_caster_rating_N"]
    fcm = gains["fcm_peripheral"]
    assert (fcm["period_s"], fcm["kp"], fcm["ti_s"], fcm["td_s"]) == (0.004, 0.00021, 0.0004, 50.0)
    assert meta["units"]["fmm.kp"] == "mm/N" and meta["units"]["tcm.ki"] == "1/s"


def test_position_errors_and_paths():
    cases, _ = cd.load_parameters("position_error_cases")
    assert cases["case0"]["position_error_mm"] == 0.0
    assert cases["case1"]["position_error_mm"] == -0.1161
    assert (cases["case2"]["min_mm"], cases["case2"]["max_mm"]) == (-0.204, -0.054)
    paths, meta = cd.load_parameters("paths")
    assert paths["rectangle"]["corners_as_printed_mm"] == [[-160, 0], [-160, -5], [-90, 0], [-90, 0]]
    assert paths["rectangle"]["corners_mm"] == [[-160, 0], [-160, -5], [-90, -5], [-90, 0]]
    assert paths["circle"] == {"centre_mm": [-125.0, -50.0], "radius_mm": 25.0}
    assert paths["straight"] == {"start_x_mm": -250.0, "end_x_mm": 0.0, "y_mm": -6.0}
    assert "twice" in meta["notes"]


def test_beam_parameters_are_consistent_with_si_values_and_table_3_1():
    beam, _ = cd.load_parameters("beam_fe_parameters")
    assert beam["nodes"] == 22 and beam["elements"] == beam["nodes"] - 1
    assert (beam["height_mm"], beam["width_mm"], beam["thickness_mm"]) == (101.6, 250.0, 9.5)
    assert beam["density_t_per_mm3"] == pytest.approx(beam["density_kg_per_m3"] * KG_PER_M3_TO_T_PER_MM3, rel=1e-12)
    assert beam["base_spring_N_per_mm"] == pytest.approx(beam["base_spring_N_per_m"] * N_PER_M_TO_N_PER_MM, rel=1e-12)
    assert (beam["test_force_N"], beam["rayleigh_alpha_per_s"], beam["rayleigh_beta_s"]) == (25.0, 1.0, 2e-5)
    materials, _ = cd.load_table("material_properties")
    al = materials[materials.material == "Aluminium 6082-T6"].iloc[0]
    assert beam["youngs_modulus_MPa"] == al.youngs_modulus_GPa * GPA_TO_MPA
    assert al.density_g_per_cm3 == 2.70 and al.poisson_ratio == 0.33


def test_pocket_conditions_feeds_match_d1_feed_rates():
    """D.1 gives 3600/1800/900 mm/min; Table 5.1 0.30/0.15/0.075 mm/tooth (4000 rpm, 3 flutes)."""
    pocket, _ = cd.load_parameters("pocket_conditions")
    flutes = pocket["tool"]["flutes"]
    for mode, roughing_mm_per_min in (("aggressive", 3600.0), ("conservative", 1800.0)):
        cond = pocket[mode]
        assert cond["roughing_feed_mm_per_tooth"] * flutes * cond["rpm"] == pytest.approx(roughing_mm_per_min)
        assert cond["finishing_feed_mm_per_tooth"] * flutes * cond["rpm"] == pytest.approx(900.0)
    assert pocket["tool"]["diameter_mm"] == 16.0 and pocket["support_force_N"] == 60.0


def test_reported_values_entries():
    reported, _ = cd.load_parameters("reported_values")
    for name, entry in reported.items():
        assert {"value", "unit", "source"} <= set(entry), name
        assert entry["source"].strip(), name
        values = entry["value"] if isinstance(entry["value"], list) else [entry["value"]]
        assert all(isinstance(v, (int, float)) and math.isfinite(v) for v in values), name
    expected = {"peripheral_max_Fy_simulated": (447.0, "N"), "peripheral_max_Fy_measured": (467.0, "N"),
                "peripheral_max_Fy_simulated_d2": (430.0, "N"), "peripheral_sle_unsupported_min": (0.098, "mm"),
                "peripheral_sle_unsupported_max": (0.231, "mm"), "peripheral_push_280N_min": (0.062, "mm"),
                "peripheral_push_280N_max": (0.155, "mm"), "fmm_mean_total_force": (1.95, "N"),
                "fmm_mean_push": (0.0148, "mm"), "tcm_mean_push": (0.0147, "mm"),
                "case1_support_force_fmm": (48.0, "N"), "case1_support_force_tcm": (472.0, "N"),
                "npm_improvement_over_epm": (62.0, "%"), "peripheral_Fy_at_y_minus6": (70.0, "N"),
                "table_6_5_cutting_force": (FC_TABLE_6_5_N, "N")}
    for name, (value, unit) in expected.items():
        assert (reported[name]["value"], reported[name]["unit"]) == (value, unit), name


def test_load_cell_and_robot_specs():
    cell, _ = cd.load_table("load_cell_specs")
    fz = cell[(cell.quantity == "measuring_range_max") & (cell.axis == "Fz")].iloc[0]
    assert (fz.value, fz.unit) == (3000, "N")
    robot, _ = cd.load_table("robot_specs")
    assert robot.set_index("quantity").loc["maximum_reach", "value"] == 900


# --- an invariant of the CLI's cell formatting ---------------------------------------------

@settings(deadline=None, max_examples=25)
@given(st.floats(allow_nan=False, allow_infinity=False))
def test_show_formatting_keeps_every_digit(value):
    """``thinwall data show`` prints cells with repr, which round-trips every float."""
    from thinwall.cli.data import _fmt
    assert float(_fmt(value)) == value
