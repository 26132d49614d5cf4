"""NPM and NPM-m (thesis §5.2.1.2, App. C.6): Table 6.4/6.5 regenerated, selection rules, printed Eq 5.10."""

from dataclasses import replace

import numpy as np
import pytest

from sle_models import identify_npm, npm_stiffness_table, predict_sle
from sle_models.npm import npm_identified_stiffness, select_npm_stiffness
from thinwall_base.errors import FitError, InvalidParameterError

from sle_thesis_tables import FORCES_N, TABLE_6_4, TABLE_6_5

#: Fc of Table 6.5 (thesis §5.2.1.2: the maximum measured cutting force, 467 N, D.2 §3.2).
F_ID = 467.0


def test_table_6_5_is_regenerated_from_table_6_3(table_6_3):
    """k_s = (467 - Fs)/SLE_fit: every entry within the printed rounding (0.005 N/mm) plus float noise."""
    table = npm_stiffness_table(table_6_3, identification_force_N=F_ID)
    for j, force in enumerate(FORCES_N):
        got = table[table.support_force_N == force].sort_values("x_mm", ascending=False)
        np.testing.assert_allclose(got.x_mm, TABLE_6_5[:, 0])
        np.testing.assert_allclose(got.stiffness_N_per_mm, TABLE_6_5[:, j + 1], atol=0.005 + 1e-6)


def test_table_6_5_is_not_the_printed_eq_5_10(table_6_3):
    """Eq 5.10, k_s = Fc/(Fs/k0 + SLE) with k0 = the 0 N column, gives 9392 N/mm at 280 N, X = -110, not 126794.61."""
    ident = identify_npm(table_6_3, identification_force_N=F_ID)
    fit = ident.sle_fit_mm([-110.0])[:, 0]
    k0 = F_ID / fit[0]
    eq_5_10 = F_ID / (280.0 / k0 + fit[-1])
    assert eq_5_10 == pytest.approx(9392, rel=1e-3)
    assert TABLE_6_5[5, 5] == pytest.approx((F_ID - 280.0) / fit[-1], abs=0.01)


@pytest.mark.parametrize("model", ["npm", "npm-m"])
def test_in_sample_npm_reproduces_the_table_6_4_fit(probe_case, model):
    """In-sample with the identification force, SLE = (467 - Fs)/k_s = SLE_fit: Table 6.4 to its rounding (5e-4 mm).

    For NPM-m only the 0 N column (which keeps its own profile) reproduces the fit.
    """
    forces = FORCES_N if model == "npm" else FORCES_N[:1]
    for j, force in enumerate(forces):
        pred = predict_sle(model, probe_case, force)
        order = np.argsort(-pred.x_mm)
        np.testing.assert_allclose(pred.sle_mm[order], TABLE_6_4[:, j + 1], atol=5e-4 + 1e-9)


def test_npm_m_uses_the_mean_supported_profile(probe_case, table_6_3):
    ident = identify_npm(table_6_3)
    k_all = npm_identified_stiffness(ident, probe_case.x_mm)
    pred = predict_sle("npm-m", probe_case, 120.0)
    np.testing.assert_allclose(pred.stiffness_N_per_mm, k_all[1:].mean(axis=0), rtol=1e-12)


def test_epm_force_variant_underestimates_like_the_thesis(probe_case):
    """Thesis Fig 5.13: NPM fed into the simulation 'underestimates on average by about 4 %'.

    Ours: the EPM peak with k_s (~435-455 N) is 3-10 % below the 467 N that k_s was identified
    with; accepted range of the mean ratio 0.88-0.98 (the thesis's force model peaks ~2 % higher).
    """
    ratios = []
    for force in (0.0, 120.0, 280.0):
        sim = predict_sle("npm", probe_case, force, options={"cutting_force": "epm"})
        fit = predict_sle("npm", probe_case, force)
        ratios.append(np.mean(sim.sle_mm) / np.mean(fit.sle_mm))
        assert sim.converged
    assert 0.88 <= np.mean(ratios) <= 0.98


def test_selection_interpolates_between_supported_forces_and_falls_back_for_0_N(table_6_3, table1_map):
    train = table_6_3.without(120.0).without(0.0)
    ident = identify_npm(train)
    x = np.array([-110.0, -30.0])
    k_all = npm_identified_stiffness(ident, x)  # 60, 200, 280 N
    k, source = select_npm_stiffness(ident, x, np.array([120.0, 300.0]), mean_supported=False)
    w = (120.0 - 60.0) / (200.0 - 60.0)
    assert k[0] == pytest.approx((1 - w) * k_all[0, 0] + w * k_all[1, 0])
    assert k[1] == pytest.approx(k_all[2, 1])  # above 280 N: the nearest identified
    assert source == ["interpolated 60-200 N", "nearest identified 280 N"]
    k0 = table1_map.stiffness_N_per_mm(x, -6.0)
    k, source = select_npm_stiffness(ident, x, np.zeros(2), mean_supported=False, unsupported_stiffness_N_per_mm=k0)
    np.testing.assert_allclose(k, k0)
    with pytest.raises(InvalidParameterError, match="no 0 N column"):
        select_npm_stiffness(ident, x, np.zeros(2), mean_supported=False)


def test_identification_rejects_bad_columns(table_6_3):
    with pytest.raises(InvalidParameterError, match=r"support force 280 N >= identification force 250 N"):
        identify_npm(table_6_3, identification_force_N=250.0)
    few = replace(table_6_3, x_mm=table_6_3.x_mm[:10], support_force_N=table_6_3.support_force_N[:10],
                  sle_mm=table_6_3.sle_mm[:10])
    with pytest.raises(FitError, match="distinct positions"):
        identify_npm(few)


def test_nonpositive_fit_is_a_fit_error(table_6_3):
    """Where a column's parabola is <= 0 the identified stiffness is undefined: an error, not a clip."""
    shifted = replace(table_6_3, sle_mm=table_6_3.sle_mm - 0.01)
    ident = identify_npm(shifted)
    with pytest.raises(FitError, match=r"the 280 N column is .* <= 0 at x = "):
        npm_identified_stiffness(ident, [-110.0])
