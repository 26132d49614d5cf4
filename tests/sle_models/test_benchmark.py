"""Benchmark against Table 6.3: scores, the leave-one-out split, the JSON shape, and the thesis's claims."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sle_models import _registry, register_sle_model
from sle_models.benchmark import (SCORE_COLUMNS, compare_with_d2, run_benchmark, score_errors, thesis_claims,
                                  training_case)
from sle_models.npm import npm

from sle_thesis_tables import FORCES_N


def test_score_errors_on_a_known_vector():
    s = score_errors([0.01, -0.03, 0.02])
    assert s == pytest.approx({"max_abs_mm": 0.03, "max_signed_mm": -0.03, "mean_mm": 0.0,
                               "rms_mm": np.sqrt((1e-4 + 9e-4 + 4e-4) / 3)})


@settings(deadline=None, max_examples=15)
@given(held=st.sampled_from(FORCES_N), noise=st.lists(st.floats(-0.2, 0.2), min_size=12, max_size=12))
def test_leave_one_out_never_uses_the_held_out_column(probe_case, table_6_3, held, noise):
    """Replacing the held-out column by anything leaves its out-of-sample predictions unchanged."""
    mask = table_6_3.support_force_N == held
    sle = table_6_3.sle_mm.copy()
    sle[mask] = np.asarray(noise)
    garbled = replace(table_6_3, sle_mm=sle)
    kw = dict(models=["npm", "npm-m"], validations=("leave-one-out",), forces_N=[held])
    a = run_benchmark(probe_case, **kw).points
    b = run_benchmark(replace(probe_case, measured_sle=garbled), **kw).points
    pick_a, pick_b = a[a.support_force_N == held], b[b.support_force_N == held]
    np.testing.assert_array_equal(pick_a.predicted_mm.to_numpy(), pick_b.predicted_mm.to_numpy())
    np.testing.assert_array_equal(np.sort(pick_b.measured_mm.to_numpy()), np.sort(np.tile(noise, 2)))


def test_training_case_drops_exactly_the_held_out_column(probe_case):
    train = training_case(probe_case, 120.0, "leave-one-out", identified=True)
    assert tuple(train.measured_sle.forces_N) == (0.0, 60.0, 200.0, 280.0)
    assert train.measured_sle.sle_mm.size == 48
    assert training_case(probe_case, 120.0, "leave-one-out", identified=False) is probe_case
    assert training_case(probe_case, 120.0, "in-sample", identified=True) is probe_case


def test_identified_models_only_see_the_training_columns(probe_case):
    """A spy model records the support forces of the measurements it receives."""
    seen = []

    def spy(case, support_force_N=0.0):
        """Spy."""
        seen.append((float(support_force_N), tuple(case.measured_sle.forces_N)))
        return npm(case, support_force_N)

    register_sle_model("spy-test", requires=("measured_sle",))(spy)
    try:
        run_benchmark(probe_case, models=["spy-test"])
    finally:
        _registry._REGISTRY.pop("spy-test")
    assert len(seen) == 10
    in_sample, loo = seen[:5], seen[5:]
    assert all(forces == FORCES_N for _, forces in in_sample)
    for held, forces in loo:
        assert held not in forces and len(forces) == 4


def test_json_payload_has_the_issue_shape(probe_case):
    result = run_benchmark(probe_case, models=["static", "npm"])
    payload = result.to_json_payload()
    assert list(payload) == ["validation", "forces_N", "results"]
    assert payload["validation"] == ["in-sample", "leave-one-out"]
    assert payload["forces_N"] == [0.0, 60.0, 120.0, 200.0, 280.0]
    assert len(payload["results"]) == 2 * 2 * 5
    for row in payload["results"]:
        assert list(row) == SCORE_COLUMNS
        assert row["max_abs_mm"] == pytest.approx(abs(row["max_signed_mm"]))


def test_positions_must_match_the_measurements(probe_case):
    from thinwall_base.errors import InvalidParameterError

    with pytest.raises(InvalidParameterError, match="the case positions must include every measured position"):
        run_benchmark(replace(probe_case, x_mm=probe_case.x_mm[:5]), models=["static"])


def test_in_sample_npm_errors_are_the_parabola_residuals(probe_case, table_6_3):
    result = run_benchmark(probe_case, models=["npm"], validations=("in-sample",))
    for force in FORCES_N:
        x, sle = table_6_3.column(force)
        resid = np.polyval(np.polyfit(x, sle, 2), x) - sle
        got = result.scores[result.scores.support_force_N == force].iloc[0]
        assert got.max_abs_mm == pytest.approx(np.max(np.abs(resid)), rel=1e-9)
        assert got.mean_mm == pytest.approx(0.0, abs=1e-12)  # least squares with a constant term


@pytest.fixture(scope="module")
def full_benchmark():
    """All six models with the toolkit's thesis inputs (calibration data, plate FE FRFs scaled to the map)."""
    from sle_models.thesis import thesis_case

    return run_benchmark(thesis_case())


