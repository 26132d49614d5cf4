"""Discrete PID (App. C.4 incremental form), step metrics and gain signs."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from controllers.metrics import closed_loop_poles, max_stable_plant_gain, step_metrics, step_response
from controllers.pid import DiscretePID, PIDGains, PIDState, check_gain_signs, pid_output
from thinwall_base.errors import InvalidParameterError

PERIOD = 0.01
EQ_4_1 = PIDGains(kp=9.86e-5, ki=1.97e-2, input_unit="N")    # thesis Eq 4.1, hard-coded on purpose
EQ_4_2 = PIDGains(kp=-0.192, ki=-38.3, input_unit="mm")      # thesis Eq 4.2
#: FMM plant gain k^2/(k + dFz/da) at the pass start: k = 2035.3 N/mm (least-squares parabola through
#: D.2 Table 1 at X -250), dFz/da = 25.6 N/mm (Table 4.2 slot) -- hard-coded inputs.
FMM_PLANT = 2035.3 ** 2 / (2035.3 + 25.6)
TCM_PLANT = -2035.3 / (2035.3 + 25.6)


def run(pid, errors, lower=-math.inf, upper=math.inf):
    """Drive pid_output with prescribed errors (delayed form: the error is the given one)."""
    state = PIDState()
    out = []
    for e in errors:
        u, _e, state = pid_output(pid, state, setpoint=e, offset=0.0, slope=0.0, lower=lower, upper=upper,
                                  algebraic=False)
        out.append(u)
    return np.array(out)


@settings(deadline=None, max_examples=25)
@given(kp=st.floats(0.0, 2.0), ki=st.floats(0.01, 100.0), kd=st.floats(0.0, 0.01),
       integrator=st.sampled_from(["forward", "backward"]),
       errors=st.lists(st.floats(-5.0, 5.0), min_size=1, max_size=40))
def test_incremental_form_equals_positional_form_without_limits(kp, ki, kd, integrator, errors):
    # the incremental (velocity) form of App. C.4 is a re-arrangement of the positional PID:
    # without output limits both must give the same outputs
    gains = PIDGains(kp=kp, ki=ki, kd=kd)
    inc = run(DiscretePID(gains=gains, integrator=integrator, anti_windup=True), errors)
    pos = run(DiscretePID(gains=gains, integrator=integrator, anti_windup=False), errors)
    np.testing.assert_allclose(inc, pos, rtol=1e-9, atol=1e-9)


@settings(deadline=None, max_examples=25)
@given(kp=st.floats(0.0, 1.0), ki=st.floats(0.1, 50.0), integrator=st.sampled_from(["forward", "backward"]),
       errors=st.lists(st.floats(-3.0, 3.0), min_size=2, max_size=30))
def test_explicit_increment_matches_equation_6_7(kp, ki, integrator, errors):
    # App. C.4 Eq 6.7: C[k] = C[k-1] + Kp (e[k] - e[k-1]) + Ki_s e[k] (backward) with Ki_s = Ki T;
    # the forward (Simulink) integrator uses e[k-1] in the integral term
    out = run(DiscretePID(gains=PIDGains(kp=kp, ki=ki), integrator=integrator), errors)
    e = np.r_[0.0, errors]
    integral = e[1:] if integrator == "backward" else e[:-1]
    expected = np.cumsum(kp * np.diff(e) + ki * PERIOD * integral)
    np.testing.assert_allclose(out, expected, rtol=1e-9, atol=1e-12)


def test_eq_4_1_on_the_pass_start_plant_reproduces_fig_4_7():
    # Fig 4.7: rise 0.06 s, settling 0.1 s. The response changes once per 10 ms period, so the
    # metrics are multiples of the period; compare to within a small fraction of it.
    m = step_metrics(DiscretePID(gains=EQ_4_1, period_s=PERIOD), FMM_PLANT)
    assert m.stable
    assert m.rise_time_s == pytest.approx(0.06, abs=1e-9), "rise time"
    assert m.settling_time_s == pytest.approx(0.10, abs=1e-9), "settling time"


def test_eq_4_2_reproduces_fig_4_10():
    m = step_metrics(DiscretePID(gains=EQ_4_2, period_s=PERIOD), TCM_PLANT)
    assert m.rise_time_s == pytest.approx(0.06, abs=1e-9), "rise time"
    assert m.settling_time_s == pytest.approx(0.10, abs=1e-9), "settling time"


def test_backward_integrator_of_eq_6_7_is_slower_with_the_thesis_gains():
    # why the default is Simulink's forward integrator: App. C.4 as printed settles in 0.13 s
    m = step_metrics(DiscretePID(gains=EQ_4_2, period_s=PERIOD, integrator="backward"), TCM_PLANT)
    assert m.settling_time_s == pytest.approx(0.13, abs=1e-9)


@settings(deadline=None, max_examples=25)
@given(g=st.floats(0.01, 1.9))
def test_tustin_structure_step_response_is_first_order_with_pole_2_minus_g_over_2_plus_g(g):
    # Kp = Ki T/2 (Eq 4.1/4.2 structure) on a static plant G: y[k] = 1 - (1 - y0) p^k with
    # p = (2 - g)/(2 + g), y0 = (g/2)/(1 + g/2), g = G Ki T (analytical limit)
    plant = 1000.0
    ki = g / (plant * PERIOD)
    pid = DiscretePID(gains=PIDGains(kp=ki * PERIOD / 2, ki=ki), period_s=PERIOD)
    _t, y = step_response(pid, plant, n_periods=30)
    p = (2 - g) / (2 + g)
    y0 = (g / 2) / (1 + g / 2)
    np.testing.assert_allclose(y, 1 - (1 - y0) * p ** np.arange(30), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(closed_loop_poles(pid, plant), [p], rtol=1e-9)


def test_step_metrics_do_not_depend_on_the_plant_gain_split():
    # only the loop gain G*Ki matters: doubling G and halving the gains leaves the response unchanged
    a = step_metrics(DiscretePID(gains=EQ_4_1), FMM_PLANT)
    b = step_metrics(DiscretePID(gains=EQ_4_1.scaled(0.5)), 2 * FMM_PLANT)
    assert (a.rise_time_s, a.settling_time_s) == (b.rise_time_s, b.settling_time_s)


def test_one_period_delay_makes_eq_4_1_unstable_on_stiff_walls():
    # the thesis's loop has no delay (stable for any stiffness); a PLC one period late is not
    pid = DiscretePID(gains=EQ_4_1)
    assert max_stable_plant_gain(pid, delay_periods=0) >= 1e9
    limit = max_stable_plant_gain(pid, delay_periods=1)
    assert 5e3 < limit < 2e4
    assert not step_metrics(pid, 1.2 * limit, delay_periods=1).stable
    assert step_metrics(pid, 0.8 * limit, delay_periods=1).stable


def test_anti_windup_leaves_the_limit_at_once_and_windup_does_not():
    # static plant y = G u, setpoint 1, output limited to 0.5/|G| for 30 periods, then released;
    # anti-windup (incremental form) settles within a few periods after the release without
    # overshoot; the positional form with an unlimited integrator overshoots 5x (the test can fail)
    pid_aw = DiscretePID(gains=EQ_4_2)
    pid_wu = DiscretePID(gains=EQ_4_2, anti_windup=False)
    plant = TCM_PLANT

    def simulate(pid):
        state = PIDState()
        y = []
        for k in range(80):
            hi = 0.5 / abs(plant) if k < 30 else math.inf
            lo = -0.5 / abs(plant) if k < 30 else -math.inf
            u, _e, state = pid_output(pid, state, setpoint=1.0, offset=0.0, slope=plant, lower=lo, upper=hi)
            y.append(plant * u)
        return np.array(y)

    y_aw, y_wu = simulate(pid_aw), simulate(pid_wu)
    assert np.allclose(y_aw[5:30], 0.5) and np.allclose(y_wu[5:30], 0.5), "both sit at the limit"
    assert np.all(np.abs(y_aw[30 + 10:] - 1.0) < 0.02), "anti-windup: settled within 10 periods (0.1 s)"
    assert np.max(y_aw[30:]) <= 1.0 + 1e-9, "anti-windup: no overshoot after the release"
    assert np.max(y_wu[30:]) > 2.0, "wind-up: the stored integral throws the output far past the set-point"
    assert np.abs(y_wu[30 + 10] - 1.0) > 0.02, "wind-up: not settled 10 periods after the release"


def test_gain_signs_are_checked_against_the_plant():
    check_gain_signs(EQ_4_1, +1, controller="fmm", plant="dFw/ddz > 0")
    check_gain_signs(EQ_4_2, -1, controller="tcm", plant="dSLE/ddz < 0")
    with pytest.raises(InvalidParameterError, match=r"tcm: Kp = \+0.192, Ki = \+38.3 has the wrong sign.*"
                       r"positive feedback.*must be <= 0"):
        check_gain_signs(PIDGains(kp=0.192, ki=38.3), -1, controller="tcm", plant="dSLE/ddz < 0")
    with pytest.raises(InvalidParameterError, match=r"fmm: Ki = -0.0197 has the wrong sign"):
        check_gain_signs(PIDGains(kp=0.0, ki=-0.0197), +1, controller="fmm", plant="dFw/ddz > 0")


@pytest.mark.parametrize("period", [0.0, -0.01, math.nan])
def test_non_positive_period_is_rejected(period):
    with pytest.raises(InvalidParameterError, match="period_s must"):
        DiscretePID(gains=EQ_4_1, period_s=period)


def test_all_zero_gains_and_unknown_integrator_are_rejected():
    with pytest.raises(InvalidParameterError, match="all 0"):
        PIDGains(kp=0.0, ki=0.0)
    with pytest.raises(InvalidParameterError, match="integrator must be one of forward, backward"):
        DiscretePID(gains=EQ_4_1, integrator="trapezoid")


@settings(deadline=None, max_examples=30)
@given(gain=st.floats(0.05, 3.9), delay=st.sampled_from([0, 1]), kp_share=st.floats(0.0, 1.0))
def test_step_info_is_python_controls(gain, delay, kp_share):
    """controllers.metrics.step_info restates control.step_info's time-series branch (lazy import
    cost); on the loops' responses both must give the same numbers, bit for bit."""
    import control

    from controllers.metrics import step_info

    ki = gain / PERIOD
    pid = DiscretePID(gains=PIDGains(kp=kp_share * ki * PERIOD / 2, ki=ki), period_s=PERIOD)
    t, y = step_response(pid, 1.0, delay_periods=delay)
    if not np.all(np.isfinite(y)) or np.max(y) < 0.9:
        return
    for yfinal in (None, 1.0):
        ours = step_info(y, t, yfinal=yfinal)
        theirs = control.step_info(y, t, yfinal=yfinal, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
        for key in ("RiseTime", "SettlingTime", "Overshoot"):
            assert ours[key] == theirs[key] or (np.isnan(ours[key]) and np.isnan(theirs[key])), key


def test_series_step_info_reads_a_first_order_step_from_any_start():
    """y = y0 + (r - y0)(1 - a^k): rise 10-90 % takes ln(9)/ln(1/a) periods, to the next sample,
    the 2 % band is reached after ln(50)/ln(1/a); the offset y0 and the step size do not matter."""
    from controllers.metrics import series_step_info

    a, n = 0.6, 60
    k = np.arange(n)
    t = 0.5 + k * PERIOD                          # the step is applied at the first sample, not at t = 0
    for y0, r in ((0.0, 1.0), (-47.6, 0.0), (0.139, 0.0), (20.0, 120.0)):
        info = series_step_info(t, y0 + (r - y0) * (1 - a ** k), initial=y0, final=r)
        first_90, first_10 = math.ceil(math.log(0.1) / math.log(a)), math.ceil(math.log(0.9) / math.log(a))
        assert info.rise_time_s == pytest.approx((first_90 - first_10) * PERIOD, abs=1e-12)
        assert info.settling_time_s == pytest.approx(math.ceil(math.log(0.02) / math.log(a)) * PERIOD, abs=1e-12)
        assert info.overshoot_pct == 0.0


def test_series_step_info_of_a_response_that_never_arrives():
    from controllers.metrics import series_step_info

    t = np.arange(10) * PERIOD
    info = series_step_info(t, 0.5 * np.ones(10), initial=0.0, final=1.0)
    assert info.rise_time_s == math.inf and info.settling_time_s == math.inf
    with pytest.raises(InvalidParameterError, match="same length"):
        series_step_info(t, np.ones(3))
    with pytest.raises(InvalidParameterError, match="step from initial to final value is zero"):
        series_step_info(t, np.ones(10), initial=1.0, final=1.0)
