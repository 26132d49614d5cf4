"""PI tuner for the 100 ms settling target, against the thesis's Eq 4.1/4.2."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from controllers.metrics import step_metrics
from controllers.pid import DiscretePID, PIDGains
from controllers.studies import tuning_study
from controllers.tuning import tune_pi
from thinwall_base.errors import FitError, InvalidParameterError

FMM_PLANT = 2035.3 ** 2 / (2035.3 + 25.6)   # pass start, Table 4.2 slot (see test_pid.py)
TCM_PLANT = -2035.3 / (2035.3 + 25.6)


@pytest.mark.parametrize("plant, thesis", [(FMM_PLANT, PIDGains(kp=9.86e-5, ki=1.97e-2)),
                                           (TCM_PLANT, PIDGains(kp=-0.192, ki=-38.3))])
def test_thesis_gains_lie_in_the_tuned_100_ms_band(plant, thesis):
    tuned = tune_pi(plant, settling_time_s=0.1)
    assert tuned.metrics.settling_time_s <= 0.1 + 1e-12
    assert tuned.contains(thesis), f"Ki {thesis.ki} not in {tuned.ki_band}"
    # the tuned gain is the smallest meeting the spec: within 10 % below the thesis's
    assert 0.9 < thesis.ki / tuned.gains.ki < 1.1
    assert (tuned.gains.ki > 0) == (plant > 0)


@settings(deadline=None, max_examples=15)
@given(plant=st.floats(0.5, 2e4), target_periods=st.integers(4, 30), negative=st.booleans())
def test_tuner_meets_the_target_with_the_smallest_gain(plant, target_periods, negative):
    plant = -plant if negative else plant
    target = target_periods * 0.01
    tuned = tune_pi(plant, settling_time_s=target)
    assert tuned.metrics.settling_time_s <= target + 1e-12
    softer = tuned.gains.scaled(0.995)
    assert step_metrics(DiscretePID(gains=softer), plant).settling_time_s > target


def test_tuner_rejects_impossible_or_bad_specs():
    with pytest.raises(FitError, match="no PI gain settles within"):
        tune_pi(1000.0, settling_time_s=0.001)
    with pytest.raises(InvalidParameterError, match="plant gain must be finite and non-zero"):
        tune_pi(0.0)
    with pytest.raises(InvalidParameterError, match="settling_time_s must be > 0"):
        tune_pi(1.0, settling_time_s=-1.0)


def test_tuning_study_compares_with_eq_4_1_and_4_2():
    frame = tuning_study().frame.set_index(["controller", "integrator"])
    for controller in ("fmm", "tcm"):
        forward = frame.loc[(controller, "forward")]
        assert forward.thesis_in_band
        assert forward.thesis_gains_settling_time_s == pytest.approx(0.1)
        backward = frame.loc[(controller, "backward")]
        assert not backward.thesis_in_band           # App. C.4 as printed needs ~30 % more Ki
        assert backward.thesis_gains_settling_time_s == pytest.approx(0.13)