def test_epm_overestimates_by_the_thesis_margin(full_benchmark):
    """Thesis Fig 5.8: EPM overestimates, maximum discrepancies 0.028-0.055 mm over 0-280 N.

    Ours 0.023-0.048 mm. Accepted 0.015-0.065 mm: our stiffness map is the least-squares
    parabola, 4-13 % off the profile the thesis's own Fig 4.3/4.4 numbers imply
    (sle_models.reproduction), and its force model peaks ~2 % higher (30 discs).
    """
    epm = full_benchmark.scores[(full_benchmark.scores.model == "epm") & (full_benchmark.scores.validation == "in-sample")]
    assert np.all(epm.max_signed_mm > 0) and np.all(epm.mean_mm > 0)
    assert epm.max_abs_mm.min() >= 0.015 and epm.max_abs_mm.max() <= 0.065


def test_static_model_underestimates_like_d2_table_2(full_benchmark):
    """D.2 Table 2 static: -0.149/-0.103/-0.137 mm. Ours within 0.03 mm, same sign.

    Tolerance: D.2 ran c = 0.1 mm (77 vs 72 N at generation, 0.002 mm) and does not say how it
    interpolated Table 1 along the wall.
    """
    d2 = compare_with_d2(full_benchmark)
    static = d2[d2.model == "static"]
    assert np.all(static.max_signed_mm < 0)
    assert np.all(np.abs(static.difference_mm) <= 0.03)


def test_fe_frfs_scaled_to_the_map_make_frequency_and_hybrid_identical(full_benchmark):
    s = full_benchmark.scores
    np.testing.assert_allclose(s[s.model == "frequency"].max_signed_mm.to_numpy(),
                               s[s.model == "hybrid"].max_signed_mm.to_numpy(), atol=1e-12)


def test_npm_is_best_in_sample_and_out_of_sample(full_benchmark):
    """Thesis: NPM best of the models, 62 % better than EPM (in-sample). Out-of-sample we also find NPM best
    of the thesis's models (ours-shape beats it there: tests/sle_models/test_ours.py),
    but its margin over EPM shrinks (about 10 %), so the asserted in-sample improvement is >= 50 %.
    """
    from sle_models import OURS_MODELS

    overall = full_benchmark.overall()
    thesis_models = overall[~overall.model.isin(OURS_MODELS)]
    for validation in ("in-sample", "leave-one-out"):
        table = thesis_models[thesis_models.validation == validation]
        assert table.sort_values("rms_mm").iloc[0].model == "npm"
    assert full_benchmark.best("in-sample") == "npm"
    claims = thesis_claims(full_benchmark)
    npm_in = claims[(claims.validation == "in-sample") & claims.claim.str.startswith("npm improvement")]
    assert float(npm_in.ours.iloc[0]) >= 50.0
