"""ours-shape on Table 6.3 (issue 10 §2: a model better than the thesis's out of sample).

Numbers from our own benchmark harness (sle_models.benchmark, Table 6.3, leave-one-support-force-out,
alpha and beta identified from the other four forces only). They are measurements, not targets: the
thresholds below only pin down the ranking we report (ours-shape LOO RMS 13.8 um against NPM 17.7 um),
with the margin stated; the maximum error is *not* better than NPM's (35.0 against 32.9 um).
"""

import numpy as np
import pytest

from sle_models import predict_sle
from sle_models.benchmark import run_benchmark
from sle_models.ours import identify_ours_shape


@pytest.fixture(scope="module")
def loo(probe_case):
    return run_benchmark(probe_case, models=["npm", "ours-shape"], validations=("leave-one-out",)).overall() \
        .set_index("model")


def test_ours_shape_beats_npm_out_of_sample_in_rms_not_in_max(loo):
    assert loo.loc["ours-shape", "rms_mm"] < 0.85 * loo.loc["npm", "rms_mm"]
    assert loo.loc["ours-shape", "max_abs_mm"] > loo.loc["npm", "max_abs_mm"]


def test_parameters_are_physical(probe_case):
    """alpha is an effective generating force between the static model's generation force (77 N at
    Table 3.4) and the peak (about 450 N); beta > 0 (a push reduces the SLE). On Table 6.3 we find
    alpha = 364 N, beta = 1.15: the push acts about 15 % more strongly than through the measured k(x)."""
    (alpha, beta), *_ = identify_ours_shape(probe_case)
    generation = predict_sle("static", probe_case, 0.0).cutting_force_N[0]
    assert 2 * generation < alpha < 10 * generation  # measured SLE at 0 N is ~4x the static model's
    assert 0 < beta < 2


def test_analytical_limit_static_data_give_the_static_model(probe_case):
    """On data made by the static model itself, ours-shape is the static model (alpha = Fc, beta = 1)."""
    from dataclasses import replace

    from sle_models import MeasuredSLE

    x = probe_case.x_mm
    forces = np.array([0.0, 30.0, 60.0])
    sle = np.concatenate([predict_sle("static", probe_case, f).sle_mm for f in forces])
    table = MeasuredSLE(x_mm=np.tile(x, 3), support_force_N=np.repeat(forces, x.size), sle_mm=sle)
    case = replace(probe_case, measured_sle=table)
    np.testing.assert_allclose(predict_sle("ours-shape", case, 45.0).sle_mm,
                               predict_sle("static", probe_case, 45.0).sle_mm, rtol=1e-9, atol=1e-15)
